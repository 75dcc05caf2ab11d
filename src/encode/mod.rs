//! Flexible plans (and plain STNUs) as networks of timed game automata (paper §5).
//!
//! # The model
//!
//! Both routes first build a [`GameNet`]: time points, requirement links `Y − X ∈ [l, u]`,
//! contingent links `(A, [l, u], C)`, an optional *origin* (executed at time 0), and *lanes*:
//! sequences of points executed in order by one automaton. A plan gives one lane per timeline
//! (its token boundaries: first start, then every token end); an STNU gives one lane per
//! point. The network is then printed as UPPAAL-TIGA `.xta` text, which [`tga::xta::parse`]
//! reads back: the exported file *is* the solved model.
//!
//! Automata:
//! - **Plan** (one per lane `L_<timeline>`): a location per gap between executions (for a
//!   timeline: `init`, one location per token named `k<i>_<Value>`, `goal`). The edge leaving
//!   location `i` executes point `i` of the lane: controllable for a requirement point,
//!   uncontrollable (`-u->`) for a contingent point. Each lane has one clock `c_<lane>` reset at
//!   every execution ("a clock per timeline"); the origin's clock is the global plan clock `t`.
//! - **StateVar** (plans only; one per timeline `SV_<timeline>`): a location per value of the
//!   component type. Each Plan edge that starts a token of value `V` sends on channel
//!   `ch_<lane>_<V>` (the last end sends `ch_<lane>_end`); the StateVar follows. A succession
//!   not in the domain's `MEETS` sets `bad = 1`, and so does leaving a value with the lane clock
//!   outside the value's domain duration `[dmin, dmax]`. Receiving edges exist for every
//!   channel in every location, so the StateVar never blocks the Plan (never restricts nature).
//! - **Observer**: `OK` and `Error`, all edges uncontrollable, to `Error` on `viol?`, on
//!   `bad == 1`, and on every *watch* (below).
//!
//! Constraints. Each requirement `Y − X ∈ [l, u]` is two upper bounds `B − A ≤ w`
//! (`(A, B, w) = (X, Y, u)` and `(Y, X, −l)` for finite bounds), each monitored as follows:
//! - `w > 0`: watch `ex_A == 1 && ex_B == 0 && x_A > w` (`x_A` the *exact* clock of `A`:
//!   reset when `A` executes and not before `B` executes).
//! - `w == 0`: watch `ex_A == 1 && ex_B == 0 && c_A > 0` with `c_A` the lane clock of `A`: any
//!   clock reset at or after `A` shows that time has passed since `A`. Relations `[0, +INF]`
//!   (BEFORE, DURING, MEETS, …) therefore need no clock of their own.
//! - `w < 0` (B at least `−w` before A): checked when `A` executes. A controllable `A` is
//!   guarded by `ex_B == 1 && x_B >= −w` (only the controller is constrained); a contingent
//!   `A` gets, next to its nominal edge, *bad* copies guarded by `ex_B == 0`, resp. by
//!   `x_B < −w`, that send `viol!`: nature's choice is never restricted, but when it breaks the
//!   requirement it can take the bad copy.
//!
//! A contingent link `(A, [l, u], C)` is C's nominal edge guard `ex_A == 1 && x_A >= l &&
//! x_A <= u`. There is no invariant `x_A <= u`: in UPPAAL-TIGA semantics a blocked clock
//! would force the *controller* to take any enabled move first. Instead the controller may,
//! once `x_A >= u`, move the lane to a committed location `f<i>` whose only exits are nature's
//! edges for `C` (nominal and bad copies): nature must act at its deadline, and nothing else
//! can happen meanwhile. A controller that lets `x_A` pass `u` gets stuck, which loses, so it
//! gains nothing. No plan window is ever imposed on nature.
//!
//! Query: `control: A[ !Observer.Error U (Observer.OK && L_1.goal && … && L_n.goal) ]`
//! (`Observer.OK` in the goal: a violating move that completes the plan must not count).
//!
//! Exact clocks: the origin's is `t`; a point whose clock is only read by the next point of its
//! lane (a token's duration, the typical case) uses the lane clock; any other gets a clock
//! `x<i>`. Lane clocks are the sharing of clocks that are never live together.
//!
//! # Semantics
//!
//! In the game the controller may act at the very instant it observes a contingent point
//! (after it, in the interleaving): that is DC with *instantaneous reaction*
//! ([`Semantics::InstantaneousReaction`]). Standard DC (reaction strictly later) is encoded
//! by the ε-reaction rewriting (Cimatti, Hunsberger, Micheli, Posenato, Roveri 2016; the same
//! reduction the `planner::temporal` doc describes, implemented here independently): all
//! bounds are scaled to `T = 2D + 1` ticks per unit (`D` the longest chain of contingent
//! links) and each contingent point `C` is observed `depth(C)` ticks late, so `Y − X ∈ [l, u]`
//! becomes `Y' − X' ∈ [lT + ε_Y − ε_X, uT + ε_Y − ε_X]`.
//!
//! # Worked example
//!
//! The STNU `A`, `C`, `X` with `(A, [1, 10], C)` and `X − C ∈ [0, 2]` ([`GameNet::from_stnu`],
//! instantaneous semantics) gives lanes `L_A`, `L_C`, `L_X`; `A` and `X` controllable, `C`
//! nature's edge `w0 -u-> goal { guard ex_A == 1 && c_A >= 1 && c_A <= 10; }` (also from the
//! committed `f0`) and the controller's `w0 -> f0 { guard ex_A == 1 && c_A >= 10; }`; the
//! upper bound `X − C ≤ 2` is
//! the watch `ex_C == 1 && ex_X == 0 && c_C > 2`, the lower bound `C − X ≤ 0` the watch
//! `ex_X == 1 && ex_C == 0 && c_X > 0`. The controller wins: execute `A`, wait for `C`, then
//! execute `X` at once.
//!
//! ```
//! use keen::encode::{GameNet, Semantics};
//! use planner::temporal::Stnu;
//! let mut net = Stnu::new();
//! let a = net.add_time_point("A").unwrap();
//! let c = net.add_time_point("C").unwrap();
//! let x = net.add_time_point("X").unwrap();
//! net.add_contingent(a, c, 1, 10).unwrap();
//! net.add_requirement(c, x, Some(0), Some(2)).unwrap();
//! let game = GameNet::from_stnu(&net, Semantics::InstantaneousReaction).unwrap();
//! let model = game.to_model().unwrap();
//! assert!(model.xta.contains("c_C > 2"));
//! assert_eq!(keen::vv::solve_model(&model, &Default::default()).unwrap(), tga::game::Verdict::Winning);
//! ```

