//! What the binary is and how it writes: the release build carries no debug info (the
//! `profiling` profile does), and diagnostics are coloured on a terminal only, as
//! `--color auto|always|never` and `NO_COLOR` say.

mod support;

/// The names of an ELF64 little-endian file's sections; `None` for another format (the test
/// then has nothing to say).
fn elf_section_names(bytes: &[u8]) -> Option<Vec<String>> {
    if bytes.get(..6)? != b"\x7fELF\x02\x01" {
        return None;
    }
    let u16_at = |o: usize| Some(u16::from_le_bytes(bytes.get(o..o + 2)?.try_into().ok()?));
    let u32_at = |o: usize| Some(u32::from_le_bytes(bytes.get(o..o + 4)?.try_into().ok()?));
    let u64_at = |o: usize| {
        let v = u64::from_le_bytes(bytes.get(o..o + 8)?.try_into().ok()?);
        usize::try_from(v).ok()
    };
    let (shoff, shentsize) = (u64_at(0x28)?, usize::from(u16_at(0x3a)?));
    let (shnum, shstrndx) = (usize::from(u16_at(0x3c)?), usize::from(u16_at(0x3e)?));
    let header = |i: usize| shoff + i * shentsize;
    let strtab = u64_at(header(shstrndx) + 0x18)?;
    (0..shnum)
        .map(|i| {
            let name = strtab + usize::try_from(u32_at(header(i))?).ok()?;
            let end = name + bytes.get(name..)?.iter().position(|&b| b == 0)?;
            Some(String::from_utf8_lossy(&bytes[name..end]).into_owned())
        })
        .collect()
}

#[test]
fn the_release_binary_carries_no_debug_info() {
    let exe = std::path::Path::new(env!("CARGO_BIN_EXE_keen"));
    // Only the release profile is lean; `--profile profiling` keeps debug info on purpose,
    // and the dev profile has it by default.
    if exe.parent().and_then(|d| d.file_name()) != Some(std::ffi::OsStr::new("release")) {
        eprintln!("{} is not a release build: skipped", exe.display());
        return;
    }
    let bytes = std::fs::read(exe).expect("read the keen binary");
    let Some(sections) = elf_section_names(&bytes) else {
        eprintln!("{} is not ELF64: skipped", exe.display());
        return;
    };
    assert!(
        sections.iter().any(|s| s == ".text"),
        "the section table was read: {sections:?}"
    );
    let debug: Vec<&String> = sections
        .iter()
        .filter(|s| s.starts_with(".debug"))
        .collect();
    assert!(
        debug.is_empty(),
        "the release binary ({} bytes) has debug sections {debug:?}: debug info belongs to \
         the `profiling` profile",
        bytes.len()
    );
}

/// A domain with one error (an unknown successor, E0209), written once per test.
fn bad_domain(test: &str) -> std::path::PathBuf {
    let (d, _) = support::rover_files("p1-w1-f0");
    let text = std::fs::read_to_string(d).expect("the bundled rover domain");
    let bad = text.replacen("GoingTo(?x1, ?y1);", "Goingto(?x1, ?y1);", 1);
    assert_ne!(
        bad, text,
        "the rover domain has the successor this test misspells"
    );
    let path = support::scratch("cli_output", &format!("{test}.ddl"));
    std::fs::write(&path, bad).unwrap();
    path
}

/// `keen` with `args`, with `NO_COLOR` and `TERM` as given (unset when `None`): exit code and
/// stdout + stderr.
fn keen_env(args: &[&str], no_color: Option<&str>) -> (i32, String) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_keen"));
    cmd.args(args)
        .current_dir(support::root())
        .env_remove("TERM");
    match no_color {
        Some(v) => cmd.env("NO_COLOR", v),
        None => cmd.env_remove("NO_COLOR"),
    };
    let out = cmd.output().expect("run keen");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
    )
}

const RED_ERROR: &str = "\x1b[1;31merror[E0209]\x1b[0m";

#[test]
fn color_always_paints_the_diagnostics_even_into_a_pipe() {
    let d = bad_domain("always");
    let d = d.to_str().unwrap();
    let (code, out) = keen_env(&["check", "--domain", d, "--color", "always"], None);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains(RED_ERROR), "{out:?}");
    // The explicit flag overrides the environment (no-color.org).
    let (_, out) = keen_env(&["check", "--domain", d, "--color", "always"], Some("1"));
    assert!(out.contains(RED_ERROR), "{out:?}");
    // A global flag: before the subcommand too.
    let (_, out) = keen_env(&["--color", "always", "check", "--domain", d], None);
    assert!(out.contains(RED_ERROR), "{out:?}");
}

