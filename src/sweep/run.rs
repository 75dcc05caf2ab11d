//! Running the instances: a local rayon pool, one watched thread per instance (timeout,
//! panic and error are recorded, never propagated), and the pipeline as the runner.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::Instant;

use domain_lang::source::SourceFile;
use planner::plan::Plan;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use tga::game::Verdict;

use crate::exec::{run_once, Controller, Nature, RunOutcome};
use crate::pipeline::{
    Pipeline, PipelineOptions, PipelineReport, PlanStatus, Stage as PipelineStage, StageStatus,
};
use crate::rover::{RoverParams, Variant, DOMAIN_FILE, PROBLEM_FILE};

use super::progress::Progress;
pub use super::progress::Stage;
use super::row::{MeanSd, Status, SweepRow};
use super::{SweepError, SweepOptions, SweepResult};

/// When one token of a simulated run started and ended (absolute plan seconds; `None`
/// when the run never reached that point).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TokenTimes {
    /// Start.
    pub start: Option<f64>,
    /// End.
    pub end: Option<f64>,
}

/// One simulated run, token by token (indexed like `Plan::tokens()`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trace {
    /// Run index.
    pub run: usize,
    /// Plan duration of the run, seconds.
    pub duration: f64,
    /// The run broke a plan constraint.
    pub violated: bool,
    /// Per token, in plan order.
    pub tokens: Vec<TokenTimes>,
}

impl Trace {
    /// The trace of a run of `controller`: its tick schedule read back as plan times.
    pub fn of(controller: &Controller, run: &RunOutcome) -> Trace {
        let plan = controller.plan();
        let k = controller.ticks_per_unit() as f64;
        let at = |p: planner::plan::TimePointId| {
            run.schedule
                .get(p.index())
                .copied()
                .flatten()
                .map(|t| plan.origin as f64 + t as f64 / k)
        };
        Trace {
            run: run.run,
            duration: run.duration,
            violated: !run.violations.is_empty(),
            tokens: plan
                .tokens()
                .map(|t| TokenTimes {
                    start: at(t.start),
                    end: at(t.end),
                })
                .collect(),
        }
    }
}

/// What the HTML report shows of one instance beyond its row.
#[derive(Clone, Debug, Default)]
pub struct InstanceDetail {
    /// The flexible plan, when one was found.
    pub plan: Option<Plan>,
    /// The simulated runs of the plain controller.
    pub traces: Vec<Trace>,
    /// The simulated runs of the time-optimal controller.
    pub traces_optimal: Vec<Trace>,
}

impl InstanceDetail {
    /// The plan of a report, and its simulated runs replayed one by one with the pipeline's
    /// seed: the same runs as the pipeline's random-nature batch, which the replay checks.
    pub fn of(report: &PipelineReport) -> Result<InstanceDetail, String> {
        let plan = report.found_plan().cloned();
        let (Some(p), Some(sim)) = (&plan, &report.simulation) else {
            return Ok(InstanceDetail {
                plan,
                ..InstanceDetail::default()
            });
        };
        // The pipeline's own controller (STNU dispatcher or game strategy), as it wrote it.
        let c = match &report.artifacts.controller_json {
            Some(json) => Controller::from_json(json),
            None => Controller::dispatcher(p.clone(), report.options.semantics),
        }
        .map_err(|e| format!("controller: {e}"))?;
        let mut rng = ChaCha8Rng::seed_from_u64(sim.random.seed);
        let traces: Vec<Trace> = (0..sim.random.runs)
            .map(|i| Trace::of(&c, &run_once(&c, Nature::Random, i, &mut rng)))
            .collect();
        let n = traces.len().max(1) as f64;
        let mean = traces.iter().map(|t| t.duration).sum::<f64>() / n;
        if mean != sim.random.mean {
            return Err(format!(
                "BUG: the replayed runs (mean {mean}) differ from the pipeline's (mean {})",
                sim.random.mean
            ));
        }
        Ok(InstanceDetail {
            plan,
            traces,
            traces_optimal: Vec::new(),
        })
    }
}

/// The value whose tokens [`SweepRow::recharges`] counts.
const RECHARGING: &str = "Recharging";

