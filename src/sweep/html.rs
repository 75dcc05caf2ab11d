//! `report.html`: one self-contained page (inline CSS and SVG, no script, no network) with
//! the summary, the five figures (chart and tables), every row, and per instance the Gantt
//! view of its flexible plan and the traces of its simulated runs.

use std::fmt::Write as _;

use super::charts;
use super::row::Status;
use super::tables::{self, figure_tables, summary_lines, Table, FIGURES};
use super::{SweepError, SweepResult};

const STYLE: &str = "
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1200px; color: #222; }
h1 { margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.45em; text-align: left; white-space: nowrap; }
td.num { text-align: right; }
th { background: #f0f3f7; }
td.na { color: #999; }
td.bad { color: #b00; font-weight: bold; }
svg { max-width: 100%; height: auto; display: block; margin: 0.5em 0; }
details { border: 1px solid #ddd; border-radius: 4px; margin: 0.4em 0; padding: 0.3em 0.6em; }
summary { cursor: pointer; font-weight: bold; }
.status-controller { color: #1a7f37; }
.status-no_dc_plan { color: #666; }
.status-limit { color: #b35900; }
.status-error { color: #b00; }
.scroll { overflow-x: auto; }
";

/// Escapes text for HTML content and attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// An SVG document as inline HTML: inside HTML the namespace is implied, and the page must
/// name no address at all.
fn inline_svg(svg: &str) -> String {
    svg.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
}

fn table_html(t: &Table) -> String {
    let mut s = String::from("<div class=\"scroll\"><table><thead><tr>");
    for h in &t.header {
        let _ = write!(s, "<th>{}</th>", escape(h));
    }
    s.push_str("</tr></thead><tbody>\n");
    for r in &t.rows {
        s.push_str("<tr>");
        for c in r {
            let class = match c.as_str() {
                "N/A" | "–" | "" => " class=\"na\"",
                "limit" | "error" => " class=\"bad\"",
                _ if c.starts_with(|ch: char| ch.is_ascii_digit() || ch == '≤') => {
                    " class=\"num\""
                }
                _ => "",
            };
            let _ = write!(s, "<td{class}>{}</td>", escape(c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table></div>\n");
    s
}

/// Every row with every CSV column.
fn rows_table(result: &SweepResult) -> Table {
    Table {
        header: tables::csv_header(&result.rows)
            .iter()
            .map(|h| h.to_string())
            .collect(),
        rows: tables::csv_rows(&result.rows),
    }
}

/// The page.
pub(crate) fn report(
    result: &SweepResult,
    charts: &[(String, String)],
) -> Result<String, SweepError> {
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>keen benchmark sweep</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <h1>keen benchmark sweep</h1>\n<p>The rover family of the paper's §6: pictures × \
         visibility windows × flexibility, every instance through planning, native and game DC \
         checks, strategy synthesis (plain and time-optimal) and simulated execution.</p>\n"
    );
    let lines = summary_lines(result);
    let _ = write!(s, "<p>{}</p>\n<ul>\n", escape(&lines[0]));
    for l in &lines[1..] {
        let _ = writeln!(s, "<li>{}</li>", escape(l));
    }
    s.push_str("</ul>\n<h3>Slowest instances</h3>\n");
    s.push_str(&table_html(&tables::slowest_table(result)));
    let tables = figure_tables(&result.rows);
    for (fig, (stem, title)) in FIGURES.iter().enumerate() {
        let _ = writeln!(s, "<h2 id=\"{stem}\">{}</h2>", escape(title));
        if let Some((_, svg)) = charts.get(fig) {
            s.push_str(&inline_svg(svg));
        }
        for (_, caption, t) in tables.iter().filter(|(f, _, _)| *f == fig) {
            let _ = writeln!(s, "<p>{}</p>", escape(caption));
            s.push_str(&table_html(t));
        }
    }
    s.push_str("<h2 id=\"rows\">All rows (results.csv)</h2>\n");
    s.push_str(&table_html(&rows_table(result)));
    s.push_str("<h2 id=\"instances\">Instances: flexible plans and simulated runs</h2>\n");
    for (row, detail) in result.rows.iter().zip(&result.details) {
        let _ = writeln!(
            s,
            "<details id=\"{name}\"><summary>{name}: <span class=\"status-{key}\">{label}</span>{extra}</summary>",
            name = escape(&row.name),
            key = row.status.key(),
            label = escape(row.status.label()),
            extra = if row.detail.is_empty() {
                String::new()
            } else {
                format!(" ({})", escape(&row.detail))
            }
        );
        match &detail.plan {
            Some(plan) => {
                s.push_str(&inline_svg(&charts::gantt(&row.name, plan)?));
                for (what, traces) in [
                    ("plain", &detail.traces),
                    ("time-optimal", &detail.traces_optimal),
                ] {
                    if !traces.is_empty() {
                        s.push_str(&inline_svg(&charts::traces(&row.name, plan, traces, what)?));
                    }
                }
            }
            None => {
                let why = match row.status {
                    Status::NoDcPlan => "No dynamically controllable plan exists (the planner's search space was exhausted).",
                    _ => "No plan to show.",
                };
                let _ = writeln!(s, "<p>{why}</p>");
            }
        }
        s.push_str("</details>\n");
    }
    s.push_str("</body>\n</html>\n");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_svg_are_made_safe_for_the_page() {
        assert_eq!(
            escape("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
        let svg = "<svg width=\"1\" xmlns=\"http://www.w3.org/2000/svg\">\n</svg>\n";
        assert_eq!(inline_svg(svg), "<svg width=\"1\">\n</svg>\n");
    }
}
