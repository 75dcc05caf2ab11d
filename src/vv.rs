//! Plan execution validation: dynamic controllability by the native STNU checker
//! ([`planner::temporal`]) and by the timed game of [`crate::encode`], which must agree.
//!
//! Both routes take a [`Semantics`]: the game encodes standard DC by the ε-reaction rewriting
//! and instantaneous-reaction DC directly (see [`crate::encode`]), and the native checker is
//! asked the same semantics, so like is compared with like.
//!
//! ```
//! use keen::vv::{compare_stnu, Semantics};
//! use planner::temporal::Stnu;
//! let mut net = Stnu::new();
//! let a = net.add_time_point("A").unwrap();
//! let c = net.add_time_point("C").unwrap();
//! let x = net.add_time_point("X").unwrap();
//! net.add_contingent(a, c, 1, 10).unwrap();
//! net.add_requirement(c, x, Some(0), Some(0)).unwrap(); // X exactly at C
//! let std = compare_stnu(&net, Semantics::Standard, &Default::default()).unwrap();
//! assert!(std.agree() && !std.native);
//! let ir = compare_stnu(&net, Semantics::InstantaneousReaction, &Default::default()).unwrap();
//! assert!(ir.agree() && ir.native);
//! ```

use std::time::Instant;

use domain_lang::model::Domain;
use planner::plan::{Plan, RequirementLink, TimePointId};
use planner::temporal::{is_dc, Algorithm, Stnu};
use planner::time::{Bound, Interval};
use tga::game::{solve, solve_time_optimal, SolveOptions, TimeBound, Verdict};
use tga::model::Network;

use crate::encode::{GameNet, Model, ModelSize};
pub use planner::temporal::Semantics;

/// Why a check could not run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum VvError {
    /// Encoding failed.
    #[error("{0}")]
    Encode(#[from] crate::encode::EncodeError),
    /// The generated model or query was rejected by `tga`.
    #[error("model: {0}")]
    Model(String),
    /// The native checker failed.
    #[error("native DC check: {0}")]
    Native(String),
}

fn compile(model: &Model) -> Result<(Network, tga::query::Query), VvError> {
    let sys =
        tga::xta::parse(&model.xta, "model.xta").map_err(|e| VvError::Model(e.to_string()))?;
    let net = Network::compile(&sys).map_err(|e| VvError::Model(e.to_string()))?;
    let q = tga::query::parse_query(&model.query, "model.q")
        .map_err(|e| VvError::Model(e.to_string()))?;
    Ok((net, q))
}

/// Solves the model's control query.
pub fn solve_model(model: &Model, opts: &SolveOptions) -> Result<Verdict, VvError> {
    let (net, q) = compile(model)?;
    let game = solve(&net, &q, opts).map_err(|e| VvError::Model(e.to_string()))?;
    Ok(game.verdict())
}

/// Both verdicts on one network.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Agreement {
    /// The native checker's verdict (RUL⁻).
    pub native: bool,
    /// The game's verdict.
    pub game: Verdict,
    /// Model size.
    pub size: ModelSize,
}

impl Agreement {
    /// The game decided and agrees with the native checker.
    pub fn agree(&self) -> bool {
        match self.game {
            Verdict::Winning => self.native,
            Verdict::Losing => !self.native,
            Verdict::Unknown => false,
        }
    }
}

/// What the native route knows of a plan's resources: the native checkers read only the
/// temporal network, so their verdict is DC *with resources* only for a plan whose bounds hold
/// in every schedule (resource-safe).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NativeResources {
    /// The plan has no resource timeline: the native verdict is the whole verdict.
    Absent,
    /// The plan is resource-safe (the independent validator accepts it, resource bounds
    /// included): native DC implies DC with resources, and native not DC excludes it.
    Safe,
    /// The plan has resources and is not proven resource-safe (a hand-built plan, or a
    /// validator that does not accept it): the native DC verdict alone is no verdict on DC
    /// with resources.
    NotProven,
}

