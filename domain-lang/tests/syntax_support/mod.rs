//! Shared helpers of the syntax tests: locating the corpus, and a generic view of the AST
//! (every node as a span with children; leaves are single tokens) for the span and
//! losslessness checks.
#![allow(dead_code)]

use domain_lang::ast::*;
use domain_lang::diagnostic::Span;
use domain_lang::lexer::{Token, TokenKind};
use std::path::PathBuf;

/// `../shared/corpus` next to the workspace root, or `None` (after printing why) when it is
/// absent and `KEEN_ALLOW_NO_CORPUS=1`. Panics when absent otherwise.
pub fn corpus_dir() -> Option<PathBuf> {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = manifest
        .ancestors()
        .find(|p| {
            std::fs::read_to_string(p.join("Cargo.toml"))
                .map(|s| s.contains("[workspace]"))
                .unwrap_or(false)
        })
        .expect("workspace root above domain-lang")
        .to_path_buf();
    let dir = root.join("../shared/corpus/ddl3");
    if dir.is_dir() {
        return Some(dir);
    }
    let msg = format!(
        "corpus folder {} is absent: the DDL.3 conformance test cannot run",
        dir.display()
    );
    if std::env::var("KEEN_ALLOW_NO_CORPUS").as_deref() == Ok("1") {
        eprintln!("{msg} (skipped because KEEN_ALLOW_NO_CORPUS=1)");
        None
    } else {
        panic!("{msg}; set KEEN_ALLOW_NO_CORPUS=1 to skip it");
    }
}

/// A node of the generic view.
#[derive(Debug)]
pub struct Node {
    pub span: Span,
    /// For leaves: the token kind it must be (`None` for inner nodes).
    pub leaf: Option<TokenKind>,
    /// For leaves holding text (names, variables): the text the AST stored.
    pub text: Option<String>,
    pub kids: Vec<Node>,
}

fn inner(span: Span, kids: Vec<Node>) -> Node {
    Node {
        span,
        leaf: None,
        text: None,
        kids,
    }
}

fn leaf(span: Span, kind: TokenKind) -> Node {
    Node {
        span,
        leaf: Some(kind),
        text: None,
        kids: Vec::new(),
    }
}

fn ident(i: &Ident) -> Node {
    Node {
        span: i.span,
        leaf: Some(TokenKind::Ident),
        text: Some(i.text.to_string()),
        kids: Vec::new(),
    }
}

fn var(v: &Var) -> Node {
    Node {
        span: v.span,
        leaf: Some(TokenKind::Var),
        text: Some(v.text.to_string()),
        kids: Vec::new(),
    }
}

fn sign(s: &SignTok) -> Node {
    leaf(
        s.span,
        match s.sign {
            Sign::Plus => TokenKind::Plus,
            Sign::Minus => TokenKind::Minus,
        },
    )
}

fn number(n: &Number) -> Node {
    let mut kids: Vec<Node> = n.sign.iter().map(sign).collect();
    kids.push(match n.magnitude {
        Magnitude::Int(i) => leaf(i.span, TokenKind::Int),
        Magnitude::Inf(s) => leaf(s, TokenKind::Ident),
    });
    inner(n.span, kids)
}

fn range(r: &Range) -> Node {
    inner(r.span, vec![number(&r.lo), number(&r.hi)])
}

fn flag(f: &Flag) -> Node {
    match f {
        Flag::Name(i) => ident(i),
        Flag::Bang(s) => leaf(*s, TokenKind::Bang),
        Flag::Question(s) => leaf(*s, TokenKind::Question),
    }
}

fn flags(f: &FlagList) -> Node {
    inner(f.span, f.flags.iter().map(flag).collect())
}

fn decision(d: &Decision) -> Node {
    let mut kids: Vec<Node> = d.flags.as_deref().map(flags).into_iter().collect();
    kids.push(ident(&d.name));
    let args = d
        .args
        .iter()
        .map(|a| {
            let mut k = vec![var(&a.var)];
            k.extend(a.binding.iter().map(|b| match &**b {
                Literal::Number(n) => number(n),
                Literal::Name(i) => ident(i),
            }));
            inner(a.span, k)
        })
        .collect();
    kids.push(inner(d.parens, args));
    inner(d.span, kids)
}

