//! Lowering and validation on arbitrary input: the bytes up to the first NUL are the domain
//! text, the rest (if any) the problem text. Whatever is accepted must be a well-formed model
//! (`invariant_violations` empty), serialize to JSON, and be lowered deterministically.
#![no_main]

use domain_lang::diagnostic::{render_text, SourceFile};
use domain_lang::lower::analyze;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (d, p) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    // Read as the command line reads files: UTF-8, else Mac OS Roman.
    let dtext = domain_lang::source::decode(d).0;
    let ptext = p.map(|p| domain_lang::source::decode(p).0);
    let a = analyze(&dtext, ptext.as_deref());
    let b = analyze(&dtext, ptext.as_deref());
    assert_eq!(a.diagnostics, b.diagnostics, "lowering is deterministic");
    let (dlen, plen) = (
        dtext.len() as u32,
        ptext.as_ref().map_or(0, |t| t.len() as u32),
    );
    for x in &a.diagnostics.domain {
        assert!(x.primary.span.start <= x.primary.span.end && x.primary.span.end <= dlen);
    }
    for x in &a.diagnostics.problem {
        assert!(x.primary.span.start <= x.primary.span.end && x.primary.span.end <= plen);
    }
    let _ = render_text(
        &a.diagnostics.domain,
        &SourceFile::new("d.ddl", dtext.as_str()),
    );
    if let Some(dom) = &a.domain {
        assert_eq!(dom.invariant_violations(), Vec::<String>::new());
        serde_json::to_string(dom).expect("domain serializes");
        if let Some(prob) = &a.problem {
            assert_eq!(prob.invariant_violations(dom), Vec::<String>::new());
            serde_json::to_string(prob).expect("problem serializes");
        }
    }
    assert_eq!(
        a.domain.is_some(),
        !a.diagnostics.domain.iter().any(|x| x.is_error())
    );
});
