//! Every reaching law's parameters (crates/control/src/reaching.rs): each validation rule at its
//! bound (accepted where the bound is included, refused where it is not) and just beyond it, with
//! the error that names the key, the value and the rule; and, with `serde`, a round trip of every
//! law through its file form with every field away from its default, the keys each law writes,
//! and the keys each law refuses.
//!
//! The rules are the parameters' doc comments: `phi >= 0`; `eps > 0`; the exponential rate's
//! `delta0` in `(0, 1]`, `alpha > 0`, `power > 0`; the power rate's `k > 0`, `alpha` in `(0, 1)`;
//! super-twisting's `k1 > 0`, `k2 > 0`; every value finite.

use spacearm_control::{
    BoundaryKind, BoundaryLayer, ConfigError, ConfigRule, ConstantPlusProportional, ConstantRate,
    ExponentialRate, PowerRate, RateLaw, ReachingLaw, SuperTwisting, SuperTwistingParams,
};

/// The next double above `x` (`f64::next_up`, which is newer than the workspace's MSRV).
fn up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}
/// The next double below `x`.
fn down(x: f64) -> f64 {
    -up(-x)
}

#[test]
fn the_next_doubles_are_one_step_away() {
    assert_eq!(up(1.0), 1.0 + f64::EPSILON);
    assert_eq!(down(1.0), 1.0 - f64::EPSILON / 2.0);
    assert_eq!(up(-1.0), -1.0 + f64::EPSILON / 2.0);
    assert!(up(0.0) > 0.0 && down(0.0) < 0.0 && up(-0.0) > 0.0);
    assert_eq!(up(f64::MAX), f64::INFINITY);
}

fn err(section: &'static str, field: &'static str, v: f64, rule: ConfigRule) -> ConfigError {
    ConfigError::number(section, field, v, rule)
}

/// Asserts that `got` is the error `want` (by its path, rule and text: a NaN value is not equal
/// to itself, so `==` on the errors cannot be used).
#[track_caller]
fn assert_refused(got: Result<(), ConfigError>, want: &ConfigError, what: &dyn std::fmt::Debug) {
    let Err(e) = got else {
        panic!("accepted: {what:?}, expected {want}")
    };
    assert_eq!(e.path, want.path, "{what:?}");
    assert_eq!(e.rule, want.rule, "{what:?}");
    assert_eq!(e.to_string(), want.to_string(), "{what:?}");
}

const OPEN_UNIT: ConfigRule = ConfigRule::Open { lo: 0.0, hi: 1.0 };
const OPEN_CLOSED_UNIT: ConfigRule = ConfigRule::OpenClosed { lo: 0.0, hi: 1.0 };

/// A layer width that breaks the rule, and the error `reaching.boundary.phi` gets for it.
fn bad_phis() -> [(f64, ConfigRule); 4] {
    [
        (-f64::MIN_POSITIVE, ConfigRule::NonNegative),
        (-1.0, ConfigRule::NonNegative),
        (f64::NAN, ConfigRule::Finite),
        (f64::INFINITY, ConfigRule::Finite),
    ]
}

/// `phi = 0` (pure sign) and any positive width are valid for every kind; a negative or
/// non-finite width is refused under the section the layer sits in.
#[test]
fn a_boundary_layer_needs_a_finite_non_negative_width() {
    for kind in [BoundaryKind::Sign, BoundaryKind::Sat, BoundaryKind::Tanh] {
        for phi in [0.0, f64::MIN_POSITIVE, 0.05, 1e300] {
            let layer = BoundaryLayer { kind, phi };
            assert_eq!(layer.validate("reaching.boundary"), Ok(()), "{layer:?}");
        }
        for (phi, rule) in bad_phis() {
            let layer = BoundaryLayer { kind, phi };
            let want = err("reaching.boundary", "phi", phi, rule);
            assert_refused(layer.validate("reaching.boundary"), &want, &layer);
            // The section is the caller's: the layer does not assume where it sits.
            assert_eq!(
                layer.validate("elsewhere").unwrap_err().path.to_string(),
                "elsewhere.phi"
            );
        }
    }
    assert_eq!(
        BoundaryLayer::sat(-0.1)
            .validate("reaching.boundary")
            .unwrap_err()
            .to_string(),
        "`reaching.boundary.phi` = -0.1: expected non-negative"
    );
}

