//! Explanations in the domain's terms (issue 14 §4): a plan that is not DC is explained by
//! its tokens (timeline, value, label), the rules and windows that made the links, and times
//! in the domain's units, in `keen verify --explain` (text and JSON) and `keen plan`.

mod support;

use support::{keen, scratch};

/// `Move` lasts 2 to 10 (nature), `Done` must start by 8: consistent, not DC. The conflict
/// is the goal's window, nature's latest `Move` and the fact's least duration.
const DOMAIN: &str = "DOMAIN NDC { TEMPORAL_MODULE tm = [0, 20], 20;
  COMP_TYPE SingletonStateVariable T (Idle(), Move(), Done()) {
    VALUE Idle() [1, +INF] MEETS { Move(); }
    VALUE <u> Move() [2, 10] MEETS { Done(); }
    VALUE Done() [1, +INF] MEETS { Idle(); } }
  COMPONENT C {FLEXIBLE c(primitive)} : T; }
";

const PROBLEM: &str = "PROBLEM NDCP (DOMAIN NDC) {
  f <fact> C.c.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g <goal> C.c.Done() AT [0, 8] [1, +INF] [1, +INF]; }
";

/// The files and the planner's consistent (non-DC) plan, in the scratch folder `dir` (one per
/// test: they run in parallel).
fn files(dir: &str) -> [String; 3] {
    let d = scratch(dir, "ndc.ddl");
    let p = scratch(dir, "ndc.pdl");
    let plan = scratch(dir, "plan.json");
    std::fs::write(&d, DOMAIN).unwrap();
    std::fs::write(&p, PROBLEM).unwrap();
    let [d, p, plan] = [d, p, plan].map(|f| f.to_str().unwrap().to_string());
    let made = keen(&[
        "plan",
        "--domain",
        &d,
        "--problem",
        &p,
        "--allow-non-dc",
        "--only",
        "plan",
        "--out",
        &plan,
    ]);
    assert!(made.status.success(), "{made:?}");
    [d, p, plan]
}

fn verify(files: &[String; 3], json: bool) -> String {
    let [d, p, plan] = files;
    let mut args = vec![
        "verify",
        "--domain",
        d,
        "--problem",
        p,
        "--plan",
        plan,
        "--explain",
    ];
    if json {
        args.extend(["--format", "json"]);
    }
    let out = keen(&args);
    assert_eq!(out.status.code(), Some(1), "not DC: {out:?}");
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn verify_explains_the_conflict_by_tokens_rules_and_windows() {
    let text = verify(&files("explain_verify_text"), false);
    for line in [
        "the end of Move #1 on C.c at most 8 after the origin  [the window of Done #2 on C.c (g)]",
        "nature may make the end of Move #1 on C.c come as late as 10 after the start of Move #1 on C.c  [nature's duration of Move #1 on C.c]",
        "[the window of Idle #0 on C.c (f)]",
        "how nature wins (standard semantics), one line of play:",
    ] {
        assert!(text.contains(line), "missing `{line}` in\n{text}");
    }
}

#[test]
fn verify_json_carries_the_explanation_as_data() {
    let out = verify(&files("explain_verify_json"), true);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let steps = v["native"]["explanation"]["steps"]
        .as_array()
        .expect("steps");
    let kinds: Vec<&str> = steps
        .iter()
        .map(|s| s["cause"]["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["window", "nature_duration", "window"], "{out}");
    assert_eq!(steps[0]["cause"]["token"]["label"], "g");
    assert_eq!(steps[1]["to"]["token"]["value"], "Move");
    assert_eq!(steps[1]["case"], "upper_case");
    assert_eq!(steps[1]["weight"], -10);
    let game = &v["game"]["explanation"];
    assert!(
        game["moves"].as_array().is_some_and(|m| !m.is_empty()),
        "{out}"
    );
    assert!(game["outcome"].is_string(), "{out}");
}

#[test]
fn plan_explains_a_non_dc_plan() {
    let [d, p, _] = files("explain_verify_plan");
    let out = keen(&["plan", "--domain", &d, "--problem", &p, "--allow-non-dc"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("why not DC (standard semantics)")
            && text.contains("[nature's duration of Move #1 on C.c]"),
        "{text}"
    );
}

/// The game's line of play names the plan points its moves execute, at times in the domain's
/// units (the game's clock `t` over its scale, 3 ticks per unit here).
#[test]
fn game_moves_are_named_by_tokens_and_domain_times() {
    use keen::explain::GameExplanation;
    use planner::search::{plan, Options, Outcome};
    use planner::temporal::Semantics;
    use tga::game::{CounterNode, CounterStrategy};
    let (domain, problem) = domain_lang::lower::load(DOMAIN, Some(PROBLEM)).unwrap();
    let opts = Options {
        allow_non_dc: true,
        ..Options::default()
    };
    let Ok(Outcome::Found { plan, .. }) = plan(&domain, &problem.unwrap(), &opts) else {
        panic!("a consistent plan");
    };
    let leaf = |state: &str, environment: &str| CounterNode {
        state: state.into(),
        environment: environment.into(),
        spoiled: None,
        controller: Vec::new(),
    };
    let mut root = leaf(
        "(L_C_c.k0_Idle) t=0",
        "wait forever: the goal is never reached",
    );
    let mut moved = leaf(
        "(L_C_c.k1_Move) t=3",
        "wait 30, then take L_C_c.k1_Move -> L_C_c.k2_Done, SV_C_c.v_Move -> SV_C_c.v_Done",
    );
    moved.spoiled = Some(Box::new(leaf(
        "(L_C_c.k2_Done) t=33",
        "the objective is violated",
    )));
    root.controller.push((
        "controller waits 3 and takes L_C_c.k0_Idle -> L_C_c.k1_Move, SV_C_c.v_Idle -> SV_C_c.v_Move".into(),
        moved,
    ));
    let e = GameExplanation::new(
        &plan,
        &domain,
        Semantics::Standard,
        &CounterStrategy { root },
    )
    .expect("the plan encodes");
    let text = e.to_text();
    for line in [
        "at 1 controller executes the start of Move #1 on C.c",
        "at 11 nature executes the end of Move #1 on C.c",
        "then: the objective is violated",
    ] {
        assert!(text.contains(line), "missing `{line}` in\n{text}");
    }
}
