//! Invariants of the spatial model on random trees (random topology, placements, axes, full
//! inertias, prismatic joints, coordinates in random order).
//!
//! Derivations tested here:
//! - Power balance: `T = ½ νᵀ H ν` and `H ν̇ + c = Q` give `dT/dt = νᵀ Q` (the gyroscopic terms
//!   do no work), so the bias and inertia matrix are checked together against the energy.
//! - `∂H/∂q_i` (analytic, from the CRBA) against central differences of the CRBA.
//! - Reduced free-floating model: `D = H*` is symmetric positive definite (a Schur complement of
//!   an SPD matrix); `Ḋ - 2H` is skew (metric compatibility of the Christoffel symbols:
//!   `H + Hᵀ = Ḋ`); and `H qdot = c*` with `c*` from Newton–Euler at the zero-momentum base
//!   twist: the reduction at zero momentum is Lagrangian with kinetic energy `½ q̇ᵀ H* q̇`
//!   (Routh reduction with zero momentum), so its Coriolis forces are the Christoffel ones.
//! - The same three for the attitude-controlled model in the rotation-vector chart.
//! - Momentum: with no base wrench the world-frame momentum is constant for any joint torques.
#![allow(clippy::needless_range_loop)] // matrix and vector entries by index, as in the formulas

use crate::spatial_support::{Rng, christoffel_fd, mass_rate, random_model, random_vector};
use nalgebra::SVector;
use proptest::prelude::{ProptestConfig, any, prop_assert, proptest};
use spacearm_model::spatial::{
    AttitudeControlled, Efforts, FloatingState, FreeFloating, SpatialData, Vec3,
    attitude_forward_dynamics, chart::attitude_from_error, chart_rate, crba, factorize,
    forward_dynamics_full, frame_pose, free_floating_forward_dynamics, full_bias, full_mass_matrix,
    kinematics, mass_matrix_derivative, rk4_step, system_momentum, zero_momentum_base_twist,
    zero_momentum_twist,
};
use spacearm_model::{Dynamics, Matrix, ScaledModel, Vector};
use spacearm_test_support::max_abs;

