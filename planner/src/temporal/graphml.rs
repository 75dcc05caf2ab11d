//! The CSTNU Tool's GraphML `.stnu` format.
//!
//! Reading never guesses: a file is either read as the network the CSTNU Tool would check, or
//! refused with a `file:line:column` error. Three layers, each strict:
//!
//! 1. **XML.** The document must be well formed: one root element, every element closed
//!    (a file truncated anywhere is refused), nothing but comments and processing
//!    instructions after the root, no `DOCTYPE` (its entities could redefine values), text
//!    and CDATA read alike.
//! 2. **GraphML.** `<graphml>` holds `<key>`s and exactly one directed `<graph>`; a graph
//!    holds `<node>`s and `<edge>`s; every `<data>` names a declared key meant for its
//!    element and is given at most once; a key's `<default>` applies where its data is
//!    absent (as the GraphML reader of the tool applies it). Ports, hyperedges, nested graphs
//!    and undirected edges are refused by name.
//! 3. **STNU** (the tool's `TNGraphMLReader.load` and `STNU.initAndCheck`). An edge `X → Y`
//!    of `Type` `requirement` (also `normal`, `constraint`, `derived`, `internal`) with
//!    `Value` `w` is the constraint `Y − X ≤ w`. A contingent link `(A, [l, u], C)` is a pair
//!    of `contingent` edges: `A → C` with `LabeledValue` `LC(C):l` and `C → A` with
//!    `UC(C):-u` (`0 ≤ l ≤ u`), or plain `Value`s `u` on `A → C` and `−l` on `C → A`, which
//!    the tool reads only when `0 < l < u`. Like the tool, keen refuses: two edges on the
//!    same ordered pair, a contingent edge without its contingent companion, an unknown edge
//!    type, weights outside Java's `int` (and the tool's sentinels `±2147483647`,
//!    `−2147483648`), and a point that ends two contingent links. Where the tool drops input
//!    silently, keen does not when dropping could change the verdict: a negative self-loop
//!    `X − X ≤ w < 0` is kept (unsatisfiable: not DC, whatever else the file says; the
//!    tool's own checked files carry such derived loops), and a labelled value on a
//!    non-contingent edge (a wait, a constraint keen's networks cannot hold) is refused.
//!    Edges without a value and non-negative self-loops say nothing and are skipped, as the
//!    tool skips them.
//!
//! Then the tool's one convention about time points (`STNU.initAndCheck`): every point is
//! at or after the origin `Z` ([`super::after_origin`]). One deliberate difference: several
//! contingent links may share an activation point (the tool asks for the activation to be
//! split into points at distance 0; the checkers do exactly that split).

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::{after_origin, Position, Stnu, TemporalError, TimePointId};

/// A reading error before it is placed: a byte offset and a message.
struct Fail {
    at: usize,
    message: String,
}

fn fail<T>(at: usize, message: impl Into<String>) -> Result<T, Fail> {
    Err(Fail {
        at,
        message: message.into(),
    })
}

