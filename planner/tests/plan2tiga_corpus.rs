//! The plan2tiga example plans of the corpus load unchanged, export, and re-import identically;
//! the syntax PLATINUm wrote (`tests/data/plan2tiga/`, small files of our own in each of its
//! variants) reads with its meaning; a plan in PLATINUm's naming binds to its domain.

mod common;

use planner::plan::{Controllability, Endpoint, ParamValue, Plan, TokenRef, TokenRole};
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

fn data(name: &str) -> String {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/plan2tiga")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn read_data(name: &str) -> Plan {
    let p = plan2tiga::parse(&data(name)).unwrap_or_else(|e| panic!("{name}:{e}"));
    p.check_well_formed()
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    p
}

/// The relation of `reason` from `(from, point)` to `(to, point)`, with its bounds.
fn relation(
    p: &Plan,
    reason: &str,
    from: (TokenRef, Endpoint),
    to: (TokenRef, Endpoint),
) -> Interval {
    let r = p
        .relations
        .iter()
        .find(|r| r.reason == reason && (r.from, r.from_point) == from && (r.to, r.to_point) == to)
        .unwrap_or_else(|| panic!("no {reason} {from:?} -> {to:?} in {:#?}", p.relations));
    let (x, y) = (
        p.point_of(r.from, r.from_point).unwrap(),
        p.point_of(r.to, r.to_point).unwrap(),
    );
    assert!(
        p.network
            .requirements
            .iter()
            .any(|l| l.from == x && l.to == y && l.bounds == r.bounds),
        "the relation is a link of the network"
    );
    r.bounds
}

fn tok(p: &Plan, timeline: &str, label: &str) -> TokenRef {
    let t = p
        .timelines
        .iter()
        .find(|t| t.name == timeline)
        .and_then(|t| t.tokens.iter().find(|k| k.label.as_deref() == Some(label)))
        .unwrap_or_else(|| panic!("no token {label} on {timeline}"));
    TokenRef::Token(t.id)
}

#[test]
fn platinum_relations_in_upper_case_with_their_bounds() {
    use Endpoint::{End as E, Start as S};
    let p = read_data("platinum_meets.p2t");
    assert_eq!(p.horizon, 100);
    // PLATINUm's rule: the last token of `Arm` ends before the horizon, and may.
    assert!(!p.complete_timelines);
    let (arm3, arm7, arm4) = (
        tok(&p, "Arm", "3"),
        tok(&p, "Arm", "7"),
        tok(&p, "Arm", "4"),
    );
    let hand9 = tok(&p, "Hand", "9");
    assert_eq!(
        p.timelines[0].tokens[1].controllability,
        Controllability::Uncontrollable
    );
    // MEETS [0, 0] and MET_BY [0, 0]: the distance the relation fixes, nothing more.
    assert_eq!(
        relation(&p, "plan2tiga MEETS", (arm3, E), (arm7, S)),
        Interval::ZERO
    );
    assert_eq!(
        relation(&p, "plan2tiga MET_BY", (arm7, E), (arm4, S)),
        Interval::ZERO
    );
    assert_eq!(
        relation(&p, "plan2tiga BEFORE", (arm3, E), (arm4, S)),
        Interval::finite(0, 100)
    );
    // STARTS_DURING [a,b] [c,d]: A.s − B.s ∈ [a,b], B.e − A.s ∈ [c,d] (A = Hand 9, B = Arm 7).
    let sd = "plan2tiga STARTS_DURING";
    assert_eq!(
        relation(&p, sd, (arm7, S), (hand9, S)),
        Interval::finite(0, 100)
    );
    assert_eq!(
        relation(&p, sd, (hand9, S), (arm7, E)),
        Interval::finite(0, 100)
    );
    // ENDS_DURING [a,b] [c,d]: A.e − B.s ∈ [a,b], B.e − A.e ∈ [c,d] (A = Hand 9, B = Arm 4).
    let ed = "plan2tiga ENDS_DURING";
    assert_eq!(
        relation(&p, ed, (arm4, S), (hand9, E)),
        Interval::finite(0, 100)
    );
    assert_eq!(
        relation(&p, ed, (hand9, E), (arm4, E)),
        Interval::finite(0, 100)
    );
    assert_eq!(p.relations.len(), 7);
}

#[test]
fn gap_entries_are_controllable_tokens_of_no_value() {
    let p = read_data("gaps.p2t");
    let pm = &p.timelines[0];
    let values: Vec<&str> = pm.tokens.iter().map(|t| t.value.as_str()).collect();
    let gap = plan2tiga::GAP_VALUE;
    assert_eq!(values, ["earth", gap, "slewing", gap, gap, "earth"]);
    assert!(pm
        .tokens
        .iter()
        .all(|t| t.controllability == Controllability::Controllable));
    // A gap's duration is its own when given, unbounded when not (plan2tiga puts no bound).
    assert_eq!(pm.tokens[1].duration, Interval::finite(30, 60));
    assert_eq!(pm.tokens[3].duration, Interval::NON_NEGATIVE);
    assert_eq!(pm.tokens[3].end_window, Interval::finite(120, 150));
    assert_eq!(pm.tokens[4].duration, Interval::finite(5, 40));
    assert_eq!(pm.tokens[4].label.as_deref(), Some("5"));
    // A gap holds its place in the sequence: the next token starts where it ends.
    assert_eq!(pm.tokens[2].start, pm.tokens[1].end);
    // `pm 1 starts_at 0`: its start is the origin's.
    let first = tok(&p, "pm", "1");
    use Endpoint::Start as S;
    assert_eq!(
        relation(&p, "plan2tiga starts_at", (first, S), (TokenRef::Origin, S)),
        Interval::ZERO
    );
    // What keen writes back reads as the same network.
    let q = plan2tiga::parse(&plan2tiga::export(&p).unwrap()).unwrap();
    assert_eq!(
        (&q.network.requirements, &q.network.contingents),
        (&p.network.requirements, &p.network.contingents)
    );
}