#[test]
fn no_colour_into_a_pipe_or_with_never() {
    let d = bad_domain("never");
    let d = d.to_str().unwrap();
    for args in [
        vec!["check", "--domain", d],
        vec!["check", "--domain", d, "--color", "never"],
        vec!["check", "--domain", d, "--color", "auto"],
    ] {
        let (code, out) = keen_env(&args, None);
        assert_eq!(code, 2, "{out}");
        assert!(out.contains("error[E0209]"), "{out}");
        assert!(!out.contains('\x1b'), "keen {args:?}: {out:?}");
    }
}

#[test]
fn json_is_never_painted() {
    let d = bad_domain("json");
    let d = d.to_str().unwrap();
    let out = support::keen(&[
        "check", "--domain", d, "--format", "json", "--color", "always",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(!stdout.contains('\x1b'), "{stdout:?}");
    let j: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(j["diagnostics"][0]["code"], "E0209");
}

/// Runs `keen args` on a terminal (a pseudo-terminal made by util-linux's `script`), with
/// `NO_COLOR` as given; `None` when `script` is not installed.
fn keen_on_a_terminal(args: &[&str], no_color: Option<&str>) -> Option<String> {
    let keen = env!("CARGO_BIN_EXE_keen");
    let line = std::iter::once(keen)
        .chain(args.iter().copied())
        .map(|a| format!("'{}'", a.replace('\'', r"'\''")))
        .collect::<Vec<_>>()
        .join(" ");
    let mut cmd = std::process::Command::new("script");
    cmd.args(["-q", "-e", "-c", &line, "/dev/null"])
        .env("TERM", "xterm")
        .stdin(std::process::Stdio::null());
    match no_color {
        Some(v) => cmd.env("NO_COLOR", v),
        None => cmd.env_remove("NO_COLOR"),
    };
    match cmd.output() {
        Ok(out) => Some(String::from_utf8_lossy(&out.stdout).into_owned()),
        Err(e) => {
            eprintln!("no `script` to make a terminal ({e}): skipped");
            None
        }
    }
}

#[test]
fn auto_colours_a_terminal_unless_no_color_is_set() {
    let d = bad_domain("terminal");
    let d = d.to_str().unwrap();
    let Some(out) = keen_on_a_terminal(&["check", "--domain", d], None) else {
        return;
    };
    assert!(out.contains("error[E0209]"), "{out:?}");
    assert!(out.contains(RED_ERROR), "{out:?}");
    let out = keen_on_a_terminal(&["check", "--domain", d], Some("1")).unwrap();
    assert!(out.contains("error[E0209]"), "{out:?}");
    assert!(!out.contains('\x1b'), "{out:?}");
    let out = keen_on_a_terminal(&["check", "--domain", d, "--color", "never"], None).unwrap();
    assert!(!out.contains('\x1b'), "{out:?}");
}

#[test]
fn every_subcommand_takes_color() {
    let (code, help, _) = support::keen_text(&["help"]);
    assert_eq!(code, 0);
    let subcommands: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|&s| s != "help")
        .collect();
    assert!(subcommands.len() >= 10, "{subcommands:?}");
    for sub in subcommands {
        let (code, out, err) = support::keen_text(&[sub, "--color", "never", "--help"]);
        assert_eq!(code, 0, "keen {sub} --color never: {err}");
        assert!(out.contains("--color <COLOR>"), "keen {sub} --help: {out}");
    }
}

#[test]
fn usage_errors_and_help_follow_the_flag_too() {
    // clap writes these before keen's own code runs: the flag is read ahead of parsing.
    let (code, out) = keen_env(&["plan", "--bogus", "--color", "always"], None);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains('\x1b'), "{out:?}");
    let (_, out) = keen_env(&["plan", "--bogus", "--color", "never"], None);
    assert!(!out.contains('\x1b'), "{out:?}");
    let Some(out) = keen_on_a_terminal(&["--color", "never", "plan", "--bogus"], None) else {
        return;
    };
    assert!(out.contains("unexpected argument"), "{out:?}");
    assert!(!out.contains('\x1b'), "{out:?}");
    let out = keen_on_a_terminal(&["plan", "--bogus"], None).unwrap();
    assert!(out.contains('\x1b'), "auto on a terminal: {out:?}");
}
