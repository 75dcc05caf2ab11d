//! A third, independent DC oracle: the discretised execution game of a small STNU, solved by
//! exhaustive search.
//!
//! It shares no code with the checkers it judges (`planner::temporal`'s Morris and RUL⁻, the
//! timed game of `keen::encode`): its input is its own [`Net`] (tests convert), and it
//! implements the *definition* of dynamic controllability, not a reduction to a labelled
//! distance graph or to timed automata.
//!
//! # The game
//! Time is integer *ticks*, `N` per unit ([`ticks_per_unit`]); every bound is scaled by `N`.
//! At every tick `t`:
//! - [`Semantics::Standard`]: the controller commits the set of its points executed at `t`,
//!   knowing every event of ticks `< t` only; then nature ends any activated contingent link
//!   whose duration so far lies within its bounds (it must at the upper bound), knowing the
//!   controller's commitment at `t` (so nature "answers" a commitment at the same instant;
//!   a link of lower bound 0 activated at `t` may end at `t`, and so on down a chain). The
//!   controller sees nature's events of `t` from tick `t + 1` on: a reaction delay of one
//!   tick.
//! - [`Semantics::InstantaneousReaction`]: nature moves first at `t`, then the controller,
//!   knowing nature's events of `t`. (Lower bounds 0 are refused here, as the native checker
//!   refuses them.)
//!
//! The controller wins a play when every point is executed and every requirement holds,
//! and every resource level ([`Level`]) lies in its bounds at the end of every tick (after
//! all the events of the instant, in any order).
//! The network is DC iff the controller wins against every nature. Nature's moves are
//! exhaustive (every tick within each link's bounds); the controller's moves are every subset
//! of its unexecuted points at every tick.
//!
//! A state is the set of executed points and, for each executed point still tied to an
//! unexecuted one (by a finite bound, or as the activation of a pending link), its age in
//! ticks, clamped to one more than the largest bound it still takes part in (beyond that, no
//! comparison with a finite bound can change). The origin of time is irrelevant (constraints
//! are differences), so the first commitment is at tick 0 without loss of generality. Every
//! move adds executed points or ages some point, so the only cycle of the state graph is the
//! self-loop "the controller waits, nature does nothing, every age saturated", which never
//! reaches the goal: it is valued "lost" (the least fixed point of the reachability game).
//!
//! # Why the grid is exact
//! `N = 2K + 1`, `K` the number of contingent links with `l < u` (nature's real choices).
//! - A real-time controller of the standard semantics reacts after *some* positive delay; one
//!   that wins for every nature wins with a uniform delay ε > 0 (the premise of the
//!   ε-reaction definition of the standard semantics), and a slower reaction is never
//!   better, so standard DC is "DC with reaction delay ε, for ε small enough".
//! - In the real-time game, the ways the players' times relate are differences of the form
//!   `a + c·δ` with `a` an integer sum of bounds and `c·δ` a sum of the small offsets the
//!   players add: a reaction delay, or nature ending a link "just after" a commitment it
//!   answers. Each of the `K` links with choice contributes at most one answer and one
//!   reaction to a chain of offsets (a rigid link's end is known in advance: nobody needs to
//!   react to it or answer with it), so `|c| ≤ 2K` and all offsets below `1/(2K + 1)` of a
//!   unit order every such difference against every integer bound the same way. One tick at
//!   `2K + 1` ticks per unit is such an offset, and extreme durations (`l`, `u`), answers one
//!   tick after a commitment and reactions one tick after an observation are all on the grid,
//!   so restricting both players to the grid loses neither player a move that matters.
//!
//! This is a proof sketch, not a proof; the tests check it where it can fail
//! (`tests/differential_plans.rs`): the verdicts at `N` and at `2N + 1` ticks per unit agree,
//! and agree with the native checkers, on random STNUs of any shape
//! (`brute_grid_is_stable_and_agrees_with_native`) and on plan-shaped ones; the hand-solved
//! cases of `brute_hand_solved_cases` cover both semantics, DC and not.

