//! `keen::pipeline` as a library: every stage, early stops, files, exit codes, determinism.

mod support;

use std::path::PathBuf;
use std::time::Duration;

use domain_lang::source::SourceFile;
use keen::exec::{Controller, ControllerKind};
use keen::pipeline::{
    render_markdown, render_text, ControllerChoice, Only, Pipeline, PipelineOptions,
    PipelineReport, PlanStatus, Stage, StageStatus,
};
use keen::rover::{generate, RoverParams};
use tga::game::Verdict;

use support::{non_dc_satellite_files, rover_files, TINY_DOMAIN, TINY_PROBLEM};

/// Options whose every limit is deterministic (states, not seconds), and fast in debug.
fn quick() -> PipelineOptions {
    PipelineOptions {
        game_timeout: Some(Duration::from_secs(600)),
        max_states: 1_500,
        ..PipelineOptions::default()
    }
}

fn run(name: &str, opts: PipelineOptions) -> PipelineReport {
    let (d, p) = rover_files(name);
    Pipeline::new(opts).run(&d, &p).expect("files readable")
}

fn stages(r: &PipelineReport) -> Vec<Stage> {
    r.stages.iter().map(|s| s.stage).collect()
}

fn without_timings(r: &PipelineReport) -> serde_json::Value {
    let mut v = r.to_json();
    v.as_object_mut()
        .unwrap()
        .remove("timings")
        .expect("timings");
    v
}

#[test]
fn a_rover_instance_end_to_end() {
    let r = run("p1-w1-f10", quick());
    assert_eq!(r.exit_code(), 0, "{}", render_text(&r));
    assert_eq!(
        stages(&r),
        [
            Stage::Parse,
            Stage::Check,
            Stage::Plan,
            Stage::Verify,
            Stage::DcNative,
            Stage::DcGame,
            Stage::Controller,
            Stage::Simulate
        ]
    );
    // Every stage that ran has its time, apart from the data.
    for s in &r.stages {
        assert!(r.seconds(s.stage).is_some(), "{:?}", s.stage);
    }
    assert!(r.validation.as_ref().unwrap().valid);
    assert!(r.native_dc.as_ref().unwrap().dynamically_controllable);
    let g = r.game_dc.as_ref().unwrap();
    assert!(g.model.locations > 0 && g.model.clocks > 0 && g.model.bytes > 0);
    // The reduced encoding decides this plan in a few hundred symbolic states (well inside
    // the budget), and a decided game must agree with the native route.
    assert_eq!(g.verdict, Verdict::Winning, "{}", render_text(&r));
    assert_eq!(r.stage(Stage::DcGame).unwrap().status, StageStatus::Ok);
    let c = r.controller.as_ref().unwrap();
    assert_eq!(c.time_points, r.plan.as_ref().unwrap().time_points);
    assert!(c.constraints > 0 && c.bytes > 0);
    let sim = r.simulation.as_ref().unwrap();
    assert_eq!((sim.random.runs, sim.violations), (20, 0));
    assert!(sim.random.min <= sim.random.mean && sim.random.mean <= sim.random.max);
    assert!(sim.worst_observed >= sim.random.max);
    assert!(sim.worst_observed <= sim.worst_bound.unwrap() as f64);
    assert!(r.errors.is_empty());
    let text = render_text(&r);
    for needle in [
        "dc native",
        "native DC: yes",
        "expected duration:",
        "worst-case duration:",
        "controller: tga_strategy (game route)",
        "start [",
        "exit 0: plan found and controller synthesized",
    ] {
        assert!(text.contains(needle), "{needle} missing from\n{text}");
    }
    let md = render_markdown(&r);
    assert!(md.contains("| stage | status | time | summary |") && md.contains("```"));
}

#[test]
fn each_only_stops_at_its_stage() {
    for (only, last) in [
        (Only::Plan, Stage::Plan),
        (Only::Verify, Stage::Verify),
        (Only::Dc, Stage::DcGame),
    ] {
        let r = run(
            "p1-w1-f10",
            PipelineOptions {
                only: Some(only),
                ..quick()
            },
        );
        assert_eq!(r.exit_code(), 0, "{only:?}");
        assert_eq!(stages(&r).last(), Some(&last), "{only:?}");
        assert!(r.controller.is_none() && r.simulation.is_none());
        assert!(r.artifacts.plan_json.is_some());
        assert_eq!(r.artifacts.model_xta.is_some(), only == Only::Dc);
    }
}

