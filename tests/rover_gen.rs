//! The committed rover family under `problems/rover/` is exactly what the generator produces.
//!
//! `KEEN_REGENERATE=1 cargo test --test rover_gen` rewrites the committed files from the
//! generator (review the diff before committing it).

mod support;

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use keen::planner::temporal::{check, Algorithm, Stnu};
use keen::rover::{
    generate, generate_variant, RoverInstance, RoverParams, Variant, DOMAIN_FILE, PROBLEM_FILE,
};
use support::keen;

fn variant_dir(v: Variant) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(v.folder())
}

fn rover_dir() -> PathBuf {
    variant_dir(Variant::Plain)
}

/// The resource variant's instances bundled in `problems/rover-resources/`: one without a
/// recharge, one with one, one with two, and one infeasible only because of its recharge.
const BUNDLED_RESOURCE_INSTANCES: [(u32, u32, u32); 4] =
    [(1, 1, 10), (2, 2, 10), (3, 1, 0), (2, 2, 20)];

fn bundled_resource_instances() -> Vec<RoverInstance> {
    BUNDLED_RESOURCE_INSTANCES
        .iter()
        .map(|&(pictures, windows, flex)| {
            let p = RoverParams {
                pictures,
                windows,
                flex,
            };
            generate_variant(p, Variant::Resources).expect("valid bundled instance")
        })
        .collect()
}

fn regenerate() -> bool {
    std::env::var("KEEN_REGENERATE").is_ok_and(|v| v == "1")
}

/// Names the first line where `actual` and `expected` differ, so a failure is readable.
fn first_difference(actual: &str, expected: &str) -> String {
    let mut a = actual.lines();
    let mut e = expected.lines();
    for line in 1.. {
        match (a.next(), e.next()) {
            (None, None) => return "only line endings differ".to_string(),
            (x, y) if x != y => {
                return format!("line {line}: committed {x:?}, generated {y:?}");
            }
            _ => {}
        }
    }
    unreachable!("the loop returns at the first difference or at the end")
}

/// Compares (or, with `KEEN_REGENERATE=1`, rewrites) the committed copies of `instances`
/// in `root`; the differences found.
fn reproduce(root: &Path, instances: impl Iterator<Item = RoverInstance>) -> Vec<String> {
    let mut failures = Vec::new();
    for inst in instances {
        let dir = root.join(&inst.name);
        if regenerate() {
            inst.write_to(&dir).expect("write instance");
            continue;
        }
        for (file, text) in [
            (DOMAIN_FILE, &inst.domain_text),
            (PROBLEM_FILE, &inst.problem_text),
        ] {
            let path = dir.join(file);
            match fs::read_to_string(&path) {
                Ok(committed) if committed == *text => {}
                Ok(committed) => failures.push(format!(
                    "{}: {}",
                    path.display(),
                    first_difference(&committed, text)
                )),
                Err(e) => failures.push(format!("{}: {e}", path.display())),
            }
        }
    }
    failures
}

#[test]
fn committed_instances_are_reproduced_byte_for_byte() {
    let family = RoverParams::family().map(|p| generate(p).expect("family parameters are valid"));
    let mut failures = reproduce(&rover_dir(), family);
    failures.extend(reproduce(
        &variant_dir(Variant::Resources),
        bundled_resource_instances().into_iter(),
    ));
    assert!(
        failures.is_empty(),
        "committed rover instances differ from the generator \
         (KEEN_REGENERATE=1 cargo test --test rover_gen rewrites them):\n{}",
        failures.join("\n")
    );
}

#[test]
fn rover_folder_holds_exactly_the_family() {
    let expected: BTreeSet<String> = RoverParams::family().map(|p| p.name()).collect();
    assert_eq!(instance_dirs(&rover_dir()), expected);
    let bundled: BTreeSet<String> = bundled_resource_instances()
        .into_iter()
        .map(|i| i.name)
        .collect();
    assert_eq!(instance_dirs(&variant_dir(Variant::Resources)), bundled);
}