use std::collections::{HashMap, HashSet};

/// When the controller may react to an observation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Semantics {
    /// Only from the next tick on.
    Standard,
    /// At the same tick.
    InstantaneousReaction,
}

/// A requirement `to − from ∈ [lower, upper]` (`None`: infinite).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Req {
    /// Tail.
    pub from: usize,
    /// Head.
    pub to: usize,
    /// Lower bound.
    pub lower: Option<i64>,
    /// Upper bound.
    pub upper: Option<i64>,
}

/// A contingent link: nature ends `contingent` within `[lower, upper]` after `activation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cont {
    /// Activation point.
    pub activation: usize,
    /// Contingent point.
    pub contingent: usize,
    /// Least duration (≥ 0).
    pub lower: i64,
    /// Greatest duration (finite).
    pub upper: i64,
}

/// A resource: a level that the points' executions change, which must lie in `[min, max]`
/// after all the events of every tick (the semantics of `planner::plan::Resource`, read here
/// from its definition: the level is a function of which points have happened).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Level {
    /// Least level.
    pub min: i64,
    /// Greatest level.
    pub max: i64,
    /// Level before any event.
    pub initial: i64,
    /// `(point, change)`: the level changes by `change` when `point` happens.
    pub changes: Vec<(usize, i64)>,
}

/// A network: points `0..points`, requirements and contingent links, and resource levels.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Net {
    /// Number of points.
    pub points: usize,
    /// Requirements.
    pub requirements: Vec<Req>,
    /// Contingent links.
    pub contingents: Vec<Cont>,
    /// Resource levels (none for a plain STNU).
    pub levels: Vec<Level>,
}

/// Why the oracle gives no verdict.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BruteError {
    /// More than [`MAX_POINTS`] points, or a bound too large for the tick grid.
    TooLarge(String),
    /// More states than the budget allowed.
    Budget(usize),
    /// Not an STNU the game is defined for.
    Malformed(String),
}

/// Largest network the oracle takes (a state's executed set is a bit mask).
pub const MAX_POINTS: usize = 24;

/// Largest scaled bound (ages are `u16`).
const MAX_TICKS: i64 = 30_000;

/// The grid of the game: `2K + 1` ticks per unit, `K` the links where nature has a choice.
pub fn ticks_per_unit(net: &Net) -> i64 {
    let k = net.contingents.iter().filter(|c| c.lower < c.upper).count() as i64;
    2 * k + 1
}

/// Decides DC in `semantics` at [`ticks_per_unit`], exploring at most `budget` states.
pub fn decide(net: &Net, semantics: Semantics, budget: usize) -> Result<bool, BruteError> {
    decide_at(net, semantics, ticks_per_unit(net), budget)
}

/// Decides DC in `semantics` on a grid of `ticks` ticks per unit.
pub fn decide_at(
    net: &Net,
    semantics: Semantics,
    ticks: i64,
    budget: usize,
) -> Result<bool, BruteError> {
    let mut game = Game::new(net, semantics, ticks, budget)?;
    // Deep plays recurse once per tick and per nature round: give them room.
    std::thread::scope(|s| {
        std::thread::Builder::new()
            .stack_size(256 << 20)
            .spawn_scoped(s, move || game.solve())
            .expect("spawn the oracle's thread")
            .join()
            .expect("the oracle does not panic")
    })
}

#[derive(Clone, PartialEq, Eq, Hash)]
struct State {
    done: u32,
    age: Box<[u16]>,
}

