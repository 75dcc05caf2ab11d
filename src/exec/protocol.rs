//! `keen execute` and `keen simulate`: the executive as a JSON-lines process (see
//! PROTOCOL.md) and the simulator's report.

use std::io::{BufRead, Write};

use serde::Deserialize;
use serde_json::json;

use super::{simulate, Controller, Executive, Nature, Observation, ObservationKind, Step};
use crate::exit;
use crate::plan_cmd::CommandOutput;
use planner::plan::TokenId;

fn load(path: &std::path::Path) -> Result<Controller, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("error: cannot read {}: {e}\n", path.display()))?;
    Controller::from_json(&text).map_err(|e| format!("error: {}: {e}\n", path.display()))
}

/// `keen simulate`.
pub fn simulate_command(
    controller: &std::path::Path,
    runs: usize,
    seed: u64,
    nature: Nature,
    json_out: bool,
) -> CommandOutput {
    let c = match load(controller) {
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

/// `keen execute`: reads observations from `input`, writes commands to `output`, until EOF
/// (exit 0), the plan is done (exit 0) or an observation breaks the plan (exit 1).
pub fn execute(
    controller: &Controller,
    input: impl BufRead,
    mut output: impl Write,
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
        json!({"ready": {"origin": origin, "ticks_per_unit": k, "time_points": controller.len()}}),
    )?;
    // Answers with the step at `tick`: commands, then what to wait for.
    let answer = |exec: &mut Executive,
                  out: &mut dyn Write,
                  tick: i64|
     -> Result<Option<u8>, ExecuteError> {
        loop {
            match exec.step(tick) {
                Err(r) => {
                    say(out, json!({"rejected": r}))?;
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
    if let Some(code) = answer(&mut exec, &mut output, 0)? {
        return Ok(code);
    }
    for (n, line) in input.lines().enumerate() {
        let line = line.map_err(ExecuteError::Input)?;
        if line.trim().is_empty() {
            continue;
        }
        let err = |msg: String| json!({"error": format!("line {}: {msg}", n + 1)});
        let parsed: Input = match serde_json::from_str(&line) {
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
                let obs = Observation {
                    kind,
                    token: TokenId(token),
                    time,
                };
                if let Err(r) = exec.observe(obs) {
                    say(&mut output, json!({"rejected": r}))?;
                    return Ok(exit::NEGATIVE);
                }
                let p = controller
                    .point_of(obs.token, end_of(kind))
                    .expect("observed token exists");
                exec.tick_of(p, time).expect("checked by observe")
            }
            Input {
                observe: None,
                token: None,
                time: None,
                now: Some(t),
            } => match t.checked_sub(origin).and_then(|d| d.checked_mul(k)) {
                Some(tick) => tick.max(exec.now()),
                None => {
                    say(&mut output, err(format!("time {t} out of range")))?;
                    continue;
                }
            },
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
        if let Some(code) = answer(&mut exec, &mut output, tick)? {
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

/// `keen execute --controller C`: loads the controller and runs [`execute`] on `input` and
/// `output` (the binary's stdin and stdout).
pub fn execute_command(
    controller: &std::path::Path,
    input: impl BufRead,
    output: impl Write,
) -> Result<u8, ExecuteError> {
    let c = load(controller).map_err(ExecuteError::Controller)?;
    execute(&c, input, output)
}
