//! Our values for the oracle comparison (scripts/oracle/compare.py): random states of the full
//! floating system with the inertia matrix, the bias and the forward dynamics at each, and a
//! 5 s open-loop RK4 trajectory from another random state, written as JSON. Shared by `tests/oracles.rs` and
//! `examples/oracle_case.rs`.
#![allow(dead_code)]

use std::path::Path;

use nalgebra::{DMatrix, SVector};
use serde_json::{Value, json};
use spacearm_model::spatial::{
    Efforts, FloatingState, MAX_DOF, SpatialData, Vec3, chart::attitude_from_error,
    forward_dynamics_full, full_bias, full_mass_matrix, rk4_step,
};
use spacearm_urdf::Robot;

/// Trajectory length (s) and step (s): RK4 with torques held over each step.
pub const DURATION: f64 = 5.0;
pub const STEP: f64 = 1e-3;
/// Every this many steps a sample is recorded.
pub const SAMPLE_EVERY: usize = 100;

struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn vec3(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
}

fn state_json<const N: usize>(s: &FloatingState<N>) -> Value {
    json!({
        "position": s.position.as_slice(),
        "quaternion": s.orientation,
        "q": s.q.as_slice(),
        "v0": s.linear_velocity.as_slice(),
        "w0": s.angular_velocity.as_slice(),
        "qdot": s.qdot.as_slice(),
    })
}

/// Largest base speed (m/s), base rate (rad/s) and joint rate (rad/s) of a random state: about
/// twice the base rate (0.23 rad/s) and four times the joint rates (0.51 rad/s) that the
/// spatial-case3 controllers reach from their offset start, so that the velocity terms carry
/// weight in every comparison.
pub const BASE_SPEED: f64 = 0.5;
pub const BASE_RATE: f64 = 0.5;
pub const JOINT_RATE: f64 = 2.0;

fn random_state<const N: usize>(rng: &mut Rng) -> FloatingState<N> {
    let theta = rng.vec3(-1.7, 1.7);
    FloatingState {
        position: rng.vec3(-2.0, 2.0),
        orientation: attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &theta),
        q: SVector::from_fn(|_, _| rng.uniform(-3.1, 3.1)),
        linear_velocity: rng.vec3(-BASE_SPEED, BASE_SPEED),
        angular_velocity: rng.vec3(-BASE_RATE, BASE_RATE),
        qdot: SVector::from_fn(|_, _| rng.uniform(-JOINT_RATE, JOINT_RATE)),
    }
}

/// The trajectory's joint torques, the same law on both sides: a joint-space PD about the start
/// configuration plus a sinusoidal drive, `tau = A (u(t) - WN^2 (q - q0) - 2 ZETA WN qdot)`, with
/// `u_j(t) = DRIVE sin(w_j t + phi_j)` and `A` the free-floating joint-space inertia at the start
/// (the Schur complement `H_qq - H_qb H_bb^-1 H_bq` of the full inertia matrix), held over each
/// step at its value at the step start. The joints then keep the rates of a controlled arm (a
/// few rad/s) instead of drifting into configurations where two roll axes line up and a light
/// wrist spins: open-loop torques of 2-3 N·m spun the dual-arm robot's wrists up to 96 rad/s,
/// where the two engines' own RK4 trajectories drift apart by 5e-5 rad.
pub struct Drive {
    /// `A` (kg·m², row-major, one row per joint).
    pub a: Vec<Vec<f64>>,
    /// `q0` (rad, or m for a prismatic joint).
    pub q0: Vec<f64>,
}

/// The drive's acceleration amplitude (rad/s²), natural frequency (rad/s) and damping ratio.
pub const DRIVE: f64 = 1.0;
pub const WN: f64 = 2.0;
pub const ZETA: f64 = 0.7;

impl Drive {
    /// Joint torque k (N·m) at time t in joint state (q, qdot); the terms in the order
    /// scripts/oracle/compare.py adds them.
    pub fn torque(&self, k: usize, t: f64, q: &[f64], qdot: &[f64]) -> f64 {
        let mut tau = 0.0;
        for (j, a_kj) in self.a[k].iter().enumerate() {
            let w = 0.7 + 0.23 * j as f64;
            let phi = 0.4 * j as f64;
            let u = DRIVE * (w * t + phi).sin()
                - WN * WN * (q[j] - self.q0[j])
                - 2.0 * ZETA * WN * qdot[j];
            tau += a_kj * u;
        }
        tau
    }

    fn json(&self) -> Value {
        json!({"a": self.a, "q0": self.q0, "drive": DRIVE, "wn": WN, "zeta": ZETA})
    }
}