struct Game {
    n: usize,
    semantics: Semantics,
    all: u32,
    /// Requirements in ticks.
    reqs: Vec<Req>,
    /// Requirement indices touching each point.
    touching: Vec<Vec<usize>>,
    /// For a contingent point: (activation, lower, upper) in ticks.
    link: Vec<Option<(usize, i64, i64)>>,
    /// Contingent points activated by each point.
    activates: Vec<Vec<usize>>,
    memo: HashMap<State, bool>,
    in_progress: HashSet<State>,
    budget: usize,
    levels: Vec<Level>,
}

impl Game {
    fn new(net: &Net, semantics: Semantics, ticks: i64, budget: usize) -> Result<Self, BruteError> {
        let n = net.points;
        if n > MAX_POINTS {
            return Err(BruteError::TooLarge(format!("{n} points")));
        }
        let scale = |b: i64| -> Result<i64, BruteError> {
            b.checked_mul(ticks)
                .filter(|v| v.abs() <= MAX_TICKS)
                .ok_or_else(|| BruteError::TooLarge(format!("bound {b} at {ticks} ticks")))
        };
        let mut reqs = Vec::new();
        let mut touching = vec![Vec::new(); n];
        for r in &net.requirements {
            if r.from >= n || r.to >= n {
                return Err(BruteError::Malformed(
                    "requirement on an unknown point".into(),
                ));
            }
            let lower = r.lower.map(scale).transpose()?;
            let upper = r.upper.map(scale).transpose()?;
            if let (Some(l), Some(u)) = (lower, upper) {
                if l > u {
                    return Err(BruteError::Malformed("empty requirement".into()));
                }
            }
            if lower.is_none() && upper.is_none() {
                continue;
            }
            touching[r.from].push(reqs.len());
            touching[r.to].push(reqs.len());
            reqs.push(Req {
                from: r.from,
                to: r.to,
                lower,
                upper,
            });
        }
        let mut link = vec![None; n];
        let mut activates = vec![Vec::new(); n];
        if net
            .levels
            .iter()
            .any(|l| l.changes.iter().any(|&(p, _)| p >= n))
        {
            return Err(BruteError::Malformed(
                "a level change at an unknown point".into(),
            ));
        }
        for c in &net.contingents {
            if c.activation >= n || c.contingent >= n || c.activation == c.contingent {
                return Err(BruteError::Malformed("contingent link endpoints".into()));
            }
            if c.lower < 0 || c.lower > c.upper {
                return Err(BruteError::Malformed("contingent bounds".into()));
            }
            if c.lower == 0 && semantics == Semantics::InstantaneousReaction {
                return Err(BruteError::Malformed(
                    "lower bound 0 with instantaneous reaction".into(),
                ));
            }
            if link[c.contingent].is_some() {
                return Err(BruteError::Malformed("a point ends two links".into()));
            }
            link[c.contingent] = Some((c.activation, scale(c.lower)?, scale(c.upper)?));
            activates[c.activation].push(c.contingent);
        }
        // A cycle of links would leave its points forever unactivated: refuse it.
        for start in 0..n {
            let (mut p, mut steps) = (start, 0);
            while let Some((a, _, _)) = link[p] {
                p = a;
                steps += 1;
                if steps > n {
                    return Err(BruteError::Malformed("cycle of contingent links".into()));
                }
            }
        }
        Ok(Game {
            n,
            semantics,
            all: (1u32 << n) - 1,
            reqs,
            touching,
            link,
            activates,
            memo: HashMap::new(),
            in_progress: HashSet::new(),
            budget,
            levels: net.levels.clone(),
        })
    }

    fn solve(&mut self) -> Result<bool, BruteError> {
        if self.n == 0 {
            return Ok(true);
        }
        let start = State {
            done: 0,
            age: vec![0; self.n].into_boxed_slice(),
        };
        self.win(start)
    }

    fn executed(s: &State, p: usize) -> bool {
        s.done & (1 << p) != 0
    }

