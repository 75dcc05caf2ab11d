//! The executive and the simulator on rover instances and on a non-DC satellite plan.

mod support;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command as Process, Stdio};

use keen::exec::{
    drill_radio_plan, rover_instance, rover_plan, simulate, Controller, ControllerError,
    ControllerKind, Executive, Nature, Observation, ObservationKind, Rejection, SimulationReport,
    Step,
};
use keen::rover::RoverParams;
use planner::plan::{Controllability, Plan, TimePointId, TokenId, TokenRole};
use support::{non_dc_satellite_files, rover_params, GAME_CLASSES, NATURES};

/// Instances of the family's classes that have a DC plan: 1 to 5 pictures, 1 to 4 windows,
/// flexibility 0, 10, 20 (p5-w4-f10 is the hardest instance with a DC plan).
fn classes() -> Vec<RoverParams> {
    vec![
        rover_params(1, 1, 0),
        rover_params(1, 2, 10),
        rover_params(1, 1, 20),
        rover_params(2, 2, 10),
        rover_params(2, 1, 20),
        rover_params(3, 3, 10),
        rover_params(4, 2, 0),
        rover_params(4, 3, 10),
        rover_params(5, 4, 10),
    ]
}

fn controller(p: RoverParams) -> Controller {
    Controller::from_plan(rover_plan(p).expect("rover plan")).expect("DC rover plan")
}

/// The count; CI runs the tests in release. Unoptimised builds run a tenth of it.
const RUNS: usize = if cfg!(debug_assertions) { 100 } else { 1000 };

/// Plays `c` against every nature, [`RUNS`] runs from `seed` each: no run may break the plan.
/// Returns the reports, nature by nature, for further checks.
fn unbroken_runs(c: &Controller, seed: u64, what: &str) -> Vec<SimulationReport> {
    NATURES
        .iter()
        .map(|&nature| {
            let r = simulate(c, nature, RUNS, seed);
            assert_eq!(
                r.violations,
                0,
                "{what} {nature:?} {:?}: {}",
                c.kind(),
                r.to_text()
            );
            r
        })
        .collect()
}

#[test]
fn dc_rover_plans_never_break_in_1000_runs_per_nature() {
    for p in classes() {
        let c = controller(p);
        for r in unbroken_runs(&c, 42, &format!("{p:?}")) {
            assert!(
                r.min - 1e-9 <= r.mean && r.mean <= r.max + 1e-9,
                "{p:?} {:?}: {r:?}",
                r.nature
            );
            assert!(r.max <= c.plan().horizon as f64);
        }
        // With flexibility, nature's choices may move the plan's end (not always: with the
        // timelines' tails open, the last point may be one nature does not move, a
        // window's fixed end); a quicker nature never makes it later.
        let (e, l) = (
            simulate(&c, Nature::Earliest, 1, 0),
            simulate(&c, Nature::Latest, 1, 0),
        );
        if p.flex > 0 {
            assert!(e.max <= l.max, "{p:?}: earliest {} latest {}", e.max, l.max);
        } else {
            assert_eq!(e.max, l.max);
        }
    }
}

#[test]
fn simulation_is_deterministic_for_a_seed() {
    let c = controller(rover_params(2, 2, 10));
    let a = serde_json::to_string(&simulate(&c, Nature::Random, 50, 9)).unwrap();
    let b = serde_json::to_string(&simulate(&c, Nature::Random, 50, 9)).unwrap();
    let other = serde_json::to_string(&simulate(&c, Nature::Random, 50, 10)).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, other);
}

#[test]
fn controller_json_round_trips() {
    let c = controller(rover_params(1, 1, 10));
    let text = c.to_json();
    let d = Controller::from_json(&text).unwrap();
    assert_eq!(d.to_json(), text);
    assert_eq!(d.kind(), c.kind());
    assert!(matches!(
        Controller::from_json("{"),
        Err(ControllerError::Json(_))
    ));
    let bad = text.replacen("keen-controller/1", "keen-controller/9", 1);
    assert!(matches!(
        Controller::from_json(&bad),
        Err(ControllerError::Format(_))
    ));
}

