//! Adversarial inputs, table-driven: data loss, runaway sizes, silent acceptance, lost
//! keys, unsafe names, debris and late failures. Every case runs the real binary in a fresh
//! folder and asserts the exit status, that the message names the key path or the limit, that
//! nothing outside `--out` changed (a refused case: nothing at all) and that no staging folder
//! is left.

mod common;

use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use spacearm_test_support::cli::{stderr, stdout};
use spacearm_test_support::folder::snapshot_all;

/// One case: files to lay out, commands to run first, the command, and what must hold.
struct Case {
    name: String,
    /// (relative path, contents); a path ending in `/` is an empty folder.
    files: Vec<(String, String)>,
    /// Commands run (and required to succeed) before the case, e.g. an earlier result.
    before: Vec<Vec<String>>,
    args: Vec<String>,
    status: i32,
    /// Texts the message (stderr, or stdout on success) must contain: key paths, limits.
    needles: Vec<String>,
    /// The `--out` folder, relative; files under it may change on success.
    out: Option<String>,
    /// A refusal that must come before any simulation: the case fails (and its command is
    /// stopped) as soon as the command shows it began simulating.
    before_any_work: bool,
}

fn case(name: &str, args: &[&str], status: i32, needles: &[&str]) -> Case {
    let out = args
        .iter()
        .position(|a| *a == "--out")
        .map(|i| args[i + 1].to_string());
    Case {
        name: name.to_string(),
        files: Vec::new(),
        before: Vec::new(),
        args: args.iter().map(|s| s.to_string()).collect(),
        status,
        needles: needles.iter().map(|s| s.to_string()).collect(),
        out,
        before_any_work: false,
    }
}

impl Case {
    fn file(mut self, path: &str, text: &str) -> Self {
        self.files.push((path.to_string(), text.to_string()));
        self
    }
    fn before(mut self, args: &[&str]) -> Self {
        self.before
            .push(args.iter().map(|s| s.to_string()).collect());
        self
    }
    fn before_any_work(mut self) -> Self {
        self.before_any_work = true;
        self
    }
}

/// A short scenario file, broken by each case in one place.
const SCENARIO: &str = r#"
name = "adversarial"
[sim]
duration = 0.05
[[controllers]]
label = "NFTSMC"
kind = "nftsmc"
[[controllers]]
label = "NFTSMC-WNN"
kind = "nftsmc_wnn"
"#;

const SHORT: &str = "sim.duration=0.05";

fn sweep_file(body: &str) -> String {
    format!("scenario = \"case3\"\n[set]\n\"sim.duration\" = 0.05\n{body}")
}

/// The binary run from `dir` with `args`, to completion.
fn run(dir: &Path, args: &[String]) -> Output {
    spacearm_test_support::cli::run(common::SPACEARM, args, Some(dir), &[])
}

/// The line `spacearm run` prints (without `-q`) just before it starts simulating.
const SIMULATING: &str = "running `";

/// Whether a command running in `dir` has begun its work: `spacearm run` printed
/// [`SIMULATING`], or a sweep started its journal (`<out>.journal`, made before its first run).
fn began_work(stdout: &[u8], dir: &Path) -> bool {
    String::from_utf8_lossy(stdout).contains(SIMULATING)
        || snapshot_all(dir).keys().any(|p| p.ends_with(".journal"))
}

/// Collects everything a pipe gives, as it comes.
fn collect(mut pipe: impl Read + Send + 'static) -> (Arc<Mutex<Vec<u8>>>, JoinHandle<()>) {
    let buffer = Arc::new(Mutex::new(Vec::new()));
    let sink = Arc::clone(&buffer);
    let reader = std::thread::spawn(move || {
        let mut chunk = [0u8; 4096];
        while let Ok(n) = pipe.read(&mut chunk) {
            if n == 0 {
                break;
            }
            sink.lock().unwrap().extend_from_slice(&chunk[..n]);
        }
    });
    (buffer, reader)
}

/// Runs a command that must refuse before any work: watches it, and stops it the moment it
/// shows it began (`true` with its output then). The command's own end bounds the wait.
fn run_refusal(dir: &Path, args: &[String]) -> (Output, bool) {
    let mut child = Command::new(common::SPACEARM)
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the spacearm binary runs");
    let (stdout, out_reader) = collect(child.stdout.take().unwrap());
    let (stderr, err_reader) = collect(child.stderr.take().unwrap());
    let mut began = false;
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if began_work(&stdout.lock().unwrap(), dir) {
            began = true;
            child.kill().unwrap();
            break child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(1));
    };
    out_reader.join().unwrap();
    err_reader.join().unwrap();
    let output = Output {
        status,
        stdout: stdout.lock().unwrap().clone(),
        stderr: stderr.lock().unwrap().clone(),
    };
    (output, began)
}

