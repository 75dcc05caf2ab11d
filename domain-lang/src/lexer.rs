//! Lexer for DDL.3 / PDL: turns text into a list of [`Token`]s covering every non-blank byte.
//!
//! Whitespace (and a leading byte-order mark) is not a token: it is the gaps between tokens.
//! Comments are tokens of kind [`TokenKind::LineComment`] / [`TokenKind::BlockComment`], so a
//! consumer can recover all trivia. The lexer never fails: a byte it cannot place becomes an [`TokenKind::Unknown`]
//! token plus a diagnostic, and it runs in one pass over the bytes.
//!
//! Decisions beyond the original ANTLR grammar (`ddl3.g`):
//! - Keywords are not separate token kinds: `DOMAIN`, `MET-BY`, `INF`, … are
//!   [`TokenKind::Ident`]s and the parser looks at their text, so a name may coincide with a
//!   keyword where the grammar is unambiguous.
//! - A `-` continues a name only when followed by a name character (`GOAC-Problem`,
//!   `CONTAINS-START`), and continues a `?variable` only when followed by a letter or `_`,
//!   so `?y-3` is `?y - 3` (the ANTLR lexer would read the variable `?y-3`).
//! - Signs are separate tokens; the parser joins `-` `5` into a signed number.
//!
//! Codes: `E0001` unknown character, `E0002` unterminated block comment.

use crate::diagnostic::{Diagnostic, Span};
use serde::Serialize;

/// Kinds of tokens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum TokenKind {
    /// A name or keyword: `[A-Za-z_][A-Za-z0-9_@-]*` (see the module doc for `-`).
    Ident,
    /// `?name`.
    Var,
    /// Decimal digits (any length).
    Int,
    /// `{`
    LBrace,
    /// `}`
    RBrace,
    /// `(`
    LParen,
    /// `)`
    RParen,
    /// `[`
    LBracket,
    /// `]`
    RBracket,
    /// `<`
    Lt,
    /// `>`
    Gt,
    /// `<=`
    Le,
    /// `>=`
    Ge,
    /// `,`
    Comma,
    /// `;`
    Semi,
    /// `:`
    Colon,
    /// `.`
    Dot,
    /// `=`
    Eq,
    /// `!=`
    Ne,
    /// `!` (a flag)
    Bang,
    /// `?` not followed by a name (a flag)
    Question,
    /// `*`
    Star,
    /// `+`
    Plus,
    /// `-`
    Minus,
    /// `// …` up to (not including) the line end.
    LineComment,
    /// `/* … */`, or to the end of the text when unterminated.
    BlockComment,
    /// A run of characters that start no token.
    Unknown,
}

impl TokenKind {
    /// Comments: tokens the parser skips.
    pub const fn is_trivia(self) -> bool {
        matches!(self, TokenKind::LineComment | TokenKind::BlockComment)
    }

    /// How the kind is named in "expected …" messages.
    pub const fn describe(self) -> &'static str {
        match self {
            TokenKind::Ident => "a name",
            TokenKind::Var => "a `?variable`",
            TokenKind::Int => "a number",
            TokenKind::LBrace => "`{`",
            TokenKind::RBrace => "`}`",
            TokenKind::LParen => "`(`",
            TokenKind::RParen => "`)`",
            TokenKind::LBracket => "`[`",
            TokenKind::RBracket => "`]`",
            TokenKind::Lt => "`<`",
            TokenKind::Gt => "`>`",
            TokenKind::Le => "`<=`",
            TokenKind::Ge => "`>=`",
            TokenKind::Comma => "`,`",
            TokenKind::Semi => "`;`",
            TokenKind::Colon => "`:`",
            TokenKind::Dot => "`.`",
            TokenKind::Eq => "`=`",
            TokenKind::Ne => "`!=`",
            TokenKind::Bang => "`!`",
            TokenKind::Question => "`?`",
            TokenKind::Star => "`*`",
            TokenKind::Plus => "`+`",
            TokenKind::Minus => "`-`",
            TokenKind::LineComment | TokenKind::BlockComment => "a comment",
            TokenKind::Unknown => "an unknown character",
        }
    }
}

