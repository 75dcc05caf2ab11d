//! Timed games: the production cell scaled by plates, and plan-shaped games (timelines of
//! tokens with controllable and uncontrollable ends, a barrier between phases, a global clock),
//! solved with their strategy, and time-optimally. Models come from `tests/game_support`
//! (seeded). Sizes are chosen so that each run finishes in seconds; the table in the
//! helper's report records how states, federation sizes and time grow beyond them.
//!
//! `game/rover` solves games exported by `keen export` from rover plans (`benches/data`,
//! UPPAAL `.xta` + `.q`): 9 to 14 clocks, 5 plan lanes with their state variables and the
//! observer, no invariants on the plan lanes (the controller may start a token at any time).

#[path = "../tests/game_support/mod.rs"]
mod game_support;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use game_support::{plan_game, plan_goal, production_cell, PRODUCTION_CELL_QUERY};
use tga::game::{solve, solve_time_optimal, SolveOptions, Verdict};
use tga::model::Network;

fn net(src: &str) -> Network {
    Network::compile(&tga::xta::parse(src, "bench.xta").expect("parses")).expect("compiles")
}

fn production_cell_bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("game/production_cell");
    g.sample_size(10);
    for plates in [2u32, 4, 8, 16] {
        let n = net(&production_cell(plates, 3));
        let q = tga::query::parse_query(PRODUCTION_CELL_QUERY, "q").unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(plates), &plates, |b, _| {
            b.iter(|| {
                let game = solve(&n, &q, &SolveOptions::default()).unwrap();
                assert_eq!(game.verdict(), Verdict::Winning);
                game.strategy().unwrap().len()
            })
        });
    }
    g.finish();
}

/// (automata, tokens per automaton) of the plan-shaped games.
const PLAN_SIZES: [(usize, usize); 6] = [(2, 10), (3, 3), (3, 6), (5, 1), (5, 2), (5, 5)];

fn plan_bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("game/plan");
    g.sample_size(10);
    for (a, t) in PLAN_SIZES {
        let (src, opt) = plan_game(a, t, 1);
        let n = net(&src);
        let q =
            tga::query::parse_query(&format!("control: A<> {} && T <= {opt}", plan_goal(a)), "q")
                .unwrap();
        g.bench_with_input(
            BenchmarkId::new("strategy", format!("{a}x{t}")),
            &(a, t),
            |b, _| {
                b.iter(|| {
                    let game = solve(&n, &q, &SolveOptions::default()).unwrap();
                    assert_eq!(game.verdict(), Verdict::Winning);
                    game.strategy().unwrap().len()
                })
            },
        );
    }
    for (a, t) in [(2usize, 5usize), (3, 3), (5, 1)] {
        let (src, opt) = plan_game(a, t, 1);
        let n = net(&src);
        let q = tga::query::parse_query(&format!("control_t*: A<> {}", plan_goal(a)), "q").unwrap();
        g.bench_with_input(
            BenchmarkId::new("time_optimal", format!("{a}x{t}")),
            &(a, t),
            |b, _| {
                b.iter(|| {
                    let r = solve_time_optimal(&n, &q, &SolveOptions::default()).unwrap();
                    assert_eq!(r.optimal.map(|b| b.value), Some(opt));
                    r.games_solved
                })
            },
        );
    }
    g.finish();
}

/// The exported rover models of `benches/data`, by plan name.
const ROVER: [&str; 3] = ["p1-w1-f10", "p1-w2-f10", "p2-w1-f10"];

fn rover_bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("game/rover");
    g.sample_size(10);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/data");
    for name in ROVER {
        let src = std::fs::read_to_string(format!("{dir}/rover-{name}.xta")).expect("model");
        let q = std::fs::read_to_string(format!("{dir}/rover-{name}.q")).expect("query");
        let n = net(&src);
        let q = tga::query::parse_query(q.trim(), "q").unwrap();
        g.bench_with_input(BenchmarkId::new("strategy", name), &name, |b, _| {
            b.iter(|| {
                let game = solve(&n, &q, &SolveOptions::default()).unwrap();
                assert_eq!(game.verdict(), Verdict::Winning);
                game.strategy().unwrap().len()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, production_cell_bench, plan_bench, rover_bench);
criterion_main!(benches);
