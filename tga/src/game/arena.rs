//! The game graph explored forward: discrete states with their moves, and symbolic states
//! `(q, Z)` with `Z` delay-closed within the invariant and max-bounds extrapolated.

use super::solver::{Cover, Exploration, Extrapolation};
use super::{in_range, GameError};
use crate::bound::Bound;
use crate::dbm::Dbm;
use crate::federation::Federation;
use crate::model::{ClockConstraint, DiscreteState, Network, Transition};
use crate::query::{Formula, Literal};
use smallvec::SmallVec;
use std::collections::HashMap;

/// Index of a discrete state in [`Arena::discretes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct DiscreteId(pub u32);

/// Index of a symbolic state in [`Arena::states`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct StateId(pub u32);

/// What the game needs to know about a discrete state, computed once.
pub(crate) struct DiscreteInfo {
    pub state: DiscreteState,
    /// Discretely enabled moves (committed rule and synchronisation applied).
    pub transitions: Vec<Transition>,
    pub controllable: Vec<bool>,
    /// Clock part of each move's guard.
    pub guards: Vec<Dbm>,
    pub invariant: Dbm,
    /// Whether time may pass at all (no urgent / committed location, no urgent channel).
    pub delay: bool,
    /// Clocks bounded above by the invariant, with the bound: `x_i ≤ c`.
    pub upper_bounds: Vec<(usize, i64)>,
    /// Goal valuations (`ψ`), and the valuations to avoid (`¬φ ∧ ¬ψ`, or `¬φ` for safety).
    pub goal: Federation,
    pub avoid: Federation,
    /// `goal ∪ avoid`: valuations whose value is known at discovery (goal: won, avoid: lost
    /// under reachability, lost under safety), whatever the moves.
    settled: Federation,
    /// Clocks whose value cannot matter before they are reset again (freed in zones).
    pub inactive: Vec<usize>,
}

/// A symbolic move: transition `transition` of the source's discrete state into the discrete
/// state `target`, landing in `image` (delay-closed, extrapolated). The image is covered by the
/// zones of the symbolic states explored at `target`, so the target's per-discrete value is
/// exact on it once they are solved.
pub(crate) struct Move {
    pub transition: usize,
    pub controllable: bool,
    pub target: DiscreteId,
    pub image: Dbm,
    /// Clock assignments `(clock, value)` in order.
    pub assigns: SmallVec<[(usize, i64); 4]>,
}

pub(crate) struct SymState {
    pub discrete: DiscreteId,
    pub zone: Dbm,
    /// Filled when the state is explored.
    pub moves: Vec<Move>,
    pub explored: bool,
    /// A later state of the same discrete state has a zone containing this one's: this one
    /// needs neither exploring nor re-evaluating.
    pub superseded: bool,
}

/// The objective as per-valuation sets: `goal` (`ψ`, empty for safety) and `keep` (`φ`).
pub(crate) struct Objective {
    pub keep: Formula,
    pub goal: Option<Formula>,
}

pub(crate) struct Arena<'n> {
    pub net: &'n Network,
    /// DBM dimension: the network's clocks plus any extra clocks (time-optimal).
    pub dim: usize,
    pub objective: Objective,
    /// Extra conjunct on the goal (time-optimal: the global time clock's bound). It may only
    /// bound never-reset clocks from above: zones past it are not explored.
    pub goal_extra: Option<Dbm>,
    exploration: Exploration,
    max_bounds: Vec<i64>,
    lower_bounds: Vec<i64>,
    upper_bounds: Vec<i64>,
    /// `active[p][l][x]`: process `p` may read clock `x` from location `l` before resetting it.
    active: Vec<Vec<Vec<bool>>>,
    /// Clocks the objective reads (always active).
    objective_clocks: Vec<bool>,
    pub discretes: Vec<DiscreteInfo>,
    discrete_index: HashMap<DiscreteState, DiscreteId>,
    pub states: Vec<SymState>,
    /// Symbolic states per discrete state.
    pub by_discrete: Vec<Vec<StateId>>,
    /// Per discrete state: the union of its symbolic states' zones. A new zone inside it adds
    /// no state: every valuation of it is already explored.
    covered: Vec<Federation>,
    /// Per discrete state: the symbolic states with a move into it (re-evaluated when its
    /// value grows).
    pub deps: Vec<Vec<StateId>>,
}