use std::fmt::Write as _;

use domain_lang::model::Domain;
use planner::plan::Plan;
pub use planner::temporal::Semantics;
use planner::temporal::Stnu;

mod analysis;
mod print;
pub(crate) mod statevar;

/// Which reductions [`GameNet::to_model_with`] applies (all by default). Each keeps the game's
/// verdict exact (module docs); switching them off gives the plain encoding, for measuring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EncodeOptions {
    /// Guard controllable points with the distances the network implies w.r.t. the origin,
    /// the lane predecessor and the points strictly before them.
    pub implied_guards: bool,
    /// Monitor no constraint that the others imply.
    pub drop_redundant: bool,
    /// `t` for pinned points, lane clocks wherever they stay exact, no dead resets.
    pub clock_reduction: bool,
}

impl Default for EncodeOptions {
    fn default() -> Self {
        EncodeOptions {
            implied_guards: true,
            drop_redundant: true,
            clock_reduction: true,
        }
    }
}

impl EncodeOptions {
    /// No reduction: the plain encoding.
    pub fn plain() -> Self {
        EncodeOptions {
            implied_guards: false,
            drop_redundant: false,
            clock_reduction: false,
        }
    }
}

/// Why a model could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EncodeError {
    /// The plan is malformed for the encoding.
    #[error("plan: {0}")]
    Plan(String),
    /// A contingent link with an infinite bound (nature could wait forever).
    #[error("contingent link ending at `{0}` has an infinite bound")]
    UnboundedContingent(String),
    /// A bound left the i64 range after scaling.
    #[error("arithmetic overflow scaling bound {0}")]
    Overflow(i64),
    /// The generated model did not parse (a bug of this module).
    #[error("generated model rejected: {0}")]
    Model(String),
}

