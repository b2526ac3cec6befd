//! A drifting servicer, `[initial] h0` (docs/SPEC.md §7.7): the plant integrates the base
//! attitude with the joints, since with a non-zero momentum the joint dynamics depend on it.
//! Checked against independent formulations:
//!
//! - the full floating system of the model crate (base pose, quaternion and twist as state, the
//!   same held torques, RK4 at the same step), and the momentum and centre of mass it keeps;
//! - Pinocchio: its articulated-body algorithm with a free-flyer root integrated by RK4 at the
//!   same step, and the frame twist of the full-system velocity against `J* qdot` plus the drift
//!   term `J_b H_b⁻¹ h_b` (skipped without `SPACEARM_PYTHON` unless
//!   `SPACEARM_REQUIRE_ORACLES=1`);
//! - `h0 = 0` gives the zero-momentum runs bit for bit; the key's errors.

use std::path::{Path, PathBuf};
use std::process::Command;

use spacearm_model::spatial::{
    Efforts, FloatingState, FreeFloating, SpatialData, drift_frame_twist, drifting_base_twist,
    frame_pose, kinematics, quaternion_to_rotation, rk4_step,
};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::{BaseMode, Scenario};
use spacearm_sim::spatial::SpatialRobot;
use spacearm_sim::{NumberOrList, TimeSeries};

const N: usize = 7;

fn column<'a>(series: &'a TimeSeries, name: &str) -> &'a [f64] {
    series
        .column(name)
        .unwrap_or_else(|| panic!("column {name} recorded"))
}

/// The largest `|a - b|` over two equally long columns.
fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// The open-loop preset (smooth joint torques) for `duration` s, every sample recorded, from the
/// momentum that turns the base at 3 deg/s about z with the joints at rest.
fn drifting_open_loop(duration: f64) -> (Scenario, [f64; 3]) {
    let mut scenario = presets::spatial_open_loop();
    scenario.sim.duration = duration;
    scenario.metrics.window = Some([duration / 2.0, duration]);
    scenario.record.every = 1;
    let NumberOrList::List(q0) = &scenario.initial.q else {
        panic!("the open-loop preset lists its joints")
    };
    let h0 = presets::base_rate_momentum(q0, [0.0, 0.0, 3f64.to_radians()]);
    scenario.initial.h0 = Some(h0.to_vec());
    (scenario, h0)
}

fn joints(series: &TimeSeries, prefix: &str, k: usize) -> nalgebra::SVector<f64, N> {
    nalgebra::SVector::from_fn(|i, _| column(series, &format!("{prefix}{i}"))[k])
}

fn attitude(series: &TimeSeries, k: usize) -> [f64; 4] {
    ["base_qw", "base_qx", "base_qy", "base_qz"].map(|name| column(series, name)[k])
}

