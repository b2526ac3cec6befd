//! The figures of a spatial robot's run (docs/SPEC.md §7.7), beside the standard ones: the base
//! motion against time (attitude as a rotation vector, position), and each end effector's path
//! seen from above (x–y) and from the side (x–z), one colour per controller.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::prelude::*;
use spacearm_sim::record::TimeSeries;
use spacearm_sim::run::ScenarioOutcome;

use crate::plots::{FAMILY, Figure, ImageFormat, Line, PALETTE, Panel, register_font, render};

/// The rotation vector `θ = angle · axis` (rad) of a unit quaternion `(w, x, y, z)`: the base
/// attitude relative to the world, as three numbers that read as angles for small rotations.
fn rotation_vector(w: f64, x: f64, y: f64, z: f64) -> [f64; 3] {
    let s = (x * x + y * y + z * z).sqrt();
    if s < 1e-300 {
        return [0.0; 3];
    }
    // The shorter of the two rotations that Q and -Q describe.
    let (w, x, y, z) = if w < 0.0 {
        (-w, -x, -y, -z)
    } else {
        (w, x, y, z)
    };
    let angle = 2.0 * s.atan2(w);
    [angle * x / s, angle * y / s, angle * z / s]
}

/// The base's rotation vector columns of one run, from its quaternion columns.
fn base_rotation(series: &TimeSeries) -> Option<[Vec<f64>; 3]> {
    let q = ["base_qw", "base_qx", "base_qy", "base_qz"].map(|c| series.column(c));
    let [Some(w), Some(x), Some(y), Some(z)] = q else {
        return None;
    };
    let mut out: [Vec<f64>; 3] = Default::default();
    for k in 0..w.len() {
        let r = rotation_vector(w[k], x[k], y[k], z[k]);
        for (column, v) in out.iter_mut().zip(r) {
            column.push(v);
        }
    }
    Some(out)
}

/// The end effectors recorded in a run (`ee0`, `ee1`, … with x, y and z columns).
fn end_effectors(series: &TimeSeries) -> usize {
    (0..)
        .take_while(|k| series.column(&format!("ee{k}_x")).is_some())
        .count()
}

/// Draws the spatial figures of `outcome` into `dir` when its runs recorded a base; returns the
/// files written (none for a planar robot).
pub fn write_spatial_figures(
    outcome: &ScenarioOutcome, dir: &Path, format: ImageFormat,
) -> Result<Vec<PathBuf>> {
    let runs: Vec<_> = outcome
        .runs
        .iter()
        .enumerate()
        .filter_map(|(r, run)| Some((r, run, base_rotation(&run.series)?)))
        .collect();
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let mut written = Vec::new();
    // Base motion: three rotation-vector panels, three position panels.
    let mut panels = Vec::new();
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let lines = runs
            .iter()
            .filter_map(|(r, run, rotation)| {
                Some(Line {
                    label: run.label.clone(),
                    t: run.series.time()?,
                    y: &rotation[axis],
                    colour: *r,
                    dashed: false,
                })
            })
            .collect();
        panels.push(Panel {
            y_label: format!("base θ{name} (rad)"),
            lines,
        });
    }
    for name in ["x", "y", "z"] {
        let lines = runs
            .iter()
            .filter_map(|(r, run, _)| {
                Some(Line {
                    label: run.label.clone(),
                    t: run.series.time()?,
                    y: run.series.column(&format!("base_{name}"))?,
                    colour: *r,
                    dashed: false,
                })
            })
            .collect();
        panels.push(Panel {
            y_label: format!("base {name} (m)"),
            lines,
        });
    }
    let figure = Figure {
        title: format!(
            "{} — Base attitude (rotation vector, world frame) and position",
            outcome.name
        ),
        panels,
        log_y: false,
    };
    let path = dir.join(format!("base_motion.{}", format.extension()));
    render(&figure, &path, format)?;
    written.push(path);

    let effectors = runs
        .iter()
        .map(|(_, run, _)| end_effectors(&run.series))
        .max()
        .unwrap_or(0);
    for k in 0..effectors {
        let path = dir.join(format!("end_effector{k}_path.{}", format.extension()));
        draw_path(outcome, k, &path, format)
            .with_context(|| format!("drawing {}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// One projection of the path: the two coordinates' columns of each run.
type Projection<'a> = Vec<(usize, &'a str, &'a [f64], &'a [f64])>;

fn projection<'a>(outcome: &'a ScenarioOutcome, k: usize, a: &str, b: &str) -> Projection<'a> {
    outcome
        .runs
        .iter()
        .enumerate()
        .filter_map(|(r, run)| {
            let x = run.series.column(&format!("ee{k}_{a}"))?;
            let y = run.series.column(&format!("ee{k}_{b}"))?;
            Some((r, run.label.as_str(), x, y))
        })
        .collect()
}

