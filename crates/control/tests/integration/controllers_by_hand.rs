//! HOSMC (docs/SPEC.md §3.7), NFTSMC-DO (§3.6) and the computed-torque PD (§3.9), every term
//! written out here from SPEC's formulas. HOSMC's super-twisting integral and the observer state
//! start from their stated initial values and advance by forward Euler at the control period, so
//! both are followed over two samples.
//!
//! - HOSMC: `tau = D0 [v_eq - k1 sig(s)^(1/2) + z] + H0 qdot`, `z(0) = 0`,
//!   `z(k+1) = z(k) - Tc k2 sign(s(k))`; `k1 = 10`, `k2 = 20`.
//! - NFTSMC-DO: `tau = D0 [v_eq - Gamma_hat - eps sign(s) - N s] + H0 qdot` with
//!   `Gamma_hat = z + L qdot`, `z(0) = -L qdot(0)` (so `Gamma_hat(0) = 0`) and
//!   `z(k+1) = z(k) + Tc (-L z(k) - L (D0^-1 (tau(k) - H0 qdot(k)) + L qdot(k)))`; `L = 50`,
//!   `eps = 0.5`, `N = 20`.
//! - PD: `tau = D0 (qddot_d - Kd edot - Kp e) + H0 qdot`, per-coordinate gains.
//!
//! `v_eq = qddot_d - (1/(b2 g2)) (1 + b1 g1 |e|^(g1-1)) sig(edot)^(2-g2)` with the paper's
//! surface `b1 = b2 = 1`, `g1 = 2`, `g2 = 5/3`.

use crate::common::{paper_robot, sgn, sig};
use approx::assert_relative_eq;
use spacearm_control::{
    AnyController, ComputedTorquePdConfig, ControlInput, Controller, ControllerConfig, Nftsmc,
    NftsmcConfig, PdGains, PerCoordinate,
};
use spacearm_model::{ChainParams, Dynamics, Matrix, TwoLinkClosedForm, Vector};

const G1: f64 = 2.0;
const G2: f64 = 5.0 / 3.0;
const TC: f64 = 1e-3;

/// Two samples' inputs: errors of both signs and of different sizes on each coordinate.
fn inputs() -> [ControlInput<3>; 2] {
    [
        ControlInput {
            t: 0.0,
            q: Vector::<3>::new(0.7, -0.4, 1.9),
            qdot: Vector::<3>::new(-0.3, 0.8, 0.05),
            q_d: Vector::<3>::new(0.2, 0.1, 1.2),
            qdot_d: Vector::<3>::new(0.1, -0.2, 0.3),
            qddot_d: Vector::<3>::new(0.5, -1.5, 0.25),
        },
        ControlInput {
            t: TC,
            q: Vector::<3>::new(0.69, -0.39, 1.91),
            qdot: Vector::<3>::new(-0.35, 0.9, -0.6),
            q_d: Vector::<3>::new(0.21, 0.09, 1.25),
            qdot_d: Vector::<3>::new(0.12, -0.25, 0.2),
            qddot_d: Vector::<3>::new(0.4, -1.2, 0.3),
        },
    ]
}

/// The paper surface `s` and the acceleration `v_eq` for each coordinate.
fn surface_and_equivalent(x: &ControlInput<3>) -> (Vector<3>, Vector<3>) {
    let mut s = Vector::<3>::zeros();
    let mut v_eq = Vector::<3>::zeros();
    for i in 0..3 {
        let e = x.q[i] - x.q_d[i];
        let ed = x.qdot[i] - x.qdot_d[i];
        s[i] = e + sig(e, G1) + sig(ed, G2);
        v_eq[i] =
            x.qddot_d[i] - (1.0 / G2) * (1.0 + G1 * e.abs().powf(G1 - 1.0)) * sig(ed, 2.0 - G2);
    }
    (s, v_eq)
}

fn d_and_h(plant: &mut TwoLinkClosedForm, x: &ControlInput<3>) -> (Matrix<3>, Matrix<3>) {
    let mut d = Matrix::<3>::zeros();
    let mut h = Matrix::<3>::zeros();
    plant.mass_and_coriolis(&x.q, &x.qdot, &mut d, &mut h);
    (d, h)
}

fn assert_torque(got: &Vector<3>, expected: &Vector<3>, what: &str) {
    for i in 0..3 {
        assert_relative_eq!(
            got[i],
            expected[i],
            epsilon = 1e-11 * (1.0 + expected.amax())
        );
    }
    assert!(got.iter().all(|t| t.is_finite()), "{what}: {got:?}");
}

