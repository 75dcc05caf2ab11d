//! Golden tests of syntax diagnostics: every file in `tests/data/syntax/` is malformed in the
//! way its first-line comment says; the rendered diagnostics are snapshot-tested (one snapshot
//! per file, under `tests/snapshots/`).
//!
//! To regenerate after an intended change of messages:
//! `INSTA_UPDATE=always cargo test -p domain-lang --test syntax_errors`
//! (or `cargo insta test -p domain-lang --review`), then review the diff of the `.snap` files.

use domain_lang::diagnostic::{render_json, render_text, SourceFile};
use domain_lang::parser::parse;
use std::path::PathBuf;

fn data_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/syntax");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/data/syntax exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("ddl" | "pdl")))
        .collect();
    files.sort();
    files
}

#[test]
fn malformed_inputs_are_diagnosed() {
    let files = data_files();
    assert!(files.len() >= 25, "only {} malformed inputs", files.len());
    let mut settings = insta::Settings::clone_current();
    settings.set_prepend_module_to_snapshot(false);
    settings.set_snapshot_path("snapshots");
    settings.bind(|| {
        for path in &files {
            let text = std::fs::read_to_string(path).expect("read test input");
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let first = text.lines().next().unwrap_or("").to_string();
            assert!(
                first.starts_with("// ") && first.len() > 10,
                "{name}: the first line must be a comment saying what is wrong"
            );
            let p = parse(&text);
            assert!(p.has_errors(), "{name}: no error reported");
            let file = SourceFile::new(name.clone(), text.clone());
            let rendered = render_text(&p.diagnostics, &file);
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let ext = path.extension().unwrap().to_string_lossy().into_owned();
            insta::assert_snapshot!(format!("syntax_{stem}_{ext}"), rendered, &first);
        }
    });
}

#[test]
fn json_rendering_of_several_errors() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/syntax/multiple_errors.ddl");
    let text = std::fs::read_to_string(path).unwrap();
    let p = parse(&text);
    let file = SourceFile::new("multiple_errors.ddl", text.clone());
    let json = serde_json::to_string_pretty(&render_json(&p.diagnostics, &file)).unwrap();
    let mut settings = insta::Settings::clone_current();
    settings.set_prepend_module_to_snapshot(false);
    settings.set_snapshot_path("snapshots");
    settings.bind(|| insta::assert_snapshot!("syntax_multiple_errors_json", json));
}
