//! Printing a [`GameNet`] as `.xta`: the analysis that decides guards, watches, checks and
//! clocks (module docs of [`super`]), then the text.

use std::fmt::Write as _;

use super::analysis::{self, Distances, UpperBound};
use super::statevar::{self, Drive, Entry};
use super::{EncodeError, EncodeOptions, GameNet, Model, ModelSize};

/// A clock as read at some moment: the global clock `t` shifted by a constant (for the origin
/// and the points rigidly tied to it), a lane clock, or a point's own clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Clock {
    T(i64),
    Lane(usize),
    Own(usize),
    /// The exact clock of a point, whichever [`Printer::clock`] chose.
    Of(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    Lt,
    Le,
    Ge,
    Gt,
}

/// A guard conjunct.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Atom {
    /// `ex_p == 1` (`true`) or `ex_p == 0`.
    Ex(usize, bool),
    /// `clock op value`, `value` relative to the clock's point.
    Clk(Clock, Op, i64),
}

/// Who reads the exact clock of a point (time elapsed since its execution).
#[derive(Clone, Copy, Debug)]
enum Reader {
    /// The contingent point whose activation it is (while that point is pending).
    Ctg(usize),
    /// A watch `B − A ≤ w`, `w > 0` (while `B` is pending).
    Watch(usize, i64),
    /// A check at that point's execution.
    Check(usize),
}

/// The one clock of the resource check: time since the last level change.
const LEVEL_CLOCK: &str = "z";

/// Waits per controllable point that get edge copies (`2^MAX_WAITS` copies at most).
const MAX_WAITS: usize = 3;

struct Edge {
    from: String,
    to: String,
    controllable: bool,
    guard: Vec<Atom>,
    sync: Option<String>,
    /// Executes this point (sets `ex_`, resets its clocks), if any.
    executes: Option<usize>,
}

pub(super) struct Printer<'a> {
    g: &'a GameNet,
    /// `(lane, position)` of every non-origin point.
    info: Vec<Option<(usize, usize)>>,
    ctg_of: Vec<Option<usize>>,
    /// Monitored `B − A ≤ w`, `w ≥ 0`, for the Observer.
    watches: Vec<UpperBound>,
    /// Checks at a point's execution: `(B, m)`, `B` executed at least `m > 0` before.
    checks: Vec<Vec<(usize, i64)>>,
    /// Guards implied by the network on controllable points.
    implied: Vec<Vec<Atom>>,
    /// Waits of controllable points: disjunctions of two guards, one edge copy per choice.
    waits: Vec<Vec<[Vec<Atom>; 2]>>,
    /// Least value of the lane clock a controllable point's guard admits (when it has that
    /// guard).
    lane_floor: Vec<Option<i64>>,
    /// Exact clock of each point.
    clock: Vec<Clock>,
    /// Whether the lane clock is reset when the point executes.
    lane_reset: Vec<bool>,
    /// Some constraint can never hold (a point before the origin).
    always_violated: bool,
}

fn fmt_atom(g: &GameNet, clocks: &[Clock], a: Atom) -> Result<String, EncodeError> {
    let a = match a {
        Atom::Clk(Clock::Of(p), op, v) => Atom::Clk(clocks[p], op, v),
        a => a,
    };
    Ok(match a {
        Atom::Ex(p, v) => format!("ex_{} == {}", g.names[p], u8::from(v)),
        Atom::Clk(c, op, v) => {
            let (name, v) = match c {
                Clock::T(off) => (
                    "t".to_string(),
                    v.checked_add(off).ok_or(EncodeError::Overflow(v))?,
                ),
                Clock::Lane(l) => (format!("c_{}", g.lanes[l].name), v),
                Clock::Own(p) | Clock::Of(p) => (format!("x_{}", g.names[p]), v),
            };
            let op = match op {
                Op::Lt => "<",
                Op::Le => "<=",
                Op::Ge => ">=",
                Op::Gt => ">",
            };
            format!("{name} {op} {v}")
        }
    })
}

