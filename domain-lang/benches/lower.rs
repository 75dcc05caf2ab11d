//! Parse + lower (+ validate) throughput: the largest corpus file (`gecko__gecko.ddl`, 28 KB)
//! and a generated domain of about 1 MB. Goal: at least 50 MB/s end to end.
//!
//! Run: `cargo bench -p domain-lang --bench lower` (criterion prints MB/s as "thrpt").

// The allocator of the `keen` binary, so that the figures are those of the tool.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use domain_lang::lower::{analyze, lower_domain};
use domain_lang::parser::parse;

#[path = "../tests/syntax_support/generate.rs"]
mod generate;
use generate::generated_valid_domain;

fn gecko() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let p = root.join("../shared/corpus/ddl3/gecko__gecko.ddl");
    std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("{}: {e} (the bench needs the shared corpus)", p.display()))
}

fn bench(c: &mut Criterion) {
    let inputs = [
        ("gecko_28KB", gecko()),
        ("generated_1MB", generated_valid_domain(420, 20)),
    ];
    for (name, text) in &inputs {
        let a = analyze(text, None);
        assert!(
            !a.diagnostics.has_errors(),
            "{name} must be valid: {:?}",
            a.diagnostics
        );
        let mut g = c.benchmark_group(*name);
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.sample_size(20);
        g.measurement_time(std::time::Duration::from_secs(4));
        g.bench_function("parse", |b| b.iter(|| parse(text)));
        g.bench_function("parse+lower", |b| {
            b.iter(|| {
                let p = parse(text);
                lower_domain(p.file.domain.as_ref().expect("a domain"))
            })
        });
        g.bench_function("parse+lower+validate", |b| b.iter(|| analyze(text, None)));
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