fn satellite_non_dc_plan() -> Option<Plan> {
    let (d, p) = non_dc_satellite_files()?;
    let d = std::fs::read_to_string(d).unwrap();
    let p = std::fs::read_to_string(p).unwrap();
    let a = domain_lang::lower::analyze(&d, Some(&p));
    // Non-DC when its timelines are completed to the horizon (with open tails it is DC).
    let opts = planner::search::Options {
        allow_non_dc: true,
        complete_timelines: true,
        ..Default::default()
    };
    match planner::search::plan(
        a.domain.as_ref().unwrap(),
        a.problem.as_ref().unwrap(),
        &opts,
    )
    .unwrap()
    {
        planner::search::Outcome::Found { plan, dc, .. } => {
            assert!(!dc, "satellite u10 g1 was expected to give a non-DC plan");
            Some(*plan)
        }
        _ => panic!("no plan for satellite u10 g1"),
    }
}

#[test]
fn a_non_dc_plan_is_refused_and_the_naive_dispatcher_loses_to_the_adversary() {
    let Some(plan) = satellite_non_dc_plan() else {
        return;
    };
    assert!(matches!(
        Controller::from_plan(plan.clone()),
        Err(ControllerError::NotDc(_))
    ));
    let naive = Controller::naive(plan).unwrap();
    let r = simulate(&naive, Nature::Adversarial, 50, 1);
    assert!(r.violations > 0, "{r:?}");
    let f = r.first_failure.expect("a losing run");
    assert!(!f.violations.is_empty());
}

#[test]
fn executive_rejects_observations_the_plan_does_not_allow() {
    let c = controller(rover_params(1, 1, 10));
    let k = c.ticks_per_unit();
    let origin = c.plan().origin;
    // An uncontrollable planned token, and its start's execution by the executive.
    let mut exec = Executive::new(&c);
    let mut now = 0;
    let token = loop {
        match exec.step(now).unwrap() {
            Step::Act { .. } => {}
            Step::Wait { until: Some(t) } => {
                let started = c.plan().tokens().find(|t| {
                    t.controllability == Controllability::Uncontrollable
                        && t.role != TokenRole::Observation
                        && exec.schedule()[t.start.index()].is_some()
                });
                if let Some(t) = started {
                    break t.clone();
                }
                now = t;
            }
            s => panic!("no uncontrollable token started: {s:?}"),
        }
    };
    let start = exec.schedule()[token.start.index()].unwrap();
    assert_eq!(start % k, 0, "started on a whole unit in this plan");
    let min = token.duration.lb.as_finite().unwrap();
    let max = token.duration.ub.as_finite().unwrap();
    let at = |d: i64| observation(ObservationKind::Ended, token.id, origin + start / k + d);
    let mut early = Executive::new(&c);
    let mut late = Executive::new(&c);
    for e in [&mut early, &mut late] {
        step_until_executed(e, token.start, 0);
    }
    let r = early.observe(at(min - 1)).unwrap_err();
    assert_eq!(r.token, Some(token.id));
    assert!(r.rule.contains("too early"), "{r}");
    assert!(r.bound.contains(&format!("[{min}, {max}]")), "{r}");
    let r = late.observe(at(max + 1)).unwrap_err();
    assert!(r.rule.contains("too late"), "{r}");
    // Within bounds it is accepted, and not twice.
    late.observe(at(max)).unwrap();
    assert!(late.observe(at(max)).unwrap_err().rule.contains("twice"));
    // A controllable end is the executive's to decide.
    let ctl = c
        .plan()
        .tokens()
        .find(|t| t.controllability == Controllability::Controllable && t.end.index() != 0)
        .unwrap();
    let r = early
        .observe(observation(ObservationKind::Ended, ctl.id, 1))
        .unwrap_err();
    assert!(r.rule.contains("controllable"), "{r}");
    // Unknown tokens, and window observations of planned tokens.
    let r = early
        .observe(observation(ObservationKind::Ended, TokenId(9999), 1))
        .unwrap_err();
    assert!(r.rule.contains("no such token"), "{r}");
    let r = early
        .observe(observation(ObservationKind::WindowClosed, token.id, 1))
        .unwrap_err();
    assert!(r.rule.contains("not an observation window"), "{r}");
    // A window fixed by the plan: accepted at its time, rejected off it.
    let w = c
        .plan()
        .tokens()
        .find(|t| t.role == TokenRole::Observation && t.end_window.lb == t.end_window.ub)
        .unwrap();
    let fixed = w.end_window.lb.as_finite().unwrap();
    early
        .observe(observation(ObservationKind::WindowClosed, w.id, fixed))
        .unwrap();
    let r = early
        .observe(observation(ObservationKind::WindowClosed, w.id, fixed + 1))
        .unwrap_err();
    assert!(r.rule.contains("outside the plan's window"), "{r}");
    assert_eq!(r.bound, format!("[{fixed}, {fixed}]"));
    // Silence past the latest end is overdue.
    let err = silence_until_rejected(&mut Executive::new(&c), 0, k);
    assert!(err.rule.contains("overdue"), "{err}");
}