impl<'a> Printer<'a> {
    pub(super) fn new(g: &'a GameNet, opts: &EncodeOptions) -> Result<Self, EncodeError> {
        let n = g.names.len();
        let mut info = vec![None; n];
        for (l, lane) in g.lanes.iter().enumerate() {
            for (pos, &p) in lane.points.iter().enumerate() {
                info[p] = Some((l, pos));
            }
        }
        let mut ctg_of = vec![None; n];
        for (i, c) in g.ctgs.iter().enumerate() {
            ctg_of[c.contingent] = Some(i);
        }
        let (monitored, fixed) = analysis::bounds(g);
        let dist = if opts.implied_guards || opts.drop_redundant || opts.clock_reduction {
            analysis::distances(n, monitored.iter().chain(&fixed).copied())?
        } else {
            None
        };
        let removed = match &dist {
            Some(d) if opts.drop_redundant => analysis::redundant(n, &monitored, &fixed, d)?,
            _ => vec![false; monitored.len()],
        };
        let mut p = Printer {
            g,
            info,
            ctg_of,
            watches: Vec::new(),
            checks: vec![Vec::new(); n],
            implied: vec![Vec::new(); n],
            waits: vec![Vec::new(); n],
            lane_floor: vec![None; n],
            clock: vec![Clock::T(0); n],
            lane_reset: vec![false; n],
            always_violated: false,
        };
        for (e, _) in monitored.iter().zip(&removed).filter(|(_, r)| !**r) {
            p.monitor(*e);
        }
        if let Some(d) = dist.as_ref().filter(|_| opts.implied_guards) {
            p.imply(d);
        }
        p.choose_clocks(dist.as_ref().filter(|_| opts.clock_reduction));
        Ok(p)
    }

    /// Sorts `B − A ≤ w` into a watch or a check.
    fn monitor(&mut self, UpperBound { a, b, w }: UpperBound) {
        let origin = self.g.origin;
        if Some(b) == origin {
            if w < 0 {
                self.checks[a].push((b, -w));
            }
            // Otherwise `B` (the origin) executes first, so `B − A ≤ 0 ≤ w`.
            return;
        }
        if Some(a) == origin && w < 0 {
            self.always_violated = true;
        } else if w >= 0 {
            self.watches.push(UpperBound { a, b, w });
        } else {
            self.checks[a].push((b, -w));
        }
    }

    fn is_origin(&self, p: usize) -> bool {
        Some(p) == self.g.origin
    }

    fn controllable(&self, p: usize) -> bool {
        self.ctg_of[p].is_none() && !self.is_origin(p)
    }

    /// Guards every controllable point by the distances to the points surely executed before
    /// it: the origin (`t`), its lane predecessor (the lane clock) and, per other lane, the
    /// last point strictly before it (`ex_ == 1`).
    fn imply(&mut self, d: &Distances) {
        let g = self.g;
        // The largest constant each lane clock is compared with anyway: contingent durations
        // in the lane and the StateVar's duration bounds.
        let mut cap = vec![0i64; g.lanes.len()];
        for c in &g.ctgs {
            if let Some((l, _)) = self.info[c.contingent] {
                cap[l] = cap[l].max(c.hi);
            }
        }
        for (l, lane) in g.lanes.iter().enumerate() {
            for &(lo, hi) in lane.statevar.iter().flat_map(|sv| &sv.duration) {
                cap[l] = cap[l].max(lo).max(hi.unwrap_or(0));
            }
        }
        for (l, lane) in g.lanes.iter().enumerate() {
            for (pos, &p) in lane.points.iter().enumerate() {
                if !self.controllable(p) {
                    continue;
                }
                let mut atoms = Vec::new();
                if let Some(o) = g.origin {
                    if let Some(lo) = d.lower(o, p).filter(|&x| x > 0) {
                        atoms.push(Atom::Clk(Clock::T(0), Op::Ge, lo));
                    }
                    if let Some(hi) = d.get(o, p) {
                        atoms.push(Atom::Clk(Clock::T(0), Op::Le, hi));
                    }
                }
                if pos > 0 {
                    let q = lane.points[pos - 1];
                    let lo = d.lower(q, p);
                    // Relative to a point rigid w.r.t. the origin, the `t` window says it all.
                    let rigid = g.origin.is_some_and(|o| d.rigid(o, q).is_some());
                    // A constant above the lane clock's others would make zones distinguish
                    // more of its values: such guards cost more than they prune.
                    let fits = |v: &i64| *v <= cap[l];
                    if !rigid {
                        if let Some(lo) = lo.filter(|&x| x > 0).filter(fits) {
                            atoms.push(Atom::Clk(Clock::Lane(l), Op::Ge, lo));
                            self.lane_floor[p] = Some(lo);
                        }
                        if let Some(hi) = d.get(q, p).filter(fits) {
                            atoms.push(Atom::Clk(Clock::Lane(l), Op::Le, hi));
                        }
                    }
                }
                for (m, other) in g.lanes.iter().enumerate() {
                    if m == l {
                        continue;
                    }
                    if let Some(&a) = other
                        .points
                        .iter()
                        .rev()
                        .find(|&&a| d.strictly_before(a, p))
                    {
                        atoms.push(Atom::Ex(a, true));
                    }
                }
                self.implied[p] = atoms;
                let (always, waits) = self.waits_of(d, p);
                self.implied[p].extend(always);
                self.waits[p] = waits;
            }
        }
    }

