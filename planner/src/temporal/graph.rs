//! The labelled distance graph both DC checkers work on, built from an [`Stnu`] by the
//! ε-reaction reduction (see [`super::Semantics`]).

use std::collections::HashMap;

use super::{add, LinkRef, Semantics, Stnu, TemporalError, TimePointId};

pub(crate) type EdgeId = u32;

/// What an edge says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `to − from ≤ w`.
    Ordinary,
    /// Lower-case edge `A --c:x--> C` of link `l`.
    Lower(u32),
    /// Upper-case edge `C --C:−y--> A` of link `l`.
    Upper(u32),
    /// Wait `V --C:−w--> A`: `V ≥ A + w` unless `C` has been observed (link `l`).
    Wait(u32),
}

/// Where an edge comes from.
#[derive(Clone, Debug)]
pub(crate) enum Why {
    /// An original link; the weight in the input's units.
    Original(LinkRef, i64),
    /// The rigid tie between a shared activation point and its copy.
    Split,
    /// The sum of a path of edges.
    Derived(Box<[EdgeId]>),
    /// Derived by RUL⁻, which keeps no path bookkeeping.
    Rul,
}

#[derive(Clone, Debug)]
pub(crate) struct Edge {
    pub from: u32,
    pub to: u32,
    pub w: i64,
    pub kind: Kind,
    pub why: Why,
}

/// A contingent link `(a, [x, y], c)` of the reduced graph, in ticks, `0 ≤ x < y` (`x = 0`
/// only with instantaneous reaction: see `Semantics` on lower bounds 0).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CLink {
    pub a: u32,
    pub c: u32,
    pub x: i64,
    pub y: i64,
}

/// The reduced labelled distance graph.
#[derive(Clone, Debug)]
pub(crate) struct Net {
    /// The original time point of every node (copies of activation points map to the original).
    pub origin_of: Vec<TimePointId>,
    pub links: Vec<CLink>,
    /// The link ending at a node (contingent nodes only).
    pub link_of: Vec<Option<u32>>,
    /// Observation delay of each node in ticks (0 for controllable nodes).
    pub delay: Vec<i64>,
    pub ticks_per_unit: i64,
    pub edges: Vec<Edge>,
    /// Live in-edges of every node.
    pub inc: Vec<Vec<EdgeId>>,
    /// Position of every edge in its head's `inc` list (while live).
    slot: Vec<u32>,
    /// The live ordinary edge of each ordered pair.
    pub ord: HashMap<(u32, u32), EdgeId>,
}

fn scale(w: i64, k: i64) -> Result<i64, TemporalError> {
    w.checked_mul(k).ok_or(TemporalError::Overflow(w, k))
}

