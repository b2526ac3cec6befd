//! The adaptive laws of docs/SPEC.md §3 (paper eq. 23) as the controllers run them: a hand-checked
//! forward-Euler step, finiteness over a long uncertain run, and boundedness with leakage or
//! projection.

use crate::common::{Run, paper_robot, run, unit_rate_sample};
use approx::assert_relative_eq;
use spacearm_control::{
    Controller, NetworkParams, NftsmcRbf, NftsmcRbfConfig, NftsmcWnn, NftsmcWnnConfig,
    UncertaintyBound, WaveletNetwork,
};
use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm, Vector};

#[test]
fn wnn_step_matches_spec_by_hand() {
    // Tc = 0.01, nW = 0.01: the step on node j is Tc nW (5/3) |s| omega_j = (1/6000) omega_j.
    //   node 13, centre (0, 0, 0):  z = (0, 0.5, 0.5), omega = 0.5625 e^-0.25 = 0.4380754404776652
    //   node 26, centre (1, 1, 1):  z = (-0.5, 0, 0),  omega = 0.75 e^-0.125 = 0.6618726769384466
    //   node 0, centre (-1, -1, -1): z = (0.5, 1, 1),   omega = 0 (f(1) = 0)
    // N_hat: 20 + Tc nN (5/3) s^2 = 20 + 1/6000.
    let mut plant = paper_robot();
    let mut c = NftsmcWnn::<3>::from_config(&NftsmcWnnConfig::default()).unwrap();
    let mut tau = Vector::<3>::zeros();
    c.update(&unit_rate_sample(), &mut plant, 0.01, &mut tau)
        .unwrap();
    for (i, w0) in [0.1, 0.2, 0.5].into_iter().enumerate() {
        let w = c.bound().weights(i);
        assert_eq!(w.len(), 27);
        assert_relative_eq!(w[13], w0 + 0.4380754404776652 / 6000.0, epsilon = 1e-15);
        assert_relative_eq!(w[26], w0 + 0.6618726769384466 / 6000.0, epsilon = 1e-15);
        assert_eq!(w[0], w0);
        assert_relative_eq!(c.signals().n_hat.unwrap()[i], 20.0, epsilon = 0.0);
        assert_relative_eq!(c.gain().value()[i], 20.0 + 1.0 / 6000.0, epsilon = 1e-13);
    }
    // The weight summary is the Euclidean norm of the new weights.
    let norm: f64 = c
        .bound()
        .weights(1)
        .iter()
        .map(|w| w * w)
        .sum::<f64>()
        .sqrt();
    assert_relative_eq!(c.signals().weight_norm.unwrap()[1], norm, epsilon = 1e-15);
    // reset() restores psi(0) and N_hat(0).
    c.reset();
    assert!(c.bound().weights(2).iter().all(|&w| w == 0.5));
    assert_eq!(c.gain().value()[2], 20.0);
    assert_eq!(c.signals().s, None);
}

#[test]
fn rbf_step_matches_spec_by_hand() {
    // Gaussian node 13: omega = exp(-(0 + 0.25 + 0.25) / 2) = e^-0.25 = 0.7788007830714049;
    // node 0, centre (-1, -1, -1): |x - c|^2 = 1 + 4 + 4 = 9, omega = e^-(9/8) = 0.32465246735834974.
    let mut plant = paper_robot();
    let mut c = NftsmcRbf::<3>::from_config(&NftsmcRbfConfig::default()).unwrap();
    let mut tau = Vector::<3>::zeros();
    c.update(&unit_rate_sample(), &mut plant, 0.01, &mut tau)
        .unwrap();
    let w = c.bound().weights(0);
    assert_relative_eq!(w[13], 0.1 + 0.7788007830714049 / 6000.0, epsilon = 1e-15);
    assert_relative_eq!(w[0], 0.1 + 0.32465246735834974 / 6000.0, epsilon = 1e-15);
}

