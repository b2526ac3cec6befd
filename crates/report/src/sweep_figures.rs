//! The figures of a sweep, written beside its tables (`DIR/figures/*.svg`):
//!
//! - `box-<metric>.svg`: per coordinate, one box plot per controller of the metric over the runs
//!   (box from the first to the third quartile, the median, whiskers to the furthest value within
//!   1.5 interquartile ranges, the values beyond as circles);
//! - `cdf-<metric>.svg`: per coordinate, the empirical CDF of each controller over all runs (a
//!   curve ends below 1 by the share of runs it leaves out);
//! - `line-<metric>.svg` for a sweep of one key: the metric against the key's values;
//! - `heatmap-<metric>.svg` for a grid of two keys (every combination present): one panel per
//!   controller and coordinate, the metric in colour on a shared scale.
//!
//! A controller's value is left out when its run failed (the run is `invalid`, or it `stopped`
//! and its error names the controller), when the metric is undefined for the run (a coordinate
//! that never converged has no convergence time) or when it is not finite. Every figure's title
//! block counts the failed runs and, per controller, what was left out. Where a level of a line
//! or heatmap has several runs, the point is their median. Values spanning a factor of 30 or more,
//! all positive, are drawn on a log scale.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use spacearm_sim::metrics::Metric;
use spacearm_sim::sweep::{SweepResult, parse_metric_column, percentile, value_text};
use toml::Value;

use crate::plots::{FAMILY, PALETTE, register_font, tick_label};

/// The subfolder of a sweep's output folder that holds its figures.
pub const FIGURES_DIR: &str = "figures";

/// Most levels a key may have for a line plot, and for each axis of a heatmap.
const MAX_LINE_LEVELS: usize = 500;
const MAX_HEATMAP_LEVELS: usize = 40;

/// Figure width (px) and the caption's wrapping width (characters).
const WIDTH: u32 = 1100;
const CAPTION_CHARS: usize = 150;

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// One figure of a sweep: its file stem, title, caption (what was left out) and SVG text.
#[derive(Clone, Debug)]
pub struct SweepFigure {
    /// File stem under `figures/`, e.g. `box-rmse`.
    pub stem: String,
    /// The title drawn at the top.
    pub title: String,
    /// The caption drawn under the title: runs, failures and values left out.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// The controllers, coordinates and metrics of a sweep's metric columns.
struct Layout {
    labels: Vec<String>,
    n: usize,
    metrics: Vec<Metric>,
    columns: HashMap<(usize, Metric, usize), usize>,
}

impl Layout {
    fn of(result: &SweepResult) -> Self {
        let mut labels: Vec<String> = Vec::new();
        let mut columns = HashMap::new();
        let mut n = 0;
        for (k, name) in result.metric_columns.iter().enumerate() {
            let Some((label, metric, i)) = parse_metric_column(name) else {
                continue;
            };
            let c = labels.iter().position(|l| l == label).unwrap_or_else(|| {
                labels.push(label.to_string());
                labels.len() - 1
            });
            n = n.max(i + 1);
            columns.insert((c, metric, i), k);
        }
        let metrics = Metric::ALL
            .into_iter()
            .filter(|m| columns.keys().any(|(_, cm, _)| cm == m))
            .collect();
        Self {
            labels,
            n,
            metrics,
            columns,
        }
    }
}

/// One controller's values of one metric on one coordinate: `(row, value)` of the runs that
/// gave a finite value, and how many of the runs it did not fail gave none or a non-finite one.
#[derive(Clone, Debug, Default)]
struct Cell {
    values: Vec<(usize, f64)>,
    missing: usize,
    non_finite: usize,
}

impl Cell {
    fn of(result: &SweepResult, layout: &Layout, c: usize, metric: Metric, i: usize) -> Self {
        let column = layout.columns.get(&(c, metric, i)).copied();
        let mut cell = Cell::default();
        for (r, row) in result.rows.iter().enumerate() {
            if row.failed_for(&layout.labels[c]) {
                continue;
            }
            match column.and_then(|k| row.metrics.get(k).copied().flatten()) {
                Some(v) if v.is_finite() => cell.values.push((r, v)),
                Some(_) => cell.non_finite += 1,
                None => cell.missing += 1,
            }
        }
        cell
    }

