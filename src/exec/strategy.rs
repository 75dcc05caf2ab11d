//! The TGA-strategy controller: the winning strategy of the plan's timed game
//! ([`crate::encode`]) played on the concrete game state, which the executive keeps up to date
//! with every command and observation.
//!
//! The game's clocks count ticks of the ε-reaction scaling (`scale` ticks per plan unit, a
//! contingent point observed `depth` ticks late): exactly the executive's ticks. The concrete
//! state is the discrete state of the network (locations, integers) and one integer per clock;
//! since every event happens on a tick, clocks stay integral.

use std::collections::HashMap;

use planner::plan::Plan;
use planner::temporal::{Semantics, TimePointId};
use serde::{Deserialize, Serialize};
use tga::game::StrategyJson;
use tga::model::{ClockConstraint, ClockId, DiscreteState, Network, ProcessId, Transition};

use super::ControllerError;

/// The game part of a `tga_strategy` controller.json.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameFile {
    /// Game ticks per plan unit (`2D + 1`).
    pub scale: i64,
    /// The model, UPPAAL `.xta` text (what `keen export` writes).
    pub model: String,
    /// The control query it was solved for.
    pub query: String,
    /// The Plan automata: which plan time point each edge executes.
    pub lanes: Vec<LaneFile>,
    /// `[point, with]`: plan time points the game executes with another one (resource
    /// activities' points merged into the point they equal, `crate::encode`'s *Resources*).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged: Vec<[u32; 2]>,
    /// The winning strategy (tga's JSON form: rules per discrete state, by rank).
    pub strategy: StrategyJson,
}

/// One Plan automaton: the edge leaving `locations[i]` (or the committed `f<i>`) for
/// `locations[i + 1]` executes plan time point `points[i]`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaneFile {
    /// Process name.
    pub process: String,
    /// Plan time points, in execution order.
    pub points: Vec<u32>,
    /// Location names, one more than points.
    pub locations: Vec<String>,
}

/// What a Plan edge does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Executes the plan time point.
    Execute(u32),
    /// Executes it while breaking a requirement (a `viol!` copy of nature's edge).
    Violate(u32),
    /// Moves to the committed location where nature must act at its deadline.
    Force,
}

#[derive(Clone, Debug)]
enum Move {
    Goal,
    Wait,
    Take(Transition),
}

#[derive(Clone, Debug)]
struct Rule {
    zone: Vec<ClockConstraint>,
    action: Move,
}

/// A loaded strategy controller.
#[derive(Clone, Debug)]
pub(crate) struct Game {
    net: Network,
    scale: i64,
    delay: Vec<i64>,
    contingent: Vec<Option<(TimePointId, i64, i64)>>,
    /// `roles[process][edge]`.
    roles: Vec<Vec<Option<Role>>>,
    /// Plan points merged into the origin by the encoding: executed at tick 0.
    at_origin: Vec<TimePointId>,
    /// Plan points executed with each point (merged into it by the encoding).
    with: Vec<Vec<u32>>,
    observer: Option<ProcessId>,
    /// The StateVars' `bad` flag (a succession or a domain duration broken).
    bad_var: Option<usize>,
    rules: HashMap<DiscreteState, Vec<Rule>>,
    n_rules: usize,
}

fn bad(msg: impl Into<String>) -> ControllerError {
    ControllerError::Game(msg.into())
}

/// Observation delay of every plan point under the game's ε-reaction rewriting in the
/// standard semantics: one tick per non-rigid contingent link on its chain of activations
/// (the one rule of [`crate::encode`]). With instantaneous reaction nothing is observed late.
fn depths(plan: &Plan, semantics: Semantics) -> Result<Vec<i64>, ControllerError> {
    if semantics == Semantics::InstantaneousReaction {
        return Ok(vec![0; plan.network.time_points.len()]);
    }
    let links = plan.network.contingents.iter().map(|c| {
        (
            c.activation.index(),
            c.contingent.index(),
            c.bounds.lb == c.bounds.ub,
        )
    });
    crate::encode::observation_delays(plan.network.time_points.len(), links)
        .ok_or_else(|| bad("contingent links to unknown time points, or a cycle of them"))
}

