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

/// `keen dc` on `file` (named `name`): exit code and standard output.
fn dc_run(name: &str, text: &str, args: &[&str]) -> (Option<i32>, String) {
    let path = temp(name, text);
    let out = keen().arg("dc").args(args).arg(&path).output().unwrap();
    (out.status.code(), String::from_utf8(out.stdout).unwrap())
}

/// The CSTNU Tool's keys around `body`.
fn stnu_file(body: &str) -> String {
    format!(
        concat!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
            "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns/graphml\">\n",
            "<key id=\"Type\" for=\"edge\"><default>requirement</default></key>\n",
            "<key id=\"Value\" for=\"edge\"><default></default></key>\n",
            "<key id=\"LabeledValue\" for=\"edge\"><default></default></key>\n",
            "<graph edgedefault=\"directed\">\n{}</graph>\n</graphml>\n"
        ),
        body
    )
}

fn ctg(a: &str, c: &str, l: &str, u: &str) -> String {
    format!(
        "<edge source=\"{a}\" target=\"{c}\"><data key=\"Type\">contingent</data><data key=\"LabeledValue\">LC({c}):{l}</data></edge>\n\
         <edge source=\"{c}\" target=\"{a}\"><data key=\"Type\">contingent</data><data key=\"LabeledValue\">UC({c}):{u}</data></edge>\n"
    )
}

/// Issue 16's reproducers, each answered "DC", exit 0, before: now an error with its line
/// and column (exit 2), or the right verdict.
#[test]
fn malformed_stnu_files_are_errors_not_verdicts() {
    let nodes = "<node id=\"A\"/>\n<node id=\"C\"/>\n<node id=\"X\"/>\n";
    // X due within 5 of A and exactly 3 after C ∈ [A+1, A+10]: not DC.
    let deadline = "<edge source=\"A\" target=\"X\"><data key=\"Value\">5</data></edge>\n";
    let body = format!(
        "{nodes}{}<edge source=\"C\" target=\"X\"><data key=\"Value\">3</data></edge>\n\
         <edge source=\"X\" target=\"C\"><data key=\"Value\">-3</data></edge>\n{deadline}",
        ctg("A", "C", "1", "-10")
    );
    let whole = stnu_file(&body);
    let (code, text) = dc_run("whole.stnu", &whole, &[]);
    assert_eq!(code, Some(1), "{text}");
    let header = &whole[..whole.find("<key id=\"Value\"").unwrap() + 10];
    let cases: Vec<(&str, String, &str)> = vec![
        ("header.stnu", header.to_string(), ":4:1: malformed XML"),
        (
            "truncated.stnu",
            whole[..whole.find("<edge source=\"C\" target=\"X\"").unwrap()].to_string(),
            ":12:1: unexpected end of file: <graph> opened at 6:1",
        ),
        (
            "after-root.stnu",
            whole.clone() + "<edge source=\"X\" target=\"A\">\n",
            ":17:1: an element after the end of the root element",
        ),
        ("empty.stnu", String::new(), ":1:1: no time point"),
        (
            "two-links.stnu",
            stnu_file(&format!(
                "<node id=\"A1\"/>\n<node id=\"A2\"/>\n<node id=\"C\"/>\n{}{}",
                ctg("A1", "C", "1", "-5"),
                ctg("A2", "C", "2", "-6")
            )),
            ":12:1: time point `C` is the contingent point of two contingent links",
        ),
        (
            "wrap.stnu",
            stnu_file(&format!(
                "<node id=\"A\"/>\n<node id=\"Y\"/>\n{}",
                ctg("A", "Y", "1", "-9223372036854775808")
            )),
            ":10:",
        ),
    ];
    for (name, text, want) in cases {
        let (code, out) = dc_run(name, &text, &[]);
        assert_eq!(code, Some(2), "{name}: {out}");
        assert!(out.contains(&format!("{name}{want}")), "{name}: {out}");
        let (code, out) = dc_run(name, &text, &["--format", "json"]);
        assert_eq!(code, Some(2), "{name}: {out}");
        let json: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(
            json["error"].as_str().unwrap().contains(want),
            "{name}: {out}"
        );
    }
    // The deadline inside CDATA is the same deadline.
    let cdata = whole.replace(
        "<data key=\"Value\">5</data>",
        "<data key=\"Value\"><![CDATA[5]]></data>",
    );
    let (code, text) = dc_run("cdata.stnu", &cdata, &[]);
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("NOT DC"), "{text}");
}

