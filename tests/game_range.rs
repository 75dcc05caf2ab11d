//! Issue #19, defect 1, in the pipeline: big horizons. A plan whose timed game fits tga's
//! constant range (`tga::bound::MAX_CONSTANT`, after the encoding's scaling) is decided by
//! both routes. (Past the range the pipeline reports the game route unknown within limits;
//! no plan reaches it today: the DDL caps magnitudes at 10^15, and more than 72 ticks per unit
//! needs a chain of 36 contingent links, which the planner does not produce.)

use domain_lang::source::SourceFile;
use keen::pipeline::{render_text, Pipeline, PipelineOptions, PipelineReport, Stage, StageStatus};
use std::time::Duration;
use tga::bound::MAX_CONSTANT;
use tga::game::Verdict;

/// One timeline: `Idle`, then `depth` values of nature's, each lasting 1 to `step` units, then
/// `Done`, whose start is due by the horizon. The encoding scales every bound by
/// `2·depth + 1` ticks per unit (one ε per contingent link of the chain), so the deadline
/// becomes `(2·depth + 1)·horizon` in the game.
fn run(horizon: i64, depth: usize, step: i64, optimal: bool) -> PipelineReport {
    let names: Vec<String> = (0..depth).map(|k| format!("M{k}")).collect();
    let mut values = String::from("\t\tVALUE Idle() [1, +INF]\n");
    let first = names.first().map_or("Done", String::as_str);
    values.push_str(&format!("\t\tMEETS {{ {first}(); }}\n"));
    for (k, n) in names.iter().enumerate() {
        let next = names.get(k + 1).map_or("Done", String::as_str);
        values.push_str(&format!(
            "\t\tVALUE <u> {n}() [1, {step}]\n\t\tMEETS {{ {next}(); }}\n"
        ));
    }
    values.push_str("\t\tVALUE Done() [1, +INF]\n\t\tMEETS { Idle(); }\n");
    let all: Vec<String> = std::iter::once("Idle()".to_string())
        .chain(names.iter().map(|n| format!("{n}()")))
        .chain(std::iter::once("Done()".to_string()))
        .collect();
    let d = format!(
        "DOMAIN CHAIN {{
\tTEMPORAL_MODULE temporal_module = [0, {horizon}], 100;
\tCOMP_TYPE SingletonStateVariable ArmType ({})
\t{{
{values}\t}}
\tCOMPONENT Arm {{FLEXIBLE arm(primitive)}} : ArmType;
}}
",
        all.join(", ")
    );
    let p = format!(
        "PROBLEM CHAIN_P (DOMAIN CHAIN)
{{
\ta0 <fact> Arm.arm.Idle() AT [0, 0] [1, +INF] [1, +INF];
\tg <goal> Arm.arm.Done() AT [0, {horizon}] [1, +INF] [1, +INF];
}}
"
    );
    Pipeline::new(PipelineOptions {
        game_timeout: Some(Duration::from_secs(600)),
        max_states: 1_500,
        optimal,
        ..PipelineOptions::default()
    })
    .run_sources(
        &SourceFile::new("chain.ddl", d),
        &SourceFile::new("chain.pdl", p),
    )
}

/// The largest horizon the DDL accepts.
const DDL_MAX: i64 = 1_000_000_000_000_000;

#[test]
fn horizons_up_to_1e15_are_decided_by_both_routes() {
    // The game's deadline is (2·depth + 1)·horizon: 5·10^15 and 3.5·10^15 here, far past the
    // old ±2^28, within MAX_CONSTANT.
    for (horizon, depth) in [(1_000i64, 1), (1 << 30, 3), (DDL_MAX, 2), (DDL_MAX / 2, 3)] {
        assert!((2 * depth as i64 + 1) * horizon <= MAX_CONSTANT);
        let r = run(horizon, depth, 10, true);
        assert_eq!(r.exit_code(), 0, "horizon {horizon}: {}", render_text(&r));
        assert!(r.errors.is_empty(), "horizon {horizon}: {:?}", r.errors);
        for stage in [Stage::DcGame, Stage::Optimal] {
            assert_eq!(r.stage(stage).unwrap().status, StageStatus::Ok, "{stage:?}");
        }
        let g = r.game_dc.as_ref().expect("the game ran");
        assert_eq!(
            (g.verdict, g.agrees),
            (Verdict::Winning, Some(true)),
            "{horizon}, {depth}"
        );
    }
}