fn is_staging(name: &str) -> bool {
    name.contains(".partial-") || name.contains(".old-") || name.contains(".spacearm-probe-")
}

/// Runs one case; `Err` says what did not hold.
fn check(c: &Case) -> Result<(), String> {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("work");
    std::fs::create_dir(&root).unwrap();
    for (path, text) in &c.files {
        let p = root.join(path);
        if path.ends_with('/') {
            std::fs::create_dir_all(&p).unwrap();
            continue;
        }
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        if let Some(target) = text.strip_prefix("symlink:") {
            std::os::unix::fs::symlink(target, &p).unwrap();
        } else {
            std::fs::write(&p, text).unwrap();
        }
    }
    for args in &c.before {
        let out = run(&root, args);
        if out.status.code() != Some(0) {
            return Err(format!("setup {args:?} failed: {}", stderr(&out)));
        }
    }
    let before = snapshot_all(tmp.path());
    let mut problems = Vec::new();
    let out = if c.before_any_work {
        let (out, began) = run_refusal(&root, &c.args);
        if began {
            problems.push("it began simulating before refusing (stopped)".to_string());
        }
        out
    } else {
        run(&root, &c.args)
    };
    let after = snapshot_all(tmp.path());
    let message = format!("{}{}", stderr(&out), stdout(&out));
    if out.status.code() != Some(c.status) {
        problems.push(format!(
            "exit status {:?}, expected {}",
            out.status.code(),
            c.status
        ));
    }
    for needle in &c.needles {
        if !message.contains(needle.as_str()) {
            problems.push(format!("the message does not contain {needle:?}"));
        }
    }
    if message.len() > 4000 {
        problems.push(format!("the message has {} bytes", message.len()));
    }
    let out_prefix = c.out.as_ref().map(|o| {
        let o = o.trim_end_matches('/');
        format!("work/{o}/")
    });
    let may_change = |path: &str| {
        c.status != 2
            && out_prefix
                .as_ref()
                .is_some_and(|p| path.starts_with(p.as_str()) || format!("{path}/") == *p)
    };
    for (path, bytes) in &before {
        if !may_change(path) && after.get(path) != Some(bytes) {
            problems.push(format!("{path} changed or disappeared"));
        }
    }
    for path in after.keys() {
        if is_staging(path) {
            problems.push(format!("staging folder left: {path}"));
        } else if !before.contains_key(path) && !may_change(path) {
            problems.push(format!("{path} was created outside --out"));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}: {}\n  args {:?}\n  message: {}",
            c.name,
            problems.join("; "),
            c.args,
            message.chars().take(600).collect::<String>()
        ))
    }
}

