//! Concrete plays of a strategy against an environment, checked against the objective
//! independently of the solver (formulas evaluated on the concrete states).
//!
//! Time is exact: clock values are integers over a common denominator that is doubled when a
//! point strictly between two interesting instants is needed. The interesting instants of a
//! delay are where some rule zone, the invariant or an uncontrollable guard starts or stops
//! holding; between two of them nothing changes, so the instants and the midpoints of the gaps
//! between them cover every behaviour of the delay.

use super::arena::zone_of;
use super::solver::{Game, Mode};
use super::strategy::{Decision, Strategy};
use super::zone_text::{admits, delay_window, frac};
use super::GameError;
use crate::bound::Bound;
use crate::dbm::Dbm;
use crate::model::{ClockConstraint, DiscreteState, Network, Transition};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An uncontrollable move the environment may take, with the delays (in units of `1/den`
/// from now) at which it is enabled among the interesting instants.
#[derive(Clone, Debug)]
pub struct EnvOption {
    pub transition: Transition,
    pub label: String,
    pub delays: Vec<i128>,
}

/// The environment's choice at one step: `None` to let the controller's intent happen.
pub trait Environment {
    /// `deadline` is the controller's planned delay (`None`: it waits forever); `forced` says
    /// time cannot pass beyond the deadline and the controller does not move, so some option
    /// must be taken (the first one is taken if `None` is returned).
    fn choose(
        &mut self,
        options: &[EnvOption],
        deadline: Option<i128>,
        forced: bool,
    ) -> Option<(usize, usize)>;
}

/// Seeded random environment: moves with probability `p_move`, at a random enabled instant.
pub struct RandomEnvironment {
    rng: ChaCha8Rng,
    p_move: f64,
}

impl RandomEnvironment {
    /// A random environment with its seed and move probability.
    pub fn new(seed: u64, p_move: f64) -> RandomEnvironment {
        RandomEnvironment {
            rng: ChaCha8Rng::seed_from_u64(seed),
            p_move,
        }
    }
}

impl Environment for RandomEnvironment {
    fn choose(
        &mut self,
        options: &[EnvOption],
        _deadline: Option<i128>,
        forced: bool,
    ) -> Option<(usize, usize)> {
        let usable: Vec<usize> = (0..options.len())
            .filter(|&k| !options[k].delays.is_empty())
            .collect();
        if usable.is_empty() || (!forced && !self.rng.gen_bool(self.p_move)) {
            return None;
        }
        let o = usable[self.rng.gen_range(0..usable.len())];
        Some((o, self.rng.gen_range(0..options[o].delays.len())))
    }
}

/// One scripted step: take the uncontrollable move labelled `label` (as printed by
/// [`Network::describe`]) at its earliest or latest enabled instant, or do nothing (`None`).
#[derive(Clone, Debug)]
pub struct ScriptedMove {
    pub label: Option<String>,
    pub latest: bool,
}

/// Replays a script, one entry per step; after the script, does nothing.
pub struct ScriptedEnvironment {
    script: std::vec::IntoIter<ScriptedMove>,
}

impl ScriptedEnvironment {
    /// An environment that follows `script`.
    pub fn new(script: Vec<ScriptedMove>) -> ScriptedEnvironment {
        ScriptedEnvironment {
            script: script.into_iter(),
        }
    }
}

impl Environment for ScriptedEnvironment {
    fn choose(
        &mut self,
        options: &[EnvOption],
        _deadline: Option<i128>,
        _forced: bool,
    ) -> Option<(usize, usize)> {
        let step = self.script.next()?;
        let label = step.label?;
        let o = options
            .iter()
            .position(|o| o.label == label && !o.delays.is_empty())?;
        Some((
            o,
            if step.latest {
                options[o].delays.len() - 1
            } else {
                0
            },
        ))
    }
}

/// How a play ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlayOutcome {
    /// Reachability: the goal was reached; safety: no violation within the step limit.
    pub won: bool,
    pub reason: String,
    /// The moves, with their times: `t=3/2: P.a -> P.b (controller)`.
    pub trace: Vec<String>,
    /// Total elapsed time as `(numerator, denominator)`.
    pub elapsed: (i128, i128),
}

/// A concrete state: clock values `clocks / den`.
#[derive(Clone, Debug)]
pub(crate) struct Concrete {
    pub state: DiscreteState,
    pub clocks: Vec<i128>,
    pub den: i128,
}

impl Concrete {
    pub(crate) fn refine(&mut self) {
        self.den *= 2;
        self.clocks.iter_mut().for_each(|c| *c *= 2);
    }

