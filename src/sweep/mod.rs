//! `keen sweep`: the paper's benchmark (§6, DESIGN §7) in one call.
//!
//! Model. A [`Grid`] of rover instances (pictures × windows × flex, in that order), for each
//! of the chosen [`Variant`]s of the family (variant-major, the plain family first), is run
//! through the single pipeline ([`crate::pipeline::Pipeline`]) on a local rayon pool of
//! `jobs` threads. A sweep of the plain family alone writes the paper's files as they always
//! were; another variant adds its rows to every table and chart, the columns
//! [`VARIANT_COLUMNS`] to `results.csv` and a table of planner nodes and recharges to
//! Figure 5. Each instance becomes one [`SweepRow`] (the measures of Figures 4–8) and
//! one [`InstanceDetail`] (its flexible plan and the traces of its simulated runs, for the
//! HTML report). An instance that fails, panics or outlives its timeout is recorded as such
//! and never stops the sweep. Rows keep the grid's order, and every field except the timings
//! is a function of the grid, the number of runs and the seed.
//!
//! Output ([`SweepResult::write`]): `results.csv`, `results.md` (the figures as tables),
//! one SVG chart per figure (plotters' SVG backend) and a self-contained `report.html`.
//!
//! ```
//! use keen::sweep::{sweep, Grid, Status, SweepOptions};
//! let opts = SweepOptions {
//!     grid: Grid { pictures: vec![1], windows: vec![1, 2], flex: vec![10] },
//!     runs: 3,
//!     max_states: 500, // the game stops undecided here: "limit reached" in its column
//!     ..SweepOptions::default()
//! };
//! let result = sweep(&opts).unwrap();
//! assert_eq!(result.rows.len(), 2);
//! assert!(result.rows.iter().all(|r| r.status == Status::Controller));
//! let dir = std::env::temp_dir().join(format!("keen-sweep-doc-{}", std::process::id()));
//! let files = result.write(&dir).unwrap();
//! assert_eq!(files.len(), keen::sweep::OUTPUT_FILES.len());
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

mod charts;
mod grid;
mod html;
mod progress;
mod row;
mod run;
mod tables;

use std::path::{Path, PathBuf};
use std::time::Duration;

use planner::temporal::Semantics;

use crate::rover::Variant;

pub use grid::{parse_axis, Grid};
pub use row::{MeanSd, Status, SweepRow};
pub use run::{
    pipeline_options, run_instance, InstanceDetail, InstanceOutcome, Stage, TokenTimes, Trace,
};
pub use tables::{csv, csv_header, markdown, CSV_HEADER, FIGURES, VARIANT_COLUMNS};

/// Why a sweep could not run or write its results (a failing instance is a row, not this).
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A bad axis or instance.
    #[error("grid: {0}")]
    Grid(String),
    /// Bad options.
    #[error("{0}")]
    Options(String),
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    Pool(String),
    /// Writing an output file failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A chart could not be drawn.
    #[error("chart {0}: {1}")]
    Chart(String, String),
}

/// What to sweep and how.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The instances.
    pub grid: Grid,
    /// Simulated runs per controller (the paper: 20).
    pub runs: usize,
    /// Seed of the simulations.
    pub seed: u64,
    /// Worker threads.
    pub jobs: usize,
    /// Wall-time budget of one instance: past it the instance is recorded as "limit
    /// reached" and the sweep goes on. The planner gets half of it as its own time limit.
    pub timeout: Duration,
    /// Search-node limit of the planner. Node and state limits are deterministic, so they
    /// are the limits meant to bind; the time limits are safety nets.
    pub max_nodes: u64,
    /// Symbolic-state limit of one game solve.
    pub max_states: usize,
    /// Wall-time limit of one game solve (the DC game, and each game of the time-optimal
    /// search).
    pub game_timeout: Duration,
    /// Draw a progress bar on standard error (only when it is a terminal).
    pub progress: bool,
    /// The DC semantics of every instance (the paper's setting: instantaneous reaction).
    pub semantics: Semantics,
    /// The members of the rover family to run, each over the whole grid (rows in this
    /// order, variant-major).
    pub variants: Vec<Variant>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            grid: Grid::default(),
            runs: 20,
            seed: 1,
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            timeout: Duration::from_secs(60),
            max_nodes: 100_000,
            // The pipeline's budget, so a sweep row and `keen plan` decide alike.
            max_states: crate::pipeline::PipelineOptions::default().max_states,
            game_timeout: Duration::from_secs(10),
            progress: false,
            semantics: Semantics::Standard,
            variants: vec![Variant::Plain],
        }
    }
}

