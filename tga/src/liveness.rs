//! Liveness on the zone graph: `E[] φ`, `A<> φ` (as `¬E[] ¬φ`) and `φ --> ψ` (as
//! `A[] (φ imply A<> ψ)`), with UPPAAL's meaning of a path: a maximal run, which is infinite
//! (possibly by letting time pass forever, possibly Zeno) or ends in a state from which no move
//! is possible now or after any delay.
//!
//! `E[] φ` is a depth-first search of the zone graph restricted to states satisfying `φ`; a
//! witness is (1) a state in which time can diverge (delay allowed, no upper bound on any
//! clock), (2) a state with deadlocked valuations, or (3) a successor included in a zone on the
//! search stack: the zone graph is monotone (a subset of a zone has a subset of its
//! successors), so the included state repeats the stack's path forever inside shrinking zones,
//! and by König's lemma a real infinite run exists. A zone included in one whose search
//! finished without a witness has none either, by the same monotonicity; these are skipped.
//!
//! The formulas must not mention clocks or `deadlock` (their truth would change along a delay,
//! which this search does not split); such queries are refused as unsupported. The zones are
//! extrapolated with `Extra⁺_M`, a time-abstract bisimulation (cycles, deadlocks and
//! divergence are preserved), or not at all with diagonal constraints.

use crate::dbm::Dbm;
use crate::expr::Expr;
use crate::model::{ClockBounds, DiscreteState, Network, Transition};
use crate::query::Formula;
use crate::reach::{LimitHit, ReachError, ReachOptions, ReachStats, Verdict};
use crate::symbolic::{Extrapolation, Semantics, SymbolicError, SymbolicState};
use indexmap::IndexMap;
use std::collections::VecDeque;
use std::time::Instant;

/// The liveness queries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Liveness<'q> {
    /// `E[] φ`
    Potentially(&'q Expr),
    /// `A<> φ`
    Inevitable(&'q Expr),
    /// `φ --> ψ`
    LeadsTo(&'q Expr, &'q Expr),
}

/// The verdict and counters of a liveness check.
#[derive(Clone, Copy, Debug)]
pub struct LivenessOutcome {
    pub verdict: Verdict,
    pub stats: ReachStats,
    pub extrapolation: Extrapolation,
}

fn discrete_formula(net: &Network, e: &Expr) -> Result<Formula, ReachError> {
    let f = Formula::compile(net, e)?;
    if f.depends_on_clocks() {
        return Err(ReachError::Unsupported(format!(
            "`{e}`: clock constraints and `deadlock` in `A<>`, `E[]` and `-->` formulas are not \
             supported (the formula must depend on locations and variables only)"
        )));
    }
    Ok(f)
}

/// Holds the passed states of the `E[]` searches; shared by all the searches of one `-->`
/// check, since "no witness from this zone" does not depend on where the search started.
struct Search<'n> {
    sem: Semantics<'n>,
    /// Per discrete state: zones, with whether their search is still on the stack.
    passed: IndexMap<DiscreteState, Vec<(Dbm, bool)>>,
    stored: usize,
    explored: usize,
    start: Instant,
    opts: ReachOptions,
}

enum Found {
    Witness,
    None,
    Limit(LimitHit),
}

impl<'n> Search<'n> {
    fn limit(&self) -> Option<LimitHit> {
        if let Some(max) = self.opts.limits.max_states {
            if self.stored >= max {
                return Some(LimitHit::States(self.stored));
            }
        }
        if let Some(t) = self.opts.limits.timeout {
            if self.explored.is_multiple_of(256) && self.start.elapsed() >= t {
                return Some(LimitHit::Time(self.start.elapsed()));
            }
        }
        None
    }

    fn holds(&self, f: &Formula, s: &SymbolicState) -> Result<bool, ReachError> {
        Ok(f.eval(&s.discrete, &mut |_| false, false)
            .map_err(SymbolicError::from)?)
    }

    /// Whether time can pass forever from every valuation of `s`.
    fn diverges(&self, s: &SymbolicState) -> Result<bool, ReachError> {
        let net = self.sem.network();
        let mut enabled: Vec<Transition> = Vec::new();
        net.transitions(&s.discrete, &mut enabled)
            .map_err(SymbolicError::from)?;
        if !net.can_delay(&s.discrete, &enabled) {
            return Ok(false);
        }
        Ok((1..s.zone.dim()).all(|i| s.zone.get(i, 0).is_inf()))
    }

    /// Whether a zone of `s`'s discrete state includes `s`: `Some(true)` when it is on the
    /// stack, `Some(false)` when its search is finished.
    fn covered(&self, s: &SymbolicState) -> Option<bool> {
        let list = self.passed.get(&s.discrete)?;
        let mut done = false;
        for (z, on_stack) in list {
            if s.zone.is_subset_of(z) {
                if *on_stack {
                    return Some(true);
                }
                done = true;
            }
        }
        done.then_some(false)
    }

    fn push(&mut self, s: &SymbolicState) -> (u32, u32) {
        let entry = self.passed.entry(s.discrete.clone());
        let d = entry.index() as u32;
        let list = entry.or_default();
        list.push((s.zone.clone(), true));
        self.stored += 1;
        (d, (list.len() - 1) as u32)
    }

    fn finish(&mut self, at: (u32, u32)) {
        if let Some((_, list)) = self.passed.get_index_mut(at.0 as usize) {
            list[at.1 as usize].1 = false;
        }
    }

