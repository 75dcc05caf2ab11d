//! The compiled network and its discrete semantics.

use super::eval::{CExpr, EvalError, EvalErrorKind, Site};
use super::LocationKind;
use smallvec::SmallVec;
use std::fmt;

macro_rules! id_type {
    ($(#[$m:meta])* $name:ident) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
        pub struct $name(pub u32);
        impl $name {
            /// The id as a vector index.
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}

id_type!(
    /// A process (instantiated template) of the network.
    ProcessId
);
id_type!(
    /// A location, local to its process.
    LocationId
);
id_type!(
    /// An edge, local to its process (after `select` expansion).
    EdgeId
);
id_type!(
    /// An integer variable slot (array elements occupy consecutive slots).
    VarId
);
id_type!(
    /// A clock; `ClockId(0)` is the reference clock that is always 0 (DBM convention).
    ClockId
);
id_type!(
    /// A channel (array elements occupy consecutive ids).
    ChannelId
);

impl ClockId {
    /// The reference clock `x_0 = 0`.
    pub const ZERO: ClockId = ClockId(0);
}

/// A clock constraint `x_i - x_j < bound` (`strict`) or `x_i - x_j <= bound`, with
/// [`ClockId::ZERO`] standing for the constant 0: `x > 3` is `x_0 - x < -3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ClockConstraint {
    pub i: ClockId,
    pub j: ClockId,
    pub bound: i64,
    pub strict: bool,
}

/// A clock constraint whose bound is an integer expression, evaluated in a discrete state.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ClockAtom {
    pub i: ClockId,
    pub j: ClockId,
    pub bound: CExpr,
    pub strict: bool,
}

/// A guard or invariant as a conjunction: integer conditions and clock constraints.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct CompiledConstraint {
    /// All must be non-zero.
    pub ints: Vec<CExpr>,
    pub clocks: Vec<ClockAtom>,
}

impl CompiledConstraint {
    /// Whether the integer part holds.
    pub fn ints_hold(&self, vars: &[i32], locs: &[LocationId]) -> Result<bool, EvalErrorKind> {
        for c in &self.ints {
            if c.eval(vars, locs)? == 0 {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Appends the clock constraints, bounds evaluated in the given discrete state.
    pub fn clock_constraints(
        &self,
        vars: &[i32],
        locs: &[LocationId],
        out: &mut Vec<ClockConstraint>,
    ) -> Result<(), EvalErrorKind> {
        for a in &self.clocks {
            out.push(ClockConstraint {
                i: a.i,
                j: a.j,
                bound: a.bound.eval(vars, locs)?,
                strict: a.strict,
            });
        }
        Ok(())
    }

    /// True when there is nothing to check.
    pub fn is_trivial(&self) -> bool {
        self.ints.is_empty() && self.clocks.is_empty()
    }
}

/// Direction of a synchronisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SyncDir {
    Send,
    Receive,
}

/// Binary (handshake) or broadcast channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ChannelKind {
    Binary,
    Broadcast,
}

/// A channel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    pub name: String,
    pub kind: ChannelKind,
    /// Time may not pass while a synchronisation on it is enabled.
    pub urgent: bool,
}

/// The synchronisation of an edge. The channel is `base + flat(index)`; `index` is empty for a
/// scalar channel and is evaluated in the source state for channel arrays.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sync {
    pub base: ChannelId,
    pub dims: Vec<u32>,
    pub index: Vec<CExpr>,
    pub dir: SyncDir,
    pub(crate) array_name: String,
}

impl Sync {
    /// The channel synchronised on, in the given state.
    pub fn channel(&self, vars: &[i32], locs: &[LocationId]) -> Result<ChannelId, EvalErrorKind> {
        let mut flat: u32 = 0;
        for (d, e) in self.dims.iter().zip(&self.index) {
            let i = e.eval(vars, locs)?;
            if i < 0 || i >= i64::from(*d) {
                return Err(EvalErrorKind::IndexOutOfBounds {
                    array: self.array_name.clone(),
                    index: i,
                    size: *d,
                });
            }
            flat = flat * d + i as u32;
        }
        Ok(ChannelId(self.base.0 + flat))
    }
}

