//! The figures of a spatial robot's run (docs/SPEC.md §7.7), beside the standard ones: the base
//! motion against time (attitude as a rotation vector, position), and each end effector's path
//! seen from above (x–y) and from the side (x–z), one colour per controller.

use std::path::{Path, PathBuf};

use anyhow::Result;
use spacearm_sim::record::TimeSeries;
use spacearm_sim::run::ScenarioOutcome;

use crate::plots::{
    Arrangement, Axis, Figure, ImageFormat, LegendAt, Line, Markers, Panel, render,
};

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
                    x: run.series.time()?.into(),
                    y: rotation[axis].as_slice().into(),
                    colour: *r,
                    ..Line::default()
                })
            })
            .collect();
        panels.push(Panel {
            x: Axis::labelled("t (s)"),
            y: Axis::labelled(format!("base θ{name} (rad)")),
            lines,
            ..Panel::default()
        });
    }
    for name in ["x", "y", "z"] {
        let lines = runs
            .iter()
            .filter_map(|(r, run, _)| {
                Some(Line {
                    label: run.label.clone(),
                    x: run.series.time()?.into(),
                    y: run.series.column(&format!("base_{name}"))?.into(),
                    colour: *r,
                    ..Line::default()
                })
            })
            .collect();
        panels.push(Panel {
            x: Axis::labelled("t (s)"),
            y: Axis::labelled(format!("base {name} (m)")),
            lines,
            ..Panel::default()
        });
    }
    let figure = Figure {
        title: format!(
            "{} — Base attitude (rotation vector, world frame) and position",
            outcome.name
        ),
        panels,
        ..Figure::default()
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
        render(&path_figure(outcome, k), &path, format)?;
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

/// End effector `k`'s path in two projections side by side, to scale, each controller's from a
/// dot where it starts; the legend under the first (a path may pass through any corner).
fn path_figure(outcome: &ScenarioOutcome, k: usize) -> Figure<'_> {
    let views = [
        ("x", "y", "seen from above"),
        ("x", "z", "seen from the side"),
    ];
    let panels = views
        .into_iter()
        .enumerate()
        .map(|(p, (a, b, view))| Panel {
            title: format!("{view} ({a}–{b})"),
            x: Axis {
                ticks: Some(6),
                ..Axis::labelled(format!("ee{k} {a} (m)"))
            },
            y: Axis {
                ticks: Some(6),
                ..Axis::labelled(format!("ee{k} {b} (m)"))
            },
            lines: projection(outcome, k, a, b)
                .into_iter()
                .map(|(r, label, x, y)| Line {
                    label: if p == 0 {
                        label.to_string()
                    } else {
                        String::new()
                    },
                    x: x.into(),
                    y: y.into(),
                    colour: r,
                    markers: Markers::Start,
                    ..Line::default()
                })
                .collect(),
            equal_aspect: true,
            legend: LegendAt::Below,
            ..Panel::default()
        })
        .collect();
    Figure {
        title: format!(
            "{} — End effector ee{k}: path seen from above and from the side (m, world)",
            outcome.name
        ),
        panels,
        arrangement: Arrangement::Row,
        panel_height: 438,
        ..Figure::default()
    }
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
