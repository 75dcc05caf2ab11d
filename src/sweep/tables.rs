//! `results.csv` and `results.md`: the rows as data, and as the paper's Figures 4–8
//! (rows: pictures with their horizon; column groups: visibility windows; columns: flex).

use std::fmt::Write as _;

use tga::game::Verdict;

use super::row::{MeanSd, Status, SweepRow};
use super::SweepResult;
use crate::rover::Variant;

/// The columns of `results.csv`, in order.
pub const CSV_HEADER: [&str; 29] = [
    "name",
    "pictures",
    "windows",
    "flex",
    "horizon",
    "semantics",
    "status",
    "plan_tokens",
    "model_locations",
    "model_edges",
    "model_clocks",
    "model_bytes",
    "generation_s",
    "planning_s",
    "native_dc",
    "native_dc_s",
    "game_verdict",
    "game_states",
    "game_dc_s",
    "strategy_s",
    "strategy_optimal_s",
    "exec_mean_s",
    "exec_sd_s",
    "exec_optimal_mean_s",
    "exec_optimal_sd_s",
    "optimal_goal_bound_s",
    "violations",
    "total_s",
    "detail",
];

/// The columns a sweep with a non-plain variant adds before `detail` (a plain sweep writes
/// [`CSV_HEADER`] alone, the paper's table as it always was).
pub const VARIANT_COLUMNS: [&str; 3] = ["variant", "plan_nodes", "recharges"];

/// Whether the rows need [`VARIANT_COLUMNS`].
fn has_variants(rows: &[SweepRow]) -> bool {
    rows.iter().any(|r| r.variant != Variant::Plain)
}

/// The columns of the rows' `results.csv`: [`CSV_HEADER`], with [`VARIANT_COLUMNS`] before
/// `detail` when a row is not of the plain family.
pub fn csv_header(rows: &[SweepRow]) -> Vec<&'static str> {
    let mut h = CSV_HEADER.to_vec();
    if has_variants(rows) {
        let detail = h.pop();
        h.extend(VARIANT_COLUMNS);
        h.extend(detail);
    }
    h
}

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

fn secs(v: Option<f64>) -> String {
    v.map(|v| format!("{v:.6}")).unwrap_or_default()
}

fn dur(v: Option<f64>) -> String {
    v.map(|v| format!("{v:.3}")).unwrap_or_default()
}

/// A CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180).
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The game verdict's word.
pub fn verdict_word(v: Verdict) -> &'static str {
    match v {
        Verdict::Winning => "winning",
        Verdict::Losing => "losing",
        Verdict::Unknown => "limit",
    }
}

/// The cells of one row, in [`csv_header`] order (`variants`: with [`VARIANT_COLUMNS`]),
/// unquoted.
pub(crate) fn csv_cells(r: &SweepRow, variants: bool) -> Vec<String> {
    let m = r.model;
    let mut cells = vec![
        r.name.clone(),
        r.pictures.to_string(),
        r.windows.to_string(),
        r.flex.to_string(),
        r.horizon.to_string(),
        r.semantics.name().to_string(),
        r.status.key().to_string(),
        opt(r.plan_tokens),
        opt(m.map(|m| m.locations)),
        opt(m.map(|m| m.edges)),
        opt(m.map(|m| m.clocks)),
        opt(m.map(|m| m.bytes)),
        secs(r.generation_s),
        secs(r.planning_s),
        opt(r.native_dc),
        secs(r.native_dc_s),
        opt(r.game_verdict.map(verdict_word)),
        opt(r.game_states),
        secs(r.game_dc_s),
        secs(r.strategy_s),
        secs(r.strategy_optimal_s),
        dur(r.execution.map(|e| e.mean)),
        dur(r.execution.map(|e| e.sd)),
        dur(r.execution_optimal.map(|e| e.mean)),
        dur(r.execution_optimal.map(|e| e.sd)),
        dur(r.optimal_goal_bound),
        opt(r.violations),
        format!("{:.6}", r.total_s),
    ];
    if variants {
        cells.extend([
            r.variant.name().to_string(),
            opt(r.plan_nodes),
            opt(r.recharges),
        ]);
    }
    cells.push(r.detail.clone());
    cells
}

