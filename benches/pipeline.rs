//! Every stage of the pipeline, one by one, on three representative rover instances (the
//! smallest, a middle one, a long flexible one), plus the whole pipeline and the sweep's
//! report writing. Game solves run under a fixed state budget, as in `keen sweep`, so a bench
//! measures the same work every iteration. Run: `cargo bench --bench pipeline`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use domain_lang::source::SourceFile;
use keen::encode::GameNet;
use keen::exec::{simulate, Controller, Nature};
use keen::pipeline::Pipeline;
use keen::planner::plan::Plan;
use keen::planner::search;
use keen::planner::temporal::{check_with, Algorithm, Semantics};
use keen::rover::{generate, RoverParams};
use keen::sweep::{pipeline_options, Grid, SweepOptions};
use keen::tga::game::{solve, solve_time_optimal, SolveOptions, Verdict};

const INSTANCES: [RoverParams; 3] = [
    RoverParams {
        pictures: 1,
        windows: 1,
        flex: 0,
    },
    RoverParams {
        pictures: 2,
        windows: 2,
        flex: 10,
    },
    RoverParams {
        pictures: 4,
        windows: 3,
        flex: 10,
    },
];

/// State budget of one game solve in these benches.
const STATES: usize = 5_000;

struct Prepared {
    name: String,
    domain_text: String,
    problem_text: String,
    domain: domain_lang::model::Domain,
    problem: domain_lang::model::Problem,
    plan: Plan,
}

fn prepare(p: RoverParams) -> Option<Prepared> {
    let inst = generate(p).ok()?;
    let a = domain_lang::lower::analyze(&inst.domain_text, Some(&inst.problem_text));
    let (domain, problem) = (a.domain?, a.problem?);
    let plan = match search::plan(&domain, &problem, &search::Options::default()).ok()? {
        search::Outcome::Found { plan, .. } => *plan,
        _ => {
            eprintln!("{}: no DC plan, skipped", inst.name);
            return None;
        }
    };
    Some(Prepared {
        name: inst.name,
        domain_text: inst.domain_text,
        problem_text: inst.problem_text,
        domain,
        problem,
        plan,
    })
}

fn stages(c: &mut Criterion) {
    let solve_opts = SolveOptions {
        max_states: STATES,
        timeout: None,
    };
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10).measurement_time(Duration::from_secs(2));
    for p in INSTANCES {
        g.bench_with_input(BenchmarkId::new("generate", p.name()), &p, |b, p| {
            b.iter(|| generate(*p).unwrap())
        });
        let Some(x) = prepare(p) else { continue };
        let name = &x.name;
        g.bench_function(BenchmarkId::new("parse_check", name), |b| {
            b.iter(|| domain_lang::lower::analyze(&x.domain_text, Some(&x.problem_text)))
        });
        g.bench_function(BenchmarkId::new("plan", name), |b| {
            b.iter(|| search::plan(&x.domain, &x.problem, &search::Options::default()).unwrap())
        });
        g.bench_function(BenchmarkId::new("verify", name), |b| {
            b.iter(|| keen::planner::validate::validate(&x.domain, &x.problem, &x.plan))
        });
        let stnu = x.plan.to_stnu().unwrap().expect("bounded");
        g.bench_function(BenchmarkId::new("dc_native", name), |b| {
            b.iter(|| check_with(&stnu, Algorithm::Rul, Semantics::Standard).unwrap())
        });
        g.bench_function(BenchmarkId::new("encode", name), |b| {
            b.iter(|| {
                GameNet::from_plan(&x.plan, &x.domain, Semantics::Standard)
                    .unwrap()
                    .to_model()
                    .unwrap()
            })
        });
        let model = GameNet::from_plan(&x.plan, &x.domain, Semantics::Standard)
            .unwrap()
            .to_model()
            .unwrap();
        let sys = keen::tga::xta::parse(&model.xta, "model.xta").unwrap();
        let net = keen::tga::model::Network::compile(&sys).unwrap();
        let q = keen::tga::query::parse_query(&model.query, "model.q").unwrap();
        g.bench_function(
            BenchmarkId::new(format!("dc_game_{STATES}_states"), name),
            |b| b.iter(|| solve(&net, &q, &solve_opts).unwrap().verdict()),
        );
        if solve(&net, &q, &solve_opts).unwrap().verdict() == Verdict::Winning {
            g.bench_function(BenchmarkId::new("optimal", name), |b| {
                b.iter(|| solve_time_optimal(&net, &q, &solve_opts).unwrap())
            });
        } else {
            eprintln!("{name}: game undecided within {STATES} states, no optimal bench");
        }
        g.bench_function(BenchmarkId::new("controller", name), |b| {
            b.iter(|| Controller::from_plan(x.plan.clone()).unwrap())
        });
        let ctl = Controller::from_plan(x.plan.clone()).unwrap();
        g.bench_function(BenchmarkId::new("simulate_20_runs", name), |b| {
            b.iter(|| simulate(&ctl, Nature::Random, 20, 1))
        });
        let opts = SweepOptions {
            max_states: STATES,
            game_timeout: Duration::from_secs(60),
            ..SweepOptions::default()
        };
        let pipeline = Pipeline::new(pipeline_options(&opts));
        let (d, pr) = (
            SourceFile::new("rover.ddl", x.domain_text.clone()),
            SourceFile::new("rover.pdl", x.problem_text.clone()),
        );
        g.bench_function(BenchmarkId::new("whole_pipeline", name), |b| {
            b.iter(|| pipeline.run_sources(&d, &pr))
        });
    }
    g.finish();
}

/// Writing the sweep's files (CSV, Markdown, five charts, the HTML report with a Gantt and
/// a trace view per instance) for a 4-instance sweep.
fn report(c: &mut Criterion) {
    let opts = SweepOptions {
        grid: Grid {
            pictures: vec![1, 2],
            windows: vec![1, 2],
            flex: vec![10],
        },
        max_states: 1_000,
        game_timeout: Duration::from_secs(60),
        ..SweepOptions::default()
    };
    let result = keen::sweep::sweep(&opts).unwrap();
    let dir = std::env::temp_dir().join(format!("keen-bench-sweep-{}", std::process::id()));
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("write_4_instances", |b| {
        b.iter(|| result.write(&dir).unwrap())
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, stages, report);
criterion_main!(benches);