#[test]
fn out_dir_files_load_back() {
    let r = run("p1-w1-f10", quick());
    let dir = std::env::temp_dir().join(format!("keen-pipeline-{}", std::process::id()));
    let files = r.write_dir(&dir).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "plan.json",
            "model.xta",
            "model.xml",
            "model.q",
            "controller.json",
            "report.md"
        ]
    );
    let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    let sys = tga::xta::parse(&read("model.xta"), "model.xta").expect("model.xta parses");
    tga::model::Network::compile(&sys).expect("model.xta compiles");
    tga::xml::parse(&read("model.xml"), "model.xml").expect("model.xml parses");
    tga::query::parse(&read("model.q"), "model.q").expect("model.q parses");
    let c = Controller::from_json(&read("controller.json")).expect("controller loads");
    assert_eq!(c.plan(), r.found_plan().unwrap());
    assert_eq!(
        planner::plan::Plan::from_json(&read("plan.json")).unwrap(),
        *r.found_plan().unwrap()
    );
    assert_eq!(read("report.md"), render_markdown(&r));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn same_seeds_same_report_apart_from_timings() {
    let opts = PipelineOptions {
        seed: 3,
        sim_seed: 9,
        ..quick()
    };
    let a = run("p2-w1-f10", opts.clone());
    let b = run("p2-w1-f10", opts);
    assert_eq!(a.exit_code(), 0);
    assert_eq!(without_timings(&a), without_timings(&b));
    // A different simulation seed changes the simulations, not the plan.
    let c = run(
        "p2-w1-f10",
        PipelineOptions {
            seed: 3,
            sim_seed: 10,
            ..quick()
        },
    );
    assert_eq!(a.to_json()["plan"], c.to_json()["plan"]);
    assert_ne!(a.to_json()["simulation"], c.to_json()["simulation"]);
}

#[test]
fn an_infeasible_instance_is_proved_so() {
    // 4 activities of up to 70 s per picture do not fit the 150 s horizon (DESIGN §7).
    let inst = generate(RoverParams {
        pictures: 1,
        windows: 1,
        flex: 60,
    })
    .unwrap();
    let r = Pipeline::new(quick()).run_sources(
        &SourceFile::new("rover.ddl", inst.domain_text),
        &SourceFile::new("rover.pdl", inst.problem_text),
    );
    assert_eq!(r.exit_code(), 1, "{}", render_text(&r));
    assert_eq!(r.plan.as_ref().unwrap().status, PlanStatus::NoPlan);
    assert_eq!(stages(&r).last(), Some(&Stage::Plan));
    assert!(r.errors.is_empty());
}

#[test]
fn a_planning_limit_exits_3() {
    let r = run(
        "p5-w4-f20",
        PipelineOptions {
            plan_timeout: Some(Duration::from_millis(1)),
            ..quick()
        },
    );
    assert_eq!(r.exit_code(), 3);
    assert_eq!(r.plan.as_ref().unwrap().status, PlanStatus::Limit);
    assert_eq!(r.stage(Stage::Plan).unwrap().status, StageStatus::Limit);
}

