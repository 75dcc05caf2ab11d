//! Difference bound matrices: zones over clocks `x_1 … x_{n−1}` with `x_0 = 0` as the reference.
//!
//! Entry `(i, j)` bounds the difference `x_i − x_j ≺ c`. Row 0 holds the (negated) lower bounds,
//! column 0 the upper bounds. Every operation below takes a *canonical* DBM (all bounds tight,
//! i.e. closed under shortest paths) and leaves it canonical, or empty. Emptiness is recorded by a
//! negative entry `(0, 0)`; an empty DBM must not be used further except through
//! [`Dbm::is_empty`].
//!
//! Clocks are non-negative: every constructor yields `x_i ≥ 0`, and no operation leaves that
//! region.
//!
//! # Overflow
//!
//! Finite entries stay within `±MAX_DIFFERENCE` (see [`crate::bound`] for why the sums below
//! cannot wrap). A closure that would store an entry outside that range, or a constraint whose
//! bound is outside it, puts the zone into its *overflow* state ([`Dbm::overflowed`]) instead:
//! the true zone is not representable. That state is sticky and absorbing, so that no caller
//! can lose it by accident: an overflowed zone is not empty, every operation on it leaves it
//! overflowed, every operation with it as an operand that could depend on its points gives an
//! overflowed result (or `true` for `intersects`, `false` for inclusion), and a federation
//! keeps it. The symbolic semantics and the game solver check their zones for it and report
//! an error; its entries mean nothing.

use crate::bound::{Bound, ConstantOutOfRange};

/// Entry `(0, 0)` of a zone in the overflow state: never `(∞, <)` otherwise (the diagonal of a
/// canonical or empty DBM is at most `(0, ≤)`).
const OVERFLOW: Bound = Bound::INF;
use std::fmt;

/// A zone: a convex set of clock valuations given by difference constraints, kept canonical.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Dbm {
    dim: usize,
    m: Box<[Bound]>,
}

impl Dbm {
    /// All valuations with every clock `≥ 0` (dimension `dim` counts the reference clock).
    pub fn universe(dim: usize) -> Dbm {
        assert!(dim >= 1, "a DBM has at least the reference clock");
        let mut m = vec![Bound::INF; dim * dim].into_boxed_slice();
        for j in 0..dim {
            m[j] = Bound::LE_ZERO;
            m[j * dim + j] = Bound::LE_ZERO;
        }
        Dbm { dim, m }
    }

    /// The single valuation where every clock is 0.
    pub fn zero(dim: usize) -> Dbm {
        assert!(dim >= 1, "a DBM has at least the reference clock");
        Dbm {
            dim,
            m: vec![Bound::LE_ZERO; dim * dim].into_boxed_slice(),
        }
    }

    /// Builds a DBM from raw entries (row-major, `dim × dim`), closing it. Entries are
    /// tightened with `x_i ≥ 0` and a zero diagonal, so any matrix gives a valid zone (in the
    /// overflow state when an entry, or its closure, is out of range).
    pub fn from_entries(dim: usize, entries: &[Bound]) -> Dbm {
        assert_eq!(entries.len(), dim * dim, "entries must be dim × dim");
        let mut d = Dbm {
            dim,
            m: entries.to_vec().into_boxed_slice(),
        };
        for i in 0..dim {
            let ii = i * dim + i;
            d.m[ii] = d.m[ii].min(Bound::LE_ZERO);
            d.m[i] = d.m[i].min(Bound::LE_ZERO);
        }
        if d.m.iter().all(|b| b.in_range()) {
            d.close();
        } else {
            d.mark_overflow();
        }
        d
    }