/// One update of an edge.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Update {
    /// `slot := value`; `slot` is a variable or an element of a variable array.
    Int { target: CExpr, value: CExpr },
    /// `clock := value` (reset when the value is 0).
    Clock { clock: ClockId, value: CExpr },
    /// An update evaluated for its side effects on integer variables: a function call, or an
    /// assignment with assignments or calls inside (`list[len++] = e`).
    Effect(CExpr),
}

/// A clock assignment produced by firing a transition: `clock := value`, applied in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ClockAssign {
    pub clock: ClockId,
    pub value: i64,
}

/// A compiled edge.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    pub source: LocationId,
    pub target: LocationId,
    pub controllable: bool,
    pub guard: CompiledConstraint,
    pub sync: Option<Sync>,
    pub updates: Vec<Update>,
    /// `select` values this copy of the edge was expanded with, for display.
    pub select: Vec<(String, i64)>,
}

/// A compiled location.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub name: String,
    pub kind: LocationKind,
    pub invariant: CompiledConstraint,
}

/// A process: an instantiated template.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Process {
    pub name: String,
    pub template: String,
    pub locations: Vec<Location>,
    pub initial: LocationId,
    pub edges: Vec<Edge>,
    /// Outgoing edges per location.
    pub outgoing: Vec<Vec<EdgeId>>,
}

/// An integer variable slot.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Variable {
    /// Qualified name: `x`, `a[2]`, `P1.x` for process-local variables.
    pub name: String,
    pub lo: i64,
    pub hi: i64,
    pub initial: i32,
}

/// Locations of all processes and values of all integer variables.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DiscreteState {
    pub locs: Box<[LocationId]>,
    pub vars: Box<[i32]>,
}

/// A discrete move of the network: one edge, a binary synchronisation (sender first), or a
/// broadcast (sender first, then receivers in process order).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Transition {
    pub parts: SmallVec<[(ProcessId, EdgeId); 2]>,
}

/// Semantic errors found while compiling a [`super::System`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    #[error("{context}: undeclared name `{name}`")]
    Undeclared { context: String, name: String },
    #[error("{context}: {message}")]
    Invalid { context: String, message: String },
    #[error("{0}")]
    Eval(#[from] EvalError),
}

/// Maximal constants compared with each clock, for extrapolation. `lower[x]` is the largest `c`
/// in a lower bound `x > c` / `x >= c`, `upper[x]` the largest in an upper bound `x < c` /
/// `x <= c`; a diagonal `x - y ≺ c` contributes `|c|` to both bounds of both clocks. `None`
/// means the clock is never compared in that direction (−∞ in LU extrapolation). Bounds that
/// depend on variables are over-approximated from the variables' declared ranges.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct ClockBounds {
    pub lower: Vec<Option<i64>>,
    pub upper: Vec<Option<i64>>,
    /// Whether any diagonal constraint `x - y ≺ c` (both clocks non-zero) occurs; max-bounds
    /// and LU extrapolation are not exact for those.
    pub has_diagonals: bool,
}

impl ClockBounds {
    pub(crate) fn new(clocks: usize) -> ClockBounds {
        ClockBounds {
            lower: vec![None; clocks],
            upper: vec![None; clocks],
            has_diagonals: false,
        }
    }

    fn raise(slot: &mut Option<i64>, v: i64) {
        *slot = Some(slot.map_or(v, |s| s.max(v)));
    }

    /// Takes the clock atom `a` into account; variables range over `ranges`.
    pub fn add_atom(&mut self, a: &ClockAtom, ranges: &[(i64, i64)]) {
        let (lo, hi) = a
            .bound
            .interval(ranges)
            .unwrap_or((i64::from(i32::MIN), i64::from(i32::MAX)));
        match (a.i, a.j) {
            (ClockId::ZERO, ClockId::ZERO) => {}
            (x, ClockId::ZERO) => Self::raise(&mut self.upper[x.index()], hi),
            (ClockId::ZERO, y) => Self::raise(&mut self.lower[y.index()], lo.saturating_neg()),
            (x, y) => {
                self.has_diagonals = true;
                let m = lo.saturating_abs().max(hi.saturating_abs());
                for c in [x, y] {
                    Self::raise(&mut self.lower[c.index()], m);
                    Self::raise(&mut self.upper[c.index()], m);
                }
            }
        }
    }