/// The row of one instance from its pipeline report.
impl From<(Variant, RoverParams, &PipelineReport)> for SweepRow {
    fn from((variant, params, report): (Variant, RoverParams, &PipelineReport)) -> SweepRow {
        let (status, detail) = status_of(report);
        let mut row = SweepRow::empty(variant, params, status, detail);
        row.plan_nodes = report.plan.as_ref().map(|p| p.stats.nodes);
        let plan = report
            .plan
            .as_ref()
            .filter(|p| p.status == PlanStatus::Found);
        row.plan_tokens = plan.map(|p| p.tokens);
        row.recharges = report
            .found_plan()
            .map(|p| p.tokens().filter(|t| t.value == RECHARGING).count());
        if let Some(g) = &report.game_dc {
            row.model = Some(g.model);
            row.game_verdict = Some(g.verdict);
            row.game_states = Some(g.states);
        }
        row.native_dc = report
            .native_dc
            .as_ref()
            .map(|n| n.dynamically_controllable);
        let t = &report.timings;
        row.generation_s = t.game_encode;
        row.planning_s = report.seconds(PipelineStage::Plan);
        row.native_dc_s = report.seconds(PipelineStage::DcNative);
        row.game_dc_s = t.game_solve;
        // The strategy of a game-route controller is produced by the game solve; the
        // controller stage only turns it into controller.json (no second solve).
        let from_game = report
            .controller
            .as_ref()
            .is_some_and(|c| c.route == "game");
        row.strategy_s = report.seconds(PipelineStage::Controller).map(|c| {
            c + if from_game {
                t.game_solve.unwrap_or(0.0)
            } else {
                0.0
            }
        });
        if let Some(sim) = &report.simulation {
            row.execution = Some(MeanSd {
                mean: sim.random.mean,
                sd: sim.random.sd,
            });
            row.violations = Some(sim.violations);
        }

        row.total_s = t.total;
        row
    }
}

impl SweepRow {
    /// Fills the time-optimal measures from the pipeline run with
    /// [`PipelineOptions::optimal`]: the time to the optimal controller (the `optimal` stage,
    /// whose games yield it, and the controller stage), its simulated durations, and the
    /// makespan it guarantees.
    pub fn add_optimal(&mut self, optimal: &PipelineReport) {
        if !optimal.errors.is_empty() {
            self.status = Status::Error;
            self.detail = format!("time-optimal: {}", optimal.errors.join("; "));
        }
        self.strategy_optimal_s = optimal
            .seconds(PipelineStage::Optimal)
            .map(|o| o + optimal.seconds(PipelineStage::Controller).unwrap_or(0.0));
        if let Some(sim) = &optimal.simulation {
            self.execution_optimal = Some(MeanSd {
                mean: sim.random.mean,
                sd: sim.random.sd,
            });
            self.violations = Some(self.violations.unwrap_or(0) + sim.violations);
        }
        self.optimal_goal_bound = optimal
            .optimal
            .as_ref()
            .and_then(|o| o.worst_case)
            .map(|b| b.value as f64);
    }
}

/// The status of a report and why; for a synthesized controller, which game stages were
/// left undecided by their limits.
fn status_of(report: &PipelineReport) -> (Status, String) {
    if !report.errors.is_empty() {
        return (Status::Error, report.errors.join("; "));
    }
    let Some(plan) = &report.plan else {
        let why = report
            .stages
            .last()
            .map_or("no stage ran".to_string(), |s| {
                format!("{}: {}", s.stage.name(), s.summary)
            });
        return (Status::Error, why);
    };
    let reason = plan.reason.clone().unwrap_or_default();
    match plan.status {
        PlanStatus::NoPlan => return (Status::NoDcPlan, reason),
        PlanStatus::Limit => return (Status::Limit, format!("planning: {reason}")),
        PlanStatus::Found => {}
    }
    if report.simulation.is_none() || report.exit_code != crate::exit::OK {
        let why = report
            .stages
            .iter()
            .find(|s| s.status != StageStatus::Ok && s.status != StageStatus::Limit)
            .map_or("the pipeline stopped early".to_string(), |s| {
                format!("{}: {}", s.stage.name(), s.summary)
            });
        return (Status::Error, why);
    }
    let mut limits = Vec::new();
    if let Some(g) = report
        .game_dc
        .as_ref()
        .filter(|g| g.verdict == Verdict::Unknown)
    {
        limits.push(format!(
            "game DC undecided ({} limit)",
            g.limit.as_deref().unwrap_or("a")
        ));
    }
    if report
        .optimal
        .as_ref()
        .is_some_and(|o| o.verdict == Verdict::Unknown)
    {
        limits.push("time-optimal search undecided (limit)".to_string());
    }
    (Status::Controller, limits.join("; "))
}

/// The pipeline's options for one instance of a sweep.
pub fn pipeline_options(opts: &SweepOptions) -> PipelineOptions {
    PipelineOptions {
        plan_timeout: Some(opts.timeout / 2),
        node_limit: Some(opts.max_nodes),
        game_timeout: Some(opts.game_timeout),
        max_states: opts.max_states,
        optimal: false,
        runs: opts.runs,
        sim_seed: opts.seed,
        semantics: opts.semantics,
        ..PipelineOptions::default()
    }
}

