//! Observations (tokens of external timelines) are nature's: the plan's network must state
//! exactly what the problem and the domain promise about them, their durations included
//! (issue 19, defect 4), and the search root reports errors as errors, contradictions as
//! "no plan" (defect 5).

mod common;

use common::{found, link_to, link_to_mut, observation_model};
use domain_lang::model::ParamValue;
use planner::plan::{Plan, TimePointId};
use planner::search::{plan, Options, Outcome, PlanningError};
use planner::time::Interval;
use planner::validate::validate;

/// Nature's range of `x` (relative to the origin) from the contingent links alone.
fn natures(plan: &Plan, x: TimePointId) -> Interval {
    match plan.network.contingents.iter().find(|l| l.contingent == x) {
        None if x == TimePointId::ORIGIN => Interval::ZERO,
        None => {
            // The first observation's start: pinned to the origin by a requirement.
            assert!(plan
                .network
                .requirements
                .iter()
                .any(|r| r.from == TimePointId::ORIGIN && r.to == x && r.bounds == Interval::ZERO));
            Interval::ZERO
        }
        Some(l) => {
            let a = natures(plan, l.activation);
            Interval::new(
                a.lb.checked_add(l.bounds.lb).unwrap(),
                a.ub.checked_add(l.bounds.ub).unwrap(),
            )
        }
    }
}

/// The durations nature may give each observation under the plan's contingent links: the
/// link's bounds when it runs from the token's start, else every end minus every start.
fn observation_durations(plan: &Plan) -> Vec<(String, Interval)> {
    let mut out = Vec::new();
    for tl in plan.timelines.iter().filter(|t| t.external) {
        for t in &tl.tokens {
            let link = link_to(plan, t.end);
            let dur = if link.activation == t.start {
                link.bounds
            } else {
                let (s, e) = (natures(plan, t.start), natures(plan, t.end));
                Interval::new(
                    e.lb.checked_add(-s.ub).unwrap(),
                    e.ub.checked_add(-s.lb).unwrap(),
                )
            };
            out.push((t.value.clone(), dur));
        }
    }
    out
}

/// `Visible()` lasts exactly 5, so the window [8, 12] declared for its end is wider than what
/// nature can do: it ends at 10. Before the fix the network let nature end it anywhere in
/// [8, 12] (the native check read that, the game's StateVar did not).
#[test]
fn an_observations_duration_binds_nature_in_the_network() {
    let (d, p) = observation_model("fixed.ddl", "narrow-duration.pdl");
    let plan = found(&d, &p);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    let durs = observation_durations(&plan);
    assert_eq!(
        durs.iter().find(|(v, _)| v == "Visible").unwrap().1,
        Interval::finite(5, 5),
        "{durs:?}"
    );
    for (v, dur) in &durs {
        let bounds = d.values.iter().find(|x| x.name == *v).unwrap().duration;
        assert!(
            bounds.includes(dur),
            "{v}: nature may take {dur}, the domain says {bounds}"
        );
    }
}

/// Observations whose windows overlap: with `n2` ending in [10, 20] right after `v1`, which
/// ends in [8, 12], nature's end of `n2` depends on both its window and `v1`'s end. No single
/// contingent link states that; before the fix the network dropped the duration and let
/// `n2` end before it started (duration [-2, 12]). Now the planner says why it cannot.
#[test]
fn overlapping_observation_windows_are_refused_with_the_reason() {
    let (d, p) = observation_model("free.ddl", "overlap.pdl");
    match plan(&d, &p, &Options::default()) {
        Err(PlanningError::ObservationLayout { label, after, why }) => {
            assert_eq!(label, "n2");
            assert_eq!(after.as_deref(), Some("v1"));
            assert!(why.contains("[10, 20]") && why.contains("[8, 12]"), "{why}");
        }
        other => panic!("expected an observation layout error, got {other:?}"),
    }
}

/// A window wider than the durations allow is implied, a duration wider than the windows
/// allow is implied: both layouts get one exact link each, and the validator accepts them.
#[test]
fn observation_links_follow_the_rule() {
    // v1 ends in [8, 12] after n1's end at 5; Visible() [1, +INF]: the window binds, the
    // duration is implied (every end is at least 3 after the start): from the origin.
    let (activation, bounds, _) = visible_link("free.ddl", "narrow-duration.pdl");
    assert_eq!(
        (activation, bounds),
        (TimePointId::ORIGIN, Interval::finite(8, 12))
    );
    // Visible() [5, 5] in [0, 100]: the duration binds: from the token's start.
    let (activation, bounds, start) = visible_link("fixed.ddl", "wide-window.pdl");
    assert_eq!((activation, bounds), (start, Interval::finite(5, 5)));
}