    /// Every requirement between `p` (executed now, age 0) and an executed point holds.
    fn holds_now(&self, s: &State, p: usize) -> bool {
        self.touching[p].iter().all(|&i| {
            let r = &self.reqs[i];
            let other = if r.from == p { r.to } else { r.from };
            if other != p && !Self::executed(s, other) {
                return true;
            }
            // `to − from`, with `p` at 0 and `other` at −age.
            let age = i64::from(s.age[other]);
            let diff = if other == p {
                0
            } else if r.to == p {
                age
            } else {
                -age
            };
            !matches!(r.lower, Some(l) if diff < l) && !matches!(r.upper, Some(u) if diff > u)
        })
    }

    /// Some unexecuted point can no longer meet an upper bound towards an executed one
    /// (it would happen now at the earliest): lost whatever happens.
    fn doomed(&self, s: &State) -> bool {
        (0..self.n).filter(|&y| !Self::executed(s, y)).any(|y| {
            self.touching[y].iter().any(|&i| {
                let r = &self.reqs[i];
                let other = if r.from == y { r.to } else { r.from };
                if other == y || !Self::executed(s, other) {
                    return false;
                }
                let age = i64::from(s.age[other]);
                // y − other ≤ h.
                let h = if r.to == y {
                    r.upper
                } else {
                    r.lower.map(|l| -l)
                };
                h.is_some_and(|h| age > h)
            })
        })
    }

    /// The next tick's state: ages grow, clamped to what still matters.
    fn advance(&self, s: &State) -> State {
        let mut age = s.age.clone();
        for p in 0..self.n {
            if !Self::executed(s, p) {
                age[p] = 0;
                continue;
            }
            let mut cap: i64 = -1;
            for &i in &self.touching[p] {
                let r = &self.reqs[i];
                let other = if r.from == p { r.to } else { r.from };
                if other != p && !Self::executed(s, other) {
                    for b in [r.lower, r.upper].into_iter().flatten() {
                        cap = cap.max(b.abs());
                    }
                }
            }
            for &c in &self.activates[p] {
                if !Self::executed(s, c) {
                    cap = cap.max(self.link[c].expect("contingent").2);
                }
            }
            age[p] = if cap < 0 {
                0
            } else {
                (i64::from(age[p]) + 1).min(cap + 1) as u16
            };
        }
        State { done: s.done, age }
    }

    /// `s` with the points of `set` executed now (age 0), or `None` if a requirement breaks.
    fn execute(&self, s: &State, set: u32) -> Option<State> {
        let mut t = s.clone();
        t.done |= set;
        for p in 0..self.n {
            if set & (1 << p) != 0 {
                t.age[p] = 0;
            }
        }
        (0..self.n)
            .filter(|&p| set & (1 << p) != 0)
            .all(|p| self.holds_now(&t, p))
            .then_some(t)
    }

    /// Contingent points nature may end now (not yet declined this tick), and those it must.
    fn eligible(&self, s: &State, declined: u32) -> (Vec<usize>, u32) {
        let mut may = Vec::new();
        let mut must = 0;
        for (c, l) in self.link.iter().enumerate() {
            let Some((a, lo, hi)) = *l else { continue };
            if Self::executed(s, c) || !Self::executed(s, a) || declined & (1 << c) != 0 {
                continue;
            }
            let age = i64::from(s.age[a]);
            if (lo..=hi).contains(&age) {
                may.push(c);
                if age == hi {
                    must |= 1 << c;
                }
            }
        }
        (may, must)
    }

