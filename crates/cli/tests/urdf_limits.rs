//! The URDF reader's limits through the command line: a file gets the same answer from
//! `robot`, `run` and `sweep` (whose runs go to worker threads with smaller stacks than the
//! main thread's), however deeply it nests; refusals exit 2 and name the limit, or the line,
//! element, attribute and value. Scenario and sweep files have a size limit of their own.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use spacearm_test_support::cli::{stderr, stdout};

const SHIPPED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/robots/satellite-7dof.urdf"
);

/// The shipped 7-joint robot with `depth` ignored elements nested inside its base link (the
/// file then nests `depth + 2` deep).
fn nested_robot(depth: usize) -> String {
    let text = std::fs::read_to_string(SHIPPED).unwrap();
    let open = "<x>".repeat(depth);
    let close = "</x>".repeat(depth);
    text.replacen("  </link>", &format!("    {open}{close}\n  </link>"), 1)
}

/// A folder with `robot.urdf` (the given text), `scenario.toml` (the spatial-case3 preset on
/// that file, 0.05 s) and `sweep.toml` (two values of kappa over it).
fn folder(robot: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("robot.urdf"), robot).unwrap();
    let shown = stdout(&common::spacearm(&["show", "spatial-case3"]));
    let scenario = shown.replace("shipped = \"satellite-7dof\"", "urdf = \"robot.urdf\"");
    assert_ne!(scenario, shown);
    std::fs::write(dir.path().join("scenario.toml"), scenario).unwrap();
    let sweep = r#"scenario = "scenario.toml"
mode = "grid"

[set]
"sim.duration" = 0.05
"metrics.window" = [0.0, 0.05]
"record.every" = 100

[[parameters]]
key = "nominal.kappa"
values = [0.7, 0.9]
"#;
    std::fs::write(dir.path().join("sweep.toml"), sweep).unwrap();
    dir
}

fn spacearm_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    spacearm_test_support::cli::run(common::SPACEARM, args, None, env)
}

/// The three commands on the folder's robot: `robot`, `run` (0.05 s, into `run/`) and `sweep`
/// (two runs on two worker threads, into `sweep/`).
fn three_commands(dir: &Path, env: &[(&str, &str)]) -> [Output; 3] {
    let p = |name: &str| dir.join(name).to_str().unwrap().to_string();
    [
        spacearm_env(&["robot", &p("robot.urdf")], env),
        spacearm_env(
            &[
                "run",
                &p("scenario.toml"),
                "--out",
                &p("run"),
                "--set",
                "sim.duration=0.05",
                "--set",
                "metrics.window=[0, 0.05]",
                "--no-plots",
                "-q",
            ],
            env,
        ),
        spacearm_env(
            &[
                "sweep",
                &p("sweep.toml"),
                "--out",
                &p("sweep"),
                "--jobs",
                "2",
                "--no-plots",
                "-q",
            ],
            env,
        ),
    ]
}

