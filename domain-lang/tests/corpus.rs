//! Conformance: every DDL.3 domain and problem of the shared corpus is accepted with zero
//! errors, except the problems PLATINUm rejects too (each `.pdl` with the `.ddl` of the same folder whose DOMAIN name it names), and
//! lowers to the model the files describe.

mod syntax_support;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use domain_lang::diagnostic::{render_text, SourceFile};
use domain_lang::lower::analyze;
use domain_lang::model::{Controllability, Domain, TokenKind};
use syntax_support::corpus_dir;

fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("readable corpus folder")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

/// The name after `DOMAIN` (for a `.ddl`) or after `(DOMAIN` (for a `.pdl`).
fn domain_name(text: &str) -> Option<String> {
    let f = domain_lang::parser::parse(text).file;
    f.domain
        .map(|d| d.name.text.to_string())
        .or_else(|| f.problem.map(|p| p.domain.text.to_string()))
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Analyze and fail with the rendered diagnostics when there is any error.
fn accept(ddl: &Path, pdl: Option<&Path>) -> (Domain, Option<domain_lang::model::Problem>) {
    let dtext = read(ddl);
    let ptext = pdl.map(read);
    let a = analyze(&dtext, ptext.as_deref());
    let dfile = SourceFile::new(ddl.display().to_string(), dtext.clone());
    let mut shown = render_text(&a.diagnostics.domain, &dfile);
    if let (Some(p), Some(t)) = (pdl, &ptext) {
        shown += &render_text(
            &a.diagnostics.problem,
            &SourceFile::new(p.display().to_string(), t.clone()),
        );
    }
    assert!(
        !a.diagnostics.has_errors(),
        "{} rejected:\n{shown}",
        ddl.display()
    );
    eprintln!(
        "{} {:?}: {} warning(s)",
        ddl.display(),
        pdl,
        a.diagnostics.warning_count()
    );
    let d = a.domain.expect("domain without errors");
    assert_eq!(
        d.invariant_violations(),
        Vec::<String>::new(),
        "{}",
        ddl.display()
    );
    if let Some(p) = &a.problem {
        assert_eq!(p.invariant_violations(&d), Vec::<String>::new(), "{pdl:?}");
    }
    (d, a.problem)
}

#[test]
fn every_corpus_domain_and_problem_is_accepted() {
    let Some(dir) = corpus_dir() else { return };
    let ddls = files(&dir, "ddl");
    let pdls = files(&dir, "pdl");
    assert!(
        ddls.len() >= 6 && pdls.len() >= 8,
        "corpus incomplete: {ddls:?} {pdls:?}"
    );
    let mut by_name: HashMap<String, PathBuf> = HashMap::new();
    for d in &ddls {
        let name = domain_name(&read(d)).unwrap_or_else(|| panic!("{}: no DOMAIN", d.display()));
        accept(d, None);
        by_name.insert(name, d.clone());
    }
    // Problems PLATINUm rejects too, with the error that says why.
    let rejected = [("gecko__gecko_2g.pdl", "E0412")];
    for p in &pdls {
        let name = domain_name(&read(p)).unwrap_or_else(|| panic!("{}: no PROBLEM", p.display()));
        let d = by_name
            .get(&name)
            .unwrap_or_else(|| panic!("{}: no .ddl declares DOMAIN {name}", p.display()));
        let file = p.file_name().and_then(|f| f.to_str()).unwrap_or("");
        if let Some((_, code)) = rejected.iter().find(|r| r.0 == file) {
            let a = analyze(&read(d), Some(&read(p)));
            assert!(
                a.diagnostics.problem.iter().any(|x| x.code == *code),
                "{file}: expected {code}"
            );
            continue;
        }
        let (_, prob) = accept(d, Some(p));
        let prob = prob.expect("problem without errors");
        assert!(!prob.tokens.is_empty(), "{}: no tokens", p.display());
    }
}

/// The lowered model says what the files say (spot checks on two corpus files).
#[test]
fn corpus_models_match_the_files() {
    let Some(dir) = corpus_dir() else { return };
    let (d, p) = accept(
        &dir.join("ddl3__test.ddl"),
        Some(&dir.join("ddl3__test.pdl")),
    );
    assert_eq!(d.name, "DDL3");
    assert_eq!(
        (d.temporal_module.origin, d.temporal_module.horizon),
        (0, 100)
    );
    let value = |n: &str| {
        d.values
            .iter()
            .find(|v| v.name == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    assert_eq!(
        value("_MoveTo").controllability,
        Controllability::Uncontrollable
    );
    assert_eq!(value("At").controllability, Controllability::Controllable);
    assert_eq!(value("_MoveTo").duration.to_string(), "[7, 32]");
    assert_eq!(value("Recharging").duration.to_string(), "[5, 5]");
    assert!(d.uses_resources());
    let window = d.timelines.iter().find(|t| t.name == "channel").unwrap();
    assert!(window.external);
    let p = p.unwrap();
    assert_eq!(
        p.tokens_of(TokenKind::Observation).count(),
        1,
        "Window.channel is external"
    );
    assert_eq!(p.tokens_of(TokenKind::Fact).count(), 1);
    let init = p.vars.iter().find(|v| v.name == "initialLocation").unwrap();
    assert!(init.binding.is_some());

    let (d, p) = accept(
        &dir.join("goac__goac.ddl"),
        Some(&dir.join("goac__goac-2g-1wind.pdl")),
    );
    assert_eq!(d.components.len(), 6);
    let p = p.unwrap();
    assert_eq!(p.tokens_of(TokenKind::Goal).count(), 2);
    assert_eq!(p.tokens_of(TokenKind::Observation).count(), 3);
    // TakingPicture on the mission timeline: one rule, two targets, five parameter equalities
    // plus the two CONTAINS and one BEFORE as five time-point constraints.
    let tp = d
        .sync_rules
        .iter()
        .find(|r| r.targets.len() == 2 && r.trigger_args.len() == 5)
        .unwrap();
    assert_eq!(tp.temporal.len(), 5);
    assert_eq!(tp.params.len(), 6);
}
