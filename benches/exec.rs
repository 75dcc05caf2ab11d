//! One simulated run of the plan controller (executive + nature + independent check): the
//! STNU dispatcher on rover instances, and the TGA-strategy controller next to the
//! dispatcher on a small drill/radio plan whose game solves. Goal (issue 8): ≤ 1 ms per run.
//!
//! `cargo bench --bench exec`

#[path = "../tests/support/mod.rs"]
mod support;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use keen::exec::{drill_radio_plan, rover_instance, run_once, Controller, Nature};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use support::GAME_CLASSES;

fn one_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("exec/one_run");
    for p in GAME_CLASSES {
        let Ok((domain, plan)) = rover_instance(p) else {
            eprintln!("no DC plan for {p:?}: skipped");
            continue;
        };
        let name = format!("p{}-w{}-f{}", p.pictures, p.windows, p.flex);
        match Controller::from_strategy(plan.clone(), &domain, &Default::default()) {
            Ok(s) => bench_natures(&mut g, &s, "strategy/", &name),
            Err(e) => eprintln!("{name}: no strategy controller ({e}): skipped"),
        }
        let ctl = Controller::from_plan(plan).expect("DC plan");
        bench_natures(&mut g, &ctl, "", &name);
    }
    let (domain, plan) = drill_radio_plan((1, 3), 3, false).expect("drill/radio plan");
    let dispatcher = Controller::from_plan(plan.clone()).expect("DC plan");
    let strategy =
        Controller::from_strategy(plan, &domain, &Default::default()).expect("winning game");
    bench_natures(&mut g, &dispatcher, "dispatcher/", "drill-radio-3");
    bench_natures(&mut g, &strategy, "strategy/", "drill-radio-3");
    g.finish();
}

fn bench_natures(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    ctl: &Controller,
    kind: &str,
    name: &str,
) {
    for nature in [Nature::Random, Nature::Adversarial] {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut run = 0usize;
        g.bench_with_input(
            BenchmarkId::new(format!("{kind}{nature:?}"), name),
            ctl,
            |b, ctl| {
                b.iter(|| {
                    run += 1;
                    run_once(ctl, nature, run, &mut rng)
                })
            },
        );
    }
}

criterion_group!(benches, one_run);
criterion_main!(benches);