/// Equal-aspect bounds of a projection with a margin: the path is drawn to scale.
fn bounds(lines: &Projection<'_>, width: f64, height: f64) -> ((f64, f64), (f64, f64)) {
    let range = |values: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = values
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) }
    };
    let (x0, x1) = range(&mut lines.iter().flat_map(|l| l.2.iter().copied()));
    let (y0, y1) = range(&mut lines.iter().flat_map(|l| l.3.iter().copied()));
    // The larger span, per pixel, sets the scale of both axes; 5 % margin each side.
    let per_pixel = ((x1 - x0) / width).max((y1 - y0) / height).max(1e-9) * 1.1;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (per_pixel * width / 2.0, per_pixel * height / 2.0);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

fn draw_path(outcome: &ScenarioOutcome, k: usize, path: &Path, format: ImageFormat) -> Result<()> {
    register_font();
    let size = (900, 480);
    match format {
        ImageFormat::Svg => {
            let mut svg = String::new();
            draw_path_on(
                SVGBackend::with_string(&mut svg, size).into_drawing_area(),
                outcome,
                k,
            )?;
            std::fs::write(path, svg).with_context(|| format!("writing {}", path.display()))
        }
        ImageFormat::Png => draw_path_on(
            BitMapBackend::new(path, size).into_drawing_area(),
            outcome,
            k,
        ),
    }
}

fn draw_path_on<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>, outcome: &ScenarioOutcome, k: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(
        &format!(
            "{} — End effector ee{k}: path seen from above and from the side (m, world)",
            outcome.name
        ),
        (FAMILY, 18),
    )?;
    let halves = root.split_evenly((1, 2));
    for (area, (a, b)) in halves.iter().zip([("x", "y"), ("x", "z")]) {
        let lines = projection(outcome, k, a, b);
        let (xr, yr) = bounds(&lines, 360.0, 330.0);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        chart
            .configure_mesh()
            .x_desc(format!("ee{k} {a} (m)"))
            .y_desc(format!("ee{k} {b} (m)"))
            .label_style((FAMILY, 12))
            .axis_desc_style((FAMILY, 13))
            .x_labels(6)
            .y_labels(6)
            .draw()?;
        for (r, label, x, y) in &lines {
            let colour = PALETTE[r % PALETTE.len()];
            let points: Vec<(f64, f64)> = x
                .iter()
                .zip(y.iter())
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (*x, *y))
                .collect();
            if let Some(&start) = points.first() {
                chart.draw_series(std::iter::once(Circle::new(start, 4, colour.filled())))?;
            }
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                .label(label.to_string())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK.mix(0.3))
            .label_font((FAMILY, 12))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vector_of_quarter_turns() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let r = rotation_vector(h, 0.0, 0.0, h);
        assert!((r[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15 && r[0] == 0.0);
        // -Q is the same attitude.
        assert_eq!(rotation_vector(-h, 0.0, 0.0, -h), r);
        assert_eq!(rotation_vector(1.0, 0.0, 0.0, 0.0), [0.0; 3]);
        let r = rotation_vector(0.0, 1.0, 0.0, 0.0);
        assert!((r[0] - std::f64::consts::PI).abs() < 1e-15);
    }
}
