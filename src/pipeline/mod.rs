//! The whole of keen in one call: domain and problem files in, a verified plan, its dynamic
//! controllability by two independent routes, its controller and simulated executions out.
//!
//! # Stages
//!
//! [`Pipeline::run`] goes through the [`Stage`]s in order and stops at the first that cannot
//! hand anything on (or at [`PipelineOptions::only`]):
//!
//! | stage | does | stops the pipeline when |
//! |---|---|---|
//! | `parse` | reads both texts, syntax | a syntax error (exit 2, `file:line:col`) |
//! | `check` | resolves, lowers and validates the model | a semantic error (exit 2) |
//! | `plan` | [`planner::search::plan`] under `plan_timeout` / `node_limit` | no plan (1), a limit (3), an unsupported construct (2) |
//! | `verify` | the independent validator [`planner::validate`] | the plan is rejected (1: a planner bug) |
//! | `dc_native` | RUL⁻ on the plan's STNU in [`PipelineOptions::semantics`], with the conflict when not DC | — |
//! | `dc_game` | the plan as a timed game ([`crate::encode`]) solved by [`tga::game`] under `game_timeout` / `max_states` | the routes *disagree* (1: a bug) |
//! | `optimal` | with [`PipelineOptions::optimal`] and a DC plan: the time-optimal makespan `D` (native), confirmed by the game (winning at `D`, losing at `D − 1`), and the controller of the plan bounded by `D` | routes disagree (1) |
//! | `controller` | the game's winning strategy of `dc_game` ([`crate::exec::Controller::from_solved_game`], no second solve) when the game won, else the STNU dispatcher ([`crate::exec::Controller::from_plan`]) | native verdict not DC (1) |
//! | `simulate` | `runs` seeded runs against random nature, plus latest and adversarial nature | a violation (1: a bug) |
//!
//! Every DC judgement (the planner's leaf check, both routes, the time-optimal search), the
//! controller and its simulations are in one [`Semantics`], [`PipelineOptions::semantics`]:
//! standard by default, instantaneous reaction on request (UPPAAL-TIGA's games, the paper's
//! setting). The report names it (`options.semantics` in JSON, a line of its own in text and
//! Markdown), and controller.json records it.
//!
//! The game route may be *undecided* within its limits (today it is on rover plans): the
//! report then says "game DC: unknown within limits (N states, T s)" and the native verdict
//! alone decides and the controller is the native route's STNU dispatcher. When the game wins,
//! the controller is its winning strategy (the paper's controller; [`ControllerChoice`] can ask
//! for the dispatcher instead). When both routes decide and disagree, that is a bug in one of
//! them, reported in [`PipelineReport::errors`] with exit 1.
//!
//! With [`PipelineOptions::optimal`] the controller written and simulated is the time-optimal
//! one: the plan's makespan (the start of every planned timeline's last token) is bounded by
//! its least controllable value `D` ([`crate::vv::with_makespan_deadline`]), and the
//! controller of that bounded plan (the game's strategy, or the STNU dispatcher) guarantees
//! `D` against every nature.
//!
//! # Exit codes ([`crate::exit`])
//! 0: the last stage asked for succeeded (by default: plan found and controller synthesized);
//! 1: no plan, not controllable, or a cross-check failed; 2: bad input; 3: a planning limit.
//!
//! # Data and rendering
//! A [`PipelineReport`] is plain data (serde `Serialize`); [`render_text`] and
//! [`render_markdown`] print it, `serde_json` gives the JSON. Every wall-clock measure is in
//! [`PipelineReport::timings`], so two runs with the same inputs and seeds give equal
//! reports once `timings` is removed — unless a *wall-clock* limit decided a stage (the
//! planner's `plan_timeout`, the game's `game_timeout`): state and node limits are
//! deterministic.
//!
//! ```no_run
//! use keen::pipeline::{Pipeline, PipelineOptions};
//! let report = Pipeline::new(PipelineOptions::default())
//!     .run("rover.ddl".as_ref(), "rover.pdl".as_ref())
//!     .unwrap();
//! print!("{}", keen::pipeline::render_text(&report));
//! std::process::exit(report.exit_code().into());
//! ```

mod render;

pub use render::{render_markdown, render_text};

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use domain_lang::diagnostic::Diagnostic;
use domain_lang::lower::analyze;
use domain_lang::model::{Domain, Problem};
use domain_lang::source::SourceFile;
use indexmap::IndexMap;
use planner::plan::Plan;
use planner::search::{self, Outcome};
use planner::temporal::{self, Algorithm, Conflict, Semantics};
use planner::validate::{validate, Violation};
use serde::Serialize;
use tga::game::{SolveOptions, TimeBound, Verdict};

use crate::encode::{GameNet, ModelSize};
use crate::exec::{self, Controller, ControllerError, ControllerKind, Nature, SimulationReport};
use crate::exit;

/// The format tag of the JSON report.
pub const FORMAT: &str = "keen-pipeline/1";

/// Where to stop early.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Only {
    /// After planning.
    Plan,
    /// After the independent validator.
    Verify,
    /// After both DC routes (and `optimal` when asked).
    Dc,
}

/// What the pipeline does and within which limits.
#[derive(Clone, Debug, Serialize)]
pub struct PipelineOptions {
    /// Search seed: 0 keeps the heuristic order, others shuffle ties deterministically.
    pub seed: u64,
    /// Wall-clock limit of the planning stage.
    #[serde(serialize_with = "ser_secs")]
    pub plan_timeout: Option<Duration>,
    /// Limit on search nodes of the planning stage.
    pub node_limit: Option<u64>,
    /// Accept a consistent plan that is not dynamically controllable (the pipeline then stops
    /// after the DC stages with exit 1: there is no controller to synthesize).
    pub allow_non_dc: bool,
    /// Run the game route at all.
    pub game: bool,
    /// Wall-clock limit of one game solve (the time-optimal search solves several games, each
    /// under this limit). A safety net: by default `max_states` is what stops an undecided
    /// game, so that the report is deterministic.
    #[serde(serialize_with = "ser_secs")]
    pub game_timeout: Option<Duration>,
    /// Limit on symbolic states of one game solve (the default, 20,000, is a few seconds on
    /// the largest rover plans).
    pub max_states: usize,
    /// Search the time-optimal makespan and make the controller the time-optimal one.
    pub optimal: bool,
    /// With `optimal`: also solve the game one unit below the optimum, which must be losing
    /// (the game's confirmation that no smaller makespan can be guaranteed). Losing games are
    /// the solver's hardest; a benchmark may skip this cross-check.
    pub optimal_cross_check: bool,
    /// Simulated runs against random nature (the same number again against the adversary).
    pub runs: usize,
    /// Seed of the simulations.
    pub sim_seed: u64,
    /// Stop after this stage.
    pub only: Option<Only>,
    /// Which controller to synthesize.
    pub controller: ControllerChoice,
    /// When the controller may react to an observation, in every stage from planning on.
    pub semantics: Semantics,
    /// Plan every timeline from the origin to the horizon
    /// ([`search::Options::complete_timelines`]); by default heads and tails stay open.
    pub complete_timelines: bool,
}

