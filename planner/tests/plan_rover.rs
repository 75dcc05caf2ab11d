//! The planner on the rover family (problems/rover): every returned plan is validated.

mod common;

use std::path::Path;

use planner::search::{plan, Options, Outcome};
use planner::validate::validate;

fn run(dir: &Path) -> Outcome {
    run_with(
        dir,
        &Options {
            time_limit: Some(std::time::Duration::from_secs(20)),
            ..Options::default()
        },
    )
}

fn run_with(dir: &Path, opts: &Options) -> Outcome {
    let d = std::fs::read_to_string(dir.join("rover.ddl")).unwrap();
    let p = std::fs::read_to_string(dir.join("rover.pdl")).unwrap();
    let (domain, problem) =
        domain_lang::lower::load(&d, Some(&p)).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let problem = problem.expect("problem");
    let out = plan(&domain, &problem, opts).unwrap();
    if let Outcome::Found { plan, .. } = &out {
        let report = validate(&domain, &problem, plan);
        assert!(report.is_valid(), "{}:\n{report}\n{plan}", dir.display());
        // JSON round trip of a real plan.
        assert_eq!(
            &planner::plan::Plan::from_json(&plan.to_json()).unwrap(),
            plan.as_ref()
        );
    }
    out
}

/// The oracle of problems/rover/README.md: with F = 20 s of tolerance, from 3 pictures on, the
/// worst-case chain of activities (2 + 120·N s) exceeds the horizon (150 + 100·(N − 1) s).
fn predicted_feasible(n: u32, f: u32) -> bool {
    n <= 2 || f < 20
}

/// Every instance predicted feasible (48 of 60) gets a validated DC plan.
#[test]
fn rover_instances_get_validated_dc_plans() {
    let mut names = Vec::new();
    for n in 1..=5 {
        for w in 1..=4 {
            for f in [0, 10, 20] {
                if predicted_feasible(n, f) {
                    names.push(format!("p{n}-w{w}-f{f}"));
                }
            }
        }
    }
    assert_eq!(names.len(), 48);
    for name in names {
        let dir = common::workspace_root().join("problems/rover").join(&name);
        match run(&dir) {
            Outcome::Found { dc, .. } => assert!(dc, "{name}"),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// Every instance predicted infeasible (3–5 pictures with 20 s of tolerance, 12 of 60) is
/// proved so: the search space is exhausted (1–3 thousand nodes each), never cut by a limit,
/// and never answered with a plan.
#[test]
fn rover_instances_with_20s_tolerance_from_3_pictures_are_proved_infeasible() {
    for n in 3..=5 {
        for w in 1..=4 {
            let name = format!("p{n}-w{w}-f20");
            assert!(!predicted_feasible(n, 20));
            let dir = common::workspace_root().join("problems/rover").join(&name);
            let opts = Options {
                time_limit: Some(std::time::Duration::from_secs(120)),
                node_limit: Some(50_000),
                ..Options::default()
            };
            match run_with(&dir, &opts) {
                Outcome::Exhausted {
                    non_dc_candidate, ..
                } => assert!(!non_dc_candidate, "{name}: pruned before any candidate"),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}

/// Any seed shuffles the order of equally ranked branches, never the answer: the same seed
/// gives the same plan, and exhaustion proofs hold under other orders.
#[test]
fn seeds_change_the_order_not_the_answer() {
    let root = common::workspace_root().join("problems/rover");
    for seed in [1, 7] {
        let opts = Options {
            seed,
            time_limit: Some(std::time::Duration::from_secs(120)),
            node_limit: Some(200_000),
            ..Options::default()
        };
        let a = run_with(&root.join("p3-w2-f10"), &opts);
        let b = run_with(&root.join("p3-w2-f10"), &opts);
        match (a, b) {
            (Outcome::Found { plan: pa, .. }, Outcome::Found { plan: pb, .. }) => {
                assert_eq!(pa.to_json(), pb.to_json(), "seed {seed}")
            }
            other => panic!("seed {seed}: {other:?}"),
        }
        match run_with(&root.join("p4-w2-f20"), &opts) {
            Outcome::Exhausted { .. } => {}
            other => panic!("seed {seed}: {other:?}"),
        }
    }
}