fn position(input: &str, at: usize) -> Position {
    let mut at = at.min(input.len());
    while !input.is_char_boundary(at) {
        at -= 1;
    }
    let before = &input[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Position { line, column }
}

/// An element of the document: its local name, where its start tag begins, its attributes,
/// its character data (text and CDATA, concatenated) and its child elements.
struct Element {
    name: String,
    at: usize,
    attrs: Vec<(String, String)>,
    text: String,
    children: Vec<Element>,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    fn required(&self, name: &str) -> Result<&str, Fail> {
        self.attr(name).ok_or_else(|| Fail {
            at: self.at,
            message: format!("<{}> without the `{name}` attribute", self.name),
        })
    }

    /// `Ok` when the element has no character data other than white space.
    fn no_text(&self) -> Result<(), Fail> {
        if self.text.trim().is_empty() {
            Ok(())
        } else {
            fail(
                self.at,
                format!("unexpected text `{}` in <{}>", self.text.trim(), self.name),
            )
        }
    }
}

fn open(e: &BytesStart, at: usize) -> Result<Element, Fail> {
    let name = std::str::from_utf8(e.local_name().into_inner())
        .map_err(|_| Fail {
            at,
            message: "element name is not UTF-8".into(),
        })?
        .to_string();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| Fail {
            at,
            message: format!("malformed attribute in <{name}>: {err}"),
        })?;
        let key = std::str::from_utf8(a.key.as_ref())
            .map_err(|_| Fail {
                at,
                message: format!("attribute name in <{name}> is not UTF-8"),
            })?
            .to_string();
        let value = a.unescape_value().map_err(|err| Fail {
            at,
            message: format!("attribute `{key}` of <{name}>: {err}"),
        })?;
        attrs.push((key, value.into_owned()));
    }
    Ok(Element {
        name,
        at,
        attrs,
        text: String::new(),
        children: Vec::new(),
    })
}

/// Parses a well-formed XML document into its root element.
fn parse_document(input: &str) -> Result<Element, Fail> {
    let mut reader = Reader::from_str(input);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut seen_markup = false;
    loop {
        let at = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| Fail {
            at: reader.error_position() as usize,
            message: format!("malformed XML: {e}"),
        })?;
        let close =
            |stack: &mut Vec<Element>, root: &mut Option<Element>, element: Element| match stack
                .last_mut()
            {
                Some(parent) => parent.children.push(element),
                None => *root = Some(element),
            };
        match event {
            Event::Decl(d) => {
                if seen_markup || !input[..at].trim_start_matches('\u{feff}').is_empty() {
                    return fail(at, "the XML declaration must come first");
                }
                if let Some(enc) = d.encoding() {
                    let enc = enc.map_err(|e| Fail {
                        at,
                        message: format!("malformed XML declaration: {e}"),
                    })?;
                    if !enc.eq_ignore_ascii_case(b"utf-8") {
                        return fail(
                            at,
                            format!(
                                "encoding `{}` is not supported (only UTF-8)",
                                String::from_utf8_lossy(&enc)
                            ),
                        );
                    }
                }
            }
            Event::DocType(_) => {
                return fail(
                    at,
                    "a DOCTYPE is not supported (its entities could change the values)",
                )
            }
            Event::Start(ref e) | Event::Empty(ref e) => {
                if root.is_some() {
                    return fail(at, "an element after the end of the root element");
                }
                let element = open(e, at)?;
                if matches!(event, Event::Empty(_)) {
                    close(&mut stack, &mut root, element);
                } else {
                    stack.push(element);
                }
            }
            Event::End(_) => {
                let element = stack.pop().ok_or_else(|| Fail {
                    at,
                    message: "a closing tag without its opening tag".into(),
                })?;
                close(&mut stack, &mut root, element);
            }
            Event::Text(t) => {
                let text = t.unescape().map_err(|e| Fail {
                    at,
                    message: format!("malformed text: {e}"),
                })?;
                match stack.last_mut() {
                    Some(top) => top.text.push_str(&text),
                    None if text.trim_start_matches('\u{feff}').trim().is_empty() => {}
                    None => return fail(at, "text outside the root element"),
                }
            }
            Event::CData(c) => {
                let text = std::str::from_utf8(&c).map_err(|_| Fail {
                    at,
                    message: "CDATA is not UTF-8".into(),
                })?;
                match stack.last_mut() {
                    Some(top) => top.text.push_str(text),
                    None => return fail(at, "CDATA outside the root element"),
                }
            }
            Event::Comment(_) | Event::PI(_) => {}
            Event::Eof => {
                if let Some(open) = stack.last() {
                    let p = position(input, open.at);
                    return fail(
                        input.len(),
                        format!(
                            "unexpected end of file: <{}> opened at {p} is not closed",
                            open.name
                        ),
                    );
                }
                return root.ok_or_else(|| Fail {
                    at: input.len(),
                    message: "no XML element: an empty file is not a network".into(),
                });
            }
        }
        seen_markup = true;
    }
}

