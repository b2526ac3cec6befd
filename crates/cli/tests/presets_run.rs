//! Every preset runs at a short duration and writes the promised files, columns and plots.

mod common;

use common::{csv_header, spacearm};
use spacearm_test_support::cli::{stderr, stdout};

const PRESETS: [(&str, &[&str]); 8] = [
    ("case1", &["NFTSMC", "TSMC"]),
    ("case1-hosmc", &["NFTSMC", "HOSMC"]),
    ("case1-params", &["paper"]),
    ("case2", &["q0=1.5"]),
    ("case3", &["NFTSMC", "NFTSMC-WNN"]),
    ("case4", &["NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"]),
    (
        "case3-robust",
        &["NFTSMC", "NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"],
    ),
    ("open-loop", &["open-loop"]),
];

#[test]
fn presets_are_listed() {
    let out = spacearm(&["presets"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for (name, _) in PRESETS {
        assert!(text.contains(name), "`presets` lists {name}:\n{text}");
    }
}

#[test]
fn every_preset_writes_its_files() {
    let root = tempfile::tempdir().unwrap();
    for (name, some_labels) in PRESETS {
        let out_dir = root.path().join(name);
        let out = spacearm(&[
            "run",
            name,
            "--out",
            out_dir.to_str().unwrap(),
            "--set",
            "sim.duration=0.05",
            "--set",
            "metrics.window=[0.0, 0.05]",
            "-q",
        ]);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        let summary = std::fs::read_to_string(out_dir.join("summary.csv")).unwrap();
        assert!(out_dir.join("scenario.toml").is_file());
        for plot in ["tracking", "error", "error_log", "torque"] {
            assert!(
                out_dir.join("plots").join(format!("{plot}.svg")).is_file(),
                "{name}: plots/{plot}.svg"
            );
        }
        let folders: Vec<_> = std::fs::read_dir(&out_dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.path().join("metrics.json").is_file())
            .collect();
        assert!(!folders.is_empty(), "{name}: no controller folders");
        for label in some_labels.iter() {
            assert!(
                summary.contains(label),
                "{name}: summary mentions {label}:\n{summary}"
            );
        }
        for folder in folders {
            let dir = folder.path();
            assert!(dir.join("timeseries.parquet").is_file());
            let header = csv_header(&dir.join("timeseries.csv"));
            let mut promised = vec!["t".to_string()];
            for prefix in ["q", "qdot", "qd", "e", "s", "tau"] {
                for i in 0..3 {
                    promised.push(format!("{prefix}{i}"));
                }
            }
            let label = folder.file_name().to_string_lossy().into_owned();
            if label.contains("WNN") || label.contains("RBF") {
                for i in 0..3 {
                    promised.push(format!("rho_hat{i}"));
                    promised.push(format!("N_hat{i}"));
                }
            }
            for column in &promised {
                assert!(
                    header.contains(column),
                    "{name}/{label}: column {column} in {header:?}"
                );
            }
            let json: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap())
                    .unwrap();
            assert_eq!(json["status"], "completed", "{name}/{label}");
        }
    }
}

#[test]
fn png_plots_on_request() {
    let root = tempfile::tempdir().unwrap();
    let out_dir = root.path().join("r");
    let out = spacearm(&[
        "run",
        "case3",
        "--out",
        out_dir.to_str().unwrap(),
        "--set",
        "sim.duration=0.02",
        "--set",
        "metrics.window=[0, 0.02]",
        "--png",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let png = std::fs::read(out_dir.join("plots/rho_hat.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}
