//! What PLATINUm's ANTLR lexer and compiler recover from is a warning here, not an error
//! (issue 14): a no-break space between tokens (U+00A0, or the Mac OS Roman byte 0xCA in a
//! file that is not UTF-8) is white space; a parameter variable repeated in a `VALUE` head is
//! ignored; a synchronization rule whose relations contradict each other is a warning (the
//! planner never applies it).

use domain_lang::diagnostic::{Diagnostic, Severity};
use domain_lang::lower::analyze;
use domain_lang::source::decode;

const DOMAIN: &str = "DOMAIN D { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable T (Idle(), Busy()) {
    VALUE Idle() [1, +INF] MEETS { Busy(); }  VALUE Busy() [5, 5] MEETS { Idle(); } }
  COMPONENT C {FLEXIBLE t(primitive)} : T; }
";

fn diagnostics(text: &str) -> Vec<Diagnostic> {
    analyze(text, None).diagnostics.domain
}

fn errors(ds: &[Diagnostic]) -> Vec<&Diagnostic> {
    ds.iter()
        .filter(|d| d.severity == Severity::Error)
        .collect()
}

#[test]
fn a_no_break_space_between_tokens_is_white_space_with_a_warning() {
    // Between `COMPONENT` and `C`, a space then a no-break space.
    let text = DOMAIN.replace("COMPONENT C", "COMPONENT \u{a0}C");
    let ds = diagnostics(&text);
    assert!(errors(&ds).is_empty(), "{ds:?}");
    let w: Vec<_> = ds.iter().filter(|d| d.code == "W0001").collect();
    assert_eq!(w.len(), 1, "{ds:?}");
    assert_eq!(w[0].severity, Severity::Warning);
    // The span starts at the no-break space (and covers the blanks after it).
    let at = text.find("COMPONENT").unwrap() + "COMPONENT".len();
    let span = w[0].primary.span;
    assert_eq!(
        &text[span.start as usize..span.end as usize],
        "\u{a0}",
        "{span:?}"
    );
    assert_eq!(span.start as usize, at + 1);
    assert!(analyze(&text, None).domain.is_some());
}

#[test]
fn a_no_break_space_alone_is_white_space_too() {
    let text = DOMAIN.replace("COMPONENT C", "COMPONENT\u{a0}C");
    let ds = diagnostics(&text);
    assert!(errors(&ds).is_empty(), "{ds:?}");
    assert_eq!(ds.iter().filter(|d| d.code == "W0001").count(), 1);
}

#[test]
fn a_file_that_is_not_utf8_is_read_as_mac_roman_and_0xca_is_a_no_break_space() {
    let mut bytes = DOMAIN
        .replace("COMPONENT C", "COMPONENT\u{1}C")
        .into_bytes();
    let at = bytes.iter().position(|&b| b == 1).unwrap();
    bytes[at] = 0xCA;
    assert!(std::str::from_utf8(&bytes).is_err());
    let (text, mac) = decode(&bytes);
    assert!(mac);
    assert!(text.contains("COMPONENT\u{a0}C"));
    let ds = diagnostics(&text);
    assert!(errors(&ds).is_empty(), "{ds:?}");
    assert_eq!(ds.iter().filter(|d| d.code == "W0001").count(), 1);
    // Valid UTF-8 stays as it is.
    assert_eq!(decode("é\u{a0}".as_bytes()), ("é\u{a0}".to_owned(), false));
    // Other Mac OS Roman bytes: 0x8E is `é`, 0xD5 a right single quote.
    assert_eq!(decode(&[0x8E, 0xD5, 0xFF]).0, "é\u{2019}\u{2c7}");
}

/// The authors' `sir` domain: `VALUE _DoStimulationAction(?s, ?e, ?s, ?r, ?t)`. PLATINUm
/// loads it; the second `?s` names nothing.
#[test]
fn a_parameter_repeated_in_a_value_head_is_a_warning_and_names_the_first() {
    let text = "DOMAIN D { TEMPORAL_MODULE tm = [0, 100], 100;
  PAR_TYPE EnumerationParameterType Loc = {a, b};
  COMP_TYPE SingletonStateVariable T (Idle(), Go(Loc, Loc)) {
    VALUE Idle() [1, +INF] MEETS { Go(?x, ?y); }
    VALUE Go(?l, ?l) [5, 5] MEETS { Idle(); } }
  COMPONENT C {FLEXIBLE t(primitive)} : T;
  SYNCHRONIZE C.t { VALUE Go(?p, ?q) { ?p = a; } } }
