//! Scenario-file configuration (feature `serde`): `kind`-tagged tables with paper defaults,
//! per-coordinate values as a number or a list, unknown keys rejected, round trips through TOML
//! and JSON, and validation errors that name the key relative to the controller table.
#![cfg(feature = "serde")]

use spacearm_control::{
    AnyController, BoundaryKind, ConstantRate, ControllerConfig, ExponentialRate, Harmonic,
    NftsmcWnnConfig, OpenLoopConfig, PerCoordinate, PowerRate, RateLaw, TorqueSignal,
};

fn parse(text: &str) -> Result<ControllerConfig, toml::de::Error> {
    toml::from_str(text)
}

#[test]
fn kind_alone_gives_the_paper_configuration() {
    for kind in ControllerConfig::feedback_kinds() {
        let parsed = parse(&format!("kind = \"{kind}\"")).unwrap();
        assert_eq!(
            parsed,
            ControllerConfig::default_for(kind).unwrap(),
            "{kind}"
        );
        assert_eq!(parsed.kind(), kind);
        parsed.validate().unwrap();
        AnyController::<3>::new(&parsed).unwrap();
    }
    assert_eq!(
        parse("kind = \"nftsmc_wnn\"").unwrap(),
        ControllerConfig::NftsmcWnn(NftsmcWnnConfig::default())
    );
}

#[test]
fn a_full_table_reads_as_documented() {
    let c = parse(
        r#"
        kind = "nftsmc_wnn"
        surface = { b1 = 1.0, b2 = 1.0, g1 = 2, g2 = 1.6666666666666667 }
        reaching = { eps = 0.5, boundary = { kind = "sat", phi = 0.01 } }
        wnn = { centres = [-1, 0, 1], dilation = 2, learning_rate = 0.01,
                initial_weights = [0.1, 0.2, 0.5], n_hat_initial = 20, n_learning_rate = 0.01,
                leakage = 0.0, weight_max = 50.0 }
        torque_limit = [500, 200, 100]
        "#,
    )
    .unwrap();
    let ControllerConfig::NftsmcWnn(w) = &c else {
        panic!("{c:?}")
    };
    assert_eq!(w.reaching.boundary.kind, BoundaryKind::Sat);
    assert_eq!(w.reaching.boundary.phi, 0.01);
    assert_eq!(w.wnn.weight_max, Some(50.0));
    assert_eq!(w.wnn.weight_min, None);
    assert_eq!(w.wnn.n_hat_initial, PerCoordinate::splat(20.0));
    assert_eq!(
        w.torque_limit,
        Some(PerCoordinate::from_slice(&[500.0, 200.0, 100.0]).unwrap())
    );
    let built = AnyController::<3>::new(&c).unwrap();
    assert_eq!(built.kind(), "nftsmc_wnn");
}

#[test]
fn every_default_round_trips_through_toml_and_json() {
    for kind in ControllerConfig::KINDS {
        let c = ControllerConfig::default_for(kind).unwrap();
        let text = toml::to_string(&c).unwrap();
        assert!(text.contains(&format!("kind = \"{kind}\"")), "{text}");
        assert_eq!(parse(&text).unwrap(), c, "{text}");
        let json = serde_json::to_string(&c).unwrap();
        assert_eq!(
            serde_json::from_str::<ControllerConfig>(&json).unwrap(),
            c,
            "{json}"
        );
    }
    // A broadcast value serializes back as a single number, a list as a list.
    let text = toml::to_string(&ControllerConfig::default_for("nftsmc_wnn").unwrap()).unwrap();
    assert!(text.contains("n_hat_initial = 20.0"), "{text}");
    assert!(text.contains("initial_weights = [0.1, 0.2, 0.5]"), "{text}");
    assert!(
        !text.contains("weight_max"),
        "absent options are omitted: {text}"
    );
}

