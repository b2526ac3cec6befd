//! The figures of a run with an end-effector task (docs/SPEC.md §7.9), beside the spatial ones:
//! the frame's path in three projections with the target and the reference, the task error on a
//! log scale against the tolerance, and the smallest singular value of `J*`'s task rows. Every
//! series drawn is a recorded task column or computed from them by [`TaskSeries::of`].

use std::path::{Path, PathBuf};

use anyhow::Result;
use spacearm_model::spatial::{Mat3, Pose, Vec3};
use spacearm_sim::record::TimeSeries;
use spacearm_sim::run::ScenarioOutcome;
use spacearm_sim::scenario::Scenario;
use spacearm_sim::task::{TaskCoordinates, TaskSpec};
use spacearm_sim::task_layer::{TASK_ORIENTATION_TOLERANCE, TASK_POSITION_TOLERANCE};

use crate::plots::{
    Arrangement, Axis, Figure, GREY, ImageFormat, LegendAt, Line, Markers, Panel, render,
};

/// The file stems of the task figures, in the order [`task_figures`] returns them.
pub const TASK_FIGURES: [&str; 3] = ["task_path", "task_error", "task_sigma"];

/// The plotted series of one run, from its recorded task columns.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSeries<'a> {
    /// Time (s).
    pub t: &'a [f64],
    /// The frame's true position (m, world): `task_x`, `task_y`, `task_z`.
    pub position: [&'a [f64]; 3],
    /// The desired position of the layer's reference (m, world): `task_d_x`, `task_d_y`,
    /// `task_d_z`.
    pub reference: [&'a [f64]; 3],
    /// `|e_p|` (m), the norm of `task_ex`, `task_ey`, `task_ez` at each sample.
    pub position_error: Vec<f64>,
    /// `|e_o|` (rad), the norm of `task_erx`, `task_ery`, `task_erz` at each sample.
    pub orientation_error: Vec<f64>,
    /// `task_sigma_min`, the smallest singular value of the true `J*`'s task rows.
    pub sigma_min: &'a [f64],
}

/// The row-wise Euclidean norm of three equally long columns.
fn norms([x, y, z]: [&[f64]; 3]) -> Vec<f64> {
    x.iter()
        .zip(y)
        .zip(z)
        .map(|((a, b), c)| (a * a + b * b + c * c).sqrt())
        .collect()
}

impl<'a> TaskSeries<'a> {
    /// The series of `series`; `None` when it did not record the task columns.
    pub fn of(series: &'a TimeSeries) -> Option<Self> {
        let three = |names: [&str; 3]| -> Option<[&'a [f64]; 3]> {
            let [a, b, c] = names.map(|n| series.column(n));
            Some([a?, b?, c?])
        };
        Some(Self {
            t: series.time()?,
            position: three(["task_x", "task_y", "task_z"])?,
            reference: three(["task_d_x", "task_d_y", "task_d_z"])?,
            position_error: norms(three(["task_ex", "task_ey", "task_ez"])?),
            orientation_error: norms(three(["task_erx", "task_ery", "task_erz"])?),
            sigma_min: series.column("task_sigma_min")?,
        })
    }
}

/// The scenario's `[task]` table, read back from the outcome's scenario file; `None` when it has
/// none or the file does not parse (the figures then go without the target and the threshold).
fn task_spec(outcome: &ScenarioOutcome) -> Option<TaskSpec> {
    Scenario::from_toml_str(&outcome.scenario_toml).ok()?.task
}

/// Where the task wants the frame, as the path figure draws it (m, world).
#[derive(Clone, Debug, PartialEq)]
pub enum TargetMarks {
    /// A fixed target: one point.
    Fixed([f64; 3]),
    /// A moving target: its position at each recorded time (docs/SPEC.md §7.9, "A moving
    /// target").
    Moving(Vec<[f64; 3]>),
    /// Timed waypoints, in order, with the start position first: the reference runs along the
    /// straight segments between them (§7.9, "Timed waypoints").
    Waypoints(Vec<[f64; 3]>),
}

/// What [`path_figure`] draws of the task's target at the recorded times `t`, the frame starting
/// at `start`; `None` for keys that do not check.
pub fn target_marks(spec: &TaskSpec, t: &[f64], start: [f64; 3]) -> Option<TargetMarks> {
    if let Some(waypoints) = &spec.waypoints {
        let mut points = vec![start];
        points.extend(waypoints.iter().map(|w| w.position));
        return Some(TargetMarks::Waypoints(points));
    }
    Some(match target_positions(spec, t)? {
        path if path.len() > 1 => TargetMarks::Moving(path),
        point => TargetMarks::Fixed(point[0]),
    })
}

/// The target's position (m, world) at the times `t`: one point for a fixed target, its path for
/// a moving one (docs/SPEC.md §7.9, "A moving target"); `None` for keys that do not check, or
/// waypoints instead of a target.
pub fn target_positions(spec: &TaskSpec, t: &[f64]) -> Option<Vec<[f64; 3]>> {
    let target = spec.target.as_ref()?;
    let start = Vec3::from(target.position);
    let motion = target.motion(start).ok()?;
    let still = motion.velocity == Vec3::zeros() && motion.angular_velocity == Vec3::zeros();
    if still || t.is_empty() {
        return Some(vec![target.position]);
    }
    // The position does not depend on the attitude (§7.9).
    let initial = Pose::new(Mat3::identity(), start);
    Some(
        t.iter()
            .map(|&t| motion.at(&initial, t).0.translation.into())
            .collect(),
    )
}

/// The runs of `outcome` that recorded the task columns, with their palette index.
fn task_runs(outcome: &ScenarioOutcome) -> Vec<(usize, &str, TaskSeries<'_>)> {
    outcome
        .runs
        .iter()
        .enumerate()
        .filter_map(|(r, run)| Some((r, run.label.as_str(), TaskSeries::of(&run.series)?)))
        .collect()
}

/// The task figures of `outcome` as `(stem, figure)` ([`TASK_FIGURES`]); none when no run
/// recorded the task columns.
pub fn task_figures(outcome: &ScenarioOutcome) -> Vec<(&'static str, Figure<'_>)> {
    let runs = task_runs(outcome);
    if runs.is_empty() {
        return Vec::new();
    }
    let spec = task_spec(outcome);
    let [path, error, sigma] = TASK_FIGURES;
    vec![
        (path, path_figure(outcome, &runs, spec.as_ref())),
        (error, error_figure(outcome, &runs, spec.as_ref())),
        (sigma, sigma_figure(outcome, &runs, spec.as_ref())),
    ]
}

/// Draws [`task_figures`] into `dir`; returns the files written (none without a task).
pub fn write_task_figures(
    outcome: &ScenarioOutcome, dir: &Path, format: ImageFormat,
) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for (stem, figure) in task_figures(outcome) {
        let path = dir.join(format!("{stem}.{}", format.extension()));
        render(&figure, &path, format)?;
        written.push(path);
    }
    Ok(written)
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The frame's path in the x–y, x–z and y–z projections, to scale: each controller's from a dot
/// where it starts, the first run's reference dashed, the target in grey (a dot, or its path).
fn path_figure<'a>(
    outcome: &'a ScenarioOutcome, runs: &[(usize, &str, TaskSeries<'a>)], spec: Option<&TaskSpec>,
) -> Figure<'a> {
    let (_, _, first) = &runs[0];
    let start = [0, 1, 2].map(|i| first.position[i].first().copied().unwrap_or(f64::NAN));
    let target = spec.and_then(|s| target_marks(s, first.t, start));
    let frame = spec.map_or("the task frame", |s| s.frame.as_str());
    let panels = [(0, 1), (0, 2), (1, 2)]
        .into_iter()
        .enumerate()
        .map(|(p, (a, b))| {
            let named = |text: &str| {
                if p == 0 {
                    text.to_string()
                } else {
                    String::new()
                }
            };
            let mut lines: Vec<Line> = runs
                .iter()
                .map(|(r, label, s)| Line {
                    label: named(label),
                    x: s.position[a].into(),
                    y: s.position[b].into(),
                    colour: *r,
                    markers: Markers::Start,
                    ..Line::default()
                })
                .collect();
            lines.push(Line {
                label: named("reference task_d"),
                x: first.reference[a].into(),
                y: first.reference[b].into(),
                colour: GREY,
                dashed: true,
                ..Line::default()
            });
            if let Some(target) = &target {
                let (label, points, markers) = match target {
                    TargetMarks::Fixed(p) => {
                        ("target (grey dot)", std::slice::from_ref(p), Markers::Every)
                    }
                    TargetMarks::Moving(path) => (
                        "target (moving, from its dot at t = 0)",
                        path.as_slice(),
                        Markers::Start,
                    ),
                    TargetMarks::Waypoints(points) => (
                        "waypoints (grey dots, from the start)",
                        points.as_slice(),
                        Markers::Every,
                    ),
                };
                lines.push(Line {
                    label: named(label),
                    x: points.iter().map(|p| p[a]).collect::<Vec<_>>().into(),
                    y: points.iter().map(|p| p[b]).collect::<Vec<_>>().into(),
                    colour: GREY,
                    markers,
                    ..Line::default()
                });
            }
            Panel {
                title: format!("{}–{}", AXES[a], AXES[b]),
                x: Axis {
                    ticks: Some(5),
                    ..Axis::labelled(format!("{} (m)", AXES[a]))
                },
                y: Axis {
                    ticks: Some(5),
                    ..Axis::labelled(format!("{} (m)", AXES[b]))
                },
                lines,
                equal_aspect: true,
                legend: LegendAt::Below,
                ..Panel::default()
            }
        })
        .collect();
    let target_text = match &target {
        None => "",
        Some(TargetMarks::Fixed(_)) => " The grey dot is the fixed target.",
        Some(TargetMarks::Moving(_)) => {
            " The grey line is the moving target's path over the run, from a dot at its \
             position at t = 0."
        }
        Some(TargetMarks::Waypoints(_)) => {
            " The grey dots are the start and the waypoints in order, joined by the straight \
             segments the reference's position runs along, resting at each."
        }
    };
    Figure {
        title: format!(
            "{} — End-effector task: path of {frame} (m, world, to scale)",
            outcome.name
        ),
        caption: format!(
            "Each controller's true frame position (task_x, task_y, task_z), from a dot where \
             it starts. Dashed: the desired position task_d of the resolved-rate layer's \
             reference (docs/SPEC.md §7.9) in the first run ({}), the approach on its own \
             clock, which is the target from the end of the approach on.{target_text}",
            runs[0].1
        ),
        panels,
        arrangement: Arrangement::Row,
        width: 1260,
        panel_height: 438,
        ..Figure::default()
    }
}

