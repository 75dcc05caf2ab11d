//! The text and Markdown views of a [`PipelineReport`] (the JSON view is its serde form).

use std::fmt::Write;

use tga::game::Verdict;

use planner::temporal::Semantics;

use super::{PipelineReport, Stage, StageStatus};
use crate::exit;

fn status_word(s: StageStatus) -> &'static str {
    match s {
        StageStatus::Ok => "ok",
        StageStatus::Negative => "negative",
        StageStatus::InputError => "input error",
        StageStatus::Limit => "limit",
        StageStatus::Bug => "BUG",
        StageStatus::Skipped => "skipped",
    }
}

fn stage_label(s: Stage) -> &'static str {
    match s {
        Stage::Parse => "parse",
        Stage::Check => "check",
        Stage::Plan => "plan",
        Stage::Verify => "verify",
        Stage::DcNative => "dc native",
        Stage::DcGame => "dc game",
        Stage::Optimal => "optimal",
        Stage::Controller => "controller",
        Stage::Simulate => "simulate",
    }
}

/// Seconds as a short readable duration.
fn time(s: Option<f64>) -> String {
    match s {
        None => "-".into(),
        Some(s) if s < 1e-3 => format!("{:.0} µs", s * 1e6),
        Some(s) if s < 1.0 => format!("{:.1} ms", s * 1000.0),
        Some(s) => format!("{s:.2} s"),
    }
}

/// The controller kind as its controller.json tag (`stnu_dispatcher`, …).
fn kind_label(k: crate::exec::ControllerKind) -> String {
    serde_json::to_value(k)
        .ok()
        .and_then(|v| v["type"].as_str().map(str::to_string))
        .unwrap_or_else(|| format!("{k:?}"))
}

/// The semantics every DC stage, the controller and the simulations were run in, and what
/// it means.
fn semantics_line(r: &PipelineReport) -> String {
    let s = r.options.semantics;
    let meaning = match s {
        Semantics::Standard => "the controller reacts strictly after an observation",
        Semantics::InstantaneousReaction => {
            "the controller may react at the instant of an observation"
        }
    };
    format!("semantics: {s} ({meaning})")
}

/// What the exit code means for this report.
fn outcome(r: &PipelineReport) -> String {
    let what = match r.exit_code {
        exit::OK => match r.options.only {
            None => "plan found and controller synthesized",
            Some(super::Only::Plan) => "plan found",
            Some(super::Only::Verify) => "plan found and valid",
            Some(super::Only::Dc) => "plan found, valid and dynamically controllable",
        },
        exit::NEGATIVE if !r.errors.is_empty() => "a cross-check failed (a bug in keen)",
        exit::NEGATIVE => "no plan, or not controllable",
        exit::INPUT => "bad input",
        exit::LIMIT => "a limit was reached before an answer",
        _ => "unknown",
    };
    format!("exit {}: {what}", r.exit_code)
}

/// The verdict lines: one per DC route and the durations.
fn verdicts(r: &PipelineReport) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(v) = &r.validation {
        out.push(format!(
            "plan verification: {} ({})",
            if v.valid { "valid" } else { "INVALID" },
            time(r.seconds(Stage::Verify))
        ));
    }
    if let Some(n) = &r.native_dc {
        out.push(format!(
            "native DC: {} ({} semantics, {})",
            if n.dynamically_controllable {
                "yes"
            } else {
                "NO"
            },
            n.semantics,
            time(r.seconds(Stage::DcNative))
        ));
    }
    if let Some(g) = &r.game_dc {
        let solve = r.timings.game_solve.unwrap_or(0.0);
        out.push(match g.verdict {
            Verdict::Unknown => format!(
                "game DC: unknown within limits ({} states, {solve:.1} s)",
                g.states
            ),
            v => format!(
                "game DC: {} ({} states, {}){}",
                if v == Verdict::Winning { "yes" } else { "NO" },
                g.states,
                time(r.seconds(Stage::DcGame)),
                if g.agrees == Some(false) {
                    " — DISAGREES WITH THE NATIVE CHECK"
                } else {
                    ""
                }
            ),
        });
    }
    if let Some(o) = &r.optimal {
        out.push(match o.worst_case {
            Some(b) => format!(
                "time-optimal makespan: every planned timeline's last token starts at time {b} against every nature (native; game {:?} at it{}{}; {})",
                o.verdict,
                o.below.map_or(String::new(), |v| format!(", {v:?} one below")),
                if o.agrees == Some(false) { " — DISAGREES" } else { "" },
                time(r.seconds(Stage::Optimal))
            ),
            None => format!("time-optimal makespan: {:?}", o.verdict),
        });
    }
    if let Some(c) = &r.controller {
        let size = match (c.strategy_states, c.strategy_rules) {
            (Some(states), Some(rules)) => format!("{states} discrete states, {rules} rules"),
            _ => format!("{} constraints, {} waits", c.constraints, c.waits),
        };
        out.push(format!(
            "controller: {} ({} route): {} time points, {size}, {} bytes",
            kind_label(c.kind),
            c.route,
            c.time_points,
            c.bytes
        ));
    }
    if let Some(s) = &r.simulation {
        out.push(format!(
            "expected duration: {:.3} ± {:.3} over {} random runs (min {:.3}, max {:.3})",
            s.random.mean, s.random.sd, s.random.runs, s.random.min, s.random.max
        ));
        out.push(format!(
            "worst-case duration: {:.3} observed (latest nature {:.3}, {} adversarial runs); {}",
            s.worst_observed,
            s.latest.max,
            s.adversarial.runs,
            s.worst_bound.map_or(
                "no bound from the plan windows (a last token may start arbitrarily late)".into(),
                |b| format!("bound ≤ {b} from the plan windows")
            )
        ));
        out.push(format!(
            "violations: {} over {} simulated runs",
            s.violations,
            s.random.runs + s.latest.runs + s.adversarial.runs
        ));
    }
    out
}

