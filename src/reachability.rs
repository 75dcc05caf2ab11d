//! Domain validation by model checking (`keen check --reachability`): which values of each
//! timeline the domain alone can ever reach from the problem's initial facts, within the
//! horizon.
//!
//! Each timeline becomes the StateVar automaton of [`crate::encode`] driven by the domain
//! itself (`Drive::Domain`: one location per value, an edge per `MEETS` succession taken when
//! the clock is within the value's duration, invariant `c <= dmax`), started in the value of
//! its initial fact (the fact or observation that may start at the origin; a timeline without
//! one may start in any value, from an `init` location), next to a clock `t` never reset.
//! Timelines are independent in the domain alone (synchronizations constrain plans, not the
//! values' graph), so each gets its own network and one `E<> SV.v_<Value> && t <= H` query per
//! value is checked by [`tga::reach`], `H` the horizon minus the origin.
//!
//! ```
//! let ddl = std::fs::read_to_string("problems/rover/p1-w1-f0/rover.ddl").unwrap();
//! let pdl = std::fs::read_to_string("problems/rover/p1-w1-f0/rover.pdl").unwrap();
//! let (domain, problem) = domain_lang::lower::load(&ddl, Some(&pdl)).unwrap();
//! let r = keen::reachability::reachability(&domain, problem.as_ref()).unwrap();
//! let base = r.timelines.iter().find(|t| t.timeline == "RobotBase.robot_base").unwrap();
//! assert!(base.values.iter().all(|v| v.reachable == Some(true)));
//! ```

use std::fmt::Write as _;

use serde::Serialize;

use domain_lang::model::{Domain, Problem, TimelineId, TokenKind};
use domain_lang::time::Bound;
use tga::reach::{check, ReachOptions, Verdict};

use crate::encode::statevar::{automaton, location, Drive};
use crate::encode::StateVarSpec;

/// Why the check could not run.
#[derive(Debug, thiserror::Error)]
pub enum ReachabilityError {
    /// The generated model or query was rejected (a bug of this module).
    #[error("generated model for {timeline}: {message}")]
    Model {
        /// The timeline.
        timeline: String,
        /// The error.
        message: String,
    },
}

/// One value's verdict.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ValueReach {
    /// Value name.
    pub value: String,
    /// Reachable within the horizon (`None`: the search hit its limits).
    pub reachable: Option<bool>,
}

/// One timeline's values.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TimelineReach {
    /// `Component.timeline`.
    pub timeline: String,
    /// The initial values (from the facts); empty: unconstrained, any value may come first.
    pub initial: Vec<String>,
    /// Every value of the component type, in declaration order.
    pub values: Vec<ValueReach>,
    /// Size of the timeline's model (locations, edges, clocks, bytes).
    pub size: crate::encode::ModelSize,
}

/// The reachability report.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Reachability {
    /// Horizon length used in the queries (`horizon − origin`).
    pub horizon: i64,
    /// Per timeline.
    pub timelines: Vec<TimelineReach>,
}

impl Reachability {
    /// The values no timeline can reach, as `Component.timeline.Value`.
    pub fn unreachable(&self) -> Vec<String> {
        self.timelines
            .iter()
            .flat_map(|t| {
                t.values
                    .iter()
                    .filter(|v| v.reachable == Some(false))
                    .map(move |v| format!("{}.{}", t.timeline, v.value))
            })
            .collect()
    }
}