impl Net {
    /// Builds the reduced graph: weights in ticks, contingent points shifted by their
    /// observation delay, shared activation points split, `l = u` links made requirements.
    pub fn build(stnu: &Stnu, semantics: Semantics) -> Result<Net, TemporalError> {
        let n = stnu.len();
        // Observation delay in ticks: a contingent point is observed one tick after its
        // activation's observation delay; a point of an `l = u` link is predicted as soon as
        // its activation is observed, so it inherits that delay.
        let mut link_of: Vec<Option<usize>> = vec![None; n];
        for (i, l) in stnu.contingents().iter().enumerate() {
            link_of[l.contingent.index()] = Some(i);
        }
        let mut delay = vec![0i64; n];
        let mut depth_max = 0;
        for (x, delay_x) in delay.iter_mut().enumerate() {
            let mut d = 0;
            let mut z = x;
            let mut steps = 0;
            while let Some(i) = link_of[z] {
                let l = stnu.contingents()[i];
                d += i64::from(l.lower < l.upper);
                z = l.activation.index();
                steps += 1;
                if steps > n {
                    return Err(TemporalError::ContingentCycle(
                        stnu.name(TimePointId(x as u32)).to_string(),
                    ));
                }
            }
            if semantics == Semantics::Standard {
                *delay_x = d;
                depth_max = depth_max.max(d);
            }
        }
        let k = 2 * depth_max + 1;
        let mut net = Net {
            origin_of: stnu.time_points().collect(),
            links: Vec::new(),
            link_of: vec![None; n],
            delay,
            ticks_per_unit: k,
            edges: Vec::new(),
            inc: vec![Vec::new(); n],
            slot: Vec::new(),
            ord: HashMap::new(),
        };
        for (i, r) in stnu.requirements().iter().enumerate() {
            let why = |w| Why::Original(LinkRef::Requirement(i), w);
            if let Some(u) = r.upper {
                net.add_scaled(r.from.0, r.to.0, u, why(u))?;
            }
            if let Some(l) = r.lower {
                let w = l.checked_neg().ok_or(TemporalError::Overflow(l, -1))?;
                net.add_scaled(r.to.0, r.from.0, w, why(w))?;
            }
        }
        let mut activation_used = vec![false; n];
        for (i, l) in stnu.contingents().iter().enumerate() {
            let why = |w| Why::Original(LinkRef::Contingent(i), w);
            if l.lower == l.upper {
                net.add_scaled(l.activation.0, l.contingent.0, l.upper, why(l.upper))?;
                net.add_scaled(l.contingent.0, l.activation.0, -l.lower, why(-l.lower))?;
                continue;
            }
            let mut a = l.activation.0;
            if activation_used[a as usize] {
                let copy = net.add_node(l.activation);
                net.add_scaled(a, copy, 0, Why::Split)?;
                net.add_scaled(copy, a, 0, Why::Split)?;
                a = copy;
            }
            activation_used[l.activation.index()] = true;
            let c = l.contingent.0;
            let shift = net.delay[c as usize] - net.delay[a as usize];
            let x = add(scale(l.lower, k)?, shift)?;
            let y = add(scale(l.upper, k)?, shift)?;
            let id = net.links.len() as u32;
            net.links.push(CLink { a, c, x, y });
            net.link_of[c as usize] = Some(id);
            net.push_edge(Edge {
                from: a,
                to: c,
                w: x,
                kind: Kind::Lower(id),
                why: why(l.lower),
            });
            net.push_edge(Edge {
                from: c,
                to: a,
                w: -y,
                kind: Kind::Upper(id),
                why: why(-l.upper),
            });
        }
        Ok(net)
    }

    /// A controllable copy of `original`, executed when `original` is observed.
    fn add_node(&mut self, original: TimePointId) -> u32 {
        self.origin_of.push(original);
        self.link_of.push(None);
        self.delay.push(self.delay[original.index()]);
        self.inc.push(Vec::new());
        (self.origin_of.len() - 1) as u32
    }

    pub fn len(&self) -> usize {
        self.origin_of.len()
    }

    /// Adds an original edge of `w` units, converted to ticks.
    fn add_scaled(&mut self, from: u32, to: u32, w: i64, why: Why) -> Result<(), TemporalError> {
        let shift = self.delay[to as usize] - self.delay[from as usize];
        let w = add(scale(w, self.ticks_per_unit)?, shift)?;
        self.add_ordinary(from, to, w, why);
        Ok(())
    }

    fn push_edge(&mut self, e: Edge) -> EdgeId {
        let id = self.edges.len() as EdgeId;
        self.slot.push(self.inc[e.to as usize].len() as u32);
        self.inc[e.to as usize].push(id);
        self.edges.push(e);
        id
    }