/// `to − from ∈ [lo, hi]`, `None` infinite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Req {
    /// Tail point.
    pub from: usize,
    /// Head point.
    pub to: usize,
    /// Lower bound.
    pub lo: Option<i64>,
    /// Upper bound.
    pub hi: Option<i64>,
}

/// Contingent link: nature executes `contingent` in `[activation + lo, activation + hi]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ctg {
    /// Activation point.
    pub activation: usize,
    /// Contingent point.
    pub contingent: usize,
    /// Least duration.
    pub lo: i64,
    /// Greatest duration.
    pub hi: i64,
}

/// The domain's view of one timeline: values, successions, durations.
#[derive(Clone, Debug)]
pub struct StateVarSpec {
    /// Value names of the component type.
    pub values: Vec<String>,
    /// `succ[u][v]`: `v` may follow `u`.
    pub succ: Vec<Vec<bool>>,
    /// Domain duration `[dmin, dmax]` per value (`None` = +∞), in game units.
    pub duration: Vec<(i64, Option<i64>)>,
    /// The value's duration is the controller's.
    pub controllable: Vec<bool>,
    /// Value index of each token of the lane, in order.
    pub tokens: Vec<usize>,
}

/// One automaton's sequence of executions.
#[derive(Clone, Debug)]
pub struct Lane {
    /// Identifier (process name without the `L_` prefix).
    pub name: String,
    /// Points in execution order.
    pub points: Vec<usize>,
    /// Location names, `points.len() + 1` of them; the last is `goal`.
    pub locations: Vec<String>,
    /// The timeline's StateVar, for plans.
    pub statevar: Option<StateVarSpec>,
}

/// A temporal network prepared for the game encoding (see the module docs).
#[derive(Clone, Debug)]
pub struct GameNet {
    /// Point names (identifier-safe).
    pub names: Vec<String>,
    /// Requirement links.
    pub reqs: Vec<Req>,
    /// Contingent links (each point is the contingent end of at most one).
    pub ctgs: Vec<Ctg>,
    /// A point executed at time 0, before everything (a plan's origin).
    pub origin: Option<usize>,
    /// The automata's execution sequences; every non-origin point is in exactly one lane.
    pub lanes: Vec<Lane>,
    /// Game time units per input time unit (1, or `2D + 1` in the standard semantics).
    pub scale: i64,
}

/// The generated model and its size (the measures of the paper's Fig. 4).
#[derive(Clone, Debug)]
pub struct Model {
    /// UPPAAL 4 textual model.
    pub xta: String,
    /// The query (one line of a `.q` file).
    pub query: String,
    /// Size.
    pub size: ModelSize,
}

/// Size of a generated model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ModelSize {
    /// Locations over all automata.
    pub locations: usize,
    /// Edges over all automata.
    pub edges: usize,
    /// Declared clocks.
    pub clocks: usize,
    /// Bytes of the `.xta` text.
    pub bytes: usize,
}

fn ident(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if out.is_empty() || out.as_bytes()[0].is_ascii_digit() {
        out.insert(0, 'p');
    }
    out
}

fn scale(v: i64, k: i64, shift: i64) -> Result<i64, EncodeError> {
    v.checked_mul(k)
        .and_then(|x| x.checked_add(shift))
        .ok_or(EncodeError::Overflow(v))
}