fn output_folder_cases() -> Vec<Case> {
    let manifest = |files: &[&str]| {
        let mut t = String::from("# Written by spacearm\n");
        for f in files {
            t.push_str(f);
            t.push('\n');
        }
        t
    };
    vec![
        case(
            "a scenario file inside --out",
            &["run", "R/my.toml", "--out", "R", "--no-plots", "-q"],
            2,
            &["refusing to replace R", "R/my.toml"],
        )
        .file("R/my.toml", SCENARIO),
        case(
            "a scenario file inside a folder with an earlier result",
            &["run", "R/my.toml", "--out", "R", "--no-plots", "-q"],
            2,
            &["R/my.toml"],
        )
        .file("R/my.toml", SCENARIO)
        .file("R/summary.csv", "label\n")
        .file(
            "R/spacearm-manifest.txt",
            &manifest(&["summary.csv", "my.toml"]),
        ),
        case(
            "a folder of the user's notes",
            &["run", "case3", "--out", "notes", "--set", SHORT, "-q"],
            2,
            &["refusing to replace notes", "thesis.tex"],
        )
        .file("notes/thesis.tex", "precious"),
        case(
            "--out .",
            &["run", "case3", "--out", ".", "--set", SHORT, "-q"],
            2,
            &["refusing to replace .", "current directory"],
        ),
        case(
            "--out ./",
            &["run", "case3", "--out", "./", "--set", SHORT, "-q"],
            2,
            &["current directory"],
        ),
        case(
            "--out sub/.. (the current directory)",
            &["run", "case3", "--out", "sub/..", "--set", SHORT, "-q"],
            2,
            &["current directory"],
        )
        .file("sub/", ""),
        case(
            "--out .. (a parent of the current directory)",
            &["run", "case3", "--out", "..", "--set", SHORT, "-q"],
            2,
            &["one of its parents"],
        ),
        case(
            "--out a file",
            &["run", "case3", "--out", "f.txt", "--set", SHORT, "-q"],
            2,
            &["refusing to replace f.txt", "is a file"],
        )
        .file("f.txt", "keep"),
        case(
            "--out below a file",
            &["run", "case3", "--out", "f.txt/out", "--set", SHORT, "-q"],
            2,
            &["f.txt is a file"],
        )
        .file("f.txt", "keep"),
        case(
            "--out the scenario file itself",
            &["run", "my.toml", "--out", "my.toml", "-q"],
            2,
            &["my.toml"],
        )
        .file("my.toml", SCENARIO),
        case(
            "--out a parent of the scenario file, by a longer path",
            &["run", "a/b/my.toml", "--out", "a/./b/../", "-q"],
            2,
            &["a/b/my.toml"],
        )
        .file("a/b/my.toml", SCENARIO),
        case(
            "a result folder where the user added a file",
            &[
                "run",
                "case3",
                "--out",
                "R",
                "--set",
                SHORT,
                "--no-plots",
                "-q",
            ],
            2,
            &["mine.txt", "not in its spacearm-manifest.txt"],
        )
        .file("R/summary.csv", "x")
        .file("R/spacearm-manifest.txt", &manifest(&["summary.csv"]))
        .file("R/mine.txt", "precious"),
        case(
            "a user file deep inside a result folder",
            &[
                "run",
                "case3",
                "--out",
                "R",
                "--set",
                SHORT,
                "--no-plots",
                "-q",
            ],
            2,
            &["NFTSMC/deep/x.dat"],
        )
        .file("R/summary.csv", "x")
        .file("R/spacearm-manifest.txt", &manifest(&["summary.csv"]))
        .file("R/NFTSMC/deep/x.dat", "precious"),
        case(
            "a result folder of an older spacearm (no manifest)",
            &["run", "case3", "--out", "R", "--set", SHORT, "-q"],
            2,
            &["holds summary.csv but no spacearm-manifest.txt"],
        )
        .file("R/summary.csv", "x")
        .file("R/scenario.toml", "name = \"x\""),
        case(
            "a symbolic link inside --out",
            &["run", "case3", "--out", "R", "--set", SHORT, "-q"],
            2,
            &["link"],
        )
        .file("R/summary.csv", "x")
        .file("R/spacearm-manifest.txt", &manifest(&["summary.csv"]))
        .file("R/link", "symlink:../elsewhere"),
        case(
            "--out a symbolic link to a folder",
            &["run", "case3", "--out", "L", "--set", SHORT, "-q"],
            2,
            &["symbolic link"],
        )
        .file("target/", "")
        .file("L", "symlink:target"),
        case(
            "an earlier result is replaced",
            &[
                "run",
                "case3",
                "--out",
                "R",
                "--set",
                SHORT,
                "--no-plots",
                "-q",
            ],
            0,
            &[],
        )
        .before(&["run", "case3", "--out", "R", "--set", SHORT, "-q"]),
        case(
            "an empty folder is used",
            &[
                "run",
                "case3",
                "--out",
                "E",
                "--set",
                SHORT,
                "--no-plots",
                "-q",
            ],
            0,
            &[],
        )
        .file("E/", ""),
        case(
            "a sweep into the folder of its own sweep file",
            &["sweep", "S/sweep.toml", "--out", "S", "-q"],
            2,
            &["S/sweep.toml"],
        )
        .file(
            "S/sweep.toml",
            &sweep_file("[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n"),
        ),
        case(
            "a sweep into a folder of user files",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["refusing to replace S", "data.csv"],
        )
        .file(
            "sweep.toml",
            &sweep_file("[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n"),
        )
        .file("S/data.csv", "precious"),
        case(
            "sweep --out .",
            &["sweep", "sweep.toml", "--out", ".", "-q"],
            2,
            &["--out"],
        )
        .file(
            "sweep.toml",
            &sweep_file("[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n"),
        ),
        case(
            "reproduce --out . is refused before running",
            &["reproduce", "--out", ".", "--duration", "0.05", "-q"],
            2,
            &["current directory"],
        ),
        case(
            "reproduce into a folder of user files",
            &["reproduce", "--out", "rep", "--duration", "0.05", "-q"],
            2,
            &["paper.pdf"],
        )
        .file("rep/paper.pdf", "precious"),
    ]
}

