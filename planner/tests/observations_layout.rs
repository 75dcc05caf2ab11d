//! Observations keep their declared windows; the gaps before and between them are nature's,
//! filled along the external timeline's transitions, and every one of nature's points gets one
//! exact contingent link (issue 14, section 1; search module docs, *Observations*). The
//! validator checks the same rules on its own.

mod common;

use common::{found, link_to, link_to_mut, load_text};
use domain_lang::model::{Domain, Problem};
use planner::plan::{Plan, TimePointId, TokenRole};
use planner::search::{plan, Options, Outcome, PlanningError};
use planner::time::Interval;
use planner::validate::validate;

/// The domain: nature's window `Win.w`, and a camera.
const EXT: &str = include_str!("data/observations/ext.ddl");

fn load(ddl: &str, body: &str) -> (Domain, Problem) {
    let pdl = format!(
        "PROBLEM P (DOMAIN EXT) {{ c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF]; {body} }}"
    );
    load_text(ddl, &pdl)
}

/// A layout the front end refuses (`keen check` reports it) still reaches the planner from a
/// problem built otherwise: load a valid one, then move the start window of `label`.
fn load_moved(ddl: &str, body: &str, label: &str, start: Interval) -> (Domain, Problem) {
    let (d, mut p) = load(ddl, body);
    let id = p
        .tokens
        .ids()
        .find(|&t| p.tokens[t].label == label)
        .unwrap();
    p.tokens[id].window.start = start;
    (d, p)
}

fn layout_error(d: &Domain, p: &Problem) -> (String, Option<String>, String) {
    match plan(d, p, &Options::default()) {
        Err(PlanningError::ObservationLayout { label, after, why }) => (label, after, why),
        other => panic!("expected an observation layout error, got {other:?}"),
    }
}

/// The external timeline's tokens: (value, label, nature's link of the end as (from the
/// origin?, bounds)).
fn window_tokens(plan: &Plan) -> Vec<(String, Option<String>, bool, Interval)> {
    let tl = plan.timelines.iter().find(|t| t.external).unwrap();
    tl.tokens
        .iter()
        .map(|t| {
            assert_eq!(t.role, TokenRole::Observation);
            let l = link_to(plan, t.end);
            assert!(l.activation == TimePointId::ORIGIN || l.activation == t.start);
            (
                t.value.clone(),
                t.label.clone(),
                l.activation == TimePointId::ORIGIN,
                l.bounds,
            )
        })
        .collect()
}

/// The reproducer: `Visible` declared on [10, 100]; nature's `None` fills [0, 10]
/// (its end from the origin over `v1`'s start window), `v1` keeps its window.
#[test]
fn the_gap_before_the_first_observation_is_natures() {
    let (d, p) = load(
        EXT,
        "v1 <fact> Win.w.Visible() AT [10, 10] [100, 100] [90, 90];
         g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5];",
    );
    let plan = found(&d, &p);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    assert_eq!(
        window_tokens(&plan),
        [
            ("None".into(), None, true, Interval::finite(10, 10)),
            (
                "Visible".into(),
                Some("v1".into()),
                true,
                Interval::finite(100, 100)
            ),
        ]
    );
}

/// Between two declared `Visible` windows nature goes through `None`; the gap's last point
/// (the second window's opening) is promised over its declared window [40, 45], and nature's
/// end of the first window [20, 25] is promised too.
#[test]
fn the_gap_between_observations_is_filled_and_windows_are_kept() {
    let (d, p) = load(
        EXT,
        "n0 <fact> Win.w.None() AT [0, 0] [10, 10] [10, 10];
         v1 <fact> Win.w.Visible() AT [10, 10] [20, 25] [1, +INF];
         v2 <fact> Win.w.Visible() AT [40, 45] [60, 70] [1, +INF];",
    );
    let plan = found(&d, &p);
    let r = validate(&d, &p, &plan);
    assert!(r.is_valid(), "{r}");
    let toks = window_tokens(&plan);
    let shown: Vec<(&str, Option<&str>)> = toks
        .iter()
        .map(|(v, l, _, _)| (v.as_str(), l.as_deref()))
        .collect();
    assert_eq!(
        shown,
        [
            ("None", Some("n0")),
            ("Visible", Some("v1")),
            ("None", None),
            ("Visible", Some("v2"))
        ]
    );
    assert_eq!((toks[1].2, toks[1].3), (true, Interval::finite(20, 25)));
    assert_eq!((toks[2].2, toks[2].3), (true, Interval::finite(40, 45)));
    assert_eq!((toks[3].2, toks[3].3), (true, Interval::finite(60, 70)));
}

/// Two observations whose windows overlap are an error naming the later one (the front end
/// refuses them too: E0413 at `keen check`).
#[test]
fn overlapping_observations_are_an_error_with_the_observation_named() {
    let (d, p) = load_moved(
        EXT,
        "v1 <fact> Win.w.Visible() AT [0, 0] [20, 30] [1, +INF];
         v2 <fact> Win.w.Visible() AT [40, 45] [50, 60] [1, +INF];",
        "v2",
        Interval::finite(10, 15),
    );
    let (label, after, why) = layout_error(&d, &p);
    assert_eq!((label.as_str(), after.as_deref()), ("v2", Some("v1")));
    assert!(why.contains("overlaps"), "{why}");
}

