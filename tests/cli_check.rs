//! `keen check` on the built binary: corpus and bundled problems accepted (exit 0), malformed
//! inputs rejected with located diagnostics (exit 2), JSON output, I/O errors, `--help`.

mod support;

use std::path::{Path, PathBuf};
use std::process::Output;

use support::{corpus, keen, root, scratch};

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The DOMAIN name a `.ddl` declares or a `.pdl` names.
fn domain_name(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    let f = keen::domain_lang::parser::parse(&text).file;
    f.domain
        .map(|d| d.name.text.to_string())
        .or_else(|| f.problem.map(|p| p.domain.text.to_string()))
}

/// Every `.pdl` under `dir` (recursively) with the `.ddl` of its folder whose DOMAIN it names.
fn pairs(dir: &Path) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        let ddls: Vec<(String, PathBuf)> = entries
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "ddl"))
            .filter_map(|p| Some((domain_name(p)?, p.clone())))
            .collect();
        for p in &entries {
            if p.is_dir() {
                stack.push(p.clone());
            } else if p.extension().is_some_and(|e| e == "pdl") {
                let name = domain_name(p).unwrap_or_else(|| panic!("{}: no PROBLEM", p.display()));
                let ddl = ddls.iter().find(|(n, _)| *n == name).unwrap_or_else(|| {
                    panic!(
                        "{}: no .ddl in its folder declares DOMAIN {name}",
                        p.display()
                    )
                });
                out.push((ddl.1.clone(), p.clone()));
            }
        }
    }
    out.sort();
    out
}

fn assert_valid(ddl: &Path, pdl: &Path) {
    let o = keen(&[
        "check",
        "--domain",
        ddl.to_str().unwrap(),
        "--problem",
        pdl.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{} + {}:\n{}",
        ddl.display(),
        pdl.display(),
        stdout(&o)
    );
    assert!(stdout(&o).contains("valid: 0 error(s)"), "{}", stdout(&o));
}

#[test]
fn corpus_files_are_accepted() {
    let Some(dir) = corpus("ddl3") else { return };
    let ps = pairs(&dir);
    assert!(
        ps.len() >= 8,
        "expected the corpus's 8 problems, found {ps:?}"
    );
    for (d, p) in &ps {
        if let Some(code) = rejected(p) {
            let o = keen(&[
                "check",
                "--domain",
                d.to_str().unwrap(),
                "--problem",
                p.to_str().unwrap(),
            ]);
            assert_ne!(o.status.code(), Some(0), "{}", p.display());
            assert!(stdout(&o).contains(code), "{}", stdout(&o));
            continue;
        }
        assert_valid(d, p);
    }
}

/// The corpus problems PLATINUm rejects too, with the error that says why: gecko_2g's facts
/// end at 500 with the horizon at 100 (issue 14).
fn rejected(pdl: &Path) -> Option<&'static str> {
    (pdl.file_name()? == "gecko__gecko_2g.pdl").then_some("E0412")
}

#[test]
fn bundled_problems_are_accepted() {
    let ps = pairs(&root().join("problems"));
    assert!(!ps.is_empty(), "no problems under problems/");
    for (d, p) in &ps {
        assert_valid(d, p);
    }
}

