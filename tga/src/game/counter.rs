//! Counter-strategies: how the environment spoils every controller behaviour, from the losing
//! initial state, as a tree over concrete states.
//!
//! At a losing concrete state the environment lets time pass and watches, instant by instant
//! (the interesting instants of [`super::sim`]): as soon as an uncontrollable move into a
//! losing state is enabled, or the objective is violated, it spoils; before that, every
//! controllable move the controller could take leads to a losing state too (otherwise the state
//! would be winning), and the tree branches on the earliest and latest instant of each. This is
//! exactly the fixpoint's reason for a state to be losing, so the tree is sound whenever the
//! losing sets are exact (the solver ran to its fixpoint) or, for safety, under-approximated.

use super::sim::PlayOutcome;
use super::sim::{fire, holds, instants, step_info, Concrete};
use super::solver::{Game, Mode};
use super::zone_text::{contains, frac};
use super::GameError;
use crate::dbm::Dbm;
use crate::model::ClockConstraint;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::fmt::Write;

/// A node of the counter-strategy tree.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct CounterNode {
    /// The concrete state: `(P.a, Q.b) i=1 x=3/2`.
    pub state: String,
    /// What the environment does here, or why the play is already lost.
    pub environment: String,
    /// The environment's spoiling move, leading to `spoiled`.
    pub spoiled: Option<Box<CounterNode>>,
    /// Controller alternatives before the environment acts: (move and time, resulting node).
    pub controller: Vec<(String, CounterNode)>,
}

/// The environment's winning behaviour against every controller.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct CounterStrategy {
    pub root: CounterNode,
}

struct Ctx<'g, 'n> {
    game: &'g Game<'n>,
}

impl<'g, 'n> Ctx<'g, 'n> {
    /// Whether a concrete state is losing for the controller.
    fn losing(&mut self, c: &Concrete) -> bool {
        let arena = &self.game.arena;
        let Some(d) = arena.discretes.iter().position(|i| i.state == c.state) else {
            // Never reached by the exploration: only possible after a model error.
            return true;
        };
        let game = self.game;
        let value = &game.value[d];
        let inside = value.zones().iter().any(|z| contains(z, &c.clocks, c.den));
        match game.mode {
            Mode::Reach => !inside,
            Mode::Safety => inside,
        }
    }

    fn describe(&self, c: &Concrete) -> String {
        let net = self.game.arena.net;
        let mut s = net.describe_state(&c.state);
        for (k, name) in net.clocks.iter().enumerate().skip(1) {
            let _ = write!(s, " {name}={}", frac(c.clocks[k], c.den));
        }
        s
    }