/// The timeline's initial values: those of facts and observations that may start at the
/// origin.
fn initial_values(
    domain: &Domain,
    problem: Option<&Problem>,
    tl: TimelineId,
    sv: &StateVarSpec,
) -> Vec<usize> {
    let origin = domain.temporal_module.origin;
    let Some(problem) = problem else {
        return Vec::new();
    };
    let mut out: Vec<usize> = problem
        .tokens
        .iter()
        .filter(|t| t.timeline == tl && t.kind != TokenKind::Goal)
        .filter(|t| match t.window.start.lb {
            Bound::Finite(lb) => lb <= origin,
            _ => true,
        })
        .filter_map(|t| {
            let name = &domain.values[t.value].name;
            sv.values.iter().position(|v| v == name)
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Checks every value of every timeline of `domain` (initial values from `problem`).
pub fn reachability(
    domain: &Domain,
    problem: Option<&Problem>,
) -> Result<Reachability, ReachabilityError> {
    let horizon = domain
        .temporal_module
        .horizon
        .checked_sub(domain.temporal_module.origin)
        .unwrap_or(i64::MAX);
    let mut timelines = Vec::new();
    for (tl, timeline) in domain.timelines.iter_enumerated() {
        let component = &domain.components[timeline.component];
        let name = format!("{}.{}", component.name, timeline.name);
        let sv = StateVarSpec::of_type(domain, component.ty);
        let initial = initial_values(domain, problem, tl, &sv);
        let err = |message: String| ReachabilityError::Model {
            timeline: name.clone(),
            message,
        };
        let (xta, size) = model(&sv, &initial);
        let sys = tga::xta::parse(&xta, "reachability.xta").map_err(|e| err(e.to_string()))?;
        let net = tga::model::Network::compile(&sys).map_err(|e| err(e.to_string()))?;
        let mut values = Vec::new();
        for v in 0..sv.values.len() {
            let q = format!("E<> SV.{} && t <= {horizon}", location(&sv, v));
            let q =
                tga::query::parse_query(&q, "reachability.q").map_err(|e| err(e.to_string()))?;
            let out = check(&net, &q, &ReachOptions::default()).map_err(|e| err(e.to_string()))?;
            values.push(ValueReach {
                value: sv.values[v].clone(),
                reachable: match out.verdict {
                    Verdict::Satisfied => Some(true),
                    Verdict::NotSatisfied => Some(false),
                    Verdict::Unknown(_) => None,
                },
            });
        }
        timelines.push(TimelineReach {
            timeline: name,
            initial: initial.iter().map(|&v| sv.values[v].clone()).collect(),
            values,
            size,
        });
    }
    Ok(Reachability { horizon, timelines })
}

/// The timeline's network: the StateVar automaton (from `init`, a choice among the initial
/// values, or any value when there is none) and the clock `t`.
fn model(sv: &StateVarSpec, initial: &[usize]) -> (String, crate::encode::ModelSize) {
    let all: Vec<usize> = (0..sv.values.len()).collect();
    let starts = if initial.is_empty() {
        &all[..]
    } else {
        initial
    };
    let a = automaton(sv, "c", Drive::Domain { starts });
    let mut out = String::new();
    let _ = writeln!(
        out,
        "clock t, c;\nprocess SV() {{\n{}}}\nsystem SV;",
        a.body
    );
    let size = crate::encode::ModelSize {
        locations: a.locations,
        edges: a.edges,
        clocks: 2,
        bytes: out.len(),
    };
    (out, size)
}

/// Text report: one line per timeline, unreachable values marked.
pub fn render_text(r: &Reachability) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "reachability within the horizon ({}):", r.horizon);
    for t in &r.timelines {
        let init = if t.initial.is_empty() {
            "any value".to_string()
        } else {
            t.initial.join(" | ")
        };
        let _ = writeln!(s, "  {} (initially {init}):", t.timeline);
        for v in &t.values {
            let verdict = match v.reachable {
                Some(true) => "reachable",
                Some(false) => "UNREACHABLE",
                None => "unknown (limit)",
            };
            let _ = writeln!(s, "    {:<24} {verdict}", v.value);
        }
    }
    let un = r.unreachable();
    let _ = writeln!(
        s,
        "{} unreachable value(s){}",
        un.len(),
        if un.is_empty() {
            String::new()
        } else {
            format!(": {}", un.join(", "))
        }
    );
    s
}

/// JSON report.
pub fn render_json(r: &Reachability) -> serde_json::Value {
    serde_json::json!({
        "horizon": r.horizon,
        "timelines": r.timelines,
        "unreachable": r.unreachable(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(ddl: &str, pdl: &str) -> Reachability {
        let (d, p) = domain_lang::lower::load(ddl, Some(pdl)).unwrap();
        reachability(&d, p.as_ref()).unwrap()
    }

    fn verdicts(r: &Reachability) -> Vec<(String, Option<bool>)> {
        r.timelines[0]
            .values
            .iter()
            .map(|v| (v.value.clone(), v.reachable))
            .collect()
    }

    const DOMAIN: &str = "DOMAIN D { TEMPORAL_MODULE t = [0, 30], 30;
        COMP_TYPE SingletonStateVariable T (A(), B(), C(), Z()) {
            VALUE A() [10, 10] MEETS { B(); }
            VALUE B() [10, +INF] MEETS { C(); }
            VALUE C() [1, +INF] MEETS { A(); }
            VALUE Z() [1, +INF] MEETS { A(); } }
        COMPONENT K { FLEXIBLE tl() } : T; }";

    const FACT: &str = "PROBLEM P (DOMAIN D) { f <fact> K.tl.A() AT [0, 0] [10, 10] [10, 10]; }";

    #[test]
    fn successions_and_durations_decide_reachability() {
        // From A: B at 10, C at 20; Z has no predecessor.
        let r = run(DOMAIN, FACT);
        assert_eq!(r.horizon, 30);
        assert_eq!(r.timelines[0].initial, vec!["A"]);
        let v = verdicts(&r);
        assert_eq!(v[0], ("A".into(), Some(true)));
        assert_eq!(v[1], ("B".into(), Some(true)));
        assert_eq!(v[2], ("C".into(), Some(true)));
        assert_eq!(v[3], ("Z".into(), Some(false)));
        assert_eq!(r.unreachable(), vec!["K.tl.Z"]);
        let text = render_text(&r);
        assert!(text.contains("UNREACHABLE"), "{text}");
        assert_eq!(render_json(&r)["unreachable"][0], "K.tl.Z");
    }

    #[test]
    fn the_horizon_bounds_the_search() {
        // C needs 20 time units: out of reach within a horizon of 15.
        let short = DOMAIN.replace("[0, 30], 30", "[0, 15], 15");
        let v = verdicts(&run(&short, FACT));
        assert_eq!(v[1], ("B".into(), Some(true)));
        assert_eq!(v[2], ("C".into(), Some(false)));
    }

    #[test]
    fn no_initial_fact_means_any_first_value() {
        let r = run(DOMAIN, "PROBLEM P (DOMAIN D) { }");
        assert!(r.timelines[0].initial.is_empty());
        assert!(verdicts(&r).iter().all(|(_, v)| *v == Some(true)));
    }
}
