//! The validator accepts the planner's plans and catches broken ones: each mutation of a valid
//! plan (drop a token, change a value, shift a window, break a succession, …) is reported with
//! the right kind of violation.

mod common;

use common::mutate::{contingent_of, find, renumber};
use planner::plan::Plan;
use planner::search::{plan, Options, Outcome};
use planner::time::{Bound, Interval};
use planner::validate::{validate, ViolationKind};

fn rover(
    name: &str,
) -> (
    domain_lang::model::Domain,
    domain_lang::model::Problem,
    Plan,
) {
    let dir = common::workspace_root().join("problems/rover").join(name);
    let d = std::fs::read_to_string(dir.join("rover.ddl")).unwrap();
    let p = std::fs::read_to_string(dir.join("rover.pdl")).unwrap();
    let (domain, problem) = domain_lang::lower::load(&d, Some(&p)).unwrap();
    let problem = problem.unwrap();
    // Complete timelines: several mutations below break the coverage of the horizon.
    let opts = Options {
        complete_timelines: true,
        ..Options::default()
    };
    let Outcome::Found { plan, .. } = plan(&domain, &problem, &opts).unwrap() else {
        panic!("{name} has a plan")
    };
    (domain, problem, *plan)
}

fn kinds(
    d: &domain_lang::model::Domain,
    p: &domain_lang::model::Problem,
    plan: &Plan,
) -> Vec<ViolationKind> {
    let r = validate(d, p, plan);
    eprintln!("{r}");
    r.violations.iter().map(|v| v.kind).collect()
}

#[test]
fn the_planners_plan_is_valid() {
    let (d, p, plan) = rover("p2-w2-f10");
    assert!(kinds(&d, &p, &plan).is_empty());
}

#[test]
fn dropping_the_goal_picture_is_caught() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "TakingPicture");
    // Replace the picture by a longer idle period: successions stay legal, the goal is gone.
    let cam = &mut plan.timelines[ti];
    let end = cam.tokens[k + 1].end;
    cam.tokens.remove(k + 1);
    cam.tokens.remove(k);
    cam.tokens[k - 1].end = end;
    renumber(&mut plan);
    let ks = kinds(&d, &p, &plan);
    assert!(ks.contains(&ViolationKind::Problem), "{ks:?}");
}

#[test]
fn changing_a_value_is_caught() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "GoingTo");
    plan.timelines[ti].tokens[k].value = "Flying".into();
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Value));
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "GoingTo");
    plan.timelines[ti].tokens[k].value = "At".into();
    plan.timelines[ti].tokens[k].controllability = planner::plan::Controllability::Controllable;
    let ks = kinds(&d, &p, &plan);
    assert!(ks.contains(&ViolationKind::Succession), "{ks:?}");
}

#[test]
fn changing_a_parameter_breaks_the_succession_constraint() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "GoingTo");
    // GoingTo(x, y) MEETS At(x1, y1) with ?x1 = ?x.
    plan.timelines[ti].tokens[k + 1].parameters[0] = planner::plan::ParamValue::Int(7);
    let ks = kinds(&d, &p, &plan);
    assert!(ks.contains(&ViolationKind::Succession), "{ks:?}");
    // An out-of-type parameter.
    let (d, p, mut plan) = rover("p1-w1-f10");
    plan.timelines[ti].tokens[k].parameters[0] = planner::plan::ParamValue::Int(1000);
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Value));
}

#[test]
fn shifting_a_window_is_caught() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "Communicating");
    let w = &mut plan.timelines[ti].tokens[k].start_window;
    w.lb = w.lb.checked_add(Bound::Finite(1)).unwrap();
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Window));
}

#[test]
fn loosening_a_synchronization_link_is_caught() {
    // Three windows: the last one does not reach the horizon alone, so the horizon and the
    // windows do not entail C5 without the rule's links (with one window reaching the horizon,
    // Communicating ending inside the horizon would be inside it anyway).
    let (d, p, mut plan) = rover("p1-w3-f10");
    // Remove every requirement link between Communicating and the Visible windows: the
    // network no longer entails C5 (communicate while visible).
    let (ti, k) = find(&plan, "Communicating");
    let c = plan.timelines[ti].tokens[k].clone();
    let visible: Vec<planner::plan::TimePointId> = plan
        .timelines
        .iter()
        .flat_map(|t| &t.tokens)
        .filter(|t| t.value == "Visible")
        .flat_map(|t| [t.start, t.end])
        .collect();
    let touches = |x: planner::plan::TimePointId, y: planner::plan::TimePointId| {
        ([c.start, c.end].contains(&x) && visible.contains(&y))
            || ([c.start, c.end].contains(&y) && visible.contains(&x))
    };
    plan.network.requirements.retain(|l| !touches(l.from, l.to));
    let ks = kinds(&d, &p, &plan);
    assert!(ks.contains(&ViolationKind::Synchronization), "{ks:?}");
}

#[test]
fn breaking_durations_and_contingency_is_caught() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    // Nature's range narrowed by the plan: the contingent link must be the value's [10, 20].
    contingent_of(&mut plan, "GoingTo").bounds = Interval::finite(10, 15);
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Duration));
    // Nature's duration turned into the executive's: the contingent link becomes a requirement.
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "GoingTo");
    let end = plan.timelines[ti].tokens[k].end;
    let i = plan
        .network
        .contingents
        .iter()
        .position(|l| l.contingent == end)
        .unwrap();
    let l = plan.network.contingents.remove(i);
    plan.network.time_points[end.index()].contingent = false;
    plan.network
        .requirements
        .push(planner::plan::RequirementLink {
            from: l.activation,
            to: l.contingent,
            bounds: l.bounds,
        });
    let ks = kinds(&d, &p, &plan);
    assert!(ks.contains(&ViolationKind::Duration), "{ks:?}");
}

#[test]
fn horizon_and_coverage_are_checked() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    plan.horizon += 10;
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Horizon));
    let (d, p, mut plan) = rover("p1-w1-f10");
    // Drop the last token of the camera timeline: it no longer reaches the horizon.
    let (ti, _) = find(&plan, "CamIdle");
    plan.timelines[ti].tokens.pop();
    renumber(&mut plan);
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Timeline));
    let (d, p, mut plan) = rover("p1-w1-f10");
    plan.timelines.remove(0);
    renumber(&mut plan);
    assert!(kinds(&d, &p, &plan).contains(&ViolationKind::Timeline));
}

#[test]
fn an_inconsistent_network_is_caught() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    let (ti, k) = find(&plan, "GoingTo");
    let t = plan.timelines[ti].tokens[k].clone();
    plan.network
        .requirements
        .push(planner::plan::RequirementLink {
            from: t.end,
            to: t.start,
            bounds: Interval::new(Bound::Finite(1), Bound::PosInf),
        });
    assert_eq!(kinds(&d, &p, &plan), vec![ViolationKind::Inconsistent]);
}

#[test]
fn observations_must_keep_natures_windows() {
    let (d, p, mut plan) = rover("p1-w1-f10");
    let link = contingent_of(&mut plan, "Visible");
    link.bounds = Interval::finite(
        link.bounds.lb.as_finite().unwrap() - 5,
        link.bounds.ub.as_finite().unwrap(),
    );
    let ks = kinds(&d, &p, &plan);
    assert!(
        ks.contains(&ViolationKind::Problem) || ks.contains(&ViolationKind::Window),
        "{ks:?}"
    );
}
