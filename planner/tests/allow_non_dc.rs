//! `Options::allow_non_dc` (issue 14 §4): the search returns a consistent plan whenever one
//! exists in its space, DC or not. Without the option the search STN states nature's
//! durations by their latest choice `[u, u]` (a DC plan must survive it), which prunes plans
//! that are consistent only for earlier choices; with it, it states them as ranges.

use domain_lang::model::{Domain, Problem};
use planner::search::{plan, Options, Outcome};
use planner::validate::validate;

/// `Move` lasts between 2 and 10 (nature decides), and `Done` must start by 8: consistent when
/// nature is quick (a plan exists), never DC (nature may take 10).
const DOMAIN: &str = r#"
DOMAIN NDC { TEMPORAL_MODULE tm = [0, 20], 20;
  COMP_TYPE SingletonStateVariable T (Idle(), Move(), Done()) {
    VALUE Idle() [1, +INF] MEETS { Move(); }
    VALUE <u> Move() [2, 10] MEETS { Done(); }
    VALUE Done() [1, +INF] MEETS { Idle(); } }
  COMPONENT C {FLEXIBLE c(primitive)} : T; }
"#;

const PROBLEM: &str = r#"
PROBLEM NDCP (DOMAIN NDC) {
  f <fact> C.c.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g <goal> C.c.Done() AT [0, 8] [1, +INF] [1, +INF]; }
"#;

fn load(domain: &str, problem: &str) -> (Domain, Problem) {
    let (d, p) = domain_lang::lower::load(domain, Some(problem)).expect("the files load");
    (d, p.expect("a problem"))
}

fn opts(allow_non_dc: bool) -> Options {
    Options {
        allow_non_dc,
        time_limit: None,
        node_limit: Some(100_000),
        ..Options::default()
    }
}

#[test]
fn a_consistent_plan_that_is_not_dc_is_found() {
    let (d, p) = load(DOMAIN, PROBLEM);
    match plan(&d, &p, &opts(true)) {
        Ok(Outcome::Found { plan, dc, .. }) => {
            assert!(!dc, "nature may take 10, after the goal's window");
            let report = validate(&d, &p, &plan);
            assert!(report.is_valid(), "{:?}", report.violations);
        }
        other => panic!("expected a consistent plan, got {other:?}"),
    }
    // The DC search still proves that no DC plan exists.
    assert!(
        matches!(plan(&d, &p, &opts(false)), Ok(Outcome::Exhausted { .. })),
        "no DC plan exists"
    );
}

/// Where a DC plan exists, both modes find one: the option only adds plans.
#[test]
fn a_dc_plan_is_found_in_both_modes() {
    let (d, p) = load(DOMAIN, &PROBLEM.replace("[0, 8]", "[0, 15]"));
    for allow in [false, true] {
        assert!(
            matches!(
                plan(&d, &p, &opts(allow)),
                Ok(Outcome::Found { dc: true, .. })
            ),
            "allow_non_dc {allow}"
        );
    }
}

/// The rover instance of the issue, p3-w2-f20 (three pictures, two windows, flexibility 20):
/// no DC plan in the search space, but a consistent one.
#[test]
fn rover_p3_w2_f20_has_a_consistent_plan() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../problems/rover/p3-w2-f20");
    let read = |f: &str| std::fs::read_to_string(format!("{dir}/{f}")).expect("bundled rover");
    let (d, p) = load(&read("rover.ddl"), &read("rover.pdl"));
    match plan(&d, &p, &opts(true)) {
        Ok(Outcome::Found { plan, .. }) => {
            let report = validate(&d, &p, &plan);
            assert!(report.is_valid(), "{:?}", report.violations);
        }
        other => panic!("expected a consistent plan, got {other:?}"),
    }
}