/// Which controller the pipeline synthesizes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerChoice {
    /// The game's winning strategy when the game route won, else the STNU dispatcher.
    #[default]
    Auto,
    /// Always the STNU dispatcher of the native route.
    Dispatcher,
}

/// A limit as seconds in the JSON report (`null`: none).
fn ser_secs<S: serde::Serializer>(d: &Option<Duration>, s: S) -> Result<S::Ok, S::Error> {
    match d {
        Some(d) => s.serialize_some(&d.as_secs_f64()),
        None => s.serialize_none(),
    }
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions {
            seed: 0,
            plan_timeout: Some(Duration::from_secs(60)),
            node_limit: None,
            allow_non_dc: false,
            game: true,
            game_timeout: Some(Duration::from_secs(10)),
            max_states: 20_000,
            optimal: false,
            optimal_cross_check: true,
            runs: 20,
            sim_seed: 1,
            only: None,
            controller: ControllerChoice::Auto,
            semantics: Semantics::Standard,
            complete_timelines: false,
        }
    }
}

/// The pipeline with its options; [`Pipeline::run`] may be called any number of times.
#[derive(Clone, Debug, Default)]
pub struct Pipeline {
    options: PipelineOptions,
}

/// Why the pipeline produced no report.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// An input file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An output file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An input file is too large to address (spans are 32-bit).
    #[error("{} is too large ({size} bytes; at most 4 GiB)", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: usize,
    },
}

impl PipelineError {
    /// Exit code: always [`exit::INPUT`].
    pub fn exit_code(&self) -> u8 {
        exit::INPUT
    }
}

/// The stages, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Read and parse.
    Parse,
    /// Resolve, lower, validate the model.
    Check,
    /// Plan.
    Plan,
    /// Independent validation of the plan.
    Verify,
    /// Native DC check.
    DcNative,
    /// Game DC check.
    DcGame,
    /// Time-optimal strategy.
    Optimal,
    /// Controller synthesis.
    Controller,
    /// Simulated executions.
    Simulate,
}

impl Stage {
    /// The stage's name as in the JSON report.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Parse => "parse",
            Stage::Check => "check",
            Stage::Plan => "plan",
            Stage::Verify => "verify",
            Stage::DcNative => "dc_native",
            Stage::DcGame => "dc_game",
            Stage::Optimal => "optimal",
            Stage::Controller => "controller",
            Stage::Simulate => "simulate",
        }
    }
}

/// How a stage ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StageStatus {
    /// Succeeded, positive verdict.
    Ok,
    /// A negative verdict (no plan, not DC, not winning).
    Negative,
    /// The input is at fault.
    InputError,
    /// A limit stopped it before an answer.
    Limit,
    /// A cross-check failed: a bug in keen.
    Bug,
    /// Not run, with the reason in the summary.
    Skipped,
}

/// One stage's outcome (its time is in [`Timings::stages`]).
#[derive(Clone, Debug, Serialize)]
pub struct StageRecord {
    /// Which stage.
    pub stage: Stage,
    /// How it ended.
    pub status: StageStatus,
    /// One line for humans.
    pub summary: String,
}

/// A diagnostic of the parse or check stage, located.
#[derive(Clone, Debug, Serialize)]
pub struct DiagnosticRecord {
    /// The file as named.
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
    /// `error` or `warning`.
    pub severity: String,
    /// Stable code (`E0209`).
    pub code: String,
    /// The message.
    pub message: String,
}

/// Search effort (no times: those are in [`Timings`]).
#[derive(Clone, Debug, Serialize)]
pub struct SearchStats {
    /// Search nodes visited.
    pub nodes: u64,
    /// Failed branches.
    pub backtracks: u64,
    /// Candidate plans checked for DC.
    pub dc_checks: u64,
    /// Candidates that were not DC.
    pub dc_failures: u64,
}

impl From<&search::Stats> for SearchStats {
    fn from(s: &search::Stats) -> Self {
        SearchStats {
            nodes: s.nodes,
            backtracks: s.backtracks,
            dc_checks: s.dc_checks,
            dc_failures: s.dc_failures,
        }
    }
}

/// What planning found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// A plan.
    Found,
    /// The search space is exhausted: no (DC) plan.
    NoPlan,
    /// A limit stopped the search.
    Limit,
}

/// The planning stage.
#[derive(Clone, Debug, Serialize)]
pub struct PlanRecord {
    /// Outcome.
    pub status: PlanStatus,
    /// Why there is no plan, or which limit.
    pub reason: Option<String>,
    /// The planner's own DC verdict on the plan.
    pub planner_dc: Option<bool>,
    /// Search effort.
    pub stats: SearchStats,
    /// Tokens of the plan.
    pub tokens: usize,
    /// Time points of its network.
    pub time_points: usize,
    /// The plan (planner/PLAN_FORMAT.md).
    pub plan: Option<Plan>,
}

impl PlanRecord {
    /// The record of a search that ended without a plan (`status`), and why.
    fn without_plan(status: PlanStatus, reason: &str, stats: &search::Stats) -> Self {
        PlanRecord {
            status,
            reason: Some(reason.into()),
            planner_dc: None,
            stats: SearchStats::from(stats),
            tokens: 0,
            time_points: 0,
            plan: None,
        }
    }
}

/// The independent validator's verdict.
#[derive(Clone, Debug, Serialize)]
pub struct ValidationRecord {
    /// No violation.
    pub valid: bool,
    /// Every violation.
    pub violations: Vec<Violation>,
}

