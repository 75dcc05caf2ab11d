//! Plan execution: the plan controller, the executive that runs it, and a simulator that
//! plays it against nature (DESIGN §6).
//!
//! Model. A [`Controller`] is a flexible plan plus *how* its controllable time points are
//! decided, one of two kinds, both answering the [`Executive`]'s two questions (record this
//! observation; what to do at this instant):
//! - [`ControllerKind::TgaStrategy`], the paper's controller: a winning strategy of the
//!   plan's timed game ([`crate::encode::GameNet::from_plan`] in the controller's semantics,
//!   solved by [`tga::game::solve`]). The executive keeps the concrete game state (locations, integers,
//!   one integer per clock, in ticks) up to date with every command and observation and asks
//!   the strategy "take this move now" or "wait"; a move of a Plan automaton is a command
//!   (start / end these tokens now). The game's Observer doubles as a monitor: any of its
//!   edges enabled means a plan constraint is broken.
//! - [`ControllerKind::StnuDispatcher`]: the real-time dispatcher of [`planner::temporal`]
//!   over the dispatchable form of the plan's STNU (Morris's algorithm in the controller's
//!   semantics).
//!
//! # Semantics
//! Every controller is built for one [`Semantics`] ([`Controller::semantics`], the file's
//! `semantics`): standard (a reaction to an observation comes strictly after it; the default)
//! or instantaneous (at the same instant, as in UPPAAL-TIGA's games). The semantics fixes
//! the tick grid and the observation delays, so a controller runs only under its own:
//! [`Controller::require_semantics`] refuses the other one (`keen simulate` and `keen
//! execute` with a `--semantics` that is not the controller's). Whatever the semantics, the
//! simulator checks every run against every constraint of the plan's own network.
//!
//! # Time
//! The executive counts integer *ticks*: [`Controller::ticks_per_unit`] ticks per plan unit
//! (in the standard semantics `2D + 1`, `D` the longest chain of contingent links, the grid
//! on which the ε of the standard semantics is exact; 1 with instantaneous reaction). Tick 0 is the plan's origin (`Plan::origin`). Observations
//! of the outside world are given in integer plan units ([`Executive::tick_of`] converts);
//! a command at tick `T` is executed at plan time `origin + T / k`: fractional plan times
//! only occur as reactions "just after" an observation.
//!
//! # controller.json
//! ```json
//! { "format": "keen-controller/1",
//!   "kind": { "type": "stnu_dispatcher", "form": "dynamic" },
//!   "semantics": "standard",
//!   "plan": { ... the plan JSON of `keen plan --out` ... } }
//! ```
//! `semantics` is `standard` or `instantaneous` (a file without it is standard: files
//! written before it existed were).
//! A strategy controller has `"kind": { "type": "tga_strategy" }` and a `game` member
//! ([`GameFile`]): `scale` (ticks per plan unit), `model` (the `.xta` text of the game),
//! `query`, `lanes` (for each Plan automaton its process name, the plan time points its
//! edges execute and its location names), `merged` (pairs `[point, with]`: a resource
//! activity's point that the game executes with another one; absent when none) and `strategy` (tga's JSON form of the winning
//! strategy: per discrete state, `locations`, `variables` and `rules` of `rank`, `zone`,
//! `action` `goal` / `wait` / `take` with the `transition`). Loading parses the model and
//! resolves every rule's zone and move against it; no solving.
//!
//! For a dispatcher, `form` is `dynamic` (the dispatchable form after a successful DC check: what
//! `keen synthesize` writes) or `naive` (the plan's own constraints without DC reasoning, to
//! show how a non-DC plan fails). Which token ends are controllable is the plan's
//! `controllability` (and its network's contingent links). Loading recomputes the
//! dispatchable form (deterministic) and refuses a `dynamic` controller whose plan is not DC.
//!
//! ```
//! use keen::exec::{rover_plan, Controller, Nature, simulate};
//! use keen::rover::RoverParams;
//! let plan = rover_plan(RoverParams { pictures: 1, windows: 1, flex: 10 }).unwrap();
//! let c = Controller::from_plan(plan).unwrap();
//! let report = simulate(&c, Nature::Random, 20, 7);
//! assert_eq!(report.violations, 0);
//! assert!(report.min > 0.0 && report.min <= report.max);
//! ```
//!
//! The strategy controller, on a plan whose timed game solves in milliseconds:
//! ```
//! use keen::exec::{drill_radio_plan, simulate, Controller, ControllerKind, Nature};
//! let (domain, plan) = drill_radio_plan((1, 3), 1, false).unwrap();
//! let c = Controller::from_strategy(plan, &domain, &Default::default()).unwrap();
//! assert_eq!(c.kind(), ControllerKind::TgaStrategy);
//! let again = Controller::from_json(&c.to_json()).unwrap();
//! assert_eq!(simulate(&again, Nature::Adversarial, 50, 1).violations, 0);
//! ```

