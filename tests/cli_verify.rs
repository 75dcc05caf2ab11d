//! `keen verify --dc native|game|both [--semantics …] [--explain]`: both verdicts with their
//! times, both explanations when not DC, exit codes 0 / 1 / 3.

mod support;

use std::path::PathBuf;

use support::keen_text as keen;

/// The drill/radio instance of `keen::exec::drill_radio_plan` with the radio starting at the
/// very instant a drilling ends: not DC in the standard semantics (the controller reacts
/// strictly after an observation), DC when reactions may be instantaneous.
fn texts() -> (String, String) {
    keen::exec::drill_radio_texts((0, 0), 1)
}

/// Domain, problem and a (non-DC) plan of the drill/radio instance, as paths.
fn drill_radio() -> (String, String, String) {
    let (d, p, plan, _) = support::drill_radio_at_the_instant("cli_verify");
    (d, p, plan)
}

fn verify(extra: &[&str]) -> (i32, String, String) {
    let (d, p, plan) = drill_radio();
    let mut args = vec!["verify", "--domain", &d, "--problem", &p, "--plan", &plan];
    args.extend_from_slice(extra);
    keen(&args)
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("{e}: {s}"))
}

#[test]
fn both_verdicts_by_default_with_their_times() {
    let (code, stdout, stderr) = verify(&[]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stdout.contains("native DC: NO (RUL⁻, standard semantics, checked in "),
        "{stdout}"
    );
    assert!(stdout.contains("game DC: losing ("), "{stdout}");
    assert!(
        stdout.ends_with("dynamically controllable: NO\n"),
        "{stdout}"
    );
    assert!(stdout.contains("--explain prints"), "{stdout}");
    assert_eq!(stderr, "");

    let (code, stdout, _) = verify(&["--format", "json"]);
    assert_eq!(code, 1);
    let v = json(&stdout);
    assert_eq!(v["native"]["dynamically_controllable"], false);
    assert!(v["native"]["time_ms"].as_f64().unwrap() >= 0.0);
    assert_eq!(v["game"]["verdict"], "losing");
    assert!(v["game"]["time_ms"].as_f64().unwrap() > 0.0);
    assert!(v["game"]["states"].as_u64().unwrap() > 0);
    assert_eq!(v["agree"], true);
    assert_eq!(v["dynamically_controllable"], false);
    assert_eq!(v["valid"], true);
}

#[test]
fn explain_gives_the_native_conflict_and_the_game_counter_strategy() {
    let (code, stdout, _) = verify(&["--explain"]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stdout.contains("conflict: semi-reducible negative cycle of value -5"),
        "{stdout}"
    );
    assert!(stdout.contains("counter-strategy"), "{stdout}");
    assert!(stdout.contains("the objective is violated"), "{stdout}");
    let (_, stdout, _) = verify(&["--explain", "--format", "json"]);
    let v = json(&stdout);
    assert!(!v["native"]["conflict"]["edges"]
        .as_array()
        .unwrap()
        .is_empty());
    assert!(
        v["game"]["counter_strategy"]["root"]["state"].is_string(),
        "{v:#}"
    );
}

#[test]
fn semantics_and_single_routes() {
    // An instantaneous reaction meets the [0, 0] delay: DC by both routes, exit 0.
    let (code, stdout, _) = verify(&["--semantics", "instantaneous"]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("native DC: yes") && stdout.contains("game DC: winning"));
    // The report names the semantics it judged in, in text and JSON.
    assert!(stdout.contains("semantics: instantaneous\n"), "{stdout}");
    assert!(
        stdout.contains("native DC: yes (RUL⁻, instantaneous semantics"),
        "{stdout}"
    );
    let (code, stdout, _) = verify(&["--semantics", "instantaneous", "--format", "json"]);
    assert_eq!(code, 0, "{stdout}");
    let v = json(&stdout);
    assert_eq!(v["semantics"], "instantaneous");
    assert_eq!(v["dynamically_controllable"], true);
    let (code, stdout, _) = verify(&[]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stdout.contains("semantics: standard\n")
            && stdout.contains("native DC: NO (RUL⁻, standard semantics"),
        "{stdout}"
    );
    let (code, stdout, _) = verify(&["--dc", "native", "--format", "json"]);
    assert_eq!(code, 1);
    let v = json(&stdout);
    assert!(v["game"].is_null() && v["agree"].is_null(), "{v:#}");
    assert_eq!(v["native"]["dynamically_controllable"], false);
    let (code, stdout, _) = verify(&["--dc", "game", "--format", "json"]);
    assert_eq!(code, 1);
    let v = json(&stdout);
    assert!(v["native"].is_null(), "{v:#}");
    assert_eq!(v["game"]["verdict"], "losing");
}

#[test]
fn the_game_unknown_within_its_state_limit_is_exit_3() {
    let (code, stdout, _) = verify(&["--dc", "game", "--max-states", "3"]);
    assert_eq!(code, 3, "{stdout}");
    assert!(
        stdout.contains("game DC: unknown within limits (states)"),
        "{stdout}"
    );
    assert!(stdout.ends_with("dynamically controllable: unknown within limits\n"));
    // The native route deciding "not DC" decides: exit 1, not 3.
    let (code, stdout, _) = verify(&["--max-states", "3"]);
    assert_eq!(code, 1, "{stdout}");
    // The same default as `keen plan`'s, shown by clap.
    let (_, help, _) = keen(&["verify", "--help"]);
    assert!(help.contains("[default: 20000]"), "{help}");
}