#[test]
fn per_coordinate_values_read_as_number_or_list() {
    let one: ControllerConfig =
        parse("kind = \"computed_torque_pd\"\ngains = { kp = 16 }").unwrap();
    let many: ControllerConfig =
        parse("kind = \"computed_torque_pd\"\ngains = { kp = [16, 25, 36], kd = 8.5 }").unwrap();
    let ControllerConfig::ComputedTorquePd(one) = one else {
        panic!()
    };
    let ControllerConfig::ComputedTorquePd(many) = many else {
        panic!()
    };
    assert_eq!(one.gains.kp.resolve::<3>("gains", "kp").unwrap(), [16.0; 3]);
    assert_eq!(
        many.gains.kp.resolve::<3>("gains", "kp").unwrap(),
        [16.0, 25.0, 36.0]
    );
    assert_eq!(many.gains.kd, PerCoordinate::splat(8.5));
    assert!(parse("kind = \"computed_torque_pd\"\ngains = { kp = [] }").is_err());
    let seventeen = vec!["1"; spacearm_control::MAX_COORDINATES + 1].join(",");
    assert!(
        parse(&format!(
            "kind = \"computed_torque_pd\"\ngains = {{ kp = [{seventeen}] }}"
        ))
        .is_err()
    );
    let sixteen = vec!["1"; spacearm_control::MAX_COORDINATES].join(",");
    assert!(
        parse(&format!(
            "kind = \"computed_torque_pd\"\ngains = {{ kp = [{sixteen}] }}"
        ))
        .is_ok()
    );
}

#[test]
fn unknown_keys_and_kinds_are_rejected() {
    // Each message names the unknown key and what was expected instead (serde's wording:
    // "unknown field `x`, expected one of ..." / "unknown variant `x`, expected one of ...").
    let err = parse("kind = \"nftsmc\"\nsurface = { b3 = 1 }").unwrap_err();
    assert!(
        err.to_string()
            .contains("unknown field `b3`, expected one of `b1`, `b2`, `g1`, `g2`"),
        "{err}"
    );
    let err = parse("kind = \"nftsmc\"\nsurfaces = { b1 = 1 }").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("unknown field `surfaces`"), "{err}");
    assert!(
        text.contains("`surface`") && text.contains("`reaching`"),
        "{err}"
    );
    let err = parse("kind = \"nftsmc_wnn\"\nwnn = { dilatation = 2 }").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("unknown field `dilatation`"), "{err}");
    assert!(text.contains("`dilation`"), "{err}");
    let err = parse("kind = \"smc\"").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("unknown variant `smc`"), "{err}");
    assert!(
        text.contains("`nftsmc`") && text.contains("`nftsmc_wnn`"),
        "{err}"
    );
    assert!(parse("kind = \"nftsmc\"\nreaching = { boundary = { kind = \"square\" } }").is_err());
}

#[test]
fn validation_errors_name_the_key_the_value_and_the_rule() {
    let cases = [
        (
            "kind = \"nftsmc\"\nsurface = { g2 = 2.5 }",
            "`surface.g2` = 2.5: expected in (1, 2)",
        ),
        (
            "kind = \"nftsmc\"\nsurface = { g1 = 1.5 }",
            "`surface.g1` = 1.5: expected > g2 (= 1.6666666666666667)",
        ),
        (
            "kind = \"nftsmc_wnn\"\nwnn = { dilation = -2 }",
            "`wnn.dilation` = -2: expected positive",
        ),
        (
            "kind = \"nftsmc_rbf\"\nrbf = { centres = [0, 1, 1] }",
            "`rbf.centres[2]` = 1: expected strictly increasing values",
        ),
        (
            "kind = \"nftsmc_wnn\"\nwnn = { weight_min = 1, weight_max = 0 }",
            "`wnn.weight_max` = 0: expected >= weight_min (= 1)",
        ),
        (
            "kind = \"nftsmc\"\nreaching = { boundary = { kind = \"tanh\", phi = -0.1 } }",
            "`reaching.boundary.phi` = -0.1: expected non-negative",
        ),
        (
            "kind = \"hosmc\"\nreaching = { k2 = 0 }",
            "`reaching.k2` = 0: expected positive",
        ),
        (
            "kind = \"nftsmc_do\"\nobserver = { gain = [50, -1, 50] }",
            "`observer.gain[1]` = -1: expected positive",
        ),
        (
            "kind = \"tsmc\"\nsurface = { exponent = 1.2 }",
            "`surface.exponent` = 1.2: expected in (0, 1)",
        ),
        (
            "kind = \"nftsmc\"\ntorque_limit = 0",
            "`torque_limit[0]` = 0: expected positive",
        ),
        (
            "kind = \"nftsmc\"\nbound = { a1 = -2.2 }",
            "`bound.a1` = -2.2: expected non-negative",
        ),
    ];
    for (text, message) in cases {
        let c = parse(text).unwrap();
        let err = c.validate().unwrap_err();
        assert_eq!(err.to_string(), message, "{text}");
        assert_eq!(AnyController::<3>::new(&c).unwrap_err(), err);
    }
    // Robot-size errors come from building, with the same path convention.
    let c = parse("kind = \"computed_torque_pd\"\ngains = { kp = [1, 2] }").unwrap();
    c.validate().unwrap();
    let err = AnyController::<3>::new(&c).unwrap_err();
    assert_eq!(
        err.to_string(),
        "`gains.kp` = 2 values: expected 1 value or 3 values (one per coordinate)"
    );
    assert_eq!(
        err.with_prefix("controllers[1].").to_string(),
        "`controllers[1].gains.kp` = 2 values: expected 1 value or 3 values (one per coordinate)"
    );
    // The paper's three initial weights do not fit a 4-coordinate robot: the error says where.
    let err = AnyController::<4>::new(&ControllerConfig::default()).unwrap_err();
    assert_eq!(err.path.to_string(), "wnn.initial_weights");
}

