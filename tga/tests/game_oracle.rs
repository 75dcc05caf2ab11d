//! Differential test of the symbolic solver against an independent discrete-time solver, on
//! small random closed games.
//!
//! The oracle explores integer clock valuations only (capped above the largest constant,
//! beyond which valuations are indistinguishable) and computes the controller's attractor:
//! a state wins if it is a goal, or satisfies φ, every uncontrollable move enabled there leads
//! to a winning state (the environment's precedence), and the controller can move into a
//! winning state — by a controllable edge, by letting half a time unit pass, or, where time
//! cannot pass and no controllable edge is enabled, by letting the environment's forced move
//! happen (at least one enabled).
//!
//! Why the comparison is valid: the oracle games have *one clock*, non-strict integer
//! constraints, resets to 0 and location-only objectives, and the oracle counts time in half
//! units. With one clock the regions are the integers `c` and the open intervals `(c, c+1)`
//! (and "above the largest constant"); the half-unit grid has exactly one point per region
//! (`c` and `c + 1/2`) and its half-unit delay is the region successor. Region equivalence is
//! a time-abstract bisimulation that respects guards, invariants and objectives, so the
//! dense-time game and the grid game have the same winner: a controller that commits to wait
//! into some region and move there is interrupted by the environment at any region on the way
//! in both, and at the region itself (precedence). Integer-only time would *not* be a sound
//! oracle for games with two clocks: a controller may win only by resetting a clock at a
//! fractional instant (found by this very test at seed 2450 with integer time), which is why
//! the oracle is restricted to one clock. Games with two clocks are checked by replaying the
//! strategies instead (`two_clock_strategies_win_every_replay`).
//!
//! The solver's [`Exploration`] choices (hull or exact zone covers, `Extra⁺_LU` or `Extra_M`)
//! change which valuations are explored, never the verdict: every combination is compared with
//! the oracle on one clock, and with each other on two clocks and on plan-shaped games
//! (`explorations_agree`).

#[path = "game_support/mod.rs"]
mod game_support;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use tga::game::{
    check_all_plays, play, solve, solve_with, Cover, Exploration, Extrapolation, RandomEnvironment,
    SolveOptions, Verdict,
};
use tga::model::{ClockConstraint, DiscreteState, Network};

struct Gen {
    src: String,
}

/// A random closed game: one or two processes, one or two clocks, constants ≤ 3.
fn random_game(seed: u64, two_clocks: bool) -> Gen {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let clocks = if two_clocks { 2 } else { 1 };
    let names = ["x", "y"];
    let procs = r.gen_range(1..=2);
    let mut src = format!("clock {};\n", names[..clocks].join(", "));
    for p in 0..procs {
        let nloc = r.gen_range(2..=4);
        let mut locs = Vec::new();
        for l in 0..nloc {
            let name = if p == 0 && l == nloc - 1 {
                "goal".to_string()
            } else if p == 0 && l == nloc - 2 && nloc > 2 {
                "bad".to_string()
            } else {
                format!("l{l}")
            };
            let inv = if r.gen_bool(0.5) {
                format!(
                    " {{ {} <= {} }}",
                    names[r.gen_range(0..clocks)],
                    r.gen_range(0..=3)
                )
            } else {
                String::new()
            };
            locs.push((name, inv));
        }
        let mut edges = Vec::new();
        for _ in 0..r.gen_range(2..=5) {
            let s = r.gen_range(0..nloc);
            let t = r.gen_range(0..nloc);
            let mut guard = Vec::new();
            for c in &names[..clocks] {
                if r.gen_bool(0.4) {
                    guard.push(format!("{c} >= {}", r.gen_range(0..=3)));
                }
                if r.gen_bool(0.3) {
                    guard.push(format!("{c} <= {}", r.gen_range(0..=3)));
                }
            }
            let resets: Vec<String> = names[..clocks]
                .iter()
                .filter(|_| r.gen_bool(0.3))
                .map(|c| format!("{c} := 0"))
                .collect();
            let arrow = if r.gen_bool(0.5) { "->" } else { "-u->" };
            let mut body = String::new();
            if !guard.is_empty() {
                body.push_str(&format!(" guard {};", guard.join(" && ")));
            }
            if !resets.is_empty() {
                body.push_str(&format!(" assign {};", resets.join(", ")));
            }
            edges.push(format!("{} {arrow} {} {{{body} }}", locs[s].0, locs[t].0));
        }
        let states: Vec<String> = locs.iter().map(|(n, i)| format!("{n}{i}")).collect();
        src.push_str(&format!(
            "process P{p}() {{ state {}; init {}; trans {}; }}\n",
            states.join(", "),
            locs[0].0,
            edges.join(", ")
        ));
    }
    let sys: Vec<String> = (0..procs).map(|p| format!("P{p}")).collect();
    src.push_str(&format!("system {};\n", sys.join(", ")));
    Gen { src }
}

/// `v` in half units.
fn holds(c: &ClockConstraint, v: &[i64]) -> bool {
    let d = v[c.i.index()] - v[c.j.index()];
    if c.strict {
        d < 2 * c.bound
    } else {
        d <= 2 * c.bound
    }
}

