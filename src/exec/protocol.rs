//! `keen execute` and `keen simulate`: the executive as a JSON-lines process (see
//! PROTOCOL.md) and the simulator's report.

use std::io::{BufRead, Write};

use serde::Deserialize;
use serde_json::json;

use super::{simulate, Controller, Executive, Nature, Observation, ObservationKind, Step};
use crate::exit;
use crate::plan_cmd::CommandOutput;
use planner::plan::TokenId;
use planner::temporal::Semantics;

/// Loads controller.json to run under `semantics`: refused (with the message) when the
/// controller was built for the other one.
fn load(path: &std::path::Path, semantics: Semantics) -> Result<Controller, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("error: cannot read {}: {e}\n", path.display()))?;
    Controller::from_json(&text)
        .and_then(|c| c.require_semantics(semantics).map(|()| c))
        .map_err(|e| format!("error: {}: {e}\n", path.display()))
}

/// `keen simulate --semantics S`: the controller's runs (refused, exit 2, when the
/// controller was synthesized under another semantics than `semantics`).
pub fn simulate_command(
    controller: &std::path::Path,
    runs: usize,
    seed: u64,
    nature: Nature,
    json_out: bool,
    semantics: Semantics,
) -> CommandOutput {
    let c = match load(controller, semantics) {
        Ok(c) => c,
        Err(e) => {
            return CommandOutput {
                code: exit::INPUT,
                stdout: String::new(),
                stderr: e,
            }
        }
    };
    let r = simulate(&c, nature, runs, seed);
    let stdout = if json_out {
        format!(
            "{}\n",
            serde_json::to_string_pretty(&r).expect("report serialises")
        )
    } else {
        r.to_text()
    };
    CommandOutput {
        code: if r.violations == 0 {
            exit::OK
        } else {
            exit::NEGATIVE
        },
        stdout,
        stderr: String::new(),
    }
}

/// One input line.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    observe: Option<ObservationKind>,
    token: Option<u32>,
    time: Option<i64>,
    now: Option<i64>,
}