    /// Takes an assignment `x := value` into account (the assigned constant bounds both ways).
    pub fn add_assignment(&mut self, clock: ClockId, value: &CExpr, ranges: &[(i64, i64)]) {
        let hi = value.interval(ranges).map_or(i64::from(i32::MAX), |r| r.1);
        Self::raise(&mut self.lower[clock.index()], hi);
        Self::raise(&mut self.upper[clock.index()], hi);
    }

    /// Classic maximal bounds `M(x) = max(L(x), U(x))`.
    pub fn max(&self) -> Vec<Option<i64>> {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| match (l, u) {
                (None, None) => None,
                _ => Some(l.unwrap_or(i64::MIN).max(u.unwrap_or(i64::MIN))),
            })
            .collect()
    }
}

/// A compiled network of timed automata.
///
/// The evaluation API (all by typed ids, states as [`DiscreteState`]):
/// - [`Network::initial_state`], [`Network::transitions`] (discretely enabled moves, committed
///   rule and synchronisation applied; clock guards not checked),
/// - [`Network::guard_clocks`] (clock part of a move's guard), [`Network::fire`] (integer
///   updates and new locations, returning clock assignments in order),
/// - [`Network::invariant_holds`] / [`Network::invariant_clocks`] for a discrete state,
/// - [`Network::can_delay`] (urgent / committed locations, enabled urgent synchronisations),
/// - [`Network::clock_bounds`] for extrapolation, [`Network::is_controllable`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Network {
    /// Clock names; index 0 is the reference clock `0`.
    pub clocks: Vec<String>,
    pub vars: Vec<Variable>,
    pub channels: Vec<Channel>,
    pub processes: Vec<Process>,
    pub(crate) bounds: ClockBounds,
    pub(crate) ranges: Vec<(i64, i64)>,
    /// Names visible at the global scope, for queries: (name, entity).
    pub(crate) globals: Vec<(String, super::compile::Entity)>,
    /// Names local to each process, for queries.
    pub(crate) locals: Vec<Vec<(String, super::compile::Entity)>>,
}

impl Network {
    pub(crate) fn empty() -> Network {
        Network {
            clocks: Vec::new(),
            vars: Vec::new(),
            channels: Vec::new(),
            processes: Vec::new(),
            bounds: ClockBounds::default(),
            ranges: Vec::new(),
            globals: Vec::new(),
            locals: Vec::new(),
        }
    }

    /// Number of clocks including the reference clock (the DBM dimension).
    pub fn dim(&self) -> usize {
        self.clocks.len()
    }

    /// Declared ranges of the integer slots.
    pub fn var_ranges(&self) -> &[(i64, i64)] {
        &self.ranges
    }

    /// Maximal clock constants of guards, invariants and clock assignments.
    pub fn clock_bounds(&self) -> &ClockBounds {
        &self.bounds
    }

    /// The process with this id.
    pub fn process(&self, p: ProcessId) -> &Process {
        &self.processes[p.index()]
    }

    /// An edge.
    pub fn edge(&self, p: ProcessId, e: EdgeId) -> &Edge {
        &self.processes[p.index()].edges[e.index()]
    }

    /// The process named `name`.
    pub fn process_by_name(&self, name: &str) -> Option<ProcessId> {
        self.processes
            .iter()
            .position(|p| p.name == name)
            .map(|i| ProcessId(i as u32))
    }

    /// Edges of process `process` from location `source` to `target` (by names).
    pub fn find_edges(
        &self,
        process: &str,
        source: &str,
        target: &str,
    ) -> Vec<(ProcessId, EdgeId)> {
        let Some(p) = self.process_by_name(process) else {
            return Vec::new();
        };
        let pr = self.process(p);
        pr.edges
            .iter()
            .enumerate()
            .filter(|(_, e)| {
                pr.locations[e.source.index()].name == source
                    && pr.locations[e.target.index()].name == target
            })
            .map(|(k, _)| (p, EdgeId(k as u32)))
            .collect()
    }

