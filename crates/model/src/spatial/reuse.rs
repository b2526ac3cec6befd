//! No result depends on what an earlier evaluation left in a workspace: every algorithm and every
//! reduced model gives the same bits on a fresh workspace and on one filled with NaN (a read of
//! an entry the evaluation did not write first would carry the NaN into the result).

use nalgebra::{Matrix6, SVector, Vector6};

use super::algebra::{Force, Mat3, Motion, Pose, SpatialInertia, Vec3, rotation_rpy};
use super::data::SpatialData;
use super::fixtures::tree;
use super::reduction::ReducedData;
use super::{
    AttitudeControlled, Efforts, FloatingState, FreeFloating, MAX_BODIES, MAX_DOF, SpatialModel,
    attitude_step, forward_dynamics_full, frame_pose, full_bias, full_mass_matrix, rk4_step,
    system_momentum, zero_linear_momentum_velocity, zero_momentum_twist,
};
use crate::{Dynamics, Matrix, Vector};

const NAN: f64 = f64::NAN;

fn poisoned_data() -> SpatialData {
    let v = Vec3::from_element(NAN);
    let motion = Motion::new(v, v);
    let inertia = SpatialInertia {
        mass: NAN,
        first_moment: v,
        rotational: Mat3::from_element(NAN),
    };
    SpatialData {
        pose: [Pose::new(Mat3::from_element(NAN), v); MAX_BODIES],
        axis: [motion; MAX_BODIES],
        inertia: [inertia; MAX_BODIES],
        composite: [inertia; MAX_BODIES],
        column: [Force::new(v, v); MAX_BODIES],
        dof_body: [usize::MAX; MAX_DOF],
        dof_axis: [motion; MAX_DOF],
        velocity: [motion; MAX_BODIES],
        acceleration: [motion; MAX_BODIES],
        force: [Force::new(v, v); MAX_BODIES],
        mass: [[NAN; MAX_DOF]; MAX_DOF],
        bias: [NAN; MAX_DOF],
        factor: [[NAN; MAX_DOF]; MAX_DOF],
        articulated: [Matrix6::from_element(NAN); MAX_BODIES],
        articulated_bias: [Vector6::from_element(NAN); MAX_BODIES],
        aba_u: [Vector6::from_element(NAN); MAX_BODIES],
        aba_d: [NAN; MAX_BODIES],
        aba_tau: [NAN; MAX_BODIES],
        aba_c: [Vector6::from_element(NAN); MAX_BODIES],
        aba_acc: [Vector6::from_element(NAN); MAX_BODIES],
    }
}

fn poisoned() -> ReducedData {
    ReducedData {
        spatial: poisoned_data(),
        reduced: [[NAN; MAX_DOF]; MAX_DOF],
        elimination: [[NAN; MAX_DOF]; 6],
        elimination_derivative: [[NAN; MAX_DOF]; 6],
        derivative: [[NAN; MAX_DOF]; MAX_DOF],
        reduced_derivative: [[NAN; MAX_DOF]; MAX_DOF],
        term: [[NAN; MAX_DOF]; MAX_DOF],
    }
}

/// The fixture tree with an end-effector frame on its last link.
fn model() -> SpatialModel {
    let mut m = tree();
    m.add_frame(2, Pose::from_xyz_rpy([0.3, -0.1, 0.2], [0.1, 0.2, -0.3]))
        .unwrap();
    m
}

/// Everything a reduced model computes at one state, as bits.
fn evaluate<const N: usize>(
    model: &mut dyn Dynamics<N>, x: &Vector<N>, xd: &Vector<N>,
) -> Vec<u64> {
    let tau = Vector::<N>::from_fn(|i, _| 0.7 - 0.3 * i as f64);
    let (mut d, mut h, mut d2, mut h2) = (
        Matrix::<N>::zeros(),
        Matrix::<N>::zeros(),
        Matrix::<N>::zeros(),
        Matrix::<N>::zeros(),
    );
    let mut a = Vector::<N>::zeros();
    model.mass_matrix(x, &mut d);
    model.coriolis_matrix(x, xd, &mut h);
    model.mass_and_coriolis(x, xd, &mut d2, &mut h2);
    model.acceleration(x, xd, &tau, &mut a).unwrap();
    let all: Vec<f64> = d
        .iter()
        .chain(&h)
        .chain(&d2)
        .chain(&h2)
        .chain(&a)
        .copied()
        .collect();
    assert!(all.iter().all(|v| v.is_finite()));
    assert!(h.norm() > 0.0 && a.norm() > 0.0);
    all.iter().map(|v| v.to_bits()).collect()
}

fn bits(values: impl IntoIterator<Item = f64>) -> Vec<u64> {
    values.into_iter().map(f64::to_bits).collect()
}