#[test]
fn the_tsmc_kinds_choose_their_rate_law_with_reaching_kind() {
    // Without `kind`, the constant rate as before, printed without a `kind`.
    let c = parse("kind = \"tsmc\"\nreaching = { eps = 0.7 }").unwrap();
    let ControllerConfig::Tsmc(t) = &c else {
        panic!("{c:?}")
    };
    let constant = ConstantRate {
        eps: 0.7,
        ..ConstantRate::default()
    };
    assert_eq!(t.reaching, RateLaw::Constant(constant));
    let text = toml::to_string(&c).unwrap();
    assert!(!text.contains("rate"), "{text}");
    assert_eq!(parse(&text).unwrap(), c);

    let c = parse("kind = \"fast_tsmc\"\nreaching = { kind = \"exponential_rate\", delta0 = 0.5 }")
        .unwrap();
    let ControllerConfig::FastTsmc(f) = &c else {
        panic!("{c:?}")
    };
    let exponential = ExponentialRate {
        delta0: 0.5,
        ..ExponentialRate::default()
    };
    assert_eq!(f.reaching, RateLaw::Exponential(exponential));
    assert_eq!(parse(&toml::to_string(&c).unwrap()).unwrap(), c);

    let c = parse(
        "kind = \"nonsingular_tsmc\"\nreaching = { kind = \"power_rate\", k = 3, alpha = 0.4 }",
    )
    .unwrap();
    let ControllerConfig::NonsingularTsmc(n) = &c else {
        panic!("{c:?}")
    };
    let power = PowerRate {
        k: 3.0,
        alpha: 0.4,
        ..PowerRate::default()
    };
    assert_eq!(n.reaching, RateLaw::Power(power));
    assert_eq!(parse(&toml::to_string(&c).unwrap()).unwrap(), c);
    AnyController::<3>::new(&c).unwrap();

    // Another law's keys are rejected, naming the key; values are validated under `reaching`.
    let err = parse("kind = \"tsmc\"\nreaching = { kind = \"power_rate\", eps = 1 }").unwrap_err();
    assert!(err.to_string().contains("`eps`"), "{err}");
    let err = parse("kind = \"tsmc\"\nreaching = { k = 1 }").unwrap_err();
    assert!(err.to_string().contains("`k`"), "{err}");
    let c = parse("kind = \"tsmc\"\nreaching = { kind = \"power_rate\", alpha = 1.5 }").unwrap();
    assert_eq!(
        c.validate().unwrap_err().to_string(),
        "`reaching.alpha` = 1.5: expected in (0, 1)"
    );
}

#[test]
fn open_loop_is_a_kind_with_one_torque_signal_per_coordinate() {
    let c = parse(
        r#"
        kind = "open_loop"
        torque = [{ terms = [{ omega = 1.3, sin = 3.0 }] }, {}, { offset = 0.5 }]
        "#,
    )
    .unwrap();
    let expected = OpenLoopConfig::new(&[
        TorqueSignal::new(0.0, &[Harmonic::sin(3.0, 1.3)]),
        TorqueSignal::default(),
        TorqueSignal::new(0.5, &[]),
    ]);
    assert_eq!(c, ControllerConfig::OpenLoop(expected));
    assert_eq!(parse(&toml::to_string(&c).unwrap()).unwrap(), c);
    assert_eq!(AnyController::<3>::new(&c).unwrap().kind(), "open_loop");
    assert_eq!(
        AnyController::<2>::new(&c).unwrap_err().to_string(),
        "`torque` = 3 values: expected 2 values (one per coordinate, base first)"
    );
    let terms = ["{ omega = 1 }"; 9].join(", ");
    let c = parse(&format!(
        "kind = \"open_loop\"\ntorque = [{{}}, {{ terms = [{terms}] }}]"
    ))
    .unwrap();
    assert_eq!(
        c.validate().unwrap_err().to_string(),
        "`torque[1].terms` = 9 values: expected 0 to 8 values"
    );
    assert!(!ControllerConfig::feedback_kinds().any(|k| k == "open_loop"));
    assert!(ControllerConfig::KINDS.contains(&"open_loop"));
}

