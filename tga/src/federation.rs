//! Federations: finite unions of zones, with the set operations and predecessor operators of
//! backward timed-game solving.
//!
//! A federation is a list of non-empty canonical [`Dbm`]s of one dimension. The list is not a
//! normal form: two federations may denote the same set with different zones, so compare sets
//! with [`Federation::set_eq`] or inclusion, never with `==` on the zone lists.
//!
//! ## The safe timed predecessor
//!
//! `Pred_t(G, B) = {v | ∃d ≥ 0. v + d ∈ G ∧ ∀d' ∈ [0, d]. v + d' ∉ B}`: the valuations that can
//! delay into the good set `G` without touching the bad set `B` on the way (the endpoint
//! included). It is computed from three facts:
//!
//! 1. it distributes over a union of good sets: `Pred_t(∪ gᵢ, B) = ∪ Pred_t(gᵢ, B)`;
//! 2. for a *convex* good set `g`, it turns a union of bad sets into an intersection:
//!    `Pred_t(g, ∪ bⱼ) = ∩ Pred_t(g, bⱼ)`. (⊇: with delays `d₁` avoiding `b₁` and `d₂` avoiding
//!    `b₂`, `d = min(d₁, d₂)` avoids both, and `v + d ∈ g` because `g` is convex and contains
//!    `v + d₁` and `v + d₂`.)
//! 3. for convex `g` and `b`: `Pred_t(g, b) = (g↓ − b↓) ∪ ((g ∩ b↓) − b)↓`.
//!    If `v` never reaches `b` (`v ∉ b↓`) it only has to reach `g`: the first term. Otherwise the
//!    delays that hit `b` form an interval (convexity), and `v` must reach some `y ∈ g` before
//!    it: `y ∈ g`, `y ∉ b`, `y ∈ b↓`. Conversely, from such a `y` the path `v → y` cannot cross
//!    `b`: a point of `b` before `y` and a point of `b` after `y` would put `y` in `b` by
//!    convexity. This needs `b` convex, which is why fact 2 comes first.
//!
//! The implementation subtracts instead of intersecting: with `Lost_b = g↓ − Pred_t(g, b)
//! = (g↓ ∩ b↓) − ((g ∩ b↓) − b)↓` (the second term of fact 3 lies in `b↓`), fact 2 reads
//! `Pred_t(g, B) = g↓ − ∪ Lost_b`, which keeps federations far smaller than intersecting the
//! unions of fact 3 (ten times faster on random 9-clock federations, see `benches/dbm.rs`).
//! Bad zones disjoint from `g↓` are skipped: every path into `g` stays in `g↓`.
//!
//! With `B = ∅` it is the plain timed predecessor `G↓`.
//!
//! A zone in the overflow state (see [`crate::dbm`]) is kept by every operation, and taints
//! every result computed from it: check [`Federation::overflowed`] before trusting a set.

use crate::bound::ConstantOutOfRange;
use crate::dbm::Dbm;

/// A finite union of zones of one dimension.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Federation {
    dim: usize,
    zones: Vec<Dbm>,
}

impl Federation {
    /// The empty set.
    pub fn empty(dim: usize) -> Federation {
        Federation {
            dim,
            zones: Vec::new(),
        }
    }

    /// All valuations (every clock `≥ 0`).
    pub fn universe(dim: usize) -> Federation {
        Federation::from_dbm(Dbm::universe(dim))
    }

    /// The federation of one zone (empty if the zone is).
    pub fn from_dbm(z: Dbm) -> Federation {
        let dim = z.dim();
        let zones = if z.is_empty() { Vec::new() } else { vec![z] };
        Federation { dim, zones }
    }

    /// Number of clocks including the reference clock.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The zones (non-empty, canonical, possibly overlapping).
    pub fn zones(&self) -> &[Dbm] {
        &self.zones
    }

    /// Number of zones.
    pub fn len(&self) -> usize {
        self.zones.len()
    }

    /// True when the set is empty (every stored zone is non-empty).
    pub fn is_empty(&self) -> bool {
        self.zones.is_empty()
    }

