//! Resources in the timed game (`keen::encode`, *Resources*): hand-built plans whose
//! resource levels decide their dynamic controllability, the native route's direction
//! (native DC and resource-safe implies game DC, not the converse), the per-run resource check
//! of the simulator, and the exported model loading back with its level variables.

#[path = "support/resgen.rs"]
mod resgen;

use domain_lang::model::Domain;
use keen::encode::{export, EncodeOptions, ExportFormat, GameNet, Semantics};
use keen::exec::{simulate, Controller, Nature};
use keen::vv::{game_dc, native_dc, resource_agreement, NativeResources};
use planner::plan::{Plan, Resource, TimePointId};
use resgen::Build;
use tga::game::Verdict;

/// A domain with one resource of each kind; the game reads nothing of it for resource
/// timelines (they have no StateVar), the simulator nothing at all.
const DDL: &str = "DOMAIN R {
  TEMPORAL_MODULE temporal_module = [0, 100], 100;
  COMP_TYPE RenewableResource Cap (1)
  COMP_TYPE ConsumableResource Battery (0, 10)
  COMPONENT Arm {FLEXIBLE use(trex_internal_dispatch_asap)} : Cap;
  COMPONENT Bat {FLEXIBLE level(trex_internal_dispatch_asap)} : Battery;
}";

fn domain() -> Domain {
    let (d, _) = domain_lang::lower::load(DDL, None).expect("the domain loads");
    d
}

const ARM: (&str, Resource) = ("Arm", Resource::Renewable { capacity: 1 });

fn battery(initial: i64) -> (&'static str, Resource) {
    (
        "Bat",
        Resource::Consumable {
            min: 0,
            max: 10,
            initial,
        },
    )
}

fn native(plan: &Plan, sem: Semantics) -> bool {
    native_dc(&plan.to_stnu().unwrap().expect("an STNU"), sem).unwrap()
}

/// Every reduction variant decides the same: the plain encoding is the reference.
fn all_variants(plan: &Plan, sem: Semantics) -> Verdict {
    let g = GameNet::from_plan(plan, &domain(), sem).unwrap();
    let verdicts: Vec<Verdict> = EncodeOptions::variants()
        .iter()
        .map(|o| keen::vv::solve_model(&g.to_model_with(o).unwrap(), &Default::default()).unwrap())
        .collect();
    assert!(verdicts.windows(2).all(|w| w[0] == w[1]), "{verdicts:?}");
    verdicts[0]
}

/// One use of the arm that nature ends in `[2, 10]`, started at the origin; a second one of 3
/// units that must start within `[0, latest]`, after the first when `ordered`.
fn two_uses(latest: i64, ordered: bool) -> Plan {
    let mut b = Build::new(&[ARM]);
    let (_, e1) = b.activity(0, "REQUIREMENT", 1, (0, Some(0)), (2, 10), true);
    let (s2, _) = b.activity(0, "REQUIREMENT", 1, (0, Some(latest)), (3, 3), false);
    if ordered {
        b.req(e1, s2, 0, None);
    }
    b.done()
}

#[test]
fn overlap_beyond_capacity_is_not_dc() {
    // The second use must start by 6; nature may hold the arm until 10.
    let plan = two_uses(6, false);
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert!(native(&plan, sem), "temporally DC: {sem}");
        assert_eq!(all_variants(&plan, sem), Verdict::Losing, "{sem}");
        let g = game_dc(&plan, &domain(), sem, &Default::default(), 3).unwrap();
        assert_eq!(g.game, Verdict::Losing);
        assert!(g.counter.is_some(), "nature's counter-strategy");
    }
}

#[test]
fn overlap_resolved_by_a_precedence_is_dc() {
    let plan = two_uses(12, true);
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert!(native(&plan, sem));
        assert_eq!(all_variants(&plan, sem), Verdict::Winning, "{sem}");
        // Resource-safe (the precedence orders the uses in every schedule) and native DC:
        // the game must agree.
        let nr = NativeResources::Safe;
        assert_eq!(resource_agreement(true, nr, Verdict::Winning), Some(true));
        assert_eq!(resource_agreement(true, nr, Verdict::Losing), Some(false));
    }
}