/// `Visible` cannot follow `Visible`, and nature's `None` needs at least 1: a gap of nothing
/// between them cannot be filled (the front end refuses it too: E0415).
#[test]
fn a_gap_no_transition_path_can_fill_is_an_error() {
    let (d, p) = load_moved(
        EXT,
        "v1 <fact> Win.w.Visible() AT [0, 0] [20, 20] [20, 20];
         v2 <fact> Win.w.Visible() AT [25, 25] [50, 60] [1, +INF];",
        "v2",
        Interval::finite(20, 20),
    );
    let (label, after, why) = layout_error(&d, &p);
    assert_eq!((label.as_str(), after.as_deref()), ("v2", Some("v1")));
    assert!(why.contains("no path"), "{why}");
}

/// Fillers are nature's undeclared behaviour: a rule that needs `Win.w.None()` cannot unify
/// with the filler before `v1` (nature might as well show `Visible` there first), so no plan.
#[test]
fn rules_never_rely_on_natures_fillers() {
    let ddl = EXT.replace(
        "COMPONENT Cam {FLEXIBLE c(primitive)} : CamType; }",
        "COMPONENT Cam {FLEXIBLE c(primitive)} : CamType;
         SYNCHRONIZE Cam.c { VALUE Shoot() { w Win.w.None(); DURING [0, +INF] [0, +INF] w; } } }",
    );
    let (d, p) = load(
        &ddl,
        "v1 <fact> Win.w.Visible() AT [30, 30] [100, 100] [70, 70];
         g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5];",
    );
    match plan(&d, &p, &Options::default()) {
        Ok(Outcome::Exhausted { .. }) => {}
        other => panic!("expected no plan, got {other:?}"),
    }
}

/// The validator on its own: a filler whose link narrows the declared window of the next
/// observation (nature promised the whole [40, 45]) is rejected.
#[test]
fn the_validator_rejects_a_filler_that_narrows_natures_promise() {
    let (d, p) = load(
        EXT,
        "n0 <fact> Win.w.None() AT [0, 0] [10, 10] [10, 10];
         v1 <fact> Win.w.Visible() AT [10, 10] [20, 25] [1, +INF];
         v2 <fact> Win.w.Visible() AT [40, 45] [60, 70] [1, +INF];",
    );
    let mut plan = found(&d, &p);
    let filler = plan
        .tokens()
        .find(|t| t.role == TokenRole::Observation && t.label.is_none())
        .unwrap()
        .clone();
    link_to_mut(&mut plan, filler.end).bounds = Interval::finite(42, 42);
    plan.refresh_windows().unwrap();
    let r = validate(&d, &p, &plan);
    assert!(!r.is_valid(), "{r}");
}

/// The validator on its own: a rule may rely on a labelled observation only when the problem
/// declares it; a filler given a label is not one.
#[test]
fn the_validator_rejects_a_filler_passed_off_as_a_declared_observation() {
    let (d, p) = load(
        EXT,
        "v1 <fact> Win.w.Visible() AT [10, 10] [100, 100] [90, 90];",
    );
    let mut plan = found(&d, &p);
    let tl = plan.timelines.iter_mut().find(|t| t.external).unwrap();
    tl.tokens[0].label = Some("n0".into());
    let r = validate(&d, &p, &plan);
    assert!(!r.is_valid(), "{r}");
}

/// A first observation that may start at the origin or later: pinning it at the origin would
/// narrow nature's promise (before, the planner did that), and nature's `None` cannot last 0,
/// so no single link states it: an error naming it.
#[test]
fn a_first_start_window_holding_the_origin_and_more_is_an_error() {
    let (d, p) = load(
        EXT,
        "v1 <fact> Win.w.Visible() AT [0, 10] [100, 100] [90, 100];",
    );
    let (label, after, why) = layout_error(&d, &p);
    assert_eq!((label.as_str(), after), ("v1", None));
    assert!(why.contains("holds the origin"), "{why}");
}

/// The validator on its own: a first observation started at the origin states only a start
/// window of exactly the origin.
#[test]
fn the_validator_rejects_a_first_observation_pinned_at_the_origin() {
    let (d, p) = load(
        EXT,
        "v1 <fact> Win.w.Visible() AT [0, 0] [100, 100] [100, 100];",
    );
    let plan = found(&d, &p);
    assert!(validate(&d, &p, &plan).is_valid());
    let (_, wider) = load_moved(
        EXT,
        "v1 <fact> Win.w.Visible() AT [0, 0] [100, 100] [100, 100];",
        "v1",
        Interval::finite(0, 10),
    );
    let r = validate(&d, &wider, &plan);
    assert!(!r.is_valid(), "{r}");
}

/// Nothing is stated after the last observation: the timeline ends with it (no rule may rely
/// on what nature does next, and a filler there would need an unbounded link).
#[test]
fn nothing_is_stated_after_the_last_observation() {
    let (d, p) = load(
        EXT,
        "v1 <fact> Win.w.Visible() AT [10, 10] [50, 50] [40, 40];",
    );
    let plan = found(&d, &p);
    assert!(validate(&d, &p, &plan).is_valid());
    let toks = window_tokens(&plan);
    assert_eq!(toks.last().unwrap().1.as_deref(), Some("v1"));
    assert_eq!(toks.len(), 2);
}
