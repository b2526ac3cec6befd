//! A sweep run whole (`--jobs 2`) and as three shards merged by `sweep-merge` gives the same
//! files, byte for byte; merging with a shard missing, a shard twice or a shard of another sweep
//! exits 2, names the problem and writes nothing.

mod common;

use common::{case3_monte_carlo, spacearm};
use spacearm_test_support::cli::stderr;
use std::path::Path;
use std::process::Output;

/// 40 seeded Monte Carlo runs of Case 3, 0.2 s each, under `seed`.
fn sweep_file(seed: u64) -> String {
    case3_monte_carlo(40, seed, 0.2, "values = [0.1, 0.5, 1.0]")
}

fn run(args: &[&str]) -> Output {
    spacearm(args)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn merge(shards: &[&Path], out: &Path) -> Output {
    let mut args = vec!["sweep-merge"];
    args.extend(shards.iter().map(|p| s(p)));
    args.extend(["--out", s(out), "-q"]);
    run(&args)
}

#[test]
fn three_shards_merge_to_the_bytes_of_one_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = d.join("sweep.toml");
    std::fs::write(&file, sweep_file(21)).unwrap();
    let local = d.join("local");
    let r = run(&["sweep", s(&file), "--out", s(&local), "-q", "--jobs", "2"]);
    assert!(r.status.success(), "{}", stderr(&r));

    let shards: Vec<_> = (1..=3).map(|i| d.join(format!("shards/{i}"))).collect();
    for (i, shard) in shards.iter().enumerate() {
        let spec = format!("{}/3", i + 1);
        let r = run(&[
            "sweep",
            s(&file),
            "--shard",
            &spec,
            "--out",
            s(shard),
            "-q",
            "--jobs",
            "1",
        ]);
        assert!(r.status.success(), "{}", stderr(&r));
    }
    // A shard's folder holds its rows with the sweep identity and the shard spec.
    let text = std::fs::read_to_string(shards[1].join("shard.jsonl")).unwrap();
    let header: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(header["shard"]["index"], 2);
    assert_eq!(header["shard"]["count"], 3);
    assert_eq!(header["runs"], 40);
    assert_eq!(header["identity"].as_str().unwrap().len(), 32);
    let runs: Vec<u64> = text
        .lines()
        .skip(1)
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["run"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(runs, (1..40).step_by(3).collect::<Vec<u64>>());
    assert_eq!(
        std::fs::read_dir(d.join("shards")).unwrap().count(),
        3,
        "no journal is left beside the shards"
    );

    let merged = d.join("merged");
    let r = merge(&[&shards[2], &shards[0], &shards[1]], &merged);
    assert!(r.status.success(), "{}", stderr(&r));
    for name in ["runs.csv", "runs.parquet", "summary.csv", "summary.json"] {
        assert!(
            std::fs::read(local.join(name)).unwrap() == std::fs::read(merged.join(name)).unwrap(),
            "{name} differs between the local sweep and the merged shards"
        );
    }
    // The four tables, the figures and the manifest of the files spacearm wrote.
    assert_eq!(std::fs::read_dir(&merged).unwrap().count(), 6);
    // The same set of figures both ways (none missing from either side, none extra), not
    // empty, and each the same bytes.
    let figure_names = |dir: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir.join("figures"))
            .unwrap()
            .map(|f| f.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    let names = figure_names(&local);
    assert_eq!(names, figure_names(&merged), "the figure sets differ");
    assert!(names.contains(&"box-rmse.svg".to_string()), "{names:?}");
    for name in &names {
        assert!(
            std::fs::read(local.join("figures").join(name)).unwrap()
                == std::fs::read(merged.join("figures").join(name)).unwrap(),
            "figures/{name} differs between the local sweep and the merged shards"
        );
    }

    // A shard missing.
    let bad = d.join("bad");
    let r = merge(&[&shards[0], &shards[1]], &bad);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("13 run(s) missing: 2, 5, 8") && e.contains("shard 3/3 not given"),
        "{e}"
    );
    assert!(!bad.exists());

    // A shard twice.
    let r = merge(&[&shards[0], &shards[1], &shards[0], &shards[2]], &bad);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("14 run(s) in more than one shard") && e.contains("shard 1/3 given 2 times"),
        "{e}"
    );
    assert!(!bad.exists());

    // A shard of another sweep (another seed).
    let other = d.join("other.toml");
    std::fs::write(&other, sweep_file(22)).unwrap();
    let stranger = d.join("stranger");
    let r = run(&[
        "sweep",
        s(&other),
        "--shard",
        "3/3",
        "--out",
        s(&stranger),
        "-q",
        "--jobs",
        "2",
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    let r = merge(&[&shards[0], &shards[1], &stranger], &bad);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("stranger") && e.contains("is from another sweep"),
        "{e}"
    );
    assert!(!bad.exists());

    // Not a shard at all.
    let r = merge(&[&shards[0], &local], &bad);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("shard.jsonl"), "{}", stderr(&r));
    assert!(!bad.exists());
}

#[test]
fn a_bad_shard_spec_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(&file, sweep_file(21)).unwrap();
    let out = dir.path().join("out");
    for spec in ["0/3", "4/3", "3", "1/0"] {
        let r = run(&["sweep", s(&file), "--shard", spec, "--out", s(&out), "-q"]);
        assert_eq!(r.status.code(), Some(2), "{spec}: {}", stderr(&r));
        assert!(stderr(&r).contains("I/N"), "{spec}: {}", stderr(&r));
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}
