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
