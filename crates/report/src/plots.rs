//! Publication-style line plots (SVG, optionally PNG) of recorded time series.
//!
//! A [`Figure`] is a column of panels sharing the time axis, one per coordinate, each holding one
//! line per controller (plus an optional dashed reference). Long series are decimated with a
//! min/max envelope per pixel column, so chattering torques keep their true extent. [`render`]
//! writes a file; [`render_svg`] returns the same SVG text in memory (the report inlines it).

use std::path::Path;

use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The bundled font for text layout and raster output (DejaVu Sans; licence in `assets/`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// The font family every figure draws its text in (the bundled font, once registered).
pub(crate) const FAMILY: &str = "sans-serif";

/// Colour-blind-safe palette (Okabe–Ito), one colour per controller in order.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(240, 228, 66),
];

/// How many points per line survive decimation (min and max per bucket).
const MAX_POINTS: usize = 1600;

/// Output format of a rendered figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// Scalable vector graphics (text as real text, opens in any browser).
    Svg,
    /// Raster PNG, rendered with the bundled font.
    Png,
}

impl ImageFormat {
    /// The file extension, without a dot.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }
}

/// One line: a label (shown in the legend) and its samples.
#[derive(Clone, Debug)]
pub struct Line<'a> {
    /// Legend label, e.g. the controller's label.
    pub label: String,
    /// Time samples (s), ascending.
    pub t: &'a [f64],
    /// Values, same length as `t`.
    pub y: &'a [f64],
    /// Index into the palette (controllers keep their colour across figures).
    pub colour: usize,
    /// Draw dashed (used for references).
    pub dashed: bool,
}

/// One panel: a y-axis label and its lines.
#[derive(Clone, Debug, Default)]
pub struct Panel<'a> {
    /// Y-axis label with units, e.g. `"q0 (rad)"`.
    pub y_label: String,
    /// Lines drawn in this panel.
    pub lines: Vec<Line<'a>>,
}

/// A figure: a title, a column of panels sharing the time axis, and a y scale.
#[derive(Clone, Debug, Default)]
pub struct Figure<'a> {
    /// Title drawn at the top.
    pub title: String,
    /// Panels from top to bottom.
    pub panels: Vec<Panel<'a>>,
    /// Logarithmic y axis (non-positive values are clamped to the smallest positive value shown).
    pub log_y: bool,
}

/// Registers the bundled font under [`FAMILY`] (once; both backends lay text out with it).
pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is compiled in; registration only fails on a corrupt file, caught by tests.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Keeps the first, last, and per-bucket minimum and maximum of `(t, y)`, in time order.
pub fn decimate(t: &[f64], y: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= max_points || max_points < 4 {
        return t.iter().zip(y).map(|(&a, &b)| (a, b)).collect();
    }
    let buckets = max_points / 2;
    let mut out = Vec::with_capacity(max_points + 2);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = ((b + 1) * n / buckets).max(lo + 1);
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (first, second) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((t[first], y[first]));
        if second != first {
            out.push((t[second], y[second]));
        }
    }
    if out.last().map(|p| p.0) != Some(t[n - 1]) {
        out.push((t[n - 1], y[n - 1]));
    }
    out
}