/// What nature tells the executive.
fn observation(kind: ObservationKind, token: TokenId, time: i64) -> Observation {
    Observation { kind, token, time }
}

/// Steps `e` from tick `t` on, nature silent, until time point `p` is executed; every command
/// is for the tick it is given at. Returns the tick reached.
fn step_until_executed(e: &mut Executive, p: TimePointId, mut t: i64) -> i64 {
    while e.schedule()[p.index()].is_none() {
        match e.step(t).unwrap() {
            Step::Wait { until: Some(u) } => t = u,
            Step::Act { commands } => assert!(commands.iter().all(|c| c.tick == t)),
            s => panic!("{} not executed: {s:?}", p.0),
        }
    }
    t
}

/// Steps `e` from tick `t` on, nature silent, until the executive rejects the silence (an
/// observation nature owes is overdue).
fn silence_until_rejected(e: &mut Executive, mut t: i64, k: i64) -> Rejection {
    loop {
        match e.step(t) {
            Ok(Step::Wait { until: Some(u) }) => t = u,
            Ok(Step::Wait { until: None }) => t += k,
            Ok(Step::Act { .. }) => {}
            Ok(Step::Done) => panic!("done although nature never answered"),
            Err(r) => return r,
        }
    }
}

fn write_controller(name: &str, c: &Controller) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exec");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, c.to_json()).unwrap();
    p
}

/// `keen execute --controller <controller>` with `input` on stdin.
fn execute(controller: &Path, input: &[u8]) -> std::process::Output {
    let mut child = Process::new(env!("CARGO_BIN_EXE_keen"))
        .args(["execute", "--controller"])
        .arg(controller)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn json_lines_protocol_through_the_binary() {
    let c = controller(rover_params(1, 1, 10));
    let path = write_controller("protocol.json", &c);
    let out = execute(
        &path,
        b"not json\n{\"now\": 0}\n{\"observe\": \"ended\"}\n\n",
    );
    assert_eq!(out.status.code(), Some(0));
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect("every output line is JSON"))
        .collect();
    assert!(
        lines[0]["ready"]["ticks_per_unit"].as_i64().unwrap() >= 1,
        "{lines:?}"
    );
    assert!(lines[1]["execute"].is_object(), "{lines:?}");
    let errors: Vec<_> = lines.iter().filter(|l| l.get("error").is_some()).collect();
    assert_eq!(errors.len(), 2, "{lines:?}");
    assert!(errors[0]["error"].as_str().unwrap().starts_with("line 1:"));
    assert!(lines.iter().any(|l| l.get("wait_until").is_some()));
}