    /// True when some zone is overflowed ([`Dbm::overflowed`]): the set is unknown. Every
    /// operation keeps such a zone, and every zone computed from one is overflowed too.
    pub fn overflowed(&self) -> bool {
        self.zones.iter().any(Dbm::overflowed)
    }

    /// Adds a zone, skipping it when an existing zone contains it and dropping the existing
    /// zones it contains.
    pub fn add(&mut self, z: Dbm) {
        assert_eq!(z.dim(), self.dim, "dimension mismatch");
        if z.is_empty() || self.zones.iter().any(|y| z.is_subset_of(y)) {
            return;
        }
        self.zones.retain(|y| !y.is_subset_of(&z));
        self.zones.push(z);
    }

    /// Union in place.
    pub fn union_with(&mut self, other: &Federation) {
        for z in &other.zones {
            self.add(z.clone());
        }
    }

    /// Intersection with one zone.
    pub fn intersect_dbm(&self, z: &Dbm) -> Federation {
        let mut out = Federation::empty(self.dim);
        for y in &self.zones {
            let mut w = y.clone();
            if w.intersect(z) {
                out.add(w);
            }
        }
        out
    }

    /// Intersection.
    pub fn intersect(&self, other: &Federation) -> Federation {
        let mut out = Federation::empty(self.dim);
        for z in &other.zones {
            out.union_with(&self.intersect_dbm(z));
        }
        out
    }

    /// Difference with one zone.
    pub fn subtract_dbm(&self, z: &Dbm) -> Federation {
        let mut out = Federation::empty(self.dim);
        for y in &self.zones {
            for piece in y.subtract(z) {
                out.add(piece);
            }
        }
        out
    }

    /// Difference.
    pub fn subtract(&self, other: &Federation) -> Federation {
        let mut out = self.clone();
        for z in &other.zones {
            if out.is_empty() {
                break;
            }
            out = out.subtract_dbm(z);
        }
        out
    }

    /// Set inclusion `self ⊆ other`, exact (by emptiness of the difference).
    pub fn is_subset_of(&self, other: &Federation) -> bool {
        self.zones.iter().all(|z| {
            // Cheap sufficient test first: one zone of `other` covers `z`.
            other.zones.iter().any(|y| z.is_subset_of(y))
                || Federation::from_dbm(z.clone()).subtract(other).is_empty()
        })
    }

    /// Zone inclusion `z ⊆ self`, exact: one zone covers `z`, or subtracting the zones that
    /// meet it leaves nothing.
    pub fn contains_dbm(&self, z: &Dbm) -> bool {
        if z.is_empty() || self.zones.iter().any(|y| z.is_subset_of(y)) {
            return true;
        }
        let mut rest = vec![z.clone()];
        for y in &self.zones {
            if !y.intersects(z) {
                continue;
            }
            rest = rest.iter().flat_map(|p| p.subtract(y)).collect();
            if rest.is_empty() {
                return true;
            }
        }
        false
    }

    /// Set equality by double inclusion.
    pub fn set_eq(&self, other: &Federation) -> bool {
        self.is_subset_of(other) && other.is_subset_of(self)
    }

    /// True when the point `nums / den` is in some zone (see [`Dbm::contains_scaled`]).
    pub fn contains_scaled(&self, nums: &[i64], den: i64) -> bool {
        self.zones.iter().any(|z| z.contains_scaled(nums, den))
    }