#[test]
fn the_game_waits_for_nature_where_the_native_route_cannot_say() {
    // No precedence: some schedules of the network overlap the uses (the second at 0, the
    // first ending at 10), so the plan is not resource-safe and the native route proves
    // nothing about the resource. The game's controller waits for nature's end (at most 10)
    // and starts the second use after it: DC with resources.
    let plan = two_uses(12, false);
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert!(native(&plan, sem));
        assert_eq!(all_variants(&plan, sem), Verdict::Winning, "{sem}");
        let nr = NativeResources::NotProven;
        assert_eq!(resource_agreement(true, nr, Verdict::Winning), Some(true));
        // A lost game is no disagreement either: the native verdict alone says nothing.
        assert_eq!(resource_agreement(true, nr, Verdict::Losing), Some(true));
    }
    // Its strategy respects the capacity on every run, and a controller blind to the
    // resource (the STNU dispatcher starts the second use at once) is caught.
    let c = Controller::strategy(
        plan.clone(),
        &domain(),
        Semantics::Standard,
        &Default::default(),
    )
    .unwrap();
    for nature in [Nature::Adversarial, Nature::Random, Nature::Latest] {
        let r = simulate(&c, nature, 40, 3);
        assert_eq!(r.violations, 0, "{nature:?}: {:?}", r.first_failure);
    }
    let blind = Controller::dispatcher(plan, Semantics::Standard).unwrap();
    let r = simulate(&blind, Nature::Latest, 5, 3);
    assert_eq!(r.violations, 5, "every run holds the arm twice");
    let f = r.first_failure.unwrap();
    assert!(
        f.violations
            .iter()
            .any(|v| v.contains("Arm.use") && v.contains("above its maximum 1")),
        "{:?}",
        f.violations
    );
}

#[test]
fn a_use_ending_where_another_starts_is_no_transient_error() {
    // [0, 5) and [5, 8): at 5 the arm is freed and taken again; whichever move the game
    // interleaves first, the level after the instant is 1.
    let mut b = Build::new(&[ARM]);
    let (_, e1) = b.activity(0, "REQUIREMENT", 1, (0, Some(0)), (5, 5), false);
    let (s2, _) = b.activity(0, "REQUIREMENT", 1, (5, Some(5)), (3, 3), false);
    b.req(e1, s2, 0, Some(0));
    let plan = b.done();
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(all_variants(&plan, sem), Verdict::Winning, "{sem}");
    }
    // The same with nature's end at its fixed deadline and a start pinned there: the
    // standard semantics observes nature one tick late, yet both apply at one instant.
    let mut b = Build::new(&[ARM]);
    let (s1, _) = b.activity(0, "REQUIREMENT", 1, (0, Some(0)), (2, 5), true);
    let (s2, _) = b.activity(0, "REQUIREMENT", 1, (5, Some(5)), (3, 3), false);
    b.req(s1, s2, 5, Some(5));
    let plan = b.done();
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert!(native(&plan, sem));
        assert_eq!(all_variants(&plan, sem), Verdict::Winning, "{sem}");
    }
}

#[test]
fn a_consumption_before_the_production_goes_below_the_minimum() {
    // Level 2; take 5 in [0, 5], give 5 at the end of a charge over [8, 10].
    let build = |charge_first: bool| {
        let mut b = Build::new(&[battery(2)]);
        let (c, _) = b.activity(
            0,
            "CONSUMPTION",
            5,
            (0, Some(if charge_first { 12 } else { 5 })),
            (1, 1),
            false,
        );
        let (_, p) = b.activity(0, "PRODUCTION", 5, (7, Some(7)), (1, 3), false);
        if charge_first {
            b.req(p, c, 0, None);
        }
        b.done()
    };
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(all_variants(&build(false), sem), Verdict::Losing, "{sem}");
        assert_eq!(all_variants(&build(true), sem), Verdict::Winning, "{sem}");
    }
}

#[test]
fn a_consumption_at_the_instant_of_nature_production_needs_instantaneous_reaction() {
    // Level 4 of [0, 10]: nature's charge gives 8 (12 alone is too much), the drain takes 5
    // (-1 alone is too little): only both at one instant keep the level in bounds. With
    // instantaneous reaction the controller drains at the instant it sees the charge end;
    // in the standard semantics it sees it too late, and a game that applied nature's change
    // when it is observed would wrongly win.
    let mut b = Build::new(&[battery(4)]);
    b.activity(0, "PRODUCTION", 8, (0, Some(0)), (2, 10), true);
    b.activity(0, "CONSUMPTION", 5, (1, Some(20)), (1, 1), false);
    let plan = b.done();
    assert_eq!(
        all_variants(&plan, Semantics::InstantaneousReaction),
        Verdict::Winning
    );
    assert_eq!(all_variants(&plan, Semantics::Standard), Verdict::Losing);
}

