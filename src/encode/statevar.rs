//! StateVar automata: a component type's values, successions and durations as a timed
//! automaton, one location `v_<Value>` per value and one clock (the time spent in the current
//! value). Two drives share this generator:
//! - [`Drive::Plan`]: the automaton follows a plan lane over channels `ch_<lane>_<Value>` (and
//!   `ch_<lane>_end`), receiving in every location so that it never blocks the plan; a
//!   succession outside the domain's `MEETS`, or leaving a value with its clock outside the
//!   value's duration, sets `bad = 1`. The edges leaving a value have that value's
//!   controllability and exclusive guards: nature never gets to execute a controllable point
//!   through a StateVar edge (a synchronisation is controllable only if all its edges are). A lane that continues a split timeline ([`Entry::Carried`])
//!   starts in a location `carried` for the token begun in the lane before it: leaving it
//!   checks the succession only (that token's duration is a requirement of the network).
//! - [`Drive::Domain`]: the automaton moves by itself along the domain's successions, leaving
//!   a value only within its duration (`c >= dmin` on the edge, invariant `c <= dmax`): its
//!   reachable locations are the values the domain alone can reach (`keen check
//!   --reachability`).

use domain_lang::model::{ComponentTypeId, Controllability, Domain};
use domain_lang::time::Bound;

use super::{ident, EncodeError, StateVarSpec};

/// How a StateVar automaton moves (module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Drive<'a> {
    /// Follows plan lane `lane`, starting as `entry` says.
    Plan { lane: &'a str, entry: Entry },
    /// Moves by itself from one of the values `starts` (chosen at time 0 from a committed
    /// `init` when there are several), its clock reset at each succession.
    Domain { starts: &'a [usize] },
}

/// Where a plan-driven StateVar starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Entry {
    /// The lane's first token starts after the origin: the automaton waits in `init` for it.
    /// Before it lies an open head (the plan states no value there, `planner::search`'s
    /// *Timeline coverage*): `init` checks nothing and accepts any first value; after the last
    /// end (an open tail) the automaton is `done` and checks nothing either.
    Init,
    /// In the first token's value, its clock started with the token at time 0.
    First,
    /// In `carried`: the first token began in the previous lane of a split timeline, so its
    /// start is not this automaton's clock reset.
    Carried,
}

/// A generated automaton: its body (`state …; init …; trans …;`) and size.
pub(crate) struct Automaton {
    pub body: String,
    pub locations: usize,
    pub edges: usize,
}

/// The channel a plan lane sends when entering value `value` (`None`: the lane's end).
pub(crate) fn channel(lane: &str, value: Option<&str>) -> String {
    match value {
        Some(v) => format!("ch_{lane}_{}", ident(v)),
        None => format!("ch_{lane}_end"),
    }
}

/// Every channel of a plan lane's StateVar.
pub(crate) fn channels(lane: &str, sv: &StateVarSpec) -> Vec<String> {
    sv.values
        .iter()
        .map(|v| Some(&v[..]))
        .chain(std::iter::once(None))
        .map(|v| channel(lane, v))
        .collect()
}

/// The location of value `v`.
pub(crate) fn location(sv: &StateVarSpec, v: usize) -> String {
    format!("v_{}", ident(&sv.values[v]))
}

impl StateVarSpec {
    /// The values of component type `ty` with their successions and durations (domain
    /// units), and no tokens.
    pub fn of_type(domain: &Domain, ty: ComponentTypeId) -> StateVarSpec {
        let vids = &domain.component_types[ty].values;
        let values: Vec<String> = vids
            .iter()
            .map(|&v| domain.values[v].name.clone())
            .collect();
        let mut succ = vec![vec![false; vids.len()]; vids.len()];
        let mut duration = Vec::new();
        let mut controllable = Vec::new();
        for (i, &v) in vids.iter().enumerate() {
            let val = &domain.values[v];
            for t in &val.transitions {
                if let Some(j) = vids.iter().position(|&x| x == t.to) {
                    succ[i][j] = true;
                }
            }
            let lo = match val.duration.lb {
                Bound::Finite(x) => x.max(0),
                _ => 0,
            };
            let hi = match val.duration.ub {
                Bound::Finite(x) => Some(x),
                _ => None,
            };
            duration.push((lo, hi));
            controllable.push(val.controllability == Controllability::Controllable);
        }
        StateVarSpec {
            values,
            succ,
            duration,
            controllable,
            tokens: Vec::new(),
            carried: false,
        }
    }

    /// The spec of the timeline's component type with the timeline's tokens; `None` when the
    /// component is not in the domain.
    pub fn of_timeline(
        domain: &Domain,
        tl: &planner::plan::Timeline,
    ) -> Result<Option<StateVarSpec>, EncodeError> {
        let Some(cid) = domain.component_by_name(&tl.component) else {
            return Ok(None);
        };
        let mut sv = StateVarSpec::of_type(domain, domain.components[cid].ty);
        for tok in &tl.tokens {
            let Some(i) = sv.values.iter().position(|v| *v == tok.value) else {
                return Err(EncodeError::Plan(format!(
                    "timeline {}: value `{}` is not a value of its component type",
                    tl.qualified_name(),
                    tok.value
                )));
            };
            sv.tokens.push(i);
        }
        Ok(Some(sv))
    }

