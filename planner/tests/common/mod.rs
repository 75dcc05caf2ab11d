//! Shared helpers for planner integration tests.
#![allow(dead_code)]

pub mod mutate;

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
pub fn observation_model(
    ddl: &str,
    pdl: &str,
) -> (domain_lang::model::Domain, domain_lang::model::Problem) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/observations");
    let read = |f: &str| {
        std::fs::read_to_string(dir.join(f))
            .unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()))
    };
    let (d, p) = domain_lang::lower::load(&read(ddl), Some(&read(pdl)))
        .unwrap_or_else(|e| panic!("{ddl} {pdl}: {e:?}"));
    (d, p.expect("the .pdl holds a problem"))
}