/// The native DC check.
#[derive(Clone, Debug, Serialize)]
pub struct NativeDcRecord {
    /// The verdict (`false` also when a contingent duration is unbounded).
    pub dynamically_controllable: bool,
    /// Every contingent duration is bounded (the network is an STNU).
    pub bounded: bool,
    /// `rul` (RUL⁻).
    pub algorithm: Algorithm,
    /// The pipeline's semantics ([`PipelineOptions::semantics`]).
    pub semantics: Semantics,
    /// Edges the algorithm derived.
    pub derived_edges: usize,
    /// Why not DC: a semi-reducible negative cycle of original links.
    pub conflict: Option<Conflict>,
    /// The same conflict in the domain's terms (tokens, what made each link, domain units).
    pub explanation: Option<crate::explain::NativeExplanation>,
}

/// The game DC check.
#[derive(Clone, Debug, Serialize)]
pub struct GameDcRecord {
    /// Size of the generated model.
    pub model: ModelSize,
    /// The game's verdict (`unknown` when a limit stopped it).
    pub verdict: Verdict,
    /// Which limit stopped it (`states`, `time`, or `range`: the game leaves tga's numeric
    /// range), when unknown.
    pub limit: Option<String>,
    /// Symbolic states explored.
    pub states: usize,
    /// Whether it agrees with the native verdict (`None` when undecided).
    pub agrees: Option<bool>,
}

/// The time-optimal search.
#[derive(Clone, Debug, Serialize)]
pub struct OptimalRecord {
    /// The game's verdict on the plan bounded by the optimal makespan (`unknown` when a limit
    /// stopped it): winning when the routes agree.
    pub verdict: Verdict,
    /// The game's verdict one unit below the optimum: losing when the routes agree (`None`
    /// when [`PipelineOptions::optimal_cross_check`] is off).
    pub below: Option<Verdict>,
    /// Whether the game confirms the native optimum (`None` when a game is undecided).
    pub agrees: Option<bool>,
    /// The time-optimal worst-case makespan, plan units: the least `D` such that a controller
    /// guarantees, against every nature, that the last token of every planned timeline starts
    /// by `D` (the plan duration the simulator measures). Found by the native checker.
    pub worst_case: Option<TimeBound>,
    /// The same bound exactly, in game ticks (`scale` per plan unit).
    pub worst_case_ticks: Option<TimeBound>,
    /// Game ticks per plan unit (`2D + 1` in the standard semantics, 1 with instantaneous
    /// reaction).
    pub scale: i64,
}

/// The synthesized controller.
#[derive(Clone, Debug, Serialize)]
pub struct ControllerRecord {
    /// Its kind.
    pub kind: ControllerKind,
    /// Which DC route it comes from (`native` or `game`).
    pub route: String,
    /// Time points it schedules.
    pub time_points: usize,
    /// Constraints of its dispatchable form (for a strategy: of the plan's own network, which
    /// the executive checks observations against).
    pub constraints: usize,
    /// Wait constraints of its dispatchable form (none for a strategy).
    pub waits: usize,
    /// Executive ticks per plan unit.
    pub ticks_per_unit: i64,
    /// Size of controller.json.
    pub bytes: usize,
    /// For a strategy: its discrete states.
    pub strategy_states: Option<usize>,
    /// For a strategy: its rules (zones with an action).
    pub strategy_rules: Option<usize>,
}

/// The simulated executions.
#[derive(Clone, Debug, Serialize)]
pub struct SimulationRecord {
    /// `runs` runs against random nature: the expected duration.
    pub random: SimulationReport,
    /// One run with every contingent duration at its maximum.
    pub latest: SimulationReport,
    /// `runs` runs against the adversary (a search for a losing run).
    pub adversarial: SimulationReport,
    /// Runs with a violation over all three batches.
    pub violations: usize,
    /// The longest duration observed over all runs.
    pub worst_observed: f64,
    /// A bound no execution can exceed: the latest start allowed by the plan's windows for
    /// the last token of each planned timeline (`None` when unbounded).
    pub worst_bound: Option<i64>,
}

/// Wall-clock measures, apart from the data so that reports compare without them.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Timings {
    /// Seconds per stage run, in order.
    pub stages: IndexMap<Stage, f64>,
    /// Of `dc_game`: seconds encoding the plan into the model text.
    pub game_encode: Option<f64>,
    /// Of `dc_game`: seconds solving the game.
    pub game_solve: Option<f64>,
    /// Seconds from start to end.
    pub total: f64,
}

/// Texts the report can write to a directory ([`PipelineReport::write_dir`]); not part of
/// the JSON report.
#[derive(Clone, Debug, Default)]
pub struct Artifacts {
    /// plan.json.
    pub plan_json: Option<String>,
    /// model.xta.
    pub model_xta: Option<String>,
    /// model.q (one query line).
    pub model_q: Option<String>,
    /// controller.json.
    pub controller_json: Option<String>,
}

/// Everything the pipeline found.
#[derive(Clone, Debug, Serialize)]
pub struct PipelineReport {
    /// Always [`FORMAT`].
    pub format: &'static str,
    /// The domain file as named.
    pub domain_file: String,
    /// The problem file as named.
    pub problem_file: String,
    /// The options it ran with.
    pub options: PipelineOptions,
    /// The stages run, in order.
    pub stages: Vec<StageRecord>,
    /// Parse and check diagnostics (warnings too).
    pub diagnostics: Vec<DiagnosticRecord>,
    /// The diagnostics rendered with the source lines, for text output.
    #[serde(skip)]
    pub diagnostics_text: String,
    /// Planning.
    pub plan: Option<PlanRecord>,
    /// Independent validation.
    pub validation: Option<ValidationRecord>,
    /// Native DC.
    pub native_dc: Option<NativeDcRecord>,
    /// Game DC.
    pub game_dc: Option<GameDcRecord>,
    /// Time-optimal search.
    pub optimal: Option<OptimalRecord>,
    /// Controller.
    pub controller: Option<ControllerRecord>,
    /// Simulations.
    pub simulation: Option<SimulationRecord>,
    /// Loud messages: cross-checks that failed (bugs), never hidden.
    pub errors: Vec<String>,
    /// The process exit code ([`crate::exit`]).
    pub exit_code: u8,
    /// Wall-clock measures.
    pub timings: Timings,
    /// Files to write.
    #[serde(skip)]
    pub artifacts: Artifacts,
}

impl PipelineReport {
    /// The exit code ([`crate::exit`]).
    pub fn exit_code(&self) -> u8 {
        self.exit_code
    }

    /// The record of a stage, if it ran.
    pub fn stage(&self, stage: Stage) -> Option<&StageRecord> {
        self.stages.iter().find(|s| s.stage == stage)
    }

    /// Seconds a stage took, if it ran.
    pub fn seconds(&self, stage: Stage) -> Option<f64> {
        self.timings.stages.get(&stage).copied()
    }

