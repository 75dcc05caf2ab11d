//! Winning strategies: per discrete state, zones with the action to take there.
//!
//! Reachability strategies are ranked: every rule carries the step of the solver at which its
//! zone became winning, and a concrete state follows the lowest-ranked rule containing it.
//! A controllable move of rank `k` leads into zones of rank `< k`, an uncontrollable move from
//! a zone of rank `k` too (the environment's moves were checked against the winning sets known
//! at step `k`), and waiting in a zone of rank `k` reaches, within that rank, a point where a
//! move is prescribed; so the rank decreases along every play and the goal is reached.

use super::arena::StateId;
use super::solver::{Game, Mode};
use super::zone_text::contains;
use crate::dbm::Dbm;
use crate::federation::Federation;
use crate::model::{DiscreteState, Network, Transition};
use std::collections::HashMap;
use std::fmt::Write;

/// A rule's action, as stored by the solver (transition index into the discrete state's moves).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Action {
    Goal,
    Take(usize),
    Wait,
}

/// A zone of a strategy with its action and rank.
#[derive(Clone, Debug)]
pub(crate) struct Piece {
    pub rank: u64,
    pub zone: Dbm,
    pub action: Action,
}

/// What the controller does at a concrete state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Decision {
    /// The objective is reached.
    Goal,
    /// Take this controllable move now.
    Take {
        transition: Transition,
        label: String,
    },
    /// Let time pass (or, when time cannot pass, let the environment move).
    Wait,
}

#[derive(Clone, Debug)]
struct Rule {
    rank: u64,
    zone: Dbm,
    decision: Decision,
}

#[derive(Clone, Debug)]
struct StateRules {
    state: DiscreteState,
    label: String,
    locations: Vec<String>,
    variables: Vec<(String, i32)>,
    rules: Vec<Rule>,
}

/// A winning strategy, queryable with a concrete state.
#[derive(Clone, Debug)]
pub struct Strategy {
    clocks: Vec<String>,
    states: Vec<StateRules>,
    index: HashMap<DiscreteState, usize>,
}

/// JSON form of a strategy.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize, PartialEq, Eq)]
pub struct StrategyJson {
    pub clocks: Vec<String>,
    pub states: Vec<StateJson>,
}

/// JSON form of one discrete state's rules.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize, PartialEq, Eq)]
pub struct StateJson {
    /// `Process.location` per process.
    pub locations: Vec<String>,
    /// `(name, value)` per integer variable.
    pub variables: Vec<(String, i32)>,
    pub rules: Vec<RuleJson>,
}

/// JSON form of a rule: `action` is `goal`, `take` (with `transition`) or `wait`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize, PartialEq, Eq)]
pub struct RuleJson {
    pub rank: u64,
    pub zone: String,
    pub action: String,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub transition: Option<String>,
}

fn decision(net: &Network, transitions: &[Transition], a: Action) -> Decision {
    match a {
        Action::Goal => Decision::Goal,
        Action::Wait => Decision::Wait,
        Action::Take(k) => Decision::Take {
            transition: transitions[k].clone(),
            label: net.describe(&transitions[k]),
        },
    }
}

impl Strategy {
    pub(crate) fn from_game(game: &Game<'_>) -> Strategy {
        let arena = &game.arena;
        let net = arena.net;
        let mut clocks: Vec<String> = net.clocks.clone();
        while clocks.len() < arena.dim {
            clocks.push(format!("#t{}", clocks.len()));
        }
        let mut by_discrete: HashMap<u32, Vec<Rule>> = HashMap::new();
        for (d, info) in arena.discretes.iter().enumerate() {
            let rules = by_discrete.entry(d as u32).or_default();
            let mk = |p: &Piece| Rule {
                rank: p.rank,
                zone: p.zone.clone(),
                decision: decision(net, &info.transitions, p.action),
            };
            match game.mode {
                Mode::Reach => rules.extend(game.pieces[d].iter().map(mk)),
                Mode::Safety => {
                    for &s in &arena.by_discrete[d] {
                        rules.extend(safety_pieces(game, s).iter().map(mk));
                    }
                }
            }
        }
        let mut states: Vec<StateRules> = by_discrete
            .into_iter()
            .filter(|(_, r)| !r.is_empty())
            .map(|(d, mut rules)| {
                rules.sort_by_key(|r| r.rank);
                let state = arena.discretes[d as usize].state.clone();
                let locations = net
                    .processes
                    .iter()
                    .zip(state.locs.iter())
                    .map(|(p, l)| format!("{}.{}", p.name, p.locations[l.index()].name))
                    .collect();
                let variables = net
                    .vars
                    .iter()
                    .zip(state.vars.iter())
                    .map(|(v, &x)| (v.name.clone(), x))
                    .collect();
                StateRules {
                    label: net.describe_state(&state),
                    state,
                    locations,
                    variables,
                    rules,
                }
            })
            .collect();
        states.sort_by(|a, b| a.state.cmp(&b.state));
        let index = states
            .iter()
            .enumerate()
            .map(|(k, s)| (s.state.clone(), k))
            .collect();
        Strategy {
            clocks,
            states,
            index,
        }
    }