    /// The waits of controllable `y`: for a contingent link `(A, [l, u], C)` with
    /// `C − Y ≤ k < u`, executing `Y` while `C` is pending lets nature put `C` at `A + u`, so
    /// every winning run has `C` executed or `x_A ≥ u − k` (and `A` executed) there.
    fn waits_of(&self, d: &Distances, y: usize) -> (Vec<Atom>, Vec<[Vec<Atom>; 2]>) {
        let g = self.g;
        let (mut always, mut waits) = (Vec::new(), Vec::new());
        for c in &g.ctgs {
            let Some(k) = d.get(y, c.contingent) else {
                continue;
            };
            // Vacuous when the network already puts `Y` at least `u − k` after `A`.
            let vacuous = d.lower(c.activation, y).is_some_and(|lo| lo >= c.hi - k);
            if k >= c.hi || c.contingent == y || vacuous {
                continue;
            }
            let covered = self.implied[y].iter().any(|a| match *a {
                Atom::Ex(x, true) => self.at_or_after_in_lane(x, c.contingent),
                _ => false,
            });
            if covered || d.strictly_before(c.contingent, y) {
                continue;
            }
            let mut late = Vec::new();
            if !self.is_origin(c.activation) {
                late.push(Atom::Ex(c.activation, true));
            }
            late.push(Atom::Clk(Clock::Of(c.activation), Op::Ge, c.hi - k));
            if d.strictly_before(y, c.contingent) {
                always.extend(late);
                continue;
            }
            let mut pending = vec![Atom::Ex(c.contingent, false)];
            pending.extend(late);
            waits.push([vec![Atom::Ex(c.contingent, true)], pending]);
        }
        (always, waits)
    }

    /// `x` is `r` or a later point of `r`'s lane (so `ex_x == 1` implies `ex_r == 1`).
    fn at_or_after_in_lane(&self, x: usize, r: usize) -> bool {
        match (self.info[x], self.info[r]) {
            (Some((lx, px)), Some((lr, pr))) => lx == lr && px >= pr,
            _ => false,
        }
    }

    /// `r` executes before `s` in every run of the game, by `s`'s own guard.
    fn structurally_before(&self, r: usize, s: usize) -> bool {
        if self.info[r].is_none() {
            return true; // the origin
        }
        let after_r = |x: usize| self.at_or_after_in_lane(x, r);
        let by_ex = self.implied[s]
            .iter()
            .any(|a| matches!(*a, Atom::Ex(x, true) if after_r(x)));
        let by_activation = self.ctg_of[s].is_some_and(|i| after_r(self.g.ctgs[i].activation));
        let by_check = self.checks[s].iter().any(|&(x, _)| after_r(x));
        by_ex || by_activation || by_check
    }

