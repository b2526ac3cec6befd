//! The replay page from the command line: `spacearm run` writes `plots/replay.html` for a
//! spatial and a planar robot (not with `--no-plots`), `spacearm replay RESULT_DIR` writes the
//! same bytes from the folder alone, and a folder that is not a result is bad input (exit 2).

mod common;

use common::spacearm;
use spacearm_test_support::cli::stderr;

fn run(name: &str, out: &std::path::Path, extra: &[&str]) {
    let mut args = vec![
        "run",
        name,
        "--out",
        out.to_str().unwrap(),
        "--set",
        "sim.duration=0.5",
        "--set",
        "metrics.window=[0.25, 0.5]",
        "-q",
    ];
    args.extend(extra);
    let o = spacearm(&args);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
}

#[test]
fn run_writes_the_replay_and_replay_rewrites_it_from_the_folder() {
    let root = tempfile::tempdir().unwrap();
    for (name, labels) in [
        ("spatial-case3", &["NFTSMC", "NFTSMC-WNN", "NFTSMC-DO"][..]),
        ("case3", &["NFTSMC", "NFTSMC-WNN"][..]),
    ] {
        let dir = root.path().join(name);
        run(name, &dir, &[]);
        let page = std::fs::read(dir.join("plots/replay.html")).expect("plots/replay.html");
        let text = String::from_utf8(page.clone()).unwrap();
        for label in labels {
            assert!(
                text.contains(&format!("\"label\":\"{label}\"")),
                "{name}: {label}"
            );
        }
        assert!(text.contains("@license") && text.contains("class OrbitControls"));
        let other = root.path().join(format!("{name}.html"));
        let o = spacearm(&[
            "replay",
            dir.to_str().unwrap(),
            "--out",
            other.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            std::fs::read(&other).unwrap(),
            page,
            "{name}: replay == run's page"
        );
    }
}

#[test]
fn no_plots_skips_the_replay_which_replay_then_writes() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("r");
    run("spatial-case3", &dir, &["--no-plots"]);
    assert!(!dir.join("plots").exists());
    let o = spacearm(&["replay", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("plots/replay.html").is_file());
}

#[test]
fn a_folder_that_is_no_result_is_bad_input() {
    let root = tempfile::tempdir().unwrap();
    let o = spacearm(&["replay", root.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("RESULT_DIR") && e.contains("scenario.toml"),
        "{e}"
    );
    // A result whose samples were damaged: the file, row and column are named.
    let dir = root.path().join("r");
    run("case3", &dir, &["--no-plots"]);
    let csv = dir.join("NFTSMC/timeseries.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<&str> = lines[2].split(',').collect();
    cells[1] = "oops";
    lines[2] = cells.join(",");
    std::fs::write(&csv, lines.join("\n")).unwrap();
    let o = spacearm(&["replay", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("timeseries.csv, row 2, column `q0`")
            && e.contains("oops")
            && e.contains("a number"),
        "{e}"
    );
}
