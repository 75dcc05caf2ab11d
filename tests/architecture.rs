//! The invariants of ARCHITECTURE.md that the source text can show, checked on every test run:
//! which crate may depend on which, which modules may import which, that `tga` names nothing of
//! planning, and that every declared dependency is used.
//!
//! The checks read the manifests and the sources as text. They are deliberately simple (a
//! dependency is used when its crate name appears as a path root in a source file), so a
//! failure points at the line to look at.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, sorted (none when `dir` does not exist).
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The source with `//` comments removed (string literals are kept: a path in a string is
/// not an import, but no check below looks for quotes).
fn code_of(path: &Path) -> String {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The dependency names of one `[section]` of a manifest (`name = …` and `name.workspace = …`).
fn manifest_section(manifest: &Path, section: &str) -> Vec<String> {
    let text = fs::read_to_string(manifest).unwrap();
    let mut inside = false;
    let mut names = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            inside = line == format!("[{section}]");
            continue;
        }
        if !inside || line.is_empty() || line.starts_with('#') {
            continue;
        }
        let key = line.split(['=', '.']).next().unwrap().trim();
        names.push(key.to_string());
    }
    names
}

/// Whether `krate` (a Cargo name) appears as a path root in `code`: `krate::`, `use krate`,
/// `extern crate krate`.
fn mentions_crate(code: &str, krate: &str) -> bool {
    let ident = krate.replace('-', "_");
    let bytes = code.as_bytes();
    code.match_indices(&ident).any(|(i, _)| {
        let before = i.checked_sub(1).map(|j| bytes[j]);
        let after = &code[i + ident.len()..];
        let starts_word =
            before.is_none_or(|b| !(b.is_ascii_alphanumeric() || b == b'_' || b == b':'));
        starts_word
            && (after.starts_with("::")
                || after.starts_with(';')
                || after.starts_with(" as ")
                || code[..i].ends_with("use ")
                || code[..i].ends_with("extern crate "))
    })
}

/// Words of an identifier: split at `_` and at lower→upper case changes, lower-cased.
fn identifier_words(code: &str) -> BTreeSet<String> {
    let mut words = BTreeSet::new();
    for ident in code.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
        let mut word = String::new();
        let mut prev_lower = false;
        for c in ident.chars() {
            if (c == '_' || (c.is_uppercase() && prev_lower)) && !word.is_empty() {
                words.insert(std::mem::take(&mut word));
            }
            if c != '_' {
                word.extend(c.to_lowercase());
            }
            prev_lower = c.is_lowercase() || c.is_ascii_digit();
        }
        if !word.is_empty() {
            words.insert(word);
        }
    }
    words
}

const WORKSPACE_CRATES: [&str; 4] = ["domain-lang", "planner", "tga", "keen"];

#[test]
fn crate_dependencies_point_one_way() {
    // domain-lang ← planner ← keen → tga
    let allowed: [(&str, &[&str]); 3] = [
        ("domain-lang", &[]),
        ("planner", &["domain-lang"]),
        ("tga", &[]),
    ];
    for (krate, may_use) in allowed {
        let manifest = root().join(krate).join("Cargo.toml");
        for section in ["dependencies", "dev-dependencies"] {
            for dep in manifest_section(&manifest, section) {
                assert!(
                    !WORKSPACE_CRATES.contains(&dep.as_str()) || may_use.contains(&dep.as_str()),
                    "{krate} must not depend on {dep} ({section} of {})",
                    manifest.display()
                );
            }
        }
        for file in rust_files(&root().join(krate)) {
            let code = code_of(&file);
            for other in WORKSPACE_CRATES {
                if other != krate && !may_use.contains(&other) {
                    assert!(
                        !mentions_crate(&code, other),
                        "{} names the crate {other}, which {krate} must not use",
                        file.display()
                    );
                }
            }
        }
    }
}

#[test]
fn tga_knows_nothing_of_planning() {
    let planning = [
        "plan",
        "plans",
        "timeline",
        "timelines",
        "domain",
        "domains",
    ];
    for file in rust_files(&root().join("tga/src")) {
        let words = identifier_words(&code_of(&file));
        for w in planning {
            assert!(
                !words.contains(w),
                "{} has an identifier naming `{w}`: tga is a timed-automata library and knows \
                 nothing of planning",
                file.display()
            );
        }
    }
}

#[test]
fn the_validator_never_calls_the_search() {
    let planner = root().join("planner/src");
    let mut files = vec![planner.join("validate.rs")];
    files.extend(rust_files(&planner.join("validate")));
    for file in files.iter().filter(|f| f.exists()) {
        let code = code_of(file);
        assert!(
            !code.contains("search::") && !code.contains("mod search"),
            "{} refers to planner::search: the validator must stay independent of the search",
            file.display()
        );
    }
}

#[test]
fn the_temporal_module_depends_on_nothing_else_in_planner() {
    for file in rust_files(&root().join("planner/src/temporal")) {
        let code = code_of(&file);
        for (i, _) in code.match_indices("crate::") {
            let rest = &code[i + "crate::".len()..];
            assert!(
                rest.starts_with("temporal"),
                "{} uses `crate::{}`: planner::temporal depends on nothing else in planner",
                file.display(),
                rest.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .next()
                    .unwrap()
            );
        }
        assert!(
            !code.contains("super::super::"),
            "{} reaches outside planner::temporal through super::super",
            file.display()
        );
    }
}

/// Every dependency a manifest declares is named by the sources that can use it, and every
/// workspace dependency is used by some member.
#[test]
fn every_declared_dependency_is_used() {
    let mut used_anywhere = BTreeSet::new();
    let mut unused = Vec::new();
    for (krate, dir) in [
        ("domain-lang", root().join("domain-lang")),
        ("planner", root().join("planner")),
        ("tga", root().join("tga")),
        ("keen", root()),
    ] {
        let manifest = dir.join("Cargo.toml");
        let own = |sub: &str| {
            rust_files(&dir.join(sub))
                .into_iter()
                .map(|f| code_of(&f))
                .collect::<Vec<_>>()
        };
        let lib = own("src");
        let mut dev = lib.clone();
        for sub in ["tests", "benches", "examples"] {
            dev.extend(own(sub));
        }
        for (section, sources) in [("dependencies", &lib), ("dev-dependencies", &dev)] {
            for dep in manifest_section(&manifest, section) {
                used_anywhere.insert(dep.clone());
                if !sources.iter().any(|code| mentions_crate(code, &dep)) {
                    unused.push(format!("{krate}: [{section}] {dep}"));
                }
            }
        }
    }
    for dep in manifest_section(&root().join("Cargo.toml"), "workspace.dependencies") {
        if !used_anywhere.contains(&dep) {
            unused.push(format!(
                "workspace: [workspace.dependencies] {dep} (no member uses it)"
            ));
        }
    }
    assert!(
        unused.is_empty(),
        "declared but never used (remove them, or use them where they are the right tool):\n{}",
        unused.join("\n")
    );
}

#[test]
fn the_checks_can_fail() {
    assert!(mentions_crate("use planner::plan::Plan;", "planner"));
    assert!(mentions_crate(
        "let x = domain_lang::parse(s);",
        "domain-lang"
    ));
    assert!(!mentions_crate("let planner_nodes = 3;", "planner"));
    assert!(identifier_words("fn PlanDb(timeline_id: u32)").contains("plan"));
    assert!(identifier_words("fn PlanDb(timeline_id: u32)").contains("timeline"));
    assert!(!identifier_words("let explanation = 1;").contains("plan"));
}