/// A horizontal guide at `y` across the time span of `t`.
fn guide<'a>(label: String, t: &[f64], y: f64) -> Line<'a> {
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    Line {
        label,
        x: vec![t0, t1].into(),
        y: vec![y, y].into(),
        colour: GREY,
        dashed: true,
        ..Line::default()
    }
}

/// `|e_p|` and, for a full-pose task, `|e_o|` against time on log scales, one line per
/// controller, with the task's tolerance.
fn error_figure<'a>(
    outcome: &'a ScenarioOutcome, runs: &[(usize, &str, TaskSeries<'a>)], spec: Option<&TaskSpec>,
) -> Figure<'a> {
    let pose = spec.is_none_or(|s| s.coordinates == TaskCoordinates::Pose);
    let t = runs[0].2.t;
    let mut kinds = vec![(
        "|e_p| (m)",
        TASK_POSITION_TOLERANCE,
        format!("tolerance {} mm", TASK_POSITION_TOLERANCE * 1e3),
    )];
    if pose {
        kinds.push((
            "|e_o| (rad)",
            TASK_ORIENTATION_TOLERANCE,
            format!("tolerance {} mrad", TASK_ORIENTATION_TOLERANCE * 1e3),
        ));
    }
    let panels = kinds
        .into_iter()
        .enumerate()
        .map(|(k, (axis, tolerance, name))| {
            let mut lines: Vec<Line> = runs
                .iter()
                .map(|(r, label, s)| Line {
                    label: label.to_string(),
                    x: s.t.into(),
                    y: if k == 0 {
                        s.position_error.as_slice()
                    } else {
                        s.orientation_error.as_slice()
                    }
                    .to_vec()
                    .into(),
                    colour: *r,
                    ..Line::default()
                })
                .collect();
            lines.push(guide(name, t, tolerance));
            Panel {
                x: Axis::labelled("t (s)"),
                y: Axis {
                    log: true,
                    ..Axis::labelled(axis)
                },
                lines,
                ..Panel::default()
            }
        })
        .collect();
    Figure {
        title: format!(
            "{} — Task error (log scale): {}",
            outcome.name,
            if pose {
                "position and orientation"
            } else {
                "position (a position-only task)"
            }
        ),
        panels,
        ..Figure::default()
    }
}

