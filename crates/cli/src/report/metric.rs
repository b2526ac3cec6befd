//! The metrics the paper tabulates, and a thin adapter onto sim's improvement rules
//! ([`spacearm_sim::metrics`]) for per-coordinate values that may be missing.

use spacearm_sim::metrics::{CoordinateMetrics, MetricImprovements, MetricSettings, Metrics};

use super::paper::Overall;

/// A metric of SPEC §5 that one of the paper's tables reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Convergence time `t_c` (s).
    ConvergenceTime,
    /// Signed mean error over the window (rad); improvements compare magnitudes.
    MeanError,
    /// RMSE over the window (rad).
    Rmse,
    /// IAE over the window (rad·s).
    Iae,
    /// ITAE over the window (rad·s²).
    Itae,
    /// Energy `∫ |tau qdot| dt` (J).
    Energy,
    /// Smoothness `∫ (dtau/dt)² dt` (N²·m²/s).
    Smoothness,
}

impl Metric {
    /// Column heading with unit.
    pub fn heading(self) -> &'static str {
        match self {
            Metric::ConvergenceTime => "Convergence time (s)",
            Metric::MeanError => "Mean error (rad)",
            Metric::Rmse => "RMSE (rad)",
            Metric::Iae => "IAE (rad·s)",
            Metric::Itae => "ITAE (rad·s²)",
            Metric::Energy => "Energy (J)",
            Metric::Smoothness => "Smoothness (N²m²/s)",
        }
    }

    /// Short name.
    pub fn short(self) -> &'static str {
        match self {
            Metric::ConvergenceTime => "convergence time",
            Metric::MeanError => "mean error",
            Metric::Rmse => "RMSE",
            Metric::Iae => "IAE",
            Metric::Itae => "ITAE",
            Metric::Energy => "energy",
            Metric::Smoothness => "smoothness",
        }
    }

    /// Where this metric lives: its reader and writer in a coordinate's metrics (a missing value
    /// of an always-present metric is NaN, which sim's rules treat as missing) and its entry in
    /// a set of improvements.
    #[allow(clippy::type_complexity)] // three plain field accessors
    fn fields(
        self,
    ) -> (
        fn(&CoordinateMetrics) -> Option<f64>,
        fn(&mut CoordinateMetrics, Option<f64>),
        fn(&MetricImprovements) -> Option<f64>,
    ) {
        match self {
            Metric::ConvergenceTime => (
                |m| m.convergence_time,
                |m, v| m.convergence_time = v,
                |i| i.convergence_time,
            ),
            Metric::MeanError => (|m| m.mean_error, |m, v| m.mean_error = v, |i| i.mean_error),
            Metric::Rmse => (|m| m.rmse, |m, v| m.rmse = v, |i| i.rmse),
            Metric::Iae => (|m| m.iae, |m, v| m.iae = v, |i| i.iae),
            Metric::Itae => (|m| m.itae, |m, v| m.itae = v, |i| i.itae),
            Metric::Energy => (
                |m| Some(m.energy),
                |m, v| m.energy = v.unwrap_or(f64::NAN),
                |i| i.energy,
            ),
            Metric::Smoothness => (
                |m| Some(m.smoothness),
                |m, v| m.smoothness = v.unwrap_or(f64::NAN),
                |i| i.smoothness,
            ),
        }
    }

    /// Our value of the metric.
    pub fn get(self, m: &CoordinateMetrics) -> Option<f64> {
        (self.fields().0)(m)
    }

    /// Formats a value of this metric.
    pub fn format(self, v: Option<f64>) -> String {
        match v {
            None => "—".into(),
            Some(v) if self == Metric::ConvergenceTime => format!("{v:.3}"),
            Some(v) if self == Metric::Energy => format!("{v:.4}"),
            Some(v) => format!("{v:.4e}"),
        }
    }

    /// This metric's entry of a set of improvements.
    fn of(self, i: &MetricImprovements) -> Option<f64> {
        (self.fields().2)(i)
    }

    /// Metrics with only this metric set, one coordinate per value.
    fn only(self, values: &[Option<f64>]) -> Metrics {
        let coordinates = values
            .iter()
            .enumerate()
            .map(|(coordinate, &v)| {
                let mut c = CoordinateMetrics {
                    coordinate,
                    convergence_time: None,
                    mean_error: None,
                    rmse: None,
                    iae: None,
                    itae: None,
                    energy: f64::NAN,
                    smoothness: f64::NAN,
                    peak_torque: f64::NAN,
                    torque_variation: f64::NAN,
                };
                (self.fields().1)(&mut c, v);
                c
            })
            .collect();
        Metrics {
            settings: MetricSettings::for_duration(0.0),
            end_time: 0.0,
            coordinates,
        }
    }
}

