//! `spacearm reproduce`, the command around the report library: its closing line, `-q`, the
//! atomic replacement of an earlier report, and its exit status for bad input (2) before anything
//! runs. What the report holds is tested in the report crate's tests.

mod common;

use common::spacearm;
use spacearm_test_support::cli::{stderr, stdout};

#[test]
fn reproduce_writes_the_report_and_says_where() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let d = dir.to_string_lossy();
    let quick = ["--no-sensitivity", "--no-robustness", "--no-tuning"];
    let out = spacearm(&[&["reproduce", "--out", &d, "--duration", "0.1"][..], &quick].concat());
    assert!(out.status.success(), "{}\n{}", stdout(&out), stderr(&out));
    let text = stdout(&out);
    assert!(
        text.starts_with("reproducing Mei et al. 2026: 8 cases at 0.1 s")
            && text.contains("claims under the default reading: ")
            && text.contains(&format!("open {}", dir.join("index.html").display())),
        "{text}"
    );
    assert!(dir.join("index.html").is_file() && dir.join("cases/case3/summary.csv").is_file());
    // A second run replaces the report atomically; -q prints nothing.
    let again = spacearm(
        &[
            &["reproduce", "--out", &d, "--duration", "0.2", "-q"][..],
            &quick,
        ]
        .concat(),
    );
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(
        stdout(&again).is_empty(),
        "-q prints nothing: {}",
        stdout(&again)
    );
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("--set sim.duration=0.2 "), "the new report");
}

#[test]
fn bad_input_exits_with_2_before_running() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("r");
    for (args, message) in [
        (
            &["--duration=-1"][..],
            "--duration -1: expected a positive number of seconds",
        ),
        (
            &["--duration", "nan"],
            "--duration NaN: expected a positive number of seconds",
        ),
        (
            &["--duration", "0"],
            "--duration 0: expected a positive number of seconds",
        ),
        (&["--record-every", "0"], "--record-every 0"),
        (
            &["--tuning-budget", "0"],
            "--tuning-budget 0: expected at least 1 evaluation",
        ),
        (
            &["--record-every", "15"],
            "--record-every 15: expected a whole multiple of case1's record.every = 10",
        ),
    ] {
        let out = spacearm(&[&["reproduce", "--out", &d.to_string_lossy()][..], args].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(message), "{args:?}: {}", stderr(&out));
        assert!(!d.exists(), "{args:?}");
    }
    // A directory that holds something else is not overwritten, and nothing runs.
    let other = root.path().join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("precious.txt"), "keep").unwrap();
    let out = spacearm(&["reproduce", "--out", &other.to_string_lossy(), "-q"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--out: "), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(other.join("precious.txt")).unwrap(),
        "keep"
    );
}
