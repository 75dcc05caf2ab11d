//! Symbolic semantics of a [`Network`]: states are a discrete part and a zone.
//!
//! A symbolic state `(d, Z)` stores the zone *after* time has passed: `Z` is closed under
//! delay within the invariant of `d` (UPPAAL's convention), unless time may not pass in `d`
//! (an urgent or committed location, or an enabled urgent channel), in which case `Z` is the
//! entry zone. A successor over a move `t` is
//! `((Z ∩ guard_t)[updates_t] ∩ Inv(d'))`, then delay-closed and extrapolated.
//!
//! Extrapolation uses location-dependent bounds (static guard analysis, see
//! [`Semantics::bounds_at`]): `Extra⁺_LU` by default, which preserves reachability of
//! locations, integer values and the clock constraints whose constants are in the bounds;
//! `Extra⁺_M` (LU with `L = U = M`) when deadlocks matter, because the LU simulation with equal
//! bounds is symmetric, hence a time-abstract bisimulation, while `Extra⁺_LU` can add spurious
//! deadlocks (a valuation past an upper bound `x < c` simulated by one below it); none when the
//! model has diagonal clock constraints, for which both are unsound (exploration then relies on
//! the state limits).

use crate::bound::{Bound, ConstantOutOfRange, DifferenceOverflow};
use crate::dbm::Dbm;
use crate::federation::Federation;
use crate::model::{
    ClockAssign, ClockBounds, ClockConstraint, DiscreteState, EvalError, Network, Transition,
};
use crate::query::{Formula, Literal};
use std::fmt;

/// A symbolic state: discrete part and zone.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SymbolicState {
    pub discrete: DiscreteState,
    pub zone: Dbm,
}

/// Which abstraction bounds the zones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Extrapolation {
    /// No abstraction (exploration may not terminate on models with unbounded clocks).
    None,
    /// `Extra⁺_M`, i.e. `Extra⁺_LU` with `L = U = M = max(L, U)`: preserves deadlocks.
    MaxBounds,
    /// `Extra⁺_LU`.
    Lu,
}

