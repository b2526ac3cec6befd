//! Spatial robots from the command line: the two spatial presets write the base and end-effector
//! columns and figures; `spacearm robot` prints a robot; a user's URDF next to a scenario file runs.

mod common;

use common::{csv_header, spacearm};
use spacearm_test_support::cli::{stderr, stdout};

/// The number of data lines in an SVG: polylines drawn 2 px wide through more than two points
/// (plotters draws each line series as one; grid lines are 1 px, legend samples two points).
fn polylines(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|element| {
            let element = &element[..element.find('>').unwrap_or(element.len())];
            let points = element
                .split("points=\"")
                .nth(1)
                .and_then(|p| p.split('"').next())
                .unwrap_or("");
            element.contains("stroke-width=\"2\"") && points.split_whitespace().count() > 2
        })
        .count()
}

#[test]
fn spatial_presets_write_base_columns_and_figures() {
    let root = tempfile::tempdir().unwrap();
    for (name, labels) in [
        ("spatial-open-loop", &["open-loop"][..]),
        ("spatial-case3", &["NFTSMC", "NFTSMC-WNN", "NFTSMC-DO"][..]),
    ] {
        let out_dir = root.path().join(name);
        let out = spacearm(&[
            "run",
            name,
            "--out",
            out_dir.to_str().unwrap(),
            "--set",
            "sim.duration=0.5",
            "--set",
            "metrics.window=[0.25, 0.5]",
            "-q",
        ]);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        for label in labels {
            let header = csv_header(&out_dir.join(label).join("timeseries.csv"));
            let mut promised: Vec<String> = (0..7).map(|i| format!("q{i}")).collect();
            promised.extend(
                [
                    "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
                    "base_wx", "base_wy", "base_wz", "ee0_x", "ee0_y", "ee0_z", "p_x", "p_y",
                    "p_z", "L_x", "L_y", "L_z",
                ]
                .map(String::from),
            );
            for column in &promised {
                assert!(header.contains(column), "{name}/{label}: {column}");
            }
            assert!(!header.contains(&"q7".to_string()) && !header.contains(&"ee1_x".into()));
        }
        let plots = out_dir.join("plots");
        let base = std::fs::read_to_string(plots.join("base_motion.svg")).unwrap();
        // Six panels, one line per controller in each.
        assert_eq!(
            polylines(&base),
            6 * labels.len(),
            "{name}: base_motion.svg"
        );
        let path = std::fs::read_to_string(plots.join("end_effector0_path.svg")).unwrap();
        // Two views, one path per controller in each (legend samples are paths, not polylines).
        assert_eq!(
            polylines(&path),
            2 * labels.len(),
            "{name}: end_effector0_path.svg"
        );
        assert!(!plots.join("end_effector1_path.svg").exists());
    }
}

#[test]
fn planar_runs_draw_no_spatial_figures() {
    let root = tempfile::tempdir().unwrap();
    let out_dir = root.path().join("r");
    let out = spacearm(&[
        "run",
        "open-loop",
        "--out",
        out_dir.to_str().unwrap(),
        "--set",
        "sim.duration=0.1",
        "--set",
        "metrics.window=[0, 0.1]",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out_dir.join("plots/tracking.svg").is_file());
    assert!(!out_dir.join("plots/base_motion.svg").exists());
    let header = csv_header(&out_dir.join("open-loop/timeseries.csv"));
    assert!(!header.iter().any(|c| c.starts_with("base_")));
}

#[test]
fn robot_command_prints_the_robot_in_both_modes() {
    let out = spacearm(&["robot", "satellite-7dof"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for expected in [
        "7 joint coordinates",
        "total mass: ",
        "q[0] shoulder_roll (rad)",
        "controlled coordinates with [robot] base = \"free-floating\" (7): shoulder_roll, ",
        "controlled coordinates with [robot] base = \"attitude-controlled\" (10): base_rx, base_ry, base_rz, shoulder_roll, ",
        "recorded as ee0_x, ee0_y, ee0_z: link 'tool'",
    ] {
        assert!(text.contains(expected), "{expected:?} in:\n{text}");
    }
    // The same robot from its file.
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    );
    let from_file = spacearm(&["robot", file]);
    assert!(from_file.status.success());
    assert_eq!(stdout(&from_file), text);
    // The dual-arm robot's attitude-controlled mode has 16 coordinates, the most there are.
    let dual = stdout(&spacearm(&["robot", "satellite-dual-arm"]));
    assert!(
        dual.contains("base = \"attitude-controlled\" (16)"),
        "{dual}"
    );
}

#[test]
fn robot_command_rejects_what_it_cannot_load() {
    let out = spacearm(&["robot", "/no/such/arm.urdf"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("robot = \"/no/such/arm.urdf\": expected a loadable URDF file"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.urdf");
    std::fs::write(
        &bad,
        r#"<robot name="r"><link name="base"><inertial><mass value="-1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>"#,
    )
    .unwrap();
    let out = spacearm(&["robot", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("base") && err.contains("mass"), "{err}");
}

#[test]
fn a_users_urdf_beside_the_scenario_runs_from_any_folder() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    );
    std::fs::copy(shipped, dir.path().join("my-arm.urdf")).unwrap();
    // The spatial-case3 preset as a file, with the robot replaced by the user's file.
    let shown = stdout(&spacearm(&["show", "spatial-case3"]));
    let text = shown.replace("shipped = \"satellite-7dof\"", "urdf = \"my-arm.urdf\"");
    assert_ne!(text, shown);
    let file = dir.path().join("arm.toml");
    std::fs::write(&file, text).unwrap();
    // 1 s of a scenario, without plots, into `out`.
    let run_short = |source: &str, out: &std::path::Path| {
        let done = spacearm(&[
            "run",
            source,
            "--out",
            out.to_str().unwrap(),
            "--set",
            "sim.duration=1",
            "--set",
            "metrics.window=[0.5, 1]",
            "--no-plots",
            "-q",
        ]);
        assert!(done.status.success(), "{source}: {}", stderr(&done));
    };
    let out_dir = dir.path().join("out");
    run_short(file.to_str().unwrap(), &out_dir);
    // The same runs as the preset's own.
    let preset_dir = dir.path().join("preset");
    run_short("spatial-case3", &preset_dir);
    for label in ["NFTSMC", "NFTSMC-WNN", "NFTSMC-DO"] {
        let a = std::fs::read(out_dir.join(label).join("timeseries.csv")).unwrap();
        let b = std::fs::read(preset_dir.join(label).join("timeseries.csv")).unwrap();
        assert!(
            a == b,
            "{label}: the user's copy of the robot runs as the shipped one"
        );
    }
}

#[test]
fn the_shipped_example_scenario_checks_from_another_folder() {
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spatial-arm.toml"
    );
    let elsewhere = tempfile::tempdir().unwrap();
    let out = spacearm_test_support::cli::run(
        common::SPACEARM,
        &["check", example],
        Some(elsewhere.path()),
        &[],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("scenario `spatial-arm` is valid: 7 coordinates"),
        "{}",
        stdout(&out)
    );
}