    fn normalise(&mut self) {
        while self.den > 1 && self.den % 2 == 0 && self.clocks.iter().all(|c| c % 2 == 0) {
            self.den /= 2;
            self.clocks.iter_mut().for_each(|c| *c /= 2);
        }
    }

    pub(crate) fn delayed(&self, d: i128) -> Vec<i128> {
        let mut v = self.clocks.clone();
        v.iter_mut().skip(1).for_each(|c| *c += d);
        v
    }
}

pub(crate) fn holds(c: &ClockConstraint, clocks: &[i128], den: i128) -> bool {
    Bound::new(c.bound, c.strict)
        .is_ok_and(|b| admits(b, clocks[c.i.index()] - clocks[c.j.index()], den))
}

/// Per-step context: the moves of the discrete state and their clock guards.
pub(crate) struct Step {
    pub transitions: Vec<Transition>,
    pub guards: Vec<Dbm>,
    pub invariant: Dbm,
    pub delay: bool,
}

pub(crate) fn step_info(net: &Network, s: &DiscreteState, dim: usize) -> Result<Step, GameError> {
    let mut transitions = Vec::new();
    net.transitions(s, &mut transitions)?;
    let mut guards = Vec::new();
    let mut cs = Vec::new();
    for t in &transitions {
        cs.clear();
        net.guard_clocks(s, t, &mut cs)?;
        guards.push(zone_of(dim, &cs)?);
    }
    cs.clear();
    net.invariant_clocks(s, &mut cs)?;
    let invariant = zone_of(dim, &cs)?;
    let delay = net.can_delay(s, &transitions);
    Ok(Step {
        transitions,
        guards,
        invariant,
        delay,
    })
}

/// Fires `t` at the current valuation if it is enabled (guard, target invariant).
pub(crate) fn fire(
    net: &Network,
    c: &Concrete,
    step: &Step,
    k: usize,
) -> Result<Option<Concrete>, GameError> {
    if !super::zone_text::contains(&step.guards[k], &c.clocks, c.den) {
        return Ok(None);
    }
    let (next, assigns) = net.fire(&c.state, &step.transitions[k])?;
    let mut clocks = c.clocks.clone();
    for a in &assigns {
        clocks[a.clock.index()] = i128::from(a.value) * c.den;
    }
    if !net.invariant_holds(&next)? {
        return Ok(None);
    }
    let mut cs = Vec::new();
    net.invariant_clocks(&next, &mut cs)?;
    if !cs.iter().all(|x| holds(x, &clocks, c.den)) {
        return Ok(None);
    }
    Ok(Some(Concrete {
        state: next,
        clocks,
        den: c.den,
    }))
}

/// The interesting delays from `c`: 0, every start / end of the given zones' delay windows,
/// sorted, bounded by the invariant's window; refines `c` so that midpoints are integral.
pub(crate) fn instants(c: &mut Concrete, zones: &[&Dbm], step: &Step) -> (Vec<i128>, Option<i128>) {
    loop {
        let inv = if step.delay {
            delay_window(&step.invariant, &c.clocks, c.den).and_then(|w| w.2)
        } else {
            Some(0)
        };
        let mut pts = vec![0i128];
        for z in zones
            .iter()
            .copied()
            .chain(std::iter::once(&step.invariant))
        {
            if let Some((lo, _, hi, _)) = delay_window(z, &c.clocks, c.den) {
                pts.push(lo);
                if let Some(h) = hi {
                    pts.push(h);
                }
            }
        }
        if let Some(h) = inv {
            pts.retain(|&p| p <= h);
        }
        pts.sort_unstable();
        pts.dedup();
        if pts.windows(2).all(|w| (w[1] - w[0]) % 2 == 0) {
            let mut out = Vec::with_capacity(2 * pts.len());
            for w in pts.windows(2) {
                out.push(w[0]);
                out.push((w[0] + w[1]) / 2);
            }
            let last = *pts.last().expect("0 is always there");
            out.push(last);
            if inv.is_none() {
                // Beyond every instant nothing changes any more.
                out.push(last + c.den);
            }
            return (out, inv);
        }
        c.refine();
    }
}

