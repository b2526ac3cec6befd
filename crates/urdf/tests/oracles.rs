//! Agreement with two independent engines, MuJoCo and Pinocchio, on all three shipped robots and
//! on a test robot with every joint kind: the full floating system's inertia matrix, bias forces
//! and forward dynamics at 50 random states over two seeds (random base pose and twist, joint
//! angles and rates, base wrench and joint torques; the rates of `oracle_support`), and per seed a
//! 5 s RK4 trajectory integrated with the same step, quaternion rule and joint-torque law, so
//! that only the dynamics differ. And a model one part in 10^4 wrong must fail.
//!
//! Each entry is compared on its own scale (scripts/oracle/compare.py computes the ratios; `eps`
//! is the double's machine epsilon, `H` the oracle's inertia matrix at the state):
//! - the inertia matrix: `|dH_ij| <= MASS_MATRIX eps sqrt(H_ii H_jj)`;
//! - the bias: `|dc_i| <= BIAS eps sqrt(H_ii nu^T H nu) w`, with `w` the largest base or joint
//!   rate: the size a velocity-product force on coordinate `i` can have at that state;
//! - the accelerations: `|da_i| <= ACCELERATION eps cond(H) sqrt(a^T H a / H_ii)`: forward
//!   dynamics is a solve with `H`, whose relative error is `eps cond(H)`, on the acceleration's
//!   size in coordinate `i`;
//! - the trajectories: each coordinate within `TRAJECTORY` of its own largest magnitude along it.
//!
//! The old rule, the largest difference over `max(1, largest |entry|)` for the whole matrix, is
//! printed beside it ("legacy"): with a 500 kg base it allowed a wrist entry (0.019 kg·m²) an error
//! of 1e-3 of itself.
//!
//! The oracles run in Python (scripts/oracle/compare.py). The interpreter is `SPACEARM_PYTHON`,
//! else `<repo>/.venv/bin/python` (make it with `scripts/python-env.sh .venv`); it must import
//! `mujoco` and `pinocchio`. Without one the tests print `SKIPPED: ...` and pass, unless
//! `SPACEARM_REQUIRE_ORACLES=1`, when they fail. Nothing is downloaded here.
mod oracle_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use spacearm_urdf::Robot;

/// Tolerances of the rules above, each a multiple of its scale. Measured here (scripts/oracle/
/// compare.py on `oracle_case` output, 200 states per robot): our largest inertia-matrix ratio
/// was 8.8e3, and MuJoCo and Pinocchio differ from each other by up to 5.0e3 (lever arms of 1-3 m
/// make each entry a difference of terms `m r^2` far larger than the entry); the bias 1.9e2
/// (the engines between themselves 1.5e2); the accelerations 0.76 (0.65); the trajectories
/// 2.2e-14.
const MASS_MATRIX: f64 = 16384.0;
const BIAS: f64 = 1024.0;
const ACCELERATION: f64 = 4.0;
const TRAJECTORY: f64 = 1e-9;

/// The quantities compare.py reports, each with its tolerance.
const RULES: [(&str, f64); 7] = [
    ("mass_matrix", MASS_MATRIX),
    ("bias", BIAS),
    ("acceleration", ACCELERATION),
    ("trajectory_q", TRAJECTORY),
    ("trajectory_quaternion", TRAJECTORY),
    ("trajectory_position", TRAJECTORY),
    ("trajectory_velocity", TRAJECTORY),
];

/// Random states per seed, and the seeds: 50 states and two trajectories per robot.
const STATES: usize = 25;
const SEEDS: [u64; 2] = [1, 2];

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

/// The interpreter, or `None` (printing why) when the comparison is to be skipped.
fn python_or_skip(what: &str) -> Option<PathBuf> {
    match python() {
        Ok(p) => Some(p),
        Err(why) => {
            if std::env::var("SPACEARM_REQUIRE_ORACLES").as_deref() == Ok("1") {
                panic!("SPACEARM_REQUIRE_ORACLES=1 but {why}");
            }
            println!("SKIPPED: oracle comparison for {what}: {why}");
            None
        }
    }
}

/// Runs compare.py on our values for `robot` at `seed`; the oracles read the URDF at `oracle_urdf`.
fn compare(python: &Path, robot: &Robot, oracle_urdf: &Path, seed: u64) -> serde_json::Value {
    let case = oracle_support::case_json(robot, oracle_urdf, STATES, seed);
    let dir = tempfile::tempdir().unwrap();
    let case_path = dir.path().join("case.json");
    let result_path = dir.path().join("result.json");
    std::fs::write(&case_path, serde_json::to_string(&case).unwrap()).unwrap();
    let out = Command::new(python)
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
    serde_json::from_str(&std::fs::read_to_string(&result_path).unwrap()).unwrap()
}

/// Every (engine, quantity, ratio to its tolerance) of a result, the rule's (`scaled`) or the
/// old one's (`legacy`, each over 1e-8).
fn ratios(result: &serde_json::Value, legacy: bool) -> Vec<(String, &'static str, f64)> {
    let mut out = Vec::new();
    for engine in ["mujoco", "pinocchio"] {
        let key = if legacy {
            format!("{engine}_legacy")
        } else {
            engine.to_string()
        };
        let table = result[&key].as_object().expect("engine results");
        for (quantity, tolerance) in RULES {
            let value = table[quantity].as_f64().expect("a number");
            let tolerance = if legacy { 1e-8 } else { tolerance };
            // NaN stays NaN: a comparison that produced one fails.
            out.push((engine.to_string(), quantity, value / tolerance));
        }
    }
    out
}

