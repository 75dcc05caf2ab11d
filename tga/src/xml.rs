//! UPPAAL `.xml` format (`<nta>`), read with quick-xml and written in the element order
//! UPPAAL's own parser expects: `declaration`, `template`* (`name`, `parameter`,
//! `declaration`, `location`* (`name`, `label kind="invariant"`, `urgent`/`committed`),
//! `init`, `transition`* (`source`, `target`, `label`s of kind `select`, `guard`,
//! `synchronisation`, `assignment`)), `system`, `queries`. Uncontrollable transitions carry
//! `controllable="false"` (UPPAAL-TIGA).
//!
//! Labels are parsed with the `.xta` grammar; errors point at file:line:col of the label text
//! as written (an entity reference such as `&lt;` counts its four characters). Location ids
//! are unique in the whole document, as UPPAAL requires.
//!
//! ```
//! let sys = tga::xta::parse("clock x; process P() { state a { x <= 2 }, b; init a; trans a -u-> b { guard x >= 1; }; } system P;", "m").unwrap();
//! let text = tga::xml::print(&sys, &[]);
//! assert!(text.contains(r#"<transition controllable="false">"#));
//! assert_eq!(tga::xml::parse(&text, "m.xml").unwrap().system, sys);
//! ```

use crate::model::{comma_list, EdgeDecl, LocationDecl, LocationKind, System, Template};
use crate::query::{self, QueryItem};
use crate::xta::parser::{Known, Parser};
use crate::xta::{print_system_part, ParseError};
use quick_xml::escape::escape;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::HashMap;
use std::fmt::Write;

/// A model read from `.xml`: the system and the embedded queries.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct XmlModel {
    pub system: System,
    pub queries: Vec<QueryItem>,
    /// Embedded queries that could not be read (unsupported kinds such as `simulate`, or
    /// syntax errors): they do not stop the model from loading, so a query given by the user
    /// can still be checked; without one, `keen solve` reports the first.
    pub query_errors: Vec<ParseError>,
}

/// Elements nested deeper than this are rejected (hostile input).
const MAX_DEPTH: usize = 64;

/// A parsed element: name, attributes, children, text with the position it starts at.
#[derive(Debug, Default)]
struct Node {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Node>,
    text: String,
    text_pos: (u32, u32),
    pos: (u32, u32),
    /// Entity references of the text, as (line, column in the decoded text, characters the
    /// reference has beyond the one it decodes to): errors in the decoded text are moved back
    /// to the columns of the file as written.
    shifts: Vec<(u32, u32, u32)>,
}

impl Node {
    fn attr(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.as_str())
    }

    fn child(&self, k: &str) -> Option<&Node> {
        self.children.iter().find(|c| c.name == k)
    }
}

struct Positions {
    line_starts: Vec<usize>,
}

impl Positions {
    fn new(src: &str) -> Positions {
        let mut line_starts = vec![0];
        line_starts.extend(src.match_indices('\n').map(|(i, _)| i + 1));
        Positions { line_starts }
    }

    fn at(&self, src: &str, offset: usize) -> (u32, u32) {
        let offset = offset.min(src.len());
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1);
        let start = self.line_starts[line - 1];
        let col = src
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        (line as u32, col as u32)
    }
}

fn err(file: &str, pos: (u32, u32), expected: &str, found: &str) -> ParseError {
    ParseError::new(file, pos.0, pos.1, expected, found)
}

fn element(e: &BytesStart<'_>, file: &str, pos: (u32, u32)) -> Result<Node, ParseError> {
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|x| err(file, pos, "a well-formed attribute", &x.to_string()))?;
        let v = a
            .unescape_value()
            .map_err(|x| err(file, pos, "a well-formed attribute value", &x.to_string()))?;
        attrs.push((
            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
            v.into_owned(),
        ));
    }
    Ok(Node {
        name,
        attrs,
        pos,
        ..Node::default()
    })
}