";
    let a = analyze(text, None);
    let ds = &a.diagnostics.domain;
    assert!(errors(ds).is_empty(), "{ds:?}");
    let w: Vec<_> = ds.iter().filter(|d| d.code == "W0206").collect();
    assert_eq!(w.len(), 1, "{ds:?}");
    let second = text.find("?l, ?l").unwrap() + 4;
    assert_eq!(w[0].primary.span.start as usize, second);
    assert_eq!(w[0].secondary[0].span.start as usize, second - 4);
    let d = a.domain.expect("the domain lowers");
    let go = d.values.iter().find(|v| v.name == "Go").expect("Go");
    assert_eq!(go.params.len(), 2, "both parameters stay");
}

/// Two cameras; `Shoot` must be before and after the same `Dump`, with disjoint bounds (or
/// after itself, the typo of PLATINUm's GECKO domains: `cd01 BEFORE [0, +INF] cd01`).
fn contradictory(relations: &str) -> String {
    format!(
        "DOMAIN D {{ TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable T (Idle(), Shoot(), Dump()) {{
    VALUE Idle() [1, +INF] MEETS {{ Shoot(); Dump(); }}
    VALUE Shoot() [5, 5] MEETS {{ Idle(); }}  VALUE Dump() [10, 10] MEETS {{ Idle(); }} }}
  COMPONENT Cam {{FLEXIBLE c(primitive)}} : T;
  COMPONENT Ant {{FLEXIBLE a(primitive)}} : T;
  SYNCHRONIZE Cam.c {{
    VALUE Shoot() {{
      cd0 Ant.a.Dump();
      cd1 Ant.a.Idle();
{relations}
    }}
    VALUE Shoot() {{
      cd0 Ant.a.Dump();
      AFTER [0, +INF] cd0;
    }}
  }} }}
"
    )
}

#[test]
fn a_rule_whose_relations_contradict_is_a_warning_naming_them() {
    let text = contradictory(
        "      BEFORE [0, 5] cd0;\n      AFTER [10, 20] cd0;\n      cd1 DURING [0, +INF] [0, +INF] cd0;",
    );
    let a = analyze(&text, None);
    let ds = &a.diagnostics.domain;
    assert!(errors(ds).is_empty(), "{ds:#?}");
    let w: Vec<&Diagnostic> = ds.iter().filter(|d| d.code == "W0408").collect();
    assert_eq!(w.len(), 1, "{ds:#?}");
    // The first alternative only, at its head; the two relations that contradict each other
    // are named, the unrelated DURING is not.
    assert_eq!(w[0].primary.span.text(&text), "Shoot()");
    let named: Vec<&str> = w[0]
        .secondary
        .iter()
        .map(|l| l.span.text(&text).trim_end_matches(';'))
        .collect();
    assert_eq!(named, ["BEFORE [0, 5] cd0", "AFTER [10, 20] cd0"]);
    assert!(
        w[0].notes.iter().any(|n| n.contains("lasts")),
        "the durations are in the cycle: {:?}",
        w[0].notes
    );
    // The domain is still lowered: its other problems plan (PLATINUm loads it too).
    assert!(a.domain.is_some());
}

#[test]
fn a_token_before_itself_is_a_contradiction_of_one_relation() {
    let text = contradictory("      cd0 BEFORE [0, +INF] cd0;");
    let ds = diagnostics(&text);
    assert!(errors(&ds).is_empty(), "{ds:#?}");
    let w: Vec<&Diagnostic> = ds.iter().filter(|d| d.code == "W0408").collect();
    assert_eq!(w.len(), 1, "{ds:#?}");
    let named: Vec<&str> = w[0]
        .secondary
        .iter()
        .map(|l| l.span.text(&text).trim_end_matches(';'))
        .collect();
    assert_eq!(named, ["cd0 BEFORE [0, +INF] cd0"]);
}

#[test]
fn consistent_alternatives_give_no_warning() {
    let text = contradictory("      BEFORE [0, 5] cd0;\n      cd1 AFTER [0, +INF] cd0;");
    let ds = diagnostics(&text);
    assert!(!ds.iter().any(|d| d.code == "W0408"), "{ds:#?}");
}