fn expr(e: &Expr) -> Node {
    inner(
        e.span,
        e.terms
            .iter()
            .map(|t| {
                let mut k: Vec<Node> = t.sign.iter().map(sign).collect();
                k.extend(t.coefficient.iter().map(|c| leaf(c.span, TokenKind::Int)));
                k.push(match &t.atom {
                    Atom::Var(v) => var(v),
                    Atom::Int(i) => leaf(i.span, TokenKind::Int),
                    Atom::Inf(s) => leaf(*s, TokenKind::Ident),
                    Atom::Name(i) => ident(i),
                });
                inner(t.span, k)
            })
            .collect(),
    )
}

fn constraint(c: &ParamConstraint) -> Node {
    let op = match c.op {
        CmpOp::Eq => TokenKind::Eq,
        CmpOp::Ne => TokenKind::Ne,
        CmpOp::Lt => TokenKind::Lt,
        CmpOp::Le => TokenKind::Le,
        CmpOp::Gt => TokenKind::Gt,
        CmpOp::Ge => TokenKind::Ge,
    };
    inner(
        c.span,
        vec![expr(&c.lhs), leaf(c.op_span, op), expr(&c.rhs)],
    )
}

fn statement(s: &Statement) -> Node {
    match s {
        Statement::Token(t) => {
            let mut k = vec![ident(&t.label)];
            k.extend(t.flags.iter().map(flags));
            k.push(ident(&t.component));
            k.push(ident(&t.timeline));
            k.push(decision(&t.value));
            if let Some(at) = &t.at {
                let mut a = vec![leaf(at.kw, TokenKind::Ident)];
                a.extend(at.ranges.iter().map(range));
                k.push(inner(at.span, a));
            }
            inner(t.span, k)
        }
        Statement::Relation(r) => {
            let mut k: Vec<Node> = r.from.iter().map(ident).collect();
            k.push(leaf(r.kind_span, TokenKind::Ident));
            k.extend(r.bounds.iter().map(range));
            k.push(ident(&r.to));
            inner(r.span, k)
        }
        Statement::Constraint(c) => constraint(c),
    }
}

fn item(i: &DomainItem) -> Node {
    match i {
        DomainItem::TemporalModule(t) => inner(
            t.span,
            vec![
                leaf(t.kw, TokenKind::Ident),
                ident(&t.name),
                range(&t.range),
                number(&t.points),
            ],
        ),
        DomainItem::ParType(p) => {
            let mut k = vec![leaf(p.kw, TokenKind::Ident)];
            match &p.def {
                ParTypeDef::Numeric {
                    kind_span,
                    range: r,
                } => {
                    k.push(leaf(*kind_span, TokenKind::Ident));
                    k.push(ident(&p.name));
                    k.push(range(r));
                }
                ParTypeDef::Enumeration {
                    kind_span,
                    braces,
                    values,
                } => {
                    k.push(leaf(*kind_span, TokenKind::Ident));
                    k.push(ident(&p.name));
                    k.push(inner(*braces, values.iter().map(ident).collect()));
                }
            }
            inner(p.span, k)
        }
        DomainItem::CompType(c) => {
            let mut k = vec![
                leaf(c.kw, TokenKind::Ident),
                leaf(c.kind_span, TokenKind::Ident),
                ident(&c.name),
            ];
            match &c.def {
                CompTypeDef::StateVariable(sv) => {
                    k.extend(sv.signatures.iter().map(|s| {
                        let mut sk = vec![ident(&s.name)];
                        sk.extend(s.param_types.iter().map(ident));
                        inner(s.span, sk)
                    }));
                    let values = sv
                        .values
                        .iter()
                        .map(|v| {
                            let mut vk = vec![
                                leaf(v.kw, TokenKind::Ident),
                                decision(&v.head),
                                range(&v.duration),
                            ];
                            if let Some(m) = &v.meets {
                                let mut mk = vec![leaf(m.kw, TokenKind::Ident)];
                                mk.extend(m.elements.iter().map(|e| match e {
                                    MeetsElement::Successor(d) => decision(d),
                                    MeetsElement::Constraint(c) => constraint(c),
                                }));
                                vk.push(inner(m.span, mk));
                            }
                            inner(v.span, vk)
                        })
                        .collect();
                    k.push(inner(sv.body, values));
                }
                CompTypeDef::Resource(r) => {
                    k.push(inner(r.parens, r.args.iter().map(number).collect()));
                }
            }
            inner(c.span, k)
        }
        DomainItem::Component(c) => {
            let mut k = vec![leaf(c.kw, TokenKind::Ident), ident(&c.name)];
            k.extend(c.timelines.iter().map(|t| {
                let mut tk = vec![leaf(t.kind_span, TokenKind::Ident), ident(&t.name)];
                tk.extend(t.tags.iter().map(flag));
                inner(t.span, tk)
            }));
            k.push(ident(&c.type_name));
            inner(c.span, k)
        }
        DomainItem::Synchronize(s) => {
            let mut k = vec![
                leaf(s.kw, TokenKind::Ident),
                ident(&s.component),
                ident(&s.timeline),
            ];
            k.extend(s.rules.iter().map(|r| {
                inner(
                    r.span,
                    vec![
                        leaf(r.kw, TokenKind::Ident),
                        decision(&r.trigger),
                        inner(r.body, r.statements.iter().map(statement).collect()),
                    ],
                )
            }));
            inner(s.span, k)
        }
    }
}