#[test]
fn malformed_domain_is_located_and_exits_2() {
    let f = root().join("domain-lang/tests/data/semantic/unknown_successor.ddl");
    let o = keen(&["check", "--domain", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let out = stdout(&o);
    assert!(out.contains("error[E0209]: unknown value `Idel`"), "{out}");
    assert!(out.contains("unknown_successor.ddl:8:48"), "{out}");
    assert!(out.contains("^^^^ not a known value"), "{out}");
    assert!(out.contains("did you mean `Idle`?"), "{out}");
    assert!(out.contains("invalid: 1 error(s)"), "{out}");
}

#[test]
fn json_format_carries_diagnostics_and_summary() {
    let dir = root().join("domain-lang/tests/data/semantic");
    let base = dir.join("valid/base.ddl");
    let bad = dir.join("problem_unknown_value.pdl");
    let o = keen(&[
        "check",
        "--domain",
        base.to_str().unwrap(),
        "--problem",
        bad.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON output");
    assert_eq!(j["valid"], false);
    assert_eq!(j["errors"], 1);
    let d = &j["diagnostics"][0];
    assert_eq!(d["code"], "E0209");
    assert_eq!((d["line"].as_u64(), d["col"].as_u64()), (Some(6), Some(22)));
    assert!(d["file"]
        .as_str()
        .unwrap()
        .ends_with("problem_unknown_value.pdl"));
    assert_eq!(d["help"], "did you mean `At`?");
    assert_eq!(
        j["domain"]["name"], "Base",
        "the domain is valid and summarized"
    );
    assert!(j["problem"].is_null());

    let good = dir.join("valid/base.pdl");
    let o = keen(&[
        "check",
        "--domain",
        base.to_str().unwrap(),
        "--problem",
        good.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON output");
    assert_eq!(j["valid"], true);
    assert_eq!(j["problem"]["goals"], 1);
    assert_eq!(j["problem"]["observations"], 1);
    assert_eq!(j["domain"]["external_timelines"][0], "Window.channel");
}

#[test]
fn unreadable_and_garbage_inputs_exit_2_without_panicking() {
    let o = keen(&["check", "--domain", "/nonexistent/keen/d.ddl"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot read /nonexistent/keen/d.ddl"));

    let tmp = std::env::temp_dir().join(format!("keen-cli-check-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let cases: [(&str, &[u8]); 4] = [
        ("empty.ddl", b""),
        ("garbage.ddl", &[0xff, 0xfe, 0x00, 0x9c, b'{', b'}', 0xc3]),
        ("deep.ddl", &[b'{'; 100_000]),
        (
            "huge.ddl",
            b"DOMAIN D { TEMPORAL_MODULE t = [0, 99999999999999999999999999999], 1; }",
        ),
    ];
    for (name, bytes) in cases {
        let p = tmp.join(name);
        std::fs::write(&p, bytes).unwrap();
        let o = keen(&["check", "--domain", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stdout(&o));
        assert!(stdout(&o).contains("error["), "{name}: {}", stdout(&o));
    }
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn domain_with_embedded_problem_from_keen_gen() {
    let o = keen(&[
        "gen",
        "rover",
        "--pictures",
        "1",
        "--windows",
        "1",
        "--flex",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let p = std::env::temp_dir().join(format!("keen-cli-check-gen-{}.ddl", std::process::id()));
    std::fs::write(&p, &o.stdout).unwrap();
    let o = keen(&["check", "--domain", p.to_str().unwrap()]);
    std::fs::remove_file(&p).ok();
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("problem ROVER_P1_W1_F0"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn help_shows_an_example() {
    let o = keen(&["check", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(
        out.contains("Example:") && out.contains("keen check --domain"),
        "{out}"
    );
}

/// `keen check --reachability` on a rover instance: every value of the base and the camera is
/// reachable from the initial facts, in text and JSON.
#[test]
fn rover_values_are_reachable() {
    let dir = root().join("problems/rover/p1-w1-f10");
    let (d, p) = (dir.join("rover.ddl"), dir.join("rover.pdl"));
    let args = [
        "check",
        "--reachability",
        "--domain",
        d.to_str().unwrap(),
        "--problem",
        p.to_str().unwrap(),
    ];
    let o = keen(&args);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("RobotBase.robot_base (initially At"), "{out}");
    assert!(out.contains("valid: 0 error(s)"), "{out}");
    let mut json = args.to_vec();
    json.extend(["--format", "json"]);
    let o = keen(&json);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let tls = j["reachability"]["timelines"].as_array().unwrap();
    let base = tls
        .iter()
        .find(|t| t["timeline"] == "RobotBase.robot_base")
        .unwrap();
    for v in base["values"].as_array().unwrap() {
        assert_eq!(v["reachable"], true, "{v}");
    }
    let cam = tls
        .iter()
        .find(|t| t["timeline"] == "Camera.camera")
        .unwrap();
    assert!(cam["values"]
        .as_array()
        .unwrap()
        .iter()
        .all(|v| v["reachable"] == true));
}

/// `keen check --reachability --format json` on every corpus problem: a verdict for every
/// value of every timeline (no search limit hit), the unreachable ones listed consistently.
#[test]
fn corpus_reachability_decides_every_value() {
    let Some(dir) = corpus("ddl3") else { return };
    for (d, p) in pairs(&dir) {
        if rejected(&p).is_some() {
            continue;
        }
        let o = keen(&[
            "check",
            "--reachability",
            "--format",
            "json",
            "--domain",
            d.to_str().unwrap(),
            "--problem",
            p.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", p.display());
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let r = &j["reachability"];
        let mut unreachable = 0;
        for t in r["timelines"].as_array().unwrap() {
            for v in t["values"].as_array().unwrap() {
                assert!(v["reachable"].is_boolean(), "{}: {t}", p.display());
                unreachable += usize::from(v["reachable"] == false);
            }
        }
        assert_eq!(r["unreachable"].as_array().unwrap().len(), unreachable);
    }
}

/// A file from classic Mac OS (not UTF-8) whose tokens are separated by 0xCA, Mac OS Roman's
/// no-break space, as in one of the paper authors' GOAC problems: read as Mac OS Roman, the
/// byte is white space with warning W0001, by `keen check` and by `keen plan` alike.
#[test]
fn a_mac_roman_no_break_space_is_white_space_with_a_warning() {
    let tmp = std::env::temp_dir().join(format!("keen-cli-macroman-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let ddl = tmp.join("d.ddl");
    let pdl = tmp.join("p.pdl");
    let mut domain = b"DOMAIN D { TEMPORAL_MODULE t = [0, 100], 100;\n\
        COMP_TYPE SingletonStateVariable T (A(), B()) {\n\
        VALUE A() [1, +INF] MEETS {\xCAB(); }\n\
        VALUE B() [1, +INF] MEETS { A(); } }\n"
        .to_vec();
    domain.extend_from_slice(b"COMPONENT C {FLEXIBLE c(primitive)} : T; }\n");
    assert!(
        std::str::from_utf8(&domain).is_err(),
        "the fixture is not UTF-8"
    );
    std::fs::write(&ddl, &domain).unwrap();
    std::fs::write(
        &pdl,
        "PROBLEM P (DOMAIN D) { f <fact> C.c.A() AT [0, 0] [1, +INF] [1, +INF];\n\
         g <goal> C.c.B() AT [0, 100] [1, 100] [1, +INF]; }\n",
    )
    .unwrap();
    let (d, p) = (ddl.to_str().unwrap(), pdl.to_str().unwrap());
    let o = keen(&["check", "--domain", d, "--problem", p]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    assert!(stdout(&o).contains("W0001"), "{}", stdout(&o));
    let o = keen(&["plan", "--domain", d, "--problem", p, "--only", "verify"]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    std::fs::remove_dir_all(&tmp).ok();
}

/// The GOAC shape (issue 14): `trex_external` activities, an `uncontrollable` window
/// timeline, a `_` value and a `<c>` marker; the table of who decides what, and why, in text
/// and JSON, with the place of each reason.
const TAGGED: &str = "DOMAIN G { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable BaseT (At(), GoingTo(), _Slip(), Park()) {
    VALUE At() [1, +INF] MEETS { GoingTo(); _Slip(); Park(); }
    VALUE GoingTo() [10, 20] MEETS { At(); }
    VALUE _Slip() [1, 2] MEETS { At(); }
    VALUE <c> Park() [3, 5] MEETS { At(); } }
  COMP_TYPE SingletonStateVariable VisT (None(), Visible()) {
    VALUE None() [1, +INF] MEETS { Visible(); }  VALUE Visible() [1, +INF] MEETS { None(); } }
  COMPONENT RobotBase {FLEXIBLE robot_base(trex_external)} : BaseT;
  COMPONENT Vis {FLEXIBLE w(uncontrollable)} : VisT; }
";

fn write(test: &str, name: &str, text: &str) -> String {
    let p = scratch(test, name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn the_controllability_table_says_why_in_text_and_json() {
    let d = write("cli_check_tags", "g.ddl", TAGGED);
    let o = keen(&["check", "--domain", &d]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    // Columns are padded: compare with runs of spaces collapsed.
    let lines: Vec<String> = out
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect();
    for row in [
        "BaseT.GoingTo uncontrollable tag `trex_external` on RobotBase.robot_base (",
        "BaseT._Slip uncontrollable prefix `_` (",
        "BaseT.Park controllable marker `<c>` (",
        "Vis.w external tag `uncontrollable`: its tokens are observations (",
        "RobotBase.robot_base delegated tag `trex_external`: planned, its bounded activities uncontrollable (",
    ] {
        assert!(
            lines.iter().any(|l| l.starts_with(row)),
            "missing {row:?} in\n{out}"
        );
    }
    assert!(
        !out.contains("BaseT.At "),
        "a state stays controllable: {out}"
    );
    // The place of the reason: the tag on line 9, the marker on line 6.
    assert!(out.contains("g.ddl:9:"), "{out}");
    assert!(out.contains("g.ddl:6:"), "{out}");

    let o = keen(&["check", "--domain", &d, "--format", "json"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = &j["domain"]["controllability"];
    let rows = t["values"].as_array().unwrap();
    let row = |v: &str| {
        rows.iter()
            .find(|r| r["value"] == v)
            .unwrap_or_else(|| panic!("{v}: {t}"))
    };
    assert_eq!(row("BaseT.GoingTo")["controllability"], "uncontrollable");
    assert_eq!(row("BaseT.GoingTo")["source"], "tag");
    assert!(row("BaseT.GoingTo")["at"]
        .as_str()
        .unwrap()
        .ends_with("g.ddl:9:44"));
    assert_eq!(row("BaseT._Slip")["source"], "prefix");
    assert_eq!(row("BaseT.Park")["controllability"], "controllable");
    assert_eq!(row("BaseT.Park")["source"], "marker");
    assert_eq!(rows.len(), 3, "{t}");
    assert_eq!(t["external_timelines"][0]["timeline"], "Vis.w");
    assert_eq!(t["external_timelines"][0]["tag"], "uncontrollable");
    assert_eq!(
        t["delegated_timelines"][0]["timeline"],
        "RobotBase.robot_base"
    );
    assert_eq!(
        j["domain"]["uncontrollable_values"],
        serde_json::json!(["BaseT.GoingTo", "BaseT._Slip"])
    );
}

/// The external timeline: a layout no transition path can fill, and overlapping
/// observations, are errors at `keen check` with their spans (file:line:col); the
/// reproducer's own layout is valid.
#[test]
fn observation_layouts_nature_cannot_produce_are_located_errors() {
    let d = write(
        "cli_check_layout",
        "ext.ddl",
        "DOMAIN EXT { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable WinType (None(), Visible()) {
    VALUE None() [1, +INF] MEETS { Visible(); }  VALUE Visible() [1, +INF] MEETS { None(); } }
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }  VALUE Shoot() [5, 5] MEETS { Idle(); } }
  COMPONENT Win {FLEXIBLE w(uncontrollable)} : WinType;
  COMPONENT Cam {FLEXIBLE c(primitive)} : CamType; }
",
    );
    let good = write(
        "cli_check_layout",
        "good.pdl",
        "PROBLEM EXTP (DOMAIN EXT) { v1 <fact> Win.w.Visible() AT [10, 10] [100, 100] [90, 90];
  c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];  g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5]; }
",
    );
    let o = keen(&["check", "--domain", &d, "--problem", &good]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));

    let gap = write(
        "cli_check_layout",
        "gap.pdl",
        "PROBLEM EXTP (DOMAIN EXT) {
  v1 <fact> Win.w.Visible() AT [10, 10] [20, 20] [10, 10];
  v2 <fact> Win.w.Visible() AT [20, 20] [30, 30] [10, 10];
}
",
    );
    let o = keen(&["check", "--domain", &d, "--problem", &gap]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(2), "{out}");
    assert!(
        out.contains("error[E0415]: nature cannot fill the gap between observations `v1` and `v2` of `Win.w`"),
        "{out}"
    );
    assert!(out.contains("gap.pdl:3:3"), "{out}");

    let overlap = write(
        "cli_check_layout",
        "overlap.pdl",
        "PROBLEM EXTP (DOMAIN EXT) {
  v1 <fact> Win.w.Visible() AT [10, 10] [30, 30] [20, 20];
  v2 <fact> Win.w.None() AT [20, 25] [40, 40] [15, 20];
}
",
    );
    let o = keen(&[
        "check",
        "--domain",
        &d,
        "--problem",
        &overlap,
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = &j["diagnostics"][0];
    assert_eq!(e["code"], "E0413");
    assert!(e["file"].as_str().unwrap().ends_with("overlap.pdl"));
    assert_eq!((e["line"].as_u64(), e["col"].as_u64()), (Some(3), Some(3)));
}

/// A rule whose relations contradict each other (both BEFORE and AFTER the same token, with
/// disjoint bounds) is a warning at `keen check`, naming the relations; the domain's problems
/// that do not need the rule plan and verify, one that needs it has no plan (PLATINUm loads
/// such domains too).
#[test]
fn a_contradictory_rule_is_a_warning_and_only_its_uses_fail() {
    let d = write(
        "cli_check_contradiction",
        "d.ddl",
        "DOMAIN D { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable T (Idle(), Shoot(), Dump()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); Dump(); }
    VALUE Shoot() [5, 5] MEETS { Idle(); }  VALUE Dump() [10, 10] MEETS { Idle(); } }
  COMPONENT Cam {FLEXIBLE c(primitive)} : T;
  COMPONENT Ant {FLEXIBLE a(primitive)} : T;
  SYNCHRONIZE Cam.c {
    VALUE Shoot() {
      cd0 <!> Ant.a.Dump();
      BEFORE [0, 5] cd0;
      AFTER [10, 20] cd0;
    }
  } }
",
    );
    let unused = write(
        "cli_check_contradiction",
        "unused.pdl",
        "PROBLEM P (DOMAIN D) { c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];
  a0 <fact> Ant.a.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g0 <goal> Ant.a.Dump() AT [0, 100] [0, 100] [10, 10]; }
",
    );
    let needed = write(
        "cli_check_contradiction",
        "needed.pdl",
        "PROBLEM P (DOMAIN D) { c0 <fact> Cam.c.Idle() AT [0, 0] [1, +INF] [1, +INF];
  a0 <fact> Ant.a.Idle() AT [0, 0] [1, +INF] [1, +INF];
  g0 <goal> Cam.c.Shoot() AT [0, 100] [0, 100] [5, 5]; }
",
    );
    let o = keen(&["check", "--domain", &d, "--problem", &unused]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(
        out.contains(
            "warning[W0408]: the relations of this rule for `Shoot` contradict each other"
        ),
        "{out}"
    );
    assert!(out.contains("d.ddl:8:"), "{out}");
    assert_eq!(out.matches("in the contradiction").count(), 2, "{out}");
    let o = keen(&[
        "plan",
        "--domain",
        &d,
        "--problem",
        &unused,
        "--only",
        "verify",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    let o = keen(&[
        "plan",
        "--domain",
        &d,
        "--problem",
        &needed,
        "--only",
        "verify",
    ]);
    assert_eq!(o.status.code(), Some(1), "no plan: {}", stdout(&o));
}

const RESOURCES: &str = "DOMAIN R { TEMPORAL_MODULE t = [0, 100], 100;
  COMP_TYPE RenewableResource PowerT (10)
  COMP_TYPE ConsumableResource BatteryT (5, 35)
  COMP_TYPE ConsumableResource TankT (0, 30, 12)
  COMP_TYPE SingletonStateVariable RoverT (Idle(), Work()) {
    VALUE Idle() [1, +INF] MEETS { Work(); }  VALUE Work() [2, 5] MEETS { Idle(); } }
  COMPONENT Power {FLEXIBLE p(primitive)} : PowerT;
  COMPONENT Battery {ESTA_LIGHT_MAX_CONSUMPTION level(trex_external)} : BatteryT;
  COMPONENT Tank {FLEXIBLE fuel(primitive)} : TankT;
  COMPONENT Rover {FLEXIBLE r(functional)} : RoverT;
  SYNCHRONIZE Rover.r { VALUE Work() {
    cd0 Power.p.REQUIREMENT(?w = 4); cd1 Battery.level.CONSUMPTION(?e);
    EQUALS cd0; DURING [0, +INF] [0, +INF] cd1; ?e = 3; } }
  SYNCHRONIZE Battery.level { VALUE PRODUCTION(?q) {
    cd0 Rover.r.Idle(); DURING [0, +INF] [0, +INF] cd0; ?q <= 30; } } }
";

/// Resources are listed with their levels (PLATINUm's defaults resolved), not as unsupported;
/// a tag on a resource timeline is reported and ignored (no delegated row).
#[test]
fn resources_are_listed_with_their_levels() {
    let d = write("cli_check_resources", "r.ddl", RESOURCES);
    let o = keen(&["check", "--domain", &d]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(!out.contains("not supported"), "{out}");
    assert!(!out.contains("W0414"), "{out}");
    assert!(out.contains("warning[W0210]"), "{out}");
    assert!(!out.contains("delegated"), "{out}");
    let lines: Vec<String> = out
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect();
    for row in [
        "Power.p renewable capacity 10: requirements hold at most 10 units at once (",
        "Battery.level consumable levels [5, 35], initially 35 (the maximum: no initial level given) (",
        "Tank.fuel consumable levels [0, 30], initially 12 (",
    ] {
        assert!(
            lines.iter().any(|l| l.starts_with(row)),
            "missing {row:?} in\n{out}"
        );
    }
    let o = keen(&["check", "--domain", &d, "--format", "json"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = j["domain"]["resources"].as_array().unwrap();
    assert_eq!(rows.len(), 3, "{rows:?}");
    let levels = |r: &serde_json::Value| (r["min"].clone(), r["max"].clone(), r["initial"].clone());
    assert_eq!(levels(&rows[0]), (0.into(), 10.into(), 10.into()));
    assert_eq!(rows[1]["timeline"], "Battery.level");
    assert_eq!(rows[1]["kind"], "consumable");
    assert_eq!(rows[1]["initial_given"], false);
    assert_eq!(levels(&rows[1]), (5.into(), 35.into(), 35.into()));
    assert_eq!(levels(&rows[2]), (0.into(), 30.into(), 12.into()));
    assert_eq!(rows[2]["initial_given"], true);
    assert!(
        rows[2]["at"].as_str().unwrap().ends_with("r.ddl:4:32"),
        "{rows:?}"
    );
    assert_eq!(j["domain"]["external_timelines"], serde_json::json!([]));
}

/// `ddl3__test`, the corpus's resource example, is valid with both resources listed.
#[test]
fn the_corpus_resource_example_is_listed() {
    let Some(dir) = corpus("ddl3") else { return };
    let (d, p) = (dir.join("ddl3__test.ddl"), dir.join("ddl3__test.pdl"));
    let o = keen(&[
        "check",
        "--domain",
        d.to_str().unwrap(),
        "--problem",
        p.to_str().unwrap(),
    ]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("Energy.profile"), "{out}");
    assert!(out.contains("levels [5, 35], initially 35"), "{out}");
}