/// A token: its kind and where it is. Its text is `span.text(source)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Token {
    /// Kind.
    pub kind: TokenKind,
    /// Bytes covered.
    pub span: Span,
}

/// The no-break space, white space with a warning ([`codes::NO_BREAK_SPACE`]).
const NBSP: char = '\u{00A0}';

/// The UTF-8 byte-order mark, skipped at the start of a text like whitespace.
pub const BOM: &str = "\u{FEFF}";

/// Lexical diagnostic codes.
pub mod codes {
    /// A character that starts no token.
    pub const UNKNOWN_CHARACTER: &str = "E0001";
    /// `/*` without `*/`.
    pub const UNTERMINATED_COMMENT: &str = "E0002";
    /// A no-break space (U+00A0) between tokens, read as white space as PLATINUm's lexer does.
    pub const NO_BREAK_SPACE: &str = "W0001";
}

/// Byte classes of the lexer's dispatch table.
const SPACE: u8 = 1;
const NAME_START: u8 = 2;
const DIGIT: u8 = 3;
const QUESTION: u8 = 4;
const SLASH: u8 = 5;
const CMP: u8 = 6;
const SINGLE: u8 = 7;

/// The class of every byte (0: starts no token).
const CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        t[b] = match c {
            b' ' | b'\t' | b'\n' | b'\r' | b'\x0c' => SPACE,
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => NAME_START,
            b'0'..=b'9' => DIGIT,
            b'?' => QUESTION,
            b'/' => SLASH,
            b'<' | b'>' | b'!' => CMP,
            b'{' | b'}' | b'(' | b')' | b'[' | b']' | b',' | b';' | b':' | b'.' | b'=' | b'*'
            | b'+' | b'-' => SINGLE,
            _ => 0,
        };
        b += 1;
    }
    t
};

/// The token of every byte of class `SINGLE` (a table: one load instead of a dispatch).
const SINGLE_KIND: [TokenKind; 256] = {
    let mut t = [TokenKind::Unknown; 256];
    t[b'{' as usize] = TokenKind::LBrace;
    t[b'}' as usize] = TokenKind::RBrace;
    t[b'(' as usize] = TokenKind::LParen;
    t[b')' as usize] = TokenKind::RParen;
    t[b'[' as usize] = TokenKind::LBracket;
    t[b']' as usize] = TokenKind::RBracket;
    t[b',' as usize] = TokenKind::Comma;
    t[b';' as usize] = TokenKind::Semi;
    t[b':' as usize] = TokenKind::Colon;
    t[b'.' as usize] = TokenKind::Dot;
    t[b'=' as usize] = TokenKind::Eq;
    t[b'*' as usize] = TokenKind::Star;
    t[b'+' as usize] = TokenKind::Plus;
    t[b'-' as usize] = TokenKind::Minus;
    t
};

/// Whether a byte continues a name: `[A-Za-z0-9_@]`.
const NAME_CHAR: [bool; 256] = {
    let mut t = [false; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        t[b] = c.is_ascii_alphanumeric() || c == b'_' || c == b'@';
        b += 1;
    }
    t
};

const fn is_name_start(b: u8) -> bool {
    CLASS[b as usize] == NAME_START
}

const fn is_name_char(b: u8) -> bool {
    NAME_CHAR[b as usize]
}

/// The end of the name (or `?variable`) whose characters continue at `i`: a `-` continues
/// it only when followed by a character `continues` accepts.
fn name_end(bytes: &[u8], mut i: usize, continues: fn(u8) -> bool) -> usize {
    let n = bytes.len();
    loop {
        while i < n && is_name_char(bytes[i]) {
            i += 1;
        }
        if i + 1 < n && bytes[i] == b'-' && continues(bytes[i + 1]) {
            i += 2;
        } else {
            return i;
        }
    }
}

