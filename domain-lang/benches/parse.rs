//! Throughput of lexing and parsing alone (no lowering): the largest corpus file
//! (`gecko__gecko.ddl`, when the corpus is present) and a generated ~1 MB domain.
//!
//! Run: `cargo bench -p domain-lang --bench parse`

// The allocator of the `keen` binary, so that the figures are those of the tool.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use domain_lang::diagnostic::Diagnostic;
use domain_lang::{lexer, parser};
use std::hint::black_box;

#[path = "../tests/syntax_support/generate.rs"]
mod generate;
use generate::generated_domain;

fn bench(c: &mut Criterion) {
    let mut inputs = vec![("generated_1MB", generated_domain(1 << 20))];
    let gecko = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/corpus/ddl3/gecko__gecko.ddl");
    match std::fs::read_to_string(&gecko) {
        Ok(text) => inputs.push(("gecko", text)),
        Err(e) => eprintln!(
            "{}: {e}; benchmarking the generated input only",
            gecko.display()
        ),
    }
    let mut g = c.benchmark_group("parse");
    for (name, text) in &inputs {
        let p = parser::parse(text);
        assert!(
            p.diagnostics.is_empty(),
            "{name}: {:?}",
            &p.diagnostics[..1]
        );
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.bench_function(format!("lex/{name}"), |b| {
            b.iter(|| {
                let mut d: Vec<Diagnostic> = Vec::new();
                black_box(lexer::lex(black_box(text), &mut d))
            })
        });
        g.bench_function(format!("parse/{name}"), |b| {
            b.iter(|| black_box(parser::parse(black_box(text))))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
