//! Simple temporal network with incremental consistency and an undo trail.
//!
//! The network keeps a *potential* `π`, a solution of all its constraints
//! (`π(Y) − π(X) ≤ w` for every edge `X --w--> Y`). Adding an edge that `π` violates repairs
//! it with the Cotton–Maler incremental algorithm: a Dijkstra over reduced costs from the new
//! edge's head; reaching the new edge's tail closes a negative cycle, reported at once.
//! Every change (edges, potential values) goes on a trail so that [`Stn::pop`] restores the
//! network of the matching [`Stn::push`] exactly.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{add, TemporalError, TimePointId};

/// One edge `from --weight--> to`, i.e. `to − from ≤ weight`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Edge {
    from: u32,
    to: u32,
    weight: i64,
}

/// A negative cycle: the explanation of an inconsistency.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NegativeCycle {
    /// The cycle's edges in order, each as `(from, to, weight)`; the last edge ends where
    /// the first starts.
    pub edges: Vec<(TimePointId, TimePointId, i64)>,
}

impl NegativeCycle {
    /// Sum of the cycle's weights (negative).
    pub fn value(&self) -> i64 {
        self.edges.iter().map(|e| e.2).sum()
    }
}

enum Undo {
    Potential(u32, i64),
    Edge,
}

/// Incremental simple temporal network (see the module documentation).
#[derive(Default)]
pub struct Stn {
    names: Vec<String>,
    edges: Vec<Edge>,
    out: Vec<Vec<u32>>,
    potential: Vec<i64>,
    trail: Vec<Undo>,
    levels: Vec<usize>,
}

impl Stn {
    /// An empty network.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a time point, unconstrained.
    pub fn add_time_point(&mut self, name: impl Into<String>) -> TimePointId {
        let id = TimePointId(self.names.len() as u32);
        self.names.push(name.into());
        self.out.push(Vec::new());
        self.potential.push(0);
        id
    }

    /// Number of time points.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the network has no time points.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The name given to a time point.
    pub fn name(&self, x: TimePointId) -> &str {
        &self.names[x.index()]
    }

    /// A solution of all constraints added so far.
    pub fn solution(&self) -> Vec<i64> {
        self.potential.clone()
    }

    fn check_id(&self, x: TimePointId) -> Result<(), TemporalError> {
        if x.index() < self.names.len() {
            Ok(())
        } else {
            Err(TemporalError::UnknownTimePoint(x))
        }
    }

    /// Opens a backtracking level.
    pub fn push(&mut self) {
        self.levels.push(self.trail.len());
    }

    /// Undoes everything since the matching [`Stn::push`]; returns false when no level is open.
    pub fn pop(&mut self) -> bool {
        let Some(mark) = self.levels.pop() else {
            return false;
        };
        while self.trail.len() > mark {
            match self.trail.pop().expect("trail longer than mark") {
                Undo::Potential(x, old) => self.potential[x as usize] = old,
                Undo::Edge => {
                    let e = self.edges.pop().expect("edge on trail");
                    self.out[e.from as usize].pop();
                }
            }
        }
        true
    }

    /// Number of open backtracking levels.
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// Adds `y − x ≤ w`. On inconsistency the edge is *not* added (the network is left as
    /// it was) and the negative cycle it would close is returned.
    pub fn add_constraint(
        &mut self,
        x: TimePointId,
        y: TimePointId,
        w: i64,
    ) -> Result<Result<(), NegativeCycle>, TemporalError> {
        self.check_id(x)?;
        self.check_id(y)?;
        let (u, v) = (x.0, y.0);
        let bound = add(self.potential[u as usize], w)?;
        if self.potential[v as usize] <= bound {
            self.push_edge(u, v, w);
            return Ok(Ok(()));
        }
        if u == v {
            return Ok(Err(NegativeCycle {
                edges: vec![(x, y, w)],
            }));
        }
        // Cotton–Maler repair: gamma[z] < 0 is the pending decrease of π(z).
        let n = self.names.len();
        let mut gamma = vec![0i64; n];
        let mut pred: Vec<Option<u32>> = vec![None; n];
        let mut done = vec![false; n];
        let mut heap = BinaryHeap::new();
        gamma[v as usize] = bound - self.potential[v as usize];
        heap.push(Reverse((gamma[v as usize], v)));
        let mut changes: Vec<(u32, i64)> = Vec::new();
        while let Some(Reverse((g, s))) = heap.pop() {
            if done[s as usize] || g != gamma[s as usize] {
                continue;
            }
            done[s as usize] = true;
            let new_s = add(self.potential[s as usize], g)?;
            changes.push((s, new_s));
            for &ei in &self.out[s as usize] {
                let e = self.edges[ei as usize];
                let t = e.to as usize;
                let cand = add(add(new_s, e.weight)?, -self.potential[t])?;
                if cand < gamma[t] {
                    if e.to == u {
                        // The decrease reaches the new edge's tail: negative cycle.
                        let mut path = vec![(TimePointId(s), TimePointId(e.to), e.weight)];
                        let mut z = s;
                        while let Some(pe) = pred[z as usize] {
                            let pe = self.edges[pe as usize];
                            path.push((TimePointId(pe.from), TimePointId(pe.to), pe.weight));
                            z = pe.from;
                        }
                        path.push((x, y, w));
                        path.reverse();
                        return Ok(Err(NegativeCycle { edges: path }));
                    }
                    gamma[t] = cand;
                    pred[t] = Some(ei);
                    heap.push(Reverse((cand, e.to)));
                }
            }
        }
        for (s, value) in changes {
            let old = std::mem::replace(&mut self.potential[s as usize], value);
            self.trail.push(Undo::Potential(s, old));
        }
        self.push_edge(u, v, w);
        Ok(Ok(()))
    }