fn constraint_bound(c: &ClockConstraint) -> Result<Bound, GameError> {
    Ok(Bound::new(c.bound, c.strict)?)
}

/// The zone `∧ constraints` in dimension `dim`.
pub(crate) fn zone_of(dim: usize, cs: &[ClockConstraint]) -> Result<Dbm, GameError> {
    let mut z = Dbm::universe(dim);
    for c in cs {
        z.constrain(c.i.index(), c.j.index(), constraint_bound(c)?);
    }
    Ok(z)
}

/// The valuations satisfying `f` in `s`, as a federation.
fn formula_fed(f: &Formula, s: &DiscreteState, dim: usize) -> Result<Federation, GameError> {
    let mut out = Federation::empty(dim);
    for clause in f.dnf(s)? {
        let mut z = Dbm::universe(dim);
        for lit in clause {
            match lit {
                Literal::Clock(c) => {
                    z.constrain(c.i.index(), c.j.index(), constraint_bound(&c)?);
                }
                Literal::Deadlock(_) => {
                    return Err(GameError::Unsupported(
                        "`deadlock` in a control objective".into(),
                    ))
                }
            }
        }
        out.add(z);
    }
    Ok(out)
}

impl<'n> Arena<'n> {
    /// `extra_clocks` clocks are appended after the network's, never reset nor constrained by
    /// the model; `extra_max` is the largest constant they are compared with.
    pub fn new(
        net: &'n Network,
        objective: Objective,
        extra_clocks: usize,
        extra_max: i64,
        goal_extra: Option<Dbm>,
        exploration: Exploration,
    ) -> Result<Arena<'n>, GameError> {
        let mut bounds = net.clock_bounds().clone();
        if bounds.has_diagonals {
            return Err(GameError::Unsupported(
                "diagonal clock constraints (max-bounds extrapolation is not exact for them)"
                    .into(),
            ));
        }
        objective.keep.add_clock_bounds(net, &mut bounds);
        if let Some(g) = &objective.goal {
            g.add_clock_bounds(net, &mut bounds);
        }
        if bounds.has_diagonals {
            return Err(GameError::Unsupported(
                "diagonal clock constraints in the objective".into(),
            ));
        }
        let mut read = crate::model::ClockBounds {
            lower: vec![None; net.dim()],
            upper: vec![None; net.dim()],
            has_diagonals: false,
        };
        objective.keep.add_clock_bounds(net, &mut read);
        if let Some(g) = &objective.goal {
            g.add_clock_bounds(net, &mut read);
        }
        let objective_clocks = read.max().iter().map(Option::is_some).collect();
        let mut max_bounds: Vec<i64> = bounds.max().iter().map(|m| m.unwrap_or(-1)).collect();
        max_bounds.resize(net.dim(), -1);
        max_bounds.extend(std::iter::repeat_n(extra_max, extra_clocks));
        let side = |v: &[Option<i64>]| -> Vec<i64> {
            let mut out: Vec<i64> = v.iter().map(|m| m.unwrap_or(-1)).collect();
            out.resize(net.dim(), -1);
            out.extend(std::iter::repeat_n(extra_max, extra_clocks));
            out
        };
        let (lower_bounds, upper_bounds) = (side(&bounds.lower), side(&bounds.upper));
        Ok(Arena {
            net,
            dim: net.dim() + extra_clocks,
            objective,
            goal_extra,
            exploration,
            max_bounds,
            lower_bounds,
            upper_bounds,
            active: active_clocks(net),
            objective_clocks,
            discretes: Vec::new(),
            discrete_index: HashMap::new(),
            states: Vec::new(),
            by_discrete: Vec::new(),
            covered: Vec::new(),
            deps: Vec::new(),
        })
    }

    fn discrete(&mut self, s: DiscreteState) -> Result<DiscreteId, GameError> {
        if let Some(&d) = self.discrete_index.get(&s) {
            return Ok(d);
        }
        let net = self.net;
        let mut transitions = Vec::new();
        net.transitions(&s, &mut transitions)?;
        let controllable = transitions.iter().map(|t| net.is_controllable(t)).collect();
        let mut guards = Vec::with_capacity(transitions.len());
        let mut cs = Vec::new();
        for t in &transitions {
            cs.clear();
            net.guard_clocks(&s, t, &mut cs)?;
            guards.push(zone_of(self.dim, &cs)?);
        }
        cs.clear();
        net.invariant_clocks(&s, &mut cs)?;
        let mut upper_bounds = Vec::new();
        for c in &cs {
            if c.j.index() == 0 && c.i.index() != 0 {
                if c.strict {
                    let (process, location) = self.strict_site(&s, c);
                    return Err(GameError::StrictInvariant {
                        process,
                        location,
                        constraint: self.show(c),
                    });
                }
                upper_bounds.push((c.i.index(), c.bound));
            }
        }
        let invariant = zone_of(self.dim, &cs)?;
        let delay = net.can_delay(&s, &transitions);
        let mut keep = formula_fed(&self.objective.keep, &s, self.dim)?;
        let (goal, avoid) = match &self.objective.goal {
            Some(g) => {
                let mut goal = formula_fed(g, &s, self.dim)?;
                if let Some(extra) = &self.goal_extra {
                    goal = goal.intersect_dbm(extra);
                }
                keep.union_with(&goal);
                (goal, Federation::universe(self.dim).subtract(&keep))
            }
            None => (
                Federation::empty(self.dim),
                Federation::universe(self.dim).subtract(&keep),
            ),
        };
        let inactive = (1..net.dim())
            .filter(|&x| {
                !self.objective_clocks[x]
                    && (0..net.processes.len()).all(|p| !self.active[p][s.locs[p].index()][x])
            })
            .collect();
        let overflowed = guards.iter().any(Dbm::overflowed)
            || invariant.overflowed()
            || goal.overflowed()
            || avoid.overflowed();
        in_range(overflowed, || net.describe_state(&s))?;
        let mut settled = goal.clone();
        settled.union_with(&avoid);
        let id = DiscreteId(self.discretes.len() as u32);
        self.discretes.push(DiscreteInfo {
            state: s.clone(),
            transitions,
            controllable,
            guards,
            invariant,
            delay,
            upper_bounds,
            goal,
            settled,
            avoid,
            inactive,
        });
        self.discrete_index.insert(s, id);
        self.by_discrete.push(Vec::new());
        self.covered.push(Federation::empty(self.dim));
        self.deps.push(Vec::new());
        Ok(id)
    }

    /// The process and location whose invariant holds the strict constraint `c`.
    fn strict_site(&self, s: &DiscreteState, c: &ClockConstraint) -> (String, String) {
        for (p, pr) in self.net.processes.iter().enumerate() {
            let loc = &pr.locations[s.locs[p].index()];
            if loc
                .invariant
                .clocks
                .iter()
                .any(|a| a.i == c.i && a.j == c.j && a.strict)
            {
                return (pr.name.clone(), loc.name.clone());
            }
        }
        (String::new(), String::new())
    }

    fn show(&self, c: &ClockConstraint) -> String {
        let name = |i: usize| {
            self.net
                .clocks
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("x{i}"))
        };
        format!(
            "{} {} {}",
            name(c.i.index()),
            if c.strict { "<" } else { "<=" },
            c.bound
        )
    }

    fn extrapolate(&self, z: &mut Dbm) {
        match self.exploration.extrapolation {
            Extrapolation::Lu => z.extrapolate_lu(&self.lower_bounds, &self.upper_bounds),
            Extrapolation::MaxBounds => z.extrapolate_max_bounds(&self.max_bounds),
        }
    }

    /// Delay closure within the invariant, extrapolation, and interning: returns the closed
    /// zone and the new symbolic state, if the zone was not covered by explored ones; an error
    /// when a zone overflowed.
    fn intern(
        &mut self,
        d: DiscreteId,
        mut z: Dbm,
    ) -> Result<Option<(Dbm, Option<StateId>)>, GameError> {
        let info = &self.discretes[d.0 as usize];
        for &x in &info.inactive {
            z.free(x);
        }
        if !z.intersect(&info.invariant) {
            return Ok(None);
        }
        if info.delay {
            z.up();
            z.intersect(&info.invariant);
        }
        self.extrapolate(&mut z);
        // Extrapolation only relaxes bounds above the maximal constants, which include the
        // invariant's, so intersecting again keeps the zone inside the invariant.
        z.intersect(&info.invariant);
        // Inclusion: values are per discrete state and exact on every valuation of every
        // explored zone, so a zone inside their union needs no state of its own.
        let at = |a: &Arena| a.net.describe_state(&a.discretes[d.0 as usize].state);
        in_range(z.overflowed(), || at(self))?;
        if self.covered[d.0 as usize].contains_dbm(&z) {
            return Ok(Some((z, None)));
        }
        let id = StateId(self.states.len() as u32);
        let mut zone = z.clone();
        if self.exploration.cover == Cover::Hull {
            if let Some(h) = self.covered[d.0 as usize].zones().first() {
                // The hull of delay-closed zones within the invariant, closed again (it only
                // grows; the result is convex and inside the invariant).
                zone = zone.hull(h);
                let info = &self.discretes[d.0 as usize];
                if info.delay {
                    zone.up();
                    zone.intersect(&info.invariant);
                }
                self.extrapolate(&mut zone);
                zone.intersect(&self.discretes[d.0 as usize].invariant);
                in_range(zone.overflowed(), || at(self))?;
            }
            self.covered[d.0 as usize] = Federation::from_dbm(zone.clone());
            for &t in &self.by_discrete[d.0 as usize] {
                self.states[t.0 as usize].superseded = true;
            }
        } else {
            self.covered[d.0 as usize].add(z.clone());
        }
        self.states.push(SymState {
            discrete: d,
            zone,
            moves: Vec::new(),
            explored: false,
            superseded: false,
        });
        self.by_discrete[d.0 as usize].push(id);
        Ok(Some((z, Some(id))))
    }

    /// The initial symbolic state (all clocks 0), or `None` if the initial invariant fails.
    pub fn initial(&mut self) -> Result<Option<StateId>, GameError> {
        let s = self.net.initial_state();
        if !self.net.invariant_holds(&s)? {
            return Ok(None);
        }
        let d = self.discrete(s)?;
        Ok(self.intern(d, Dbm::zero(self.dim))?.and_then(|(_, id)| id))
    }

    /// Computes the moves of `s`; returns the newly discovered states.
    pub fn explore(&mut self, s: StateId) -> Result<Vec<StateId>, GameError> {
        let mut fresh = Vec::new();
        if self.states[s.0 as usize].explored {
            return Ok(fresh);
        }
        let d = self.states[s.0 as usize].discrete;
        let zone = self.states[s.0 as usize].zone.clone();
        let mut n_trans = self.discretes[d.0 as usize].transitions.len();
        // A zone of settled valuations (say the observer's error location) keeps its initial
        // value whatever its moves lead to: its successors need not be explored. (The value
        // of a goal point includes it; of an avoid point, `bad` excludes it.)
        // Time-optimal games: the goal also needs the never-reset clock `#t` within its bound,
        // so a zone past it (every valuation above the bound; zones are closed under delay)
        // can never win either.
        let past_deadline = self
            .goal_extra
            .as_ref()
            .is_some_and(|g| !zone.intersects(g));
        if past_deadline || self.discretes[d.0 as usize].settled.contains_dbm(&zone) {
            n_trans = 0;
        }
        let mut moves = Vec::new();
        for k in 0..n_trans {
            let info = &self.discretes[d.0 as usize];
            let mut z = zone.clone();
            if !z.intersect(&info.guards[k]) {
                continue;
            }
            let (next, assigns) = self.net.fire(&info.state, &info.transitions[k])?;
            if !self.net.invariant_holds(&next)? {
                continue;
            }
            let controllable = info.controllable[k];
            let assigns: SmallVec<[(usize, i64); 4]> =
                assigns.iter().map(|a| (a.clock.index(), a.value)).collect();
            for &(x, c) in &assigns {
                z.assign(x, c)?;
            }
            let nd = self.discrete(next)?;
            let Some((image, new)) = self.intern(nd, z)? else {
                continue;
            };
            fresh.extend(new);
            let deps = &mut self.deps[nd.0 as usize];
            if deps.last() != Some(&s) {
                deps.push(s);
            }
            moves.push(Move {
                transition: k,
                controllable,
                target: nd,
                image,
                assigns,
            });
        }
        let st = &mut self.states[s.0 as usize];
        st.moves = moves;
        st.explored = true;
        Ok(fresh)
    }

    pub fn info(&self, s: StateId) -> &DiscreteInfo {
        &self.discretes[self.states[s.0 as usize].discrete.0 as usize]
    }

    pub fn state(&self, s: StateId) -> &SymState {
        &self.states[s.0 as usize]
    }

    /// The valuations of `s` at which time cannot pass: everything when delay is forbidden,
    /// else those at an invariant upper bound.
    pub fn boundary(&self, s: StateId) -> Federation {
        let info = self.info(s);
        let zone = &self.state(s).zone;
        if !info.delay {
            return Federation::from_dbm(zone.clone());
        }
        let mut out = Federation::empty(self.dim);
        for &(x, c) in &info.upper_bounds {
            let mut z = zone.clone();
            // In range: c is an invariant constant, already accepted as a bound.
            if let Ok(b) = Bound::le(-c) {
                if z.constrain(0, x, b) {
                    out.add(z);
                }
            }
        }
        out
    }
}

