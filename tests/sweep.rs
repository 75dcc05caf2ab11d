//! `keen sweep` end to end on a small grid: every output file, its structure, determinism for
//! a seed, and timeouts recorded as rows.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use keen::rover::Variant;
use keen::sweep::{
    sweep, Grid, Status, SweepOptions, CSV_HEADER, FIGURES, OUTPUT_FILES, VARIANT_COLUMNS,
};
use planner::temporal::Semantics;

/// The small grid of the tests; game solves stop at a state limit (deterministic) long before
/// their time limit.
fn small() -> SweepOptions {
    SweepOptions {
        grid: Grid {
            pictures: vec![1],
            windows: vec![1, 2],
            flex: vec![0, 10],
        },
        runs: 3,
        seed: 7,
        jobs: 2,
        timeout: Duration::from_secs(60),
        max_nodes: 100_000,
        max_states: 2_000,
        game_timeout: Duration::from_secs(60),
        progress: false,
        semantics: Semantics::Standard,
        variants: vec![Variant::Plain],
    }
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("keen-sweep-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Parses a whole XML document; the name of its root element.
fn xml_root(text: &str) -> String {
    let mut r = quick_xml::Reader::from_str(text);
    let mut root = None;
    loop {
        match r.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e)) if root.is_none() => {
                root = Some(String::from_utf8_lossy(e.name().as_ref()).into_owned())
            }
            Ok(_) => {}
            Err(e) => panic!("not XML at byte {}: {e}", r.buffer_position()),
        }
    }
    root.expect("a root element")
}

#[test]
fn small_sweep_writes_every_file() {
    let result = sweep(&small()).expect("sweep runs");
    let dir = out_dir("files");
    let files = result.write(&dir).expect("files written");
    assert_eq!(files.len(), OUTPUT_FILES.len());
    for f in OUTPUT_FILES {
        assert!(dir.join(f).is_file(), "{f} missing");
    }

    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], CSV_HEADER.join(","));
    assert_eq!(lines.len(), 1 + 4, "{csv}");
    let names: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(names, ["p1-w1-f0", "p1-w1-f10", "p1-w2-f0", "p1-w2-f10"]);
    for l in &lines[1..] {
        // Only the detail column may hold a quoted comma; none does here.
        assert_eq!(l.split(',').count(), CSV_HEADER.len(), "{l}");
    }
    // One-picture instances always have a DC plan: each gets a controller, simulated runs
    // and no violation, whatever the game decides within its limits.
    for r in &result.rows {
        assert_eq!(r.status, Status::Controller, "{}: {}", r.name, r.detail);
        assert!(r.plan_tokens.is_some_and(|t| t > 0));
        assert!(r.model.is_some_and(|m| m.bytes > 0 && m.locations > 0));
        assert_eq!(r.native_dc, Some(true));
        assert_eq!(r.violations, Some(0));
        let e = r.execution.expect("simulated");
        assert!(e.mean > 0.0 && e.mean <= f64::from(r.horizon) && e.sd >= 0.0);
    }
    for d in &result.details {
        assert!(d.plan.is_some());
        assert_eq!(d.traces.len(), 3);
    }

    let md = std::fs::read_to_string(dir.join("results.md")).unwrap();
    for (_, title) in FIGURES {
        assert!(md.contains(&format!("## {title}")), "{title} missing");
    }
    // A plain sweep's report is the paper's: no trace of the variants.
    assert!(
        !md.contains("resources") && !md.contains("Recharging"),
        "{md}"
    );
    // Five figures, Figure 8 with two tables: six tables, plus the slowest-instances table.
    let tables = md.matches("| pictures (horizon) |").count();
    assert_eq!(tables, 6, "{md}");
    assert!(md.contains("| 1 (H 150) |"));

    for (stem, _) in FIGURES {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert_eq!(xml_root(&svg), "svg", "{stem}");
    }

    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(!html.contains("<script") && !html.contains("<link"));
    // Five figure charts, then per instance a Gantt view and a trace view.
    assert_eq!(html.matches("<svg").count(), 5 + 4 * 2);
    for n in names {
        assert!(html.contains(&format!("<details id=\"{n}\">")));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn same_seed_same_rows_apart_from_timings() {
    let mut o = small();
    o.grid.windows = vec![1];
    let a = sweep(&o).unwrap();
    o.jobs = 1;
    let b = sweep(&o).unwrap();
    let strip = |r: &keen::sweep::SweepResult| {
        r.rows
            .iter()
            .map(|r| r.without_timings())
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&a), strip(&b));
    assert_eq!(a.details.len(), b.details.len());
    for (x, y) in a.details.iter().zip(&b.details) {
        assert_eq!(x.traces, y.traces);
    }
    // Another seed changes the random runs of a flexible instance.
    o.seed = 8;
    let c = sweep(&o).unwrap();
    assert_ne!(a.details[1].traces, c.details[1].traces);
}