impl GameNet {
    /// One lane per point of an STNU.
    pub fn from_stnu(stnu: &Stnu, semantics: Semantics) -> Result<GameNet, EncodeError> {
        let names: Vec<String> = stnu.time_points().map(|p| ident(stnu.name(p))).collect();
        let mut seen = std::collections::HashSet::new();
        let names: Vec<String> = names
            .into_iter()
            .enumerate()
            .map(|(i, n)| {
                if seen.insert(n.clone()) {
                    n
                } else {
                    format!("{n}_{i}")
                }
            })
            .collect();
        let reqs = stnu
            .requirements()
            .iter()
            .map(|r| Req {
                from: r.from.index(),
                to: r.to.index(),
                lo: r.lower,
                hi: r.upper,
            })
            .collect();
        let ctgs = stnu
            .contingents()
            .iter()
            .map(|c| Ctg {
                activation: c.activation.index(),
                contingent: c.contingent.index(),
                lo: c.lower,
                hi: c.upper,
            })
            .collect();
        let lanes = names
            .iter()
            .enumerate()
            .map(|(i, n)| Lane {
                name: n.clone(),
                points: vec![i],
                locations: vec!["w0".into(), "goal".into()],
                statevar: None,
            })
            .collect();
        GameNet {
            names,
            reqs,
            ctgs,
            origin: None,
            lanes,
            scale: 1,
        }
        .with_semantics(semantics)
    }

    /// The plan's timelines as lanes, its network as constraints, the domain's component types
    /// as StateVars (times relative to the plan's origin).
    pub fn from_plan(
        plan: &Plan,
        domain: &Domain,
        semantics: Semantics,
    ) -> Result<GameNet, EncodeError> {
        let n = plan.network.time_points.len();
        if n == 0 {
            return Err(EncodeError::Plan("no origin time point".into()));
        }
        let names = (0..n).map(|i| format!("tp{i}")).collect();
        // A first token start pinned to the origin by `[0, 0]` *is* the origin: merging it
        // removes an interleaving of simultaneous executions at time 0 per timeline.
        let mut alias: Vec<usize> = (0..n).collect();
        for r in &plan.network.requirements {
            let pinned = r.bounds.lo.finite() == Some(0) && r.bounds.hi.finite() == Some(0);
            let first_start = plan
                .timelines
                .iter()
                .any(|tl| tl.tokens.first().map(|t| t.start) == Some(r.to));
            if pinned
                && r.from.index() == 0
                && first_start
                && !plan.network.time_points[r.to.index()].contingent
            {
                alias[r.to.index()] = 0;
            }
        }
        let mut reqs = Vec::new();
        for r in &plan.network.requirements {
            let (from, to) = (alias[r.from.index()], alias[r.to.index()]);
            let (lo, hi) = (r.bounds.lo.finite(), r.bounds.hi.finite());
            if from == to {
                if lo.is_some_and(|l| l > 0) || hi.is_some_and(|h| h < 0) {
                    return Err(EncodeError::Plan(format!(
                        "requirement {} -> {} excludes 0 between merged points",
                        r.from.index(),
                        r.to.index()
                    )));
                }
                continue;
            }
            reqs.push(Req { from, to, lo, hi });
        }
        let mut ctgs = Vec::new();
        for c in &plan.network.contingents {
            let (Some(lo), Some(hi)) = (c.bounds.lo.finite(), c.bounds.hi.finite()) else {
                return Err(EncodeError::UnboundedContingent(
                    plan.network.time_points[c.contingent.index()].name.clone(),
                ));
            };
            ctgs.push(Ctg {
                activation: alias[c.activation.index()],
                contingent: c.contingent.index(),
                lo,
                hi,
            });
        }
        let mut lanes = Vec::new();
        let mut owner: Vec<bool> = alias.iter().map(|&a| a == 0).collect();
        for tl in &plan.timelines {
            let name = ident(&format!("{}_{}", tl.component, tl.name));
            let mut points = Vec::new();
            let mut locations = vec!["init".to_string()];
            for (i, tok) in tl.tokens.iter().enumerate() {
                if i == 0 && alias[tok.start.index()] != 0 {
                    points.push(tok.start.index());
                } else if i == 0 {
                    locations.pop();
                } else if tl.tokens[i - 1].end != tok.start {
                    return Err(EncodeError::Plan(format!(
                        "timeline {}: token {} does not start where token {} ends",
                        tl.qualified_name(),
                        i,
                        i - 1
                    )));
                }
                locations.push(format!("k{i}_{}", ident(&tok.value)));
                points.push(tok.end.index());
            }
            locations.push("goal".into());
            for &p in &points {
                if p >= n || owner[p] {
                    return Err(EncodeError::Plan(format!(
                        "time point {p} is not a fresh token boundary"
                    )));
                }
                owner[p] = true;
            }
            let statevar = StateVarSpec::of_timeline(domain, tl)?;
            lanes.push(Lane {
                name,
                points,
                locations,
                statevar,
            });
        }
        // Points outside any timeline (none in planner output) get their own lane.
        for (p, owned) in owner.iter().enumerate() {
            if !owned {
                lanes.push(Lane {
                    name: format!("pt{p}"),
                    points: vec![p],
                    locations: vec!["w0".into(), "goal".into()],
                    statevar: None,
                });
            }
        }
        GameNet {
            names,
            reqs,
            ctgs,
            origin: Some(0),
            lanes,
            scale: 1,
        }
        .with_semantics(semantics)
    }

