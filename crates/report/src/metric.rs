//! The metrics the paper tabulates, as the report names and formats them. The metrics
//! themselves and both improvement rules are sim's ([`spacearm_sim::metrics::Metric`]); this
//! module only adds headings and number formats.

use spacearm_sim::metrics::CoordinateMetrics;
pub use spacearm_sim::metrics::Metric;

use crate::paper::Overall;

/// How the report names and prints a [`Metric`].
pub trait MetricText: Copy {
    /// Column heading with unit, e.g. `RMSE (rad)`.
    fn heading(self) -> String;
    /// Short name in prose, e.g. `convergence time`.
    fn short(self) -> &'static str;
    /// Our value of the metric.
    fn get(self, m: &CoordinateMetrics) -> Option<f64>;
    /// Formats a value of this metric.
    fn format(self, v: Option<f64>) -> String;
}

impl MetricText for Metric {
    fn heading(self) -> String {
        let title = self.title();
        let mut chars = title.chars();
        let first = chars.next().map(|c| c.to_uppercase().collect::<String>());
        format!(
            "{}{} ({})",
            first.unwrap_or_default(),
            chars.as_str(),
            self.unit()
        )
    }

    fn short(self) -> &'static str {
        self.title()
    }

    fn get(self, m: &CoordinateMetrics) -> Option<f64> {
        self.of(m)
    }

    fn format(self, v: Option<f64>) -> String {
        match v {
            None => "—".into(),
            Some(v) if self == Metric::ConvergenceTime => format!("{v:.3}"),
            Some(v) if self == Metric::Energy => format!("{v:.4}"),
            Some(v) => format!("{v:.4e}"),
        }
    }
}

/// Improvements of `a` over baseline `b` (one value per coordinate each) by sim's rules: per
/// coordinate, and overall by the paper's convention `how`.
pub fn improvements(
    metric: Metric, how: Overall, a: &[Option<f64>], b: &[Option<f64>],
) -> (Vec<Option<f64>>, Option<f64>) {
    (
        a.iter()
            .zip(b)
            .map(|(x, y)| metric.improvement(*x, *y))
            .collect(),
        metric.overall_improvement(how, a, b),
    )
}

/// The overall improvement of `a` over `b` (one value per coordinate each), the paper's way.
pub fn overall(metric: Metric, how: Overall, a: &[Option<f64>], b: &[Option<f64>]) -> Option<f64> {
    metric.overall_improvement(how, a, b)
}

/// A value a verdict may use: `None` for a missing value and for NaN. A NaN convergence time is
/// "did not converge" (docs/SPEC.md §5), never a number that sorts, compares or counts as within
/// a band; every verdict reads its inputs through this.
pub fn known(v: Option<f64>) -> Option<f64> {
    v.filter(|x| !x.is_nan())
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
    use crate::paper::TABLES;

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
        use crate::paper::{CITED_MEAN, CITED_TOTALS, table};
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