fn read_tree(src: &str, file: &str) -> Result<Node, ParseError> {
    let pos = Positions::new(src);
    let mut reader = Reader::from_str(src);
    let mut stack: Vec<Node> = vec![Node::default()];
    loop {
        let before = reader.buffer_position() as usize;
        let here = pos.at(src, before);
        let ev = reader.read_event().map_err(|e| {
            let p = pos.at(src, reader.error_position() as usize);
            err(file, p, "well-formed XML", &e.to_string())
        })?;
        match ev {
            Event::Start(e) => {
                if stack.len() > MAX_DEPTH {
                    return Err(err(
                        file,
                        here,
                        "less deeply nested elements",
                        "deeper nesting",
                    ));
                }
                stack.push(element(&e, file, here)?);
            }
            Event::Empty(e) => {
                let n = element(&e, file, here)?;
                stack.last_mut().expect("root").children.push(n);
            }
            Event::End(_) => {
                let n = stack.pop().expect("balanced");
                match stack.last_mut() {
                    Some(parent) => parent.children.push(n),
                    None => return Err(err(file, here, "a matching start tag", "an end tag")),
                }
            }
            Event::Text(t) => {
                let s = t
                    .unescape()
                    .map_err(|e| err(file, here, "valid text", &e.to_string()))?;
                let top = stack.last_mut().expect("root");
                if top.text.is_empty() {
                    top.text_pos = here;
                }
                entity_shifts(&String::from_utf8_lossy(&t), here, &mut top.shifts);
                top.text.push_str(&s);
            }
            Event::CData(t) => {
                let s = String::from_utf8_lossy(&t).into_owned();
                let top = stack.last_mut().expect("root");
                if top.text.is_empty() {
                    // Skip `<![CDATA[`.
                    top.text_pos = (here.0, here.1 + 9);
                }
                top.text.push_str(&s);
            }
            Event::Eof => break,
            Event::Decl(_) | Event::DocType(_) | Event::Comment(_) | Event::PI(_) => {}
        }
    }
    if stack.len() != 1 {
        let open = stack.last().map_or(String::new(), |n| n.name.clone());
        return Err(err(
            file,
            pos.at(src, src.len()),
            &format!("`</{open}>`"),
            "end of input",
        ));
    }
    let root = stack.pop().expect("root");
    root.children
        .into_iter()
        .find(|c| c.name == "nta")
        .ok_or_else(|| err(file, (1, 1), "an `<nta>` element", "none"))
}

/// The `kind` attribute of a label as a user reads it.
fn kind_text(kind: Option<&str>) -> String {
    match kind {
        Some(k) => format!("kind \"{k}\""),
        None => "a label without a kind".to_string(),
    }
}

