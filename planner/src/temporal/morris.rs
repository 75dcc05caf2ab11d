//! Morris's O(n³) DC-checking algorithm (Morris 2014, "Dynamic controllability and
//! dispatchability relationships"), on the instantaneous-reaction labelled distance graph.
//!
//! A *negative node* has an incoming negative ordinary or upper-case edge. From each
//! negative node `X`, a Dijkstra walks backwards along *extension paths*: starting with a
//! negative edge into `X`, continuing through non-negative ordinary edges and usable
//! lower-case edges while the distance stays negative. Reaching another negative node first
//! processes it recursively (so its own negative edges have been bypassed by non-negative
//! ones); reaching a node already on the recursion stack closes a semi-reducible negative
//! cycle. Reaching a node `U` at distance `d ≥ 0` adds the bypass edge `U --d--> X`.
//! Only non-negative edges are ever added, so the negative nodes never change.
//!
//! A lower-case edge is unusable on a path that starts with the upper-case edge of the same
//! link. So that a shorter path starting with that upper-case edge cannot hide a longer,
//! unrestricted one, every node carries two labels: the best path starting with an
//! upper-case edge (kept only while strictly shorter) and the best other path.
//!
//! The recursion is an explicit stack of frames, so deep networks cannot overflow the
//! call stack.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use super::add;
use super::graph::{EdgeId, Kind, Net, Why};
use super::TemporalError;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Status {
    Unstarted,
    Started,
    Finished,
}

/// A node, and whether its path begins (at the source's end) with an upper-case edge.
type State = (u32, bool);

/// Best known extension path of a state towards the frame's source.
#[derive(Clone, Copy)]
struct Label {
    dist: i64,
    /// First edge of the path (leaving the node).
    next: EdgeId,
}

struct Frame {
    source: u32,
    labels: HashMap<State, Label>,
    heap: BinaryHeap<Reverse<(i64, u32, bool)>>,
    /// The negative node whose recursive processing this frame waits for.
    pending: Option<State>,
}

/// Which edges start the extension paths of a frame.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Start {
    /// Negative ordinary and upper-case edges (the DC check).
    All,
    /// Negative ordinary edges only.
    Ordinary,
    /// Upper-case edges only.
    Upper,
}

fn frame(net: &Net, source: u32, start: Start) -> Frame {
    let mut f = Frame {
        source,
        labels: HashMap::new(),
        heap: BinaryHeap::new(),
        pending: None,
    };
    for &e in &net.inc[source as usize] {
        let edge = &net.edges[e as usize];
        let upper = match edge.kind {
            Kind::Ordinary if edge.w < 0 && start != Start::Upper => false,
            Kind::Upper(_) if start != Start::Ordinary => true,
            _ => continue,
        };
        offer(&mut f, (edge.from, upper), edge.w, e);
    }
    f
}

/// Whether a label of `state` at `dist` is dominated (an unrestricted path is as short).
fn dominated(f: &Frame, (v, upper): State, dist: i64) -> bool {
    upper && f.labels.get(&(v, false)).is_some_and(|l| l.dist <= dist)
}

fn offer(f: &mut Frame, state: State, dist: i64, next: EdgeId) {
    if dominated(f, state, dist) {
        return;
    }
    if f.labels.get(&state).is_none_or(|l| dist < l.dist) {
        f.labels.insert(state, Label { dist, next });
        f.heap.push(Reverse((dist, state.0, state.1)));
    }
}

/// Relaxes the in-edges of `u` (at negative distance `d`) usable by an extension path.
fn relax(net: &Net, f: &mut Frame, (u, upper_start): State, d: i64) -> Result<(), TemporalError> {
    for &e in &net.inc[u as usize] {
        let edge = &net.edges[e as usize];
        match edge.kind {
            Kind::Ordinary if edge.w >= 0 => {}
            // The lower-case edge of the link whose upper-case edge starts the path is
            // unusable: that would be the same contingent duration both at its minimum and
            // at its maximum.
            Kind::Lower(_) if !(edge.from == f.source && upper_start) => {}
            _ => continue,
        }
        offer(f, (edge.from, upper_start), add(d, edge.w)?, e);
    }
    Ok(())
}

/// Pops the next settled state of a frame, skipping stale and dominated heap entries.
fn pop(f: &mut Frame) -> Option<(State, i64)> {
    while let Some(Reverse((d, u, upper))) = f.heap.pop() {
        if f.labels[&(u, upper)].dist == d && !dominated(f, (u, upper), d) {
            return Some(((u, upper), d));
        }
    }
    None
}

