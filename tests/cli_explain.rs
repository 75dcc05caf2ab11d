//! `keen explain CODE` prints the long explanation of a diagnostic code, as `rustc --explain`
//! does; `--list` lists every code; docs/codes.md is generated from the same table.

mod support;

use keen::domain_lang::codes::{render_markdown, CODES};
use support::{keen_text, root};

#[test]
fn explain_prints_the_meaning_an_example_and_the_fix() {
    let (code, out, err) = keen_text(&["explain", "E0209"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("error[E0209]: unknown value\n\n"), "{out}");
    assert!(out.contains("Example"), "{out}");
    assert!(out.contains("\nFix: "), "{out}");
    assert_eq!(err, "");
    // As diagnostics print it, or in lower case.
    let (code, lower, _) = keen_text(&["explain", "e0209"]);
    assert_eq!((code, lower), (0, out));
    let (code, out, _) = keen_text(&["explain", "W0405"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("warning[W0405]: "), "{out}");
}

#[test]
fn every_code_of_the_table_is_explained_by_the_binary() {
    for c in CODES {
        let (code, out, err) = keen_text(&["explain", c.code]);
        assert_eq!(code, 0, "{}: {err}", c.code);
        assert!(out.contains(c.summary), "{}: {out}", c.code);
    }
}

#[test]
fn an_unknown_code_is_an_input_error_with_the_nearest_code() {
    let (code, out, err) = keen_text(&["explain", "E209"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(out, "");
    assert!(err.contains("`E209` is not a diagnostic code"), "{err}");
    assert!(err.contains("did you mean `E0209`?"), "{err}");
    let (code, _, err) = keen_text(&["explain", "nonsense"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("keen explain --list"), "{err}");
    // No code at all is a usage error (clap's exit 2), not an empty explanation.
    let (code, _, _) = keen_text(&["explain"]);
    assert_eq!(code, 2);
}

#[test]
fn list_names_every_code_once_with_its_summary() {
    let (code, out, err) = keen_text(&["explain", "--list"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), CODES.len(), "{out}");
    for (line, c) in lines.iter().zip(CODES) {
        assert!(
            line.starts_with(&format!("{}  {}", c.code, c.summary)),
            "{line}"
        );
    }
}

#[test]
fn docs_codes_md_is_generated_from_the_table_and_current() {
    let (code, out, _) = keen_text(&["explain", "--markdown"]);
    assert_eq!(code, 0);
    assert_eq!(out, render_markdown());
    let doc = std::fs::read_to_string(root().join("docs/codes.md")).expect("docs/codes.md");
    assert!(
        doc == out,
        "docs/codes.md is stale: regenerate it with `keen explain --markdown > docs/codes.md`"
    );
}

#[test]
fn every_code_the_language_reference_cites_is_explained() {
    let doc = std::fs::read_to_string(root().join("docs/ddl3.md")).expect("docs/ddl3.md");
    let b = doc.as_bytes();
    let mut cited = 0;
    for i in 0..b.len().saturating_sub(5) {
        let boundary = i == 0 || !b[i - 1].is_ascii_alphanumeric();
        if boundary
            && (b[i] == b'E' || b[i] == b'W')
            && b[i + 1..i + 5].iter().all(u8::is_ascii_digit)
            && b.get(i + 5).is_none_or(|c| !c.is_ascii_alphanumeric())
        {
            let code = &doc[i..i + 5];
            assert!(
                CODES.iter().any(|c| c.code == code),
                "docs/ddl3.md cites {code}, which `keen explain` does not know"
            );
            cited += 1;
        }
    }
    assert!(cited > 20, "docs/ddl3.md cites codes: found {cited}");
}

/// A small domain (a machine and an external window) with holes for the cases below: `BODY1`
/// in the machine's `Idle` successors, `BODY2` in a synchronization of `Busy`.
const TEMPLATE: &str = "DOMAIN D {
\tTEMPORAL_MODULE temporal_module = [0, 100], 100;
\tPAR_TYPE NumericParameterType coordinate = [-20, 20];
\tCOMP_TYPE SingletonStateVariable MachineType (Idle(), Busy(coordinate), A(), B())
\t{
\t\tVALUE Idle() [1, +INF]
\t\tMEETS { Busy(?a); A(); BODY1 }
\t\tVALUE Busy(?x) [1, 10]
\t\tMEETS { Idle(); }
\t\tVALUES
\t}
\tCOMP_TYPE SingletonStateVariable WindowType (Visible(), NotVisible())
\t{
\t\tVALUE Visible() [10, 100]
\t\tMEETS { NotVisible(); }
\t\tVALUE NotVisible() [10, 100]
\t\tMEETS { Visible(); }
\t}
\tCOMPONENT Machine { FLEXIBLE m(primitive) } : MachineType;
\tCOMPONENT Window { FLEXIBLE channel(uncontrollable) } : WindowType;
\tSYNCHRONIZE Machine.m {
\t\tVALUE Busy(?x) { BODY2 }
\t}
}
PROBLEM P (DOMAIN D) {
\tf0 <fact> Machine.m.Idle() AT [0, 0] [1, +INF] [1, +INF];
\to1 <fact> Window.channel.Visible() AT [0, 0] [50, 50] [50, 50];
\to2 <fact> Window.channel.NotVisible() AT [50, 50] [100, 100] [50, 50];
\tBODY3
}
";

/// The explanations' readings of the checks, held against the front end: each case's input
/// raises its code (so an explanation that misreads its check, or a renumbered code, fails).
#[test]
fn the_front_end_raises_what_the_explanations_describe() {
    const AB: &str = "VALUE A() [1, 5] MEETS { B(); } VALUE B() [1, 5] MEETS { Idle(); }";
    const SEEN: &str = "cd0 <?> Window.channel.Visible(); DURING [0, +INF] [0, +INF] cd0;";
    // (code, BODY1, VALUES, BODY2, BODY3)
    let cases: &[(&str, &str, &str, &str, &str)] = &[
        ("E0209", "Goingto();", AB, SEEN, ""),
        ("E0214", "?z = 3;", AB, SEEN, ""),
        ("E0215", "Busy(?b); ?a = ?b;", AB, SEEN, ""),
        ("E0226", "1 = 2;", AB, SEEN, ""),
        ("W0204", "2 = 2;", AB, SEEN, ""),
        ("E0233", "?a >= 21;", AB, SEEN, ""),
        ("W0203", "", "VALUE A() [1, 5] MEETS { Idle(); }", SEEN, ""),
        (
            "E0203",
            "",
            "VALUE A() [20, 10] MEETS { B(); } VALUE B() [1, 5] MEETS { Idle(); }",
            SEEN,
            "",
        ),
        (
            "E0204",
            "",
            "VALUE A() [-5, 10] MEETS { B(); } VALUE B() [1, 5] MEETS { Idle(); }",
            SEEN,
            "",
        ),
        (
            "W0403",
            "",
            "VALUE A() [1, 5] MEETS { B(); } VALUE B() [1, 5]",
            SEEN,
            "",
        ),
        (
            "W0404",
            "",
            "VALUE A() [200, 300] MEETS { B(); } VALUE B() [1, 5] MEETS { Idle(); }",
            SEEN,
            "",
        ),
        (
            "W0405",
            "",
            "VALUE <u> A() [1, +INF] MEETS { B(); } VALUE B() [1, 5] MEETS { Idle(); }",
            SEEN,
            "",
        ),
        (
            "E0410",
            "",
            "VALUE A() [0, 0] MEETS { B(); } VALUE B() [0, 0] MEETS { A(); }",
            SEEN,
            "",
        ),
        (
            "W0410",
            "",
            "VALUE A() [0, 0] MEETS { B(); Idle(); } VALUE B() [0, 0] MEETS { A(); }",
            SEEN,
            "",
        ),
        (
            "E0212",
            "",
            AB,
            "cd0 <!, ?> Window.channel.Visible(); DURING [0, +INF] [0, +INF] cd0;",
            "",
        ),
        (
            "E0406",
            "",
            AB,
            "cd0 <!> Window.channel.Visible(); DURING [0, +INF] [0, +INF] cd0;",
            "",
        ),
        (
            "E0221",
            "",
            AB,
            "cd0 <?> Window.channel.Visible(); DURING [0, +INF] [0, +INF] cd1;",
            "",
        ),
        (
            "E0222",
            "",
            AB,
            "cd0 <?> Window.channel.Visible(); DURING [0, +INF] cd0;",
            "",
        ),
        (
            "E0223",
            "",
            AB,
            "cd0 <?> Window.channel.Visible() AT [0, 50] [0, 100] [1, +INF];",
            "",
        ),
        ("W0407", "", AB, "cd0 <?> Window.channel.Visible();", ""),
        (
            "W0408",
            "",
            AB,
            "cd0 <?> Window.channel.Visible(); BEFORE [0, 5] cd0; AFTER [10, 20] cd0;",
            "",
        ),
        ("E0110", "", AB, SEEN, "BEFORE [0, +INF] f0;"),
        (
            "E0228",
            "",
            AB,
            SEEN,
            "g0 Machine.m.Busy(?q) AT [0, +INF] [1, +INF] [1, +INF];",
        ),
        (
            "E0217",
            "",
            AB,
            SEEN,
            "g0 <goal> Machine.m.Busy(?q) AT [0, +INF] [1, +INF] [1, +INF]; ?q = 50;",
        ),
        (
            "E0230",
            "",
            AB,
            SEEN,
            "g0 <goal> Machine.m.Busy(?q = 0) AT [0, +INF] [1, +INF] [1, +INF]; ?q = 5;",
        ),
        (
            "E0411",
            "",
            AB,
            SEEN,
            "g0 <goal> Machine.m.Busy(?q) AT [0, +INF] [1, +INF] [30, 40];",
        ),
        (
            "E0412",
            "",
            AB,
            SEEN,
            "f1 <fact> Machine.m.Busy(?q) AT [150, 150] [1, +INF] [1, +INF];",
        ),
        (
            "W0412",
            "",
            AB,
            SEEN,
            "g0 <goal> Machine.m.Busy(?q) AT [150, +INF] [1, +INF] [1, +INF];",
        ),
        (
            "E0413",
            "",
            AB,
            SEEN,
            "o3 <fact> Window.channel.Visible() AT [40, 40] [60, 60] [20, 20];",
        ),
        (
            "E0409",
            "",
            AB,
            SEEN,
            "g1 <goal> Machine.m.Busy(?q) AT [0, 10] [1, +INF] [8, 10]; \
             g2 <goal> Machine.m.Idle() AT [0, 5] [1, +INF] [1, +INF]; g1 BEFORE [0, +INF] g2;",
        ),
    ];
    for &(code, body1, values, body2, body3) in cases {
        let text = TEMPLATE
            .replace("BODY1", body1)
            .replace("VALUES", values)
            .replace("BODY2", body2)
            .replace("BODY3", body3);
        // Two files: `keen check` on one file holding both drops the problem's validation
        // diagnostics (counted, not shown), a defect of its own.
        let split = text.find("PROBLEM").unwrap();
        let domain = support::scratch("cli_explain", &format!("{code}.ddl"));
        let problem = support::scratch("cli_explain", &format!("{code}.pdl"));
        std::fs::write(&domain, &text[..split]).unwrap();
        std::fs::write(&problem, &text[split..]).unwrap();
        let (_, out, err) = keen_text(&[
            "check",
            "--domain",
            domain.to_str().unwrap(),
            "--problem",
            problem.to_str().unwrap(),
        ]);
        let raised = format!("[{code}]:");
        assert!(
            out.contains(&raised) || err.contains(&raised),
            "{code} not raised by\n{text}\n{out}{err}"
        );
        assert!(
            CODES.iter().any(|c| c.code == code),
            "{code} is not explained"
        );
    }
}
