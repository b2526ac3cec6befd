//! `--out` spelt with `.`, `..` or a trailing `/`, or naming an existing empty folder, is the
//! folder it names (or is refused) before anything is simulated, and so is one too long for the
//! file system; a write that fails after the simulation keeps the finished results in a folder
//! the message names.

mod common;

use common::spacearm;
use spacearm_test_support::cli::stderr;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

/// `run case3` for 0.2 s, without plots, into `out` (as given).
fn run_into(out: &str) -> std::process::Output {
    spacearm(&[
        "run",
        "case3",
        "--out",
        out,
        "--set",
        "sim.duration=0.2",
        "--set",
        "metrics.window=[0.0, 0.2]",
        "--no-plots",
        "-q",
    ])
}

fn assert_results_in(dir: &Path) {
    for file in [
        "summary.csv",
        "scenario.toml",
        "NFTSMC/timeseries.csv",
        "NFTSMC/metrics.json",
    ] {
        assert!(dir.join(file).is_file(), "{}: no {file}", dir.display());
    }
}

#[test]
fn out_spelt_with_dots_and_slashes_is_the_folder_it_names() {
    let root = tempfile::tempdir().unwrap();
    let at = |name: &str| root.path().join(name);
    std::fs::create_dir(at("empty")).unwrap();
    std::fs::create_dir(at("parent")).unwrap();
    for (given, folder) in [
        ("new/.", "new"),
        ("slash/", "slash"),
        ("empty/.", "empty"),
        ("parent/sub/..", "parent"),
        ("dots/./.", "dots"),
    ] {
        let out = run_into(at(given).to_str().unwrap());
        assert!(out.status.success(), "{given}: {}", stderr(&out));
        assert_results_in(&at(folder));
    }
    // Nothing else was made beside them (no staging folder, no `sub`).
    let mut names: Vec<String> = std::fs::read_dir(root.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["dots", "empty", "new", "parent", "slash"]);
    assert!(!at("parent/sub").exists());
    // A sweep's tables and journal go to the folder it names too.
    let file = at("sweep.toml");
    std::fs::write(
        &file,
        "scenario = \"case3\"\nmode = \"grid\"\n[set]\n\"sim.duration\" = 0.1\n\
         \"metrics.window\" = [0.0, 0.1]\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.7, 0.8]\n",
    )
    .unwrap();
    let out = common::sweep(&file, &at("tables/."), &["--no-plots"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(at("tables/runs.csv").is_file() && !at("tables.journal").exists());
    // The current directory spelt any way is refused before anything runs (exit 2).
    let cwd = std::env::current_dir().unwrap();
    for given in [".", "./", "./."] {
        let out = run_into(given);
        assert_eq!(out.status.code(), Some(2), "{given}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("current directory"),
            "{}",
            stderr(&out)
        );
    }
    let sub = cwd.join("src/..");
    let out = run_into(sub.to_str().unwrap());
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

/// The folder the message says the results were kept in.
fn kept_folder(message: &str) -> std::path::PathBuf {
    let after = message
        .split("the finished results were kept in ")
        .nth(1)
        .and_then(|m| m.split(" because they could not be written to ").next())
        .unwrap_or_else(|| panic!("no kept folder named: {message}"));
    std::path::PathBuf::from(after)
}

#[test]
fn results_that_cannot_be_put_in_place_are_kept_where_the_message_says() {
    let root = tempfile::tempdir().unwrap();
    // (A folder name the file system takes but not with the staging folder's name around it
    // once failed here after the run; it is now refused before: the test below.)
    // A file put where the results go while the run simulates.
    let out_dir = root.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .args([
            "run",
            "case3",
            "--out",
            out_dir.to_str().unwrap(),
            "--no-plots",
        ])
        .args([
            "--set",
            "sim.duration=3",
            "--set",
            "metrics.window=[0.0, 3.0]",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The first line is printed once `--out` was checked, as the simulation starts.
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("running `case3`"), "{first}");
    std::fs::write(&out_dir, "in the way").unwrap();
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(1));
    let e = String::from_utf8_lossy(&done.stderr).into_owned();
    assert!(e.contains("it is a file, not a folder"), "{e}");
    assert_eq!(std::fs::read_to_string(&out_dir).unwrap(), "in the way");
    let kept = kept_folder(&e);
    assert_results_in(&kept);
    std::fs::remove_dir_all(&kept).unwrap();
}

/// `args` with `{out}` replaced by `out`, run from `cwd`.
fn run_with_out(cwd: &Path, args: &[&str], out: &str) -> std::process::Output {
    let args: Vec<String> = args.iter().map(|a| a.replace("{out}", out)).collect();
    spacearm_test_support::cli::run(common::SPACEARM, &args, Some(cwd), &[])
}

#[test]
fn too_long_an_out_is_refused_before_anything_is_simulated() {
    let root = tempfile::tempdir().unwrap();
    let sweep = root.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        "scenario = \"case3\"\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.5, 0.8]\n",
    )
    .unwrap();
    let sweep = sweep.to_str().unwrap();
    // A run of 1000 s, a sweep, the report and an FMU: each would take long or write at once.
    let commands: [&[&str]; 4] = [
        &[
            "run",
            "case3",
            "--set",
            "sim.duration=1000",
            "--out",
            "{out}",
        ],
        &["sweep", sweep, "--no-plots", "--out", "{out}"],
        &["reproduce", "--out", "{out}"],
        &["export", "fmu", "case3", "--plant", "--out", "{out}"],
    ];
    let name = "n".repeat(240);
    let long_path = format!("{}/leaf", vec!["d".repeat(200); 20].join("/"));
    let cases = [
        (name.clone(), "its name is 240 bytes, over the 239"),
        (
            format!("{}/out", "x".repeat(256)),
            "a name of 256 bytes, over the file system's limit of 255",
        ),
        (long_path, "over the 3840 a result folder's path may have"),
    ];
    for args in commands {
        for (out, needle) in &cases {
            let r = run_with_out(root.path(), args, out);
            let e = stderr(&r);
            assert_eq!(r.status.code(), Some(2), "{args:?}: {e}");
            assert!(e.contains("--out") && e.contains(needle), "{args:?}: {e}");
            // The path is named, shortened when it is long.
            assert!(e.contains(&out[..20]), "{args:?}: {e}");
            assert!(e.len() < 2000, "{} bytes", e.len());
            assert!(r.stdout.is_empty(), "{args:?}: began work");
        }
    }
    // Nothing was made: the root holds what the test put there.
    let mut left: Vec<_> = std::fs::read_dir(root.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["sweep.toml"]);
    // A name at the limit is a folder of its own; one byte more is refused.
    assert!(spacearm_sim::output::target_path(Path::new(&"n".repeat(239))).is_ok());
    assert!(spacearm_sim::output::target_path(Path::new(&name)).is_err());
}