fn limit_cases() -> Vec<Case> {
    // One argument may hold at most 128 kB: 20000 entries on the command line; 200000 in a file
    // (1.0 MB, under the 1 MiB limit on scenario files; 250000 pass it).
    let long_list: String = format!(
        "[{}]",
        (0..20_000).map(|_| "1.0").collect::<Vec<_>>().join(",")
    );
    let list_file = |n: usize| {
        format!(
            "[robot]\npreset = \"paper\"\nmasses = [{}]\n",
            (0..n).map(|_| "1.0").collect::<Vec<_>>().join(", ")
        )
    };
    let long_syntax = format!(
        "[robot]\nmasses = [{},,]\n",
        (0..100_000).map(|_| "1.0").collect::<Vec<_>>().join(", ")
    );
    vec![
        case(
            "sim.duration = 1e9 is refused at check",
            &["check", "case3", "--set", "sim.duration=1e9"],
            2,
            &["sim.duration", "sim.limits.samples = 1e9", "1e13 steps"],
        ),
        case(
            "sim.duration = 1e9 is refused by run before --out is made",
            &["run", "case3", "--set", "sim.duration=1e9", "--out", "o"],
            2,
            &["sim.duration", "sim.limits.samples"],
        ),
        case(
            "a tiny dt",
            &["check", "case3", "--set", "sim.dt=1e-12", "--set", "sim.control_period=1e-12"],
            2,
            &["sim.duration", "sim.limits.samples"],
        ),
        case(
            "a record over 2 GiB",
            &["check", "case3", "--set", "sim.duration=1e5"],
            2,
            &["record.every", "sim.limits.record_bytes = 2 GiB", "59.6 GiB"],
        ),
        case(
            "a record over 2 GiB in a sweep's [set]",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["record.every", "sim.limits.record_bytes"],
        )
        .file(
            "sweep.toml",
            "scenario = \"case3\"\n[set]\n\"sim.duration\" = 1e5\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n",
        ),
        case(
            "raised limits are accepted",
            &[
                "check",
                "case3",
                "--set",
                "sim.duration=2e5",
                "--set",
                "sim.limits.samples=2e9",
                "--set",
                "record.every=1000000",
            ],
            0,
            &["is valid"],
        ),
        case(
            "a limit of 0",
            &["check", "case3", "--set", "sim.limits.samples=0"],
            2,
            &["sim.limits.samples"],
        ),
        case(
            "a negative limit",
            &["check", "case3", "--set", "sim.limits.record_bytes=-1"],
            2,
            &["sim.limits.record_bytes"],
        ),
        case(
            "an unknown limit",
            &["check", "case3", "--set", "sim.limits.runs=5"],
            2,
            &["runs", "sim.limits"],
        ),
        case(
            "a grid of a million runs",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["1000000 runs", "nominal.kappa", "--max-runs = 100000"],
        )
        .file(
            "sweep.toml",
            &sweep_file(
                "[[parameters]]\nkey = \"nominal.kappa\"\nrange = { start = 0.5, stop = 1.0, steps = 1000 }\n\
                 [[parameters]]\nkey = \"controllers.*.reaching.eps\"\nrange = { start = 0.1, stop = 1.0, steps = 1000 }\n",
            ),
        ),
        case(
            "a grid whose size overflows",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["more than 2^64", "--max-runs"],
        )
        .file(
            "sweep.toml",
            &sweep_file(
                "[[parameters]]\nkey = \"nominal.kappa\"\nrange = { start = 0.5, stop = 1.0, steps = 18446744073709551615 }\n\
                 [[parameters]]\nkey = \"sim.dt\"\nrange = { start = 0.5, stop = 1.0, steps = 18446744073709551615 }\n",
            ),
        ),
        case(
            "a Monte Carlo sweep of 200000 runs",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["runs = 200000", "--max-runs = 100000"],
        )
        .file(
            "sweep.toml",
            &sweep_file(
                "mode = \"monte_carlo\"\nruns = 200000\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n",
            )
            .replace("[set]\n\"sim.duration\" = 0.05\nmode = \"monte_carlo\"\nruns = 200000\n", "mode = \"monte_carlo\"\nruns = 200000\n[set]\n\"sim.duration\" = 0.05\n"),
        ),
        case(
            "a Monte Carlo sweep of 2 million runs",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["runs = 2000000"],
        )
        .file(
            "sweep.toml",
            "scenario = \"case3\"\nmode = \"monte_carlo\"\nruns = 2000000\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n",
        ),
        case(
            "a 200000-entry list in a file is not echoed",
            &["check", "masses.toml"],
            2,
            &["robot.masses", "(200000 values)"],
        )
        .file("masses.toml", &list_file(200_000)),
        case(
            "a file past the size limit is refused before it is parsed",
            &["check", "masses.toml"],
            2,
            &[
                "masses.toml is 1250035 bytes",
                "read up to 1048576 bytes",
                "SPACEARM_SCENARIO_MAX_BYTES",
            ],
        )
        .file("masses.toml", &list_file(250_000)),
        case(
            "a 20000-entry list on the command line is not echoed",
            &["check", "case3", "--set", &format!("robot.masses={long_list}")],
            2,
            &["robot.masses", "(20000 values)"],
        ),
        case(
            "a long list in a per-coordinate value",
            &["check", "case3", "--set", &format!("initial.q={long_list}")],
            2,
            &["initial.q", "(20000 values)"],
        ),
        case(
            "a syntax error on a 500 kB line is not echoed",
            &["check", "long.toml"],
            2,
            &["extra comma", "characters)"],
        )
        .file("long.toml", &long_syntax),
        case(
            "a long string value is not echoed",
            &[
                "check",
                "case3",
                "--set",
                &format!("controllers[0].kind=\"{}\"", "k".repeat(50_000)),
            ],
            2,
            &["controllers.NFTSMC.kind", "characters)"],
        ),
    ]
}

