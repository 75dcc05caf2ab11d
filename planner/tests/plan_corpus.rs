//! The planner on the corpus domains without resources and on problems/satellite: every
//! returned plan is validated by the independent validator; resources are rejected clearly.

mod common;

use std::path::Path;
use std::time::Duration;

use planner::search::{plan, Options, Outcome, PlanningError};
use planner::temporal::Semantics;
use planner::validate::validate;

fn run(ddl: &Path, pdl: &Path) -> Result<Outcome, PlanningError> {
    run_with(ddl, pdl, false)
}

fn run_with(ddl: &Path, pdl: &Path, allow_non_dc: bool) -> Result<Outcome, PlanningError> {
    run_opts(ddl, pdl, allow_non_dc, false)
}

fn run_opts(
    ddl: &Path,
    pdl: &Path,
    allow_non_dc: bool,
    complete_timelines: bool,
) -> Result<Outcome, PlanningError> {
    run_in(
        ddl,
        pdl,
        allow_non_dc,
        complete_timelines,
        Semantics::Standard,
    )
}

fn run_in(
    ddl: &Path,
    pdl: &Path,
    allow_non_dc: bool,
    complete_timelines: bool,
    semantics: Semantics,
) -> Result<Outcome, PlanningError> {
    let d = std::fs::read_to_string(ddl).unwrap();
    let p = std::fs::read_to_string(pdl).unwrap();
    let (domain, problem) =
        domain_lang::lower::load(&d, Some(&p)).unwrap_or_else(|e| panic!("{}: {e}", pdl.display()));
    let problem = problem.expect("problem");
    let opts = Options {
        time_limit: Some(Duration::from_secs(5)),
        allow_non_dc,
        complete_timelines,
        semantics,
        ..Options::default()
    };
    let out = plan(&domain, &problem, &opts)?;
    if let Outcome::Found { plan, .. } = &out {
        let report = validate(&domain, &problem, plan);
        assert!(report.is_valid(), "{}:\n{report}\n{plan}", pdl.display());
    }
    Ok(out)
}

fn summary(o: &Result<Outcome, PlanningError>) -> String {
    match o {
        Ok(Outcome::Found { dc, stats, .. }) => format!("found dc={dc} nodes={}", stats.nodes),
        Ok(Outcome::Exhausted {
            non_dc_candidate,
            stats,
        }) => format!("exhausted non_dc={non_dc_candidate} nodes={}", stats.nodes),
        Ok(Outcome::Limit { which, .. }) => format!("limit {which}"),
        Err(e) => format!("error {e}"),
    }
}

#[test]
fn corpus_problems() {
    let Some(dir) = common::corpus() else { return };
    let dir = dir.join("ddl3");
    // GOAC's `trex_external` activities are nature's (docs/ddl3.md §5), and its rules end a
    // mission token exactly when an activity ends (`CONTAINS [0, +INF] [0, 0]`): DC only when
    // the controller may react at the instant (the paper's UPPAAL-TIGA semantics).
    use Semantics::{InstantaneousReaction as Inst, Standard as Std};
    let cases = [
        (
            "goac__goac.ddl",
            "goac__goac-1g-1wind.pdl",
            Inst,
            "found dc=true",
        ),
        (
            "goac__goac.ddl",
            "goac__goac-2g-1wind.pdl",
            Inst,
            "found dc=true",
        ),
        (
            "goac__goac.ddl",
            "goac__goac-1g-1wind.pdl",
            Std,
            "exhausted non_dc=true",
        ),
        // With open tails (PLATINUm's rule) the window timeline's last token binds nothing,
        // so g1 has a DC plan; completed timelines do not (satellite_non_dc_plans_on_request).
        (
            "satellite__dc__satellite_u10.ddl",
            "satellite__dc__satellite_u10_g1.pdl",
            Std,
            "found dc=true",
        ),
        (
            "europa-rover__europa-rover-2task.ddl",
            "europa-rover__europa-rover-2task.pdl",
            Std,
            "found dc=true",
        ),
        (
            "AIJ_EXP_FbT__AIJ_EXP_T10_S20_U10.ddl",
            "AIJ_EXP_FbT__AIJ_EXP_T10_S20_U10.pdl",
            Std,
            "found dc=true",
        ),
    ];
    let mut report = Vec::new();
    for (d, p, semantics, _) in cases {
        let o = run_in(&dir.join(d), &dir.join(p), false, false, semantics);
        report.push(format!("{p} ({}): {}", semantics.name(), summary(&o)));
    }
    eprintln!("{}", report.join("\n"));
    for ((_, p, _, want), got) in cases.iter().zip(&report) {
        assert!(got.contains(want), "{p}: expected {want}, got {got}");
    }
}

/// Its facts end at 500 with the horizon at 100: facts are given, so the problem is malformed
/// (PLATINUm rejects it when it sets the problem up), not planned past the horizon.
#[test]
fn gecko_2g_states_facts_outside_its_horizon() {
    let Some(dir) = common::corpus() else { return };
    let dir = dir.join("ddl3");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let e = domain_lang::lower::load(
        &read("gecko__gecko.ddl"),
        Some(&read("gecko__gecko_2g.pdl")),
    )
    .expect_err("facts outside the horizon");
    let shown = e.to_string();
    assert!(shown.contains("E0412") && shown.contains("`f2`"), "{shown}");
}

/// PLATINUm's `dc` satellite problems are DC when timelines' tails stay open (PLATINUm's
/// rule); filled to the horizon (`complete_timelines`) they are not, and a non-DC plan is
/// returned only on request.
#[test]
fn satellite_non_dc_plans_on_request() {
    let Some(dir) = common::corpus() else { return };
    let dir = dir.join("ddl3");
    for g in ["g1", "g3"] {
        let (ddl, pdl) = (
            dir.join("satellite__dc__satellite_u10.ddl"),
            dir.join(format!("satellite__dc__satellite_u10_{g}.pdl")),
        );
        let o = run_opts(&ddl, &pdl, true, true);
        assert!(
            summary(&o).starts_with("found dc=false"),
            "{g}: {}",
            summary(&o)
        );
        let o = run_opts(&ddl, &pdl, false, false);
        assert!(
            summary(&o).starts_with("found dc=true"),
            "{g}: {}",
            summary(&o)
        );
    }
}

#[test]
fn problems_satellite() {
    let dir = common::workspace_root().join("problems/satellite");
    let mut got = Vec::new();
    for p in [
        "one-target.pdl",
        "two-targets.pdl",
        "three-targets-uncertain-window.pdl",
    ] {
        got.push(format!(
            "{p}: {}",
            summary(&run(&dir.join("satellite.ddl"), &dir.join(p)))
        ));
    }
    eprintln!("{}", got.join("\n"));
    assert!(got.iter().all(|g| g.contains("found dc=true")), "{got:?}");
}