/// The concise text report: stages with times, the plan's timelines with their windows, the
/// verdicts, the durations, the exit code.
pub fn render_text(r: &PipelineReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "keen plan: {} / {}", r.domain_file, r.problem_file);
    let _ = writeln!(s, "{}", semantics_line(r));
    for st in &r.stages {
        let _ = writeln!(
            s,
            "  {:<10} {:<11} {:>9}  {}",
            stage_label(st.stage),
            status_word(st.status),
            time(r.seconds(st.stage)),
            st.summary
        );
    }
    if !r.diagnostics_text.is_empty() {
        s.push('\n');
        s.push_str(&r.diagnostics_text);
    }
    if let Some(p) = r.found_plan() {
        s.push('\n');
        let _ = write!(s, "{p}");
    }
    let v = verdicts(r);
    if !v.is_empty() {
        s.push('\n');
        for line in v {
            let _ = writeln!(s, "{line}");
        }
    }
    if let Some((n, c)) = r
        .native_dc
        .as_ref()
        .and_then(|n| n.conflict.as_ref().map(|c| (n, c)))
        .filter(|_| r.exit_code != exit::OK)
    {
        if let Some(e) = &n.explanation {
            s.push_str(&e.to_text());
        }
        let _ = writeln!(s, "conflict cycle (value {}):", c.value);
        for e in &c.edges {
            let _ = writeln!(
                s,
                "  t{} -> t{}  weight {}  ({:?}, {:?})",
                e.from.0, e.to.0, e.weight, e.case, e.link
            );
        }
    }
    for e in &r.errors {
        let _ = writeln!(s, "error: {e}");
    }
    let _ = writeln!(s, "{} (total {})", outcome(r), time(Some(r.timings.total)));
    s
}

/// The Markdown report (report.md of `--out-dir`).
pub fn render_markdown(r: &PipelineReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# keen plan: `{}` / `{}`\n",
        r.domain_file, r.problem_file
    );
    let _ = writeln!(s, "**{}**\n", outcome(r));
    let _ = writeln!(s, "{}\n", semantics_line(r));
    let _ = writeln!(s, "| stage | status | time | summary |\n|---|---|---:|---|");
    for st in &r.stages {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            stage_label(st.stage),
            status_word(st.status),
            time(r.seconds(st.stage)),
            st.summary.replace('|', "\\|")
        );
    }
    if !r.diagnostics.is_empty() {
        let _ = writeln!(s, "\n## Diagnostics\n");
        for d in &r.diagnostics {
            let _ = writeln!(
                s,
                "- `{}:{}:{}` {}[{}]: {}",
                d.file, d.line, d.col, d.severity, d.code, d.message
            );
        }
    }
    let v = verdicts(r);
    if !v.is_empty() {
        let _ = writeln!(s, "\n## Verdicts\n");
        for line in v {
            let _ = writeln!(s, "- {line}");
        }
    }
    if !r.errors.is_empty() {
        let _ = writeln!(s, "\n## Errors\n");
        for e in &r.errors {
            let _ = writeln!(s, "- **{e}**");
        }
    }
    if let Some(p) = r.found_plan() {
        let _ = writeln!(s, "\n## Plan (timelines with windows)\n\n```\n{p}```");
    }
    s
}