    /// Whether the automaton reads its clock (some duration bound is not `[0, +∞]`).
    pub(crate) fn reads_clock(&self) -> bool {
        self.duration.iter().any(|&(lo, hi)| lo > 0 || hi.is_some())
    }
}

/// The automaton of `sv` with clock `clock`, driven by `drive`.
pub(crate) fn automaton(sv: &StateVarSpec, clock: &str, drive: Drive<'_>) -> Automaton {
    let k = sv.values.len();
    let vname = |v: usize| location(sv, v);
    let mut locs: Vec<String> = (0..k)
        .map(|v| match (drive, sv.duration[v].1) {
            (Drive::Domain { .. }, Some(dmax)) => format!("{} {{ {clock} <= {dmax} }}", vname(v)),
            _ => vname(v),
        })
        .collect();
    let mut edges = Vec::new();
    let mut commit = String::new();
    let init = match drive {
        Drive::Domain { starts } => {
            for u in 0..k {
                let arrow = if sv.controllable[u] { "->" } else { "-u->" };
                let dmin = sv.duration[u].0;
                for v in (0..k).filter(|&v| sv.succ[u][v]) {
                    let guard = if dmin > 0 {
                        format!(" guard {clock} >= {dmin};")
                    } else {
                        String::new()
                    };
                    edges.push(format!(
                        "{} {arrow} {} {{{guard} assign {clock} = 0; }}",
                        vname(u),
                        vname(v)
                    ));
                }
            }
            match starts {
                [v] => vname(*v),
                _ => {
                    locs.push("init".into());
                    commit = "commit init;\n".into();
                    for &v in starts {
                        edges.push(format!("init -> {} {{ }}", vname(v)));
                    }
                    "init".to_string()
                }
            }
        }
        Drive::Plan { lane, entry } => {
            let chan = |v: Option<usize>| channel(lane, v.map(|v| &sv.values[v][..]));
            // Leaving value `u` (from location `from`) for `v`. Every edge has the arrow of
            // `u`'s controllability, and for each clock value exactly one edge is enabled: the
            // plan's edge decides who moves, and a controllable move that breaks the domain
            // sets `bad` instead of handing the move to nature. `timed`: check the duration.
            let leave = |edges: &mut Vec<String>, from: &str, u: usize, v: Option<usize>, timed| {
                let arrow = if sv.controllable[u] { "->" } else { "-u->" };
                let target = v.map_or("done".to_string(), vname);
                let c = chan(v);
                if !v.is_none_or(|v| sv.succ[u][v]) {
                    edges.push(format!(
                        "{from} {arrow} {target} {{ sync {c}?; assign bad = 1; }}"
                    ));
                    return;
                }
                let (dmin, dmax) = if timed { sv.duration[u] } else { (0, None) };
                let mut ok = Vec::new();
                if dmin > 0 {
                    ok.push(format!("{clock} >= {dmin}"));
                }
                if let Some(dmax) = dmax {
                    ok.push(format!("{clock} <= {dmax}"));
                }
                let guard = if ok.is_empty() {
                    String::new()
                } else {
                    format!(" guard {};", ok.join(" && "))
                };
                // The nominal edge first: a move is named by its edges' locations, and
                // `keen::exec` replays a strategy's move by the first edge of that name.
                edges.push(format!("{from} {arrow} {target} {{{guard} sync {c}?; }}"));
                if dmin > 0 {
                    edges.push(format!(
                        "{from} {arrow} {target} {{ guard {clock} < {dmin}; sync {c}?; assign bad = 1; }}"
                    ));
                }
                if let Some(dmax) = dmax {
                    edges.push(format!(
                        "{from} {arrow} {target} {{ guard {clock} > {dmax}; sync {c}?; assign bad = 1; }}"
                    ));
                }
            };
            let all = || (0..k).map(Some).chain(std::iter::once(None));
            locs.push("done".into());
            let init = match entry {
                Entry::Init => {
                    locs.push("init".into());
                    for v in 0..k {
                        edges.push(format!(
                            "init -> {} {{ sync {}?; }}",
                            vname(v),
                            chan(Some(v))
                        ));
                    }
                    "init".to_string()
                }
                Entry::First => vname(sv.tokens[0]),
                Entry::Carried => {
                    locs.push("carried".into());
                    for v in all() {
                        leave(&mut edges, "carried", sv.tokens[0], v, false);
                    }
                    "carried".to_string()
                }
            };
            for u in 0..k {
                for v in all() {
                    leave(&mut edges, &vname(u), u, v, true);
                }
            }
            init
        }
    };
    let trans = if edges.is_empty() {
        String::new()
    } else {
        format!("trans\n  {};\n", edges.join(",\n  "))
    };
    let body = format!("state {};\n{commit}init {init};\n{trans}", locs.join(", "));
    Automaton {
        body,
        locations: locs.len(),
        edges: edges.len(),
    }
}
