//! The renderer of a [`Figure`] on plotters' SVG and bitmap backends: the title block, the panels
//! with their axes, marks and legends, and the colour bar.

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::combinators::{BindKeyPoints, LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{BoldPoints, LightPoints, Ranged};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    Arrangement, Axis, BoxPlot, Cells, ColourBar, Figure, LegendAt, Line, MAX_POINTS, Markers,
    PALETTE, Panel, decimate, extent, padded, tick_label,
};

/// The bundled font for text layout and raster output (DejaVu Sans; licence in `assets/`).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
/// The font family every figure draws its text in (the bundled font, once registered).
const FAMILY: &str = "sans-serif";

/// Width of a panel's tick-label area left of its plot (px).
const Y_AREA: u32 = 78;
/// Width of the colour bar at a figure's right (px).
const BAR_WIDTH: u32 = 110;
/// Font size of category names under or beside an axis.
const CATEGORY_FONT: u32 = 11;
/// Tick labels plotters puts on an axis unless told otherwise.
const DEFAULT_TICKS: usize = 11;
/// Grey of a heatmap cell without a value.
const EMPTY_CELL: RGBColor = RGBColor(225, 225, 225);

/// Registers the bundled font under [`FAMILY`] (once; both backends lay text out with it).
pub(super) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is compiled in; registration only fails on a corrupt file, caught by tests.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Draws `figure` as SVG text into `out`.
pub(super) fn svg(out: &mut String, size: (u32, u32), figure: &Figure) -> Result<()> {
    draw(
        SVGBackend::with_string(out, size).into_drawing_area(),
        figure,
    )
}

/// Draws `figure` as a PNG file at `path`.
pub(super) fn png(path: &Path, size: (u32, u32), figure: &Figure) -> Result<()> {
    draw(BitMapBackend::new(path, size).into_drawing_area(), figure)
}

fn colour(index: usize) -> RGBColor {
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    RGBColor(r, g, b)
}

fn text_style(size: u32, h: HPos, v: VPos) -> TextStyle<'static> {
    (FAMILY, size)
        .into_font()
        .color(&RGBColor(40, 40, 40))
        .pos(Pos::new(h, v))
}

/// Viridis, from five anchors, at `t` in `[0, 1]`.
pub(super) fn viridis(t: f64) -> RGBColor {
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

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, figure: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let body = if figure.title_in_panel() {
        root.clone()
    } else {
        root.draw_text(
            &figure.title,
            &(FAMILY, 18).into_font().color(&BLACK),
            (14, 10),
        )?;
        for (k, line) in figure.caption_lines().iter().enumerate() {
            root.draw_text(
                line,
                &text_style(12, HPos::Left, VPos::Top),
                (14, 38 + 16 * k as i32),
            )?;
        }
        root.split_vertically(figure.head()).1
    };
    let (panels, bar) = match figure.colour_bar {
        Some(_) => {
            let (panels, bar) = body.split_horizontally(figure.width.saturating_sub(BAR_WIDTH));
            (panels, Some(bar))
        }
        None => (body, None),
    };
    let areas = panels.split_evenly(figure.grid());
    // Every panel keeps a strip at its bottom when one has its legend there, so that they align.
    let strip = figure
        .panels
        .iter()
        .any(|p| p.legend == LegendAt::Below && p.lines.iter().any(|l| !l.label.is_empty()));
    for (i, (area, panel)) in areas.iter().zip(&figure.panels).enumerate() {
        let caption = if i == 0 && figure.title_in_panel() {
            Some((figure.title.as_str(), 20))
        } else {
            (!panel.title.is_empty()).then_some((panel.title.as_str(), 15))
        };
        // A column shares its x axis: it is described under the last panel only.
        let describe_x = figure.arrangement != Arrangement::Column || i + 1 == figure.panels.len();
        draw_panel(&root, area, panel, caption, describe_x, strip)?;
    }
    if let (Some(area), Some(scale)) = (bar, &figure.colour_bar) {
        colour_bar(&area, scale)?;
    }
    root.present()?;
    Ok(())
}

/// The range of a category axis of `n` categories.
fn categories_range(n: usize) -> (f64, f64) {
    (-0.5, n.max(1) as f64 - 0.5)
}

