//! Tests for behaviour that a sample of `cargo mutants` on this crate found unchecked (each
//! test names the mutant it catches). Expected values are worked out in the comments from the
//! documented rules (docs/SPEC.md §3 and the parameters' doc comments).

use spacearm_control::{
    AnyController, BoundaryLayer, ComputedTorquePdConfig, ConfigPath, ConstantRate, ControlInput,
    Controller, ControllerConfig, ExponentialRate, MAX_PATH_KEYS, NetworkParams, Nftsmc,
    NftsmcConfig, NftsmcWnn, NftsmcWnnConfig, NonsingularTsmcConfig, PerCoordinate, RateLaw,
    ReachingLaw, StateBound, TsmcConfig, UncertaintyBound, Vector, WaveletNetwork,
};
use spacearm_model::{ChainParams, TwoLinkClosedForm};

use crate::common::unit_rate_sample;

fn config_error(config: ControllerConfig) -> String {
    match AnyController::<3>::new(&config) {
        Ok(_) => panic!("accepted: {config:?}"),
        Err(e) => e.to_string(),
    }
}

/// Catches `StateBound::validate -> Ok(())` and `RateLaw::validate -> Ok(())`: the bound's
/// gains and a rate law's `eps` must be non-negative (their doc comments).
#[test]
fn a_negative_bound_gain_or_eps_is_refused_with_its_path_and_value() {
    let config = NftsmcConfig {
        bound: StateBound {
            a1: -2.2,
            ..StateBound::default()
        },
        ..Default::default()
    };
    let e = config_error(ControllerConfig::Nftsmc(config));
    assert!(
        e.contains("`bound.a1` = -2.2: expected non-negative"),
        "{e}"
    );

    let config = NonsingularTsmcConfig {
        reaching: RateLaw::Constant(ConstantRate {
            eps: -0.5,
            ..ConstantRate::default()
        }),
        ..Default::default()
    };
    let e = config_error(ControllerConfig::NonsingularTsmc(config));
    assert!(
        e.contains("`reaching.eps` = -0.5: expected non-negative"),
        "{e}"
    );
}