/// Every row's cells, in [`csv_header`] order.
pub(crate) fn csv_rows(rows: &[SweepRow]) -> Vec<Vec<String>> {
    let variants = has_variants(rows);
    rows.iter().map(|r| csv_cells(r, variants)).collect()
}

/// `results.csv`: the header, then one line per row.
pub fn csv(rows: &[SweepRow]) -> String {
    let mut s = csv_header(rows).join(",");
    s.push('\n');
    for cells in csv_rows(rows) {
        let line: Vec<String> = cells.iter().map(|c| field(c)).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// The distinct values of each axis present in the rows, sorted.
pub(crate) struct Axes {
    pub variants: Vec<Variant>,
    pub pictures: Vec<u32>,
    pub windows: Vec<u32>,
    pub flex: Vec<u32>,
}

impl Axes {
    pub(crate) fn of(rows: &[SweepRow]) -> Axes {
        fn axis<T: Ord>(rows: &[SweepRow], f: fn(&SweepRow) -> T) -> Vec<T> {
            let mut v: Vec<T> = rows.iter().map(f).collect();
            v.sort_unstable();
            v.dedup();
            v
        }
        Axes {
            variants: axis(rows, |r| r.variant),
            pictures: axis(rows, |r| r.pictures),
            windows: axis(rows, |r| r.windows),
            flex: axis(rows, |r| r.flex),
        }
    }
}

/// The row of one instance of one variant.
#[derive(Clone, Copy)]
pub(crate) struct Key {
    pub variant: Variant,
    pub pictures: u32,
    pub windows: u32,
    pub flex: u32,
}

pub(crate) fn find(rows: &[SweepRow], k: Key) -> Option<&SweepRow> {
    rows.iter().find(|r| {
        r.variant == k.variant
            && r.pictures == k.pictures
            && r.windows == k.windows
            && r.flex == k.flex
    })
}

/// The label of a variant's series and table lines: nothing for the plain family.
pub(crate) fn variant_suffix(v: Variant) -> String {
    match v {
        Variant::Plain => String::new(),
        v => format!(", {v}"),
    }
}

/// What a cell shows when the measure is missing: why.
fn missing(r: &SweepRow) -> String {
    match r.status {
        Status::NoDcPlan => "N/A".into(),
        Status::Limit => "limit".into(),
        Status::Error => "error".into(),
        Status::Controller => "–".into(),
    }
}

/// A figure's table: a row per picture count, a column per (windows, flex).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    fn of(rows: &[SweepRow], cell: impl Fn(&SweepRow) -> Option<String>) -> Table {
        let ax = Axes::of(rows);
        let mut header = vec!["pictures (horizon)".to_string()];
        for w in &ax.windows {
            for f in &ax.flex {
                header.push(format!("{w} wind, {f} s flex"));
            }
        }
        // A line per (variant, pictures), the plain family's first.
        let body = ax
            .variants
            .iter()
            .flat_map(|&variant| ax.pictures.iter().map(move |&p| (variant, p)))
            .filter(|&(variant, p)| rows.iter().any(|r| r.variant == variant && r.pictures == p))
            .map(|(variant, p)| {
                let horizon = rows
                    .iter()
                    .find(|r| r.pictures == p)
                    .map_or(0, |r| r.horizon);
                let mut line = vec![format!("{p} (H {horizon}{})", variant_suffix(variant))];
                for &windows in &ax.windows {
                    for &flex in &ax.flex {
                        let key = Key {
                            variant,
                            pictures: p,
                            windows,
                            flex,
                        };
                        line.push(match find(rows, key) {
                            Some(r) => cell(r).unwrap_or_else(|| missing(r)),
                            None => String::new(),
                        });
                    }
                }
                line
            })
            .collect();
        Table { header, rows: body }
    }

    fn markdown(&self) -> String {
        let mut s = format!("| {} |\n|", self.header.join(" | "));
        for _ in 0..self.header.len() {
            s.push_str("---|");
        }
        s.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(|c| c.replace('|', "/")).collect();
            let _ = writeln!(s, "| {} |", cells.join(" | "));
        }
        s
    }
}