mod executive;
mod protocol;
mod resources;
mod simulate;
mod strategy;

pub use strategy::{GameFile, LaneFile};

pub use protocol::{execute, execute_command, simulate_command, ExecuteError};

pub use executive::{Command, Executive, Observation, ObservationKind, Rejection, Step};
pub use simulate::{run_once, simulate, Nature, RunOutcome, SimulationReport};

use planner::plan::{Endpoint, Plan, TokenId};
use planner::temporal::{self, Conflict, Dispatchable, Semantics, Stnu, TimePointId};
use planner::time::PlanInterval;
use serde::{Deserialize, Serialize};

/// The format tag of controller.json.
pub const FORMAT: &str = "keen-controller/1";

/// Which dispatchable form an STNU dispatcher runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DispatchForm {
    /// The dispatchable form of a DC plan (waits and derived constraints).
    Dynamic,
    /// The plan's constraints only: what a naive executive dispatches.
    Naive,
}

/// How the controllable time points are decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ControllerKind {
    /// The real-time STNU dispatcher of [`planner::temporal`].
    StnuDispatcher {
        /// Which form it dispatches.
        form: DispatchForm,
    },
    /// A winning strategy of the plan's timed game (the file's `game`).
    TgaStrategy,
}

/// The file format of a controller.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// The controller kind.
    pub kind: ControllerKind,
    /// The semantics it was built for (absent: standard).
    #[serde(default)]
    pub semantics: Semantics,
    /// The plan it executes.
    pub plan: Plan,
    /// The timed game and its winning strategy, for [`ControllerKind::TgaStrategy`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub game: Option<GameFile>,
}

/// Why a controller cannot be built or loaded.
#[derive(Debug, thiserror::Error)]
pub enum ControllerError {
    /// Not valid controller JSON.
    #[error("controller JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Unknown format tag.
    #[error("unknown controller format `{0}` (expected `{FORMAT}`)")]
    Format(String),
    /// The plan is malformed.
    #[error("plan: {0}")]
    Plan(String),
    /// A contingent duration is unbounded: nature could wait forever.
    #[error("a contingent link of the plan has an infinite bound: not dynamically controllable")]
    Unbounded,
    /// The plan is not dynamically controllable.
    #[error("the plan is not dynamically controllable: conflict of value {} over {} edges", .0.value, .0.edges.len())]
    NotDc(Box<Conflict>),
    /// The temporal library failed (size limits, inconsistent input).
    #[error("temporal network: {0}")]
    Temporal(String),
    /// The timed game could not be built, solved or loaded.
    #[error("timed game: {0}")]
    Game(String),
    /// The plan's timed game has no winning strategy (`Losing`: not controllable) or the
    /// solver stopped at its limits (`Unknown`).
    #[error("the plan's timed game is {0:?} for the controller")]
    NotWinning(tga::game::Verdict),
    /// The controller was built for another semantics than the one asked.
    #[error("the controller was synthesized under the {built} semantics, not the {asked} one asked (--semantics {asked}): it runs only under its own; synthesize it again with --semantics {asked}, or run it with --semantics {built}")]
    Semantics {
        /// The controller's semantics.
        built: Semantics,
        /// The semantics asked.
        asked: Semantics,
    },
}

/// Who owns a time point: the tokens it starts and ends.
#[derive(Clone, Debug, Default)]
pub(crate) struct PointOwners {
    pub(crate) ends: Vec<TokenId>,
    pub(crate) starts: Vec<TokenId>,
}

/// A loaded, ready-to-run controller.
#[derive(Clone, Debug)]
pub struct Controller {
    file: ControllerFile,
    stnu: Stnu,
    form: Dispatchable,
    owners: Vec<PointOwners>,
    game: Option<Box<strategy::Game>>,
    /// Nature's points `(point, activation, min, max)`, ticks: what the executive watches.
    nature: Vec<(TimePointId, TimePointId, i64, i64)>,
}

