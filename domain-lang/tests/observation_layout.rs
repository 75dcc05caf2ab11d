//! Static checks of the observations of external timelines (issue 14): observations that
//! overlap whatever times their windows take (E0413), gaps before or between them that no path
//! of the timeline's transitions can fill (E0415), and a last one that nothing can follow
//! before the horizon (W0415), each with its span.

use domain_lang::diagnostic::{Diagnostic, Severity};
use domain_lang::lower::analyze;

/// The issue's domain: `Win` external, `None [1, +INF]` and `Visible [1, +INF]` alternating;
/// `Sig` external too, `Low [3, 4]` → `High [2, 2]` → `Low`, `Off [1, 1]` with no
/// predecessor and no successor, and the chain `Start [1, 1]` → `Mid [2, 3]` → `End [1, 1]`.
const DOMAIN: &str = "DOMAIN EXT { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable WinType (None(), Visible()) {
    VALUE None() [1, +INF] MEETS { Visible(); }  VALUE Visible() [1, +INF] MEETS { None(); } }
  COMP_TYPE SingletonStateVariable SigType (Low(), High(), Off(), Start(), Mid(), End()) {
    VALUE Low() [3, 4] MEETS { High(); }  VALUE High() [2, 2] MEETS { Low(); }
    VALUE Off() [1, 1]
    VALUE Start() [1, 1] MEETS { Mid(); }  VALUE Mid() [2, 3] MEETS { End(); }
    VALUE End() [1, 1] }
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }  VALUE Shoot() [5, 5] MEETS { Idle(); } }
  COMPONENT Win {FLEXIBLE w(uncontrollable)} : WinType;
  COMPONENT Sig {FLEXIBLE s(uncontrollable)} : SigType;
  COMPONENT Cam {FLEXIBLE c(primitive)} : CamType; }";

fn problem_diagnostics(body: &str) -> (String, Vec<Diagnostic>) {
    let text = format!("PROBLEM EXTP (DOMAIN EXT) {{\n{body}\n}}");
    let a = analyze(DOMAIN, Some(&text));
    let domain_errors: Vec<_> = a
        .diagnostics
        .domain
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .collect();
    assert!(domain_errors.is_empty(), "{domain_errors:#?}");
    (text, a.diagnostics.problem)
}

fn layout(body: &str) -> (String, Vec<Diagnostic>) {
    let (text, ds) = problem_diagnostics(body);
    let ds = ds
        .into_iter()
        .filter(|d| ["E0413", "E0415", "W0415"].contains(&d.code))
        .collect();
    (text, ds)
}

#[test]
fn the_issues_reproducer_and_an_empty_external_timeline_are_fine() {
    let (_, ds) = problem_diagnostics(
        "v1 <fact> Win.w.Visible() AT [10, 10] [100, 100] [90, 90];
  c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5];",
    );
    assert!(ds.is_empty(), "{ds:#?}");
    let (_, ds) = problem_diagnostics("c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];");
    assert!(ds.is_empty(), "{ds:#?}");
}

#[test]
fn overlapping_observations_are_an_error_at_both() {
    let (text, ds) = layout(
        "v1 <fact> Win.w.Visible() AT [10, 10] [30, 30] [20, 20];
  v2 <fact> Win.w.None() AT [20, 25] [40, 40] [15, 20];",
    );
    assert_eq!(ds.len(), 1, "{ds:#?}");
    assert_eq!(ds[0].code, "E0413");
    assert!(ds[0].message.contains("`v1` and `v2`"), "{}", ds[0].message);
    assert!(ds[0].primary.span.text(&text).starts_with("v2 "));
    assert!(ds[0].secondary[0].span.text(&text).starts_with("v1 "));
}

#[test]
fn windows_that_allow_either_order_are_not_an_overlap() {
    let (_, ds) = layout(
        "v1 <fact> Win.w.Visible() AT [0, 50] [0, 60] [5, 5];
  v2 <fact> Win.w.Visible() AT [0, 50] [0, 60] [5, 5];",
    );
    assert!(ds.is_empty(), "{ds:#?}");
}

#[test]
fn a_gap_too_short_for_any_filler_is_an_error() {
    // Visible cannot meet Visible: a None must lie between, and it lasts at least 1.
    let (text, ds) = layout(
        "v1 <fact> Win.w.Visible() AT [10, 10] [20, 20] [10, 10];
  v2 <fact> Win.w.Visible() AT [20, 20] [30, 30] [10, 10];",
    );
    assert_eq!(ds.len(), 1, "{ds:#?}");
    assert_eq!(ds[0].code, "E0415");
    assert!(ds[0].primary.span.text(&text).starts_with("v2 "));
    assert!(
        ds[0].primary.message.contains("(`None`) lasts at least 1"),
        "{}",
        ds[0].primary.message
    );
    // One more time unit and nature can fill it.
    let (_, ds) = layout(
        "v1 <fact> Win.w.Visible() AT [10, 10] [20, 20] [10, 10];
  v2 <fact> Win.w.Visible() AT [21, 21] [30, 30] [9, 9];",
    );
    assert!(ds.is_empty(), "{ds:#?}");
}