fn acceptance_cases() -> Vec<Case> {
    let mut cases = vec![
        case(
            "an empty step in a key",
            &["check", "case3", "--set", "sim..duration=0.05"],
            2,
            &["key `sim..duration`"],
        ),
        case(
            "a trailing dot",
            &["check", "case3", "--set", "sim.duration.=0.05"],
            2,
            &["key `sim.duration.`"],
        ),
        case(
            "a misspelled swept key",
            &["sweep", "sweep.toml", "--out", "S", "-q"],
            2,
            &["nominal.kapa"],
        )
        .file(
            "sweep.toml",
            &sweep_file("[[parameters]]\nkey = \"nominal.kapa\"\nvalues = [0.8, 0.9]\n"),
        ),
        case(
            "robot.masses[0]=35 on case3 is applied",
            &["show", "case3", "--set", "robot.masses[0]=35"],
            0,
            &["masses = [35.0, 4.0, 3.0]"],
        ),
        case(
            "robot.com_offsets[2]=0.4 is applied",
            &["show", "case3", "--set", "robot.com_offsets[2]=0.4"],
            0,
            &["com_offsets = [0.0, 0.5, 0.4]"],
        ),
        case(
            "initial.q[1]=1.5 broadcasts the rest",
            &["show", "case3", "--set", "initial.q[1]=1.5"],
            0,
            &["q = [2.0, 1.5, 2.0]"],
        ),
        case(
            "an index past the robot's bodies",
            &["check", "case3", "--set", "robot.masses[9]=1"],
            2,
            &["key `robot.masses[9]`", "out of range"],
        ),
        case(
            "an index into a list that does not exist",
            &["check", "case3", "--set", "sim.nothing[0]=1"],
            2,
            &["key `sim.nothing`"],
        ),
        case(
            "an index into a table",
            &["check", "case3", "--set", "sim[0]=1"],
            2,
            &["key `sim[0]`"],
        ),
        case(
            "run with robot.masses[0]=35 on a scenario file",
            &[
                "run",
                "my.toml",
                "--set",
                "robot.masses[0]=35",
                "--out",
                "o",
                "--no-plots",
                "-q",
            ],
            0,
            &[],
        )
        .file("my.toml", SCENARIO),
    ];
    for preset in [
        "case1",
        "case1-hosmc",
        "case1-params",
        "case2",
        "case3",
        "case4",
        "open-loop",
    ] {
        cases.push(case(
            &format!("robot.masses[0]=35 on {preset}"),
            &["check", preset, "--set", "robot.masses[0]=35"],
            0,
            &["is valid"],
        ));
    }
    cases
}