    fn node(&mut self, mut c: Concrete, depth: usize) -> CounterNode {
        let label = self.describe(&c);
        let leaf = |environment: String| CounterNode {
            state: label.clone(),
            environment,
            spoiled: None,
            controller: Vec::new(),
        };
        let game = self.game;
        let net = game.arena.net;
        let objective = &game.arena.objective;
        let eval = |c: &Concrete, clocks: &[i128]| {
            let mut h = |x: &ClockConstraint| holds(x, clocks, c.den);
            let keep = objective
                .keep
                .eval(&c.state, &mut h, false)
                .unwrap_or(false);
            let goal = objective
                .goal
                .as_ref()
                .is_some_and(|g| g.eval(&c.state, &mut h, false).unwrap_or(false));
            keep || goal
        };
        if depth == 0 {
            return leaf("… (depth limit)".into());
        }
        let Ok(step) = step_info(net, &c.state, game.arena.dim) else {
            return leaf("model error in this state".into());
        };
        let zones: Vec<&Dbm> = step.guards.iter().collect();
        let (pts, inv_end) = instants(&mut c, &zones, &step);
        let mut controller = Vec::new();
        let mut first_last: HashMap<usize, (i128, i128)> = HashMap::new();
        for &d in &pts {
            if inv_end.is_some_and(|h| d > h) {
                break;
            }
            let at = Concrete {
                state: c.state.clone(),
                clocks: c.delayed(d),
                den: c.den,
            };
            if !eval(&at, &at.clocks) {
                let msg = format!("wait {}: the objective is violated", frac(d, c.den));
                return CounterNode {
                    state: label,
                    environment: msg,
                    spoiled: None,
                    controller: self.branches(&c, &step, first_last, depth),
                };
            }
            // The environment's precedence: it spoils at the first instant it can.
            for (k, t) in step.transitions.iter().enumerate() {
                if net.is_controllable(t) {
                    continue;
                }
                if let Ok(Some(n)) = fire(net, &at, &step, k) {
                    if self.losing(&n) {
                        let msg = format!("wait {}, then take {}", frac(d, c.den), net.describe(t));
                        let spoiled = Some(Box::new(self.node(n, depth - 1)));
                        controller = self.branches(&c, &step, first_last, depth);
                        return CounterNode {
                            state: label,
                            environment: msg,
                            spoiled,
                            controller,
                        };
                    }
                }
            }
            for (k, t) in step.transitions.iter().enumerate() {
                if net.is_controllable(t) && matches!(fire(net, &at, &step, k), Ok(Some(_))) {
                    let e = first_last.entry(k).or_insert((d, d));
                    e.1 = d;
                }
            }
        }
        let msg = if inv_end.is_some() {
            "time cannot pass any more and the environment has no spoiling move: the play is stuck"
        } else {
            "wait forever: the goal is never reached"
        };
        controller.extend(self.branches(&c, &step, first_last, depth));
        CounterNode {
            state: label,
            environment: msg.into(),
            spoiled: None,
            controller,
        }
    }

    /// The controller's alternatives at the earliest and latest instant each move is enabled.
    fn branches(
        &mut self,
        c: &Concrete,
        step: &super::sim::Step,
        first_last: HashMap<usize, (i128, i128)>,
        depth: usize,
    ) -> Vec<(String, CounterNode)> {
        let net = self.game.arena.net;
        let mut keys: Vec<_> = first_last.into_iter().collect();
        keys.sort_unstable();
        let mut out = Vec::new();
        for (k, (a, b)) in keys {
            let times = if a == b { vec![a] } else { vec![a, b] };
            for d in times {
                let at = Concrete {
                    state: c.state.clone(),
                    clocks: c.delayed(d),
                    den: c.den,
                };
                if let Ok(Some(n)) = fire(net, &at, step, k) {
                    let what = format!(
                        "controller waits {} and takes {}",
                        frac(d, c.den),
                        net.describe(&step.transitions[k])
                    );
                    out.push((what, self.node(n, depth - 1)));
                }
            }
        }
        out
    }
}

impl CounterStrategy {
    pub(crate) fn from_game(game: &Game<'_>, max_depth: usize) -> CounterStrategy {
        let net = game.arena.net;
        let mut ctx = Ctx { game };
        let c = Concrete {
            state: net.initial_state(),
            clocks: vec![0; game.arena.dim],
            den: 1,
        };
        CounterStrategy {
            root: ctx.node(c, max_depth.max(1)),
        }
    }

    /// The tree as indented text.
    pub fn to_text(&self) -> String {
        fn walk(n: &CounterNode, indent: usize, out: &mut String) {
            let pad = "  ".repeat(indent);
            let _ = writeln!(out, "{pad}State: {}", n.state);
            let _ = writeln!(out, "{pad}  environment: {}", n.environment);
            if let Some(s) = &n.spoiled {
                walk(s, indent + 2, out);
            }
            for (what, child) in &n.controller {
                let _ = writeln!(out, "{pad}  if the {what}:");
                walk(child, indent + 2, out);
            }
        }
        let mut out = String::new();
        walk(&self.root, 0, &mut out);
        out
    }
}