#[test]
fn the_game_of_an_invalid_plan_is_not_run() {
    let (d, _, plan) = drill_radio();
    let moved = PathBuf::from(&plan).with_file_name("longer.pdl");
    // A goal the plan does not reach: the plan breaks the problem, not the domain.
    std::fs::write(
        &moved,
        texts().1.replace(
            "AT [0, +INF] [1, +INF] [1, +INF];\n}",
            "AT [0, +INF] [1, +INF] [1, +INF];\n  g1 <goal> Radio.radio.Sending() AT [0, +INF] [1, +INF] [1, +INF];\n  g0 BEFORE [0, +INF] g1;\n}",
        ),
    )
    .unwrap();
    let (code, stdout, _) = keen(&[
        "verify",
        "--domain",
        &d,
        "--problem",
        moved.to_str().unwrap(),
        "--plan",
        &plan,
        "--semantics",
        "instantaneous",
    ]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stdout.contains("game DC: not run (the game of an invalid plan proves nothing)"),
        "{stdout}"
    );
}

/// The lines of a verify report that judge, without the times.
fn verdicts(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter(|l| !l.starts_with(' ') && !l.starts_with('('))
        .map(|l| l.split(" (").next().unwrap_or(l).to_string())
        .collect()
}

#[test]
fn a_plan2tiga_text_is_read_by_its_content_with_the_verdicts_of_its_json() {
    let (d, p, plan) = drill_radio();
    let json_plan =
        planner::plan::Plan::from_json(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    // As PLATINUm names its plans: no extension says what the file is.
    let text_path = PathBuf::from(&plan).with_file_name("drill_radio_p");
    let text = planner::plan2tiga::export(&json_plan).unwrap();
    assert!(text.starts_with("horizon = "), "{text}");
    std::fs::write(&text_path, &text).unwrap();
    let text_path = text_path.to_str().unwrap();
    for semantics in ["standard", "instantaneous"] {
        let run = |file: &str| {
            keen(&[
                "verify",
                "--domain",
                &d,
                "--problem",
                &p,
                "--plan",
                file,
                "--semantics",
                semantics,
            ])
        };
        let (jc, jout, jerr) = run(&plan);
        let (tc, tout, terr) = run(text_path);
        assert_eq!((tc, terr.as_str()), (jc, jerr.as_str()), "{tout}");
        assert!(tout.starts_with("plan is valid\n"), "{tout}");
        assert_eq!(verdicts(&tout), verdicts(&jout), "{tout}\n---\n{jout}");
    }
    // A JSON plan with leading blank lines is still JSON; a text that is neither says which
    // form it was read as.
    let spaced = PathBuf::from(&plan).with_file_name("spaced.txt");
    std::fs::write(
        &spaced,
        format!("\n  {}", std::fs::read_to_string(&plan).unwrap()),
    )
    .unwrap();
    let (code, _, stderr) = keen(&[
        "verify",
        "--domain",
        &d,
        "--problem",
        &p,
        "--plan",
        spaced.to_str().unwrap(),
        "--dc",
        "native",
    ]);
    assert_eq!(code, 1, "{stderr}");
    let junk = PathBuf::from(&plan).with_file_name("junk.json");
    std::fs::write(
        &junk,
        "horizon = 10\nplan { timelines { Drill { token 1 } } }\n",
    )
    .unwrap();
    let (code, _, stderr) = keen(&[
        "verify",
        "--domain",
        &d,
        "--problem",
        &p,
        "--plan",
        junk.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("junk.json:2:36: expected `{`") && stderr.contains("plan2tiga"),
        "{stderr}"
    );
}

#[test]
fn a_plan_for_another_domain_or_problem_is_refused_in_one_line_naming_both() {
    let (d, p, plan) = drill_radio();
    let mut v = json(&std::fs::read_to_string(&plan).unwrap());
    assert_eq!(v["domain"], "DRILL_RADIO", "{v:#}");
    assert_eq!(v["problem"], "DRILL_RADIO_1", "{v:#}");
    for (field, other, rest) in [
        ("domain", "SATELLITE", "problem `DRILL_RADIO_1`"),
        ("problem", "DRILL_RADIO_2", "domain `DRILL_RADIO`"),
    ] {
        let original = v[field].clone();
        v[field] = serde_json::Value::String(other.into());
        let moved = PathBuf::from(&plan).with_file_name(format!("{field}.json"));
        std::fs::write(&moved, v.to_string()).unwrap();
        v[field] = original;
        let (code, stdout, stderr) = keen(&[
            "verify",
            "--domain",
            &d,
            "--problem",
            &p,
            "--plan",
            moved.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{stdout}{stderr}");
        assert_eq!(stdout, "");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.contains(&format!("`{other}`"))
                && stderr.contains(rest)
                && stderr
                    .contains("not for the domain `DRILL_RADIO` and problem `DRILL_RADIO_1` given"),
            "{stderr}"
        );
    }
}
