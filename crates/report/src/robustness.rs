//! The robustness study of the report: `examples/sweep-robust.toml` (the Monte Carlo around the
//! `case3-robust` preset: nominal parameter errors, sensor noise, delay and an actuator fault;
//! docs/SPEC.md §4.1) with fewer runs, through the sweep machinery, and what it shows: per
//! controller, how far its steady-state error grows from the ideal loop's (Cases 3 and 4), how
//! wide the spread over the runs is, and in how many runs it loses convergence (a coordinate
//! outside the band after the start of the steady-state window).

use anyhow::{Context, Result};
use spacearm_sim::metrics::Metric;
use spacearm_sim::overrides::{Override, apply_all};
use spacearm_sim::source::{check_tree, scenario_tree};
use spacearm_sim::sweep::{Sweep, SweepResult, SweepSpec, metric_column, percentile, run_runs};

use crate::compare::{Outcomes, TextTable};
use crate::sweep_figures::{SweepFigure, sweep_figures};
use spacearm_sim::InputError;
use spacearm_sim::metrics::default_window;

/// The study's sweep file, as shipped in `examples/` (one definition for the README's full study
/// and the report's smaller one).
pub const SWEEP_FILE: &str = include_str!("../../../examples/sweep-robust.toml");

/// The example's path, for the commands the report prints.
pub const SWEEP_PATH: &str = "examples/sweep-robust.toml";

/// Runs of the report's study (the example has more; the report keeps `reproduce` quick).
pub const RUNS: usize = 24;

/// The sweep figures the report shows, by stem (the others are in `robustness/figures/`).
pub const SHOWN: [&str; 4] = ["box-rmse", "cdf-rmse", "cdf-convergence_time", "box-energy"];

/// The swept key of the fault's remaining effectiveness.
const FAULT_FACTOR: &str = "actuator.faults[0].factor";

/// The study's controllers, and the case whose ideal loop each is compared with.
const IDEAL: [(&str, &str); 4] = [
    ("NFTSMC", "case3"),
    ("NFTSMC-WNN", "case3"),
    ("NFTSMC-RBF", "case4"),
    ("NFTSMC-DO", "case4"),
];

/// What the study gave: the sweep's table, its figures, and the duration it ran at.
#[derive(Clone, Debug)]
pub struct Study {
    /// The sweep result (`robustness/runs.csv`).
    pub sweep: SweepResult,
    /// Every figure of the sweep (`robustness/figures/`).
    pub figures: Vec<SweepFigure>,
    /// The simulated duration of each run (s).
    pub duration: f64,
    /// The runs of the example sweep; the study's are its first [`RUNS`] (the same draws).
    pub planned: usize,
}

/// Runs the study: the example sweep with [`RUNS`] runs over the `case3-robust` preset, with
/// the report's `--duration` overrides.
pub fn run(duration: &[Override], jobs: Option<usize>) -> Result<Study> {
    let mut spec = SweepSpec::from_toml(SWEEP_FILE)
        .map_err(|e| InputError::new(format!("{SWEEP_PATH}: {e}")))?;
    let planned = spec.runs.unwrap_or(RUNS);
    spec.runs = Some(RUNS);
    let mut base = scenario_tree(&spec.scenario)?;
    apply_all(&mut base, duration).map_err(|e| InputError::new(format!("{e:#}")))?;
    let seconds = check_tree(base.clone(), &spec.scenario)?.sim().duration;
    let sweep = Sweep::new(&spec, base).map_err(|e| anyhow::anyhow!("{SWEEP_PATH}: {e}"))?;
    let all: Vec<usize> = (0..sweep.len()).collect();
    let rows = run_runs(&sweep, &all, jobs, &|_| Ok(())).context("the robustness study")?;
    let result = sweep.result(rows);
    let figures = sweep_figures(&result)?;
    Ok(Study {
        sweep: result,
        figures,
        duration: seconds,
        planned,
    })
}

/// One controller's numbers in the study.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The controller.
    pub label: &'static str,
    /// Runs it failed (stopped or invalid).
    pub failed: usize,
    /// Runs in which it lost convergence: some coordinate never converged, or converged only
    /// after the start of the steady-state window (it left the band after a fault).
    pub lost: usize,
    /// The largest remaining effectiveness of the fault among those runs.
    pub lost_factor: Option<f64>,
    /// Median, 95th percentile and largest RMSE summed over the coordinates (rad).
    pub rmse: [Option<f64>; 3],
    /// The same sum on the ideal loop (Case 3 or 4), if that case ran.
    pub ideal: Option<f64>,
    /// Median energy summed over the coordinates (J).
    pub energy: Option<f64>,
}

impl Row {
    /// How many times the ideal loop's RMSE the median run's is.
    pub fn growth(&self) -> Option<f64> {
        Some(self.rmse[0]? / self.ideal.filter(|v| *v > 0.0)?)
    }