#[test]
fn hosmc_two_samples_by_hand() {
    let mut plant = paper_robot();
    let mut c = AnyController::<3>::new(&ControllerConfig::default_for("hosmc").unwrap()).unwrap();
    let (k1, k2) = (10.0, 20.0);
    let mut z = Vector::<3>::zeros();
    for (k, x) in inputs().iter().enumerate() {
        let (s, v_eq) = surface_and_equivalent(x);
        let (d, h) = d_and_h(&mut plant, x);
        let v = Vector::<3>::from_fn(|i, _| v_eq[i] - k1 * sig(s[i], 0.5) + z[i]);
        let expected = d * v + h * x.qdot;
        let mut tau = Vector::<3>::zeros();
        c.update(x, &mut plant, TC, &mut tau).unwrap();
        assert_torque(&tau, &expected, &format!("HOSMC sample {k}"));
        z -= Vector::<3>::from_fn(|i, _| TC * k2 * sgn(s[i]));
        let sig = c.signals();
        assert_eq!(sig.s.unwrap(), s, "sample {k}");
        let state = sig.reaching_state.unwrap();
        for i in 0..3 {
            assert_relative_eq!(state[i], z[i], epsilon = 1e-15);
        }
        // No bound, no proportional gain, no observer: nothing of theirs is reported.
        assert_eq!(sig.rho_hat, None, "sample {k}");
        assert_eq!(sig.n_hat, None, "sample {k}");
        assert_eq!(sig.disturbance_estimate, None, "sample {k}");
    }
    // A reset starts the integral again from z = 0.
    c.reset();
    let [x0, _] = inputs();
    let (mut first, mut again) = (Vector::<3>::zeros(), Vector::<3>::zeros());
    let mut fresh =
        AnyController::<3>::new(&ControllerConfig::default_for("hosmc").unwrap()).unwrap();
    fresh.update(&x0, &mut plant, TC, &mut first).unwrap();
    c.update(&x0, &mut plant, TC, &mut again).unwrap();
    assert_eq!(again, first);
}

#[test]
fn nftsmc_do_two_samples_by_hand() {
    let mut plant = paper_robot();
    let mut c =
        AnyController::<3>::new(&ControllerConfig::default_for("nftsmc_do").unwrap()).unwrap();
    let (l, eps, n) = (50.0, 0.5, 20.0);
    let [x0, x1] = inputs();

    // Sample 0: Gamma_hat(0) = 0.
    let (s0, v_eq0) = surface_and_equivalent(&x0);
    let (d0, h0) = d_and_h(&mut plant, &x0);
    let v0 = Vector::<3>::from_fn(|i, _| v_eq0[i] - eps * sgn(s0[i]) - n * s0[i]);
    let tau0_expected = d0 * v0 + h0 * x0.qdot;
    let mut tau0 = Vector::<3>::zeros();
    c.update(&x0, &mut plant, TC, &mut tau0).unwrap();
    assert_torque(&tau0, &tau0_expected, "NFTSMC-DO sample 0");
    let sig0 = c.signals();
    assert_eq!(sig0.disturbance_estimate.unwrap(), Vector::<3>::zeros());
    assert_eq!(sig0.n_hat.unwrap(), Vector::<3>::repeat(n));
    assert_eq!(sig0.rho_hat, None, "the observer replaces the bound");

    // The observer's Euler step from z(0) = -L qdot(0), with D0^-1 (tau - H0 qdot) = v0 exactly
    // (the torque was built as D0 v0 + H0 qdot).
    let z1 = Vector::<3>::from_fn(|i, _| {
        let z0 = -l * x0.qdot[i];
        z0 + TC * (-l * z0 - l * (v0[i] + l * x0.qdot[i]))
    });
    let gamma1 = Vector::<3>::from_fn(|i, _| z1[i] + l * x1.qdot[i]);
    // Not zero here, so the test sees whether the estimate enters the law.
    assert!(gamma1.amax() > 1e-3, "{gamma1:?}");

    // Sample 1: the estimate enters the bracket in place of rho.
    let (s1, v_eq1) = surface_and_equivalent(&x1);
    let (d1, h1) = d_and_h(&mut plant, &x1);
    let v1 = Vector::<3>::from_fn(|i, _| v_eq1[i] - gamma1[i] - eps * sgn(s1[i]) - n * s1[i]);
    let tau1_expected = d1 * v1 + h1 * x1.qdot;
    let mut tau1 = Vector::<3>::zeros();
    c.update(&x1, &mut plant, TC, &mut tau1).unwrap();
    assert_torque(&tau1, &tau1_expected, "NFTSMC-DO sample 1");
    let estimate = c.signals().disturbance_estimate.unwrap();
    for i in 0..3 {
        assert_relative_eq!(
            estimate[i],
            gamma1[i],
            epsilon = 1e-10 * (1.0 + gamma1.amax())
        );
    }

    // A reset starts the observer again from Gamma_hat = 0: sample 0's torque, bit for bit.
    c.reset();
    let mut again = Vector::<3>::zeros();
    c.update(&x0, &mut plant, TC, &mut again).unwrap();
    assert_eq!(again, tau0);
    assert_eq!(
        c.signals().disturbance_estimate.unwrap(),
        Vector::<3>::zeros()
    );
}