/// The edges of a state's extension path in frame `f`, up to the frame's source.
fn path(net: &Net, f: &Frame, (from, upper): State) -> Vec<EdgeId> {
    let mut edges = Vec::new();
    let mut v = from;
    loop {
        let e = f.labels[&(v, upper)].next;
        edges.push(e);
        v = net.edges[e as usize].to;
        if v == f.source {
            return edges;
        }
    }
}

fn negative_nodes(net: &Net) -> Vec<bool> {
    (0..net.len())
        .map(|v| {
            net.inc[v].iter().any(|&e| {
                let edge = &net.edges[e as usize];
                matches!(edge.kind, Kind::Upper(_)) || (edge.kind == Kind::Ordinary && edge.w < 0)
            })
        })
        .collect()
}

/// Runs the check, adding bypass edges to `net`. Returns `None` when DC, otherwise a
/// semi-reducible negative cycle (edge ids of `net`, in order).
pub(crate) fn morris(net: &mut Net) -> Result<Option<Vec<EdgeId>>, TemporalError> {
    if let Err(cycle) = net.lo_potential()? {
        return Ok(Some(cycle));
    }
    let negative = negative_nodes(net);
    let mut status = vec![Status::Unstarted; net.len()];
    for root in 0..net.len() as u32 {
        if !negative[root as usize] || status[root as usize] != Status::Unstarted {
            continue;
        }
        status[root as usize] = Status::Started;
        let mut stack = vec![frame(net, root, Start::All)];
        while let Some(top) = stack.last_mut() {
            if let Some(state) = top.pending.take() {
                let d = top.labels[&state].dist;
                relax(net, top, state, d)?;
                continue;
            }
            let Some((state, d)) = pop(top) else {
                status[top.source as usize] = Status::Finished;
                stack.pop();
                continue;
            };
            let u = state.0;
            if d >= 0 {
                if u != top.source {
                    // A path starting with an upper-case edge and of length d ≥ 0 is a wait
                    // that expires before the contingent point can occur: ordinary.
                    let why = Why::Derived(path(net, top, state).into_boxed_slice());
                    let source = top.source;
                    net.add_ordinary(u, source, d, why);
                }
                continue;
            }
            if !negative[u as usize] {
                relax(net, top, state, d)?;
                continue;
            }
            match status[u as usize] {
                Status::Finished => relax(net, top, state, d)?,
                Status::Unstarted => {
                    top.pending = Some(state);
                    status[u as usize] = Status::Started;
                    let child = frame(net, u, Start::All);
                    stack.push(child);
                }
                Status::Started => return Ok(Some(recursion_cycle(net, &stack, state))),
            }
        }
    }
    Ok(None)
}

/// The cycle closed when the top frame reaches `u`, the source of a frame on the stack:
/// `u` to the top source, then down the stack through each frame's pending node.
fn recursion_cycle(net: &Net, stack: &[Frame], state: State) -> Vec<EdgeId> {
    let j = stack
        .iter()
        .position(|f| f.source == state.0)
        .expect("started node has a frame");
    let mut cycle = path(net, stack.last().expect("non-empty stack"), state);
    for i in (j..stack.len() - 1).rev() {
        let below = &stack[i];
        let entry = below.pending.expect("frame below waits for its child");
        cycle.extend(path(net, below, entry));
    }
    cycle
}

/// After a successful check, adds every extension path as an explicit constraint: ordinary
/// edges for paths starting with an ordinary edge, waits (or ordinary edges, when the wait
/// expires before the contingent point can occur) for paths starting with an upper-case
/// edge. The result is the dispatchable form read by the dispatcher.
pub(crate) fn materialize(net: &mut Net) -> Result<(), TemporalError> {
    let negative = negative_nodes(net);
    for source in 0..net.len() as u32 {
        if !negative[source as usize] {
            continue;
        }
        for start in [Start::Ordinary, Start::Upper] {
            let mut f = frame(net, source, start);
            while let Some((state, d)) = pop(&mut f) {
                let (u, upper) = state;
                if u == source {
                    continue;
                }
                let why = Why::Derived(path(net, &f, state).into_boxed_slice());
                if upper {
                    let link = net
                        .links
                        .iter()
                        .position(|l| l.a == source)
                        .expect("upper-case edge enters an activation point")
                        as u32;
                    if -d <= net.links[link as usize].x {
                        net.add_ordinary(u, source, d, why);
                    } else if net.link_of[u as usize].is_none() {
                        // Only controllable points wait; nature does not.
                        net.add_wait(u, link, d, why);
                    }
                } else {
                    net.add_ordinary(u, source, d, why);
                }
                if d < 0 {
                    relax(net, &mut f, state, d)?;
                }
            }
        }
    }
    Ok(())
}
