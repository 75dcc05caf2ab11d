//! Any bytes: lex, parse, render the diagnostics (text and JSON), and when the text has no
//! syntax error, lower and validate it too. Nothing may panic, hang or overflow.
#![no_main]

use domain_lang::diagnostic::{render_json, render_text, SourceFile};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The command line reads files the same way: UTF-8, else Mac OS Roman.
    let (text, _) = domain_lang::source::decode(data);
    let parse = domain_lang::parser::parse(&text);
    let len = text.len() as u32;
    for d in &parse.diagnostics {
        assert!(d.primary.span.start <= d.primary.span.end && d.primary.span.end <= len);
    }
    let file = SourceFile::new("fuzz.ddl", text.as_str());
    let _ = render_text(&parse.diagnostics, &file);
    let _ = render_json(&parse.diagnostics, &file);
    if !parse.has_errors() {
        let analysis = domain_lang::lower::analyze(&text, None);
        let _ = analysis.diagnostics.to_string();
    }
});