    /// Number of clocks including the reference clock 0.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The bound on `x_i − x_j`.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> Bound {
        self.m[i * self.dim + j]
    }

    /// The row-major entries.
    pub fn entries(&self) -> &[Bound] {
        &self.m
    }

    /// True when no valuation satisfies the constraints (never in the overflow state).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.m[0] < Bound::LE_ZERO
    }

    /// True when an operation left the supported range: the zone is unknown (module docs).
    #[inline]
    pub fn overflowed(&self) -> bool {
        self.m[0] == OVERFLOW
    }

    /// Neither empty nor overflowed: a canonical zone with points.
    #[inline]
    fn is_proper(&self) -> bool {
        self.m[0] == Bound::LE_ZERO
    }

    fn mark_empty(&mut self) {
        self.m[0] = Bound::LT_ZERO;
    }

    fn mark_overflow(&mut self) {
        self.m[0] = OVERFLOW;
    }

    /// This zone in the overflow state.
    fn overflow_of(&self) -> Dbm {
        let mut d = self.clone();
        d.mark_overflow();
        d
    }

    /// Floyd–Warshall closure; returns false (and marks the DBM empty) on a negative cycle.
    /// An out-of-range entry puts the zone into the overflow state (true is returned).
    pub fn close(&mut self) -> bool {
        if self.overflowed() {
            return true;
        }
        let n = self.dim;
        let m = &mut self.m;
        for k in 0..n {
            for i in 0..n {
                let dik = m[i * n + k];
                if dik.is_inf() || i == k {
                    continue;
                }
                // Both terms in range: the sum is exact (crate::bound). Stored values are
                // checked, the zone marked after the row (storing every cell's minimum
                // unconditionally instead was twice as slow).
                let mut out = false;
                for j in 0..n {
                    let s = dik.add(m[k * n + j]);
                    if s < m[i * n + j] {
                        m[i * n + j] = s;
                        out |= !s.in_range();
                    }
                }
                if out {
                    self.mark_overflow();
                    return true;
                }
            }
            // Stop at the first negative cycle: values along it only keep decreasing.
            if (0..n).any(|i| m[i * n + i] < Bound::LE_ZERO) {
                self.mark_empty();
                return false;
            }
        }
        true
    }

    /// Re-closes a canonical DBM in which only entry `(i, j)` was tightened and that entry is
    /// known not to create a negative cycle: new shortest paths use the edge `i → j` once.
    fn close_ij(&mut self, i: usize, j: usize) {
        let n = self.dim;
        let dij = self.m[i * n + j];
        for k in 0..n {
            let dki = self.m[k * n + i];
            if dki.is_inf() {
                continue;
            }
            // Three in-range terms: still exact (crate::bound).
            let via = dki.add(dij);
            let mut out = false;
            for l in 0..n {
                let s = via.add(self.m[j * n + l]);
                if s < self.m[k * n + l] {
                    self.m[k * n + l] = s;
                    out |= !s.in_range();
                }
            }
            if out {
                self.mark_overflow();
                return;
            }
        }
    }

    /// True when the zone has a point with `x_i − x_j ≺ b` (or is overflowed).
    pub fn satisfies(&self, i: usize, j: usize, b: Bound) -> bool {
        self.overflowed() || (!self.is_empty() && b.add(self.get(j, i)) >= Bound::LE_ZERO)
    }

    /// Intersects with `x_i − x_j ≺ b`; returns false when the result is empty. A bound out of
    /// range (a sum made by the caller) gives the overflow state.
    pub fn constrain(&mut self, i: usize, j: usize, b: Bound) -> bool {
        if !self.is_proper() {
            return !self.is_empty();
        }
        if !b.in_range() {
            self.mark_overflow();
            return true;
        }
        let n = self.dim;
        if b >= self.m[i * n + j] {
            return true;
        }
        if b.add(self.m[j * n + i]) < Bound::LE_ZERO {
            self.mark_empty();
            return false;
        }
        self.m[i * n + j] = b;
        self.close_ij(i, j);
        true
    }

    /// Intersects with another zone of the same dimension; returns false when empty.
    pub fn intersect(&mut self, other: &Dbm) -> bool {
        assert_eq!(self.dim, other.dim, "dimension mismatch");
        if self.is_empty() {
            return false;
        }
        if other.is_empty() {
            self.mark_empty();
            return false;
        }
        if self.overflowed() || other.overflowed() {
            self.mark_overflow();
            return true;
        }
        let n = self.dim;
        // Few tightened entries (a guard, an invariant): one incremental closure each, O(n²),
        // instead of the full O(n³) closure. The entries of `other` are canonical, so applying
        // them one by one gives the same canonical intersection.
        let mut tight: smallvec::SmallVec<[(usize, usize); 8]> = smallvec::SmallVec::new();
        for (k, (a, b)) in self.m.iter().zip(other.m.iter()).enumerate() {
            if *b < *a {
                tight.push((k / n, k % n));
                if tight.len() * 2 > n {
                    break;
                }
            }
        }
        if tight.len() * 2 <= n {
            for (i, j) in tight {
                if !self.constrain(i, j, other.m[i * n + j]) {
                    return false;
                }
            }
            return true;
        }
        for (a, b) in self.m.iter_mut().zip(other.m.iter()) {
            if *b < *a {
                *a = *b;
            }
        }
        self.close()
    }

    /// True when the two zones share a point (neither is modified).
    pub fn intersects(&self, other: &Dbm) -> bool {
        assert_eq!(self.dim, other.dim, "dimension mismatch");
        if self.is_empty() || other.is_empty() {
            return false;
        }
        if self.overflowed() || other.overflowed() {
            return true;
        }
        // Both canonical: a negative two-edge cycle `i → j → i` mixing the two matrices proves
        // the intersection empty, cheaply. It is not the only way (longer mixed cycles), so
        // without one the intersection is computed.
        let n = self.dim;
        let two_cycle = (0..n)
            .any(|i| (0..n).any(|j| self.m[i * n + j].add(other.m[j * n + i]) < Bound::LE_ZERO));
        if two_cycle {
            return false;
        }
        let mut d = self.clone();
        d.intersect(other)
    }

    /// Zone inclusion `self ⊆ other` (an empty zone is included in everything).
    pub fn is_subset_of(&self, other: &Dbm) -> bool {
        assert_eq!(self.dim, other.dim, "dimension mismatch");
        if self.is_empty() {
            return true;
        }
        if other.is_empty() || self.overflowed() || other.overflowed() {
            return false;
        }
        self.m.iter().zip(other.m.iter()).all(|(a, b)| a <= b)
    }

    /// The convex hull of two zones (entrywise maximum; canonical when both are). An empty
    /// operand gives the other one.
    pub fn hull(&self, other: &Dbm) -> Dbm {
        assert_eq!(self.dim, other.dim, "dimension mismatch");
        if self.is_empty() {
            return other.clone();
        }
        if other.is_empty() {
            return self.clone();
        }
        if self.overflowed() || other.overflowed() {
            return self.overflow_of();
        }
        let mut out = self.clone();
        for (a, b) in out.m.iter_mut().zip(other.m.iter()) {
            *a = (*a).max(*b);
        }
        out
    }

    /// Delay: `{v + d | v ∈ Z, d ≥ 0}` (drops the upper bounds).
    pub fn up(&mut self) {
        if !self.is_proper() {
            return;
        }
        let n = self.dim;
        for i in 1..n {
            self.m[i * n] = Bound::INF;
        }
    }

    /// Past: `{v | ∃d ≥ 0. v + d ∈ Z}` intersected with `x ≥ 0`.
    pub fn down(&mut self) {
        if !self.is_proper() {
            return;
        }
        let n = self.dim;
        for j in 1..n {
            // The lower bound of x_j becomes the tightest of 0 and x_j ≥ x_i − c_ij (x_i ≥ 0).
            let mut b = Bound::LE_ZERO;
            for i in 1..n {
                b = b.min(self.m[i * n + j]);
            }
            self.m[j] = b;
        }
    }

    /// Assignment `x := c` (a reset when `c = 0`).
    pub fn assign(&mut self, x: usize, c: i64) -> Result<(), ConstantOutOfRange> {
        assert!(x >= 1 && x < self.dim, "clock {x} out of range");
        if c < 0 {
            return Err(ConstantOutOfRange(c));
        }
        let pos = Bound::le(c)?;
        let neg = Bound::le(-c)?;
        if !self.is_proper() {
            return Ok(());
        }
        let n = self.dim;
        for j in 0..n {
            if j == x {
                continue;
            }
            // In range without a check: `d_0j ∈ [−MAX_DIFFERENCE, 0]` and `d_j0 ≥ 0` give
            // `c + d_0j ∈ [−MAX_DIFFERENCE, c]` and `d_j0 − c ∈ [−c, MAX_DIFFERENCE]`.
            self.m[x * n + j] = pos.add(self.m[j]);
            self.m[j * n + x] = self.m[j * n].add(neg);
        }
        Ok(())
    }

    /// Reset `x := 0`.
    pub fn reset(&mut self, x: usize) {
        self.assign(x, 0).expect("0 is always in range");
    }

    /// Removes every constraint on clock `x` (except `x ≥ 0`).
    pub fn free(&mut self, x: usize) {
        assert!(x >= 1 && x < self.dim, "clock {x} out of range");
        if !self.is_proper() {
            return;
        }
        let n = self.dim;
        for j in 0..n {
            if j != x {
                self.m[x * n + j] = Bound::INF;
                self.m[j * n + x] = self.m[j * n];
            }
        }
        self.m[x] = Bound::LE_ZERO;
    }

    /// True when the point `nums / den` belongs to the zone; `nums[0]` is the reference clock
    /// and must be 0, `den > 0`.
    pub fn contains_scaled(&self, nums: &[i64], den: i64) -> bool {
        assert_eq!(nums.len(), self.dim, "point dimension mismatch");
        assert!(den > 0, "denominator must be positive");
        if !self.is_proper() || nums[0] != 0 || nums.iter().any(|&v| v < 0) {
            return false;
        }
        let n = self.dim;
        (0..n)
            .all(|i| (0..n).all(|j| i == j || self.get(i, j).admits_scaled(nums[i] - nums[j], den)))
    }

    /// Classic maximal-bounds extrapolation `Extra_M` (k-normalisation). `max[i]` is the largest
    /// constant clock `i` is compared with, negative when it is never compared; `max[0]` is
    /// ignored. Sound and complete for reachability on models without diagonal constraints.
    pub fn extrapolate_max_bounds(&mut self, max: &[i64]) {
        self.extrapolate_lu_plus_impl(max, max, false);
    }

    /// `Extra⁺_LU` of Behrmann, Bouyer, Larsen, Pelánek (2006): `lower[i]` / `upper[i]` are the
    /// largest constants in lower-bound (`x > c`, `x ≥ c`) / upper-bound (`x < c`, `x ≤ c`)
    /// comparisons of clock `i`, negative when there is none. Same scope as
    /// [`Dbm::extrapolate_max_bounds`], and coarser.
    pub fn extrapolate_lu(&mut self, lower: &[i64], upper: &[i64]) {
        self.extrapolate_lu_plus_impl(lower, upper, true);
    }

    /// Both extrapolations in one pass over a copy of row 0. With `lu_plus` false this is
    /// `Extra_M` (take `lower = upper = max`): only the first and the `i = 0` rule of the column
    /// condition apply, with the `(−M_j, <)` replacement on every row.
    fn extrapolate_lu_plus_impl(&mut self, lower: &[i64], upper: &[i64], lu_plus: bool) {
        let n = self.dim;
        assert!(
            lower.len() == n && upper.len() == n,
            "bound vector length mismatch"
        );
        if !self.is_proper() {
            return;
        }
        // `None` stands for −∞ (never compared).
        let cap = |c: i64| -> Option<Bound> {
            (c >= 0).then(|| Bound::le(c.min(crate::bound::MAX_CONSTANT)).expect("in range"))
        };
        let neg_strict = |c: i64| -> Option<Bound> {
            (c >= 0).then(|| Bound::lt(-c.min(crate::bound::MAX_CONSTANT)).expect("in range"))
        };
        let row0: Vec<Bound> = self.m[..n].to_vec();
        let mut changed = false;
        for i in 0..n {
            // Row conditions (i ≠ 0): c_ij > (L_i, ≤), and −c_0i > L_i (Extra⁺ only).
            let li = if i == 0 {
                Some(Bound::LE_ZERO)
            } else {
                cap(lower[i])
            };
            let row_dropped = i != 0
                && lu_plus
                && match neg_strict(lower[i]) {
                    None => true,
                    Some(b) => row0[i] < b,
                };
            for j in 0..n {
                if i == j {
                    continue;
                }
                let c = self.m[i * n + j];
                let above_l = match li {
                    None => true,
                    Some(b) => c > b,
                };
                let new = if c.is_inf() {
                    c
                } else if above_l || row_dropped {
                    Bound::INF
                } else if j != 0 {
                    let u_lim = neg_strict(upper[j]);
                    let col_cond = match u_lim {
                        None => true,
                        Some(b) => {
                            if lu_plus {
                                row0[j] < b
                            } else {
                                c < b
                            }
                        }
                    };
                    if !col_cond {
                        c
                    } else if i == 0 {
                        u_lim.unwrap_or(Bound::LE_ZERO)
                    } else if lu_plus {
                        Bound::INF
                    } else {
                        // Extra_M: (−M_j, <), or no information for a never-compared clock.
                        u_lim.unwrap_or(Bound::INF)
                    }
                } else {
                    c
                };
                if new != c {
                    self.m[i * n + j] = new;
                    changed = true;
                }
            }
        }
        if changed {
            self.close();
        }
    }

    /// The zone with every constant multiplied by `factor > 0` (clock values in units of
    /// `1/factor`); `None` if a constant leaves the supported range (or the zone is
    /// overflowed).
    pub fn scaled(&self, factor: i64) -> Option<Dbm> {
        assert!(factor > 0, "scale factor must be positive");
        if self.overflowed() {
            return None;
        }
        let mut out = self.clone();
        if self.is_empty() {
            return Some(out);
        }
        for b in out.m.iter_mut() {
            if let Some(c) = b.constant() {
                *b = Bound::difference(c.checked_mul(factor)?, b.is_strict())?;
            }
        }
        Some(out)
    }

    /// A point with integer coordinates (`[0, x_1, …]`), if the zone has one: strict bounds are
    /// tightened to the next integer, then each clock in turn is fixed to its smallest value,
    /// which keeps a non-strict integer DBM non-empty.
    pub fn integer_point(&self) -> Option<Vec<i64>> {
        if !self.is_proper() {
            return None;
        }
        let mut z = self.clone();
        for b in z.m.iter_mut() {
            if let Some(c) = b.constant() {
                if b.is_strict() {
                    *b = Bound::difference(c - 1, false)?;
                }
            }
        }
        if !z.close() || z.overflowed() {
            return None;
        }
        let mut point = vec![0i64; self.dim];
        for (k, slot) in point.iter_mut().enumerate().skip(1) {
            let v = -z.get(0, k).constant().expect("lower bounds are finite");
            *slot = v;
            let ok = z.constrain(k, 0, Bound::difference(v, false)?);
            debug_assert!(
                ok,
                "fixing a clock to its lower bound keeps the zone non-empty"
            );
        }
        Some(point)
    }

    /// A smallest set of constraints `(i, j, b)` (`x_i − x_j ≺ b`) whose conjunction, with
    /// `x ≥ 0`, is the zone (Larsen, Larsson, Pettersson, Yi 1997): clocks tied by zero
    /// cycles (`d_ij + d_ji = 0`) form classes, each kept as one cycle of equalities; between
    /// class representatives an edge is kept unless a path through a third representative is as
    /// tight. Empty for the universe; for an empty zone, one contradictory constraint; for an
    /// overflowed zone (which no constraints describe), none either: check it first.
    pub fn minimal_constraints(&self) -> Vec<(usize, usize, Bound)> {
        let n = self.dim;
        if self.is_empty() {
            return vec![(0, 0, Bound::LT_ZERO)];
        }
        if self.overflowed() {
            return Vec::new();
        }
        let mut class = vec![usize::MAX; n];
        let mut reps = Vec::new();
        let mut out = Vec::new();
        for i in 0..n {
            if class[i] != usize::MAX {
                continue;
            }
            class[i] = i;
            reps.push(i);
            let members: Vec<usize> = std::iter::once(i)
                .chain((i + 1..n).filter(|&j| {
                    class[j] == usize::MAX && self.get(i, j).add(self.get(j, i)) == Bound::LE_ZERO
                }))
                .collect();
            for &j in &members[1..] {
                class[j] = i;
            }
            if members.len() > 1 {
                for w in 0..members.len() {
                    let (a, b) = (members[w], members[(w + 1) % members.len()]);
                    // `x_b ≥ 0` goes without saying.
                    if !(a == 0 && self.get(a, b) == Bound::LE_ZERO) {
                        out.push((a, b, self.get(a, b)));
                    }
                }
            }
        }
        for &r in &reps {
            for &t in &reps {
                let b = self.get(r, t);
                if r == t || b.is_inf() || (r == 0 && b == Bound::LE_ZERO) {
                    continue;
                }
                let implied = reps
                    .iter()
                    .any(|&k| k != r && k != t && self.get(r, k).add(self.get(k, t)) <= b)
                    // A lower bound of a class follows from the cycle when some member of the
                    // class has lower bound 0, which goes without saying.
                    || (r == 0 && (0..n).any(|m| class[m] == t && self.get(0, m) == Bound::LE_ZERO));
                if !implied {
                    out.push((r, t, b));
                }
            }
        }
        out
    }

    /// Zone difference `self − other` as pairwise disjoint canonical zones: split `self` along
    /// each constraint of `other` that `self` does not already imply.
    pub fn subtract(&self, other: &Dbm) -> Vec<Dbm> {
        assert_eq!(self.dim, other.dim, "dimension mismatch");
        if self.is_empty() {
            return Vec::new();
        }
        if other.is_empty() {
            return vec![self.clone()];
        }
        if self.overflowed() || other.overflowed() {
            return vec![self.overflow_of()];
        }
        if !self.intersects(other) {
            return vec![self.clone()];
        }
        if self.is_subset_of(other) {
            return Vec::new();
        }
        let mut out = Vec::new();
        let mut rest = self.clone();
        // Splitting along a minimal constraint set of `other` gives fewer pieces.
        for (i, j, b) in other.minimal_constraints() {
            if b >= rest.get(i, j) {
                continue;
            }
            let mut piece = rest.clone();
            if piece.constrain(j, i, b.negate()) {
                out.push(piece);
            }
            // `rest` keeps the part inside the constraint; it contains self ∩ other ≠ ∅.
            let nonempty = rest.constrain(i, j, b);
            debug_assert!(nonempty);
        }
        out
    }
}