fn key_cases() -> Vec<Case> {
    let set = |name: &str, key: &str, needles: &[&str]| {
        case(name, &["check", "case3", "--set", key], 2, needles)
    };
    vec![
        set(
            "an unknown boundary kind",
            "controllers[0].reaching.boundary.kind=bogus",
            &["controllers.NFTSMC.reaching.boundary.kind", "bogus"],
        ),
        set(
            "WNN centres of the wrong length",
            "controllers[1].wnn.centres=[1,2,3,4,5,6,7]",
            &["controllers.NFTSMC-WNN.wnn.centres", "invalid length"],
        ),
        set(
            "a WNN centre that is not a number",
            "controllers[1].wnn.centres=[1,\"a\"]",
            &["controllers.NFTSMC-WNN.wnn.centres[1]"],
        ),
        set(
            "an unknown WNN key",
            "controllers[1].wnn.bogus=1",
            &["controllers.NFTSMC-WNN.wnn.bogus"],
        ),
        set(
            "a reaching eps as text",
            "controllers[1].reaching.eps=\"x\"",
            &["controllers.NFTSMC-WNN.reaching.eps"],
        ),
        set(
            "an unknown key in a controller's initial state",
            "controllers[1].initial.bogus=1",
            &["controllers.NFTSMC-WNN.initial.bogus"],
        ),
        set(
            "a kind that is a number",
            "controllers[1].kind=3",
            &["controllers.NFTSMC-WNN.kind"],
        ),
        set(
            "an unknown kind",
            "controllers[0].kind=\"pid\"",
            &["controllers.NFTSMC.kind", "nftsmc"],
        ),
        set(
            "a label that is a number",
            "controllers[0].label=3",
            &["controllers[].label"],
        ),
        set(
            "an unknown surface key",
            "controllers[0].surface.bogus=1",
            &["controllers.NFTSMC.surface.bogus"],
        ),
        set(
            "a reaching table with a kind",
            "controllers[0].reaching={kind=\"bogus\"}",
            &["controllers.NFTSMC.reaching.kind"],
        ),
        set(
            "an unknown top-level controller key",
            "controllers[0].bogus.x=1",
            &["controllers.NFTSMC.bogus"],
        ),
        set(
            "a negative WNN learning rate",
            "controllers[1].wnn.learning_rate=-1",
            &["controllers[1].wnn.learning_rate"],
        ),
        case(
            "a nested error in a scenario file",
            &["check", "my.toml"],
            2,
            &["controllers.NFTSMC.reaching.boundary.kind"],
        )
        .file(
            "my.toml",
            &SCENARIO.replace(
                "kind = \"nftsmc\"\n",
                "kind = \"nftsmc\"\nreaching = { boundary = { kind = \"cube\" } }\n",
            ),
        ),
        case(
            "a nested error under a label with spaces",
            &["check", "my.toml"],
            2,
            &["controllers[label = \"my controller\"].wnn.dilation"],
        )
        .file(
            "my.toml",
            &SCENARIO.replace(
                "label = \"NFTSMC-WNN\"\nkind = \"nftsmc_wnn\"\n",
                "label = \"my controller\"\nkind = \"nftsmc_wnn\"\nwnn = { dilation = \"two\" }\n",
            ),
        ),
    ]
}

fn name_cases() -> Vec<Case> {
    let label = |name: &str, value: &str, needles: &[&str]| {
        case(
            name,
            &[
                "check",
                "case3",
                "--set",
                &format!("controllers[0].label={value}"),
            ],
            2,
            needles,
        )
    };
    vec![
        label(
            "a label `plots`",
            "\"plots\"",
            &["controllers[0].label", "plots"],
        ),
        label("a label `PLOTS`", "\"PLOTS\"", &["controllers[0].label"]),
        label(
            "a label `summary.csv`",
            "\"summary.csv\"",
            &["controllers[0].label"],
        ),
        label(
            "a label `scenario.toml`",
            "\"Scenario.TOML\"",
            &["controllers[0].label"],
        ),
        label(
            "a label naming the manifest",
            "\"spacearm-manifest.txt\"",
            &["controllers[0].label"],
        ),
        label(
            "a label with BEL",
            "\"a\\u0007b\"",
            &["controllers[0].label", "U+0007"],
        ),
        label(
            "a label with NUL",
            "\"a\\u0000b\"",
            &["controllers[0].label", "U+0000"],
        ),
        label(
            "a label with a newline",
            "\"a\\nb\"",
            &["controllers[0].label", "U+000A"],
        ),
        label(
            "a label with a tab",
            "\"a\\tb\"",
            &["controllers[0].label", "U+0009"],
        ),
        label(
            "a label with ESC",
            "\"\\u001b[31mred\"",
            &["controllers[0].label", "U+001B"],
        ),
        label(
            "a label whose folder clashes with the other's",
            "\"nftsmc-wnn\"",
            &["controllers[1].label"],
        ),
        case(
            "a label that climbs out stays inside --out",
            &[
                "run",
                "case3",
                "--set",
                SHORT,
                "--set",
                "controllers[0].label=\"../../escape\"",
                "--out",
                "o",
                "-q",
            ],
            0,
            &[],
        ),
        case(
            "a label with markup and quotes",
            &[
                "run",
                "case3",
                "--set",
                SHORT,
                "--set",
                "controllers[0].label=\"<b>&\\\"x\\\",y</b>\"",
                "--out",
                "o",
                "-q",
            ],
            0,
            &[],
        ),
    ]
}