/// One instance: generated in memory, through the pipeline, its row and detail.
pub fn run_instance(
    pipeline: &Pipeline,
    variant: Variant,
    params: RoverParams,
    stage: &Stage,
) -> Result<InstanceOutcome, String> {
    stage.enter("generate");
    let inst = crate::rover::generate_variant(params, variant).map_err(|e| e.to_string())?;
    let dir = variant.instance_name(&params);
    let d = SourceFile::new(format!("{dir}/{DOMAIN_FILE}"), inst.domain_text);
    let p = SourceFile::new(format!("{dir}/{PROBLEM_FILE}"), inst.problem_text);
    let report = pipeline.run_sources_observed(&d, &p, &|s| stage.enter(s.name()));
    let mut row = SweepRow::from((variant, params, &report));
    if row.status == Status::Controller {
        // The time-optimal controller is a second run of the pipeline: its controller and its
        // simulated runs replace the plain ones (Fig. 7 and 8b).
        // The game one unit below the optimum is skipped: the tests cross-check it, and
        // losing games are the solver's most expensive (about 200 MB for 5 pictures).
        let optimal = Pipeline::new(PipelineOptions {
            optimal: true,
            optimal_cross_check: false,
            ..pipeline.options().clone()
        })
        .run_sources_observed(&d, &p, &|s| stage.enter(s.name()));
        row.add_optimal(&optimal);
    }
    stage.enter("replay runs");
    let detail = InstanceDetail::of(&report)?;
    Ok(InstanceOutcome { row, detail })
}

pub(crate) fn pipeline_runner(opts: &SweepOptions) -> Runner {
    let pipeline = Pipeline::new(pipeline_options(opts));
    Arc::new(move |variant, params, stage| run_instance(&pipeline, variant, params, stage))
}

/// One instance's result.
#[derive(Clone, Debug)]
pub struct InstanceOutcome {
    /// The measures.
    pub row: SweepRow,
    /// Plan and traces.
    pub detail: InstanceDetail,
}

impl InstanceOutcome {
    fn failed(variant: Variant, params: RoverParams, status: Status, detail: String) -> Self {
        InstanceOutcome {
            row: SweepRow::empty(variant, params, status, detail),
            detail: InstanceDetail::default(),
        }
    }
}

/// Runs one instance, reporting its stages; `Err` is an error row with that message.
pub(crate) type Runner =
    Arc<dyn Fn(Variant, RoverParams, &Stage) -> Result<InstanceOutcome, String> + Send + Sync>;

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "non-string panic payload".into())
}

/// Runs `params` on its own thread and waits at most `opts.timeout`. A timed-out instance's
/// thread is left to finish on its own stage limits; its result is discarded.
fn run_one(
    (variant, params): (Variant, RoverParams),
    opts: &SweepOptions,
    runner: &Runner,
    progress: &Progress,
) -> InstanceOutcome {
    let name = variant.instance_name(&params);
    let stage = progress.instance(&name);
    let (tx, rx) = mpsc::channel();
    let t0 = Instant::now();
    let spawned = {
        let runner = Arc::clone(runner);
        let stage = stage.clone();
        std::thread::Builder::new()
            .name(format!("sweep {name}"))
            .spawn(move || {
                let r = catch_unwind(AssertUnwindSafe(|| runner(variant, params, &stage)));
                // The receiver is gone after a timeout: nobody wants the late result.
                let _ = tx.send(r.map_err(|p| panic_message(p.as_ref())));
            })
    };
    let mut out = match spawned {
        Err(e) => InstanceOutcome::failed(
            variant,
            params,
            Status::Error,
            format!("cannot start a thread: {e}"),
        ),
        Ok(_detached) => match rx.recv_timeout(opts.timeout) {
            Ok(Ok(Ok(o))) => o,
            Ok(Ok(Err(msg))) => InstanceOutcome::failed(variant, params, Status::Error, msg),
            Ok(Err(panic)) => InstanceOutcome::failed(
                variant,
                params,
                Status::Error,
                format!("panicked: {panic}"),
            ),
            Err(RecvTimeoutError::Timeout) => InstanceOutcome::failed(
                variant,
                params,
                Status::Limit,
                format!(
                    "sweep timeout of {} s reached during {}",
                    opts.timeout.as_secs_f64(),
                    stage.current()
                ),
            ),
            Err(RecvTimeoutError::Disconnected) => InstanceOutcome::failed(
                variant,
                params,
                Status::Error,
                "the instance's thread ended without a result".into(),
            ),
        },
    };
    out.row.total_s = t0.elapsed().as_secs_f64();
    // Failed rows too: a row says which semantics it was run in, whatever happened.
    out.row.semantics = opts.semantics;
    progress.finish_instance(&stage);
    out
}