/// Why [`execute`] could not go on.
#[derive(Debug, thiserror::Error)]
pub enum ExecuteError {
    /// The controller file could not be read or loaded (its message, with the path).
    #[error("{0}")]
    Controller(String),
    /// Reading the input failed.
    #[error("cannot read the input: {0}")]
    Input(#[source] std::io::Error),
    /// Writing a command failed: the commands' reader is gone (a `BrokenPipe`) or the output
    /// is broken; the caller decides (the binary exits quietly on a closed pipe).
    #[error("cannot write the output: {0}")]
    Output(#[source] std::io::Error),
}

/// What the input said so far, to refuse a line that contradicts an earlier one.
#[derive(Default)]
struct Said {
    /// The latest time the input gave (a `now` or an observation's time), and its line.
    clock: Option<(i64, usize)>,
    /// Each observed event (token and end): its time, kind and line.
    observed:
        std::collections::HashMap<(u32, planner::plan::Endpoint), (i64, ObservationKind, usize)>,
}

impl Said {
    /// Why `{"now": t}` on line `n` contradicts an earlier line: the clock went back.
    fn clock_back(&self, t: i64) -> Option<String> {
        let (c, m) = self.clock?;
        (t < c).then(|| format!("the clock went back: now {t}, but line {m} said {c}"))
    }

    /// Why observing `kind` of `token` at `time` contradicts an earlier line: the same event
    /// was already observed (at another time, or as another kind, or even the same again).
    fn contradiction(&self, kind: ObservationKind, token: u32, time: i64) -> Option<String> {
        let &(t, k, m) = self.observed.get(&(token, end_of(kind)))?;
        Some(if (t, k) == (time, kind) {
            format!(
                "token {token} {} at {t} already observed on line {m}",
                kind_name(k)
            )
        } else {
            format!(
                "contradicts line {m}: token {token} {} at {t}",
                kind_name(k)
            )
        })
    }

    fn tick(&mut self, time: i64, line: usize) {
        if self.clock.is_none_or(|(c, _)| time > c) {
            self.clock = Some((time, line));
        }
    }
}

fn kind_name(k: ObservationKind) -> &'static str {
    match k {
        ObservationKind::Started => "started",
        ObservationKind::Ended => "ended",
        ObservationKind::WindowOpened => "window_opened",
        ObservationKind::WindowClosed => "window_closed",
    }
}

/// `keen execute`: reads observations from `input`, writes commands to `output`, until EOF
/// (exit 0), the plan is done (exit 0) or an observation breaks the plan (exit 1). Warnings
/// (a line that is not UTF-8, ignored) go to `diagnostics`; failing to write them is not
/// an error of the session.
///
/// A line the executive cannot take is answered with an `error` naming the line and
/// ignored, the session goes on: not JSON, no such token, a clock that goes back, an
/// observation of an event already observed (at another time: a contradiction; the first
/// observation stands).
pub fn execute(
    controller: &Controller,
    mut input: impl BufRead,
    mut output: impl Write,
    mut diagnostics: impl Write,
) -> Result<u8, ExecuteError> {
    let k = controller.ticks_per_unit();
    let origin = controller.plan().origin;
    let mut exec = Executive::new(controller);
    let say = |out: &mut dyn Write, v: serde_json::Value| -> Result<(), ExecuteError> {
        writeln!(out, "{v}")
            .and_then(|()| out.flush())
            .map_err(ExecuteError::Output)
    };
    say(
        &mut output,
        json!({"ready": {"origin": origin, "ticks_per_unit": k, "time_points": controller.len(), "semantics": controller.semantics()}}),
    )?;
    // Answers with the step at `tick`: commands, then what to wait for.
    let answer = |exec: &mut Executive,
                  out: &mut dyn Write,
                  tick: i64,
                  line: Option<usize>|
     -> Result<Option<u8>, ExecuteError> {
        loop {
            match exec.step(tick) {
                Err(r) => {
                    say(out, json!({"rejected": r, "line": line}))?;
                    return Ok(Some(exit::NEGATIVE));
                }
                Ok(Step::Act { commands }) => {
                    for c in commands {
                        let time = origin as f64 + c.tick as f64 / k as f64;
                        say(
                            out,
                            json!({"execute": {"point": c.point, "end": c.end, "start": c.start, "time": time, "tick": c.tick}}),
                        )?;
                    }
                }
                Ok(Step::Wait { until: Some(t) }) => {
                    let time = origin + (t + k - 1).div_euclid(k);
                    say(out, json!({"wait_until": time, "tick": t}))?;
                    return Ok(None);
                }
                Ok(Step::Wait { until: None }) => {
                    say(out, json!({"wait": "observation"}))?;
                    return Ok(None);
                }
                Ok(Step::Done) => {
                    say(out, json!({"done": true}))?;
                    return Ok(Some(exit::OK));
                }
            }
        }
    };
    if let Some(code) = answer(&mut exec, &mut output, 0, None)? {
        return Ok(code);
    }
    let mut said = Said::default();
    let mut bytes = Vec::new();
    for n in 1.. {
        bytes.clear();
        if input
            .read_until(b'\n', &mut bytes)
            .map_err(ExecuteError::Input)?
            == 0
        {
            break;
        }
        let Ok(line) = std::str::from_utf8(&bytes) else {
            // Not even an error line can quote it; the session goes on.
            let _ = writeln!(diagnostics, "warning: line {n}: not UTF-8, ignored");
            continue;
        };
        if line.trim().is_empty() {
            continue;
        }
        let err = |msg: String| json!({"error": format!("line {n}: {msg}")});
        let parsed: Input = match serde_json::from_str(line) {
            Ok(i) => i,
            Err(e) => {
                say(&mut output, err(e.to_string()))?;
                continue;
            }
        };
        let tick = match parsed {
            Input {
                observe: Some(kind),
                token: Some(token),
                time: Some(time),
                now: None,
            } => {
                let Some(p) = controller.point_of(TokenId(token), end_of(kind)) else {
                    say(&mut output, err(format!("no token {token} in the plan")))?;
                    continue;
                };
                if let Some(why) = said.contradiction(kind, token, time) {
                    say(&mut output, err(why))?;
                    continue;
                }
                let obs = Observation {
                    kind,
                    token: TokenId(token),
                    time,
                };
                if let Err(r) = exec.observe(obs) {
                    say(&mut output, json!({"rejected": r, "line": n}))?;
                    return Ok(exit::NEGATIVE);
                }
                said.observed.insert((token, end_of(kind)), (time, kind, n));
                said.tick(time, n);
                exec.tick_of(p, time).expect("checked by observe")
            }
            Input {
                observe: None,
                token: None,
                time: None,
                now: Some(t),
            } => {
                if let Some(why) = said.clock_back(t) {
                    say(&mut output, err(why))?;
                    continue;
                }
                match t.checked_sub(origin).and_then(|d| d.checked_mul(k)) {
                    Some(tick) => {
                        said.tick(t, n);
                        // The executive's clock may be past `t` by a reaction's ticks.
                        tick.max(exec.now())
                    }
                    None => {
                        say(&mut output, err(format!("time {t} out of range")))?;
                        continue;
                    }
                }
            }
            _ => {
                say(
                    &mut output,
                    err(
                        "expected {\"observe\": KIND, \"token\": ID, \"time\": T} or {\"now\": T}"
                            .into(),
                    ),
                )?;
                continue;
            }
        };
        if let Some(code) = answer(&mut exec, &mut output, tick, Some(n))? {
            return Ok(code);
        }
    }
    Ok(exit::OK)
}

fn end_of(kind: ObservationKind) -> planner::plan::Endpoint {
    match kind {
        ObservationKind::Started | ObservationKind::WindowOpened => planner::plan::Endpoint::Start,
        ObservationKind::Ended | ObservationKind::WindowClosed => planner::plan::Endpoint::End,
    }
}

/// `keen execute --controller C --semantics S`: loads the controller (refused when it was
/// synthesized under another semantics than `semantics`) and runs [`execute`] on `input`,
/// `output` and `diagnostics` (the binary's stdin, stdout and stderr).
pub fn execute_command(
    controller: &std::path::Path,
    semantics: Semantics,
    input: impl BufRead,
    output: impl Write,
    diagnostics: impl Write,
) -> Result<u8, ExecuteError> {
    let c = load(controller, semantics).map_err(ExecuteError::Controller)?;
    execute(&c, input, output, diagnostics)
}
