//! `--semantics standard|instantaneous` on `keen synthesize`, `keen simulate` and `keen
//! execute`, and the one flag every command shares: on a plan whose radio must start at the
//! very instant a drilling ends (`keen::exec::drill_radio_texts((0, 0), 1)`), DC only with
//! instantaneous reaction, the flag changes the verdict; the controller records its
//! semantics and runs only under it.

mod support;

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use support::keen_text as keen;

fn at_the_instant() -> (String, String, String, PathBuf) {
    support::drill_radio_at_the_instant("cli_semantics")
}

fn synthesize(kind: &str, semantics: &str) -> (i32, String, String, String) {
    let (d, p, plan, dir) = at_the_instant();
    let out = dir
        .join(format!("{kind}-{semantics}.json"))
        .display()
        .to_string();
    let (code, stdout, stderr) = keen(&[
        "synthesize",
        "--domain",
        &d,
        "--problem",
        &p,
        "--plan",
        &plan,
        "--out",
        &out,
        "--kind",
        kind,
        "--semantics",
        semantics,
    ]);
    (code, stdout, stderr, out)
}

#[test]
fn synthesize_decides_by_the_semantics_and_records_it() {
    for kind in ["dispatcher", "strategy"] {
        let (code, stdout, stderr, out) = synthesize(kind, "standard");
        assert_eq!(code, 1, "{kind}: {stdout}{stderr}");
        assert!(stderr.contains("(standard semantics)"), "{kind}: {stderr}");
        assert!(!PathBuf::from(&out).exists());
        let (code, stdout, stderr, out) = synthesize(kind, "instantaneous");
        assert_eq!(code, 0, "{kind}: {stdout}{stderr}");
        assert!(
            stdout.contains("instantaneous semantics, written to")
                && stdout.contains("1 ticks per unit"),
            "{kind}: {stdout}"
        );
        let c: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(c["semantics"], "instantaneous", "{kind}");
    }
}

#[test]
fn a_controller_is_simulated_and_executed_only_under_its_own_semantics() {
    for kind in ["dispatcher", "strategy"] {
        let (code, _, stderr, c) = synthesize(kind, "instantaneous");
        assert_eq!(code, 0, "{stderr}");
        // Under its own semantics: every run checked against every plan constraint, none broken.
        for nature in ["random", "earliest", "latest", "adversarial"] {
            let (code, stdout, stderr) = keen(&[
                "simulate",
                "--controller",
                &c,
                "--runs",
                "30",
                "--nature",
                nature,
                "--semantics",
                "instantaneous",
            ]);
            assert_eq!(code, 0, "{kind} {nature}: {stdout}{stderr}");
            assert!(
                stdout.contains("instantaneous semantics") && stdout.contains("violations: 0"),
                "{stdout}"
            );
        }
        let (code, stdout, _) = keen(&[
            "simulate",
            "--controller",
            &c,
            "--format",
            "json",
            "--semantics",
            "instantaneous",
        ]);
        assert_eq!(code, 0);
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        assert_eq!(v["semantics"], "instantaneous");
        // Mixed: refused with the reason and the way out, nothing simulated.
        let (code, stdout, stderr) = keen(&["simulate", "--controller", &c]);
        assert_eq!(code, 2, "{stdout}");
        assert!(stdout.is_empty());
        assert!(
            stderr.contains(
                "synthesized under the instantaneous semantics, not the standard one asked"
            ) && stderr.contains("--semantics instantaneous"),
            "{stderr}"
        );
        let (code, lines, stderr) = execute(&c, &[], b"{\"now\": 0}\n");
        assert_eq!(code, Some(2));
        assert!(
            lines.is_empty() && stderr.contains("not the standard one asked"),
            "{stderr}"
        );
        let (code, lines, stderr) =
            execute(&c, &["--semantics", "instantaneous"], b"{\"now\": 0}\n");
        assert_eq!(code, Some(0), "{stderr}");
        assert_eq!(lines[0]["ready"]["semantics"], "instantaneous");
        assert_eq!(lines[0]["ready"]["ticks_per_unit"], 1);
    }
}

#[test]
fn a_controller_file_edited_to_the_other_semantics_is_refused_on_loading() {
    for kind in ["dispatcher", "strategy"] {
        let (code, _, stderr, c) = synthesize(kind, "instantaneous");
        assert_eq!(code, 0, "{stderr}");
        let text = std::fs::read_to_string(&c).unwrap();
        let edited = text.replacen(
            "\"semantics\": \"instantaneous\"",
            "\"semantics\": \"standard\"",
            1,
        );
        assert_ne!(edited, text);
        std::fs::write(&c, edited).unwrap();
        // Re-checked in the semantics it claims: the dispatcher's plan is not DC there, the
        // strategy's game is not the one of that semantics.
        let (code, _, stderr) = keen(&["simulate", "--controller", &c]);
        assert_eq!(code, 2, "{kind}");
        let why = if kind == "dispatcher" {
            "not dynamically controllable"
        } else {
            "in the standard semantics"
        };
        assert!(stderr.contains(why), "{kind}: {stderr}");
    }
}

/// `keen execute --controller C extra…` with `input` on stdin: exit code, stdout lines as
/// JSON, stderr.
fn execute(c: &str, extra: &[&str], input: &[u8]) -> (Option<i32>, Vec<serde_json::Value>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_keen"))
        .args(["execute", "--controller", c])
        .args(extra)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A refused controller ends the process before it reads: a closed pipe is fine.
    let _ = child.stdin.take().unwrap().write_all(input);
    let out = child.wait_with_output().unwrap();
    let lines = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (
        out.status.code(),
        lines,
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn every_command_has_the_same_flag() {
    let help = |cmd: &str| {
        let (code, stdout, _) = keen(&[cmd, "--help"]);
        assert_eq!(code, 0);
        // The flag's paragraph: from `--semantics` to its list of values.
        let at = stdout
            .find("--semantics <SEMANTICS>")
            .unwrap_or_else(|| panic!("{cmd} has no --semantics:\n{stdout}"));
        let rest = &stdout[at..];
        let end = rest
            .find("[possible values")
            .and_then(|v| rest[v..].find('\n').map(|e| v + e));
        // Clap lays a short help out on one line, a long one on several: compare the words.
        let words: Vec<&str> = rest[..end.unwrap_or(rest.len())]
            .split_whitespace()
            .collect();
        words.join(" ")
    };
    let plan = help("plan");
    assert!(
        plan.contains("[default: standard]")
            && plan.contains("[possible values: standard, instantaneous]"),
        "{plan}"
    );
    for cmd in [
        "verify",
        "synthesize",
        "simulate",
        "execute",
        "sweep",
        "dc",
        "export",
    ] {
        assert_eq!(help(cmd), plan, "{cmd}");
    }
}