/// The free-floating joint-space inertia `H_qq - H_qb H_bb^-1 H_bq` of an `n`-joint robot from
/// its full `(6 + n)`-square inertia matrix.
fn joint_space_inertia(h: &[[f64; MAX_DOF]; MAX_DOF], n: usize) -> Vec<Vec<f64>> {
    let full = DMatrix::from_fn(6 + n, 6 + n, |i, j| h[i][j]);
    let base = full.view((0, 0), (6, 6)).into_owned();
    let coupling = full.view((0, 6), (6, n)).into_owned();
    let joints = full.view((6, 6), (n, n)).into_owned();
    let solved = base
        .cholesky()
        .expect("the base block of an inertia matrix is positive definite")
        .solve(&coupling);
    let reduced = joints - coupling.transpose() * solved;
    (0..n)
        .map(|i| reduced.row(i).iter().copied().collect())
        .collect()
}

/// The constant base torque of the trajectory (N·m, base frame): an attitude-control torque.
pub const BASE_TORQUE: [f64; 3] = [0.3, -0.2, 0.5];

fn case<const N: usize>(robot: &Robot, urdf: &Path, states: usize, seed: u64) -> Value {
    let model = &robot.model;
    let mut data = SpatialData::new();
    let mut rng = Rng(seed);
    let mut out = Vec::new();
    for _ in 0..states {
        let s = random_state::<N>(&mut rng);
        let efforts = Efforts {
            base_force: rng.vec3(-20.0, 20.0),
            base_torque: rng.vec3(-10.0, 10.0),
            tau: SVector::from_fn(|_, _| rng.uniform(-5.0, 5.0)),
        };
        let mut h = [[0.0; MAX_DOF]; MAX_DOF];
        full_mass_matrix(model, &mut data, &s, &mut h);
        let dof = model.dof();
        let h: Vec<Vec<f64>> = h[..dof].iter().map(|r| r[..dof].to_vec()).collect();
        let mut c = [0.0; MAX_DOF];
        full_bias(model, &mut data, &s, &mut c);
        let rate = forward_dynamics_full(model, &mut data, &s, &efforts).expect("dynamics");
        let mut acc = Vec::new();
        acc.extend_from_slice(rate.linear_velocity.as_slice());
        acc.extend_from_slice(rate.angular_velocity.as_slice());
        acc.extend_from_slice(rate.qdot.as_slice());
        out.push(json!({
            "state": state_json(&s),
            "base_force": efforts.base_force.as_slice(),
            "base_torque": efforts.base_torque.as_slice(),
            "tau": efforts.tau.as_slice(),
            "mass_matrix": h,
            "bias": &c[..dof],
            "acceleration": acc,
        }));
    }
    // The trajectory: a tumbling start, the joints driven (see Drive), a constant base torque.
    let mut s = random_state::<N>(&mut rng);
    let initial = state_json(&s);
    let mut h = [[0.0; MAX_DOF]; MAX_DOF];
    full_mass_matrix(model, &mut data, &s, &mut h);
    let drive = Drive {
        a: joint_space_inertia(&h, N),
        q0: s.q.as_slice().to_vec(),
    };
    let steps = (DURATION / STEP).round() as usize;
    let mut samples = vec![json!({"t": 0.0, "state": state_json(&s)})];
    for step in 0..steps {
        let t = step as f64 * STEP;
        let efforts = Efforts {
            base_force: Vec3::zeros(),
            base_torque: Vec3::from(BASE_TORQUE),
            tau: SVector::from_fn(|k, _| drive.torque(k, t, s.q.as_slice(), s.qdot.as_slice())),
        };
        s = rk4_step(model, &mut data, &s, &efforts, STEP).expect("step");
        if (step + 1) % SAMPLE_EVERY == 0 {
            samples.push(json!({"t": (step + 1) as f64 * STEP, "state": state_json(&s)}));
        }
    }
    json!({
        "urdf": urdf.display().to_string(),
        "coordinates": robot.coordinates,
        "states": out,
        "trajectory": {
            "initial": initial,
            "dt": STEP,
            "steps": steps,
            "sample_every": SAMPLE_EVERY,
            "base_torque": BASE_TORQUE,
            "drive": drive.json(),
            "torque": "tau_k = sum_j a[k][j] (drive sin((0.7 + 0.23 j) t + 0.4 j) - wn^2 (q_j - q0_j) - 2 zeta wn qdot_j), at the step start",
            "samples": samples,
        },
    })
}

/// Our values for `robot` (loaded from `urdf`) at `states` random states and along the
/// trajectory, as the JSON that scripts/oracle/compare.py reads.
pub fn case_json(robot: &Robot, urdf: &Path, states: usize, seed: u64) -> Value {
    match robot.model.joint_count() {
        2 => case::<2>(robot, urdf, states, seed),
        5 => case::<5>(robot, urdf, states, seed),
        7 => case::<7>(robot, urdf, states, seed),
        13 => case::<13>(robot, urdf, states, seed),
        n => panic!("no oracle case for {n} joints (add the size to case_json)"),
    }
}
