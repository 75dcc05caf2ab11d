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
