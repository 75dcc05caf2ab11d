//! `keen dc`: verdicts and exit codes on the CSTNU Tool corpus and on text files, JSON
//! output, conflicts, the dispatchable form, bad input.

mod support;

use std::path::PathBuf;
use std::process::Command;

use support::corpus;

fn keen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_keen"))
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("keen-cli-dc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn corpus_exit_codes_match_verdicts() {
    let Some(dir) = corpus("stnu/cstnu-tool") else {
        return;
    };
    let verdicts = std::fs::read_to_string(dir.join("VERDICTS.tsv")).unwrap();
    for line in verdicts
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let mut cols = line.split('\t');
        let (file, expected) = (cols.next().unwrap(), cols.next().unwrap() == "true");
        for alg in ["morris", "rul"] {
            let out = keen()
                .args([
                    "dc",
                    "--semantics",
                    "instantaneous",
                    "--algorithm",
                    alg,
                    "--format",
                    "json",
                ])
                .arg(dir.join(file))
                .output()
                .unwrap();
            let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(json["dynamically_controllable"], expected, "{file} {alg}");
            assert_eq!(
                out.status.code(),
                Some(if expected { 0 } else { 1 }),
                "{file} {alg}"
            );
        }
    }
}

#[test]
fn explain_dispatchable_and_errors() {
    let not_dc = temp("x-at-c.txt", "ctg A C [1, 10]\nreq C X [0, 0]\n");
    let out = keen()
        .args(["dc", "--explain"])
        .arg(&not_dc)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("NOT DC"), "{text}");
    assert!(
        text.contains("conflict: semi-reducible negative cycle"),
        "{text}"
    );
    assert!(text.contains("from: ctg A C [1, 10]"), "{text}");
    // With instantaneous reaction the same network is DC.
    let out = keen()
        .args(["dc", "--semantics", "instantaneous"])
        .arg(&not_dc)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));

    let dc = temp("wait.txt", "ctg A C [2, 5]\nreq C B [-1, 3]\n");
    let form = dc.with_extension("json");
    let out = keen()
        .args([
            "dc",
            "--algorithm",
            "morris",
            "--format",
            "json",
            "--dispatchable",
        ])
        .arg(&form)
        .arg(&dc)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["dynamically_controllable"], true);
    assert!(json["check_time_ms"].as_f64().unwrap() >= 0.0);
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&form).unwrap()).unwrap();
    assert_eq!(written["waits"].as_array().unwrap().len(), 1, "{written:#}");

    let bad = temp("bad.txt", "ctg A C [-1, 3]\n");
    let out = keen().arg("dc").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("bad.txt:1:9: contingent link A -> C: lower bound -1 is negative"),
        "{text}"
    );
    let out = keen()
        .args(["dc", "/nonexistent/net.stnu"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let broken = temp(
        "broken.stnu",
        "<graphml><graph><edge source=\"A\" target=\"B\"></edge></graph></graphml>",
    );
    let out = keen().arg("dc").arg(&broken).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn the_semantics_is_named_in_the_report_and_the_dispatchable_form() {
    // X exactly at C: DC only when the controller may react at the same instant.
    let net = temp("at-c.txt", "ctg A C [1, 10]\nreq C X [0, 0]\n");
    let run = |semantics: &str, form: &PathBuf| {
        let out = keen()
            .args(["dc", "--format", "json", "--semantics", semantics])
            .arg("--dispatchable")
            .arg(form)
            .arg(&net)
            .output()
            .unwrap();
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (out.status.code(), json)
    };
    let (std_form, inst_form) = (
        net.with_extension("std.json"),
        net.with_extension("inst.json"),
    );
    let (code, json) = run("standard", &std_form);
    assert_eq!((code, &json["semantics"]), (Some(1), &"standard".into()));
    assert!(!std_form.exists(), "no form of a network that is not DC");
    let (code, json) = run("instantaneous", &inst_form);
    assert_eq!(
        (code, &json["semantics"]),
        (Some(0), &"instantaneous".into())
    );
    let form: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&inst_form).unwrap()).unwrap();
    assert_eq!(form["semantics"], "instantaneous");
    assert_eq!(form["ticks_per_unit"], 1);
    let out = keen()
        .args(["dc", "--semantics", "instantaneous"])
        .arg(&net)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("(rul, instantaneous semantics)"), "{text}");
}
