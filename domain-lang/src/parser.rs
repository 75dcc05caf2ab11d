//! Recursive-descent parser for DDL.3 / PDL that never fails.
//!
//! [`parse`] always returns a tree and a list of diagnostics (a [`Parse`] that borrows the
//! text: keep the text alive as long as the tree). On a syntax error it reports
//! what was expected and what was found, skips to a synchronization point (`;`, a closing
//! `}`, or a keyword that starts an item or rule) and continues, so one run reports every
//! error of a file. A construct that could not be completed is left out of the tree.
//!
//! The grammar has no recursive constructs (blocks nest to a fixed depth and expressions
//! are flat sums), so the parser's own call depth is bounded by a constant whatever the input;
//! error recovery skips nested brackets with a counter, not with recursion. Every token is
//! consumed at most once and lookahead is at most three tokens: time is linear in the input.
//!
//! Codes:
//! - `E0100` expected one thing, found another
//! - `E0101` missing `;`
//! - `E0102` unclosed `{` (missing `}`)
//! - `E0103` unknown relation keyword
//! - `E0104` unknown component type kind
//! - `E0105` unknown parameter type kind
//! - `E0106` unknown timeline kind
//! - `E0107` wrong number of resource arguments
//! - `E0108` `AT` needs exactly three ranges
//! - `E0109` misplaced `DOMAIN` / `PROBLEM` (a file is `domain [problem] | problem`)
//! - `E0110` a relation in a problem needs a left label
//! - `E0190` too many errors (note; the rest are counted, not shown)

use crate::ast::*;
use crate::diagnostic::{did_you_mean, Diagnostic, Severity, Span};
use crate::lexer::{self, GrammarToken, Keyword, Token, TokenKind};

/// Syntax diagnostic codes (see the module documentation).
pub mod codes {
    /// Expected one thing, found another.
    pub const EXPECTED: &str = "E0100";
    /// Missing `;`.
    pub const MISSING_SEMI: &str = "E0101";
    /// Unclosed `{`.
    pub const UNCLOSED_BRACE: &str = "E0102";
    /// Unknown relation keyword.
    pub const UNKNOWN_RELATION: &str = "E0103";
    /// Unknown component type kind.
    pub const UNKNOWN_COMP_TYPE_KIND: &str = "E0104";
    /// Unknown parameter type kind.
    pub const UNKNOWN_PAR_TYPE_KIND: &str = "E0105";
    /// Unknown timeline kind.
    pub const UNKNOWN_TIMELINE_KIND: &str = "E0106";
    /// Wrong number of resource arguments.
    pub const RESOURCE_ARITY: &str = "E0107";
    /// `AT` without exactly three ranges.
    pub const AT_ARITY: &str = "E0108";
    /// Misplaced `DOMAIN` / `PROBLEM`.
    pub const FILE_STRUCTURE: &str = "E0109";
    /// Problem relation without a left label.
    pub const PROBLEM_RELATION_FROM: &str = "E0110";
    /// Too many errors.
    pub const TOO_MANY_ERRORS: &str = "E0190";
}

/// At most this many errors are kept; further ones are only counted.
pub const MAX_ERRORS: usize = 100;

/// The result of [`parse`].
#[derive(Debug, Clone)]
pub struct Parse<'t> {
    /// The tree (complete nodes only).
    pub file: SourceFile<'t>,
    /// Lexical and syntax diagnostics, in source order of detection.
    pub diagnostics: Vec<Diagnostic>,
    /// The tokens the grammar saw; [`Parse::tokens`] merges them with `trivia`.
    grammar: Vec<GrammarToken>,
    /// Comments and unknown characters.
    trivia: Vec<Token>,
}

impl Parse<'_> {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// Every token of the text, comments and unknown characters included, in order: the
    /// tokens [`lexer::lex`] returns.
    pub fn tokens(&self) -> impl Iterator<Item = Token> + '_ {
        let mut grammar = self.grammar.iter().map(|t| Token {
            kind: t.kind,
            span: t.span,
        });
        let mut trivia = self.trivia.iter().copied();
        let (mut g, mut t) = (grammar.next(), trivia.next());
        std::iter::from_fn(move || match (g, t) {
            (Some(a), Some(b)) if b.span.start < a.span.start => {
                t = trivia.next();
                Some(b)
            }
            (Some(a), _) => {
                g = grammar.next();
                Some(a)
            }
            (None, b) => {
                t = trivia.next();
                b
            }
        })
    }
}

/// Parse a DDL.3 domain and/or PDL problem.
pub fn parse(text: &str) -> Parse<'_> {
    let mut diagnostics = Vec::new();
    let (toks, trivia) = lexer::lex_for_parser(text, &mut diagnostics);
    let end = text.len().min(u32::MAX as usize) as u32;
    let mut p = Parser {
        text,
        toks,
        pos: 0,
        diags: diagnostics,
        eof: Span::empty(end),
        values: Vec::new(),
        elements: Vec::new(),
    };
    let file = p.file(Span::new(0, end));
    let (mut diagnostics, grammar) = (p.diags, p.toks);
    // Lexical and syntax errors are found in two passes; show them in text order, and only
    // the first `MAX_ERRORS` of them (garbage input would otherwise bury the first error).
    diagnostics.sort_by_key(|d| d.primary.span.start);
    let mut errors = 0usize;
    diagnostics.retain(|d| {
        errors += usize::from(d.is_error());
        !d.is_error() || errors <= MAX_ERRORS
    });
    if errors > MAX_ERRORS {
        diagnostics.push(Diagnostic::new(
            Severity::Note,
            codes::TOO_MANY_ERRORS,
            format!("{} more error(s) not shown", errors - MAX_ERRORS),
            p.eof,
        ));
    }
    Parse {
        file,
        diagnostics,
        grammar,
        trivia,
    }
}

/// Keywords that start a top-level or domain-level construct; recovery never skips them.
const ITEM_KEYWORDS: [Keyword; 7] = [
    Keyword::Domain,
    Keyword::Problem,
    Keyword::TemporalModule,
    Keyword::ParType,
    Keyword::CompType,
    Keyword::Component,
    Keyword::Synchronize,
];

/// `MEETS` opens a value's successor block (and is a relation keyword).
const MEETS: Keyword = Keyword::Relation(RelationKind::Meets);

const DOMAIN_ITEM_KEYWORDS: [&str; 5] = [
    "TEMPORAL_MODULE",
    "PAR_TYPE",
    "COMP_TYPE",
    "COMPONENT",
    "SYNCHRONIZE",
];