impl fmt::Debug for Dbm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Dbm {
    /// The non-trivial constraints with clock `i` named `names[i]`, e.g. `x<=3 && x-y<1`
    /// (UPPAAL syntax); `true` / `false` for the universe / the empty zone.
    pub fn to_string_with(&self, names: &[String]) -> String {
        self.render(
            &|i| names.get(i).cloned().unwrap_or_else(|| format!("x{i}")),
            " && ",
        )
    }

    fn render(&self, name: &dyn Fn(usize) -> String, and: &str) -> String {
        if self.is_empty() {
            return "false".to_string();
        }
        if self.overflowed() {
            return "overflow".to_string();
        }
        let mut parts = Vec::new();
        for (i, j, b) in self.minimal_constraints() {
            let op = if b.is_strict() { "<" } else { "<=" };
            let c = b.constant().expect("minimal constraints are finite");
            parts.push(match (i, j) {
                (0, _) => format!(
                    "{}{}{}",
                    name(j),
                    if b.is_strict() { ">" } else { ">=" },
                    -c
                ),
                (_, 0) => format!("{}{op}{c}", name(i)),
                _ => format!("{}-{}{op}{c}", name(i), name(j)),
            });
        }
        if parts.is_empty() {
            "true".to_string()
        } else {
            parts.join(and)
        }
    }
}

