//! Colour for the command line's text: `--color auto|always|never`, `NO_COLOR`, and the
//! painting of rendered diagnostics.
//!
//! The library renders diagnostics as plain rustc-style text (deterministic, the same in a
//! file, a pipe or a test); colour is the terminal's concern, so it is added here, on the way
//! out, by reading that layout back: the `error[E0209]: …` heading, the `--> file:line:col`
//! arrow, the `|` gutter, the `^^^` underline and the `= help:` / `= note:` lines. Anything
//! else passes through unchanged, so JSON and DDL output are never painted, and a source line
//! quoted in a diagnostic is never read as a heading (it always follows a line number).

use std::ffi::OsStr;

/// `--color`: when to colour the output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorChoice {
    /// Colour when the stream is a terminal, `NO_COLOR` is unset (or empty) and `TERM` is not
    /// `dumb`.
    #[default]
    Auto,
    /// Always colour, even into a pipe or a file, and whatever `NO_COLOR` says (an explicit
    /// flag overrides the environment, as no-color.org asks).
    Always,
    /// Never colour.
    Never,
}

impl ColorChoice {
    /// Whether a stream is coloured, given whether it is a terminal and the environment's
    /// `NO_COLOR` and `TERM` (passed in, so that the rule is a pure function).
    pub fn enabled(
        self,
        is_terminal: bool,
        no_color: Option<&OsStr>,
        term: Option<&OsStr>,
    ) -> bool {
        match self {
            ColorChoice::Always => true,
            ColorChoice::Never => false,
            ColorChoice::Auto => {
                is_terminal
                    && no_color.is_none_or(OsStr::is_empty)
                    && term != Some(OsStr::new("dumb"))
            }
        }
    }
}

impl ColorChoice {
    /// The `--color` of a command line, read before clap parses it, so that clap's own help
    /// and usage errors follow the flag too; `Auto` when absent or not a valid value (clap
    /// then reports it). Stops at `--`, after which nothing is a flag.
    pub fn from_args(args: impl IntoIterator<Item = std::ffi::OsString>) -> ColorChoice {
        use clap::ValueEnum;
        let mut choice = ColorChoice::Auto;
        let mut args = args.into_iter().skip(1);
        while let Some(arg) = args.next() {
            let value = match arg.to_str() {
                Some("--") => break,
                Some("--color") => args.next(),
                Some(a) => a.strip_prefix("--color=").map(Into::into),
                None => None,
            };
            if let Some(v) = value.as_ref().and_then(|v| v.to_str()) {
                choice = ColorChoice::from_str(v, false).unwrap_or(ColorChoice::Auto);
            }
        }
        choice
    }

    /// The same choice for clap's help and errors (clap reads `NO_COLOR` in its own auto).
    pub fn for_clap(self) -> clap::ColorChoice {
        match self {
            ColorChoice::Auto => clap::ColorChoice::Auto,
            ColorChoice::Always => clap::ColorChoice::Always,
            ColorChoice::Never => clap::ColorChoice::Never,
        }
    }
}

const RESET: &str = "\x1b[0m";
const BOLD: &str = "\x1b[1m";
const RED: &str = "\x1b[1;31m";
const YELLOW: &str = "\x1b[1;33m";
const GREEN: &str = "\x1b[1;32m";
const CYAN: &str = "\x1b[1;36m";
const BLUE: &str = "\x1b[1;34m";

/// The colour of a heading's severity word, rustc's: errors red, warnings yellow, notes
/// green, help cyan.
fn severity_colour(word: &str) -> Option<&'static str> {
    match word {
        "error" => Some(RED),
        "warning" => Some(YELLOW),
        "note" => Some(GREEN),
        "help" => Some(CYAN),
        _ => None,
    }
}

/// A heading: `error[E0209]: message`, `error: message`, `warning[W0405]: …`. Returns the
/// severity word and the length of the label (`error[E0209]`).
fn heading(line: &str) -> Option<(&str, usize)> {
    let word_end = line.find(|c: char| !c.is_ascii_lowercase())?;
    let word = &line[..word_end];
    severity_colour(word)?;
    let rest = &line[word_end..];
    let label_len = if rest.starts_with(':') {
        word_end
    } else if let Some(code) = rest.strip_prefix('[') {
        let close = code.find(']')?;
        let inner = &code[..close];
        if inner.is_empty() || !inner.bytes().all(|b| b.is_ascii_alphanumeric()) {
            return None;
        }
        if !code[close + 1..].starts_with(':') {
            return None;
        }
        word_end + 1 + close + 1
    } else {
        return None;
    };
    Some((word, label_len))
}

/// Paints the diagnostics in `text` (see the module docs); the text is unchanged otherwise.
pub fn paint(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    // The colour of the current diagnostic's primary underline: its heading's.
    let mut primary = RED;
    for line in text.split_inclusive('\n') {
        let (body, newline) = match line.strip_suffix('\n') {
            Some(b) => (b, "\n"),
            None => (line, ""),
        };
        paint_line(&mut out, body, &mut primary);
        out.push_str(newline);
    }
    out
}

