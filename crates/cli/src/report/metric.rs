//! The metrics the paper tabulates, and the paper's way of turning them into improvements.

use spacearm_sim::metrics::{CoordinateMetrics, improvement};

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

    /// Our value of the metric.
    pub fn get(self, m: &CoordinateMetrics) -> Option<f64> {
        match self {
            Metric::ConvergenceTime => m.convergence_time,
            Metric::MeanError => m.mean_error,
            Metric::Rmse => m.rmse,
            Metric::Iae => m.iae,
            Metric::Itae => m.itae,
            Metric::Energy => Some(m.energy),
            Metric::Smoothness => Some(m.smoothness),
        }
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
}

/// Per-coordinate improvement of `a` over baseline `b`, `(B − A)/B · 100 %` (SPEC §5), on
/// magnitudes for the signed mean error (as the paper's Table 3 does).
pub fn per_coordinate(metric: Metric, a: Option<f64>, b: Option<f64>) -> Option<f64> {
    if metric == Metric::MeanError {
        improvement(a.map(f64::abs), b.map(f64::abs))
    } else {
        improvement(a, b)
    }
}

/// The overall improvement of `a` over `b` (one value per coordinate each), the paper's way.
pub fn overall(metric: Metric, how: Overall, a: &[Option<f64>], b: &[Option<f64>]) -> Option<f64> {
    match how {
        Overall::MeanOfCoordinates => {
            let mut sum = 0.0;
            for (x, y) in a.iter().zip(b) {
                sum += per_coordinate(metric, *x, *y)?;
            }
            (!a.is_empty()).then(|| sum / a.len() as f64)
        }
        Overall::OfTotals => {
            let total = |v: &[Option<f64>]| -> Option<f64> { v.iter().copied().sum() };
            per_coordinate(metric, total(a), total(b))
        }
    }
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
}