/// Prints the non-trivial constraints, e.g. `x1<=3 ∧ x1-x2<1`; clocks are named `x1 … x{n−1}`.
impl fmt::Display for Dbm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&|i| format!("x{i}"), " ∧ "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(c: i64, strict: bool) -> Bound {
        Bound::new(c, strict).unwrap()
    }

    #[test]
    fn constrain_and_close() {
        let mut d = Dbm::universe(3);
        assert!(d.constrain(1, 0, b(3, false))); // x1 <= 3
        assert!(d.constrain(2, 1, b(1, true))); // x2 - x1 < 1
        assert_eq!(d.get(2, 0), b(4, true)); // x2 < 4 implied
        assert!(!d.constrain(0, 1, b(-4, false))); // x1 >= 4 contradicts
        assert!(d.is_empty());
    }

    #[test]
    fn up_down_reset() {
        let mut d = Dbm::zero(3);
        d.up();
        assert!(d.contains_scaled(&[0, 5, 5], 1));
        assert!(!d.contains_scaled(&[0, 5, 4], 1));
        d.constrain(1, 0, b(2, false));
        d.reset(2);
        assert!(d.contains_scaled(&[0, 2, 0], 1));
        assert!(!d.contains_scaled(&[0, 3, 0], 1));
        // x2 = 0 pins the delay to 0: the past is the zone itself.
        let before = d.clone();
        d.down();
        assert_eq!(d, before);
        assert_eq!(d.to_string(), "x2<=0 ∧ x1<=2");
        d.free(2);
        d.down();
        assert!(d.contains_scaled(&[0, 0, 7], 1));
    }

    #[test]
    fn integer_points_of_scaled_zones() {
        let mut z = Dbm::universe(3);
        z.constrain(0, 1, b(0, true)); // x1 > 0
        z.constrain(1, 0, b(1, true)); // x1 < 1
        z.constrain(2, 1, b(0, true)); // x2 < x1
        z.constrain(0, 2, b(0, true)); // x2 > 0
        assert_eq!(z.integer_point(), None);
        assert_eq!(z.scaled(2).unwrap().integer_point(), None);
        let p = z.scaled(3).unwrap().integer_point().unwrap();
        assert_eq!(p, vec![0, 2, 1]);
        assert!(z.contains_scaled(&p, 3));
        assert!(Dbm::universe(2).scaled(1 << 62).is_some());
        // Constants up to 1 scale to 2^60 and no further.
        assert!(z.scaled(crate::bound::MAX_DIFFERENCE).is_some());
        assert!(z.scaled(crate::bound::MAX_DIFFERENCE + 1).is_none());
    }

    #[test]
    fn subtraction_gives_disjoint_pieces() {
        let mut a = Dbm::universe(2);
        a.constrain(1, 0, b(5, false));
        let mut c = Dbm::universe(2);
        c.constrain(1, 0, b(3, true));
        c.constrain(0, 1, b(-1, false));
        let pieces = a.subtract(&c);
        assert_eq!(pieces.len(), 2);
        for p in 0..=20 {
            let pt = [0, p];
            let inside = pieces.iter().filter(|z| z.contains_scaled(&pt, 4)).count();
            let expect = a.contains_scaled(&pt, 4) && !c.contains_scaled(&pt, 4);
            assert_eq!(inside, usize::from(expect), "point {p}/4");
        }
    }

    fn random_zone(dim: usize, cs: &[(usize, usize, i64, bool)]) -> Dbm {
        let mut z = Dbm::universe(dim);
        for &(i, j, c, strict) in cs {
            let (i, j) = (i % dim, j % dim);
            if i != j {
                z.constrain(i, j, b(c, strict));
            }
        }
        z
    }

    proptest::proptest! {
        /// `intersects` (with its two-cycle shortcut) agrees with computing the intersection.
        #[test]
        fn intersects_agrees_with_intersect(
            dim in 2usize..6,
            a in proptest::collection::vec((0usize..6, 0usize..6, -4i64..6, proptest::bool::ANY), 0..8),
            c in proptest::collection::vec((0usize..6, 0usize..6, -4i64..6, proptest::bool::ANY), 0..8),
        ) {
            let (za, zc) = (random_zone(dim, &a), random_zone(dim, &c));
            let mut meet = za.clone();
            let nonempty = !za.is_empty() && meet.intersect(&zc);
            proptest::prop_assert_eq!(za.intersects(&zc), nonempty);
        }
    }
}