    /// Drops every zone included in the union of the others (exact, by subtraction).
    pub fn reduce(&mut self) {
        let mut i = 0;
        while i < self.zones.len() {
            let mut others = Federation::empty(self.dim);
            others.zones = self
                .zones
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != i)
                .map(|(_, z)| z.clone())
                .collect();
            if Federation::from_dbm(self.zones[i].clone()).is_subset_of(&others) {
                self.zones.remove(i);
            } else {
                i += 1;
            }
        }
    }

    /// Replaces two zones by their convex hull whenever the hull adds no valuation (their union
    /// is convex), until no pair merges; the set is unchanged and the zones fewer.
    pub fn merge(&mut self) {
        let mut merged = true;
        while merged {
            merged = false;
            'pairs: for i in 0..self.zones.len() {
                for j in i + 1..self.zones.len() {
                    let h = self.zones[i].hull(&self.zones[j]);
                    let rest: Vec<Dbm> = h
                        .subtract(&self.zones[i])
                        .into_iter()
                        .flat_map(|p| p.subtract(&self.zones[j]))
                        .collect();
                    if rest.is_empty() {
                        self.zones.swap_remove(j);
                        self.zones.swap_remove(i);
                        self.add(h);
                        merged = true;
                        break 'pairs;
                    }
                }
            }
        }
    }

    fn map_zones(&self, mut f: impl FnMut(&mut Dbm)) -> Federation {
        let mut out = Federation::empty(self.dim);
        for z in &self.zones {
            let mut w = z.clone();
            f(&mut w);
            out.add(w);
        }
        out
    }

    /// Delay of every zone.
    pub fn up(&self) -> Federation {
        self.map_zones(Dbm::up)
    }

    /// Past of every zone (the plain timed predecessor).
    pub fn down(&self) -> Federation {
        self.map_zones(Dbm::down)
    }

    /// Frees clock `x` in every zone.
    pub fn free(&self, x: usize) -> Federation {
        self.map_zones(|z| z.free(x))
    }

    /// The valuations from which the clock assignments `updates` (applied in order, `x := c`)
    /// lead into `self`: for each assignment from last to first, keep `x = c` and free `x`.
    pub fn pre_assign(&self, updates: &[(usize, i64)]) -> Result<Federation, ConstantOutOfRange> {
        let mut out = self.clone();
        for &(x, c) in updates.iter().rev() {
            let mut point = Dbm::universe(self.dim);
            point.assign(x, c)?;
            out = out.intersect_dbm(&point).free(x);
        }
        Ok(out)
    }

    /// Discrete predecessor over an edge with guard zone `guard` and clock assignments `updates`:
    /// `{v ∈ guard | v[updates] ∈ self}`. Intersect with the source invariant separately.
    pub fn pre_edge(
        &self,
        guard: &Dbm,
        updates: &[(usize, i64)],
    ) -> Result<Federation, ConstantOutOfRange> {
        Ok(self.pre_assign(updates)?.intersect_dbm(guard))
    }

    /// The safe timed predecessor `Pred_t(good, bad)` (see the module documentation).
    pub fn pred_t(good: &Federation, bad: &Federation) -> Federation {
        assert_eq!(good.dim, bad.dim, "dimension mismatch");
        let mut out = Federation::empty(good.dim);
        for g in &good.zones {
            let mut g_down = g.clone();
            g_down.down();
            // Pred_t(g, B) = g↓ − ∪_b Lost_b, where Lost_b = g↓ − Pred_t(g, b)
            // = (g↓ ∩ b↓) − ((g ∩ b↓) − b)↓: the points whose every way into g meets b.
            let mut acc = Federation::from_dbm(g_down.clone());
            for b in &bad.zones {
                if acc.is_empty() {
                    break;
                }
                let mut b_down = b.clone();
                b_down.down();
                let mut lost = g_down.clone();
                if !lost.intersect(&b_down) {
                    continue;
                }
                let mut lost = Federation::from_dbm(lost);
                let mut g_in_b_down = g.clone();
                if g_in_b_down.intersect(&b_down) {
                    lost = lost.subtract(&Federation::from_dbm(g_in_b_down).subtract_dbm(b).down());
                }
                acc = acc.subtract(&lost);
            }
            out.union_with(&acc);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bound::Bound;

    fn interval(lo: i64, hi: i64) -> Dbm {
        let mut z = Dbm::universe(2);
        z.constrain(1, 0, Bound::le(hi).unwrap());
        z.constrain(0, 1, Bound::le(-lo).unwrap());
        z
    }

    #[test]
    fn merge_joins_adjacent_intervals_only() {
        let mut f = Federation::from_dbm(interval(0, 1));
        f.add(interval(1, 2));
        f.add(interval(4, 5));
        f.merge();
        assert_eq!(f.len(), 2);
        assert!(f.set_eq(&{
            let mut g = Federation::from_dbm(interval(0, 2));
            g.add(interval(4, 5));
            g
        }));
    }
}
