//! `keen plan` (the pipeline of [`crate::pipeline`]) and `keen verify`: load a domain and
//! problem, run the stages or validate a plan, render the result. The binary prints [`CommandOutput`]
//! and exits with its code (DESIGN §8).

use std::path::{Path, PathBuf};
use std::time::Duration;

use domain_lang::diagnostic::render_text;
use domain_lang::lower::analyze;
use domain_lang::model::{Domain, Problem};
use domain_lang::source::SourceFile;
use planner::plan::Plan;
use planner::temporal::{self, Algorithm};
use planner::validate::validate;
use serde_json::json;

use crate::exit;
use crate::pipeline::{self, ControllerChoice, Only, Pipeline, PipelineOptions, StageStatus};

/// What a command prints and how it exits.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CommandOutput {
    /// Exit code (see [`crate::exit`]).
    pub code: u8,
    /// Text for standard output.
    pub stdout: String,
    /// Text for standard error.
    pub stderr: String,
}

impl CommandOutput {
    fn input_error(msg: String) -> Self {
        CommandOutput {
            code: exit::INPUT,
            stdout: String::new(),
            stderr: msg,
        }
    }
}

/// Arguments of `keen plan` as the command line gives them.
#[derive(Clone, Debug)]
pub struct PlanRequest {
    /// Domain file.
    pub domain: PathBuf,
    /// Problem file.
    pub problem: PathBuf,
    /// Where to write the plan JSON.
    pub out: Option<PathBuf>,
    /// Where to write plan.json, model.xta/.xml/.q, controller.json and report.md.
    pub out_dir: Option<PathBuf>,
    /// Print the JSON report instead of text.
    pub json: bool,
    /// Search seed (0: heuristic order).
    pub seed: u64,
    /// Planning time limit in seconds (default 60).
    pub timeout: Option<f64>,
    /// Accept a consistent plan that is not dynamically controllable.
    pub allow_non_dc: bool,
    /// Stop after this stage.
    pub only: Option<Only>,
    /// Search the time-optimal strategy when the game is winning.
    pub optimal: bool,
    /// Skip the game route.
    pub no_game: bool,
    /// Which controller to synthesize.
    pub controller: ControllerChoice,
    /// Time limit of one game solve in seconds (default 10).
    pub game_timeout: Option<f64>,
    /// Symbolic-state limit of one game solve.
    pub max_states: Option<usize>,
    /// Simulated runs.
    pub runs: usize,
    /// Simulation seed.
    pub sim_seed: u64,
}

/// A positive, finite number of seconds, or the default.
fn seconds(
    flag: &str,
    v: Option<f64>,
    default: Option<Duration>,
) -> Result<Option<Duration>, String> {
    match v {
        Some(t) if !(t.is_finite() && t > 0.0) => Err(format!(
            "error: {flag} must be a positive number of seconds, got {t}\n"
        )),
        Some(t) => Ok(Some(Duration::from_secs_f64(t))),
        None => Ok(default),
    }
}

impl PlanRequest {
    /// The pipeline options, or the usage error.
    pub fn options(&self) -> Result<PipelineOptions, String> {
        let d = PipelineOptions::default();
        Ok(PipelineOptions {
            seed: self.seed,
            plan_timeout: seconds("--timeout", self.timeout, d.plan_timeout)?,
            allow_non_dc: self.allow_non_dc,
            game: !self.no_game,
            game_timeout: seconds("--game-timeout", self.game_timeout, d.game_timeout)?,
            max_states: self.max_states.unwrap_or(d.max_states),
            optimal: self.optimal,
            runs: self.runs,
            sim_seed: self.sim_seed,
            only: self.only,
            controller: self.controller,
            ..d
        })
    }
}

fn read(path: &Path) -> Result<SourceFile, String> {
    std::fs::read(path)
        .map(|b| {
            SourceFile::new(
                path.display().to_string(),
                String::from_utf8_lossy(&b).into_owned(),
            )
        })
        .map_err(|e| format!("error: cannot read {}: {e}\n", path.display()))
}

