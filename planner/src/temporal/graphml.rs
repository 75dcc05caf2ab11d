//! The CSTNU Tool's GraphML `.stnu` format.
//!
//! Nodes are time points. An edge `X → Y` of type `requirement` (also `normal`, `derived`,
//! `internal`) with `Value` `w` is the constraint `Y − X ≤ w`. A contingent link
//! `(A, [l, u], C)` is a pair of `contingent` edges: `A → C` with `LabeledValue`
//! `LC(C):l` and `C → A` with `UC(C):-u`; older files give them plain `Value`s `u` and `−l`.
//! Derived waits (upper-case labelled values on non-contingent edges) are implied
//! constraints and are skipped.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::{Position, Stnu, TemporalError, TimePointId};

struct RawEdge {
    at: usize,
    source: String,
    target: String,
    data: HashMap<String, String>,
}

fn position(input: &str, at: usize) -> Position {
    let at = at.min(input.len());
    let before = &input[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Position { line, column }
}

fn attr(e: &BytesStart, name: &str) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == name.as_bytes())
        .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
}

/// A contingent point's labelled edges: where the first is, its activation, its bounds.
type LabelledEdges = (usize, Option<TimePointId>, Option<i64>, Option<i64>);

/// Reads a CSTNU Tool `.stnu` GraphML file; `file` names the input in error messages.
pub fn read_graphml(file: &str, input: &str) -> Result<Stnu, TemporalError> {
    let err = |at: usize, message: String| TemporalError::Parse {
        file: file.to_string(),
        position: position(input, at),
        message,
    };
    let mut reader = Reader::from_str(input);
    let mut key_names: HashMap<String, String> = HashMap::new();
    let mut nodes: Vec<(usize, String)> = Vec::new();
    let mut edges: Vec<RawEdge> = Vec::new();
    let mut current_edge: Option<RawEdge> = None;
    let mut current_key: Option<String> = None;
    let mut text = String::new();
    loop {
        let at = reader.buffer_position() as usize;
        let event = reader
            .read_event()
            .map_err(|e| err(at, format!("malformed XML: {e}")))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let is_empty = matches!(event, Event::Empty(_));
                match e.name().as_ref() {
                    b"key" => {
                        let id = attr(e, "id").ok_or_else(|| err(at, "key without id".into()))?;
                        let name = attr(e, "attr.name").unwrap_or_else(|| id.clone());
                        key_names.insert(id, name);
                    }
                    b"node" => {
                        let id = attr(e, "id").ok_or_else(|| err(at, "node without id".into()))?;
                        nodes.push((at, id));
                    }
                    b"edge" => {
                        let source = attr(e, "source")
                            .ok_or_else(|| err(at, "edge without source".into()))?;
                        let target = attr(e, "target")
                            .ok_or_else(|| err(at, "edge without target".into()))?;
                        let raw = RawEdge {
                            at,
                            source,
                            target,
                            data: HashMap::new(),
                        };
                        if is_empty {
                            edges.push(raw);
                        } else {
                            current_edge = Some(raw);
                        }
                    }
                    b"data" if !is_empty => {
                        current_key = attr(e, "key");
                        text.clear();
                    }
                    _ => {}
                }
            }
            Event::Text(t) if current_key.is_some() => {
                let t = t
                    .unescape()
                    .map_err(|e| err(at, format!("bad text: {e}")))?;
                text.push_str(&t);
            }
            Event::End(e) => match e.name().as_ref() {
                b"data" => {
                    if let (Some(key), Some(edge)) = (current_key.take(), current_edge.as_mut()) {
                        let name = key_names.get(&key).cloned().unwrap_or(key);
                        edge.data.insert(name, text.trim().to_string());
                    }
                }
                b"edge" => edges.extend(current_edge.take()),
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    let mut net = Stnu::new();
    for (at, name) in &nodes {
        net.add_time_point(name.clone())
            .map_err(|e| err(*at, e.to_string()))?;
    }
    let ids: HashMap<String, TimePointId> = net
        .time_points()
        .map(|x| (net.name(x).to_string(), x))
        .collect();
    let find = |at: usize, name: &str| -> Result<TimePointId, TemporalError> {
        ids.get(name)
            .copied()
            .ok_or_else(|| err(at, format!("edge refers to unknown node `{name}`")))
    };
    let int = |at: usize, s: &str| -> Result<i64, TemporalError> {
        s.trim()
            .parse::<i64>()
            .map_err(|_| err(at, format!("`{s}` is not an integer value")))
    };
    let mut requirements: Vec<(TimePointId, TimePointId, i64)> = Vec::new();
    let mut labelled: HashMap<String, LabelledEdges> = HashMap::new();
    let mut plain: HashMap<(TimePointId, TimePointId), (usize, i64)> = HashMap::new();
    let mut order: Vec<String> = Vec::new();
    for e in &edges {
        let (s, t) = (find(e.at, &e.source)?, find(e.at, &e.target)?);
        let kind = e.data.get("Type").map_or("requirement", String::as_str);
        let value = e.data.get("Value").filter(|v| !v.is_empty());
        let labelled_value = e.data.get("LabeledValue").filter(|v| !v.is_empty());
        if kind != "contingent" {
            if let Some(v) = value {
                requirements.push((s, t, int(e.at, v)?));
            }
            continue;
        }
        if let Some(lv) = labelled_value {
            let lv = lv.trim_start_matches('{').trim_end_matches('}').trim();
            let upper = lv.starts_with("UC(");
            if !upper && !lv.starts_with("LC(") {
                return Err(err(
                    e.at,
                    format!("contingent edge value `{lv}` is not LC(C):l or UC(C):-u"),
                ));
            }
            let close = lv
                .find("):")
                .ok_or_else(|| err(e.at, format!("bad labelled value `{lv}`")))?;
            let name = lv[3..close].to_string();
            let v = int(e.at, &lv[close + 2..])?;
            let entry = labelled.entry(name.clone()).or_insert_with(|| {
                order.push(name.clone());
                (e.at, None, None, None)
            });
            if upper {
                if e.source != name {
                    return Err(err(
                        e.at,
                        format!("upper-case edge of `{name}` must leave `{name}`"),
                    ));
                }
                entry.3 = Some(-v);
                entry.1 = entry.1.or(Some(t));
            } else {
                if e.target != name {
                    return Err(err(
                        e.at,
                        format!("lower-case edge of `{name}` must enter `{name}`"),
                    ));
                }
                entry.2 = Some(v);
                entry.1 = entry.1.or(Some(s));
            }
        } else if let Some(v) = value {
            plain.insert((s, t), (e.at, int(e.at, v)?));
        } else {
            return Err(err(e.at, "contingent edge without a value".into()));
        }
    }
    for (s, t, w) in requirements {
        net.add_requirement(s, t, None, Some(w))
            .expect("known points");
    }
    for name in order {
        let (at, a, lo, hi) = labelled[&name];
        let c = find(at, &name)?;
        let (Some(a), Some(lo), Some(hi)) = (a, lo, hi) else {
            return Err(err(
                at,
                format!("contingent link of `{name}` lacks its LC or UC edge"),
            ));
        };
        net.add_contingent(a, c, lo, hi)
            .map_err(|e| err(at, e.to_string()))?;
    }
    let mut pairs: Vec<_> = plain.iter().map(|(&k, &v)| (k, v)).collect();
    pairs.sort_by_key(|&(_, (at, _))| at);
    let mut plain_links = 0;
    for ((p, q), (at, v)) in pairs {
        let Some(&(_, back)) = plain.get(&(q, p)) else {
            return Err(err(at, "contingent edge without its reverse edge".into()));
        };
        // The edge from activation to contingent point carries u ≥ 0, the reverse −l ≤ 0.
        let forward = v >= 0 && back <= 0 && (v > 0 || back < 0);
        if !forward {
            continue;
        }
        net.add_contingent(p, q, -back, v)
            .map_err(|e| err(at, e.to_string()))?;
        plain_links += 1;
    }
    if 2 * plain_links != plain.len() {
        return Err(err(
            0,
            "ambiguous contingent edge pair (both values 0)".into(),
        ));
    }
    Ok(net)
}

fn escape(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// Writes a network in the CSTNU Tool's GraphML format (labelled contingent edges).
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
    let mut edges = Vec::new();
    for r in net.requirements() {
        if let Some(u) = r.upper {
            edges.push((r.from, r.to, "requirement", "Value", u.to_string()));
        }
        if let Some(l) = r.lower {
            edges.push((
                r.to,
                r.from,
                "requirement",
                "Value",
                (-i128::from(l)).to_string(),
            ));
        }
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