    fn subsets(items: &[usize]) -> impl Iterator<Item = u32> + '_ {
        (0u32..1 << items.len()).map(move |bits| {
            items
                .iter()
                .enumerate()
                .filter(|(i, _)| bits & (1 << i) != 0)
                .fold(0u32, |m, (_, &p)| m | 1 << p)
        })
    }

    /// Controllable unexecuted points that may be executed now.
    fn candidates(&self, s: &State) -> Vec<usize> {
        (0..self.n)
            .filter(|&p| !Self::executed(s, p) && self.link[p].is_none())
            .filter(|&p| {
                let mut t = s.clone();
                t.done |= 1 << p;
                t.age[p] = 0;
                self.holds_now(&t, p)
            })
            .collect()
    }

    /// The controller wins from the start of a tick in state `s`.
    fn win(&mut self, s: State) -> Result<bool, BruteError> {
        if let Some(&v) = self.memo.get(&s) {
            return Ok(v);
        }
        if self.in_progress.contains(&s) {
            // The waiting self-loop: it never reaches the goal.
            return Ok(false);
        }
        if self.memo.len() + self.in_progress.len() >= self.budget {
            return Err(BruteError::Budget(self.budget));
        }
        let v = if self.doomed(&s) {
            false
        } else {
            self.in_progress.insert(s.clone());
            let v = match self.semantics {
                Semantics::Standard => self.controller_then_nature(&s),
                Semantics::InstantaneousReaction => self.nature_then_controller(&s),
            };
            self.in_progress.remove(&s);
            v?
        };
        self.memo.insert(s, v);
        Ok(v)
    }

    /// Every level after the events of `s`'s executed points lies in its bounds.
    fn levels_hold(&self, s: &State) -> bool {
        self.levels.iter().all(|l| {
            let v = l.initial
                + l.changes
                    .iter()
                    .filter(|&&(p, _)| Self::executed(s, p))
                    .map(|&(_, d)| d)
                    .sum::<i64>();
            (l.min..=l.max).contains(&v)
        })
    }

    /// The end of a tick: done, or the next tick. Every event of the tick has happened, so
    /// the levels are those after the instant: out of bounds, the controller has lost.
    fn end_of_tick(&mut self, s: &State) -> Result<bool, BruteError> {
        if !self.levels_hold(s) {
            return Ok(false);
        }
        if s.done == self.all {
            return Ok(true);
        }
        let next = self.advance(s);
        self.win(next)
    }

    fn controller_then_nature(&mut self, s: &State) -> Result<bool, BruteError> {
        let cands = self.candidates(s);
        for set in Self::subsets(&cands).collect::<Vec<_>>() {
            let Some(t) = self.execute(s, set) else {
                continue;
            };
            if self.nature(&t, 0)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Nature's rounds at the current tick (standard semantics): every choice must leave the
    /// controller winning.
    fn nature(&mut self, s: &State, declined: u32) -> Result<bool, BruteError> {
        let (may, must) = self.eligible(s, declined);
        if may.is_empty() {
            return self.end_of_tick(s);
        }
        let offered = may.iter().fold(0u32, |m, &c| m | 1 << c);
        for set in Self::subsets(&may)
            .filter(|set| set & must == must)
            .collect::<Vec<_>>()
        {
            let Some(t) = self.execute(s, set) else {
                return Ok(false);
            };
            let ok = if set == 0 {
                self.end_of_tick(&t)?
            } else {
                // Links of lower bound 0 activated by these ends may end at this tick too.
                self.nature(&t, declined | (offered & !set))?
            };
            if !ok {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Instantaneous reaction: nature ends links, then the controller moves knowing it (one
    /// round: every lower bound is positive, so no link activated now can end now).
    fn nature_then_controller(&mut self, s: &State) -> Result<bool, BruteError> {
        let (may, must) = self.eligible(s, 0);
        for set in Self::subsets(&may)
            .filter(|set| set & must == must)
            .collect::<Vec<_>>()
        {
            let Some(t) = self.execute(s, set) else {
                return Ok(false);
            };
            let mut won = false;
            for ctl in Self::subsets(&self.candidates(&t)).collect::<Vec<_>>() {
                let Some(u) = self.execute(&t, ctl) else {
                    continue;
                };
                if self.end_of_tick(&u)? {
                    won = true;
                    break;
                }
            }
            if !won {
                return Ok(false);
            }
        }
        Ok(true)
    }
}