#[test]
#[ignore = "prints the default tables"]
fn print_defaults() {
    for kind in ControllerConfig::KINDS {
        println!(
            "---\n{}",
            toml::to_string(&ControllerConfig::default_for(kind).unwrap()).unwrap()
        );
    }
}

/// Every field of every rate law survives a TOML round trip when none is at its default (a
/// field the file form drops would come back as its default).
#[test]
fn rate_laws_with_no_default_field_round_trip() {
    let boundary = spacearm_control::BoundaryLayer::sat(0.05);
    for law in [
        RateLaw::Constant(ConstantRate { eps: 0.7, boundary }),
        RateLaw::Exponential(ExponentialRate {
            eps: 0.3,
            delta0: 0.4,
            alpha: 12.0,
            power: 1.5,
            boundary,
        }),
        RateLaw::Power(PowerRate {
            k: 3.0,
            alpha: 0.4,
            boundary,
        }),
    ] {
        let c = ControllerConfig::Tsmc(spacearm_control::TsmcConfig {
            reaching: law,
            ..Default::default()
        });
        let text = toml::to_string(&c).unwrap();
        assert_eq!(parse(&text).unwrap(), c, "{text}");
    }
}

/// Every number of a table moved off its value (each by a different amount, so that two swapped
/// fields would show), every `false` made `true`, a sign layer made `tanh`.
fn moved(value: &mut toml::Value, counter: &mut f64) {
    use toml::Value;
    match value {
        Value::Float(x) => {
            *counter += 1.0;
            *x += 0.125 * *counter;
        }
        Value::Integer(i) => {
            *counter += 1.0;
            *i += *counter as i64;
        }
        Value::Boolean(b) => *b = true,
        Value::String(s) if s == "sign" => *s = "tanh".to_string(),
        Value::Array(items) => items.iter_mut().for_each(|v| moved(v, counter)),
        Value::Table(table) => table.iter_mut().for_each(|(_, v)| moved(v, counter)),
        _ => {}
    }
}

/// The keys a default table leaves out (`None` options), given here for each part that has them.
fn add_optional_keys(table: &mut toml::Table) {
    use toml::Value;
    table.insert(
        "torque_limit".into(),
        Value::Array(vec![
            Value::Float(400.0),
            Value::Float(150.0),
            Value::Float(90.0),
        ]),
    );
    for network in ["wnn", "rbf"] {
        if let Some(Value::Table(t)) = table.get_mut(network) {
            for (key, v) in [
                ("weight_min", -30.0),
                ("weight_max", 40.0),
                ("n_hat_min", 2.0),
                ("n_hat_max", 60.0),
                ("rho_min", 0.0),
            ] {
                assert!(t.insert(key.into(), Value::Float(v)).is_none(), "{key}");
            }
        }
    }
}

/// Every feedback kind's table with every key given and none at its default survives TOML and
/// JSON unchanged: the file form drops, renames or defaults no field (a dropped one would come
/// back at its default, which no value here is).
#[test]
fn every_table_with_every_key_off_its_default_round_trips() {
    for kind in ControllerConfig::feedback_kinds() {
        let default = ControllerConfig::default_for(kind).unwrap();
        let mut table = toml::Table::try_from(default).unwrap();
        let kind_value = table.remove("kind").unwrap();
        let mut value = toml::Value::Table(table);
        moved(&mut value, &mut 0.0);
        let toml::Value::Table(mut table) = value else {
            unreachable!()
        };
        add_optional_keys(&mut table);
        table.insert("kind".into(), kind_value);
        let config: ControllerConfig = table.clone().try_into().unwrap();
        assert_ne!(config, default, "{kind}");
        // Written out and read back: the same table, key for key, and the same configuration.
        let text = toml::to_string(&config).unwrap();
        let again: toml::Table = toml::from_str(&text).unwrap();
        assert_eq!(again, table, "{kind}: {text}");
        assert_eq!(parse(&text).unwrap(), config, "{kind}");
        let json = serde_json::to_string(&config).unwrap();
        assert_eq!(
            serde_json::from_str::<ControllerConfig>(&json).unwrap(),
            config,
            "{kind}: {json}"
        );
    }
}