/// The constant rate and the constant-plus-proportional law: `eps > 0` (docs/SPEC.md §3.2; 0
/// refused, the smallest positive number accepted) and their boundary layer, checked through
/// each law and through [`RateLaw`].
#[test]
fn the_constant_laws_need_a_positive_eps_and_a_valid_layer() {
    let layer = BoundaryLayer::tanh(0.02);
    for eps in [f64::MIN_POSITIVE, 0.5, 1e300] {
        assert_eq!(
            ConstantRate {
                eps,
                boundary: layer
            }
            .validate(),
            Ok(())
        );
        assert_eq!(
            ConstantPlusProportional {
                eps,
                boundary: layer
            }
            .validate(),
            Ok(())
        );
        let law = RateLaw::Constant(ConstantRate {
            eps,
            boundary: layer,
        });
        assert_eq!(law.validate(), Ok(()));
    }
    for (eps, rule) in [
        (0.0, ConfigRule::Positive),
        (-0.0, ConfigRule::Positive),
        (-f64::MIN_POSITIVE, ConfigRule::Positive),
        (-0.5, ConfigRule::Positive),
        (f64::NAN, ConfigRule::Finite),
        (f64::INFINITY, ConfigRule::Finite),
    ] {
        let want = err("reaching", "eps", eps, rule);
        let constant = ConstantRate {
            eps,
            boundary: layer,
        };
        assert_refused(constant.validate(), &want, &constant);
        let cp = ConstantPlusProportional {
            eps,
            boundary: layer,
        };
        assert_refused(cp.validate(), &want, &cp);
        let law = RateLaw::Constant(constant);
        assert_refused(law.validate(), &want, &law);
    }
    for (phi, rule) in bad_phis() {
        let boundary = BoundaryLayer::sat(phi);
        let want = err("reaching.boundary", "phi", phi, rule);
        let constant = ConstantRate { eps: 0.5, boundary };
        assert_refused(constant.validate(), &want, &constant);
        let cp = ConstantPlusProportional { eps: 0.5, boundary };
        assert_refused(cp.validate(), &want, &cp);
        let law = RateLaw::Constant(constant);
        assert_refused(law.validate(), &want, &law);
    }
}

/// A valid exponential rate away from every bound.
fn exponential() -> ExponentialRate {
    ExponentialRate {
        eps: 0.3,
        delta0: 0.4,
        alpha: 12.0,
        power: 1.5,
        boundary: BoundaryLayer::sat(0.05),
    }
}