impl Controller {
    /// The dispatcher over the dispatchable form of a DC plan, standard semantics
    /// ([`Controller::dispatcher`] in either); the conflict when not DC.
    pub fn from_plan(plan: Plan) -> Result<Self, ControllerError> {
        Self::dispatcher(plan, Semantics::Standard)
    }

    /// The dispatcher over the dispatchable form of a plan DC in `semantics`; the conflict
    /// when not DC.
    pub fn dispatcher(plan: Plan, semantics: Semantics) -> Result<Self, ControllerError> {
        Self::build(ControllerFile {
            format: FORMAT.into(),
            kind: ControllerKind::StnuDispatcher {
                form: DispatchForm::Dynamic,
            },
            semantics,
            plan,
            game: None,
        })
    }

    /// [`Controller::strategy`] in the standard semantics.
    pub fn from_strategy(
        plan: Plan,
        domain: &domain_lang::model::Domain,
        opts: &tga::game::SolveOptions,
    ) -> Result<Self, ControllerError> {
        Self::strategy(plan, domain, Semantics::Standard, opts)
    }

    /// The paper's controller: solves the plan's timed game ([`crate::encode`], in
    /// `semantics`) and keeps its winning strategy. `NotWinning` when the game is lost or the
    /// solver reaches `opts`' limits.
    pub fn strategy(
        plan: Plan,
        domain: &domain_lang::model::Domain,
        semantics: Semantics,
        opts: &tga::game::SolveOptions,
    ) -> Result<Self, ControllerError> {
        let g =
            crate::encode::GameNet::from_plan(&plan, domain, semantics).map_err(|e| match e {
                crate::encode::EncodeError::UnboundedContingent(_) => ControllerError::Unbounded,
                e => ControllerError::Game(e.to_string()),
            })?;
        let model = g
            .to_model()
            .map_err(|e| ControllerError::Game(e.to_string()))?;
        let sys = tga::xta::parse(&model.xta, "model.xta")
            .map_err(|e| ControllerError::Game(e.to_string()))?;
        let net =
            tga::model::Network::compile(&sys).map_err(|e| ControllerError::Game(e.to_string()))?;
        let q = tga::query::parse_query(&model.query, "model.q")
            .map_err(|e| ControllerError::Game(e.to_string()))?;
        let game =
            tga::game::solve(&net, &q, opts).map_err(|e| ControllerError::Game(e.to_string()))?;
        let Some(strategy) = game.strategy() else {
            return Err(ControllerError::NotWinning(game.verdict()));
        };
        Self::from_solved_game(plan, &g, &model, &strategy, semantics)
    }

    /// The strategy controller of a game solved elsewhere: `game` and `model` are
    /// [`crate::encode::GameNet::from_plan`] of `plan` in `semantics` and its
    /// [`crate::encode::GameNet::to_model`], `strategy` the winning strategy of that model's
    /// query. Saves solving again what a caller has solved already.
    pub fn from_solved_game(
        plan: Plan,
        game: &crate::encode::GameNet,
        model: &crate::encode::Model,
        strategy: &tga::game::Strategy,
        semantics: Semantics,
    ) -> Result<Self, ControllerError> {
        // The effect points of resource changes (`crate::encode`, *Resources*) are the game's
        // own, not the plan's: their moves are internal to the strategy.
        let n = plan.network.time_points.len();
        let lanes = game
            .lanes
            .iter()
            .filter(|l| l.points.iter().all(|&p| p < n))
            .map(|l| LaneFile {
                process: format!("L_{}", l.name),
                points: l.points.iter().map(|&p| p as u32).collect(),
                locations: l.locations.clone(),
            })
            .collect();
        Self::build(ControllerFile {
            format: FORMAT.into(),
            kind: ControllerKind::TgaStrategy,
            semantics,
            plan,
            game: Some(GameFile {
                scale: game.scale,
                model: model.xta.clone(),
                query: model.query.clone(),
                lanes,
                merged: game
                    .merged
                    .iter()
                    .map(|&(p, q)| [p as u32, q as u32])
                    .collect(),
                strategy: strategy.to_json(),
            }),
        })
    }