fn holds(cs: &[ClockConstraint], clocks: &[i64]) -> bool {
    cs.iter().all(|c| {
        let d = i128::from(clocks[c.i.index()]) - i128::from(clocks[c.j.index()]);
        let b = i128::from(c.bound);
        if c.strict {
            d < b
        } else {
            d <= b
        }
    })
}

/// Parses one zone as printed by tga (`x>=3 && x-y<2`, `true`, `false`); `None` for `false`.
fn parse_zone(text: &str, clocks: &[String]) -> Result<Option<Vec<ClockConstraint>>, String> {
    let text = text.trim();
    if text == "false" {
        return Ok(None);
    }
    let mut out = Vec::new();
    if text == "true" {
        return Ok(Some(out));
    }
    let clock = |name: &str| {
        clocks
            .iter()
            .position(|c| c == name.trim())
            .map(|i| ClockId(i as u32))
            .ok_or_else(|| format!("unknown clock `{name}` in zone `{text}`"))
    };
    for atom in text.split("&&") {
        let atom = atom.trim();
        let at = atom
            .find(['<', '>'])
            .ok_or_else(|| format!("no comparison in `{atom}`"))?;
        let (lhs, rest) = atom.split_at(at);
        let (op, rhs) = if let Some(r) = rest.strip_prefix("<=") {
            ("<=", r)
        } else if let Some(r) = rest.strip_prefix(">=") {
            (">=", r)
        } else {
            rest.split_at(1)
        };
        let c: i64 = rhs
            .trim()
            .parse()
            .map_err(|_| format!("bad constant in `{atom}`"))?;
        let (i, j) = match lhs.split_once('-') {
            Some((a, b)) => (clock(a)?, clock(b)?),
            None => (clock(lhs)?, ClockId::ZERO),
        };
        out.push(match op {
            "<=" | "<" => ClockConstraint {
                i,
                j,
                bound: c,
                strict: op == "<",
            },
            // `x >= c` is `0 - x <= -c`.
            _ => ClockConstraint {
                i: j,
                j: i,
                bound: c
                    .checked_neg()
                    .ok_or_else(|| format!("constant out of range in `{atom}`"))?,
                strict: op == ">",
            },
        });
    }
    Ok(Some(out))
}

