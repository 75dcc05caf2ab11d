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
    /// The DC semantics of every stage.
    pub semantics: temporal::Semantics,
    /// Fill every planned timeline from the origin to the horizon (`--complete-timelines`).
    pub complete_timelines: bool,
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
            semantics: self.semantics,
            complete_timelines: self.complete_timelines,
            ..d
        })
    }
}

fn read(path: &Path) -> Result<SourceFile, String> {
    std::fs::read(path)
        .map(|b| {
            SourceFile::new(
                path.display().to_string(),
                // As `keen check` reads it (crate::check): UTF-8, else Mac OS Roman.
                domain_lang::source::decode(&b).0,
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

/// Read a plan text in either form keen reads, told apart by content (a file's extension says
/// nothing: PLATINUm names its plans `…_p`, `plan.txt`): keen's JSON is an object, so it opens
/// with `{`; a plan2tiga text opens with `horizon`, `plan` or a comment, never with `{`.
/// A plan2tiga plan's names are bound to the domain ([`planner::plan2tiga::bind_names`]).
pub fn parse_plan(
    text: &str,
    domain: &Domain,
    problem: &Problem,
    path: &Path,
) -> Result<Plan, String> {
    let body = text.trim_start_matches('\u{feff}').trim_start();
    if body.starts_with('{') {
        return Plan::from_json(text).map_err(|e| format!("error: {}: {e}\n", path.display()));
    }
    let mut plan = planner::plan2tiga::parse(text)
        .map_err(|e| format!("error: {}:{e} (read as plan2tiga text)\n", path.display()))?;
    planner::plan2tiga::bind_names(&mut plan, domain, problem);
    Ok(plan)
}

/// The one-line refusal of a plan whose recorded domain or problem name is not the one given:
/// validating it would report the mismatch as a list of unrelated violations, or nothing at all
/// when only the domain's name differs.
fn check_names(plan: &Plan, d: &Domain, p: &Problem, path: &Path) -> Result<(), String> {
    let differs =
        |recorded: &Option<String>, given: &str| recorded.as_deref().is_some_and(|r| r != given);
    if !differs(&plan.domain, &d.name) && !differs(&plan.problem, &p.name) {
        return Ok(());
    }
    let shown = |x: &Option<String>| {
        x.as_deref()
            .map_or("(none)".to_string(), |s| format!("`{s}`"))
    };
    Err(format!(
        "error: {} is a plan for domain {} and problem {}, not for the domain `{}` and problem `{}` given\n",
        path.display(),
        shown(&plan.domain),
        shown(&plan.problem),
        d.name,
        p.name
    ))
}

/// Loads a domain and problem ([`load`]) and a plan file (keen's JSON or plan2tiga text, see
/// [`parse_plan`]); the message on error, also when the plan names another domain or problem.
pub fn load_plan(
    domain: &Path,
    problem: &Path,
    plan: &Path,
) -> Result<(Domain, Problem, Plan), String> {
    let (d, p) = load(domain, problem)?;
    let bytes =
        std::fs::read(plan).map_err(|e| format!("error: cannot read {}: {e}\n", plan.display()))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| format!("error: {}: not UTF-8 text ({e})\n", plan.display()))?;
    let parsed = parse_plan(&text, &d, &p, plan)?;
    check_names(&parsed, &d, &p, plan)?;
    Ok((d, p, parsed))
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

/// Which dynamic-controllability routes `keen verify` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DcRoutes {
    /// The native STNU checker (RUL⁻) alone.
    Native,
    /// The timed game alone.
    Game,
    /// Both, which must agree.
    Both,
}

/// Arguments of `keen verify`.
#[derive(Clone, Debug)]
pub struct VerifyRequest {
    /// Domain file.
    pub domain: PathBuf,
    /// Problem file.
    pub problem: PathBuf,
    /// Plan file: keen's JSON or plan2tiga text ([`parse_plan`]).
    pub plan: PathBuf,
    /// Print JSON instead of text.
    pub json: bool,
    /// The DC routes to run.
    pub dc: DcRoutes,
    /// The semantics both routes are asked.
    pub semantics: temporal::Semantics,
    /// Explain a negative verdict: the native conflict, the game's counter-strategy.
    pub explain: bool,
    /// Symbolic-state limit of the game (default: `keen plan`'s).
    pub max_states: Option<usize>,
}

/// Levels of the game's counter-strategy that `--explain` prints (as `keen solve` does).
const COUNTER_DEPTH: usize = 8;

/// The native route's verdict and, on request, its conflict.
fn native_route(
    plan: &Plan,
    semantics: temporal::Semantics,
    explain: bool,
) -> Result<(serde_json::Value, String, bool), String> {
    let started = std::time::Instant::now();
    let Some(net) = plan.to_stnu()? else {
        let why = "a contingent duration is unbounded";
        return Ok((
            json!({"dynamically_controllable": false, "time_ms": 0.0, "note": why}),
            format!("native DC: NO ({why})\n"),
            false,
        ));
    };
    let dc = temporal::is_dc(&net, Algorithm::Rul, semantics).map_err(|e| e.to_string())?;
    let ms = started.elapsed().as_secs_f64() * 1e3;
    // Morris keeps the path bookkeeping the conflict needs (RUL⁻ keeps none): only on request.
    let conflict = if !dc && explain {
        temporal::check_with(&net, Algorithm::Morris, semantics)
            .map_err(|e| e.to_string())?
            .conflict
    } else {
        None
    };
    let mut text = format!(
        "native DC: {} (RUL⁻, {semantics} semantics, checked in {ms:.3} ms)\n",
        if dc { "yes" } else { "NO" }
    );
    let explanation = conflict
        .as_ref()
        .map(|c| crate::explain::NativeExplanation::new(plan, c, semantics));
    if let (Some(c), Some(e)) = (&conflict, &explanation) {
        let conflict = crate::dc::conflict_text(&net, c);
        for l in e.to_text().lines().chain(conflict.lines()) {
            text.push_str(&format!("  {l}\n"));
        }
    }
    let value = json!({
        "dynamically_controllable": dc,
        "time_ms": ms,
        "conflict": conflict.as_ref().map(|c| crate::dc::conflict_json(&net, c)),
        "explanation": explanation,
    });
    Ok((value, text, dc))
}

/// The game route's verdict and, on request, nature's counter-strategy.
fn game_route(
    domain: &Domain,
    plan: &Plan,
    req: &VerifyRequest,
) -> Result<(serde_json::Value, String, tga::game::Verdict), String> {
    use tga::game::Verdict;
    let d = PipelineOptions::default();
    let opts = tga::game::SolveOptions {
        max_states: req.max_states.unwrap_or(d.max_states),
        timeout: d.game_timeout,
    };
    let depth = if req.explain { COUNTER_DEPTH } else { 0 };
    let g =
        crate::vv::game_dc(plan, domain, req.semantics, &opts, depth).map_err(|e| e.to_string())?;
    let ms = g.micros as f64 / 1e3;
    let verdict = match g.game {
        Verdict::Winning => "winning".to_string(),
        Verdict::Losing => "losing".to_string(),
        Verdict::Unknown => format!(
            "unknown within limits ({})",
            g.limit.as_deref().unwrap_or("time")
        ),
    };
    let mut text = format!(
        "game DC: {verdict} ({} states, {} locations, {} edges, {} clocks, encoded and solved in {ms:.3} ms)\n",
        g.symbolic_states, g.size.locations, g.size.edges, g.size.clocks
    );
    if let Some(n) = &g.note {
        text.push_str(&format!("  {n}\n"));
    }
    let explanation = match &g.counter {
        Some(c) => Some(
            crate::explain::GameExplanation::new(plan, domain, req.semantics, c)
                .map_err(|e| e.to_string())?,
        ),
        None => None,
    };
    if let (Some(c), Some(e)) = (&g.counter, &explanation) {
        text.extend(e.to_text().lines().map(|l| format!("  {l}\n")));
        text.push_str("  counter-strategy (nature's spoiling moves):\n");
        text.extend(c.to_text().lines().map(|l| format!("    {l}\n")));
    }
    let value = json!({
        "explanation": explanation,
        "verdict": g.game,
        "limit": g.limit,
        "note": g.note,
        "states": g.symbolic_states,
        "model": g.size,
        "time_ms": ms,
        "counter_strategy": g.counter,
    });
    Ok((value, text, g.game))
}

/// What `keen verify` concludes from its parts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Judgement {
    /// DC: `None` when unknown within limits.
    dc: Option<bool>,
    /// Whether native and game agree, when both decided.
    agree: Option<bool>,
    /// Exit code.
    code: u8,
}

/// The judgement from validity, the native verdict (`None`: not run) and the game's (`None`:
/// not run, `Some(None)`: unknown within limits). A route saying not DC decides (the native
/// check is exact, a lost game is a counter-strategy); a disagreement is not DC (a BUG).
fn judge(valid: bool, native: Option<bool>, game: Option<Option<bool>>) -> Judgement {
    let agree = match (native, game) {
        (Some(n), Some(Some(g))) => Some(n == g),
        _ => None,
    };
    let says_no = native == Some(false) || game == Some(Some(false));
    let dc = if says_no {
        Some(false)
    } else if game == Some(None) {
        None
    } else {
        Some(true)
    };
    let code = match dc {
        _ if !valid => exit::NEGATIVE,
        Some(true) => exit::OK,
        Some(false) => exit::NEGATIVE,
        None => exit::LIMIT,
    };
    Judgement { dc, agree, code }
}

/// `keen verify`: validate a plan file against its domain and problem (independent
/// validator), and judge its dynamic controllability by the routes of `req.dc`.
///
/// Exit 0 when valid and DC (every route run says so), 1 when not valid or a route says
/// not DC, 3 when no route says not DC but the game is unknown within its limits, 2 on
/// input errors. Native and game disagreeing is a BUG, reported on stderr, exit 1. The game
/// of an invalid plan proves nothing: it is not run.
pub fn verify_command(req: &VerifyRequest) -> CommandOutput {
    use tga::game::Verdict;
    let (domain, problem, plan) = match load_plan(&req.domain, &req.problem, &req.plan) {
        Ok(x) => x,
        Err(e) => return CommandOutput::input_error(e),
    };
    let report = validate(&domain, &problem, &plan);
    let semantics = req.semantics;
    let mut text = format!("{report}semantics: {semantics}\n");
    let mut stderr = String::new();
    let native = if req.dc != DcRoutes::Game {
        match native_route(&plan, req.semantics, req.explain) {
            Ok((v, t, dc)) => {
                text.push_str(&t);
                Some((v, dc))
            }
            Err(e) => return CommandOutput::input_error(format!("error: {e}\n")),
        }
    } else {
        None
    };
    let game = if req.dc == DcRoutes::Native {
        None
    } else if !report.is_valid() {
        text.push_str("game DC: not run (the game of an invalid plan proves nothing)\n");
        None
    } else {
        match game_route(&domain, &plan, req) {
            Ok((v, t, verdict)) => {
                text.push_str(&t);
                Some((v, verdict))
            }
            Err(e) => {
                return CommandOutput {
                    code: exit::NEGATIVE,
                    stdout: String::new(),
                    stderr: format!("error: BUG: the game route failed on a valid plan: {e}\n"),
                }
            }
        }
    };
    let native_dc = native.as_ref().map(|(_, dc)| *dc);
    let game_dc = match game.as_ref().map(|(_, v)| *v) {
        Some(Verdict::Winning) => Some(Some(true)),
        Some(Verdict::Losing) => Some(Some(false)),
        Some(Verdict::Unknown) => Some(None),
        None => None,
    };
    let Judgement { dc, agree, code } = judge(report.is_valid(), native_dc, game_dc);
    let disagree = agree == Some(false);
    let says_no = dc == Some(false);
    if disagree {
        stderr.push_str(&format!(
            "error: BUG: the DC routes disagree: native says {}, the game says {}. One of them is wrong; please report it with the plan, domain and problem.\n",
            if native_dc == Some(true) { "DC" } else { "not DC" },
            if game_dc == Some(Some(true)) { "winning" } else { "losing" },
        ));
    }
    if !req.explain && says_no && !disagree {
        text.push_str("(--explain prints the native conflict and the game's counter-strategy)\n");
    }
    text.push_str(&format!(
        "dynamically controllable: {}\n",
        match dc {
            Some(true) => "yes",
            Some(false) if disagree => "NO (the routes disagree: a BUG)",
            Some(false) => "NO",
            None => "unknown within limits",
        }
    ));
    let stdout = if req.json {
        format!(
            "{:#}\n",
            json!({
                "valid": report.is_valid(),
                "violations": report.violations,
                "semantics": semantics,
                "native": native.map(|(v, _)| v),
                "game": game.map(|(v, _)| v),
                "agree": agree,
                "dynamically_controllable": dc,
            })
        )
    } else {
        text
    };
    CommandOutput {
        code,
        stdout,
        stderr,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verify_judges_by_every_route_it_ran() {
        let j = |valid, native, game| judge(valid, native, game);
        let ok = |dc, agree, code| Judgement { dc, agree, code };
        // Both agree.
        assert_eq!(
            j(true, Some(true), Some(Some(true))),
            ok(Some(true), Some(true), exit::OK)
        );
        assert_eq!(
            j(true, Some(false), Some(Some(false))),
            ok(Some(false), Some(true), exit::NEGATIVE)
        );
        // A disagreement, either way, is never DC.
        for (n, g) in [(true, false), (false, true)] {
            assert_eq!(
                j(true, Some(n), Some(Some(g))),
                ok(Some(false), Some(false), exit::NEGATIVE)
            );
        }
        // The game unknown: the native "no" decides, a native "yes" is not enough.
        assert_eq!(
            j(true, Some(false), Some(None)),
            ok(Some(false), None, exit::NEGATIVE)
        );
        assert_eq!(j(true, Some(true), Some(None)), ok(None, None, exit::LIMIT));
        assert_eq!(j(true, None, Some(None)), ok(None, None, exit::LIMIT));
        // One route alone.
        assert_eq!(j(true, Some(true), None), ok(Some(true), None, exit::OK));
        assert_eq!(
            j(true, None, Some(Some(false))),
            ok(Some(false), None, exit::NEGATIVE)
        );
        // An invalid plan fails whatever the routes say.
        assert_eq!(j(false, Some(true), None).code, exit::NEGATIVE);
    }
}