/// The instance directories of a family folder, each holding exactly the two files; besides
/// them only a README.md.
fn instance_dirs(root: &Path) -> BTreeSet<String> {
    let mut dirs = BTreeSet::new();
    for entry in fs::read_dir(root).unwrap_or_else(|e| panic!("{}: {e}", root.display())) {
        let entry = entry.expect("readable directory entry");
        let name = entry.file_name().to_string_lossy().into_owned();
        if entry.path().is_dir() {
            let mut files: Vec<_> = fs::read_dir(entry.path())
                .expect("readable instance dir")
                .map(|e| {
                    e.expect("readable entry")
                        .file_name()
                        .to_string_lossy()
                        .into_owned()
                })
                .collect();
            files.sort();
            assert_eq!(files, [DOMAIN_FILE, PROBLEM_FILE], "files of {name}");
            dirs.insert(name);
        } else {
            assert_eq!(name, "README.md", "unexpected file in {}", root.display());
        }
    }
    dirs
}

#[test]
fn cli_prints_the_combined_instance_without_out() {
    let out = keen(&[
        "gen",
        "rover",
        "--pictures",
        "2",
        "--windows",
        "3",
        "--flex",
        "10",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let inst = generate(RoverParams {
        pictures: 2,
        windows: 3,
        flex: 10,
    })
    .unwrap();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), inst.combined_text());
}

