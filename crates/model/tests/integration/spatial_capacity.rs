//! The spatial model's documented capacity (`spatial::MAX_JOINTS` joints, `MAX_BODIES` bodies
//! with the base): a tree at the limit builds and gives a positive definite reduced inertia, and
//! one more body or coordinate is refused with the limit named; and both reduced models
//! (free floating, attitude controlled) accelerate as their own `D` and `H` say.

use crate::spatial_support::random_model;
use spacearm_model::spatial::{
    FreeFloating, JointKind, MAX_BODIES, MAX_JOINTS, Mat3, Pose, SpatialError, Vec3, rigid_inertia,
};
use spacearm_model::{Dynamics, Matrix, Vector};

#[test]
fn sixteen_joints_and_seventeen_bodies_fit() {
    assert_eq!(MAX_JOINTS, 16);
    assert_eq!(MAX_BODIES, MAX_JOINTS + 1);
    let model = random_model(11, MAX_JOINTS, true);
    assert_eq!(model.joint_count(), 16);
    assert_eq!(model.body_count(), 17);
    // The free-floating reduced model on all 16 joints: D is symmetric positive definite.
    let mut reduced = FreeFloating::<16>::new(&model).unwrap();
    let q = Vector::<16>::from_fn(|i, _| 0.1 * i as f64 - 0.7);
    let mut d = Matrix::<16>::zeros();
    reduced.mass_matrix(&q, &mut d);
    assert!((d - d.transpose()).amax() <= 1e-9 * d.amax());
    assert!(
        d.cholesky().is_some(),
        "D of the 16-joint tree is not positive definite"
    );
}

#[test]
fn one_body_or_coordinate_more_is_refused() {
    let mut model = random_model(12, MAX_JOINTS - 1, false);
    let inertia = rigid_inertia(1.0, Vec3::zeros(), Mat3::identity() * 0.1).unwrap();
    let axis = Vec3::new(0.0, 0.0, 1.0);
    // A coordinate index past the last is refused even while a body still fits.
    let err = model
        .add_body(
            0,
            Pose::IDENTITY,
            JointKind::Revolute,
            axis,
            MAX_JOINTS,
            inertia,
        )
        .unwrap_err();
    assert!(
        matches!(err, SpatialError::BadCoordinate { coordinate: 16 }),
        "{err:?}"
    );
    // The 16th joint fits; the 17th is one body too many.
    let last = (0..MAX_JOINTS)
        .find(|&c| {
            model
                .add_body(0, Pose::IDENTITY, JointKind::Revolute, axis, c, inertia)
                .is_ok()
        })
        .expect("one coordinate was still free");
    assert!(last < MAX_JOINTS);
    let err = model
        .add_body(0, Pose::IDENTITY, JointKind::Revolute, axis, 0, inertia)
        .unwrap_err();
    assert!(
        matches!(err, SpatialError::TooManyBodies { max: 17 }),
        "{err:?}"
    );
}

/// The model's `acceleration` at `(q, qdot, tau)` equals `D(q)⁻¹ (tau - H(q, qdot) qdot)` from its
/// own `D` and `H` (to 1e-10 relative), and is not trivially small.
fn accelerates_as_d_and_h_say<const N: usize, M: Dynamics<N>>(
    model: &mut M, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>,
) {
    let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
    model.mass_matrix(q, &mut d);
    model.coriolis_matrix(q, qdot, &mut h);
    let want = d
        .cholesky()
        .expect("D is positive definite")
        .solve(&(tau - h * qdot));
    let mut qddot = Vector::<N>::zeros();
    model.acceleration(q, qdot, tau, &mut qddot).unwrap();
    assert!(
        (qddot - want).amax() <= 1e-10 * want.amax(),
        "{qddot} against {want}"
    );
    assert!(want.amax() > 0.1);
}

#[test]
fn reduced_models_accelerate_as_their_d_and_h_say() {
    use crate::spatial_support::paper_model;
    use spacearm_model::spatial::AttitudeControlled;
    let model = paper_model();
    // Free floating: the articulated-body route against D⁻¹ (tau - H qdot).
    let mut free = FreeFloating::<2>::new(&model).unwrap();
    accelerates_as_d_and_h_say(
        &mut free,
        &Vector::<2>::new(0.4, -1.1),
        &Vector::<2>::new(0.8, -0.5),
        &Vector::<2>::new(1.5, -0.7),
    );
    // Attitude controlled, in the chart about a tilted reference.
    let (s, c) = 0.2f64.sin_cos();
    let reference = [c, 0.0, s, 0.0];
    let mut held = AttitudeControlled::<5>::new(&model, reference).unwrap();
    assert_eq!(held.reference(), &reference);
    accelerates_as_d_and_h_say(
        &mut held,
        &Vector::<5>::from([0.1, -0.2, 0.3, 0.4, -1.1]),
        &Vector::<5>::from([0.3, 0.1, -0.2, 0.8, -0.5]),
        &Vector::<5>::from([2.0, -1.0, 0.5, 1.5, -0.7]),
    );
}
