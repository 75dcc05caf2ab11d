//! The on-the-fly solver (Cassez, David, Fleury, Larsen, Lime, CONCUR 2005).

use super::arena::{Arena, DiscreteId, Objective, StateId};
use super::counter::CounterStrategy;
use super::strategy::{Action, Piece, Strategy};
use super::GameError;
use crate::federation::Federation;
use crate::model::Network;
use crate::query::{ControlObjective, Formula, Query};
use std::collections::{BinaryHeap, VecDeque};
use std::time::{Duration, Instant};

/// Limits of a solver run.
#[derive(Clone, Debug)]
pub struct SolveOptions {
    /// Give up (verdict [`Verdict::Unknown`]) after this many symbolic states.
    pub max_states: usize,
    /// Give up after this much time.
    pub timeout: Option<Duration>,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            max_states: 1_000_000,
            timeout: None,
        }
    }
}

/// How the explored valuations of one discrete state are kept as symbolic states.
///
/// Values are per discrete state and exact on every valuation of every explored zone (an
/// explored zone's moves are computed from the zone itself), so any cover of the reachable
/// valuations that is closed under the moves gives the right verdict: the choice only trades
/// the number of symbolic states against the size of their zones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Cover {
    /// One zone per discrete state, the convex hull of every zone reached there (re-explored
    /// when it grows). Interleavings of concurrent clock resets, which give many zones whose
    /// union is not convex, then share one state.
    #[default]
    Hull,
    /// Every reached zone not inside the union of the explored ones is a state of its own.
    Zones,
}

/// The extrapolation applied to explored zones (it only enlarges them, so by the argument of
/// [`Cover`] both are sound; it bounds the number of zones).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Extrapolation {
    /// `Extra⁺_LU` (Behrmann, Bouyer, Larsen, Pelánek 2006): separate lower- and upper-bound
    /// constants, the coarser.
    #[default]
    Lu,
    /// Classic maximal bounds `Extra_M`.
    MaxBounds,
}

/// How the game graph is explored (see [`Cover`] and [`Extrapolation`]); the default is the
/// fastest on plan-shaped games, the others serve as independent checks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exploration {
    pub cover: Cover,
    pub extrapolation: Extrapolation,
}

/// The outcome for the initial state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The controller has a winning strategy.
    Winning,
    /// The environment can prevent the controller from winning.
    Losing,
    /// A limit was reached first.
    Unknown,
}

/// Size and effort of a solver run.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct GameStats {
    pub symbolic_states: usize,
    pub discrete_states: usize,
    pub explored: usize,
    pub reevaluations: usize,
    /// Largest number of zones in one state's winning (or losing) federation.
    pub max_federation: usize,
    pub seconds: f64,
}

/// Whether the controller plays reachability (`Win` grows) or safety (the environment's
/// reachability of the unsafe states: `Lose` grows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mode {
    Reach,
    Safety,
}

/// A solved (or partly solved) game.
pub struct Game<'n> {
    pub(crate) arena: Arena<'n>,
    pub(crate) mode: Mode,
    /// Per discrete state: `Win` (reachability) or `Lose` (safety). Winning is a property of
    /// concrete states, so the symbolic states of one discrete state share it.
    pub(crate) value: Vec<Federation>,
    /// Reachability, per discrete state: the strategy pieces in the order they were found,
    /// with their rank.
    pub(crate) pieces: Vec<Vec<Piece>>,
    pub(crate) verdict: Verdict,
    pub(crate) stats: GameStats,
}

fn compile_objective(net: &Network, q: &Query) -> Result<(Objective, Mode), GameError> {
    let Query::Control { objective, .. } = q else {
        return Err(GameError::NotAControlQuery(q.to_string()));
    };
    let f = |e| Formula::compile(net, e).map_err(GameError::from);
    Ok(match objective {
        ControlObjective::Reach(g) => (
            Objective {
                keep: f(&crate::expr::Expr::Bool(true))?,
                goal: Some(f(g)?),
            },
            Mode::Reach,
        ),
        ControlObjective::Until(p, g) => (
            Objective {
                keep: f(p)?,
                goal: Some(f(g)?),
            },
            Mode::Reach,
        ),
        ControlObjective::Safety(p) => (
            Objective {
                keep: f(p)?,
                goal: None,
            },
            Mode::Safety,
        ),
        ControlObjective::WeakUntil(..) => {
            return Err(GameError::Unsupported(
                "`control: A[ φ W ψ ]` (weak until)".into(),
            ))
        }
    })
}

