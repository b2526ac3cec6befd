//! Each controller table's `validate` rejects a bad value in each of its parts with the error
//! that names that value's key, value and rule (docs: `ConfigError` displays as
//! `` `<path>` = <value>: expected <rule> ``). A part whose check were skipped would let the bad
//! value through, so each case asserts the exact error, not just "an error". Also the bounds of
//! the pieces' own checks (network weight bounds, the classic TSM exponent, the exponential
//! rate's `delta0`) and the longest key path an error can name.

use spacearm_control::{
    AnyController, ConfigError, ConfigPath, ConfigRule, ConstantRate, ControllerConfig,
    ExponentialRate, MAX_PATH_KEYS, NetworkParams, NftsmcConfig, NftsmcDoConfig, NftsmcRbfConfig,
    NftsmcWnnConfig, NonsingularTsmcConfig, PerCoordinate, ProportionalReaching, RateLaw,
    StateBound, TsmcConfig, WaveletNetwork,
};

/// The error for the number `value` at `section.field` (or `field` alone), broken `rule`.
fn number(section: &'static str, field: &'static str, value: f64, rule: ConfigRule) -> ConfigError {
    ConfigError::number(section, field, value, rule)
}

#[test]
fn the_defaults_are_valid() {
    for kind in ControllerConfig::KINDS {
        let c = ControllerConfig::default_for(kind).unwrap();
        assert_eq!(c.validate(), Ok(()), "{kind}");
    }
}

/// A torque limit must be positive on every coordinate: the error points at the element.
#[test]
fn a_torque_limit_must_be_positive() {
    let limit = PerCoordinate::from_slice(&[500.0, 0.0, 100.0]).unwrap();
    let c = NftsmcConfig {
        torque_limit: Some(limit),
        ..Default::default()
    };
    let e = ControllerConfig::Nftsmc(c).validate().unwrap_err();
    assert_eq!(
        e,
        number("", "torque_limit", 0.0, ConfigRule::Positive).at(1)
    );
    assert_eq!(e.to_string(), "`torque_limit[1]` = 0: expected positive");
    let c = NftsmcWnnConfig {
        torque_limit: Some(PerCoordinate::splat(-5.0)),
        ..Default::default()
    };
    assert_eq!(
        ControllerConfig::NftsmcWnn(c)
            .validate()
            .unwrap_err()
            .to_string(),
        "`torque_limit[0]` = -5: expected positive"
    );
    let ok = NftsmcConfig {
        torque_limit: Some(PerCoordinate::splat(1e-9)),
        ..Default::default()
    };
    assert_eq!(ControllerConfig::Nftsmc(ok).validate(), Ok(()));
}

/// The model-based reaching law checks its switching gain, its boundary layer and `N`.
#[test]
fn the_proportional_reaching_law_is_checked() {
    let bad_eps = ProportionalReaching {
        eps: -0.5,
        ..Default::default()
    };
    assert_eq!(
        bad_eps.validate(),
        Err(number("reaching", "eps", -0.5, ConfigRule::Positive))
    );
    let bad_n = ProportionalReaching {
        n_gain: PerCoordinate::from_slice(&[20.0, 20.0, -1.0]).unwrap(),
        ..Default::default()
    };
    let e = bad_n.validate().unwrap_err();
    assert_eq!(
        e,
        number("reaching", "n_gain", -1.0, ConfigRule::NonNegative).at(2)
    );
    assert_eq!(
        e.to_string(),
        "`reaching.n_gain[2]` = -1: expected non-negative"
    );
    // N = 0 is allowed (non-negative); eps = 0 is not (docs/SPEC.md §3.2 requires eps > 0).
    let zero = ProportionalReaching {
        eps: f64::MIN_POSITIVE,
        n_gain: PerCoordinate::splat(0.0),
        ..Default::default()
    };
    assert_eq!(zero.validate(), Ok(()));
    let zero_eps = ProportionalReaching {
        eps: 0.0,
        ..Default::default()
    };
    assert_eq!(
        zero_eps.validate().unwrap_err().to_string(),
        "`reaching.eps` = 0: expected positive"
    );
    // Through the controller tables that use it.
    let c = NftsmcConfig {
        reaching: bad_eps,
        ..Default::default()
    };
    assert_eq!(
        ControllerConfig::Nftsmc(c)
            .validate()
            .unwrap_err()
            .to_string(),
        "`reaching.eps` = -0.5: expected positive"
    );
    let c = NftsmcDoConfig {
        reaching: bad_n,
        ..Default::default()
    };
    assert_eq!(
        ControllerConfig::NftsmcDo(c)
            .validate()
            .unwrap_err()
            .to_string(),
        "`reaching.n_gain[2]` = -1: expected non-negative"
    );
}