    /// The clock of every point with readers: `t` for the origin and the points rigidly tied
    /// to it, the lane clock while it is exact for every reader, an own clock otherwise.
    fn choose_clocks(&mut self, d: Option<&Distances>) {
        let g = self.g;
        let n = g.names.len();
        let mut readers: Vec<Vec<Reader>> = vec![Vec::new(); n];
        for c in &g.ctgs {
            readers[c.activation].push(Reader::Ctg(c.contingent));
        }
        for w in &self.watches {
            if w.w > 0 {
                readers[w.a].push(Reader::Watch(w.b, w.w));
            }
        }
        for (p, cs) in self.checks.iter().enumerate() {
            for &(b, _) in cs {
                readers[b].push(Reader::Check(p));
            }
        }
        let pinned = if d.is_some() {
            self.pinned()
        } else {
            vec![None; n]
        };
        for p in 0..n {
            if self.is_origin(p) {
                self.clock[p] = Clock::T(0);
                continue;
            }
            if let Some(off) = pinned[p] {
                self.clock[p] = Clock::T(off);
                continue;
            }
            let Some((l, pos)) = self.info[p] else {
                self.clock[p] = Clock::Own(p);
                continue;
            };
            let next = g.lanes[l].points.get(pos + 1).copied();
            let covered = |r: &Reader| {
                let Some(s) = next else { return true };
                match *r {
                    Reader::Ctg(c) => c == s || self.structurally_before(c, s),
                    Reader::Check(x) => x == s || self.structurally_before(x, s),
                    Reader::Watch(b, w) => {
                        b == s
                            || self.structurally_before(b, s)
                            || (d.is_some() && self.reset_floor(p, s).is_some_and(|m| m > w))
                    }
                }
            };
            // Without the analysis the lane clock serves only the lane successor (the old
            // rule), so that switching the reductions off gives the plain encoding.
            let lane_ok = if d.is_some() {
                readers[p].iter().all(covered)
            } else {
                next.is_none()
                    || readers[p].iter().all(|r| match *r {
                        Reader::Ctg(x) | Reader::Check(x) | Reader::Watch(x, _) => Some(x) == next,
                    })
            };
            self.clock[p] = if lane_ok {
                Clock::Lane(l)
            } else {
                Clock::Own(p)
            };
            if lane_ok && !readers[p].is_empty() {
                self.lane_reset[p] = true;
            }
        }
        // The lane clock is also read by the lane successor (implied guards, the StateVar's
        // duration check, a contingent link from its predecessor) and by the `w == 0`
        // watches; without the analysis it is reset at every execution.
        for lane in &g.lanes {
            for (pos, &p) in lane.points.iter().enumerate() {
                let has_next = pos + 1 < lane.points.len();
                let next_reads = lane.points.get(pos + 1).is_some_and(|&s| {
                    self.implied[s]
                        .iter()
                        .any(|a| matches!(a, Atom::Clk(Clock::Lane(_), _, _)))
                });
                if d.is_none() || next_reads || (has_next && lane.statevar.is_some()) {
                    self.lane_reset[p] = true;
                }
            }
        }
        for w in &self.watches {
            if w.w == 0 {
                if let Clock::Lane(_) = self.late_clock(w.a) {
                    self.lane_reset[w.a] = true;
                }
            }
        }
    }

    /// The time of each point whose own guard fixes it (so that `t` minus that time is its
    /// exact clock in every run): a controllable point whose implied window is one instant,
    /// a contingent point of fixed duration after a pinned activation.
    fn pinned(&self) -> Vec<Option<i64>> {
        let g = self.g;
        let n = g.names.len();
        let mut pinned = vec![None; n];
        let Some(o) = g.origin else { return pinned };
        pinned[o] = Some(0);
        for p in (0..n).filter(|&p| self.controllable(p)) {
            let window = |op| {
                self.implied[p].iter().find_map(|a| match *a {
                    Atom::Clk(Clock::T(0), o, v) if o == op => Some(v),
                    _ => None,
                })
            };
            if let Some(hi) = window(Op::Le) {
                if window(Op::Ge).unwrap_or(0) == hi {
                    pinned[p] = Some(hi);
                }
            }
        }
        // Contingent chains, activations first (at most `n` rounds).
        for _ in 0..n {
            let mut changed = false;
            for c in &g.ctgs {
                if pinned[c.contingent].is_none() && c.lo == c.hi {
                    if let Some(at) = pinned[c.activation] {
                        pinned[c.contingent] = at.checked_add(c.lo);
                        changed |= pinned[c.contingent].is_some();
                    }
                }
            }
            if !changed {
                break;
            }
        }
        pinned
    }

    /// The least lane clock at which the lane successor `s` of `p` can execute, by its guard.
    fn reset_floor(&self, p: usize, s: usize) -> Option<i64> {
        match self.ctg_of[s] {
            Some(i) if self.g.ctgs[i].activation == p => Some(self.g.ctgs[i].lo),
            Some(_) => None,
            None => self.lane_floor[s].filter(|&m| m > 0),
        }
    }

    /// A clock shown to a `w == 0` watch on `A`: `A`'s, if rigid, else any clock reset at or
    /// after `A` (the lane clock): `> 0` exactly when time passed since that reset.
    fn late_clock(&self, a: usize) -> Clock {
        match (self.clock[a], self.info[a]) {
            (Clock::T(off), _) => Clock::T(off),
            (_, Some((l, _))) => Clock::Lane(l),
            (c, None) => c,
        }
    }

