//! Plan execution validation by game: encoding a rover plan as a timed game (`keen::encode`,
//! standard semantics) and solving its control query (`tga::game::solve`). Goal (issue 7):
//! encoding ≤ 1 ms, game verdict + strategy ≤ 1 s on the hardest DC instance (p5-w4-f10).
//!
//! `cargo bench --bench vv`

#[path = "../tests/support/mod.rs"]
mod support;

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use keen::encode::{GameNet, Semantics};
use keen::vv::solve_model;
use support::rover_plan;
use tga::game::SolveOptions;

fn encode_and_solve(c: &mut Criterion) {
    let mut enc = c.benchmark_group("vv/encode");
    let plan_opts = planner::search::Options {
        time_limit: Some(Duration::from_secs(60)),
        ..Default::default()
    };
    let plans: Vec<_> = ["p1-w1-f0", "p1-w1-f10", "p2-w2-f10", "p5-w4-f10"]
        .iter()
        .filter_map(|n| match rover_plan(n, &plan_opts) {
            Ok(r) => Some((n.to_string(), (r.plan, r.domain))),
            Err(e) => {
                eprintln!("{n}: {e}, skipped");
                None
            }
        })
        .collect();
    for (name, (plan, domain)) in &plans {
        enc.bench_with_input(
            BenchmarkId::from_parameter(name),
            &(plan, domain),
            |b, (p, d)| {
                b.iter(|| {
                    GameNet::from_plan(p, d, Semantics::Standard)
                        .and_then(|g| g.to_model())
                        .unwrap()
                })
            },
        );
    }
    enc.finish();
    let mut game = c.benchmark_group("vv/game");
    game.sample_size(10);
    let opts = SolveOptions {
        max_states: 200_000,
        timeout: Some(Duration::from_secs(60)),
    };
    for (name, (plan, domain)) in &plans {
        let model = GameNet::from_plan(plan, domain, Semantics::Standard)
            .and_then(|g| g.to_model())
            .unwrap();
        let verdict = solve_model(&model, &opts).unwrap();
        eprintln!("{name}: {:?}, {:?}", verdict, model.size);
        if verdict == tga::game::Verdict::Unknown {
            eprintln!("{name}: undecided within the budget, not timed");
            continue;
        }
        game.bench_with_input(BenchmarkId::from_parameter(name), &model, |b, m| {
            b.iter(|| solve_model(m, &opts).unwrap())
        });
    }
    game.finish();
}

criterion_group!(benches, encode_and_solve);
criterion_main!(benches);