/// Catches `phi > 0` -> `phi >= 0` in `BoundaryLayer::switch` and `*` -> `/` in
/// `ConstantRate::accel`.
#[test]
fn boundary_layer_and_constant_rate_by_hand() {
    // phi = 0 means pure sign whatever the kind: sign(0) = 0 (not 0/0), sign(-3) = -1.
    for layer in [BoundaryLayer::sat(0.0), BoundaryLayer::tanh(0.0)] {
        assert_eq!(layer.switch(0.0), 0.0);
        assert_eq!(layer.switch(-3.0), -1.0);
    }
    // sat(s / phi) with phi = 0.1 at s = 0.05: 0.5. The constant rate is then
    // -(rho + eps) sw(s) = -(2 + 0.5) 0.5 = -1.25 (a division by sw would give -5).
    let law = ConstantRate {
        eps: 0.5,
        boundary: BoundaryLayer::sat(0.1),
    };
    assert_eq!(law.boundary.switch(0.05), 0.5);
    let r = <ConstantRate as ReachingLaw<3>>::accel(&law, 0, 0.05, 2.0, 0.0);
    assert!((r + 1.25).abs() < 1e-15, "{r}");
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

/// Catches `hi < lo` -> `hi == lo` in the weight bounds check and `v < lo` -> `v <= lo` in the
/// initial-weight check: `weight_max` below `weight_min` is refused, a weight on its bound is
/// accepted.
#[test]
fn weight_bounds_must_be_ordered_and_may_touch_the_initial_weights() {
    let crossed = NetworkParams {
        weight_min: Some(1.0),
        weight_max: Some(0.5),
        ..NetworkParams::default()
    };
    let e = WaveletNetwork::<3>::new(&crossed, "wnn")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`wnn.weight_max` = 0.5: expected >= weight_min (= 1)"),
        "{e}"
    );
    // Initial weights [0.1, 0.2, 0.5] with bounds [0.1, 0.5]: both ends touched, accepted.
    let touching = NetworkParams {
        weight_min: Some(0.1),
        weight_max: Some(0.5),
        ..NetworkParams::default()
    };
    let net = WaveletNetwork::<3>::new(&touching, "wnn").unwrap();
    assert_eq!(net.weights(0)[0], 0.1);
    assert_eq!(net.weights(2)[26], 0.5);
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

/// Catches `<` -> `<=` in `ConfigPath::key`: keys beyond `MAX_PATH_KEYS` are dropped, not
/// written past the end.
#[test]
fn a_path_keeps_at_most_max_path_keys_keys() {
    assert_eq!(MAX_PATH_KEYS, 3);
    let path = ConfigPath::new("a", "b").key("c").key("d");
    assert_eq!(path.to_string(), "a.b.c");
}

/// Catches `Tsm::validate -> Ok(())` and `Check::open_closed -> Ok(())`: the classic TSM
/// exponent `q/p` must lie in (0, 1) (docs/SPEC.md §3.8), the exponential rate's `delta0` in
/// (0, 1].
#[test]
fn a_classic_tsm_exponent_of_one_and_a_half_and_delta0_of_zero_are_refused() {
    let mut config = TsmcConfig::default();
    config.surface.exponent = 1.5;
    let e = config_error(ControllerConfig::Tsmc(config));
    assert!(
        e.contains("`surface.exponent` = 1.5: expected in (0, 1)"),
        "{e}"
    );
    for (delta0, ok) in [(0.0, false), (1.0, true), (1.5, false)] {
        let config = TsmcConfig {
            reaching: RateLaw::Exponential(ExponentialRate {
                delta0,
                ..ExponentialRate::default()
            }),
            ..Default::default()
        };
        match AnyController::<3>::new(&ControllerConfig::Tsmc(config)) {
            Ok(_) => assert!(ok, "delta0 = {delta0} accepted"),
            Err(e) => {
                assert!(!ok, "delta0 = {delta0} refused: {e}");
                let e = e.to_string();
                assert!(
                    e.contains(&format!("`reaching.delta0` = {delta0}: expected in (0, 1]")),
                    "{e}"
                );
            }
        }
    }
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

/// Catches `&&` -> `||` in the adaptive step's finiteness check (`network.rs`, `euler_step`): a
/// finite gain whose step overflows a weight must be refused, not stored as infinity.
///
/// One node (centre 0, so `omega(0) = 1` for the Mexican hat), every weight at 0.9999 of
/// `f64::MAX`, learning rate 1e308, `Tc = 1e-4` and drive `ds_dedot |s| = 10`: the gain
/// `1e-4 * 1e308 * 10 = 1e305` is finite, and `0.9999 f64::MAX + 1e305 > f64::MAX` overflows.
#[test]
fn a_finite_gain_that_overflows_a_weight_is_refused() {
    use spacearm_control::{AdaptivePart, CentreLevels, ControlError, PerCoordinate, StepContext};
    use spacearm_model::Matrix;
    let params = NetworkParams {
        centres: CentreLevels::from_slice(&[0.0]).unwrap(),
        learning_rate: 1e308,
        initial_weights: PerCoordinate::splat(0.9999 * f64::MAX),
        ..NetworkParams::default()
    };
    let mut net = WaveletNetwork::<3>::new(&params, "wnn").unwrap();
    // The estimate fills the node values the step uses: one node of value 1, so
    // rho_hat = 0.9999 f64::MAX (finite).
    for i in 0..3 {
        let rho_hat = net.bound(i, 0.0, 0.0, 0.0);
        assert_eq!(rho_hat, 0.9999 * f64::MAX);
    }
    let (zero, one, ten) = (
        Vector::<3>::zeros(),
        Vector::<3>::repeat(1.0),
        Vector::<3>::repeat(10.0),
    );
    let d0 = Matrix::<3>::identity();
    let h0 = Matrix::<3>::zeros();
    let ctx = StepContext {
        e: &zero,
        edot: &zero,
        s: &one,
        ds_dedot: &ten,
        qdot: &zero,
        d0: &d0,
        h0: &h0,
        tau: &zero,
        saturated: &[false; 3],
        period: 1e-4,
    };
    match net.prepare(&ctx) {
        Err(ControlError::NonFiniteOutput { field, index }) => {
            assert_eq!((field, index), ("weights", 0));
        }
        other => panic!("an overflowing weight step was accepted: {other:?}"),
    }
}