    /// The plan, when one was found.
    pub fn found_plan(&self) -> Option<&Plan> {
        self.plan.as_ref().and_then(|p| p.plan.as_ref())
    }

    /// The JSON report.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("the report serialises")
    }

    /// Writes what exists of plan.json, model.xta, model.xml, model.q, controller.json, and
    /// always report.md, into `dir` (created if missing); the files written.
    pub fn write_dir(&self, dir: &Path) -> Result<Vec<PathBuf>, PipelineError> {
        std::fs::create_dir_all(dir).map_err(|source| PipelineError::Write {
            path: dir.to_path_buf(),
            source,
        })?;
        let a = &self.artifacts;
        let xml = match (&a.model_xta, &a.model_q) {
            (Some(xta), Some(q)) => Some(model_xml(xta, q)),
            _ => None,
        };
        let files = [
            ("plan.json", a.plan_json.clone()),
            ("model.xta", a.model_xta.clone()),
            ("model.xml", xml),
            ("model.q", a.model_q.clone()),
            ("controller.json", a.controller_json.clone()),
            ("report.md", Some(render_markdown(self))),
        ];
        let mut written = Vec::new();
        for (name, text) in files {
            let Some(text) = text else { continue };
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|source| PipelineError::Write {
                path: path.clone(),
                source,
            })?;
            written.push(path);
        }
        Ok(written)
    }
}

/// The UPPAAL `.xml` of a generated model. The text was produced and parsed back by the game
/// stage, so failing here is a bug of [`crate::encode`]; the message goes into the file.
fn model_xml(xta: &str, q: &str) -> String {
    let sys = tga::xta::parse(xta, "model.xta");
    let items = tga::query::parse(q, "model.q");
    match (sys, items) {
        (Ok(sys), Ok(items)) => tga::xml::print(&sys, &items),
        (Err(e), _) => format!("<!-- keen bug: model.xta does not parse back: {e} -->\n"),
        (_, Err(e)) => format!("<!-- keen bug: model.q does not parse back: {e} -->\n"),
    }
}