/// The exponential rate: `eps > 0`, `delta0` in `(0, 1]` (1 included, 0 not), `alpha > 0`,
/// `power > 0`, its layer; each checked alone (the others valid), directly and through
/// [`RateLaw`].
#[test]
fn the_exponential_rate_checks_each_of_its_parameters() {
    let e = exponential();
    assert_eq!(e.validate(), Ok(()));
    assert_eq!(ExponentialRate::default().validate(), Ok(()));
    let accepted = [
        ExponentialRate {
            eps: f64::MIN_POSITIVE,
            ..e
        },
        ExponentialRate { delta0: 1.0, ..e },
        ExponentialRate {
            delta0: f64::MIN_POSITIVE,
            ..e
        },
        ExponentialRate {
            alpha: f64::MIN_POSITIVE,
            ..e
        },
        ExponentialRate {
            power: f64::MIN_POSITIVE,
            ..e
        },
        ExponentialRate {
            boundary: BoundaryLayer::SIGN,
            ..e
        },
    ];
    for law in accepted {
        assert_eq!(law.validate(), Ok(()), "{law:?}");
        assert_eq!(RateLaw::Exponential(law).validate(), Ok(()), "{law:?}");
    }
    let refused = [
        (
            ExponentialRate { eps: -1e-9, ..e },
            err("reaching", "eps", -1e-9, ConfigRule::Positive),
        ),
        (
            ExponentialRate { eps: 0.0, ..e },
            err("reaching", "eps", 0.0, ConfigRule::Positive),
        ),
        (
            ExponentialRate { delta0: 0.0, ..e },
            err("reaching", "delta0", 0.0, OPEN_CLOSED_UNIT),
        ),
        (
            ExponentialRate {
                delta0: up(1.0),
                ..e
            },
            err("reaching", "delta0", up(1.0), OPEN_CLOSED_UNIT),
        ),
        (
            ExponentialRate { delta0: -0.2, ..e },
            err("reaching", "delta0", -0.2, OPEN_CLOSED_UNIT),
        ),
        (
            ExponentialRate {
                delta0: f64::NAN,
                ..e
            },
            err("reaching", "delta0", f64::NAN, ConfigRule::Finite),
        ),
        (
            ExponentialRate { alpha: 0.0, ..e },
            err("reaching", "alpha", 0.0, ConfigRule::Positive),
        ),
        (
            ExponentialRate { alpha: -3.0, ..e },
            err("reaching", "alpha", -3.0, ConfigRule::Positive),
        ),
        (
            ExponentialRate {
                alpha: f64::INFINITY,
                ..e
            },
            err("reaching", "alpha", f64::INFINITY, ConfigRule::Finite),
        ),
        (
            ExponentialRate { power: 0.0, ..e },
            err("reaching", "power", 0.0, ConfigRule::Positive),
        ),
        (
            ExponentialRate { power: -1.0, ..e },
            err("reaching", "power", -1.0, ConfigRule::Positive),
        ),
        (
            ExponentialRate {
                boundary: BoundaryLayer::tanh(-0.01),
                ..e
            },
            err("reaching.boundary", "phi", -0.01, ConfigRule::NonNegative),
        ),
    ];
    for (law, want) in refused {
        assert_refused(law.validate(), &want, &law);
        assert_refused(RateLaw::Exponential(law).validate(), &want, &law);
    }
}

/// A valid power rate away from every bound.
fn power() -> PowerRate {
    PowerRate {
        k: 3.0,
        alpha: 0.4,
        boundary: BoundaryLayer::tanh(0.01),
    }
}

/// The power rate: `k > 0`, `alpha` in `(0, 1)` (both ends excluded), its layer.
#[test]
fn the_power_rate_checks_each_of_its_parameters() {
    let p = power();
    assert_eq!(p.validate(), Ok(()));
    assert_eq!(PowerRate::default().validate(), Ok(()));
    let accepted = [
        PowerRate {
            k: f64::MIN_POSITIVE,
            ..p
        },
        PowerRate {
            alpha: f64::MIN_POSITIVE,
            ..p
        },
        PowerRate {
            alpha: down(1.0),
            ..p
        },
        PowerRate {
            boundary: BoundaryLayer::SIGN,
            ..p
        },
    ];
    for law in accepted {
        assert_eq!(law.validate(), Ok(()), "{law:?}");
        assert_eq!(RateLaw::Power(law).validate(), Ok(()), "{law:?}");
    }
    let refused = [
        (
            PowerRate { k: 0.0, ..p },
            err("reaching", "k", 0.0, ConfigRule::Positive),
        ),
        (
            PowerRate { k: -5.0, ..p },
            err("reaching", "k", -5.0, ConfigRule::Positive),
        ),
        (
            PowerRate { k: f64::NAN, ..p },
            err("reaching", "k", f64::NAN, ConfigRule::Finite),
        ),
        (
            PowerRate { alpha: 0.0, ..p },
            err("reaching", "alpha", 0.0, OPEN_UNIT),
        ),
        (
            PowerRate { alpha: 1.0, ..p },
            err("reaching", "alpha", 1.0, OPEN_UNIT),
        ),
        (
            PowerRate { alpha: 1.5, ..p },
            err("reaching", "alpha", 1.5, OPEN_UNIT),
        ),
        (
            PowerRate { alpha: -0.5, ..p },
            err("reaching", "alpha", -0.5, OPEN_UNIT),
        ),
        (
            PowerRate {
                boundary: BoundaryLayer::sat(f64::NAN),
                ..p
            },
            err("reaching.boundary", "phi", f64::NAN, ConfigRule::Finite),
        ),
    ];
    for (law, want) in refused {
        assert_refused(law.validate(), &want, &law);
        assert_refused(RateLaw::Power(law).validate(), &want, &law);
    }
    assert_eq!(
        PowerRate { alpha: 1.0, ..p }
            .validate()
            .unwrap_err()
            .to_string(),
        "`reaching.alpha` = 1: expected in (0, 1)"
    );
}