    fn sorted(&self, scale: Scale) -> Vec<f64> {
        let mut v: Vec<f64> = self.values.iter().map(|&(_, x)| scale.map(x)).collect();
        v.sort_by(f64::total_cmp);
        v
    }
}

/// `cells[c][i]`: every controller's cell of one metric, per coordinate.
type Cells = Vec<Vec<Cell>>;

/// `medians[c][i][level]`: a cell's median at each level (or level pair) of a grid, and how many
/// runs it is the median of.
type Medians = Vec<Vec<Vec<(Option<f64>, usize)>>>;

fn plural(n: usize, one: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {one}s")
    }
}

/// The caption of a metric's figures: the runs, the failures, and per controller what was left
/// out (failed runs; missing and non-finite values summed over the coordinates).
fn caption(result: &SweepResult, layout: &Layout, cells: &Cells) -> String {
    let runs = result.rows.len();
    let count = |s: &str| result.rows.iter().filter(|r| r.status == s).count();
    let (stopped, invalid) = (count("stopped"), count("invalid"));
    let mut text = format!(
        "{} runs; {} failed ({stopped} stopped, {invalid} invalid). Left out:",
        runs,
        stopped + invalid
    );
    let (mut any_missing, mut any_non_finite) = (false, false);
    let parts: Vec<String> = layout
        .labels
        .iter()
        .enumerate()
        .map(|(c, label)| {
            let failed = result.rows.iter().filter(|r| r.failed_for(label)).count();
            let missing: usize = cells[c].iter().map(|x| x.missing).sum();
            let non_finite: usize = cells[c].iter().map(|x| x.non_finite).sum();
            any_missing |= missing > 0;
            any_non_finite |= non_finite > 0;
            let mut what = Vec::new();
            if failed > 0 {
                what.push(plural(failed, "failed run"));
            }
            if missing > 0 {
                what.push(plural(missing, "missing value"));
            }
            if non_finite > 0 {
                what.push(plural(non_finite, "non-finite value"));
            }
            if what.is_empty() {
                what.push("nothing".into());
            }
            format!("{label}: {}", what.join(", "))
        })
        .collect();
    text.push(' ');
    text.push_str(&parts.join("; "));
    text.push('.');
    if any_missing {
        text.push_str(
            " A missing value is a metric undefined for its run (a coordinate that never \
             converged has no convergence time).",
        );
    }
    if any_non_finite {
        text.push_str(" A non-finite value (not a number, or unbounded) is skipped.");
    }
    text
}

/// Linear or log10 axis, chosen from the data.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Scale {
    log: bool,
}

impl Scale {
    /// Log when every value is positive and they span a factor of 30 or more.
    fn for_values(values: impl IntoIterator<Item = f64>) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        Self {
            log: lo > 0.0 && hi.is_finite() && hi / lo >= 30.0,
        }
    }

    fn map(self, v: f64) -> f64 {
        if self.log { v.log10() } else { v }
    }

    /// A tick label at `v` on an axis from `lo` to `hi` (mapped values), with as many digits
    /// as the tick spacing needs.
    fn tick(self, v: f64, lo: f64, hi: f64) -> String {
        if self.log {
            // Ticks less than a decade apart need a second digit to tell them apart.
            return if (hi - lo).abs() >= 8.0 {
                tick_label(10f64.powf(v), true)
            } else {
                format!("{:.1e}", 10f64.powf(v))
            };
        }
        if v == 0.0 {
            return "0".into();
        }
        let step = ((hi - lo) / 8.0).abs().max(f64::MIN_POSITIVE);
        let magnitude = lo.abs().max(hi.abs());
        if !(1e-3..1e5).contains(&magnitude) {
            let digits = ((magnitude / step).log10().ceil() as i64).clamp(1, 6) as usize;
            return format!("{v:.digits$e}");
        }
        let decimals = (-step.log10().floor() as i64).clamp(0, 10) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    }

    fn describe(self, metric: Metric) -> String {
        format!(
            "{} ({}){}",
            metric.title(),
            metric.unit(),
            if self.log { ", log scale" } else { "" }
        )
    }
}

/// The range of `values` with a margin (a unit range when there are none).
fn padded(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        span * 0.06
    } else {
        hi.abs().max(1e-12) * 0.05
    };
    (lo - pad, hi + pad)
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

