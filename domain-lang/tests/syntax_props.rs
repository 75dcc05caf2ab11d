//! Property tests of the lexer and parser: any input (random bytes, token soups, mutated
//! valid files) parses without panicking, deterministically, with in-bounds, nested spans on
//! token boundaries; plus hostile inputs (deep nesting, huge numbers, binary garbage).

mod syntax_support;

use domain_lang::diagnostic::{render_text, SourceFile};
use domain_lang::parser::{parse, MAX_ERRORS};
use proptest::prelude::*;
use syntax_support::{check_spans, tree};

/// Every invariant that must hold for any input.
fn check_invariants(text: &str) {
    let p = parse(text);
    // The parser's tokens (kept as grammar tokens and trivia apart) are the lexer's.
    let tokens: Vec<_> = p.tokens().collect();
    assert_eq!(tokens, domain_lang::lexer::lex(text, &mut Vec::new()));
    let len = text.len() as u32;
    let mut at = if text.starts_with(domain_lang::lexer::BOM) {
        domain_lang::lexer::BOM.len() as u32
    } else {
        0
    };
    for t in &tokens {
        assert!(t.span.start >= at && t.span.end > t.span.start && t.span.end <= len);
        assert!(
            text[at as usize..t.span.start as usize]
                .chars()
                .all(char::is_whitespace),
            "non-blank byte outside tokens"
        );
        at = t.span.end;
    }
    assert!(text[at as usize..].chars().all(char::is_whitespace));
    for d in &p.diagnostics {
        for l in std::iter::once(&d.primary).chain(&d.secondary) {
            assert!(l.span.start <= l.span.end && l.span.end <= len, "{d:?}");
        }
    }
    let errors = p.diagnostics.iter().filter(|d| d.is_error()).count();
    assert!(errors <= MAX_ERRORS);
    let mut leaves = Vec::new();
    let errs = check_spans(&tree(&p.file), text, &tokens, &mut leaves);
    assert!(errs.is_empty(), "{errs:#?}");
    // Rendering never panics either.
    let _ = render_text(&p.diagnostics, &SourceFile::new("x.ddl", text));
    // Deterministic.
    let again = parse(text);
    assert_eq!(again.file, p.file);
    assert_eq!(again.diagnostics, p.diagnostics);
}

const VALID: &str = r#"DOMAIN D {
    TEMPORAL_MODULE tm = [0, 100], 100;
    PAR_TYPE NumericParameterType n = [-10, +10];
    PAR_TYPE EnumerationParameterType e = { a, b-c };
    COMP_TYPE SingletonStateVariable T (A(n), _B(e)) {
        VALUE <u> A(?x) [1, +INF] MEETS { _B(?y); ?y != b-c; ?x = 2 * ?x + 3; }
        VALUE _B(?y) [5, 10] MEETS { A(?z); }
    }
    COMP_TYPE RenewableResource R (10)
    COMP_TYPE ConsumableResource Q (0, 10, 5)
    COMPONENT C {FLEXIBLE tl(uncontrollable, !)} : T;
    SYNCHRONIZE C.tl {
        VALUE A(?x) { cd0 <?> C.tl._B(?y = a); DURING [0, +INF] [0, +INF] cd0; cd0 MET-BY cd0; }
        VALUE A(?x) { cd1 R.p.REQUIREMENT(?r); EQUALS cd1; ?r <= 4 - ?x; }
    }
}
PROBLEM P (DOMAIN D) {
    f0 <fact> C.tl.A(?x = 0) AT [0, 0] [1, +INF] [1, +INF];
    g0 <goal,!> C.tl._B(?y) AT [0, +INF] [0, +INF] [1, +INF];
    f0 BEFORE [0, +INF] g0;
    ?y = a;
}
"#;

const VOCAB: &[&str] = &[
    "DOMAIN",
    "PROBLEM",
    "TEMPORAL_MODULE",
    "PAR_TYPE",
    "COMP_TYPE",
    "COMPONENT",
    "SYNCHRONIZE",
    "VALUE",
    "MEETS",
    "AT",
    "INF",
    "FLEXIBLE",
    "SingletonStateVariable",
    "RenewableResource",
    "ConsumableResource",
    "NumericParameterType",
    "EnumerationParameterType",
    "DURING",
    "CONTAINS",
    "BEFORE",
    "MET-BY",
    "START-START",
    "x",
    "cd0",
    "C",
    "tl",
    "?x",
    "?y",
    "0",
    "17",
    "99999999999999999999999",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    "<",
    ">",
    "<=",
    ">=",
    ",",
    ";",
    ":",
    ".",
    "=",
    "!=",
    "!",
    "?",
    "*",
    "+",
    "-",
    "//c\n",
    "/*c*/",
    "/*",
    "é",
    "#",
];

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec((0..VOCAB.len(), prop::bool::ANY), 0..120).prop_map(|v| {
        v.into_iter()
            .map(|(i, nl)| format!("{}{}", VOCAB[i], if nl { "\n" } else { " " }))
            .collect()
    })
}

/// `VALID` with a byte range removed and a vocabulary word inserted.
fn mutated() -> impl Strategy<Value = String> {
    (0..VALID.len(), 0..12usize, 0..VOCAB.len()).prop_map(|(at, del, word)| {
        let mut s = VALID.to_string();
        let mut at = at;
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        let mut end = (at + del).min(s.len());
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        s.replace_range(at..end, VOCAB[word]);
        s
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check_invariants(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soups(text in soup()) {
        check_invariants(&text);
    }

    #[test]
    fn mutated_valid_files(text in mutated()) {
        check_invariants(&text);
    }
}

#[test]
fn the_sample_is_valid() {
    let p = parse(VALID);
    assert!(p.diagnostics.is_empty(), "{:#?}", p.diagnostics);
    check_invariants(VALID);
}

#[test]
fn hostile_inputs_terminate() {
    let deep: String = ["{", "(", "[", "<"]
        .iter()
        .map(|o| o.repeat(100_000))
        .collect();
    check_invariants(&deep);
    check_invariants(&format!("DOMAIN D {}", "{".repeat(200_000)));
    check_invariants(&format!(
        "PROBLEM P (DOMAIN D) {{ ?x = {}; }}",
        "9".repeat(100_000)
    ));
    check_invariants(&"/*".repeat(50_000));
    check_invariants("");
    check_invariants("// only a comment");
    let garbage: Vec<u8> = (0..200_000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    check_invariants(&String::from_utf8_lossy(&garbage));
}

#[test]
fn huge_numbers_are_kept_not_wrapped() {
    use domain_lang::ast::{Atom, NumberValue, Statement};
    let text = format!(
        "PROBLEM P (DOMAIN D) {{ ?x = {}; f <fact> C.t.V() AT [0, 99999999999999999999] [0, 9223372036854775807] [0, 1]; }}",
        "1".repeat(40)
    );
    let p = parse(&text);
    assert!(p.diagnostics.is_empty(), "{:#?}", p.diagnostics);
    let st = &p.file.problem.unwrap().statements;
    let Statement::Constraint(c) = &st[0] else {
        panic!()
    };
    let Atom::Int(i) = &c.rhs.terms[0].atom else {
        panic!()
    };
    assert_eq!(i.value, None);
    assert_eq!(i.span.text(&text), "1".repeat(40));
    let Statement::Token(t) = &st[1] else {
        panic!()
    };
    let at = t.at.as_ref().unwrap();
    assert_eq!(at.ranges[0].hi.value(), NumberValue::Overflow);
    assert_eq!(at.ranges[1].hi.value(), NumberValue::Int(i64::MAX));
}
