//! Shared helpers for planner integration tests.
#![allow(dead_code)]

pub mod mutate;

use domain_lang::model::{Domain, Problem};
use planner::plan::{ContingentLink, Plan, TimePointId};
use planner::search::{plan, Options, Outcome};
use std::path::PathBuf;

/// The workspace root (the directory holding the root `Cargo.toml` with `[workspace]`).
pub fn workspace_root() -> PathBuf {
    let mut dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    loop {
        let manifest = dir.join("Cargo.toml");
        if manifest.exists()
            && std::fs::read_to_string(&manifest).is_ok_and(|t| t.contains("[workspace]"))
        {
            return dir;
        }
        assert!(
            dir.pop(),
            "no workspace root above {}",
            env!("CARGO_MANIFEST_DIR")
        );
    }
}

/// `../shared/corpus` relative to the workspace root, or `None` (with a message) when it is
/// absent and `KEEN_ALLOW_NO_CORPUS=1`; panics when it is absent otherwise.
pub fn corpus() -> Option<PathBuf> {
    let dir = workspace_root().join("../shared/corpus");
    if dir.is_dir() {
        return Some(dir);
    }
    let msg = format!("corpus directory {} is absent", dir.display());
    if std::env::var("KEEN_ALLOW_NO_CORPUS").as_deref() == Ok("1") {
        eprintln!("{msg}; skipping because KEEN_ALLOW_NO_CORPUS=1");
        None
    } else {
        panic!("{msg}; set KEEN_ALLOW_NO_CORPUS=1 to skip corpus tests");
    }
}

/// `planner/tests/data/observations/<ddl>` with `<pdl>`, lowered (see the README there).
pub fn observation_model(ddl: &str, pdl: &str) -> (Domain, Problem) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/observations");
    let read = |f: &str| {
        std::fs::read_to_string(dir.join(f))
            .unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()))
    };
    let (d, p) = domain_lang::lower::load(&read(ddl), Some(&read(pdl)))
        .unwrap_or_else(|e| panic!("{ddl} {pdl}: {e:?}"));
    (d, p.expect("the .pdl holds a problem"))
}

/// A domain and a problem given as text, lowered.
pub fn load_text(ddl: &str, pdl: &str) -> (Domain, Problem) {
    let (d, p) = domain_lang::lower::load(ddl, Some(pdl)).expect("the model loads");
    (d, p.expect("a problem"))
}

/// The plan the search finds with `opts`, and whether it is DC; any other outcome fails the
/// test.
pub fn plan_found(d: &Domain, p: &Problem, opts: &Options) -> (Plan, bool) {
    match plan(d, p, opts) {
        Ok(Outcome::Found { plan, dc, .. }) => (*plan, dc),
        other => panic!("expected a plan, got {other:?}"),
    }
}

/// The plan the search finds with the default options.
pub fn found(d: &Domain, p: &Problem) -> Plan {
    plan_found(d, p, &Options::default()).0
}

/// The contingent link that ends at `x` (nature's link of a token's end).
pub fn link_to(plan: &Plan, x: TimePointId) -> &ContingentLink {
    plan.network
        .contingents
        .iter()
        .find(|l| l.contingent == x)
        .expect("a contingent link ends there")
}

/// [`link_to`], to tamper with.
pub fn link_to_mut(plan: &mut Plan, x: TimePointId) -> &mut ContingentLink {
    plan.network
        .contingents
        .iter_mut()
        .find(|l| l.contingent == x)
        .expect("a contingent link ends there")
}