#[test]
fn cli_writes_the_instance_files_with_out() {
    let dir = std::env::temp_dir().join(format!("keen-rover-gen-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    let target = dir.join("p3-w2-f20");
    let target_str = target.to_str().expect("temp path is UTF-8");
    let out = keen(&[
        "gen",
        "rover",
        "--pictures",
        "3",
        "--windows",
        "2",
        "--flex",
        "20",
        "--out",
        target_str,
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Compared with the generator, not the committed copy: with KEEN_REGENERATE=1 another
    // test may be rewriting that copy right now (the byte-for-byte test covers it).
    let inst = generate(RoverParams {
        pictures: 3,
        windows: 2,
        flex: 20,
    })
    .unwrap();
    for (file, text) in [
        (DOMAIN_FILE, &inst.domain_text),
        (PROBLEM_FILE, &inst.problem_text),
    ] {
        let written = fs::read_to_string(target.join(file)).expect("written file");
        assert_eq!(written, *text, "{file}");
    }
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout.starts_with("wrote ") && stdout.contains(DOMAIN_FILE),
        "{stdout}"
    );
    fs::remove_dir_all(&dir).expect("clean up temp dir");
}

#[test]
fn cli_rejects_invalid_parameters_with_exit_2() {
    for (args, message) in [
        (
            ["--pictures", "0", "--windows", "1", "--flex", "0"],
            "--pictures must be between 1 and 10",
        ),
        (
            ["--pictures", "1", "--windows", "5", "--flex", "0"],
            "--windows must be between 1 and 4",
        ),
        (
            ["--pictures", "1", "--windows", "0", "--flex", "0"],
            "--windows must be between 1 and 4",
        ),
        (
            ["--pictures", "1", "--windows", "1", "--flex", "101"],
            "--flex must be between 0 and 100",
        ),
        (
            ["--pictures", "-1", "--windows", "1", "--flex", "0"],
            "unexpected argument '-1'",
        ),
    ] {
        let mut full = vec!["gen", "rover"];
        full.extend(args);
        let out = keen(&full);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{full:?}: {stderr}");
        assert!(stderr.contains(message), "{full:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{full:?} printed to stdout");
    }
    let out = keen(&[
        "gen",
        "mars",
        "--pictures",
        "1",
        "--windows",
        "1",
        "--flex",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn cli_help_shows_an_example() {
    let out = keen(&["gen", "--help"]);
    assert_eq!(out.status.code(), Some(0));
    let help = String::from_utf8(out.stdout).unwrap();
    assert!(
        help.contains("keen gen rover --pictures 3 --windows 2 --flex 10"),
        "{help}"
    );
}

/// One Communicating of a hand-built plan: which picture, in which Visible window (`None`:
/// unconstrained, for the relaxation), from which picture's location.
#[derive(Clone, Copy, Debug)]
struct Send {
    picture: usize,
    window: Option<usize>,
    at: usize,
}

/// A plan for `inst` as an STNU, built by hand from the domain's rules, independently of any
/// planner: the robot visits the pictures in order (drive with the PTU at (0, 0): C1; point
/// the PTU and take the picture while still: C2; move the PTU back before the next drive:
/// C1), and `sends` are the Communicating tokens in time order (after their picture: C3,
/// while the robot stands at a picture location: C4, inside a Visible window: C5).
///
/// For the resource variant, the plan also recharges once at every location but the last,
/// after the PTU is back at (0, 0) and before the robot leaves (R3, R4), and the camera's
/// and the radio's power requirements (R1, R2: each ends, at the executive's choice, after
/// its activity) never overlap: a send starts once the last picture taken has released its
/// power and releases its own before the robot leaves. The battery's events then come in a
/// fixed order (picture −60, recharge +60, picture −60, …): its level is 40 or 100 under
/// every schedule, so the plan is resource-safe and its network decides its DC.
fn hand_plan(inst: &RoverInstance, sends: &[Send]) -> Stnu {
    let resources = inst.variant == Variant::Resources;
    let h = i64::from(inst.horizon);
    let max = i64::from(inst.params.max_activity());
    let mut net = Stnu::new();
    let z = net.add_time_point("Z").unwrap();
    let point = |net: &mut Stnu, name: String| {
        let p = net.add_time_point(name).unwrap();
        net.add_requirement(z, p, Some(0), Some(h)).unwrap();
        p
    };
    let activity = |net: &mut Stnu, name: &str, i: usize| {
        let s = point(net, format!("{name}{i}.s"));
        let e = point(net, format!("{name}{i}.e"));
        net.add_contingent(s, e, 10, max).unwrap();
        (s, e)
    };
    let after = |net: &mut Stnu, from, to, min| {
        net.add_requirement(from, to, Some(min), None).unwrap();
    };
    let n = inst.pictures.len();
    // (arrival, departure) at each picture's location; picture ends; when the camera's
    // power requirement ends.
    let mut stay = Vec::new();
    let mut picture_end = Vec::new();
    let mut camera_released = Vec::new();
    let mut charger_idle_since = z;
    let mut ptu_safe_since = z;
    let mut previous_departure = None;
    for i in 0..n {
        let (gs, ge) = activity(&mut net, "GoingTo", i);
        match previous_departure {
            None => after(&mut net, z, gs, 1), // the initial At(0, 0) lasts at least 1 s
            Some(d) => {
                // The drive starts when the robot leaves the previous location.
                net.add_requirement(d, gs, Some(0), Some(0)).unwrap();
            }
        }
        after(&mut net, ptu_safe_since, gs, 0); // C1: PointingAt(0,0).s <= GoingTo.s
        let (ms, me) = activity(&mut net, "MovingTo", i);
        after(&mut net, ge, ms, 0); // C1: GoingTo.e <= PointingAt(0,0).e = MovingTo.s
        let (ts, te) = activity(&mut net, "TakingPicture", i);
        after(&mut net, ge, ts, 0); // C2: At(x, y).s <= TakingPicture.s
        after(&mut net, me, ts, 0); // C2: PointingAt(pan, tilt).s <= TakingPicture.s
        if i == 0 {
            after(&mut net, z, ts, 1); // the initial CamIdle lasts at least 1 s
        }
        picture_end.push(te);
        let released = point(&mut net, format!("CameraPower{i}.e"));
        after(&mut net, te, released, 0); // R1: TakingPicture DURING REQUIREMENT
        camera_released.push(released);
        let departure = if i + 1 < n {
            let (bs, be) = activity(&mut net, "MovingBack", i);
            after(&mut net, te, bs, 0); // C2: TakingPicture.e <= PointingAt(pan, tilt).e
            ptu_safe_since = be;
            let d = point(&mut net, format!("Depart{i}"));
            after(&mut net, te, d, 0); // C2: TakingPicture.e <= At(x, y).e
            if resources {
                after(&mut net, released, d, 0);
                let rs = point(&mut net, format!("Recharging{i}.s"));
                let re = point(&mut net, format!("Recharging{i}.e"));
                let length = i64::from(keen::rover::RECHARGE_DURATION);
                net.add_requirement(rs, re, Some(length), Some(length))
                    .unwrap();
                after(&mut net, be, rs, 0); // R4: PointingAt(0, 0).s <= Recharging.s
                after(&mut net, re, d, 0); // R4: Recharging.e <= At(x, y).e
                after(&mut net, charger_idle_since, rs, 1); // ChargerIdle lasts 1 s
                charger_idle_since = re;
            }
            previous_departure = Some(d);
            Some(d)
        } else {
            None // the robot stays at the last location until the horizon
        };
        stay.push((ge, departure));
    }
    let mut previous_end = None;
    for (j, send) in sends.iter().enumerate() {
        let (cs, ce) = activity(&mut net, "Communicating", j);
        after(&mut net, picture_end[send.picture], cs, 0); // C3
        let (arrival, departure) = stay[send.at];
        after(&mut net, arrival, cs, 0); // C4: At(x, y).s <= Communicating.s
        if let Some(d) = departure {
            after(&mut net, ce, d, 0); // C4: Communicating.e <= At(x, y).e
        }
        if resources {
            // R2 against R1: after the power of the picture taken here, and released
            // before the robot leaves (so before the next picture's).
            after(&mut net, camera_released[send.at], cs, 0);
            let released = point(&mut net, format!("RadioPower{j}.e"));
            after(&mut net, ce, released, 0);
            if let Some(d) = departure {
                after(&mut net, released, d, 0);
            }
        }
        if let Some(w) = send.window.map(|w| inst.windows[w]) {
            after(&mut net, z, cs, i64::from(w.start)); // C5: Visible.s <= Communicating.s
            net.add_requirement(ce, z, Some(-i64::from(w.end)), None)
                .unwrap(); // C5
        }
        // The ComIdle before each send lasts at least 1 s.
        after(&mut net, previous_end.unwrap_or(z), cs, 1);
        previous_end = Some(ce);
    }
    // Every timeline's last token keeps its minimum duration before the horizon: the ComIdle
    // after the last send lasts at least 1 s.
    if let Some(ce) = previous_end {
        net.add_requirement(ce, z, Some(1 - h), None).unwrap();
    }
    net
}

/// Every way to send the pictures in order, each in a window and from a location no earlier
/// than its own, windows and locations non-decreasing.
fn send_choices(n: usize, k: usize) -> Vec<Vec<Send>> {
    fn extend(n: usize, k: usize, prefix: &mut Vec<Send>, out: &mut Vec<Vec<Send>>) {
        let picture = prefix.len();
        if picture == n {
            out.push(prefix.clone());
            return;
        }
        let (w0, at0) = prefix
            .last()
            .map_or((0, 0), |s| (s.window.unwrap_or(0), s.at));
        for w in w0..k {
            for at in at0.max(picture)..n {
                prefix.push(Send {
                    picture,
                    window: Some(w),
                    at,
                });
                extend(n, k, prefix, out);
                prefix.pop();
            }
        }
    }
    let mut out = Vec::new();
    extend(n, k, &mut Vec::new(), &mut out);
    out
}

/// The family's feasibility as DESIGN §7 and `RoverParams::min_worst_case_horizon` predict
/// it, checked with the native STNU checker on hand-built plans. A predicted-infeasible
/// instance: the relaxation every plan contains (the visits and the last picture's send,
/// no windows) is not dynamically controllable, so no plan is (DC is monotone in added
/// constraints). Every other instance: some hand-built plan is dynamically controllable.
///
/// The resource variant likewise, predicted by
/// `RoverParams::min_worst_case_horizon_with_recharges`; its relaxation holds the recharges
/// too. That relaxation is one order of the chain; the proof for every plan is the sum of
/// the chain's longest durations (`src/rover.rs`), which the relaxation only illustrates.
#[test]
fn hand_built_plans_confirm_the_predicted_feasibility() {
    let mut unexpected = Vec::new();
    let family = Variant::ALL
        .into_iter()
        .flat_map(|v| RoverParams::family().map(move |p| (v, p)));
    for (variant, params) in family {
        let inst = generate_variant(params, variant).unwrap();
        let predicted_horizon = match variant {
            Variant::Plain => params.min_worst_case_horizon(),
            Variant::Resources => params.min_worst_case_horizon_with_recharges(),
        };
        let n = inst.pictures.len();
        let dc = |sends: &[Send]| {
            check(&hand_plan(&inst, sends), Algorithm::Rul)
                .unwrap()
                .is_dc()
        };
        let relaxed = [Send {
            picture: n - 1,
            window: None,
            at: n - 1,
        }];
        let name = variant.instance_name(&params);
        if predicted_horizon > params.horizon() {
            if dc(&relaxed) {
                unexpected.push(format!("{name}: the relaxation is DC"));
            }
        } else if !send_choices(n, inst.windows.len()).iter().any(|s| dc(s)) {
            unexpected.push(format!("{name}: no hand-built plan is DC"));
        }
    }
    assert!(unexpected.is_empty(), "{}", unexpected.join("\n"));
}

#[test]
fn cli_prints_and_writes_the_resource_variant() {
    let args = ["--pictures", "2", "--windows", "2", "--flex", "10"];
    let mut full = vec!["gen", "rover", "--variant", "resources"];
    full.extend(args);
    let out = keen(&full);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let params = RoverParams {
        pictures: 2,
        windows: 2,
        flex: 10,
    };
    let inst = generate_variant(params, Variant::Resources).unwrap();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), inst.combined_text());
    // `--variant plain` is the default: the paper's instance.
    let mut plain = vec!["gen", "rover", "--variant", "plain"];
    plain.extend(args);
    let out = keen(&plain);
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        generate(params).unwrap().combined_text()
    );
    let mut bad = vec!["gen", "rover", "--variant", "batteries"];
    bad.extend(args);
    let out = keen(&bad);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("possible values: plain, resources"),
        "{stderr}"
    );
    let help = String::from_utf8(keen(&["gen", "--help"]).stdout).unwrap();
    assert!(
        help.contains("keen gen rover --variant resources --pictures 2 --windows 2 --flex 10"),
        "{help}"
    );
}

/// Every instance of the resource variant loads without an error or a warning (the front
/// end's verdict, as `keen check` gives it), and the bundled ones pass `keen check` itself.
#[test]
fn resource_instances_check_clean() {
    let mut failures = Vec::new();
    for params in RoverParams::family() {
        let inst = generate_variant(params, Variant::Resources).unwrap();
        let a = domain_lang::lower::analyze(&inst.domain_text, Some(&inst.problem_text));
        let (e, w) = (a.diagnostics.error_count(), a.diagnostics.warning_count());
        if e + w > 0 || a.problem.is_none() {
            failures.push(format!("{}: {e} error(s), {w} warning(s)", inst.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    for inst in bundled_resource_instances() {
        let dir = variant_dir(Variant::Resources).join(&inst.name);
        let (d, p) = (dir.join(DOMAIN_FILE), dir.join(PROBLEM_FILE));
        let out = keen(&[
            "check",
            "--domain",
            d.to_str().unwrap(),
            "--problem",
            p.to_str().unwrap(),
        ]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{}: {stdout}", inst.name);
        assert!(
            stdout.contains("valid: 0 error(s), 0 warning(s)"),
            "{}: {stdout}",
            inst.name
        );
        assert!(
            out.stderr.is_empty(),
            "{}: {}",
            inst.name,
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// What `keen plan` answers on a resource instance: a plan with `recharges` Recharging
/// tokens, or none (`None`).
fn expect_end_to_end(pictures: u32, windows: u32, flex: u32, recharges: Option<usize>) {
    use keen::pipeline::{Pipeline, PipelineOptions, PlanStatus};
    use keen::planner::temporal::Semantics;
    use keen::tga::game::Verdict;
    let params = RoverParams {
        pictures,
        windows,
        flex,
    };
    let inst = generate_variant(params, Variant::Resources).unwrap();
    let name = Variant::Resources.instance_name(&params);
    let d = domain_lang::source::SourceFile::new(format!("{name}/{DOMAIN_FILE}"), inst.domain_text);
    let p =
        domain_lang::source::SourceFile::new(format!("{name}/{PROBLEM_FILE}"), inst.problem_text);
    for semantics in [Semantics::Standard, Semantics::InstantaneousReaction] {
        let report = Pipeline::new(PipelineOptions {
            semantics,
            runs: 5,
            ..PipelineOptions::default()
        })
        .run_sources(&d, &p);
        let plan = report.plan.as_ref().expect("the planner ran");
        assert!(report.errors.is_empty(), "{name}: {:?}", report.errors);
        let Some(recharges) = recharges else {
            assert_eq!(plan.status, PlanStatus::NoPlan, "{name} {semantics}");
            continue;
        };
        assert_eq!(
            plan.status,
            PlanStatus::Found,
            "{name} {semantics}: {:?}",
            plan.reason
        );
        let found = report.found_plan().unwrap();
        let count = found.tokens().filter(|t| t.value == "Recharging").count();
        assert_eq!(count, recharges, "{name} {semantics}: recharges");
        let validation = report.validation.as_ref().expect("validated");
        assert!(validation.valid, "{name}: {:?}", validation.violations);
        let native = report.native_dc.as_ref().expect("native DC checked");
        assert!(native.dynamically_controllable, "{name} {semantics}");
        let game = report.game_dc.as_ref().expect("game DC checked");
        assert_eq!(
            game.verdict,
            Verdict::Winning,
            "{name} {semantics}: {game:?}"
        );
        assert_eq!(game.agrees, Some(true), "{name} {semantics}");
        let sim = report.simulation.as_ref().expect("simulated");
        assert_eq!(sim.violations, 0, "{name} {semantics}");
    }
}

#[test]
fn resource_variant_without_a_recharge_plans_validates_and_is_dc_both_ways() {
    expect_end_to_end(1, 1, 10, Some(0));
}

#[test]
fn resource_variant_with_one_recharge_plans_validates_and_is_dc_both_ways() {
    expect_end_to_end(2, 1, 10, Some(1));
}

#[test]
fn resource_variant_with_two_recharges_plans_validates_and_is_dc_both_ways() {
    expect_end_to_end(3, 1, 0, Some(2));
}

/// The plain p2-w2-f20 has a DC plan; its resource twin has none: the recharge does not fit.
#[test]
fn resource_variant_infeasible_only_by_energy_has_no_plan() {
    let plain = generate(RoverParams {
        pictures: 2,
        windows: 2,
        flex: 20,
    })
    .unwrap();
    let d = domain_lang::source::SourceFile::new("p2-w2-f20/rover.ddl", plain.domain_text);
    let p = domain_lang::source::SourceFile::new("p2-w2-f20/rover.pdl", plain.problem_text);
    let report = keen::pipeline::Pipeline::new(keen::pipeline::PipelineOptions {
        runs: 1,
        ..Default::default()
    })
    .run_sources(&d, &p);
    assert!(report.found_plan().is_some(), "the plain instance plans");
    expect_end_to_end(2, 2, 20, None);
}