/// A declared `<key>`: which elements it is for, and its default value.
struct Key<'a> {
    domain: &'a str,
    default: Option<&'a str>,
}

/// The `<data>` of one element, by key id, with where each is (declared defaults included,
/// at the element's own position).
type Data<'a> = HashMap<&'a str, (usize, &'a str)>;

struct Graph<'a> {
    keys: HashMap<&'a str, Key<'a>>,
}

impl<'a> Graph<'a> {
    fn keys(root: &'a Element) -> Result<Self, Fail> {
        let mut keys = HashMap::new();
        for k in root.children.iter().filter(|c| c.name == "key") {
            k.no_text()?;
            let id = k.required("id")?;
            let domain = k.attr("for").unwrap_or("all");
            const DOMAINS: [&str; 8] = [
                "all",
                "graph",
                "node",
                "edge",
                "graphml",
                "hyperedge",
                "port",
                "endpoint",
            ];
            if !DOMAINS.contains(&domain) {
                return fail(k.at, format!("key `{id}`: unknown domain for=\"{domain}\""));
            }
            let mut default = None;
            for c in &k.children {
                match c.name.as_str() {
                    "desc" => {}
                    "default" if default.is_none() => {
                        if let Some(inner) = c.children.first() {
                            return fail(inner.at, "an element inside <default>");
                        }
                        default = Some(c.text.as_str());
                    }
                    "default" => return fail(c.at, format!("key `{id}`: a second <default>")),
                    other => return fail(c.at, format!("unexpected <{other}> in <key>")),
                }
            }
            if keys.insert(id, Key { domain, default }).is_some() {
                return fail(k.at, format!("key `{id}` declared twice"));
            }
        }
        Ok(Graph { keys })
    }

    /// One `<data>` element: its declared key, meant for `domain`, and its text.
    fn datum(&self, c: &'a Element, domain: &str) -> Result<(&'a str, (usize, &'a str)), Fail> {
        let key = c.required("key")?;
        let Some(k) = self.keys.get(key) else {
            return fail(c.at, format!("data for the undeclared key `{key}`"));
        };
        if k.domain != domain && k.domain != "all" {
            return fail(
                c.at,
                format!("key `{key}` is for <{}>, not <{domain}>", k.domain),
            );
        }
        if let Some(inner) = c.children.first() {
            return fail(inner.at, format!("an element inside the data of `{key}`"));
        }
        Ok((key, (c.at, c.text.as_str())))
    }

    /// The data of `element` (whose children other than `<data>` and `<desc>` are refused)
    /// and the declared defaults of its domain.
    fn data(&self, element: &'a Element, domain: &str) -> Result<Data<'a>, Fail> {
        element.no_text()?;
        let mut data: Data<'a> = HashMap::new();
        for c in &element.children {
            match c.name.as_str() {
                "desc" => continue,
                "data" => {}
                "port" => return fail(c.at, "ports are not supported"),
                "graph" => return fail(c.at, "nested graphs are not supported"),
                other => return fail(c.at, format!("unexpected <{other}> in <{}>", element.name)),
            }
            let (key, value) = self.datum(c, domain)?;
            if data.insert(key, value).is_some() {
                return fail(c.at, format!("key `{key}` given twice"));
            }
        }
        for (id, k) in &self.keys {
            if let (Some(d), true) = (k.default, k.domain == domain || k.domain == "all") {
                data.entry(id).or_insert((element.at, d));
            }
        }
        Ok(data)
    }
}

/// A weight as the tool reads it: a Java `int`, the tool's sentinels excluded.
fn weight(at: usize, s: &str) -> Result<i64, Fail> {
    let t = s.trim();
    match t.parse::<i32>() {
        Ok(v) if v != i32::MIN && v != i32::MAX && v != -i32::MAX => Ok(i64::from(v)),
        Ok(_) => fail(
            at,
            format!("`{t}` is one of the CSTNU Tool's infinities or its 'no value'"),
        ),
        Err(_)
            if !t.is_empty()
                && t.trim_start_matches(['-', '+'])
                    .bytes()
                    .all(|b| b.is_ascii_digit()) =>
        {
            fail(
                at,
                format!("`{t}` is out of range (the CSTNU Tool's weights are 32-bit integers)"),
            )
        }
        Err(_) => fail(at, format!("`{t}` is not an integer value")),
    }
}

/// A labelled value `LC(C):l` or `UC(C):w`.
struct Case<'a> {
    at: usize,
    upper: bool,
    node: &'a str,
    value: i64,
}

fn labelled(at: usize, s: &str) -> Result<Case<'_>, Fail> {
    let t = s.trim();
    let upper = t.starts_with("UC(");
    let close = t.rfind("):");
    let (Some(close), true) = (close, upper || t.starts_with("LC(")) else {
        return fail(
            at,
            format!("labelled value `{t}` is not `LC(node):integer` or `UC(node):integer`"),
        );
    };
    let node = &t[3..close];
    let value = weight(at, &t[close + 2..])?;
    Ok(Case {
        at,
        upper,
        node,
        value,
    })
}

