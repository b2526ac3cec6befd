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
//! or heatmap has several runs, the point is their median. A panel's values (a line plot's levels,
//! a heatmap's cells) spanning a factor of 30 or more, all positive, are drawn on a log scale
//! (box plots then of their logarithms).
//! Every figure is a [`Figure`] drawn by [`render_svg`], like every other figure of spacearm.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{Context, Result};
use spacearm_sim::metrics::Metric;
use spacearm_sim::sweep::{SweepResult, parse_metric_column, percentile, value_text};

use crate::plots::{
    Arrangement, Axis, BoxPlot, Cells as HeatCells, ColourBar, Figure, LegendAt, Line, Markers,
    Panel, padded, render_svg, tick_label,
};

mod grid;
use grid::{Grid, numeric};

/// The subfolder of a sweep's output folder that holds its figures.
pub const FIGURES_DIR: &str = "figures";

/// Most levels a key may have for a line plot, and for each axis of a heatmap.
const MAX_LINE_LEVELS: usize = 500;
const MAX_HEATMAP_LEVELS: usize = 40;

/// Figure width (px).
const WIDTH: u32 = 1100;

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

    /// The values, sorted, in the scale's units (logarithms on a log scale).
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
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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

    /// A value in the scale's units: its logarithm on a log scale.
    fn map(self, v: f64) -> f64 {
        if self.log { v.log10() } else { v }
    }

    /// A value back from the scale's units.
    fn unmap(self, v: f64) -> f64 {
        if self.log { 10f64.powf(v) } else { v }
    }

    /// The range of `values` with a margin in the scale's units (so a log axis pads by a
    /// factor).
    fn range(self, values: impl IntoIterator<Item = f64>) -> (f64, f64) {
        let (lo, hi) = padded(values.into_iter().map(|v| self.map(v)));
        (self.unmap(lo), self.unmap(hi))
    }

    /// An axis of this scale described by the metric and its unit.
    fn axis(self, metric: Metric) -> Axis {
        Axis {
            log: self.log,
            ..Axis::labelled(self.describe(metric))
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

/// Shortens a level's text for an axis.
fn short(text: &str) -> String {
    if text.chars().count() <= 12 {
        text.to_string()
    } else {
        let head: String = text.chars().take(11).collect();
        format!("{head}…")
    }
}

/// A figure of one row of panels, 1100 px wide, rendered.
fn sweep_figure(
    stem: String, title: String, caption: String, panels: Vec<Panel>, panel_height: u32,
) -> Result<SweepFigure> {
    let figure = Figure {
        title,
        caption,
        panels,
        arrangement: Arrangement::Row,
        width: WIDTH,
        panel_height,
        ..Figure::default()
    };
    let svg = render_svg(&figure)?;
    Ok(SweepFigure {
        stem,
        title: figure.title,
        caption: figure.caption,
        svg,
    })
}

/// The scale of coordinate `i`'s panel: from every controller's values on it.
fn panel_scale(cells: &Cells, i: usize) -> Scale {
    Scale::for_values(cells.iter().flat_map(|c| c[i].values.iter().map(|v| v.1)))
}

/// The box plot of `sorted` (in the scale's units) at category `c`, in values.
fn box_plot(c: usize, sorted: &[f64], scale: Scale) -> Option<BoxPlot> {
    let (q1, median, q3) = (
        percentile(sorted, 0.25)?,
        percentile(sorted, 0.5)?,
        percentile(sorted, 0.75)?,
    );
    let iqr = q3 - q1;
    let low = sorted
        .iter()
        .copied()
        .find(|&v| v >= q1 - 1.5 * iqr)
        .unwrap_or(q1);
    let high = sorted
        .iter()
        .rev()
        .copied()
        .find(|&v| v <= q3 + 1.5 * iqr)
        .unwrap_or(q3);
    let u = |v: f64| scale.unmap(v);
    Some(BoxPlot {
        at: c as f64,
        colour: c,
        q1: u(q1),
        median: u(median),
        q3: u(q3),
        low: u(low),
        high: u(high),
        outliers: sorted
            .iter()
            .filter(|&&v| v < low || v > high)
            .map(|&v| u(v))
            .collect(),
    })
}

/// Box plots of one metric: one panel per coordinate, one box per controller.
fn box_figure(
    metric: Metric, layout: &Layout, cells: &Cells, runs: usize, caption: &str,
) -> Result<SweepFigure> {
    let k = layout.labels.len();
    let panels = (0..layout.n)
        .map(|i| {
            let scale = panel_scale(cells, i);
            let data: Vec<Vec<f64>> = (0..k).map(|c| cells[c][i].sorted(scale)).collect();
            Panel {
                title: coordinate_name(i),
                x: Axis {
                    categories: (0..k)
                        .map(|c| format!("{}\nn = {}", layout.labels[c], data[c].len()))
                        .collect(),
                    ..Axis::default()
                },
                y: Axis {
                    range: Some(scale.range(data.iter().flatten().map(|&v| scale.unmap(v)))),
                    ..scale.axis(metric)
                },
                boxes: (0..k)
                    .filter_map(|c| box_plot(c, &data[c], scale))
                    .collect(),
                ..Panel::default()
            }
        })
        .collect();
    sweep_figure(
        format!("box-{}", metric.name()),
        format!(
            "{}: distribution over {runs} runs, per controller",
            capitalised(metric.title())
        ),
        caption.to_string(),
        panels,
        420,
    )
}

/// Empirical CDFs of one metric over all runs: one panel per coordinate, one curve per controller.
fn cdf_figure(
    metric: Metric, layout: &Layout, cells: &Cells, runs: usize, caption: &str,
) -> Result<SweepFigure> {
    let k = layout.labels.len();
    let total = runs.max(1) as f64;
    let panels = (0..layout.n)
        .map(|i| {
            let scale = panel_scale(cells, i);
            let data: Vec<Vec<f64>> = (0..k)
                .map(|c| cells[c][i].sorted(Scale::default()))
                .collect();
            let (lo, hi) = scale.range(data.iter().flatten().copied());
            let lines = data
                .iter()
                .enumerate()
                .filter(|(_, d)| !d.is_empty())
                .map(|(c, d)| {
                    // A step up by one run's share at each value, from the axis's start to its end.
                    let mut points = vec![(lo, 0.0)];
                    for (j, &v) in d.iter().enumerate() {
                        points.push((v, j as f64 / total));
                        points.push((v, (j + 1) as f64 / total));
                    }
                    points.push((hi, d.len() as f64 / total));
                    let (x, y): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
                    Line {
                        label: if i == 0 {
                            layout.labels[c].clone()
                        } else {
                            String::new()
                        },
                        x: x.into(),
                        y: y.into(),
                        colour: c,
                        ..Line::default()
                    }
                })
                .collect();
            Panel {
                title: coordinate_name(i),
                x: Axis {
                    range: Some((lo, hi)),
                    ticks: Some(5),
                    ..scale.axis(metric)
                },
                y: Axis {
                    range: Some((0.0, 1.02)),
                    ..Axis::labelled("fraction of runs")
                },
                lines,
                legend: LegendAt::LowerRight,
                ..Panel::default()
            }
        })
        .collect();
    sweep_figure(
        format!("cdf-{}", metric.name()),
        format!(
            "{}: empirical CDF over {runs} runs",
            capitalised(metric.title())
        ),
        format!("{caption} A curve ends below 1 by the share of runs it leaves out."),
        panels,
        400,
    )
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
        Some(x) => x.clone(),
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
    let mut caption = caption.to_string();
    if points.iter().flatten().flatten().any(|p| p.1 > 1) {
        caption.push_str(" Each point is the median of the runs at its level.");
    }
    caption.push_str(" A level without a value is a gap.");
    let x = Axis {
        label: format!(
            "{}{}",
            short_key(key),
            if x_scale.log { " (log scale)" } else { "" }
        ),
        log: x_scale.log,
        range: xs
            .as_ref()
            .map(|_| x_scale.range(positions.iter().copied())),
        ticks: Some(5),
        categories: match xs {
            Some(_) => Vec::new(),
            None => levels.iter().map(|v| short(&value_text(v))).collect(),
        },
    };
    let panels = (0..layout.n)
        .map(|i| Panel {
            title: coordinate_name(i),
            x: x.clone(),
            y: {
                let medians = || points.iter().flat_map(|p| p[i].iter().filter_map(|v| v.0));
                let y_scale = Scale::for_values(medians());
                Axis {
                    range: Some(y_scale.range(medians())),
                    ..y_scale.axis(metric)
                }
            },
            lines: (0..k)
                .map(|c| Line {
                    label: if i == 0 {
                        layout.labels[c].clone()
                    } else {
                        String::new()
                    },
                    x: positions.as_slice().into(),
                    y: points[c][i]
                        .iter()
                        .map(|v| v.0.unwrap_or(f64::NAN))
                        .collect::<Vec<_>>()
                        .into(),
                    colour: c,
                    markers: Markers::Every,
                    ..Line::default()
                })
                .collect(),
            ..Panel::default()
        })
        .collect();
    sweep_figure(
        format!("line-{}", metric.name()),
        format!("{} against {key}", capitalised(metric.title())),
        caption,
        panels,
        400,
    )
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
    // Five labels up the colour bar, with the digits that tell them apart.
    let bar: Vec<f64> = (0..=4)
        .map(|q| scale.unmap(lo + q as f64 / 4.0 * (hi - lo)))
        .collect();
    let step = bar
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(f64::INFINITY, f64::min);
    let mut panels = Vec::new();
    for (label, per_coordinate) in layout.labels.iter().zip(&value) {
        for (i, medians) in per_coordinate.iter().enumerate() {
            panels.push(Panel {
                title: format!("{label}, {}", coordinate_name(i)),
                x: Axis {
                    categories: names_a.clone(),
                    ..Axis::labelled(short_key(&keys[0]))
                },
                y: Axis {
                    categories: names_b.clone(),
                    ..Axis::labelled(short_key(&keys[1]))
                },
                cells: Some(HeatCells {
                    rows: lb,
                    values: medians.iter().map(|v| v.0.map(t)).collect(),
                }),
                ..Panel::default()
            });
        }
    }
    let figure = Figure {
        title: format!(
            "{} over {} × {}",
            capitalised(metric.title()),
            short_key(&keys[0]),
            short_key(&keys[1])
        ),
        caption,
        panels,
        arrangement: Arrangement::Grid { columns: layout.n },
        width: WIDTH,
        panel_height: 250,
        colour_bar: Some(ColourBar {
            ticks: bar.iter().map(|&v| tick_label(v, false, step)).collect(),
        }),
    };
    let svg = render_svg(&figure)?;
    Ok(SweepFigure {
        stem: format!("heatmap-{}", metric.name()),
        title: figure.title,
        caption: figure.caption,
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

/// Writes a sweep's tables and (with `figures`) its figures into `out`, atomically: the folder
/// `spacearm sweep --out` writes, which the Python package's `sweep(out=...)` writes too.
pub fn write_sweep_folder(result: &SweepResult, out: &Path, figures: bool) -> Result<()> {
    spacearm_sim::sweep::write_sweep_with(result, out, |dir| {
        if figures {
            write_sweep_figures(result, dir).map_err(|e| format!("{e:#}"))?;
        }
        Ok(())
    })?;
    Ok(())
}

#[cfg(test)]
mod tests;
