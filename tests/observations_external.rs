//! External timelines through the whole pipeline (issue 14, section 1): observations keep
//! their declared windows with nature's fillers in the gaps, and an external timeline without
//! observations is nature's and plays no role. Both DC routes must read them the same way.

mod support;

use domain_lang::source::SourceFile;
use keen::pipeline::{render_text, Only, Pipeline, PipelineOptions, PipelineReport};
use planner::plan::TokenRole;
use support::assert_planned_and_agreed as planned_and_agreed;

/// The reproducer domain: a window `Win.w` nature opens and closes, and a camera.
const EXT: &str = include_str!("../planner/tests/data/observations/ext.ddl");

/// `Visible` declared on [10, 100]: the gap [0, 10] before it is nature's.
const EXTP: &str = "PROBLEM EXTP (DOMAIN EXT) { v1 <fact> Win.w.Visible() AT [10, 10] [100, 100] [90, 90];
  c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];  g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5]; }";

fn run(domain: &str, problem: &str) -> PipelineReport {
    let opts = PipelineOptions {
        only: Some(Only::Dc),
        max_states: 20_000,
        ..PipelineOptions::default()
    };
    Pipeline::new(opts).run_sources(
        &SourceFile::new("ext.ddl", domain),
        &SourceFile::new("problem.pdl", problem),
    )
}

/// The reproducer: before, the first observation was tied to the origin and the plan
/// broke its own problem (validator: "BUG", exit 1); then it was refused. Now nature fills
/// [0, 10] with `None` and both routes judge the plan DC.
#[test]
fn an_observation_keeps_its_declared_window_with_natures_filler_before_it() {
    let r = run(EXT, EXTP);
    planned_and_agreed(&r);
    let plan = r.found_plan().expect("a plan");
    let win = plan.timelines.iter().find(|t| t.external).unwrap();
    let shown: Vec<(&str, Option<&str>)> = win
        .tokens
        .iter()
        .map(|t| (t.value.as_str(), t.label.as_deref()))
        .collect();
    assert_eq!(shown, [("None", None), ("Visible", Some("v1"))]);
    assert!(win.tokens.iter().all(|t| t.role == TokenRole::Observation));
    let v1 = &win.tokens[1];
    assert_eq!(
        (v1.start_window.to_string(), v1.end_window.to_string()),
        ("[10, 10]".to_string(), "[100, 100]".to_string())
    );
}

/// An external timeline with no observation at all: nature's, unconstrained, and nothing in
/// the plan may rely on it. Before, the game's lane for it could never finish (the game lost)
/// while the native check said DC: "BUG", exit 1.
#[test]
fn an_external_timeline_without_observations_plays_no_role() {
    let r = run(EXT, "PROBLEM EXTP (DOMAIN EXT) { }");
    planned_and_agreed(&r);
    let plan = r.found_plan().expect("a plan");
    assert!(plan
        .timelines
        .iter()
        .any(|t| t.external && t.tokens.is_empty()));
}

/// A rule that needs the window cannot use an unobserved timeline: nature promises nothing
/// there, so there is no plan (not a plan that assumes a `Visible` nature never promised).
#[test]
fn a_rule_on_an_unobserved_external_timeline_has_no_plan() {
    let domain = EXT.replace(
        "COMPONENT Cam {FLEXIBLE c(primitive)} : CamType; }",
        "COMPONENT Cam {FLEXIBLE c(primitive)} : CamType;
         SYNCHRONIZE Cam.c { VALUE Shoot() { w Win.w.Visible(); DURING [0, +INF] [0, +INF] w; } } }",
    );
    let r = run(
        &domain,
        "PROBLEM EXTP (DOMAIN EXT) { g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5]; }",
    );
    assert_eq!(r.exit_code(), 1, "{}", render_text(&r));
    assert!(r.found_plan().is_none(), "{}", render_text(&r));
}