fn coordinate_name(i: usize) -> String {
    if i == 0 {
        "coordinate 0 (base)".into()
    } else {
        format!("coordinate {i}")
    }
}

/// Greedy word wrap at `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let line = lines.last_mut().expect("one line");
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
}

fn text_style(size: u32, h: HPos, v: VPos) -> TextStyle<'static> {
    (FAMILY, size)
        .into_font()
        .color(&RGBColor(40, 40, 40))
        .pos(Pos::new(h, v))
}

/// Shortens a level's text for an axis.
fn short(text: &str) -> String {
    if text.chars().count() <= 12 {
        text.to_string()
    } else {
        let head: String = text.chars().take(11).collect();
        format!("{head}…")
    }
}

/// Draws a figure: the title and wrapped caption on top, then `body` below; returns the SVG.
fn draw(
    title: &str, caption: &str, body_height: u32, body: impl FnOnce(&Area, &Area) -> Result<()>,
) -> Result<String> {
    register_font();
    let lines = wrap(caption, CAPTION_CHARS);
    let head = 42 + 16 * lines.len() as u32;
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (WIDTH, head + body_height)).into_drawing_area();
        root.fill(&WHITE)?;
        root.draw_text(title, &(FAMILY, 18).into_font().color(&BLACK), (14, 10))?;
        for (k, line) in lines.iter().enumerate() {
            root.draw_text(
                line,
                &text_style(12, HPos::Left, VPos::Top),
                (14, 38 + 16 * k as i32),
            )?;
        }
        let (_, rest) = root.split_vertically(head);
        body(&root, &rest)?;
        root.present()?;
    }
    Ok(svg)
}

/// Box plots of one metric: one panel per coordinate, one box per controller.
fn box_figure(
    metric: Metric, layout: &Layout, cells: &Cells, runs: usize, caption: &str,
) -> Result<SweepFigure> {
    let scale = Scale::for_values(
        cells
            .iter()
            .flatten()
            .flat_map(|c| c.values.iter().map(|v| v.1)),
    );
    let title = format!(
        "{}: distribution over {runs} runs, per controller",
        capitalised(metric.title())
    );
    let k = layout.labels.len();
    let svg = draw(&title, caption, 420, |root, body| {
        for (i, area) in body.split_evenly((1, layout.n)).iter().enumerate() {
            let data: Vec<Vec<f64>> = (0..k).map(|c| cells[c][i].sorted(scale)).collect();
            let (lo, hi) = padded(data.iter().flatten().copied());
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .margin_right(16)
                .caption(coordinate_name(i), (FAMILY, 15))
                .x_label_area_size(40)
                .y_label_area_size(72)
                .build_cartesian_2d(-0.5f64..(k as f64 - 0.5), lo..hi)?;
            let ticks = move |v: &f64| scale.tick(*v, lo, hi);
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(0)
                .y_desc(scale.describe(metric))
                .y_label_formatter(&ticks)
                .label_style((FAMILY, 12))
                .axis_desc_style((FAMILY, 13))
                .light_line_style(RGBColor(238, 238, 238))
                .bold_line_style(RGBColor(214, 214, 214))
                .draw()?;
            for (c, d) in data.iter().enumerate() {
                let colour = PALETTE[c % PALETTE.len()];
                let x = c as f64;
                if let (Some(q1), Some(med), Some(q3)) =
                    (percentile(d, 0.25), percentile(d, 0.5), percentile(d, 0.75))
                {
                    let iqr = q3 - q1;
                    let low = d
                        .iter()
                        .copied()
                        .find(|&v| v >= q1 - 1.5 * iqr)
                        .unwrap_or(q1);
                    let high = d
                        .iter()
                        .rev()
                        .copied()
                        .find(|&v| v <= q3 + 1.5 * iqr)
                        .unwrap_or(q3);
                    let half = 0.3;
                    chart.draw_series([
                        Rectangle::new([(x - half, q1), (x + half, q3)], colour.mix(0.3).filled()),
                        Rectangle::new([(x - half, q1), (x + half, q3)], colour.stroke_width(2)),
                    ])?;
                    let stroke = colour.stroke_width(2);
                    chart.draw_series([
                        PathElement::new(vec![(x, q3), (x, high)], stroke),
                        PathElement::new(vec![(x, q1), (x, low)], stroke),
                        PathElement::new(vec![(x - 0.12, high), (x + 0.12, high)], stroke),
                        PathElement::new(vec![(x - 0.12, low), (x + 0.12, low)], stroke),
                        PathElement::new(
                            vec![(x - half, med), (x + half, med)],
                            BLACK.stroke_width(2),
                        ),
                    ])?;
                    chart.draw_series(
                        d.iter()
                            .filter(|&&v| v < low || v > high)
                            .map(|&v| Circle::new((x, v), 3, colour.stroke_width(1))),
                    )?;
                }
                let (px, py) = chart.backend_coord(&(x, lo));
                root.draw_text(
                    &layout.labels[c],
                    &text_style(11, HPos::Center, VPos::Top),
                    (px, py + 6),
                )?;
                root.draw_text(
                    &format!("n = {}", d.len()),
                    &text_style(11, HPos::Center, VPos::Top),
                    (px, py + 21),
                )?;
            }
        }
        Ok(())
    })?;
    Ok(SweepFigure {
        stem: format!("box-{}", metric.name()),
        title,
        caption: caption.to_string(),
        svg,
    })
}

