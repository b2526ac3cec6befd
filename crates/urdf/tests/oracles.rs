//! Agreement with two independent engines, MuJoCo and Pinocchio, on all three shipped robots:
//! the full floating system's inertia matrix, bias forces and forward dynamics at random states
//! (random base pose and twist, joint angles and rates, base wrench and joint torques), and a 5 s
//! open-loop RK4 trajectory (sinusoidal joint torques and a base torque) integrated with the
//! same step and quaternion rule, so that only the dynamics differ; and on a test robot with
//! every joint kind. Tolerance 1e-8, relative to
//! `max(1, largest entry)`.
//!
//! The oracles run in Python (scripts/oracle/compare.py). The interpreter is `SPACEARM_PYTHON`,
//! else `<repo>/.venv/bin/python` (make it with `scripts/python-env.sh .venv`); it must import
//! `mujoco` and `pinocchio`. Without one the tests print `SKIPPED: ...` and pass, unless
//! `SPACEARM_REQUIRE_ORACLES=1`, when they fail. Nothing is downloaded here.
mod oracle_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use spacearm_urdf::Robot;

const TOLERANCE: f64 = 1e-8;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// The Python interpreter with both engines, or why there is none.
fn python() -> Result<PathBuf, String> {
    let candidate = match std::env::var_os("SPACEARM_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => {
            let venv = repo().join(".venv/bin/python");
            if !venv.exists() {
                return Err(format!(
                    "no SPACEARM_PYTHON and no {} (create it with scripts/python-env.sh .venv)",
                    venv.display()
                ));
            }
            venv
        }
    };
    let out = Command::new(&candidate)
        .args(["-c", "import mujoco, pinocchio"])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", candidate.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{} cannot import mujoco and pinocchio: {}",
            candidate.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(candidate)
}

fn run(robot_file: &str) {
    run_path(&repo().join("examples/robots").join(robot_file));
}

fn run_path(urdf: &Path) {
    let robot_file = urdf.file_name().unwrap().to_string_lossy().to_string();
    let python = match python() {
        Ok(p) => p,
        Err(why) => {
            if std::env::var("SPACEARM_REQUIRE_ORACLES").as_deref() == Ok("1") {
                panic!("SPACEARM_REQUIRE_ORACLES=1 but {why}");
            }
            println!("SKIPPED: oracle comparison for {robot_file}: {why}");
            return;
        }
    };
    let robot = Robot::from_file(urdf).unwrap();
    let case = oracle_support::case_json(&robot, urdf, 5, 1);
    let dir = tempfile::tempdir().unwrap();
    let case_path = dir.path().join("case.json");
    let result_path = dir.path().join("result.json");
    std::fs::write(&case_path, serde_json::to_string(&case).unwrap()).unwrap();
    let out = Command::new(&python)
        .arg(repo().join("scripts/oracle/compare.py"))
        .arg(&case_path)
        .arg(&result_path)
        .output()
        .unwrap();
    print!("{}", String::from_utf8_lossy(&out.stdout));
    assert!(
        out.status.success(),
        "compare.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&result_path).unwrap()).unwrap();
    let mut failures = Vec::new();
    for engine in ["mujoco", "pinocchio"] {
        let table = result[engine].as_object().expect("engine results");
        for quantity in [
            "mass_matrix",
            "bias",
            "acceleration",
            "trajectory_q",
            "trajectory_quaternion",
            "trajectory_position",
            "trajectory_velocity",
        ] {
            let err = table[quantity].as_f64().expect("a number");
            if err.is_nan() || err > TOLERANCE {
                failures.push(format!("{engine} {quantity}: {err:e}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{robot_file}: above {TOLERANCE:e}: {failures:?}"
    );
}

#[test]
fn paper_robot_agrees_with_mujoco_and_pinocchio() {
    run("paper-2link.urdf");
}

#[test]
fn seven_joint_robot_agrees_with_mujoco_and_pinocchio() {
    run("satellite-7dof.urdf");
}

#[test]
fn dual_arm_robot_agrees_with_mujoco_and_pinocchio() {
    run("satellite-dual-arm.urdf");
}

/// Prismatic and continuous joints, oblique axes, a massive link on a fixed joint mid-chain, two
/// branches (tests/robots/mixed-joints.urdf).
#[test]
fn mixed_joint_kinds_agree_with_mujoco_and_pinocchio() {
    run_path(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/robots/mixed-joints.urdf"));
}
