//! Facts as PLATINUm reads them (issue 14): given, not planned (no synchronization is applied
//! to a fact), and, on uncontrollable values, nature's promise rather than the controller's
//! obligation (search module docs, *Facts*). The validator checks the same rules on its own.

mod common;

use common::{link_to, link_to_mut, load_text as load, plan_found};
use domain_lang::model::{Domain, Problem};
use planner::plan::{Plan, TimePointId, TokenRole};
use planner::search::{plan, Options, Outcome};
use planner::time::Interval;
use planner::validate::validate;

fn found(d: &Domain, p: &Problem) -> (Plan, bool) {
    plan_found(d, p, &Options::default())
}

/// A camera whose `Shoot` needs the lamp `On` during it; the problems keep the lamp `Off`
/// over the whole horizon.
const LAMP: &str = "DOMAIN LAMP { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }  VALUE Shoot() [5, 5] MEETS { Idle(); } }
  COMP_TYPE SingletonStateVariable LampType (Off(), On()) {
    VALUE Off() [1, +INF] MEETS { On(); }  VALUE On() [1, +INF] MEETS { Off(); } }
  COMPONENT Cam {FLEXIBLE c(primitive)} : CamType;
  COMPONENT Lamp {FLEXIBLE l(primitive)} : LampType;
  SYNCHRONIZE Cam.c { VALUE Shoot() { on Lamp.l.On(); DURING [0, +INF] [0, +INF] on; } } }";

/// The camera's `Shoot` given as a fact, with the lamp `Off` throughout.
const LAMP_FACTS: &str =
    "PROBLEM P (DOMAIN LAMP) { f0 <fact> Cam.c.Shoot() AT [0, 0] [5, 5] [5, 5];
  l0 <fact> Lamp.l.Off() AT [0, 0] [100, 100] [1, +INF]; }";

/// A fact `Shoot` whose rule no plan can satisfy: PLATINUm activates facts without expanding
/// them (`PlanDataBaseComponent.doSetupProblem`: facts are activated, goals only get
/// `setMandatoryExpansion`), so the problem has a plan; before, keen applied the rule to the
/// fact and said "no plan".
#[test]
fn facts_trigger_no_synchronization() {
    let (d, p) = load(LAMP, LAMP_FACTS);
    let (plan, dc) = found(&d, &p);
    assert!(dc);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
}

/// A goal of the same value is planned: its rule applies (there is no plan).
#[test]
fn goals_still_trigger_their_synchronizations() {
    let (d, p) = load(
        LAMP,
        "PROBLEM P (DOMAIN LAMP) { c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];
           g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5];
           l0 <fact> Lamp.l.Off() AT [0, 0] [100, 100] [1, +INF]; }",
    );
    match plan(&d, &p, &Options::default()) {
        Ok(Outcome::Exhausted { .. }) => {}
        other => panic!("expected no plan, got {other:?}"),
    }
}

/// The validator on its own: a planned token relabelled as a fact does not escape its
/// synchronization.
#[test]
fn the_validator_rejects_a_planned_token_passed_off_as_a_fact() {
    let (d, p) = load(LAMP, LAMP_FACTS);
    // Complete timelines, so that the camera has a planned token after the fact.
    let opts = Options {
        complete_timelines: true,
        ..Options::default()
    };
    let (mut plan, _) = plan_found(&d, &p, &opts);
    // The camera's `Idle` after the fact is planned; make it a second `Shoot` "fact".
    let tl = plan
        .timelines
        .iter_mut()
        .find(|t| t.component == "Cam")
        .unwrap();
    let t = tl
        .tokens
        .iter_mut()
        .find(|t| t.role == TokenRole::Planned)
        .unwrap();
    t.role = TokenRole::Fact;
    let r = validate(&d, &p, &plan);
    assert!(!r.is_valid(), "{r}");
}

/// The satellite domains' ground-station window (PLATINUm's `domains/satellite`, e.g.
/// `rsa_h200_u10_i1_w2_g1.pdl`): `_Visible` lasts [35, 50] and the fact says nature ends it in
/// [90, 95], after a controllable `NotVisible` that ends in [40, 58].
const WINDOW: &str = include_str!("data/facts/window.ddl");

const WINDOW_FACTS: &str = include_str!("data/facts/window.pdl");

/// Nature's promise: the end window [90, 95] is narrower than the duration's spread, so the
/// link runs from the origin over it and the controller starts the window where every such
/// end is within [35, 50] (in [45, 55]). Before, the window was the controller's obligation
/// on a contingent end and no DC plan existed.
#[test]
fn a_narrow_window_on_an_uncontrollable_fact_is_natures_promise() {
    let (d, p) = load(WINDOW, WINDOW_FACTS);
    let (plan, dc) = found(&d, &p);
    assert!(dc, "the window's plan is DC");
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    let vis = plan.tokens().find(|t| t.value == "_Visible").unwrap();
    let link = link_to(&plan, vis.end);
    assert_eq!(
        (link.activation, link.bounds),
        (TimePointId::ORIGIN, Interval::finite(90, 95))
    );
    assert!(plan
        .network
        .requirements
        .iter()
        .any(|r| r.from == vis.start && r.to == vis.end && r.bounds == Interval::finite(35, 50)));
}

/// A wide window keeps the duration as nature's link (from the start).
#[test]
fn a_wide_window_on_an_uncontrollable_fact_keeps_the_duration_link() {
    let (d, p) = load(
        WINDOW,
        "PROBLEM P (DOMAIN W) {
  f1 <fact> GroundStation.visibility.NotVisible() AT [0, 0] [10, 20] [10, 20];
  f2 <fact> GroundStation.visibility._Visible() AT [10, 20] [0, +INF] [40, 45]; }",
    );
    let (plan, dc) = found(&d, &p);
    assert!(dc);
    assert!(validate(&d, &p, &plan).is_valid());
    let vis = plan.tokens().find(|t| t.value == "_Visible").unwrap();
    let link = link_to(&plan, vis.end);
    assert_eq!(
        (link.activation, link.bounds),
        (vis.start, Interval::finite(40, 45))
    );
}

/// The validator on its own: the narrow window's link from the origin must be exactly the
/// declared window (a narrower one is a false promise).
#[test]
fn the_validator_rejects_a_narrowed_promise() {
    let (d, p) = load(WINDOW, WINDOW_FACTS);
    let (mut plan, _) = found(&d, &p);
    let vis = plan
        .tokens()
        .find(|t| t.value == "_Visible")
        .unwrap()
        .clone();
    link_to_mut(&mut plan, vis.end).bounds = Interval::finite(92, 93);
    plan.refresh_windows().unwrap();
    let r = validate(&d, &p, &plan);
    assert!(!r.is_valid(), "{r}");
}