/// Errors of the symbolic semantics: errors of the model, met while exploring.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SymbolicError {
    #[error("{0}")]
    Eval(#[from] EvalError),
    #[error("{0}")]
    Constant(#[from] ConstantOutOfRange),
    /// A zone outgrew the DBM's range: the state is unknown, never dropped.
    #[error("{0}")]
    Overflow(#[from] DifferenceOverflow),
}

impl SymbolicError {
    /// True for the errors of the supported numeric range (a constant or a clock difference
    /// too large): the model is valid, the answer is unknown within this tool's limits.
    pub fn is_range_limit(&self) -> bool {
        matches!(
            self,
            SymbolicError::Constant(_) | SymbolicError::Overflow(_)
        )
    }
}

/// `Err` naming `at` when a zone or federation is overflowed.
fn in_range(overflowed: bool, at: impl FnOnce() -> String) -> Result<(), SymbolicError> {
    if overflowed {
        Err(DifferenceOverflow { at: at() }.into())
    } else {
        Ok(())
    }
}

/// The symbolic transition relation of one network with one extrapolation.
pub struct Semantics<'n> {
    net: &'n Network,
    extrapolation: Extrapolation,
    /// Per process and location: the LU bounds (`-1` for none) of each clock, from the
    /// constraints that can be checked before the process resets the clock.
    local: Vec<Vec<(Vec<i64>, Vec<i64>)>>,
    /// Bounds that hold everywhere (the query's constants).
    global: (Vec<i64>, Vec<i64>),
    /// Whether `can_delay` needs the enabled moves (some channel is urgent).
    urgent_channels: bool,
}

fn lu_vectors(b: &ClockBounds) -> (Vec<i64>, Vec<i64>) {
    let conv =
        |v: &[Option<i64>]| -> Vec<i64> { v.iter().map(|b| b.map_or(-1, |c| c.max(0))).collect() };
    (conv(&b.lower), conv(&b.upper))
}

/// Location-dependent LU bounds (Behrmann, Bouyer, Fleury, Larsen 2003, static guard analysis):
/// a location's bound for a clock covers its invariant, the guards of its outgoing edges, and the
/// bounds of the targets of those edges that do not assign the clock; a fixpoint propagates them
/// backwards. The bound of a network state is the maximum over its processes' locations, which
/// is sound also for clocks shared between processes (propagation only stops at resets made by
/// the process that compares the clock, so other processes' resets make bounds larger, never
/// smaller).
fn local_bounds(net: &Network) -> Vec<Vec<(Vec<i64>, Vec<i64>)>> {
    let dim = net.dim();
    let ranges = net.var_ranges();
    net.processes
        .iter()
        .map(|pr| {
            let mut b: Vec<(Vec<i64>, Vec<i64>)> = pr
                .locations
                .iter()
                .enumerate()
                .map(|(l, loc)| {
                    let mut cb = ClockBounds::new(dim);
                    for a in &loc.invariant.clocks {
                        cb.add_atom(a, ranges);
                    }
                    for &e in &pr.outgoing[l] {
                        for a in &pr.edges[e.index()].guard.clocks {
                            cb.add_atom(a, ranges);
                        }
                    }
                    lu_vectors(&cb)
                })
                .collect();
            let resets: Vec<Vec<bool>> = pr
                .edges
                .iter()
                .map(|e| {
                    let mut r = vec![false; dim];
                    for u in &e.updates {
                        if let crate::model::Update::Clock { clock, .. } = u {
                            r[clock.index()] = true;
                        }
                    }
                    r
                })
                .collect();
            let mut changed = true;
            while changed {
                changed = false;
                for (k, e) in pr.edges.iter().enumerate() {
                    let (src, dst) = (e.source.index(), e.target.index());
                    for (x, &reset) in resets[k].iter().enumerate().take(dim).skip(1) {
                        if reset {
                            continue;
                        }
                        for side in 0..2 {
                            let v = if side == 0 { b[dst].0[x] } else { b[dst].1[x] };
                            let slot = if side == 0 {
                                &mut b[src].0[x]
                            } else {
                                &mut b[src].1[x]
                            };
                            if v > *slot {
                                *slot = v;
                                changed = true;
                            }
                        }
                    }
                }
            }
            b
        })
        .collect()
}

fn bound_of(c: &ClockConstraint) -> Result<Bound, ConstantOutOfRange> {
    Bound::new(c.bound, c.strict)
}

/// Intersects `zone` with the conjunction `cs`; false when empty.
pub fn constrain_all(zone: &mut Dbm, cs: &[ClockConstraint]) -> Result<bool, ConstantOutOfRange> {
    for c in cs {
        if !zone.constrain(c.i.index(), c.j.index(), bound_of(c)?) {
            return Ok(false);
        }
    }
    Ok(true)
}

fn apply_assigns(zone: &mut Dbm, assigns: &[ClockAssign]) -> Result<(), ConstantOutOfRange> {
    for a in assigns {
        zone.assign(a.clock.index(), a.value)?;
    }
    Ok(())
}

fn as_pairs(assigns: &[ClockAssign]) -> Vec<(usize, i64)> {
    assigns.iter().map(|a| (a.clock.index(), a.value)).collect()
}

/// One symbolic step with the zones a concrete-trace reconstruction needs.
#[derive(Clone, Debug)]
pub struct Step {
    /// Source zone intersected with the guard.
    pub guarded: Dbm,
    /// Clock assignments, in order.
    pub assigns: Vec<ClockAssign>,
    /// Zone right after the move (target invariant applied, before delay).
    pub entry: Dbm,
    /// The successor state (delay-closed, extrapolated if asked).
    pub state: SymbolicState,
    /// Whether time may pass in the successor.
    pub delays: bool,
}

impl<'n> Semantics<'n> {
    /// The semantics of `net` with the given extrapolation; `bounds` are clock constants that
    /// must be kept exact everywhere (the query's), on top of the model's own, which are taken
    /// per location.
    pub fn new(
        net: &'n Network,
        bounds: &ClockBounds,
        extrapolation: Extrapolation,
    ) -> Semantics<'n> {
        Semantics {
            net,
            extrapolation,
            local: local_bounds(net),
            global: lu_vectors(bounds),
            urgent_channels: net.channels.iter().any(|c| c.urgent),
        }
    }

    /// The LU bounds in discrete state `d`.
    pub fn bounds_at(&self, d: &DiscreteState) -> (Vec<i64>, Vec<i64>) {
        let (mut lower, mut upper) = self.global.clone();
        for (p, l) in d.locs.iter().enumerate() {
            let (lo, up) = &self.local[p][l.index()];
            for x in 1..lower.len() {
                lower[x] = lower[x].max(lo[x]);
                upper[x] = upper[x].max(up[x]);
            }
        }
        (lower, upper)
    }

    /// The network.
    pub fn network(&self) -> &'n Network {
        self.net
    }

    /// The extrapolation in use.
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    fn extrapolate(&self, d: &DiscreteState, z: &mut Dbm) {
        if self.extrapolation == Extrapolation::None {
            return;
        }
        let (lower, upper) = self.bounds_at(d);
        match self.extrapolation {
            Extrapolation::None => {}
            Extrapolation::MaxBounds => {
                // Extra⁺_M: Extra⁺_LU with L = U = M. The LU simulation with equal bounds is
                // symmetric, hence a time-abstract bisimulation: deadlocks are preserved.
                let m: Vec<i64> = lower.iter().zip(&upper).map(|(l, u)| *l.max(u)).collect();
                z.extrapolate_lu(&m, &m)
            }
            Extrapolation::Lu => z.extrapolate_lu(&lower, &upper),
        }
    }

    /// Applies the invariant of `d` and, if time may pass, delay and the invariant again.
    /// Returns whether time may pass (`None` when the zone became empty).
    fn delay_close(&self, d: &DiscreteState, z: &mut Dbm) -> Result<Option<bool>, SymbolicError> {
        let mut inv = Vec::new();
        self.net.invariant_clocks(d, &mut inv)?;
        if !constrain_all(z, &inv)? {
            return Ok(None);
        }
        let mut enabled = Vec::new();
        if self.urgent_channels {
            self.net.transitions(d, &mut enabled)?;
        }
        let delays = self.net.can_delay(d, &enabled);
        if delays {
            z.up();
            if !constrain_all(z, &inv)? {
                return Ok(None);
            }
        }
        Ok(Some(delays))
    }

    /// The initial state, or `None` when the initial valuation violates the invariants.
    pub fn initial(&self, extrapolate: bool) -> Result<Option<SymbolicState>, SymbolicError> {
        let d = self.net.initial_state();
        if !self.net.invariant_holds(&d)? {
            return Ok(None);
        }
        let mut z = Dbm::zero(self.net.dim());
        if self.delay_close(&d, &mut z)?.is_none() {
            return Ok(None);
        }
        if extrapolate {
            self.extrapolate(&d, &mut z);
        }
        in_range(z.overflowed(), || {
            format!("the initial state {}", self.net.describe_state(&d))
        })?;
        Ok(Some(SymbolicState {
            discrete: d,
            zone: z,
        }))
    }

    /// The successor of `s` over the move `t`, with the intermediate zones.
    pub fn step(
        &self,
        s: &SymbolicState,
        t: &Transition,
        extrapolate: bool,
    ) -> Result<Option<Step>, SymbolicError> {
        let mut guard = Vec::new();
        self.net.guard_clocks(&s.discrete, t, &mut guard)?;
        let mut z = s.zone.clone();
        if !constrain_all(&mut z, &guard)? {
            return Ok(None);
        }
        // Only now that the move is possible are its updates evaluated (and range-checked).
        let (next, assigns) = self.net.fire(&s.discrete, t)?;
        if !self.net.invariant_holds(&next)? {
            return Ok(None);
        }
        let guarded = z.clone();
        apply_assigns(&mut z, &assigns)?;
        let mut inv = Vec::new();
        self.net.invariant_clocks(&next, &mut inv)?;
        if !constrain_all(&mut z, &inv)? {
            return Ok(None);
        }
        let entry = z.clone();
        let Some(delays) = self.delay_close(&next, &mut z)? else {
            return Ok(None);
        };
        if extrapolate {
            self.extrapolate(&next, &mut z);
        }
        // Overflow is absorbing: the guarded and entry zones overflowed only if `z` did.
        in_range(z.overflowed(), || {
            format!(
                "{} from {}",
                self.net.describe(t),
                self.net.describe_state(&s.discrete)
            )
        })?;
        Ok(Some(Step {
            guarded,
            assigns: assigns.to_vec(),
            entry,
            state: SymbolicState {
                discrete: next,
                zone: z,
            },
            delays,
        }))
    }

    /// Appends every successor of `s` with its move (extrapolated).
    pub fn successors(
        &self,
        s: &SymbolicState,
        out: &mut Vec<(Transition, SymbolicState)>,
    ) -> Result<(), SymbolicError> {
        let mut moves = Vec::new();
        self.net.transitions(&s.discrete, &mut moves)?;
        for t in moves {
            if let Some(step) = self.step(s, &t, true)? {
                out.push((t, step.state));
            }
        }
        Ok(())
    }

    /// The valuations of `s` from which no move is possible now or after any delay.
    pub fn deadlocks(&self, s: &SymbolicState) -> Result<Federation, SymbolicError> {
        let dim = self.net.dim();
        let mut moves = Vec::new();
        self.net.transitions(&s.discrete, &mut moves)?;
        let mut enabled = Federation::empty(dim);
        let mut guard = Vec::new();
        let mut inv = Vec::new();
        for t in &moves {
            guard.clear();
            self.net.guard_clocks(&s.discrete, t, &mut guard)?;
            let mut g = s.zone.clone();
            if !constrain_all(&mut g, &guard)? {
                continue;
            }
            let (next, assigns) = self.net.fire(&s.discrete, t)?;
            if !self.net.invariant_holds(&next)? {
                continue;
            }
            inv.clear();
            self.net.invariant_clocks(&next, &mut inv)?;
            let mut target = Dbm::universe(dim);
            if !constrain_all(&mut target, &inv)? {
                continue;
            }
            enabled.union_with(&Federation::from_dbm(target).pre_edge(&g, &as_pairs(&assigns))?);
        }
        let live = if self.net.can_delay(&s.discrete, &moves) {
            enabled.down().intersect_dbm(&s.zone)
        } else {
            enabled
        };
        let dead = Federation::from_dbm(s.zone.clone()).subtract(&live);
        in_range(dead.overflowed(), || {
            format!("the deadlocks of {}", self.net.describe_state(&s.discrete))
        })?;
        Ok(dead)
    }

    /// The valuations of `s` satisfying the state formula `f`.
    pub fn satisfying(&self, f: &Formula, s: &SymbolicState) -> Result<Federation, SymbolicError> {
        let dim = self.net.dim();
        let mut out = Federation::empty(dim);
        let mut deadlocks: Option<Federation> = None;
        for clause in f.dnf(&s.discrete)? {
            let mut z = s.zone.clone();
            let mut need_dead: Option<bool> = None;
            let mut ok = true;
            for lit in &clause {
                match lit {
                    Literal::Clock(c) => {
                        if !z.constrain(c.i.index(), c.j.index(), bound_of(c)?) {
                            ok = false;
                            break;
                        }
                    }
                    Literal::Deadlock(want) => match need_dead {
                        Some(w) if w != *want => {
                            ok = false;
                            break;
                        }
                        _ => need_dead = Some(*want),
                    },
                }
            }
            if !ok {
                continue;
            }
            let mut part = Federation::from_dbm(z);
            if let Some(want) = need_dead {
                if deadlocks.is_none() {
                    deadlocks = Some(self.deadlocks(s)?);
                }
                let dl = deadlocks.as_ref().expect("just computed");
                part = if want {
                    part.intersect(dl)
                } else {
                    part.subtract(dl)
                };
            }
            out.union_with(&part);
        }
        in_range(out.overflowed(), || {
            format!("the formula in {}", self.net.describe_state(&s.discrete))
        })?;
        Ok(out)
    }
}

