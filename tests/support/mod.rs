//! What keen's integration tests and benches share: where the bundled problems and the shared
//! corpus are, the `keen` binary, the bundled rover instances lowered and planned, the rover
//! classes and natures the controller tests play, and the tiny arm domain.
//!
//! Tests include it with `mod support;`, benches with
//! `#[path = "../tests/support/mod.rs"] mod support;`.

// Each test crate uses only some of the helpers.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

use domain_lang::model::{Domain, Problem};
use keen::exec::Nature;
use keen::pipeline::{render_text, PipelineReport};
use keen::rover::RoverParams;
use planner::plan::Plan;
use planner::search::{plan, Options, Outcome};

/// The root crate's folder, which is the workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the built `keen` binary from the workspace root.
pub fn keen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_keen"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run keen")
}

/// `../shared/corpus/<sub>` next to the workspace. When it is absent the test fails, unless
/// `KEEN_ALLOW_NO_CORPUS=1`, which makes this `None` (the caller skips); either way the
/// absence is said on stderr.
pub fn corpus(sub: &str) -> Option<PathBuf> {
    let dir = root().join("../shared/corpus").join(sub);
    if dir.is_dir() {
        return Some(dir);
    }
    let msg = format!("corpus folder {} not found", dir.display());
    if std::env::var("KEEN_ALLOW_NO_CORPUS").as_deref() == Ok("1") {
        eprintln!("{msg}; skipped because KEEN_ALLOW_NO_CORPUS=1");
        return None;
    }
    panic!("{msg} (set KEEN_ALLOW_NO_CORPUS=1 to skip the corpus tests)");
}

/// The corpus's satellite instance u10/g1, which has consistent plans but no dynamically
/// controllable one; `None` as for [`corpus`].
pub fn non_dc_satellite_files() -> Option<(PathBuf, PathBuf)> {
    let dir = corpus("ddl3")?;
    Some((
        dir.join("satellite__dc__satellite_u10.ddl"),
        dir.join("satellite__dc__satellite_u10_g1.pdl"),
    ))
}

/// The domain and problem files of the bundled rover instance `name` (e.g. `p2-w2-f10`).
pub fn rover_files(name: &str) -> (PathBuf, PathBuf) {
    let dir = root().join("problems/rover").join(name);
    (dir.join("rover.ddl"), dir.join("rover.pdl"))
}