#[test]
fn computed_torque_pd_by_hand_with_per_coordinate_gains() {
    let mut plant = paper_robot();
    let (kp, kd) = ([25.0, 4.0, 9.0], [10.0, 3.0, 0.5]);
    let config = ControllerConfig::ComputedTorquePd(ComputedTorquePdConfig {
        gains: PdGains {
            kp: PerCoordinate::from_slice(&kp).unwrap(),
            kd: PerCoordinate::from_slice(&kd).unwrap(),
        },
        ..Default::default()
    });
    let mut c = AnyController::<3>::new(&config).unwrap();
    for x in inputs() {
        let (d, h) = d_and_h(&mut plant, &x);
        let v = Vector::<3>::from_fn(|i, _| {
            x.qddot_d[i] - kd[i] * (x.qdot[i] - x.qdot_d[i]) - kp[i] * (x.q[i] - x.q_d[i])
        });
        let mut tau = Vector::<3>::zeros();
        c.update(&x, &mut plant, TC, &mut tau).unwrap();
        assert_torque(&tau, &(d * v + h * x.qdot), "PD");
    }
}

#[test]
fn negative_pd_gains_are_refused_naming_the_gain() {
    for (kp, kd, expected) in [
        (-1.0, 10.0, "`gains.kp[0]` = -1: expected positive"),
        (25.0, -0.5, "`gains.kd[0]` = -0.5: expected positive"),
    ] {
        let config = ControllerConfig::ComputedTorquePd(ComputedTorquePdConfig {
            gains: PdGains {
                kp: PerCoordinate::splat(kp),
                kd: PerCoordinate::splat(kd),
            },
            ..Default::default()
        });
        let err = AnyController::<3>::new(&config).unwrap_err().to_string();
        assert!(err.contains(expected), "{err}");
    }
}

/// A user's own composition with every optional slot empty: `rho = 0` (`NoBound`), `N = 0`
/// (`NoGain`), no observer. With the constant-plus-proportional law the bracket is then
/// `v_eq - eps sign(s)`, and nothing but `s` is reported.
#[test]
fn empty_slots_contribute_nothing() {
    use spacearm_control::{
        ConstantPlusProportional, Nftsm, NoBound, NoGain, NoObserver, SlidingModeController,
    };
    let mut plant = paper_robot();
    let mut c = SlidingModeController::<3, _, _, _, _, _>::from_parts(
        Nftsm::default(),
        ConstantPlusProportional::default(),
        NoBound,
        NoGain,
        NoObserver,
        None,
    );
    let eps = 0.5;
    for x in inputs() {
        let (s, v_eq) = surface_and_equivalent(&x);
        let (d, h) = d_and_h(&mut plant, &x);
        let v = Vector::<3>::from_fn(|i, _| v_eq[i] - eps * sgn(s[i]));
        let mut tau = Vector::<3>::zeros();
        c.update(&x, &mut plant, TC, &mut tau).unwrap();
        assert_torque(&tau, &(d * v + h * x.qdot), "empty slots");
        let sig = c.signals();
        assert_eq!(sig.s.unwrap(), s);
        assert_eq!(
            (sig.rho_hat, sig.n_hat, sig.disturbance_estimate),
            (None, None, None)
        );
        assert_eq!((sig.weight_norm, sig.reaching_state), (None, None));
    }
}

/// Catches `ComputedTorquePd::reset -> ()`: reset clears the clip count.
#[test]
fn resetting_the_pd_controller_clears_its_clip_count() {
    let config = ComputedTorquePdConfig {
        torque_limit: Some(PerCoordinate::splat(1.0)),
        ..Default::default()
    };
    let mut c = AnyController::<3>::new(&ControllerConfig::ComputedTorquePd(config)).unwrap();
    let mut plant = TwoLinkClosedForm::new(ChainParams::paper());
    // q = 0, q_d = [1, 1, 1]: tau = D (25 [1, 1, 1]) is far above 1 N·m on every coordinate.
    let x = ControlInput {
        t: 0.0,
        q: Vector::zeros(),
        qdot: Vector::zeros(),
        q_d: Vector::repeat(1.0),
        qdot_d: Vector::zeros(),
        qddot_d: Vector::zeros(),
    };
    let mut tau = Vector::<3>::zeros();
    c.update(&x, &mut plant, 1e-4, &mut tau).unwrap();
    assert_eq!(c.signals().torque_clips, 3);
    c.reset();
    assert_eq!(c.signals().torque_clips, 0);
}

/// Catches `SlidingModeController::torque_limit -> Some([0; N])`: the accessor returns the
/// configured limits, one per coordinate.
#[test]
fn the_torque_limit_accessor_returns_the_configured_limits() {
    let config = NftsmcConfig {
        torque_limit: Some(PerCoordinate::from_slice(&[150.0, 80.0, 40.0]).unwrap()),
        ..Default::default()
    };
    let c = Nftsmc::<3>::from_config(&config).unwrap();
    assert_eq!(c.torque_limit(), Some(&[150.0, 80.0, 40.0]));
    let free = Nftsmc::<3>::from_config(&NftsmcConfig::default()).unwrap();
    assert_eq!(free.torque_limit(), None);
}
