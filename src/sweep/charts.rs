//! The charts, drawn with plotters' SVG backend: one per figure (a panel per number of
//! visibility windows, pictures on the x axis, a series per flex), and per instance a Gantt
//! view of the flexible plan and of its simulated runs.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use planner::plan::Plan;
use planner::time::Bound;

use super::row::SweepRow;
use super::run::Trace;
use super::tables::{variant_suffix, Axes, Key, FIGURES};
use super::SweepError;

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

const FONT: &str = "sans-serif";
/// Series colours by flex position (colour-blind-safe Tableau hues).
const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];

fn color(i: usize) -> RGBColor {
    COLORS[i % COLORS.len()]
}

/// One line of a panel: a point per picture count, with an optional ± band.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64, Option<f64>)>,
}

/// What one figure's chart plots.
struct FigureSpec<'a> {
    title: &'a str,
    y_desc: &'a str,
    /// Plot log10 of the values (times spanning decades).
    log: bool,
    /// (label suffix, dashed, value) per measure; each measure gets a series per flex.
    measures: Vec<(&'a str, bool, Measure)>,
}

type Measure = fn(&SweepRow) -> Option<(f64, Option<f64>)>;

/// Smallest time a log chart shows: a measured 0 s is drawn there.
const LOG_FLOOR: f64 = 1e-6;

fn series_of(rows: &[SweepRow], windows: u32, spec: &FigureSpec, ax: &Axes) -> Vec<Series> {
    let mut out = Vec::new();
    let offsets = spec.measures.len() * ax.variants.len();
    let variants = ax.variants.iter().enumerate();
    for ((vi, &variant), (mi, (suffix, dashed, value))) in
        variants.flat_map(|v| spec.measures.iter().enumerate().map(move |m| (v, m)))
    {
        for (fi, &flex) in ax.flex.iter().enumerate() {
            // Measures of one flex side by side, so error bars do not hide each other.
            let slot = vi * spec.measures.len() + mi;
            let dx = (slot as f64 - (offsets as f64 - 1.0) / 2.0) * 0.08;
            let mut points = Vec::new();
            for &p in &ax.pictures {
                let key = Key {
                    variant,
                    pictures: p,
                    windows,
                    flex,
                };
                let Some(r) = super::tables::find(rows, key) else {
                    continue;
                };
                if let Some((v, sd)) = value(r) {
                    let y = if spec.log {
                        v.max(LOG_FLOOR).log10()
                    } else {
                        v
                    };
                    points.push((f64::from(p) + dx, y, sd.filter(|_| !spec.log)));
                }
            }
            out.push(Series {
                label: format!("{flex} s flex{suffix}{}", variant_suffix(variant)),
                // A variant's series take the next hues after the previous variant's.
                color: color(fi + vi * ax.flex.len()),
                dashed: *dashed,
                points,
            });
        }
    }
    out
}

