//! The temporal analysis behind the encoding's reductions: the distance graph of a
//! [`GameNet`], its all-pairs shortest paths, and the redundant constraints.
//!
//! The distance graph has an edge `u → v` of weight `w` for every bound `v − u ≤ w`: both
//! bounds of every requirement (*monitored*), both bounds of every contingent link read as a
//! requirement `[l, u]`, and `p → origin` of weight 0 for every point (nothing happens before
//! time 0). Every complete run of a winning strategy satisfies all of them, hence every
//! shortest-path distance.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{EncodeError, GameNet};

/// A bound `b − a ≤ w` on two points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct UpperBound {
    pub a: usize,
    pub b: usize,
    pub w: i64,
}

/// All-pairs shortest paths: `get(u, v)` is the tightest upper bound on `v − u`.
pub(super) struct Distances {
    n: usize,
    d: Vec<Option<i64>>,
}

impl Distances {
    /// Upper bound on `v − u` (`None`: unbounded).
    pub fn get(&self, u: usize, v: usize) -> Option<i64> {
        self.d[u * self.n + v]
    }

    /// Least value of `v − u` (`None`: unbounded below).
    pub fn lower(&self, u: usize, v: usize) -> Option<i64> {
        self.get(v, u).map(|x| -x)
    }

    /// `v` strictly after `u` in every consistent schedule.
    pub fn strictly_before(&self, u: usize, v: usize) -> bool {
        self.get(v, u).is_some_and(|x| x < 0)
    }

    /// `v − u` is the same in every consistent schedule: that value.
    pub fn rigid(&self, u: usize, v: usize) -> Option<i64> {
        let hi = self.get(u, v)?;
        (self.lower(u, v) == Some(hi)).then_some(hi)
    }
}

fn add(x: i64, y: i64) -> Result<i64, EncodeError> {
    x.checked_add(y).ok_or(EncodeError::Overflow(x))
}

/// The requirement bounds (monitored, in a fixed order) and the other edges of the distance
/// graph (contingent links, nothing before the origin).
pub(super) fn bounds(g: &GameNet) -> (Vec<UpperBound>, Vec<UpperBound>) {
    let mut monitored = Vec::new();
    for r in &g.reqs {
        if let Some(u) = r.hi {
            monitored.push(UpperBound {
                a: r.from,
                b: r.to,
                w: u,
            });
        }
        if let Some(l) = r.lo {
            monitored.push(UpperBound {
                a: r.to,
                b: r.from,
                w: l.checked_neg().unwrap_or(i64::MAX),
            });
        }
    }
    let mut fixed = Vec::new();
    for c in &g.ctgs {
        fixed.push(UpperBound {
            a: c.activation,
            b: c.contingent,
            w: c.hi,
        });
        fixed.push(UpperBound {
            a: c.contingent,
            b: c.activation,
            w: -c.lo,
        });
    }
    if let Some(o) = g.origin {
        for p in (0..g.names.len()).filter(|&p| p != o) {
            fixed.push(UpperBound { a: p, b: o, w: 0 });
        }
    }
    (monitored, fixed)
}

/// Floyd–Warshall over `edges`; `None` when the network is inconsistent (a negative cycle).
pub(super) fn distances(
    n: usize,
    edges: impl Iterator<Item = UpperBound>,
) -> Result<Option<Distances>, EncodeError> {
    let mut d = vec![None; n * n];
    for i in 0..n {
        d[i * n + i] = Some(0);
    }
    for e in edges {
        let slot = &mut d[e.a * n + e.b];
        if slot.is_none_or(|x| e.w < x) {
            *slot = Some(e.w);
        }
    }
    for k in 0..n {
        for i in 0..n {
            let Some(ik) = d[i * n + k] else { continue };
            for j in 0..n {
                let Some(kj) = d[k * n + j] else { continue };
                let via = add(ik, kj)?;
                let slot = &mut d[i * n + j];
                if slot.is_none_or(|x| via < x) {
                    *slot = Some(via);
                }
            }
        }
    }
    if (0..n).any(|i| d[i * n + i].is_some_and(|x| x < 0)) {
        return Ok(None);
    }
    Ok(Some(Distances { n, d }))
}