#[test]
fn a_drifting_run_is_the_full_floating_system_and_keeps_its_momentum() {
    let (scenario, h0) = drifting_open_loop(3.0);
    let outcome = run_scenario(&scenario.validate().unwrap());
    let run = &outcome.runs[0];
    assert!(run.completed(), "{:?}", run.stop);
    let series = &run.series;
    let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    let model = robot.model();
    let tool = robot.robot().frame("tool").unwrap();

    // The full system from the same start: at the origin, aligned with the world, the joints at
    // rest, the base twist the one whose momentum is (0, h0); the recorded (held) torques.
    let q0 = joints(series, "q", 0);
    let mut data = SpatialData::new();
    let mut state = FloatingState::<N>::at_rest(q0);
    kinematics(model, &mut data, q0.as_slice());
    let h = spacearm_model::spatial::Vec3::from(h0);
    let twist = drifting_base_twist(
        model,
        &mut data,
        &nalgebra::Matrix3::identity(),
        &h,
        &[0.0; N],
    )
    .unwrap();
    state.linear_velocity = twist.linear;
    state.angular_velocity = twist.angular;
    // Its initial base rate is the one asked for: 3 deg/s about z.
    let rate = state.angular_velocity;
    assert!(
        (rate - spacearm_model::spatial::Vec3::new(0.0, 0.0, 3f64.to_radians())).norm() < 1e-15
    );
    let dt = 1e-3;
    let rows = series.len();
    let mut full: Vec<Vec<f64>> = vec![Vec::new(); 2 * N + 13];
    for k in 0..rows {
        let tool_at = frame_pose(model, &mut data, &state, tool).translation;
        let values = state
            .q
            .iter()
            .chain(state.qdot.iter())
            .copied()
            .chain(state.position.iter().copied())
            .chain(state.orientation)
            .chain(state.angular_velocity.iter().copied())
            .chain(tool_at.iter().copied());
        for (c, v) in full.iter_mut().zip(values) {
            c.push(v);
        }
        if k + 1 < rows {
            let tau = joints(series, "tau", k);
            state = rk4_step(model, &mut data, &state, &Efforts::joints(tau), dt).unwrap();
        }
    }
    let mut names: Vec<String> = (0..N).map(|i| format!("q{i}")).collect();
    names.extend((0..N).map(|i| format!("qdot{i}")));
    names.extend(
        [
            "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz", "base_wx",
            "base_wy", "base_wz", "ee0_x", "ee0_y", "ee0_z",
        ]
        .map(String::from),
    );
    // Both are RK4 at 1 ms of the same motion in other state variables (the plant eliminates
    // the base twist by the momentum, the full system integrates it), so they agree to the
    // integrators' error; the base position of the record follows from the fixed centre of
    // mass, the full system's from integrating its velocity.
    let mut worst = Vec::new();
    for (name, values) in names.iter().zip(&full) {
        let gap = max_gap(column(series, name), values);
        assert!(gap < 1e-10, "{name}: gap {gap:e}");
        worst.push((gap, name.clone()));
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("largest gaps to the full system: {:?}", &worst[..3]);
    // The base really drifts: the momentum turns it by several degrees beyond what the joints do.
    let turned = column(series, "base_qz").last().unwrap().abs();
    assert!(turned > 0.05, "the base turns (qz = {turned})");
    // The recorded momentum is h0 and the linear momentum zero, to round-off.
    let scale = h.norm();
    for (axis, name) in ["L_x", "L_y", "L_z"].iter().enumerate() {
        let gap = column(series, name)
            .iter()
            .fold(0.0f64, |m, v| m.max((v - h0[axis]).abs()));
        assert!(gap < 1e-10 * scale, "{name}: {gap:e}");
    }
    for name in ["p_x", "p_y", "p_z"] {
        let largest = column(series, name)
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest < 1e-10 * scale, "{name} = {largest:e}");
    }
    // The centre of mass stays where it was: the full system's (which integrates the base's
    // velocity) at the last step against the first.
    let com = |s: &FloatingState<N>, data: &mut SpatialData| {
        spacearm_model::spatial::system_momentum(model, data, s).com
    };
    let first = {
        let mut s = FloatingState::<N>::at_rest(q0);
        s.angular_velocity = twist.angular;
        com(&s, &mut data)
    };
    let moved = (com(&state, &mut data) - first).norm();
    assert!(moved < 1e-10, "the centre of mass moved by {moved:e} m");

    oracle_free_flyer(series, &h0, &names[..N], dt);
    oracle_drift_twist(series, model, tool, &h0);
}

/// An interpreter that imports `pinocchio`, or `None` (with a message) when none is set and
/// the oracles are not required.
fn oracle_python(what: &str) -> Option<PathBuf> {
    match std::env::var_os("SPACEARM_PYTHON") {
        Some(p) => Some(PathBuf::from(p)),
        None => {
            assert_ne!(
                std::env::var("SPACEARM_REQUIRE_ORACLES").as_deref(),
                Ok("1"),
                "SPACEARM_REQUIRE_ORACLES=1 but no SPACEARM_PYTHON"
            );
            println!("SKIPPED: Pinocchio {what}: no SPACEARM_PYTHON");
            None
        }
    }
}