/// Empirical CDFs of one metric over all runs: one panel per coordinate, one curve per controller.
fn cdf_figure(
    metric: Metric, layout: &Layout, cells: &Cells, runs: usize, caption: &str,
) -> Result<SweepFigure> {
    let scale = Scale::for_values(
        cells
            .iter()
            .flatten()
            .flat_map(|c| c.values.iter().map(|v| v.1)),
    );
    let title = format!(
        "{}: empirical CDF over {runs} runs",
        capitalised(metric.title())
    );
    let caption = format!("{caption} A curve ends below 1 by the share of runs it leaves out.");
    let k = layout.labels.len();
    let svg = draw(&title, &caption, 400, |_, body| {
        for (i, area) in body.split_evenly((1, layout.n)).iter().enumerate() {
            let data: Vec<Vec<f64>> = (0..k).map(|c| cells[c][i].sorted(scale)).collect();
            let (lo, hi) = padded(data.iter().flatten().copied());
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .margin_right(16)
                .caption(coordinate_name(i), (FAMILY, 15))
                .x_label_area_size(40)
                .y_label_area_size(56)
                .build_cartesian_2d(lo..hi, 0f64..1.02)?;
            let ticks = move |v: &f64| scale.tick(*v, lo, hi);
            let fraction = |v: &f64| tick_label(*v, false);
            chart
                .configure_mesh()
                .x_desc(scale.describe(metric))
                .y_desc("fraction of runs")
                .x_label_formatter(&ticks)
                .y_label_formatter(&fraction)
                .x_labels(5)
                .label_style((FAMILY, 12))
                .axis_desc_style((FAMILY, 13))
                .light_line_style(RGBColor(238, 238, 238))
                .bold_line_style(RGBColor(214, 214, 214))
                .draw()?;
            let total = runs.max(1) as f64;
            for (c, d) in data.iter().enumerate() {
                if d.is_empty() {
                    continue;
                }
                let colour = PALETTE[c % PALETTE.len()];
                let mut points = vec![(lo, 0.0)];
                for (j, &v) in d.iter().enumerate() {
                    points.push((v, j as f64 / total));
                    points.push((v, (j + 1) as f64 / total));
                }
                points.push((hi, d.len() as f64 / total));
                let series = chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
                if i == 0 {
                    series
                        .label(layout.labels[c].as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                        });
                }
            }
            if i == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::LowerRight)
                    .label_font((FAMILY, 12))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(190, 190, 190))
                    .draw()?;
            }
        }
        Ok(())
    })?;
    Ok(SweepFigure {
        stem: format!("cdf-{}", metric.name()),
        title,
        caption,
        svg,
    })
}

/// The levels of a sweep of one or two keys: each key's distinct values (ascending when all
/// numeric, else in order of appearance) and each run's level per key. `None` when the sweep
/// has another number of keys, too many levels, or (two keys) a combination without a run.
struct Grid {
    levels: Vec<Vec<Value>>,
    at: Vec<Vec<usize>>,
}