#[test]
fn bad_input_exits_2_with_locations() {
    let (d, p) = rover_files("p1-w1-f10");
    let domain = std::fs::read_to_string(d).unwrap();
    let problem = std::fs::read_to_string(p).unwrap();
    // A syntax error in the problem.
    let r = Pipeline::new(quick()).run_sources(
        &SourceFile::new("d.ddl", domain.clone()),
        &SourceFile::new("p.pdl", "PROBLEM P (DOMAIN ROVER) {\n  oops\n".to_string()),
    );
    assert_eq!(r.exit_code(), 2);
    assert_eq!(
        r.stage(Stage::Parse).unwrap().status,
        StageStatus::InputError
    );
    let diag = r
        .diagnostics
        .iter()
        .find(|d| d.severity == "error")
        .unwrap();
    assert_eq!((diag.file.as_str(), diag.line), ("p.pdl", 2));
    assert!(render_text(&r).contains("p.pdl:2:"), "{}", render_text(&r));
    // A semantic error in the domain: an unknown successor value.
    let bad = domain.replacen("MEETS {", "MEETS { NoSuchValue();", 1);
    let r = Pipeline::new(quick()).run_sources(
        &SourceFile::new("d.ddl", bad),
        &SourceFile::new("p.pdl", problem),
    );
    assert_eq!(r.exit_code(), 2);
    assert_eq!(
        r.stage(Stage::Check).unwrap().status,
        StageStatus::InputError
    );
    assert!(r
        .diagnostics
        .iter()
        .any(|d| d.file == "d.ddl" && d.line > 0 && d.message.contains("NoSuchValue")));
    // An unreadable file is the one `Err`.
    let e = Pipeline::new(quick())
        .run("/nonexistent.ddl".as_ref(), "/nonexistent.pdl".as_ref())
        .unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("cannot read /nonexistent.ddl"));
}

#[test]
fn a_decided_game_agrees_and_gives_the_time_optimal_bound() {
    let r = Pipeline::new(PipelineOptions {
        optimal: true,
        ..quick()
    })
    .run_sources(
        &SourceFile::new("tiny.ddl", TINY_DOMAIN.to_string()),
        &SourceFile::new("tiny.pdl", TINY_PROBLEM.to_string()),
    );
    assert_eq!(r.exit_code(), 0, "{}", render_text(&r));
    let g = r.game_dc.as_ref().unwrap();
    assert_eq!(
        (g.verdict, g.agrees, g.limit.as_deref()),
        (Verdict::Winning, Some(true), None)
    );
    assert_eq!(r.stage(Stage::DcGame).unwrap().status, StageStatus::Ok);
    let o = r.optimal.as_ref().unwrap();
    // The game confirms the native optimum: winning at it, losing one below.
    assert_eq!(
        (o.verdict, o.below, o.agrees),
        (Verdict::Winning, Some(Verdict::Losing), Some(true))
    );
    // Idle at least 1, Moving 5 to 10 (nature's): Done can be guaranteed by 11, not by 10.
    let b = o.worst_case.unwrap();
    assert_eq!((b.value, b.strict), (11, false));
    let sim = r.simulation.as_ref().unwrap();
    // The time-optimal controller keeps every run, adversarial ones included, within it.
    assert!(sim.random.min >= 6.0 && sim.violations == 0, "{sim:?}");
    assert!(sim.worst_observed <= 11.0, "{sim:?}");
    assert!(stages(&r).contains(&Stage::Optimal));
    // The game won: the controller is its time-optimal strategy, and it loads back from
    // controller.json.
    let c = r.controller.as_ref().unwrap();
    assert_eq!(
        (c.kind, c.route.as_str()),
        (ControllerKind::TgaStrategy, "game, time-optimal")
    );
    assert!(c.strategy_states.unwrap() > 0 && c.strategy_rules.unwrap() > 0);
    let loaded = Controller::from_json(r.artifacts.controller_json.as_ref().unwrap()).unwrap();
    assert_eq!(loaded.kind(), ControllerKind::TgaStrategy);
    assert!(render_text(&r).contains("controller: tga_strategy (game, time-optimal route)"));
    // On request, the dispatcher instead.
    let r = Pipeline::new(PipelineOptions {
        controller: ControllerChoice::Dispatcher,
        ..quick()
    })
    .run_sources(
        &SourceFile::new("tiny.ddl", TINY_DOMAIN.to_string()),
        &SourceFile::new("tiny.pdl", TINY_PROBLEM.to_string()),
    );
    assert_eq!(r.exit_code(), 0);
    let c = r.controller.as_ref().unwrap();
    assert_eq!(c.route, "native");
    assert!(matches!(c.kind, ControllerKind::StnuDispatcher { .. }));
    assert_eq!(r.simulation.as_ref().unwrap().violations, 0);
}

