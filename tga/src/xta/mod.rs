//! UPPAAL textual format `.xta`: reading (UPPAAL 4 syntax, and UPPAAL 3 syntax as in
//! `process … { state …; init …; trans a -u-> b { guard …; assign x := 0; }; }`) and writing
//! (UPPAAL 4 syntax, `-u->` for uncontrollable edges).
//!
//! ```
//! let src = "clock x; process P() { state a { x <= 2 }, b; init a; trans a -u-> b { guard x >= 1; assign x := 0; }; } system P;";
//! let sys = tga::xta::parse(src, "m.xta").unwrap();
//! assert!(!sys.templates[0].edges[0].controllable);
//! assert_eq!(tga::xta::parse(&tga::xta::print(&sys), "again.xta").unwrap(), sys);
//! ```

pub(crate) mod lexer;
pub(crate) mod parser;

use crate::model::{comma_list, LocationKind, System, Template};
use std::fmt::Write;

/// A syntax error at a position of a file, or a construct of the UPPAAL language that keen
/// recognises but does not support (`unsupported` names it).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.render())]
pub struct ParseError {
    pub file: String,
    pub line: u32,
    pub col: u32,
    pub expected: String,
    pub found: String,
    /// For a recognised but unsupported feature: the message naming it, e.g. "clock rates are
    /// not supported (hybrid automata)". `expected` and `found` are then empty.
    pub unsupported: Option<String>,
}

impl ParseError {
    pub(crate) fn new(file: &str, line: u32, col: u32, expected: &str, found: &str) -> ParseError {
        ParseError {
            file: file.to_string(),
            line,
            col,
            expected: expected.to_string(),
            found: found.to_string(),
            unsupported: None,
        }
    }

    /// The refusal of a feature keen does not support, named by `message`.
    pub(crate) fn unsupported(file: &str, line: u32, col: u32, message: &str) -> ParseError {
        ParseError {
            unsupported: Some(message.to_string()),
            ..ParseError::new(file, line, col, "", "")
        }
    }

    fn render(&self) -> String {
        match &self.unsupported {
            Some(m) => format!("{}: {m}, at {}:{}", self.file, self.line, self.col),
            None => format!(
                "{}:{}:{}: expected {}, found {}",
                self.file, self.line, self.col, self.expected, self.found
            ),
        }
    }
}

/// Parses `.xta` text; `file` names it in errors.
pub fn parse(src: &str, file: &str) -> Result<System, ParseError> {
    parser::parse_xta(src, file)
}

/// Parses one expression (a guard, an invariant, an update).
pub fn parse_expr(src: &str, file: &str) -> Result<crate::expr::Expr, ParseError> {
    let mut typedefs = parser::Known::default();
    let mut p = parser::Parser::new(src, file, 1, 1, &mut typedefs)?;
    let e = p.expr()?;
    p.expect_eof()?;
    Ok(e)
}

/// Prints a system as UPPAAL 4 `.xta` text.
pub fn print(sys: &System) -> String {
    let mut out = String::new();
    for d in &sys.declarations {
        let _ = writeln!(out, "{d}");
    }
    for t in &sys.templates {
        out.push('\n');
        print_template(t, &mut out);
    }
    out.push('\n');
    print_system_part(sys, &mut out);
    out
}

/// The instantiations and the `system` line.
pub(crate) fn print_system_part(sys: &System, out: &mut String) {
    for i in &sys.instantiations {
        let _ = writeln!(out, "{} = {}({});", i.name, i.template, comma_list(&i.args));
    }
    let _ = writeln!(out, "system {};", sys.processes.join(", "));
}

fn print_template(t: &Template, out: &mut String) {
    let _ = writeln!(out, "process {}({})\n{{", t.name, comma_list(&t.params));
    for d in &t.declarations {
        let _ = writeln!(out, "{d}");
    }
    out.push_str("state\n");
    for (k, l) in t.locations.iter().enumerate() {
        let sep = if k + 1 == t.locations.len() { ";" } else { "," };
        match &l.invariant {
            Some(inv) => {
                let _ = writeln!(out, "    {} {{ {inv} }}{sep}", l.name);
            }
            None => {
                let _ = writeln!(out, "    {}{sep}", l.name);
            }
        }
    }
    for (kind, word) in [
        (LocationKind::Committed, "commit"),
        (LocationKind::Urgent, "urgent"),
    ] {
        let names: Vec<&str> = t
            .locations
            .iter()
            .filter(|l| l.kind == kind)
            .map(|l| l.name.as_str())
            .collect();
        if !names.is_empty() {
            let _ = writeln!(out, "{word} {};", names.join(", "));
        }
    }
    let _ = writeln!(out, "init {};", t.init);
    if !t.edges.is_empty() {
        out.push_str("trans\n");
        for (k, e) in t.edges.iter().enumerate() {
            let arrow = if e.controllable { "->" } else { "-u->" };
            let _ = write!(out, "    {} {arrow} {} {{", e.source, e.target);
            if !e.select.is_empty() {
                let _ = write!(out, " select {};", comma_list(&e.select));
            }
            if let Some(g) = &e.guard {
                let _ = write!(out, " guard {g};");
            }
            if let Some(s) = &e.sync {
                let _ = write!(out, " sync {s};");
            }
            if !e.updates.is_empty() {
                let _ = write!(out, " assign {};", comma_list(&e.updates));
            }
            let sep = if k + 1 == t.edges.len() { ";" } else { "," };
            let _ = writeln!(out, " }}{sep}");
        }
    }
    out.push_str("}\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_carry_position_and_expectation() {
        let e = parse(
            "clock x;\nprocess P() { state a; init a; trans a => b {}; }\nsystem P;",
            "m.xta",
        )
        .unwrap_err();
        assert_eq!((e.file.as_str(), e.line, e.col), ("m.xta", 2, 40));
        assert!(e.expected.contains("->"), "{e}");
    }

    #[test]
    fn keyword_operators_bind_weaker_than_c_operators() {
        let s = parse(
            "int a; int b; int c; process P() { state l { a || b and c }; init l; } system P;",
            "m",
        )
        .unwrap();
        let inv = s.templates[0].locations[0].invariant.as_ref().unwrap();
        assert_eq!(inv.to_string(), "(a || b) && c");
    }
}