/// Keywords the parser dispatches on, recognized once per name token so the parser
/// compares a byte instead of text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Keyword {
    /// Not a keyword the parser looks for.
    None,
    Domain,
    Problem,
    TemporalModule,
    ParType,
    CompType,
    Component,
    Synchronize,
    Value,
    Inf,
    At,
    /// A relation keyword (`MEETS` is also the keyword of a value's successor block).
    Relation(crate::ast::RelationKind),
}

impl Keyword {
    /// The keyword a name is.
    pub(crate) fn of(name: &str) -> Keyword {
        // Keywords are upper case with `_` or `-`; most names fail this on their first bytes.
        if !name
            .bytes()
            .all(|b| b.is_ascii_uppercase() || b == b'_' || b == b'-')
        {
            return Keyword::None;
        }
        match name {
            "DOMAIN" => Keyword::Domain,
            "PROBLEM" => Keyword::Problem,
            "TEMPORAL_MODULE" => Keyword::TemporalModule,
            "PAR_TYPE" => Keyword::ParType,
            "COMP_TYPE" => Keyword::CompType,
            "COMPONENT" => Keyword::Component,
            "SYNCHRONIZE" => Keyword::Synchronize,
            "VALUE" => Keyword::Value,
            "INF" => Keyword::Inf,
            "AT" => Keyword::At,
            _ => crate::ast::RelationKind::from_keyword(name)
                .map_or(Keyword::None, Keyword::Relation),
        }
    }
}

/// A token the grammar sees (no comment, no unknown character), with its keyword.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct GrammarToken {
    pub(crate) kind: TokenKind,
    pub(crate) keyword: Keyword,
    pub(crate) span: Span,
}

/// Lex `text`. Appends lexical diagnostics to `diagnostics`.
///
/// Texts longer than `u32::MAX` bytes are lexed up to that length only (spans are `u32`).
pub fn lex(text: &str, diagnostics: &mut Vec<Diagnostic>) -> Vec<Token> {
    let mut tokens = Vec::new();
    lex_into::<false>(text, diagnostics, &mut tokens, &mut Vec::new());
    tokens
}

/// [`lex`] for the parser, in one pass: the tokens the grammar sees, and apart from them
/// the others (comments, unknown characters). The two lists merged by position are what
/// [`lex`] returns; keeping them apart spares the parser one list entry per token.
pub(crate) fn lex_for_parser(
    text: &str,
    diagnostics: &mut Vec<Diagnostic>,
) -> (Vec<GrammarToken>, Vec<Token>) {
    let mut trivia = Vec::new();
    let mut grammar = Vec::new();
    lex_into::<true>(text, diagnostics, &mut trivia, &mut grammar);
    (grammar, trivia)
}