    /// How many times the median run's RMSE the worst run's is (the spread of the tail).
    pub fn tail(&self) -> Option<f64> {
        Some(self.rmse[2]? / self.rmse[0].filter(|v| *v > 0.0)?)
    }
}

fn sum_over(sweep: &SweepResult, run: usize, label: &str, metric: Metric, n: usize) -> Option<f64> {
    (0..n).try_fold(0.0, |acc, i| {
        let c = sweep
            .metric_columns
            .iter()
            .position(|m| *m == metric_column(label, metric, i))?;
        Some(acc + sweep.rows[run].metrics[c].filter(|v| v.is_finite())?)
    })
}

/// Per controller: failures, runs without convergence, the RMSE's spread and its growth from
/// the ideal loop (`outcomes`: the report's cases by name).
pub fn rows(study: &Study, outcomes: &Outcomes<'_>) -> Vec<Row> {
    let sweep = &study.sweep;
    IDEAL
        .iter()
        .map(|&(label, case)| {
            let n = (0..)
                .take_while(|&i| {
                    sweep
                        .metric_columns
                        .contains(&metric_column(label, Metric::Rmse, i))
                })
                .count();
            let ok: Vec<usize> = (0..sweep.rows.len())
                .filter(|&r| !sweep.rows[r].failed_for(label))
                .collect();
            let mut rmse: Vec<f64> = ok
                .iter()
                .filter_map(|&r| sum_over(sweep, r, label, Metric::Rmse, n))
                .collect();
            rmse.sort_by(f64::total_cmp);
            let mut energy: Vec<f64> = ok
                .iter()
                .filter_map(|&r| sum_over(sweep, r, label, Metric::Energy, n))
                .collect();
            energy.sort_by(f64::total_cmp);
            let settle = default_window(study.duration)[0];
            let lost_runs: Vec<usize> = ok
                .iter()
                .copied()
                .filter(|&r| {
                    (0..n).any(|i| {
                        let tc = sweep
                            .metric_columns
                            .iter()
                            .position(|m| *m == metric_column(label, Metric::ConvergenceTime, i))
                            .and_then(|c| sweep.rows[r].metrics[c]);
                        tc.is_none_or(|t| t > settle)
                    })
                })
                .collect();
            let factor_key = sweep.keys.iter().position(|k| k == FAULT_FACTOR);
            let lost_factor = factor_key.and_then(|k| {
                lost_runs
                    .iter()
                    .filter_map(|&r| sweep.rows[r].swept[k].as_float())
                    .reduce(f64::max)
            });
            let ideal = outcomes.get(case).and_then(|o| {
                let run = o.runs.iter().find(|r| r.label == label)?;
                run.metrics
                    .coordinates
                    .iter()
                    .try_fold(0.0, |acc, c| Some(acc + c.rmse?))
            });
            Row {
                label,
                failed: sweep.rows.len() - ok.len(),
                lost: lost_runs.len(),
                lost_factor,
                rmse: [
                    percentile(&rmse, 0.5),
                    percentile(&rmse, 0.95),
                    rmse.last().copied(),
                ],
                ideal,
                energy: percentile(&energy, 0.5),
            }
        })
        .collect()
}

fn sci(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.3e}"))
}

fn times(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.1}×"))
}

/// The study as a table.
pub fn table(study: &Study, rows: &[Row]) -> TextTable {
    TextTable {
        id: "robustness".into(),
        title: format!(
            "Robustness: {} Monte Carlo runs of `case3-robust` ({} s each)",
            study.sweep.rows.len(),
            study.duration
        ),
        note:
            "RMSE summed over the three coordinates, over the steady-state window, from the runs \
               the controller did not fail; ideal: the same controller in Case 3 or 4 (no \
               hardware, kappa = 0.8); growth: the median run's RMSE over the ideal loop's; tail: \
               the worst run's over the median run's. Convergence lost: runs in which some \
               coordinate is outside |e| <= delta after the start of the steady-state window (it \
               never settles, or settles again only later)."
                .into(),
        header: vec![
            "controller".into(),
            "failed runs".into(),
            "convergence lost".into(),
            "median RMSE (rad)".into(),
            "p95 RMSE (rad)".into(),
            "worst RMSE (rad)".into(),
            "ideal RMSE (rad)".into(),
            "growth".into(),
            "tail".into(),
            "median energy (J)".into(),
        ],
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.label.to_string(),
                    r.failed.to_string(),
                    r.lost.to_string(),
                    sci(r.rmse[0]),
                    sci(r.rmse[1]),
                    sci(r.rmse[2]),
                    sci(r.ideal),
                    times(r.growth()),
                    times(r.tail()),
                    r.energy.map_or("–".into(), |v| format!("{v:.1}")),
                ]
            })
            .collect(),
    }
}

