//! A tune's two figures on the shared [`Figure`] API: `figures/convergence.svg` (each
//! evaluation's objective and the best so far against the evaluation number) and
//! `figures/gains.svg` (each tuned key's value in its unit-cube coordinate, 0 at its low bound
//! and 1 at its high bound, against the evaluation number).

use std::borrow::Cow;
use std::path::Path;

use spacearm_sim::tune::{Dimension, TuneResult};

use crate::plots::{Axis, Figure, LegendAt, Line, Markers, Panel, render_svg};

type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// The convergence figure: the `ok` evaluations' objectives (dots) and the best so far (line).
pub fn convergence_figure(result: &TuneResult) -> Figure<'static> {
    let ok: Vec<_> = result
        .evaluations
        .iter()
        .filter(|e| e.status == "ok")
        .collect();
    let (best_x, best_y): (Vec<f64>, Vec<f64>) = result
        .best_so_far()
        .iter()
        .enumerate()
        .filter_map(|(i, b)| b.map(|b| (i as f64, b)))
        .unzip();
    let positive = ok.iter().all(|e| e.objective > 0.0);
    let failed = result.evaluations.len() - ok.len();
    Figure {
        title: format!("Tuning {}: convergence", result.label),
        caption: format!(
            "{} of the objective over {} draw(s), {} evaluations ({}); {failed} failed \
             evaluation(s) are left out.",
            result.statistic,
            result.draws,
            result.evaluations.len(),
            result.optimiser
        ),
        panels: vec![Panel {
            x: Axis::labelled("evaluation"),
            y: Axis {
                label: "objective".into(),
                log: positive,
                ..Axis::default()
            },
            lines: vec![
                Line {
                    label: "evaluation".into(),
                    x: Cow::Owned(ok.iter().map(|e| e.index as f64).collect()),
                    y: Cow::Owned(ok.iter().map(|e| e.objective).collect()),
                    colour: 1,
                    dashed: true,
                    markers: Markers::Every,
                },
                Line {
                    label: "best so far".into(),
                    x: Cow::Owned(best_x),
                    y: Cow::Owned(best_y),
                    colour: 0,
                    ..Line::default()
                },
            ],
            legend: LegendAt::UpperRight,
            ..Panel::default()
        }],
        panel_height: 320,
        ..Figure::default()
    }
}

/// The gains figure: each key's trajectory in its unit-cube coordinate.
pub fn gains_figure(result: &TuneResult, dims: &[Dimension]) -> Figure<'static> {
    let x: Vec<f64> = result.evaluations.iter().map(|e| e.index as f64).collect();
    let lines = dims
        .iter()
        .enumerate()
        .map(|(k, d)| Line {
            label: d.key.clone(),
            x: Cow::Owned(x.clone()),
            y: Cow::Owned(
                result
                    .evaluations
                    .iter()
                    .map(|e| d.unit(e.values[k]))
                    .collect(),
            ),
            colour: k,
            markers: Markers::Every,
            ..Line::default()
        })
        .collect();
    Figure {
        title: format!("Tuning {}: the gains", result.label),
        caption: "Each tuned key in its scaled unit: 0 at its low bound, 1 at its high bound \
                  (linear, or linear in log10 for a log scale)."
            .into(),
        panels: vec![Panel {
            x: Axis::labelled("evaluation"),
            y: Axis {
                label: "scaled value".into(),
                range: Some((0.0, 1.0)),
                ..Axis::default()
            },
            lines,
            legend: LegendAt::Below,
            ..Panel::default()
        }],
        panel_height: 360,
        ..Figure::default()
    }
}

/// Writes `figures/convergence.svg` and `figures/gains.svg` into `dir`.
pub fn write_tune_figures(
    result: &TuneResult, dims: &[Dimension], dir: &Path,
) -> Result<(), BoxError> {
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures)?;
    std::fs::write(
        figures.join("convergence.svg"),
        render_svg(&convergence_figure(result)).map_err(|e| format!("{e:#}"))?,
    )?;
    std::fs::write(
        figures.join("gains.svg"),
        render_svg(&gains_figure(result, dims)).map_err(|e| format!("{e:#}"))?,
    )?;
    Ok(())
}
