//! `keen check`: parse, resolve and validate a domain (and a problem), report diagnostics and
//! a summary of the model.
//!
//! [`check_files`] reads the files and returns a [`CheckReport`] (data); [`render_text`] and
//! [`render_json`] turn it into the two output formats. A report is *valid* when it has no
//! error (warnings allowed).
//!
//! ```no_run
//! let report = keen::check::check_files("d.ddl".as_ref(), Some("p.pdl".as_ref())).unwrap();
//! print!("{}", keen::check::render_text(&report));
//! assert!(report.is_valid());
//! ```

use std::path::{Path, PathBuf};

use serde::Serialize;

use domain_lang::diagnostic::Span;
use domain_lang::diagnostic::{self, SourceFile};
use domain_lang::lower::{analyze, Diagnostics};
use domain_lang::model::{
    ComponentKind, Controllability, ControllabilitySource, Domain, Problem, TokenKind,
};

use crate::reachability::Reachability;

/// Why the input files could not even be read.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is larger than the 4 GiB a span can address.
    #[error("{} is too large ({size} bytes; at most 4 GiB)", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
    },
}

/// Everything `keen check` found.
#[derive(Debug)]
pub struct CheckReport {
    /// The domain file (name as given, text).
    pub domain_file: SourceFile,
    /// The problem file, if one was given.
    pub problem_file: Option<SourceFile>,
    /// Diagnostics per file (those of a problem embedded in the domain file are in `domain`).
    pub diagnostics: Diagnostics,
    /// Summary of the domain, when it has no error.
    pub domain: Option<DomainSummary>,
    /// Summary of the problem, when it and the domain have no error.
    pub problem: Option<ProblemSummary>,
    /// The values reachable by the domain alone ([`crate::reachability`]), when asked and the
    /// inputs have no error (`Err`: the generated model was rejected, a bug).
    pub reachability: Option<Result<Reachability, String>>,
}

impl CheckReport {
    /// No error (warnings allowed), and the reachability check (if asked) ran.
    pub fn is_valid(&self) -> bool {
        !self.diagnostics.has_errors() && !matches!(self.reachability, Some(Err(_)))
    }
}

/// What a domain holds.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct DomainSummary {
    /// Domain name.
    pub name: String,
    /// Origin of the temporal module.
    pub origin: i64,
    /// Horizon of the temporal module.
    pub horizon: i64,
    /// Number of components.
    pub components: usize,
    /// Number of timelines.
    pub timelines: usize,
    /// Number of values over all component types.
    pub values: usize,
    /// Number of allowed transitions (successor entries).
    pub transitions: usize,
    /// Number of synchronizations (distinct triggers).
    pub synchronizations: usize,
    /// Number of synchronization rules (alternatives over all triggers).
    pub sync_rules: usize,
    /// Uncontrollable values, as `Type.Value`.
    pub uncontrollable_values: Vec<String>,
    /// External timelines, as `Component.timeline`.
    pub external_timelines: Vec<String>,
    /// Resource timelines with their levels, in timeline order.
    pub resources: Vec<ResourceRow>,
    /// Who decides what, and why ([`ControllabilityTable`]).
    pub controllability: ControllabilityTable,
}

/// Which values are uncontrollable, which timelines external, and what in the source made them
/// so (the rules are [`ControllabilitySource`]'s and `domain_lang::lower`'s timeline tags).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ControllabilityTable {
    /// Every uncontrollable value, and every value made controllable by a `<c>` marker.
    pub values: Vec<ValueControllability>,
    /// Every external timeline (its tokens are observations).
    pub external_timelines: Vec<TimelineTag>,
    /// Every `trex_external` timeline (planned; its bounded activities are uncontrollable).
    pub delegated_timelines: Vec<TimelineTag>,
}

/// One value's row of the [`ControllabilityTable`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ValueControllability {
    /// `Type.Value`.
    pub value: String,
    /// `"uncontrollable"` or `"controllable"`.
    pub controllability: &'static str,
    /// `"prefix"`, `"marker"`, `"tag"` or `"default"`.
    pub source: &'static str,
    /// The account, e.g. ``tag `trex_external` on Camera.camera``.
    pub why: String,
    /// Where the reason is written, `file:line:col`.
    pub at: String,
}