/// Super-twisting: `k1 > 0`, `k2 > 0`, its layer; [`SuperTwisting::new`] refuses what
/// `validate` refuses, with the same error.
#[test]
fn super_twisting_checks_its_gains_and_layer() {
    let p = SuperTwistingParams {
        k1: 7.0,
        k2: 15.0,
        boundary: BoundaryLayer::sat(0.02),
    };
    for params in [
        p,
        SuperTwistingParams::default(),
        SuperTwistingParams {
            k1: f64::MIN_POSITIVE,
            ..p
        },
        SuperTwistingParams {
            k2: f64::MIN_POSITIVE,
            ..p
        },
        SuperTwistingParams {
            boundary: BoundaryLayer::tanh(0.0),
            ..p
        },
    ] {
        assert_eq!(params.validate(), Ok(()), "{params:?}");
        assert_eq!(*SuperTwisting::<2>::new(params).unwrap().params(), params);
    }
    let refused = [
        (
            SuperTwistingParams { k1: 0.0, ..p },
            err("reaching", "k1", 0.0, ConfigRule::Positive),
        ),
        (
            SuperTwistingParams { k1: -10.0, ..p },
            err("reaching", "k1", -10.0, ConfigRule::Positive),
        ),
        (
            SuperTwistingParams {
                k1: f64::INFINITY,
                ..p
            },
            err("reaching", "k1", f64::INFINITY, ConfigRule::Finite),
        ),
        (
            SuperTwistingParams { k2: 0.0, ..p },
            err("reaching", "k2", 0.0, ConfigRule::Positive),
        ),
        (
            SuperTwistingParams { k2: -20.0, ..p },
            err("reaching", "k2", -20.0, ConfigRule::Positive),
        ),
        (
            SuperTwistingParams {
                boundary: BoundaryLayer::sat(-1e-3),
                ..p
            },
            err("reaching.boundary", "phi", -1e-3, ConfigRule::NonNegative),
        ),
    ];
    for (params, want) in refused {
        assert_refused(params.validate(), &want, &params);
        assert_refused(SuperTwisting::<2>::new(params).map(|_| ()), &want, &params);
    }
}

/// The file form of every law (feature `serde`).
#[cfg(feature = "serde")]
mod file_form {
    use super::*;
    use serde_json::Value as Json;
    use std::collections::BTreeSet;

    fn toml_round_trip<T>(value: &T) -> (T, String)
    where
        T: serde::Serialize + serde::de::DeserializeOwned,
    {
        let text = toml::to_string(value).unwrap();
        (toml::from_str(&text).unwrap(), text)
    }

    fn json_round_trip<T>(value: &T) -> T
    where
        T: serde::Serialize + serde::de::DeserializeOwned,
    {
        serde_json::from_str(&serde_json::to_string(value).unwrap()).unwrap()
    }

    /// The top-level keys a value writes.
    fn keys<T: serde::Serialize>(value: &T) -> BTreeSet<String> {
        match serde_json::to_value(value).unwrap() {
            Json::Object(map) => map.keys().cloned().collect(),
            other => panic!("not a table: {other}"),
        }
    }

