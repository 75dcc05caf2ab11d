//! Gap completion beyond `Options::max_gap_path` (search module docs, *Flaws and resolvers*,
//! 3.): PLATINUm's fourbythree assembly domains need eleven fillers between `Set` and
//! `CoverPlacement`; keen takes the shortest paths when none is within the bound, and never
//! a longer path when a short one exists.

use domain_lang::model::{Domain, Problem};
use planner::plan::TokenRole;
use planner::search::{plan, Options, Outcome};
use planner::validate::validate;

fn load(ddl: &str, pdl: &str) -> (Domain, Problem) {
    let (d, p) = domain_lang::lower::load(ddl, Some(pdl)).expect("the model loads");
    (d, p.expect("a problem"))
}

/// A chain `S0 → S1 → … → S7 → S0` (the assembly steps), with a shortcut `S0 → S7` when
/// `shortcut`, and a use case whose `Run` needs `S0` then `S7` inside it.
fn chain(shortcut: bool) -> String {
    let mut values = String::new();
    for i in 0..8 {
        let next = (i + 1) % 8;
        let extra = if shortcut && i == 0 { " S7();" } else { "" };
        values += &format!("VALUE S{i}() [1, +INF] MEETS {{ S{next}();{extra} }}\n");
    }
    format!(
        "DOMAIN CHAIN {{ TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable UseType (Idle(), Run()) {{
    VALUE Idle() [1, +INF] MEETS {{ Run(); }}  VALUE Run() [1, +INF] MEETS {{ Idle(); }} }}
  COMP_TYPE SingletonStateVariable StepType (S0(), S1(), S2(), S3(), S4(), S5(), S6(), S7()) {{
    {values} }}
  COMPONENT Use {{FLEXIBLE u(primitive)}} : UseType;
  COMPONENT Steps {{FLEXIBLE s(primitive)}} : StepType;
  SYNCHRONIZE Use.u {{ VALUE Run() {{
    a <!> Steps.s.S0(); b <!> Steps.s.S7();
    CONTAINS [0, +INF] [0, +INF] a; CONTAINS [0, +INF] [0, +INF] b; a BEFORE [0, +INF] b; }} }} }}"
    )
}

const PROBLEM: &str = "PROBLEM P (DOMAIN CHAIN) {
  u0 <fact> Use.u.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g0 <goal> Use.u.Run() AT [0, 100] [0, 100] [1, +INF]; }";

/// The fillers the plan puts between the rule's two targets (every token of the open steps
/// timeline is planned: the two targets and the fillers between them).
fn fillers(shortcut: bool, max_gap_path: usize) -> Option<usize> {
    let (d, p) = load(&chain(shortcut), PROBLEM);
    let opts = Options {
        max_gap_path,
        ..Options::default()
    };
    match plan(&d, &p, &opts).expect("no planning error") {
        Outcome::Found { plan, .. } => {
            let r = validate(&d, &p, &plan);
            assert!(r.is_valid(), "{r}");
            let steps = plan
                .timelines
                .iter()
                .find(|t| t.qualified_name() == "Steps.s")
                .expect("the steps timeline");
            Some(
                steps
                    .tokens
                    .iter()
                    .filter(|t| t.role == TokenRole::Planned)
                    .count()
                    - 2,
            )
        }
        _ => None,
    }
}

/// Six steps lie between `S0` and `S7`: more than the bound of 4, and the only way.
#[test]
fn the_shortest_path_is_taken_when_none_is_within_the_bound() {
    assert_eq!(fillers(false, 4), Some(6));
    assert_eq!(fillers(false, 2), Some(6));
}

/// With the shortcut `S0 → S7` the long path is never used.
#[test]
fn a_short_path_keeps_the_bound() {
    assert_eq!(fillers(true, 4), Some(0));
}
