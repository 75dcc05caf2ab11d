//! Timeline coverage through the pipeline and the CLI (issue 20): by default a planned
//! timeline's head and tail stay open (PLATINUm's rule); `keen plan --complete-timelines`
//! keeps keen's former rule. Both DC routes must read open heads and tails the same way: the
//! game's lane waits in `init` before its first start and is `done` after its last end, and
//! its StateVar checks only the tokens there are.

mod support;

use domain_lang::source::SourceFile;
use keen::pipeline::{render_text, Only, Pipeline, PipelineOptions, PipelineReport};

/// The icaps20 satellite shape: `Earth` must lie DURING the orbit's `Int` (ending at 70), and
/// only another `Earth`, which needs another `Int`, could follow it to the horizon.
const COV: &str = "DOMAIN COV {
  TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable OrbitType (Peri(), Int()) {
    VALUE Peri() [1, +INF] MEETS { Int(); }
    VALUE Int() [1, +INF] MEETS { Peri(); } }
  COMP_TYPE SingletonStateVariable PointType (Earth(), Slew()) {
    VALUE Earth() [1, +INF] MEETS { Slew(); }
    VALUE Slew() [5, 5] MEETS { Earth(); } }
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }
    VALUE <u> Shoot() [2, 30] MEETS { Idle(); } }
  COMPONENT Orbit {FLEXIBLE orbit(uncontrollable)} : OrbitType;
  COMPONENT Point {FLEXIBLE pointing(primitive)} : PointType;
  COMPONENT Cam {FLEXIBLE cam(primitive)} : CamType;
  SYNCHRONIZE Point.pointing {
    VALUE Earth() { o Orbit.orbit.Int(); DURING [0, +INF] [0, +INF] o; } }
}";

const ORBIT: &str = "f1 <fact> Orbit.orbit.Peri() AT [0, 0] [30, 30] [30, 30];
  f2 <fact> Orbit.orbit.Int() AT [30, 30] [70, 70] [40, 40];
  f3 <fact> Orbit.orbit.Peri() AT [70, 70] [100, 100] [30, 30];";

/// `Earth` between 30 and 70 on a timeline open before and after it; `Cam` has no token.
fn pointing() -> String {
    format!(
        "PROBLEM COVP (DOMAIN COV) {{ {ORBIT}
  g1 <goal> Point.pointing.Earth() AT [0, 100] [0, 100] [1, 100]; }}"
    )
}

/// An uncontrollable `Shoot` that ends the camera's timeline (an open tail after a contingent
/// end): started in [10, 20], nature ends it within [2, 30]; `end` is its end window.
fn shoot(end: &str) -> String {
    format!(
        "PROBLEM COVS (DOMAIN COV) {{ {ORBIT}
  g1 <goal> Cam.cam.Shoot() AT [10, 20] {end} [2, 30]; }}"
    )
}

fn run(problem: &str, allow_non_dc: bool) -> PipelineReport {
    let opts = PipelineOptions {
        only: Some(Only::Dc),
        allow_non_dc,
        ..PipelineOptions::default()
    };
    Pipeline::new(opts).run_sources(
        &SourceFile::new("cov.ddl", COV),
        &SourceFile::new("cov.pdl", problem),
    )
}

/// Planned and valid; returns the native verdict after checking that the game agrees.
fn verdicts_agree(r: &PipelineReport) -> bool {
    let text = render_text(r);
    assert!(r.errors.is_empty(), "{text}");
    assert!(r.validation.as_ref().is_some_and(|v| v.valid), "{text}");
    let native = r
        .native_dc
        .as_ref()
        .expect("native verdict")
        .dynamically_controllable;
    assert_eq!(
        r.game_dc.as_ref().and_then(|g| g.agrees),
        Some(true),
        "{text}"
    );
    native
}

#[test]
fn an_open_head_and_tail_are_dc_by_both_routes() {
    let r = run(&pointing(), false);
    assert!(verdicts_agree(&r), "{}", render_text(&r));
    let plan = r.found_plan().expect("a plan");
    assert!(!plan.complete_timelines);
    let point = plan
        .timelines
        .iter()
        .find(|t| t.name == "pointing")
        .unwrap();
    assert_eq!(point.tokens.len(), 1);
    assert!(point.tokens[0].start_window.lb > planner::time::Bound::Finite(0));
    assert!(plan
        .timelines
        .iter()
        .find(|t| t.name == "cam")
        .unwrap()
        .tokens
        .is_empty());
}

#[test]
fn a_contingent_last_end_is_judged_the_same_by_both_routes() {
    // Nature may take 30 from a start in [10, 20]: an end window up to 60 holds every case.
    let r = run(&shoot("[0, 60]"), false);
    assert!(verdicts_agree(&r), "{}", render_text(&r));
    // Up to 35 it does not (the goal starts at 10 at the earliest): consistent (nature may be
    // quick) but not DC, by both routes.
    let r = run(&shoot("[0, 35]"), true);
    assert!(!verdicts_agree(&r), "{}", render_text(&r));
}

fn keen(args: &[&str]) -> (i32, String) {
    let (code, stdout, _) = support::keen_text(args);
    (code, stdout)
}

#[test]
fn complete_timelines_on_request_and_in_the_plan_file() {
    let dir = support::fresh_dir("cli_complete_timelines");
    let (ddl, pdl, out) = (
        dir.join("cov.ddl"),
        dir.join("cov.pdl"),
        dir.join("plan.json"),
    );
    std::fs::write(&ddl, COV).unwrap();
    std::fs::write(&pdl, pointing()).unwrap();
    let (ddl, pdl, out) = (
        ddl.display().to_string(),
        pdl.display().to_string(),
        out.display().to_string(),
    );
    let (code, text) = keen(&[
        "plan",
        "--domain",
        &ddl,
        "--problem",
        &pdl,
        "--only",
        "verify",
        "--out",
        &out,
    ]);
    assert_eq!(code, 0, "{text}");
    let json = std::fs::read_to_string(&out).unwrap();
    assert!(json.contains("\"complete_timelines\": false"), "{json}");
    let (code, text) = keen(&[
        "verify",
        "--domain",
        &ddl,
        "--problem",
        &pdl,
        "--plan",
        &out,
    ]);
    assert_eq!(code, 0, "{text}");
    // The same plan read under the rule of old plan files (no field: complete) is invalid.
    std::fs::write(&out, json.replace("\"complete_timelines\": false,", "")).unwrap();
    let (code, text) = keen(&[
        "verify",
        "--domain",
        &ddl,
        "--problem",
        &pdl,
        "--plan",
        &out,
        "--dc",
        "native",
    ]);
    assert_eq!(code, 1, "{text}");
    let (code, text) = keen(&[
        "plan",
        "--domain",
        &ddl,
        "--problem",
        &pdl,
        "--only",
        "verify",
        "--complete-timelines",
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("no plan"), "{text}");
}
