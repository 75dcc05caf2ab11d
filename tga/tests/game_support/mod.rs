//! Generators of scalable games, shared by the tests and the bench.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A production cell: a feeder (environment) puts `plates` plates on a belt, at least `gap`
/// and at most 4 + `gap` time units apart; a plate arriving while the belt is occupied makes it
/// overflow (`Feed.bad`). The robot (controller) picks the plate, carries it (1 to 2 units) and
/// loads the press when it is idle; the press (environment) takes 1 to 3 units per plate.
/// Objective: `control: A[ !Feed.bad U done == plates ]`.
pub fn production_cell(plates: u32, gap: u32) -> String {
    format!(
        "const int N = {plates};
int[0,N] arrived, done;
int[0,1] onbelt, pressbusy;
clock f, r, p;
chan load;
process Feed() {{
  state wait {{ f <= {hi} }}, over, bad;
  init wait;
  trans wait -u-> wait {{ guard f >= {gap} && arrived < N && onbelt == 0; assign arrived = arrived + 1, onbelt = 1, f = 0; }},
        wait -u-> bad {{ guard f >= {gap} && arrived < N && onbelt == 1; }},
        wait -u-> over {{ guard arrived == N; }};
}}
process Robot() {{
  state idle, carry {{ r <= 2 }}, hold;
  init idle;
  trans idle -> carry {{ guard onbelt == 1; assign onbelt = 0, r = 0; }},
        carry -> hold {{ guard r >= 1; }},
        hold -> idle {{ guard pressbusy == 0; sync load!; }};
}}
process Press() {{
  state idle, work {{ p <= 3 }};
  init idle;
  trans idle -> work {{ sync load?; assign pressbusy = 1, p = 0; }},
        work -u-> idle {{ guard p >= 1; assign pressbusy = 0, done = done + 1; }};
}}
system Feed, Robot, Press;
",
        hi = gap + 4
    )
}

/// The production cell's query.
pub const PRODUCTION_CELL_QUERY: &str = "control: A[ !Feed.bad U done == N ]";

/// A plan-shaped game: `automata` timelines of `tokens` tokens each (`2·tokens + 1`
/// locations). Token `j` of a timeline starts (controllable, any time) once every timeline
/// has finished token `j − 1`, runs for a duration in `[lb, ub]` on the timeline's clock, and
/// ends either by the controller (at any instant of the window) or by the environment (at an
/// instant of its choice, forced at `ub`). A global clock `T` is never reset. Returns the model
/// and the optimal worst-case makespan: per phase, the longest of the controllable tokens'
/// `lb` and the uncontrollable tokens' `ub`.
pub fn plan_game(automata: usize, tokens: usize, seed: u64) -> (String, i64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut src = String::new();
    let idx: Vec<String> = (0..automata).map(|k| format!("i{k}")).collect();
    src.push_str(&format!("int[0,{tokens}] {};\n", idx.join(", ")));
    let clocks: Vec<String> = (0..automata).map(|k| format!("c{k}")).collect();
    src.push_str(&format!("clock T, {};\n", clocks.join(", ")));
    let mut phase_worst = vec![0i64; tokens];
    for k in 0..automata {
        let mut states = Vec::new();
        let mut edges = Vec::new();
        for (j, worst) in phase_worst.iter_mut().enumerate() {
            let lb = rng.gen_range(1..=5i64);
            let ub = lb + rng.gen_range(0..=5i64);
            let controllable = rng.gen_bool(0.5);
            *worst = (*worst).max(if controllable { lb } else { ub });
            states.push(format!("idle{j}"));
            states.push(format!("run{j} {{ c{k} <= {ub} }}"));
            let ready: Vec<String> = idx.iter().map(|v| format!("{v} >= {j}")).collect();
            edges.push(format!(
                "idle{j} -> run{j} {{ guard {}; assign c{k} = 0; }}",
                ready.join(" && ")
            ));
            let next = if j + 1 == tokens {
                "end".to_string()
            } else {
                format!("idle{}", j + 1)
            };
            let arrow = if controllable { "->" } else { "-u->" };
            edges.push(format!(
                "run{j} {arrow} {next} {{ guard c{k} >= {lb}; assign i{k} = {}; }}",
                j + 1
            ));
        }
        states.push("end".to_string());
        src.push_str(&format!(
            "process A{k}() {{ state {}; init idle0; trans {}; }}\n",
            states.join(", "),
            edges.join(", ")
        ));
    }
    let procs: Vec<String> = (0..automata).map(|k| format!("A{k}")).collect();
    src.push_str(&format!("system {};\n", procs.join(", ")));
    (src, phase_worst.iter().sum())
}

/// The plan game's goal: every timeline at its end.
pub fn plan_goal(automata: usize) -> String {
    (0..automata)
        .map(|k| format!("A{k}.end"))
        .collect::<Vec<_>>()
        .join(" && ")
}