#[test]
fn strategy_runs_respect_the_levels() {
    // The battery: drain 3 after the charge, nature's charge of 5 ends in [2, 6]; the
    // strategy waits for it; every simulated run is checked against the levels.
    let mut b = Build::new(&[battery(4)]);
    b.activity(0, "PRODUCTION", 5, (0, Some(0)), (2, 6), true);
    b.activity(0, "CONSUMPTION", 8, (0, Some(20)), (1, 1), false);
    let plan = b.done();
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        assert_eq!(all_variants(&plan, sem), Verdict::Winning, "{sem}");
        let c = Controller::strategy(plan.clone(), &domain(), sem, &Default::default()).unwrap();
        for nature in [
            Nature::Adversarial,
            Nature::Random,
            Nature::Earliest,
            Nature::Latest,
        ] {
            let r = simulate(&c, nature, 30, 11);
            assert_eq!(r.violations, 0, "{sem} {nature:?}: {:?}", r.first_failure);
        }
        let again = Controller::from_json(&c.to_json()).unwrap();
        assert_eq!(simulate(&again, Nature::Adversarial, 10, 2).violations, 0);
    }
}

#[test]
fn a_plan_without_resources_has_no_level_in_its_game() {
    let mut b = Build::new(&[]);
    let s = b.point("s", false);
    b.req(TimePointId::ORIGIN, s, 1, Some(3));
    let plan = b.done();
    let m = GameNet::from_plan(&plan, &domain(), Semantics::Standard)
        .unwrap()
        .to_model()
        .unwrap();
    assert!(
        !m.xta.contains("lvl_") && !m.xta.contains(" z"),
        "{}",
        m.xta
    );
}

#[test]
fn the_exported_model_loads_back_with_its_levels() {
    let plan = two_uses(12, false);
    let dir = std::env::temp_dir().join(format!("keen-encode-resources-{}", std::process::id()));
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        export(&plan, &domain(), ExportFormat::Xta, sem, &dir).unwrap();
        let xta = std::fs::read_to_string(dir.join("model.xta")).unwrap();
        assert!(xta.contains("int[-2,2] lvl_Arm_use = "), "{xta}");
        assert!(xta.contains("OK -u-> Error { guard lvl_Arm_use > 1 && z > 0; }"));
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_keen"))
            .arg("solve")
            .arg(dir.join("model.xta"))
            .arg("--query")
            .arg(dir.join("model.q"))
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            stdout.to_lowercase().contains("satisfied") || stdout.contains("winning"),
            "{stdout}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The bundled resource rover instances, planned: the battery's consumption that the planner
/// ties to the camera's token by `EQUALS` is that token's point (in the plan, or merged by the
/// encoding) (the power bus's
/// uses only contain the camera's and the radio's tokens, so they keep points of their own),
/// no effect point in either semantics (the controller's events only), the game wins as the
/// native check does, and the strategy controller, which executes the merged points with
/// their lane's, keeps the levels.
#[test]
fn planned_resource_rovers_merge_the_activities_into_their_tokens() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/rover-resources");
    for inst in ["p1-w1-f10", "p3-w1-f0"] {
        let read = |f: &str| std::fs::read_to_string(dir.join(inst).join(f)).unwrap();
        let (d, p) = domain_lang::lower::load(&read("rover.ddl"), Some(&read("rover.pdl")))
            .expect("the instance loads");
        let p = p.expect("a problem");
        let plan = match planner::search::plan(&d, &p, &Default::default()) {
            Ok(planner::search::Outcome::Found { plan, .. }) => *plan,
            other => panic!("{inst}: {other:?}"),
        };
        assert!(
            planner::validate::validate(&d, &p, &plan).is_valid(),
            "{inst}"
        );
        // The planner already makes the consumption's start the camera token's point (a
        // resource activity's point tied by [0, 0] is that point in the plan); what it leaves
        // apart, the encoding merges.
        let lane_points: std::collections::HashSet<_> = plan
            .timelines
            .iter()
            .filter(|t| t.resource.is_none())
            .flat_map(|t| t.tokens.iter().flat_map(|k| [k.start, k.end]))
            .collect();
        let battery_on_lanes = plan
            .timelines
            .iter()
            .filter(|t| t.component == "Battery")
            .flat_map(|t| &t.tokens)
            .all(|k| lane_points.contains(&k.start));
        for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
            let g = GameNet::from_plan(&plan, &d, sem).unwrap();
            assert!(battery_on_lanes || !g.merged.is_empty(), "{inst}");
            let xta = g.to_model().unwrap().xta;
            assert!(!xta.contains("process L_fx"), "{inst} {sem}");
            assert!(xta.contains("lvl_Battery"), "{inst}");
            let r = game_dc(&plan, &d, sem, &Default::default(), 0).unwrap();
            assert_eq!(r.game, Verdict::Winning, "{inst} {sem}");
            assert!(native(&plan, sem));
            let c = Controller::strategy(plan.clone(), &d, sem, &Default::default()).unwrap();
            let again = Controller::from_json(&c.to_json()).unwrap();
            for nature in [Nature::Adversarial, Nature::Random] {
                let s = simulate(&again, nature, 10, 4);
                assert_eq!(
                    s.violations, 0,
                    "{inst} {sem} {nature:?}: {:?}",
                    s.first_failure
                );
            }
        }
    }
}