/// Records the entity references of `raw` (text as written, starting at `start`).
fn entity_shifts(raw: &str, start: (u32, u32), out: &mut Vec<(u32, u32, u32)>) {
    let chars: Vec<char> = raw.chars().collect();
    let (mut line, mut col) = start;
    let mut k = 0;
    while k < chars.len() {
        if chars[k] == '&' {
            if let Some(len) = chars[k..].iter().take(12).position(|&c| c == ';') {
                out.push((line, col, len as u32));
                col += 1;
                k += len + 1;
                continue;
            }
        }
        if chars[k] == '\n' {
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
        k += 1;
    }
}

/// Moves an error's column from the decoded text of `n` to the file as written.
fn as_written(n: &Node, mut e: ParseError) -> ParseError {
    let extra: u32 = n
        .shifts
        .iter()
        .filter(|(l, c, _)| *l == e.line && *c < e.col)
        .map(|s| s.2)
        .sum();
    e.col += extra;
    e
}

/// Parses the text of `n` with `f`, errors placed in the file as written.
fn parse_node<T>(
    n: &Node,
    file: &str,
    typedefs: &mut Known,
    f: impl FnOnce(&mut Parser<'_>) -> Result<T, ParseError>,
) -> Result<T, ParseError> {
    let run = || {
        let mut p = Parser::new(
            &n.text,
            file,
            n.text_pos.0.max(1),
            n.text_pos.1.max(1),
            typedefs,
        )?;
        f(&mut p)
    };
    run().map_err(|e| as_written(n, e))
}

/// Parses a whole label with `f`.
fn label<T>(
    n: &Node,
    file: &str,
    typedefs: &mut Known,
    f: impl FnOnce(&mut Parser<'_>) -> Result<T, ParseError>,
) -> Result<T, ParseError> {
    parse_node(n, file, typedefs, |p| {
        let v = f(p)?;
        p.expect_eof()?;
        Ok(v)
    })
}

/// Reads a UPPAAL `.xml` model; `file` names it in errors.
pub fn parse(src: &str, file: &str) -> Result<XmlModel, ParseError> {
    let nta = read_tree(src, file)?;
    let mut sys = System::default();
    let mut typedefs = Known::default();
    let mut queries = Vec::new();
    let mut query_errors = Vec::new();
    let mut seen_system = false;
    for c in &nta.children {
        match c.name.as_str() {
            "declaration" => {
                sys.declarations
                    .extend(parse_node(c, file, &mut typedefs, |p| p.decls_to_eof())?);
            }
            "template" => sys.templates.push(template(c, file, &mut typedefs)?),
            "system" => {
                parse_node(c, file, &mut typedefs, |p| p.system_part(&mut sys, false))?;
                seen_system = true;
            }
            "queries" => {
                for q in c.children.iter().filter(|q| q.name == "query") {
                    let Some(f) = q.child("formula") else {
                        continue;
                    };
                    if f.text.trim().is_empty() {
                        continue;
                    }
                    let parsed = query::parse(&f.text, file).map_err(|mut e| {
                        // Relocate to the formula's position in the file.
                        if e.line == 1 {
                            e.col += f.text_pos.1.saturating_sub(1);
                        }
                        e.line += f.text_pos.0.saturating_sub(1);
                        as_written(f, e)
                    });
                    let mut items = match parsed {
                        Ok(items) => items,
                        Err(e) => {
                            query_errors.push(e);
                            continue;
                        }
                    };
                    let comment = q
                        .child("comment")
                        .map(|c| c.text.trim().to_string())
                        .filter(|c| !c.is_empty());
                    for it in &mut items {
                        it.line = f.text_pos.0 + it.line - 1;
                        if comment.is_some() {
                            it.comment = comment.clone();
                        }
                    }
                    queries.extend(items);
                }
            }
            "lsc" => {
                return Err(ParseError::unsupported(
                    file,
                    c.pos.0,
                    c.pos.1,
                    "live sequence charts (LSC) are not supported",
                ))
            }
            _ => {}
        }
    }
    if !seen_system {
        return Err(err(file, nta.pos, "a `<system>` element", "none"));
    }
    Ok(XmlModel {
        system: sys,
        queries,
        query_errors,
    })
}

fn template(t: &Node, file: &str, typedefs: &mut Known) -> Result<Template, ParseError> {
    let name = t
        .child("name")
        .map(|n| n.text.trim().to_string())
        .filter(|n| !n.is_empty())
        .ok_or_else(|| err(file, t.pos, "a template `<name>`", "none"))?;
    let params = match t.child("parameter") {
        Some(p) => parse_node(p, file, typedefs, |p| p.params(None))?,
        None => Vec::new(),
    };
    let declarations = match t.child("declaration") {
        Some(d) => parse_node(d, file, typedefs, |p| p.decls_to_eof())?,
        None => Vec::new(),
    };
    let mut ids: HashMap<String, String> = HashMap::new();
    let mut locations = Vec::new();
    for l in t.children.iter().filter(|c| c.name == "location") {
        let id = l
            .attr("id")
            .ok_or_else(|| err(file, l.pos, "an `id` attribute", "none"))?;
        let lname = l
            .child("name")
            .map(|n| n.text.trim().to_string())
            .filter(|n| !n.is_empty())
            .unwrap_or_else(|| id.to_string());
        let mut invariant = None;
        for lab in l.children.iter().filter(|c| c.name == "label") {
            match lab.attr("kind") {
                Some("invariant") if !lab.text.trim().is_empty() => {
                    invariant = Some(label(lab, file, typedefs, |p| p.pure(Parser::expr))?);
                }
                // Exponential rates weigh delays in stochastic simulation only; the symbolic
                // semantics has no use for them.
                Some("invariant") | Some("comments") | Some("exponentialrate") => {}
                other => {
                    return Err(err(
                        file,
                        lab.pos,
                        "a label of kind `invariant`",
                        &kind_text(other),
                    ))
                }
            }
        }
        let kind = if l.child("committed").is_some() {
            LocationKind::Committed
        } else if l.child("urgent").is_some() {
            LocationKind::Urgent
        } else {
            LocationKind::Normal
        };
        if ids.insert(id.to_string(), lname.clone()).is_some() {
            return Err(err(file, l.pos, "a unique location id", id));
        }
        locations.push(LocationDecl {
            name: lname,
            invariant,
            kind,
        });
    }
    if let Some(b) = t.child("branchpoint") {
        return Err(ParseError::unsupported(
            file,
            b.pos.0,
            b.pos.1,
            "branchpoints are not supported (probabilistic branches, statistical model checking)",
        ));
    }
    let init_node = t
        .child("init")
        .ok_or_else(|| err(file, t.pos, "an `<init>` element", "none"))?;
    let lookup = |n: &Node, what: &str| -> Result<String, ParseError> {
        let r = n.attr("ref").ok_or_else(|| {
            err(
                file,
                n.pos,
                &format!("a `ref` attribute on <{what}>"),
                "none",
            )
        })?;
        ids.get(r)
            .cloned()
            .ok_or_else(|| err(file, n.pos, "a declared location id", r))
    };
    let init = lookup(init_node, "init")?;
    let mut edges = Vec::new();
    for tr in t.children.iter().filter(|c| c.name == "transition") {
        let source = lookup(
            tr.child("source")
                .ok_or_else(|| err(file, tr.pos, "a `<source>`", "none"))?,
            "source",
        )?;
        let target = lookup(
            tr.child("target")
                .ok_or_else(|| err(file, tr.pos, "a `<target>`", "none"))?,
            "target",
        )?;
        let controllable = match tr.attr("controllable") {
            None | Some("true") => true,
            Some("false") => false,
            Some(v) => return Err(err(file, tr.pos, "controllable=\"true\" or \"false\"", v)),
        };
        let mut e = EdgeDecl {
            source,
            target,
            controllable,
            select: Vec::new(),
            guard: None,
            sync: None,
            updates: Vec::new(),
        };
        for lab in tr.children.iter().filter(|c| c.name == "label") {
            if lab.text.trim().is_empty() {
                continue;
            }
            match lab.attr("kind") {
                Some("select") => e.select = label(lab, file, typedefs, |p| p.selects())?,
                Some("guard") => {
                    e.guard = Some(label(lab, file, typedefs, |p| p.pure(Parser::expr))?)
                }
                Some("synchronisation") => {
                    e.sync = Some(label(lab, file, typedefs, |p| p.pure(Parser::sync))?)
                }
                Some("assignment") => e.updates = label(lab, file, typedefs, |p| p.updates())?,
                Some("comments") | Some("testcode") => continue,
                Some("probability") => {
                    return Err(ParseError::unsupported(
                        file,
                        lab.pos.0,
                        lab.pos.1,
                        "probabilistic branches are not supported (statistical model checking)",
                    ))
                }
                other => {
                    return Err(err(
                        file,
                        lab.pos,
                        "a label of kind select, guard, synchronisation or assignment",
                        &kind_text(other),
                    ))
                }
            }
        }
        edges.push(e);
    }
    Ok(Template {
        name,
        params,
        declarations,
        locations,
        init,
        edges,
    })
}

/// Writes a system (and queries) as UPPAAL `.xml`.
pub fn print(sys: &System, queries: &[QueryItem]) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
    out.push_str("<!DOCTYPE nta PUBLIC '-//Uppaal Team//DTD Flat System 1.1//EN' 'http://www.it.uu.se/research/group/darts/uppaal/flat-1_2.dtd'>\n");
    out.push_str("<nta>\n");
    let decls: String = sys.declarations.iter().map(|d| format!("{d}\n")).collect();
    let _ = writeln!(
        out,
        "\t<declaration>{}</declaration>",
        escape(decls.as_str())
    );
    let mut next_id = 0usize;
    for t in &sys.templates {
        out.push_str("\t<template>\n");
        let _ = writeln!(out, "\t\t<name>{}</name>", escape(t.name.as_str()));
        if !t.params.is_empty() {
            let _ = writeln!(
                out,
                "\t\t<parameter>{}</parameter>",
                escape(comma_list(&t.params).as_str())
            );
        }
        if !t.declarations.is_empty() {
            let d: String = t.declarations.iter().map(|d| format!("{d}\n")).collect();
            let _ = writeln!(out, "\t\t<declaration>{}</declaration>", escape(d.as_str()));
        }
        // UPPAAL's format wants ids unique in the whole document: number on across templates.
        let first = next_id;
        next_id += t.locations.len();
        let id = |name: &str| {
            t.locations
                .iter()
                .position(|l| l.name == name)
                .map_or_else(|| format!("missing_{name}"), |k| format!("id{}", first + k))
        };
        for (k, l) in t.locations.iter().enumerate() {
            let _ = writeln!(
                out,
                "\t\t<location id=\"id{}\" x=\"{}\" y=\"0\">",
                first + k,
                150 * k
            );
            let _ = writeln!(
                out,
                "\t\t\t<name x=\"{}\" y=\"-30\">{}</name>",
                150 * k,
                escape(l.name.as_str())
            );
            if let Some(inv) = &l.invariant {
                let _ = writeln!(
                    out,
                    "\t\t\t<label kind=\"invariant\" x=\"{}\" y=\"15\">{}</label>",
                    150 * k,
                    escape(inv.to_string().as_str())
                );
            }
            match l.kind {
                LocationKind::Urgent => out.push_str("\t\t\t<urgent/>\n"),
                LocationKind::Committed => out.push_str("\t\t\t<committed/>\n"),
                LocationKind::Normal => {}
            }
            out.push_str("\t\t</location>\n");
        }
        let _ = writeln!(out, "\t\t<init ref=\"{}\"/>", id(&t.init));
        for e in &t.edges {
            if e.controllable {
                out.push_str("\t\t<transition>\n");
            } else {
                out.push_str("\t\t<transition controllable=\"false\">\n");
            }
            let _ = writeln!(out, "\t\t\t<source ref=\"{}\"/>", id(&e.source));
            let _ = writeln!(out, "\t\t\t<target ref=\"{}\"/>", id(&e.target));
            let mut label = |kind: &str, text: String| {
                let _ = writeln!(
                    out,
                    "\t\t\t<label kind=\"{kind}\">{}</label>",
                    escape(text.as_str())
                );
            };
            if !e.select.is_empty() {
                label("select", comma_list(&e.select));
            }
            if let Some(g) = &e.guard {
                label("guard", g.to_string());
            }
            if let Some(s) = &e.sync {
                label("synchronisation", s.to_string());
            }
            if !e.updates.is_empty() {
                label("assignment", comma_list(&e.updates));
            }
            out.push_str("\t\t</transition>\n");
        }
        out.push_str("\t</template>\n");
    }
    let mut system = String::new();
    print_system_part(sys, &mut system);
    let _ = writeln!(out, "\t<system>{}</system>", escape(system.as_str()));
    if !queries.is_empty() {
        out.push_str("\t<queries>\n");
        for q in queries {
            out.push_str("\t\t<query>\n");
            let _ = writeln!(
                out,
                "\t\t\t<formula>{}</formula>",
                escape(q.query.to_string().as_str())
            );
            let _ = writeln!(
                out,
                "\t\t\t<comment>{}</comment>",
                escape(q.comment.as_deref().unwrap_or(""))
            );
            out.push_str("\t\t</query>\n");
        }
        out.push_str("\t</queries>\n");
    }
    out.push_str("</nta>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_errors_point_into_the_file() {
        let src = "<nta>\n<declaration>int x;</declaration>\n<template><name>P</name>\n<location id=\"a\"><label kind=\"invariant\">x &lt;= </label></location>\n<init ref=\"a\"/></template>\n<system>system P;</system></nta>";
        let e = parse(src, "m.xml").unwrap_err();
        assert_eq!((e.file.as_str(), e.line), ("m.xml", 4));
        assert!(e.expected.contains("expression"), "{e}");
    }

    #[test]
    fn malformed_xml_is_an_error() {
        assert!(parse("<nta><system>system P;</nta>", "m.xml").is_err());
        assert!(parse("", "m.xml").is_err());
    }
}