#[test]
fn weights_stay_finite_over_a_long_uncertain_run() {
    // Case 3/4 conditions: kappa = 0.8 and docs/SPEC.md's disturbance, 20 s at Tc = 1e-4 s.
    let mut nominal = ScaledModel {
        model: paper_robot(),
        kappa: 0.8,
    };
    let mut opts = Run {
        q0: Vector::<3>::new(2.0, 2.0, 2.0),
        t_end: 20.0,
        period: 1e-4,
        nominal: &mut nominal,
        disturbance: true,
    };
    let mut wnn = NftsmcWnn::<3>::from_config(&NftsmcWnnConfig::default()).unwrap();
    let out = run(&mut wnn, &mut opts, |_, _, _, _| {}).unwrap();
    println!(
        "nftsmc_wnn, kappa = 0.8 + tau_d: t_c = {:?}",
        out.last_above
    );
    for i in 0..3 {
        assert!(wnn.bound().weights(i).iter().all(|w| w.is_finite()));
        assert!(wnn.gain().value()[i].is_finite());
        assert!(out.max_after_5s[i] < 1e-3);
    }
    let mut rbf = NftsmcRbf::<3>::from_config(&NftsmcRbfConfig::default()).unwrap();
    let out = run(&mut rbf, &mut opts, |_, _, _, _| {}).unwrap();
    println!(
        "nftsmc_rbf, kappa = 0.8 + tau_d: t_c = {:?}",
        out.last_above
    );
    for i in 0..3 {
        assert!(rbf.bound().weights(i).iter().all(|w| w.is_finite()));
        assert!(out.max_after_5s[i] < 1e-3);
    }
}

/// A small deterministic generator for persistent, varied excitation.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn leakage_bounds_the_weights_under_persistent_excitation() {
    // With leakage sigma, psi+ - psi0 = (1 - Tc sigma)(psi - psi0) + Tc nW drive omega, and
    // |omega| <= 1 (|f| <= 1 for the Mexican hat), so |psi - psi0| <= nW drive_max / sigma.
    // Without leakage the same excitation makes the weights drift without bound.
    let (tc, drive_max, sigma) = (1e-3, 10.0, 0.1);
    let leaky = NetworkParams {
        leakage: sigma,
        ..NetworkParams::default()
    };
    let mut with = WaveletNetwork::<3>::new(&leaky, "wnn").unwrap();
    let mut without = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
    let mut rng = Lcg(7);
    let bound = 0.01 * drive_max / sigma;
    let mut worst: f64 = 0.0;
    for k in 0..1_000_000 {
        // Mostly near a node centre (large omega), sometimes anywhere in [-3, 3]^3.
        let x = if k % 4 == 0 {
            [
                6.0 * rng.next() - 3.0,
                6.0 * rng.next() - 3.0,
                6.0 * rng.next() - 3.0,
            ]
        } else {
            [0.1 * rng.next(), 0.1 * rng.next(), 0.1 * rng.next()]
        };
        let drive = drive_max * rng.next();
        with.step(0, x, drive, tc);
        without.step(0, x, drive, tc);
    }
    for &w in with.weights(0) {
        assert!(w.is_finite());
        worst = worst.max((w - 0.1).abs());
    }
    assert!(worst <= bound, "max |psi - psi0| = {worst} > {bound}");
    let drift = without
        .weights(0)
        .iter()
        .fold(0.0f64, |m, w| m.max((w - 0.1).abs()));
    assert!(
        drift > 10.0 * bound,
        "without leakage the weights should drift: {drift}"
    );
}