/// Solves a `control:` query on `net` (the `control_t*` prefix is ignored here; see
/// [`super::solve_time_optimal`]).
pub fn solve<'n>(net: &'n Network, q: &Query, opts: &SolveOptions) -> Result<Game<'n>, GameError> {
    solve_with(net, q, opts, Exploration::default())
}

/// [`solve`] with a chosen [`Exploration`].
pub fn solve_with<'n>(
    net: &'n Network,
    q: &Query,
    opts: &SolveOptions,
    exploration: Exploration,
) -> Result<Game<'n>, GameError> {
    let (objective, mode) = compile_objective(net, q)?;
    let arena = Arena::new(net, objective, 0, 0, None, exploration)?;
    Game::run(arena, mode, opts)
}

impl<'n> Game<'n> {
    pub(crate) fn run(
        mut arena: Arena<'n>,
        mode: Mode,
        opts: &SolveOptions,
    ) -> Result<Game<'n>, GameError> {
        let start = Instant::now();
        let initial = arena.initial()?;
        let mut game = Game {
            arena,
            mode,
            value: Vec::new(),
            pieces: Vec::new(),
            verdict: Verdict::Unknown,
            stats: GameStats::default(),
        };
        let Some(s0) = initial else {
            // The initial state violates its invariant: no play exists.
            game.verdict = match mode {
                Mode::Reach => Verdict::Losing,
                Mode::Safety => Verdict::Winning,
            };
            return Ok(game);
        };
        game.discovered(s0)?;
        let d0 = game.arena.state(s0).discrete;
        let mut explore: VecDeque<StateId> = VecDeque::from([s0]);
        // Re-evaluations go latest-discovered first: in breadth-first order that is roughly
        // from the goal backwards, so a state is mostly re-evaluated after its successors.
        let mut reeval: BinaryHeap<StateId> = BinaryHeap::new();
        let mut queued: Vec<bool> = vec![false; 1];
        let mut rank: u64 = 0;
        let mut draining = false;
        game.verdict = loop {
            if game.decided(d0) {
                break match mode {
                    Mode::Reach => Verdict::Winning,
                    Mode::Safety => Verdict::Losing,
                };
            }
            if opts.timeout.is_some_and(|t| start.elapsed() > t) {
                break Verdict::Unknown;
            }
            // Back-propagation runs in rounds: when the exploration queue is empty, or when
            // the pending re-evaluations reach a quarter of it (so that the initial state can
            // still be decided early). Re-evaluating after every exploration step sends one
            // wave back along the whole game per new goal state.
            let propagate = explore.is_empty() || reeval.len() * 4 >= explore.len() || draining;
            draining = propagate && !reeval.is_empty();
            if let Some(s) = if propagate { reeval.pop() } else { None } {
                queued[s.0 as usize] = false;
                if game.arena.state(s).superseded {
                    continue;
                }
                game.stats.reevaluations += 1;
                if let Some(delta_down) = game.reevaluate(s, &mut rank)? {
                    let d = game.arena.state(s).discrete.0 as usize;
                    // The states moving into `d`, and the other states of `d` that can delay
                    // into the new part (they see it through the shared value).
                    // (Unexplored states are queued when explored: without their moves they
                    // would seem safe.)
                    let siblings = game.arena.by_discrete[d].iter().filter(|&&t| {
                        t != s
                            && game.arena.state(t).explored
                            && delta_down
                                .zones()
                                .iter()
                                .any(|z| z.intersects(&game.arena.state(t).zone))
                    });
                    for &p in game.arena.deps[d].iter().chain(siblings) {
                        if !queued[p.0 as usize] {
                            queued[p.0 as usize] = true;
                            reeval.push(p);
                        }
                    }
                }
                continue;
            }
            let Some(s) = explore.pop_front() else {
                break match mode {
                    Mode::Reach => Verdict::Losing,
                    Mode::Safety => Verdict::Winning,
                };
            };
            if game.arena.states.len() > opts.max_states {
                break Verdict::Unknown;
            }
            if game.arena.state(s).superseded {
                continue;
            }
            game.stats.explored += 1;
            for t in game.arena.explore(s)? {
                game.discovered(t)?;
                game.stats.discrete_states = game.arena.discretes.len();
                queued.push(false);
                explore.push_back(t);
            }
            // Worth re-evaluating only when the state or a successor has a non-empty value
            // (otherwise the value stays empty).
            let st = game.arena.state(s);
            let trivial = game.value[st.discrete.0 as usize].is_empty()
                && st
                    .moves
                    .iter()
                    .all(|m| game.value[m.target.0 as usize].is_empty());
            if !trivial && !queued[s.0 as usize] {
                queued[s.0 as usize] = true;
                reeval.push(s);
            }
        };
        game.stats.symbolic_states = game.arena.states.len();
        game.stats.discrete_states = game.arena.discretes.len();
        game.stats.max_federation = game.value.iter().map(|f| f.len()).max().unwrap_or(0);
        game.stats.seconds = start.elapsed().as_secs_f64();
        Ok(game)
    }

    /// A new state adds its goal valuations (reachability) or its unsafe ones to the value of
    /// its discrete state.
    fn discovered(&mut self, s: StateId) -> Result<(), GameError> {
        let dim = self.arena.dim;
        while self.value.len() < self.arena.discretes.len() {
            self.value.push(Federation::empty(dim));
            self.pieces.push(Vec::new());
        }
        let zone = &self.arena.state(s).zone;
        let d = self.arena.state(s).discrete.0 as usize;
        let info = self.arena.info(s);
        let v = match self.mode {
            Mode::Reach => info.goal.intersect_dbm(zone),
            Mode::Safety => info.avoid.intersect_dbm(zone),
        };
        super::in_range(v.overflowed(), || {
            self.arena.net.describe_state(&info.state)
        })?;
        // Whole zones, not their parts outside the value: a new zone of a discrete state often
        // contains the older ones, which it then replaces.
        if self.mode == Mode::Reach {
            self.pieces[d].extend(v.zones().iter().map(|z| Piece {
                rank: 0,
                zone: z.clone(),
                action: Action::Goal,
            }));
        }
        self.value[d].union_with(&v);
        Ok(())
    }

    /// Whether the initial valuation (all clocks 0) is in the initial state's value.
    fn decided(&self, d0: DiscreteId) -> bool {
        let zeros = vec![0i64; self.arena.dim];
        self.value[d0.0 as usize].contains_scaled(&zeros, 1)
    }

    /// Recomputes the value of `s` from its successors'; when the value of its discrete state
    /// grew, returns the past of the new part.
    fn reevaluate(&mut self, s: StateId, rank: &mut u64) -> Result<Option<Federation>, GameError> {
        let dim = self.arena.dim;
        let st = self.arena.state(s);
        assert!(st.explored, "re-evaluating a state whose moves are unknown");
        let d = st.discrete.0 as usize;
        let info = self.arena.info(s);
        let zone = &st.zone;
        // Delays from `zone` stay in it (it is delay-closed within the invariant), so only
        // the value inside it matters here.
        let old = &self.value[d].intersect_dbm(zone);
        // Per controllable move: the valuations where taking it reaches the successor's value
        // (reachability: into Win; safety: out of Lose).
        let mut take: Vec<(usize, Federation)> = Vec::new();
        let mut cpred = Federation::empty(dim);
        let mut upred = Federation::empty(dim);
        // Where a move of each player is enabled (guard and target invariant).
        let mut enabled_c = Federation::empty(dim);
        let mut enabled_u = Federation::empty(dim);
        for m in &st.moves {
            let mut guard = zone.clone();
            guard.intersect(&info.guards[m.transition]);
            let tz = Federation::from_dbm(m.image.clone());
            let enabled = if m.controllable {
                &mut enabled_c
            } else {
                &mut enabled_u
            };
            enabled.union_with(&tz.pre_edge(&guard, &m.assigns)?);
            let tv = &self.value[m.target.0 as usize].intersect_dbm(&m.image);
            let (into_value, out_of_value) = (tv, tz.subtract(tv));
            match (self.mode, m.controllable) {
                (Mode::Reach, true) => {
                    let p = into_value.pre_edge(&guard, &m.assigns)?;
                    if !p.is_empty() {
                        cpred.union_with(&p);
                        take.push((m.transition, p));
                    }
                }
                (Mode::Reach, false) => {
                    upred.union_with(&out_of_value.pre_edge(&guard, &m.assigns)?);
                }
                (Mode::Safety, true) => {
                    cpred.union_with(&out_of_value.pre_edge(&guard, &m.assigns)?)
                }
                (Mode::Safety, false) => {
                    upred.union_with(&into_value.pre_edge(&guard, &m.assigns)?)
                }
            }
        }
        let new = match self.mode {
            Mode::Reach => {
                let goal = info.goal.intersect_dbm(zone);
                let mut bad = info.avoid.intersect_dbm(zone);
                bad.union_with(&upred);
                let bad = bad.subtract(&goal);
                let mut good = old.clone();
                good.union_with(&goal);
                good.union_with(&cpred);
                // Rule 5: where time cannot pass and no controllable move is enabled, an
                // enabled uncontrollable move is forced; if none leads out of Win, the point
                // wins. (Where a controllable move is enabled the controller must take one.)
                let forced = self
                    .arena
                    .boundary(s)
                    .intersect(&enabled_u)
                    .subtract(&enabled_c)
                    .subtract(&bad);
                good.union_with(&forced);
                if info.delay {
                    Federation::pred_t(&good, &bad).intersect_dbm(zone)
                } else {
                    good.subtract(&bad)
                }
            }
            Mode::Safety => {
                // The controller keeps φ from the valuations that reach, avoiding `bad`, a
                // controllable move out of Lose or a point from which waiting never meets
                // `bad` (at an invariant bound with no controllable move enabled the
                // environment is forced into ¬Lose or the play is stuck, both safe; with one
                // enabled the controller must move, so if all its moves enter Lose the point
                // is bad). Lose is the rest; it grows with `bad`.
                let mut bad = info.avoid.intersect_dbm(zone);
                bad.union_with(&upred);
                bad.union_with(
                    &self
                        .arena
                        .boundary(s)
                        .intersect(&enabled_c)
                        .subtract(&cpred),
                );
                let zf = Federation::from_dbm(zone.clone());
                let win = if info.delay {
                    let mut good = zf.subtract(&bad.down());
                    good.union_with(&cpred);
                    Federation::pred_t(&good, &bad).intersect_dbm(zone)
                } else {
                    zf.subtract(&bad)
                };
                let mut lose = zf.subtract(&win);
                lose.union_with(old);
                lose
            }
        };
        // Every set above feeds `new`, and overflow taints what it touches (crate::dbm): one
        // check covers them.
        super::in_range(new.overflowed(), || {
            self.arena.net.describe_state(&info.state)
        })?;
        let delta = new.subtract(old);
        if delta.is_empty() {
            return Ok(None);
        }
        let delta_down = delta.down();
        if self.mode == Mode::Reach {
            *rank += 1;
            let pieces = &mut self.pieces[d];
            let mut rest = delta.clone();
            for (t, p) in take {
                let part = rest.intersect(&p);
                rest = rest.subtract(&part);
                pieces.extend(part.zones().iter().map(|z| Piece {
                    rank: *rank,
                    zone: z.clone(),
                    action: Action::Take(t),
                }));
            }
            pieces.extend(rest.zones().iter().map(|z| Piece {
                rank: *rank,
                zone: z.clone(),
                action: Action::Wait,
            }));
        }
        // `new` covers the old value inside the zone: adding its zones (rather than the
        // fragments of `delta`) lets them absorb the old zones they contain.
        let value = &mut self.value[d];
        value.union_with(&new);
        Ok(Some(delta_down))
    }

    /// The verdict for the initial state.
    pub fn verdict(&self) -> Verdict {
        self.verdict
    }

    /// Sizes and time of the run.
    pub fn stats(&self) -> &GameStats {
        &self.stats
    }

    /// The network the game was solved on.
    pub fn network(&self) -> &'n Network {
        self.arena.net
    }

    /// The winning strategy, when the verdict is [`Verdict::Winning`].
    pub fn strategy(&self) -> Option<Strategy> {
        (self.verdict == Verdict::Winning).then(|| Strategy::from_game(self))
    }

    /// The environment's spoiling moves, when the verdict is [`Verdict::Losing`].
    pub fn counter_strategy(&self, max_depth: usize) -> Option<CounterStrategy> {
        (self.verdict == Verdict::Losing).then(|| CounterStrategy::from_game(self, max_depth))
    }
}
