//! `.xta` parser: arbitrary text must never panic; whatever parses must print back to the same
//! model, and compiling, simulating it briefly and exploring a few symbolic states (safety and
//! liveness) must not panic either.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tga::expr::Expr;
use tga::model::Network;
use tga::query::Query;
use tga::reach::{check, Limits, ReachOptions};
use tga::sim::{RandomOptions, Simulator};

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sys) = tga::xta::parse(src, "fuzz.xta") else {
        return;
    };
    let printed = tga::xta::print(&sys);
    // Printing may add parentheses (`a or b and c` prints as `(a || b) && c`), which the parser
    // charges extra nesting depth for stack safety: near the limit, only that error is allowed.
    let again = match tga::xta::parse(&printed, "printed.xta") {
        Ok(again) => again,
        Err(e) if e.expected == "less deeply nested input" => return,
        Err(e) => panic!("printed model does not parse: {e}\n{printed}"),
    };
    assert_eq!(again, sys, "round trip changed the model:\n{printed}");
    let Ok(net) = Network::compile(&sys) else {
        return;
    };
    let mut moves = Vec::new();
    let _ = net.transitions(&net.initial_state(), &mut moves);
    if let Ok(sim) = Simulator::new(&net, 2) {
        let _ = sim.run_random(0, 8, &RandomOptions::default());
    }
    // A few symbolic states of a safety and a liveness search: functions, `select` and the
    // liveness search run on whatever the fuzzer writes.
    let opts = ReachOptions {
        limits: Limits {
            max_states: Some(64),
            timeout: None,
        },
        extrapolation: None,
    };
    for q in [
        Query::Reachable(Expr::Bool(false)),
        Query::Inevitable(Expr::Bool(false)),
    ] {
        let _ = check(&net, &q, &opts);
    }
});