/// The generic view of a whole file.
pub fn tree(f: &SourceFile) -> Node {
    let mut kids = Vec::new();
    if let Some(d) = &f.domain {
        let mut k = vec![leaf(d.kw, TokenKind::Ident), ident(&d.name)];
        k.extend(d.items.iter().map(item));
        kids.push(inner(d.span, k));
    }
    if let Some(p) = &f.problem {
        let mut k = vec![
            leaf(p.kw, TokenKind::Ident),
            ident(&p.name),
            leaf(p.domain_kw, TokenKind::Ident),
            ident(&p.domain),
        ];
        k.extend(p.statements.iter().map(statement));
        kids.push(inner(p.span, k));
    }
    inner(f.span, kids)
}

/// Check the span invariants of `root` against `text` and its `tokens`; returns the
/// violations (empty when all hold) and appends every leaf span to `leaves`.
///
/// - spans are in bounds and not reversed;
/// - children lie inside their parent, in order, without overlapping;
/// - every non-root node starts at the start and ends at the end of grammar tokens;
/// - every leaf is exactly one token of the expected kind, with the text the AST stored.
pub fn check_spans(
    root: &Node,
    text: &str,
    tokens: &[Token],
    leaves: &mut Vec<Span>,
) -> Vec<String> {
    let grammar: Vec<Token> = tokens
        .iter()
        .copied()
        .filter(|t| !t.kind.is_trivia() && t.kind != TokenKind::Unknown)
        .collect();
    let mut errs = Vec::new();
    let mut stack = vec![(root, true)];
    while let Some((n, is_root)) = stack.pop() {
        let s = n.span;
        if s.start > s.end || s.end as usize > text.len() {
            errs.push(format!("span {s:?} out of bounds"));
            continue;
        }
        if !is_root && n.leaf.is_none() {
            let starts = grammar
                .binary_search_by_key(&s.start, |t| t.span.start)
                .is_ok();
            let ends = grammar.binary_search_by_key(&s.end, |t| t.span.end).is_ok();
            if !starts || !ends {
                errs.push(format!("node {s:?} not on token boundaries"));
            }
        }
        if let Some(kind) = n.leaf {
            match grammar.binary_search_by_key(&s.start, |t| t.span.start) {
                Ok(i) if grammar[i].span == s && grammar[i].kind == kind => {}
                _ => errs.push(format!("leaf {s:?} ({kind:?}) is not one token")),
            }
            if let Some(t) = &n.text {
                if t != s.text(text) {
                    errs.push(format!(
                        "leaf {s:?} stores {t:?}, text is {:?}",
                        s.text(text)
                    ));
                }
            }
            leaves.push(s);
        }
        let mut prev_end = s.start;
        for k in &n.kids {
            if !s.contains(k.span) {
                errs.push(format!("child {:?} outside parent {s:?}", k.span));
            }
            if k.span.start < prev_end {
                errs.push(format!(
                    "child {:?} overlaps or precedes its sibling",
                    k.span
                ));
            }
            prev_end = k.span.end;
            stack.push((k, false));
        }
    }
    errs
}

pub mod generate;