fn read(path: &Path) -> Result<SourceFile, PipelineError> {
    let bytes = std::fs::read(path).map_err(|source| PipelineError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if u32::try_from(bytes.len()).is_err() {
        return Err(PipelineError::TooLarge {
            path: path.to_path_buf(),
            size: bytes.len(),
        });
    }
    Ok(SourceFile::new(
        path.display().to_string(),
        // As `keen check` reads it (crate::check): UTF-8, else Mac OS Roman.
        domain_lang::source::decode(&bytes).0,
    ))
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

/// The report under construction, with the stage clock.
struct Run<'o> {
    report: PipelineReport,
    opts: &'o PipelineOptions,
    /// The winning game of `dc_game` (its encoding and strategy), kept so that the controller
    /// stage need not solve it a second time.
    won: Option<(GameNet, crate::encode::Model, tga::game::Strategy)>,
    /// The time-optimal controller of the `optimal` stage and its route, which replaces the
    /// plain one.
    optimal_controller: Option<(Controller, &'static str)>,
    /// Told each stage as it begins (progress displays).
    on_stage: Option<&'o dyn Fn(Stage)>,
    started: Instant,
    stage_started: Instant,
}

impl<'o> Run<'o> {
    fn begin(&mut self, stage: Stage) {
        if let Some(f) = self.on_stage {
            f(stage);
        }
        self.stage_started = Instant::now();
    }

    fn end(&mut self, stage: Stage, status: StageStatus, summary: String) {
        let t = secs(self.stage_started.elapsed());
        self.report.timings.stages.insert(stage, t);
        self.report.stages.push(StageRecord {
            stage,
            status,
            summary,
        });
    }

    fn skip(&mut self, stage: Stage, why: &str) {
        self.report.stages.push(StageRecord {
            stage,
            status: StageStatus::Skipped,
            summary: why.into(),
        });
    }

    fn finish(mut self, code: u8) -> PipelineReport {
        self.report.exit_code = code;
        self.report.timings.total = secs(self.started.elapsed());
        self.report
    }

    fn diagnostics(&mut self, diags: &[Diagnostic], file: &SourceFile) {
        for d in diags {
            let lc = file.line_col(d.primary.span.start);
            self.report.diagnostics.push(DiagnosticRecord {
                file: file.name.clone(),
                line: lc.line,
                col: lc.col,
                severity: d.severity.as_str().into(),
                code: d.code.into(),
                message: d.message.clone(),
            });
        }
        self.report
            .diagnostics_text
            .push_str(&domain_lang::diagnostic::render_text(diags, file));
    }
}

impl Pipeline {
    /// A pipeline with these options.
    pub fn new(options: PipelineOptions) -> Self {
        Pipeline { options }
    }

    /// The options.
    pub fn options(&self) -> &PipelineOptions {
        &self.options
    }

    /// Runs the pipeline on two files. Input errors inside the files are in the report (exit
    /// 2, located diagnostics); `Err` only when a file cannot be read.
    pub fn run(&self, domain: &Path, problem: &Path) -> Result<PipelineReport, PipelineError> {
        let started = Instant::now();
        let d = read(domain)?;
        let p = read(problem)?;
        Ok(self.run_from(&d, &p, started, None))
    }

    /// Runs the pipeline on texts held in memory (`SourceFile::new(name, text)`; the names
    /// appear in diagnostics).
    pub fn run_sources(&self, domain: &SourceFile, problem: &SourceFile) -> PipelineReport {
        self.run_from(domain, problem, Instant::now(), None)
    }

    /// [`Pipeline::run_sources`], telling `on_stage` each stage as it begins (for a progress
    /// display; the report is the same).
    pub fn run_sources_observed(
        &self,
        domain: &SourceFile,
        problem: &SourceFile,
        on_stage: &dyn Fn(Stage),
    ) -> PipelineReport {
        self.run_from(domain, problem, Instant::now(), Some(on_stage))
    }

    fn run_from<'o>(
        &'o self,
        d: &SourceFile,
        p: &SourceFile,
        started: Instant,
        on_stage: Option<&'o dyn Fn(Stage)>,
    ) -> PipelineReport {
        if let Some(f) = on_stage {
            f(Stage::Parse);
        }
        let mut run = Run {
            report: PipelineReport {
                format: FORMAT,
                domain_file: d.name.clone(),
                problem_file: p.name.clone(),
                options: self.options.clone(),
                stages: Vec::new(),
                diagnostics: Vec::new(),
                diagnostics_text: String::new(),
                plan: None,
                validation: None,
                native_dc: None,
                game_dc: None,
                optimal: None,
                controller: None,
                simulation: None,
                errors: Vec::new(),
                exit_code: exit::OK,
                timings: Timings::default(),
                artifacts: Artifacts::default(),
            },
            opts: &self.options,
            won: None,
            optimal_controller: None,
            on_stage,
            started,
            stage_started: started,
        };
        let code = match front_end(&mut run, d, p) {
            Some((domain, problem)) => back_end(&mut run, &domain, &problem),
            None => exit::INPUT,
        };
        run.finish(code)
    }
}

/// `parse` and `check`: the model, or `None` after reporting the diagnostics.
fn front_end(run: &mut Run<'_>, d: &SourceFile, p: &SourceFile) -> Option<(Domain, Problem)> {
    // Syntax first, on its own, so that its time and its errors are the parse stage's; the
    // analysis below parses again (cheap next to everything after it).
    let dp = domain_lang::parser::parse(&d.text);
    let pp = domain_lang::parser::parse(&p.text);
    let errors = dp.diagnostics.iter().filter(|x| x.is_error()).count()
        + pp.diagnostics.iter().filter(|x| x.is_error()).count();
    if errors > 0 {
        run.diagnostics(&dp.diagnostics, d);
        run.diagnostics(&pp.diagnostics, p);
        run.end(
            Stage::Parse,
            StageStatus::InputError,
            format!("{errors} syntax error(s)"),
        );
        return None;
    }
    run.end(Stage::Parse, StageStatus::Ok, "syntax ok".into());
    run.begin(Stage::Check);
    let a = analyze(&d.text, Some(&p.text));
    run.diagnostics(&a.diagnostics.domain, d);
    run.diagnostics(&a.diagnostics.problem, p);
    let (errors, warnings) = (a.diagnostics.error_count(), a.diagnostics.warning_count());
    match (a.domain, a.problem) {
        (Some(domain), Some(problem)) if errors == 0 => {
            run.end(
                Stage::Check,
                StageStatus::Ok,
                format!("model valid, {warnings} warning(s)"),
            );
            Some((domain, problem))
        }
        _ => {
            run.end(
                Stage::Check,
                StageStatus::InputError,
                format!("{errors} error(s), {warnings} warning(s)"),
            );
            None
        }
    }
}

/// From planning to simulation; the exit code.
fn back_end(run: &mut Run<'_>, domain: &Domain, problem: &Problem) -> u8 {
    let Some(plan) = plan_stage(run, domain, problem) else {
        return match run.report.plan.as_ref().map(|p| p.status) {
            Some(PlanStatus::NoPlan) => exit::NEGATIVE,
            Some(PlanStatus::Limit) => exit::LIMIT,
            _ => exit::INPUT,
        };
    };
    if run.opts.only == Some(Only::Plan) {
        return exit::OK;
    }

    run.begin(Stage::Verify);
    let validation = validate(domain, problem, &plan);
    let valid = validation.is_valid();
    let n = validation.violations.len();
    run.report.validation = Some(ValidationRecord {
        valid,
        violations: validation.violations,
    });
    if !valid {
        run.report.errors.push(format!(
            "BUG: the planner returned a plan the independent validator rejects ({n} violation(s))"
        ));
        run.end(
            Stage::Verify,
            StageStatus::Bug,
            format!("INVALID: {n} violation(s)"),
        );
        return exit::NEGATIVE;
    }
    run.end(
        Stage::Verify,
        StageStatus::Ok,
        "valid (independent validator)".into(),
    );
    if run.opts.only == Some(Only::Verify) {
        return exit::OK;
    }

    let native = match native_stage(run, &plan) {
        Ok(dc) => dc,
        Err(code) => return code,
    };
    if run.opts.game {
        if !game_stage(run, domain, &plan, native) {
            return exit::NEGATIVE;
        }
    } else {
        run.skip(Stage::DcGame, "not asked (--no-game)");
    }
    if !native {
        return exit::NEGATIVE;
    }
    if run.opts.only == Some(Only::Dc) {
        return exit::OK;
    }

    let Some(controller) = controller_stage(run, plan) else {
        return exit::NEGATIVE;
    };
    simulate_stage(run, &controller)
}

fn plan_stage(run: &mut Run<'_>, domain: &Domain, problem: &Problem) -> Option<Plan> {
    run.begin(Stage::Plan);
    let opts = search::Options {
        seed: run.opts.seed,
        time_limit: run.opts.plan_timeout,
        node_limit: run.opts.node_limit,
        allow_non_dc: run.opts.allow_non_dc,
        semantics: run.opts.semantics,
        complete_timelines: run.opts.complete_timelines,
        ..search::Options::default()
    };
    let outcome = match search::plan(domain, problem, &opts) {
        Ok(o) => o,
        Err(e) => {
            run.end(Stage::Plan, StageStatus::InputError, e.to_string());
            return None;
        }
    };
    let (record, status, summary, plan) = match outcome {
        Outcome::Found { plan, dc, stats } => {
            let tokens = plan.tokens().count();
            let summary = format!(
                "{tokens} tokens, {} time points ({} nodes, {} backtracks){}",
                plan.network.time_points.len(),
                stats.nodes,
                stats.backtracks,
                if dc {
                    ""
                } else {
                    "; NOT dynamically controllable (--allow-non-dc)"
                }
            );
            run.report.artifacts.plan_json = Some(plan.to_json());
            let record = PlanRecord {
                status: PlanStatus::Found,
                reason: None,
                planner_dc: Some(dc),
                stats: SearchStats::from(&stats),
                tokens,
                time_points: plan.network.time_points.len(),
                plan: Some((*plan).clone()),
            };
            (record, StageStatus::Ok, summary, Some(*plan))
        }
        Outcome::Exhausted {
            stats,
            non_dc_candidate,
        } => {
            let why = if stats.nodes == 0 {
                // The search root failed: the problem's own constraints, before any choice.
                "the problem's own windows, relations and parameter constraints contradict each other"
            } else if non_dc_candidate {
                "consistent candidate plans exist, but none is dynamically controllable"
            } else if opts.allow_non_dc {
                "no consistent plan"
            } else {
                "no candidate plan survived the worst-case-duration pruning (nature's latest choices do not fit the horizon and the observed windows)"
            };
            let summary = format!(
                "no plan: search space exhausted ({} nodes): {why}",
                stats.nodes
            );
            let record = PlanRecord::without_plan(PlanStatus::NoPlan, why, &stats);
            (record, StageStatus::Negative, summary, None)
        }
        Outcome::Limit { which, stats } => {
            let summary = format!(
                "no plan found within limits ({which} after {} nodes)",
                stats.nodes
            );
            let record = PlanRecord::without_plan(PlanStatus::Limit, which, &stats);
            (record, StageStatus::Limit, summary, None)
        }
    };
    run.report.plan = Some(record);
    run.end(Stage::Plan, status, summary);
    plan
}

/// `dc_native`: the verdict, or the exit code when the network cannot be checked.
fn native_stage(run: &mut Run<'_>, plan: &Plan) -> Result<bool, u8> {
    run.begin(Stage::DcNative);
    let semantics = run.opts.semantics;
    let stnu = match plan.to_stnu() {
        Ok(s) => s,
        Err(e) => {
            run.end(Stage::DcNative, StageStatus::InputError, e);
            return Err(exit::INPUT);
        }
    };
    let record = match &stnu {
        None => NativeDcRecord {
            dynamically_controllable: false,
            bounded: false,
            algorithm: Algorithm::Rul,
            semantics,
            derived_edges: 0,
            conflict: None,
            explanation: None,
        },
        Some(net) => match temporal::check_with(net, Algorithm::Rul, semantics) {
            Ok(v) => NativeDcRecord {
                dynamically_controllable: v.is_dc(),
                bounded: true,
                // RUL⁻ unless its rules do not hold there (lower bounds 0 with instantaneous
                // reaction): then Morris decided, and the report says so.
                algorithm: Algorithm::Rul.deciding(net, semantics),
                semantics,
                derived_edges: v.derived_edges,
                explanation: v
                    .conflict
                    .as_ref()
                    .map(|c| crate::explain::NativeExplanation::new(plan, c, semantics)),
                conflict: v.conflict,
            },
            Err(e) => {
                run.end(Stage::DcNative, StageStatus::InputError, e.to_string());
                return Err(exit::INPUT);
            }
        },
    };
    let dc = record.dynamically_controllable;
    let by = match record.algorithm {
        Algorithm::Rul => "RUL⁻",
        Algorithm::Morris => "Morris 2014",
    };
    let summary = match (&record.conflict, record.bounded) {
        // The validator passed before this stage: the plan is resource-safe in every schedule,
        // so a controller of its network is one of its resources too (the converse is the
        // game's to decide: `keen::vv::resource_agreement`).
        _ if dc && plan.timelines.iter().any(|t| t.resource.is_some()) => format!(
            "dynamically controllable ({by}, {semantics} semantics), with its resources (resource-safe in every schedule)"
        ),
        _ if dc => format!("dynamically controllable ({by}, {semantics} semantics)"),
        (_, false) => "NOT dynamically controllable: a contingent duration is unbounded".into(),
        (Some(c), _) => format!(
            "NOT dynamically controllable: conflict cycle of value {} over {} link(s)",
            c.value,
            c.links().len()
        ),
        (None, _) => "NOT dynamically controllable".into(),
    };
    run.report.native_dc = Some(record);
    run.end(
        Stage::DcNative,
        if dc {
            StageStatus::Ok
        } else {
            StageStatus::Negative
        },
        summary,
    );
    Ok(dc)
}

/// `dc_game` (and `optimal`): false when the routes disagree or the model is rejected (a bug).
fn game_stage(run: &mut Run<'_>, domain: &Domain, plan: &Plan, native: bool) -> bool {
    run.begin(Stage::DcGame);
    let encoded = GameNet::from_plan(plan, domain, run.opts.semantics).and_then(|g| {
        let m = g.to_model()?;
        Ok((g, m))
    });
    let (game_net, model) = match encoded {
        Ok(x) => x,
        Err(e @ crate::encode::EncodeError::Overflow(_)) => {
            return game_out_of_range(run, ModelSize::default(), e.to_string());
        }
        Err(e) => {
            // An unbounded contingent duration cannot be encoded: nature could wait forever,
            // which the native route already reports as not DC.
            let status = if matches!(e, crate::encode::EncodeError::UnboundedContingent(_)) {
                StageStatus::Negative
            } else {
                run.report
                    .errors
                    .push(format!("BUG: encoding the plan failed: {e}"));
                StageStatus::Bug
            };
            run.end(Stage::DcGame, status, format!("not encoded: {e}"));
            return status != StageStatus::Bug;
        }
    };
    let encode_secs = secs(run.stage_started.elapsed());
    run.report.timings.game_encode = Some(encode_secs);
    run.report.artifacts.model_xta = Some(model.xta.clone());
    run.report.artifacts.model_q = Some(format!("{}\n", model.query));
    let compiled = tga::xta::parse(&model.xta, "model.xta")
        .map_err(|e| e.to_string())
        .and_then(|sys| tga::model::Network::compile(&sys).map_err(|e| e.to_string()))
        .and_then(|net| {
            tga::query::parse_query(&model.query, "model.q")
                .map(|q| (net, q))
                .map_err(|e| e.to_string())
        });
    let (net, query) = match compiled {
        Ok(x) => x,
        Err(e) => {
            run.report
                .errors
                .push(format!("BUG: the generated model is rejected: {e}"));
            run.end(Stage::DcGame, StageStatus::Bug, e);
            return false;
        }
    };
    let solve_opts = SolveOptions {
        max_states: run.opts.max_states,
        timeout: run.opts.game_timeout,
    };
    let solve_started = Instant::now();
    // A panic of the solver is a bug to report, not the end of the report.
    let solved = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        tga::game::solve(&net, &query, &solve_opts)
            .map(|g| (g.verdict(), g.stats().symbolic_states, g.strategy()))
            .map_err(Box::new)
    }));
    let (verdict, states, strategy) = match solved {
        Ok(Ok(x)) => x,
        Ok(Err(e)) if e.is_range_limit() => {
            return game_out_of_range(run, model.size, e.to_string())
        }
        Ok(Err(e)) => {
            let e = e.to_string();
            run.report
                .errors
                .push(format!("BUG: the game solver rejects the model: {e}"));
            run.end(Stage::DcGame, StageStatus::Bug, e);
            return false;
        }
        Err(panic) => {
            let msg = panic_message(panic.as_ref());
            run.report
                .errors
                .push(format!("BUG: the game solver panicked: {msg}"));
            run.end(Stage::DcGame, StageStatus::Bug, format!("panicked: {msg}"));
            return false;
        }
    };
    let solve_secs = secs(solve_started.elapsed());
    run.report.timings.game_solve = Some(solve_secs);
    let agrees = agreement(native, verdict);
    let limit = (verdict == Verdict::Unknown).then(|| {
        if states >= run.opts.max_states {
            "states".to_string()
        } else {
            "time".to_string()
        }
    });
    let m = model.size;
    let size = format!(
        "model {} locations, {} edges, {} clocks, {} bytes",
        m.locations, m.edges, m.clocks, m.bytes
    );
    let (status, summary) = match agrees {
        None => (
            StageStatus::Limit,
            format!("game DC: unknown within limits ({states} states); {size}"),
        ),
        Some(true) => (
            if native {
                StageStatus::Ok
            } else {
                StageStatus::Negative
            },
            format!(
                "game DC: {} ({states} states), agrees with the native check; {size}",
                if native { "winning" } else { "losing" }
            ),
        ),
        Some(false) => {
            run.report.errors.push(format!(
                "BUG: the DC routes disagree: native says {}, the game says {verdict:?}. One of them is wrong; please report it with plan.json and model.xta (--out-dir).",
                if native { "DC" } else { "not DC" }
            ));
            (
                StageStatus::Bug,
                format!("game DC: {verdict:?}, DISAGREES with the native check; {size}"),
            )
        }
    };
    run.report.game_dc = Some(GameDcRecord {
        model: m,
        verdict,
        limit,
        states,
        agrees,
    });
    run.end(Stage::DcGame, status, summary);
    if status == StageStatus::Bug {
        return false;
    }
    let scale = game_net.scale;
    if let (Verdict::Winning, Some(strategy)) = (verdict, strategy) {
        run.won = Some((game_net, model, strategy));
    }
    if run.opts.optimal {
        if native {
            optimal_stage(run, domain, plan, scale);
        } else {
            run.skip(Stage::Optimal, "not DC: no time-optimal controller");
        }
    }
    true
}