/// One contingent edge as written: its ends, its labelled value, its plain value.
struct CEdge<'a> {
    at: usize,
    from: TimePointId,
    to: TimePointId,
    case: Option<Case<'a>>,
    value: Option<(usize, i64)>,
}

/// The link `(A, [l, u], C)` a pair of contingent edges states, by the tool's rules.
fn link(net: &Stnu, e: &CEdge, r: &CEdge) -> Result<(TimePointId, TimePointId, i64, i64), Fail> {
    let name = |x: TimePointId| net.name(x).to_string();
    match (&e.case, &r.case) {
        (Some(a), Some(b)) => {
            if a.upper == b.upper {
                return fail(
                    b.at,
                    format!(
                        "contingent edges {0} -> {1} and {1} -> {0} must be one LC and one UC edge",
                        name(e.from),
                        name(e.to)
                    ),
                );
            }
            let (lc_edge, lc, uc_edge, uc) = if a.upper { (r, b, e, a) } else { (e, a, r, b) };
            let c = lc_edge.to;
            if lc.node != net.name(c) {
                return fail(
                    lc.at,
                    format!("lower-case value names `{}`, but its edge enters `{}`", lc.node, name(c)),
                );
            }
            if uc.node != net.name(c) {
                return fail(
                    uc.at,
                    format!("upper-case value names `{}`, but its edge leaves `{}`", uc.node, name(c)),
                );
            }
            let (l, u) = (lc.value, -uc.value);
            if l < 0 {
                return fail(lc.at, format!("lower-case value {l} is negative"));
            }
            if u < 0 {
                return fail(uc.at, format!("upper-case value {} is positive", uc.value));
            }
            if l > u {
                return fail(
                    lc.at,
                    format!("lower-case value {l} is greater than the upper bound {u}"),
                );
            }
            // A plain value beside the labelled one is the same bound as an ordinary edge.
            for (edge, want) in [(lc_edge, u), (uc_edge, -l)] {
                if let Some((at, v)) = edge.value {
                    if v != want {
                        return fail(
                            at,
                            format!("value {v} contradicts the link's labelled values (expected {want})"),
                        );
                    }
                }
            }
            Ok((lc_edge.from, c, l, u))
        }
        (None, None) => {
            let (Some((at_e, v)), Some((at_r, w))) = (e.value, r.value) else {
                let at = if e.value.is_none() { e.at } else { r.at };
                return fail(at, "contingent edge without a value");
            };
            let ((a, c, u), l, at) = if v > 0 && w < 0 {
                ((e.from, e.to, v), -w, at_r)
            } else if w > 0 && v < 0 {
                ((r.from, r.to, w), -v, at_e)
            } else {
                return fail(
                    at_e.max(at_r),
                    format!(
                        "plain contingent values {v} and {w}: one must be positive (u on A -> C) and the other negative (-l on C -> A); write LC(C):l and UC(C):-u for a lower bound 0"
                    ),
                );
            };
            if l >= u {
                return fail(
                    at,
                    format!("plain contingent values need l < u (here l = {l}, u = {u}); write LC(C):l and UC(C):-u for l = u"),
                );
            }
            Ok((a, c, l, u))
        }
        _ => fail(
            e.at.max(r.at),
            format!(
                "contingent edges {0} -> {1} and {1} -> {0}: give both labelled values or both plain values",
                name(e.from),
                name(e.to)
            ),
        ),
    }
}