impl NativeResources {
    /// From the plan and the independent validator's report on it: a valid plan is
    /// resource-safe, since the validator checks every resource bound over every schedule of
    /// the network (a validator that does not check them refuses resource plans, which then
    /// stay [`NativeResources::NotProven`]).
    pub fn of(plan: &Plan, report: &planner::validate::Report) -> NativeResources {
        if plan.timelines.iter().all(|t| t.resource.is_none()) {
            NativeResources::Absent
        } else if report.is_valid() {
            NativeResources::Safe
        } else {
            NativeResources::NotProven
        }
    }
}

/// Whether the game's verdict (DC with resources) is consistent with the native one (DC of
/// the temporal network) given what is known of the resources: `Some(false)` is a
/// disagreement (a bug in one route), `None` an undecided game.
///
/// The directions: the game with resources is the game of the temporal network with more
/// ways for nature to win, so a game won on a network the native checker rejects is always a
/// disagreement. For a resource-safe plan (or one without resources) any strategy of the
/// temporal game keeps the bounds, so native DC must also win. For a plan not proven
/// resource-safe, native DC says nothing: the game may win (a controller that waits for
/// nature before using the resource) or lose.
pub fn resource_agreement(native: bool, resources: NativeResources, game: Verdict) -> Option<bool> {
    match (game, resources) {
        (Verdict::Unknown, _) => None,
        (Verdict::Winning, _) => Some(native),
        (Verdict::Losing, NativeResources::NotProven) => Some(true),
        (Verdict::Losing, _) => Some(!native),
    }
}

/// Native DC of an STNU in `semantics` (RUL⁻, cross-checked against Morris in tests).
pub fn native_dc(stnu: &Stnu, semantics: Semantics) -> Result<bool, VvError> {
    is_dc(stnu, Algorithm::Rul, semantics).map_err(|e| VvError::Native(e.to_string()))
}

/// Both routes on an STNU (the direct STNU → TGA encoding, one automaton per time point).
pub fn compare_stnu(
    stnu: &Stnu,
    semantics: Semantics,
    opts: &SolveOptions,
) -> Result<Agreement, VvError> {
    let model = GameNet::from_stnu(stnu, semantics)?.to_model()?;
    let game = solve_model(&model, opts)?;
    Ok(Agreement {
        native: native_dc(stnu, semantics)?,
        game,
        size: model.size,
    })
}

/// The game route on one plan ([`game_dc`]).
#[derive(Clone, Debug, serde::Serialize)]
pub struct GameDc {
    /// The verdict; [`Verdict::Unknown`] when a limit stopped the solver first.
    pub game: Verdict,
    /// Which limit left the verdict unknown: `states`, `time`, or `range` (a constant or a
    /// clock difference beyond tga's numeric range, issue #19's rule: never a bug).
    pub limit: Option<String>,
    /// Why nothing was solved: a contingent duration is unbounded (nature may wait forever:
    /// lost without a game), or the numeric range.
    pub note: Option<String>,
    /// Model size.
    pub size: ModelSize,
    /// Symbolic states stored by the solver.
    pub symbolic_states: usize,
    /// Encoding and solving time (µs).
    pub micros: u128,
    /// When losing: nature's spoiling moves, to `counter_depth` levels.
    pub counter: Option<tga::game::CounterStrategy>,
}