/// The values of a panel's marks along `axis`: `line` picks a line's samples and `boxed` a box's
/// values; a log axis keeps only the positive ones.
fn mark_values<'a, 'p: 'a, B: IntoIterator<Item = f64> + 'a>(
    panel: &'a Panel<'p>, axis: &Axis, line: impl Fn(&'a Line<'p>) -> &'a [f64] + 'a,
    boxed: impl Fn(&'a BoxPlot) -> B + 'a,
) -> impl Iterator<Item = f64> + 'a {
    let log = axis.log;
    panel
        .lines
        .iter()
        .flat_map(move |l| line(l).iter().copied())
        .chain(panel.boxes.iter().flat_map(boxed))
        .filter(move |v| !log || *v > 0.0)
}

/// The x values of a panel's marks.
fn x_values<'a>(panel: &'a Panel) -> impl Iterator<Item = f64> + 'a {
    mark_values(panel, &panel.x, |l| &l.x[..], |b| [b.at])
}

/// The y values of a panel's marks.
fn y_values<'a>(panel: &'a Panel) -> impl Iterator<Item = f64> + 'a {
    mark_values(
        panel,
        &panel.y,
        |l| &l.y[..],
        |b| {
            [b.low, b.q1, b.median, b.q3, b.high]
                .into_iter()
                .chain(b.outliers.iter().copied())
        },
    )
}

/// The range of an axis that does not come from the data: as given, or that of its
/// categories, or of the heatmap cells along it (`cells`: how many).
fn fixed_range(axis: &Axis, cells: Option<usize>) -> Option<(f64, f64)> {
    axis.range
        .or_else(|| (!axis.categories.is_empty()).then(|| categories_range(axis.categories.len())))
        .or_else(|| cells.map(categories_range))
}