/// The rows and details of a finished sweep.
#[derive(Clone, Debug)]
pub struct SweepResult {
    /// One row per instance, in grid order.
    pub rows: Vec<SweepRow>,
    /// One detail per instance, same order.
    pub details: Vec<InstanceDetail>,
    /// Wall time of the sweep, seconds.
    pub wall_s: f64,
    /// Worker threads used.
    pub jobs: usize,
    /// Runs per controller.
    pub runs: usize,
    /// Seed.
    pub seed: u64,
    /// Per-instance timeout, seconds.
    pub timeout_s: f64,
    /// The DC semantics of every instance.
    pub semantics: Semantics,
}

/// The files [`SweepResult::write`] makes, relative to the output directory.
pub const OUTPUT_FILES: [&str; 8] = [
    "results.csv",
    "results.md",
    "fig4-model-size.svg",
    "fig5-planning.svg",
    "fig6-dc.svg",
    "fig7-strategy.svg",
    "fig8-execution.svg",
    "report.html",
];

impl SweepResult {
    /// The `n` instances with the longest wall time, slowest first (ties by grid order).
    pub fn slowest(&self, n: usize) -> Vec<&SweepRow> {
        let mut v: Vec<&SweepRow> = self.rows.iter().collect();
        v.sort_by(|a, b| b.total_s.total_cmp(&a.total_s));
        v.truncate(n);
        v
    }

    /// Writes [`OUTPUT_FILES`] into `dir` (created if missing); returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
        let io = |path: &Path, e: std::io::Error| SweepError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let charts = charts::figures(&self.rows)?;
        let mut files: Vec<(String, String)> = vec![
            ("results.csv".into(), csv(&self.rows)),
            ("results.md".into(), markdown(self)),
        ];
        for (name, svg) in &charts {
            files.push((format!("{name}.svg"), svg.clone()));
        }
        files.push(("report.html".into(), html::report(self, &charts)?));
        let mut out = Vec::new();
        for (name, text) in files {
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|e| io(&path, e))?;
            out.push(path);
        }
        Ok(out)
    }
}

/// Runs the sweep: every instance of the grid through the pipeline.
pub fn sweep(opts: &SweepOptions) -> Result<SweepResult, SweepError> {
    run::sweep_with(opts, run::pipeline_runner(opts))
}

/// The arguments of `keen sweep`, as typed.
#[derive(Clone, Debug)]
pub struct SweepRequest {
    /// The members of the rover family (duplicates are run once, in [`Variant::ALL`] order).
    pub variants: Vec<Variant>,
    /// Picture counts ([`parse_axis`]).
    pub pictures: String,
    /// Window counts.
    pub windows: String,
    /// Flex values.
    pub flex: String,
    /// Runs per controller.
    pub runs: usize,
    /// Seed.
    pub seed: u64,
    /// Worker threads (`None`: the number of cores).
    pub jobs: Option<usize>,
    /// Per-instance timeout, seconds.
    pub timeout: f64,
    /// Planner node limit.
    pub max_nodes: u64,
    /// Per-game-solve state limit.
    pub max_states: usize,
    /// Per-game-solve timeout, seconds.
    pub game_timeout: f64,
    /// Output directory.
    pub out: PathBuf,
    /// The DC semantics of every instance.
    pub semantics: Semantics,
}

impl SweepRequest {
    /// The options it asks for, with the progress bar on.
    pub fn options(&self) -> Result<SweepOptions, SweepError> {
        let secs = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v < 1e9 {
                Ok(Duration::from_secs_f64(v))
            } else {
                Err(SweepError::Options(format!(
                    "--{name} must be a positive number of seconds, got {v}"
                )))
            }
        };
        Ok(SweepOptions {
            grid: Grid {
                pictures: parse_axis(&self.pictures)?,
                windows: parse_axis(&self.windows)?,
                flex: parse_axis(&self.flex)?,
            },
            runs: self.runs,
            seed: self.seed,
            jobs: self.jobs.unwrap_or_else(|| SweepOptions::default().jobs),
            timeout: secs("timeout", self.timeout)?,
            max_nodes: self.max_nodes,
            max_states: self.max_states,
            game_timeout: secs("game-timeout", self.game_timeout)?,
            progress: true,
            semantics: self.semantics,
            variants: Variant::ALL
                .into_iter()
                .filter(|v| self.variants.contains(v))
                .collect(),
        })
    }
}

/// `keen sweep`: run, write the files into `req.out`, and say what was done.
pub fn sweep_command(req: &SweepRequest) -> crate::plan_cmd::CommandOutput {
    use crate::exit;
    use crate::plan_cmd::CommandOutput;
    let fail = |e: SweepError| CommandOutput {
        code: exit::INPUT,
        stdout: String::new(),
        stderr: format!("error: {e}\n"),
    };
    let result = match req.options().and_then(|o| sweep(&o)) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let files = match result.write(&req.out) {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    let mut stdout = tables::summary(&result);
    stdout.push_str("\nwritten:\n");
    for f in files {
        stdout.push_str(&format!("  {}\n", f.display()));
    }
    CommandOutput {
        code: exit::OK,
        stdout,
        stderr: String::new(),
    }
}
