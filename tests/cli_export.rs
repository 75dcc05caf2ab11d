//! `keen export` validates the plan first: the game only reads the domain's timeline rules,
//! so it can be won on a plan that breaks the problem, and such a game proves nothing.

mod support;

use support::rover_files;

fn tmp(name: &str) -> std::path::PathBuf {
    support::scratch("cli_export", name)
}

#[test]
fn export_refuses_a_plan_the_validator_rejects() {
    let (d, p) = rover_files("p1-w1-f0");
    let (d, p) = (d.display().to_string(), p.display().to_string());
    let plan = tmp("p1.json");
    let plan = plan.to_str().unwrap();
    support::plan_file(&d, &p, std::path::Path::new(plan));

    let good = tmp("good");
    let out = support::keen(&[
        "export",
        "--domain",
        &d,
        "--problem",
        &p,
        "--plan",
        plan,
        "--out",
        good.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(good.join("model.xta").is_file());

    // The same plan against a problem that wants the picture elsewhere: the plan's
    // parameters break it, which the game does not read (it would be won).
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains("?x1 = 2;"));
    let moved = tmp("moved.pdl");
    std::fs::write(&moved, text.replace("?x1 = 2;", "?x1 = 3;")).unwrap();
    let moved = moved.to_str().unwrap();
    let verified = support::keen(&["verify", "--domain", &d, "--problem", moved, "--plan", plan]);
    assert_eq!(verified.status.code(), Some(1), "{verified:?}");

    let bad = tmp("bad");
    let _ = std::fs::remove_dir_all(&bad);
    let out = support::keen(&[
        "export",
        "--domain",
        &d,
        "--problem",
        moved,
        "--plan",
        plan,
        "--out",
        bad.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(
        stderr.contains("the game of an invalid plan proves nothing"),
        "{stderr}"
    );
    assert!(
        stderr.contains("x1") || stderr.contains("parameter"),
        "the violation listed: {stderr}"
    );
    assert!(out.stdout.is_empty(), "{out:?}");
    assert!(!bad.exists(), "nothing written for an invalid plan");
}

#[test]
fn export_reports_input_errors_on_stderr() {
    let (d, p) = rover_files("p1-w1-f0");
    let out = support::keen(&[
        "export",
        "--domain",
        d.to_str().unwrap(),
        "--problem",
        p.to_str().unwrap(),
        "--plan",
        "no/such/plan.json",
        "--out",
        tmp("none").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(out.stdout.is_empty(), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read no/such/plan.json"));
}