/// The sweep over `opts.grid` with any runner (tests inject failing ones).
pub(crate) fn sweep_with(opts: &SweepOptions, runner: Runner) -> Result<SweepResult, SweepError> {
    if opts.jobs == 0 {
        return Err(SweepError::Options("--jobs must be at least 1".into()));
    }
    if opts.runs == 0 {
        return Err(SweepError::Options("--runs must be at least 1".into()));
    }
    if opts.timeout.is_zero() {
        return Err(SweepError::Options("--timeout must be positive".into()));
    }
    if opts.variants.is_empty() {
        return Err(SweepError::Options(
            "--variant needs at least one variant".into(),
        ));
    }
    // Variant-major: the plain rows first, as a plain sweep writes them.
    let grid = opts.grid.instances()?;
    let instances: Vec<(Variant, RoverParams)> = opts
        .variants
        .iter()
        .flat_map(|&v| grid.iter().map(move |&p| (v, p)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .thread_name(|i| format!("sweep-worker-{i}"))
        .build()
        .map_err(|e| SweepError::Pool(e.to_string()))?;
    let progress = Progress::new(instances.len(), opts.progress);
    let t0 = Instant::now();
    let outcomes: Vec<InstanceOutcome> = pool.install(|| {
        instances
            .par_iter()
            .map(|&i| run_one(i, opts, &runner, &progress))
            .collect()
    });
    progress.finish();
    let wall_s = t0.elapsed().as_secs_f64();
    let (rows, details) = outcomes.into_iter().map(|o| (o.row, o.detail)).unzip();
    Ok(SweepResult {
        rows,
        details,
        wall_s,
        jobs: opts.jobs,
        runs: opts.runs,
        seed: opts.seed,
        timeout_s: opts.timeout.as_secs_f64(),
        semantics: opts.semantics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Grid;
    use std::time::Duration;

    fn opts() -> SweepOptions {
        SweepOptions {
            grid: Grid {
                pictures: vec![1],
                windows: vec![1, 2, 3],
                flex: vec![0, 10],
            },
            runs: 1,
            seed: 1,
            jobs: 2,
            timeout: Duration::from_millis(1500),
            max_nodes: 1000,
            max_states: 1000,
            game_timeout: Duration::from_millis(100),
            progress: false,
            semantics: planner::temporal::Semantics::Standard,
            variants: vec![Variant::Plain],
        }
    }

    /// A runner that misbehaves on chosen instances: the driver records each and goes on.
    #[test]
    fn failures_panics_and_timeouts_are_rows() {
        let runner: Runner =
            Arc::new(
                |v, p: RoverParams, stage: &Stage| match (p.windows, p.flex) {
                    (1, 10) => panic!("boom on {}", p.name()),
                    (2, 0) => Err("no luck".to_string()),
                    (3, 10) => {
                        stage.enter("planning");
                        std::thread::sleep(Duration::from_secs(5));
                        Err("should have timed out".into())
                    }
                    _ => Ok(InstanceOutcome::failed(
                        v,
                        p,
                        Status::Controller,
                        String::new(),
                    )),
                },
            );
        let r = sweep_with(&opts(), runner).unwrap();
        let got: Vec<(String, Status)> =
            r.rows.iter().map(|r| (r.name.clone(), r.status)).collect();
        assert_eq!(
            got,
            vec![
                ("p1-w1-f0".into(), Status::Controller),
                ("p1-w1-f10".into(), Status::Error),
                ("p1-w2-f0".into(), Status::Error),
                ("p1-w2-f10".into(), Status::Controller),
                ("p1-w3-f0".into(), Status::Controller),
                ("p1-w3-f10".into(), Status::Limit),
            ]
        );
        assert!(r.rows[1].detail.contains("panicked: boom on p1-w1-f10"));
        assert_eq!(r.rows[2].detail, "no luck");
        assert!(
            r.rows[5].detail.contains("timeout") && r.rows[5].detail.contains("planning"),
            "{}",
            r.rows[5].detail
        );
        assert!(r.rows[5].total_s >= 1.5 && r.rows[5].total_s < 4.5);
    }

    #[test]
    fn bad_options_are_errors() {
        let ok: Runner = Arc::new(|v, p: RoverParams, _: &Stage| {
            Ok(InstanceOutcome::failed(
                v,
                p,
                Status::Controller,
                String::new(),
            ))
        });
        for o in [
            SweepOptions { jobs: 0, ..opts() },
            SweepOptions { runs: 0, ..opts() },
            SweepOptions {
                timeout: Duration::ZERO,
                ..opts()
            },
            SweepOptions {
                variants: vec![],
                ..opts()
            },
        ] {
            assert!(matches!(
                sweep_with(&o, Arc::clone(&ok)),
                Err(SweepError::Options(_))
            ));
        }
    }
}