pub(crate) fn fmt_s(v: f64) -> String {
    if v >= 10.0 {
        format!("{v:.1}")
    } else if v >= 0.01 {
        format!("{v:.3}")
    } else {
        format!("{v:.5}")
    }
}

fn mean_sd(m: MeanSd) -> String {
    format!("{:.0} ± {:.0}", m.mean, m.sd)
}

/// The titles of the five figures, shared by the tables, the charts and the HTML report.
pub const FIGURES: [(&str, &str); 5] = [
    ("fig4-model-size", "Figure 4. Size of the generated models"),
    ("fig5-planning", "Figure 5. Planning time"),
    (
        "fig6-dc",
        "Figure 6. Dynamic controllability verification time",
    ),
    (
        "fig7-strategy",
        "Figure 7. Strategy generation time (plain and time-optimal)",
    ),
    (
        "fig8-execution",
        "Figure 8. Plan controllers' execution (duration, mean ± sd of the runs)",
    ),
];

/// The figures' tables in order, each with a caption saying what a cell holds; Figure 8
/// has two, (a) plain and (b) time-optimal.
pub(crate) fn figure_tables(rows: &[SweepRow]) -> Vec<(usize, String, Table)> {
    let mut tables = vec![
        (
            0,
            "Cell: bytes of the `.xta` model / locations / edges / clocks.".into(),
            Table::of(rows, |r| {
                r.model
                    .map(|m| format!("{} / {} / {} / {}", m.bytes, m.locations, m.edges, m.clocks))
            }),
        ),
        (
            1,
            "Cell: planning time, seconds.".into(),
            Table::of(rows, |r| r.planning_s.map(fmt_s)),
        ),
    ];
    if has_variants(rows) {
        tables.push((
            1,
            "Cell: planner nodes / `Recharging` tokens of the plan (`–`: no plan).".into(),
            Table::of(rows, |r| {
                let nodes = r.plan_nodes?;
                let recharges = r.recharges.map_or("–".into(), |n| n.to_string());
                Some(format!("{nodes} / {recharges}"))
            }),
        ));
    }
    tables.extend([
        (
            2,
            "Cell: native STNU check / timed game, seconds (with the game's verdict when it is not `winning`).".into(),
            Table::of(rows, |r| {
                let n = r.native_dc_s?;
                let g = match (r.game_dc_s, r.game_verdict) {
                    (Some(g), Some(Verdict::Winning)) => fmt_s(g),
                    (Some(g), Some(v)) => format!("{} ({})", fmt_s(g), verdict_word(v)),
                    _ => "–".into(),
                };
                Some(format!("{} / {g}", fmt_s(n)))
            }),
        ),
        (
            3,
            "Cell: plain / time-optimal strategy synthesis, seconds.".into(),
            Table::of(rows, |r| {
                let p = r.strategy_s?;
                let o = r.strategy_optimal_s.map_or("–".into(), fmt_s);
                Some(format!("{} / {o}", fmt_s(p)))
            }),
        ),
        (
            4,
            "(a) plain controller. Cell: simulated plan duration in seconds, mean ± standard deviation over the runs.".into(),
            Table::of(rows, |r| r.execution.map(mean_sd)),
        ),
        (
            4,
            "(b) time-optimal controller (the controller of the plan bounded by its least controllable makespan W). Cell: simulated plan duration in seconds, mean ± standard deviation over the runs; `≤ W` where no run was simulated.".into(),
            Table::of(rows, |r| {
                r.execution_optimal
                    .map(mean_sd)
                    .or(r.optimal_goal_bound.map(|w| format!("≤ {w:.0}")))
            }),
        ),
    ]);
    tables
}