/// `dc_game` for a plan whose game leaves tga's numeric range (a constant past
/// `tga::bound::MAX_CONSTANT` after the encoding's scaling, or a zone past the DBM's range):
/// a limit of the game route, neither a verdict nor a bug; the native verdict stands.
fn game_out_of_range(run: &mut Run<'_>, model: ModelSize, why: String) -> bool {
    run.report.game_dc = Some(GameDcRecord {
        model,
        verdict: Verdict::Unknown,
        limit: Some("range".into()),
        states: 0,
        agrees: None,
    });
    run.end(
        Stage::DcGame,
        StageStatus::Limit,
        format!("game DC: unknown within limits: {why}"),
    );
    if run.opts.optimal {
        run.skip(
            Stage::Optimal,
            "the game is beyond the supported numeric range",
        );
    }
    true
}

/// Whether the game's verdict agrees with the native one; `None` when the game is undecided.
fn agreement(native: bool, game: Verdict) -> Option<bool> {
    match game {
        Verdict::Winning => Some(native),
        Verdict::Losing => Some(!native),
        Verdict::Unknown => None,
    }
}

/// The text of a caught panic.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// `optimal`: the time-optimal makespan `D` by the native route
/// ([`crate::vv::optimal_makespan`]), cross-checked by the game (winning at `D`, losing at
/// `D − 1`), and the time-optimal controller: the controller of the plan bounded by `D`
/// ([`crate::vv::with_makespan_deadline`]), the game's strategy when it won, else the STNU
/// dispatcher.
fn optimal_stage(run: &mut Run<'_>, domain: &Domain, plan: &Plan, scale: i64) {
    run.begin(Stage::Optimal);
    let semantics = run.opts.semantics;
    let best = match crate::vv::optimal_makespan(plan, semantics) {
        Ok(Some(d)) => d,
        Ok(None) => {
            run.end(
                Stage::Optimal,
                StageStatus::Negative,
                "not DC: no time-optimal controller".into(),
            );
            return;
        }
        Err(e) => {
            run.report
                .errors
                .push(format!("BUG: the time-optimal search failed: {e}"));
            run.end(Stage::Optimal, StageStatus::Bug, e.to_string());
            return;
        }
    };
    let solve = SolveOptions {
        max_states: run.opts.max_states,
        timeout: run.opts.game_timeout,
    };
    let bounded = crate::vv::with_makespan_deadline(plan, best);
    // A panic of the solver is a bug to report, not the end of the report.
    let games = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let at = Controller::strategy(bounded.clone(), domain, semantics, &solve);
        // At `D = 0` there is no smaller makespan to refute.
        let below = if run.opts.optimal_cross_check && best > 0 {
            let tighter = crate::vv::with_makespan_deadline(plan, best - 1);
            crate::vv::validate_plan(&tighter, domain, semantics, false, &solve)
                .map(|r| Some(r.game))
                .map_err(|e| e.to_string())
        } else {
            Ok(None)
        };
        (at, below)
    }))
    .map_err(|p| format!("panicked: {}", panic_message(p.as_ref())));
    let (at, below) = match games {
        Ok((at, Ok(below))) => (at, below),
        Ok((_, Err(e))) | Err(e) => {
            run.report
                .errors
                .push(format!("BUG: the time-optimal game failed: {e}"));
            run.end(Stage::Optimal, StageStatus::Bug, e);
            return;
        }
    };
    let (verdict, strategy) = match at {
        Ok(c) => (Verdict::Winning, Some(c)),
        Err(ControllerError::NotWinning(v)) => (v, None),
        Err(e) => {
            run.report
                .errors
                .push(format!("BUG: the time-optimal game failed: {e}"));
            run.end(Stage::Optimal, StageStatus::Bug, e.to_string());
            return;
        }
    };
    let agrees = match (verdict, below) {
        (Verdict::Unknown, _) | (_, Some(Verdict::Unknown)) => None,
        (at, below) => Some(at == Verdict::Winning && below.is_none_or(|b| b == Verdict::Losing)),
    };
    let controller = match strategy {
        Some(c) if run.opts.controller == ControllerChoice::Auto => Ok((c, "game, time-optimal")),
        _ => Controller::dispatcher(bounded, semantics).map(|c| (c, "native, time-optimal")),
    };
    match controller {
        Ok(c) => run.optimal_controller = Some(c),
        Err(e) => {
            run.report.errors.push(format!(
                "BUG: the makespan-bounded plan is DC but its controller cannot be built: {e}"
            ));
            run.end(Stage::Optimal, StageStatus::Bug, e.to_string());
            return;
        }
    }
    let (status, summary) = match agrees {
        Some(true) => (
            StageStatus::Ok,
            match below {
                Some(_) => format!(
                    "time-optimal makespan {best} (native; the game wins at {best} and loses at {})",
                    best - 1
                ),
                None => format!("time-optimal makespan {best} (native; the game wins at {best})"),
            },
        ),
        None => (
            StageStatus::Limit,
            format!("time-optimal makespan {best} (native; the game undecided within limits)"),
        ),
        Some(false) => {
            run.report.errors.push(format!(
                "BUG: the time-optimal routes disagree: native makespan {best}, game {verdict:?} at {best} and {below:?} at {}",
                best - 1
            ));
            (
                StageStatus::Bug,
                format!("time-optimal makespan {best}: the game DISAGREES ({verdict:?} at {best}, {below:?} below)"),
            )
        }
    };
    run.report.optimal = Some(OptimalRecord {
        verdict,
        below,
        agrees,
        worst_case: Some(TimeBound {
            value: best,
            strict: false,
        }),
        worst_case_ticks: Some(TimeBound {
            value: best * scale,
            strict: false,
        }),
        scale,
    });
    run.end(Stage::Optimal, status, summary);
}