/// The law a model-based reaching table stands for keeps its `eps` and boundary layer.
#[test]
fn the_reaching_law_keeps_eps_and_the_boundary() {
    let r = ProportionalReaching {
        eps: 2.5,
        boundary: spacearm_control::BoundaryLayer::sat(0.1),
        ..Default::default()
    };
    let law = r.law();
    assert_eq!(law.eps, 2.5);
    assert_eq!(law.boundary, spacearm_control::BoundaryLayer::sat(0.1));
}

/// A network's errors name the key it sits under: `wnn` for the WNN, `rbf` for the RBF.
#[test]
fn a_network_is_checked_under_its_own_key() {
    let mut wnn = NftsmcWnnConfig::default();
    wnn.wnn.dilation = 0.0;
    let e = ControllerConfig::NftsmcWnn(wnn).validate().unwrap_err();
    assert_eq!(e, number("wnn", "dilation", 0.0, ConfigRule::Positive));
    assert_eq!(e.to_string(), "`wnn.dilation` = 0: expected positive");
    let mut rbf = NftsmcRbfConfig::default();
    rbf.rbf.learning_rate = -0.01;
    assert_eq!(
        ControllerConfig::NftsmcRbf(rbf)
            .validate()
            .unwrap_err()
            .to_string(),
        "`rbf.learning_rate` = -0.01: expected non-negative"
    );
}

/// The fast and the nonsingular TSM surfaces check their own parameters: `alpha`, `beta` and the
/// threshold positive, the fast exponent in (0, 1), the nonsingular `p/q` in (1, 2).
#[test]
fn the_tsm_surfaces_are_checked() {
    use spacearm_control::{FastTsm, FastTsmcConfig, NonsingularTsmcConfig, Ntsm};
    let fast = |surface: FastTsm| {
        ControllerConfig::FastTsmc(FastTsmcConfig {
            surface,
            ..Default::default()
        })
    };
    let nonsingular = |surface: Ntsm| {
        ControllerConfig::NonsingularTsmc(NonsingularTsmcConfig {
            surface,
            ..Default::default()
        })
    };
    let (f, n) = (FastTsm::default(), Ntsm::default());
    let open = |lo, hi| ConfigRule::Open { lo, hi };
    for (config, (field, value, rule)) in [
        (
            fast(FastTsm { alpha: 0.0, ..f }),
            ("alpha", 0.0, ConfigRule::Positive),
        ),
        (
            fast(FastTsm { beta: -1.0, ..f }),
            ("beta", -1.0, ConfigRule::Positive),
        ),
        (
            fast(FastTsm { exponent: 1.0, ..f }),
            ("exponent", 1.0, open(0.0, 1.0)),
        ),
        (
            fast(FastTsm {
                singularity_threshold: 0.0,
                ..f
            }),
            ("singularity_threshold", 0.0, ConfigRule::Positive),
        ),
        (
            nonsingular(Ntsm { beta: 0.0, ..n }),
            ("beta", 0.0, ConfigRule::Positive),
        ),
        (
            nonsingular(Ntsm { exponent: 2.0, ..n }),
            ("exponent", 2.0, open(1.0, 2.0)),
        ),
    ] {
        assert_eq!(
            config.validate(),
            Err(number("surface", field, value, rule))
        );
    }
}

fn config_error(config: ControllerConfig) -> String {
    match AnyController::<3>::new(&config) {
        Ok(_) => panic!("accepted: {config:?}"),
        Err(e) => e.to_string(),
    }
}

/// Catches `StateBound::validate -> Ok(())` and `RateLaw::validate -> Ok(())`: the bound's
/// gains must be non-negative and a rate law's `eps` positive (their doc comments).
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
        e.contains("`reaching.eps` = -0.5: expected positive"),
        "{e}"
    );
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