/// `task_sigma_min` against time, one line per controller, with the layer's damping threshold;
/// on a log scale when the values drawn span a decade or more.
fn sigma_figure<'a>(
    outcome: &'a ScenarioOutcome, runs: &[(usize, &str, TaskSeries<'a>)], spec: Option<&TaskSpec>,
) -> Figure<'a> {
    let mut lines: Vec<Line> = runs
        .iter()
        .map(|(r, label, s)| Line {
            label: label.to_string(),
            x: s.t.into(),
            y: s.sigma_min.into(),
            colour: *r,
            ..Line::default()
        })
        .collect();
    if let Some(spec) = spec {
        let threshold = spec.damping.threshold;
        lines.push(guide(
            format!("damping threshold {threshold}"),
            runs[0].2.t,
            threshold,
        ));
    }
    let log = spans_decades(lines.iter().flat_map(|l| l.y.iter().copied()));
    Figure {
        title: format!(
            "{} — Smallest singular value of the task rows of J* (true state)",
            outcome.name
        ),
        caption: "task_sigma_min: the smallest singular value of the task rows of the plant's \
                  generalized Jacobian at the true joints (docs/SPEC.md §7.9). The layer damps \
                  its least squares where that of its own J* (the nominal model's, at its \
                  reference joints) falls below the threshold (dashed)."
            .into(),
        panels: vec![Panel {
            x: Axis::labelled("t (s)"),
            y: Axis {
                log,
                ..Axis::labelled("σ_min")
            },
            lines,
            ..Panel::default()
        }],
        ..Figure::default()
    }
}

/// Whether the positive finite `values` span a factor of ten or more.
fn spans_decades(values: impl IntoIterator<Item = f64>) -> bool {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    hi >= 10.0 * lo
}

#[cfg(test)]
mod tests;
