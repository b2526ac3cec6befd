//! Conservation on the shipped 7-joint and dual-arm robots, full floating plant, RK4.
//!
//! Derivation. With no external force or torque the system's linear momentum and its angular
//! momentum (about the fixed origin, hence also about the CoM once the CoM drift `L/M` is
//! accounted for) are constant in the world frame, whatever the joint torques, since those are
//! internal; with zero joint torques the kinetic energy is constant too (no potential). The
//! integrator only approximates these: RK4's error per unit time is O(dt⁴), so the step is chosen
//! small enough for a 1e-10 relative drift over 100 s.
use nalgebra::{SVector, Vector3};
use spacearm_model::spatial::{
    Efforts, FloatingState, FreeFloating, SpatialData, SpatialModel, chart::attitude_from_error,
    rk4_step, system_momentum,
};
use spacearm_model::{Dynamics, Matrix};
use spacearm_urdf::Robot;

fn robot(file: &str) -> Robot {
    Robot::from_file(format!(
        "{}/../../examples/robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// A tumbling start: base spinning at a few deg/s and drifting, joints moving.
fn start<const N: usize>() -> FloatingState<N> {
    FloatingState {
        position: Vector3::new(0.3, -0.2, 0.1),
        orientation: attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &Vector3::new(0.4, -0.3, 1.2)),
        q: SVector::from_fn(|k, _| 0.5 * ((k as f64) * 1.3).sin() + 0.3),
        linear_velocity: Vector3::new(0.02, -0.01, 0.015),
        angular_velocity: Vector3::new(0.03, -0.05, 0.04),
        qdot: SVector::from_fn(|k, _| 0.3 * ((k as f64) * 0.7 + 1.0).cos()),
    }
}

struct Drift {
    energy: f64,
    linear: f64,
    angular: f64,
}

fn run<const N: usize>(
    model: &SpatialModel, seconds: f64, dt: f64,
    tau: impl Fn(f64, &FloatingState<N>) -> SVector<f64, N>,
) -> Drift {
    let mut data = SpatialData::new();
    let mut s = start::<N>();
    let m0 = system_momentum(model, &mut data, &s);
    let steps = (seconds / dt).round() as usize;
    let mut d = Drift {
        energy: 0.0,
        linear: 0.0,
        angular: 0.0,
    };
    for step in 0..steps {
        let efforts = Efforts::joints(tau(step as f64 * dt, &s));
        s = rk4_step(model, &mut data, &s, &efforts, dt).unwrap();
        if step % 100 == 99 || step + 1 == steps {
            let m = system_momentum(model, &mut data, &s);
            d.energy = d
                .energy
                .max((m.kinetic_energy - m0.kinetic_energy).abs() / m0.kinetic_energy);
            d.linear = d
                .linear
                .max((m.linear - m0.linear).norm() / m0.linear.norm());
            d.angular = d.angular.max(
                (m.angular_about_origin - m0.angular_about_origin).norm()
                    / m0.angular_about_origin.norm(),
            );
        }
    }
    d
}

/// RK4 step (s) of the 100 s runs: RK4's drift scales as dt⁴; on the dual-arm robot 1e-3 s left
/// 5e-10 and 5e-4 s about 1e-10 (at the bound), 2.5e-4 s leaves about 1e-11.
const DT: f64 = 2.5e-4;

fn zero_torque<const N: usize>(file: &str) {
    let robot = robot(file);
    let d = run::<N>(&robot.model, 100.0, DT, |_, _| SVector::zeros());
    println!(
        "{file}: 100 s, zero torques, RK4 dt = {DT} s: relative drift energy {:.1e}, linear momentum \
         {:.1e}, angular momentum {:.1e}",
        d.energy, d.linear, d.angular
    );
    assert!(
        d.energy < 1e-10 && d.linear < 1e-10 && d.angular < 1e-10,
        "{file}"
    );
}

fn joint_torques<const N: usize>(file: &str) {
    let robot = robot(file);
    // Joint servos (internal torques) tracking a sinusoidal reference of 0.5 rad about the start:
    // `tau_k = D_kk (w² (q_ref - q) - 2 ζ w q̇)`, w = 2 rad/s, ζ = 0.7, with `D_kk` the joint's
    // reduced inertia at the start, so every joint moves by about half a radian at up to a few
    // tenths of rad/s, as an arm would (plain sinusoidal torques spin the light wrists up until
    // RK4's error grows with them).
    let mut ff = FreeFloating::<N>::new(&robot.model).unwrap();
    let q0 = start::<N>().q;
    let mut d0 = Matrix::<N>::zeros();
    ff.mass_matrix(&q0, &mut d0);
    let (w, zeta) = (2.0, 0.7);
    let dt = 5e-4;
    let d = run::<N>(&robot.model, 20.0, dt, |t, s| {
        SVector::from_fn(|k, _| {
            let q_ref = q0[k] + 0.5 * ((0.5 + 0.1 * k as f64) * t).sin();
            d0[(k, k)] * (w * w * (q_ref - s.q[k]) - 2.0 * zeta * w * s.qdot[k])
        })
    });
    println!(
        "{file}: 20 s, joint servo torques only, RK4 dt = {dt} s: relative drift linear momentum {:.1e}, angular \
         momentum {:.1e}",
        d.linear, d.angular
    );
    assert!(d.linear < 1e-10 && d.angular < 1e-10, "{file}");
}

#[test]
fn seven_joint_robot_conserves_energy_and_momentum_for_100_s() {
    zero_torque::<7>("satellite-7dof.urdf");
}

#[test]
fn dual_arm_robot_conserves_energy_and_momentum_for_100_s() {
    zero_torque::<13>("satellite-dual-arm.urdf");
}

#[test]
fn joint_torques_leave_the_momentum_of_the_seven_joint_robot_unchanged() {
    joint_torques::<7>("satellite-7dof.urdf");
}

#[test]
fn joint_torques_leave_the_momentum_of_the_dual_arm_robot_unchanged() {
    joint_torques::<13>("satellite-dual-arm.urdf");
}
