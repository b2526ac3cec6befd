//! A seeded Monte Carlo sweep gives the same table twice, whatever the thread count, and a
//! failed run is recorded rather than fatal (but a sweep whose every run failed exits 1).

mod common;

use common::{case3_monte_carlo, sweep};
use spacearm_test_support::cli::stderr;

/// 20 seeded Monte Carlo runs of Case 3, 0.2 s each.
fn sweep_file() -> String {
    case3_monte_carlo(20, 11, 0.2, "values = [0.1, 0.5, 1.0]")
}

#[test]
fn twenty_seeded_runs_give_the_same_table_twice() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(&file, sweep_file()).unwrap();
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    let ra = sweep(&file, &a, &["--jobs", "2"]);
    let rb = sweep(&file, &b, &["--jobs", "1"]);
    assert!(ra.status.success(), "{}", stderr(&ra));
    assert!(rb.status.success(), "{}", stderr(&rb));
    let table = std::fs::read_to_string(a.join("runs.csv")).unwrap();
    assert_eq!(table, std::fs::read_to_string(b.join("runs.csv")).unwrap());
    assert_eq!(
        std::fs::read(a.join("runs.parquet")).unwrap(),
        std::fs::read(b.join("runs.parquet")).unwrap()
    );
    assert_eq!(
        std::fs::read(a.join("summary.csv")).unwrap(),
        std::fs::read(b.join("summary.csv")).unwrap()
    );
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 21, "header + 20 runs");
    assert!(lines[0].starts_with("run,status,error,nominal.kappa,controllers.*.reaching.eps,"));
    assert!(lines[0].contains("NFTSMC-WNN.rmse2"));
    assert!(lines[1..].iter().all(|l| l.contains(",ok,")), "{table}");
    let kappas: std::collections::BTreeSet<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(3).unwrap())
        .collect();
    assert_eq!(kappas.len(), 20, "every run draws its own kappa");
}

#[test]
fn invalid_draws_are_recorded_not_fatal() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(
        &file,
        r#"
scenario = "case3"
[set]
"sim.duration" = 0.05
"metrics.window" = [0.0, 0.05]
[[parameters]]
key = "controllers.NFTSMC-WNN.wnn.dilation"
values = [2.0, -1.0]
"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    let r = sweep(&file, &out, &[]);
    assert!(r.status.success(), "{}", stderr(&r));
    let table = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let rows: Vec<&str> = table.lines().skip(1).collect();
    assert!(rows[0].starts_with("0,ok,"), "{table}");
    assert!(
        rows[1].starts_with("1,invalid,") && rows[1].contains("dilation"),
        "{table}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["ok"], 1);
    assert_eq!(summary["failures"][0]["run"], 1);
}

#[test]
fn a_bad_sweep_file_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(
        &file,
        "scenario = \"case3\"\n[[parameters]]\nkey = \"controllers.nope.eps\"\nvalues = [1]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let r = sweep(&file, &out, &[]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("nope"));
    assert!(!out.exists());
}

#[test]
fn a_sweep_whose_every_run_failed_exits_1_with_its_tables() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(
        &file,
        r#"
scenario = "case3"
[set]
"sim.duration" = 0.05
"metrics.window" = [0.0, 0.05]
[[parameters]]
key = "controllers.NFTSMC-WNN.wnn.dilation"
values = [-1.0, -2.0]
"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    let r = sweep(&file, &out, &[]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    assert!(stderr(&r).contains("every run failed"), "{}", stderr(&r));
    let table = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(table.lines().filter(|l| l.contains(",invalid,")).count(), 2);
    assert!(out.join("summary.json").is_file());
}