const N: usize = 6;
const NA: usize = N + 3;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn random_state(rng: &mut Rng) -> FloatingState<N> {
    let theta = rng.vec3(-2.0, 2.0);
    FloatingState {
        position: rng.vec3(-1.0, 1.0),
        orientation: attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &theta),
        q: random_vector(rng, -3.0, 3.0),
        linear_velocity: rng.vec3(-0.5, 0.5),
        angular_velocity: rng.vec3(-0.5, 0.5),
        qdot: random_vector(rng, -1.5, 1.5),
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn the_zero_momentum_twist_cancels_the_momentum_and_agrees_with_the_factorised_route(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let mut rng = Rng::new(seed.wrapping_add(11));
        let mut data = SpatialData::new();
        let mut s = random_state(&mut rng);
        let twist = zero_momentum_twist(&model, &mut data, s.q.as_slice(), s.qdot.as_slice()).unwrap();
        // The route through the system inertia: CRBA, its factorisation, the eliminated rates.
        kinematics(&model, &mut data, s.q.as_slice());
        crba(&model, &mut data);
        factorize(&model, &mut data).unwrap();
        let by_crba = zero_momentum_base_twist(&model, &data, s.qdot.as_slice());
        let size = 1.0 + by_crba.angular.norm() + by_crba.linear.norm();
        prop_assert!((twist.angular - by_crba.angular).norm() <= 1e-13 * size);
        prop_assert!((twist.linear - by_crba.linear).norm() <= 1e-13 * size);
        s.angular_velocity = twist.angular;
        s.linear_velocity = s.rotation() * twist.linear;
        let m = system_momentum(&model, &mut data, &s);
        let scale = 1.0 + m.kinetic_energy.sqrt();
        prop_assert!(m.linear.norm() <= 1e-12 * scale, "linear momentum {}", m.linear);
        prop_assert!(m.angular_about_com.norm() <= 1e-12 * scale, "angular momentum {}", m.angular_about_com);
    }

    #[test]
    fn power_balance_of_the_full_system(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let mut rng = Rng::new(seed.wrapping_add(1));
        let mut data = SpatialData::new();
        let s = random_state(&mut rng);
        let efforts = Efforts {
            base_force: rng.vec3(-10.0, 10.0),
            base_torque: rng.vec3(-10.0, 10.0),
            tau: random_vector(&mut rng, -5.0, 5.0),
        };
        let rate = forward_dynamics_full(&model, &mut data, &s, &efforts).unwrap();
        let h = 1e-5;
        let energy = |st: &FloatingState<N>, data: &mut SpatialData| system_momentum(&model, data, st).kinetic_energy;
        let plus = spacearm_model::spatial::advance(&s, &rate, h);
        let minus = spacearm_model::spatial::advance(&s, &rate, -h);
        let dtdt = (energy(&plus, &mut data) - energy(&minus, &mut data)) / (2.0 * h);
        let power = s.linear_velocity.dot(&efforts.base_force)
            + s.angular_velocity.dot(&efforts.base_torque)
            + s.qdot.dot(&efforts.tau);
        let scale = power.abs() + rate.qdot.norm() + 1.0;
        prop_assert!((dtdt - power).abs() < 1e-6 * scale, "dT/dt {dtdt} vs power {power}");
        // And the equations themselves: H ν̇ + c = Q.
        let mut hm = [[0.0; 22]; 22];
        full_mass_matrix(&model, &mut data, &s, &mut hm);
        let mut c = [0.0; 22];
        full_bias(&model, &mut data, &s, &mut c);
        let mut nudot = [0.0; 22];
        nudot[..3].copy_from_slice(rate.linear_velocity.as_slice());
        nudot[3..6].copy_from_slice(rate.angular_velocity.as_slice());
        nudot[6..6 + N].copy_from_slice(rate.qdot.as_slice());
        let mut q = [0.0; 22];
        q[..3].copy_from_slice(efforts.base_force.as_slice());
        q[3..6].copy_from_slice(efforts.base_torque.as_slice());
        q[6..6 + N].copy_from_slice(efforts.tau.as_slice());
        for i in 0..6 + N {
            let lhs: f64 = (0..6 + N).map(|j| hm[i][j] * nudot[j]).sum::<f64>() + c[i];
            prop_assert!((lhs - q[i]).abs() < 1e-9 * (1.0 + q[i].abs()), "row {i}: {lhs} vs {}", q[i]);
        }
    }

    #[test]
    fn mass_matrix_derivative_matches_central_differences(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let mut rng = Rng::new(seed.wrapping_add(2));
        let q: Vector<N> = random_vector(&mut rng, -3.0, 3.0);
        let mut data = SpatialData::new();
        let mut plus = SpatialData::new();
        let mut minus = SpatialData::new();
        kinematics(&model, &mut data, q.as_slice());
        crba(&model, &mut data);
        let mut dh = [[0.0; 22]; 22];
        let h = 1e-6;
        for i in 0..N {
            mass_matrix_derivative(&model, &data, i, &mut dh);
            let mut e = q;
            e[i] += h;
            kinematics(&model, &mut plus, e.as_slice());
            crba(&model, &mut plus);
            e[i] -= 2.0 * h;
            kinematics(&model, &mut minus, e.as_slice());
            crba(&model, &mut minus);
            for a in 0..6 + N {
                for b in 0..6 + N {
                    let fd = (plus.inertia_matrix_local()[a][b] - minus.inertia_matrix_local()[a][b]) / (2.0 * h);
                    prop_assert!((fd - dh[a][b]).abs() < 1e-6 * (1.0 + fd.abs()),
                        "∂H[{a}][{b}]/∂q{i}: analytic {} fd {fd}", dh[a][b]);
                }
            }
        }
    }

    #[test]
    fn free_floating_model_is_spd_skew_and_christoffel_equals_newton_euler(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let mut ff = FreeFloating::<N>::new(&model).unwrap();
        let mut rng = Rng::new(seed.wrapping_add(3));
        let q: Vector<N> = random_vector(&mut rng, -3.0, 3.0);
        let qdot: Vector<N> = random_vector(&mut rng, -1.5, 1.5);
        let mut d = Matrix::<N>::zeros();
        let mut h = Matrix::<N>::zeros();
        ff.mass_and_coriolis(&q, &qdot, &mut d, &mut h);
        let scale = max_abs(&d);
        prop_assert!(max_abs(&(d - d.transpose())) <= 1e-13 * scale);
        let eig = d.symmetric_eigen().eigenvalues.min();
        prop_assert!(eig > 0.0, "smallest eigenvalue {eig}");
        let ddot = mass_rate(&mut ff, &q, &qdot, 1e-6);
        let skew = ddot - h * 2.0;
        prop_assert!(max_abs(&(skew + skew.transpose())) < 1e-7 * (1.0 + max_abs(&ddot)));
        // H qdot = c* (Newton–Euler at the zero-momentum twist).
        let c = ff.bias(&q, &qdot);
        let hq = h * qdot;
        prop_assert!((hq - c).norm() <= 1e-10 * (1.0 + c.norm()), "H q̇ {hq} vs c* {c}");
        // The controllers' route: the same H* and c*, bit for bit, from one factorisation, and
        // through the scaled nominal model `kappa (H*, c*)`.
        prop_assert!(ff.direct_bias());
        let by_ref = &mut ff;
        prop_assert!(Dynamics::<N>::direct_bias(&by_ref));
        let (mut d2, mut b2) = (Matrix::<N>::zeros(), Vector::<N>::zeros());
        ff.mass_and_bias(&q, &qdot, &mut d2, &mut b2);
        prop_assert!(d2 == d && b2 == c, "mass_and_bias differs from mass_matrix and bias");
        let mut scaled = ScaledModel { model: ff.clone(), kappa: 0.8 };
        prop_assert!(scaled.direct_bias());
        scaled.mass_and_bias(&q, &qdot, &mut d2, &mut b2);
        prop_assert!(d2 == d * 0.8 && b2 == c * 0.8);
        // And the analytic Christoffel matrix equals the one from finite differences of H*.
        let fd = christoffel_fd(&mut ff, &q, &qdot, 1e-5);
        prop_assert!(max_abs(&(fd - h)) < 1e-7 * (1.0 + max_abs(&h)));
        prop_assert!((fd * qdot - c).norm() < 1e-7 * (1.0 + c.norm()));
    }

    #[test]
    fn attitude_model_is_spd_skew_and_christoffel_equals_newton_euler(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let reference = attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &Vec3::new(0.3, -0.1, 0.2));
        let mut att = AttitudeControlled::<NA>::new(&model, reference).unwrap();
        let mut rng = Rng::new(seed.wrapping_add(4));
        let mut x: Vector<NA> = random_vector(&mut rng, -3.0, 3.0);
        // Keep |θ| below π.
        let theta = Vec3::new(x[0], x[1], x[2]);
        let t = theta.norm();
        if t > 3.0 {
            for i in 0..3 { x[i] *= 3.0 / t; }
        }
        let xdot: Vector<NA> = random_vector(&mut rng, -1.5, 1.5);
        let mut d = Matrix::<NA>::zeros();
        let mut h = Matrix::<NA>::zeros();
        att.mass_and_coriolis(&x, &xdot, &mut d, &mut h);
        prop_assert!(max_abs(&(d - d.transpose())) <= 1e-13 * max_abs(&d));
        prop_assert!(d.symmetric_eigen().eigenvalues.min() > 0.0);
        let ddot = mass_rate(&mut att, &x, &xdot, 1e-6);
        let skew = ddot - h * 2.0;
        prop_assert!(max_abs(&(skew + skew.transpose())) < 1e-7 * (1.0 + max_abs(&ddot)));
        let c = att.bias(&x, &xdot);
        prop_assert!((h * xdot - c).norm() <= 1e-10 * (1.0 + c.norm()), "H ẋ {} vs c {c}", h * xdot);
        prop_assert!(att.direct_bias());
        let (mut d2, mut b2) = (Matrix::<NA>::zeros(), Vector::<NA>::zeros());
        att.mass_and_bias(&x, &xdot, &mut d2, &mut b2);
        prop_assert!(d2 == d && b2 == c, "mass_and_bias differs from mass_matrix and bias");
        let fd = christoffel_fd(&mut att, &x, &xdot, 1e-5);
        prop_assert!(max_abs(&(fd - h)) < 1e-7 * (1.0 + max_abs(&h)));
    }

    #[test]
    fn reduced_forward_dynamics_agree_with_the_full_system(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let mut rng = Rng::new(seed.wrapping_add(5));
        let mut data = SpatialData::new();
        let q: Vector<N> = random_vector(&mut rng, -3.0, 3.0);
        let qdot: Vector<N> = random_vector(&mut rng, -1.5, 1.5);
        let tau: Vector<N> = random_vector(&mut rng, -5.0, 5.0);
        // Free floating: the full system started at zero momentum.
        let mut ff = FreeFloating::<N>::new(&model).unwrap();
        let twist = ff.base_twist(&q, &qdot);
        let mut s = random_state(&mut rng);
        s.q = q;
        s.qdot = qdot;
        s.angular_velocity = twist.angular;
        s.linear_velocity = s.rotation() * twist.linear;
        let mom = system_momentum(&model, &mut data, &s);
        prop_assert!(mom.linear.norm() < 1e-10 && mom.angular_about_origin.norm() < 1e-9);
        let full = forward_dynamics_full(&model, &mut data, &s, &Efforts::joints(tau)).unwrap();
        let mut qdd = [0.0; N];
        free_floating_forward_dynamics(&model, &mut data, q.as_slice(), qdot.as_slice(), tau.as_slice(), &mut qdd).unwrap();
        let qdd = SVector::<f64, N>::from(qdd);
        prop_assert!((qdd - full.qdot).norm() < 1e-9 * (1.0 + qdd.norm()));
        // And D q̈ + H q̇ = τ with the reduced model.
        let mut d = Matrix::<N>::zeros();
        let mut h = Matrix::<N>::zeros();
        ff.mass_and_coriolis(&q, &qdot, &mut d, &mut h);
        prop_assert!((d * qdd + h * qdot - tau).norm() < 1e-9 * (1.0 + tau.norm()));

        // Attitude controlled: base torque, zero linear momentum.
        let reference = [1.0, 0.0, 0.0, 0.0];
        let mut att = AttitudeControlled::<NA>::new(&model, reference).unwrap();
        let omega = rng.vec3(-0.5, 0.5);
        let torque = rng.vec3(-10.0, 10.0);
        let mut out = [0.0; NA];
        attitude_forward_dynamics(&model, &mut data, q.as_slice(), &omega, qdot.as_slice(), &torque, tau.as_slice(), &mut out).unwrap();
        // The full system with this ω, the linear velocity of zero linear momentum, and the torque.
        let mut s2 = s;
        s2.angular_velocity = omega;
        // Find v0 with zero linear momentum: linear momentum is affine in v0 (mass M).
        s2.linear_velocity = Vec3::zeros();
        let p0 = system_momentum(&model, &mut data, &s2).linear;
        s2.linear_velocity = -p0 / model.total_mass();
        prop_assert!(system_momentum(&model, &mut data, &s2).linear.norm() < 1e-10);
        let efforts = Efforts { base_force: Vec3::zeros(), base_torque: torque, tau };
        let full = forward_dynamics_full(&model, &mut data, &s2, &efforts).unwrap();
        for a in 0..3 {
            prop_assert!((out[a] - full.angular_velocity[a]).abs() < 1e-9 * (1.0 + full.angular_velocity.norm()));
        }
        for k in 0..N {
            prop_assert!((out[3 + k] - full.qdot[k]).abs() < 1e-9 * (1.0 + full.qdot.norm()));
        }
        // In the chart: D ẍ + H ẋ = Tᵀ (n_b, τ), with θ̇ = J_r⁻¹ ω and ẍ from the full rates.
        let theta = spacearm_model::spatial::chart::attitude_error(&reference, &s2.orientation);
        let thetadot = chart_rate(&theta, &omega);
        let mut x = Vector::<NA>::zeros();
        let mut xdot = Vector::<NA>::zeros();
        for a in 0..3 { x[a] = theta[a]; xdot[a] = thetadot[a]; }
        for k in 0..N { x[3 + k] = q[k]; xdot[3 + k] = qdot[k]; }
        let t = att.rate_map(&x);
        let mut d = Matrix::<NA>::zeros();
        let mut h = Matrix::<NA>::zeros();
        att.mass_and_coriolis(&x, &xdot, &mut d, &mut h);
        let mut generalized = Vector::<NA>::zeros();
        for a in 0..3 { generalized[a] = torque[a]; }
        for k in 0..N { generalized[3 + k] = tau[k]; }
        let xddot = d.cholesky().unwrap().solve(&(t.transpose() * generalized - h * xdot));
        // ω̇ = J_r θ̈ + J̇_r θ̇ must be the full model's ω̇.
        let h_fd = 1e-6;
        let th = Vec3::new(x[0], x[1], x[2]);
        let thd = Vec3::new(xdot[0], xdot[1], xdot[2]);
        let jdot = (spacearm_model::spatial::chart::right_jacobian(&(th + thd * h_fd))
            - spacearm_model::spatial::chart::right_jacobian(&(th - thd * h_fd))) / (2.0 * h_fd);
        let wdot = spacearm_model::spatial::chart::right_jacobian(&th) * Vec3::new(xddot[0], xddot[1], xddot[2]) + jdot * thd;
        prop_assert!((wdot - full.angular_velocity).norm() < 1e-6 * (1.0 + wdot.norm()), "{wdot} vs {}", full.angular_velocity);
        // The joint accelerations take no finite difference: as tight as the free-floating ones above.
        for k in 0..N {
            prop_assert!((xddot[3 + k] - full.qdot[k]).abs() < 1e-9 * (1.0 + full.qdot.norm()), "{} vs {}", xddot[3 + k], full.qdot[k]);
        }
    }

    #[test]
    fn generalized_jacobian_gives_the_frame_twist_at_zero_momentum(seed in any::<u64>()) {
        let model = random_model(seed, N, true);
        let mut ff = FreeFloating::<N>::new(&model).unwrap();
        let mut rng = Rng::new(seed.wrapping_add(6));
        let mut data = SpatialData::new();
        let mut s = random_state(&mut rng);
        let twist = ff.base_twist(&s.q, &s.qdot);
        s.angular_velocity = twist.angular;
        s.linear_velocity = s.rotation() * twist.linear;
        let rate = forward_dynamics_full(&model, &mut data, &s, &Efforts::joints(Vector::<N>::zeros())).unwrap();
        let h = 1e-6;
        let mut plus = spacearm_model::spatial::advance(&s, &rate, h);
        let mut minus = spacearm_model::spatial::advance(&s, &rate, -h);
        plus.orientation = spacearm_model::spatial::normalize_quaternion(&plus.orientation);
        minus.orientation = spacearm_model::spatial::normalize_quaternion(&minus.orientation);
        for frame in 0..model.frames().len() {
            let j = ff.generalized_jacobian(&s.q, &s.rotation(), frame).unwrap();
            let v = j * s.qdot;
            let pp = frame_pose(&model, &mut data, &plus, frame);
            let pm = frame_pose(&model, &mut data, &minus, frame);
            let lin = (pp.translation - pm.translation) / (2.0 * h);
            let dr = pp.rotation * pm.rotation.transpose();
            let ang = spacearm_model::spatial::chart::log_so3(&dr) / (2.0 * h);
            let lin_j = Vec3::new(v[0], v[1], v[2]);
            let ang_j = Vec3::new(v[3], v[4], v[5]);
            prop_assert!((lin - lin_j).norm() < 1e-6 * (1.0 + lin.norm()), "frame {frame}: {lin} vs {lin_j}");
            prop_assert!((ang - ang_j).norm() < 1e-6 * (1.0 + ang.norm()), "frame {frame}: {ang} vs {ang_j}");
            // The base's reaction Jacobian gives the base's angular velocity (world), to round-off.
            let (j6, reaction) = ff.task_jacobians(&s.q, &s.rotation(), frame).unwrap();
            prop_assert!(j6 == j);
            let w_base = s.rotation() * s.angular_velocity;
            let w_j = reaction * s.qdot;
            prop_assert!((w_base - w_j).norm() < 1e-12 * (1.0 + w_base.norm()), "{w_base} vs {w_j}");
        }
    }
}