#[test]
fn lower_bound_0_is_decided_in_both_semantics() {
    // X exactly at C, which may end at A's instant: DC only with instantaneous reaction.
    let at_c = "ctg A C [0, 10]\nreq C X [0, 0]\n";
    for (semantics, want) in [("standard", 1), ("instantaneous", 0)] {
        for alg in ["morris", "rul"] {
            let (code, text) = dc_run(
                "zero.txt",
                at_c,
                &["--semantics", semantics, "--algorithm", alg],
            );
            assert_eq!(code, Some(want), "{semantics} {alg}: {text}");
        }
    }
    // RUL⁻'s rules fail here: Morris's algorithm decides, and the report says so.
    let (code, text) = dc_run(
        "self.txt",
        "ctg A C [0, 11]\nreq A C [-5, 5]\n",
        &[
            "--semantics",
            "instantaneous",
            "--algorithm",
            "rul",
            "--format",
            "json",
        ],
    );
    assert_eq!(code, Some(1), "{text}");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["algorithm"], "morris", "{text}");
}

/// The native verdict with lower bounds 0 and instantaneous reaction agrees with the timed
/// game, which lets nature end a link at its activation's instant and the controller react
/// after it in the same instant.
#[test]
fn lower_bound_0_native_agrees_with_the_game() {
    use planner::temporal::random::{random_stnu, with_contingent_bounds};
    use rand::{Rng, SeedableRng};
    let opts = tga::game::SolveOptions {
        max_states: 200_000,
        timeout: None,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(160);
    let (mut decided, mut dc, mut zero) = (0, 0, 0);
    for i in 0..150 {
        let n = rng.gen_range(3..=5);
        let (k, m) = (rng.gen_range(1..=2), rng.gen_range(1..=4));
        let drawn = random_stnu(&mut rng, n, k, m, 4);
        let net = with_contingent_bounds(&drawn, |c| (0, c.upper.max(1))).unwrap();
        zero += net.contingents().len();
        let a = keen::vv::compare_stnu(&net, keen::vv::Semantics::InstantaneousReaction, &opts)
            .unwrap();
        if a.game == tga::game::Verdict::Unknown {
            continue;
        }
        decided += 1;
        dc += usize::from(a.native);
        assert!(
            a.agree(),
            "#{i}: native {} game {:?}\n{}",
            a.native,
            a.game,
            planner::temporal::write_text(&net)
        );
    }
    eprintln!("{decided} decided by the game ({dc} DC), {zero} links from 0");
    assert!(
        decided > 100 && dc > 10 && decided - dc > 10,
        "{decided} {dc}"
    );
}

/// Differential test against the CSTNU Tool (`CSTNU_TOOL` = the path of its jar): on the
/// corpus, issue 16's reproducers and random networks, every file the tool decides gets the
/// same verdict from `keen dc --semantics instantaneous`, and every file it refuses is refused
/// (exit 2), except for the one documented extension: contingent links sharing an activation
/// point. Skipped with a message where the tool is not installed.
#[test]
fn verdicts_agree_with_the_cstnu_tool() {
    let Ok(jar) = std::env::var("CSTNU_TOOL") else {
        eprintln!(
            "CSTNU_TOOL is not set (the path of the CSTNU Tool's jar): differential test skipped"
        );
        return;
    };
    let tool = |path: &std::path::Path| -> Option<bool> {
        let out = Command::new("java")
            .args([
                "-cp",
                &jar,
                "it.univr.di.cstnu.algorithms.STNU",
                "-a",
                "RUL2021",
            ])
            .arg(path)
            .output()
            .expect("java runs");
        let text = String::from_utf8_lossy(&out.stdout);
        if text.contains("The given STNU is dynamic controllable!") {
            Some(true)
        } else if text.contains("The given STNU is NOT dynamic controllable!") {
            Some(false)
        } else {
            None
        }
    };
    let mut files: Vec<PathBuf> = Vec::new();
    if let Some(dir) = corpus("stnu/cstnu-tool") {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "stnu") {
                files.push(p);
            }
        }
    }
    {
        use planner::temporal::random::random_stnu;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1616);
        for i in 0..200 {
            let (n, k, m) = (
                rng.gen_range(2..=6),
                rng.gen_range(0..=3),
                rng.gen_range(1..=6),
            );
            let net = random_stnu(&mut rng, n, k, m, 6);
            let text = planner::temporal::write_graphml(&net, "random");
            files.push(temp(&format!("random{i}.stnu"), &text));
        }
    }
    files.sort();
    let mut disagreements = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let shared = planner::temporal::read_graphml("f", &text).is_ok_and(|net| {
            let mut acts: Vec<_> = net.contingents().iter().map(|c| c.activation).collect();
            acts.sort();
            acts.windows(2).any(|w| w[0] == w[1])
        });
        let out = keen()
            .args(["dc", "--semantics", "instantaneous"])
            .arg(path)
            .output()
            .unwrap();
        let keen_says = match out.status.code() {
            Some(0) => Some(true),
            Some(1) => Some(false),
            _ => None,
        };
        let tool_says = tool(path);
        let fine = keen_says == tool_says || (tool_says.is_none() && shared);
        if !fine {
            disagreements.push(format!(
                "{}: tool {tool_says:?}, keen {keen_says:?}",
                path.display()
            ));
        }
    }
    assert!(disagreements.is_empty(), "{}", disagreements.join("\n"));
}
