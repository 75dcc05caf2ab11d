//! Facts on uncontrollable values through the whole pipeline (issue 14, section 1): a fact's
//! end window narrower than its duration's spread is nature's promise (search module docs,
//! *Facts*); both DC routes must read the link from the origin the same way.

mod support;

use domain_lang::source::SourceFile;
use keen::pipeline::{Only, Pipeline, PipelineOptions};

/// PLATINUm's satellite ground-station window (`domains/satellite/icaps20`): `_Visible`
/// lasts [35, 50], the fact ends it in [90, 95], after a controllable `NotVisible`.
const WINDOW: &str = include_str!("../planner/tests/data/facts/window.ddl");

const FACTS: &str = include_str!("../planner/tests/data/facts/window.pdl");

/// Before, the window was the controller's obligation on a contingent end: no DC plan.
#[test]
fn a_narrow_window_on_an_uncontrollable_fact_is_dc_by_both_routes() {
    let opts = PipelineOptions {
        only: Some(Only::Dc),
        ..PipelineOptions::default()
    };
    let r = Pipeline::new(opts).run_sources(
        &SourceFile::new("w.ddl", WINDOW),
        &SourceFile::new("w.pdl", FACTS),
    );
    support::assert_planned_and_agreed(&r);
}
