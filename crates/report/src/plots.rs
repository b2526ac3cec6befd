//! Every figure of spacearm, as one value and one renderer: a [`Figure`] is a title, an optional
//! caption and a set of [`Panel`]s (a column sharing the x axis, a row, or a grid), each with two
//! [`Axis`]es and its marks: [`Line`]s (with markers, dashed, decimated), [`BoxPlot`]s and
//! heatmap [`Cells`] on the figure's [`ColourBar`]. [`render`] writes a file (SVG or PNG, with
//! the bundled font); [`render_svg`] returns the same SVG text in memory (the report inlines it).
//!
//! The renderer draws what every figure shares once: the title block, the axes, tick labels with
//! as many digits as their spacing needs, category labels under an axis, the legend of a panel's
//! labelled lines, the colour bar. Long series are decimated with a min/max envelope per pixel
//! column, so chattering torques keep their true extent; a non-finite value is a gap in its line.

use std::borrow::Cow;
use std::path::Path;

use anyhow::{Context, Result, bail};

mod draw;

/// Colour-blind-safe palette (Okabe–Ito), one colour per controller in order; index 6 is grey.
const PALETTE: [(u8, u8, u8); 8] = [
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (230, 159, 0),
    (86, 180, 233),
    (120, 120, 120),
    (240, 228, 66),
];

/// Colour `i` of the palette (wrapping) as `#rrggbb`.
pub fn palette_hex(i: usize) -> String {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The palette's grey, for references and guides.
pub const GREY: usize = 6;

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

/// Points drawn on a line's samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Markers {
    /// None: the line alone.
    #[default]
    None,
    /// A dot on the first sample (where a path starts).
    Start,
    /// A dot on every sample (a few levels joined by a line).
    Every,
}

/// One line: a label (shown in the legend when not empty) and its samples.
#[derive(Clone, Debug, Default)]
pub struct Line<'a> {
    /// Legend label, e.g. the controller's label; empty: no legend entry.
    pub label: String,
    /// x values, e.g. time samples (s). Ascending values are decimated for drawing.
    pub x: Cow<'a, [f64]>,
    /// y values, one per x.
    pub y: Cow<'a, [f64]>,
    /// Index into the palette (controllers keep their colour across figures).
    pub colour: usize,
    /// Draw dashed and thin (references).
    pub dashed: bool,
    /// Dots on the samples.
    pub markers: Markers,
}

/// One box of a box plot, at x = `at` (a category's position): the box from the first to the
/// third quartile, the median, whiskers to `low` and `high`, the values beyond as circles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BoxPlot {
    /// Position on the x axis (category `k` is at `k`).
    pub at: f64,
    /// Index into the palette.
    pub colour: usize,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// End of the lower whisker.
    pub low: f64,
    /// End of the upper whisker.
    pub high: f64,
    /// Values beyond the whiskers.
    pub outliers: Vec<f64>,
}

/// Heatmap cells: cell `(a, b)` at x = `a`, y = `b` holds `values[a * rows + b]`, a position in
/// `[0, 1]` on the figure's [`ColourBar`], or `None` (drawn grey with ×).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cells {
    /// Cells per column (the y axis's categories).
    pub rows: usize,
    /// The values, column by column.
    pub values: Vec<Option<f64>>,
}

/// One axis of a panel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Axis {
    /// Description with units, e.g. `"q0 (rad)"`; empty: none.
    pub label: String,
    /// Logarithmic (values that are not positive are drawn at the axis's start).
    pub log: bool,
    /// The range shown; `None`: from the data (x: its extent, y: its extent with a margin).
    pub range: Option<(f64, f64)>,
    /// How many tick labels at most; `None`: plotters' default.
    pub ticks: Option<usize>,
    /// Category names at positions 0, 1, …, drawn in place of tick labels (a line break starts
    /// a second line); the range is then `[-0.5, n - 0.5]`.
    pub categories: Vec<String>,
}

impl Axis {
    /// An axis described by `label`, everything else from the data.
    pub fn labelled(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            ..Self::default()
        }
    }
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LegendAt {
    /// The upper right corner.
    #[default]
    UpperRight,
    /// The lower right corner (curves that rise to the right).
    LowerRight,
    /// In a row under the panel (small panels whose data fill them).
    Below,
}

/// One panel: a title, two axes and its marks.
#[derive(Clone, Debug, Default)]
pub struct Panel<'a> {
    /// Title above the panel; empty: none.
    pub title: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// Lines, drawn in order (the legend lists the labelled ones).
    pub lines: Vec<Line<'a>>,
    /// Box plots.
    pub boxes: Vec<BoxPlot>,
    /// Heatmap cells, drawn under everything else.
    pub cells: Option<Cells>,
    /// Where the legend goes.
    pub legend: LegendAt,
    /// Draw to scale: one unit of x as long as one unit of y (paths in space).
    pub equal_aspect: bool,
}

/// How a figure lays its panels out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Arrangement {
    /// One above the other, sharing the x axis (described under the last one).
    #[default]
    Column,
    /// Side by side.
    Row,
    /// Rows of `columns` panels, filled row by row.
    Grid {
        /// Panels per row.
        columns: usize,
    },
}