    /// The edges of lane `l`, and its committed locations.
    fn lane_edges(&self, l: usize) -> (Vec<Edge>, Vec<String>) {
        let g = self.g;
        let lane = &g.lanes[l];
        let mut edges = Vec::new();
        let mut committed = Vec::new();
        for (pos, &p) in lane.points.iter().enumerate() {
            let from = lane.locations[pos].clone();
            let to = lane.locations[pos + 1].clone();
            // Entering token `k` of the timeline, or its end.
            let sync = lane.statevar.as_ref().map(|sv| {
                let k = pos + 1 - usize::from(lane.locations[0] == "init");
                statevar::channel(&lane.name, sv.tokens.get(k).map(|&v| &sv.values[v][..]))
            });
            let checks = &self.checks[p];
            let Some(i) = self.ctg_of[p] else {
                let mut guard = self.implied[p].clone();
                for &(b, m) in checks {
                    if !self.is_origin(b) {
                        guard.push(Atom::Ex(b, true));
                    }
                    guard.push(Atom::Clk(self.clock[b], Op::Ge, m));
                }
                // One copy per choice in each wait (at most `MAX_WAITS` waits: guards are
                // optional, so dropping the rest is sound).
                let mut variants = vec![guard];
                for w in self.waits[p].iter().take(MAX_WAITS) {
                    variants = variants
                        .into_iter()
                        .flat_map(|v| {
                            w.iter().map(move |alt| {
                                let mut v = v.clone();
                                v.extend(alt.iter().copied());
                                v
                            })
                        })
                        .collect();
                }
                for guard in variants {
                    edges.push(Edge {
                        from: from.clone(),
                        to: to.clone(),
                        controllable: true,
                        guard,
                        sync: sync.as_ref().map(|c| format!("{c}!")),
                        executes: Some(p),
                    });
                }
                continue;
            };
            let c = g.ctgs[i];
            let act = c.activation;
            let clock = self.clock[act];
            let mut nominal = Vec::new();
            if !self.is_origin(act) {
                nominal.push(Atom::Ex(act, true));
            }
            let mut force = nominal.clone();
            force.push(Atom::Clk(clock, Op::Ge, c.hi));
            nominal.push(Atom::Clk(clock, Op::Ge, c.lo));
            nominal.push(Atom::Clk(clock, Op::Le, c.hi));
            // Nature's edges, from the waiting location and from the committed location where
            // the controller makes nature act at its deadline; bad copies for the checks.
            let hold = format!("f{pos}");
            for src in [&from, &hold] {
                let mut push = |guard: Vec<Atom>, sync: Option<String>| {
                    edges.push(Edge {
                        from: src.clone(),
                        to: to.clone(),
                        controllable: false,
                        guard,
                        sync,
                        executes: Some(p),
                    })
                };
                push(nominal.clone(), sync.as_ref().map(|c| format!("{c}!")));
                for &(b, m) in checks {
                    if !self.is_origin(b) {
                        let mut bg = nominal.clone();
                        bg.push(Atom::Ex(b, false));
                        push(bg, Some("viol!".into()));
                    }
                    let mut bg = nominal.clone();
                    bg.push(Atom::Clk(self.clock[b], Op::Lt, m));
                    push(bg, Some("viol!".into()));
                }
            }
            edges.push(Edge {
                from,
                to: hold.clone(),
                controllable: true,
                guard: force,
                sync: None,
                executes: None,
            });
            committed.push(hold);
        }
        (edges, committed)
    }

    fn resolve(&self, a: Atom) -> Atom {
        match a {
            Atom::Clk(Clock::Of(p), op, v) => Atom::Clk(self.clock[p], op, v),
            a => a,
        }
    }

    fn watch_guard(&self, w: &UpperBound) -> Vec<Atom> {
        let mut guard = Vec::new();
        if !self.is_origin(w.a) {
            guard.push(Atom::Ex(w.a, true));
        }
        guard.push(Atom::Ex(w.b, false));
        let clock = if w.w > 0 {
            self.clock[w.a]
        } else {
            self.late_clock(w.a)
        };
        guard.push(Atom::Clk(clock, Op::Gt, w.w));
        guard
    }

