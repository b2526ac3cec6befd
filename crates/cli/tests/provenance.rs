//! The provenance of results: a result folder keeps a copy of the robot file it used and runs
//! again by itself, from any working directory, to the same bytes; a sweep's identity covers the
//! robot file's content, so shards or a journal of another version of the file are refused with
//! the file named; every journal and shard row carries a checksum and is checked against the
//! plan, so an edited or damaged row is refused with its file and line.

mod common;

use common::spacearm;
use spacearm_test_support::cli::{stderr, stdout};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `spacearm ARGS` run in the working directory `cwd`.
fn spacearm_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the spacearm binary runs")
}

/// Every file under a folder, by relative path, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        if e.path().is_dir() {
            for (inner, bytes) in files(&e.path()) {
                out.insert(format!("{name}/{inner}"), bytes);
            }
        } else {
            out.insert(name, std::fs::read(e.path()).unwrap());
        }
    }
    out
}

fn shipped_urdf() -> &'static str {
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    )
}

/// A folder `arm/` in `root` holding `arm.urdf` (the shipped 7-joint arm) and `arm.toml`, the
/// `spatial-open-loop` preset reading it (0.2 s); returns the scenario file.
fn arm_scenario(root: &Path) -> PathBuf {
    let dir = root.join("arm");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(shipped_urdf(), dir.join("arm.urdf")).unwrap();
    let shown = stdout(&spacearm(&["show", "spatial-open-loop"]));
    let text = shown
        .replace("shipped = \"satellite-7dof\"", "urdf = \"arm.urdf\"")
        .replace("duration = 10.0", "duration = 0.2")
        .replace("window = [5.0, 10.0]", "window = [0.0, 0.2]");
    assert_ne!(text, shown);
    let file = dir.join("arm.toml");
    std::fs::write(&file, text).unwrap();
    file
}

/// Changes the arm's base mass in `urdf` (another robot, same shape).
fn edit_robot(urdf: &Path) {
    let text = std::fs::read_to_string(urdf).unwrap();
    let edited = text.replacen("<mass value=\"", "<mass value=\"1", 1);
    assert_ne!(edited, text);
    std::fs::write(urdf, edited).unwrap();
}

/// Runs `scenario` (as given, from `cwd`) into `out` without plots, and the folder's own
/// `scenario.toml` from another working directory into a second folder; asserts that every
/// file of the two folders is byte for byte the same.
fn assert_reruns_bit_for_bit(cwd: &Path, scenario: &str, out: &Path, elsewhere: &Path) {
    let run = |cwd: &Path, source: &str, out: &Path| {
        let done = spacearm_in(
            cwd,
            &[
                "run",
                source,
                "--out",
                out.to_str().unwrap(),
                "--no-plots",
                "-q",
            ],
        );
        assert!(done.status.success(), "{source}: {}", stderr(&done));
    };
    run(cwd, scenario, out);
    let again = elsewhere.join("again");
    run(
        elsewhere,
        out.join("scenario.toml").to_str().unwrap(),
        &again,
    );
    let (a, b) = (files(out), files(&again));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same files"
    );
    for (name, bytes) in &a {
        assert!(
            *bytes == b[name],
            "{name} differs on the rerun of {scenario}"
        );
    }
}

#[test]
fn a_result_folder_keeps_its_robot_and_reruns_bit_for_bit_from_anywhere() {
    let root = tempfile::tempdir().unwrap();
    arm_scenario(root.path());
    let elsewhere = root.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    // The scenario named relative to the working directory (the robot relative to the
    // scenario's folder).
    let out = root.path().join("result");
    assert_reruns_bit_for_bit(root.path(), "arm/arm.toml", &out, &elsewhere);
    // The folder holds the robot's bytes and a record that names the copy, relative to itself.
    assert_eq!(
        std::fs::read(out.join("robot/arm.urdf")).unwrap(),
        std::fs::read(shipped_urdf()).unwrap()
    );
    let record = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(record.contains("urdf = \"robot/arm.urdf\""), "{record}");
    // The record does not depend on the original: it runs with the original gone.
    std::fs::remove_dir_all(root.path().join("arm")).unwrap();
    let third = root.path().join("third");
    let done = spacearm_in(
        &elsewhere,
        &[
            "run",
            out.join("scenario.toml").to_str().unwrap(),
            "--out",
            third.to_str().unwrap(),
            "--no-plots",
            "-q",
        ],
    );
    assert!(done.status.success(), "{}", stderr(&done));
    assert!(files(&third) == files(&out));

    // A planar preset's folder reruns bit for bit too (and keeps no robot file).
    let planar = root.path().join("planar-result");
    std::fs::write(root.path().join("short.toml"), {
        let shown = stdout(&spacearm(&["show", "case3"]));
        shown
            .replace("duration = 30.0", "duration = 0.3")
            .replace("window = [20.0, 30.0]", "window = [0.0, 0.3]")
    })
    .unwrap();
    assert_reruns_bit_for_bit(root.path(), "short.toml", &planar, &elsewhere);
    assert!(!planar.join("robot").exists());
}

