//! Plan execution validation on the rover family: for each instance, the planner's plan (a DC
//! one, or with `allow_non_dc` the consistent non-DC candidate) is judged by the native STNU
//! checker and by the game of `keen::encode` in the standard semantics; they must agree.
//!
//! The game is given a budget ([`BUDGET_STATES`] stored symbolic states, [`BUDGET_SECS`]
//! seconds); an instance it cannot decide within it is listed as undecided, never counted as
//! an agreement. The default run checks a fast subset (release builds: CI runs
//! `cargo test --release`); the whole family is
//! `cargo test --release --test vv_rover -- --ignored --nocapture rover_family_table`.

use std::path::PathBuf;
use std::time::Duration;

use keen::vv::{validate_plan, PlanDc, Semantics};
use planner::search::{plan, Options, Outcome};
use tga::game::{SolveOptions, Verdict};

/// Game budget per instance: stored symbolic states.
const BUDGET_STATES: usize = 200_000;
/// Game budget per instance: seconds.
const BUDGET_SECS: u64 = 20;

fn rover_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems/rover")
}

/// Plans one instance and validates it; `None` when the planner finds no plan within limits.
fn run(name: &str, plan_secs: u64, optimal: bool) -> Option<(bool, PlanDc)> {
    let dir = rover_dir().join(name);
    let d = std::fs::read_to_string(dir.join("rover.ddl")).unwrap();
    let p = std::fs::read_to_string(dir.join("rover.pdl")).unwrap();
    let (domain, problem) = domain_lang::lower::load(&d, Some(&p)).unwrap();
    let problem = problem.unwrap();
    let opts = Options {
        time_limit: Some(Duration::from_secs(plan_secs)),
        allow_non_dc: true,
        ..Options::default()
    };
    let Outcome::Found { plan, dc, .. } = plan(&domain, &problem, &opts).unwrap() else {
        return None;
    };
    let solve = SolveOptions {
        max_states: BUDGET_STATES,
        timeout: Some(Duration::from_secs(BUDGET_SECS)),
    };
    let r = validate_plan(&plan, &domain, Semantics::Standard, optimal, &solve).unwrap();
    Some((dc, r))
}

fn check(name: &str) -> PlanDc {
    let (planner_dc, r) = run(name, 30, false).expect("the planner solves this instance");
    assert_ne!(
        r.game,
        Verdict::Unknown,
        "{name}: undecided within the budget"
    );
    assert!(r.agree(), "{name}: native {:?} game {:?}", r.native, r.game);
    assert_eq!(
        r.native,
        Some(planner_dc),
        "{name}: planner's own DC verdict"
    );
    r
}

/// The one-picture, one-window instances: native and game verdicts agree (release only: the
/// game takes seconds there, minutes in a debug build).
#[test]
#[cfg_attr(debug_assertions, ignore = "release only (seconds of game solving)")]
fn small_rover_plans_agree() {
    for name in ["p1-w1-f0", "p1-w1-f10"] {
        let r = check(name);
        eprintln!(
            "{name}: native {:?} game {:?} {:?} in {} µs, {} states",
            r.native, r.game, r.size, r.game_micros, r.symbolic_states
        );
    }
}

/// The 60-instance table (long: run with `--ignored --nocapture`). Fails on a disagreement;
/// undecided instances are listed.
#[test]
#[ignore = "the whole family: tens of minutes"]
fn rover_family_table() {
    println!("| instance | planner DC | native | game | agree | locations | edges | clocks | bytes | encode µs | native µs | game µs | strategy µs | states |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut agree, mut undecided, mut no_plan, mut disagree) =
        (0, Vec::new(), Vec::new(), Vec::new());
    for n in 1..=5 {
        for w in 1..=4 {
            for f in [0, 10, 20] {
                let name = format!("p{n}-w{w}-f{f}");
                match run(&name, 60, false) {
                    None => {
                        no_plan.push(name.clone());
                        println!("| {name} | no plan within 60 s | | | | | | | | | | | | |")
                    }
                    Some((dc, r)) => {
                        if r.agree() {
                            agree += 1;
                        } else if r.game == Verdict::Unknown {
                            undecided.push(name.clone());
                        } else {
                            disagree.push(name.clone());
                        }
                        println!(
                            "| {name} | {dc} | {:?} | {:?} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                            r.native, r.game, r.agree(), r.size.locations, r.size.edges, r.size.clocks, r.size.bytes,
                            r.encode_micros, r.native_micros, r.game_micros, r.strategy_micros, r.symbolic_states,
                        );
                    }
                }
            }
        }
    }
    println!(
        "agree: {agree}; undecided within {BUDGET_STATES} states / {BUDGET_SECS} s: {} {undecided:?}; no plan: {} {no_plan:?}; disagree: {disagree:?}",
        undecided.len(),
        no_plan.len()
    );
    assert!(disagree.is_empty(), "disagreements: {disagree:?}");
}