fn paint_line(out: &mut String, line: &str, primary: &mut &'static str) {
    if let Some((word, label_len)) = heading(line) {
        let colour = severity_colour(word).unwrap_or(RED);
        *primary = colour;
        let (label, message) = line.split_at(label_len);
        out.push_str(&format!("{colour}{label}{RESET}{BOLD}{message}{RESET}"));
        return;
    }
    // The gutter: spaces, then a line number or nothing, then `-->`, `|` or `=`.
    let indent = line.len() - line.trim_start_matches(' ').len();
    let after_indent = &line[indent..];
    let digits = after_indent.len()
        - after_indent
            .trim_start_matches(|c: char| c.is_ascii_digit())
            .len();
    let rest = &after_indent[digits..];
    if digits == 0 && indent > 0 {
        if let Some(location) = rest.strip_prefix("--> ") {
            out.push_str(&format!("{}{BLUE}-->{RESET} {location}", &line[..indent]));
            return;
        }
        if let Some(underline) = rest.strip_prefix(" |").or_else(|| rest.strip_prefix('|')) {
            let bar_end = line.len() - underline.len();
            out.push_str(&format!(
                "{}{BLUE}{}{RESET}",
                &line[..indent],
                &line[indent..bar_end]
            ));
            paint_underline(out, underline, primary);
            return;
        }
        if let Some(note) = rest.strip_prefix("= ").or_else(|| rest.strip_prefix(" = ")) {
            let eq_end = line.len() - note.len();
            if let Some(colon) = note.find(": ") {
                if severity_colour(&note[..colon]).is_some() {
                    out.push_str(&format!(
                        "{}{BLUE}{}{RESET}{BOLD}{}{RESET}{}",
                        &line[..indent],
                        &line[indent..eq_end],
                        &note[..colon + 1],
                        &note[colon + 1..]
                    ));
                    return;
                }
            }
        }
    }
    if digits > 0 {
        // A quoted source line, `12 | text`: the number and bar only, never the user's text.
        if let Some(source) = rest.strip_prefix(" |") {
            let bar_end = line.len() - source.len();
            out.push_str(&format!(
                "{}{BLUE}{}{RESET}{source}",
                &line[..indent],
                &line[indent..bar_end]
            ));
            return;
        }
    }
    out.push_str(line);
}

/// The part of an underline line after its `|`: `    ^^^^ label` (primary) or `  --- label`.
fn paint_underline(out: &mut String, underline: &str, primary: &str) {
    let marks_start = underline.len() - underline.trim_start_matches(' ').len();
    let marks = &underline[marks_start..];
    let colour = match marks.as_bytes().first() {
        Some(b'^') => primary,
        Some(b'-') => BLUE,
        _ => {
            out.push_str(underline);
            return;
        }
    };
    out.push_str(&format!(
        "{}{colour}{marks}{RESET}",
        &underline[..marks_start]
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_colours_a_terminal_unless_no_color_or_a_dumb_terminal() {
        let a = ColorChoice::Auto;
        assert!(a.enabled(true, None, None));
        assert!(!a.enabled(false, None, None));
        assert!(!a.enabled(true, Some(OsStr::new("1")), None));
        assert!(
            a.enabled(true, Some(OsStr::new("")), None),
            "an empty NO_COLOR is unset"
        );
        assert!(!a.enabled(true, None, Some(OsStr::new("dumb"))));
        assert!(ColorChoice::Always.enabled(false, Some(OsStr::new("1")), None));
        assert!(!ColorChoice::Never.enabled(true, None, None));
    }

    #[test]
    fn the_flag_is_read_before_clap_parses() {
        let read = |args: &[&str]| ColorChoice::from_args(args.iter().map(Into::into));
        assert_eq!(read(&["keen", "check"]), ColorChoice::Auto);
        assert_eq!(
            read(&["keen", "--color", "never", "check"]),
            ColorChoice::Never
        );
        assert_eq!(
            read(&["keen", "check", "--color=always"]),
            ColorChoice::Always
        );
        assert_eq!(
            read(&["keen", "check", "--color", "blue"]),
            ColorChoice::Auto
        );
        assert_eq!(
            read(&["keen", "x", "--", "--color", "never"]),
            ColorChoice::Auto
        );
    }

    #[test]
    fn a_diagnostic_is_painted_and_its_quoted_source_is_not() {
        let text = "error[E0209]: unknown value `Foo`\n  --> d.ddl:2:4\n   |\n 2 | error[E0001]: x\n   |    ^^^ not a value\n   |\n   = help: did you mean `Fo`?\n";
        let painted = paint(text);
        assert!(painted.starts_with("\x1b[1;31merror[E0209]\x1b[0m\x1b[1m: unknown value"));
        assert!(
            painted.contains(" \x1b[1;34m2 |\x1b[0m error[E0001]: x\n"),
            "{painted:?}"
        );
        assert!(
            painted.contains("\x1b[1;31m^^^ not a value\x1b[0m"),
            "{painted:?}"
        );
        assert!(
            painted.contains("\x1b[1mhelp:\x1b[0m did you mean"),
            "{painted:?}"
        );
        // Painting only adds escapes.
        let stripped = painted
            .split('\x1b')
            .enumerate()
            .map(|(i, s)| {
                if i == 0 {
                    s
                } else {
                    &s[s.find('m').unwrap() + 1..]
                }
            })
            .collect::<String>();
        assert_eq!(stripped, text);
    }

    #[test]
    fn json_and_other_text_pass_unchanged() {
        let json = "{\n  \"diagnostics\": [\n    {\n      \"severity\": \"error\"\n    }\n  ]\n}\n";
        assert_eq!(paint(json), json);
        let ddl = "DOMAIN D {\n\tVALUE At() [1, +INF]\n}\n";
        assert_eq!(paint(ddl), ddl);
        let warn = "warning[W0405]: m\n";
        assert!(paint(warn).starts_with("\x1b[1;33mwarning[W0405]\x1b[0m"));
    }
}