    /// Applies the ε-reaction rewriting for [`Semantics::Standard`] (module docs).
    fn with_semantics(mut self, semantics: Semantics) -> Result<GameNet, EncodeError> {
        if semantics == Semantics::InstantaneousReaction || self.ctgs.is_empty() {
            return Ok(self);
        }
        let n = self.names.len();
        let mut ctg_of = vec![None; n];
        for (i, c) in self.ctgs.iter().enumerate() {
            ctg_of[c.contingent] = Some(i);
        }
        // depth(C) = 1 + depth(activation); contingent links form a forest.
        let mut depth = vec![None::<i64>; n];
        fn d(
            p: usize,
            ctg_of: &[Option<usize>],
            ctgs: &[Ctg],
            depth: &mut [Option<i64>],
            guard: usize,
        ) -> i64 {
            if let Some(v) = depth[p] {
                return v;
            }
            let v = match ctg_of[p] {
                Some(i) if guard > 0 => 1 + d(ctgs[i].activation, ctg_of, ctgs, depth, guard - 1),
                _ => 0,
            };
            depth[p] = Some(v);
            v
        }
        let eps: Vec<i64> = (0..n)
            .map(|p| d(p, &ctg_of, &self.ctgs, &mut depth, n))
            .collect();
        let big_d = eps.iter().copied().max().unwrap_or(0);
        let k = 2 * big_d + 1;
        for r in &mut self.reqs {
            let shift = eps[r.to] - eps[r.from];
            r.lo = r.lo.map(|v| scale(v, k, shift)).transpose()?;
            r.hi = r.hi.map(|v| scale(v, k, shift)).transpose()?;
        }
        for c in &mut self.ctgs {
            let shift = eps[c.contingent] - eps[c.activation];
            c.lo = scale(c.lo, k, shift)?;
            c.hi = scale(c.hi, k, shift)?;
        }
        for lane in &mut self.lanes {
            if let Some(sv) = &mut lane.statevar {
                for dur in &mut sv.duration {
                    // Token boundaries move by at most D ticks: the domain check keeps the
                    // scaled bound widened by that much, so it never flags a shift artefact.
                    dur.0 = scale(dur.0, k, -big_d)?.max(0);
                    dur.1 = dur.1.map(|v| scale(v, k, big_d)).transpose()?;
                }
            }
        }
        self.scale = k;
        Ok(self)
    }