    /// The decision at discrete state `s` with clock values `clocks / den` (`clocks[0] = 0`,
    /// one entry per clock of the game), or `None` outside the winning states.
    pub fn decide(&self, s: &DiscreteState, clocks: &[i128], den: i128) -> Option<&Decision> {
        let st = &self.states[*self.index.get(s)?];
        st.rules
            .iter()
            .find(|r| contains(&r.zone, clocks, den))
            .map(|r| &r.decision)
    }

    /// Number of discrete states with rules.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// True when no state has a rule.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The zones (of every rule) of discrete state `s`: its winning region.
    pub(crate) fn rule_zones(&self, s: &DiscreteState) -> Vec<&Dbm> {
        self.index.get(s).map_or_else(Vec::new, |&k| {
            self.states[k].rules.iter().map(|r| &r.zone).collect()
        })
    }

    /// UPPAAL-TIGA's textual form.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        for st in &self.states {
            let _ = writeln!(out, "State: {}", st.label);
            for r in &st.rules {
                let z = r.zone.to_string_with(&self.clocks);
                match &r.decision {
                    Decision::Goal => {}
                    Decision::Take { label, .. } => {
                        let _ = writeln!(out, "When you are in ({z}), take transition {label}");
                    }
                    Decision::Wait => {
                        let _ = writeln!(out, "While you are in ({z}), wait.");
                    }
                }
            }
            out.push('\n');
        }
        out
    }

    /// The JSON form.
    pub fn to_json(&self) -> StrategyJson {
        StrategyJson {
            clocks: self.clocks.clone(),
            states: self
                .states
                .iter()
                .map(|st| StateJson {
                    locations: st.locations.clone(),
                    variables: st.variables.clone(),
                    rules: st
                        .rules
                        .iter()
                        .map(|r| {
                            let (action, transition) = match &r.decision {
                                Decision::Goal => ("goal", None),
                                Decision::Take { label, .. } => ("take", Some(label.clone())),
                                Decision::Wait => ("wait", None),
                            };
                            RuleJson {
                                rank: r.rank,
                                zone: r.zone.to_string_with(&self.clocks),
                                action: action.to_string(),
                                transition,
                            }
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

/// Safety: outside `Lose`, take a controllable move out of `Lose` where waiting may lead into
/// it or where time cannot pass and a controllable move is enabled, wait elsewhere.
fn safety_pieces(game: &Game<'_>, s: StateId) -> Vec<Piece> {
    let arena = &game.arena;
    let st = arena.state(s);
    let info = arena.info(s);
    let lose = &game.value[st.discrete.0 as usize].intersect_dbm(&st.zone);
    let mut safe = Federation::from_dbm(st.zone.clone()).subtract(lose);
    // Where waiting may lead into Lose, and where time cannot pass while a controllable move
    // is enabled (the controller must then move: rule 5), take a move out of Lose.
    let mut must_move = lose.down();
    for m in st.moves.iter().filter(|m| m.controllable) {
        let mut guard = st.zone.clone();
        guard.intersect(&info.guards[m.transition]);
        if let Ok(enabled) = Federation::from_dbm(m.image.clone()).pre_edge(&guard, &m.assigns) {
            must_move.union_with(&arena.boundary(s).intersect(&enabled));
        }
    }
    let danger = safe.intersect(&must_move);
    let mut out = Vec::new();
    let mut rest_danger = danger;
    for m in st.moves.iter().filter(|m| m.controllable) {
        let mut guard = st.zone.clone();
        guard.intersect(&info.guards[m.transition]);
        let tz = Federation::from_dbm(m.image.clone());
        let escape = tz.subtract(&game.value[m.target.0 as usize]);
        let Ok(p) = escape.pre_edge(&guard, &m.assigns) else {
            continue;
        };
        let part = rest_danger.intersect(&p);
        rest_danger = rest_danger.subtract(&part);
        safe = safe.subtract(&part);
        out.extend(part.zones().iter().map(|z| Piece {
            rank: 0,
            zone: z.clone(),
            action: Action::Take(m.transition),
        }));
    }
    out.extend(safe.zones().iter().map(|z| Piece {
        rank: 1,
        zone: z.clone(),
        action: Action::Wait,
    }));
    out
}