/// Each command exits 2 and its message contains every needle.
fn refused_everywhere(outputs: &[Output; 3], needles: &[&str]) {
    for (command, out) in ["robot", "run", "sweep"].iter().zip(outputs) {
        let err = stderr(out);
        assert_eq!(out.status.code(), Some(2), "{command}: {err}");
        for n in needles {
            assert!(err.contains(n), "{command}: {err:?} lacks {n:?}");
        }
        println!("{command}: exit 2: {}", err.trim());
    }
}

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Each command succeeds, with the same output as on the shipped file (`clean`'s).
fn same_success(outputs: &[Output; 3], dir: &Path, clean: &[Output; 3], clean_dir: &Path) {
    for (command, out) in ["robot", "run", "sweep"].iter().zip(outputs) {
        assert!(out.status.success(), "{command}: {}", stderr(out));
    }
    assert_eq!(
        stdout(&outputs[0]),
        stdout(&clean[0]),
        "robot prints the same robot"
    );
    for label in ["NFTSMC", "NFTSMC-WNN", "NFTSMC-DO"] {
        let file = |d: &Path| read(d.join("run").join(label).join("timeseries.csv"));
        assert!(
            file(dir) == file(clean_dir),
            "run: {label}'s records are the same"
        );
    }
    let runs = |d: &Path| String::from_utf8(read(d.join("sweep").join("runs.csv"))).unwrap();
    assert_eq!(runs(dir), runs(clean_dir), "sweep: the same runs");
}

#[test]
fn nesting_gets_the_same_answer_from_robot_run_and_sweep() {
    let clean_dir = folder(&std::fs::read_to_string(SHIPPED).unwrap());
    let clean = three_commands(clean_dir.path(), &[]);
    // 50,000 nested elements (about 350 KB): refused by every command, naming the limit.
    let deep = folder(&nested_robot(50_000));
    let size = std::fs::metadata(deep.path().join("robot.urdf"))
        .unwrap()
        .len();
    assert!(size > 340_000, "{size}");
    let limit = [
        "line 30: <x> is nested 501 elements deep",
        "a depth of at most 500",
        "SPACEARM_URDF_MAX_DEPTH",
    ];
    refused_everywhere(&three_commands(deep.path(), &[]), &limit);
    // 5,000 nested elements, a robot that is otherwise valid: the same refusal everywhere
    // (nesting past 500 levels is refused by default) ...
    let five = folder(&nested_robot(5_000));
    refused_everywhere(&three_commands(five.path(), &[]), &limit);
    // ... and with the limit raised, the same success everywhere, the same as the shipped file.
    let raised = three_commands(five.path(), &[("SPACEARM_URDF_MAX_DEPTH", "6000")]);
    same_success(&raised, five.path(), &clean, clean_dir.path());
    // At the default limit exactly (500 levels): accepted everywhere, the same as the shipped
    // file.
    let at_limit = folder(&nested_robot(498));
    same_success(
        &three_commands(at_limit.path(), &[]),
        at_limit.path(),
        &clean,
        clean_dir.path(),
    );
}

#[test]
fn a_bad_value_is_refused_with_its_line_element_attribute_and_value() {
    let text = std::fs::read_to_string(SHIPPED).unwrap();
    let four = text.replacen(r#"<mass value="9"/>"#, r#"<mass value="four"/>"#, 1);
    assert_ne!(four, text);
    let dir = folder(&four);
    refused_everywhere(
        &three_commands(dir.path(), &[]),
        &[r#"line 35: link 'link1': <mass value="four">: expected a mass in [1e-9, 1e9] kg"#],
    );
}

#[test]
fn the_size_limit_is_read_from_the_environment() {
    let dir = folder(&std::fs::read_to_string(SHIPPED).unwrap());
    let robot = dir.path().join("robot.urdf");
    let size = std::fs::metadata(&robot).unwrap().len();
    let small = three_commands(dir.path(), &[("SPACEARM_URDF_MAX_BYTES", "1000")]);
    refused_everywhere(
        &small,
        &[
            &format!("robot.urdf is {size} bytes"),
            "at most 1000 bytes",
            "SPACEARM_URDF_MAX_BYTES=BYTES",
        ],
    );
    let out = spacearm_env(
        &["robot", robot.to_str().unwrap()],
        &[("SPACEARM_URDF_MAX_BYTES", "lots")],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out)
            .contains("SPACEARM_URDF_MAX_BYTES = \"lots\": expected a whole number of at least 1"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn scenario_and_sweep_files_past_their_size_limit_are_refused_before_they_are_parsed() {
    let dir = folder(&std::fs::read_to_string(SHIPPED).unwrap());
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let size = |name: &str| std::fs::metadata(dir.path().join(name)).unwrap().len();
    let limit = [("SPACEARM_SCENARIO_MAX_BYTES", "100")];
    let cases = [
        (
            spacearm_env(
                &["run", &p("scenario.toml"), "--no-plots", "--out", &p("r")],
                &limit,
            ),
            format!("scenario.toml is {} bytes", size("scenario.toml")),
        ),
        (
            spacearm_env(&["check", &p("scenario.toml")], &limit),
            format!("scenario.toml is {} bytes", size("scenario.toml")),
        ),
        (
            spacearm_env(&["sweep", &p("sweep.toml"), "--out", &p("s")], &limit),
            format!("sweep.toml is {} bytes", size("sweep.toml")),
        ),
    ];
    for (out, what) in &cases {
        assert_eq!(out.status.code(), Some(2), "{}", stderr(out));
        let message = stderr(out);
        for part in [
            what.as_str(),
            "read up to 100 bytes",
            "SPACEARM_SCENARIO_MAX_BYTES=BYTES",
        ] {
            assert!(message.contains(part), "{part:?} not in {message}");
        }
    }
    assert!(!dir.path().join("r").exists() && !dir.path().join("s").exists());
    let out = spacearm_env(
        &["check", &p("scenario.toml")],
        &[("SPACEARM_SCENARIO_MAX_BYTES", "lots")],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(
            "SPACEARM_SCENARIO_MAX_BYTES is `lots`: expected a whole number of bytes of at least 1"
        ),
        "{}",
        stderr(&out)
    );
    // At its size the file is read.
    let exact = size("scenario.toml").to_string();
    let out = spacearm_env(
        &["check", &p("scenario.toml")],
        &[("SPACEARM_SCENARIO_MAX_BYTES", &exact)],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}
