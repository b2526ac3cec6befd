//! Every sweep writes its figures beside its tables (`figures/*.svg`): box plots and CDFs per
//! metric for any sweep, a line plot for one key, a heatmap for a grid of two; the captions
//! count the failed runs and the values left out, and `--no-plots` writes none.

mod common;

use std::path::Path;

use common::{case3_monte_carlo, sweep};
use spacearm_sim::metrics::Metric;
use spacearm_test_support::cli::stderr;

/// A grid over Case 3, 0.05 s per run, with `parameters` (TOML `[[parameters]]` entries).
fn grid_file(parameters: &str) -> String {
    format!(
        r#"
scenario = "case3"
[set]
"sim.duration" = 0.05
"metrics.window" = [0.0, 0.05]
"record.every" = 100
{parameters}
"#
    )
}

fn run_sweep(dir: &Path, text: &str, extra: &[&str]) -> std::path::PathBuf {
    let file = dir.join("sweep.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let r = sweep(&file, &out, extra);
    assert!(r.status.success(), "{}", stderr(&r));
    out
}

fn svg(out: &Path, stem: &str) -> String {
    let path = out.join("figures").join(format!("{stem}.svg"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn stems(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The polylines of a figure drawn in the controller colour `colour` (`#0072B2` is the first).
fn polylines<'a>(svg: &'a str, colour: &str) -> Vec<&'a str> {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.contains(&format!("stroke=\"{colour}\"")))
        .collect()
}

/// Points in a polyline's `points` attribute.
fn points(polyline: &str) -> usize {
    let start = polyline.find("points=\"").expect("points") + 8;
    polyline[start..polyline[start..].find('"').unwrap() + start]
        .split_whitespace()
        .count()
}

/// Rows of runs.csv with each status.
fn statuses(out: &Path) -> (usize, usize, usize) {
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let count = |s: &str| {
        text.lines()
            .skip(1)
            .filter(|l| l.split(',').nth(1) == Some(s))
            .count()
    };
    (count("ok"), count("stopped"), count("invalid"))
}

fn assert_clean(out: &Path) {
    for stem in stems(out) {
        let text = std::fs::read_to_string(out.join("figures").join(&stem)).unwrap();
        assert!(text.starts_with("<svg"), "{stem}");
        assert!(
            !text.contains("NaN") && !text.contains("inf\""),
            "{stem}: non-finite geometry"
        );
    }
}

#[test]
fn a_monte_carlo_sweep_draws_box_plots_and_cdfs_of_every_metric() {
    let dir = tempfile::tempdir().unwrap();
    let text = case3_monte_carlo(
        6,
        4,
        0.05,
        "distribution = { kind = \"log_uniform\", low = 0.1, high = 2.0 }",
    );
    let out = run_sweep(dir.path(), &text, &[]);
    let mut want: Vec<String> = Metric::ALL
        .iter()
        .flat_map(|m| {
            [
                format!("box-{}.svg", m.name()),
                format!("cdf-{}.svg", m.name()),
            ]
        })
        .collect();
    want.sort();
    assert_eq!(
        stems(&out),
        want,
        "two keys drawn at random: no line plot, no heatmap"
    );
    assert_clean(&out);

    let rmse = svg(&out, "box-rmse");
    // A filled box per controller and coordinate, in its colour.
    for colour in ["#0072B2", "#D55E00"] {
        let boxes = rmse
            .matches(&format!("opacity=\"0.3\" fill=\"{colour}\""))
            .count();
        assert_eq!(boxes, 3, "{colour}: one box per coordinate");
    }
    assert!(rmse.contains("6 runs; 0 failed (0 stopped, 0 invalid)"));
    assert_eq!(rmse.matches("n = 6").count(), 6, "every value drawn");
    // An empirical CDF: a step per run, 2 points each plus the two ends.
    let cdf = svg(&out, "cdf-rmse");
    let lines = polylines(&cdf, "#0072B2");
    assert!(
        lines.iter().any(|l| points(l) == 2 * 6 + 2),
        "a staircase of 6 steps"
    );
    // 0.05 s is too short to converge: no convergence time exists, and the caption says so.
    let tc = svg(&out, "box-convergence_time");
    assert!(
        tc.contains("NFTSMC: 18 missing values; NFTSMC-WNN: 18 missing values"),
        "6 runs × 3 coordinates left out"
    );
    assert!(tc.contains("never"), "the caption explains a missing value");
    assert_eq!(tc.matches("n = 0").count(), 6);
}

#[test]
fn a_one_key_grid_draws_the_metric_against_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = grid_file(
        r#"[[parameters]]
key = "controllers.*.reaching.eps"
range = { start = 0.1, stop = 10.0, steps = 4, scale = "log" }"#,
    );
    let out = run_sweep(dir.path(), &text, &[]);
    let names = stems(&out);
    assert_eq!(names.len(), 30, "{names:?}");
    assert!(names.iter().all(|n| !n.starts_with("heatmap")));
    assert_clean(&out);
    let line = svg(&out, "line-rmse");
    assert!(line.contains("RMSE against controllers.*.reaching.eps"));
    assert!(
        line.contains("(log scale)"),
        "a log range is drawn on a log axis"
    );
    let lines = polylines(&line, "#D55E00");
    assert_eq!(
        lines.iter().filter(|l| points(l) == 4).count(),
        3,
        "one line of 4 levels per coordinate"
    );
}

#[test]
fn a_two_key_grid_with_failures_draws_heatmaps_and_counts_them() {
    let dir = tempfile::tempdir().unwrap();
    // kappa = -1 is invalid (3 runs); NFTSMC diverges with N = 1e6 (2 more runs stop).
    let text = grid_file(
        r#"[[parameters]]
key = "nominal.kappa"
values = [0.8, 1.0, -1.0]
[[parameters]]
key = "controllers.NFTSMC.reaching.n_gain"
values = [5.0, 20.0, 1e6]"#,
    );
    let out = run_sweep(dir.path(), &text, &[]);
    assert_eq!(statuses(&out), (4, 2, 3));
    assert_eq!(stems(&out).len(), 30);
    assert_clean(&out);
    for stem in ["box-rmse", "cdf-energy", "heatmap-rmse"] {
        let text = svg(&out, stem);
        assert!(
            text.contains("9 runs; 5 failed (2 stopped, 3 invalid)"),
            "{stem}"
        );
        // The stopped runs are NFTSMC's alone: NFTSMC-WNN finished them.
        assert!(
            text.contains("NFTSMC: 5 failed runs; NFTSMC-WNN: 3 failed runs."),
            "{stem}"
        );
    }
    let boxes = svg(&out, "box-rmse");
    assert_eq!(boxes.matches("n = 4").count(), 3, "NFTSMC: 9 - 5 runs");
    assert_eq!(boxes.matches("n = 6").count(), 3, "NFTSMC-WNN: 9 - 3 runs");
    let heat = svg(&out, "heatmap-rmse");
    // A crossed grey cell per failed run, controller and coordinate: (5 + 3) × 3.
    assert_eq!(heat.lines().filter(|l| l.trim() == "×").count(), 24);
    // A coloured cell for the rest: (4 + 6) × 3, none of them grey.
    let cells = heat.matches("<rect").count();
    assert!(cells >= 9 * 2 * 3, "{cells} rectangles");
}

#[test]
fn no_plots_writes_no_figures() {
    let dir = tempfile::tempdir().unwrap();
    let text = case3_monte_carlo(2, 1, 0.02, "values = [0.5, 1.0]");
    let out = run_sweep(dir.path(), &text, &["--no-plots"]);
    assert!(!out.join("figures").exists());
    let manifest = std::fs::read_to_string(out.join("spacearm-manifest.txt")).unwrap();
    assert!(!manifest.contains("figures"), "{manifest}");
    assert!(out.join("summary.csv").is_file());
}