const COMP_TYPE_KINDS: [&str; 4] = [
    "SingletonStateVariable",
    "SimpleGroundStateVariable",
    "RenewableResource",
    "ConsumableResource",
];

const PAR_TYPE_KINDS: [&str; 2] = ["NumericParameterType", "EnumerationParameterType"];

/// Where a statement list is: decides what ends it and what a relation may omit.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Block {
    /// A synchronization rule body.
    Rule,
    /// A problem body.
    Problem,
}

struct Parser<'t> {
    text: &'t str,
    /// Tokens the grammar sees (no comments, no unknown characters: those are reported by
    /// the lexer).
    toks: Vec<GrammarToken>,
    pos: usize,
    diags: Vec<Diagnostic>,
    eof: Span,
    /// Buffers for the lists a file has many of (their constructs never nest in
    /// themselves), each presized to the length of the previous list of its kind: lists of
    /// one kind tend to have similar lengths, so most are never regrown (reallocated and
    /// copied element by element), and none is copied out of a scratch buffer.
    values: Vec<ValueDecl<'t>>,
    elements: Vec<MeetsElement<'t>>,
}

/// The list built in `buf`, leaving in its place an empty buffer with room for as many.
fn take_list<T>(buf: &mut Vec<T>) -> Vec<T> {
    let room = buf.len();
    std::mem::replace(buf, Vec::with_capacity(room))
}

impl<'t> Parser<'t> {
    // ---- token access -------------------------------------------------------------------

    fn nth(&self, k: usize) -> Option<GrammarToken> {
        self.toks.get(self.pos + k).copied()
    }

    fn nth_kind(&self, k: usize) -> Option<TokenKind> {
        self.nth(k).map(|t| t.kind)
    }

    fn at(&self, kind: TokenKind) -> bool {
        self.nth_kind(0) == Some(kind)
    }