/// One timeline's row of the [`ControllabilityTable`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct TimelineTag {
    /// `Component.timeline`.
    pub timeline: String,
    /// The tag that decides (`uncontrollable`, `external`, `trex_external`).
    pub tag: String,
    /// Where the tag is written, `file:line:col`.
    pub at: String,
}

/// One resource timeline: its kind and levels (PLATINUm's defaults resolved:
/// [`domain_lang::model::ComponentKind::resource_levels`]).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ResourceRow {
    /// `Component.timeline`.
    pub timeline: String,
    /// The component type.
    pub component_type: String,
    /// `"renewable"` or `"consumable"`.
    pub kind: &'static str,
    /// Lowest level allowed.
    pub min: i64,
    /// Highest level allowed (a renewable's capacity).
    pub max: i64,
    /// Level at the origin.
    pub initial: i64,
    /// Whether the source states the initial level (a consumable's third number); otherwise
    /// it is PLATINUm's default, the maximum.
    pub initial_given: bool,
    /// Where the component type is declared, `file:line:col`.
    pub at: String,
}

/// What a problem holds.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ProblemSummary {
    /// Problem name.
    pub name: String,
    /// Facts (on planned timelines).
    pub facts: usize,
    /// Goals.
    pub goals: usize,
    /// Observations (facts or goals on external timelines).
    pub observations: usize,
    /// Relations between problem tokens.
    pub relations: usize,
    /// Origin.
    pub origin: i64,
    /// Horizon.
    pub horizon: i64,
}