    fn push_edge(&mut self, u: u32, v: u32, w: i64) {
        self.out[u as usize].push(self.edges.len() as u32);
        self.edges.push(Edge {
            from: u,
            to: v,
            weight: w,
        });
        self.trail.push(Undo::Edge);
    }

    /// The edges as adjacency lists, forward or backward, keeping the tightest of parallel
    /// edges (the trail keeps every edge ever added, many of them implied).
    fn adjacency(&self, backward: bool) -> Vec<Vec<(u32, i64)>> {
        let mut adj: Vec<Vec<(u32, i64)>> = vec![Vec::new(); self.names.len()];
        for e in &self.edges {
            if backward {
                adj[e.to as usize].push((e.from, e.weight));
            } else {
                adj[e.from as usize].push((e.to, e.weight));
            }
        }
        for list in &mut adj {
            list.sort_unstable();
            list.dedup_by_key(|(to, _)| *to);
        }
        adj
    }

    /// Shortest distances from `source` (forward) or to `source` (backward); `None` is +∞.
    fn distances(
        &self,
        source: TimePointId,
        backward: bool,
    ) -> Result<Vec<Option<i64>>, TemporalError> {
        self.check_id(source)?;
        self.distances_over(&self.adjacency(backward), source, backward, None)
    }

    /// `d(s, t)`, the greatest `t − s`, for each of `sources` (rows) and `targets` (columns);
    /// `None` is +∞. One adjacency serves every source, and each search stops once its
    /// targets are settled: many distances among a few points of a large network.
    pub fn distances_between(
        &self,
        sources: &[TimePointId],
        targets: &[TimePointId],
    ) -> Result<Vec<Vec<Option<i64>>>, TemporalError> {
        let adj = self.adjacency(false);
        let mut mask = vec![false; self.names.len()];
        for &t in targets {
            self.check_id(t)?;
            mask[t.index()] = true;
        }
        let wanted = mask.iter().filter(|&&m| m).count();
        sources
            .iter()
            .map(|&s| {
                self.check_id(s)?;
                let row = self.distances_over(&adj, s, false, Some((&mask, wanted)))?;
                Ok(targets.iter().map(|t| row[t.index()]).collect())
            })
            .collect()
    }

    /// Dijkstra over reduced costs from `source`; with `stop = (mask, k)`, it stops once the
    /// `k` points of `mask` are settled (the other entries are then not final).
    fn distances_over(
        &self,
        adj: &[Vec<(u32, i64)>],
        source: TimePointId,
        backward: bool,
        stop: Option<(&[bool], usize)>,
    ) -> Result<Vec<Option<i64>>, TemporalError> {
        let n = self.names.len();
        let mut left = stop.map(|(_, k)| k);
        // Reduced costs w + π(from) − π(to) ≥ 0 (sign flipped when walking backward).
        let sign = if backward { -1 } else { 1 };
        let pi = |z: u32| sign * self.potential[z as usize];
        let mut reduced: Vec<Option<i64>> = vec![None; n];
        let mut heap = BinaryHeap::new();
        reduced[source.index()] = Some(0);
        heap.push(Reverse((0i64, source.0)));
        while let Some(Reverse((d, s))) = heap.pop() {
            if reduced[s as usize] != Some(d) {
                continue;
            }
            if let (Some((mask, _)), Some(k)) = (stop, left.as_mut()) {
                if mask[s as usize] {
                    *k -= 1;
                    if *k == 0 {
                        break;
                    }
                }
            }
            for &(t, w) in &adj[s as usize] {
                let rc = add(add(w, pi(s))?, -pi(t))?;
                let cand = add(d, rc)?;
                if reduced[t as usize].is_none_or(|old| cand < old) {
                    reduced[t as usize] = Some(cand);
                    heap.push(Reverse((cand, t)));
                }
            }
        }
        let src = pi(source.0);
        reduced
            .into_iter()
            .enumerate()
            .map(|(z, r)| match r {
                None => Ok(None),
                Some(r) => Ok(Some(add(add(r, pi(z as u32))?, -src)?)),
            })
            .collect()
    }