fn late_failure_cases() -> Vec<Case> {
    vec![
        case(
            "an invalid scenario leaves no --out",
            &["run", "case3", "--set", "sim.dt=-1", "--out", "o"],
            2,
            &["sim.dt"],
        ),
        case(
            "a 1000 s run into a file is refused at once",
            &["run", "case3", "--set", "sim.duration=1000", "--out", "f.txt/x"],
            2,
            &["f.txt is a file"],
        )
        .file("f.txt", "keep")
        .before_any_work(),
        case(
            "a 1000 s run into a user folder is refused at once",
            &["run", "case3", "--set", "sim.duration=1000", "--out", "notes"],
            2,
            &["notes.md"],
        )
        .file("notes/notes.md", "keep")
        .before_any_work(),
        case(
            "a sweep into a file is refused before it runs",
            &["sweep", "sweep.toml", "--out", "f.txt", "-q"],
            2,
            &["is a file"],
        )
        .file(
            "sweep.toml",
            "scenario = \"case3\"\n[set]\n\"sim.duration\" = 1000\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8, 0.9]\n",
        )
        .file("f.txt", "keep")
        .before_any_work(),
        case(
            "sweep-merge into the folder of a shard",
            &["sweep-merge", "sh/1", "--out", "sh", "-q"],
            2,
            &["sh/1"],
        )
        .before(&[
            "sweep",
            "sweep.toml",
            "--shard",
            "1/1",
            "--out",
            "sh/1",
            "-q",
        ])
        .file(
            "sweep.toml",
            &sweep_file("[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.8]\n"),
        ),
    ]
}

fn all_cases() -> Vec<Case> {
    let mut cases = output_folder_cases();
    cases.extend(limit_cases());
    cases.extend(acceptance_cases());
    cases.extend(key_cases());
    cases.extend(name_cases());
    cases.extend(late_failure_cases());
    cases
}

