//! `ChainParams` validation (docs/SPEC.md §1's physical constraints): every rule rejects with the right
//! field, index and value; the message names all of them and the expectation; `perturbed`
//! scales masses and inertias and re-validates.

use spacearm_model::{ChainParams, ParamError, ParamRule};

const M: [f64; 3] = [40.0, 4.0, 3.0];
const I: [f64; 3] = [16.67, 1.5, 1.5];
const L: [f64; 3] = [1.0, 1.0, 1.0];
const LC: [f64; 3] = [0.0, 0.5, 0.5];

/// The paper's parameters with one entry of one field replaced.
fn with(field: &str, index: usize, value: f64) -> Result<ChainParams<3>, ParamError> {
    let (mut m, mut i, mut l, mut lc) = (M, I, L, LC);
    let target = match field {
        "masses" => &mut m,
        "inertias" => &mut i,
        "lengths" => &mut l,
        "com_offsets" => &mut lc,
        _ => unreachable!("unknown field {field}"),
    };
    target[index] = value;
    ChainParams::new(m, i, l, lc)
}

/// Asserts the rejection names `field[index]`, carries `value` (NaN-aware) and `rule`, and that
/// its message says all of that.
fn assert_rejected(err: ParamError, field: &str, index: usize, value: f64, rule: ParamRule) {
    assert_eq!(err.field, field, "{err}");
    assert_eq!(err.index, index, "{err}");
    assert_eq!(err.rule, rule, "{err}");
    assert!(
        err.value == value || (err.value.is_nan() && value.is_nan()),
        "{err}: value {} vs {value}",
        err.value
    );
    let message = err.to_string();
    for part in [
        field.to_string(),
        format!("[{index}]"),
        format!("{value}"),
        rule.expected().to_string(),
    ] {
        assert!(
            message.contains(&part),
            "message {message:?} lacks {part:?}"
        );
    }
}

#[test]
fn paper_parameters_are_valid_and_read_back() {
    let p = ChainParams::paper();
    assert_eq!(ChainParams::new(M, I, L, LC), Ok(p));
    assert_eq!(
        (p.masses(), p.inertias(), p.lengths(), p.com_offsets()),
        (&M, &I, &L, &LC)
    );
    assert_eq!(p.total_mass(), 47.0);
}

#[test]
fn non_finite_values_are_rejected_in_every_field() {
    for field in ["masses", "inertias", "lengths", "com_offsets"] {
        for (index, value) in [(0, f64::NAN), (1, f64::INFINITY), (2, f64::NEG_INFINITY)] {
            let err = with(field, index, value).unwrap_err();
            assert_rejected(err, field, index, value, ParamRule::Finite);
        }
    }
}

#[test]
fn zero_or_negative_masses_inertias_and_lengths_are_rejected() {
    for field in ["masses", "inertias", "lengths"] {
        for (index, value) in [(0, 0.0), (1, -4.0), (2, -1e-300), (2, -0.0)] {
            let err = with(field, index, value).unwrap_err();
            assert_rejected(err, field, index, value, ParamRule::Positive);
        }
        // The smallest positive value passes this rule (strict positivity, not a range); for
        // lengths use L0, which bounds no CoM offset.
        let index = if field == "lengths" { 0 } else { 1 };
        assert!(
            with(field, index, f64::MIN_POSITIVE).is_ok(),
            "{field}[{index}]"
        );
    }
}

#[test]
fn base_com_offset_must_be_zero() {
    for value in [0.1, -0.1, 1e-12] {
        let err = with("com_offsets", 0, value).unwrap_err();
        assert_rejected(err, "com_offsets", 0, value, ParamRule::Zero);
    }
}

#[test]
fn link_com_offsets_must_lie_on_their_link() {
    for (index, value) in [(1, -0.01), (1, 1.0 + 1e-12), (2, 2.0), (2, -1.0)] {
        let err = with("com_offsets", index, value).unwrap_err();
        assert_rejected(err, "com_offsets", index, value, ParamRule::WithinLink);
    }
    // Both ends of the link are allowed: the CoM at the joint or at the tip.
    for value in [0.0, 1.0] {
        assert!(with("com_offsets", 1, value).is_ok());
        assert!(with("com_offsets", 2, value).is_ok());
    }
}

#[test]
fn the_offset_bound_uses_the_links_own_length() {
    // Lc2 = 1.5 is outside link 2 when L2 = 1, inside when L2 = 2.
    let err = ChainParams::new(M, I, [1.0, 1.0, 1.0], [0.0, 0.5, 1.5]).unwrap_err();
    assert_rejected(err, "com_offsets", 2, 1.5, ParamRule::WithinLink);
    assert!(ChainParams::new(M, I, [1.0, 1.0, 2.0], [0.0, 0.5, 1.5]).is_ok());
}

#[test]
fn message_reads_field_index_value_expectation() {
    let err = with("masses", 1, -4.0).unwrap_err();
    assert_eq!(
        err.to_string(),
        "masses[1] = -4: expected a positive number"
    );
    let err = with("com_offsets", 2, 1.5).unwrap_err();
    assert_eq!(
        err.to_string(),
        "com_offsets[2] = 1.5: expected a value in [0, L_i] (the CoM lies on its link)"
    );
    let _: &dyn std::error::Error = &err;
}

#[test]
fn perturbed_scales_masses_and_inertias_only() {
    let p = ChainParams::paper();
    let q = p
        .perturbed([0.1, -0.2, 0.0], [0.0, 0.5, -0.25])
        .expect("valid");
    let expect_m = [44.0, 3.2, 3.0];
    let expect_i = [16.67, 2.25, 1.125];
    for k in 0..3 {
        assert!(approx::relative_eq!(
            q.masses()[k],
            expect_m[k],
            max_relative = 1e-15
        ));
        assert!(approx::relative_eq!(
            q.inertias()[k],
            expect_i[k],
            max_relative = 1e-15
        ));
    }
    assert_eq!(q.lengths(), p.lengths());
    assert_eq!(q.com_offsets(), p.com_offsets());
    assert_eq!(p.perturbed([0.0; 3], [0.0; 3]), Ok(p));
}

#[test]
fn perturbed_revalidates() {
    let p = ChainParams::paper();
    // A -100 % mass error leaves a massless body.
    let err = p.perturbed([0.0, -1.0, 0.0], [0.0; 3]).unwrap_err();
    assert_rejected(err, "masses", 1, 0.0, ParamRule::Positive);
    let err = p.perturbed([0.0; 3], [0.0, 0.0, -1.5]).unwrap_err();
    assert_rejected(err, "inertias", 2, -0.75, ParamRule::Positive);
    let err = p.perturbed([f64::NAN, 0.0, 0.0], [0.0; 3]).unwrap_err();
    assert_rejected(err, "masses", 0, f64::NAN, ParamRule::Finite);
}

#[test]
fn valid_parameters_are_kept_as_given() {
    // Every field different, and no length 1 (the paper's), so a swapped or constant accessor
    // shows.
    let p = ChainParams::<3>::new(
        [30.0, 5.0, 2.0],
        [12.0, 0.7, 0.4],
        [1.25, 0.9, 0.6],
        [0.0, 0.4, 0.35],
    )
    .unwrap();
    assert_eq!(p.masses(), &[30.0, 5.0, 2.0]);
    assert_eq!(p.inertias(), &[12.0, 0.7, 0.4]);
    assert_eq!(p.lengths(), &[1.25, 0.9, 0.6]);
    assert_eq!(p.com_offsets(), &[0.0, 0.4, 0.35]);
}