#[test]
fn without_a_winning_game_there_is_no_time_optimal_search() {
    let r = run(
        "p1-w1-f10",
        PipelineOptions {
            optimal: true,
            ..quick()
        },
    );
    assert_eq!(r.exit_code(), 0);
    match r.game_dc.as_ref().unwrap().verdict {
        Verdict::Unknown => {
            assert_eq!(
                r.stage(Stage::Optimal).unwrap().status,
                StageStatus::Skipped
            );
            assert!(r.optimal.is_none());
        }
        v => {
            assert_eq!(v, Verdict::Winning);
            assert!(r.optimal.is_some());
        }
    }
}

#[test]
fn a_non_dc_plan_is_refused_by_both_routes() {
    let Some((d, p)) = non_dc_satellite_files() else {
        return;
    };
    // Non-DC when its timelines are completed to the horizon (with open tails it is DC).
    let r = Pipeline::new(PipelineOptions {
        allow_non_dc: true,
        max_states: 20_000,
        complete_timelines: true,
        ..quick()
    })
    .run(&d, &p)
    .unwrap();
    assert_eq!(r.exit_code(), 1, "{}", render_text(&r));
    let n = r.native_dc.as_ref().unwrap();
    assert!(!n.dynamically_controllable && n.conflict.is_some());
    let g = r.game_dc.as_ref().unwrap();
    assert_eq!((g.verdict, g.agrees), (Verdict::Losing, Some(true)));
    assert!(r.errors.is_empty() && r.controller.is_none());
    assert!(render_text(&r).contains("conflict cycle (value"));
    // The conflict in the domain's terms, in the JSON report as in the text one.
    let e = n.explanation.as_ref().expect("the conflict explained");
    assert_eq!(i128::from(e.value), n.conflict.as_ref().unwrap().value);
    assert_eq!(e.steps.len(), n.conflict.as_ref().unwrap().edges.len());
    let json = r.to_json();
    assert!(
        json["native_dc"]["explanation"]["steps"].is_array(),
        "{json}"
    );
    assert!(render_text(&r).contains(&e.to_text()));
}

#[test]
fn stage_observer_sees_every_stage_that_runs_in_order() {
    let (d, p) = rover_files("p1-w1-f10");
    let read = |path: &PathBuf| {
        SourceFile::new(
            path.display().to_string(),
            std::fs::read_to_string(path).unwrap(),
        )
    };
    let (d, p) = (read(&d), read(&p));
    let opts = PipelineOptions {
        optimal: true,
        ..quick()
    };
    let seen = std::cell::RefCell::new(Vec::new());
    let observed =
        Pipeline::new(opts.clone()).run_sources_observed(&d, &p, &|s| seen.borrow_mut().push(s));
    let ran: Vec<Stage> = observed
        .stages
        .iter()
        .filter(|s| s.status != StageStatus::Skipped)
        .map(|s| s.stage)
        .collect();
    assert_eq!(*seen.borrow(), ran);
    assert!(ran.contains(&Stage::Optimal) && ran.contains(&Stage::Simulate));
    // Observing changes nothing in the report.
    assert_eq!(
        without_timings(&observed),
        without_timings(&Pipeline::new(opts).run_sources(&d, &p))
    );
}

/// A plan whose only token starts at the origin has makespan 0: nothing below it to refute,
/// and no false alarm.
#[test]
fn a_zero_makespan_is_optimal_without_a_game_below_it() {
    let d = "DOMAIN ONE {
	TEMPORAL_MODULE temporal_module = [0, 100], 100;
	COMP_TYPE SingletonStateVariable ArmType (Idle(), Done())
	{
		VALUE Idle() [1, +INF] MEETS { Done(); }
		VALUE Done() [1, +INF] MEETS { Idle(); }
	}
	COMPONENT Arm {FLEXIBLE arm(primitive)} : ArmType;
}
";
    let p = "PROBLEM ONE_P (DOMAIN ONE) {
	a0 <fact> Arm.arm.Idle() AT [0, 0] [100, +INF] [100, +INF];
}
";
    let r = Pipeline::new(PipelineOptions {
        optimal: true,
        ..quick()
    })
    .run_sources(
        &SourceFile::new("one.ddl", d.to_string()),
        &SourceFile::new("one.pdl", p.to_string()),
    );
    assert_eq!(r.exit_code(), 0, "{}", render_text(&r));
    let o = r.optimal.as_ref().unwrap();
    assert_eq!(o.worst_case.unwrap().value, 0);
    assert_eq!(
        (o.verdict, o.below, o.agrees),
        (Verdict::Winning, None, Some(true))
    );
    assert!(r.errors.is_empty());
}

