//! Tokens of the UPPAAL textual languages (`.xta`, labels of `.xml`, `.q`).

use super::ParseError;

/// A token kind. Keywords are identifiers; the parser recognises them by text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Tok {
    Ident(String),
    Int(i64),
    /// A literal with a fraction or exponent (`3.0`, `1e-3`): doubles, refused by the parser.
    Float(String),
    /// A string literal (`import "lib.so"`): external functions, refused by the parser.
    Str(String),
    /// Punctuation and operators, by their text (`->`, `-u->`, `:=`, `<=`, `{`, …).
    Punct(&'static str),
    Eof,
}

/// A token with its position (1-based line and column, in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Token {
    pub tok: Tok,
    pub line: u32,
    pub col: u32,
}

// Longest first, so `<<=` wins over `<<` and `<`.
const PUNCTS: &[&str] = &[
    "-u->", "<<=", ">>=", "-->", "->", ":=", "==", "!=", "<=", ">=", "&&", "||", "++", "--", "+=",
    "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<", ">>", "**", "{", "}", "(", ")", "[", "]", ";",
    ",", ":", ".", "?", "!", "=", "<", ">", "+", "-", "*", "/", "%", "&", "|", "^", "'", "#",
];

/// Splits `src` into tokens. `line0`/`col0` give the position of `src`'s first character in
/// its file (labels of `.xml` files start mid-file).
pub fn lex(src: &str, file: &str, line0: u32, col0: u32) -> Result<Vec<Token>, ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let (mut line, mut col) = (line0, col0);
    let mut k = 0;
    let advance = |k: &mut usize, line: &mut u32, col: &mut u32, n: usize| {
        for _ in 0..n {
            if chars[*k] == '\n' {
                *line += 1;
                *col = 1;
            } else {
                *col += 1;
            }
            *k += 1;
        }
    };
    while k < chars.len() {
        let c = chars[k];
        if c.is_whitespace() {
            advance(&mut k, &mut line, &mut col, 1);
            continue;
        }
        if c == '/' && chars.get(k + 1) == Some(&'/') {
            while k < chars.len() && chars[k] != '\n' {
                advance(&mut k, &mut line, &mut col, 1);
            }
            continue;
        }
        if c == '/' && chars.get(k + 1) == Some(&'*') {
            let (l, cl) = (line, col);
            advance(&mut k, &mut line, &mut col, 2);
            loop {
                if k >= chars.len() {
                    return Err(ParseError::new(
                        file,
                        l,
                        cl,
                        "end of comment `*/`",
                        "end of input",
                    ));
                }
                if chars[k] == '*' && chars.get(k + 1) == Some(&'/') {
                    advance(&mut k, &mut line, &mut col, 2);
                    break;
                }
                advance(&mut k, &mut line, &mut col, 1);
            }
            continue;
        }
        let (tl, tc) = (line, col);
        if c.is_ascii_alphabetic() || c == '_' {
            let start = k;
            while k < chars.len() && (chars[k].is_ascii_alphanumeric() || chars[k] == '_') {
                k += 1;
            }
            col += (k - start) as u32;
            let word: String = chars[start..k].iter().collect();
            out.push(Token {
                tok: Tok::Ident(word),
                line: tl,
                col: tc,
            });
            continue;
        }
        if c.is_ascii_digit() {
            let start = k;
            while k < chars.len() && chars[k].is_ascii_digit() {
                k += 1;
            }
            // `3.0`, `1e5`, `2.5e-3`: a double literal (one token, so the refusal names it).
            let is_digit = |k: usize| chars.get(k).is_some_and(|c| c.is_ascii_digit());
            let mut float = false;
            if chars.get(k) == Some(&'.') && is_digit(k + 1) {
                float = true;
                k += 1;
                while is_digit(k) {
                    k += 1;
                }
            }
            if matches!(chars.get(k), Some('e' | 'E')) {
                let sign = usize::from(matches!(chars.get(k + 1), Some('+' | '-')));
                if is_digit(k + 1 + sign) {
                    float = true;
                    k += 1 + sign;
                    while is_digit(k) {
                        k += 1;
                    }
                }
            }
            col += (k - start) as u32;
            let text: String = chars[start..k].iter().collect();
            if float {
                out.push(Token {
                    tok: Tok::Float(text),
                    line: tl,
                    col: tc,
                });
                continue;
            }
            let v: i64 = text.parse().map_err(|_| {
                ParseError::new(file, tl, tc, "an integer that fits in 64 bits", &text)
            })?;
            out.push(Token {
                tok: Tok::Int(v),
                line: tl,
                col: tc,
            });
            continue;
        }
        if c == '"' {
            let start = k + 1;
            let mut j = start;
            while j < chars.len() && chars[j] != '"' && chars[j] != '\n' {
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                return Err(ParseError::new(
                    file,
                    tl,
                    tc,
                    "the end of the string `\"`",
                    "end of line",
                ));
            }
            let text: String = chars[start..j].iter().collect();
            let n = j + 1 - k;
            advance(&mut k, &mut line, &mut col, n);
            out.push(Token {
                tok: Tok::Str(text),
                line: tl,
                col: tc,
            });
            continue;
        }
        let rest = &chars[k..];
        let p = PUNCTS.iter().find(|p| {
            let pc: Vec<char> = p.chars().collect();
            rest.len() >= pc.len() && rest[..pc.len()] == pc[..]
        });
        match p {
            Some(p) => {
                advance(&mut k, &mut line, &mut col, p.len());
                out.push(Token {
                    tok: Tok::Punct(p),
                    line: tl,
                    col: tc,
                });
            }
            None => {
                return Err(ParseError::new(
                    file,
                    tl,
                    tc,
                    "a token",
                    &format!("character `{c}`"),
                ));
            }
        }
    }
    out.push(Token {
        tok: Tok::Eof,
        line,
        col,
    });
    Ok(out)
}

impl std::fmt::Display for Tok {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tok::Ident(s) => write!(f, "`{s}`"),
            Tok::Int(v) => write!(f, "`{v}`"),
            Tok::Float(v) => write!(f, "`{v}`"),
            Tok::Str(v) => write!(f, "string \"{v}\""),
            Tok::Punct(p) => write!(f, "`{p}`"),
            Tok::Eof => write!(f, "end of input"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexes_uncontrollable_arrows_and_positions() {
        let t = lex("a -u-> b\n  x<=5 // c\n/* d */ y", "f", 1, 1).unwrap();
        let kinds: Vec<String> = t.iter().map(|t| t.tok.to_string()).collect();
        assert_eq!(
            kinds,
            [
                "`a`",
                "`-u->`",
                "`b`",
                "`x`",
                "`<=`",
                "`5`",
                "`y`",
                "end of input"
            ]
        );
        assert_eq!((t[3].line, t[3].col), (2, 3));
        assert_eq!((t[6].line, t[6].col), (3, 9));
    }

    #[test]
    fn unterminated_comment_is_an_error() {
        let e = lex("/* x", "f.xta", 1, 1).unwrap_err();
        assert_eq!((e.line, e.col), (1, 1));
    }
}
