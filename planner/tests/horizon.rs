//! The horizon (issue 14): nothing a plan commits to ends after it. Every token of a planned
//! timeline ends inside `[origin, horizon]`, except the last one when the planner added it
//! (the filler that covers the horizon), which starts inside it. Facts outside the horizon are
//! a malformed problem, named.

use domain_lang::model::{Domain, Problem};
use planner::plan::{Plan, TimePointId, TokenRole};
use planner::search::{plan, Options, Outcome, PlanningError};
use planner::time::{Bound, Interval};
use planner::validate::{validate, ViolationKind};

/// The issue's reproducer: `Dump` needs a `Shoot` before it and fits inside the horizon, but
/// the planner used to leave its start open, so `Dump` could run at [100, 110].
const DOMAIN: &str = r#"
DOMAIN HZ { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }  VALUE Shoot() [5, 5] MEETS { Idle(); } }
  COMP_TYPE SingletonStateVariable AntType (Idle(), Dump()) {
    VALUE Idle() [1, +INF] MEETS { Dump(); }  VALUE Dump() [10, 10] MEETS { Idle(); } }
  COMPONENT Cam {FLEXIBLE c(primitive)} : CamType;
  COMPONENT Ant {FLEXIBLE ant(primitive)} : AntType;
  SYNCHRONIZE Ant.ant { VALUE Dump() { cd Cam.c.Shoot(); AFTER [0, +INF] cd; } } }
"#;

fn load(problem: &str) -> (Domain, Problem) {
    let (d, p) = domain_lang::lower::load(DOMAIN, Some(problem)).expect("the files load");
    (d, p.expect("a problem"))
}

fn goal_problem(at: &str) -> (Domain, Problem) {
    load(&format!(
        "PROBLEM HZP (DOMAIN HZ) {{ g0 <goal> Ant.ant.Dump() AT {at}; }}"
    ))
}

fn found(d: &Domain, p: &Problem) -> Plan {
    // These cases are about the horizon rule of complete timelines (the covering filler).
    let opts = Options {
        complete_timelines: true,
        ..Options::default()
    };
    match plan(d, p, &opts) {
        Ok(Outcome::Found { plan, dc: true, .. }) => *plan,
        other => panic!("expected a DC plan, got {other:?}"),
    }
}

/// What the plan's network implies for `x`, from its stored windows.
fn end_window(plan: &Plan, x: TimePointId) -> Interval {
    plan.timelines
        .iter()
        .flat_map(|t| &t.tokens)
        .find_map(|t| (t.end == x).then_some(t.end_window))
        .expect("a token's end")
}

#[test]
fn a_goal_that_fits_is_planned_inside_the_horizon() {
    let (d, p) = goal_problem("[0, +INF] [1, +INF] [1, +INF]");
    let plan = found(&d, &p);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    for tl in &plan.timelines {
        for (k, t) in tl.tokens.iter().enumerate() {
            let covering = k + 1 == tl.tokens.len() && t.role == TokenRole::Planned;
            let w = if covering {
                t.start_window
            } else {
                t.end_window
            };
            assert!(
                w.ub <= Bound::Finite(100) && w.lb >= Bound::ZERO,
                "{} #{} {} ends (or, covering, starts) in {w}",
                tl.qualified_name(),
                t.id.0,
                t.value
            );
        }
    }
    let dump = plan
        .timelines
        .iter()
        .flat_map(|t| &t.tokens)
        .find(|t| t.role == TokenRole::Goal)
        .expect("the goal");
    assert!(end_window(&plan, dump.end).ub <= Bound::Finite(100));
}

/// The plan keen produced before the fix: the goal last on its timeline, ending anywhere at or
/// after the horizon. The validator accepted it; now it names the goal.
#[test]
fn the_validator_rejects_a_goal_that_may_end_after_the_horizon() {
    let (d, p) = goal_problem("[0, +INF] [1, +INF] [1, +INF]");
    let mut plan = found(&d, &p);
    let ant = plan
        .timelines
        .iter()
        .find(|t| t.name == "ant")
        .expect("Ant.ant");
    let last = ant.tokens.last().expect("tokens");
    assert_eq!(last.role, TokenRole::Goal, "the goal ends the timeline");
    let end = last.end;
    let link = plan
        .network
        .requirements
        .iter_mut()
        .find(|l| l.from == TimePointId::ORIGIN && l.to == end && l.bounds.lb == Bound::Finite(100))
        .expect("the goal's end is tied to the horizon");
    assert_eq!(link.bounds, Interval::finite(100, 100));
    link.bounds = Interval::new(Bound::Finite(100), Bound::PosInf);
    plan.refresh_windows().expect("consistent");
    let r = validate(&d, &p, &plan);
    assert!(
        r.violations.iter().any(|v| v.rule.as_deref() == Some("g0")),
        "{r}"
    );
    assert!(
        r.violations
            .iter()
            .all(|v| v.kind == ViolationKind::Horizon),
        "{r}"
    );
}

