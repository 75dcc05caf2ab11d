//! Facts on uncontrollable values through the whole pipeline (issue 14, section 1): a fact's
//! end window narrower than its duration's spread is nature's promise (search module docs,
//! *Facts*); both DC routes must read the link from the origin the same way.

mod support;

use domain_lang::source::SourceFile;
use keen::pipeline::{Only, Pipeline, PipelineOptions};

/// PLATINUm's satellite ground-station window (`domains/satellite/icaps20`): `_Visible`
/// lasts [35, 50], the fact ends it in [90, 95], after a controllable `NotVisible`.
const WINDOW: &str = "DOMAIN W { TEMPORAL_MODULE tm = [0, 200], 200;
  COMP_TYPE SingletonStateVariable WindowType (_Visible(), NotVisible()) {
    VALUE _Visible() [35, 50] MEETS { NotVisible(); }
    VALUE NotVisible() [1, +INF] MEETS { _Visible(); } }
  COMPONENT GroundStation {FLEXIBLE visibility(primitive)} : WindowType; }";

const FACTS: &str = "PROBLEM P (DOMAIN W) {
  f1 <fact> GroundStation.visibility.NotVisible() AT [0, 0] [40, 58] [40, 58];
  f2 <fact> GroundStation.visibility._Visible() AT [40, 58] [90, 95] [35, 50];
  f3 <fact> GroundStation.visibility.NotVisible() AT [90, 95] [200, 200] [1, +INF]; }";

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
