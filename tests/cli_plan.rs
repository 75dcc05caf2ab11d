//! `keen plan` (the pipeline) and `keen verify` end to end: exit codes, outputs, files.

mod support;

use std::path::PathBuf;

use support::{corpus, non_dc_satellite_files, rover_files, TINY_DOMAIN, TINY_PROBLEM};

/// `keen args`: exit code, stdout, stderr.
fn keen(args: &[&str]) -> (i32, String, String) {
    let out = support::keen(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The bundled rover instance's files, as arguments.
fn rover(name: &str) -> (String, String) {
    let (d, p) = rover_files(name);
    (d.display().to_string(), p.display().to_string())
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("keen-cli-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Game limits that are deterministic and quick in debug builds.
const QUICK: [&str; 4] = ["--max-states", "1500", "--game-timeout", "600"];

fn plan(d: &str, p: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["plan", "--domain", d, "--problem", p];
    args.extend_from_slice(&QUICK);
    args.extend_from_slice(extra);
    keen(&args)
}

fn verify(d: &str, p: &str, plan: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["verify", "--domain", d, "--problem", p, "--plan", plan];
    args.extend_from_slice(extra);
    keen(&args)
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("{e}: {s}"))
}

#[test]
fn plan_then_verify_a_rover_instance() {
    let (d, p) = rover("p2-w2-f10");
    let out = tmp("p2.json");
    let (code, stdout, stderr) = plan(&d, &p, &["--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    for needle in [
        "native DC: yes",
        "TakingPicture(1, ",
        "goal pic2",
        "expected duration:",
        "worst-case duration:",
        "violations: 0",
        "exit 0: plan found and controller synthesized",
    ] {
        assert!(stdout.contains(needle), "{needle}: {stdout}");
    }
    let (code, stdout, _) = verify(&d, &p, out.to_str().unwrap(), &[]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("plan is valid"));
    // The JSON report carries the same plan, every stage, and the timings apart.
    let (code, stdout, _) = plan(&d, &p, &["--format", "json"]);
    assert_eq!(code, 0);
    let v = json(&stdout);
    assert_eq!(v["format"], "keen-pipeline/1");
    assert_eq!(v["plan"]["status"], "found");
    assert_eq!(
        v["plan"]["plan"],
        json(&std::fs::read_to_string(&out).unwrap())
    );
    assert!(v["plan"]["stats"]["nodes"].as_u64().unwrap() > 0);
    let names: Vec<&str> = v["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["stage"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "parse",
            "check",
            "plan",
            "verify",
            "dc_native",
            "dc_game",
            "controller",
            "simulate"
        ]
    );
    for n in &names {
        assert!(v["timings"]["stages"][n].as_f64().is_some(), "{n}");
    }
    assert_eq!(v["native_dc"]["dynamically_controllable"], true);
    assert!(v["game_dc"]["model"]["locations"].as_u64().unwrap() > 0);
    assert_eq!(v["simulation"]["violations"], 0);
    assert_eq!(v["simulation"]["random"]["runs"], 20);
    assert_eq!(v["exit_code"], 0);
}

#[test]
fn only_stops_early() {
    let (d, p) = rover("p1-w1-f10");
    for (only, last) in [("plan", "plan"), ("verify", "verify"), ("dc", "dc_game")] {
        let (code, stdout, stderr) = plan(&d, &p, &["--only", only, "--format", "json"]);
        assert_eq!(code, 0, "{only}: {stderr}");
        let v = json(&stdout);
        let stages = v["stages"].as_array().unwrap();
        assert_eq!(stages.last().unwrap()["stage"], last, "{only}");
        assert!(v["controller"].is_null() && v["simulation"].is_null());
    }
    let (code, _, stderr) = keen(&["plan", "--domain", &d, "--problem", &p, "--only", "game"]);
    assert_eq!(code, 2, "{stderr}");
}

#[test]
fn out_dir_writes_every_file() {
    let (d, p) = rover("p1-w1-f10");
    let dir = tmp("out-dir");
    let (code, _, stderr) = plan(&d, &p, &["--out-dir", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let read =
        |n: &str| std::fs::read_to_string(dir.join(n)).unwrap_or_else(|e| panic!("{n}: {e}"));
    let sys = tga::xta::parse(&read("model.xta"), "model.xta").expect("model.xta loads back");
    tga::model::Network::compile(&sys).expect("model.xta compiles");
    tga::xml::parse(&read("model.xml"), "model.xml").expect("model.xml loads back");
    assert!(read("model.q").starts_with("control: A["));
    let c =
        keen::exec::Controller::from_json(&read("controller.json")).expect("controller.json loads");
    assert_eq!(
        *c.plan(),
        planner::plan::Plan::from_json(&read("plan.json")).unwrap()
    );
    assert!(read("report.md").contains("| stage | status | time | summary |"));
}

#[test]
fn same_seed_same_report() {
    let (d, p) = rover("p2-w3-f10");
    let args = ["--format", "json", "--seed", "7", "--sim-seed", "4"];
    let a = plan(&d, &p, &args);
    let b = plan(&d, &p, &args);
    let strip = |s: &str| {
        let mut v = json(s);
        v.as_object_mut()
            .unwrap()
            .remove("timings")
            .expect("a timings object");
        v
    };
    assert_eq!(a.0, 0);
    assert_eq!(strip(&a.1), strip(&b.1));
}

#[test]
fn an_infeasible_instance_exits_1() {
    let dir = tmp("p1-w1-f60");
    let (code, _, stderr) = keen(&[
        "gen",
        "rover",
        "--pictures",
        "1",
        "--windows",
        "1",
        "--flex",
        "60",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let (d, p) = (dir.join("rover.ddl"), dir.join("rover.pdl"));
    let (code, stdout, _) = plan(d.to_str().unwrap(), p.to_str().unwrap(), &[]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("search space exhausted"), "{stdout}");
    // A bundled one: three pictures with 20 s of tolerance do not fit (DESIGN §7).
    let (d, p) = rover("p3-w1-f20");
    let (code, stdout, _) = plan(&d, &p, &["--format", "json"]);
    assert_eq!(code, 1, "{stdout}");
    assert_eq!(json(&stdout)["plan"]["status"], "no_plan");
}

#[test]
fn a_won_game_gives_the_strategy_controller_and_the_optimal_bound() {
    let dir = tmp("tiny");
    std::fs::create_dir_all(&dir).unwrap();
    let (d, p) = (dir.join("tiny.ddl"), dir.join("tiny.pdl"));
    std::fs::write(&d, TINY_DOMAIN).unwrap();
    std::fs::write(&p, TINY_PROBLEM).unwrap();
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    let (code, stdout, stderr) = plan(d, p, &["--optimal", "--format", "json"]);
    assert_eq!(code, 0, "{stderr}");
    let v = json(&stdout);
    assert_eq!(v["game_dc"]["verdict"], "winning");
    // Done starts once Idle (at least 1) and Moving (5 to 10, nature's) are over: 11 at worst.
    assert_eq!(v["optimal"]["worst_case"]["value"], 11);
    assert_eq!(v["optimal"]["agrees"], true);
    assert_eq!(v["controller"]["kind"]["type"], "tga_strategy");
    assert_eq!(v["controller"]["route"], "game, time-optimal");
    assert_eq!(v["simulation"]["violations"], 0);
    assert!(v["simulation"]["worst_observed"].as_f64().unwrap() <= 11.0);
    let (code, stdout, _) = plan(d, p, &["--controller", "dispatcher", "--format", "json"]);
    assert_eq!(code, 0);
    assert_eq!(
        json(&stdout)["controller"]["kind"]["type"],
        "stnu_dispatcher"
    );
}

#[test]
fn verify_rejects_a_tampered_plan() {
    let (d, p) = rover("p1-w1-f10");
    let out = tmp("p1.json");
    assert_eq!(
        keen(&[
            "plan",
            "--domain",
            &d,
            "--problem",
            &p,
            "--out",
            out.to_str().unwrap()
        ])
        .0,
        0
    );
    let text = std::fs::read_to_string(&out)
        .unwrap()
        .replace("\"GoingTo\"", "\"Flying\"");
    let bad = tmp("p1-bad.json");
    std::fs::write(&bad, text).unwrap();
    let (code, stdout, _) = verify(&d, &p, bad.to_str().unwrap(), &["--format", "json"]);
    assert_eq!(code, 1, "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert!(v["violations"]
        .as_array()
        .unwrap()
        .iter()
        .any(|x| x["kind"] == "value"));
}

#[test]
fn input_errors_and_limits_have_their_exit_codes() {
    let (d, p) = rover("p1-w1-f10");
    let (code, _, stderr) = keen(&["plan", "--domain", "/nonexistent.ddl", "--problem", &p]);
    assert_eq!(code, 2);
    assert!(stderr.contains("cannot read"), "{stderr}");
    let (code, _, stderr) = keen(&["plan", "--domain", &d, "--problem", &d]);
    assert_eq!(code, 2, "{stderr}");
    for flag in ["--timeout", "--game-timeout"] {
        let arg = format!("{flag}=-1");
        let (code, _, stderr) = keen(&["plan", "--domain", &d, "--problem", &p, &arg]);
        assert_eq!(code, 2, "{flag}: {stderr}");
        assert!(stderr.contains(flag), "{stderr}");
    }
    let (code, _, _) = verify(&d, &p, &d, &[]);
    assert_eq!(code, 2);
    // A syntax error: file:line:col in the report.
    let bad = tmp("bad.pdl");
    std::fs::write(&bad, "PROBLEM P (DOMAIN D) {\n  oops\n").unwrap();
    let (code, stdout, stderr) =
        keen(&["plan", "--domain", &d, "--problem", bad.to_str().unwrap()]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(
        stdout.contains(&format!("{}:2:", bad.display())),
        "{stdout}"
    );
    assert!(stderr.contains("error: parse:"), "{stderr}");
    // A limit: the heaviest instance, with a timeout too short to finish.
    let (d5, p5) = rover("p5-w4-f20");
    let (code, stdout, _) = keen(&[
        "plan",
        "--domain",
        &d5,
        "--problem",
        &p5,
        "--timeout",
        "0.001",
    ]);
    assert_eq!(code, 3, "{stdout}");
    assert!(stdout.contains("no plan found within limits"));
}

/// The corpus's resource domain, unchanged: planned, validated and DC by both routes (it was
/// refused before resources were supported).
#[test]
fn the_corpus_resource_domain_plans() {
    let Some(corpus) = corpus("ddl3") else {
        return;
    };
    let (code, stdout, stderr) = keen(&[
        "plan",
        "--domain",
        corpus.join("ddl3__test.ddl").to_str().unwrap(),
        "--problem",
        corpus.join("ddl3__test.pdl").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("valid (independent validator)"), "{stdout}");
    assert!(stdout.contains("agrees with the native check"), "{stdout}");
    assert!(!stderr.contains("not supported"), "{stderr}");
}

#[test]
fn non_dc_plans_only_on_request() {
    let Some((d, p)) = non_dc_satellite_files() else {
        return;
    };
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    // Non-DC when its timelines are completed to the horizon (with open tails it is DC).
    let (code, stdout, _) = keen(&[
        "plan",
        "--domain",
        d,
        "--problem",
        p,
        "--complete-timelines",
    ]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stdout.contains("none is dynamically controllable"),
        "{stdout}"
    );
    // With --allow-non-dc the plan is found and judged: not DC by both routes (or the game
    // undecided), no controller, exit 1; `--only plan` stops before the judgement.
    let (code, stdout, stderr) = plan(
        d,
        p,
        &["--allow-non-dc", "--complete-timelines", "--format", "json"],
    );
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stderr.contains("NOT dynamically controllable"), "{stderr}");
    let v = json(&stdout);
    assert_eq!(v["native_dc"]["dynamically_controllable"], false);
    assert_ne!(v["game_dc"]["verdict"], "winning");
    assert!(v["controller"].is_null() && v["errors"].as_array().unwrap().is_empty());
    let (code, _, stderr) = plan(
        d,
        p,
        &["--allow-non-dc", "--complete-timelines", "--only", "plan"],
    );
    assert_eq!(code, 0, "{stderr}");
}

/// The drill/radio instance whose radio must start at the very instant a drilling ends
/// (`keen::exec::drill_radio_texts`): it has a DC plan only when the controller may react at
/// the instant of an observation.
fn at_the_instant() -> (String, String) {
    let (domain, problem) = keen::exec::drill_radio_texts((0, 0), 1);
    let (d, p) = (tmp("instant.ddl"), tmp("instant.pdl"));
    std::fs::write(&d, domain).unwrap();
    std::fs::write(&p, problem).unwrap();
    (d.display().to_string(), p.display().to_string())
}

#[test]
fn the_semantics_decides_the_plan_and_every_report_names_it() {
    let (d, p) = at_the_instant();
    let (code, stdout, stderr) = plan(&d, &p, &[]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stdout
            .contains("semantics: standard (the controller reacts strictly after an observation)")
            && stdout.contains("none is dynamically controllable"),
        "{stdout}"
    );
    let dir = tmp("instant-out");
    let (code, stdout, stderr) = plan(
        &d,
        &p,
        &[
            "--semantics",
            "instantaneous",
            "--out-dir",
            dir.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    for needle in [
        "semantics: instantaneous (the controller may react at the instant of an observation)",
        "dynamically controllable (RUL⁻, instantaneous semantics)",
        "game DC: winning",
        "native DC: yes (instantaneous semantics",
        "1 ticks per unit",
        "0 violation(s)",
    ] {
        assert!(stdout.contains(needle), "{needle}\n{stdout}");
    }
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("semantics: instantaneous"), "{report}");
    let c = json(&std::fs::read_to_string(dir.join("controller.json")).unwrap());
    assert_eq!(c["semantics"], "instantaneous");
    assert_eq!(c["kind"]["type"], "tga_strategy");
    // JSON: the options, the native record and every simulation batch.
    for extra in [&[][..], &["--controller", "dispatcher", "--optimal"][..]] {
        let mut args = vec!["--semantics", "instantaneous", "--format", "json"];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = plan(&d, &p, &args);
        assert_eq!(code, 0, "{stdout}{stderr}");
        let v = json(&stdout);
        assert_eq!(v["options"]["semantics"], "instantaneous");
        assert_eq!(v["native_dc"]["semantics"], "instantaneous");
        for batch in ["random", "latest", "adversarial"] {
            assert_eq!(
                v["simulation"][batch]["semantics"], "instantaneous",
                "{batch}"
            );
        }
        assert_eq!(v["simulation"]["violations"], 0);
        if extra.contains(&"--optimal") {
            // The game confirms the native time-optimal makespan in this semantics.
            assert_eq!(v["optimal"]["agrees"], true, "{v:#}");
            assert_eq!(v["optimal"]["scale"], 1);
            assert_eq!(v["controller"]["route"], "native, time-optimal");
        }
    }
}

/// A contingent duration with lower bound 0 under instantaneous reaction is decided by Morris
/// (RUL⁻'s rules do not hold there), and the native line names the algorithm that decided.
#[test]
fn the_native_line_names_the_algorithm_that_decided() {
    let d = tmp("zero.ddl");
    let p = tmp("zero.pdl");
    std::fs::write(
        &d,
        "DOMAIN Z {
  TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable ArmT (Idle(), Go()) {
    VALUE Idle() [1, +INF] MEETS { Go(); }
    VALUE <u> Go() [0, 5] MEETS { Idle(); } }
  COMPONENT Arm {FLEXIBLE arm(primitive)} : ArmT;
}",
    )
    .unwrap();
    std::fs::write(
        &p,
        "PROBLEM ZP (DOMAIN Z) { g1 <goal> Arm.arm.Go() AT [0, 10] [0, 20] [0, 5]; }",
    )
    .unwrap();
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    for (semantics, by) in [("instantaneous", "Morris 2014"), ("standard", "RUL⁻")] {
        let (code, stdout, stderr) = plan(d, p, &["--semantics", semantics]);
        assert_eq!(code, 0, "{stdout}{stderr}");
        let line = format!("dynamically controllable ({by}, {semantics} semantics)");
        assert!(stdout.contains(&line), "{line}\n{stdout}");
    }
}