/// Read, parse, lower and validate a domain and problem; the rendered diagnostics on error.
pub fn load(domain: &Path, problem: &Path) -> Result<(Domain, Problem), String> {
    let d = read(domain)?;
    let p = read(problem)?;
    let a = analyze(&d.text, Some(&p.text));
    if a.diagnostics.has_errors() {
        let mut s = render_text(&a.diagnostics.domain, &d);
        s.push_str(&render_text(&a.diagnostics.problem, &p));
        return Err(s);
    }
    match (a.domain, a.problem) {
        (Some(d), Some(p)) => Ok((d, p)),
        _ => Err(format!(
            "error: {} has no PROBLEM block\n",
            problem.display()
        )),
    }
}

/// Loads a domain and problem ([`load`]) and a plan file (JSON); the message on error.
pub fn load_plan(
    domain: &Path,
    problem: &Path,
    plan: &Path,
) -> Result<(Domain, Problem, Plan), String> {
    let (d, p) = load(domain, problem)?;
    let text = std::fs::read_to_string(plan)
        .map_err(|e| format!("error: cannot read {}: {e}\n", plan.display()))?;
    let plan = Plan::from_json(&text).map_err(|e| format!("error: {}: {e}\n", plan.display()))?;
    Ok((d, p, plan))
}

/// `keen plan`: the pipeline ([`crate::pipeline`]), its report printed, its files written.
pub fn plan_command(req: &PlanRequest) -> CommandOutput {
    let opts = match req.options() {
        Ok(o) => o,
        Err(e) => return CommandOutput::input_error(e),
    };
    let report = match Pipeline::new(opts).run(&req.domain, &req.problem) {
        Ok(r) => r,
        Err(e) => return CommandOutput::input_error(format!("error: {e}\n")),
    };
    let mut stderr = String::new();
    for st in &report.stages {
        if matches!(st.status, StageStatus::InputError | StageStatus::Bug) {
            stderr.push_str(&format!("error: {}: {}\n", st.stage.name(), st.summary));
        }
    }
    for e in &report.errors {
        stderr.push_str(&format!("error: {e}\n"));
    }
    if report.plan.as_ref().and_then(|p| p.planner_dc) == Some(false) {
        stderr.push_str(
            "warning: the plan is consistent but NOT dynamically controllable (--allow-non-dc)\n",
        );
    }
    let written = (|| -> Result<(), String> {
        if let (Some(out), Some(text)) = (&req.out, &report.artifacts.plan_json) {
            std::fs::write(out, text)
                .map_err(|e| format!("error: cannot write {}: {e}\n", out.display()))?;
        }
        if let Some(dir) = &req.out_dir {
            report.write_dir(dir).map_err(|e| format!("error: {e}\n"))?;
        }
        Ok(())
    })();
    if let Err(e) = written {
        stderr.push_str(&e);
        return CommandOutput {
            code: exit::INPUT,
            stdout: String::new(),
            stderr,
        };
    }
    let stdout = if req.json {
        format!("{:#}\n", report.to_json())
    } else {
        pipeline::render_text(&report)
    };
    CommandOutput {
        code: report.exit_code(),
        stdout,
        stderr,
    }
}

/// `keen verify`: validate a plan file against its domain and problem, and check its network
/// for dynamic controllability. Exit 0 when valid and DC, 1 otherwise.
pub fn verify_command(
    domain: &Path,
    problem: &Path,
    plan_path: &Path,
    json_out: bool,
) -> CommandOutput {
    let (domain, problem, plan) = match load_plan(domain, problem, plan_path) {
        Ok(x) => x,
        Err(e) => return CommandOutput::input_error(e),
    };
    let report = validate(&domain, &problem, &plan);
    let dc = match plan.to_stnu() {
        Ok(Some(net)) => match temporal::check(&net, Algorithm::Rul) {
            Ok(v) => Some(v.is_dc()),
            Err(e) => return CommandOutput::input_error(format!("error: {e}\n")),
        },
        Ok(None) => Some(false),
        Err(e) => return CommandOutput::input_error(format!("error: {e}\n")),
    };
    let ok = report.is_valid() && dc == Some(true);
    let stdout = if json_out {
        format!(
            "{:#}\n",
            json!({"valid": report.is_valid(), "violations": report.violations, "dynamically_controllable": dc})
        )
    } else {
        format!(
            "{report}dynamically controllable: {}\n",
            if dc == Some(true) { "yes" } else { "NO" }
        )
    };
    CommandOutput {
        code: if ok { exit::OK } else { exit::NEGATIVE },
        stdout,
        stderr: String::new(),
    }
}