    /// The naive dispatcher (no DC reasoning), for any consistent plan.
    pub fn naive(plan: Plan) -> Result<Self, ControllerError> {
        Self::build(ControllerFile {
            format: FORMAT.into(),
            kind: ControllerKind::StnuDispatcher {
                form: DispatchForm::Naive,
            },
            semantics: Semantics::Standard,
            plan,
            game: None,
        })
    }

    /// Loads controller.json.
    pub fn from_json(text: &str) -> Result<Self, ControllerError> {
        let file: ControllerFile = serde_json::from_str(text)?;
        if file.format != FORMAT {
            return Err(ControllerError::Format(file.format));
        }
        Self::build(file)
    }

    /// controller.json text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.file).expect("controller serialises")
    }

    fn build(file: ControllerFile) -> Result<Self, ControllerError> {
        file.plan
            .check_well_formed()
            .map_err(|e| ControllerError::Plan(e.to_string()))?;
        let stnu = file
            .plan
            .to_stnu()
            .map_err(ControllerError::Plan)?
            .ok_or(ControllerError::Unbounded)?;
        let form = match file.kind {
            ControllerKind::StnuDispatcher {
                form: DispatchForm::Dynamic,
            } => temporal::dispatchable_with(&stnu, file.semantics)
                .map_err(|e| ControllerError::Temporal(e.to_string()))?
                .map_err(|c| ControllerError::NotDc(Box::new(c)))?,
            ControllerKind::StnuDispatcher {
                form: DispatchForm::Naive,
            }
            | ControllerKind::TgaStrategy => Dispatchable::without_check(&stnu, file.semantics)
                .map_err(|e| ControllerError::Temporal(e.to_string()))?,
        };
        let game = match (file.kind, &file.game) {
            (ControllerKind::TgaStrategy, Some(g)) => Some(Box::new(strategy::Game::load(
                &file.plan,
                g,
                file.semantics,
            )?)),
            (ControllerKind::TgaStrategy, None) => {
                return Err(ControllerError::Game(
                    "a tga_strategy controller needs its `game`".into(),
                ))
            }
            (_, Some(_)) => {
                return Err(ControllerError::Game(
                    "only a tga_strategy controller has a `game`".into(),
                ))
            }
            (_, None) => None,
        };
        let mut owners = vec![PointOwners::default(); file.plan.network.time_points.len()];
        for t in file.plan.tokens() {
            for (p, ends) in [(t.start, false), (t.end, true)] {
                let o = owners.get_mut(p.index()).ok_or_else(|| {
                    ControllerError::Plan(format!("token {} names an unknown time point", t.id.0))
                })?;
                if ends {
                    o.ends.push(t.id);
                } else {
                    o.starts.push(t.id);
                }
            }
        }
        let mut c = Controller {
            file,
            stnu,
            form,
            owners,
            game,
            nature: Vec::new(),
        };
        c.nature = (0..c.len())
            .map(|p| TimePointId(p as u32))
            .filter_map(|p| c.contingent_ticks(p).map(|(a, lo, hi)| (p, a, lo, hi)))
            .collect();
        Ok(c)
    }

    /// The plan.
    pub fn plan(&self) -> &Plan {
        &self.file.plan
    }

    /// The controller kind.
    pub fn kind(&self) -> ControllerKind {
        self.file.kind
    }

    /// The semantics it was built for.
    pub fn semantics(&self) -> Semantics {
        self.file.semantics
    }

    /// Refuses to run the controller under a semantics it was not built for (its ticks and
    /// observation delays are those of its own).
    pub fn require_semantics(&self, asked: Semantics) -> Result<(), ControllerError> {
        if asked == self.file.semantics {
            Ok(())
        } else {
            Err(ControllerError::Semantics {
                built: self.file.semantics,
                asked,
            })
        }
    }

    /// Ticks per plan unit.
    pub fn ticks_per_unit(&self) -> i64 {
        self.game
            .as_ref()
            .map_or_else(|| self.form.ticks_per_unit(), |g| g.scale())
    }

    /// Ticks between a contingent point's occurrence and its observation (0 if controllable).
    pub fn observation_delay(&self, p: TimePointId) -> i64 {
        match &self.game {
            Some(g) => g.delay(p),
            None => self.form.observation_delay(p),
        }
    }

    /// `(activation, min, max)` in ticks (observation to observation) if `p` is nature's.
    pub fn contingent_ticks(&self, p: TimePointId) -> Option<(TimePointId, i64, i64)> {
        match &self.game {
            Some(g) => g.contingent(p),
            None => self.form.contingent(p),
        }
    }

    /// For a strategy controller: the discrete states and rules of its strategy.
    pub fn strategy_size(&self) -> Option<(usize, usize)> {
        self.game.as_ref().map(|g| g.size())
    }

    /// For a strategy controller: the timed game's network.
    pub fn game_network(&self) -> Option<&tga::model::Network> {
        self.game.as_ref().map(|g| g.network())
    }

    /// The plan's STNU.
    pub fn stnu(&self) -> &Stnu {
        &self.stnu
    }

    /// The dispatchable form (of a strategy controller: the plan's own constraints, which
    /// its executive does not use).
    pub fn dispatchable(&self) -> &Dispatchable {
        &self.form
    }

    /// Number of time points of the plan.
    pub fn len(&self) -> usize {
        self.stnu.len()
    }

    /// Whether the plan has no time points.
    pub fn is_empty(&self) -> bool {
        self.stnu.is_empty()
    }

    /// A readable name of a plan time point: the tokens it ends and starts.
    pub fn point_name(&self, p: TimePointId) -> String {
        let Some(o) = self.owners.get(p.index()) else {
            return format!("t{}", p.0);
        };
        let tok = |id: &TokenId| {
            self.file.plan.token(*id).map_or(format!("#{}", id.0), |t| {
                format!("{}#{}", t.display_value(), id.0)
            })
        };
        let mut parts: Vec<String> = o
            .ends
            .iter()
            .map(|t| format!("end of {}", tok(t)))
            .collect();
        parts.extend(o.starts.iter().map(|t| format!("start of {}", tok(t))));
        if p.0 == 0 {
            parts.insert(0, "origin".into());
        }
        if parts.is_empty() {
            format!("t{}", p.0)
        } else {
            format!("t{} ({})", p.0, parts.join(", "))
        }
    }

    /// The plan time point of a token's start or end.
    pub fn point_of(&self, token: TokenId, end: Endpoint) -> Option<TimePointId> {
        let t = self.file.plan.token(token)?;
        Some(TimePointId(match end {
            Endpoint::Start => t.start.0,
            Endpoint::End => t.end.0,
        }))
    }

    /// The constraints of the plan's own network that a real-time schedule (ticks, one per
    /// plan time point) violates, and the resource bounds it breaks (levels after all the
    /// events of each tick): checked independently of the dispatcher and of the game.
    pub fn violations_of(&self, schedule: &[Option<i64>]) -> Vec<String> {
        let k = i128::from(self.ticks_per_unit());
        let net = &self.file.plan.network;
        let mut out = Vec::new();
        for (i, t) in schedule.iter().enumerate() {
            if t.is_none() {
                out.push(format!(
                    "{} never happened",
                    self.point_name(TimePointId(i as u32))
                ));
            }
        }
        let links = net
            .requirements
            .iter()
            .map(|l| (l.from, l.to, l.bounds, "requirement"))
            .chain(
                net.contingents
                    .iter()
                    .map(|l| (l.activation, l.contingent, l.bounds, "contingent duration")),
            );
        for (from, to, b, what) in links {
            let (Some(Some(a)), Some(Some(c))) =
                (schedule.get(from.index()), schedule.get(to.index()))
            else {
                continue;
            };
            let d = i128::from(*c) - i128::from(*a);
            let lo_bad = b.lb.as_finite().is_some_and(|l| d < k * i128::from(l));
            let hi_bad = b.ub.as_finite().is_some_and(|u| d > k * i128::from(u));
            if lo_bad || hi_bad {
                out.push(format!(
                    "{what} {} -> {} in {} violated: {} - {} = {}",
                    self.point_name(TimePointId(from.0)),
                    self.point_name(TimePointId(to.0)),
                    PlanInterval(b),
                    units(*c, k as i64),
                    units(*a, k as i64),
                    units_i128(d, k)
                ));
            }
        }
        out.extend(resources::violations(&self.file.plan, schedule, k as i64));
        out
    }
}