/// With joint torques only, the world-frame linear momentum and the angular momentum (about the
/// CoM and about the origin) keep their initial, non-zero values, and the CoM moves uniformly.
#[test]
fn joint_torques_leave_the_momentum_unchanged() {
    let model = random_model(7, N, true);
    let mut rng = Rng::new(8);
    let mut data = SpatialData::new();
    let mut s = random_state(&mut rng);
    let m0 = system_momentum(&model, &mut data, &s);
    let dt = 1e-3;
    let mut worst = [0.0f64; 3];
    for step in 0..2000 {
        let t = step as f64 * dt;
        let tau = SVector::<f64, N>::from_fn(|k, _| 3.0 * (1.3 * t + k as f64).sin());
        s = rk4_step(&model, &mut data, &s, &Efforts::joints(tau), dt).unwrap();
        let m = system_momentum(&model, &mut data, &s);
        worst[0] = worst[0].max((m.linear - m0.linear).norm() / m0.linear.norm());
        worst[1] = worst[1]
            .max((m.angular_about_com - m0.angular_about_com).norm() / m0.angular_about_com.norm());
        worst[2] = worst[2].max(
            (m.angular_about_origin - m0.angular_about_origin).norm()
                / m0.angular_about_origin.norm(),
        );
        let expected_com = m0.com + m0.linear / model.total_mass() * (t + dt);
        assert!((m.com - expected_com).norm() < 1e-9, "CoM drift at {t}");
    }
    println!("relative momentum drift over 2 s with joint torques: {worst:?}");
    assert!(worst.iter().all(|&w| w < 1e-10), "{worst:?}");
}