fn read(path: &Path) -> Result<SourceFile, CheckError> {
    let bytes = std::fs::read(path).map_err(|source| CheckError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if bytes.len() > u32::MAX as usize {
        return Err(CheckError::TooLarge {
            path: path.to_path_buf(),
            size: bytes.len() as u64,
        });
    }
    // Not UTF-8: read as Mac OS Roman, as PLATINUm's files from classic Mac OS are (its 0xCA,
    // a no-break space, is then white space with a warning); any other stray byte becomes a
    // character the lexer reports with its position.
    let text = domain_lang::source::decode(&bytes).0;
    Ok(SourceFile::new(path.display().to_string(), text))
}

/// Read, parse, lower and validate `domain` and the optional `problem`.
pub fn check_files(domain: &Path, problem: Option<&Path>) -> Result<CheckReport, CheckError> {
    check_files_with(domain, problem, false)
}

/// [`check_files`], with the domain's value reachability when `reachability` is set
/// (`keen check --reachability`).
pub fn check_files_with(
    domain: &Path,
    problem: Option<&Path>,
    reachability: bool,
) -> Result<CheckReport, CheckError> {
    let domain_file = read(domain)?;
    let problem_file = problem.map(read).transpose()?;
    Ok(check_sources_with(domain_file, problem_file, reachability))
}

/// [`check_files`] on texts already read.
pub fn check_sources(domain_file: SourceFile, problem_file: Option<SourceFile>) -> CheckReport {
    check_sources_with(domain_file, problem_file, false)
}

/// [`check_files_with`] on texts already read.
pub fn check_sources_with(
    domain_file: SourceFile,
    problem_file: Option<SourceFile>,
    reachability: bool,
) -> CheckReport {
    let a = analyze(
        &domain_file.text,
        problem_file.as_ref().map(|f| f.text.as_str()),
    );
    let reachability = match (&a.domain, reachability && !a.diagnostics.has_errors()) {
        (Some(d), true) => Some(
            crate::reachability::reachability(d, a.problem.as_ref()).map_err(|e| e.to_string()),
        ),
        _ => None,
    };
    CheckReport {
        domain: a.domain.as_ref().map(|d| summarize_domain(d, &domain_file)),
        problem: a.problem.as_ref().map(summarize_problem),
        domain_file,
        problem_file,
        diagnostics: a.diagnostics,
        reachability,
    }
}

fn at(file: &SourceFile, span: Span) -> String {
    let lc = file.line_col(span.start);
    format!("{}:{}:{}", file.name, lc.line, lc.col)
}

fn controllability_table(d: &Domain, file: &SourceFile) -> ControllabilityTable {
    let values = d
        .values
        .iter()
        .filter(|v| {
            v.controllability == Controllability::Uncontrollable
                || matches!(v.controllability_source, ControllabilitySource::Marker(_))
        })
        .map(|v| {
            let (source, span) = match &v.controllability_source {
                ControllabilitySource::Default => ("default", v.span),
                ControllabilitySource::Prefix => ("prefix", v.span),
                ControllabilitySource::Marker(s) => ("marker", *s),
                ControllabilitySource::Tag { span, .. } => ("tag", *span),
            };
            ValueControllability {
                value: format!("{}.{}", d.component_types[v.component_type].name, v.name),
                controllability: match v.controllability {
                    Controllability::Controllable => "controllable",
                    Controllability::Uncontrollable => "uncontrollable",
                },
                source,
                why: v.controllability_source.describe(d, v.controllability),
                at: at(file, span),
            }
        })
        .collect();
    let row = |t, tag: &str, span| TimelineTag {
        timeline: d.timeline_name(t),
        tag: tag.to_string(),
        at: at(file, span),
    };
    ControllabilityTable {
        values,
        external_timelines: d
            .timelines
            .ids()
            .filter_map(|t| {
                let (tag, span) = d.timelines[t].external_tag.as_ref()?;
                Some(row(t, tag, *span))
            })
            .collect(),
        delegated_timelines: d
            .timelines
            .ids()
            .filter_map(|t| Some(row(t, "trex_external", d.timelines[t].delegated?)))
            .collect(),
    }
}

fn summarize_domain(d: &Domain, file: &SourceFile) -> DomainSummary {
    DomainSummary {
        controllability: controllability_table(d, file),
        name: d.name.clone(),
        origin: d.temporal_module.origin,
        horizon: d.temporal_module.horizon,
        components: d.components.len(),
        timelines: d.timelines.len(),
        values: d.values.len(),
        transitions: d.transition_count(),
        synchronizations: d.synchronizations.len(),
        sync_rules: d.sync_rules.len(),
        uncontrollable_values: d
            .values
            .iter()
            .filter(|v| v.controllability == Controllability::Uncontrollable)
            .map(|v| format!("{}.{}", d.component_types[v.component_type].name, v.name))
            .collect(),
        external_timelines: d
            .timelines
            .ids()
            .filter(|&t| d.timelines[t].external)
            .map(|t| d.timeline_name(t))
            .collect(),
        resources: resource_rows(d, file),
    }
}

fn resource_rows(d: &Domain, file: &SourceFile) -> Vec<ResourceRow> {
    d.timelines
        .ids()
        .filter_map(|t| {
            let ty = &d.component_types[d.timeline_type(t)];
            let (min, max, initial) = ty.kind.resource_levels()?;
            let (kind, initial_given) = match ty.kind {
                ComponentKind::ConsumableResource { initial, .. } => {
                    ("consumable", initial.is_some())
                }
                _ => ("renewable", true),
            };
            Some(ResourceRow {
                timeline: d.timeline_name(t),
                component_type: ty.name.clone(),
                kind,
                min,
                max,
                initial,
                initial_given,
                at: at(file, ty.span),
            })
        })
        .collect()
}

/// One line per resource timeline:
/// `    Battery.level  consumable  levels [5, 35], initially 35 (…)  (d.ddl:4:31)`.
fn render_resources(rows: &[ResourceRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let width = rows.iter().map(|r| r.timeline.len()).max().unwrap_or(0);
    let mut out = "  resources:\n".to_string();
    for r in rows {
        let what = match (r.kind, r.initial_given) {
            ("renewable", _) => format!(
                "capacity {}: requirements hold at most {} units at once",
                r.max,
                r.max - r.min
            ),
            (_, true) => format!("levels [{}, {}], initially {}", r.min, r.max, r.initial),
            (_, false) => format!(
                "levels [{}, {}], initially {} (the maximum: no initial level given)",
                r.min, r.max, r.initial
            ),
        };
        out += &format!(
            "    {:width$}  {:10}  {what}  ({})\n",
            r.timeline, r.kind, r.at
        );
    }
    out
}

fn summarize_problem(p: &Problem) -> ProblemSummary {
    ProblemSummary {
        name: p.name.clone(),
        facts: p.tokens_of(TokenKind::Fact).count(),
        goals: p.tokens_of(TokenKind::Goal).count(),
        observations: p.tokens_of(TokenKind::Observation).count(),
        relations: p.relations.len(),
        origin: p.origin,
        horizon: p.horizon,
    }
}

fn list(items: &[String]) -> String {
    if items.is_empty() {
        "none".to_string()
    } else {
        items.join(", ")
    }
}

/// The table, one line per row: `    Type.Value  uncontrollable  prefix `_`  (d.ddl:3:9)`.
fn render_controllability(t: &ControllabilityTable) -> String {
    let mut out = String::new();
    if t.values.is_empty() && t.external_timelines.is_empty() && t.delegated_timelines.is_empty() {
        return out;
    }
    out += "  controllability (why):\n";
    let width = t
        .values
        .iter()
        .map(|v| v.value.len())
        .chain(t.external_timelines.iter().map(|x| x.timeline.len()))
        .chain(t.delegated_timelines.iter().map(|x| x.timeline.len()))
        .max()
        .unwrap_or(0);
    for v in &t.values {
        out += &format!(
            "    {:width$}  {:14}  {}  ({})\n",
            v.value, v.controllability, v.why, v.at
        );
    }
    for x in &t.external_timelines {
        out += &format!(
            "    {:width$}  {:14}  tag `{}`: its tokens are observations  ({})\n",
            x.timeline, "external", x.tag, x.at
        );
    }
    for x in &t.delegated_timelines {
        out += &format!(
            "    {:width$}  {:14}  tag `{}`: planned, its bounded activities uncontrollable  ({})\n",
            x.timeline, "delegated", x.tag, x.at
        );
    }
    out
}

/// The text rendering: diagnostics (file:line:col, source line, underline, help), then the
/// summary and a verdict line.
pub fn render_text(r: &CheckReport) -> String {
    let mut out = diagnostic::render_text(&r.diagnostics.domain, &r.domain_file);
    if let Some(pf) = &r.problem_file {
        if !out.is_empty() && !r.diagnostics.problem.is_empty() {
            out.push('\n');
        }
        out += &diagnostic::render_text(&r.diagnostics.problem, pf);
    }
    if !out.is_empty() {
        out.push('\n');
    }
    if let Some(d) = &r.domain {
        out += &format!(
            "domain {}: {} components, {} timelines, {} values, {} transitions, {} synchronizations ({} rules), horizon [{}, {}]\n",
            d.name, d.components, d.timelines, d.values, d.transitions, d.synchronizations, d.sync_rules, d.origin, d.horizon
        );
        out += &format!(
            "  uncontrollable values: {}\n",
            list(&d.uncontrollable_values)
        );
        out += &format!("  external timelines: {}\n", list(&d.external_timelines));
        out += &render_controllability(&d.controllability);
        out += &render_resources(&d.resources);
    }
    if let Some(p) = &r.problem {
        out += &format!(
            "problem {}: {} facts, {} goals, {} observations, {} relations, horizon [{}, {}]\n",
            p.name, p.facts, p.goals, p.observations, p.relations, p.origin, p.horizon
        );
    }
    match &r.reachability {
        Some(Ok(reach)) => out += &crate::reachability::render_text(reach),
        Some(Err(e)) => out += &format!("error: reachability: {e}\n"),
        None => {}
    }
    let (e, w) = (r.diagnostics.error_count(), r.diagnostics.warning_count());
    out += &format!(
        "{}: {e} error(s), {w} warning(s)\n",
        if r.is_valid() { "valid" } else { "invalid" }
    );
    out
}

#[derive(Serialize)]
struct JsonReport<'a> {
    valid: bool,
    errors: usize,
    warnings: usize,
    diagnostics: Vec<serde_json::Value>,
    domain: Option<&'a DomainSummary>,
    problem: Option<&'a ProblemSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reachability: Option<serde_json::Value>,
}

/// The JSON rendering: `{valid, errors, warnings, diagnostics: [...], domain, problem}`, each
/// diagnostic as in [`domain_lang::diagnostic::render_json`] (with its `file`).
pub fn render_json(r: &CheckReport) -> serde_json::Value {
    let mut diagnostics = Vec::new();
    let mut add = |v: serde_json::Value| {
        if let serde_json::Value::Array(items) = v {
            diagnostics.extend(items);
        }
    };
    add(diagnostic::render_json(
        &r.diagnostics.domain,
        &r.domain_file,
    ));
    if let Some(pf) = &r.problem_file {
        add(diagnostic::render_json(&r.diagnostics.problem, pf));
    }
    let report = JsonReport {
        valid: r.is_valid(),
        errors: r.diagnostics.error_count(),
        warnings: r.diagnostics.warning_count(),
        diagnostics,
        domain: r.domain.as_ref(),
        problem: r.problem.as_ref(),
        reachability: r.reachability.as_ref().map(|x| match x {
            Ok(reach) => crate::reachability::render_json(reach),
            Err(e) => serde_json::json!({ "error": e }),
        }),
    };
    serde_json::to_value(report).unwrap_or(serde_json::Value::Null)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOMAIN: &str = "DOMAIN D { TEMPORAL_MODULE t = [0, 50], 50;
        COMP_TYPE SingletonStateVariable T (A(), _B()) {
            VALUE A() [1, +INF] MEETS { _B(); }
            VALUE _B() [2, 5] MEETS { A(); } }
        COMPONENT C { FLEXIBLE tl(uncontrollable) } : T; }";

    #[test]
    fn summary_of_a_valid_domain_and_problem() {
        let p = "PROBLEM P (DOMAIN D) { f <fact> C.tl.A() AT [0, 0] [1, 10] [1, 10]; }";
        let r = check_sources(
            SourceFile::new("d.ddl", DOMAIN),
            Some(SourceFile::new("p.pdl", p)),
        );
        assert!(r.is_valid(), "{}", render_text(&r));
        let d = r.domain.as_ref().unwrap();
        assert_eq!((d.components, d.values, d.transitions), (1, 2, 2));
        assert_eq!(d.uncontrollable_values, vec!["T._B"]);
        assert_eq!(d.external_timelines, vec!["C.tl"]);
        let p = r.problem.as_ref().unwrap();
        assert_eq!((p.facts, p.goals, p.observations), (0, 0, 1));
        let text = render_text(&r);
        assert!(
            text.ends_with("valid: 0 error(s), 0 warning(s)\n"),
            "{text}"
        );
        let j = render_json(&r);
        assert_eq!(j["valid"], true);
        assert_eq!(j["domain"]["values"], 2);
    }

    #[test]
    fn resources_are_rows_with_their_levels() {
        let d = "DOMAIN D { TEMPORAL_MODULE t = [0, 50], 50;
            COMP_TYPE RenewableResource P (4)
            COMP_TYPE ConsumableResource B (1, 9)
            COMPONENT Pw { FLEXIBLE p(primitive) } : P;
            COMPONENT Bt { FLEXIBLE b(primitive) } : B; }";
        let r = check_sources(SourceFile::new("d.ddl", d), None);
        assert!(r.is_valid(), "{}", render_text(&r));
        let rows = &r.domain.as_ref().unwrap().resources;
        let got: Vec<(&str, &str, i64, i64, i64, bool)> = rows
            .iter()
            .map(|r| {
                (
                    r.timeline.as_str(),
                    r.kind,
                    r.min,
                    r.max,
                    r.initial,
                    r.initial_given,
                )
            })
            .collect();
        assert_eq!(
            got,
            [
                ("Pw.p", "renewable", 0, 4, 4, true),
                ("Bt.b", "consumable", 1, 9, 9, false)
            ]
        );
        assert_eq!(rows[1].at, "d.ddl:3:42");
        let text = render_text(&r);
        assert!(text.contains("  resources:\n"), "{text}");
        assert!(!text.contains("not supported"), "{text}");
    }

    #[test]
    fn errors_are_located_in_their_file() {
        let p = "PROBLEM P (DOMAIN D) {\n  f <fact> C.tl.Z() AT [0, 0] [1, 10] [1, 10];\n}";
        let r = check_sources(
            SourceFile::new("d.ddl", DOMAIN),
            Some(SourceFile::new("p.pdl", p)),
        );
        assert!(!r.is_valid());
        let text = render_text(&r);
        assert!(text.contains("--> p.pdl:2:17"), "{text}");
        assert!(text.contains("invalid: 1 error(s)"), "{text}");
        let j = render_json(&r);
        assert_eq!(j["diagnostics"][0]["file"], "p.pdl");
        assert_eq!(j["diagnostics"][0]["code"], "E0209");
    }
}