/// A short tick label: powers of ten on log axes, up to four significant digits otherwise.
pub(crate) fn tick_label(v: f64, log: bool) -> String {
    if log {
        return format!("{v:.0e}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.2e}");
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

fn y_range(figure: &Figure, panel: &Panel) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for line in &panel.lines {
        for &v in line.y.iter().filter(|v| v.is_finite()) {
            if figure.log_y && v <= 0.0 {
                continue;
            }
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() || !hi.is_finite() {
        return if figure.log_y {
            (1e-12, 1.0)
        } else {
            (-1.0, 1.0)
        };
    }
    if figure.log_y {
        let lo = lo.max(hi * 1e-14).max(f64::MIN_POSITIVE);
        (lo / 2.0, hi * 2.0)
    } else {
        let pad = ((hi - lo) * 0.06).max(1e-12 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

fn t_range(panel: &Panel) -> (f64, f64) {
    let lo = panel
        .lines
        .iter()
        .filter_map(|l| l.t.first())
        .fold(f64::INFINITY, |a, &b| a.min(b));
    let hi = panel
        .lines
        .iter()
        .filter_map(|l| l.t.last())
        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>, figure: &Figure, panel: &Panel, caption: Option<&str>,
    last: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = t_range(panel);
    let (y0, y1) = y_range(figure, panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(8)
        .margin_right(24)
        .x_label_area_size(if last { 38 } else { 22 })
        .y_label_area_size(78);
    if let Some(c) = caption {
        builder.caption(c, (FAMILY, 20));
    }
    macro_rules! body {
        ($chart:expr, $clamp:expr) => {{
            let mut chart = $chart;
            let log_y = figure.log_y;
            let y_ticks = move |v: &f64| tick_label(*v, log_y);
            let x_ticks = |v: &f64| tick_label(*v, false);
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(panel.y_label.as_str())
                .y_label_formatter(&y_ticks)
                .x_label_formatter(&x_ticks)
                .label_style((FAMILY, 13))
                .axis_desc_style((FAMILY, 14))
                .light_line_style(RGBColor(235, 235, 235))
                .bold_line_style(RGBColor(210, 210, 210));
            if last {
                mesh.x_desc("t (s)");
            }
            mesh.draw()?;
            for line in &panel.lines {
                let colour = PALETTE[line.colour % PALETTE.len()];
                let style = ShapeStyle::from(&colour).stroke_width(if line.dashed { 1 } else { 2 });
                let points: Vec<(f64, f64)> = decimate(line.t, line.y, MAX_POINTS)
                    .into_iter()
                    .filter(|p| p.1.is_finite())
                    .map(|(t, y)| (t, $clamp(y)))
                    .collect();
                let series = if line.dashed {
                    chart.draw_series(DashedLineSeries::new(points, 6, 4, style))?
                } else {
                    chart.draw_series(LineSeries::new(points, style))?
                };
                series.label(line.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
            }
            if panel.lines.iter().any(|l| !l.label.is_empty()) {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .label_font((FAMILY, 13))
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(190, 190, 190))
                    .draw()?;
            }
        }};
    }
    if figure.log_y {
        let chart = builder.build_cartesian_2d(t0..t1, (y0..y1).log_scale())?;
        body!(chart, |y: f64| y.max(y0));
    } else {
        let chart = builder.build_cartesian_2d(t0..t1, y0..y1)?;
        body!(chart, |y: f64| y);
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, figure: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let areas = root.split_evenly((figure.panels.len(), 1));
    for (i, (area, panel)) in areas.iter().zip(&figure.panels).enumerate() {
        let caption = (i == 0).then_some(figure.title.as_str());
        draw_panel(area, figure, panel, caption, i + 1 == figure.panels.len())?;
    }
    root.present()?;
    Ok(())
}

fn check(figure: &Figure) -> Result<(u32, u32)> {
    if figure.panels.is_empty() {
        bail!("figure '{}' has no panels", figure.title);
    }
    // Both backends lay text out with the font's metrics, so register it for SVG too.
    register_font();
    Ok((900, 60 + 230 * figure.panels.len() as u32))
}

/// Renders `figure` as SVG text, in memory (the bytes [`render`] writes for [`ImageFormat::Svg`]).
pub fn render_svg(figure: &Figure) -> Result<String> {
    let size = check(figure)?;
    let mut svg = String::new();
    draw(
        SVGBackend::with_string(&mut svg, size).into_drawing_area(),
        figure,
    )
    .with_context(|| format!("drawing '{}'", figure.title))?;
    Ok(svg)
}

/// Renders `figure` to `path` in `format` (the caller chooses the file name and extension).
pub fn render(figure: &Figure, path: &Path, format: ImageFormat) -> Result<()> {
    match format {
        ImageFormat::Svg => {
            let svg = render_svg(figure)?;
            std::fs::write(path, svg).with_context(|| format!("writing {}", path.display()))
        }
        ImageFormat::Png => {
            let size = check(figure)?;
            draw(BitMapBackend::new(path, size).into_drawing_area(), figure)
                .with_context(|| format!("drawing {}", path.display()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.9999999999, true), "1e0");
        assert_eq!(tick_label(1e-6, true), "1e-6");
        assert_eq!(tick_label(0.5, false), "0.5");
        assert_eq!(tick_label(20.0, false), "20");
        assert_eq!(tick_label(-1500.0, false), "-1500");
        assert_eq!(tick_label(1.25, false), "1.25");
        assert_eq!(tick_label(0.0, false), "0");
    }

    #[test]
    fn decimation_keeps_extremes_and_ends() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        y[4321] = 50.0;
        y[777] = -50.0;
        let d = decimate(&t, &y, 200);
        assert!(d.len() <= 202, "{} points", d.len());
        assert!(d.iter().any(|p| p.1 == 50.0));
        assert!(d.iter().any(|p| p.1 == -50.0));
        assert_eq!(d.first().unwrap().0, 0.0);
        assert_eq!(d.last().unwrap().0, t[9999]);
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "time order kept");
    }

    #[test]
    fn renders_svg_and_png_with_text() {
        let dir = tempfile::tempdir().unwrap();
        let t: Vec<f64> = (0..5000).map(|i| i as f64 * 4e-3).collect();
        let y: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
        let fig = Figure {
            title: "test figure".into(),
            panels: vec![Panel {
                y_label: "e0 (rad)".into(),
                lines: vec![Line {
                    label: "NFTSMC".into(),
                    t: &t,
                    y: &y,
                    colour: 0,
                    dashed: false,
                }],
            }],
            log_y: true,
        };
        let svg = dir.path().join("f.svg");
        render(&fig, &svg, ImageFormat::Svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<svg") && text.contains("test figure") && text.contains("NFTSMC"));
        assert_eq!(render_svg(&fig).unwrap(), text, "in memory = on disk");
        let png = dir.path().join("f.png");
        render(&fig, &png, ImageFormat::Png).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert!(
            bytes.len() > 5000,
            "PNG has content ({} bytes)",
            bytes.len()
        );
    }
}