/// Plays `strategy` (of `game`) against `env` for at most `max_steps` moves.
pub fn play(
    game: &Game<'_>,
    strategy: &Strategy,
    env: &mut dyn Environment,
    max_steps: usize,
) -> Result<PlayOutcome, GameError> {
    let net = game.network();
    let dim = game.arena.dim;
    let objective = &game.arena.objective;
    let mut c = Concrete {
        state: net.initial_state(),
        clocks: vec![0; dim],
        den: 1,
    };
    let mut trace = Vec::new();
    let mut elapsed: (i128, i128) = (0, 1);
    let lost = |reason: String, trace: Vec<String>, elapsed| {
        Ok(PlayOutcome {
            won: false,
            reason,
            trace,
            elapsed,
        })
    };
    let check = |c: &Concrete, clocks: &[i128]| -> Result<(bool, bool), GameError> {
        let mut h = |x: &ClockConstraint| holds(x, clocks, c.den);
        let keep = objective.keep.eval(&c.state, &mut h, false)?;
        let goal = match &objective.goal {
            Some(g) => g.eval(&c.state, &mut h, false)?,
            None => false,
        };
        Ok((keep, goal))
    };
    for _ in 0..max_steps {
        let step = step_info(net, &c.state, dim)?;
        let mut zones = strategy.rule_zones(&c.state);
        zones.extend(step.guards.iter());
        let (pts, inv_end) = instants(&mut c, &zones, &step);
        // The controller's intent: the first instant with a move, the goal, or the boundary.
        let mut intent: Option<(i128, Option<Transition>)> = None;
        let mut goal_at = None;
        let mut reachable = Vec::new();
        for &d in &pts {
            let v = c.delayed(d);
            if inv_end.is_some_and(|h| d > h) {
                break;
            }
            let (keep, goal) = check(&c, &v)?;
            if goal && game.mode == Mode::Reach {
                goal_at = Some(d);
                reachable.push(d);
                break;
            }
            if !keep {
                reachable.push(d);
                intent = Some((d, None));
                break;
            }
            reachable.push(d);
            match strategy.decide(&c.state, &v, c.den) {
                None => {
                    return lost(
                        format!(
                            "left the winning region at {} after delay {d}/{}",
                            net.describe_state(&c.state),
                            c.den
                        ),
                        trace,
                        elapsed,
                    )
                }
                Some(Decision::Goal) => {
                    goal_at = Some(d);
                    break;
                }
                Some(Decision::Take { transition, .. }) => {
                    intent = Some((d, Some(transition.clone())));
                    break;
                }
                Some(Decision::Wait) => {}
            }
        }
        let deadline = goal_at.or(intent.as_ref().map(|p| p.0)).or(inv_end);
        let forced = goal_at.is_none() && intent.is_none() && inv_end.is_some();
        // The environment's options up to the deadline (inclusive: it has the precedence).
        let mut options = Vec::new();
        let mut succ = Vec::new();
        for (k, t) in step.transitions.iter().enumerate() {
            if net.is_controllable(t) {
                continue;
            }
            let mut delays = Vec::new();
            let mut targets = Vec::new();
            for &d in &reachable {
                if deadline.is_some_and(|dl| d > dl) {
                    break;
                }
                let at = Concrete {
                    state: c.state.clone(),
                    clocks: c.delayed(d),
                    den: c.den,
                };
                if let Some(n) = fire(net, &at, &step, k)? {
                    delays.push(d);
                    targets.push(n);
                }
            }
            if !delays.is_empty() {
                options.push(EnvOption {
                    transition: t.clone(),
                    label: net.describe(t),
                    delays,
                });
                succ.push(targets);
            }
        }
        if let (true, Some(h)) = (forced, inv_end) {
            let at = Concrete {
                state: c.state.clone(),
                clocks: c.delayed(h),
                den: c.den,
            };
            for (k, t) in step.transitions.iter().enumerate() {
                if net.is_controllable(t) && fire(net, &at, &step, k)?.is_some() {
                    return lost(
                        format!(
                            "the strategy waits at an invariant bound of {} although {} is enabled",
                            net.describe_state(&c.state),
                            net.describe(t)
                        ),
                        trace,
                        elapsed,
                    );
                }
            }
        }
        let mut choice = env.choose(&options, deadline, forced);
        if forced && choice.is_none() && !options.is_empty() {
            choice = options.iter().enumerate().find_map(|(o, opt)| {
                opt.delays
                    .iter()
                    .position(|&d| Some(d) == inv_end)
                    .map(|i| (o, i))
            });
        }
        let (d, next, who) = match (choice, &intent, goal_at) {
            (Some((o, i)), _, _) if o < options.len() && i < options[o].delays.len() => (
                options[o].delays[i],
                succ[o][i].clone(),
                format!("{} (environment)", options[o].label),
            ),
            (_, _, Some(d)) => {
                let elapsed = reduce((elapsed.0 * c.den + d * elapsed.1, elapsed.1 * c.den));
                return Ok(PlayOutcome {
                    won: true,
                    reason: "goal reached".into(),
                    trace,
                    elapsed,
                });
            }
            (_, Some((d, None)), _) => {
                return lost(
                    format!(
                        "left the objective at {} after delay {d}/{}",
                        net.describe_state(&c.state),
                        c.den
                    ),
                    trace,
                    elapsed,
                )
            }
            (_, Some((d, Some(t))), _) => {
                let at = Concrete {
                    state: c.state.clone(),
                    clocks: c.delayed(*d),
                    den: c.den,
                };
                let k = step
                    .transitions
                    .iter()
                    .position(|x| x == t)
                    .expect("strategy moves are moves of the state");
                match fire(net, &at, &step, k)? {
                    Some(n) => (*d, n, format!("{} (controller)", net.describe(t))),
                    None => {
                        return lost(
                            format!("strategy prescribed the disabled move {}", net.describe(t)),
                            trace,
                            elapsed,
                        )
                    }
                }
            }
            (_, None, None) => {
                let reason = if forced {
                    "stuck: time cannot pass and no move is possible"
                } else {
                    "the controller waits forever"
                };
                let won = game.mode == Mode::Safety;
                return Ok(PlayOutcome {
                    won,
                    reason: reason.into(),
                    trace,
                    elapsed: reduce(elapsed),
                });
            }
        };
        elapsed = reduce((elapsed.0 * c.den + d * elapsed.1, elapsed.1 * c.den));
        trace.push(format!("t={}: {who}", frac(elapsed.0, elapsed.1)));
        c = next;
        c.normalise();
        let (keep, goal) = check(&c, &c.clocks.clone())?;
        if goal && game.mode == Mode::Reach {
            return Ok(PlayOutcome {
                won: true,
                reason: "goal reached".into(),
                trace,
                elapsed,
            });
        }
        if !keep {
            return lost(
                format!("objective violated at {}", net.describe_state(&c.state)),
                trace,
                elapsed,
            );
        }
    }
    let won = game.mode == Mode::Safety;
    Ok(PlayOutcome {
        won,
        reason: format!("step limit {max_steps} reached"),
        trace,
        elapsed,
    })
}