/// Lex into `tokens`; when `GRAMMAR` (a constant, so the plain lexer pays nothing for it),
/// the tokens the grammar sees go into `grammar` instead.
fn lex_into<const GRAMMAR: bool>(
    text: &str,
    diagnostics: &mut Vec<Diagnostic>,
    tokens: &mut Vec<Token>,
    grammar: &mut Vec<GrammarToken>,
) {
    let bytes = &text.as_bytes()[..text.len().min(u32::MAX as usize)];
    let n = bytes.len();
    // Real files have one token per 2 (dense generated domains) to 4 bytes. Reserving for
    // one per 2 avoids regrowing (copying megabytes) on large inputs; the pages of a large
    // reservation that are never written cost nothing.
    if GRAMMAR {
        grammar.reserve(n / 2 + 1);
    } else {
        tokens.reserve(n / 2 + 1);
    }
    // A byte-order mark, as some editors write, is not content.
    let mut i = if bytes.starts_with(BOM.as_bytes()) {
        BOM.len()
    } else {
        0
    };
    while i < n {
        let b = bytes[i];
        let start = i;
        let class = CLASS[b as usize];
        if class == SPACE {
            i += 1;
            while i < n && CLASS[bytes[i] as usize] == SPACE {
                i += 1;
            }
            continue;
        }
        let kind = match class {
            NAME_START => {
                i = name_end(bytes, i + 1, is_name_char);
                TokenKind::Ident
            }
            QUESTION if i + 1 < n && is_name_start(bytes[i + 1]) => {
                i = name_end(bytes, i + 2, is_name_start);
                TokenKind::Var
            }
            QUESTION => {
                i += 1;
                TokenKind::Question
            }
            DIGIT => {
                i += 1;
                while i < n && bytes[i].is_ascii_digit() {
                    i += 1;
                }
                TokenKind::Int
            }
            SLASH if i + 1 < n && bytes[i + 1] == b'/' => {
                i += bytes[i..]
                    .iter()
                    .position(|&c| c == b'\n' || c == b'\r')
                    .unwrap_or(n - i);
                TokenKind::LineComment
            }
            SLASH if i + 1 < n && bytes[i + 1] == b'*' => {
                match bytes[i + 2..].windows(2).position(|w| w == b"*/") {
                    Some(k) => i += 2 + k + 2,
                    None => {
                        i = n;
                        diagnostics.push(
                            Diagnostic::error(
                                codes::UNTERMINATED_COMMENT,
                                "unterminated block comment",
                                Span::new(start as u32, start as u32 + 2),
                            )
                            .with_label("this `/*` has no matching `*/`"),
                        );
                    }
                }
                TokenKind::BlockComment
            }
            CMP => {
                let eq = i + 1 < n && bytes[i + 1] == b'=';
                i += 1 + usize::from(eq);
                match (b, eq) {
                    (b'<', false) => TokenKind::Lt,
                    (b'<', true) => TokenKind::Le,
                    (b'>', false) => TokenKind::Gt,
                    (b'>', true) => TokenKind::Ge,
                    (_, false) => TokenKind::Bang,
                    (_, true) => TokenKind::Ne,
                }
            }
            SINGLE => {
                i += 1;
                SINGLE_KIND[b as usize]
            }
            _ if text[i..].starts_with(NBSP) => {
                // Editors slip these in (one authors' GOAC problem has one); PLATINUm's ANTLR
                // lexer recovers by skipping them. One warning per run of blanks holding one.
                i += NBSP.len_utf8();
                while i < n {
                    if CLASS[bytes[i] as usize] == SPACE {
                        i += 1;
                    } else if text[i..].starts_with(NBSP) {
                        i += NBSP.len_utf8();
                    } else {
                        break;
                    }
                }
                diagnostics.push(
                    Diagnostic::warning(
                        codes::NO_BREAK_SPACE,
                        "no-break space (U+00A0) read as white space",
                        Span::new(start as u32, i as u32),
                    )
                    .with_label("not an ordinary space"),
                );
                continue;
            }
            _ => {
                i = unknown_end(text, bytes, i);
                unknown(text, start, i, tokens, diagnostics);
                continue;
            }
        };
        let span = Span::new(start as u32, i as u32);
        if !GRAMMAR || kind.is_trivia() {
            tokens.push(Token { kind, span });
        } else {
            let keyword = if kind == TokenKind::Ident {
                Keyword::of(&text[start..i])
            } else {
                Keyword::None
            };
            grammar.push(GrammarToken {
                kind,
                keyword,
                span,
            });
        }
    }
}

/// The end of the run of characters from `i` that start no token (a `/` starting no
/// comment included) and are not blanks.
fn unknown_end(text: &str, bytes: &[u8], mut i: usize) -> usize {
    let n = bytes.len();
    while i < n {
        match CLASS[bytes[i] as usize] {
            0 => {}
            SLASH if !(i + 1 < n && matches!(bytes[i + 1], b'/' | b'*')) => {}
            _ => break,
        }
        // One whole character (spans never cut one).
        i += text[i..].chars().next().map_or(1, char::len_utf8);
    }
    i.min(n)
}

/// Report the unknown characters `start..end` as one token and one diagnostic.
fn unknown(
    text: &str,
    start: usize,
    end: usize,
    tokens: &mut Vec<Token>,
    diagnostics: &mut Vec<Diagnostic>,
) {
    let span = Span::new(start as u32, end as u32);
    tokens.push(Token {
        kind: TokenKind::Unknown,
        span,
    });
    let shown = &text[start..end];
    let msg = if shown.chars().count() == 1 {
        format!("unknown character `{}`", shown.escape_debug())
    } else {
        format!(
            "unknown characters `{}`",
            truncate(shown, 20).escape_debug()
        )
    };
    diagnostics.push(
        Diagnostic::error(codes::UNKNOWN_CHARACTER, msg, span)
            .with_label("not part of the DDL.3 language"),
    );
}