/// `controller`: the game's winning strategy when the game route won (unless
/// [`ControllerChoice::Dispatcher`]), else the native route's STNU dispatcher.
fn controller_stage(run: &mut Run<'_>, plan: Plan) -> Option<Controller> {
    run.begin(Stage::Controller);
    let won = run.won.take();
    let semantics = run.opts.semantics;
    let built = if let Some(optimal) = run.optimal_controller.take() {
        Ok(optimal)
    } else if let (true, Some((game, model, strategy))) =
        (run.opts.controller == ControllerChoice::Auto, won)
    {
        Controller::from_solved_game(plan, &game, &model, &strategy, semantics).map(|c| (c, "game"))
    } else {
        Controller::dispatcher(plan, semantics).map(|c| (c, "native"))
    };
    match built {
        Ok((c, route)) => {
            let json = c.to_json();
            let strategy = c.strategy_size();
            let record = ControllerRecord {
                kind: c.kind(),
                route: route.into(),
                time_points: c.len(),
                constraints: c.dispatchable().edges().len(),
                waits: c.dispatchable().waits().len(),
                ticks_per_unit: c.ticks_per_unit(),
                bytes: json.len(),
                strategy_states: strategy.map(|s| s.0),
                strategy_rules: strategy.map(|s| s.1),
            };
            let summary = match strategy {
                Some((states, rules)) => format!(
                    "TGA strategy: {} time points, {states} discrete states, {rules} rules, {} ticks per unit",
                    record.time_points, record.ticks_per_unit
                ),
                None => format!(
                    "STNU dispatcher: {} time points, {} constraints, {} waits, {} ticks per unit",
                    record.time_points, record.constraints, record.waits, record.ticks_per_unit
                ),
            };
            run.report.artifacts.controller_json = Some(json);
            run.report.controller = Some(record);
            run.end(Stage::Controller, StageStatus::Ok, summary);
            Some(c)
        }
        Err(e) => {
            run.report.errors.push(format!(
                "BUG: the DC check says controllable but the controller cannot be built: {e}"
            ));
            run.end(Stage::Controller, StageStatus::Bug, e.to_string());
            None
        }
    }
}