impl Game {
    /// Loads the game part of a controller for `plan`, encoded in `semantics`.
    pub(crate) fn load(
        plan: &Plan,
        file: &GameFile,
        semantics: Semantics,
    ) -> Result<Game, ControllerError> {
        let sys = tga::xta::parse(&file.model, "controller.json#model")
            .map_err(|e| bad(format!("model: {e}")))?;
        let net = Network::compile(&sys).map_err(|e| bad(format!("model: {e}")))?;
        let n = plan.network.time_points.len();
        let delay = depths(plan, semantics)?;
        let k = 2 * delay.iter().copied().max().unwrap_or(0) + 1;
        if k != file.scale {
            return Err(bad(format!(
                "scale {} does not match the plan's contingent depth in the {semantics} semantics (expected {k})",
                file.scale
            )));
        }
        let mut contingent = vec![None; n];
        for c in &plan.network.contingents {
            let (Some(lo), Some(hi)) = (c.bounds.lb.as_finite(), c.bounds.ub.as_finite()) else {
                return Err(ControllerError::Unbounded);
            };
            let shift = delay[c.contingent.index()] - delay[c.activation.index()];
            let tick = |v: i64| {
                v.checked_mul(k)
                    .and_then(|x| x.checked_add(shift))
                    .ok_or_else(|| bad("contingent bound out of range"))
            };
            contingent[c.contingent.index()] =
                Some((TimePointId(c.activation.0), tick(lo)?, tick(hi)?));
        }
        let mut roles: Vec<Vec<Option<Role>>> = net
            .processes
            .iter()
            .map(|p| vec![None; p.edges.len()])
            .collect();
        let mut in_lane = vec![false; n];
        in_lane[0] = true;
        let viol = net.channels.iter().position(|c| c.name == "viol");
        for lane in &file.lanes {
            let pid = net
                .process_by_name(&lane.process)
                .ok_or_else(|| bad(format!("no process `{}` in the model", lane.process)))?;
            if lane.locations.len() != lane.points.len() + 1 {
                return Err(bad(format!(
                    "lane {}: locations do not match points",
                    lane.process
                )));
            }
            let pr = net.process(pid);
            let name = |l: tga::model::LocationId| pr.locations[l.index()].name.as_str();
            for (pos, &p) in lane.points.iter().enumerate() {
                let slot = in_lane
                    .get_mut(p as usize)
                    .ok_or_else(|| bad(format!("lane {}: no time point {p}", lane.process)))?;
                *slot = true;
                let (from, to, hold) = (
                    lane.locations[pos].as_str(),
                    lane.locations[pos + 1].as_str(),
                    format!("f{pos}"),
                );
                for (e, ed) in pr.edges.iter().enumerate() {
                    let (s, t) = (name(ed.source), name(ed.target));
                    let violates = ed
                        .sync
                        .as_ref()
                        .is_some_and(|sy| Some(sy.base.index()) == viol);
                    roles[pid.index()][e] = if (s == from || s == hold) && t == to {
                        Some(if violates {
                            Role::Violate(p)
                        } else {
                            Role::Execute(p)
                        })
                    } else if s == from && t == hold {
                        Some(Role::Force)
                    } else {
                        roles[pid.index()][e]
                    };
                }
            }
        }
        let mut with = vec![Vec::new(); n];
        for &[p, q] in &file.merged {
            let (Some(slot), Some(list)) = (in_lane.get_mut(p as usize), with.get_mut(q as usize))
            else {
                return Err(bad(format!("merged points {p}, {q}: no such time point")));
            };
            *slot = true;
            list.push(p);
        }
        let at_origin = (0..n)
            .filter(|&p| !in_lane[p])
            .map(|p| TimePointId(p as u32))
            .collect();
        let observer = net.process_by_name("Observer");
        let sj = &file.strategy;
        if sj.clocks.len() != net.dim() {
            return Err(bad(format!(
                "strategy over {} clocks, model has {}",
                sj.clocks.len(),
                net.dim()
            )));
        }
        let mut rules = HashMap::new();
        let mut n_rules = 0;
        let mut moves = Vec::new();
        for st in &sj.states {
            let state = Self::discrete(&net, &st.locations, &st.variables)?;
            moves.clear();
            net.transitions(&state, &mut moves)
                .map_err(|e| bad(format!("strategy state: {e}")))?;
            let mut list = Vec::new();
            for r in &st.rules {
                let Some(zone) = parse_zone(&r.zone, &sj.clocks).map_err(bad)? else {
                    continue;
                };
                let action = match (r.action.as_str(), &r.transition) {
                    ("goal", _) => Move::Goal,
                    ("wait", _) => Move::Wait,
                    ("take", Some(label)) => Move::Take(
                        moves
                            .iter()
                            .find(|t| net.describe(t) == *label)
                            .cloned()
                            .ok_or_else(|| {
                                bad(format!(
                                    "strategy move `{label}` is not a move of {}",
                                    net.describe_state(&state)
                                ))
                            })?,
                    ),
                    (a, _) => return Err(bad(format!("unknown strategy action `{a}`"))),
                };
                list.push(Rule { zone, action });
            }
            n_rules += list.len();
            rules.insert(state, list);
        }
        let bad_var = net.vars.iter().position(|v| v.name == "bad");
        Ok(Game {
            net,
            scale: k,
            delay,
            contingent,
            roles,
            at_origin,
            with,
            observer,
            bad_var,
            rules,
            n_rules,
        })
    }

