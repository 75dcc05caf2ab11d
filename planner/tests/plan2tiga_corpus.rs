//! The plan2tiga example plans of the corpus load unchanged, export, and re-import identically.

mod common;

use planner::plan::{Controllability, TokenRole};
use planner::plan2tiga;
use planner::time::Interval;

fn load(name: &str) -> Option<planner::plan::Plan> {
    let dir = common::corpus()?;
    let text = std::fs::read_to_string(dir.join("ddl3").join(name))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    Some(plan2tiga::parse(&text).unwrap_or_else(|e| panic!("{name}:{e}")))
}

#[test]
fn plan_paper_loads() {
    let Some(p) = load("plans__plan-paper") else {
        return;
    };
    p.check_well_formed().unwrap();
    assert_eq!(p.horizon, 350);
    assert_eq!(p.timelines.len(), 2);
    let pm = &p.timelines[0];
    assert_eq!(
        (pm.name.as_str(), pm.tokens.len(), pm.external),
        ("pm", 9, false)
    );
    assert_eq!(pm.tokens[2].display_value(), "earth(3.0, pippo)");
    assert_eq!(
        pm.tokens[7].controllability,
        Controllability::Uncontrollable
    );
    assert_eq!(pm.tokens[8].end_window, Interval::finite(350, 350));
    assert_eq!(pm.tokens[1].start_window, Interval::finite(10, 20));
    let gv = &p.timelines[1];
    assert!(gv.external && gv.tokens.len() == 6);
    assert!(gv.tokens.iter().all(|t| t.role == TokenRole::Observation
        && t.controllability == Controllability::Uncontrollable));
    // 5 relations, 2 of them referring to the observation timeline, one to the origin.
    assert_eq!(p.relations.len(), 5);
    let text = plan2tiga::export(&p).unwrap();
    assert_eq!(
        plan2tiga::export(&plan2tiga::parse(&text).unwrap()).unwrap(),
        text
    );
}

#[test]
fn non_dc_loads() {
    let Some(p) = load("plans__nonDC") else {
        return;
    };
    p.check_well_formed().unwrap();
    assert_eq!(p.horizon, 100);
    assert_eq!(p.timelines[0].tokens.len(), 3);
    assert_eq!(p.timelines[1].tokens.len(), 3);
    assert_eq!(p.network.contingents.len(), 2 + 3);
    let text = plan2tiga::export(&p).unwrap();
    let q = plan2tiga::parse(&text).unwrap();
    assert_eq!(
        (&q.network.requirements, &q.network.contingents),
        (&p.network.requirements, &p.network.contingents)
    );
    assert_eq!(plan2tiga::export(&q).unwrap(), text);
}
