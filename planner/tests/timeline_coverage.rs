//! Timeline coverage (`planner::search`'s *Timeline coverage*): by default a planned timeline's
//! head and tail stay open, as in PLATINUm, whose gap flaws lie only between adjacent tokens;
//! `Options::complete_timelines` keeps keen's former rule (every planned timeline runs from the
//! origin to the horizon). The plan records the rule and the validator checks the one recorded.

mod common;

use common::{load_text, plan_found};
use domain_lang::model::{Domain, Problem};
use planner::plan::{Plan, TokenRole};
use planner::search::{plan, Options, Outcome};
use planner::time::Interval;
use planner::validate::{validate, ViolationKind};

/// The shape of PLATINUm's icaps20 satellite family: the pointing timeline's `Earth` must lie
/// DURING the orbit's `Int` (which ends at 70), and `Earth` has no other way to reach the
/// horizon than through another `Earth`, which needs another `Int`. `Cam` is named by no
/// fact, goal or rule.
const DOMAIN: &str = "DOMAIN COV {
  TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable OrbitType (Peri(), Int()) {
    VALUE Peri() [1, +INF] MEETS { Int(); }
    VALUE Int() [1, +INF] MEETS { Peri(); } }
  COMP_TYPE SingletonStateVariable PointType (Earth(), Slew()) {
    VALUE Earth() [1, +INF] MEETS { Slew(); }
    VALUE Slew() [5, 5] MEETS { Earth(); } }
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }
    VALUE Shoot() [5, 5] MEETS { Idle(); } }
  COMPONENT Orbit {FLEXIBLE orbit(uncontrollable)} : OrbitType;
  COMPONENT Point {FLEXIBLE pointing(primitive)} : PointType;
  COMPONENT Cam {FLEXIBLE cam(primitive)} : CamType;
  SYNCHRONIZE Point.pointing {
    VALUE Earth() { o Orbit.orbit.Int(); DURING [0, +INF] [0, +INF] o; } }
}";

const PROBLEM: &str = "PROBLEM COVP (DOMAIN COV) {
  f1 <fact> Orbit.orbit.Peri() AT [0, 0] [30, 30] [30, 30];
  f2 <fact> Orbit.orbit.Int() AT [30, 30] [70, 70] [40, 40];
  f3 <fact> Orbit.orbit.Peri() AT [70, 70] [100, 100] [30, 30];
  g1 <goal> Point.pointing.Earth() AT [0, 100] [0, 100] [1, 100];
}";

fn load() -> (Domain, Problem) {
    load_text(DOMAIN, PROBLEM)
}

fn run(d: &Domain, p: &Problem, complete_timelines: bool) -> Outcome {
    plan(d, p, &options(complete_timelines)).unwrap()
}

fn options(complete_timelines: bool) -> Options {
    Options {
        complete_timelines,
        ..Options::default()
    }
}

/// The DC plan found under the coverage rule asked for.
fn found(d: &Domain, p: &Problem, complete_timelines: bool) -> Plan {
    let (plan, dc) = plan_found(d, p, &options(complete_timelines));
    assert!(dc, "the plan is dynamically controllable");
    plan
}

fn timeline<'a>(plan: &'a Plan, name: &str) -> &'a planner::plan::Timeline {
    plan.timelines.iter().find(|t| t.name == name).unwrap()
}

#[test]
fn open_heads_and_tails_plan_what_coverage_cannot() {
    let (d, p) = load();
    assert!(
        matches!(run(&d, &p, true), Outcome::Exhausted { .. }),
        "under complete coverage the last Earth must reach the horizon, past the Int at 70"
    );
    let plan = found(&d, &p, false);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    assert!(!plan.complete_timelines);
    let point = timeline(&plan, "pointing");
    // The goal alone: no filler before or after it.
    assert_eq!(point.tokens.len(), 1, "{:?}", point.tokens);
    let earth = &point.tokens[0];
    assert_eq!(earth.role, TokenRole::Goal);
    assert!(earth.start_window.lb >= planner::time::Bound::Finite(30));
    assert!(earth.end_window.ub <= planner::time::Bound::Finite(70));
}

#[test]
fn a_timeline_nothing_names_stays_empty_unless_completion_is_asked() {
    let (d, p) = load();
    let plan = found(&d, &p, false);
    assert!(timeline(&plan, "cam").tokens.is_empty());
    // Without the goal and the rule, complete coverage can fill every timeline: it does, from
    // the origin to the horizon; the open rule leaves the timelines nothing names empty.
    let p2 = PROBLEM.replace(
        "g1 <goal> Point.pointing.Earth() AT [0, 100] [0, 100] [1, 100];",
        "",
    );
    let d2 = DOMAIN.replace(
        "SYNCHRONIZE Point.pointing {
    VALUE Earth() { o Orbit.orbit.Int(); DURING [0, +INF] [0, +INF] o; } }",
        "",
    );
    assert!(!d2.contains("SYNCHRONIZE"));
    let (d2, p2) = domain_lang::lower::load(&d2, Some(&p2)).unwrap();
    let p2 = p2.unwrap();
    let strict = found(&d2, &p2, true);
    assert!(strict.complete_timelines);
    let cam = timeline(&strict, "cam");
    assert!(!cam.tokens.is_empty());
    assert_eq!(cam.tokens[0].start_window, Interval::finite(0, 0));
    let r = validate(&d2, &p2, &strict);
    assert!(r.is_valid(), "{r}");
    let open = found(&d2, &p2, false);
    assert!(timeline(&open, "cam").tokens.is_empty());
    assert!(timeline(&open, "pointing").tokens.is_empty());
    let r = validate(&d2, &p2, &open);
    assert!(r.is_valid(), "{r}");
}

#[test]
fn the_validator_checks_the_rule_the_plan_records() {
    let (d, p) = load();
    let mut plan = found(&d, &p, false);
    plan.complete_timelines = true;
    let r = validate(&d, &p, &plan);
    let kinds: Vec<_> = r.violations.iter().map(|v| v.kind).collect();
    assert!(kinds.contains(&ViolationKind::Timeline), "{r}");
    assert!(
        r.violations
            .iter()
            .any(|v| v.message.contains("cam") && v.message.contains("no token")),
        "{r}"
    );
}

#[test]
fn the_rule_is_in_the_json_and_absent_means_complete() {
    let (d, p) = load();
    let open = found(&d, &p, false);
    let json = open.to_json();
    assert!(json.contains("\"complete_timelines\": false"), "{json}");
    assert_eq!(Plan::from_json(&json).unwrap(), open);
    // A plan file written before the field: the strict rule, under which this plan is invalid.
    let old = json.replace("\"complete_timelines\": false,", "");
    assert!(!old.contains("complete_timelines"));
    let back = Plan::from_json(&old).unwrap();
    assert!(back.complete_timelines);
    assert!(!validate(&d, &p, &back).is_valid());
}

#[test]
fn an_open_tail_still_ends_inside_the_horizon() {
    let (d, p) = load();
    let mut plan = found(&d, &p, false);
    // Free the pointing Earth's end from everything that bounds it from above: the DURING
    // rule and the horizon link. The validator must see it may end after the horizon.
    let end = timeline(&plan, "pointing").tokens[0].end;
    for r in &mut plan.network.requirements {
        if r.to == end {
            r.bounds.ub = planner::time::Bound::PosInf;
        }
        if r.from == end {
            r.bounds.lb = planner::time::Bound::NegInf;
        }
    }
    let r = validate(&d, &p, &plan);
    assert!(
        r.violations
            .iter()
            .any(|v| v.kind == ViolationKind::Horizon),
        "{r}"
    );
}