    fn discrete(
        net: &Network,
        locations: &[String],
        variables: &[(String, i32)],
    ) -> Result<DiscreteState, ControllerError> {
        if locations.len() != net.processes.len() || variables.len() != net.vars.len() {
            return Err(bad("strategy state does not match the model's processes"));
        }
        let mut s = net.initial_state();
        for (i, l) in locations.iter().enumerate() {
            let pr = &net.processes[i];
            let loc = l
                .strip_prefix(&format!("{}.", pr.name))
                .and_then(|l| pr.locations.iter().position(|x| x.name == l))
                .ok_or_else(|| bad(format!("unknown location `{l}`")))?;
            s.locs[i] = tga::model::LocationId(loc as u32);
        }
        for (i, (name, v)) in variables.iter().enumerate() {
            if net.vars[i].name != *name {
                return Err(bad(format!("unknown variable `{name}`")));
            }
            s.vars[i] = *v;
        }
        Ok(s)
    }

    /// Ticks per plan unit.
    pub(crate) fn scale(&self) -> i64 {
        self.scale
    }

    /// Observation delay of a plan point, ticks.
    pub(crate) fn delay(&self, p: TimePointId) -> i64 {
        self.delay.get(p.index()).copied().unwrap_or(0)
    }

    /// `(activation, min, max)` in ticks, observation to observation.
    pub(crate) fn contingent(&self, p: TimePointId) -> Option<(TimePointId, i64, i64)> {
        self.contingent.get(p.index()).copied().flatten()
    }

    /// Discrete states and rules of the strategy.
    pub(crate) fn size(&self) -> (usize, usize) {
        (self.rules.len(), self.n_rules)
    }

    /// The timed automata network.
    pub(crate) fn network(&self) -> &Network {
        &self.net
    }
}

/// Why the game run could not go on: a rule and the situation.
#[derive(Clone, Debug)]
pub(crate) enum GameFault {
    /// A constraint of the plan is broken (an Observer edge is enabled).
    Broken(String),
    /// The concrete state is outside the strategy's winning region.
    Lost(String),
}

/// The concrete game state of one execution.
#[derive(Clone, Debug)]
pub(crate) struct GameRun {
    state: DiscreteState,
    clocks: Vec<i64>,
    at: i64,
    begun: bool,
    schedule: Vec<Option<i64>>,
    moves: Vec<Transition>,
    cs: Vec<ClockConstraint>,
}

impl GameRun {
    pub(crate) fn new(g: &Game, points: usize) -> Self {
        GameRun {
            state: g.net.initial_state(),
            clocks: vec![0; g.net.dim()],
            at: 0,
            begun: false,
            schedule: vec![None; points],
            moves: Vec::new(),
            cs: Vec::new(),
        }
    }

    pub(crate) fn schedule(&self) -> &[Option<i64>] {
        &self.schedule
    }

    fn advance(&mut self, now: i64) {
        let d = now.saturating_sub(self.at);
        if d > 0 {
            self.clocks
                .iter_mut()
                .skip(1)
                .for_each(|c| *c = c.saturating_add(d));
            self.at = now;
        }
    }

    /// Fires `t` at the current valuation if it is enabled; the new state.
    fn fire(&mut self, g: &Game, t: &Transition) -> Result<bool, String> {
        self.cs.clear();
        g.net
            .guard_clocks(&self.state, t, &mut self.cs)
            .map_err(|e| e.to_string())?;
        if !holds(&self.cs, &self.clocks) {
            return Ok(false);
        }
        let (next, assigns) = g.net.fire(&self.state, t).map_err(|e| e.to_string())?;
        let mut clocks = self.clocks.clone();
        for a in &assigns {
            clocks[a.clock.index()] = a.value;
        }
        self.cs.clear();
        g.net
            .invariant_clocks(&next, &mut self.cs)
            .map_err(|e| e.to_string())?;
        if !g.net.invariant_holds(&next).map_err(|e| e.to_string())? || !holds(&self.cs, &clocks) {
            return Ok(false);
        }
        self.state = next;
        self.clocks = clocks;
        Ok(true)
    }