    /// Prints the network as `.xta` with its query, with every reduction
    /// ([`EncodeOptions::default`]).
    pub fn to_model(&self) -> Result<Model, EncodeError> {
        self.to_model_with(&EncodeOptions::default())
    }

    /// Prints the network as `.xta` with its query, with the reductions of `opts`.
    pub fn to_model_with(&self, opts: &EncodeOptions) -> Result<Model, EncodeError> {
        print::Printer::new(self, opts)?.print()
    }
}

/// Output formats of [`export`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    /// `model.xta` and `model.q`.
    Xta,
    /// `model.xml` (queries embedded) and `model.q`.
    Xml,
    /// `plan.txt` in the plan2tiga tool's input format.
    Plan2tiga,
}

/// What [`export`] wrote.
#[derive(Clone, Debug)]
pub struct Exported {
    /// Files written.
    pub files: Vec<std::path::PathBuf>,
    /// Model size (of the `.xta` text; for `.xml`, `bytes` is the xml's size).
    pub size: ModelSize,
    /// Encoding time.
    pub micros: u128,
}

/// Encodes `plan` (standard semantics) and writes it to `dir` in `format`.
pub fn export(
    plan: &Plan,
    domain: &Domain,
    format: ExportFormat,
    dir: &std::path::Path,
) -> Result<Exported, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let write = |name: &str, text: &str| -> Result<std::path::PathBuf, String> {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(path)
    };
    if format == ExportFormat::Plan2tiga {
        let text = planner::plan2tiga::export(plan).map_err(|e| e.to_string())?;
        let path = write("plan.txt", &text)?;
        return Ok(Exported {
            files: vec![path],
            size: ModelSize {
                bytes: text.len(),
                ..Default::default()
            },
            micros: 0,
        });
    }
    let started = std::time::Instant::now();
    let model = GameNet::from_plan(plan, domain, Semantics::Standard)
        .and_then(|g| g.to_model())
        .map_err(|e| e.to_string())?;
    let micros = started.elapsed().as_micros();
    let q = format!("{}\n", model.query);
    let mut size = model.size;
    let mut files = vec![write("model.q", &q)?];
    match format {
        ExportFormat::Xta => files.push(write("model.xta", &model.xta)?),
        _ => {
            let sys = tga::xta::parse(&model.xta, "model.xta").map_err(|e| e.to_string())?;
            let items = tga::query::parse(&q, "model.q").map_err(|e| e.to_string())?;
            let xml = tga::xml::print(&sys, &items);
            size.bytes = xml.len();
            files.push(write("model.xml", &xml)?);
        }
    }
    Ok(Exported {
        files,
        size,
        micros,
    })
}

/// `keen export`: loads the domain, problem and plan, writes the model and prints its size.
/// Returns standard output and the exit code ([`crate::exit`]).
pub fn export_command(
    plan: &std::path::Path,
    domain: &std::path::Path,
    problem: &std::path::Path,
    format: ExportFormat,
    out: &std::path::Path,
) -> (String, u8) {
    let run = || -> Result<Exported, String> {
        let (domain, _problem) = crate::plan_cmd::load(domain, problem)?;
        let text = std::fs::read_to_string(plan).map_err(|e| format!("{}: {e}", plan.display()))?;
        let plan = Plan::from_json(&text).map_err(|e| format!("{}: {e}", plan.display()))?;
        export(&plan, &domain, format, out)
    };
    match run() {
        Ok(e) => {
            let mut s = String::new();
            for f in &e.files {
                let _ = writeln!(s, "wrote {}", f.display());
            }
            let _ = writeln!(
                s,
                "model: {} locations, {} edges, {} clocks, {} bytes (encoded in {} µs)",
                e.size.locations, e.size.edges, e.size.clocks, e.size.bytes, e.micros
            );
            (s, crate::exit::OK)
        }
        Err(e) => (format!("error: {e}\n"), crate::exit::INPUT),
    }
}