/// Improvements of `a` over baseline `b` (one value per coordinate each) by sim's rules
/// ([`Metrics::improvement_over`]): per coordinate, and overall the paper's way.
pub fn improvements(
    metric: Metric,
    how: Overall,
    a: &[Option<f64>],
    b: &[Option<f64>],
) -> (Vec<Option<f64>>, Option<f64>) {
    let i = metric.only(a).improvement_over(&metric.only(b));
    let overall = match how {
        Overall::MeanOfCoordinates => &i.overall,
        Overall::OfTotals => &i.of_totals,
    };
    (
        i.coordinates.iter().map(|c| metric.of(c)).collect(),
        metric.of(overall),
    )
}

/// The overall improvement of `a` over `b` (one value per coordinate each), the paper's way.
pub fn overall(metric: Metric, how: Overall, a: &[Option<f64>], b: &[Option<f64>]) -> Option<f64> {
    improvements(metric, how, a, b).1
}

/// Formats a percentage.
pub fn percent(v: Option<f64>) -> String {
    // Print a rounded −0.00 as 0.00.
    v.map_or("—".into(), |v| {
        format!("{:.2} %", if v.abs() < 0.005 { 0.0 } else { v })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::paper::TABLES;

    /// The paper's own overall percentages follow from its own tables with the stated conventions.
    #[test]
    fn conventions_reproduce_the_papers_numbers() {
        for table in &TABLES {
            for p in table.printed {
                let m = table.metrics.iter().position(|&m| m == p.metric).unwrap();
                let a: Vec<Option<f64>> = table.values[m][0].iter().map(|&v| Some(v)).collect();
                let b: Vec<Option<f64>> = table.values[m][p.baseline]
                    .iter()
                    .map(|&v| Some(v))
                    .collect();
                let (printed, how) = p.overall.unwrap();
                let ours = overall(p.metric, how, &a, &b).unwrap();
                // Known exceptions, where the paper disagrees with itself: Table 3's q0
                // convergence entry (−4.65 % printed, −3.49 % from 2.58 vs 2.67 s), Table 7's
                // ITAE against NFTSMC (93.06 % printed, 30.60 % from its values) and Table 7's
                // columns against NFTSMC-RBF (uncertain and impossible signs).
                let known = (table.number == 3 && p.metric == Metric::ConvergenceTime)
                    || (table.number == 7 && p.metric == Metric::Itae)
                    || (table.number == 7 && p.baseline == 2);
                if !known {
                    assert!(
                        (ours - printed).abs() < 0.02,
                        "Table {} {:?}: {ours} vs {printed}",
                        table.number,
                        p.metric
                    );
                }
            }
        }
    }

    /// The overall figures the report's prose cites are printed with the convention it names
    /// and follow from the paper's own values.
    #[test]
    fn cited_figures_follow_from_the_papers_values() {
        use crate::report::paper::{CITED_MEAN, CITED_TOTALS, table};
        for (list, how) in [
            (&CITED_MEAN[..], Overall::MeanOfCoordinates),
            (&CITED_TOTALS[..], Overall::OfTotals),
        ] {
            for c in list {
                let (printed, convention) = c.printed().expect("a printed figure");
                assert_eq!(convention, how, "Table {} {:?}", c.table, c.metric);
                let t = table(c.table).unwrap();
                let some = |v: [f64; 3]| v.map(Some).to_vec();
                let a = some(t.values_of(c.metric, 0).unwrap());
                let b = some(t.values_of(c.metric, c.baseline).unwrap());
                let ours = overall(c.metric, how, &a, &b).unwrap();
                assert!(
                    (ours - printed).abs() < 0.02,
                    "Table {}: {ours} vs {printed}",
                    c.table
                );
            }
        }
    }
}
