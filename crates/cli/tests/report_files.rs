//! `spacearm reproduce` at a reduced duration writes every promised file, and its HTML holds
//! every table and figure.

mod common;

use std::path::Path;

use common::{spacearm, stderr, stdout};

const TABLES: [u8; 6] = [2, 3, 4, 6, 7, 8];
const FIGURES: std::ops::RangeInclusive<u8> = 3..=16;
const CASES: [&str; 6] = [
    "case1",
    "case1-hosmc",
    "case1-params",
    "case2",
    "case3",
    "case4",
];

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn check_common(dir: &Path) -> String {
    let html = read(&dir.join("index.html"));
    let md = read(&dir.join("report.md"));
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "no network resources"
    );
    assert!(!html.contains("<script src"), "scripts are inline");
    for t in TABLES {
        assert!(
            html.contains(&format!("id=\"table{t}\"")),
            "HTML has Table {t}"
        );
        assert!(html.contains(&format!("id=\"table{t}-improvements\"")));
        assert!(
            md.contains(&format!("### Table {t}.")),
            "Markdown has Table {t}"
        );
        for file in [
            format!("table{t}.csv"),
            format!("table{t}-improvements.csv"),
        ] {
            let p = dir.join("tables").join(&file);
            let text = read(&p);
            assert!(text.lines().count() >= 2, "{file} has rows");
        }
    }
    for f in FIGURES {
        assert!(
            html.contains(&format!("id=\"fig{f}\"")),
            "HTML has Fig. {f}"
        );
        assert!(
            md.contains(&format!("**Fig. {f} (paper")),
            "Markdown has Fig. {f}"
        );
        let svg = std::fs::read_dir(dir.join("figures"))
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with(&format!("fig{f:02}-"))
            });
        assert!(svg, "figures/ has Fig. {f}");
    }
    assert!(
        html.contains("spacearm run case3 --out out/case3"),
        "captions carry run commands"
    );
    for section in [
        "id=\"summary\"",
        "id=\"differences\"",
        "id=\"sensitivity\"",
        "id=\"cases\"",
    ] {
        assert!(html.contains(section), "HTML has {section}");
    }
    assert!(html.contains("Where this differs from the paper"));
    assert!(html.contains("[choice]"));
    let claims = read(&dir.join("tables/claims.csv"));
    assert!(claims.lines().count() > 10, "claims table:\n{claims}");
    assert!(claims.contains("confirmed") || claims.contains("contradicted"));
    for case in CASES {
        let c = dir.join("cases").join(case);
        assert!(c.join("summary.csv").is_file(), "{case} result folder");
        assert!(c.join("scenario.toml").is_file());
        assert!(c.join("plots/error.svg").is_file());
        assert!(
            html.contains(&format!("cases/{case}/summary.csv")),
            "HTML links {case}"
        );
    }
    html
}

#[test]
fn reproduce_writes_every_promised_file() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let d = dir.to_string_lossy();
    let out = spacearm(&[
        "reproduce",
        "--out",
        &d,
        "--duration",
        "0.5",
        "--no-sensitivity",
    ]);
    assert!(out.status.success(), "{}\n{}", stdout(&out), stderr(&out));
    assert!(
        stdout(&out).contains("claims confirmed"),
        "{}",
        stdout(&out)
    );
    let html = check_common(&dir);
    assert!(html.contains("Skipped (<code>--no-sensitivity</code>)"));
    assert!(!dir.join("sensitivity").exists());
    // The caption command for a reduced run names the duration and window.
    assert!(html.contains("--set sim.duration=0.5 --set metrics.window=[0.125,0.5]"));
    // A second run replaces the report atomically.
    let again = spacearm(&[
        "reproduce",
        "--out",
        &d,
        "--duration",
        "0.3",
        "--no-sensitivity",
        "-q",
    ]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(
        stdout(&again).is_empty(),
        "-q prints nothing: {}",
        stdout(&again)
    );
}

#[test]
fn reproduce_with_a_tiny_sensitivity_grid() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("report");
    let out = spacearm(&[
        "reproduce",
        "--out",
        &dir.to_string_lossy(),
        "--duration",
        "0.4",
        "--jobs",
        "2",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let html = check_common(&dir);
    for factor in ["dt", "eps", "boundary", "kappa"] {
        assert!(
            html.contains(&format!("id=\"sensitivity-{factor}\"")),
            "{factor} chart"
        );
        assert!(
            dir.join(format!("figures/sensitivity-{factor}.svg"))
                .is_file()
        );
        let runs = read(&dir.join(format!("sensitivity/{factor}/runs.csv")));
        assert_eq!(runs.lines().count(), 4, "three levels of {factor}:\n{runs}");
    }
    let table = read(&dir.join("tables/sensitivity.csv"));
    assert_eq!(table.lines().count(), 13, "{table}");
}

#[test]
fn bad_input_exits_with_2() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("r");
    for bad in ["-1", "0", "nan"] {
        let out = spacearm(&[
            "reproduce",
            "--out",
            &d.to_string_lossy(),
            "--duration",
            bad,
        ]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "--duration {bad}: {}",
            stderr(&out)
        );
    }
    // A directory that holds something else is not overwritten.
    let other = root.path().join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("precious.txt"), "keep").unwrap();
    let out = spacearm(&[
        "reproduce",
        "--out",
        &other.to_string_lossy(),
        "--duration",
        "0.2",
        "--no-sensitivity",
        "-q",
    ]);
    assert_ne!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(other.join("precious.txt")).unwrap(),
        "keep"
    );
}