#[test]
fn a_gap_longer_than_every_filling_is_an_error() {
    // Between Start and End only one Mid, which lasts at most 3.
    let (_, ds) = layout(
        "s1 <fact> Sig.s.Start() AT [0, 0] [1, 1] [1, 1];
  s2 <fact> Sig.s.End() AT [6, 6] [7, 7] [1, 1];",
    );
    assert_eq!(ds.len(), 2, "{ds:#?}");
    assert!(
        ds.iter().any(|d| d
            .primary
            .message
            .contains("last at most 3 together, but the gap is at least 5")),
        "{ds:#?}"
    );
    // End has no successor, and ends before the horizon.
    assert!(
        ds.iter().any(|d| d.message.contains("nothing can follow")),
        "{ds:#?}"
    );
    let (_, ds) = layout(
        "s1 <fact> Sig.s.Start() AT [0, 0] [1, 1] [1, 1];
  s2 <fact> Sig.s.End() AT [4, 4] [5, 5] [1, 1];
  s3 <fact> Sig.s.Low() AT [50, 50] [54, 54] [4, 4];",
    );
    // (End cannot meet Low: that gap is the one error.)
    assert_eq!(ds.len(), 1, "{ds:#?}");
    assert!(ds[0].message.contains("`s2` and `s3`"), "{ds:#?}");
    // The check is a necessary condition over the path's sums taken apart: between two Lows
    // the fillings last 2 (High) or 7 and more (High, Low, High, …), so a gap of exactly 5
    // has no layout, but min 2 ≤ 5 and the cycle's unbounded max are each possible: no error
    // (the planner finds none).
    let (_, ds) = layout(
        "s1 <fact> Sig.s.Low() AT [0, 0] [4, 4] [4, 4];
  s2 <fact> Sig.s.Low() AT [9, 9] [12, 12] [3, 3];",
    );
    assert!(ds.is_empty(), "{ds:#?}");
    // Low meets High at once, or through High, Low (5 at least): a gap of 1 fits neither.
    let (_, ds) = layout(
        "s1 <fact> Sig.s.Low() AT [0, 0] [4, 4] [4, 4];
  s2 <fact> Sig.s.High() AT [5, 5] [7, 7] [2, 2];",
    );
    assert_eq!(ds.len(), 1, "{ds:#?}");
    assert!(
        ds[0]
            .primary
            .message
            .contains("(`High`, `Low`) lasts at least 5, but the gap is at most 1"),
        "{}",
        ds[0].primary.message
    );
}

#[test]
fn a_value_that_can_only_meet_the_next_at_once_leaves_no_gap() {
    // Start meets Mid and nothing else leads there.
    let (_, ds) = layout(
        "s1 <fact> Sig.s.Start() AT [0, 0] [1, 1] [1, 1];
  s2 <fact> Sig.s.Mid() AT [3, 3] [5, 5] [2, 2];",
    );
    assert!(
        ds.iter()
            .any(|d| d.primary.message.contains("can only meet `Mid` at once")),
        "{ds:#?}"
    );
}

#[test]
fn values_that_cannot_follow_each_other_are_an_error() {
    let (_, ds) = layout(
        "s1 <fact> Sig.s.Low() AT [0, 0] [4, 4] [4, 4];
  s2 <fact> Sig.s.Off() AT [50, 50] [51, 51] [1, 1];",
    );
    let msgs: Vec<&str> = ds.iter().map(|d| d.primary.message.as_str()).collect();
    assert!(
        msgs.iter()
            .any(|m| m.contains("no path of transitions leads from `Low` to `Off`")),
        "{ds:#?}"
    );
}

#[test]
fn nothing_before_the_first_or_after_the_last_is_an_error() {
    // Off has no predecessor and no successor: it cannot start after the origin (an error),
    // and nature's timeline after it, before the horizon, is unknown (a warning).
    let (_, ds) = layout("s1 <fact> Sig.s.Off() AT [10, 10] [11, 11] [1, 1];");
    let msgs: Vec<(&str, &str)> = ds.iter().map(|d| (d.code, d.message.as_str())).collect();
    assert_eq!(ds.len(), 2, "{ds:#?}");
    assert!(
        msgs[0].0 == "E0415" && msgs[0].1.contains("nothing can precede"),
        "{msgs:?}"
    );
    assert!(
        msgs[1].0 == "W0415" && msgs[1].1.contains("nothing can follow"),
        "{msgs:?}"
    );
    // At the origin, and until the horizon: fine.
    let (_, ds) = layout("s1 <fact> Sig.s.Off() AT [0, 0] [100, 100] [1, +INF];");
    // (the duration window excludes Off's [1, 1]: E0411, not a layout error)
    assert!(ds.is_empty(), "{ds:#?}");
}