    /// Whether a maximal path from `s` keeps `phi` forever.
    fn always(&mut self, phi: &Formula, s: SymbolicState) -> Result<Found, ReachError> {
        if !self.holds(phi, &s)? {
            return Ok(Found::None);
        }
        match self.covered(&s) {
            Some(true) => return Ok(Found::Witness),
            Some(false) => return Ok(Found::None),
            None => {}
        }
        // Frames: the node's place in `passed`, its successors left to visit.
        let mut stack: Vec<((u32, u32), Vec<SymbolicState>)> = Vec::new();
        let mut next = Some(s);
        let mut succ: Vec<(Transition, SymbolicState)> = Vec::new();
        loop {
            if let Some(s) = next.take() {
                self.explored += 1;
                if let Some(l) = self.limit() {
                    return Ok(Found::Limit(l));
                }
                if self.diverges(&s)? || !self.sem.deadlocks(&s)?.is_empty() {
                    return Ok(Found::Witness);
                }
                let at = self.push(&s);
                succ.clear();
                self.sem.successors(&s, &mut succ)?;
                let mut todo = Vec::with_capacity(succ.len());
                for (_, t) in succ.drain(..) {
                    if self.holds(phi, &t)? {
                        todo.push(t);
                    }
                }
                stack.push((at, todo));
            }
            let Some((at, todo)) = stack.last_mut() else {
                return Ok(Found::None);
            };
            match todo.pop() {
                Some(t) => match self.covered(&t) {
                    Some(true) => return Ok(Found::Witness),
                    Some(false) => {}
                    None => next = Some(t),
                },
                None => {
                    let at = *at;
                    stack.pop();
                    self.finish(at);
                }
            }
        }
    }
}

/// Checks a liveness query.
pub fn check(
    net: &Network,
    query: Liveness<'_>,
    opts: &ReachOptions,
) -> Result<LivenessOutcome, ReachError> {
    let start = Instant::now();
    let extrapolation = match opts.extrapolation {
        _ if net.clock_bounds().has_diagonals => Extrapolation::None,
        Some(Extrapolation::None) => Extrapolation::None,
        _ => Extrapolation::MaxBounds,
    };
    let sem = Semantics::new(net, &ClockBounds::new(net.dim()), extrapolation);
    let mut search = Search {
        sem,
        passed: IndexMap::new(),
        stored: 0,
        explored: 0,
        start,
        opts: *opts,
    };
    let verdict = match query {
        Liveness::Potentially(phi) => {
            let phi = discrete_formula(net, phi)?;
            match search.sem.initial(true)? {
                None => Verdict::NotSatisfied,
                Some(init) => match search.always(&phi, init)? {
                    Found::Witness => Verdict::Satisfied,
                    Found::None => Verdict::NotSatisfied,
                    Found::Limit(l) => Verdict::Unknown(l),
                },
            }
        }
        Liveness::Inevitable(psi) => {
            let not_psi = discrete_formula(net, &negate(psi))?;
            match search.sem.initial(true)? {
                None => Verdict::Satisfied,
                Some(init) => match search.always(&not_psi, init)? {
                    Found::Witness => Verdict::NotSatisfied,
                    Found::None => Verdict::Satisfied,
                    Found::Limit(l) => Verdict::Unknown(l),
                },
            }
        }
        Liveness::LeadsTo(phi, psi) => {
            let phi = discrete_formula(net, phi)?;
            let not_psi = discrete_formula(net, &negate(psi))?;
            leads_to(&mut search, &phi, &not_psi)?
        }
    };
    let stats = ReachStats {
        explored: search.explored,
        stored: search.stored,
        added: search.stored,
        discrete: search.passed.len(),
        elapsed: start.elapsed(),
    };
    Ok(LivenessOutcome {
        verdict,
        stats,
        extrapolation,
    })
}

fn negate(e: &Expr) -> Expr {
    Expr::Unary(crate::expr::UnOp::Not, Box::new(e.clone()))
}

/// `φ --> ψ`: every reachable state satisfying `φ` and not `ψ` must have no maximal path that
/// avoids `ψ` forever.
fn leads_to(
    search: &mut Search<'_>,
    phi: &Formula,
    not_psi: &Formula,
) -> Result<Verdict, ReachError> {
    let Some(init) = search.sem.initial(true)? else {
        return Ok(Verdict::Satisfied);
    };
    // The reachable states, breadth first, with inclusion subsumption.
    let mut reached: IndexMap<DiscreteState, Vec<Dbm>> = IndexMap::new();
    let mut waiting: VecDeque<SymbolicState> = VecDeque::new();
    reached
        .entry(init.discrete.clone())
        .or_default()
        .push(init.zone.clone());
    waiting.push_back(init);
    let mut succ = Vec::new();
    while let Some(s) = waiting.pop_front() {
        search.explored += 1;
        if let Some(l) = search.limit() {
            return Ok(Verdict::Unknown(l));
        }
        if search.holds(phi, &s)? && search.holds(not_psi, &s)? {
            match search.always(not_psi, s.clone())? {
                Found::Witness => return Ok(Verdict::NotSatisfied),
                Found::Limit(l) => return Ok(Verdict::Unknown(l)),
                Found::None => {}
            }
        }
        succ.clear();
        search.sem.successors(&s, &mut succ)?;
        for (_, t) in succ.drain(..) {
            let list = reached.entry(t.discrete.clone()).or_default();
            if list.iter().any(|z| t.zone.is_subset_of(z)) {
                continue;
            }
            list.retain(|z| !z.is_subset_of(&t.zone));
            list.push(t.zone.clone());
            search.stored += 1;
            waiting.push_back(t);
        }
    }
    Ok(Verdict::Satisfied)
}