fn reduce((n, d): (i128, i128)) -> (i128, i128) {
    fn gcd(a: i128, b: i128) -> i128 {
        if b == 0 {
            a.abs().max(1)
        } else {
            gcd(b, a % b)
        }
    }
    let g = gcd(n, d);
    (n / g, d / g)
}

/// Replays a prefix of choices (0 = no move, `1 + k` = the `k`-th (option, instant) pair in
/// order), then makes no move; records how many choices each step had.
struct TreeEnvironment {
    prefix: Vec<usize>,
    arity: Vec<usize>,
}

impl Environment for TreeEnvironment {
    fn choose(
        &mut self,
        options: &[EnvOption],
        _deadline: Option<i128>,
        _forced: bool,
    ) -> Option<(usize, usize)> {
        let pos = self.arity.len();
        let flat: Vec<(usize, usize)> = options
            .iter()
            .enumerate()
            .flat_map(|(o, opt)| (0..opt.delays.len()).map(move |i| (o, i)))
            .collect();
        self.arity.push(flat.len() + 1);
        let pick = self.prefix.get(pos).copied().unwrap_or(0);
        if pos >= self.prefix.len() {
            self.prefix.push(0);
        }
        pick.checked_sub(1).and_then(|k| flat.get(k).copied())
    }
}

/// The adversarial environment: plays `strategy` against every environment behaviour (every
/// uncontrollable move at every interesting instant, or none, at each step) up to `max_steps`
/// moves, at most `max_plays` plays. Returns the number of plays, all won, or the first lost
/// play.
pub fn check_all_plays(
    game: &Game<'_>,
    strategy: &Strategy,
    max_steps: usize,
    max_plays: usize,
) -> Result<Result<usize, PlayOutcome>, GameError> {
    let mut prefix: Vec<usize> = Vec::new();
    for n in 1..=max_plays {
        let mut env = TreeEnvironment {
            prefix: prefix.clone(),
            arity: Vec::new(),
        };
        let out = play(game, strategy, &mut env, max_steps)?;
        if !out.won {
            return Ok(Err(out));
        }
        // Next choice sequence: increment the last position that has an untried choice.
        let mut seq = env.prefix;
        seq.truncate(env.arity.len());
        loop {
            match seq.len() {
                0 => return Ok(Ok(n)),
                l if seq[l - 1] + 1 < env.arity[l - 1] => {
                    seq[l - 1] += 1;
                    break;
                }
                l => {
                    seq.truncate(l - 1);
                }
            }
        }
        prefix = seq;
    }
    Ok(Ok(max_plays))
}
