//! `keen dc`: dynamic-controllability check of an STNU file (CSTNU Tool GraphML `.stnu` or
//! our text format, see `planner/src/temporal/FORMAT.md`).

use std::path::PathBuf;
use std::time::Instant;

use planner::temporal::{
    check_with, dispatchable_with, is_dc, read_graphml, read_text, Algorithm, Conflict, EdgeCase,
    LinkRef, Semantics, Stnu,
};
use serde_json::json;

/// What `keen dc` was asked.
#[derive(Clone, Debug)]
pub struct DcRequest {
    /// The network file.
    pub file: PathBuf,
    /// Which checker.
    pub algorithm: Algorithm,
    /// When the controller may react.
    pub semantics: Semantics,
    /// Print the conflict when not DC.
    pub explain: bool,
    /// Write the dispatchable form (JSON) here when DC.
    pub dispatchable: Option<PathBuf>,
    /// JSON output instead of text.
    pub json: bool,
}

/// What `keen dc` prints and returns.
#[derive(Clone, Debug)]
pub struct DcOutcome {
    /// Standard output.
    pub stdout: String,
    /// Exit code ([`crate::exit`]).
    pub exit_code: u8,
}

/// Reads a network: GraphML when the text starts with `<`, our text format otherwise.
pub fn read_network(name: &str, text: &str) -> Result<Stnu, planner::temporal::TemporalError> {
    if text
        .trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<')
    {
        read_graphml(name, text)
    } else {
        read_text(name, text)
    }
}

fn link_text(net: &Stnu, link: LinkRef) -> String {
    let b = |v: Option<i64>, inf: &str| v.map_or(inf.to_string(), |v| v.to_string());
    match link {
        LinkRef::Requirement(i) => {
            let r = net.requirements()[i];
            format!(
                "req {} {} [{}, {}]",
                net.name(r.from),
                net.name(r.to),
                b(r.lower, "-inf"),
                b(r.upper, "+inf")
            )
        }
        LinkRef::Contingent(i) => {
            let c = net.contingents()[i];
            format!(
                "ctg {} {} [{}, {}]",
                net.name(c.activation),
                net.name(c.contingent),
                c.lower,
                c.upper
            )
        }
    }
}

fn case_text(case: EdgeCase) -> &'static str {
    match case {
        EdgeCase::Ordinary => "",
        EdgeCase::LowerCase => "LC ",
        EdgeCase::UpperCase => "UC ",
    }
}

/// A conflict as JSON: its value, edges (with the link each comes from) and links.
pub fn conflict_json(net: &Stnu, c: &Conflict) -> serde_json::Value {
    json!({
        "value": i64::try_from(c.value).ok(),
        "edges": c.edges.iter().map(|e| json!({
            "from": net.name(e.from),
            "to": net.name(e.to),
            "weight": e.weight,
            "case": e.case,
            "link": link_text(net, e.link),
        })).collect::<Vec<_>>(),
        "links": c.links().into_iter().map(|l| link_text(net, l)).collect::<Vec<_>>(),
    })
}

/// A conflict as text: its value and one line per edge, with the link it comes from.
pub fn conflict_text(net: &Stnu, c: &Conflict) -> String {
    let mut s = format!(
        "conflict: semi-reducible negative cycle of value {} over {} links\n",
        c.value,
        c.links().len()
    );
    for e in &c.edges {
        s.push_str(&format!(
            "  {} --{}{}--> {}    from: {}\n",
            net.name(e.from),
            case_text(e.case),
            e.weight,
            net.name(e.to),
            link_text(net, e.link)
        ));
    }
    s
}

/// Runs `keen dc`: reads, checks, reports; bad input gives exit code 2 and a message.
pub fn run(req: &DcRequest) -> DcOutcome {
    let fail = |message: String| DcOutcome {
        stdout: if req.json {
            format!("{:#}\n", json!({ "error": message }))
        } else {
            format!("error: {message}\n")
        },
        exit_code: crate::exit::INPUT,
    };
    let name = req.file.display().to_string();
    let text = match std::fs::read_to_string(&req.file) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read {name}: {e}")),
    };
    let net = match read_network(&name, &text) {
        Ok(n) => n,
        Err(e) => return fail(e.to_string()),
    };
    // RUL⁻ does not decide lower bounds 0 with instantaneous reaction: the report names the
    // algorithm that decided.
    let decided_by = req.algorithm.deciding(&net, req.semantics);
    let start = Instant::now();
    let dc = match is_dc(&net, decided_by, req.semantics) {
        Ok(v) => v,
        Err(e) => return fail(e.to_string()),
    };
    let check_ms = start.elapsed().as_secs_f64() * 1e3;
    // The conflict comes from Morris's path bookkeeping (RUL⁻ keeps none): only on request.
    let conflict = if !dc && req.explain {
        match check_with(&net, Algorithm::Morris, req.semantics) {
            Ok(v) => v.conflict,
            Err(e) => return fail(e.to_string()),
        }
    } else {
        None
    };
    let mut written = None;
    if let (true, Some(out)) = (dc, &req.dispatchable) {
        let form = match dispatchable_with(&net, req.semantics) {
            Ok(Ok(form)) => form,
            Ok(Err(_)) => return fail("the checkers disagree; please report this network".into()),
            Err(e) => return fail(e.to_string()),
        };
        let body = serde_json::to_string_pretty(&form).expect("serialisable");
        if let Err(e) = std::fs::write(out, body + "\n") {
            return fail(format!("cannot write {}: {e}", out.display()));
        }
        written = Some((
            out.display().to_string(),
            form.edges().len(),
            form.waits().len(),
        ));
    }
    let algorithm = match decided_by {
        Algorithm::Morris => "morris",
        Algorithm::Rul => "rul",
    };
    let semantics = req.semantics;
    let stdout = if req.json {
        let value = json!({
            "file": name,
            "algorithm": algorithm,
            "semantics": semantics,
            "dynamically_controllable": dc,
            "check_time_ms": check_ms,
            "time_points": net.len(),
            "requirement_links": net.requirements().len(),
            "contingent_links": net.contingents().len(),
            "conflict": conflict.as_ref().map(|c| conflict_json(&net, c)),
            "dispatchable": written.as_ref().map(|(p, e, w)| json!({"file": p, "edges": e, "waits": w})),
        });
        format!("{value:#}\n")
    } else {
        let mut s = format!(
            "{name}: {} time points, {} requirement links, {} contingent links\n",
            net.len(),
            net.requirements().len(),
            net.contingents().len()
        );
        s.push_str(&format!(
            "{}: {} ({algorithm}, {semantics} semantics), checked in {check_ms:.3} ms\n",
            if dc { "DC" } else { "NOT DC" },
            if dc {
                "dynamically controllable"
            } else {
                "not dynamically controllable"
            },
        ));
        if let Some(c) = &conflict {
            s.push_str(&conflict_text(&net, c));
        } else if !dc {
            s.push_str("(--explain prints the conflict: a semi-reducible negative cycle)\n");
        }
        if let Some((p, e, w)) = &written {
            s.push_str(&format!(
                "dispatchable form: {e} edges, {w} waits, written to {p}\n"
            ));
        }
        s
    };
    DcOutcome {
        stdout,
        exit_code: if dc {
            crate::exit::OK
        } else {
            crate::exit::NEGATIVE
        },
    }
}