    /// Latest time of every point relative to `origin` (`d(origin, x)`); `None` is +∞.
    pub fn latest(&self, origin: TimePointId) -> Result<Vec<Option<i64>>, TemporalError> {
        self.distances(origin, false)
    }

    /// Earliest time of every point relative to `origin` (`−d(x, origin)`); `None` is −∞.
    pub fn earliest(&self, origin: TimePointId) -> Result<Vec<Option<i64>>, TemporalError> {
        Ok(self
            .distances(origin, true)?
            .into_iter()
            .map(|d| d.map(|d| -d))
            .collect())
    }

    /// The minimal network: `m[x][y]` is the tightest implied bound on `y − x`, `None` = +∞.
    /// Johnson's algorithm, reusing the maintained potential: O(n (m + n log n)).
    pub fn minimal_network(&self) -> Result<Vec<Vec<Option<i64>>>, TemporalError> {
        (0..self.names.len() as u32)
            .map(|x| self.distances(TimePointId(x), false))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detects_cycle_and_undoes() {
        let mut stn = Stn::new();
        let a = stn.add_time_point("a");
        let b = stn.add_time_point("b");
        let c = stn.add_time_point("c");
        stn.push();
        stn.add_constraint(a, b, 5).unwrap().unwrap();
        stn.add_constraint(b, c, -2).unwrap().unwrap();
        stn.push();
        let cyc = stn.add_constraint(c, a, -4).unwrap().unwrap_err();
        assert_eq!(cyc.value(), -1);
        assert_eq!(cyc.edges.first().unwrap().0, cyc.edges.last().unwrap().1);
        stn.add_constraint(c, a, -3).unwrap().unwrap();
        assert_eq!(stn.latest(a).unwrap()[c.index()], Some(3));
        assert_eq!(stn.earliest(a).unwrap()[c.index()], Some(3));
        assert!(stn.pop());
        assert_eq!(stn.earliest(a).unwrap()[c.index()], None);
        assert!(stn.pop());
        assert_eq!(stn.latest(a).unwrap()[b.index()], None);
        assert!(!stn.pop());
    }

    #[test]
    fn distances_between_stop_early_yet_agree_with_full_searches() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let mut stn = Stn::new();
            let n = rng.gen_range(2..12);
            let ps: Vec<TimePointId> = (0..n).map(|i| stn.add_time_point(format!("{i}"))).collect();
            for _ in 0..rng.gen_range(0..3 * n) {
                let (a, b) = (ps[rng.gen_range(0..n)], ps[rng.gen_range(0..n)]);
                // Keep the network consistent: undo an edge that closes a negative cycle.
                stn.push();
                if stn
                    .add_constraint(a, b, rng.gen_range(-5..20))
                    .unwrap()
                    .is_err()
                {
                    stn.pop();
                }
            }
            let some: Vec<TimePointId> = ps.iter().copied().filter(|_| rng.gen_bool(0.5)).collect();
            let rows = stn.distances_between(&some, &some).unwrap();
            for (i, &x) in some.iter().enumerate() {
                let full = stn.latest(x).unwrap();
                for (j, &y) in some.iter().enumerate() {
                    assert_eq!(rows[i][j], full[y.index()]);
                }
            }
        }
    }

    #[test]
    fn overflow_is_an_error() {
        let mut stn = Stn::new();
        let a = stn.add_time_point("a");
        let b = stn.add_time_point("b");
        stn.add_constraint(a, b, i64::MIN).unwrap().unwrap();
        assert!(matches!(
            stn.add_constraint(b, a, i64::MIN),
            Err(TemporalError::Overflow(..))
        ));
    }
}
