//! Symbolic reachability: `E<> φ`, `A[] φ` (and so `A[] not deadlock`) on a [`Network`].
//!
//! Forward exploration of symbolic states with a Waiting list (breadth first, so traces are
//! shortest in moves) and a Passed list per discrete state with inclusion subsumption: a new
//! zone included in a stored one of the same discrete state is dropped, and stored zones
//! included in a new one are retired (they stay in Waiting but are skipped). `A[] φ` is checked
//! as `¬E<> ¬φ`. When the target is found, the path is replayed without extrapolation to give
//! exact zones and a concrete run with rational delays. When a limit stops the search first,
//! the verdict is [`Verdict::Unknown`], never a guess. A zone that outgrows the DBM's range
//! (possible without extrapolation, e.g. with diagonal constraints: clock values grow with every
//! step) stops the search with [`SymbolicError::Overflow`], never with a verdict; [`solve`]
//! (`keen solve`) prints it, and a constant beyond the range, as unknown within limits.

use crate::dbm::Dbm;
use crate::expr::{Expr, UnOp};
use crate::liveness::Liveness;
use crate::model::{DiscreteState, ModelError, Network, Transition};
use crate::query::{Formula, Query};
use crate::symbolic::{
    concrete_trace, ConcreteTrace, Extrapolation, Semantics, Step, SymbolicError, SymbolicState,
};
use indexmap::IndexMap;
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Resource limits of one search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Limits {
    /// Stop after storing this many symbolic states.
    pub max_states: Option<usize>,
    /// Stop after this much wall-clock time.
    pub timeout: Option<Duration>,
}

/// Options of a reachability check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReachOptions {
    pub limits: Limits,
    /// Force an extrapolation; by default `Extra⁺_LU`, `Extra⁺_M` for formulas with
    /// `deadlock` (also when `Lu` is forced: LU does not preserve deadlocks), none for models
    /// with diagonal constraints.
    pub extrapolation: Option<Extrapolation>,
}

/// Which limit stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitHit {
    States(usize),
    Time(Duration),
}

/// The answer to a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Satisfied,
    NotSatisfied,
    /// A limit was reached before an answer.
    Unknown(LimitHit),
}

/// Counters of a search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReachStats {
    /// Symbolic states taken from Waiting and expanded.
    pub explored: usize,
    /// Symbolic states stored in Passed at the end (retired ones not counted).
    pub stored: usize,
    /// Symbolic states ever added to Passed.
    pub added: usize,
    /// Distinct discrete states met.
    pub discrete: usize,
    pub elapsed: Duration,
}

/// A symbolic path from the initial state, with exact (non-extrapolated) zones.
#[derive(Clone, Debug)]
pub struct SymbolicTrace {
    pub initial: SymbolicState,
    pub steps: Vec<(Transition, SymbolicState)>,
}

/// The result of a reachability check. The traces witness `E<> φ` when satisfied and refute
/// `A[] φ` when not satisfied.
#[derive(Clone, Debug)]
pub struct ReachOutcome {
    pub verdict: Verdict,
    pub stats: ReachStats,
    pub extrapolation: Extrapolation,
    pub trace: Option<SymbolicTrace>,
    /// `None` also when the rationals of the run outgrew `i64` (the symbolic trace stands).
    pub concrete: Option<ConcreteTrace>,
}

