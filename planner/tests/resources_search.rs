//! Planning with resources (`planner::search`'s *Resources*): the search resolves
//! over-allocations of renewable resources by precedences, and levels of consumable ones that
//! may leave their bounds by precedences and by added productions; infeasible versions are
//! proved so. Every plan must pass the independent validator, which checks the resource
//! bounds over all schedules of the plan's network.

mod common;

use common::{corpus, load_text};
use domain_lang::model::{Domain, Problem};
use planner::plan::{Plan, Resource};
use planner::search::{plan, Options, Outcome};
use planner::validate::validate;

/// Two arms whose `Work` (the rule given) draws 6 units of a 10-unit power bus, drains 4 from,
/// or returns 5 to a battery that a `Charge` refills by 5 (its `PRODUCTION`'s rule).
fn domain(work: u32, charge: u32, battery: &str, left: &str, right: &str) -> String {
    format!(
        "DOMAIN R {{
  TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE RenewableResource PowerType (10)
  COMP_TYPE ConsumableResource BatteryType {battery}
  COMP_TYPE SingletonStateVariable ArmType (Idle(), Work()) {{
    VALUE Idle() [1, +INF] MEETS {{ Work(); }}
    VALUE Work() [{work}, {work}] MEETS {{ Idle(); }} }}
  COMP_TYPE SingletonStateVariable ChargerType (Off(), Charge()) {{
    VALUE Off() [1, +INF] MEETS {{ Charge(); }}
    VALUE Charge() [{charge}, {charge}] MEETS {{ Off(); }} }}
  COMPONENT Power {{FLEXIBLE bus(primitive)}} : PowerType;
  COMPONENT Battery {{FLEXIBLE level(primitive)}} : BatteryType;
  COMPONENT Left {{FLEXIBLE arm(primitive)}} : ArmType;
  COMPONENT Right {{FLEXIBLE arm(primitive)}} : ArmType;
  COMPONENT Charger {{FLEXIBLE state(primitive)}} : ChargerType;
  SYNCHRONIZE Left.arm {{ VALUE Work() {{ {left} }} }}
  SYNCHRONIZE Right.arm {{ VALUE Work() {{ {right} }} }}
  SYNCHRONIZE Battery.level {{
    VALUE PRODUCTION(?a) {{ c Charger.state.Charge(); EQUALS c; ?a = 5; }} }}
}}"
    )
}

const POWER: &str = "r <!> Power.bus.REQUIREMENT(?a); EQUALS r; ?a = 6;";
const DRAIN: &str = "c <!> Battery.level.CONSUMPTION(?a); EQUALS c; ?a = 4;";
const GIVE: &str = "p <!> Battery.level.PRODUCTION(?a); EQUALS p; ?a = 5;";

fn problem(left: &str, right: &str) -> String {
    format!(
        "PROBLEM RP (DOMAIN R) {{
  g1 <goal> Left.arm.Work() AT {left};
  g2 <goal> Right.arm.Work() AT {right};
}}"
    )
}

const FREE: &str = "[0, 80] [0, 100] [1, 100]";

fn run(d: &str, p: &str) -> (Domain, Problem, Outcome) {
    let (d, p) = load_text(d, p);
    let out = plan(&d, &p, &Options::default()).expect("plans");
    (d, p, out)
}

/// The plan found, which the validator must accept.
fn found(d: &str, p: &str) -> Plan {
    let (d, p, out) = run(d, p);
    let Outcome::Found { plan, dc, .. } = out else {
        panic!("no plan: {out:?}");
    };
    assert!(dc);
    let v = validate(&d, &p, &plan);
    assert!(v.is_valid(), "the validator rejects the plan: {v}");
    *plan
}

fn exhausted(d: &str, p: &str) {
    let (_, _, out) = run(d, p);
    assert!(matches!(out, Outcome::Exhausted { .. }), "{out:?}");
}

fn tokens<'a>(plan: &'a Plan, timeline: &str) -> Vec<&'a planner::plan::Token> {
    plan.timelines
        .iter()
        .filter(|t| t.qualified_name() == timeline)
        .flat_map(|t| &t.tokens)
        .collect()
}

