//! Messages that must say what is true: coordinates numbered for the robot at hand (a spatial
//! free-floating robot's coordinate 0 is its first joint, not the base), what an interrupted
//! command leaves behind, and what `--max-runs` accepts.

mod common;

use clap::Parser;
use common::spacearm;
use spacearm_cli::args::Cli;
use spacearm_cli::commands::interrupted_message;
use spacearm_test_support::cli::stderr;

/// `spacearm check ARGS`: asserts exit status 2 and returns stderr.
fn refused(args: &[&str]) -> String {
    let out = spacearm(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    stderr(&out)
}

#[test]
fn messages_that_number_coordinates_say_what_coordinate_0_is() {
    // Free floating: coordinate 0 is the first joint.
    for args in [
        &["check", "spatial-case3", "--set", "initial.q=[0.0, 0.1]"][..],
        &[
            "check",
            "spatial-case3",
            "--set",
            "sim.torque_limit=[1.0, 2.0]",
        ],
        &[
            "check",
            "spatial-case3",
            "--set",
            "actuator.faults=[{kind = \"loss\", coordinate = 9, time = 1.0, factor = 0.5}]",
        ],
    ] {
        let e = refused(args);
        assert!(
            e.contains("coordinate 0 is joint `shoulder_roll`")
                || e.contains("(0 is joint `shoulder_roll`)"),
            "{args:?}: {e}"
        );
        assert!(
            !e.contains("base first") && !e.contains("0 is the base"),
            "{e}"
        );
    }
    // Attitude controlled: coordinate 0 is the first of the base's attitude coordinates.
    let e = refused(&[
        "check",
        "spatial-case3",
        "--set",
        "robot.base=\"attitude-controlled\"",
    ]);
    assert!(
        e.contains("coordinate 0 is base_rx, the base's attitude"),
        "{e}"
    );
    // The planar chain's coordinate 0 is its base, as the messages have always said.
    let e = refused(&["check", "case3", "--set", "initial.q=[0.0, 0.1]"]);
    assert!(e.contains("one per coordinate, base first"), "{e}");
    let e = refused(&[
        "check",
        "case3-robust",
        "--set",
        "actuator.faults=[{kind = \"loss\", coordinate = 3, time = 1.0, factor = 0.5}]",
    ]);
    assert!(
        e.contains("a coordinate index below 3 (0 is the base)"),
        "{e}"
    );
}

#[test]
fn an_interrupt_says_what_it_left_for_the_command_it_stopped() {
    let said = |args: &[&str]| interrupted_message(&Cli::parse_from(args).command);
    assert_eq!(
        said(&["spacearm", "robot", "satellite-7dof"]),
        "interrupted (this command writes no file)"
    );
    assert_eq!(
        said(&["spacearm", "check", "case3"]),
        "interrupted (this command writes no file)"
    );
    assert_eq!(
        said(&["spacearm", "run", "case3", "--out", "res/case3"]),
        "interrupted; nothing was written to --out res/case3"
    );
    assert_eq!(
        said(&["spacearm", "sweep", "s.toml", "--out", "res/s"]),
        "interrupted; nothing was written to --out res/s; the runs finished so far are kept in \
         res/s.journal (rerun with --resume to finish)"
    );
}

#[test]
fn max_runs_says_what_it_accepts_and_what_to_give() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.toml");
    std::fs::write(
        &file,
        "scenario = \"case3\"\nmode = \"grid\"\n[[parameters]]\nkey = \"nominal.kappa\"\n\
         values = [0.6, 0.7, 0.8]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let sweep = |max: &str| {
        let args = [
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--max-runs",
            max,
        ];
        refused(&args)
    };
    // 0 (or not a number) is refused by the argument parser, which says what is accepted.
    for bad in ["0", "x", "1.5"] {
        let e = sweep(bad);
        assert!(
            e.contains(&format!(
                "`{bad}`: expected a whole number of runs, 1 or more"
            )),
            "{e}"
        );
        assert!(!e.contains("--max-runs 0"), "{e}");
    }
    // A sweep over the limit is told the size that admits it, not a tenfold of the limit.
    let e = sweep("2");
    assert!(
        e.contains("the grid has 3 runs")
            && e.contains("the limit is --max-runs = 2; give --max-runs 3 (or more)"),
        "{e}"
    );
    assert!(!out.exists());
}