#[test]
fn projection_keeps_weights_and_gain_in_bounds_in_closed_loop() {
    let mut plant = paper_robot();
    let mut config = NftsmcWnnConfig::default();
    config.wnn.weight_min = Some(0.0);
    config.wnn.weight_max = Some(0.55);
    config.wnn.n_hat_max = Some(20.5);
    config.wnn.learning_rate = 10.0; // adapt hard so that the bounds are reached
    config.wnn.n_learning_rate = 1.0;
    let mut c = NftsmcWnn::<3>::from_config(&config).unwrap();
    let mut opts = Run {
        q0: Vector::<3>::new(2.0, 2.0, 2.0),
        t_end: 6.0,
        period: 1e-4,
        nominal: &mut plant,
        disturbance: true,
    };
    let mut hit_top = false;
    let out = run(&mut c, &mut opts, |_, _, _, c| {
        for i in 0..3 {
            for &w in c.bound().weights(i) {
                assert!((0.0..=0.55).contains(&w));
                hit_top |= w == 0.55;
            }
            assert!(c.gain().value()[i] <= 20.5);
        }
    })
    .unwrap();
    assert!(
        hit_top,
        "the projection was never active; make the test adapt harder"
    );
    assert!(out.max_after_5s.iter().all(|&m| m < 1e-3));
}

/// Catches `<` -> `==` in the floor of `ProductNetwork::bound` and `levels -> []`.
#[test]
fn the_floor_on_rho_hat_acts_below_it_only() {
    // At x = 0 every Mexican-hat factor f(c / 2) for c in {-1, 0, 1} is f(0) = 1 or
    // f(0.5) = 0.75 e^-0.125; the sum over the 27 nodes is (1 + 2 * 0.75 e^-0.125)^3, and
    // rho_hat = 0.1 times that (coordinate 0's initial weight): 0.1 (1 + 1.5 e^-0.125)^3.
    let rho_hat = 0.1 * (1.0 + 1.5 * (-0.125f64).exp()).powi(3);
    let mut plain = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
    assert_eq!(plain.levels(), [-1.0, 0.0, 1.0]);
    let got = plain.bound(0, 0.0, 0.0, 0.0);
    assert!((got - rho_hat).abs() < 1e-14, "{got} vs {rho_hat}");
    for (floor, expected) in [(5.0, 5.0), (0.5, rho_hat)] {
        let params = NetworkParams {
            rho_min: Some(floor),
            ..NetworkParams::default()
        };
        let mut net = WaveletNetwork::<3>::new(&params, "wnn").unwrap();
        let got = net.bound(0, 0.0, 0.0, 0.0);
        assert!((got - expected).abs() < 1e-14, "floor {floor}: {got}");
    }
}

/// Catches `-` -> `+` in the leakage term of the `N_hat` law (docs/SPEC.md §3.4:
/// `- sigma_N (N_hat - N_hat(0))`), which only acts once `N_hat` has moved.
#[test]
fn n_hat_leakage_pulls_back_towards_its_initial_value() {
    // e = 0, edot = 1 on every coordinate: s = 1, b2 g2 |edot|^(g2-1) = 5/3. With nN = 0.6,
    // sigma_N = 50 and Tc = 0.01: step 1, N1 = 20 + 0.01 (0.6 * 5/3 * 1) = 20.01; step 2,
    // N2 = N1 + 0.01 (1 - 50 (N1 - 20)) = 20.01 + 0.01 (1 - 0.5) = 20.015
    // (with the sign flipped it would be 20.01 + 0.01 * 1.5 = 20.025).
    let mut config = NftsmcWnnConfig::default();
    config.wnn.n_learning_rate = 0.6;
    config.wnn.n_leakage = 50.0;
    let mut c = NftsmcWnn::<3>::from_config(&config).unwrap();
    let mut plant = TwoLinkClosedForm::new(ChainParams::paper());
    let x = unit_rate_sample();
    let mut tau = Vector::<3>::zeros();
    c.update(&x, &mut plant, 0.01, &mut tau).unwrap();
    assert!((c.gain().value()[1] - 20.01).abs() < 1e-12);
    c.update(&x, &mut plant, 0.01, &mut tau).unwrap();
    assert!(
        (c.gain().value()[1] - 20.015).abs() < 1e-12,
        "{}",
        c.gain().value()[1]
    );
}