/// The study's findings in words, computed from `rows`.
pub fn findings(study: &Study, rows: &[Row]) -> Vec<String> {
    let runs = study.sweep.rows.len();
    let by = |key: &dyn Fn(&Row) -> Option<f64>| -> Option<&Row> {
        rows.iter()
            .filter(|r| key(r).is_some())
            .max_by(|a, b| key(a).unwrap_or(0.0).total_cmp(&key(b).unwrap_or(0.0)))
    };
    let mut out = Vec::new();
    let median: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {} ({})", r.label, sci(r.rmse[0]), times(r.growth())))
        .collect();
    out.push(format!(
        "Robustness ({runs} Monte Carlo runs of `case3-robust`, {} s each): the median run's RMSE (summed over the coordinates, and its growth from the ideal loop) is {}.",
        study.duration,
        median.join(", ")
    ));
    if let (Some(worst), Some(best)) = (
        by(&|r| r.tail()),
        rows.iter()
            .filter(|r| r.tail().is_some())
            .min_by(|a, b| a.tail().unwrap_or(0.0).total_cmp(&b.tail().unwrap_or(0.0))),
    ) {
        out.push(format!(
            "{} degrades most in the tail: its worst run's RMSE is {} the median run's ({} rad), against {} for {} ({} rad).",
            worst.label,
            times(worst.tail()),
            sci(worst.rmse[2]),
            times(best.tail()),
            best.label,
            sci(best.rmse[2])
        ));
    }
    let settle = default_window(study.duration)[0];
    let lost: Vec<String> = rows
        .iter()
        .filter(|r| r.lost > 0)
        .map(|r| {
            let mut s = format!("{} in {} of {runs}", r.label, r.lost);
            if let Some(f) = r.lost_factor {
                s.push_str(&format!(
                    " (all with a fault leaving at most {:.0} % effectiveness)",
                    f * 100.0
                ));
            }
            s
        })
        .collect();
    let kept: Vec<&str> = rows
        .iter()
        .filter(|r| r.lost == 0)
        .map(|r| r.label)
        .collect();
    out.push(if lost.is_empty() {
        format!("No controller lost convergence (every coordinate within delta from t = {settle} s on) in any of the {runs} runs.")
    } else {
        format!(
            "Convergence lost (a coordinate outside delta after t = {settle} s: it never settles, or only later): {}; {} in none.",
            lost.join(", "),
            if kept.is_empty() { "no controller".to_string() } else { kept.join(" and ") }
        )
    });
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| r.failed > 0)
        .map(|r| format!("{} {}", r.label, r.failed))
        .collect();
    if !failed.is_empty() {
        out.push(format!(
            "Failed runs (stopped or invalid), left out above: {}.",
            failed.join(", ")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_sweep_is_the_four_controller_monte_carlo() {
        let spec = SweepSpec::from_toml(SWEEP_FILE).unwrap();
        assert_eq!(spec.scenario, "case3-robust");
        assert!(spec.runs.unwrap() > RUNS, "the report runs fewer");
        let keys: Vec<&str> = spec.parameters.iter().map(|p| p.key.as_str()).collect();
        for key in [
            "sensor.delay",
            "actuator.faults[0].factor",
            "nominal.mass_error[0]",
        ] {
            assert!(keys.contains(&key), "{key}");
        }
    }

    #[test]
    fn growth_and_tail_are_ratios() {
        let r = Row {
            label: "x",
            failed: 0,
            lost: 0,
            lost_factor: None,
            rmse: [Some(2.0), Some(3.0), Some(8.0)],
            ideal: Some(0.5),
            energy: None,
        };
        assert_eq!(r.growth(), Some(4.0));
        assert_eq!(r.tail(), Some(4.0));
        assert_eq!(
            Row {
                ideal: None,
                ..r.clone()
            }
            .growth(),
            None
        );
    }

    #[test]
    fn the_findings_name_the_controller_with_the_longest_tail() {
        let row = |label, worst, lost| Row {
            label,
            failed: 0,
            lost,
            lost_factor: (lost > 0).then_some(0.3),
            rmse: [Some(1e-5), Some(2e-5), Some(worst)],
            ideal: Some(1e-8),
            energy: Some(1.0),
        };
        let study = Study {
            sweep: SweepResult::from_rows(vec![], vec![], vec![]),
            figures: vec![],
            duration: 20.0,
            planned: 200,
        };
        let rows = [row("A", 3e-5, 0), row("B", 1e-3, 2), row("C", 2e-5, 0)];
        let text = findings(&study, &rows).join(" ");
        assert!(
            text.contains("B degrades most in the tail: its worst run's RMSE is 100.0× the median"),
            "{text}"
        );
        assert!(text.contains("against 2.0× for C"), "{text}");
        assert!(
            text.contains("growth from the ideal loop) is A 1.000e-5 (1000.0×)"),
            "{text}"
        );
        assert!(
            text.contains("B in 2 of 0 (all with a fault leaving at most 30 % effectiveness); A and C in none."),
            "{text}"
        );
    }
}