/// Active clocks (Daws and Yovine): `x` is active at location `l` of a process if the process
/// may read it (invariant, guard) from `l` before an edge of its own assigns it. A clock that
/// no process has active (and the objective does not read) has a value that cannot influence
/// the game until it is assigned, so zones forget it; different interleavings then meet in the
/// same zone. Keeping a clock is always sound, so reads by one process after another's reset
/// are simply counted as reads.
fn active_clocks(net: &Network) -> Vec<Vec<Vec<bool>>> {
    let n = net.dim();
    net.processes
        .iter()
        .map(|pr| {
            let reads = |atoms: &[crate::model::ClockAtom], out: &mut [bool]| {
                for a in atoms {
                    out[a.i.index()] = true;
                    out[a.j.index()] = true;
                }
            };
            let mut act: Vec<Vec<bool>> = pr
                .locations
                .iter()
                .map(|l| {
                    let mut v = vec![false; n];
                    reads(&l.invariant.clocks, &mut v);
                    v
                })
                .collect();
            for e in &pr.edges {
                reads(&e.guard.clocks, &mut act[e.source.index()]);
            }
            let assigned: Vec<Vec<bool>> = pr
                .edges
                .iter()
                .map(|e| {
                    let mut v = vec![false; n];
                    for u in &e.updates {
                        if let crate::model::Update::Clock { clock, .. } = u {
                            v[clock.index()] = true;
                        }
                    }
                    v
                })
                .collect();
            loop {
                let mut changed = false;
                for (e, asg) in pr.edges.iter().zip(&assigned) {
                    for x in 1..n {
                        if !asg[x] && act[e.target.index()][x] && !act[e.source.index()][x] {
                            act[e.source.index()][x] = true;
                            changed = true;
                        }
                    }
                }
                if !changed {
                    break act;
                }
            }
        })
        .collect()
}