#[test]
fn the_reduced_models_ignore_what_a_workspace_holds() {
    let m = model();
    let q = SVector::<f64, 3>::new(0.4, -0.3, 1.1);
    let qd = SVector::<f64, 3>::new(0.3, 0.7, -0.5);
    let r = rotation_rpy([0.2, -0.4, 0.9]);
    let run = |mut f: FreeFloating<'_, 3>| {
        let mut out = evaluate::<3>(&mut f, &q, &qd);
        out.extend(bits(f.bias(&q, &qd).iter().copied()));
        let t = f.base_twist(&q, &qd);
        out.extend(bits(t.angular.iter().chain(t.linear.iter()).copied()));
        out.extend(bits(
            f.generalized_jacobian(&q, &r, 0).unwrap().iter().copied(),
        ));
        out
    };
    let fresh = run(FreeFloating::<3>::new(&m).unwrap());
    let reused = run(FreeFloating::<3>::with_workspace(&m, poisoned()).unwrap());
    assert_eq!(fresh, reused);
    // And after evaluating elsewhere first.
    let mut used = FreeFloating::<3>::new(&m).unwrap();
    evaluate::<3>(&mut used, &(q * 2.0), &(qd * -1.5));
    assert_eq!(
        evaluate::<3>(&mut used, &q, &qd),
        fresh[..fresh.len() - 3 - 6 - 18].to_vec()
    );

    let x = SVector::<f64, 6>::new(0.2, -0.1, 0.3, 0.4, -0.3, 1.1);
    let xd = SVector::<f64, 6>::new(0.1, 0.2, -0.3, 0.3, 0.7, -0.5);
    let reference = [1.0, 0.0, 0.0, 0.0];
    let run = |mut a: AttitudeControlled<'_, 6>| {
        let mut out = evaluate::<6>(&mut a, &x, &xd);
        out.extend(bits(a.bias(&x, &xd).iter().copied()));
        out
    };
    let fresh = run(AttitudeControlled::<6>::new(&m, reference).unwrap());
    let reused = run(AttitudeControlled::<6>::with_workspace(&m, reference, poisoned()).unwrap());
    assert_eq!(fresh, reused);
}

#[test]
fn the_full_system_functions_ignore_what_a_workspace_holds() {
    let m = model();
    let state = FloatingState::<3> {
        position: Vec3::new(0.3, -0.2, 0.1),
        orientation: attitude_step(&[1.0, 0.0, 0.0, 0.0], &[Vec3::new(0.3, -0.2, 0.5); 3], 1.0),
        q: SVector::<f64, 3>::new(0.4, -0.3, 1.1),
        linear_velocity: Vec3::new(0.02, -0.01, 0.015),
        angular_velocity: Vec3::new(0.03, -0.05, 0.04),
        qdot: SVector::<f64, 3>::new(0.3, 0.7, -0.5),
    };
    let efforts = Efforts {
        base_force: Vec3::new(1.0, -2.0, 0.5),
        base_torque: Vec3::new(0.3, 0.1, -0.2),
        tau: SVector::<f64, 3>::new(0.5, -0.4, 0.2),
    };
    let run = |data: &mut SpatialData| {
        let mut out = Vec::new();
        let mut hm = [[0.0; MAX_DOF]; MAX_DOF];
        full_mass_matrix(&m, data, &state, &mut hm);
        out.extend(
            hm.iter()
                .take(m.dof())
                .flat_map(|row| row[..m.dof()].to_vec()),
        );
        let mut c = [0.0; MAX_DOF];
        full_bias(&m, data, &state, &mut c);
        out.extend(c[..m.dof()].iter().copied());
        let rate = forward_dynamics_full(&m, data, &state, &efforts).unwrap();
        out.extend(
            rate.linear_velocity
                .iter()
                .chain(&rate.angular_velocity)
                .chain(&rate.qdot)
                .copied(),
        );
        let next = rk4_step(&m, data, &state, &efforts, 1e-2).unwrap();
        out.extend(
            next.orientation
                .iter()
                .chain(next.q.iter())
                .chain(&next.qdot)
                .copied(),
        );
        let p = system_momentum(&m, data, &state);
        out.extend(
            p.linear
                .iter()
                .chain(&p.angular_about_com)
                .chain(&p.com)
                .copied(),
        );
        out.push(p.kinetic_energy);
        out.extend(frame_pose(&m, data, &state, 0).translation.iter().copied());
        let t = zero_momentum_twist(&m, data, state.q.as_slice(), state.qdot.as_slice()).unwrap();
        out.extend(t.angular.iter().chain(&t.linear).copied());
        let w = Vec3::new(0.1, -0.2, 0.3);
        out.extend(
            zero_linear_momentum_velocity(&m, data, &w, state.qdot.as_slice())
                .unwrap()
                .iter()
                .copied(),
        );
        assert!(out.iter().all(|v| v.is_finite()));
        bits(out)
    };
    assert_eq!(run(&mut SpatialData::new()), run(&mut poisoned_data()));
}
