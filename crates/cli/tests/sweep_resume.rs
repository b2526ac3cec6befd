//! A sweep killed with SIGKILL midway resumes from its journal (`--resume`) to the same bytes
//! as an uninterrupted sweep, and leaves nothing but its output folder behind; a journal of
//! another sweep is refused, and a left-over journal needs `--resume` or `--fresh`.

mod common;

use common::case3_monte_carlo;
use spacearm_test_support::cli::stderr;
use spacearm_test_support::folder::{differences, snapshot};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// `runs` seeded Monte Carlo runs of Case 3 (`seed`), `duration` s each.
fn sweep_file(runs: usize, seed: u64, duration: f64) -> String {
    case3_monte_carlo(
        runs,
        seed,
        duration,
        r#"distribution = { kind = "log_uniform", low = 0.1, high = 2.0 }"#,
    )
}

/// `spacearm sweep FILE --out OUT -q --jobs 1 [extra...]`.
fn sweep(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["--jobs", "1"];
    args.extend_from_slice(extra);
    common::sweep(file, out, &args)
}

/// Names in a folder.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Complete run records in a journal (its lines after the header).
fn records(journal: &Path) -> usize {
    std::fs::read(journal)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count().saturating_sub(1))
        .unwrap_or(0)
}

/// Runs `spacearm COMMAND FILE --out OUT -q --jobs 1` and kills it (SIGKILL) once the journal
/// beside `out` holds at least `at_least` run records; returns how many it holds then. The
/// journal's records are the marker; the command's own end bounds the wait (no deadline: a
/// slow machine only waits longer).
fn kill_after_records(command: &str, file: &Path, out: &Path, at_least: usize) -> usize {
    let journal = spacearm_sim::sweep::Journal::path_for(out).unwrap();
    let mut child = Command::new(common::SPACEARM)
        .args([command, file.to_str().unwrap(), "--out"])
        .arg(out)
        .args(["-q", "--jobs", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    while records(&journal) < at_least {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the {command} ended before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    records(&journal)
}

#[test]
fn a_killed_sweep_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(&file, sweep_file(16, 5, 0.5)).unwrap();
    let reference = dir.path().join("reference");
    let r = sweep(&file, &reference, &[]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert_eq!(names(dir.path()), ["reference", "sweep.toml"]);

    // Start the same sweep elsewhere and kill it once its journal holds some runs.
    let work = dir.path().join("work");
    std::fs::create_dir(&work).unwrap();
    let out = work.join("out");
    let journal = work.join("out.journal");
    let done = kill_after_records("sweep", &file, &out, 3);
    assert!((3..16).contains(&done), "{done} of 16 runs journalled");
    assert!(!out.exists(), "no output before the sweep completes");

    // A record torn by the kill is ignored on reading.
    let mut bytes = std::fs::read(&journal).unwrap();
    bytes.extend_from_slice(br#"{"run":15,"status":"ok","err"#);
    std::fs::write(&journal, &bytes).unwrap();

    // Without --resume the journal stops a new sweep, and says what to do.
    let r = sweep(&file, &out, &[]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("out.journal") && e.contains("--resume") && e.contains("--fresh"),
        "{e}"
    );

    // Another sweep (another seed) may not resume this journal.
    let other = dir.path().join("other.toml");
    std::fs::write(&other, sweep_file(16, 6, 0.5)).unwrap();
    let r = sweep(&other, &out, &["--resume"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("another sweep"), "{}", stderr(&r));
    // Nor a shard of this one.
    let r = sweep(&file, &out, &["--resume", "--shard", "1/2"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("shard 1/2"), "{}", stderr(&r));
    assert_eq!(
        std::fs::read(&journal).unwrap(),
        bytes,
        "refusals leave the journal"
    );

    let r = sweep(&file, &out, &["--resume"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let got = snapshot(&out);
    let want = snapshot(&reference);
    let tables: Vec<&String> = got.keys().filter(|k| !k.starts_with("figures/")).collect();
    assert_eq!(
        tables,
        [
            "runs.csv",
            "runs.parquet",
            "spacearm-manifest.txt",
            "summary.csv",
            "summary.json"
        ]
    );
    assert!(got.contains_key("figures/box-rmse.svg"));
    let differ = differences(&got, &want);
    assert!(
        differ.is_empty(),
        "{differ:?} differ from the uninterrupted sweep's (or are missing)"
    );
    assert_eq!(names(&work), ["out"], "only the output folder is left");
}

#[test]
fn a_left_over_journal_needs_resume_or_fresh() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(&file, sweep_file(2, 5, 0.05)).unwrap();
    let out: PathBuf = dir.path().join("out");
    let journal = dir.path().join("out.journal");
    std::fs::write(&journal, "not a journal\n").unwrap();
    let r = sweep(&file, &out, &[]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("--fresh"), "{}", stderr(&r));
    let r = sweep(&file, &out, &["--resume"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("line 1"), "{}", stderr(&r));
    let r = sweep(&file, &out, &["--fresh"]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(!journal.exists());
    assert_eq!(
        std::fs::read_to_string(out.join("runs.csv"))
            .unwrap()
            .lines()
            .count(),
        3
    );
    // --resume with no journal runs the whole sweep.
    let again = dir.path().join("again");
    let r = sweep(&file, &again, &["--resume"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let differ = differences(&snapshot(&again), &snapshot(&out));
    assert!(
        differ.is_empty(),
        "{differ:?} differ after resuming a finished sweep"
    );
    assert_eq!(names(dir.path()), ["again", "out", "sweep.toml"]);
}

/// `spacearm tune FILE --out OUT -q [extra...]`.
fn tune(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "tune",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    common::spacearm(&args)
}

#[test]
fn a_tune_gives_the_same_bytes_on_one_or_two_threads_and_after_a_kill() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tune.toml");
    std::fs::write(&file, common::case3_tune(12, 4, 2)).unwrap();
    let reference = dir.path().join("reference");
    let r = tune(&file, &reference, &["--jobs", "1"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let want = snapshot(&reference);
    let files: Vec<&String> = want.keys().collect();
    assert_eq!(
        files,
        [
            "best.toml",
            "evaluations.csv",
            "evaluations.parquet",
            "figures/convergence.svg",
            "figures/gains.svg",
            "spacearm-manifest.txt",
            "summary.md",
            "validation.csv"
        ]
    );
    let two = dir.path().join("two");
    let r = tune(&file, &two, &["--jobs", "2"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let differ = differences(&snapshot(&two), &want);
    assert!(
        differ.is_empty(),
        "{differ:?} differ between --jobs 1 and 2"
    );

    // Kill a tune once its journal holds some runs (12 evaluations of 4 draws: 48 runs).
    let work = dir.path().join("work");
    std::fs::create_dir(&work).unwrap();
    let out = work.join("out");
    let done = kill_after_records("tune", &file, &out, 10);
    assert!((10..48).contains(&done), "{done} of 48 runs journalled");
    assert!(!out.exists(), "no output before the tune completes");

    let r = tune(&file, &out, &[]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(
        stderr(&r).contains("--resume") && stderr(&r).contains("--fresh"),
        "{}",
        stderr(&r)
    );
    // The tune file changed since the journal: refused.
    let changed = dir.path().join("changed.toml");
    std::fs::write(&changed, common::case3_tune(12, 4, 3)).unwrap();
    let r = tune(&changed, &out, &["--resume"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(
        stderr(&r).contains("not the journal of this tune"),
        "{}",
        stderr(&r)
    );

    let r = tune(&file, &out, &["--resume", "--jobs", "2"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let differ = differences(&snapshot(&out), &want);
    assert!(differ.is_empty(), "{differ:?} differ after the resume");
    assert_eq!(names(&work), ["out"], "only the output folder is left");

    // --fresh discards a left-over journal.
    let fresh = work.join("fresh");
    std::fs::write(work.join("fresh.journal"), "not a journal\n").unwrap();
    let r = tune(&file, &fresh, &["--fresh"]);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(differences(&snapshot(&fresh), &want).is_empty());
    assert_eq!(names(&work), ["fresh", "out"]);
}