fn run_path(urdf: &Path) {
    let robot_file = urdf.file_name().unwrap().to_string_lossy().to_string();
    let Some(python) = python_or_skip(&robot_file) else {
        return;
    };
    let robot = Robot::from_file(urdf).unwrap();
    let mut failures = Vec::new();
    for seed in SEEDS {
        let result = compare(&python, &robot, urdf, seed);
        for (engine, quantity, ratio) in ratios(&result, false) {
            if ratio.is_nan() || ratio > 1.0 {
                failures.push(format!(
                    "seed {seed}: {engine} {quantity}: {ratio:.3e} of its tolerance"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{robot_file}: {failures:?}");
}

/// The 7-joint robot with its last link's `izz` (0.00625 kg·m², about the wrist's roll axis) one
/// part in 10^4 too large on our side, the oracles reading the true file: every quantity must
/// fail its rule, by far, while the old rule lets its inertia matrix through (measured: 0.11 of
/// the old tolerance on both seeds and engines, against 9.1e6 of the new one).
#[test]
fn a_wrist_inertia_wrong_by_one_part_in_ten_thousand_fails() {
    let Some(python) = python_or_skip("the wrong wrist inertia") else {
        return;
    };
    let truth = repo().join("examples/robots/satellite-7dof.urdf");
    let text = std::fs::read_to_string(&truth).unwrap();
    let link = text.find("<link name=\"link7\">").expect("link7");
    let at = link + text[link..].find("izz=\"0.00625\"").expect("link7's izz");
    let wrong = format!(
        "{}izz=\"0.006250625\"{}",
        &text[..at],
        &text[at + "izz=\"0.00625\"".len()..]
    );
    let dir = tempfile::tempdir().unwrap();
    let wrong_path = dir.path().join("satellite-7dof-wrong-wrist.urdf");
    std::fs::write(&wrong_path, wrong).unwrap();
    let robot = Robot::from_file(&wrong_path).unwrap();
    let mut passed = Vec::new();
    let mut old_rule_caught = Vec::new();
    for seed in SEEDS {
        let result = compare(&python, &robot, &truth, seed);
        let legacy = ratios(&result, true);
        for (engine, quantity, ratio) in &legacy {
            if *quantity == "mass_matrix"
                && ratio.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less)
            {
                old_rule_caught.push(format!("seed {seed}: {engine}: {ratio:.3e}"));
            }
        }
        for (i, (engine, quantity, ratio)) in ratios(&result, false).into_iter().enumerate() {
            println!(
                "seed {seed} {engine} {quantity}: {ratio:.2e} of the rule's tolerance; \
                 old rule {:.2e} of 1e-8",
                legacy[i].2
            );
            // Every quantity fails; what the wrist's inertia enters directly fails a thousandfold
            // at least (the base's pose moves little with it: 1.6-38 times its tolerance here).
            let base_pose = ["trajectory_quaternion", "trajectory_position"].contains(&quantity);
            let least = if base_pose { 1.0 } else { 1e3 };
            if ratio.partial_cmp(&least) != Some(std::cmp::Ordering::Greater) {
                passed.push(format!("seed {seed}: {engine} {quantity}: {ratio:.3e}"));
            }
        }
    }
    assert!(
        passed.is_empty(),
        "the wrong model was not caught: {passed:?}"
    );
    // The blind spot the per-entry rule closes: the old rule passed this inertia matrix.
    assert!(
        old_rule_caught.is_empty(),
        "the old rule caught the wrong inertia matrix, so this case no longer shows its blind \
         spot: {old_rule_caught:?}"
    );
}

/// The shipped robots, each compared by a test below.
const SHIPPED: [&str; 3] = [
    "paper-2link.urdf",
    "satellite-7dof.urdf",
    "satellite-dual-arm.urdf",
];

/// A robot added to examples/robots/ must be added to the comparisons.
#[test]
fn every_shipped_robot_is_compared() {
    let mut found: Vec<String> = std::fs::read_dir(repo().join("examples/robots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".urdf"))
        .collect();
    found.sort();
    assert_eq!(found, SHIPPED);
}

#[test]
fn paper_robot_agrees_with_mujoco_and_pinocchio() {
    run(SHIPPED[0]);
}

#[test]
fn seven_joint_robot_agrees_with_mujoco_and_pinocchio() {
    run(SHIPPED[1]);
}

#[test]
fn dual_arm_robot_agrees_with_mujoco_and_pinocchio() {
    run(SHIPPED[2]);
}

/// Prismatic and continuous joints, oblique axes, a massive link on a fixed joint mid-chain, two
/// branches (tests/robots/mixed-joints.urdf).
#[test]
fn mixed_joint_kinds_agree_with_mujoco_and_pinocchio() {
    run_path(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/robots/mixed-joints.urdf"));
}