/// The half-unit-time attractor; `keep`/`goal` decide φ / ψ on discrete states.
fn oracle(
    net: &Network,
    keep: &dyn Fn(&DiscreteState) -> bool,
    goal: &dyn Fn(&DiscreteState) -> bool,
) -> bool {
    let cap = 7; // constants are ≤ 3: 3 + 1/2 in half units
    type S = (DiscreteState, Vec<i64>);
    let mut index: HashMap<S, usize> = HashMap::new();
    let mut states: Vec<S> = Vec::new();
    // Per state: goal, keep, controller successors, environment successors, may delay, successor by delay.
    let mut succ_c: Vec<Vec<usize>> = Vec::new();
    let mut succ_u: Vec<Vec<usize>> = Vec::new();
    let mut delay: Vec<Option<usize>> = Vec::new();
    let s0 = (net.initial_state(), vec![0i64; net.dim()]);
    let inv_ok = |s: &DiscreteState, v: &[i64]| {
        let mut cs = Vec::new();
        net.invariant_clocks(s, &mut cs).unwrap();
        net.invariant_holds(s).unwrap() && cs.iter().all(|c| holds(c, v))
    };
    let mut stack = vec![s0.clone()];
    index.insert(s0.clone(), 0);
    states.push(s0);
    let mut k = 0;
    let mut intern = |st: S, states: &mut Vec<S>, stack: &mut Vec<S>| -> usize {
        if let Some(&i) = index.get(&st) {
            return i;
        }
        let i = states.len();
        index.insert(st.clone(), i);
        states.push(st.clone());
        stack.push(st);
        i
    };
    while k < states.len() {
        let (s, v) = states[k].clone();
        let mut ts = Vec::new();
        net.transitions(&s, &mut ts).unwrap();
        let (mut c, mut u) = (Vec::new(), Vec::new());
        for t in &ts {
            let mut g = Vec::new();
            net.guard_clocks(&s, t, &mut g).unwrap();
            if !g.iter().all(|x| holds(x, &v)) {
                continue;
            }
            let (n, assigns) = net.fire(&s, t).unwrap();
            let mut w = v.clone();
            for a in &assigns {
                w[a.clock.index()] = 2 * a.value;
            }
            if !inv_ok(&n, &w) {
                continue;
            }
            let j = intern((n, w), &mut states, &mut stack);
            if net.is_controllable(t) {
                c.push(j)
            } else {
                u.push(j)
            }
        }
        let mut w: Vec<i64> = v.iter().map(|&x| (x + 1).min(cap)).collect();
        w[0] = 0;
        let d = if net.can_delay(&s, &ts) && inv_ok(&s, &w) && w != v {
            Some(intern((s.clone(), w), &mut states, &mut stack))
        } else if net.can_delay(&s, &ts) && w == v {
            Some(k) // capped: delaying stays in the same state
        } else {
            None
        };
        succ_c.push(c);
        succ_u.push(u);
        delay.push(d);
        k += 1;
    }
    let n = states.len();
    let mut win = vec![false; n];
    loop {
        let mut changed = false;
        for i in 0..n {
            if win[i] {
                continue;
            }
            let s = &states[i].0;
            let w = goal(s)
                || (keep(s)
                    && succ_u[i].iter().all(|&j| win[j])
                    && (succ_c[i].iter().any(|&j| win[j])
                        || delay[i].is_some_and(|j| j != i && win[j])
                        || (delay[i].is_none() && succ_c[i].is_empty() && !succ_u[i].is_empty())));
            if w {
                win[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    win[0]
}

fn at(net: &Network, s: &DiscreteState, loc: &str) -> bool {
    let p = &net.processes[0];
    p.locations[s.locs[0].index()].name == loc
}

/// Every exploration, the default first.
const EXPLORATIONS: [Exploration; 4] = [
    Exploration {
        cover: Cover::Hull,
        extrapolation: Extrapolation::Lu,
    },
    Exploration {
        cover: Cover::Hull,
        extrapolation: Extrapolation::MaxBounds,
    },
    Exploration {
        cover: Cover::Zones,
        extrapolation: Extrapolation::Lu,
    },
    Exploration {
        cover: Cover::Zones,
        extrapolation: Extrapolation::MaxBounds,
    },
];

/// Two clocks (reachability, until, safety) and plan-shaped games: every exploration gives the
/// same verdict, and every strategy survives the adversarial replay.
#[test]
fn explorations_agree() {
    let mut counts = [0usize; 2];
    let check = |src: &str, query: &str, what: &str, counts: &mut [usize; 2]| {
        let net = Network::compile(&tga::xta::parse(src, "random.xta").unwrap()).unwrap();
        let q = tga::query::parse_query(query, "q").unwrap();
        let verdicts: Vec<Verdict> = EXPLORATIONS
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let game = solve_with(&net, &q, &SolveOptions::default(), *e).unwrap();
                // Safety plays never end: replay those of the default exploration only, shorter.
                let (depth, states) = if !query.contains("A[]") {
                    (30, 3000)
                } else if k == 0 {
                    (12, 300)
                } else {
                    (0, 0)
                };
                if let Some(s) = game.strategy().filter(|_| depth > 0) {
                    if let Err(lost) = check_all_plays(&game, &s, depth, states).unwrap() {
                        panic!("{what} {e:?}: strategy lost: {lost:?}\n{src}");
                    }
                }
                game.verdict()
            })
            .collect();
        assert!(
            verdicts
                .iter()
                .all(|v| *v == verdicts[0] && *v != Verdict::Unknown),
            "{what}, {query}: {verdicts:?}\n{src}"
        );
        counts[usize::from(verdicts[0] == Verdict::Winning)] += 1;
    };
    for seed in 0..400 {
        let g = random_game(seed, true);
        for query in [
            "control: A<> P0.goal",
            "control: A[ !P0.bad U P0.goal ]",
            "control: A[] !P0.bad",
        ] {
            if query.contains("bad") && !g.src.contains("bad") {
                continue;
            }
            check(&g.src, query, &format!("seed {seed}"), &mut counts);
        }
    }
    for seed in 0..6 {
        let (src, opt) = game_support::plan_game(3, 2, seed);
        let goal = game_support::plan_goal(3);
        for bound in [opt - 1, opt] {
            let query = format!("control: A<> {goal} && T <= {bound}");
            check(&src, &query, &format!("plan seed {seed}"), &mut counts);
        }
    }
    assert!(counts[0] > 50 && counts[1] > 50, "{counts:?}");
}

#[test]
fn symbolic_solver_agrees_with_discrete_oracle() {
    let mut counts = [0usize; 2];
    for seed in 0..1500 {
        let g = random_game(seed, false);
        let net = Network::compile(&tga::xta::parse(&g.src, "random.xta").unwrap()).unwrap();
        let has_bad = net.processes[0].locations.iter().any(|l| l.name == "bad");
        for (query, keep) in [
            ("control: A<> P0.goal", false),
            ("control: A[ !P0.bad U P0.goal ]", true),
        ] {
            if keep && !has_bad {
                continue;
            }
            let q = tga::query::parse_query(query, "q").unwrap();
            let game = solve(&net, &q, &SolveOptions::default()).unwrap();
            let expected = oracle(&net, &|s| !keep || !at(&net, s, "bad"), &|s| {
                at(&net, s, "goal")
            });
            for e in &EXPLORATIONS[1..] {
                let other = solve_with(&net, &q, &SolveOptions::default(), *e).unwrap();
                let got = other.verdict() == Verdict::Winning;
                assert_eq!(got, expected, "seed {seed}, {query}, {e:?}:\n{}", g.src);
            }
            let got = game.verdict() == Verdict::Winning;
            assert_eq!(got, expected, "seed {seed}, {query}:\n{}", g.src);
            counts[usize::from(got)] += 1;
            if got {
                let s = game.strategy().unwrap();
                if let Err(lost) = check_all_plays(&game, &s, 30, 3000).unwrap() {
                    panic!(
                        "seed {seed}: strategy lost: {lost:?}\n{}\n{}",
                        g.src,
                        s.to_text()
                    );
                }
                for run in 0..20 {
                    let out = play(
                        &game,
                        &s,
                        &mut RandomEnvironment::new(seed * 100 + run, 0.4),
                        60,
                    )
                    .unwrap();
                    assert!(out.won, "seed {seed} run {run}: {out:?}\n{}", g.src);
                }
            }
        }
    }
    // Both outcomes occur often enough for the comparison to mean something.
    assert!(counts[0] > 50 && counts[1] > 50, "{counts:?}");
}

/// Two clocks: no oracle, but every winning strategy survives the adversarial replay and
/// random environments, and every losing verdict comes with a counter-strategy that beats
/// random controllers.
#[test]
fn two_clock_strategies_win_every_replay() {
    let mut counts = [0usize; 2];
    for seed in 0..600 {
        let g = random_game(seed, true);
        let net = Network::compile(&tga::xta::parse(&g.src, "random.xta").unwrap()).unwrap();
        let q = tga::query::parse_query("control: A<> P0.goal", "q").unwrap();
        let game = solve(&net, &q, &SolveOptions::default()).unwrap();
        let won = game.verdict() == Verdict::Winning;
        counts[usize::from(won)] += 1;
        if won {
            let s = game.strategy().unwrap();
            if let Err(lost) = check_all_plays(&game, &s, 30, 3000).unwrap() {
                panic!(
                    "seed {seed}: strategy lost: {lost:?}\n{}\n{}",
                    g.src,
                    s.to_text()
                );
            }
        } else {
            for run in 0..10 {
                let out = tga::game::play_counter(&game, seed * 100 + run, 60).unwrap();
                assert!(
                    !out.won,
                    "seed {seed} run {run}: the controller beat the counter-strategy: {out:?}\n{}",
                    g.src
                );
            }
        }
    }
    assert!(counts[0] > 50 && counts[1] > 50, "{counts:?}");
}