fn simulate_stage(run: &mut Run<'_>, c: &Controller) -> u8 {
    run.begin(Stage::Simulate);
    let (runs, seed) = (run.opts.runs, run.opts.sim_seed);
    let random = exec::simulate(c, Nature::Random, runs, seed);
    let latest = exec::simulate(c, Nature::Latest, 1, seed);
    let adversarial = exec::simulate(c, Nature::Adversarial, runs, seed);
    let violations = random.violations + latest.violations + adversarial.violations;
    let worst_observed = [&random, &latest, &adversarial]
        .iter()
        .filter(|r| r.runs > 0)
        .map(|r| r.max)
        .fold(0.0, f64::max);
    let summary = format!(
        "{} runs: duration {:.3} ± {:.3} (min {:.3}, max {:.3}); worst observed {:.3}; {violations} violation(s)",
        random.runs, random.mean, random.sd, random.min, random.max, worst_observed
    );
    let record = SimulationRecord {
        random,
        latest,
        adversarial,
        violations,
        worst_observed,
        worst_bound: worst_bound(c.plan()),
    };
    run.report.simulation = Some(record);
    if violations > 0 {
        run.report.errors.push(format!(
            "BUG: the controller of a DC plan broke the plan in {violations} simulated run(s)"
        ));
        run.end(Stage::Simulate, StageStatus::Bug, summary);
        return exit::NEGATIVE;
    }
    run.end(Stage::Simulate, StageStatus::Ok, summary);
    exit::OK
}

/// The latest start the plan's windows allow for the last token of each planned timeline:
/// every execution that respects the plan ends by then (the simulator's duration measure).
fn worst_bound(plan: &Plan) -> Option<i64> {
    plan.timelines
        .iter()
        .filter(|t| !t.external)
        .filter_map(|t| t.tokens.last())
        .map(|t| t.start_window.ub.as_finite().map(|h| h - plan.origin))
        .try_fold(0i64, |acc, h| Some(acc.max(h?)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routes_agree_only_when_both_decide_alike() {
        assert_eq!(agreement(true, Verdict::Winning), Some(true));
        assert_eq!(agreement(false, Verdict::Losing), Some(true));
        assert_eq!(agreement(true, Verdict::Losing), Some(false));
        assert_eq!(agreement(false, Verdict::Winning), Some(false));
        assert_eq!(agreement(true, Verdict::Unknown), None);
        assert_eq!(agreement(false, Verdict::Unknown), None);
    }

    #[test]
    fn a_panic_message_is_kept() {
        let p = std::panic::catch_unwind(|| panic!("boom {}", 7)).unwrap_err();
        assert_eq!(panic_message(p.as_ref()), "boom 7");
        let p = std::panic::catch_unwind(|| panic!("static")).unwrap_err();
        assert_eq!(panic_message(p.as_ref()), "static");
    }

    #[test]
    fn stage_names_match_the_json() {
        for s in [
            Stage::Parse,
            Stage::Check,
            Stage::Plan,
            Stage::Verify,
            Stage::DcNative,
            Stage::DcGame,
            Stage::Optimal,
            Stage::Controller,
            Stage::Simulate,
        ] {
            assert_eq!(serde_json::to_value(s).unwrap(), s.name());
        }
    }
}