/// A tick count as plan units, exact when it is a whole number.
pub(crate) fn units(ticks: i64, k: i64) -> String {
    units_i128(i128::from(ticks), i128::from(k))
}

fn units_i128(ticks: i128, k: i128) -> String {
    if ticks % k == 0 {
        format!("{}", ticks / k)
    } else {
        format!("{:.3}", ticks as f64 / k as f64)
    }
}

/// `keen synthesize`: validate the plan against its domain and problem, check DC natively
/// (standard semantics), and build the STNU dispatcher. Exit 1 with the conflict when the
/// plan is not DC.
pub fn synthesize_command(
    domain: &std::path::Path,
    problem: &std::path::Path,
    plan: &std::path::Path,
    out: &std::path::Path,
) -> crate::plan_cmd::CommandOutput {
    synthesize_kind_command(domain, problem, plan, out, None, Semantics::Standard)
}

/// `keen synthesize [--kind strategy] [--semantics S]`: like [`synthesize_command`], in
/// `semantics` (which controller.json records); with `strategy` options, solves the plan's
/// timed game within them and writes the strategy controller instead (exit 1 when the game
/// is lost, 3 when the solver stops at its limits).
pub fn synthesize_kind_command(
    domain: &std::path::Path,
    problem: &std::path::Path,
    plan: &std::path::Path,
    out: &std::path::Path,
    strategy: Option<&tga::game::SolveOptions>,
    semantics: Semantics,
) -> crate::plan_cmd::CommandOutput {
    use crate::exit;
    use crate::plan_cmd::CommandOutput;
    let fail = |code, stderr: String| CommandOutput {
        code,
        stdout: String::new(),
        stderr,
    };
    let (d, p, plan_v) = match crate::plan_cmd::load_plan(domain, problem, plan) {
        Ok(x) => x,
        Err(e) => return fail(exit::INPUT, e),
    };
    let report = planner::validate::validate(&d, &p, &plan_v);
    if !report.is_valid() {
        return fail(
            exit::NEGATIVE,
            format!("error: the plan is not valid for this domain and problem:\n{report}"),
        );
    }
    let built = match strategy {
        Some(opts) => Controller::strategy(plan_v, &d, semantics, opts),
        None => Controller::dispatcher(plan_v, semantics),
    };
    match built {
        Ok(c) => {
            if let Err(e) = std::fs::write(out, c.to_json()) {
                return fail(
                    exit::INPUT,
                    format!("error: cannot write {}: {e}\n", out.display()),
                );
            }
            let what = match c.strategy_size() {
                Some((states, rules)) => format!(
                    "winning strategy of the plan's timed game ({} time points, {states} discrete states, {rules} rules, {} ticks per unit)",
                    c.len(),
                    c.ticks_per_unit()
                ),
                None => format!(
                    "STNU dispatcher over the dispatchable form ({} time points, {} constraints, {} waits, {} ticks per unit)",
                    c.len(),
                    c.form.edges().len(),
                    c.form.waits().len(),
                    c.ticks_per_unit()
                ),
            };
            CommandOutput {
                code: exit::OK,
                stdout: format!(
                    "controller: {what}, {semantics} semantics, written to {}\n",
                    out.display()
                ),
                stderr: String::new(),
            }
        }
        Err(ControllerError::NotWinning(v)) => fail(
            if v == tga::game::Verdict::Unknown {
                exit::LIMIT
            } else {
                exit::NEGATIVE
            },
            format!(
                "{} ({semantics} semantics)\n",
                ControllerError::NotWinning(v)
            ),
        ),
        Err(ControllerError::NotDc(conflict)) => {
            let mut s = format!(
                "not dynamically controllable ({semantics} semantics): conflict cycle of value {}\n",
                conflict.value
            );
            for e in &conflict.edges {
                s.push_str(&format!(
                    "  t{} -> t{}  weight {}  ({:?}, {:?})\n",
                    e.from.0, e.to.0, e.weight, e.case, e.link
                ));
            }
            fail(exit::NEGATIVE, s)
        }
        Err(ControllerError::Unbounded) => fail(
            exit::NEGATIVE,
            format!(
                "not dynamically controllable ({semantics} semantics): {}\n",
                ControllerError::Unbounded
            ),
        ),
        Err(e) => fail(exit::INPUT, format!("error: {e}\n")),
    }
}