/// The sweep's settings and the counts per status, one sentence or item per line.
pub(crate) fn summary_lines(result: &SweepResult) -> Vec<String> {
    let rows = &result.rows;
    let mut out = vec![format!(
        "{} instances, {} semantics, in {:.1} s wall time ({} jobs, {} runs per controller, seed {}, timeout {} s per instance).",
        rows.len(),
        result.semantics,
        result.wall_s,
        result.jobs,
        result.runs,
        result.seed,
        result.timeout_s
    )];
    for st in Status::ALL {
        let n = rows.iter().filter(|r| r.status == st).count();
        if n > 0 {
            out.push(format!("{}: {n}", st.label()));
        }
    }
    let v: usize = rows.iter().filter_map(|r| r.violations).sum();
    out.push(format!("simulated runs that broke their plan: {v}"));
    out
}

/// The five slowest instances and where their time goes (the three longest stages).
pub(crate) fn slowest_table(result: &SweepResult) -> Table {
    let rows = result
        .slowest(5)
        .into_iter()
        .map(|r| {
            let mut stages = r.stage_times();
            stages.sort_by(|a, b| b.1.total_cmp(&a.1));
            let parts: Vec<String> = stages
                .iter()
                .take(3)
                .map(|(n, t)| format!("{n} {}", fmt_s(*t)))
                .collect();
            vec![
                r.name.clone(),
                r.status.label().to_string(),
                fmt_s(r.total_s),
                parts.join(", "),
                r.detail.clone(),
            ]
        })
        .collect();
    Table {
        header: [
            "instance",
            "status",
            "total s",
            "where the time goes",
            "detail",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// The summary as Markdown: the settings, the counts, the five slowest instances.
pub fn summary(result: &SweepResult) -> String {
    let lines = summary_lines(result);
    let mut s = format!("{}\n\n", lines[0]);
    for l in &lines[1..] {
        let _ = writeln!(s, "- {l}");
    }
    let _ = write!(
        s,
        "\nSlowest instances:\n\n{}",
        slowest_table(result).markdown()
    );
    s
}

/// `results.md`: the summary, then the five figures.
pub fn markdown(result: &SweepResult) -> String {
    let mut s = format!("# Benchmark sweep\n\n{}\n", summary(result));
    let mut last = usize::MAX;
    for (fig, caption, table) in figure_tables(&result.rows) {
        if fig != last {
            let _ = write!(s, "## {}\n\n", FIGURES[fig].1);
            last = fig;
        }
        let _ = write!(s, "{caption}\n\n{}\n", table.markdown());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rover::RoverParams;

    fn row(pictures: u32, flex: u32, status: Status) -> SweepRow {
        let p = RoverParams {
            pictures,
            windows: 1,
            flex,
        };
        let mut r = SweepRow::empty(Variant::Plain, p, status, String::new());
        if status == Status::Controller {
            r.planning_s = Some(0.5);
            r.execution = Some(MeanSd {
                mean: 41.0,
                sd: 2.4,
            });
        }
        r
    }

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(field("plain"), "plain");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"x\""), "\"say \"\"x\"\"\"");
        let mut r = row(1, 0, Status::Error);
        r.detail = "panicked: a, b".into();
        let text = csv(&[r]);
        let line = text.lines().nth(1).unwrap();
        assert!(line.ends_with(",\"panicked: a, b\""), "{line}");
        assert!(line.contains(",error,"));
    }

    #[test]
    fn figure_cells_say_why_a_measure_is_missing() {
        let rows = [
            row(1, 0, Status::Controller),
            row(1, 20, Status::Limit),
            row(3, 0, Status::Error),
            row(3, 20, Status::NoDcPlan),
        ];
        let t = Table::of(&rows, |r| r.planning_s.map(fmt_s));
        assert_eq!(
            t.header,
            [
                "pictures (horizon)",
                "1 wind, 0 s flex",
                "1 wind, 20 s flex"
            ]
        );
        assert_eq!(t.rows[0], ["1 (H 150)", "0.500", "limit"]);
        assert_eq!(t.rows[1], ["3 (H 350)", "error", "N/A"]);
        let e = Table::of(&rows, |r| r.execution.map(mean_sd));
        assert_eq!(e.rows[0][1], "41 ± 2");
        assert!(e
            .markdown()
            .starts_with("| pictures (horizon) | 1 wind, 0 s flex |"));
    }
}