fn read(input: &str, root: &Element) -> Result<Stnu, Fail> {
    if root.name != "graphml" {
        return fail(
            root.at,
            format!("the root element is <{}>, not <graphml>", root.name),
        );
    }
    root.no_text()?;
    let g = Graph::keys(root)?;
    let mut graphs = Vec::new();
    for c in &root.children {
        match c.name.as_str() {
            "key" | "desc" => {}
            "data" => {
                g.datum(c, "graphml")?;
            }
            "graph" => graphs.push(c),
            other => return fail(c.at, format!("unexpected <{other}> in <graphml>")),
        }
    }
    let graph = match graphs[..] {
        [graph] => graph,
        [] => return fail(root.at, "<graphml> without a <graph>"),
        [_, second, ..] => return fail(second.at, "a second <graph> (one network per file)"),
    };
    graph.no_text()?;
    let directed = match graph.attr("edgedefault") {
        None | Some("directed") => true,
        Some("undirected") => false,
        Some(other) => {
            return fail(
                graph.at,
                format!("edgedefault=\"{other}\" is not directed or undirected"),
            )
        }
    };
    let mut graph_data: Data = HashMap::new();
    let mut nodes = Vec::new();
    let mut edges = Vec::new();
    for c in &graph.children {
        match c.name.as_str() {
            "desc" => {}
            "data" => {
                let (key, value) = g.datum(c, "graph")?;
                if graph_data.insert(key, value).is_some() {
                    return fail(c.at, format!("key `{key}` given twice"));
                }
            }
            "node" => nodes.push(c),
            "edge" => edges.push(c),
            "hyperedge" => return fail(c.at, "hyperedges are not supported"),
            other => return fail(c.at, format!("unexpected <{other}> in <graph>")),
        }
    }
    if let Some(&(at, kind)) = graph_data.get("NetworkType") {
        if !matches!(kind.trim(), "STNU" | "STN") {
            return fail(
                at,
                format!(
                    "NetworkType `{}`: only STNU (and STN) networks are read",
                    kind.trim()
                ),
            );
        }
    }
    let mut net = Stnu::new();
    for n in &nodes {
        g.data(n, "node")?;
        let id = n.required("id")?;
        net.add_time_point(id).map_err(|_| Fail {
            at: n.at,
            message: format!("node `{id}` declared twice"),
        })?;
    }
    let find = |at: usize, name: &str| {
        net.time_point(name).ok_or_else(|| Fail {
            at,
            message: format!("edge refers to the unknown node `{name}`"),
        })
    };
    let mut pairs: HashMap<(TimePointId, TimePointId), usize> = HashMap::new();
    let mut ids: HashMap<&str, usize> = HashMap::new();
    let mut requirements = Vec::new();
    let mut contingent: Vec<CEdge> = Vec::new();
    for e in &edges {
        let data = g.data(e, "edge")?;
        let (s, t) = (
            find(e.at, e.required("source")?)?,
            find(e.at, e.required("target")?)?,
        );
        match e.attr("directed") {
            Some("false") => return fail(e.at, "undirected edge (STNU edges are directed)"),
            None if !directed => {
                return fail(
                    e.at,
                    "undirected edge (the graph's edgedefault is undirected)",
                )
            }
            _ => {}
        }
        if let Some(id) = e.attr("id") {
            if let Some(first) = ids.insert(id, e.at) {
                return fail(
                    e.at,
                    format!(
                        "edge id `{id}` used twice (first at {})",
                        position(input, first)
                    ),
                );
            }
        }
        if let Some(first) = pairs.insert((s, t), e.at) {
            return fail(
                e.at,
                format!(
                    "a second edge from `{}` to `{}` (the first is at {}); the CSTNU Tool allows one edge per ordered pair",
                    net.name(s),
                    net.name(t),
                    position(input, first)
                ),
            );
        }
        let present = |k: &str| data.get(k).filter(|(_, v)| !v.trim().is_empty()).copied();
        let Some((at_type, kind)) = data.get("Type").copied() else {
            return fail(
                e.at,
                "edge without a Type (no data and no declared default)",
            );
        };
        let value = present("Value")
            .map(|(at, v)| weight(at, v).map(|w| (at, w)))
            .transpose()?;
        let case = present("LabeledValue")
            .map(|(at, v)| labelled(at, v))
            .transpose()?;
        match kind.trim() {
            "requirement" | "normal" | "constraint" | "derived" | "internal" => {
                if let Some(c) = case {
                    return fail(
                        c.at,
                        "a labelled value on a non-contingent edge (a wait) is not supported",
                    );
                }
                let Some((at, w)) = value else { continue };
                if s == t && w >= 0 {
                    continue;
                }
                requirements.push((at, s, t, w));
            }
            "contingent" => {
                if s == t {
                    return fail(e.at, format!("contingent self-loop on `{}`", net.name(s)));
                }
                contingent.push(CEdge {
                    at: e.at,
                    from: s,
                    to: t,
                    case,
                    value,
                });
            }
            other => return fail(at_type, format!("unknown edge Type `{other}`")),
        }
    }
    for (at, s, t, w) in requirements {
        net.add_requirement(s, t, None, Some(w)).map_err(|e| Fail {
            at,
            message: e.to_string(),
        })?;
    }
    let by_pair: HashMap<(TimePointId, TimePointId), usize> = contingent
        .iter()
        .enumerate()
        .map(|(i, e)| ((e.from, e.to), i))
        .collect();
    for (i, e) in contingent.iter().enumerate() {
        let Some(&j) = by_pair.get(&(e.to, e.from)) else {
            let what = if pairs.contains_key(&(e.to, e.from)) {
                "is not contingent"
            } else {
                "is missing"
            };
            return fail(
                e.at,
                format!(
                    "contingent edge {} -> {}: its companion edge {} -> {} {what}",
                    net.name(e.from),
                    net.name(e.to),
                    net.name(e.to),
                    net.name(e.from)
                ),
            );
        };
        if j < i {
            continue; // the pair was read at its first edge
        }
        let (a, c, l, u) = link(&net, e, &contingent[j])?;
        net.add_contingent(a, c, l, u).map_err(|err| Fail {
            at: e.at,
            message: err.to_string(),
        })?;
    }
    after_origin(&mut net);
    Ok(net)
}