/// Errors of a reachability check.
#[derive(Debug, thiserror::Error)]
pub enum ReachError {
    #[error("query not supported by reachability checking: {0}")]
    Unsupported(String),
    #[error("in the query: {0}")]
    Query(#[from] ModelError),
    #[error("{0}")]
    Symbolic(#[from] SymbolicError),
    /// A broken internal invariant (a bug): reported, never a panic.
    #[error("internal error: {0}")]
    Internal(String),
}

struct Node {
    discrete: u32,
    zone: Dbm,
    parent: Option<(u32, Transition)>,
    live: bool,
}

/// Passed list: zones per interned discrete state, and the nodes of the search tree.
struct Store {
    passed: IndexMap<DiscreteState, Vec<u32>>,
    nodes: Vec<Node>,
}

impl Store {
    /// Stores `s` unless a stored zone of its discrete state includes it; retires the stored
    /// zones it includes. Returns the new node.
    fn insert(&mut self, s: SymbolicState, parent: Option<(u32, Transition)>) -> Option<u32> {
        let nodes = &mut self.nodes;
        let entry = self.passed.entry(s.discrete);
        let disc = entry.index() as u32;
        let list = entry.or_default();
        if list
            .iter()
            .any(|&k| s.zone.is_subset_of(&nodes[k as usize].zone))
        {
            return None;
        }
        list.retain(|&k| {
            let covered = nodes[k as usize].zone.is_subset_of(&s.zone);
            if covered {
                nodes[k as usize].live = false;
            }
            !covered
        });
        let id = nodes.len() as u32;
        list.push(id);
        nodes.push(Node {
            discrete: disc,
            zone: s.zone,
            parent,
            live: true,
        });
        Some(id)
    }

    fn state(&self, id: u32) -> SymbolicState {
        let n = &self.nodes[id as usize];
        let (d, _) = self
            .passed
            .get_index(n.discrete as usize)
            .expect("interned");
        SymbolicState {
            discrete: d.clone(),
            zone: n.zone.clone(),
        }
    }
}

/// Checks `E<> φ`, `A[] φ`, and the liveness queries `A<> φ`, `E[] φ`, `φ --> ψ` (see
/// [`crate::liveness`]); `control:` queries are rejected with [`ReachError::Unsupported`].
pub fn check(
    net: &Network,
    query: &Query,
    opts: &ReachOptions,
) -> Result<ReachOutcome, ReachError> {
    match query {
        Query::Reachable(phi) => {
            let f = Formula::compile(net, phi)?;
            search(net, &f, opts, false)
        }
        Query::Invariant(phi) => {
            let neg = Expr::Unary(UnOp::Not, Box::new(phi.clone()));
            let f = Formula::compile(net, &neg)?;
            search(net, &f, opts, true)
        }
        Query::Control { .. } => Err(ReachError::Unsupported(format!(
            "`{query}`: timed games (`control:`) are not supported yet"
        ))),
        Query::Inevitable(phi) => live(net, Liveness::Inevitable(phi), opts),
        Query::Potentially(phi) => live(net, Liveness::Potentially(phi), opts),
        Query::LeadsTo(phi, psi) => live(net, Liveness::LeadsTo(phi, psi), opts),
    }
}

fn live(net: &Network, q: Liveness<'_>, opts: &ReachOptions) -> Result<ReachOutcome, ReachError> {
    let out = crate::liveness::check(net, q, opts)?;
    Ok(ReachOutcome {
        verdict: out.verdict,
        stats: out.stats,
        extrapolation: out.extrapolation,
        trace: None,
        concrete: None,
    })
}

/// Searches for a reachable state with a valuation satisfying `target`. With `invert`, the
/// verdict is that of `A[] ¬target`.
pub fn search(
    net: &Network,
    target: &Formula,
    opts: &ReachOptions,
    invert: bool,
) -> Result<ReachOutcome, ReachError> {
    let start = Instant::now();
    let mut bounds = crate::model::ClockBounds::new(net.dim());
    target.add_clock_bounds(net, &mut bounds);
    let extrapolation = match opts.extrapolation {
        // Extra⁺_LU does not preserve deadlocks: never use it for a formula that mentions them.
        Some(Extrapolation::Lu) if target.mentions_deadlock() => Extrapolation::MaxBounds,
        Some(e) => e,
        None if bounds.has_diagonals || net.clock_bounds().has_diagonals => Extrapolation::None,
        None if target.mentions_deadlock() => Extrapolation::MaxBounds,
        None => Extrapolation::Lu,
    };
    let sem = Semantics::new(net, &bounds, extrapolation);
    let mut stats = ReachStats::default();
    let decide = |found: bool| match (found, invert) {
        (true, false) | (false, true) => Verdict::Satisfied,
        _ => Verdict::NotSatisfied,
    };
    let outcome = |verdict, stats, trace: Option<(SymbolicTrace, Option<ConcreteTrace>)>| {
        let (trace, concrete) = match trace {
            Some((t, c)) => (Some(t), c),
            None => (None, None),
        };
        ReachOutcome {
            verdict,
            stats,
            extrapolation,
            trace,
            concrete,
        }
    };
    let Some(init) = sem.initial(true)? else {
        stats.elapsed = start.elapsed();
        return Ok(outcome(decide(false), stats, None));
    };
    let mut store = Store {
        passed: IndexMap::new(),
        nodes: Vec::new(),
    };
    let mut waiting: VecDeque<u32> = VecDeque::new();

    let hit = |sem: &Semantics, s: &SymbolicState| -> Result<bool, ReachError> {
        Ok(!sem.satisfying(target, s)?.is_empty())
    };

    if hit(&sem, &init)? {
        stats.elapsed = start.elapsed();
        stats.added = 1;
        stats.stored = 1;
        stats.discrete = 1;
        let trace = rebuild(&sem, target, &[])?;
        return Ok(outcome(decide(true), stats, Some(trace)));
    }
    let root = store
        .insert(init, None)
        .expect("the first state is never subsumed");
    waiting.push_back(root);
    let mut succ = Vec::new();
    let mut found: Option<u32> = None;
    let mut limit: Option<LimitHit> = None;
    'search: while let Some(id) = waiting.pop_front() {
        if !store.nodes[id as usize].live {
            continue;
        }
        stats.explored += 1;
        if let Some(t) = opts.limits.timeout {
            if stats.explored % 256 == 0 && start.elapsed() >= t {
                limit = Some(LimitHit::Time(start.elapsed()));
                break;
            }
        }
        let state = store.state(id);
        succ.clear();
        sem.successors(&state, &mut succ)?;
        for (t, s) in succ.drain(..) {
            let check_me = s.clone();
            if let Some(new) = store.insert(s, Some((id, t))) {
                if hit(&sem, &check_me)? {
                    found = Some(new);
                    break 'search;
                }
                waiting.push_back(new);
                if let Some(max) = opts.limits.max_states {
                    if store.nodes.len() >= max {
                        limit = Some(LimitHit::States(store.nodes.len()));
                        break 'search;
                    }
                }
            }
        }
    }
    stats.added = store.nodes.len();
    stats.stored = store.nodes.iter().filter(|n| n.live).count();
    stats.discrete = store.passed.len();
    let result = if let Some(id) = found {
        let mut moves = Vec::new();
        let mut k = id;
        while let Some((p, t)) = &store.nodes[k as usize].parent {
            moves.push(t.clone());
            k = *p;
        }
        moves.reverse();
        let trace = rebuild(&sem, target, &moves)?;
        stats.elapsed = start.elapsed();
        outcome(decide(true), stats, Some(trace))
    } else if let Some(l) = limit {
        stats.elapsed = start.elapsed();
        outcome(Verdict::Unknown(l), stats, None)
    } else {
        stats.elapsed = start.elapsed();
        outcome(decide(false), stats, None)
    };
    Ok(result)
}

/// Replays `moves` from the initial state without extrapolation; the concrete run ends in a
/// valuation of the last state satisfying `target`.
fn rebuild(
    sem: &Semantics,
    target: &Formula,
    moves: &[Transition],
) -> Result<(SymbolicTrace, Option<ConcreteTrace>), ReachError> {
    let initial = sem
        .initial(false)?
        .expect("the initial state exists: the search started from it");
    let mut steps: Vec<(Transition, Step)> = Vec::with_capacity(moves.len());
    let mut cur = initial.clone();
    for t in moves {
        // Extrapolation only adds valuations simulated by real ones, so the exact replay of a
        // found path never gets stuck.
        let Some(step) = sem.step(&cur, t, false)? else {
            return Err(ReachError::Internal(format!(
                "the found path does not replay exactly at `{}`",
                sem.network().describe(t)
            )));
        };
        cur = step.state.clone();
        steps.push((t.clone(), step));
    }
    let sat = sem.satisfying(target, &cur)?;
    let concrete = sat
        .zones()
        .first()
        .and_then(|z| concrete_trace(&initial, &steps, z));
    let trace = SymbolicTrace {
        initial,
        steps: steps.into_iter().map(|(t, s)| (t, s.state)).collect(),
    };
    Ok((trace, concrete))
}

/// What `keen solve` asks for: a model file and its queries.
#[derive(Clone, Debug, Default)]
pub struct SolveRequest {
    /// A `.xta` or `.xml` model.
    pub model: std::path::PathBuf,
    /// A `.q` file of queries.
    pub query_file: Option<std::path::PathBuf>,
    /// One query given inline.
    pub query: Option<String>,
    pub limits: Limits,
    /// Include the symbolic and concrete traces in the output.
    pub trace: bool,
}

/// The printed result of `keen solve`: text, JSON, and the exit code (DESIGN §8: 0 when every
/// query is satisfied, 1 otherwise, 2 on bad input, 3 when a limit was hit first).
#[derive(Clone, Debug)]
pub struct SolveOutput {
    pub text: String,
    pub json: serde_json::Value,
    pub exit_code: u8,
}

/// Errors that stop `keen solve` before any query is checked.
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("{0}")]
    Parse(#[from] crate::xta::ParseError),
    #[error("{path}: {source}")]
    Model {
        path: String,
        source: Box<ModelError>,
    },
    #[error("{0}: unknown model format (expected .xta or .xml)")]
    Format(String),
    #[error("no query: give --query FILE.q or -q \"E<> …\" (or a .xml model with queries)")]
    NoQuery,
}