/// The colour scale of a figure's heatmap cells (viridis from 0 to 1), drawn at its right with
/// tick labels evenly spaced from the bottom (0) to the top (1).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ColourBar {
    /// The tick labels, from 0 to 1.
    pub ticks: Vec<String>,
}

/// A figure: a title, a caption, panels and how they are arranged.
#[derive(Clone, Debug)]
pub struct Figure<'a> {
    /// Title drawn at the top: over the first panel of a column without a caption, else
    /// left-aligned above the caption.
    pub title: String,
    /// Text under the title, wrapped to the figure's width; empty: none.
    pub caption: String,
    /// The panels, in reading order.
    pub panels: Vec<Panel<'a>>,
    /// How they are laid out.
    pub arrangement: Arrangement,
    /// Width (px).
    pub width: u32,
    /// Height of one row of panels (px).
    pub panel_height: u32,
    /// The colour scale of the cells, if any.
    pub colour_bar: Option<ColourBar>,
}

impl Default for Figure<'_> {
    /// An empty column of 900 px wide panels, 230 px high each.
    fn default() -> Self {
        Self {
            title: String::new(),
            caption: String::new(),
            panels: Vec::new(),
            arrangement: Arrangement::Column,
            width: 900,
            panel_height: 230,
            colour_bar: None,
        }
    }
}

impl Figure<'_> {
    /// Rows and columns of panels.
    fn grid(&self) -> (usize, usize) {
        let n = self.panels.len();
        match self.arrangement {
            Arrangement::Column => (n, 1),
            Arrangement::Row => (1, n),
            Arrangement::Grid { columns } => {
                let columns = columns.clamp(1, n.max(1));
                (n.div_ceil(columns), columns)
            }
        }
    }

    /// Is the title drawn over the first panel (a column without a caption)?
    fn title_in_panel(&self) -> bool {
        self.arrangement == Arrangement::Column && self.caption.is_empty()
    }

    /// The caption's lines, wrapped to the width.
    fn caption_lines(&self) -> Vec<String> {
        if self.caption.is_empty() {
            return Vec::new();
        }
        wrap(&self.caption, (self.width as usize * 3 / 22).max(20))
    }

    /// The height of the title block (px): above the panels, or shared among them when the
    /// title is drawn over the first one.
    fn head(&self) -> u32 {
        if self.title_in_panel() {
            60
        } else {
            42 + 16 * self.caption_lines().len() as u32
        }
    }

    /// Width and height (px).
    fn size(&self) -> (u32, u32) {
        let (rows, _) = self.grid();
        (self.width, self.head() + self.panel_height * rows as u32)
    }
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

/// A tick label at `v` on an axis whose ticks are at least `step` apart: powers of ten (or
/// `m × 10^k`) on log axes; otherwise up to four significant digits, more where the ticks are
/// closer than that resolves, so that neighbouring ticks never read the same. A value within a
/// millionth of a step of zero is zero (plotters' ticks carry round-off).
pub fn tick_label(v: f64, log: bool, step: f64) -> String {
    let step = if step.is_finite() { step.abs() } else { 0.0 };
    let decade = |x: f64| x.log10().floor() as i32;
    if log {
        let short = format!("{v:.0e}");
        let exact = short
            .parse::<f64>()
            .is_ok_and(|s| (s - v).abs() <= 1e-9 * v.abs());
        return if exact { short } else { format!("{v:.2e}") };
    }
    if v == 0.0 || v.abs() < step * 1e-6 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        // Two decimals in the mantissa, more when the step is finer.
        let digits = if step > 0.0 {
            (decade(a) - decade(step)).clamp(2, 6)
        } else {
            2
        } as usize;
        return format!("{v:.digits$e}");
    }
    let short = (3 - decade(a)).clamp(0, 6);
    let needed = if step > 0.0 {
        (-step.log10()).ceil() as i32
    } else {
        0
    };
    let decimals = short.max(needed).clamp(0, 10) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The range of `values` with a margin of 6 % of their span each side (5 % of their size when
/// they are all equal; a unit range when there are none).
pub fn padded(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = extent(values);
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

/// The smallest and largest finite value (infinite when there are none).
fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
}

/// Greedy word wrap at `width` characters.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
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

fn check(figure: &Figure) -> Result<(u32, u32)> {
    if figure.panels.is_empty() {
        bail!("figure '{}' has no panels", figure.title);
    }
    // Both backends lay text out with the font's metrics, so register it for SVG too.
    draw::register_font();
    Ok(figure.size())
}

/// Renders `figure` as SVG text, in memory (the bytes [`render`] writes for [`ImageFormat::Svg`]).
pub fn render_svg(figure: &Figure) -> Result<String> {
    let size = check(figure)?;
    let mut svg = String::new();
    draw::svg(&mut svg, size, figure).with_context(|| format!("drawing '{}'", figure.title))?;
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
            draw::png(path, size, figure).with_context(|| format!("drawing {}", path.display()))
        }
    }
}

#[cfg(test)]
mod tests;