/// Whether the plan orders `a`'s end before `b`'s start by a relation whose reason is the
/// resource.
fn ordered_by_resource(plan: &Plan, reason: &str) -> bool {
    plan.relations.iter().any(|r| r.reason == reason)
}

#[test]
fn two_requirements_beyond_capacity_are_ordered() {
    let plan = found(
        &domain(10, 5, "(0, 10)", POWER, POWER),
        &problem(FREE, FREE),
    );
    let power = &plan
        .timelines
        .iter()
        .find(|t| t.qualified_name() == "Power.bus")
        .expect("the power timeline");
    assert_eq!(power.resource, Some(Resource::Renewable { capacity: 10 }));
    assert_eq!(power.tokens.len(), 2);
    assert!(power.tokens.iter().all(|t| t.amount() == Some((6, 6))));
    assert!(ordered_by_resource(&plan, "resource Power.bus"));
}

#[test]
fn requirements_that_must_overlap_have_no_plan() {
    exhausted(
        &domain(10, 5, "(0, 10)", POWER, POWER),
        &problem("[0, 0] [10, 10] [10, 10]", "[5, 5] [15, 15] [10, 10]"),
    );
}

#[test]
fn requirements_within_capacity_need_no_order() {
    let light = "r <!> Power.bus.REQUIREMENT(?a); EQUALS r; ?a = 5;";
    let plan = found(
        &domain(10, 5, "(0, 10)", light, light),
        &problem("[0, 0] [10, 10] [10, 10]", "[5, 5] [15, 15] [10, 10]"),
    );
    assert!(!ordered_by_resource(&plan, "resource Power.bus"));
}

#[test]
fn a_second_consumption_needs_a_production_between() {
    // Initial level 5: two drains of 4 need a recharge of 5 before the second.
    let plan = found(
        &domain(10, 5, "(0, 10, 5)", DRAIN, DRAIN),
        &problem(FREE, FREE),
    );
    let battery = tokens(&plan, "Battery.level");
    let productions: Vec<_> = battery.iter().filter(|t| t.value == "PRODUCTION").collect();
    assert_eq!(productions.len(), 1, "{battery:#?}");
    assert_eq!(productions[0].amount(), Some((5, 5)));
    assert!(tokens(&plan, "Charger.state")
        .iter()
        .any(|t| t.value == "Charge"));
}

#[test]
fn no_recharge_within_the_horizon_means_no_plan() {
    // A recharge longer than the horizon: the second drain cannot be fed.
    exhausted(
        &domain(10, 200, "(0, 10, 5)", DRAIN, DRAIN),
        &problem(FREE, FREE),
    );
}

#[test]
fn a_full_battery_takes_a_production_only_after_a_consumption() {
    // Full at 10: the left arm's return of 5 must come after the right arm's drain of 5.
    let drain5 = "c <!> Battery.level.CONSUMPTION(?a); EQUALS c; ?a = 5;";
    let plan = found(&domain(5, 5, "(0, 10)", GIVE, drain5), &problem(FREE, FREE));
    assert!(ordered_by_resource(&plan, "resource Battery.level"));
    assert_eq!(tokens(&plan, "Battery.level").len(), 2);
    // With a drain of 4 the return overflows by 1 whatever the order, and nothing in the
    // domain makes a consumption that would take the excess (an added activity needs a cause).
    exhausted(&domain(5, 5, "(0, 10)", GIVE, DRAIN), &problem(FREE, FREE));
}

#[test]
fn the_corpus_resource_domain_plans() {
    let Some(dir) = corpus() else {
        eprintln!("skipped: ../shared/corpus is absent");
        return;
    };
    let read = |f: &str| std::fs::read_to_string(dir.join("ddl3").join(f)).expect("corpus file");
    let plan = found(&read("ddl3__test.ddl"), &read("ddl3__test.pdl"));
    assert!(plan.timelines.iter().any(|t| t.resource.is_some()));
}