    pub(super) fn print(self) -> Result<Model, EncodeError> {
        let g = self.g;
        let n = g.names.len();
        let lanes: Vec<(Vec<Edge>, Vec<String>)> =
            (0..g.lanes.len()).map(|l| self.lane_edges(l)).collect();
        let watch_guards: Vec<Vec<Atom>> =
            self.watches.iter().map(|w| self.watch_guard(w)).collect();
        // What is read decides what is declared and assigned.
        let mut need_ex = vec![false; n];
        let mut own_read = vec![false; n];
        let mut lane_read = vec![false; g.lanes.len()];
        let mut t_read = false;
        let atoms = lanes
            .iter()
            .flat_map(|(es, _)| es.iter().flat_map(|e| e.guard.iter()))
            .chain(watch_guards.iter().flatten());
        for a in atoms {
            match self.resolve(*a) {
                Atom::Ex(p, _) => need_ex[p] = true,
                Atom::Clk(Clock::T(_), _, _) => t_read = true,
                Atom::Clk(Clock::Lane(l), _, _) => lane_read[l] = true,
                Atom::Clk(Clock::Own(p) | Clock::Of(p), _, _) => own_read[p] = true,
            }
        }
        for (l, lane) in g.lanes.iter().enumerate() {
            if lane.statevar.as_ref().is_some_and(|sv| sv.reads_clock()) {
                lane_read[l] = true;
            }
        }
        let mut clocks: Vec<String> = Vec::new();
        if g.origin.is_some() || t_read {
            clocks.push("t".into());
        }
        for (l, lane) in g.lanes.iter().enumerate() {
            if lane_read[l] {
                clocks.push(format!("c_{}", lane.name));
            }
        }
        for p in (0..n).filter(|&p| own_read[p]) {
            clocks.push(format!("x_{}", g.names[p]));
        }
        // Time since the last level change (module docs, *Resources*).
        if !g.levels.is_empty() {
            clocks.push(LEVEL_CLOCK.into());
        }
        let mut changes: Vec<Vec<(usize, i64)>> = vec![Vec::new(); n];
        for e in &g.effects {
            let list = &mut changes[e.point];
            match list.iter_mut().find(|(l, _)| *l == e.level) {
                Some((_, d)) => *d = d.checked_add(e.delta).ok_or(EncodeError::Overflow(*d))?,
                None => list.push((e.level, e.delta)),
            }
        }
        let mut out = String::with_capacity(4096);
        let mut size = ModelSize::default();
        let _ = writeln!(
            out,
            "// keen::encode: flexible plan / STNU as a timed game (scale {} per unit)",
            g.scale
        );
        if !clocks.is_empty() {
            let _ = writeln!(out, "clock {};", clocks.join(", "));
        }
        size.clocks = clocks.len();
        for p in (0..n).filter(|&p| need_ex[p] && !self.is_origin(p)) {
            let _ = writeln!(out, "int[0,1] ex_{};", g.names[p]);
        }
        let has_sv = g.lanes.iter().any(|l| l.statevar.is_some());
        if has_sv {
            let _ = writeln!(out, "int[0,1] bad;");
        }
        for lv in &g.levels {
            let _ = writeln!(
                out,
                "int[{},{}] {} = {};",
                lv.range.0, lv.range.1, lv.var, lv.initial
            );
        }
        let _ = writeln!(out, "chan viol;");
        for lane in &g.lanes {
            if let Some(sv) = &lane.statevar {
                let _ = writeln!(
                    out,
                    "chan {};",
                    statevar::channels(&lane.name, sv).join(", ")
                );
            }
        }
        let mut system = Vec::new();
        for (l, (edges, committed)) in lanes.iter().enumerate() {
            let lane = &g.lanes[l];
            let mut text = Vec::with_capacity(edges.len());
            for e in edges {
                let mut guard: Vec<String> = Vec::new();
                for a in &e.guard {
                    let s = fmt_atom(g, &self.clock, *a)?;
                    if !guard.contains(&s) {
                        guard.push(s);
                    }
                }
                let mut assign = Vec::new();
                if let Some(p) = e.executes {
                    if need_ex[p] {
                        assign.push(format!("ex_{} = 1", g.names[p]));
                    }
                    if lane_read[l] && self.lane_reset[p] {
                        assign.push(format!("c_{} = 0", lane.name));
                    }
                    if own_read[p] {
                        assign.push(format!("x_{} = 0", g.names[p]));
                    }
                    let mut changed = false;
                    for &(lv, d) in changes[p].iter().filter(|(_, d)| *d != 0) {
                        let var = &g.levels[lv].var;
                        let op = if d < 0 { '-' } else { '+' };
                        assign.push(format!("{var} = {var} {op} {}", d.unsigned_abs()));
                        changed = true;
                    }
                    if changed {
                        assign.push(format!("{LEVEL_CLOCK} = 0"));
                    }
                }
                let mut s = String::new();
                if !guard.is_empty() {
                    let _ = write!(s, " guard {};", guard.join(" && "));
                }
                if let Some(c) = &e.sync {
                    let _ = write!(s, " sync {c};");
                }
                if !assign.is_empty() {
                    let _ = write!(s, " assign {};", assign.join(", "));
                }
                let arrow = if e.controllable { "->" } else { "-u->" };
                text.push(format!("{} {arrow} {} {{{s} }}", e.from, e.to));
            }
            let mut locs = lane.locations.clone();
            locs.extend(committed.iter().cloned());
            let commit = if committed.is_empty() {
                String::new()
            } else {
                format!("commit {};\n", committed.join(", "))
            };
            let _ = writeln!(
                out,
                "process L_{}() {{\nstate {};\n{commit}init {};\ntrans\n  {};\n}}",
                lane.name,
                locs.join(", "),
                locs[0],
                text.join(",\n  ")
            );
            size.locations += locs.len();
            size.edges += text.len();
            system.push(format!("L_{}", lane.name));
        }
        for (l, lane) in g.lanes.iter().enumerate() {
            if let Some(sv) = &lane.statevar {
                let entry = if lane.locations[0] == "init" {
                    Entry::Init
                } else if sv.carried {
                    Entry::Carried
                } else {
                    Entry::First
                };
                let drive = Drive::Plan {
                    lane: &lane.name,
                    entry,
                };
                let a = statevar::automaton(sv, &format!("c_{}", g.lanes[l].name), drive);
                let _ = writeln!(out, "process SV_{}() {{\n{}}}", lane.name, a.body);
                size.locations += a.locations;
                size.edges += a.edges;
                system.push(format!("SV_{}", lane.name));
            }
        }
        // Observer: `Error` is committed without exits, so nothing is explored past a
        // violation (a play in `Error` has lost already).
        let mut obs = vec!["OK -u-> Error { sync viol?; }".to_string()];
        if has_sv {
            obs.push("OK -u-> Error { guard bad == 1; }".to_string());
        }
        if self.always_violated {
            obs.push("OK -u-> Error { }".to_string());
        }
        for lv in &g.levels {
            for (op, bound) in [("<", lv.min), (">", lv.max)] {
                obs.push(format!(
                    "OK -u-> Error {{ guard {} {op} {bound} && {LEVEL_CLOCK} > 0; }}",
                    lv.var
                ));
            }
        }
        for guard in &watch_guards {
            let atoms: Result<Vec<String>, EncodeError> =
                guard.iter().map(|a| fmt_atom(g, &self.clock, *a)).collect();
            obs.push(format!(
                "OK -u-> Error {{ guard {}; }}",
                atoms?.join(" && ")
            ));
        }
        let _ = writeln!(
            out,
            "process Observer() {{\nstate OK, Error;\ncommit Error;\ninit OK;\ntrans\n  {};\n}}",
            obs.join(",\n  ")
        );
        size.locations += 2;
        size.edges += obs.len();
        system.push("Observer".to_string());
        let _ = writeln!(out, "system {};", system.join(", "));
        // A monitor that is a state (`bad`) rather than a synchronisation may be set by the
        // move that completes the plan, before the Observer can follow: the goal tests it.
        let mut goals: Vec<String> = Vec::new();
        if has_sv {
            goals.push("bad == 0".into());
        }
        for lv in &g.levels {
            goals.push(format!(
                "{} >= {} && {} <= {}",
                lv.var, lv.min, lv.var, lv.max
            ));
        }
        goals.extend(g.lanes.iter().map(|l| format!("L_{}.goal", l.name)));
        let goal = if goals.is_empty() {
            "true".to_string()
        } else {
            goals.join(" && ")
        };
        let query = format!("control: A[ !Observer.Error U (Observer.OK && {goal}) ]");
        size.bytes = out.len();
        Ok(Model {
            xta: out,
            query,
            size,
        })
    }
}
