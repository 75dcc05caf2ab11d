//! Every real DDL.3 / PDL file of `../shared/corpus/ddl3` parses without a diagnostic, and
//! its tree passes the span and losslessness checks.

mod syntax_support;

use domain_lang::ast::{CompTypeDef, DomainItem};
use domain_lang::diagnostic::{render_text, SourceFile};
use domain_lang::lexer::TokenKind;
use domain_lang::parser::parse;
use syntax_support::{check_spans, corpus_dir, tree};

/// Token kinds that carry information (names, numbers, operators, flags): each must appear
/// as a leaf of the tree. The rest is punctuation fixed by the grammar.
const MEANINGFUL: [TokenKind; 10] = [
    TokenKind::Ident,
    TokenKind::Var,
    TokenKind::Int,
    TokenKind::Bang,
    TokenKind::Question,
    TokenKind::Plus,
    TokenKind::Minus,
    TokenKind::Ne,
    TokenKind::Le,
    TokenKind::Ge,
];

fn corpus_files() -> Vec<std::path::PathBuf> {
    let Some(dir) = corpus_dir() else {
        return Vec::new();
    };
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("read corpus dir")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("ddl" | "pdl")))
        .collect();
    files.sort();
    assert!(
        files.len() >= 14,
        "expected at least 14 .ddl/.pdl files in {}, found {}",
        dir.display(),
        files.len()
    );
    files
}

#[test]
fn every_corpus_file_parses_cleanly_and_losslessly() {
    for path in corpus_files() {
        let bytes = std::fs::read(&path).expect("read corpus file");
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let p = parse(&text);
        let file = SourceFile::new(name.clone(), text.clone());
        assert!(
            p.diagnostics.is_empty(),
            "{name}:\n{}",
            render_text(&p.diagnostics, &file)
        );
        let is_ddl = name.ends_with(".ddl");
        assert_eq!(p.file.domain.is_some(), is_ddl, "{name}: domain presence");
        assert_eq!(
            p.file.problem.is_some(),
            !is_ddl,
            "{name}: problem presence"
        );

        // Tokens and gaps reproduce the text; gaps are whitespace.
        let mut rebuilt = String::new();
        let mut at = 0usize;
        for t in p.tokens() {
            let gap = &text[at..t.span.start as usize];
            assert!(gap.chars().all(char::is_whitespace), "{name}: gap {gap:?}");
            rebuilt.push_str(gap);
            rebuilt.push_str(t.span.text(&text));
            at = t.span.end as usize;
        }
        rebuilt.push_str(&text[at..]);
        assert_eq!(rebuilt, text, "{name}: tokens do not reproduce the text");

        let mut leaves = Vec::new();
        let errs = check_spans(
            &tree(&p.file),
            &text,
            &p.tokens().collect::<Vec<_>>(),
            &mut leaves,
        );
        assert!(errs.is_empty(), "{name}: {errs:#?}");
        leaves.sort();
        for t in p.tokens().filter(|t| MEANINGFUL.contains(&t.kind)) {
            assert!(
                leaves.binary_search(&t.span).is_ok(),
                "{name}: token {:?} `{}` at {:?} is not in the tree",
                t.kind,
                t.span.text(&text),
                file.line_col(t.span.start)
            );
        }
    }
}

#[test]
fn corpus_shapes_are_as_written() {
    let Some(dir) = corpus_dir() else {
        return;
    };
    let text = std::fs::read_to_string(dir.join("gecko__gecko.ddl")).unwrap();
    let d = parse(&text).file.domain.unwrap();
    let count = |f: fn(&DomainItem) -> bool| d.items.iter().filter(|i| f(i)).count();
    assert_eq!(count(|i| matches!(i, DomainItem::Component(_))), 6);
    assert_eq!(count(|i| matches!(i, DomainItem::CompType(_))), 3);
    assert_eq!(count(|i| matches!(i, DomainItem::Synchronize(_))), 1);
    let values: usize = d
        .items
        .iter()
        .map(|i| match i {
            DomainItem::CompType(c) => match &c.def {
                CompTypeDef::StateVariable(sv) => sv.values.len(),
                CompTypeDef::Resource(_) => 0,
            },
            _ => 0,
        })
        .sum();
    // Every `VALUE` keyword outside the SYNCHRONIZE block is a value declaration.
    let sync_at = text.find("SYNCHRONIZE").unwrap();
    assert_eq!(values, text[..sync_at].matches("VALUE").count());

    let text = std::fs::read_to_string(dir.join("ddl3__test.ddl")).unwrap();
    let d = parse(&text).file.domain.unwrap();
    let resources: Vec<usize> = d
        .items
        .iter()
        .filter_map(|i| match i {
            DomainItem::CompType(c) => match &c.def {
                CompTypeDef::Resource(r) => Some(r.args.len()),
                CompTypeDef::StateVariable(_) => None,
            },
            _ => None,
        })
        .collect();
    assert_eq!(resources, vec![1, 2]);
}
