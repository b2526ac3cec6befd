//! Helpers shared by the CLI tests: run the real binary and inspect what it wrote (the runner
//! and the folder snapshots are `spacearm_test_support`'s).
#![allow(dead_code)]

use std::path::Path;
use std::process::Output;

use spacearm_test_support::cli::run;

/// The `spacearm` binary these tests run.
pub const SPACEARM: &str = env!("CARGO_BIN_EXE_spacearm");

/// Runs `spacearm` with `args`, returning its output.
pub fn spacearm(args: &[&str]) -> Output {
    run(SPACEARM, args, None, &[])
}

/// A seeded Monte Carlo sweep file over Case 3: `runs` runs of `duration` s (metrics over the
/// whole run, one row per 100 samples), drawing `nominal.kappa` uniformly from [0.6, 1] and every
/// controller's `reaching.eps` by `eps` (a TOML `distribution = …` or `values = …` assignment).
pub fn case3_monte_carlo(runs: usize, seed: u64, duration: f64, eps: &str) -> String {
    format!(
        r#"
scenario = "case3"
mode = "monte_carlo"
runs = {runs}
seed = {seed}

[set]
"sim.duration" = {duration:?}
"metrics.window" = [0.0, {duration:?}]
"record.every" = 100

[[parameters]]
key = "nominal.kappa"
distribution = {{ kind = "uniform", low = 0.6, high = 1.0 }}

[[parameters]]
key = "controllers.*.reaching.eps"
{eps}
"#
    )
}

/// `spacearm sweep FILE --out OUT -q [extra...]`.
pub fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    spacearm(&args)
}

/// The header of a CSV file, split into column names.
pub fn csv_header(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect()
}

/// The tuning tests' tune file ([`spacearm_test_support::tune::case3_tune`]).
pub fn case3_tune(budget: usize, draws: usize, seed: u64) -> String {
    spacearm_test_support::tune::case3_tune(budget, draws, seed, "")
}