/// At most `max` characters of `s`, with `…` when cut.
fn truncate(s: &str, max: usize) -> String {
    let mut out: String = s.chars().take(max).collect();
    if s.chars().nth(max).is_some() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_single_byte_token_has_its_kind() {
        for b in 0..=255u8 {
            let single = CLASS[b as usize] == SINGLE;
            assert_eq!(single, SINGLE_KIND[b as usize] != TokenKind::Unknown, "{b}");
        }
    }

    fn kinds(text: &str) -> Vec<(TokenKind, &str)> {
        let mut d = Vec::new();
        lex(text, &mut d)
            .into_iter()
            .map(|t| (t.kind, t.span.text(text)))
            .collect()
    }

    #[test]
    fn hyphenated_names_and_variables() {
        use TokenKind::*;
        assert_eq!(
            kinds("MET-BY CONTAINS-START GOAC-Problem a- ?y-3 ?a-b x-1"),
            vec![
                (Ident, "MET-BY"),
                (Ident, "CONTAINS-START"),
                (Ident, "GOAC-Problem"),
                (Ident, "a"),
                (Minus, "-"),
                (Var, "?y"),
                (Minus, "-"),
                (Int, "3"),
                (Var, "?a-b"),
                (Ident, "x-1"),
            ]
        );
    }

    #[test]
    fn flags_and_operators() {
        use TokenKind::*;
        assert_eq!(
            kinds("<?> <!> <goal,!> != <= >= < > ?= *+"),
            vec![
                (Lt, "<"),
                (Question, "?"),
                (Gt, ">"),
                (Lt, "<"),
                (Bang, "!"),
                (Gt, ">"),
                (Lt, "<"),
                (Ident, "goal"),
                (Comma, ","),
                (Bang, "!"),
                (Gt, ">"),
                (Ne, "!="),
                (Le, "<="),
                (Ge, ">="),
                (Lt, "<"),
                (Gt, ">"),
                (Question, "?"),
                (Eq, "="),
                (Star, "*"),
                (Plus, "+"),
            ]
        );
    }

    #[test]
    fn comments_numbers_and_unknowns() {
        use TokenKind::*;
        let mut d = Vec::new();
        let text = "// c\n12345678901234567890123 /* b\n */ é€ # +INF";
        let toks: Vec<_> = lex(text, &mut d)
            .into_iter()
            .map(|t| (t.kind, t.span.text(text)))
            .collect();
        assert_eq!(
            toks,
            vec![
                (LineComment, "// c"),
                (Int, "12345678901234567890123"),
                (BlockComment, "/* b\n */"),
                (Unknown, "é€"),
                (Unknown, "#"),
                (Plus, "+"),
                (Ident, "INF"),
            ]
        );
        assert_eq!(d.len(), 2);
        assert!(d.iter().all(|d| d.code == codes::UNKNOWN_CHARACTER));
    }

    #[test]
    fn leading_byte_order_mark_is_skipped() {
        let mut d = Vec::new();
        let toks = lex("\u{FEFF}DOMAIN \u{FEFF}", &mut d);
        assert_eq!(toks[0].span, Span::new(3, 9));
        // Elsewhere it is an unknown character.
        assert_eq!(toks[1].kind, TokenKind::Unknown);
        assert_eq!(d.len(), 1);
    }

    #[test]
    fn unterminated_block_comment_is_an_error_and_ends() {
        let mut d = Vec::new();
        let toks = lex("a /* never closed *", &mut d);
        assert_eq!(toks.len(), 2);
        assert_eq!(toks[1].kind, TokenKind::BlockComment);
        assert_eq!(toks[1].span.end, 19);
        assert_eq!(d[0].code, codes::UNTERMINATED_COMMENT);
    }
}