    /// The plan points a move executes (with the points merged into them), and whether by
    /// a requirement-breaking copy.
    fn executed(g: &Game, t: &Transition) -> Vec<(u32, bool)> {
        t.parts
            .iter()
            .filter_map(|&(p, e)| match g.roles[p.index()][e.index()] {
                Some(Role::Execute(x)) => Some((x, false)),
                Some(Role::Violate(x)) => Some((x, true)),
                _ => None,
            })
            .flat_map(|(x, v)| {
                let also = g.with.get(x as usize).into_iter().flatten();
                std::iter::once((x, v)).chain(also.map(move |&y| (y, v)))
            })
            .collect()
    }

    /// A broken plan constraint: the Observer in `Error`, or one of its unsynchronised
    /// (monitoring) edges enabled now.
    fn monitor(&mut self, g: &Game) -> Result<Option<String>, String> {
        let Some(obs) = g.observer else {
            return Ok(None);
        };
        let pr = g.net.process(obs);
        if pr.locations[self.state.locs[obs.index()].index()].name == "Error" {
            return Ok(Some("the game's Observer is in Error".into()));
        }
        self.moves.clear();
        g.net
            .transitions(&self.state, &mut self.moves)
            .map_err(|e| e.to_string())?;
        for t in &self.moves {
            if t.parts.len() != 1 || t.parts[0].0 != obs {
                continue;
            }
            self.cs.clear();
            g.net
                .guard_clocks(&self.state, t, &mut self.cs)
                .map_err(|e| e.to_string())?;
            if holds(&self.cs, &self.clocks) {
                return Ok(Some(format!("monitor `{}` enabled", g.net.describe(t))));
            }
        }
        Ok(None)
    }

    /// Nature executed contingent point `p` at tick `tick` (bounds already checked).
    pub(crate) fn observe(&mut self, g: &Game, p: TimePointId, tick: i64) -> Result<(), GameFault> {
        self.advance(tick);
        self.moves.clear();
        g.net
            .transitions(&self.state, &mut self.moves)
            .map_err(|e| GameFault::Lost(e.to_string()))?;
        let mine: Vec<Transition> = self
            .moves
            .iter()
            .filter(|t| Self::executed(g, t).iter().any(|&(x, _)| x == p.0))
            .cloned()
            .collect();
        let mut nominal = None;
        for t in &mine {
            let mut probe = self.clone();
            if !probe.fire(g, t).map_err(GameFault::Lost)? {
                continue;
            }
            let violating = Self::executed(g, t).iter().any(|&(_, v)| v)
                || g.bad_var.is_some_and(|b| probe.state.vars[b] == 1);
            if violating {
                return Err(GameFault::Broken(format!(
                    "the observation breaks a plan constraint (game move `{}`)",
                    g.net.describe(t)
                )));
            }
            if nominal.is_none() {
                nominal = Some(probe);
            }
        }
        match nominal {
            Some(mut next) => {
                next.schedule[p.index()] = Some(tick);
                *self = next;
                Ok(())
            }
            None => Err(GameFault::Lost(format!(
                "the game has no move for this observation at {}",
                g.net.describe_state(&self.state)
            ))),
        }
    }