/// Reads a CSTNU Tool `.stnu` GraphML file; `file` names the input in error messages.
pub fn read_graphml(file: &str, input: &str) -> Result<Stnu, TemporalError> {
    let place = |f: Fail| TemporalError::Parse {
        file: file.to_string(),
        position: position(input, f.at),
        message: f.message,
    };
    let root = parse_document(input).map_err(place)?;
    read(input, &root).map_err(place)
}

fn escape(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// Writes a network in the CSTNU Tool's GraphML format (labelled contingent edges).
///
/// The tool holds one edge per ordered pair, so requirements between the same two points in
/// the same direction are written as their tightest bound, and a bound a contingent link
/// already implies on its own pair is left out. A requirement that narrows a contingent link
/// on its own pair (which makes the network not DC) cannot be written beside it: it is
/// written as a second edge, which [`read_graphml`] refuses rather than misread.
pub fn write_graphml(net: &Stnu, name: &str) -> String {
    let mut out = String::new();
    out.push_str(concat!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
        "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns/graphml\">\n",
        "<key id=\"nContingent\" for=\"graph\"><default>0</default></key>\n",
        "<key id=\"NetworkType\" for=\"graph\"><default>CSTNU</default></key>\n",
        "<key id=\"nEdges\" for=\"graph\"><default>0</default></key>\n",
        "<key id=\"nVertices\" for=\"graph\"><default>0</default></key>\n",
        "<key id=\"Name\" for=\"graph\"><default></default></key>\n",
        "<key id=\"Type\" for=\"edge\"><default>requirement</default></key>\n",
        "<key id=\"Value\" for=\"edge\"><default></default></key>\n",
        "<key id=\"LabeledValue\" for=\"edge\"><default></default></key>\n",
        "<graph edgedefault=\"directed\">\n"
    ));
    // The tightest bound of each ordered pair, in first-seen order.
    let mut order: Vec<(TimePointId, TimePointId)> = Vec::new();
    let mut tightest: HashMap<(TimePointId, TimePointId), i128> = HashMap::new();
    let mut bound = |from: TimePointId, to: TimePointId, w: i128| {
        let slot = tightest.entry((from, to)).or_insert_with(|| {
            order.push((from, to));
            w
        });
        *slot = (*slot).min(w);
    };
    for r in net.requirements() {
        if let Some(u) = r.upper {
            bound(r.from, r.to, i128::from(u));
        }
        if let Some(l) = r.lower {
            bound(r.to, r.from, -i128::from(l));
        }
    }
    let mut implied: HashMap<(TimePointId, TimePointId), i128> = HashMap::new();
    for c in net.contingents() {
        implied.insert((c.activation, c.contingent), i128::from(c.upper));
        implied.insert((c.contingent, c.activation), -i128::from(c.lower));
    }
    let mut edges = Vec::new();
    for pair in order {
        let w = tightest[&pair];
        if implied.get(&pair).is_some_and(|&by_link| by_link <= w) {
            continue;
        }
        edges.push((pair.0, pair.1, "requirement", "Value", w.to_string()));
    }
    for c in net.contingents() {
        let cn = net.name(c.contingent);
        edges.push((
            c.activation,
            c.contingent,
            "contingent",
            "LabeledValue",
            format!("LC({cn}):{}", c.lower),
        ));
        edges.push((
            c.contingent,
            c.activation,
            "contingent",
            "LabeledValue",
            format!("UC({cn}):{}", -i128::from(c.upper)),
        ));
    }
    out.push_str(&format!(
        "<data key=\"nContingent\">{}</data>\n",
        net.contingents().len()
    ));
    out.push_str("<data key=\"NetworkType\">STNU</data>\n");
    out.push_str(&format!("<data key=\"nEdges\">{}</data>\n", edges.len()));
    out.push_str(&format!("<data key=\"nVertices\">{}</data>\n", net.len()));
    out.push_str(&format!("<data key=\"Name\">{}</data>\n", escape(name)));
    for x in net.time_points() {
        out.push_str(&format!("<node id=\"{}\"/>\n", escape(net.name(x))));
    }
    for (i, (s, t, kind, key, value)) in edges.iter().enumerate() {
        out.push_str(&format!(
            "<edge id=\"e{i}\" source=\"{}\" target=\"{}\">\n<data key=\"Type\">{kind}</data>\n<data key=\"{key}\">{}</data>\n</edge>\n",
            escape(net.name(*s)),
            escape(net.name(*t)),
            escape(value)
        ));
    }
    out.push_str("</graph>\n</graphml>\n");
    out
}
