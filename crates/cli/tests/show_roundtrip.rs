//! `show` prints a file that `run` accepts unchanged: showing the printed file gives the same
//! text, and running it gives the same results as running the preset.

mod common;

use common::spacearm;
use spacearm_test_support::cli::{stderr, stdout};

#[test]
fn shown_presets_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "case1",
        "case1-params",
        "case2",
        "case3",
        "case4",
        "case3-robust",
        "open-loop",
    ] {
        let shown = spacearm(&["show", name]);
        assert!(shown.status.success(), "{name}: {}", stderr(&shown));
        let text = stdout(&shown);
        assert!(
            text.starts_with("# spacearm scenario"),
            "{name}: commented header"
        );
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, &text).unwrap();
        let again = spacearm(&["show", file.to_str().unwrap()]);
        assert!(again.status.success(), "{name}: {}", stderr(&again));
        assert_eq!(stdout(&again), text, "{name}: show(file) == show(preset)");
    }
}

#[test]
fn running_the_shown_file_equals_running_the_preset() {
    let dir = tempfile::tempdir().unwrap();
    let text = stdout(&spacearm(&["show", "case4"]));
    let file = dir.path().join("mine.toml");
    std::fs::write(&file, text).unwrap();
    let args = [
        "--set",
        "sim.duration=0.05",
        "--set",
        "metrics.window=[0, 0.05]",
        "--no-plots",
        "-q",
    ];
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    let ra = spacearm(&[&["run", "case4", "--out", a.to_str().unwrap()], &args[..]].concat());
    let rb = spacearm(
        &[
            &["run", file.to_str().unwrap(), "--out", b.to_str().unwrap()],
            &args[..],
        ]
        .concat(),
    );
    assert!(
        ra.status.success() && rb.status.success(),
        "{} {}",
        stderr(&ra),
        stderr(&rb)
    );
    for f in [
        "summary.csv",
        "NFTSMC-WNN/timeseries.csv",
        "NFTSMC-DO/metrics.json",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
}