#[test]
fn timed_out_instances_are_recorded_and_the_sweep_goes_on() {
    // Five pictures cannot be planned, solved, synthesized and simulated in 1 ms.
    let o = SweepOptions {
        grid: Grid {
            pictures: vec![5],
            windows: vec![3, 4],
            flex: vec![10],
        },
        timeout: Duration::from_millis(1),
        max_states: 50_000,
        game_timeout: Duration::from_secs(2),
        ..small()
    };
    let result = sweep(&o).unwrap();
    assert_eq!(result.rows.len(), 2);
    for r in &result.rows {
        assert_eq!(r.status, Status::Limit, "{}", r.name);
        // The watchdog, or the planner's own time limit (half the budget) first; the
        // watchdog alone is tested with a sleeping runner in src/sweep/run.rs.
        assert!(
            r.detail.contains("sweep timeout") || r.detail == "planning: time limit",
            "{}",
            r.detail
        );
        // The time is recorded; how long the limit took to bite is the machine's business
        // (the planner's own limit may stop it before the sweep's 1 ms).
        assert!(r.total_s.is_finite() && r.total_s > 0.0, "{}", r.total_s);
    }
    // The timed-out rows still make every file.
    let dir = out_dir("timeout");
    result.write(&dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.contains(",limit,")).count(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn keen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_keen"))
}

#[test]
fn cli_writes_the_files_and_rejects_bad_options() {
    let dir = out_dir("cli");
    let out = keen()
        .args([
            "sweep",
            "--pictures",
            "1",
            "--windows",
            "1",
            "--flex",
            "10",
            "--runs",
            "2",
            "--jobs",
            "1",
            "--max-states",
            "1000",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("1 instances"), "{stdout}");
    assert!(Path::new(&dir).join("report.html").is_file());
    // Not a terminal: no progress bar drawn on stderr.
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();

    for bad in [
        vec!["--pictures", "0"],
        vec!["--windows", "2..1"],
        vec!["--flex", "x"],
        vec!["--timeout", "-1"],
        vec!["--jobs", "0"],
        vec!["--runs", "0"],
    ] {
        let out = keen()
            .arg("sweep")
            .args(&bad)
            .args(["--out", "/nonexistent/never-written"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
    }
}

#[test]
fn the_sweep_runs_every_instance_in_its_semantics_and_says_so() {
    let grid = Grid {
        pictures: vec![1],
        windows: vec![1],
        flex: vec![0, 10],
    };
    let run = |semantics| {
        sweep(&SweepOptions {
            grid: grid.clone(),
            semantics,
            ..small()
        })
        .unwrap()
    };
    let (standard, instantaneous) = (
        run(Semantics::Standard),
        run(Semantics::InstantaneousReaction),
    );
    let dir = out_dir("instantaneous");
    instantaneous.write(&dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let column = CSV_HEADER.iter().position(|h| *h == "semantics").unwrap();
    for l in csv.lines().skip(1) {
        assert_eq!(l.split(',').nth(column), Some("instantaneous"), "{l}");
    }
    for f in ["results.md", "report.html"] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(text.contains("instantaneous semantics"), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    for (s, i) in standard.rows.iter().zip(&instantaneous.rows) {
        assert_eq!(
            (s.semantics, i.semantics),
            (Semantics::Standard, Semantics::InstantaneousReaction)
        );
        assert_eq!(
            (s.status, i.status),
            (Status::Controller, Status::Controller),
            "{}",
            s.name
        );
        assert_eq!(
            (s.violations, i.violations),
            (Some(0), Some(0)),
            "{}",
            s.name
        );
    }
    // With flexibility the game is another one: no ε-reaction ticks, fewer states.
    let (s, i) = (&standard.rows[1], &instantaneous.rows[1]);
    assert_eq!(s.name, "p1-w1-f10");
    assert!(
        i.game_states < s.game_states,
        "{:?} {:?}",
        i.game_states,
        s.game_states
    );
    // And the controller runs on whole plan units: every reaction is at an instant.
    for t in &instantaneous.details[1].traces {
        for tok in &t.tokens {
            for x in [tok.start, tok.end].into_iter().flatten() {
                assert_eq!(x.fract(), 0.0, "{t:?}");
            }
        }
    }
    assert!(standard.details[1]
        .traces
        .iter()
        .flat_map(|t| &t.tokens)
        .filter_map(|tok| tok.start)
        .any(|x| x.fract() != 0.0));
}

/// `--variant plain,resources`: the resource rows follow the plain ones, the CSV gains the
/// variant columns, every table a line per (variant, pictures), Figure 5 the nodes and
/// recharges; the resource twin of a plain DC instance that cannot afford its recharge has
/// no DC plan.
#[test]
fn the_resource_variant_joins_the_tables() {
    let o = SweepOptions {
        grid: Grid {
            pictures: vec![1, 2],
            windows: vec![1],
            flex: vec![10, 20],
        },
        runs: 2,
        variants: vec![Variant::Plain, Variant::Resources],
        ..small()
    };
    let result = sweep(&o).unwrap();
    let got: Vec<(&str, Status, Option<usize>)> = result
        .rows
        .iter()
        .map(|r| (r.name.as_str(), r.status, r.recharges))
        .collect();
    use Status::{Controller as C, NoDcPlan as N};
    assert_eq!(
        got,
        [
            ("p1-w1-f10", C, Some(0)),
            ("p1-w1-f20", C, Some(0)),
            ("p2-w1-f10", C, Some(0)),
            ("p2-w1-f20", C, Some(0)),
            ("res-p1-w1-f10", C, Some(0)),
            ("res-p1-w1-f20", C, Some(0)),
            ("res-p2-w1-f10", C, Some(1)),
            ("res-p2-w1-f20", N, None),
        ],
        "{:#?}",
        result.rows
    );
    for r in &result.rows {
        assert!(r.plan_nodes.is_some_and(|n| n > 0), "{}", r.name);
        if r.status == C {
            assert_eq!(
                (r.native_dc, r.violations),
                (Some(true), Some(0)),
                "{}",
                r.name
            );
        }
    }
    let dir = out_dir("variants");
    result.write(&dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let mut header: Vec<&str> = CSV_HEADER[..CSV_HEADER.len() - 1].to_vec();
    header.extend(VARIANT_COLUMNS);
    header.push("detail");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], header.join(","));
    let variant = header.iter().position(|h| *h == "variant").unwrap();
    for l in &lines[1..] {
        let cells: Vec<&str> = l.split(',').collect();
        let expected = if cells[0].starts_with("res-") {
            "resources"
        } else {
            "plain"
        };
        assert_eq!(cells[variant], expected, "{l}");
    }
    let md = std::fs::read_to_string(dir.join("results.md")).unwrap();
    // Seven tables (the six of the figures and the nodes and recharges), each with a line
    // per variant and picture count.
    assert_eq!(md.matches("| pictures (horizon) |").count(), 7, "{md}");
    assert_eq!(md.matches("| 2 (H 250, resources) |").count(), 7, "{md}");
    assert_eq!(md.matches("| 2 (H 250) |").count(), 7, "{md}");
    assert!(md.contains("planner nodes / `Recharging` tokens"), "{md}");
    let svg = std::fs::read_to_string(dir.join("fig5-planning.svg")).unwrap();
    assert!(svg.contains("10 s flex, resources"), "a series per variant");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("<details id=\"res-p2-w1-f10\">"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cli_runs_the_resource_variant_and_rejects_unknown_ones() {
    let dir = out_dir("cli-variant");
    let out = keen()
        .args(["sweep", "--variant", "resources"])
        .args(["--pictures", "1", "--windows", "1", "--flex", "0"])
        .args([
            "--runs",
            "1",
            "--jobs",
            "1",
            "--max-states",
            "1000",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    assert!(
        csv.lines().nth(1).unwrap().starts_with("res-p1-w1-f0,"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 2, "{csv}");
    std::fs::remove_dir_all(&dir).unwrap();
    let out = keen()
        .args([
            "sweep",
            "--variant",
            "plain,batteries",
            "--out",
            "/nonexistent/never",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