    fn set(names: &[&str]) -> BTreeSet<String> {
        names.iter().map(|s| s.to_string()).collect()
    }

    /// Every layer kind, with a width that no default has.
    fn layers() -> [BoundaryLayer; 3] {
        [
            BoundaryLayer {
                kind: BoundaryKind::Sign,
                phi: 0.25,
            },
            BoundaryLayer::sat(0.05),
            BoundaryLayer::tanh(0.125),
        ]
    }

    /// Every rate law of each kind, with every field away from its default (a field that the
    /// file form dropped would come back as its default, a kind it dropped as the constant rate).
    fn laws() -> Vec<RateLaw> {
        let mut out = Vec::new();
        for boundary in layers() {
            out.push(RateLaw::Constant(ConstantRate { eps: 0.7, boundary }));
            out.push(RateLaw::Exponential(ExponentialRate {
                boundary,
                ..exponential()
            }));
            out.push(RateLaw::Power(PowerRate {
                boundary,
                ..power()
            }));
        }
        out
    }

    #[test]
    fn the_laws_here_differ_from_the_defaults_in_every_field() {
        let (c, e, p) = (
            ConstantRate::default(),
            ExponentialRate::default(),
            PowerRate::default(),
        );
        for law in laws() {
            match law {
                RateLaw::Constant(l) => {
                    assert!(l.eps != c.eps && l.boundary != c.boundary, "{l:?}")
                }
                RateLaw::Exponential(l) => assert!(
                    l.eps != e.eps
                        && l.delta0 != e.delta0
                        && l.alpha != e.alpha
                        && l.power != e.power
                        && l.boundary != e.boundary,
                    "{l:?}"
                ),
                RateLaw::Power(l) => assert!(
                    l.k != p.k && l.alpha != p.alpha && l.boundary != p.boundary,
                    "{l:?}"
                ),
            }
        }
    }

    /// Every law, every kind, every field: through TOML and JSON and back, unchanged.
    #[test]
    fn every_rate_law_round_trips_through_toml_and_json() {
        for law in laws() {
            let (back, text) = toml_round_trip(&law);
            assert_eq!(back, law, "{text}");
            assert_eq!(json_round_trip(&law), law);
            // Through a controller table too, where scenario files hold it.
            let config =
                spacearm_control::ControllerConfig::FastTsmc(spacearm_control::FastTsmcConfig {
                    reaching: law,
                    ..Default::default()
                });
            assert_eq!(toml_round_trip(&config).0, config);
        }
        for boundary in layers() {
            assert_eq!(toml_round_trip(&boundary).0, boundary);
            let cp = ConstantPlusProportional { eps: 0.7, boundary };
            assert_eq!(toml_round_trip(&cp).0, cp);
            let st = SuperTwistingParams {
                k1: 7.0,
                k2: 15.0,
                boundary,
            };
            assert_eq!(toml_round_trip(&st).0, st);
            assert_eq!(json_round_trip(&st), st);
        }
    }

    /// Each law writes its own keys and no other; the constant rate writes no `kind`, so files
    /// from before the choice existed read and print as they did.
    #[test]
    fn each_law_writes_exactly_its_own_keys() {
        let boundary = BoundaryLayer::sat(0.05);
        let constant = RateLaw::Constant(ConstantRate { eps: 0.7, boundary });
        assert_eq!(keys(&constant), set(&["eps", "boundary"]));
        let e = RateLaw::Exponential(exponential());
        assert_eq!(
            keys(&e),
            set(&["kind", "eps", "delta0", "alpha", "power", "boundary"])
        );
        let p = RateLaw::Power(power());
        assert_eq!(keys(&p), set(&["kind", "k", "alpha", "boundary"]));
        assert_eq!(
            serde_json::to_value(e).unwrap()["kind"],
            Json::from("exponential_rate")
        );
        assert_eq!(
            serde_json::to_value(p).unwrap()["kind"],
            Json::from("power_rate")
        );
        assert_eq!(
            serde_json::to_string(&constant).unwrap(),
            r#"{"eps":0.7,"boundary":{"kind":"sat","phi":0.05}}"#
        );
    }