#[test]
fn protocol_reports_a_rejected_observation_and_exits_1() {
    let c = controller(rover_params(1, 1, 10));
    let path = write_controller("reject.json", &c);
    let ctl = c
        .plan()
        .tokens()
        .find(|t| t.controllability == Controllability::Controllable && t.end.index() != 0)
        .unwrap();
    let line = format!(
        "{{\"observe\": \"ended\", \"token\": {}, \"time\": 1}}\n",
        ctl.id.0
    );
    let out = execute(&path, line.as_bytes());
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    let last: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    assert!(
        last["rejected"]["rule"]
            .as_str()
            .unwrap()
            .contains("controllable"),
        "{text}"
    );
}

#[test]
fn simulate_cli_json_reports_violations() {
    let c = controller(rover_params(1, 2, 10));
    let path = write_controller("sim.json", &c);
    let out = Process::new(env!("CARGO_BIN_EXE_keen"))
        .args([
            "simulate",
            "--runs",
            "20",
            "--seed",
            "3",
            "--nature",
            "adversarial",
            "--format",
            "json",
            "--controller",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["violations"], 0);
    assert_eq!(v["runs"], 20);
}

#[test]
fn synthesize_cli_refuses_a_non_dc_plan_with_the_conflict() {
    let Some((d, p)) = non_dc_satellite_files() else {
        return;
    };
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exec");
    std::fs::create_dir_all(&tmp).unwrap();
    let plan = tmp.join("sat_non_dc.json");
    std::fs::write(&plan, satellite_non_dc_plan().unwrap().to_json()).unwrap();
    let out = Process::new(env!("CARGO_BIN_EXE_keen"))
        .arg("synthesize")
        .args([
            "--domain".as_ref(),
            d.as_os_str(),
            "--problem".as_ref(),
            p.as_os_str(),
            "--plan".as_ref(),
            plan.as_os_str(),
        ])
        .args(["--out".as_ref(), tmp.join("never.json").as_os_str()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(
            "not dynamically controllable (standard semantics): conflict cycle of value -"
        ),
        "{err}"
    );
    assert!(!tmp.join("never.json").exists());
}

fn tiny(after: (i64, i64), sends: usize, any: bool) -> (domain_lang::model::Domain, Plan) {
    drill_radio_plan(after, sends, any).expect("drill/radio plan")
}

fn strategy(after: (i64, i64), sends: usize) -> Controller {
    let (d, plan) = tiny(after, sends, false);
    Controller::from_strategy(plan, &d, &tga::game::SolveOptions::default()).expect("winning game")
}

#[test]
fn strategy_controller_never_breaks_the_plan_and_agrees_with_the_dispatcher() {
    for (after, goals) in [((1, 3), 1), ((1, 3), 2), ((0, 5), 2), ((2, 6), 3)] {
        let (_, plan) = tiny(after, goals, false);
        let s = strategy(after, goals);
        assert_eq!(s.kind(), ControllerKind::TgaStrategy);
        let d = Controller::from_plan(plan).expect("DC");
        assert_eq!(s.ticks_per_unit(), d.ticks_per_unit());
        for c in [&s, &d] {
            for r in unbroken_runs(c, 11, &format!("{after:?} x{goals}")) {
                assert!(r.min >= 7.0, "{}", r.to_text());
            }
        }
    }
}

#[test]
fn strategy_controller_round_trips_through_controller_json() {
    let s = strategy((1, 3), 2);
    let text = s.to_json();
    assert!(text.contains("\"tga_strategy\"") && text.contains("\"strategy\""));
    let back = Controller::from_json(&text).unwrap();
    assert_eq!(back.to_json(), text);
    assert_eq!(back.strategy_size(), s.strategy_size());
    for nature in NATURES {
        let (a, b) = (
            simulate(&s, nature, 100, 3),
            simulate(&back, nature, 100, 3),
        );
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
    }
    // From a game solved by the caller: the same controller.
    let (d, plan) = tiny((1, 3), 2, false);
    let g = keen::encode::GameNet::from_plan(&plan, &d, planner::temporal::Semantics::Standard)
        .unwrap();
    let m = g.to_model().unwrap();
    let net = tga::model::Network::compile(&tga::xta::parse(&m.xta, "m.xta").unwrap()).unwrap();
    let q = tga::query::parse_query(&m.query, "m.q").unwrap();
    let game = tga::game::solve(&net, &q, &Default::default()).unwrap();
    let same = Controller::from_solved_game(
        plan,
        &g,
        &m,
        &game.strategy().unwrap(),
        planner::temporal::Semantics::Standard,
    )
    .unwrap();
    assert_eq!(same.to_json(), text);
    // A strategy whose move is not a move of the model, or a kind without its game.
    let broken = text.replacen("\"take\"", "\"jump\"", 1);
    assert!(matches!(
        Controller::from_json(&broken),
        Err(ControllerError::Game(_))
    ));
    let mut file: serde_json::Value = serde_json::from_str(&text).unwrap();
    file.as_object_mut().unwrap().remove("game");
    assert!(matches!(
        Controller::from_json(&file.to_string()),
        Err(ControllerError::Game(_))
    ));
}

#[test]
fn a_non_dc_plan_has_no_winning_strategy_and_the_naive_dispatcher_breaks_it() {
    // Sending must start exactly when the drilling ends: no reaction time.
    let (d, plan) = tiny((0, 0), 1, true);
    match Controller::from_strategy(plan.clone(), &d, &tga::game::SolveOptions::default()) {
        Err(ControllerError::NotWinning(tga::game::Verdict::Losing)) => {}
        r => panic!("expected a losing game, got {:?}", r.map(|c| c.kind())),
    }
    assert!(matches!(
        Controller::from_plan(plan.clone()),
        Err(ControllerError::NotDc(_))
    ));
    let naive = Controller::naive(plan).unwrap();
    let r = simulate(&naive, Nature::Adversarial, 20, 1);
    assert!(r.violations > 0, "{}", r.to_text());
    let f = r.first_failure.unwrap();
    assert!(
        f.violations
            .iter()
            .any(|v| v.contains("violated") || v.contains("deadline")),
        "{:?}",
        f.violations
    );
}

#[test]
fn strategy_executive_rejects_what_the_plan_does_not_allow() {
    let c = strategy((1, 3), 1);
    let k = c.ticks_per_unit();
    let drilling = c
        .plan()
        .tokens()
        .find(|t| t.value == "Drilling")
        .unwrap()
        .clone();
    let started = |e: &mut Executive| {
        step_until_executed(e, drilling.start, 0);
        e.schedule()[drilling.start.index()].unwrap() / k
    };
    let at =
        |s: i64, d: i64| observation(ObservationKind::Ended, drilling.id, c.plan().origin + s + d);
    let mut e = Executive::new(&c);
    let s = started(&mut e);
    let r = e.observe(at(s, 4)).unwrap_err();
    assert!(
        r.rule.contains("too early") && r.bound.contains("[5, 10]"),
        "{r}"
    );
    let r = e.observe(at(s, 11)).unwrap_err();
    assert!(r.rule.contains("too late"), "{r}");
    e.observe(at(s, 7)).unwrap();
    assert!(e.observe(at(s, 7)).unwrap_err().rule.contains("twice"));
    // Not reacting in time breaks the plan: the game's monitor fires, the deadline is named.
    let mut slow = Executive::new(&c);
    let s2 = started(&mut slow);
    slow.observe(at(s2, 7)).unwrap();
    let r = slow.step((s2 + 11) * k).unwrap_err();
    assert!(
        r.rule.contains("deadline of") && r.rule.contains("in [1, 3]"),
        "{r}"
    );
    assert_eq!(r.bound, format!("{}", s2 + 10));
    // The strategy reacts: sending starts 1 to 3 units after the drilling ended.
    let sending = c.plan().tokens().find(|t| t.value == "Sending").unwrap();
    let now = e.now();
    let t = step_until_executed(&mut e, sending.start, now);
    let go = e.schedule()[sending.start.index()].unwrap();
    assert!(((s + 8) * k..=(s + 10) * k).contains(&go), "{go}");
    // Silence past the latest end of sending is overdue.
    let err = silence_until_rejected(&mut e, t, k);
    assert!(err.rule.contains("overdue"), "{err}");
}

mod executive_properties {
    use super::*;
    use proptest::prelude::*;
    use std::sync::OnceLock;

    fn controllers() -> &'static [Controller] {
        static C: OnceLock<Vec<Controller>> = OnceLock::new();
        C.get_or_init(|| vec![controller(rover_params(1, 1, 10)), strategy((1, 3), 2)])
    }

    /// The real time (plan units, times k) of a point that happened.
    fn real(c: &Controller, e: &Executive, p: usize) -> Option<i64> {
        e.schedule()[p].map(|t| t - c.observation_delay(planner::temporal::TimePointId(p as u32)))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Arbitrary observations and probes: never a panic; an observation of nature's end
        /// outside its duration is rejected as too early / too late; one the plan allows is
        /// accepted.
        #[test]
        fn random_observation_sequences(
            which in 0usize..2,
            ops in proptest::collection::vec((0u8..3, 0u32..40, -5i64..120), 1..60),
        ) {
            let c = &controllers()[which];
            let k = c.ticks_per_unit();
            let mut e = Executive::new(c);
            let mut now = 0i64;
            let kinds = [ObservationKind::Started, ObservationKind::Ended,
                ObservationKind::WindowOpened, ObservationKind::WindowClosed];
            for (op, a, b) in ops {
                if op == 0 {
                    now = now.max(b * k);
                    let _ = e.step(now);
                    continue;
                }
                let obs = Observation { kind: kinds[(a % 4) as usize], token: planner::plan::TokenId(a / 2), time: b };
                let before = e.schedule().to_vec();
                let r = e.observe(obs);
                let Some(tok) = c.plan().token(obs.token) else {
                    prop_assert!(r.unwrap_err().rule.contains("no such token"));
                    continue;
                };
                let end = matches!(obs.kind, ObservationKind::Ended | ObservationKind::WindowClosed);
                let p = if end { tok.end } else { tok.start };
                // A link with equal bounds is the dispatcher's to predict (not nature's).
                let link = c
                    .plan()
                    .network
                    .contingents
                    .iter()
                    .find(|l| l.contingent == p)
                    .filter(|_| c.contingent_ticks(planner::temporal::TimePointId(p.0)).is_some());
                match (&r, link) {
                    (Err(rej), _) => prop_assert!(!rej.rule.is_empty()),
                    (Ok(()), Some(l)) => {
                        // Accepted: within the plan's duration of its activation.
                        let ta = real(c, &e, l.activation.index()).expect("activation happened");
                        let d = b * k - ta;
                        prop_assert!(l.bounds.lb.as_finite().is_none_or(|lo| d >= lo * k), "{d}");
                        prop_assert!(l.bounds.ub.as_finite().is_none_or(|hi| d <= hi * k), "{d}");
                        prop_assert!(before[p.index()].is_none());
                    }
                    (Ok(()), None) => {
                        // Only a fixed window may be observed, and it records nothing.
                        prop_assert_eq!(tok.role, TokenRole::Observation);
                        prop_assert_eq!(e.schedule(), &before[..]);
                    }
                }
                let window = matches!(obs.kind, ObservationKind::WindowOpened | ObservationKind::WindowClosed);
                let kind_ok = !window || tok.role == TokenRole::Observation;
                if let (Err(rej), Some(l), true) = (&r, link, kind_ok) {
                    if before[p.index()].is_none() && b * k >= e.now() {
                        if let Some(ta) = real(c, &e, l.activation.index()) {
                            let d = b * k - ta;
                            if l.bounds.lb.as_finite().is_some_and(|lo| d < lo * k) {
                                prop_assert!(rej.rule.contains("too early"), "{rej}");
                            }
                            if l.bounds.ub.as_finite().is_some_and(|hi| d > hi * k) {
                                prop_assert!(rej.rule.contains("too late"), "{rej}");
                            }
                        }
                    }
                }
            }
        }

        /// Nature within bounds at arbitrary instants, the executive probed at arbitrary extra
        /// instants: every command it gives respects every constraint of the plan.
        #[test]
        fn commands_respect_every_constraint(
            which in 0usize..2,
            picks in proptest::collection::vec(0u32..1000, 64),
            probes in proptest::collection::vec(0i64..7, 64),
        ) {
            let c = &controllers()[which];
            let n = c.len();
            let mut e = Executive::new(c);
            let mut fire: Vec<Option<i64>> = vec![None; n];
            let (mut now, mut i) = (0i64, 0usize);
            let done = loop {
                prop_assert!(i < 10_000, "no progress");
                i += 1;
                for (p, at) in fire.iter_mut().enumerate() {
                    if *at == Some(now) {
                        *at = None;
                        e.observe_tick(planner::temporal::TimePointId(p as u32), now).unwrap();
                    }
                }
                let step = e.step(now);
                prop_assert!(step.is_ok(), "{:?}", step);
                for p in 0..n {
                    let pt = planner::temporal::TimePointId(p as u32);
                    if let Some((a, lo, hi)) = c.contingent_ticks(pt) {
                        if let (Some(ta), None, None) = (e.schedule()[a.index()], e.schedule()[p], fire[p]) {
                            fire[p] = Some(ta + lo + i64::from(picks[p % 64]) % (hi - lo + 1));
                        }
                    }
                }
                let until = match step.unwrap() {
                    Step::Done => break true,
                    Step::Act { commands } => {
                        prop_assert!(commands.iter().all(|x| x.tick == now));
                        continue;
                    }
                    Step::Wait { until } => until,
                };
                let next = fire.iter().flatten().copied().chain(until).min();
                let Some(next) = next else { break false };
                // Probe somewhere before the next event too: nothing may change the answer.
                let probe = now + probes[i % 64];
                now = if probe > now && probe < next { probe } else { next };
            };
            prop_assert!(done);
            let real: Vec<Option<i64>> = (0..n).map(|p| real(c, &e, p)).collect();
            prop_assert_eq!(c.violations_of(&real), Vec::<String>::new());
        }
    }
}

/// The paper's controller on rover plans whose timed game the solver decides: the winning
/// strategy and the dispatcher against the same nature seeds, zero violations for both.
#[test]
fn rover_strategy_controllers_never_break_the_plan() {
    let mut classes = vec![rover_params(1, 1, 0)];
    if !cfg!(debug_assertions) {
        classes.extend(GAME_CLASSES);
    }
    let opts = tga::game::SolveOptions {
        max_states: 2_000_000,
        timeout: Some(std::time::Duration::from_secs(30)),
    };
    for p in classes {
        let (d, plan) = rover_instance(p).unwrap();
        let s = Controller::from_strategy(plan.clone(), &d, &opts)
            .unwrap_or_else(|e| panic!("{p:?}: {e}"));
        let n = Controller::from_plan(plan).unwrap();
        for c in [&s, &n] {
            unbroken_runs(c, 5, &format!("{p:?}"));
        }
    }
}

/// Both controllers of the drill/radio plan whose radio starts at the very instant a
/// drilling ends, in the instantaneous semantics (the only one in which it is DC).
fn at_the_instant() -> [Controller; 2] {
    use planner::temporal::Semantics;
    let (d, plan) = tiny((0, 0), 2, true);
    let s = Semantics::InstantaneousReaction;
    [
        Controller::dispatcher(plan.clone(), s).expect("DC with instantaneous reaction"),
        Controller::strategy(plan, &d, s, &tga::game::SolveOptions::default())
            .expect("winning game with instantaneous reaction"),
    ]
}

#[test]
fn instantaneous_controllers_react_at_the_instant_and_never_break_the_plan() {
    use planner::temporal::Semantics;
    let (d, plan) = tiny((0, 0), 2, true);
    // Standard: neither controller exists.
    assert!(matches!(
        Controller::from_plan(plan.clone()),
        Err(ControllerError::NotDc(_))
    ));
    assert!(matches!(
        Controller::from_strategy(plan, &d, &tga::game::SolveOptions::default()),
        Err(ControllerError::NotWinning(tga::game::Verdict::Losing))
    ));
    for c in at_the_instant() {
        assert_eq!(
            (c.semantics(), c.ticks_per_unit()),
            (Semantics::InstantaneousReaction, 1)
        );
        for r in unbroken_runs(&c, 5, "instantaneous") {
            assert_eq!(r.semantics, Semantics::InstantaneousReaction);
        }
        // Every run is checked against every plan constraint: the same run with one sending
        // started one tick (a whole unit here) after its drilling ended breaks the plan.
        let run = keen::exec::run_once(
            &c,
            Nature::Random,
            0,
            &mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3),
        );
        assert!(run.violations.is_empty(), "{:?}", run.violations);
        let sending = c
            .plan()
            .tokens()
            .find(|t| t.display_value().starts_with("Sending"))
            .unwrap();
        let mut late = run.schedule.clone();
        let slot = late[sending.start.index()].as_mut().unwrap();
        *slot += 1;
        let broken = c.violations_of(&late);
        assert!(
            broken.iter().any(|v| v.starts_with("requirement")),
            "{broken:?}"
        );
        // The file says its semantics and loads back as it was; it runs only under it.
        let again = Controller::from_json(&c.to_json()).unwrap();
        assert_eq!(again.semantics(), Semantics::InstantaneousReaction);
        assert!(again
            .require_semantics(Semantics::InstantaneousReaction)
            .is_ok());
        assert!(matches!(
            again.require_semantics(Semantics::Standard),
            Err(ControllerError::Semantics {
                built: Semantics::InstantaneousReaction,
                asked: Semantics::Standard
            })
        ));
    }
}

#[test]
fn a_controller_file_without_semantics_is_standard() {
    use planner::temporal::Semantics;
    let c = controller(rover_params(1, 1, 10));
    let mut v: serde_json::Value = serde_json::from_str(&c.to_json()).unwrap();
    assert_eq!(v["semantics"], "standard");
    v.as_object_mut().unwrap().remove("semantics");
    let old = Controller::from_json(&v.to_string()).unwrap();
    assert_eq!(old.semantics(), Semantics::Standard);
    assert_eq!(old.ticks_per_unit(), c.ticks_per_unit());
}

#[test]
fn standard_dc_rover_plans_are_dc_and_unbroken_with_instantaneous_reaction_too() {
    use planner::temporal::Semantics;
    for p in [
        rover_params(1, 2, 10),
        rover_params(2, 1, 20),
        rover_params(3, 3, 10),
    ] {
        let c = Controller::dispatcher(rover_plan(p).unwrap(), Semantics::InstantaneousReaction)
            .expect("reacting at the instant only helps");
        assert_eq!(c.ticks_per_unit(), 1);
        unbroken_runs(&c, 9, &format!("{p:?} instantaneous"));
    }
}