/// The x range: [`fixed_range`], or the extent of the data (no margin: time runs from the first
/// sample to the last).
fn x_range(panel: &Panel) -> (f64, f64) {
    let columns = panel.cells.as_ref().map(|c| c.values.len() / c.rows.max(1));
    if let Some(r) = fixed_range(&panel.x, columns) {
        return r;
    }
    let (lo, hi) = extent(x_values(panel));
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// The y range: [`fixed_range`], or the data's with a margin (a factor of 2 each way on a log
/// axis).
fn y_range(panel: &Panel) -> (f64, f64) {
    if let Some(r) = fixed_range(&panel.y, panel.cells.as_ref().map(|c| c.rows)) {
        return r;
    }
    let (lo, hi) = extent(y_values(panel));
    match (lo.is_finite(), panel.y.log) {
        (false, true) => (1e-12, 1.0),
        (false, false) => (-1.0, 1.0),
        (true, true) => {
            let lo = lo.max(hi * 1e-14).max(f64::MIN_POSITIVE);
            (lo / 2.0, hi * 2.0)
        }
        (true, false) => padded([lo, hi]),
    }
}

/// Ranges around the data's extents at the same scale on both axes for a plot of `width` ×
/// `height` px, with a margin of 5 % each side.
pub(super) fn to_scale(
    x: (f64, f64), y: (f64, f64), width: f64, height: f64,
) -> ((f64, f64), (f64, f64)) {
    let finite = |(lo, hi): (f64, f64)| if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let ((x0, x1), (y0, y1)) = (finite(x), finite(y));
    let per_pixel = ((x1 - x0) / width).max((y1 - y0) / height).max(1e-9) * 1.1;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (per_pixel * width / 2.0, per_pixel * height / 2.0);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

/// The smallest spacing of the tick labels plotters puts on `range` (at most `ticks` of them).
fn tick_step((lo, hi): (f64, f64), ticks: Option<usize>) -> f64 {
    (hi - lo).abs() / (ticks.unwrap_or(DEFAULT_TICKS).max(2) - 1) as f64
}

/// `m × 10^k` for every `m` of `mantissas` and every `k`, within `[lo, hi]`, ascending.
fn multiples((lo, hi): (f64, f64), mantissas: &[f64]) -> Vec<f64> {
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (first..=last)
        .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
        .filter(|v| (lo..=hi).contains(v))
        .collect()
}

/// A log axis over `range` with at most `labels` tick labels. Over three decades or more its
/// ticks are plotters' own (the powers of ten); over fewer, plotters would label one or two
/// values, or crowd ten into a decade, so the labels are 1, 2 and 5 times each power of ten (1
/// to 9 times, when that gives fewer than three), on a grid of 1 to 9 times each.
pub(super) fn log_axis(range: (f64, f64), labels: usize) -> WithKeyPoints<LogCoord<f64>> {
    let coord: LogCoord<f64> = (range.0..range.1).log_scale().into();
    let decades = multiples(range, &[1.0]).len();
    let nine: Vec<f64> = (1..=9).map(f64::from).collect();
    let (bold, light) = if decades >= 3 {
        (
            coord.key_points(BoldPoints(labels)),
            coord.key_points(LightPoints::new(labels, labels * 10)),
        )
    } else {
        let mut bold = multiples(range, &[1.0, 2.0, 5.0]);
        if bold.len() < 3 {
            bold = multiples(range, &nine);
        }
        if bold.len() < 2 {
            // Within a factor of two: three points evenly spaced on the log scale.
            let ratio = range.1 / range.0;
            bold = (0..3)
                .map(|i| range.0 * ratio.powf(f64::from(i) / 2.0))
                .collect();
        }
        (bold, multiples(range, &nine))
    };
    (range.0..range.1)
        .log_scale()
        .with_key_points(bold)
        .with_light_points(light)
}

/// A line's points as runs of finite values (a non-finite value is a gap), decimated when its x
/// values ascend; values a log axis cannot show are moved to the axis's start.
fn segments(line: &Line, clamp: impl Fn((f64, f64)) -> (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let n = line.x.len().min(line.y.len());
    let (x, y) = (&line.x[..n], &line.y[..n]);
    let points = if x.windows(2).all(|w| w[0] <= w[1]) {
        decimate(x, y, MAX_POINTS)
    } else {
        x.iter().copied().zip(y.iter().copied()).collect()
    };
    let mut runs = vec![Vec::new()];
    for p in points {
        if p.0.is_finite() && p.1.is_finite() {
            runs.last_mut().expect("one run").push(clamp(p));
        } else if runs.last().is_some_and(|r| !r.is_empty()) {
            runs.push(Vec::new());
        }
    }
    if runs.len() > 1 && runs.last().is_some_and(Vec::is_empty) {
        runs.pop();
    }
    runs
}

/// Heatmap cells: a filled square per value, grey with × where there is none.
macro_rules! draw_cells {
    ($chart:expr, $cells:expr) => {{
        let cells: &Cells = $cells;
        let rows = cells.rows.max(1);
        for (k, value) in cells.values.iter().enumerate() {
            let (x, y) = ((k / rows) as f64, (k % rows) as f64);
            let corners = [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)];
            match value {
                Some(t) => {
                    $chart.draw_series([Rectangle::new(corners, viridis(*t).filled())])?;
                }
                None => {
                    $chart.draw_series([Rectangle::new(corners, EMPTY_CELL.filled())])?;
                    $chart.draw_series([Text::new(
                        "×",
                        (x, y),
                        text_style(14, HPos::Center, VPos::Center),
                    )])?;
                }
            }
        }
    }};
}

/// One box plot: the box, the median, the whiskers and their caps, and the outliers.
macro_rules! draw_box {
    ($chart:expr, $box:expr, $clamp:expr) => {{
        let b: &BoxPlot = $box;
        let c = colour(b.colour);
        let at = |y: f64| $clamp((b.at, y));
        let shifted = |dx: f64, y: f64| $clamp((b.at + dx, y));
        let (half, cap) = (0.3, 0.12);
        let corners = [shifted(-half, b.q1), shifted(half, b.q3)];
        $chart.draw_series([
            Rectangle::new(corners, c.mix(0.3).filled()),
            Rectangle::new(corners, c.stroke_width(2)),
        ])?;
        let stroke = c.stroke_width(2);
        $chart.draw_series([
            PathElement::new(vec![at(b.q3), at(b.high)], stroke),
            PathElement::new(vec![at(b.q1), at(b.low)], stroke),
            PathElement::new(vec![shifted(-cap, b.high), shifted(cap, b.high)], stroke),
            PathElement::new(vec![shifted(-cap, b.low), shifted(cap, b.low)], stroke),
            PathElement::new(
                vec![shifted(-half, b.median), shifted(half, b.median)],
                BLACK.stroke_width(2),
            ),
        ])?;
        $chart.draw_series(
            b.outliers
                .iter()
                .map(|&v| Circle::new(at(v), 3, c.stroke_width(1))),
        )?;
    }};
}

/// One line: its runs of finite points, its legend entry (on the first run) and its markers.
macro_rules! draw_line {
    ($chart:expr, $line:expr, $clamp:expr) => {{
        let line: &Line = $line;
        let c = colour(line.colour);
        let style = ShapeStyle::from(&c).stroke_width(if line.dashed { 1 } else { 2 });
        let runs = segments(line, $clamp);
        for (k, run) in runs.iter().enumerate() {
            let points = run.iter().copied();
            let series = if line.dashed {
                $chart.draw_series(DashedLineSeries::new(points, 6, 4, style))?
            } else {
                $chart.draw_series(LineSeries::new(points, style))?
            };
            if k == 0 && !line.label.is_empty() {
                series.label(line.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                });
            }
        }
        match line.markers {
            Markers::None => {}
            Markers::Start => {
                if let Some(&start) = runs.iter().find_map(|r| r.first()) {
                    $chart.draw_series([Circle::new(start, 4, c.filled())])?;
                }
            }
            Markers::Every => {
                $chart.draw_series(
                    runs.iter()
                        .flatten()
                        .map(|&p| Circle::new(p, 3, c.filled())),
                )?;
            }
        }
    }};
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>, area: &DrawingArea<DB, Shift>, panel: &Panel,
    caption: Option<(&str, u32)>, describe_x: bool, strip: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let x_rows = panel
        .x
        .categories
        .iter()
        .map(|c| c.lines().count())
        .max()
        .unwrap_or(1)
        .max(1) as u32;
    let x_desc = describe_x && !panel.x.label.is_empty();
    let labelled = panel.lines.iter().any(|l| !l.label.is_empty());
    let below = labelled && panel.legend == LegendAt::Below;
    debug_assert!(strip || !below, "a legend below has its strip");
    let x_area = 8 + 14 * x_rows + if x_desc { 16 } else { 0 };
    // A legend below the panel takes a strip off its bottom.
    let split = strip.then(|| area.split_vertically(area.dim_in_pixel().1.saturating_sub(24)));
    let area = split.as_ref().map_or(area, |(chart, _)| chart);
    let (mut xr, mut yr) = (x_range(panel), y_range(panel));
    if panel.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let caption_height = caption.map_or(0, |(_, size)| size + 8);
        let width = w.saturating_sub(8 + 24 + Y_AREA).max(1);
        let height = h.saturating_sub(16 + x_area + caption_height).max(1);
        (xr, yr) = to_scale(
            extent(x_values(panel)),
            extent(y_values(panel)),
            f64::from(width),
            f64::from(height),
        );
    }
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(8)
        .margin_right(24)
        .x_label_area_size(x_area)
        .y_label_area_size(Y_AREA);
    if let Some((text, size)) = caption {
        builder.caption(text, (FAMILY, size));
    }
    let (x_log, y_log) = (panel.x.log, panel.y.log);
    let (x_step, y_step) = (tick_step(xr, panel.x.ticks), tick_step(yr, panel.y.ticks));
    let x_axis = || log_axis(xr, panel.x.ticks.unwrap_or(DEFAULT_TICKS));
    let y_axis = || log_axis(yr, panel.y.ticks.unwrap_or(DEFAULT_TICKS));
    // Values a log axis cannot show sit at its start.
    let clamp = |(x, y): (f64, f64)| {
        (
            if x_log { x.max(xr.0) } else { x },
            if y_log { y.max(yr.0) } else { y },
        )
    };
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            let x_ticks = move |v: &f64| tick_label(*v, x_log, x_step);
            let y_ticks = move |v: &f64| tick_label(*v, y_log, y_step);
            let mut mesh = chart.configure_mesh();
            mesh.y_label_formatter(&y_ticks)
                .x_label_formatter(&x_ticks)
                .label_style((FAMILY, 13))
                .axis_desc_style((FAMILY, 14))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(210, 210, 210));
            if !panel.y.label.is_empty() {
                mesh.y_desc(panel.y.label.as_str());
            }
            if x_desc {
                mesh.x_desc(panel.x.label.as_str());
            }
            if let Some(n) = panel.x.ticks {
                mesh.x_labels(n);
            }
            if let Some(n) = panel.y.ticks {
                mesh.y_labels(n);
            }
            if !panel.x.categories.is_empty() {
                mesh.x_labels(0).disable_x_mesh();
            }
            if !panel.y.categories.is_empty() {
                mesh.y_labels(0).disable_y_mesh();
            }
            mesh.draw()?;
            if let Some(cells) = &panel.cells {
                draw_cells!(chart, cells);
            }
            for b in &panel.boxes {
                draw_box!(chart, b, clamp);
            }
            for line in &panel.lines {
                draw_line!(chart, line, clamp);
            }
            let inside = match panel.legend {
                LegendAt::UpperRight => Some(SeriesLabelPosition::UpperRight),
                LegendAt::LowerRight => Some(SeriesLabelPosition::LowerRight),
                LegendAt::Below => None,
            };
            if let (true, Some(position)) = (labelled, inside) {
                chart
                    .configure_series_labels()
                    .position(position)
                    .label_font((FAMILY, 13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(190, 190, 190))
                    .draw()?;
            }
            if let (true, Some((_, strip))) = (below, &split) {
                legend_below(strip, &panel.lines)?;
            }
            for (k, name) in panel.x.categories.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(k as f64, yr.0));
                for (j, text) in name.lines().enumerate() {
                    root.draw_text(
                        text,
                        &text_style(CATEGORY_FONT, HPos::Center, VPos::Top),
                        (px, py + 6 + 14 * j as i32),
                    )?;
                }
            }
            for (k, name) in panel.y.categories.iter().enumerate() {
                let (px, py) = chart.backend_coord(&(xr.0, k as f64));
                root.draw_text(
                    name,
                    &text_style(CATEGORY_FONT, HPos::Right, VPos::Center),
                    (px - 4, py),
                )?;
            }
        }};
    }
    match (x_log, y_log) {
        (false, false) => body!(builder.build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?),
        (false, true) => body!(builder.build_cartesian_2d(xr.0..xr.1, y_axis())?),
        (true, false) => body!(builder.build_cartesian_2d(x_axis(), yr.0..yr.1)?),
        (true, true) => body!(builder.build_cartesian_2d(x_axis(), y_axis())?),
    }
    Ok(())
}