/// Judges `plan` by the game route alone in `semantics`, within `opts`; when lost, with the
/// counter-strategy (`counter_depth` levels; 0 for none).
pub fn game_dc(
    plan: &Plan,
    domain: &Domain,
    semantics: Semantics,
    opts: &SolveOptions,
    counter_depth: usize,
) -> Result<GameDc, VvError> {
    let t0 = Instant::now();
    let out_of_range = |size: ModelSize, why: String| GameDc {
        game: Verdict::Unknown,
        limit: Some("range".into()),
        note: Some(why),
        size,
        symbolic_states: 0,
        micros: t0.elapsed().as_micros(),
        counter: None,
    };
    let model = match GameNet::from_plan(plan, domain, semantics).and_then(|g| g.to_model()) {
        Ok(m) => m,
        Err(e @ crate::encode::EncodeError::Overflow(_)) => {
            return Ok(out_of_range(ModelSize::default(), e.to_string()))
        }
        Err(e @ crate::encode::EncodeError::UnboundedContingent(_)) => {
            return Ok(GameDc {
                game: Verdict::Losing,
                limit: None,
                note: Some(format!("not encoded: {e}")),
                size: ModelSize::default(),
                symbolic_states: 0,
                micros: t0.elapsed().as_micros(),
                counter: None,
            })
        }
        Err(e) => return Err(e.into()),
    };
    let (net, q) = compile(&model)?;
    let game = match solve(&net, &q, opts) {
        Ok(g) => g,
        Err(e) if e.is_range_limit() => return Ok(out_of_range(model.size, e.to_string())),
        Err(e) => return Err(VvError::Model(e.to_string())),
    };
    let states = game.stats().symbolic_states;
    let verdict = game.verdict();
    let limit = (verdict == Verdict::Unknown).then(|| {
        if states >= opts.max_states {
            "states".to_string()
        } else {
            "time".to_string()
        }
    });
    let counter = (counter_depth > 0)
        .then(|| game.counter_strategy(counter_depth))
        .flatten();
    Ok(GameDc {
        game: verdict,
        limit,
        note: None,
        size: model.size,
        symbolic_states: states,
        micros: t0.elapsed().as_micros(),
        counter,
    })
}

/// Plan execution validation of one plan, with times.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlanDc {
    /// Native verdict (`None` when a contingent link is unbounded: not an STNU).
    pub native: Option<bool>,
    /// Game verdict.
    pub game: Verdict,
    /// Model size.
    pub size: ModelSize,
    /// Encoding time (µs).
    pub encode_micros: u128,
    /// Native check time (µs).
    pub native_micros: u128,
    /// Game solving time, verdict only (µs).
    pub game_micros: u128,
    /// Strategy extraction time after solving (µs); 0 when losing.
    pub strategy_micros: u128,
    /// Symbolic states explored by the game.
    pub symbolic_states: usize,
    /// Time-optimal worst-case duration in input units (when asked and winning).
    pub optimal: Option<TimeBound>,
    /// Time-optimal search time (µs).
    pub optimal_micros: u128,
}

impl PlanDc {
    /// Both verdicts agree (a plan without resources, or a resource-safe one).
    pub fn agree(&self) -> bool {
        self.agree_with(NativeResources::Absent)
    }

    /// The verdicts are consistent given what is known of the plan's resources
    /// ([`resource_agreement`]).
    pub fn agree_with(&self, resources: NativeResources) -> bool {
        match (self.native, self.game) {
            (Some(n), g) => resource_agreement(n, resources, g) == Some(true),
            (None, Verdict::Losing) => true,
            _ => false,
        }
    }
}

