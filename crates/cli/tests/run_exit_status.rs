//! `spacearm run` exits with status 1 when a run stops early (crates/cli/src/error.rs:
//! "Exit status when a run stopped early (diverged, left its bounds)"), after writing every
//! result, the stopped run's partial record included; a run that completes exits 0.

mod common;

use common::spacearm;
use spacearm_test_support::cli::stderr;

/// A 0.05 s scenario with a healthy NFTSMC-WNN and an NFTSMC whose proportional gain is 1e6.
///
/// Why the second one diverges: the reaching part `-N s` is applied through a zero-order hold
/// of `Tc = 1e-4 s`, and with `N = 1e6` one period changes `s` by about `N Tc = 100` times
/// itself (times `b2 g2 |edot|^(g2-1)`, of order 1 once the error moves): the sampled loop
/// overshoots by a factor of about 100 per period, so the state leaves every finite number
/// within a few periods.
const SCENARIO: &str = r#"
name = "diverging"
[sim]
duration = 0.05
[metrics]
window = [0.0, 0.05]
[[controllers]]
label = "steady"
kind = "nftsmc_wnn"
[[controllers]]
label = "blowup"
kind = "nftsmc"
reaching = { n_gain = 1e6 }
"#;

#[test]
fn a_diverging_run_exits_1_and_keeps_every_result() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("diverging.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    let out = dir.path().join("out");
    let r = spacearm(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "-q",
    ]);
    let message = stderr(&r);
    assert_eq!(r.status.code(), Some(1), "{message}");
    assert!(message.contains("spacearm: blowup: "), "{message}");
    assert!(!message.contains("spacearm: steady: "), "{message}");
    assert!(
        message.contains("1 run(s) stopped early; their partial records were written"),
        "{message}"
    );
    // Both runs' files are written; the stopped one says so, with its time.
    let metrics = |label: &str| -> serde_json::Value {
        let text = std::fs::read_to_string(out.join(label).join("metrics.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };
    let blowup = metrics("blowup");
    assert_eq!(blowup["status"], "stopped");
    let t = blowup["stop"]["t"].as_f64().unwrap();
    assert!(t > 0.0 && t < 0.05, "stopped at {t}");
    let steady = metrics("steady");
    assert_eq!(steady["status"], "completed");
    assert_eq!(steady["end_time"].as_f64(), Some(0.05));
    let rows = std::fs::read_to_string(out.join("blowup").join("timeseries.csv")).unwrap();
    assert!(
        rows.lines().count() >= 2,
        "the partial record has its first samples"
    );

    // The healthy controller alone completes: exit status 0.
    let healthy = SCENARIO
        .split("[[controllers]]\nlabel = \"blowup\"")
        .next()
        .unwrap();
    std::fs::write(&file, healthy).unwrap();
    let r = spacearm(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.path().join("out2").to_str().unwrap(),
        "--no-plots",
        "-q",
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
}