fn numeric(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl Grid {
    fn of(result: &SweepResult) -> Option<Self> {
        let keys = result.keys.len();
        let limit = match keys {
            1 => MAX_LINE_LEVELS,
            2 => MAX_HEATMAP_LEVELS,
            _ => return None,
        };
        if result.rows.is_empty() {
            return None;
        }
        let mut levels = Vec::new();
        for k in 0..keys {
            let mut distinct: Vec<Value> = Vec::new();
            for row in &result.rows {
                let v = row.swept.get(k)?;
                if !distinct.iter().any(|d| value_text(d) == value_text(v)) {
                    distinct.push(v.clone());
                }
            }
            if distinct.len() > limit {
                return None;
            }
            if distinct.iter().all(|v| numeric(v).is_some()) {
                distinct.sort_by(|a, b| {
                    numeric(a)
                        .unwrap_or_default()
                        .total_cmp(&numeric(b).unwrap_or_default())
                });
            }
            levels.push(distinct);
        }
        let at: Vec<Vec<usize>> = result
            .rows
            .iter()
            .map(|row| {
                (0..keys)
                    .map(|k| {
                        let text = value_text(&row.swept[k]);
                        levels[k]
                            .iter()
                            .position(|d| value_text(d) == text)
                            .unwrap_or_default()
                    })
                    .collect()
            })
            .collect();
        if keys == 2 {
            let mut seen = vec![false; levels[0].len() * levels[1].len()];
            for a in &at {
                seen[a[0] * levels[1].len() + a[1]] = true;
            }
            if seen.contains(&false) {
                return None;
            }
        }
        Some(Self { levels, at })
    }

    /// The median of `cell`'s values at the level combination `want` (a prefix of the keys).
    fn median(&self, cell: &Cell, want: &[usize]) -> (Option<f64>, usize) {
        let mut v: Vec<f64> = cell
            .values
            .iter()
            .filter(|(r, _)| self.at[*r][..want.len()] == *want)
            .map(|&(_, x)| x)
            .collect();
        v.sort_by(f64::total_cmp);
        (percentile(&v, 0.5), v.len())
    }
}

/// One metric against the single swept key: one panel per coordinate, one line per controller.
fn line_figure(
    metric: Metric, key: &str, grid: &Grid, layout: &Layout, cells: &Cells, caption: &str,
) -> Result<SweepFigure> {
    let levels = &grid.levels[0];
    let xs: Option<Vec<f64>> = levels.iter().map(numeric).collect();
    let x_scale = xs.as_ref().map_or(Scale { log: false }, |x| {
        Scale::for_values(x.iter().copied())
    });
    let positions: Vec<f64> = match &xs {
        Some(x) => x.iter().map(|&v| x_scale.map(v)).collect(),
        None => (0..levels.len()).map(|l| l as f64).collect(),
    };
    let k = layout.labels.len();
    // points[c][i][l]: the median at level l, and how many runs it is the median of.
    let points: Medians = (0..k)
        .map(|c| {
            (0..layout.n)
                .map(|i| {
                    (0..levels.len())
                        .map(|l| grid.median(&cells[c][i], &[l]))
                        .collect()
                })
                .collect()
        })
        .collect();
    let y_scale = Scale::for_values(points.iter().flatten().flatten().filter_map(|p| p.0));
    let title = format!("{} against {key}", capitalised(metric.title()));
    let mut caption = caption.to_string();
    if points.iter().flatten().flatten().any(|p| p.1 > 1) {
        caption.push_str(" Each point is the median of the runs at its level.");
    }
    caption.push_str(" A level without a value is a gap.");
    let svg = draw(&title, &caption, 400, |root, body| {
        for (i, area) in body.split_evenly((1, layout.n)).iter().enumerate() {
            let (x0, x1) = padded(positions.iter().copied());
            let (y0, y1) = padded(
                points
                    .iter()
                    .flat_map(|p| p[i].iter().filter_map(|v| v.0))
                    .map(|v| y_scale.map(v)),
            );
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .margin_right(16)
                .caption(coordinate_name(i), (FAMILY, 15))
                .x_label_area_size(if xs.is_some() { 40 } else { 44 })
                .y_label_area_size(72)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            let x_ticks = move |v: &f64| x_scale.tick(*v, x0, x1);
            let y_ticks = move |v: &f64| y_scale.tick(*v, y0, y1);
            let mut mesh = chart.configure_mesh();
            mesh.x_desc(format!(
                "{}{}",
                short_key(key),
                if x_scale.log { " (log scale)" } else { "" }
            ))
            .y_desc(y_scale.describe(metric))
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .x_labels(if xs.is_some() { 5 } else { 0 })
            .label_style((FAMILY, 12))
            .axis_desc_style((FAMILY, 13))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(214, 214, 214));
            mesh.draw()?;
            for (c, p) in points.iter().enumerate() {
                let colour = PALETTE[c % PALETTE.len()];
                let mut segment: Vec<(f64, f64)> = Vec::new();
                let mut segments = Vec::new();
                for (l, v) in p[i].iter().enumerate() {
                    match v.0 {
                        Some(y) => segment.push((positions[l], y_scale.map(y))),
                        None => segments.push(std::mem::take(&mut segment)),
                    }
                }
                segments.push(segment);
                for (s, seg) in segments.iter().filter(|s| !s.is_empty()).enumerate() {
                    let series = chart.draw_series(LineSeries::new(
                        seg.iter().copied(),
                        colour.stroke_width(2),
                    ))?;
                    if i == 0 && s == 0 {
                        series
                            .label(layout.labels[c].as_str())
                            .legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                            });
                    }
                    chart.draw_series(seg.iter().map(|&pt| Circle::new(pt, 3, colour.filled())))?;
                }
            }
            if xs.is_none() {
                for (l, level) in levels.iter().enumerate() {
                    let (px, py) = chart.backend_coord(&(positions[l], y0));
                    root.draw_text(
                        &short(&value_text(level)),
                        &text_style(12, HPos::Center, VPos::Top),
                        (px, py + 6),
                    )?;
                }
            }
            if i == 0 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .label_font((FAMILY, 12))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(190, 190, 190))
                    .draw()?;
            }
        }
        Ok(())
    })?;
    Ok(SweepFigure {
        stem: format!("line-{}", metric.name()),
        title,
        caption,
        svg,
    })
}

