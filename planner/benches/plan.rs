//! Planning time over the rover family (problems/rover, 60 instances), the bundled instances of
//! its resource variant (problems/rover-resources) and the arms problems (problems/resources).
//!
//! A first pass plans every instance once with a 2 s limit and prints a table (outcome,
//! milliseconds, nodes, backtracks, DC checks); then criterion times each instance that the
//! first pass solved or proved infeasible within 100 ms. `KEEN_SURVEY_LIMIT=S` changes the
//! first pass's limit (seconds), `KEEN_SURVEY_FILTER=p3-w1` keeps the instances whose name
//! contains it.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use domain_lang::model::{Domain, Problem};
use planner::search::{plan, Options, Outcome};

fn load(name: String, ddl: PathBuf, pdl: PathBuf) -> (String, Domain, Problem) {
    let d = std::fs::read_to_string(&ddl).unwrap();
    let p = std::fs::read_to_string(&pdl).unwrap();
    let (domain, problem) = domain_lang::lower::load(&d, Some(&p)).unwrap();
    (name, domain, problem.unwrap())
}

/// The rover family (`p…`), its resource variant's bundled instances (`res-p…`) and the arms
/// problems of `problems/resources` (`arms…`).
fn instances() -> Vec<(String, Domain, Problem)> {
    let problems = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../problems");
    let mut out = Vec::new();
    for (folder, prefix) in [("rover", ""), ("rover-resources", "res-")] {
        let mut dirs: Vec<PathBuf> = std::fs::read_dir(problems.join(folder))
            .expect("a problems folder")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join("rover.ddl").exists())
            .collect();
        dirs.sort();
        out.extend(dirs.into_iter().map(|dir| {
            let name = format!("{prefix}{}", dir.file_name().unwrap().to_string_lossy());
            load(name, dir.join("rover.ddl"), dir.join("rover.pdl"))
        }));
    }
    let arms = problems.join("resources");
    for p in ["arms", "arms-overlap", "arms-dark"] {
        out.push(load(
            p.to_string(),
            arms.join("arms.ddl"),
            arms.join(format!("{p}.pdl")),
        ));
    }
    out
}

fn bench(c: &mut Criterion) {
    // KEEN_SURVEY_FILTER: only instances whose name contains it; KEEN_SURVEY_LIMIT: seconds.
    let filter = std::env::var("KEEN_SURVEY_FILTER").unwrap_or_default();
    let all: Vec<_> = instances()
        .into_iter()
        .filter(|(n, _, _)| n.contains(&filter))
        .collect();
    let limit = std::env::var("KEEN_SURVEY_LIMIT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2.0);
    let survey = Options {
        time_limit: Some(Duration::from_secs_f64(limit)),
        ..Options::default()
    };
    let mut quick = Vec::new();
    let mut total = 0.0;
    println!(
        "{:<12} {:<10} {:>10} {:>9} {:>11} {:>4}",
        "instance", "outcome", "ms", "nodes", "backtracks", "dc"
    );
    for (name, d, p) in &all {
        let t = Instant::now();
        let out = plan(d, p, &survey).unwrap();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        total += ms;
        let (what, s) = match &out {
            Outcome::Found { stats, .. } => ("plan", stats),
            Outcome::Exhausted { stats, .. } => ("no-dc-plan", stats),
            Outcome::Limit { stats, .. } => ("LIMIT", stats),
        };
        println!(
            "{name:<12} {what:<10} {ms:>10.1} {:>9} {:>11} {:>4}",
            s.nodes, s.backtracks, s.dc_checks
        );
        if !matches!(out, Outcome::Limit { .. }) && ms <= 100.0 {
            quick.push(name.clone());
        }
    }
    println!(
        "all {} instances: {total:.0} ms; {} answered within 100 ms",
        all.len(),
        quick.len()
    );
    let mut g = c.benchmark_group("rover");
    g.sample_size(10)
        .measurement_time(Duration::from_millis(500))
        .warm_up_time(Duration::from_millis(100));
    for (name, d, p) in all.iter().filter(|(n, _, _)| quick.contains(n)) {
        g.bench_function(name.as_str(), |b| {
            b.iter(|| plan(d, p, &Options::default()).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