/// A non-negative rational number `num / den`, for concrete delays and clock values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    pub num: i64,
    pub den: i64,
}

impl Rational {
    fn new(num: i64, den: i64) -> Rational {
        fn gcd(a: i64, b: i64) -> i64 {
            if b == 0 {
                a.abs().max(1)
            } else {
                gcd(b, a % b)
            }
        }
        let g = gcd(num, den);
        Rational {
            num: num / g,
            den: den / g,
        }
    }

    /// The value as a float (for display and JSON).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// One move of a concrete run: wait `delay`, then fire `transition` with the clocks at
/// `before`; the clocks are `after` right after it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConcreteStep {
    pub delay: Rational,
    pub transition: Transition,
    /// Clock values when the move fires (index 0 is the reference clock).
    pub before: Vec<Rational>,
    /// Clock values right after the move.
    pub after: Vec<Rational>,
}

/// A concrete run: the steps, then a final delay reaching `final_clocks`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConcreteTrace {
    pub steps: Vec<ConcreteStep>,
    pub final_delay: Rational,
    pub final_clocks: Vec<Rational>,
}

/// A point as numerators over a common denominator.
#[derive(Clone, Debug)]
struct Point {
    nums: Vec<i64>,
    den: i64,
}

impl Point {
    fn rescale(&self, den: i64) -> Option<Vec<i64>> {
        let f = den / self.den;
        self.nums.iter().map(|v| v.checked_mul(f)).collect()
    }