/// The last two steps of a key path (axis descriptions stay short).
fn short_key(key: &str) -> String {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() <= 2 {
        key.to_string()
    } else {
        format!("…{}", parts[parts.len() - 2..].join("."))
    }
}

/// Viridis, from five anchors, at `t` in `[0, 1]`.
fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// One metric over a grid of two keys: a panel per controller (rows) and coordinate (columns).
fn heatmap_figure(
    metric: Metric, keys: &[String], grid: &Grid, layout: &Layout, cells: &Cells, caption: &str,
) -> Result<SweepFigure> {
    let (la, lb) = (grid.levels[0].len(), grid.levels[1].len());
    let k = layout.labels.len();
    // value[c][i][a * lb + b]
    let value: Medians = (0..k)
        .map(|c| {
            (0..layout.n)
                .map(|i| {
                    (0..la * lb)
                        .map(|ab| grid.median(&cells[c][i], &[ab / lb, ab % lb]))
                        .collect()
                })
                .collect()
        })
        .collect();
    let all = || value.iter().flatten().flatten().filter_map(|v| v.0);
    let scale = Scale::for_values(all());
    let (lo, hi) = {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in all().map(|v| scale.map(v)) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) }
    };
    let t = |v: f64| {
        if hi > lo {
            (scale.map(v) - lo) / (hi - lo)
        } else {
            0.5
        }
    };
    let title = format!(
        "{} over {} × {}",
        capitalised(metric.title()),
        short_key(&keys[0]),
        short_key(&keys[1])
    );
    let mut caption = caption.to_string();
    if value.iter().flatten().flatten().any(|p| p.1 > 1) {
        caption.push_str(" Each cell is the median of its runs.");
    }
    caption.push_str(&format!(
        " Colour: {} on one scale for every panel; a grey cell with × has no value.",
        scale.describe(metric)
    ));
    let names = |k: usize| -> Vec<String> {
        grid.levels[k]
            .iter()
            .map(|v| short(&value_text(v)))
            .collect()
    };
    let (names_a, names_b) = (names(0), names(1));
    let svg = draw(&title, &caption, 250 * k as u32, |root, body| {
        let (panels, bar) = body.split_horizontally(WIDTH - 110);
        for (p, area) in panels.split_evenly((k, layout.n)).iter().enumerate() {
            let (c, i) = (p / layout.n, p % layout.n);
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .caption(
                    format!("{}, {}", layout.labels[c], coordinate_name(i)),
                    (FAMILY, 13),
                )
                .x_label_area_size(34)
                .y_label_area_size(78)
                .build_cartesian_2d(-0.5f64..(la as f64 - 0.5), -0.5f64..(lb as f64 - 0.5))?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(0)
                .y_labels(0)
                .x_desc(short_key(&keys[0]))
                .y_desc(short_key(&keys[1]))
                .axis_desc_style((FAMILY, 12))
                .draw()?;
            for a in 0..la {
                for b in 0..lb {
                    let (x, y) = (a as f64, b as f64);
                    let corners = [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)];
                    match value[c][i][a * lb + b].0 {
                        Some(v) => {
                            chart.draw_series([Rectangle::new(corners, viridis(t(v)).filled())])?;
                        }
                        None => {
                            chart.draw_series([Rectangle::new(
                                corners,
                                RGBColor(225, 225, 225).filled(),
                            )])?;
                            chart.draw_series([Text::new(
                                "×",
                                (x, y),
                                text_style(14, HPos::Center, VPos::Center),
                            )])?;
                        }
                    }
                }
            }
            for (a, name) in names_a.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(a as f64, -0.5));
                root.draw_text(name, &text_style(10, HPos::Center, VPos::Top), (px, py + 3))?;
            }
            for (b, name) in names_b.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(-0.5, b as f64));
                root.draw_text(
                    name,
                    &text_style(10, HPos::Right, VPos::Center),
                    (px - 4, py),
                )?;
            }
        }
        // The colour bar.
        let (bw, bh) = bar.dim_in_pixel();
        let (x0, y0, h) = (24i32, 30i32, (bh as i32 - 60).clamp(40, 360));
        let steps = 64;
        for s in 0..steps {
            let f = s as f64 / steps as f64;
            let top = y0 + (h as f64 * (1.0 - (s + 1) as f64 / steps as f64)) as i32;
            let bottom = y0 + (h as f64 * (1.0 - f)) as i32;
            bar.draw(&Rectangle::new(
                [(x0, top), (x0 + 18, bottom)],
                viridis(f + 0.5 / steps as f64).filled(),
            ))?;
        }
        for q in 0..=4 {
            let f = q as f64 / 4.0;
            let y = y0 + (h as f64 * (1.0 - f)) as i32;
            bar.draw_text(
                &scale.tick(lo + f * (hi - lo), lo, hi),
                &text_style(11, HPos::Left, VPos::Center),
                (x0 + 22, y),
            )?;
        }
        let _ = bw;
        Ok(())
    })?;
    Ok(SweepFigure {
        stem: format!("heatmap-{}", metric.name()),
        title,
        caption,
        svg,
    })
}