    fn nth_text(&self, k: usize) -> &'t str {
        self.nth(k).map_or("", |t| t.span.text(self.text))
    }

    fn nth_keyword(&self, k: usize) -> Keyword {
        self.nth(k).map_or(Keyword::None, |t| t.keyword)
    }

    fn at_kw(&self, kw: Keyword) -> bool {
        self.nth_keyword(0) == kw
    }

    fn at_any_kw(&self, kws: &[Keyword]) -> bool {
        kws.contains(&self.nth_keyword(0))
    }

    /// Span of the current token, or the empty span at the end of the text.
    fn cur_span(&self) -> Span {
        self.nth(0).map_or(self.eof, |t| t.span)
    }

    /// End offset of the last consumed token (start of text if none).
    fn prev_end(&self) -> u32 {
        if self.pos == 0 {
            0
        } else {
            self.toks[self.pos - 1].span.end
        }
    }

    fn bump(&mut self) -> GrammarToken {
        let t = self.toks[self.pos];
        self.pos += 1;
        t
    }

    fn eat(&mut self, kind: TokenKind) -> Option<Span> {
        if self.at(kind) {
            Some(self.bump().span)
        } else {
            None
        }
    }

    /// The span from `start` to the end of the last consumed token.
    fn since(&self, start: u32) -> Span {
        Span::new(start, self.prev_end().max(start))
    }

    // ---- diagnostics --------------------------------------------------------------------

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// How the current token is named after "found".
    fn found(&self) -> String {
        match self.nth(0) {
            None => "end of file".to_string(),
            Some(t) => {
                let text = t.span.text(self.text);
                let shown: String = text.chars().take(40).collect();
                let shown = if shown.len() < text.len() {
                    format!("{shown}…")
                } else {
                    shown
                };
                match t.kind {
                    TokenKind::Ident => format!("`{shown}`"),
                    TokenKind::Var => format!("variable `{shown}`"),
                    TokenKind::Int => format!("number `{shown}`"),
                    _ => format!("`{shown}`"),
                }
            }
        }
    }

    fn expected_diag(&self, what: &str) -> Diagnostic {
        Diagnostic::error(
            codes::EXPECTED,
            format!("expected {what}, found {}", self.found()),
            self.cur_span(),
        )
        .with_label(format!("expected {what}"))
    }

    fn err_expected(&mut self, what: &str) {
        let d = self.expected_diag(what);
        self.push(d);
    }

    fn expect(&mut self, kind: TokenKind, what: &str) -> Option<Span> {
        let s = self.eat(kind);
        if s.is_none() {
            self.err_expected(what);
        }
        s
    }

    fn ident(&mut self) -> Ident<'t> {
        let t = self.bump();
        Ident {
            span: t.span,
            text: t.span.text(self.text),
        }
    }

    fn expect_ident(&mut self, what: &str) -> Option<Ident<'t>> {
        if self.at(TokenKind::Ident) {
            Some(self.ident())
        } else {
            self.err_expected(what);
            None
        }
    }

    fn expect_kw(&mut self, kw: Keyword, text: &str) -> Option<Span> {
        if self.at_kw(kw) {
            Some(self.bump().span)
        } else {
            self.err_expected(&format!("`{text}`"));
            None
        }
    }

    /// A `;` ending a statement or item. A missing one is reported at the end of the
    /// previous token; the node before it is kept.
    fn end_semi(&mut self, after: &str) {
        if self.eat(TokenKind::Semi).is_some() {
            return;
        }
        let at = Span::empty(self.prev_end());
        let d = Diagnostic::error(
            codes::MISSING_SEMI,
            format!("expected `;` after {after}, found {}", self.found()),
            at,
        )
        .with_label("expected `;`");
        self.push(d);
        // Garbage on the same line belongs to this statement: skip it.
        let same_line = self
            .nth(0)
            .is_some_and(|t| !self.text[at.start as usize..t.span.start as usize].contains('\n'));
        if same_line && !self.at(TokenKind::RBrace) {
            self.recover(&[], true);
        }
    }

    /// A `}` closing the block opened at `open`.
    fn close_brace(&mut self, open: Span, what: &str) {
        if self.eat(TokenKind::RBrace).is_some() {
            return;
        }
        let d = Diagnostic::error(
            codes::UNCLOSED_BRACE,
            format!("expected `}}` to close {what}, found {}", self.found()),
            self.cur_span(),
        )
        .with_label("expected `}`")
        .with_secondary(open, "unclosed `{`");
        self.push(d);
    }

    /// Skip the rest of a construct that failed to parse, starting at token `start`: braces
    /// it opened before failing are closed first, so its body is skipped as a whole.
    fn recover_from(&mut self, start: usize, stop: &[Keyword], semi: bool) {
        let mut depth = 0usize;
        for t in &self.toks[start..self.pos] {
            match t.kind {
                TokenKind::LBrace => depth += 1,
                TokenKind::RBrace => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        self.skip(depth, stop, semi);
    }

    /// Skip to a synchronization point at the current nesting level.
    fn recover(&mut self, stop: &[Keyword], semi: bool) {
        self.skip(0, stop, semi);
    }

    /// Skip to a synchronization point: before `}` at nesting depth 0, before any item
    /// keyword (at any depth), before a `stop` keyword at depth 0, and, when `semi`, after a
    /// `;` at depth 0. Nested `{…}` are skipped with a counter.
    fn skip(&mut self, mut depth: usize, stop: &[Keyword], semi: bool) {
        while let Some(t) = self.nth(0) {
            match t.kind {
                TokenKind::LBrace => depth += 1,
                TokenKind::RBrace if depth == 0 => return,
                TokenKind::RBrace => depth -= 1,
                TokenKind::Semi if depth == 0 && semi => {
                    self.bump();
                    return;
                }
                TokenKind::Ident
                    if self.at_any_kw(&ITEM_KEYWORDS) || (depth == 0 && self.at_any_kw(stop)) =>
                {
                    return;
                }
                _ => {}
            }
            self.bump();
        }
    }

    // ---- file ---------------------------------------------------------------------------

    fn file(&mut self, span: Span) -> SourceFile<'t> {
        let mut domain: Option<Domain<'t>> = None;
        let mut problem: Option<Problem<'t>> = None;
        let mut seen_domain = false;
        let mut seen_problem = false;
        if self.nth(0).is_none() {
            self.err_expected("`DOMAIN` or `PROBLEM`");
        }
        while self.nth(0).is_some() {
            if self.at_kw(Keyword::Domain) {
                let kw = self.cur_span();
                let misplaced = if seen_problem {
                    Some("a `DOMAIN` must come before the `PROBLEM`")
                } else if seen_domain {
                    Some("a file holds at most one `DOMAIN`")
                } else {
                    None
                };
                if let Some(msg) = misplaced {
                    self.push(Diagnostic::error(codes::FILE_STRUCTURE, msg, kw).with_note(
                        "a file is a domain, a domain followed by a problem, or a problem",
                    ));
                }
                seen_domain = true;
                let d = self.domain();
                if misplaced.is_none() {
                    domain = d;
                }
            } else if self.at_kw(Keyword::Problem) {
                let kw = self.cur_span();
                let dup = seen_problem;
                if dup {
                    self.push(
                        Diagnostic::error(
                            codes::FILE_STRUCTURE,
                            "a file holds at most one `PROBLEM`",
                            kw,
                        )
                        .with_note(
                            "a file is a domain, a domain followed by a problem, or a problem",
                        ),
                    );
                }
                seen_problem = true;
                let pr = self.problem();
                if !dup {
                    problem = pr;
                }
            } else {
                let mut d = self.expected_diag("`DOMAIN` or `PROBLEM`");
                if self.at(TokenKind::Ident) {
                    let t = self.nth_text(0);
                    if let Some(s) = did_you_mean(t, ["DOMAIN", "PROBLEM"]) {
                        d = d.with_help(format!("did you mean `{s}`?"));
                    } else if ITEM_KEYWORDS.contains(&self.nth_keyword(0)) {
                        d = d.with_help("domain items must be inside `DOMAIN Name { … }`");
                    }
                }
                self.push(d);
                // Skip to the next top-level keyword (reporting once, not per token).
                self.bump();
                while self.nth(0).is_some()
                    && !self.at_kw(Keyword::Domain)
                    && !self.at_kw(Keyword::Problem)
                {
                    self.bump();
                }
            }
        }
        SourceFile {
            span,
            domain,
            problem,
        }
    }

    // ---- domain -------------------------------------------------------------------------

    fn domain(&mut self) -> Option<Domain<'t>> {
        let kw = self.bump().span;
        let name = self.expect_ident("the domain's name");
        let open = if name.is_some() {
            self.expect(TokenKind::LBrace, "`{`")
        } else {
            self.eat(TokenKind::LBrace)
        };
        let mut items = Vec::new();
        loop {
            if self.nth(0).is_none() || self.at_kw(Keyword::Domain) || self.at_kw(Keyword::Problem)
            {
                if let Some(open) = open {
                    self.close_brace(open, "the domain");
                }
                break;
            }
            if self.at(TokenKind::RBrace) {
                if open.is_some() {
                    self.bump();
                    break;
                }
                self.err_expected("a domain item");
                self.bump();
                continue;
            }
            let before = self.pos;
            let item = if self.at_kw(Keyword::TemporalModule) {
                self.temporal_module().map(DomainItem::TemporalModule)
            } else if self.at_kw(Keyword::ParType) {
                self.par_type().map(DomainItem::ParType)
            } else if self.at_kw(Keyword::CompType) {
                self.comp_type().map(DomainItem::CompType)
            } else if self.at_kw(Keyword::Component) {
                self.component().map(DomainItem::Component)
            } else if self.at_kw(Keyword::Synchronize) {
                self.synchronize().map(DomainItem::Synchronize)
            } else {
                let mut d = self.expected_diag(
                    "a domain item (`TEMPORAL_MODULE`, `PAR_TYPE`, `COMP_TYPE`, `COMPONENT` or `SYNCHRONIZE`)",
                );
                if self.at(TokenKind::Ident) {
                    if let Some(s) = did_you_mean(self.nth_text(0), DOMAIN_ITEM_KEYWORDS) {
                        d = d.with_help(format!("did you mean `{s}`?"));
                    }
                }
                self.push(d);
                None
            };
            match item {
                Some(item) => items.push(item),
                None => {
                    self.recover_from(before, &[], true);
                    if self.pos == before {
                        self.bump();
                    }
                }
            }
        }
        Some(Domain {
            span: self.since(kw.start),
            kw,
            name: name?,
            items,
        })
    }

    fn temporal_module(&mut self) -> Option<TemporalModule<'t>> {
        let kw = self.bump().span;
        let name = self.expect_ident("the temporal module's name")?;
        self.expect(TokenKind::Eq, "`=`")?;
        let range = self.range()?;
        self.expect(TokenKind::Comma, "`,`")?;
        let points = self.number("the number of time points")?;
        let span = self.since(kw.start);
        self.end_semi("the temporal module");
        Some(TemporalModule {
            span,
            kw,
            name,
            range,
            points,
        })
    }

    fn par_type(&mut self) -> Option<ParType<'t>> {
        let kw = self.bump().span;
        let kind = self.expect_ident("a parameter type kind")?;
        let numeric = match kind.text {
            "NumericParameterType" => true,
            "EnumerationParameterType" => false,
            other => {
                let d = Diagnostic::error(
                    codes::UNKNOWN_PAR_TYPE_KIND,
                    format!("unknown parameter type kind `{other}`"),
                    kind.span,
                )
                .with_label("expected `NumericParameterType` or `EnumerationParameterType`")
                .with_suggestion(other, PAR_TYPE_KINDS);
                self.push(d);
                return None;
            }
        };
        let name = self.expect_ident("the parameter type's name")?;
        self.expect(TokenKind::Eq, "`=`")?;
        let def = if numeric {
            ParTypeDef::Numeric {
                kind_span: kind.span,
                range: self.range()?,
            }
        } else {
            let open = self.expect(TokenKind::LBrace, "`{`")?;
            let mut values = vec![self.expect_ident("an enumeration literal")?];
            while self.eat(TokenKind::Comma).is_some() {
                values.push(self.expect_ident("an enumeration literal")?);
            }
            if !self.at(TokenKind::RBrace) {
                self.err_expected("`,` or `}`");
                return None;
            }
            let close = self.bump().span;
            ParTypeDef::Enumeration {
                kind_span: kind.span,
                braces: open.to(close),
                values,
            }
        };
        let span = self.since(kw.start);
        self.end_semi("the parameter type");
        Some(ParType {
            span,
            kw,
            name,
            def,
        })
    }

    fn comp_type(&mut self) -> Option<CompType<'t>> {
        let kw = self.bump().span;
        let kind = self.expect_ident("a component type kind")?;
        let which = COMP_TYPE_KINDS.iter().position(|k| *k == kind.text);
        let Some(which) = which else {
            let d = Diagnostic::error(
                codes::UNKNOWN_COMP_TYPE_KIND,
                format!("unknown component type kind `{}`", kind.text),
                kind.span,
            )
            .with_label(
                "expected `SingletonStateVariable`, `SimpleGroundStateVariable`, `RenewableResource` or `ConsumableResource`",
            )
            .with_suggestion(kind.text, COMP_TYPE_KINDS);
            self.push(d);
            return None;
        };
        let name = self.expect_ident("the component type's name")?;
        let def = match which {
            0 | 1 => {
                let sv_kind = if which == 0 {
                    StateVariableKind::Singleton
                } else {
                    StateVariableKind::SimpleGround
                };
                CompTypeDef::StateVariable(self.state_variable_type(sv_kind)?)
            }
            _ => {
                let rkind = if which == 2 {
                    ResourceKind::Renewable
                } else {
                    ResourceKind::Consumable
                };
                CompTypeDef::Resource(self.resource_type(rkind)?)
            }
        };
        // The original grammar has no `;` here; accept one.
        self.eat(TokenKind::Semi);
        Some(CompType {
            span: self.since(kw.start),
            kw,
            kind_span: kind.span,
            name,
            def,
        })
    }

    fn resource_type(&mut self, kind: ResourceKind) -> Option<ResourceType> {
        let open = self.expect(TokenKind::LParen, "`(`")?;
        let mut args = vec![self.number("a number")?];
        while self.eat(TokenKind::Comma).is_some() {
            args.push(self.number("a number")?);
        }
        if !self.at(TokenKind::RParen) {
            self.err_expected("`,` or `)`");
            return None;
        }
        let parens = open.to(self.bump().span);
        let ok = match kind {
            ResourceKind::Renewable => args.len() == 1,
            ResourceKind::Consumable => matches!(args.len(), 2 | 3),
        };
        if !ok {
            let (what, expected) = match kind {
                ResourceKind::Renewable => ("a renewable resource", "1 argument (its capacity)"),
                ResourceKind::Consumable => (
                    "a consumable resource",
                    "2 or 3 arguments (minimum, maximum[, initial level])",
                ),
            };
            self.push(
                Diagnostic::error(
                    codes::RESOURCE_ARITY,
                    format!("{what} takes {expected}, found {}", args.len()),
                    parens,
                )
                .with_label(format!("{} argument(s)", args.len())),
            );
        }
        Some(ResourceType { kind, parens, args })
    }

    fn state_variable_type(&mut self, kind: StateVariableKind) -> Option<StateVariableType<'t>> {
        self.expect(TokenKind::LParen, "`(` before the value signatures")?;
        let mut signatures = Vec::new();
        if !self.at(TokenKind::RParen) {
            signatures.push(self.value_signature()?);
            while self.eat(TokenKind::Comma).is_some() {
                signatures.push(self.value_signature()?);
            }
        }
        if !self.at(TokenKind::RParen) {
            self.err_expected("`,` or `)`");
            return None;
        }
        self.bump();
        let open = self.expect(TokenKind::LBrace, "`{`")?;
        self.values.clear();
        loop {
            if self.nth(0).is_none() || self.at_any_kw(&ITEM_KEYWORDS) {
                self.close_brace(open, "the component type");
                break;
            }
            if self.at(TokenKind::RBrace) {
                self.bump();
                break;
            }
            let before = self.pos;
            let v = if self.at_kw(Keyword::Value) {
                self.value_decl()
            } else {
                self.err_expected("`VALUE` or `}`");
                None
            };
            match v {
                Some(v) => self.values.push(v),
                None => {
                    self.recover_from(before, &[Keyword::Value], false);
                    if self.pos == before {
                        self.bump();
                    }
                }
            }
        }
        Some(StateVariableType {
            kind,
            signatures,
            body: self.since(open.start),
            values: take_list(&mut self.values),
        })
    }

    fn value_signature(&mut self) -> Option<ValueSignature<'t>> {
        let name = self.expect_ident("a value name")?;
        self.expect(TokenKind::LParen, "`(`")?;
        let mut param_types = SmallVec::new();
        if !self.at(TokenKind::RParen) {
            param_types.push(self.expect_ident("a parameter type name")?);
            while self.eat(TokenKind::Comma).is_some() {
                param_types.push(self.expect_ident("a parameter type name")?);
            }
        }
        if !self.at(TokenKind::RParen) {
            self.err_expected("`,` or `)`");
            return None;
        }
        self.bump();
        Some(ValueSignature {
            span: self.since(name.span.start),
            name,
            param_types,
        })
    }

    fn value_decl(&mut self) -> Option<ValueDecl<'t>> {
        let kw = self.bump().span;
        let head = self.decision()?;
        if !self.at(TokenKind::LBracket) {
            self.err_expected("the duration bounds `[min, max]`");
            return None;
        }
        let duration = self.range()?;
        let meets = if self.at_kw(MEETS) {
            Some(self.meets_block()?)
        } else {
            None
        };
        Some(ValueDecl {
            span: self.since(kw.start),
            kw,
            head,
            duration,
            meets,
        })
    }

    fn meets_block(&mut self) -> Option<MeetsBlock<'t>> {
        let kw = self.bump().span;
        let open = self.expect(TokenKind::LBrace, "`{`")?;
        self.elements.clear();
        loop {
            if self.nth(0).is_none() || self.at_any_kw(&ITEM_KEYWORDS) || self.at_kw(Keyword::Value)
            {
                self.close_brace(open, "the `MEETS` block");
                break;
            }
            if self.at(TokenKind::RBrace) {
                self.bump();
                break;
            }
            let before = self.pos;
            let e = if self.at_constraint_start() {
                self.constraint().map(MeetsElement::Constraint)
            } else if self.at(TokenKind::Ident) || self.at(TokenKind::Lt) {
                self.decision().map(MeetsElement::Successor)
            } else {
                self.err_expected("a successor value or a parameter constraint");
                None
            };
            match e {
                Some(e) => {
                    self.elements.push(e);
                    self.end_semi("the element");
                }
                None => {
                    self.recover_from(before, &[Keyword::Value], true);
                    if self.pos == before {
                        self.bump();
                    }
                }
            }
        }
        Some(MeetsBlock {
            span: self.since(kw.start),
            kw,
            elements: take_list(&mut self.elements),
        })
    }

    fn component(&mut self) -> Option<Component<'t>> {
        let kw = self.bump().span;
        let name = self.expect_ident("the component's name")?;
        let open = self.expect(TokenKind::LBrace, "`{`")?;
        let mut timelines = SmallVec::new();
        while self.at(TokenKind::Ident) {
            timelines.push(self.timeline()?);
        }
        if !self.at(TokenKind::RBrace) {
            let d = self
                .expected_diag("a timeline (`FLEXIBLE name(…)`) or `}`")
                .with_secondary(open, "component body opened here");
            self.push(d);
            return None;
        }
        self.bump();
        self.expect(TokenKind::Colon, "`:` before the component's type")?;
        let type_name = self.expect_ident("the component type's name")?;
        let span = self.since(kw.start);
        self.end_semi("the component");
        Some(Component {
            span,
            kw,
            name,
            timelines,
            type_name,
        })
    }

    fn timeline(&mut self) -> Option<Timeline<'t>> {
        let kind_id = self.ident();
        let Some(kind) = TimelineKind::from_keyword(kind_id.text) else {
            let d = Diagnostic::error(
                codes::UNKNOWN_TIMELINE_KIND,
                format!("unknown timeline kind `{}`", kind_id.text),
                kind_id.span,
            )
            .with_label(
                "expected `FLEXIBLE`, `BOUNDED`, `ESTA_LIGHT` or `ESTA_LIGHT_MAX_CONSUMPTION`",
            )
            .with_suggestion(kind_id.text, TimelineKind::ALL.map(TimelineKind::keyword));
            self.push(d);
            return None;
        };
        let name = self.expect_ident("the timeline's name")?;
        self.expect(TokenKind::LParen, "`(`")?;
        let mut tags = SmallVec::new();
        if !self.at(TokenKind::RParen) {
            tags.push(self.flag("a timeline tag")?);
            while self.eat(TokenKind::Comma).is_some() {
                tags.push(self.flag("a timeline tag")?);
            }
        }
        if !self.at(TokenKind::RParen) {
            self.err_expected("`,` or `)`");
            return None;
        }
        self.bump();
        Some(Timeline {
            span: self.since(kind_id.span.start),
            kind,
            kind_span: kind_id.span,
            name,
            tags,
        })
    }

    fn synchronize(&mut self) -> Option<Synchronize<'t>> {
        let kw = self.bump().span;
        let component = self.expect_ident("the component's name")?;
        self.expect(TokenKind::Dot, "`.` between component and timeline")?;
        let timeline = self.expect_ident("the timeline's name")?;
        let open = self.expect(TokenKind::LBrace, "`{`")?;
        let mut rules = Vec::new();
        loop {
            if self.nth(0).is_none() || self.at_any_kw(&ITEM_KEYWORDS) {
                self.close_brace(open, "the `SYNCHRONIZE` block");
                break;
            }
            if self.at(TokenKind::RBrace) {
                self.bump();
                break;
            }
            let before = self.pos;
            let r = if self.at_kw(Keyword::Value) {
                self.sync_rule()
            } else {
                self.err_expected("`VALUE` or `}`");
                None
            };
            match r {
                Some(r) => rules.push(r),
                None => {
                    self.recover_from(before, &[Keyword::Value], false);
                    if self.pos == before {
                        self.bump();
                    }
                }
            }
        }
        Some(Synchronize {
            span: self.since(kw.start),
            kw,
            component,
            timeline,
            rules,
        })
    }

    fn sync_rule(&mut self) -> Option<SyncRule<'t>> {
        let kw = self.bump().span;
        let trigger = self.decision()?;
        let open = self.expect(TokenKind::LBrace, "`{` opening the rule's body")?;
        let statements = self.statements(Block::Rule, open, "the rule's body");
        Some(SyncRule {
            span: self.since(kw.start),
            kw,
            trigger,
            body: self.since(open.start),
            statements,
        })
    }

    // ---- problem ------------------------------------------------------------------------

    fn problem(&mut self) -> Option<Problem<'t>> {
        let kw = self.bump().span;
        let name = self.expect_ident("the problem's name");
        let header = (|| {
            self.expect(TokenKind::LParen, "`(`")?;
            let domain_kw = self.expect_kw(Keyword::Domain, "DOMAIN")?;
            let domain = self.expect_ident("the domain's name")?;
            self.expect(TokenKind::RParen, "`)`")?;
            Some((domain_kw, domain))
        })();
        let header = if name.is_some() { header } else { None };
        if header.is_none() && !self.at(TokenKind::LBrace) {
            // Resynchronize on the body's `{` if it is near; otherwise give up on this block.
            while self.nth(0).is_some()
                && !self.at(TokenKind::LBrace)
                && !self.at_any_kw(&ITEM_KEYWORDS)
            {
                self.bump();
            }
        }
        let open = self.expect(TokenKind::LBrace, "`{`")?;
        let statements = self.statements(Block::Problem, open, "the problem");
        Some(Problem {
            span: self.since(kw.start),
            kw,
            name: name?,
            domain_kw: header.as_ref()?.0,
            domain: header?.1,
            statements,
        })
    }

    // ---- statements ---------------------------------------------------------------------

    /// Statements up to and including the `}` closing `open`.
    fn statements(&mut self, block: Block, open: Span, what: &str) -> Vec<Statement<'t>> {
        let mut out = Vec::new();
        loop {
            let ends = self.nth(0).is_none()
                || self.at_any_kw(&ITEM_KEYWORDS)
                || (block == Block::Rule && self.at_kw(Keyword::Value));
            if ends {
                self.close_brace(open, what);
                break;
            }
            if self.at(TokenKind::RBrace) {
                self.bump();
                break;
            }
            let before = self.pos;
            match self.statement(block) {
                Some(s) => {
                    let after = match &s {
                        Statement::Token(_) => "the token",
                        Statement::Relation(_) => "the relation",
                        Statement::Constraint(_) => "the constraint",
                    };
                    out.push(s);
                    self.end_semi(after);
                }
                None => {
                    let stop: &[Keyword] = if block == Block::Rule {
                        &[Keyword::Value]
                    } else {
                        &[]
                    };
                    self.recover_from(before, stop, true);
                    if self.pos == before {
                        self.bump();
                    }
                }
            }
        }
        out
    }

    fn at_constraint_start(&self) -> bool {
        matches!(
            self.nth_kind(0),
            Some(TokenKind::Var | TokenKind::Int | TokenKind::Plus | TokenKind::Minus)
        ) || self.at_kw(Keyword::Inf)
    }

    fn is_relation_kw(&self, k: usize) -> bool {
        matches!(self.nth_keyword(k), Keyword::Relation(_))
    }

    fn unknown_relation(&mut self, k: usize) {
        let t = self.nth(k).map_or(self.eof, |t| t.span);
        let text = t.text(self.text);
        let d = Diagnostic::error(
            codes::UNKNOWN_RELATION,
            format!("unknown relation keyword `{text}`"),
            t,
        )
        .with_label("not a temporal relation")
        .with_suggestion(text, RelationKind::ALL.map(RelationKind::keyword));
        self.push(d);
    }

    fn statement(&mut self, block: Block) -> Option<Statement<'t>> {
        use TokenKind::*;
        if self.at_constraint_start() {
            return self.constraint().map(Statement::Constraint);
        }
        if !self.at(Ident) {
            self.err_expected("a token, a relation or a parameter constraint");
            return None;
        }
        if self.is_relation_kw(0) {
            if block == Block::Problem {
                let d = Diagnostic::error(
                    codes::PROBLEM_RELATION_FROM,
                    "a relation in a problem needs a left label",
                    self.cur_span(),
                )
                .with_label("no token before this relation")
                .with_help("write `label RELATION [bounds] label;`");
                self.push(d);
                return None;
            }
            return self.relation(None).map(Statement::Relation);
        }
        if self.is_relation_kw(1) {
            let from = self.ident();
            return self.relation(Some(from)).map(Statement::Relation);
        }
        let k1 = self.nth_kind(1);
        let k2 = self.nth_kind(2);
        match (k1, k2) {
            (Some(Lt), _) | (Some(Ident), Some(Dot)) => self.token_decl().map(Statement::Token),
            (Some(Ident), Some(LBracket | Ident)) => {
                self.unknown_relation(1);
                None
            }
            (Some(LBracket), _) | (Some(Ident), Some(Semi)) => {
                self.unknown_relation(0);
                None
            }
            (Some(Eq | Ne | Le | Gt | Ge), _) => {
                let name = self.nth_text(0);
                let d = self.expected_diag("a `?variable`").with_help(format!(
                    "parameter variables start with `?`: write `?{name}`"
                ));
                self.push(d);
                None
            }
            _ => {
                self.err_expected("a token, a relation or a parameter constraint");
                None
            }
        }
    }

    fn relation(&mut self, from: Option<Ident<'t>>) -> Option<RelationStmt<'t>> {
        let kw = self.bump();
        let Keyword::Relation(kind) = kw.keyword else {
            return None;
        };
        let mut bounds = SmallVec::new();
        while self.at(TokenKind::LBracket) {
            bounds.push(self.range()?);
        }
        let to = self.expect_ident("the label of the related token")?;
        let start = from.as_ref().map_or(kw.span.start, |f| f.span.start);
        Some(RelationStmt {
            span: self.since(start),
            from,
            kind,
            kind_span: kw.span,
            bounds,
            to,
        })
    }

    fn token_decl(&mut self) -> Option<TokenDecl<'t>> {
        let label = self.ident();
        let flags = if self.at(TokenKind::Lt) {
            Some(self.flag_list()?)
        } else {
            None
        };
        let component = self.expect_ident("the component's name")?;
        self.expect(TokenKind::Dot, "`.` after the component")?;
        let timeline = self.expect_ident("the timeline's name")?;
        self.expect(TokenKind::Dot, "`.` after the timeline")?;
        let value = self.decision()?;
        let at = if self.at_kw(Keyword::At) {
            let kw = self.bump().span;
            let mut ranges = Vec::new();
            while self.at(TokenKind::LBracket) {
                ranges.push(self.range()?);
            }
            let span = self.since(kw.start);
            if ranges.len() != 3 {
                self.push(
                    Diagnostic::error(
                        codes::AT_ARITY,
                        format!(
                            "`AT` needs three ranges (start, end, duration), found {}",
                            ranges.len()
                        ),
                        span,
                    )
                    .with_label(format!("{} range(s)", ranges.len())),
                );
            }
            Some(AtClause { span, kw, ranges })
        } else {
            None
        };
        Some(TokenDecl {
            span: self.since(label.span.start),
            label,
            flags,
            component,
            timeline,
            value,
            at,
        })
    }

    // ---- small pieces -------------------------------------------------------------------

    /// `[<flags>] Name(args)`
    fn decision(&mut self) -> Option<Decision<'t>> {
        let start = self.cur_span().start;
        let flags = if self.at(TokenKind::Lt) {
            Some(Box::new(self.flag_list()?))
        } else {
            None
        };
        let name = self.expect_ident("a value name")?;
        let open = self.expect(TokenKind::LParen, "`(` after the value name")?;
        let mut args = SmallVec::new();
        if !self.at(TokenKind::RParen) {
            args.push(self.arg()?);
            while self.eat(TokenKind::Comma).is_some() {
                args.push(self.arg()?);
            }
        }
        if !self.at(TokenKind::RParen) {
            self.err_expected("`,` or `)`");
            return None;
        }
        let parens = open.to(self.bump().span);
        Some(Decision {
            span: self.since(start),
            flags,
            name,
            parens,
            args,
        })
    }

    fn arg(&mut self) -> Option<Arg<'t>> {
        if !self.at(TokenKind::Var) {
            let mut d = self.expected_diag("a `?variable`");
            if self.at(TokenKind::Ident) || self.at(TokenKind::Int) {
                d = d.with_help(format!(
                    "bind a value through a variable: `?x = {}`",
                    self.nth_text(0)
                ));
            }
            self.push(d);
            return None;
        }
        let var = self.var();
        let binding = if self.eat(TokenKind::Eq).is_some() {
            Some(Box::new(self.literal()?))
        } else {
            None
        };
        Some(Arg {
            span: self.since(var.span.start),
            var,
            binding,
        })
    }

    fn var(&mut self) -> Var<'t> {
        let t = self.bump();
        Var {
            span: t.span,
            text: t.span.text(self.text),
        }
    }

    fn literal(&mut self) -> Option<Literal<'t>> {
        if self.at(TokenKind::Ident) && !self.at_kw(Keyword::Inf) {
            return Some(Literal::Name(self.ident()));
        }
        self.number("a number or an enumeration literal")
            .map(Literal::Number)
    }

    fn flag_list(&mut self) -> Option<FlagList<'t>> {
        let open = self.bump().span;
        let mut flags = smallvec::smallvec![self.flag("a flag")?];
        while self.eat(TokenKind::Comma).is_some() {
            flags.push(self.flag("a flag")?);
        }
        if !self.at(TokenKind::Gt) {
            self.err_expected("`,` or `>`");
            return None;
        }
        let close = self.bump().span;
        Some(FlagList {
            span: open.to(close),
            flags,
        })
    }

    fn flag(&mut self, what: &str) -> Option<Flag<'t>> {
        match self.nth_kind(0) {
            Some(TokenKind::Ident) => Some(Flag::Name(self.ident())),
            Some(TokenKind::Bang) => Some(Flag::Bang(self.bump().span)),
            Some(TokenKind::Question) => Some(Flag::Question(self.bump().span)),
            _ => {
                self.err_expected(what);
                None
            }
        }
    }

    fn int_lit(&mut self) -> IntLit {
        let t = self.bump();
        IntLit {
            span: t.span,
            value: t.span.text(self.text).parse::<u64>().ok(),
        }
    }

    fn sign(&mut self) -> Option<SignTok> {
        let sign = match self.nth_kind(0) {
            Some(TokenKind::Plus) => Sign::Plus,
            Some(TokenKind::Minus) => Sign::Minus,
            _ => return None,
        };
        Some(SignTok {
            span: self.bump().span,
            sign,
        })
    }

    /// `[+|-] (digits | INF)`
    fn number(&mut self, what: &str) -> Option<Number> {
        let start = self.cur_span().start;
        let sign = self.sign();
        let magnitude = if self.at(TokenKind::Int) {
            Magnitude::Int(self.int_lit())
        } else if self.at_kw(Keyword::Inf) {
            Magnitude::Inf(self.bump().span)
        } else {
            self.err_expected(if sign.is_some() {
                "digits or `INF` after the sign"
            } else {
                what
            });
            return None;
        };
        Some(Number {
            span: self.since(start),
            sign,
            magnitude,
        })
    }

    /// `[lo, hi]`
    fn range(&mut self) -> Option<Range> {
        let open = self.expect(TokenKind::LBracket, "`[`")?;
        let lo = self.number("a lower bound")?;
        self.expect(TokenKind::Comma, "`,` between the bounds")?;
        let hi = self.number("an upper bound")?;
        let close = self.expect(TokenKind::RBracket, "`]`")?;
        Some(Range {
            span: open.to(close),
            lo,
            hi,
        })
    }

    fn constraint(&mut self) -> Option<ParamConstraint<'t>> {
        let start = self.cur_span().start;
        let lhs = self.expr()?;
        let op = match self.nth_kind(0) {
            Some(TokenKind::Eq) => CmpOp::Eq,
            Some(TokenKind::Ne) => CmpOp::Ne,
            Some(TokenKind::Lt) => CmpOp::Lt,
            Some(TokenKind::Le) => CmpOp::Le,
            Some(TokenKind::Gt) => CmpOp::Gt,
            Some(TokenKind::Ge) => CmpOp::Ge,
            _ => {
                self.err_expected("a comparison (`=`, `!=`, `<`, `<=`, `>`, `>=`)");
                return None;
            }
        };
        let op_span = self.bump().span;
        let rhs = self.expr()?;
        Some(ParamConstraint {
            span: self.since(start),
            lhs,
            op,
            op_span,
            rhs,
        })
    }

    /// `term ((+|-) term)*`
    fn expr(&mut self) -> Option<Expr<'t>> {
        let start = self.cur_span().start;
        let mut terms = smallvec::smallvec![self.term(false)?];
        while matches!(self.nth_kind(0), Some(TokenKind::Plus | TokenKind::Minus)) {
            terms.push(self.term(true)?);
        }
        Some(Expr {
            span: self.since(start),
            terms,
        })
    }

    /// `[sign] (n * ?x | n | INF | ?x | name)`; `joined` terms always start with their sign.
    fn term(&mut self, joined: bool) -> Option<Term<'t>> {
        let start = self.cur_span().start;
        let sign = self.sign();
        debug_assert!(!joined || sign.is_some());
        let (coefficient, atom) = match self.nth_kind(0) {
            Some(TokenKind::Int) => {
                let n = self.int_lit();
                if self.eat(TokenKind::Star).is_some() {
                    if !self.at(TokenKind::Var) {
                        self.err_expected("a `?variable` after `*`");
                        return None;
                    }
                    (Some(n), Atom::Var(self.var()))
                } else {
                    (None, Atom::Int(n))
                }
            }
            Some(TokenKind::Var) => (None, Atom::Var(self.var())),
            Some(TokenKind::Ident) if self.at_kw(Keyword::Inf) => {
                (None, Atom::Inf(self.bump().span))
            }
            Some(TokenKind::Ident) => (None, Atom::Name(self.ident())),
            _ => {
                self.err_expected("a `?variable`, a number or a name");
                return None;
            }
        };
        Some(Term {
            span: self.since(start),
            sign,
            coefficient,
            atom,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(text: &str) -> SourceFile<'_> {
        let p = parse(text);
        assert!(p.diagnostics.is_empty(), "{:#?}", p.diagnostics);
        p.file
    }

    fn codes_of(text: &str) -> Vec<&'static str> {
        parse(text).diagnostics.iter().map(|d| d.code).collect()
    }

    #[test]
    fn minimal_domain_and_problem() {
        let f = ok("DOMAIN D { TEMPORAL_MODULE tm = [0, 100], 100; }\n\
                    PROBLEM P (DOMAIN D) { f0 <fact> C.tl.V(?x = 0, ?y) AT [0,0] [1,+INF] [1,+INF]; ?y = 3; }");
        let d = f.domain.unwrap();
        assert_eq!(d.name.text, "D");
        assert_eq!(d.items.len(), 1);
        let p = f.problem.unwrap();
        assert_eq!(p.domain.text, "D");
        assert_eq!(p.statements.len(), 2);
        let Statement::Token(t) = &p.statements[0] else {
            panic!()
        };
        assert!(t.flags.as_ref().unwrap().has("fact"));
        assert_eq!(t.value.args[0].var.name(), "x");
        assert_eq!(t.at.as_ref().unwrap().ranges.len(), 3);
        assert_eq!(
            t.at.as_ref().unwrap().ranges[1].hi.value(),
            NumberValue::PosInf
        );
    }

    #[test]
    fn linear_constraint_terms() {
        let f = ok("PROBLEM P (DOMAIN D) { ?x = 2 * ?y + 3; ?a <= -4 - 5 * ?b; ?l != loc1; }");
        let st = &f.problem.unwrap().statements;
        let Statement::Constraint(c) = &st[0] else {
            panic!()
        };
        assert_eq!(c.op, CmpOp::Eq);
        assert_eq!(c.rhs.terms.len(), 2);
        assert!(c.rhs.terms[0].coefficient.is_some());
        assert_eq!(c.rhs.terms[1].sign.unwrap().sign, Sign::Plus);
        let Statement::Constraint(c) = &st[1] else {
            panic!()
        };
        assert_eq!(c.op, CmpOp::Le);
        assert_eq!(c.rhs.terms[0].sign.unwrap().sign, Sign::Minus);
        let Statement::Constraint(c) = &st[2] else {
            panic!()
        };
        assert!(matches!(c.rhs.terms[0].atom, Atom::Name(_)));
    }

    #[test]
    fn relations_with_and_without_left_label() {
        let f = ok(
            "DOMAIN D { SYNCHRONIZE C.t { VALUE V() { a C.t.W(); b <!> C.t.W();\n\
             DURING [0, +INF] [0, +INF] a; a BEFORE-START [1, 2] b; b MET-BY a; } } }",
        );
        let d = f.domain.unwrap();
        let DomainItem::Synchronize(s) = &d.items[0] else {
            panic!()
        };
        let st = &s.rules[0].statements;
        assert_eq!(st.len(), 5);
        let Statement::Relation(r) = &st[2] else {
            panic!()
        };
        assert!(r.from.is_none());
        assert_eq!(r.kind, RelationKind::During);
        assert_eq!(r.bounds.len(), 2);
        let Statement::Relation(r) = &st[3] else {
            panic!()
        };
        assert_eq!(r.kind, RelationKind::BeforeStart);
        let Statement::Relation(r) = &st[4] else {
            panic!()
        };
        assert_eq!(r.kind, RelationKind::MetBy);
        assert!(r.bounds.is_empty());
    }

    #[test]
    fn every_relation_keyword_parses_with_its_bounds() {
        let mut body = String::new();
        for k in RelationKind::ALL {
            let bounds = "[0, +INF] ".repeat(k.grammar_bound_count());
            body.push_str(&format!(
                "a {} {bounds}b;\n{} {bounds}b;\n",
                k.keyword(),
                k.keyword()
            ));
        }
        let text = format!("DOMAIN D {{ SYNCHRONIZE C.t {{ VALUE V() {{ {body} }} }} }}");
        let f = ok(&text);
        let DomainItem::Synchronize(s) = &f.domain.unwrap().items[0] else {
            panic!()
        };
        let kinds: Vec<_> = s.rules[0]
            .statements
            .iter()
            .map(|st| match st {
                Statement::Relation(r) => {
                    assert_eq!(r.bounds.len(), r.kind.grammar_bound_count());
                    r.kind
                }
                _ => panic!("not a relation: {st:?}"),
            })
            .collect();
        let expected: Vec<_> = RelationKind::ALL.iter().flat_map(|&k| [k, k]).collect();
        assert_eq!(kinds, expected);
    }

    #[test]
    fn reports_all_errors_and_keeps_the_rest() {
        let text = "DOMAIN D {\n\
            COMPONENT A {FLEXIBLE t(x)} : T\n\
            COMPONENT B {FLEXIBLE t(x) : T;\n\
            COMP_TYPE SingletonStateVarable S (A())\n\
            COMPONENT C {FLEXIBLE t(x)} : T;\n\
            }";
        let p = parse(text);
        let codes: Vec<_> = p.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, vec!["E0101", "E0100", "E0104"]);
        let d = p.file.domain.unwrap();
        let names: Vec<_> = d
            .items
            .iter()
            .filter_map(|i| match i {
                DomainItem::Component(c) => Some(c.name.text),
                _ => None,
            })
            .collect();
        assert_eq!(names, vec!["A", "C"]);
        assert_eq!(
            p.diagnostics[2].help.as_deref(),
            Some("did you mean `SingletonStateVariable`?")
        );
    }

    #[test]
    fn structural_errors() {
        assert_eq!(codes_of(""), vec!["E0100"]);
        assert_eq!(codes_of("DOMAIN A {} DOMAIN B {}"), vec!["E0109"]);
        assert_eq!(
            codes_of("PROBLEM P (DOMAIN D) {} DOMAIN B {}"),
            vec!["E0109"]
        );
        assert_eq!(codes_of("DOMAIN A {"), vec!["E0102"]);
        assert_eq!(
            codes_of("PROBLEM P (DOMAIN D) { DURING [0,1] [0,1] a; }"),
            vec!["E0110"]
        );
        assert_eq!(
            codes_of("PROBLEM P (DOMAIN D) { a DURNG [0,1] [0,1] b; }"),
            vec!["E0103"]
        );
        assert_eq!(
            codes_of("DOMAIN D { COMP_TYPE ConsumableResource R (1) }"),
            vec!["E0107"]
        );
        assert_eq!(
            codes_of("PROBLEM P (DOMAIN D) { a <fact> C.t.V() AT [0,1] [0,1]; }"),
            vec!["E0108"]
        );
    }

    #[test]
    fn error_cap_counts_the_rest() {
        let text = "PROBLEM P (DOMAIN D) {".to_string() + &"x y z;\n".repeat(500) + "}";
        let p = parse(&text);
        let errors = p.diagnostics.iter().filter(|d| d.is_error()).count();
        assert_eq!(errors, MAX_ERRORS);
        assert_eq!(p.diagnostics.last().unwrap().code, codes::TOO_MANY_ERRORS);
    }
}
