//! The paper's central claim (Table 4, the abstract) beyond its one setting: over the
//! sensitivity grid and the robustness draws, where, if anywhere, NFTSMC-WNN converges faster
//! than NFTSMC. One figure (two panels on the shared [`Figure`] API) and one sentence. Pure.

use anyhow::Result;
use spacearm_sim::metrics::Metric;
use spacearm_sim::sweep::{SweepResult, metric_column};

use crate::compare::TIE_PERCENT;
use crate::metric::known;
use crate::paper::Overall;
use crate::plots::{Arrangement, Axis, Figure, GREY, LegendAt, Line, Markers, Panel, render_svg};
use crate::robustness::Study;
use crate::sensitivity::FactorResult;

/// The controller the paper promotes and its baseline.
pub const PAIR: (&str, &str) = ("NFTSMC-WNN", "NFTSMC");

/// One setting: where it is and NFTSMC-WNN's convergence-time improvement over NFTSMC there
/// (%, mean of the per-joint percentages, Table 4's way); `None` where a coordinate of either
/// did not converge.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// `eps = 2`, `draw 7`.
    pub place: String,
    /// The improvement (%).
    pub improvement: Option<f64>,
}

impl Point {
    /// Faster by at least the tie ([`TIE_PERCENT`]).
    pub fn faster(&self) -> bool {
        known(self.improvement).is_some_and(|v| v >= TIE_PERCENT)
    }
}

/// The sensitivity grid's levels, factor by factor.
pub fn sensitivity_points(results: &[FactorResult]) -> Vec<Point> {
    results
        .iter()
        .flat_map(|r| {
            r.factor
                .levels
                .iter()
                .zip(&r.convergence)
                .map(|((label, _), v)| Point {
                    place: format!("{} = {label}", r.factor.name),
                    improvement: *v,
                })
        })
        .collect()
}

/// The convergence times of `label` in run `row` of a sweep, per coordinate.
fn times(sweep: &SweepResult, row: usize, label: &str) -> Vec<Option<f64>> {
    (0..)
        .map_while(|i| {
            let c = sweep
                .metric_columns
                .iter()
                .position(|m| *m == metric_column(label, Metric::ConvergenceTime, i))?;
            Some(known(sweep.rows[row].metrics[c]))
        })
        .collect()
}

/// The robustness study's draws, run by run (a run where either controller failed has none).
pub fn robustness_points(study: &Study) -> Vec<Point> {
    let sweep = &study.sweep;
    (0..sweep.rows.len())
        .map(|r| {
            let failed = sweep.rows[r].failed_for(PAIR.0) || sweep.rows[r].failed_for(PAIR.1);
            let (a, b) = (times(sweep, r, PAIR.0), times(sweep, r, PAIR.1));
            Point {
                place: format!("draw {}", sweep.rows[r].run),
                improvement: if failed || a.is_empty() {
                    None
                } else {
                    Metric::ConvergenceTime.overall_improvement(Overall::MeanOfCoordinates, &a, &b)
                },
            }
        })
        .collect()
}

/// Where NFTSMC-WNN is faster, in words.
pub fn sentence(sensitivity: &[Point], robustness: &[Point]) -> String {
    let list = |p: &[Point]| -> String {
        let faster: Vec<String> = p
            .iter()
            .filter(|p| p.faster())
            .map(|p| format!("{} ({:+.2} %)", p.place, p.improvement.unwrap_or_default()))
            .collect();
        let compared = p.iter().filter(|p| known(p.improvement).is_some()).count();
        if faster.is_empty() {
            format!("in none of the {compared} where both converge")
        } else {
            format!(
                "in {} of the {compared} where both converge: {}",
                faster.len(),
                faster.join(", ")
            )
        }
    };
    format!(
        "The central claim beyond its setting: NFTSMC-WNN converges faster than NFTSMC (by at \
         least {TIE_PERCENT} %, mean of the per-joint percentages as in Table 4) over the \
         sensitivity grid's {} settings {}; over the robustness study's {} draws {}.",
        sensitivity.len(),
        list(sensitivity),
        robustness.len(),
        list(robustness)
    )
}

/// The figure: the improvement per sensitivity setting (left) and per robustness draw (right),
/// with the tie band's edges dashed.
pub fn chart(sensitivity: &[Point], robustness: &[Point]) -> Result<String> {
    let panel = |points: &[Point], axis: &str, categories: Vec<String>| {
        let y: Vec<f64> = points
            .iter()
            .map(|p| known(p.improvement).unwrap_or(f64::NAN))
            .collect();
        let (lo, hi) = y
            .iter()
            .filter(|v| v.is_finite())
            .fold((-1.0f64, 1.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let pad = (hi - lo) * 0.08;
        let x: Vec<f64> = (0..points.len()).map(|i| i as f64).collect();
        let (left, right) = (-0.5, points.len().max(1) as f64 - 0.5);
        let edge = |v: f64| Line {
            x: vec![left, right].into(),
            y: vec![v, v].into(),
            colour: GREY,
            dashed: true,
            ..Line::default()
        };
        Panel {
            x: Axis {
                categories,
                ..Axis::labelled(axis)
            },
            y: Axis {
                range: Some((lo - pad, hi + pad)),
                ticks: Some(6),
                ..Axis::labelled("WNN's convergence improvement (%)")
            },
            lines: vec![
                edge(TIE_PERCENT),
                edge(-TIE_PERCENT),
                Line {
                    label: format!("{} over {}", PAIR.0, PAIR.1),
                    x: x.into(),
                    y: y.into(),
                    colour: 0,
                    markers: Markers::Every,
                    ..Line::default()
                },
            ],
            legend: LegendAt::Below,
            ..Panel::default()
        }
    };
    let figure = Figure {
        title: "Where does NFTSMC-WNN converge faster than NFTSMC?".into(),
        panels: vec![
            panel(
                sensitivity,
                "sensitivity setting",
                sensitivity.iter().map(|p| p.place.clone()).collect(),
            ),
            panel(robustness, "robustness draw", Vec::new()),
        ],
        arrangement: Arrangement::Row,
        width: 900,
        panel_height: 260,
        ..Figure::default()
    };
    render_svg(&figure)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(place: &str, improvement: Option<f64>) -> Point {
        Point {
            place: place.into(),
            improvement,
        }
    }

    /// Faster means at least the tie (0.5 % counts, 0.49 does not); NaN and `None` never are,
    /// and the sentence counts only the settings where both converge.
    #[test]
    fn faster_is_at_least_the_tie_and_nan_did_not_converge() {
        assert!(p("a", Some(0.5)).faster());
        assert!(!p("a", Some(0.49)).faster());
        assert!(!p("a", Some(f64::NAN)).faster());
        assert!(!p("a", None).faster());
        let s = [
            p("eps = 2", Some(3.0)),
            p("eps = 0.1", Some(-1.0)),
            p("eps = 0.5", Some(f64::NAN)),
        ];
        let r = [p("draw 0", None), p("draw 1", Some(0.2))];
        assert_eq!(
            sentence(&s, &r),
            "The central claim beyond its setting: NFTSMC-WNN converges faster than NFTSMC (by \
             at least 0.5 %, mean of the per-joint percentages as in Table 4) over the \
             sensitivity grid's 3 settings in 1 of the 2 where both converge: eps = 2 (+3.00 %); \
             over the robustness study's 2 draws in none of the 1 where both converge."
        );
        let svg = chart(&s, &r).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("eps = 2"),
            "{svg:.200}"
        );
    }
}