    /// A missing key takes the law's default, a missing `kind` is the constant rate, and
    /// `kind = "constant_rate"` may be written out.
    #[test]
    fn missing_keys_take_the_defaults_of_the_chosen_law() {
        let read = |text: &str| toml::from_str::<RateLaw>(text).unwrap();
        assert_eq!(read(""), RateLaw::default());
        assert_eq!(
            RateLaw::default(),
            RateLaw::Constant(ConstantRate::default())
        );
        assert_eq!(
            read("kind = \"constant_rate\"\neps = 0.7"),
            RateLaw::Constant(ConstantRate {
                eps: 0.7,
                ..ConstantRate::default()
            })
        );
        assert_eq!(
            read("boundary = { kind = \"tanh\", phi = 0.01 }"),
            RateLaw::Constant(ConstantRate {
                boundary: BoundaryLayer::tanh(0.01),
                ..ConstantRate::default()
            })
        );
        assert_eq!(
            read("kind = \"exponential_rate\""),
            RateLaw::Exponential(ExponentialRate::default())
        );
        assert_eq!(
            read("kind = \"exponential_rate\"\nalpha = 3"),
            RateLaw::Exponential(ExponentialRate {
                alpha: 3.0,
                ..ExponentialRate::default()
            })
        );
        assert_eq!(
            read("kind = \"power_rate\""),
            RateLaw::Power(PowerRate::default())
        );
        assert_eq!(
            read("kind = \"power_rate\"\nk = 2"),
            RateLaw::Power(PowerRate {
                k: 2.0,
                ..PowerRate::default()
            })
        );
        // A layer's missing keys too: sign, and phi = 0.
        assert_eq!(
            toml::from_str::<BoundaryLayer>("kind = \"sat\"").unwrap(),
            BoundaryLayer::sat(0.0)
        );
        assert_eq!(
            toml::from_str::<BoundaryLayer>("").unwrap(),
            BoundaryLayer::SIGN
        );
    }

    /// Each key of another law is refused, naming the key, the kind and the keys it has; an
    /// unknown key or kind is refused by serde itself.
    #[test]
    fn another_laws_keys_are_refused_by_name() {
        let cases: [(&str, &[&str], &str); 3] = [
            (
                "constant_rate",
                &["k", "delta0", "alpha", "power"],
                "eps, boundary",
            ),
            (
                "exponential_rate",
                &["k"],
                "eps, delta0, alpha, power, boundary",
            ),
            (
                "power_rate",
                &["eps", "delta0", "power"],
                "k, alpha, boundary",
            ),
        ];
        for (kind, foreign, own) in cases {
            for key in foreign {
                let text = format!("kind = \"{kind}\"\n{key} = 0.5");
                let e = toml::from_str::<RateLaw>(&text).unwrap_err().to_string();
                let want = format!(
                    "unknown field `{key}` for reaching kind \"{kind}\", expected one of {own}"
                );
                assert!(e.contains(&want), "{text}: {e}");
                let json = format!(r#"{{"kind":"{kind}","{key}":0.5}}"#);
                let e = serde_json::from_str::<RateLaw>(&json)
                    .unwrap_err()
                    .to_string();
                assert!(e.contains(&want), "{json}: {e}");
            }
        }
        // Without `kind`, the constant rate's rule.
        let e = toml::from_str::<RateLaw>("delta0 = 0.5")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown field `delta0` for reaching kind \"constant_rate\""),
            "{e}"
        );
        assert!(toml::from_str::<RateLaw>("gain = 1").is_err());
        assert!(toml::from_str::<RateLaw>("kind = \"linear_rate\"").is_err());
        assert!(toml::from_str::<BoundaryLayer>("kind = \"sign\"\nwidth = 1").is_err());
    }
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