/// Which monitored bounds are implied by the others (and the fixed edges): removed one at a
/// time, each checked against the graph without it and without those removed before, so the
/// kept ones imply all the removed ones together. `dist` (of the whole graph) gives the
/// potentials that make Dijkstra exact on every subgraph.
pub(super) fn redundant(
    n: usize,
    monitored: &[UpperBound],
    fixed: &[UpperBound],
    dist: &Distances,
) -> Result<Vec<bool>, EncodeError> {
    // h(v) = min(0, min_u d(u, v)): a feasible potential of every subgraph.
    let h: Vec<i64> = (0..n)
        .map(|v| {
            (0..n)
                .filter_map(|u| dist.get(u, v))
                .min()
                .unwrap_or(0)
                .min(0)
        })
        .collect();
    // Adjacency with reduced weights; edge ids `< monitored.len()` are monitored.
    let mut adj: Vec<Vec<(usize, usize, i64)>> = vec![Vec::new(); n];
    for (id, e) in monitored.iter().chain(fixed).enumerate() {
        let reduced = add(add(e.w, h[e.a])?, -h[e.b])?;
        debug_assert!(reduced >= 0);
        adj[e.a].push((e.b, id, reduced));
    }
    let mut removed = vec![false; monitored.len()];
    let mut best: Vec<Option<i64>> = vec![None; n];
    let mut heap = BinaryHeap::new();
    for (i, e) in monitored.iter().enumerate() {
        if e.a == e.b {
            removed[i] = e.w >= 0;
            continue;
        }
        // Removals keep every distance (each removed bound is implied by the rest), so a
        // strictly shorter path than the bound exists in the current graph and does not use
        // the bound's own edge: redundant without a search. Only tight bounds need one.
        if dist.get(e.a, e.b).is_some_and(|x| x < e.w) {
            removed[i] = true;
            continue;
        }
        // Shortest reduced path a → b avoiding edge i and the removed ones.
        best.iter_mut().for_each(|x| *x = None);
        heap.clear();
        best[e.a] = Some(0);
        heap.push(Reverse((0i64, e.a)));
        let target = add(add(e.w, h[e.a])?, -h[e.b])?;
        let mut implied = false;
        while let Some(Reverse((du, u))) = heap.pop() {
            if best[u] != Some(du) {
                continue;
            }
            if du > target {
                break;
            }
            if u == e.b {
                implied = true;
                break;
            }
            for &(v, id, w) in &adj[u] {
                if id == i || (id < monitored.len() && removed[id]) {
                    continue;
                }
                let dv = add(du, w)?;
                if best[v].is_none_or(|x| dv < x) {
                    best[v] = Some(dv);
                    heap.push(Reverse((dv, v)));
                }
            }
        }
        removed[i] = implied;
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ub(a: usize, b: usize, w: i64) -> UpperBound {
        UpperBound { a, b, w }
    }

    #[test]
    fn shortest_paths_and_order() {
        // 0 → 1 within [2, 5], 1 → 2 within [1, 3].
        let e = [ub(0, 1, 5), ub(1, 0, -2), ub(1, 2, 3), ub(2, 1, -1)];
        let d = distances(3, e.into_iter()).unwrap().unwrap();
        assert_eq!(d.get(0, 2), Some(8));
        assert_eq!(d.lower(0, 2), Some(3));
        assert!(d.strictly_before(0, 2) && !d.strictly_before(2, 0));
        assert_eq!(d.rigid(0, 2), None);
        let inconsistent = [ub(0, 1, 1), ub(1, 0, -2)];
        assert!(distances(2, inconsistent.into_iter()).unwrap().is_none());
    }

    #[test]
    fn redundancy_keeps_enough_to_imply_the_rest() {
        // Two equal parallel bounds: exactly one is dropped. A bound implied by a chain is
        // dropped; the chain's bounds are kept.
        let m = [ub(0, 1, 4), ub(0, 1, 4), ub(0, 2, 10), ub(1, 2, 3)];
        let d = distances(3, m.iter().copied()).unwrap().unwrap();
        let r = redundant(3, &m, &[], &d).unwrap();
        assert_eq!(r, vec![true, false, true, false]);
        // Cross-check: the kept bounds have the same distances as all of them.
        let kept: Vec<_> = m
            .iter()
            .zip(&r)
            .filter(|(_, &r)| !r)
            .map(|(e, _)| *e)
            .collect();
        let dk = distances(3, kept.into_iter()).unwrap().unwrap();
        for u in 0..3 {
            for v in 0..3 {
                assert_eq!(d.get(u, v), dk.get(u, v));
            }
        }
    }
}