    /// Where an edge is, for error messages.
    pub fn edge_site(&self, p: ProcessId, e: EdgeId) -> Site {
        let pr = self.process(p);
        let ed = &pr.edges[e.index()];
        Site::Edge {
            process: pr.name.clone(),
            source: pr.locations[ed.source.index()].name.clone(),
            target: pr.locations[ed.target.index()].name.clone(),
        }
    }

    fn at_edge<T>(
        &self,
        p: ProcessId,
        e: EdgeId,
        r: Result<T, EvalErrorKind>,
    ) -> Result<T, EvalError> {
        r.map_err(|kind| EvalError {
            kind,
            site: self.edge_site(p, e),
        })
    }

    /// The initial discrete state (initial locations, declared initial values).
    pub fn initial_state(&self) -> DiscreteState {
        DiscreteState {
            locs: self.processes.iter().map(|p| p.initial).collect(),
            vars: self.vars.iter().map(|v| v.initial).collect(),
        }
    }

    /// Whether a move involves only controllable edges (a synchronisation is controllable only
    /// if every participating edge is).
    pub fn is_controllable(&self, t: &Transition) -> bool {
        t.parts.iter().all(|&(p, e)| self.edge(p, e).controllable)
    }

    fn committed_somewhere(&self, s: &DiscreteState) -> bool {
        self.processes
            .iter()
            .zip(s.locs.iter())
            .any(|(p, l)| p.locations[l.index()].kind == LocationKind::Committed)
    }

    fn is_committed(&self, s: &DiscreteState, p: ProcessId) -> bool {
        self.process(p).locations[s.locs[p.index()].index()].kind == LocationKind::Committed
    }

    /// Appends to `out` the moves enabled in `s` as far as the discrete part decides: integer
    /// guards hold and synchronisations match; when a process is in a committed location only
    /// moves involving a committed process. Clock guards, target invariants and the validity of
    /// updates are left to the caller ([`Network::guard_clocks`], [`Network::fire`]).
    pub fn transitions(
        &self,
        s: &DiscreteState,
        out: &mut Vec<Transition>,
    ) -> Result<(), EvalError> {
        let start = out.len();
        let vars = &s.vars[..];
        let locs = &s.locs[..];
        // Enabled (integer guard) synchronising edges, in process order:
        // (process index, edge, channel, direction).
        let mut syncs: SmallVec<[(usize, EdgeId, ChannelId, SyncDir); 8]> = SmallVec::new();
        for (pi, pr) in self.processes.iter().enumerate() {
            let p = ProcessId(pi as u32);
            for &e in &pr.outgoing[locs[pi].index()] {
                let ed = &pr.edges[e.index()];
                if !self.at_edge(p, e, ed.guard.ints_hold(vars, locs))? {
                    continue;
                }
                match &ed.sync {
                    None => out.push(Transition {
                        parts: SmallVec::from_slice(&[(p, e)]),
                    }),
                    Some(sy) => {
                        let c = self.at_edge(p, e, sy.channel(vars, locs))?;
                        syncs.push((pi, e, c, sy.dir));
                    }
                }
            }
        }
        let receivers = |c: ChannelId, not: usize| {
            syncs
                .iter()
                .filter(move |&&(qi, _, d, dir)| qi != not && d == c && dir == SyncDir::Receive)
                .map(|&(qi, f, ..)| (ProcessId(qi as u32), f))
        };
        for &(pi, e, c, dir) in &syncs {
            if dir != SyncDir::Send {
                continue;
            }
            let sender = (ProcessId(pi as u32), e);
            match self.channels[c.index()].kind {
                ChannelKind::Binary => {
                    for r in receivers(c, pi) {
                        out.push(Transition {
                            parts: SmallVec::from_slice(&[sender, r]),
                        });
                    }
                }
                ChannelKind::Broadcast => {
                    // Every process with an enabled receiving edge takes part; with several,
                    // each choice is a separate move.
                    let mut combos: Vec<SmallVec<[(ProcessId, EdgeId); 2]>> =
                        vec![SmallVec::from_slice(&[sender])];
                    let all: SmallVec<[(ProcessId, EdgeId); 8]> = receivers(c, pi).collect();
                    for group in all.chunk_by(|a, b| a.0 == b.0) {
                        let mut next = Vec::with_capacity(combos.len() * group.len());
                        for combo in &combos {
                            for &r in group {
                                let mut c2 = combo.clone();
                                c2.push(r);
                                next.push(c2);
                            }
                        }
                        combos = next;
                    }
                    out.extend(combos.into_iter().map(|parts| Transition { parts }));
                }
            }
        }
        if self.committed_somewhere(s) {
            let mut k = start;
            while k < out.len() {
                if out[k].parts.iter().any(|&(p, _)| self.is_committed(s, p)) {
                    k += 1;
                } else {
                    out.swap_remove(k);
                }
            }
            // Keep a deterministic order after swap_remove.
            out[start..].sort_by(|a, b| a.parts.cmp(&b.parts));
        }
        Ok(())
    }

