//! STNU readers (the CSTNU Tool's GraphML and keen's text format, chosen as `keen dc` chooses):
//! arbitrary text must never panic; whatever reads writes back to the same network, and
//! small networks get the same verdict from Morris's algorithm and RUL⁻ and from the copy
//! read back.
#![no_main]

use libfuzzer_sys::fuzz_target;
use planner::temporal::{
    is_dc, read_graphml, read_text, write_graphml, write_text, Algorithm, Semantics, Stnu,
};

/// Whether every name can be written in the text format (which has no quoting).
fn text_names(net: &Stnu) -> bool {
    net.time_points().all(|x| {
        let name = net.name(x);
        !name.is_empty()
            && !name.contains(|c: char| c.is_whitespace() || matches!(c, '#' | '[' | ']' | ','))
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let read = if src
        .trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<')
    {
        read_graphml("fuzz.stnu", src)
    } else {
        read_text("fuzz.txt", src)
    };
    let Ok(net) = read else { return };
    let mut copies = Vec::new();
    if text_names(&net) {
        let text = write_text(&net);
        let again = read_text("again.txt", &text)
            .unwrap_or_else(|e| panic!("written text does not read: {e}\n{text}"));
        assert_eq!(
            write_text(&again),
            text,
            "text round trip changed the network"
        );
        copies.push(again);
    }
    // The tool's format has no place for a requirement narrowing a link on its own pair
    // (`write_graphml`), nor for weights beyond its 32-bit range (the text format takes any
    // i64): such a copy is refused, never misread.
    let xml = write_graphml(&net, "fuzz");
    match read_graphml("again.stnu", &xml) {
        Ok(again) => {
            assert_eq!(again.len(), net.len());
            assert_eq!(again.contingents(), net.contingents());
            copies.push(again);
        }
        Err(e) => {
            let e = e.to_string();
            let refused = [
                "a second edge",
                "out of range",
                "the CSTNU Tool's infinities",
            ];
            assert!(refused.iter().any(|r| e.contains(r)), "{e}\n{xml}");
        }
    }
    if net.len() > 12 || net.requirements().len() + net.contingents().len() > 40 {
        return;
    }
    for sem in [Semantics::Standard, Semantics::InstantaneousReaction] {
        let Ok(rul) = is_dc(&net, Algorithm::Rul, sem) else {
            continue;
        };
        if let Ok(morris) = is_dc(&net, Algorithm::Morris, sem) {
            assert_eq!(
                morris,
                rul,
                "Morris and RUL⁻ disagree in {sem}:\n{}",
                write_text(&net)
            );
        }
        for copy in &copies {
            if let Ok(v) = is_dc(copy, Algorithm::Rul, sem) {
                assert_eq!(v, rul, "the copy read back changed the verdict in {sem}");
            }
        }
    }
});
