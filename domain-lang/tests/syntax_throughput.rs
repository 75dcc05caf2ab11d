//! Throughput probes on generated 1 MB domains, independent of criterion: lex + parse, and
//! parse + lower (the end-to-end figure of the issue). They assert nothing about time (timing
//! assertions are flaky); they print the figure. Run by hand:
//! `cargo test -p domain-lang --release --test syntax_throughput -- --ignored --nocapture`
//! Under `valgrind --tool=callgrind` with `KEEN_PARSE_ROUNDS=1` they count instructions,
//! which, unlike wall time, does not depend on the load of the machine.

mod syntax_support;

use domain_lang::lower::lower_domain;
use domain_lang::parser::parse;
use std::time::Instant;

/// Rounds to run: `KEEN_PARSE_ROUNDS`, else 30.
fn rounds() -> usize {
    std::env::var("KEEN_PARSE_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(30)
}

/// Nanoseconds this thread has run on a CPU (Linux), which a loaded machine inflates far
/// less than wall time.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// A clock started by [`start`], read by [`report`].
struct Clock(Instant, Option<u64>);

fn start() -> Clock {
    Clock(Instant::now(), cpu_ns())
}

fn report(what: &str, len: usize, rounds: usize, c: Clock) {
    let secs = c.0.elapsed().as_secs_f64();
    let mib = (len * rounds) as f64 / (1 << 20) as f64;
    let cpu = match (c.1, cpu_ns()) {
        (Some(a), Some(b)) => format!(", {:.1} MiB/s (CPU time)", mib / ((b - a) as f64 / 1e9)),
        _ => String::new(),
    };
    println!(
        "{rounds} x {what} of {len} bytes: {:.1} MiB/s (wall clock){cpu}",
        mib / secs
    );
}

#[test]
#[ignore = "measurement, run by hand"]
fn parse_one_megabyte_domain() {
    let text = syntax_support::generate::generated_domain(1 << 20);
    assert!(parse(&text).diagnostics.is_empty());
    let rounds = rounds();
    let t = start();
    for _ in 0..rounds {
        std::hint::black_box(parse(std::hint::black_box(&text)));
    }
    report("parse", text.len(), rounds, t);
}

#[test]
#[ignore = "measurement, run by hand"]
fn parse_and_lower_one_megabyte_domain() {
    // The input of the `generated_1MB` group of the lower bench.
    let text = syntax_support::generate::generated_valid_domain(420, 20);
    let p = parse(&text);
    let (dom, diags) = lower_domain(p.file.domain.as_ref().expect("a domain"));
    assert!(dom.is_some() && diags.is_empty(), "{diags:?}");
    let rounds = rounds();
    let t = start();
    for _ in 0..rounds {
        let p = parse(std::hint::black_box(&text));
        std::hint::black_box(lower_domain(p.file.domain.as_ref().expect("a domain")));
    }
    report("parse+lower", text.len(), rounds, t);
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
    let p = parse(&text);
    let (dom, diags) = lower_domain(p.file.domain.as_ref().expect("a domain"));
    assert!(
        dom.is_some() && !diags.iter().any(|d| d.is_error()),
        "{diags:?}"
    );
    // Many rounds even under valgrind: one round of a 28 KB file is too short to time.
    let rounds = rounds() * 30;
    let t = start();
    for _ in 0..rounds {
        let p = parse(std::hint::black_box(&text));
        std::hint::black_box(lower_domain(p.file.domain.as_ref().expect("a domain")));
    }
    report("parse+lower", text.len(), rounds, t);
}