    /// Appends the clock constraints of the guards of `t` (evaluated in `s`).
    pub fn guard_clocks(
        &self,
        s: &DiscreteState,
        t: &Transition,
        out: &mut Vec<ClockConstraint>,
    ) -> Result<(), EvalError> {
        for &(p, e) in &t.parts {
            let r = self
                .edge(p, e)
                .guard
                .clock_constraints(&s.vars, &s.locs, out);
            self.at_edge(p, e, r)?;
        }
        Ok(())
    }

    /// Fires `t` from `s`: moves the locations and applies the updates in order (sender first),
    /// each checked against the declared ranges. Returns the successor and the clock
    /// assignments to apply, in order. The target invariant is not checked here.
    pub fn fire(
        &self,
        s: &DiscreteState,
        t: &Transition,
    ) -> Result<(DiscreteState, SmallVec<[ClockAssign; 4]>), EvalError> {
        let mut next = s.clone();
        let mut clocks = SmallVec::new();
        for &(p, e) in &t.parts {
            let ed = self.edge(p, e);
            next.locs[p.index()] = ed.target;
            for u in &ed.updates {
                let r = self.apply_update(u, &mut next, &mut clocks);
                self.at_edge(p, e, r)?;
            }
        }
        Ok((next, clocks))
    }

    fn apply_update(
        &self,
        u: &Update,
        s: &mut DiscreteState,
        clocks: &mut SmallVec<[ClockAssign; 4]>,
    ) -> Result<(), EvalErrorKind> {
        match u {
            Update::Int { target, value } => {
                let v = value.eval(&s.vars, &s.locs)?;
                let slot = match target {
                    CExpr::Var(v) => *v,
                    CExpr::Elem {
                        base,
                        dims,
                        idx,
                        name,
                    } => {
                        let mut flat: u32 = 0;
                        for (d, e) in dims.iter().zip(idx.iter()) {
                            let i = e.eval(&s.vars, &s.locs)?;
                            if i < 0 || i >= i64::from(*d) {
                                return Err(EvalErrorKind::IndexOutOfBounds {
                                    array: name.to_string(),
                                    index: i,
                                    size: *d,
                                });
                            }
                            flat = flat * d + i as u32;
                        }
                        VarId(base.0 + flat)
                    }
                    _ => unreachable!("compile only produces variable lvalues"),
                };
                let var = &self.vars[slot.index()];
                if v < var.lo || v > var.hi {
                    return Err(EvalErrorKind::OutOfRange {
                        var: var.name.clone(),
                        value: v,
                        lo: var.lo,
                        hi: var.hi,
                    });
                }
                s.vars[slot.index()] = v as i32;
            }
            Update::Effect(e) => {
                e.exec(&mut s.vars, &self.vars, &s.locs)?;
            }
            Update::Clock { clock, value } => {
                let v = value.eval(&s.vars, &s.locs)?;
                if v < 0 {
                    return Err(EvalErrorKind::NegativeClock {
                        clock: self.clocks[clock.index()].clone(),
                        value: v,
                    });
                }
                clocks.push(ClockAssign {
                    clock: *clock,
                    value: v,
                });
            }
        }
        Ok(())
    }