/// The plan of the fixture pair, validated, and the contingent link that ends its `Visible`
/// observation: (activation, bounds, the observation's start).
fn visible_link(ddl: &str, pdl: &str) -> (TimePointId, Interval, TimePointId) {
    let (d, p) = observation_model(ddl, pdl);
    let plan = found(&d, &p);
    assert!(validate(&d, &p, &plan).is_valid());
    let v1 = plan.tokens().find(|t| t.value == "Visible").unwrap();
    let link = link_to(&plan, v1.end);
    (link.activation, link.bounds, v1.start)
}

/// The plan of the first fixture with the link it had before the fix (from the origin over
/// the declared end window [8, 12]): the validator must reject it, since nature could then
/// break `Visible()`'s duration [5, 5].
#[test]
fn the_validator_rejects_a_network_that_drops_an_observations_duration() {
    let (d, p) = observation_model("fixed.ddl", "narrow-duration.pdl");
    let mut plan = found(&d, &p);
    let v1 = plan
        .tokens()
        .find(|t| t.value == "Visible")
        .unwrap()
        .clone();
    let link = link_to_mut(&mut plan, v1.end);
    link.activation = TimePointId::ORIGIN;
    link.bounds = Interval::finite(8, 12);
    let r = validate(&d, &p, &plan);
    assert!(!r.is_valid(), "{r}");
}

/// An observation that starts after the origin keeps its declared window (issue 14): nature
/// fills the gap before it (here `None` on [0, 10]); before, observations were laid back to
/// back from the origin and this one was refused.
#[test]
fn an_observation_starting_off_the_origin_keeps_its_window() {
    let (d, p) = observation_model("free.ddl", "off-origin.pdl");
    let plan = found(&d, &p);
    assert!(validate(&d, &p, &plan).is_valid());
    let v1 = plan
        .tokens()
        .find(|t| t.label.as_deref() == Some("v1"))
        .unwrap();
    assert_eq!(natures(&plan, v1.start), Interval::finite(10, 10));
    assert_eq!(natures(&plan, v1.end), Interval::finite(100, 100));
}

/// A binding outside its type reaches the planner only from a problem the front end did not
/// check; the root reported it as "search exhausted" (exit 1, "worst-case pruning").
#[test]
fn a_binding_outside_its_type_is_an_error_not_no_plan() {
    let dir = common::workspace_root().join("problems/rover/p1-w1-f10");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let (d, p) = domain_lang::lower::load(&read("rover.ddl"), Some(&read("rover.pdl"))).unwrap();
    let mut p = p.unwrap();
    let x0 = p.vars.ids().find(|&v| p.vars[v].name == "x0").unwrap();
    p.vars[x0].binding = Some(ParamValue::Number(1000));
    match plan(&d, &p, &Options::default()) {
        Err(e @ PlanningError::Binding { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("?x0") && msg.contains("1000") && msg.contains("coordinate"));
        }
        other => panic!("expected a binding error, got {other:?}"),
    }
}

/// Problem constraints that contradict each other are a true answer: no plan, before any
/// search node.
#[test]
fn contradictory_problem_constraints_mean_no_plan() {
    let dir = common::workspace_root().join("problems/rover/p1-w1-f10");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let pdl = read("rover.pdl").replace("?y0 = 0;", "?y0 = 0;\n\t?x0 != ?y0;");
    let (d, p) = domain_lang::lower::load(&read("rover.ddl"), Some(&pdl)).unwrap();
    match plan(&d, &p.unwrap(), &Options::default()) {
        Ok(Outcome::Exhausted { stats, .. }) => assert_eq!(stats.nodes, 0),
        other => panic!("expected no plan, got {other:?}"),
    }
}

#[test]
fn observation_bounds_are_never_narrowed() {
    // The satellite's uncertain window: both ends uncertain, duration [100, 130] implied by
    // the windows; nature keeps the declared windows.
    let dir = common::workspace_root().join("problems/satellite");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let (d, p) = domain_lang::lower::load(
        &read("satellite.ddl"),
        Some(&read("three-targets-uncertain-window.pdl")),
    )
    .unwrap();
    let p = p.unwrap();
    let plan = found(&d, &p);
    assert!(validate(&d, &p, &plan).is_valid());
    let ends: Vec<Interval> = plan
        .timelines
        .iter()
        .filter(|t| t.external)
        .flat_map(|t| t.tokens.iter())
        .map(|t| natures(&plan, t.end))
        .collect();
    assert_eq!(
        ends,
        [
            Interval::finite(200, 220),
            Interval::finite(320, 330),
            Interval::finite(400, 400)
        ]
    );
}
