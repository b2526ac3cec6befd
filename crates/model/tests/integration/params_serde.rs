//! `ChainParams` survive a TOML round trip (scenario files), and deserialisation validates:
//! a file cannot smuggle in parameters that `ChainParams::new` would reject.
//!
//! Runs under plain `cargo test`: the crate's dev-dependency on itself turns on `serde`.
#![cfg(feature = "serde")]

use spacearm_model::ChainParams;

#[test]
fn paper_parameters_round_trip_through_toml() {
    let p = ChainParams::paper();
    let text = toml::to_string(&p).expect("serialise");
    assert!(text.contains("masses = [40.0, 4.0, 3.0]"), "{text}");
    let back: ChainParams<3> = toml::from_str(&text).expect("deserialise");
    assert_eq!(back, p);
}

#[test]
fn longer_chain_round_trips_bit_for_bit() {
    let p = ChainParams::new(
        [40.0, 4.0, 3.0, 2.0, 0.1 + 0.2],
        [16.67, 1.5, 1.5, 0.4, 1.0 / 3.0],
        [1.0, 1.0, 1.0, 0.8, core::f64::consts::PI / 7.0],
        [0.0, 0.5, 0.5, 0.3, 0.25],
    )
    .expect("valid");
    let back: ChainParams<5> = toml::from_str(&toml::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}

#[test]
fn invalid_parameters_in_a_file_are_rejected_with_the_validation_message() {
    let text = "masses = [40.0, -4.0, 3.0]\ninertias = [16.67, 1.5, 1.5]\n\
                lengths = [1.0, 1.0, 1.0]\ncom_offsets = [0.0, 0.5, 0.5]\n";
    let err = toml::from_str::<ChainParams<3>>(text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("masses[1] = -4: expected a positive number"),
        "{err}"
    );
}

#[test]
fn wrong_lengths_and_unknown_or_missing_fields_are_rejected() {
    let good =
        "inertias = [16.67, 1.5, 1.5]\nlengths = [1.0, 1.0, 1.0]\ncom_offsets = [0.0, 0.5, 0.5]\n";
    let short = format!("masses = [40.0, 4.0]\n{good}");
    let err = toml::from_str::<ChainParams<3>>(&short)
        .unwrap_err()
        .to_string();
    assert!(err.contains("exactly 3 numbers"), "{err}");
    let long = format!("masses = [40.0, 4.0, 3.0, 1.0]\n{good}");
    assert!(toml::from_str::<ChainParams<3>>(&long).is_err());
    let unknown = format!("masses = [40.0, 4.0, 3.0]\nmass = 1.0\n{good}");
    let err = toml::from_str::<ChainParams<3>>(&unknown)
        .unwrap_err()
        .to_string();
    // Not just the word "mass" (which `masses` contains): the unknown key and the known ones.
    assert!(
        err.contains(
            "unknown field `mass`, expected one of `masses`, `inertias`, `lengths`, `com_offsets`"
        ),
        "{err}"
    );
    assert!(
        toml::from_str::<ChainParams<3>>(good).is_err(),
        "missing `masses` accepted"
    );
}

#[test]
fn arrays_of_the_wrong_length_are_rejected_with_the_length_found() {
    let base = "inertias = [16.67, 1.5, 1.5]\nlengths = [1.0, 1.0, 1.0]\n\
                com_offsets = [0.0, 0.5, 0.5]\n";
    // Too long: the fourth element is one past the three expected.
    let err = toml::from_str::<ChainParams<3>>(&format!("masses = [40.0, 4.0, 3.0, 2.0]\n{base}"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("invalid length 4"), "{err}");
    assert!(err.contains("a list of exactly 3 numbers"), "{err}");
    // Too short: only two found.
    let err = toml::from_str::<ChainParams<3>>(&format!("masses = [40.0, 4.0]\n{base}"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("invalid length 2"), "{err}");
}
