//! `keen execute` refuses input lines that contradict earlier ones (a clock going back, an
//! event observed twice), with their line numbers, and goes on; a line that is not UTF-8 is
//! a warning on stderr; an unknown token is an error of its line, not the end of the session.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use keen::exec::{rover_plan, Controller};
use keen::rover::RoverParams;

/// The controller of PROTOCOL.md's transcript (rover, 1 picture, 1 window, 10 s of
/// flexibility: token 1 `GoingTo` lasts 10-20 from time 1).
fn controller() -> PathBuf {
    let plan = rover_plan(RoverParams {
        pictures: 1,
        windows: 1,
        flex: 10,
    })
    .expect("rover plan");
    let c = Controller::from_plan(plan).expect("DC");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_execute");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("c-{:?}.json", std::thread::current().id()));
    std::fs::write(&path, c.to_json()).unwrap();
    path
}

/// Exit code, stdout lines as JSON, stderr.
fn execute(input: &[u8]) -> (Option<i32>, Vec<serde_json::Value>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_keen"))
        .args(["execute", "--controller"])
        .arg(controller())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    let lines = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect("every output line is JSON"))
        .collect();
    (
        out.status.code(),
        lines,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn errors(lines: &[serde_json::Value]) -> Vec<&str> {
    lines.iter().filter_map(|l| l["error"].as_str()).collect()
}

/// The executive's answer to the input after `{"now": 1}`: GoingTo (token 1) started at 1.
const START: &str = "{\"now\": 1}\n";

#[test]
fn a_clock_going_back_is_refused_with_its_line() {
    let input = format!("{START}{{\"now\": 5}}\n{{\"now\": 4}}\n{{\"now\": 6}}\n");
    let (code, lines, stderr) = execute(input.as_bytes());
    assert_eq!(code, Some(0), "{lines:?}{stderr}");
    assert_eq!(
        errors(&lines),
        ["line 3: the clock went back: now 4, but line 2 said 5"],
        "{lines:?}"
    );
    // An observation's time sets the clock too; the session goes on after the refusal.
    let input = format!("{START}{{\"observe\": \"ended\", \"token\": 1, \"time\": 14}}\n{{\"now\": 13}}\n{{\"now\": 15}}\n");
    let (code, lines, _) = execute(input.as_bytes());
    assert_eq!(code, Some(0));
    assert_eq!(
        errors(&lines),
        ["line 3: the clock went back: now 13, but line 2 said 14"],
        "{lines:?}"
    );
    assert!(
        lines.last().unwrap().get("wait_until").is_some(),
        "{lines:?}"
    );
}

#[test]
fn an_observation_contradicting_an_earlier_one_is_refused() {
    let ended = |t: i64| format!("{{\"observe\": \"ended\", \"token\": 1, \"time\": {t}}}\n");
    let input = format!("{START}{}{}{}", ended(14), ended(15), ended(14));
    let (code, lines, _) = execute(input.as_bytes());
    assert_eq!(code, Some(0), "{lines:?}");
    assert_eq!(
        errors(&lines),
        [
            "line 3: contradicts line 2: token 1 ended at 14",
            "line 4: token 1 ended at 14 already observed on line 2"
        ],
        "{lines:?}"
    );
    // The first observation stands: GoingTo's end executed PointingAt's end at 14 + ε.
    assert!(
        lines.iter().any(|l| l["execute"]["time"]
            .as_f64()
            .is_some_and(|t| t > 14.0 && t < 15.0)),
        "{lines:?}"
    );
}

#[test]
fn a_line_that_is_not_utf8_is_a_warning() {
    let mut input = START.as_bytes().to_vec();
    input.extend_from_slice(b"\xff\xfe{\"now\": 2}\n{\"now\": 3}\n");
    let (code, lines, stderr) = execute(&input);
    assert_eq!(code, Some(0), "{lines:?}{stderr}");
    assert_eq!(stderr, "warning: line 2: not UTF-8, ignored\n");
    assert!(errors(&lines).is_empty(), "{lines:?}");
    // Line 3 was read and answered.
    assert!(
        lines.last().unwrap().get("wait_until").is_some(),
        "{lines:?}"
    );
}

#[test]
fn an_unknown_token_is_an_error_of_its_line() {
    let input = format!(
        "{START}{{\"observe\": \"ended\", \"token\": 99, \"time\": 3}}\n{{\"observe\": \"ended\", \"token\": 1, \"time\": 14}}\n"
    );
    let (code, lines, _) = execute(input.as_bytes());
    assert_eq!(code, Some(0), "{lines:?}");
    assert_eq!(
        errors(&lines),
        ["line 2: no token 99 in the plan"],
        "{lines:?}"
    );
    assert!(
        lines.iter().all(|l| l.get("rejected").is_none()),
        "{lines:?}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l["execute"]["time"].as_f64().is_some_and(|t| t > 14.0)),
        "the session went on: {lines:?}"
    );
}

#[test]
fn a_rejection_names_its_line() {
    // PointingAt (token 5) ends when the executive decides: nature cannot end it.
    let input = format!("{START}{{\"observe\": \"ended\", \"token\": 5, \"time\": 1}}\n");
    let (code, lines, _) = execute(input.as_bytes());
    assert_eq!(code, Some(1), "{lines:?}");
    let last = lines.last().unwrap();
    assert!(last["rejected"]["rule"]
        .as_str()
        .unwrap()
        .contains("controllable"));
    assert_eq!(last["line"], 2, "{lines:?}");
}