    fn rationals(&self) -> Vec<Rational> {
        self.nums
            .iter()
            .map(|&v| Rational::new(v, self.den))
            .collect()
    }
}

/// A point of `zone` (scaled by `den`) after adding `extra` constraints (in `den` units);
/// refines the denominator by a factor up to the dimension, which always suffices for zones with
/// integer constants (every such non-empty zone contains a whole region, and a region over `k`
/// clocks has a point on the `1/(k+1)` grid).
fn pick(zone: &Dbm, den: i64, extra: &[(usize, usize, i64)]) -> Option<Point> {
    for m in 1..=(zone.dim() as i64).max(1) {
        let d = den.checked_mul(m)?;
        let mut z = zone.scaled(d)?;
        let mut ok = true;
        for &(i, j, c) in extra {
            if !z.constrain(i, j, Bound::difference(c.checked_mul(m)?, false)?) {
                ok = false;
                break;
            }
        }
        if ok {
            if let Some(nums) = z.integer_point() {
                return Some(Point { nums, den: d });
            }
        }
    }
    None
}

/// Constraints fixing clocks `which` to the values of `p` (in `p.den` units).
fn fix(p: &Point, which: impl Iterator<Item = usize>) -> Vec<(usize, usize, i64)> {
    which
        .flat_map(|k| [(k, 0, p.nums[k]), (0, k, -p.nums[k])])
        .collect()
}