/// Runs the built `keen` binary: its exit code (-1 when killed), stdout and stderr.
pub fn keen_text(args: &[&str]) -> (i32, String, String) {
    let out = keen(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A folder of its own for each call (created), in the folder `test` under cargo's temporary
/// directory for tests: the tests of a binary run in parallel.
pub fn fresh_dir(test: &str) -> PathBuf {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{test}/{n}"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The drill/radio instance whose radio must start at the very instant a drilling ends
/// (`keen::exec::drill_radio_texts((0, 0), 1)`: not DC in the standard semantics, DC when
/// reactions may be instantaneous), written into a [`fresh_dir`] of `test` with a consistent
/// plan from `keen plan --allow-non-dc`: the paths of the domain, the problem and the plan,
/// and the folder.
pub fn drill_radio_at_the_instant(test: &str) -> (String, String, String, PathBuf) {
    let dir = fresh_dir(test);
    let (domain, problem) = keen::exec::drill_radio_texts((0, 0), 1);
    let (d, p, plan) = (dir.join("d.ddl"), dir.join("p.pdl"), dir.join("plan.json"));
    std::fs::write(&d, domain).unwrap();
    std::fs::write(&p, problem).unwrap();
    let s = |p: &PathBuf| p.display().to_string();
    let (code, _, stderr) = keen_text(&[
        "plan",
        "--domain",
        &s(&d),
        "--problem",
        &s(&p),
        "--only",
        "plan",
        "--allow-non-dc",
        "--out",
        &s(&plan),
    ]);
    assert_eq!(code, 0, "{stderr}");
    (s(&d), s(&p), s(&plan), dir)
}

/// The pipeline found a valid plan, exit 0, and both DC routes judged it DC and agree.
pub fn assert_planned_and_agreed(r: &PipelineReport) {
    let text = render_text(r);
    assert!(r.errors.is_empty(), "{text}");
    assert_eq!(r.exit_code(), 0, "{text}");
    assert!(r.validation.as_ref().is_some_and(|v| v.valid), "{text}");
    assert!(
        r.native_dc
            .as_ref()
            .is_some_and(|n| n.dynamically_controllable),
        "{text}"
    );
    assert_eq!(
        r.game_dc.as_ref().and_then(|g| g.agrees),
        Some(true),
        "{text}"
    );
}

/// A scratch path `name` in the folder `test` under cargo's temporary directory for tests
/// (created); each test binary names its own folder.
pub fn scratch(test: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(test);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Plans `domain` / `problem` with `keen plan --only plan` into `out` (a plan that does not
/// come out is a failure).
pub fn plan_file(domain: &str, problem: &str, out: &std::path::Path) {
    let made = keen(&[
        "plan",
        "--domain",
        domain,
        "--problem",
        problem,
        "--out",
        out.to_str().unwrap(),
        "--only",
        "plan",
    ]);
    assert!(made.status.success(), "{made:?}");
}

/// The bundled rover instance `name`, read and lowered (a bundled file that does not load is a
/// failure).
pub fn rover_model(name: &str) -> (Domain, Problem) {
    let (d, p) = rover_files(name);
    let read =
        |f: PathBuf| std::fs::read_to_string(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    let (domain, problem) = domain_lang::lower::load(&read(d), Some(&read(p)))
        .unwrap_or_else(|e| panic!("{name}: {e:?}"));
    (domain, problem.expect("the .pdl holds a problem"))
}

/// The planner's plan for a bundled rover instance.
pub struct RoverPlan {
    /// The plan.
    pub plan: Plan,
    /// Whether the planner found it dynamically controllable.
    pub dc: bool,
    /// The instance's domain (the timed game's StateVars need it).
    pub domain: Domain,
}

/// Plans the bundled rover instance `name` with `opts`; `Err` says why there is no plan (the
/// search space was exhausted, or a limit stopped it). A search error is a failure.
pub fn rover_plan(name: &str, opts: &Options) -> Result<RoverPlan, String> {
    let (domain, problem) = rover_model(name);
    match plan(&domain, &problem, opts).unwrap_or_else(|e| panic!("{name}: {e}")) {
        Outcome::Found { plan, dc, .. } => Ok(RoverPlan {
            plan: *plan,
            dc,
            domain,
        }),
        Outcome::Exhausted { .. } => Err("no plan exists (search space exhausted)".into()),
        Outcome::Limit { which, .. } => Err(format!("no plan within the {which} limit")),
    }
}

/// [`rover_plan`] with the default options, for an instance that has a plan.
pub fn rover_default_plan(name: &str) -> RoverPlan {
    rover_plan(name, &Options::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A rover class by its three numbers.
pub const fn rover_params(pictures: u32, windows: u32, flex: u32) -> RoverParams {
    RoverParams {
        pictures,
        windows,
        flex,
    }
}

/// Rover classes whose plan's timed game the solver decides, so that each has a strategy
/// controller next to its dispatcher (p5-w4-f10 is the hardest instance with a DC plan).
pub const GAME_CLASSES: [RoverParams; 3] = [
    rover_params(1, 1, 10),
    rover_params(2, 2, 10),
    rover_params(5, 4, 10),
];

/// Every way nature can play.
pub const NATURES: [Nature; 4] = [
    Nature::Random,
    Nature::Earliest,
    Nature::Latest,
    Nature::Adversarial,
];

/// One timeline, one uncontrollable move: small enough for the game to decide.
pub const TINY_DOMAIN: &str = "DOMAIN TINY {
	TEMPORAL_MODULE temporal_module = [0, 100], 100;
	COMP_TYPE SingletonStateVariable ArmType (Idle(), Moving(), Done())
	{
		VALUE Idle() [1, +INF]
		MEETS { Moving(); }
		VALUE <u> Moving() [5, 10]
		MEETS { Done(); }
		VALUE Done() [1, +INF]
		MEETS { Idle(); }
	}
	COMPONENT Arm {FLEXIBLE arm(primitive)} : ArmType;
}
";

/// [`TINY_DOMAIN`]'s problem: from Idle at the origin, reach Done.
pub const TINY_PROBLEM: &str = "PROBLEM TINY_P (DOMAIN TINY)
{
	a0 <fact> Arm.arm.Idle() AT [0, 0] [1, +INF] [1, +INF];
	g <goal> Arm.arm.Done() AT [0, +INF] [1, +INF] [1, +INF];
}
";