    /// Adds `from --w--> to` unless an edge at least as tight exists; returns whether it
    /// was added. A replaced edge stays in `edges` (derivations may cite it) but leaves the
    /// adjacency.
    pub fn add_ordinary(&mut self, from: u32, to: u32, w: i64, why: Why) -> bool {
        if from == to && w >= 0 {
            return false; // says nothing
        }
        match self.ord.get(&(from, to)) {
            Some(&old) if self.edges[old as usize].w <= w => false,
            Some(&old) => {
                let id = self.edges.len() as EdgeId;
                self.edges.push(Edge {
                    from,
                    to,
                    w,
                    kind: Kind::Ordinary,
                    why,
                });
                let slot = self.slot[old as usize];
                self.slot.push(slot);
                self.inc[to as usize][slot as usize] = id;
                self.ord.insert((from, to), id);
                true
            }
            None => {
                let id = self.push_edge(Edge {
                    from,
                    to,
                    w,
                    kind: Kind::Ordinary,
                    why,
                });
                self.ord.insert((from, to), id);
                true
            }
        }
    }

    /// Adds a wait edge (several may share a pair; only dispatch reads them).
    pub fn add_wait(&mut self, from: u32, link: u32, w: i64, why: Why) {
        let to = self.links[link as usize].a;
        self.push_edge(Edge {
            from,
            to,
            w,
            kind: Kind::Wait(link),
            why,
        });
    }

    /// Bellman–Ford (queue-based) on the LO-graph: ordinary edges and lower-case edges with
    /// their lower bound. Returns a potential `p` with `p(to) ≤ p(from) + w` on every LO edge,
    /// or a negative cycle.
    pub fn lo_potential(&self) -> Result<Result<Vec<i64>, Vec<EdgeId>>, TemporalError> {
        let n = self.len();
        let mut out: Vec<Vec<EdgeId>> = vec![Vec::new(); n];
        for v in 0..n {
            for &e in &self.inc[v] {
                let edge = &self.edges[e as usize];
                if matches!(edge.kind, Kind::Ordinary | Kind::Lower(_)) {
                    out[edge.from as usize].push(e);
                }
            }
        }
        let mut p = vec![0i64; n];
        let mut pred: Vec<Option<EdgeId>> = vec![None; n];
        let mut in_queue = vec![true; n];
        let mut queue: std::collections::VecDeque<u32> = (0..n as u32).collect();
        let mut relaxations = 0usize;
        let limit = n.saturating_mul(out.iter().map(Vec::len).sum::<usize>() + 1) + 1;
        while let Some(u) = queue.pop_front() {
            in_queue[u as usize] = false;
            for &e in &out[u as usize] {
                let edge = &self.edges[e as usize];
                let cand = add(p[u as usize], edge.w)?;
                let v = edge.to as usize;
                if cand < p[v] {
                    p[v] = cand;
                    pred[v] = Some(e);
                    relaxations += 1;
                    if relaxations.is_multiple_of(n.max(1)) || relaxations > limit {
                        if let Some(cycle) = self.pred_cycle(&pred) {
                            return Ok(Err(cycle));
                        }
                    }
                    if !in_queue[v] {
                        in_queue[v] = true;
                        queue.push_back(v as u32);
                    }
                }
            }
        }
        Ok(Ok(p))
    }

    /// A cycle in the predecessor graph of a shortest-path computation, if any (such a
    /// cycle is always negative).
    fn pred_cycle(&self, pred: &[Option<EdgeId>]) -> Option<Vec<EdgeId>> {
        let n = pred.len();
        let mut mark = vec![u32::MAX; n];
        for start in 0..n {
            let mut v = start;
            while mark[v] == u32::MAX {
                mark[v] = start as u32;
                match pred[v] {
                    Some(e) => v = self.edges[e as usize].from as usize,
                    None => break,
                }
            }
            if mark[v] == start as u32 && pred[v].is_some() {
                // v is on a cycle: walk it once.
                let mut cycle = Vec::new();
                let mut z = v;
                loop {
                    let e = pred[z].expect("cycle edge");
                    cycle.push(e);
                    z = self.edges[e as usize].from as usize;
                    if z == v {
                        break;
                    }
                }
                cycle.reverse();
                return Some(cycle);
            }
        }
        None
    }
}