    fn at_loc<T>(
        &self,
        p: usize,
        l: LocationId,
        r: Result<T, EvalErrorKind>,
    ) -> Result<T, EvalError> {
        r.map_err(|kind| EvalError {
            kind,
            site: Site::Invariant {
                process: self.processes[p].name.clone(),
                location: self.processes[p].locations[l.index()].name.clone(),
            },
        })
    }

    /// Whether the integer part of every current location's invariant holds.
    pub fn invariant_holds(&self, s: &DiscreteState) -> Result<bool, EvalError> {
        for (p, pr) in self.processes.iter().enumerate() {
            let l = s.locs[p];
            if !self.at_loc(
                p,
                l,
                pr.locations[l.index()]
                    .invariant
                    .ints_hold(&s.vars, &s.locs),
            )? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Appends the clock constraints of the current locations' invariants.
    pub fn invariant_clocks(
        &self,
        s: &DiscreteState,
        out: &mut Vec<ClockConstraint>,
    ) -> Result<(), EvalError> {
        for (p, pr) in self.processes.iter().enumerate() {
            let l = s.locs[p];
            let r = pr.locations[l.index()]
                .invariant
                .clock_constraints(&s.vars, &s.locs, out);
            self.at_loc(p, l, r)?;
        }
        Ok(())
    }

    /// Whether time may pass in `s`: no process in an urgent or committed location, and no
    /// synchronisation on an urgent channel enabled (urgent edges carry no clock guards, so this
    /// is decided by `enabled`, the result of [`Network::transitions`] for `s`).
    pub fn can_delay(&self, s: &DiscreteState, enabled: &[Transition]) -> bool {
        let urgent_loc = self
            .processes
            .iter()
            .zip(s.locs.iter())
            .any(|(p, l)| p.locations[l.index()].kind != LocationKind::Normal);
        if urgent_loc {
            return false;
        }
        !enabled.iter().any(|t| {
            let (p, e) = t.parts[0];
            self.edge(p, e).sync.as_ref().is_some_and(|sy| {
                sy.channel(&s.vars, &s.locs)
                    .is_ok_and(|c| self.channels[c.index()].urgent)
            })
        })
    }

    /// Human-readable form of a move: `P1.req -> P1.wait, P2.a -> P2.b`.
    pub fn describe(&self, t: &Transition) -> String {
        let parts: Vec<String> = t
            .parts
            .iter()
            .map(|&(p, e)| {
                let pr = self.process(p);
                let ed = &pr.edges[e.index()];
                let mut s = format!(
                    "{}.{} -> {}.{}",
                    pr.name,
                    pr.locations[ed.source.index()].name,
                    pr.name,
                    pr.locations[ed.target.index()].name
                );
                if !ed.select.is_empty() {
                    let sel: Vec<String> =
                        ed.select.iter().map(|(n, v)| format!("{n}={v}")).collect();
                    s.push_str(&format!(" [{}]", sel.join(", ")));
                }
                s
            })
            .collect();
        parts.join(", ")
    }

    /// Human-readable discrete state: `(P1.A, P2.req) id=1`.
    pub fn describe_state(&self, s: &DiscreteState) -> String {
        let locs: Vec<String> = self
            .processes
            .iter()
            .zip(s.locs.iter())
            .map(|(p, l)| format!("{}.{}", p.name, p.locations[l.index()].name))
            .collect();
        let vars: Vec<String> = self
            .vars
            .iter()
            .zip(s.vars.iter())
            .map(|(v, x)| format!("{}={x}", v.name))
            .collect();
        if vars.is_empty() {
            format!("({})", locs.join(", "))
        } else {
            format!("({}) {}", locs.join(", "), vars.join(" "))
        }
    }
}

impl fmt::Display for ClockConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let op = if self.strict { "<" } else { "<=" };
        write!(f, "x{} - x{} {op} {}", self.i.0, self.j.0, self.bound)
    }
}