/// Judges `plan` by both routes in `semantics`; `optimal` also runs the time-optimal search
/// (its bound is reported in game units divided by the encoding's scale, rounded up).
pub fn validate_plan(
    plan: &Plan,
    domain: &Domain,
    semantics: Semantics,
    optimal: bool,
    opts: &SolveOptions,
) -> Result<PlanDc, VvError> {
    let t0 = Instant::now();
    let g = GameNet::from_plan(plan, domain, semantics)?;
    let model = g.to_model()?;
    let encode_micros = t0.elapsed().as_micros();
    let t1 = Instant::now();
    let native = match plan.to_stnu().map_err(VvError::Native)? {
        Some(stnu) => Some(native_dc(&stnu, semantics)?),
        None => None,
    };
    let native_micros = t1.elapsed().as_micros();
    let (net, q) = compile(&model)?;
    let t2 = Instant::now();
    let game = solve(&net, &q, opts).map_err(|e| VvError::Model(e.to_string()))?;
    let game_micros = t2.elapsed().as_micros();
    let verdict = game.verdict();
    let t3 = Instant::now();
    if verdict == Verdict::Winning {
        let _ = game.strategy();
    }
    let strategy_micros = if verdict == Verdict::Winning {
        t3.elapsed().as_micros()
    } else {
        0
    };
    let symbolic_states = game.stats().symbolic_states;
    let (mut opt, mut optimal_micros) = (None, 0);
    if optimal && verdict == Verdict::Winning {
        let t4 = Instant::now();
        let r = solve_time_optimal(&net, &q, opts).map_err(|e| VvError::Model(e.to_string()))?;
        optimal_micros = t4.elapsed().as_micros();
        opt = r.optimal.map(|b| TimeBound {
            value: (b.value + g.scale - 1).div_euclid(g.scale),
            strict: b.strict && b.value % g.scale == 0,
        });
    }
    Ok(PlanDc {
        native,
        game: verdict,
        size: model.size,
        encode_micros,
        native_micros,
        game_micros,
        strategy_micros,
        symbolic_states,
        optimal: opt,
        optimal_micros,
    })
}

/// `plan` with its makespan bounded by `deadline`: the last token of every planned timeline
/// starts at most `deadline` after the origin (the plan duration that `keen::exec` measures:
/// each last token then holds until the horizon). A controller of the result is a controller
/// of `plan` that also guarantees that duration, whatever nature does.
pub fn with_makespan_deadline(plan: &Plan, deadline: i64) -> Plan {
    let mut bounded = plan.clone();
    let lasts = plan
        .timelines
        .iter()
        .filter(|t| !t.external)
        .filter_map(|t| t.tokens.last())
        .map(|t| t.start);
    for start in lasts {
        bounded.network.requirements.push(RequirementLink {
            from: TimePointId::ORIGIN,
            to: start,
            bounds: Interval::new(Bound::ZERO, Bound::Finite(deadline)),
        });
    }
    bounded
}

/// Largest makespan deadline the search tries (plan units).
const MAX_DEADLINE: i64 = 1 << 40;

/// The time-optimal worst-case makespan by the native route: the least integer `D` for which
/// [`with_makespan_deadline`]`(plan, D)` is dynamically controllable in `semantics` (DC is
/// monotone in `D`, so an exponential then a binary search finds it with a few dozen native
/// checks). `None` when `plan` itself is not DC (or not an STNU). The game route gives the
/// same value independently: its game is winning at `D` and losing at `D − 1`
/// (`tests/vv_rover.rs` checks it).
pub fn optimal_makespan(plan: &Plan, semantics: Semantics) -> Result<Option<i64>, VvError> {
    let dc = |p: &Plan| -> Result<bool, VvError> {
        match p.to_stnu().map_err(VvError::Native)? {
            Some(stnu) => native_dc(&stnu, semantics),
            None => Ok(false),
        }
    };
    if !dc(plan)? {
        return Ok(None);
    }
    let mut hi = 1i64;
    while !dc(&with_makespan_deadline(plan, hi))? {
        if hi >= MAX_DEADLINE {
            return Err(VvError::Native(format!(
                "no makespan deadline up to {MAX_DEADLINE} is controllable although the plan is DC"
            )));
        }
        hi *= 2;
    }
    // Invariant: `hi` is controllable, `lo` is not (or is the least candidate).
    let mut lo = if hi == 1 { 0 } else { hi / 2 };
    if lo == 0 && dc(&with_makespan_deadline(plan, 0))? {
        return Ok(Some(0));
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if dc(&with_makespan_deadline(plan, mid))? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}