/// Rebuilds a concrete run along a symbolic path: `initial` and `steps` are the exact
/// (non-extrapolated) zones of the path, `target` the valuations of the last state to end in.
/// Works backwards: a point of the target, the entry point it was delayed from, the point the
/// move fired from, and so on. `None` when the rationals outgrow `i64`.
pub fn concrete_trace(
    initial: &SymbolicState,
    steps: &[(Transition, Step)],
    target: &Dbm,
) -> Option<ConcreteTrace> {
    let dim = initial.zone.dim();
    let mut v = pick(target, 1, &[])?;
    let final_clocks = v.rationals();
    // Walking backwards: (move, firing point, point after the move, delay after the move).
    let mut back: Vec<(Transition, Point, Point, Rational)> = Vec::with_capacity(steps.len());
    for (t, step) in steps.iter().rev() {
        // Entry point u = v − d, d ≥ 0, in the entry zone: same differences, each clock ≤ v.
        let mut extra = Vec::new();
        for k in 1..dim {
            extra.push((k, 0, v.nums[k]));
            for l in 1..dim {
                if k != l {
                    extra.push((k, l, v.nums[k] - v.nums[l]));
                }
            }
        }
        let u = if step.delays {
            pick(&step.entry, v.den, &extra)?
        } else {
            v.clone()
        };
        let vn = v.rescale(u.den)?;
        let delay = Rational::new(if dim > 1 { vn[1] - u.nums[1] } else { 0 }, u.den);
        // The firing point: u on the clocks the move does not assign, anything in the guarded
        // zone on the others.
        let assigned: Vec<usize> = step.assigns.iter().map(|a| a.clock.index()).collect();
        let w = pick(
            &step.guarded,
            u.den,
            &fix(&u, (1..dim).filter(|k| !assigned.contains(k))),
        )?;
        let after = Point {
            nums: u.rescale(w.den)?,
            den: w.den,
        };
        back.push((t.clone(), w.clone(), after, delay));
        v = w;
    }
    // From the all-zero valuation to the first firing point (or to the target).
    let mut delay = Rational::new(if dim > 1 { v.nums[1] } else { 0 }, v.den);
    let mut out = Vec::with_capacity(back.len());
    for (transition, before, after, delay_after) in back.into_iter().rev() {
        out.push(ConcreteStep {
            delay,
            transition,
            before: before.rationals(),
            after: after.rationals(),
        });
        delay = delay_after;
    }
    Some(ConcreteTrace {
        steps: out,
        final_delay: delay,
        final_clocks,
    })
}
