//! Plan execution validation on the rover family: for each instance, the planner's plan (a DC
//! one, or with `allow_non_dc` the consistent non-DC candidate) is judged by the native STNU
//! checker and by the game of `keen::encode` in the standard semantics; they must agree.
//!
//! The game is given a budget ([`BUDGET_STATES`] stored symbolic states, [`BUDGET_SECS`]
//! seconds); an instance it cannot decide within it is listed as undecided, never counted as
//! an agreement (and fails the test). CI runs the whole family (`cargo test --release`); the
//! table is printed by `cargo test --release --test vv_rover -- --nocapture rover_family_table`.

mod support;

use std::time::Duration;

use keen::vv::{validate_plan, PlanDc, Semantics};
use planner::search::Options;
use support::{rover_default_plan, rover_plan, RoverPlan, NATURES};
use tga::game::{SolveOptions, Verdict};

/// Game budget per instance: stored symbolic states.
const BUDGET_STATES: usize = 200_000;
/// Game budget per instance: seconds.
const BUDGET_SECS: u64 = 20;

/// Plans one instance and validates it; `Err` says why there is no plan (the search space was
/// exhausted, or a limit stopped it).
fn run(name: &str, plan_secs: u64, optimal: bool) -> Result<(bool, PlanDc), String> {
    let opts = Options {
        time_limit: Some(Duration::from_secs(plan_secs)),
        allow_non_dc: true,
        ..Options::default()
    };
    let RoverPlan { plan, dc, domain } = rover_plan(name, &opts)?;
    let solve = SolveOptions {
        max_states: BUDGET_STATES,
        timeout: Some(Duration::from_secs(BUDGET_SECS)),
    };
    let r = validate_plan(&plan, &domain, Semantics::Standard, optimal, &solve).unwrap();
    Ok((dc, r))
}

/// The 60-instance table (`--nocapture` prints it): every plan the planner returns is decided
/// by the game within the budget and agrees with the native checker; every instance without
/// a plan has its search space exhausted (a proof, not a limit). Release only: planning and
/// solving the family take seconds there, minutes in a debug build.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only")]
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
                    Err(why) => {
                        assert!(why.contains("exhausted"), "{name}: {why}");
                        no_plan.push(name.clone());
                        println!("| {name} | {why} | | | | | | | | | | | | |")
                    }
                    Ok((dc, r)) => {
                        assert_eq!(r.native, Some(dc), "{name}: the planner's own DC verdict");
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
    assert!(
        undecided.is_empty(),
        "undecided within the budget: {undecided:?}"
    );
    assert_eq!(agree + no_plan.len(), 60);
    assert!(
        no_plan.iter().all(|n| n.ends_with("-f20")),
        "only the 20 s-flexibility instances lack a plan: {no_plan:?}"
    );
}

/// Time-optimal makespan by two independent routes: the native checker's least controllable
/// deadline `D` (binary search) must be exactly where the game flips, winning at `D` and
/// losing at `D − 1`; the dispatcher of the deadline-bounded plan then never runs longer
/// than `D` against any nature mode, with zero violations.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only")]
fn optimal_makespan_agrees_with_the_game_and_bounds_every_run() {
    use keen::exec::{simulate, Controller};
    use keen::vv::{optimal_makespan, with_makespan_deadline};
    for name in ["p1-w1-f0", "p1-w1-f10", "p2-w2-f10", "p3-w2-f10"] {
        let RoverPlan { plan, domain, .. } = rover_default_plan(name);
        let best = optimal_makespan(&plan, Semantics::Standard)
            .unwrap()
            .expect("a DC plan has an optimal makespan");
        assert!(best <= plan.horizon - plan.origin, "{name}: {best}");
        let solve = SolveOptions {
            max_states: BUDGET_STATES,
            timeout: Some(Duration::from_secs(BUDGET_SECS)),
        };
        let game = |deadline| {
            validate_plan(
                &with_makespan_deadline(&plan, deadline),
                &domain,
                Semantics::Standard,
                false,
                &solve,
            )
            .unwrap()
        };
        let at = game(best);
        assert_eq!(
            (at.native, at.game),
            (Some(true), Verdict::Winning),
            "{name}: at {best}"
        );
        let below = game(best - 1);
        assert_eq!(
            (below.native, below.game),
            (Some(false), Verdict::Losing),
            "{name}: at {}",
            best - 1
        );
        let c = Controller::from_plan(with_makespan_deadline(&plan, best)).unwrap();
        for nature in NATURES {
            let r = simulate(&c, nature, 200, 7);
            assert_eq!(r.violations, 0, "{name} {nature:?}");
            assert!(
                r.max <= best as f64,
                "{name} {nature:?}: {} > {best}",
                r.max
            );
        }
        eprintln!("{name}: optimal makespan {best}");
    }
}