impl SolveError {
    /// Every such error is an input error.
    pub const EXIT_CODE: u8 = 2;
}

fn read(path: &std::path::Path) -> Result<String, SolveError> {
    std::fs::read_to_string(path).map_err(|source| SolveError::Read {
        path: path.display().to_string(),
        source,
    })
}

/// Peak resident memory of this process in MiB (Linux `/proc`; `None` elsewhere).
fn peak_memory_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// The compiled network and the queries of a `keen solve` request: the model by its
/// extension (`.xta` or `.xml`, whose embedded queries are the default), then `--query FILE`,
/// then `-q QUERY`, the last given winning. Shared by reachability and game solving.
pub fn load(req: &SolveRequest) -> Result<(Network, Vec<crate::query::QueryItem>), SolveError> {
    let path = req.model.display().to_string();
    let src = read(&req.model)?;
    let ext = req
        .model
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let (system, mut queries, query_errors) = match ext.as_str() {
        "xta" => (crate::xta::parse(&src, &path)?, Vec::new(), Vec::new()),
        "xml" => {
            let m = crate::xml::parse(&src, &path)?;
            (m.system, m.queries, m.query_errors)
        }
        _ => return Err(SolveError::Format(path)),
    };
    // The embedded queries matter only when the user gives none.
    if req.query_file.is_none() && req.query.is_none() {
        if let Some(e) = query_errors.into_iter().next() {
            return Err(SolveError::Parse(e));
        }
    }
    if let Some(q) = &req.query_file {
        queries = crate::query::parse(&read(q)?, &q.display().to_string())?;
    }
    if let Some(q) = &req.query {
        let query = crate::query::parse_query(q, "<query>")?;
        queries = vec![crate::query::QueryItem {
            query,
            line: 1,
            comment: None,
        }];
    }
    if queries.is_empty() {
        return Err(SolveError::NoQuery);
    }
    let net = Network::compile(&system).map_err(|source| SolveError::Model {
        path,
        source: Box::new(source),
    })?;
    Ok((net, queries))
}