#[test]
fn unnumbered_tokens_are_numbered_by_their_place() {
    let p = read_data("implicit_numbers.p2t");
    let labels: Vec<Vec<&str>> = p
        .timelines
        .iter()
        .map(|t| {
            t.tokens
                .iter()
                .map(|k| k.label.as_deref().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(labels, [vec!["1", "2", "3"], vec!["1", "2"]]);
    assert_eq!(
        p.timelines[0].tokens[0].controllability,
        Controllability::Uncontrollable
    );
    assert!(p.timelines[1].external);
    use Endpoint::End as E;
    let (a, y) = (tok(&p, "sv", "1"), tok(&p, "ob", "2"));
    assert_eq!(p.timelines[1].tokens[1].value, "y");
    assert_eq!(
        relation(&p, "plan2tiga end_before_end", (a, E), (y, E)),
        Interval::NON_NEGATIVE
    );
}

#[test]
fn a_meets_with_a_distance_is_refused_where_it_is_written() {
    let e = plan2tiga::parse(&data("meets_with_a_distance.p2t")).unwrap_err();
    assert_eq!(e.line, 3, "{e}");
    assert!(
        e.message
            .contains("`MEETS` fixes its distance at [0, 0], got [0, 5]"),
        "{e}"
    );
    // An interval on `equals` is its [0, 0]s, at most two of them.
    let text = |rel: &str| {
        format!("plan {{ timelines {{ a {{ token 1 {{ x [1,5] [1,5] }} }} b {{ token 1 {{ y [1,5] [1,5] }} }} }} relations {{ a 1 {rel} b 1 }} }}")
    };
    assert!(plan2tiga::parse(&text("EQUALS [0,0] [0,0]")).is_ok());
    assert!(plan2tiga::parse(&text("EQUALS [0,0] [0,0] [0,0]")).is_err());
    assert!(plan2tiga::parse(&text("equals [0,1]")).is_err());
    // A tag plan2tiga does not know is an error, not a silent `controllable`.
    let e = plan2tiga::parse("plan { timelines { a { token 1 unalloc { [1,5] [1,5] } } } }")
        .unwrap_err();
    assert!(e.message.contains("found `unalloc`"), "{e}");
}

/// A plan keen finds for the satellite problem, written as PLATINUm names things (the
/// component for its one timeline, a value's parameters appended with `-`, no roles), reads
/// back valid once bound to the domain, and not before.
#[test]
fn platinum_names_bind_to_the_domain() {
    let dir = common::workspace_root().join("problems/satellite");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let (d, p) = common::load_text(&read("satellite.ddl"), &read("one-target.pdl"));
    let found = common::found(&d, &p);
    assert!(planner::validate::validate(&d, &p, &found).is_valid());
    let keen_form = plan2tiga::export(&found).unwrap();
    let platinum_form = keen_form.replace('(', "-").replace(')', "");
    assert!(
        platinum_form.contains("SlewingTo-nebula"),
        "{platinum_form}"
    );
    assert!(
        platinum_form.contains("\n    Pointing {"),
        "{platinum_form}"
    );
    let mut read_back = plan2tiga::parse(&platinum_form).unwrap();
    assert!(!planner::validate::validate(&d, &p, &read_back).is_valid());
    plan2tiga::bind_names(&mut read_back, &d, &p);
    let report = planner::validate::validate(&d, &p, &read_back);
    assert!(report.is_valid(), "{report}\n{platinum_form}");
    let slew = read_back
        .tokens()
        .find(|t| t.value == "SlewingTo")
        .expect("a slew");
    assert_eq!(slew.parameters, vec![ParamValue::Sym("nebula".into())]);
    let facts = read_back
        .tokens()
        .filter(|t| t.role == TokenRole::Fact)
        .count();
    assert_eq!(facts, 3, "the three facts of planned timelines");
}

#[test]
fn meets_between_a_timelines_tokens_give_their_order() {
    let p = read_data("listed_by_earliest_start.p2t");
    let order: Vec<&str> = p.timelines[0]
        .tokens
        .iter()
        .map(|t| t.label.as_deref().unwrap())
        .collect();
    assert_eq!(order, ["1", "2", "5"]);
    let t = &p.timelines[0].tokens;
    assert!(t[1].start == t[0].end && t[2].start == t[1].end);
    assert_eq!(t[0].start_window, Interval::ZERO);
    // Meets that do not chain (a token meeting two) leave the file's order.
    let forked = data("listed_by_earliest_start.p2t").replace(
        "Rover 2 MEETS [0, 0]  Rover 5",
        "Rover 1 MEETS [0, 0]  Rover 5",
    );
    let q = plan2tiga::parse(&forked).unwrap();
    assert_eq!(q.timelines[0].tokens[0].label.as_deref(), Some("5"));
}