fn y_range(all: &[Vec<Series>], log: bool) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in all.iter().flatten() {
        for &(_, y, sd) in &s.points {
            let d = sd.unwrap_or(0.0);
            lo = lo.min(y - d);
            hi = hi.max(y + d);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if log {
        (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
    } else {
        let base = lo.min(0.0);
        let pad = ((hi - base) * 0.08).max(1.0);
        (if lo >= 0.0 { 0.0 } else { lo - pad }, hi + pad)
    }
}

fn format_tick(v: f64) -> String {
    if v.abs() >= 1e6 {
        format!("{v:.2e}")
    } else if v != 0.0 && v.abs() < 1e-2 {
        format!("{v:.0e}")
    } else if v.fract().abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

fn draw_figure(
    root: &DrawingArea<SVGBackend, Shift>,
    rows: &[SweepRow],
    spec: &FigureSpec,
) -> DrawResult<()> {
    root.fill(&WHITE)?;
    let ax = Axes::of(rows);
    let root = root.titled(spec.title, (FONT, 22))?;
    let n = ax.windows.len().max(1);
    let cols = n.min(2);
    let panels = root.split_evenly((n.div_ceil(cols), cols));
    let all: Vec<Vec<Series>> = ax
        .windows
        .iter()
        .map(|&w| series_of(rows, w, spec, &ax))
        .collect();
    let (ylo, yhi) = y_range(&all, spec.log);
    let (xlo, xhi) = match (ax.pictures.first(), ax.pictures.last()) {
        (Some(&a), Some(&b)) => (f64::from(a) - 0.5, f64::from(b) + 0.5),
        _ => (0.5, 1.5),
    };
    for (i, (panel, series)) in panels.iter().zip(&all).enumerate() {
        let w = ax.windows[i];
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{w} visibility window{}", if w == 1 { "" } else { "s" }),
                (FONT, 16),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(xlo..xhi, ylo..yhi)?;
        let log = spec.log;
        let y_fmt = move |y: &f64| {
            if log {
                format_tick(10f64.powf(*y))
            } else {
                format_tick(*y)
            }
        };
        let x_fmt = |x: &f64| {
            if (x - x.round()).abs() < 1e-6 {
                format!("{x:.0}")
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .x_desc("pictures")
            .y_desc(spec.y_desc)
            .x_labels(((xhi - xlo) * 2.0) as usize + 1)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .y_labels(if log { ((yhi - ylo) as usize) + 1 } else { 8 })
            .label_style((FONT, 13))
            .draw()?;
        let mut labeled = false;
        for s in series.iter().filter(|s| !s.points.is_empty()) {
            let c = s.color;
            let style = c.stroke_width(2);
            let pts: Vec<(f64, f64)> = s.points.iter().map(|&(x, y, _)| (x, y)).collect();
            let anno = if s.dashed {
                chart.draw_series(DashedLineSeries::new(pts.clone(), 6, 4, style))?
            } else {
                chart.draw_series(LineSeries::new(pts.clone(), style))?
            };
            let dashed = s.dashed;
            if i == 0 {
                labeled = true;
                anno.label(s.label.clone()).legend(move |(x, y)| {
                    let st = c.stroke_width(2);
                    let (dash, gap) = if dashed { (5, 3) } else { (20, 0) };
                    EmptyElement::at((x, y))
                        + DashedPathElement::new(vec![(0, 0), (20, 0)], dash, gap, st)
                });
            }
            if s.dashed {
                chart.draw_series(
                    pts.iter()
                        .map(|&(x, y)| TriangleMarker::new((x, y), 4, c.filled())),
                )?;
            } else {
                chart.draw_series(pts.iter().map(|&(x, y)| Circle::new((x, y), 3, c.filled())))?;
            }
            chart.draw_series(s.points.iter().filter_map(|&(x, y, sd)| {
                sd.map(|d| ErrorBar::new_vertical(x, y - d, y, y + d, c.stroke_width(1), 6))
            }))?;
        }
        if labeled {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font((FONT, 12))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}

fn svg(
    name: &str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> DrawResult<()>,
) -> Result<String, SweepError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        draw(&root).map_err(|e| SweepError::Chart(name.to_string(), e.to_string()))?;
    }
    Ok(buf)
}

fn specs() -> [FigureSpec<'static>; 5] {
    fn t(v: Option<f64>) -> Option<(f64, Option<f64>)> {
        v.map(|v| (v, None))
    }
    [
        FigureSpec {
            title: FIGURES[0].1,
            y_desc: "model size (bytes of .xta)",
            log: false,
            measures: vec![("", false, |r| t(r.model.map(|m| m.bytes as f64)))],
        },
        FigureSpec {
            title: FIGURES[1].1,
            y_desc: "planning time (s, log scale)",
            log: true,
            measures: vec![("", false, |r| t(r.planning_s))],
        },
        FigureSpec {
            title: FIGURES[2].1,
            y_desc: "DC check time (s, log scale)",
            log: true,
            measures: vec![
                (", native STNU", false, |r| t(r.native_dc_s)),
                (", timed game", true, |r| t(r.game_dc_s)),
            ],
        },
        FigureSpec {
            title: FIGURES[3].1,
            y_desc: "strategy synthesis time (s, log scale)",
            log: true,
            measures: vec![
                (", plain", false, |r| t(r.strategy_s)),
                (", time-optimal", true, |r| t(r.strategy_optimal_s)),
            ],
        },
        FigureSpec {
            title: FIGURES[4].1,
            y_desc: "plan duration (s), mean ± sd",
            log: false,
            measures: vec![
                (", plain", false, |r| {
                    r.execution.map(|e| (e.mean, Some(e.sd)))
                }),
                (", time-optimal", true, |r| {
                    r.execution_optimal.map(|e| (e.mean, Some(e.sd)))
                }),
            ],
        },
    ]
}

/// The five figure charts: (file stem, SVG text), in figure order.
pub(crate) fn figures(rows: &[SweepRow]) -> Result<Vec<(String, String)>, SweepError> {
    specs()
        .iter()
        .zip(FIGURES)
        .map(|(spec, (stem, _))| {
            svg(stem, (1100, 760), |root| draw_figure(root, rows, spec))
                .map(|s| (stem.to_string(), s))
        })
        .collect()
}

fn finite_or(t: Bound, default: i64) -> f64 {
    t.as_finite().unwrap_or(default) as f64
}

const EARLIEST: RGBColor = RGBColor(74, 144, 217);
const LATEST: RGBColor = RGBColor(240, 150, 60);

/// The flexible plan: per timeline, every token at its earliest times (upper bar) and at its
/// latest times (lower bar); uncontrollable tokens have a dark outline.
pub(crate) fn gantt(name: &str, plan: &Plan) -> Result<String, SweepError> {
    let n = plan.timelines.len();
    let height = 80 + 46 * n as u32;
    svg(name, (1100, height), |root| {
        let (lo, hi) = (plan.origin as f64, plan.horizon as f64);
        let mut chart = timeline_frame(
            root,
            plan,
            format!("{name}: flexible plan (upper bar: earliest times, lower bar: latest times)"),
        )?;
        for (i, tl) in plan.timelines.iter().enumerate() {
            let base = (n - 1 - i) as f64;
            for t in &tl.tokens {
                let uncontrollable =
                    t.controllability == planner::plan::Controllability::Uncontrollable;
                let bars = [
                    (
                        finite_or(t.start_window.lb, plan.origin),
                        finite_or(t.end_window.lb, plan.horizon),
                        base + 0.52,
                        base + 0.9,
                        EARLIEST,
                    ),
                    (
                        finite_or(t.start_window.ub, plan.horizon),
                        finite_or(t.end_window.ub, plan.horizon),
                        base + 0.1,
                        base + 0.48,
                        LATEST,
                    ),
                ];
                for (x0, x1, y0, y1, c) in bars {
                    let (x0, x1) = (x0.clamp(lo, hi), x1.clamp(lo, hi));
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x0, y0), (x1, y1)],
                        c.mix(0.75).filled(),
                    )))?;
                    let outline = if uncontrollable {
                        BLACK.stroke_width(2)
                    } else {
                        BLACK.mix(0.35).stroke_width(1)
                    };
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x0, y0), (x1, y1)],
                        outline,
                    )))?;
                }
                let (x0, x1) = (bars[0].0.clamp(lo, hi), bars[0].1.clamp(lo, hi));
                // The value name only: parameters make bars unreadable.
                let label = &t.value;
                // About 6 px per character at size 11 on a ~850 px wide plot.
                if (x1 - x0) / (hi - lo) * 850.0 > 6.5 * label.len() as f64 {
                    chart.draw_series(std::iter::once(Text::new(
                        label.to_string(),
                        (x0 + (hi - lo) * 0.003, base + 0.86),
                        (FONT, 11),
                    )))?;
                }
            }
        }
        root.present()?;
        Ok(())
    })
}

type TimelineChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The frame both per-instance charts share: the plan's time span across, one band per
/// timeline (named on the left) from top to bottom.
fn timeline_frame<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    plan: &Plan,
    caption: String,
) -> DrawResult<TimelineChart<'a, 'b>> {
    root.fill(&WHITE)?;
    let n = plan.timelines.len();
    let labels: Vec<String> = plan.timelines.iter().map(|t| t.qualified_name()).collect();
    let mut chart = ChartBuilder::on(root)
        .caption(caption, (FONT, 15))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(230)
        .build_cartesian_2d(plan.origin as f64..plan.horizon as f64, 0.0..n as f64)?;
    let y_fmt = |y: &f64| row_label(&labels, *y);
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc("time (s)")
        .y_labels(2 * n + 1)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, 12))
        .draw()?;
    Ok(chart)
}

fn row_label(labels: &[String], y: f64) -> String {
    let n = labels.len();
    let frac = y - y.floor();
    if (frac - 0.5).abs() > 1e-6 || y < 0.0 {
        return String::new();
    }
    let row = y.floor() as usize;
    if row >= n {
        return String::new();
    }
    labels[n - 1 - row].clone()
}

/// The simulated runs: per timeline a strip per run, each token drawn where it actually
/// happened (alternating shades mark token boundaries; red runs broke the plan), and a tick
/// at each run's plan duration.
pub(crate) fn traces(
    name: &str,
    plan: &Plan,
    traces: &[Trace],
    what: &str,
) -> Result<String, SweepError> {
    let n = plan.timelines.len();
    let height = 80 + 60 * n as u32;
    svg(name, (1100, height), |root| {
        let (lo, hi) = (plan.origin as f64, plan.horizon as f64);
        let mut chart = timeline_frame(
            root,
            plan,
            format!(
                "{name}: {} simulated runs of the {what} controller (one strip per run)",
                traces.len()
            ),
        )?;
        let runs = traces.len().max(1) as f64;
        let mut first = 0usize;
        for (i, tl) in plan.timelines.iter().enumerate() {
            let base = (n - 1 - i) as f64;
            for (r, tr) in traces.iter().enumerate() {
                let y0 = base + 0.05 + 0.9 * r as f64 / runs;
                let y1 = base + 0.05 + 0.9 * (r as f64 + 0.85) / runs;
                for (j, _) in tl.tokens.iter().enumerate() {
                    let Some(tt) = tr.tokens.get(first + j) else {
                        continue;
                    };
                    let Some(s) = tt.start else { continue };
                    let e = tt.end.unwrap_or(hi);
                    let c = match (tr.violated, j % 2) {
                        (true, _) => RED.mix(0.8),
                        (false, 0) => EARLIEST.mix(0.85),
                        (false, _) => RGBColor(30, 80, 150).mix(0.85),
                    };
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(s.clamp(lo, hi), y0), (e.clamp(lo, hi), y1)],
                        c.filled(),
                    )))?;
                }
                if i == 0 {
                    let d = (lo + tr.duration).clamp(lo, hi);
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(d, y0), (d, y1)],
                        BLACK.stroke_width(2),
                    )))?;
                }
            }
            first += tl.tokens.len();
        }
        root.present()?;
        Ok(())
    })
}