/// Loads the model and queries of `req` and checks every query (`keen solve`).
pub fn solve(req: &SolveRequest) -> Result<SolveOutput, SolveError> {
    let path = req.model.display().to_string();
    let (net, queries) = load(req)?;
    let opts = ReachOptions {
        limits: req.limits,
        extrapolation: None,
    };
    let mut text = String::new();
    let mut results = Vec::new();
    let mut exit_code = 0u8;
    let mut worst = |c: u8| {
        // Precedence: input error (2) > limit (3) > negative (1) > ok (0).
        let rank = |c: u8| match c {
            2 => 3,
            3 => 2,
            1 => 1,
            _ => 0,
        };
        if rank(c) > rank(exit_code) {
            exit_code = c;
        }
    };
    for item in &queries {
        let q = item.query.to_string();
        match check(&net, &item.query, &opts) {
            Ok(out) => {
                let (result, code) = match out.verdict {
                    Verdict::Satisfied => ("satisfied", 0),
                    Verdict::NotSatisfied => ("not satisfied", 1),
                    Verdict::Unknown(_) => ("unknown", 3),
                };
                worst(code);
                let limit = match out.verdict {
                    Verdict::Unknown(LimitHit::States(n)) => {
                        Some(format!("state limit reached ({n} states)"))
                    }
                    Verdict::Unknown(LimitHit::Time(t)) => {
                        Some(format!("time limit reached ({:.3} s)", t.as_secs_f64()))
                    }
                    _ => None,
                };
                let s = &out.stats;
                text.push_str(&format!("{q}: {result}"));
                if let Some(l) = &limit {
                    text.push_str(&format!(" ({l})"));
                }
                text.push_str(&format!(
                    "\n  states explored {}, stored {}, discrete {}; time {:.3} s\n",
                    s.explored,
                    s.stored,
                    s.discrete,
                    s.elapsed.as_secs_f64()
                ));
                let mut j = serde_json::json!({
                    "query": q,
                    "result": result,
                    "states_explored": s.explored,
                    "states_stored": s.stored,
                    "discrete_states": s.discrete,
                    "time_s": s.elapsed.as_secs_f64(),
                    "extrapolation": format!("{:?}", out.extrapolation),
                });
                if let Some(l) = limit {
                    j["limit"] = serde_json::Value::String(l);
                }
                if req.trace {
                    if let Some(t) = &out.trace {
                        let (tt, tj) = render_trace(&net, t, out.concrete.as_ref());
                        text.push_str(&tt);
                        j["trace"] = tj;
                    }
                }
                results.push(j);
            }
            Err(ReachError::Symbolic(e)) if e.is_range_limit() => {
                // A valid model beyond the numeric range: unknown within limits, like a
                // state limit, with the reason.
                worst(3);
                let limit = e.to_string();
                text.push_str(&format!("{q}: unknown ({limit})\n"));
                results
                    .push(serde_json::json!({ "query": q, "result": "unknown", "limit": limit }));
            }
            Err(e) => {
                worst(2);
                text.push_str(&format!("{q}: error: {e}\n"));
                results.push(
                    serde_json::json!({ "query": q, "result": "error", "error": e.to_string() }),
                );
            }
        }
    }
    let mem = peak_memory_mib();
    if let Some(m) = mem {
        text.push_str(&format!("peak memory {m:.1} MiB\n"));
    }
    let json = serde_json::json!({ "model": path, "results": results, "peak_memory_mib": mem });
    Ok(SolveOutput {
        text,
        json,
        exit_code,
    })
}