/// Every figure of `result`: per metric, box plots and CDFs; and a line plot (one key) or a
/// heatmap (a full grid of two keys).
pub fn sweep_figures(result: &SweepResult) -> Result<Vec<SweepFigure>> {
    let layout = Layout::of(result);
    if result.rows.is_empty() || layout.labels.is_empty() {
        return Ok(Vec::new());
    }
    let grid = Grid::of(result);
    let runs = result.rows.len();
    let mut figures = Vec::new();
    for &metric in &layout.metrics {
        let cells: Cells = (0..layout.labels.len())
            .map(|c| {
                (0..layout.n)
                    .map(|i| Cell::of(result, &layout, c, metric, i))
                    .collect()
            })
            .collect();
        let caption = caption(result, &layout, &cells);
        figures.push(box_figure(metric, &layout, &cells, runs, &caption)?);
        figures.push(cdf_figure(metric, &layout, &cells, runs, &caption)?);
        match (&grid, result.keys.len()) {
            (Some(g), 1) => figures.push(line_figure(
                metric,
                &result.keys[0],
                g,
                &layout,
                &cells,
                &caption,
            )?),
            (Some(g), 2) => figures.push(heatmap_figure(
                metric,
                &result.keys,
                g,
                &layout,
                &cells,
                &caption,
            )?),
            _ => {}
        }
    }
    Ok(figures)
}