/// A DC plan for one instance of the rover family (generated, planned with the default
/// search options): the instances the tests and benches run.
pub fn rover_plan(params: crate::rover::RoverParams) -> Result<Plan, String> {
    rover_instance(params).map(|(_, plan)| plan)
}

/// [`rover_plan`] with the instance's domain (which the timed game's StateVars need).
pub fn rover_instance(
    params: crate::rover::RoverParams,
) -> Result<(domain_lang::model::Domain, Plan), String> {
    let inst = crate::rover::generate(params).map_err(|e| e.to_string())?;
    let a = domain_lang::lower::analyze(&inst.domain_text, Some(&inst.problem_text));
    let (Some(d), Some(p)) = (a.domain, a.problem) else {
        return Err(format!(
            "{}: the generated instance does not analyse",
            inst.name
        ));
    };
    match planner::search::plan(&d, &p, &planner::search::Options::default())
        .map_err(|e| e.to_string())?
    {
        planner::search::Outcome::Found { plan, .. } => Ok((d, *plan)),
        _ => Err(format!("{}: no DC plan", inst.name)),
    }
}

/// The domain and problem texts of [`drill_radio_plan`]'s instance (for tests of the
/// command line, which read files).
pub fn drill_radio_texts(after: (i64, i64), sends: usize) -> (String, String) {
    let (lo, hi) = after;
    let domain = format!(
        "DOMAIN DRILL_RADIO {{
  TEMPORAL_MODULE temporal_module = [0, 200], 200;
  COMP_TYPE SingletonStateVariable DrillType (Idle(), Drilling()) {{
    VALUE Idle() [1, +INF] MEETS {{ Drilling(); }}
    VALUE <u> Drilling() [5, 10] MEETS {{ Idle(); }}
  }}
  COMP_TYPE SingletonStateVariable RadioType (Quiet(), Sending()) {{
    VALUE Quiet() [1, +INF] MEETS {{ Sending(); }}
    VALUE <u> Sending() [2, 4] MEETS {{ Quiet(); }}
  }}
  COMPONENT Drill {{FLEXIBLE drill(primitive)}} : DrillType;
  COMPONENT Radio {{FLEXIBLE radio(primitive)}} : RadioType;
  SYNCHRONIZE Radio.radio {{
    VALUE Sending() {{
      cd0 Drill.drill.Drilling();
      AFTER [{lo}, {hi}] cd0;
    }}
  }}
}}
"
    );
    let mut problem = String::from(
        "PROBLEM DRILL_RADIO_1 (DOMAIN DRILL_RADIO) {
  d0 <fact> Drill.drill.Idle() AT [0, 0] [1, +INF] [1, +INF];
  r0 <fact> Radio.radio.Quiet() AT [0, 0] [1, +INF] [1, +INF];
",
    );
    for i in 0..sends {
        problem.push_str(&format!(
            "  g{i} <goal> Radio.radio.Sending() AT [0, +INF] [1, +INF] [1, +INF];\n"
        ));
        if i > 0 {
            problem.push_str(&format!("  g{} BEFORE [0, +INF] g{i};\n", i - 1));
        }
    }
    problem.push_str("}\n");
    (domain, problem)
}