/// The drill/radio instance whose radio must start at the very instant a drilling ends: a
/// DC plan exists only when the controller may react at the instant of an observation.
fn at_the_instant(opts: PipelineOptions) -> PipelineReport {
    let (d, p) = keen::exec::drill_radio_texts((0, 0), 1);
    Pipeline::new(opts).run_sources(
        &SourceFile::new("instant.ddl", d),
        &SourceFile::new("instant.pdl", p),
    )
}

#[test]
fn every_stage_judges_in_the_pipeline_semantics() {
    use planner::temporal::Semantics;
    // Standard: the planner's leaf check finds no DC candidate; asked for any consistent
    // plan, both routes refuse it.
    let r = at_the_instant(quick());
    assert_eq!(r.exit_code(), 1, "{}", render_text(&r));
    assert_eq!(r.plan.as_ref().unwrap().status, PlanStatus::NoPlan);
    assert!(render_text(&r).contains("semantics: standard"));
    let r = at_the_instant(PipelineOptions {
        allow_non_dc: true,
        ..quick()
    });
    assert_eq!(r.exit_code(), 1, "{}", render_text(&r));
    assert_eq!(r.plan.as_ref().unwrap().planner_dc, Some(false));
    let n = r.native_dc.as_ref().unwrap();
    assert_eq!(
        (n.dynamically_controllable, n.semantics),
        (false, Semantics::Standard)
    );
    assert_eq!(r.game_dc.as_ref().unwrap().verdict, Verdict::Losing);
    // Instantaneous: planned, DC by both routes, time-optimal, controlled and simulated in it.
    let inst = PipelineOptions {
        semantics: Semantics::InstantaneousReaction,
        optimal: true,
        ..quick()
    };
    let r = at_the_instant(inst.clone());
    assert_eq!(r.exit_code(), 0, "{}", render_text(&r));
    assert_eq!(r.plan.as_ref().unwrap().planner_dc, Some(true));
    let n = r.native_dc.as_ref().unwrap();
    assert_eq!(
        (n.dynamically_controllable, n.semantics),
        (true, Semantics::InstantaneousReaction)
    );
    let g = r.game_dc.as_ref().unwrap();
    assert_eq!((g.verdict, g.agrees), (Verdict::Winning, Some(true)));
    let o = r.optimal.as_ref().unwrap();
    assert_eq!(
        (o.verdict, o.below, o.agrees, o.scale),
        (Verdict::Winning, Some(Verdict::Losing), Some(true), 1)
    );
    // Idle at least 1 and nature's drilling up to 10 before the sending can start.
    let worst = o.worst_case.unwrap().value;
    assert!(worst >= 11, "{worst}");
    let sim = r.simulation.as_ref().unwrap();
    assert_eq!(sim.violations, 0, "{sim:?}");
    // The time-optimal controller keeps every run within the bound it guarantees.
    assert!(sim.worst_observed <= worst as f64, "{sim:?}");
    for batch in [&sim.random, &sim.latest, &sim.adversarial] {
        assert_eq!(batch.semantics, Semantics::InstantaneousReaction);
    }
    let c = Controller::from_json(r.artifacts.controller_json.as_ref().unwrap()).unwrap();
    assert_eq!(c.semantics(), Semantics::InstantaneousReaction);
    assert_eq!(r.to_json()["options"]["semantics"], "instantaneous");
    assert!(render_markdown(&r).contains("semantics: instantaneous"));
    // The dispatcher too, built and simulated in the same semantics.
    let r = at_the_instant(PipelineOptions {
        controller: ControllerChoice::Dispatcher,
        optimal: false,
        ..inst
    });
    assert_eq!(r.exit_code(), 0, "{}", render_text(&r));
    assert_eq!(r.controller.as_ref().unwrap().ticks_per_unit, 1);
    let c = Controller::from_json(r.artifacts.controller_json.as_ref().unwrap()).unwrap();
    assert_eq!(
        c.dispatchable().semantics(),
        Semantics::InstantaneousReaction
    );
}