/// Writes every figure of `result` as `dir/figures/<stem>.svg`; returns how many.
pub fn write_sweep_figures(result: &SweepResult, dir: &Path) -> Result<usize> {
    let figures = sweep_figures(result)?;
    if figures.is_empty() {
        return Ok(0);
    }
    let folder = dir.join(FIGURES_DIR);
    spacearm_sim::output::create_folder(&folder)?;
    for f in &figures {
        let path = folder.join(format!("{}.svg", f.stem));
        std::fs::write(&path, &f.svg).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(figures.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_sim::sweep::{RunRow, metric_column};

    /// A sweep of one key over `values`, one controller `A` on one coordinate, whose RMSE in run
    /// `k` is `rmse[k]`; run 3 stopped with A's error.
    fn sweep_of(rmse: &[Option<f64>]) -> SweepResult {
        let columns: Vec<String> = Metric::ALL
            .iter()
            .map(|&m| metric_column("A", m, 0))
            .collect();
        let rmse_at = columns.iter().position(|c| c == "A.rmse0").unwrap();
        let rows = rmse
            .iter()
            .enumerate()
            .map(|(k, &v)| {
                let mut metrics = vec![Some(1.0 + k as f64); columns.len()];
                metrics[rmse_at] = v;
                RunRow {
                    run: k,
                    status: if k == 3 { "stopped" } else { "ok" },
                    error: if k == 3 {
                        "A: diverged".into()
                    } else {
                        String::new()
                    },
                    swept: vec![Value::Float(k as f64)],
                    metrics,
                }
            })
            .collect();
        SweepResult::from_rows(vec!["x".into()], columns, rows)
    }

    #[test]
    fn non_finite_and_missing_values_are_skipped_and_counted() {
        let result = sweep_of(&[
            Some(1e-3),
            Some(f64::NAN),
            None,
            Some(5e-3),
            Some(f64::INFINITY),
        ]);
        let figures = sweep_figures(&result).unwrap();
        assert_eq!(
            figures.len(),
            3 * Metric::ALL.len(),
            "box, CDF and line per metric"
        );
        let rmse = figures.iter().find(|f| f.stem == "box-rmse").unwrap();
        assert!(
            rmse.caption.starts_with(
                "5 runs; 1 failed (1 stopped, 0 invalid). Left out: A: 1 failed run, 1 missing \
                 value, 2 non-finite values."
            ),
            "{}",
            rmse.caption
        );
        assert!(rmse.svg.contains("n = 1"), "only run 0's value is drawn");
        for f in &figures {
            assert!(
                !f.svg.contains("NaN") && !f.svg.contains("inf"),
                "{}",
                f.stem
            );
        }
        let energy = figures.iter().find(|f| f.stem == "box-energy").unwrap();
        assert!(
            energy.caption.contains("A: 1 failed run."),
            "{}",
            energy.caption
        );
        // Levels 1, 2 and 4 have no finite value and run 3 failed: one point, and gaps.
        let line = figures.iter().find(|f| f.stem == "line-rmse").unwrap();
        assert_eq!(line.svg.matches("<circle").count(), 1);
        assert!(line.caption.contains("A level without a value is a gap."));
    }

    #[test]
    fn scales_and_wrapping() {
        assert!(Scale::for_values([1e-6, 1e-3]).log);
        assert!(!Scale::for_values([1.0, 2.0]).log);
        assert!(
            !Scale::for_values([-1.0, 100.0]).log,
            "a non-positive value"
        );
        assert_eq!(padded(std::iter::empty()), (0.0, 1.0));
        let lines = wrap("aaa bbb ccc", 7);
        assert_eq!(lines, ["aaa bbb", "ccc"]);
        assert_eq!(short_key("controllers.*.reaching.eps"), "…reaching.eps");
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        let linear = Scale { log: false };
        assert_eq!(linear.tick(1.7715, 1.77, 1.774), "1.7715");
        assert_eq!(linear.tick(2.0e-8, 1e-8, 5e-8), "2.0e-8");
        assert_eq!(linear.tick(20.0, 0.0, 100.0), "20");
        assert_eq!(Scale { log: true }.tick(-3.0, -12.0, 0.0), "1e-3");
        assert_eq!(Scale { log: true }.tick(-4.9, -5.0, -4.0), "1.3e-5");
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
    }
}