/// A small plan whose timed game solves in milliseconds (for tests, benches and examples of
/// the strategy controller): a drill (uncontrollable drilling, 5–10) and a radio sending
/// `sends` times (uncontrollable, 2–4 each), each sending starting `after = [lo, hi]` after the
/// end of a drilling ([`drill_radio_texts`]). `[0, 0]` asks for a reaction at the very instant
/// of an observation: dynamically controllable only with instantaneous reaction. The first
/// plan found when `any_plan`, else the first DC one in the standard semantics.
pub fn drill_radio_plan(
    after: (i64, i64),
    sends: usize,
    any_plan: bool,
) -> Result<(domain_lang::model::Domain, Plan), String> {
    let (domain, problem) = drill_radio_texts(after, sends);
    let a = domain_lang::lower::analyze(&domain, Some(&problem));
    let (Some(d), Some(p)) = (a.domain, a.problem) else {
        return Err("the drill/radio instance does not analyse".into());
    };
    let opts = planner::search::Options {
        allow_non_dc: any_plan,
        ..Default::default()
    };
    match planner::search::plan(&d, &p, &opts).map_err(|e| e.to_string())? {
        planner::search::Outcome::Found { plan, .. } => Ok((d, *plan)),
        _ => Err(format!("drill/radio {after:?} x{sends}: no plan")),
    }
}