/// A last token the planner added may end after the horizon (it covers it) but must start
/// inside it. Here the goal `Shoot` ends the timeline exactly at the horizon; read as a planned
/// token with its end left open, it may start anywhere after an `Idle` of open duration.
#[test]
fn the_validator_rejects_a_covering_token_that_may_start_after_the_horizon() {
    let (d, p) =
        load("PROBLEM HZP (DOMAIN HZ) { g0 <goal> Cam.c.Shoot() AT [10, +INF] [1, +INF] [5, 5]; }");
    let mut plan = found(&d, &p);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    let cam = plan
        .timelines
        .iter_mut()
        .find(|t| t.name == "c")
        .expect("Cam.c");
    let values: Vec<&str> = cam.tokens.iter().map(|t| t.value.as_str()).collect();
    assert_eq!(values, ["Idle", "Shoot"]);
    let last = cam.tokens.last_mut().expect("tokens");
    last.role = TokenRole::Planned;
    last.label = None;
    let (id, end) = (last.id, last.end);
    let link = plan
        .network
        .requirements
        .iter_mut()
        .find(|l| l.from == TimePointId::ORIGIN && l.to == end && l.bounds.lb == Bound::Finite(100))
        .expect("the goal's end is tied to the horizon");
    link.bounds = Interval::new(Bound::Finite(100), Bound::PosInf);
    plan.refresh_windows().expect("consistent");
    let r = validate(&d, &p, &plan);
    assert!(
        r.violations.iter().any(|v| v.kind == ViolationKind::Horizon
            && v.token == Some(id)
            && v.message.contains("starts")),
        "{r}"
    );
}

/// `Dump` lasts 10: started in [95, 100] it cannot end inside the horizon, so no plan exists
/// (keen used to place it at [95, 105]).
#[test]
fn a_goal_that_cannot_end_inside_the_horizon_has_no_plan() {
    let (d, p) = goal_problem("[95, 100] [1, +INF] [1, +INF]");
    match plan(&d, &p, &Options::default()) {
        Ok(Outcome::Exhausted { .. }) => {}
        other => panic!("expected no plan, got {other:?}"),
    }
}

/// An expanded target is committed: `Shoot` must end inside the horizon, and before `Dump`.
#[test]
fn an_expanded_target_ends_inside_the_horizon() {
    let (d, p) = goal_problem("[0, +INF] [1, +INF] [1, +INF]");
    let plan = found(&d, &p);
    let shoot = plan
        .timelines
        .iter()
        .flat_map(|t| &t.tokens)
        .find(|t| t.value == "Shoot")
        .expect("the expanded Shoot");
    assert!(
        shoot.end_window.ub <= Bound::Finite(100),
        "{}",
        shoot.end_window
    );
}

/// Facts are given: one outside the horizon is a malformed problem, at the front end (E0412,
/// with its span) and in the planner for problems built otherwise.
#[test]
fn a_fact_outside_the_horizon_is_an_input_error_naming_it() {
    let text =
        "PROBLEM HZP (DOMAIN HZ) { f0 <fact> Cam.c.Idle() AT [120, 130] [140, 150] [1, +INF]; }";
    let err = domain_lang::lower::load(DOMAIN, Some(text)).expect_err("E0412");
    let shown = format!("{err:?}");
    assert!(shown.contains("E0412") && shown.contains("f0"), "{shown}");

    let (d, mut p) =
        load("PROBLEM HZP (DOMAIN HZ) { f0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF]; }");
    let f0 = p.tokens.ids().next().expect("f0");
    p.tokens[f0].window.start = Interval::finite(120, 130);
    match plan(&d, &p, &Options::default()) {
        Err(PlanningError::FactOutsideHorizon { label, .. }) => assert_eq!(label, "f0"),
        other => panic!("expected FactOutsideHorizon, got {other:?}"),
    }
}
