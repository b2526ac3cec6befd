use super::*;
use spacearm_sim::sweep::{RunRow, metric_column};
use toml::Value;

/// A sweep of one key over `values`, one controller `A` on one coordinate, whose RMSE in run
/// `k` is `rmse[k]`; run 3 stopped with A's error.
fn sweep_of(rmse: &[Option<f64>]) -> SweepResult {
    let columns: Vec<String> = Metric::ALL
        .iter()
        .map(|&m| metric_column("A", m, 0))
        .collect();
    let rmse_at = columns.iter().position(|c| c == "A.rmse0").unwrap();
    let rows = rmse
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            let mut metrics = vec![Some(1.0 + k as f64); columns.len()];
            metrics[rmse_at] = v;
            RunRow {
                run: k,
                status: if k == 3 { "stopped" } else { "ok" },
                error: if k == 3 {
                    "A: diverged".into()
                } else {
                    String::new()
                },
                swept: vec![Value::Float(k as f64)],
                metrics,
            }
        })
        .collect();
    SweepResult::from_rows(vec!["x".into()], columns, rows)
}

#[test]
fn non_finite_and_missing_values_are_skipped_and_counted() {
    let result = sweep_of(&[
        Some(1e-3),
        Some(f64::NAN),
        None,
        Some(5e-3),
        Some(f64::INFINITY),
    ]);
    let figures = sweep_figures(&result).unwrap();
    assert_eq!(
        figures.len(),
        3 * Metric::ALL.len(),
        "box, CDF and line per metric"
    );
    let rmse = figures.iter().find(|f| f.stem == "box-rmse").unwrap();
    assert!(
        rmse.caption.starts_with(
            "5 runs; 1 failed (1 stopped, 0 invalid). Left out: A: 1 failed run, 1 missing \
             value, 2 non-finite values."
        ),
        "{}",
        rmse.caption
    );
    assert!(rmse.svg.contains("n = 1"), "only run 0's value is drawn");
    for f in &figures {
        assert!(
            !f.svg.contains("NaN") && !f.svg.contains("inf"),
            "{}",
            f.stem
        );
    }
    let energy = figures.iter().find(|f| f.stem == "box-energy").unwrap();
    assert!(
        energy.caption.contains("A: 1 failed run."),
        "{}",
        energy.caption
    );
    // Levels 1, 2 and 4 have no finite value and run 3 failed: one point, and gaps.
    let line = figures.iter().find(|f| f.stem == "line-rmse").unwrap();
    assert_eq!(line.svg.matches("<circle").count(), 1);
    assert!(line.caption.contains("A level without a value is a gap."));
}

#[test]
fn scales_and_keys() {
    assert!(Scale::for_values([1e-6, 1e-3]).log);
    assert!(!Scale::for_values([1.0, 2.0]).log);
    assert!(
        !Scale::for_values([-1.0, 100.0]).log,
        "a non-positive value"
    );
    assert_eq!(short_key("controllers.*.reaching.eps"), "…reaching.eps");
    // A log scale pads by 6 % of the decades each side.
    let (lo, hi) = Scale { log: true }.range([1e-4, 1e-2]);
    assert!((lo.log10() + 4.12).abs() < 1e-12, "{lo}");
    assert!((hi.log10() + 1.88).abs() < 1e-12, "{hi}");
    assert_eq!(Scale { log: false }.range([1.0, 2.0]), padded([1.0, 2.0]));
}

/// On a log scale a box plot is the box plot of the logarithms: quartiles, whiskers within 1.5
/// interquartile ranges of them, and the values beyond.
#[test]
fn box_plots_of_logarithms() {
    let scale = Scale { log: true };
    let values = [1.0, 10.0, 100.0, 1000.0, 1e9];
    let mut logs: Vec<f64> = values.iter().map(|&v| scale.map(v)).collect();
    logs.sort_by(f64::total_cmp);
    let b = box_plot(2, &logs, scale).unwrap();
    let near = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
    assert!(
        near(b.q1, 10.0) && near(b.median, 100.0) && near(b.q3, 1000.0),
        "{b:?}"
    );
    assert!(near(b.low, 1.0) && near(b.high, 1000.0), "{b:?}");
    assert_eq!(b.outliers.len(), 1);
    assert!(near(b.outliers[0], 1e9));
    assert_eq!((b.at, b.colour), (2.0, 2));
    assert_eq!(box_plot(0, &[], scale), None);
}