    /// What to do at tick `now`: the points to execute (in order), then the delay until the
    /// decision may change (`Some(None)`: only an observation can make progress), or `None`
    /// when the goal is reached.
    pub(crate) fn decide(
        &mut self,
        g: &Game,
        now: i64,
        out: &mut Vec<TimePointId>,
    ) -> Result<Option<Option<i64>>, GameFault> {
        self.advance(now);
        if !self.begun {
            self.begun = true;
            self.schedule[0] = Some(0);
            for &p in &g.at_origin {
                self.schedule[p.index()] = Some(0);
                out.push(p);
            }
        }
        for _ in 0..4 * (self.schedule.len() + 2) {
            if let Some(m) = self.monitor(g).map_err(GameFault::Lost)? {
                return Err(GameFault::Broken(m));
            }
            let rules = g.rules.get(&self.state);
            let rule = rules.and_then(|r| r.iter().find(|r| holds(&r.zone, &self.clocks)));
            let Some(rule) = rule else {
                return Err(GameFault::Lost(format!(
                    "outside the strategy's winning region at {} (clocks {:?})",
                    g.net.describe_state(&self.state),
                    &self.clocks[1..]
                )));
            };
            match &rule.action {
                Move::Goal => return Ok(None),
                Move::Wait => {
                    return Ok(Some(
                        self.next_change(rules.map_or(&[][..], |r| &r[..]))
                            .map(|d| now.saturating_add(d)),
                    ));
                }
                Move::Take(t) => {
                    let t = t.clone();
                    if !self.fire(g, &t).map_err(GameFault::Lost)? {
                        return Err(GameFault::Lost(format!(
                            "the strategy prescribes the disabled move `{}`",
                            g.net.describe(&t)
                        )));
                    }
                    for (x, _) in Self::executed(g, &t) {
                        self.schedule[x as usize] = Some(now);
                        out.push(TimePointId(x));
                    }
                }
            }
        }
        Err(GameFault::Lost("the strategy makes no progress".into()))
    }

    /// The least delay `d > 0` (ticks) at which some rule zone of the state starts or stops
    /// holding: before it, the first matching rule stays the same.
    fn next_change(&self, rules: &[Rule]) -> Option<i64> {
        let mut best: Option<i64> = None;
        let mut take = |d: i64| {
            if d > 0 {
                best = Some(best.map_or(d, |b| b.min(d)));
            }
        };
        'rules: for r in rules {
            let (mut lo, mut hi) = (0i64, None::<i64>);
            for c in &r.zone {
                let (i, j) = (c.i.index(), c.j.index());
                // Integer delays only: a strict bound excludes its end point.
                let adj = i64::from(c.strict);
                match (i, j) {
                    (0, 0) => {}
                    (0, j) => lo = lo.max((-c.bound).saturating_sub(self.clocks[j]) + adj),
                    (i, 0) => {
                        let h = c.bound.saturating_sub(self.clocks[i]) - adj;
                        hi = Some(hi.map_or(h, |x| x.min(h)));
                    }
                    _ => {
                        if !holds(std::slice::from_ref(c), &self.clocks) {
                            continue 'rules;
                        }
                    }
                }
            }
            if hi.is_some_and(|h| h < lo) {
                continue;
            }
            take(lo);
            if let Some(h) = hi {
                take(h.saturating_add(1));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zones_parse_as_printed_by_tga() {
        let clocks = vec!["t(0)".to_string(), "x".into(), "c_a".into()];
        let z = parse_zone("x>=3 && c_a<9 && x-c_a<=-2 && c_a>1", &clocks)
            .unwrap()
            .unwrap();
        assert!(holds(&z, &[0, 4, 6]));
        assert!(!holds(&z, &[0, 2, 4])); // x < 3
        assert!(!holds(&z, &[0, 3, 9])); // c_a = 9 is not < 9
        assert!(!holds(&z, &[0, 5, 6])); // x - c_a = -1 > -2
        assert!(!holds(&z, &[0, 4, 1])); // c_a = 1 is not > 1
        assert_eq!(parse_zone("true", &clocks).unwrap(), Some(vec![]));
        assert_eq!(parse_zone("false", &clocks).unwrap(), None);
        assert!(parse_zone("y<=3", &clocks).is_err());
        assert!(parse_zone("x<=", &clocks).is_err());
        assert!(parse_zone("x", &clocks).is_err());
    }
}