/// Plays the counter-strategy against a seeded random controller (random instants, random
/// enabled controllable moves) for at most `max_steps` moves; `won` in the outcome is the
/// controller's. The environment takes, at the first interesting instant up to and including
/// the controller's, an uncontrollable move into a losing state; when forced it prefers one.
pub fn play_counter(
    game: &Game<'_>,
    seed: u64,
    max_steps: usize,
) -> Result<PlayOutcome, GameError> {
    let net = game.arena.net;
    let dim = game.arena.dim;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut ctx = Ctx { game };
    let objective = &game.arena.objective;
    let mut c = Concrete {
        state: net.initial_state(),
        clocks: vec![0; dim],
        den: 1,
    };
    let mut trace = Vec::new();
    let status = |c: &Concrete, clocks: &[i128]| -> Result<(bool, bool), GameError> {
        let mut h = |x: &ClockConstraint| holds(x, clocks, c.den);
        let keep = objective.keep.eval(&c.state, &mut h, false)?;
        let goal = match &objective.goal {
            Some(g) => g.eval(&c.state, &mut h, false)?,
            None => false,
        };
        Ok((keep, goal))
    };
    let outcome = |won: bool, reason: &str, trace: Vec<String>| PlayOutcome {
        won,
        reason: reason.into(),
        trace,
        elapsed: (0, 1),
    };
    for _ in 0..max_steps {
        let step = step_info(net, &c.state, dim)?;
        let zones: Vec<&Dbm> = step.guards.iter().collect();
        let (pts, inv_end) = instants(&mut c, &zones, &step);
        let pts: Vec<i128> = pts
            .into_iter()
            .filter(|&d| inv_end.is_none_or(|h| d <= h))
            .collect();
        // The controller's random plan: an instant, and a move there if one is enabled.
        let pick = rng.gen_range(0..pts.len());
        let mut next = None;
        for (i, &d) in pts.iter().enumerate() {
            let at = Concrete {
                state: c.state.clone(),
                clocks: c.delayed(d),
                den: c.den,
            };
            let (keep, goal) = status(&at, &at.clocks)?;
            if goal && game.mode == Mode::Reach {
                return Ok(outcome(true, "goal reached", trace));
            }
            if !keep {
                return Ok(outcome(false, "objective violated", trace));
            }
            let mut spoil = None;
            let mut any_env = None;
            for (k, t) in step.transitions.iter().enumerate() {
                if !net.is_controllable(t) {
                    if let Some(n) = fire(net, &at, &step, k)? {
                        if ctx.losing(&n) {
                            spoil = Some((k, n));
                            break;
                        }
                        any_env.get_or_insert((k, n));
                    }
                }
            }
            if let Some((k, n)) = spoil {
                next = Some((
                    n,
                    format!("{} (environment)", net.describe(&step.transitions[k])),
                ));
                break;
            }
            let last = i + 1 == pts.len();
            // At an invariant bound the controller must move if it can.
            if i == pick || (last && inv_end.is_some()) {
                let moves: Vec<usize> = (0..step.transitions.len())
                    .filter(|&k| {
                        net.is_controllable(&step.transitions[k])
                            && matches!(fire(net, &at, &step, k), Ok(Some(_)))
                    })
                    .collect();
                if !moves.is_empty() {
                    let k = moves[rng.gen_range(0..moves.len())];
                    let n = fire(net, &at, &step, k)?.expect("enabled");
                    next = Some((
                        n,
                        format!("{} (controller)", net.describe(&step.transitions[k])),
                    ));
                    break;
                }
            }
            if last && inv_end.is_some() {
                // Time cannot pass: a forced environment move, if any.
                if let Some((k, n)) = any_env {
                    next = Some((
                        n,
                        format!(
                            "{} (environment, forced)",
                            net.describe(&step.transitions[k])
                        ),
                    ));
                }
            }
        }
        let Some((n, who)) = next else {
            let won = game.mode == Mode::Safety;
            return Ok(outcome(won, "no move: the play ends", trace));
        };
        trace.push(who);
        c = n;
        let (keep, goal) = status(&c, &c.clocks.clone())?;
        if goal && game.mode == Mode::Reach {
            return Ok(outcome(true, "goal reached", trace));
        }
        if !keep {
            return Ok(outcome(false, "objective violated", trace));
        }
    }
    Ok(outcome(game.mode == Mode::Safety, "step limit", trace))
}
