//! A closed stdout (`keen plan … | head -1`): every subcommand exits quietly with exit 0, as
//! ripgrep does, instead of panicking in `print!` (exit 101).

mod support;

use std::process::{Command, Stdio};

use support::{root, rover_files};

/// Runs keen with a stdout whose reader is closed before keen starts: its first write fails
/// with `BrokenPipe` (Rust ignores SIGPIPE), deterministically, however little it prints.
fn keen_closed_stdout(args: &[&str], stdin: &[u8]) -> (Option<i32>, String) {
    use std::io::Write;
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let mut child = Command::new(env!("CARGO_BIN_EXE_keen"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(writer)
        .stderr(Stdio::piped())
        .spawn()
        .expect("run keen");
    // The executive may end before reading all of it: a failed write here is fine.
    let _ = child.stdin.take().unwrap().write_all(stdin);
    let out = child.wait_with_output().expect("wait keen");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    support::scratch("cli_pipe", name)
}

#[test]
fn every_subcommand_exits_quietly_when_stdout_is_closed() {
    let (d, p) = rover_files("p1-w1-f0");
    let (d, p) = (d.display().to_string(), p.display().to_string());
    let plan = tmp("p1.json");
    let controller = tmp("c1.json");
    // The files the other commands read, written with a normal stdout.
    support::plan_file(&d, &p, &plan);
    let made = support::keen(&[
        "synthesize",
        "--domain",
        &d,
        "--problem",
        &p,
        "--plan",
        plan.to_str().unwrap(),
        "--out",
        controller.to_str().unwrap(),
    ]);
    assert!(made.status.success(), "{made:?}");
    let model = tmp("model");
    let stnu = tmp("net.stnu");
    std::fs::write(
        &stnu,
        "ctg drive arrive [5, 20]\nreq arrive picture [0, 2]\n",
    )
    .unwrap();
    let stnu = stnu.to_str().unwrap();
    let controller2 = tmp("c2.json");
    let controller2 = controller2.to_str().unwrap();
    let plan = plan.to_str().unwrap();
    let controller = controller.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &[u8])> = vec![
        (
            vec![
                "plan",
                "--domain",
                &d,
                "--problem",
                &p,
                "--only",
                "plan",
                "--format",
                "json",
            ],
            b"",
        ),
        (
            vec!["plan", "--domain", &d, "--problem", &p, "--only", "plan"],
            b"",
        ),
        (
            vec!["verify", "--domain", &d, "--problem", &p, "--plan", plan],
            b"",
        ),
        (vec!["check", "--domain", &d, "--problem", &p], b""),
        (vec!["check", "--domain", &d, "--format", "json"], b""),
        (
            vec![
                "gen",
                "rover",
                "--pictures",
                "1",
                "--windows",
                "1",
                "--flex",
                "0",
            ],
            b"",
        ),
        (
            vec![
                "solve",
                "tga/tests/data/fischer_n4_k2.xta",
                "-q",
                "E<> P(1).cs",
            ],
            b"",
        ),
        (
            vec!["simulate", "--controller", controller, "--runs", "2"],
            b"",
        ),
        (
            vec!["execute", "--controller", controller],
            b"{\"now\": 1}\n",
        ),
        (
            vec![
                "export",
                "--domain",
                &d,
                "--problem",
                &p,
                "--plan",
                plan,
                "--out",
                model.to_str().unwrap(),
            ],
            b"",
        ),
        (vec!["dc", stnu, "--explain"], b""),
        (
            vec![
                "synthesize",
                "--domain",
                &d,
                "--problem",
                &p,
                "--plan",
                plan,
                "--out",
                controller2,
            ],
            b"",
        ),
        (vec!["--help"], b""),
    ];
    for (args, stdin) in cases {
        let (code, stderr) = keen_closed_stdout(&args, stdin);
        assert_eq!(code, Some(0), "keen {args:?} with stdout closed: {stderr}");
        assert_eq!(stderr, "", "keen {args:?} with stdout closed: quiet");
    }
}

#[test]
fn a_broken_stdout_other_than_a_closed_pipe_is_an_error() {
    // /dev/full: every write fails with ENOSPC; results are lost, so it is exit 2.
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("no /dev/full here: skipped");
        return;
    };
    let out = Command::new(env!("CARGO_BIN_EXE_keen"))
        .args([
            "gen",
            "rover",
            "--pictures",
            "1",
            "--windows",
            "1",
            "--flex",
            "0",
        ])
        .stdout(full)
        .output()
        .expect("run keen");
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot write to standard output"),
        "{stderr}"
    );
}