#[test]
fn adversarial_inputs_fail_safely_and_name_the_key() {
    let cases = all_cases();
    assert!(cases.len() >= 60, "{} cases", cases.len());
    // The 1000 s runs and sweep among them are watched: they must refuse before simulating.
    assert_eq!(cases.iter().filter(|c| c.before_any_work).count(), 3);
    let failures: Vec<String> = cases.iter().filter_map(|c| check(c).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// Sends `signal` (`INT`, `TERM`, `STOP`, `CONT`) to a child.
fn send(child: &std::process::Child, signal: &str) {
    let pid = child.id().to_string();
    let status = Command::new("kill")
        .args([&format!("-{signal}"), pid.as_str()])
        .status()
        .unwrap();
    assert!(status.success(), "kill -{signal} {pid}");
}

/// The child's state letter from /proc (`T` once stopped), or `None` once it is gone.
fn process_state(child: &std::process::Child) -> Option<char> {
    let stat = std::fs::read_to_string(format!("/proc/{}/stat", child.id())).ok()?;
    // `pid (name) S ...`: the state follows the last `)`.
    stat.rsplit_once(')')?.1.trim_start().chars().next()
}

/// Stops the child (SIGSTOP) and waits until it is stopped; `false` if it ended first.
fn freeze(child: &mut std::process::Child) -> bool {
    send(child, "STOP");
    loop {
        match process_state(child) {
            Some('T') | Some('t') => return true,
            Some('Z') | None => return false,
            Some(_) => std::thread::yield_now(),
        }
    }
}

/// SIGINT and SIGTERM while the results are written: the staging folder goes, an earlier result
/// in `--out` stays as it was, and the exit status is 130.
///
/// The write phase is found by its marker, the staging folder (made only once the simulation
/// is over), and held there: the child is stopped (SIGSTOP) as soon as the folder appears, and
/// is shown to be still writing (stopped, the folder still there) before the signal is sent and
/// the child let go (SIGCONT). The signal's handler runs on a thread of its own, so a child held
/// at the very end of its write can still finish the rename first: then it exits 0 with the new
/// result complete in `--out` and no staging folder left, which is safe, and the attempt is made
/// again. Each signal must interrupt a write at least once in five attempts, and every attempt
/// must leave one of the two outcomes, nothing in between.
#[test]
fn an_interrupt_while_writing_leaves_no_staging_folder() {
    for sig in ["INT", "TERM"] {
        let interrupted = (0..5).any(|_| interrupt_a_write(sig));
        assert!(
            interrupted,
            "SIG{sig}: five runs finished their write instead"
        );
    }
}

/// One attempt of [`an_interrupt_while_writing_leaves_no_staging_folder`]: whether the signal
/// interrupted the write (the other outcome, a finished write, is checked too).
fn interrupt_a_write(sig: &str) -> bool {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let earlier = run(
        dir,
        &["run", "case3", "--set", SHORT, "--out", "R", "-q"].map(String::from),
    );
    assert_eq!(earlier.status.code(), Some(0), "{}", stderr(&earlier));
    let before = snapshot_all(dir);
    // A record of every sample of a 10 s run: tens of MB to write.
    let mut child = Command::new(common::SPACEARM)
        .args([
            "run",
            "case3",
            "--set",
            "sim.duration=10",
            "--set",
            "record.every=100000",
            "--out",
            "R",
            "--no-plots",
            "-q",
        ])
        .current_dir(dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let staging = || {
        std::fs::read_dir(dir)
            .unwrap()
            .any(|e| is_staging(&e.unwrap().file_name().to_string_lossy()))
    };
    // The child's own end bounds the wait.
    while !staging() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "SIG{sig}: the run ended before its write phase was seen"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    assert!(
        freeze(&mut child),
        "SIG{sig}: the run ended while being stopped"
    );
    assert!(
        staging(),
        "SIG{sig}: the write phase was over by the time the run stopped"
    );
    send(&child, sig);
    send(&child, "CONT");
    let out = child.wait_with_output().unwrap();
    let after = snapshot_all(dir);
    let left: Vec<&String> = after.keys().filter(|p| is_staging(p)).collect();
    assert!(left.is_empty(), "SIG{sig}: staging left: {left:?}");
    match out.status.code() {
        Some(130) => {
            assert!(
                stderr(&out).contains("interrupted; nothing was written to --out"),
                "SIG{sig}: {}",
                stderr(&out)
            );
            assert_eq!(before, after, "SIG{sig}: --out changed");
            true
        }
        Some(0) => {
            // The rename came first: the new result, whole.
            assert!(
                dir.join("R/summary.csv").is_file() && dir.join("R/scenario.toml").is_file(),
                "SIG{sig}: a finished write left no whole result: {after:?}"
            );
            assert_ne!(
                before, after,
                "SIG{sig}: exit 0 but the earlier result is still there"
            );
            false
        }
        other => panic!("SIG{sig}: exit status {other:?}: {}", stderr(&out)),
    }
}

/// SIGINT during the simulation: nothing is written, exit status 130. The signal is sent once
/// the run has said it is simulating (its first line, printed as the simulation starts); the
/// run is 1000 s long, and it must not have reached its summary.
#[test]
fn an_interrupt_while_simulating_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let mut child = Command::new(common::SPACEARM)
        .args(["run", "case3", "--set", "sim.duration=1000", "--out", "o"])
        .current_dir(tmp.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    lines.read_line(&mut first).unwrap();
    assert!(first.starts_with(SIMULATING), "{first:?}");
    send(&child, "INT");
    let mut rest = String::new();
    lines.read_to_string(&mut rest).unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{:?}", out.status);
    assert!(
        stderr(&out).contains("interrupted; nothing was written to --out"),
        "{}",
        stderr(&out)
    );
    assert!(!rest.contains("simulated in"), "it finished: {rest}");
    assert!(
        snapshot_all(tmp.path()).is_empty(),
        "{:?}",
        snapshot_all(tmp.path())
    );
}
