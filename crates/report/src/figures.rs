//! The standard figures of a scenario outcome: tracking, errors (linear and log), torques,
//! sliding variables and adaptive parameters, one panel per coordinate, one colour per controller.
//! [`write_figures`] writes them as files (`spacearm run`); [`figure_svg`] returns one as SVG
//! text in memory (the report).

use std::path::{Path, PathBuf};

use anyhow::Result;
use spacearm_sim::record::Signal;
use spacearm_sim::run::{RunOutcome, ScenarioOutcome};

use crate::plots::{Axis, Figure, GREY, ImageFormat, Line, Panel, render, render_svg};
use crate::spatial_figures::write_spatial_figures;
use crate::task_figures::write_task_figures;

/// One figure to draw: file stem, title, the recorded signal and its unit, and its options.
struct Spec {
    stem: &'static str,
    title: &'static str,
    signal: Signal,
    unit: &'static str,
    log_abs: bool,
    with_reference: bool,
}

const SPECS: [Spec; 9] = [
    Spec {
        stem: "tracking",
        title: "Tracking: q and the reference q_d",
        signal: Signal::Q,
        unit: "rad",
        log_abs: false,
        with_reference: true,
    },
    Spec {
        stem: "error",
        title: "Tracking error e = q - q_d",
        signal: Signal::Error,
        unit: "rad",
        log_abs: false,
        with_reference: false,
    },
    Spec {
        stem: "error_log",
        title: "Tracking error |e| (log scale)",
        signal: Signal::Error,
        unit: "rad",
        log_abs: true,
        with_reference: false,
    },
    Spec {
        stem: "torque",
        title: "Control torque tau",
        signal: Signal::Torque,
        unit: "N·m",
        log_abs: false,
        with_reference: false,
    },
    Spec {
        stem: "sliding",
        title: "Sliding variable s",
        signal: Signal::Sliding,
        unit: "",
        log_abs: false,
        with_reference: false,
    },
    Spec {
        stem: "rho_hat",
        title: "Estimated uncertainty bound rho_hat",
        signal: Signal::RhoHat,
        unit: "rad/s²",
        log_abs: false,
        with_reference: false,
    },
    Spec {
        stem: "n_hat",
        title: "Adaptive gain N_hat",
        signal: Signal::NHat,
        unit: "1/s²",
        log_abs: false,
        with_reference: false,
    },
    Spec {
        stem: "observer",
        title: "Observer estimate Gamma_hat",
        signal: Signal::GammaHat,
        unit: "rad/s²",
        log_abs: false,
        with_reference: false,
    },
    Spec {
        stem: "weights",
        title: "Network weight norm |psi_hat|",
        signal: Signal::WeightNorm,
        unit: "",
        log_abs: false,
        with_reference: false,
    },
];

fn label(prefix: &str, i: usize, unit: &str) -> String {
    if unit.is_empty() {
        format!("{prefix}{i}")
    } else {
        format!("{prefix}{i} ({unit})")
    }
}

/// Builds the figure of `spec` from `outcome` and hands it to `draw`; `None` when the outcome
/// has no data for it.
fn with_figure<R>(
    outcome: &ScenarioOutcome, spec: &Spec, draw: impl FnOnce(&Figure) -> R,
) -> Option<R> {
    let mut panels = Vec::new();
    for i in 0..outcome.n {
        let mut lines = Vec::new();
        for (r, run) in outcome.runs.iter().enumerate() {
            let (Some(t), Some(y)) = (run.series.time(), run.series.signal(spec.signal, i)) else {
                continue;
            };
            lines.push(Line {
                label: run.label.clone(),
                x: t.into(),
                y: if spec.log_abs {
                    y.iter().map(|v| v.abs()).collect::<Vec<_>>().into()
                } else {
                    y.into()
                },
                colour: r,
                ..Line::default()
            });
        }
        if lines.is_empty() {
            continue;
        }
        if spec.with_reference {
            if let Some(run) = outcome
                .runs
                .iter()
                .find(|r| r.series.signal(Signal::QDesired, i).is_some())
            {
                lines.push(Line {
                    label: "reference".into(),
                    x: run.series.time().unwrap_or_default().into(),
                    y: run
                        .series
                        .signal(Signal::QDesired, i)
                        .unwrap_or_default()
                        .into(),
                    colour: GREY,
                    dashed: true,
                    ..Line::default()
                });
            }
        }
        panels.push(Panel {
            x: Axis::labelled("t (s)"),
            y: Axis {
                log: spec.log_abs,
                ..Axis::labelled(label(spec.signal.prefix(), i, spec.unit))
            },
            lines,
            ..Panel::default()
        });
    }
    if panels.is_empty() {
        return None;
    }
    let figure = Figure {
        title: format!("{} — {}", outcome.name, spec.title),
        panels,
        ..Figure::default()
    };
    Some(draw(&figure))
}

/// Draws every standard figure that has data into `dir`, a spatial robot's base and
/// end-effector figures ([`write_spatial_figures`]) and an end-effector task's
/// ([`write_task_figures`]); returns the files written.
pub fn write_figures(
    outcome: &ScenarioOutcome, dir: &Path, format: ImageFormat,
) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for spec in &SPECS {
        let path = dir.join(format!("{}.{}", spec.stem, format.extension()));
        if let Some(result) = with_figure(outcome, spec, |figure| render(figure, &path, format)) {
            result?;
            written.push(path);
        }
    }
    written.extend(write_spatial_figures(outcome, dir, format)?);
    written.extend(write_task_figures(outcome, dir, format)?);
    Ok(written)
}

/// The standard figure `stem` (e.g. `"error_log"`) of `outcome` as SVG text, the bytes
/// [`write_figures`] writes to `<stem>.svg`; `None` for an unknown stem or one without data.
pub fn figure_svg(outcome: &ScenarioOutcome, stem: &str) -> Result<Option<String>> {
    let Some(spec) = SPECS.iter().find(|s| s.stem == stem) else {
        return Ok(None);
    };
    with_figure(outcome, spec, render_svg).transpose()
}

/// A one-line status of a run for the terminal.
pub fn run_status(run: &RunOutcome) -> String {
    match &run.stop {
        None => "completed".to_string(),
        Some(e) => format!("STOPPED: {e}"),
    }
}
