//! Restarts (`Options::restart_nodes`): runs with growing node budgets and a fixed sequence
//! of seeds keep every answer of one run: a plan is validated, an exhausted run still proves
//! that none exists, the overall node limit is honoured, and the same input and seed give
//! the same plan.

use domain_lang::model::{Domain, Problem};
use planner::search::{plan, Options, Outcome};
use planner::validate::validate;

/// A camera that takes `shots` pictures of 10 each, with a pause of at least 1 between them,
/// in a horizon of `horizon`.
fn camera(shots: usize, horizon: u32) -> (Domain, Problem) {
    let ddl = format!(
        "DOMAIN CAM {{ TEMPORAL_MODULE tm = [0, {horizon}], 100;
  PAR_TYPE NumericParameterType pic = [0, 100];
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot(pic)) {{
    VALUE Idle() [1, +INF] MEETS {{ Shoot(?p); }}  VALUE Shoot(?p) [10, 10] MEETS {{ Idle(); }} }}
  COMPONENT Cam {{FLEXIBLE c(primitive)}} : CamType; }}"
    );
    let goals: String = (0..shots)
        .map(|i| {
            format!(
                "g{i} <goal> Cam.c.Shoot(?p{i} = {i}) AT [0, {horizon}] [0, {horizon}] [10, 10];\n"
            )
        })
        .collect();
    let pdl = format!(
        "PROBLEM P (DOMAIN CAM) {{ c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];\n{goals} }}"
    );
    let (d, p) = domain_lang::lower::load(&ddl, Some(&pdl)).expect("the model loads");
    (d, p.expect("a problem"))
}

fn opts(restart_nodes: Option<u64>, node_limit: Option<u64>) -> Options {
    Options {
        restart_nodes,
        node_limit,
        ..Options::default()
    }
}

#[test]
fn a_plan_found_after_restarts_is_valid_and_deterministic() {
    let (d, p) = camera(4, 100);
    let run = || match plan(&d, &p, &opts(Some(1), None)).expect("no planning error") {
        Outcome::Found { plan, stats, .. } => (plan, stats.nodes),
        other => panic!("expected a plan, got {other:?}"),
    };
    let (a, nodes) = run();
    assert!(
        nodes > 1,
        "the first budget of one node cannot have sufficed"
    );
    let r = validate(&d, &p, &a);
    assert!(r.is_valid(), "{r}");
    let (b, _) = run();
    assert_eq!(
        serde_json::to_string(&*a).unwrap(),
        serde_json::to_string(&*b).unwrap()
    );
}

/// Four pictures need at least 4 × 10 + 4 × 1 time: no plan within 40, and a run that
/// exhausts its space proves it, whatever budgets came before.
#[test]
fn an_exhausted_run_still_proves_that_no_plan_exists() {
    let (d, p) = camera(4, 40);
    for restart in [None, Some(1), Some(3)] {
        match plan(&d, &p, &opts(restart, None)).expect("no planning error") {
            Outcome::Exhausted { .. } => {}
            other => panic!("restarts {restart:?}: expected exhaustion, got {other:?}"),
        }
    }
}

#[test]
fn the_overall_node_limit_binds_across_runs() {
    let (d, p) = camera(4, 40);
    match plan(&d, &p, &opts(Some(1), Some(5))).expect("no planning error") {
        Outcome::Limit { which, stats } => {
            assert_eq!(which, "node limit");
            assert!(stats.nodes <= 5, "{} nodes", stats.nodes);
        }
        other => panic!("expected the node limit, got {other:?}"),
    }
}
