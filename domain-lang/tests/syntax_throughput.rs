//! Throughput probes on generated 1 MB domains and the largest corpus file, independent of
//! criterion: lex + parse, and parse + lower (the end-to-end figure of the issue). They
//! assert nothing about time (timing assertions are flaky); they print the figure. Run by
//! hand, one at a time (in parallel they share the memory bus and two cores):
//! `cargo test -p domain-lang --release --test syntax_throughput -- --ignored --nocapture --test-threads=1`
//!
//! Each round is timed on its own and the median is reported, in MB/s (10^6 bytes), with
//! the CPU time of the whole run beside it: on a shared machine the median of short rounds
//! is far steadier than a mean. These probes run under the system allocator; the criterion
//! benches (`benches/`) run under mimalloc, the allocator of the `keen` binary.
//! Under `valgrind --tool=callgrind` with `KEEN_PARSE_ROUNDS=1` they count instructions,
//! which, unlike time, does not depend on the load of the machine.

mod syntax_support;

use domain_lang::lower::lower_domain;
use domain_lang::parser::parse;
use std::time::Instant;

/// Rounds to run: `KEEN_PARSE_ROUNDS`, else 60.
fn rounds() -> usize {
    std::env::var("KEEN_PARSE_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(60)
}

/// Nanoseconds this thread has run on a CPU (Linux), which a loaded machine inflates far
/// less than wall time.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Run `round` `rounds` times on `len` bytes and print the median round's throughput.
fn measure(what: &str, len: usize, rounds: usize, mut round: impl FnMut()) {
    let cpu0 = cpu_ns();
    let mut secs: Vec<f64> = (0..rounds.max(1))
        .map(|_| {
            let t = Instant::now();
            round();
            t.elapsed().as_secs_f64()
        })
        .collect();
    let cpu = match (cpu0, cpu_ns()) {
        (Some(a), Some(b)) => format!(
            ", {:.1} MB/s over the CPU time of all rounds",
            (len * secs.len()) as f64 / 1e6 / ((b - a) as f64 / 1e9)
        ),
        _ => String::new(),
    };
    secs.sort_by(f64::total_cmp);
    let median = secs[secs.len() / 2];
    println!(
        "{} x {what} of {len} bytes: median {:.2} ms, {:.1} MB/s (wall clock){cpu}",
        secs.len(),
        median * 1e3,
        len as f64 / 1e6 / median
    );
}

#[test]
#[ignore = "measurement, run by hand"]
fn parse_one_megabyte_domain() {
    let text = syntax_support::generate::generated_domain(1 << 20);
    assert!(parse(&text).diagnostics.is_empty());
    measure("parse", text.len(), rounds(), || {
        std::hint::black_box(parse(std::hint::black_box(&text)));
    });
}

/// Parse and lower `text` (a valid domain) `rounds` times.
fn parse_and_lower(text: &str, rounds: usize) {
    let p = parse(text);
    let (dom, diags) = lower_domain(p.file.domain.as_ref().expect("a domain"));
    assert!(
        dom.is_some() && !diags.iter().any(|d| d.is_error()),
        "{diags:?}"
    );
    measure("parse+lower", text.len(), rounds, || {
        let p = parse(std::hint::black_box(text));
        std::hint::black_box(lower_domain(p.file.domain.as_ref().expect("a domain")));
    });
}

#[test]
#[ignore = "measurement, run by hand"]
fn parse_and_lower_one_megabyte_domain() {
    // The input of the `generated_1MB` group of the lower bench.
    parse_and_lower(
        &syntax_support::generate::generated_valid_domain(420, 20),
        rounds(),
    );
}

#[test]
#[ignore = "measurement, run by hand"]
fn parse_and_lower_gecko() {
    // The largest corpus domain, as in the `gecko_28KB` group of the lower bench.
    let Some(dir) = syntax_support::corpus_dir() else {
        return;
    };
    let path = dir.join("gecko__gecko.ddl");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // Many rounds even under valgrind: one round of a 28 KB file is too short to time.
    parse_and_lower(&text, rounds() * 30);
}