/// A four-run grid over the arm scenario's duration, next to it.
fn arm_sweep(root: &Path) -> PathBuf {
    arm_scenario(root);
    let file = root.join("arm/sweep.toml");
    std::fs::write(
        &file,
        r#"
scenario = "arm.toml"
mode = "grid"

[set]
"metrics.window" = [0.0, 0.05]
"record.every" = 50

[[parameters]]
key = "sim.duration"
values = [0.05, 0.1, 0.15, 0.2]
"#,
    )
    .unwrap();
    file
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["--jobs", "1", "--no-plots"];
    args.extend_from_slice(extra);
    common::sweep(file, out, &args)
}

#[test]
fn editing_the_robot_between_shards_is_refused_naming_the_file() {
    let root = tempfile::tempdir().unwrap();
    let file = arm_sweep(root.path());
    let (a, b) = (root.path().join("a"), root.path().join("b"));
    let r = sweep(&file, &a, &["--shard", "1/2"]);
    assert!(r.status.success(), "{}", stderr(&r));
    edit_robot(&root.path().join("arm/arm.urdf"));
    let r = sweep(&file, &b, &["--shard", "2/2"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let merged = root.path().join("merged");
    let r = spacearm(&[
        "sweep-merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("not all of the same robot") && e.contains("arm/arm.urdf changed between them"),
        "{e}"
    );
    assert!(!merged.exists());
}

/// Runs shard 1/2 of the arm sweep and leaves its rows as the journal of a second, unfinished
/// run of that shard (`out2`); returns (sweep file, out2, its journal).
fn journal_of_shard(root: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let file = arm_sweep(root);
    let out = root.join("out");
    let r = sweep(&file, &out, &["--shard", "1/2"]);
    assert!(r.status.success(), "{}", stderr(&r));
    let out2 = root.join("out2");
    let journal = root.join("out2.journal");
    std::fs::copy(out.join("shard.jsonl"), &journal).unwrap();
    (file, out2, journal)
}

#[test]
fn resuming_after_editing_the_robot_is_refused_naming_the_file() {
    let root = tempfile::tempdir().unwrap();
    let (file, out2, journal) = journal_of_shard(root.path());
    edit_robot(&root.path().join("arm/arm.urdf"));
    let r = sweep(&file, &out2, &["--shard", "1/2", "--resume"]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let e = stderr(&r);
    assert!(
        e.contains("out2.journal was written before") && e.contains("arm/arm.urdf changed"),
        "{e}"
    );
    assert!(journal.exists() && !out2.exists());
}

#[test]
fn an_edited_or_damaged_journal_row_is_refused_with_its_file_and_line() {
    let root = tempfile::tempdir().unwrap();
    let (file, out2, journal) = journal_of_shard(root.path());
    let whole = std::fs::read_to_string(&journal).unwrap();
    let lines: Vec<&str> = whole.lines().collect();
    assert_eq!(lines.len(), 3, "a header and runs 0 and 2");
    let resume = || sweep(&file, &out2, &["--shard", "1/2", "--resume"]);
    let refused = |text: String, line: usize, why: &str| {
        std::fs::write(&journal, text).unwrap();
        let r = resume();
        assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
        let e = stderr(&r);
        assert!(
            e.contains(&format!("out2.journal: line {line}: ")) && e.contains(why),
            "{e}"
        );
        assert!(!out2.exists());
    };
    // A swept value edited (run 2 claims run 0's duration): its checksum no longer matches.
    let edited = whole.replacen("\"swept\":[\"0.15\"]", "\"swept\":[\"0.05\"]", 1);
    assert_ne!(edited, whole);
    refused(edited, 3, "run 2: the record does not match its checksum");
    // One byte flipped in a metric.
    let mut flipped = whole.clone().into_bytes();
    let at = lines[0].len() + 1 + lines[1].find("\"metrics\":[\"").unwrap() + 12;
    flipped[at] ^= 0x01;
    refused(String::from_utf8(flipped).unwrap(), 2, "run 0");
    // A row cut short in the middle of the file.
    let cut = format!(
        "{}\n{}\n{}\n",
        lines[0],
        &lines[1][..lines[1].len() / 2],
        lines[2]
    );
    refused(cut, 2, "not a run record");
    // A torn last row (a kill while writing it) is dropped, as the journal format says, and
    // the run is made again.
    let torn = format!(
        "{}\n{}\n{}",
        lines[0],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    std::fs::write(&journal, torn).unwrap();
    let r = resume();
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(!journal.exists());
    let shard = std::fs::read_to_string(out2.join("shard.jsonl")).unwrap();
    assert_eq!(shard, whole, "the resumed shard is the one run whole");
}