fn clocks_json(net: &Network, vals: &[crate::symbolic::Rational]) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    for (name, v) in net.clocks.iter().zip(vals).skip(1) {
        m.insert(
            name.clone(),
            serde_json::json!({ "value": v.to_string(), "approx": v.to_f64() }),
        );
    }
    serde_json::Value::Object(m)
}

fn clocks_text(net: &Network, vals: &[crate::symbolic::Rational]) -> String {
    if net.clocks.len() <= 1 {
        return "(no clocks)".to_string();
    }
    net.clocks
        .iter()
        .zip(vals)
        .skip(1)
        .map(|(n, v)| format!("{n}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The symbolic trace (states with zones) and, when available, the concrete run.
fn render_trace(
    net: &Network,
    t: &SymbolicTrace,
    c: Option<&ConcreteTrace>,
) -> (String, serde_json::Value) {
    let mut text = String::from("  symbolic trace:\n");
    let zone = |z: &Dbm| z.to_string_with(&net.clocks);
    text.push_str(&format!(
        "    {} {}\n",
        net.describe_state(&t.initial.discrete),
        zone(&t.initial.zone)
    ));
    let mut states = vec![serde_json::json!({
        "state": net.describe_state(&t.initial.discrete), "zone": zone(&t.initial.zone)
    })];
    for (m, s) in &t.steps {
        text.push_str(&format!(
            "    --[{}]-->\n    {} {}\n",
            net.describe(m),
            net.describe_state(&s.discrete),
            zone(&s.zone)
        ));
        states.push(serde_json::json!({
            "move": net.describe(m), "state": net.describe_state(&s.discrete), "zone": zone(&s.zone)
        }));
    }
    let mut j = serde_json::json!({ "symbolic": states });
    match c {
        Some(c) => {
            text.push_str("  concrete trace:\n");
            let mut steps = Vec::new();
            for s in &c.steps {
                text.push_str(&format!(
                    "    delay {}; [{}] at {}; then {}\n",
                    s.delay,
                    net.describe(&s.transition),
                    clocks_text(net, &s.before),
                    clocks_text(net, &s.after)
                ));
                steps.push(serde_json::json!({
                    "delay": s.delay.to_string(),
                    "delay_approx": s.delay.to_f64(),
                    "move": net.describe(&s.transition),
                    "clocks_before": clocks_json(net, &s.before),
                    "clocks_after": clocks_json(net, &s.after),
                }));
            }
            text.push_str(&format!(
                "    delay {}; end at {}\n",
                c.final_delay,
                clocks_text(net, &c.final_clocks)
            ));
            j["concrete"] = serde_json::json!({
                "steps": steps,
                "final_delay": c.final_delay.to_string(),
                "final_clocks": clocks_json(net, &c.final_clocks),
            });
        }
        None => text.push_str(
            "  concrete trace: not available (rational values outgrew 64-bit integers)\n",
        ),
    }
    (text, j)
}