/// Runs `script` with the shipped arm's URDF and `args`, `input` on its standard input; its
/// standard output, split at white space, as numbers.
fn run_oracle(python: &Path, script: &str, args: &[String], input: &str) -> Vec<f64> {
    let urdf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/robots/satellite-7dof.urdf");
    let mut child = Command::new(python)
        .arg("-c")
        .arg(script)
        .arg(urdf.display().to_string())
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the oracle interpreter runs");
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

fn line(values: impl IntoIterator<Item = f64>) -> String {
    let mut s = values
        .into_iter()
        .map(|v| format!("{v:e}"))
        .collect::<Vec<_>>()
        .join(" ");
    s.push('\n');
    s
}

/// Pinocchio's free-flyer model from the run's start (base at the origin, aligned, joints at
/// rest, the base twist whose momentum is `(0, h0)`: solved from its own inertia matrix), driven
/// by the recorded held torques, integrated by RK4 at `dt` with the quaternion as four state
/// components (renormalised after each step, docs/SPEC.md §7.5), Pinocchio's `aba` giving the
/// accelerations: its joints and base attitude match the run's to 1e-8 rad at every sample, and
/// its angular momentum (Pinocchio's centroidal momentum) stays h0 to 1e-10 relative.
fn oracle_free_flyer(series: &TimeSeries, h0: &[f64; 3], joint_names: &[String], dt: f64) {
    let Some(python) = oracle_python("free-flyer RK4") else {
        return;
    };
    let rows = series.len();
    let mut input = line((0..N).map(|i| column(series, &joint_names[i])[0]));
    for k in 0..rows {
        input.push_str(&line(
            (0..N)
                .map(|i| column(series, &format!("tau{i}"))[k])
                .chain((0..N).map(|i| column(series, &joint_names[i])[k]))
                .chain(attitude(series, k)),
        ));
    }
    let script = r#"
import sys, numpy as np, pinocchio as pin
model = pin.buildModelFromUrdf(sys.argv[1], pin.JointModelFreeFlyer())
model.gravity = pin.Motion.Zero()  # in orbit: no gravity (docs/SPEC.md §7)
data = model.createData()
h0 = np.array([float(x) for x in sys.argv[2:5]])
dt = float(sys.argv[5])
n = model.nv - 6
lines = sys.stdin.read().split("\n")
q0 = np.array([float(x) for x in lines[0].split()])
rows = [np.array([float(x) for x in l.split()]) for l in lines[1:] if l.strip()]

def rot(Q):
    w, x, y, z = Q / np.linalg.norm(Q)
    return pin.Quaternion(w, x, y, z).toRotationMatrix()

def config(p, Q, qj):
    Qn = Q / np.linalg.norm(Q)
    return np.concatenate([p, [Qn[1], Qn[2], Qn[3], Qn[0]], qj])

def qmul(a, b):
    return np.array([a[0]*b[0] - a[1:] @ b[1:], *(a[0]*b[1:] + b[0]*a[1:] + np.cross(a[1:], b[1:]))])

def rate(s, tau):
    p, Q, qj, v, qdj = s[0:3], s[3:7], s[7:7+n], s[7+n:13+n], s[13+n:]
    cfg = config(p, Q, qj)
    a = pin.aba(model, data, cfg, np.concatenate([v, qdj]), np.concatenate([np.zeros(6), tau]))
    return np.concatenate([rot(Q) @ v[:3], 0.5 * qmul(Q, np.concatenate([[0.0], v[3:]])), qdj, a])

# The start: the base velocity (local: linear, angular) whose momentum is (0, h0) about the base
# origin (with no linear momentum, the angular one is the same about any point), joints at rest.
p = np.zeros(3); Q = np.array([1.0, 0.0, 0.0, 0.0])
cfg = config(p, Q, q0)
M = pin.crba(model, data, cfg); M = np.triu(M) + np.triu(M, 1).T
vb = np.linalg.solve(M[:6, :6], np.concatenate([np.zeros(3), h0]))
s = np.concatenate([p, Q, q0, vb, np.zeros(n)])
worst_q = worst_att = worst_h = 0.0
for k, row in enumerate(rows):
    tau, qj, att = row[:n], row[n:2*n], row[2*n:2*n+4]
    worst_q = max(worst_q, np.abs(s[7:7+n] - qj).max())
    Qn = s[3:7] / np.linalg.norm(s[3:7])
    # The attitude's gap as an angle (Q and -Q are the same attitude).
    worst_att = max(worst_att, 2.0 * np.arcsin(min(1.0, np.linalg.norm(qmul(np.array([att[0], *(-att[1:])]), Qn)[1:]))))
    cfg = config(s[:3], s[3:7], s[7:7+n])
    pin.computeCentroidalMomentum(model, data, cfg, s[7+n:])
    worst_h = max(worst_h, np.linalg.norm(data.hg.angular - h0) / np.linalg.norm(h0), np.linalg.norm(data.hg.linear) / np.linalg.norm(h0))
    if k + 1 < len(rows):
        k1 = rate(s, tau); k2 = rate(s + 0.5*dt*k1, tau); k3 = rate(s + 0.5*dt*k2, tau); k4 = rate(s + dt*k3, tau)
        s = s + dt/6.0 * (k1 + 2*k2 + 2*k3 + k4)
        s[3:7] /= np.linalg.norm(s[3:7])
print(worst_q, worst_att, worst_h)
"#;
    let mut args: Vec<String> = h0.iter().map(|h| format!("{h:e}")).collect();
    args.push(format!("{dt:e}"));
    let out = run_oracle(&python, script, &args, &input);
    let (q, att, h) = (out[0], out[1], out[2]);
    println!(
        "Pinocchio free-flyer RK4: joints within {q:e} rad, attitude {att:e} rad, momentum {h:e} relative"
    );
    assert!(q < 1e-8, "joints {q:e} rad");
    assert!(att < 1e-8, "base attitude {att:e} rad");
    assert!(h < 1e-10, "momentum {h:e} relative");
}

/// At recorded samples of the drifting run, the tool's twist `J* qdot + J_b H_b⁻¹ h_b` (world
/// axes, the plant's model at the recorded attitude) against Pinocchio's frame velocity
/// (`LOCAL_WORLD_ALIGNED`) of the full-system velocity: the base twist solved from the momentum
/// `(0, h0)` with its own inertia matrix, and the recorded joint rates. To 1e-9.
fn oracle_drift_twist(
    series: &TimeSeries, model: &spacearm_model::spatial::SpatialModel, tool: usize, h0: &[f64; 3],
) {
    let Some(python) = oracle_python("drift twist") else {
        return;
    };
    let h = spacearm_model::spatial::Vec3::from(*h0);
    let mut free = FreeFloating::<N>::new(model).unwrap();
    let mut data = SpatialData::new();
    let mut input = String::new();
    let mut largest_drift = 0.0f64;
    for k in (0..series.len()).step_by(97) {
        let (q, qdot, att) = (
            joints(series, "q", k),
            joints(series, "qdot", k),
            attitude(series, k),
        );
        let rotation = quaternion_to_rotation(&att);
        let twist = free.generalized_jacobian(&q, &rotation, tool).unwrap() * qdot;
        kinematics(model, &mut data, q.as_slice());
        let (v, w) = drift_frame_twist(model, &data, &rotation, &h, tool).unwrap();
        largest_drift = largest_drift.max(v.norm());
        let base = ["base_x", "base_y", "base_z"].map(|name| column(series, name)[k]);
        input.push_str(&line(
            base.into_iter()
                .chain([att[1], att[2], att[3], att[0]])
                .chain(q.iter().copied())
                .chain(qdot.iter().copied())
                .chain((0..3).map(|i| twist[i] + v[i]))
                .chain((0..3).map(|i| twist[3 + i] + w[i])),
        ));
    }
    // The drift term is not small beside the joints' part (else the check shows little).
    assert!(largest_drift > 1e-2, "drift term {largest_drift:e} m/s");
    let script = r#"
import sys, numpy as np, pinocchio as pin
model = pin.buildModelFromUrdf(sys.argv[1], pin.JointModelFreeFlyer())
model.gravity = pin.Motion.Zero()  # in orbit: no gravity (docs/SPEC.md §7)
data = model.createData()
h0 = np.array([float(x) for x in sys.argv[2:5]])
frame = model.getFrameId("tool")
n = model.nv - 6
worst = 0.0
for l in sys.stdin:
    v = np.array([float(x) for x in l.split()])
    cfg, qdot, twist = v[:7+n].copy(), v[7+n:7+2*n], v[7+2*n:]
    cfg[3:7] /= np.linalg.norm(cfg[3:7])
    R = pin.Quaternion(cfg[6], cfg[3], cfg[4], cfg[5]).toRotationMatrix()
    M = pin.crba(model, data, cfg); M = np.triu(M) + np.triu(M, 1).T
    # Base-local momentum about the base origin: (0, R^T h0).
    vb = np.linalg.solve(M[:6, :6], np.concatenate([np.zeros(3), R.T @ h0]) - M[:6, 6:] @ qdot)
    vel = np.concatenate([vb, qdot])
    pin.forwardKinematics(model, data, cfg, vel)
    pin.updateFramePlacements(model, data)
    t = pin.getFrameVelocity(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
    worst = max(worst, np.abs(np.concatenate([t.linear, t.angular]) - twist).max())
print(worst)
"#;
    let args: Vec<String> = h0.iter().map(|h| format!("{h:e}")).collect();
    let worst = run_oracle(&python, script, &args, &input)[0];
    println!("Pinocchio frame twist against J* qdot + J_b H_b^-1 h_b: largest gap {worst:e}");
    assert!(worst < 1e-9, "largest gap {worst:e}");
}

#[test]
fn a_zero_h0_is_the_zero_momentum_run_bit_for_bit() {
    for mut scenario in [presets::spatial_open_loop(), presets::spatial_reach()] {
        scenario.sim.duration = 0.5;
        scenario.metrics.window = Some([0.25, 0.5]);
        scenario.controllers.truncate(1);
        let without = run_scenario(&scenario.validate().unwrap());
        scenario.initial.h0 = Some(vec![0.0, 0.0, 0.0]);
        let with = run_scenario(&scenario.validate().unwrap());
        assert!(without.runs[0].completed());
        // Compared by bits (a column may hold NaN where nothing is defined).
        let bits = |series: &TimeSeries| -> Vec<(String, Vec<u64>)> {
            series
                .columns
                .iter()
                .map(|c| {
                    (
                        c.name.clone(),
                        c.values.iter().map(|v| v.to_bits()).collect(),
                    )
                })
                .collect()
        };
        let (a, b) = (&without.runs[0], &with.runs[0]);
        assert_eq!(bits(&a.series), bits(&b.series), "{}", scenario.name);
        assert_eq!(format!("{:?}", a.metrics), format!("{:?}", b.metrics));
        assert_eq!(format!("{:?}", a.task), format!("{:?}", b.task));
    }
}

fn refused(scenario: &Scenario) -> String {
    scenario.validate().unwrap_err().to_string()
}

#[test]
fn the_momentum_key_is_checked_with_its_path() {
    let (drifting, _) = drifting_open_loop(1.0);
    let with = |h0: Vec<f64>| {
        let mut s = drifting.clone();
        s.initial.h0 = Some(h0);
        s
    };
    let e = refused(&with(vec![1.0, 2.0]));
    assert!(
        e.contains("initial.h0") && e.contains("[1, 2]") && e.contains("three numbers"),
        "{e}"
    );
    let e = refused(&with(vec![1.0, f64::NAN, 0.0]));
    assert!(e.contains("initial.h0") && e.contains("finite"), "{e}");
    let e = refused(&with(vec![1.0, 0.0, f64::INFINITY]));
    assert!(e.contains("initial.h0") && e.contains("finite"), "{e}");
    // On a planar robot and on an attitude-controlled base.
    let mut planar = presets::case3();
    planar.initial.h0 = Some(vec![0.0, 0.0, 1.0]);
    let e = refused(&planar);
    assert!(e.contains("initial.h0") && e.contains("planar"), "{e}");
    let mut controlled = drifting.clone();
    controlled.robot.base = Some(BaseMode::AttitudeControlled);
    controlled.initial.q = NumberOrList::Number(0.1);
    controlled.reference = spacearm_sim::scenario::ReferenceSpec::Custom {
        coordinates: vec![spacearm_sim::trajectory::Trajectory::Constant { value: 0.1 }; 10],
    };
    let e = refused(&controlled);
    assert!(
        e.contains("initial.h0") && e.contains("attitude-controlled"),
        "{e}"
    );
    // Dead reckoning with a drift; an entry's own momentum.
    let mut estimated = presets::spatial_capture();
    estimated.initial.h0 = Some(vec![0.0, 0.0, 1.0]);
    estimated.task.as_mut().unwrap().base_attitude =
        spacearm_sim::task::BaseAttitudeSource::Estimated;
    let e = refused(&estimated);
    assert!(e.contains("initial.h0") && e.contains("estimated"), "{e}");
    let mut entry = drifting.clone();
    entry.controllers[0].initial = Some(spacearm_sim::scenario::InitialState {
        h0: Some(vec![0.0, 0.0, 1.0]),
        ..Default::default()
    });
    let e = refused(&entry);
    assert!(e.contains("controllers[0].initial.h0"), "{e}");
    // The key reads from a file and from `--set`, and a zero momentum is no drift.
    let text = drifting.to_toml_string().unwrap();
    assert!(text.contains("h0 = ["), "{text}");
    let back = Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back.initial.h0, drifting.initial.h0);
    let mut tree: toml::Table =
        toml::from_str(&presets::spatial_open_loop().to_toml_string().unwrap()).unwrap();
    let set = spacearm_sim::overrides::parse_override("initial.h0=[0.5, -1, 2]").unwrap();
    spacearm_sim::overrides::apply(&mut tree, &set).unwrap();
    let from_set = Scenario::from_toml_table(tree).unwrap();
    assert_eq!(from_set.initial.h0, Some(vec![0.5, -1.0, 2.0]));
    assert_eq!(from_set.validate().unwrap().drift(), Some([0.5, -1.0, 2.0]));
    let zero = with(vec![0.0, 0.0, 0.0]).validate().unwrap();
    assert_eq!(zero.drift(), None);
}