/// A legend in a row, in the strip under a panel: a line sample and the label of each labelled
/// line.
fn legend_below<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, lines: &[Line]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let y = area.dim_in_pixel().1 as i32 / 2;
    let style = text_style(13, HPos::Left, VPos::Center);
    let mut x = 8 + Y_AREA as i32;
    for line in lines.iter().filter(|l| !l.label.is_empty()) {
        let c = colour(line.colour);
        area.draw(&PathElement::new(
            vec![(x, y), (x + 18, y)],
            c.stroke_width(2),
        ))?;
        area.draw_text(&line.label, &style, (x + 24, y))?;
        let (width, _) = area.estimate_text_size(&line.label, &style)?;
        x += 24 + width as i32 + 20;
    }
    Ok(())
}

/// The colour bar: viridis from the bottom (0) to the top (1), with its tick labels.
fn colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, scale: &ColourBar) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (_, height) = area.dim_in_pixel();
    let (x0, y0, h) = (24i32, 30i32, (height as i32 - 60).clamp(40, 360));
    let steps = 64;
    for s in 0..steps {
        let f = s as f64 / steps as f64;
        let top = y0 + (h as f64 * (1.0 - (s + 1) as f64 / steps as f64)) as i32;
        let bottom = y0 + (h as f64 * (1.0 - f)) as i32;
        area.draw(&Rectangle::new(
            [(x0, top), (x0 + 18, bottom)],
            viridis(f + 0.5 / steps as f64).filled(),
        ))?;
    }
    let last = scale.ticks.len().saturating_sub(1).max(1);
    for (q, label) in scale.ticks.iter().enumerate() {
        let f = q as f64 / last as f64;
        let y = y0 + (h as f64 * (1.0 - f)) as i32;
        area.draw_text(
            label,
            &text_style(12, HPos::Left, VPos::Center),
            (x0 + 22, y),
        )?;
    }
    Ok(())
}
