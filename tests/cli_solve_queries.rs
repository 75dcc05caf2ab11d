//! `keen solve` with its query flags: `--query FILE` (a `.q` file), `--query-text 'E<> …'` (the
//! long form of `-q`), the embedded queries of a `.xml` model, and the exit code of a refused
//! feature (2, with its name and position).

use std::path::PathBuf;
use std::process::Command;

fn keen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_keen"))
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("keen-cli-solve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const MODEL: &str = "int v;
void set(int x) { v = x; }
process P() { state a, b; urgent a; init a; trans a -> b { assign set(3); }; }
system P;
";

fn run(args: &[&str]) -> (i32, String, String) {
    let out = keen().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn query_text_and_query_file_select_the_queries() {
    let model = temp("m.xta", MODEL);
    let m = model.to_str().unwrap();
    let (code, out, err) = run(&["solve", m, "--query-text", "E<> P.b && v == 3"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("E<> P.b && v == 3: satisfied"), "{out}");
    let (code, out, _) = run(&["solve", m, "-q", "E<> v == 2"]);
    assert_eq!(code, 1, "{out}");
    // `a` is urgent: the move is inevitable (without it, time could pass in `a` forever).
    let q = temp("m.q", "// leads to\nP.a --> P.b\nA<> v == 3\n");
    let (code, out, err) = run(&["solve", m, "--query", q.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("P.a --> P.b: satisfied"), "{out}");
}

#[test]
fn refused_features_exit_2_with_name_and_position() {
    let model = temp(
        "rates.xta",
        "clock x;\nprocess P() { state a { x' == 2 }; init a; } system P;\n",
    );
    let (code, out, err) = run(&["solve", model.to_str().unwrap(), "-q", "E<> P.a"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("clock rates are not supported (hybrid automata), at 2:26"),
        "{err}"
    );
}

#[test]
fn a_users_query_is_checked_when_an_embedded_one_is_unsupported() {
    let xml = temp(
        "smc.xml",
        "<nta><declaration>int v;</declaration><template><name>P</name><location id=\"a\"/><location id=\"b\"/><init ref=\"a\"/><transition><source ref=\"a\"/><target ref=\"b\"/><label kind=\"assignment\">v = 1</label></transition></template><system>system P;</system><queries><query><formula>Pr[&lt;=5](&lt;&gt; P.b)</formula></query></queries></nta>",
    );
    let x = xml.to_str().unwrap();
    let (code, out, err) = run(&["solve", x, "--query-text", "E<> v == 1"]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, _, err) = run(&["solve", x]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("probability queries (Pr) are not supported"),
        "{err}"
    );
}
