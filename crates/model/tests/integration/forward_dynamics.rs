//! `forward_dynamics` solves `D(q) qddot + H(q, qdot) qdot = tau` (docs/SPEC.md §1) at random states,
//! parameters and torques, and reports bad inputs instead of returning garbage.
//!
//! Derivation of the tolerance. A backward-stable Cholesky solve returns the exact solution of
//! `(D + E) x = b` with `|E| <= c N eps |D|`, so the residual `D x + H qdot - tau = -E x` is bounded
//! by `c N eps |D| |x|` plus the round-off of forming `b = tau - H qdot`. Asserted, per entry:
//! `1e-12 (max|D| |qddot|_inf + max|H| |qdot|_inf + |tau|_inf)`, a generous `c N`.

use proptest::prelude::*;
use spacearm_model::{
    ChainParams, Dynamics, Matrix, ModelError, PlanarChain, TwoLinkClosedForm, Vector,
    forward_dynamics,
};

fn check<const N: usize>(
    model: &mut impl Dynamics<N>, q: Vector<N>, qdot: Vector<N>, tau: Vector<N>,
) -> Result<(), TestCaseError> {
    let mut qddot = Vector::<N>::zeros();
    forward_dynamics(model, &q, &qdot, &tau, &mut qddot).expect("finite input, D is SPD");
    let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
    model.mass_and_coriolis(&q, &qdot, &mut d, &mut h);
    let residual = d * qddot + h * qdot - tau;
    let scale = spacearm_test_support::max_abs(&d) * qddot.amax()
        + spacearm_test_support::max_abs(&h) * qdot.amax()
        + tau.amax();
    prop_assert!(
        residual.amax() <= 1e-12 * scale,
        "D qddot + H qdot - tau = {residual} (scale {scale:e})"
    );
    Ok(())
}

fn torques<const N: usize>() -> impl Strategy<Value = Vector<N>> {
    proptest::array::uniform::<_, N>(-50.0f64..50.0).prop_map(Vector::from)
}

proptest! {
    #![proptest_config(crate::common::config(128))]

    #[test]
    fn solves_equations_of_motion_two_links(
        params in crate::common::params::<3>(),
        q in crate::common::angles::<3>(),
        qdot in crate::common::rates::<3>(),
        tau in torques::<3>(),
    ) {
        check(&mut PlanarChain::new(params), q, qdot, tau)?;
        check(&mut TwoLinkClosedForm::new(params), q, qdot, tau)?;
    }

    #[test]
    fn solves_equations_of_motion_four_links(
        params in crate::common::params::<5>(),
        q in crate::common::angles::<5>(),
        qdot in crate::common::rates::<5>(),
        tau in torques::<5>(),
    ) {
        check(&mut PlanarChain::new(params), q, qdot, tau)?;
    }
}

#[test]
fn rejects_non_finite_input_and_leaves_output_untouched() {
    let mut chain = PlanarChain::new(ChainParams::paper());
    let ok = Vector::<3>::new(0.1, 0.2, 0.3);
    let bad = Vector::<3>::new(0.1, f64::NAN, 0.3);
    let inf = Vector::<3>::new(0.1, 0.2, f64::INFINITY);
    let sentinel = Vector::<3>::new(7.0, 8.0, 9.0);
    for (q, qdot, tau, index) in [(bad, ok, ok, 1), (ok, inf, ok, 2), (ok, ok, bad, 1)] {
        let mut qddot = sentinel;
        let err = forward_dynamics(&mut chain, &q, &qdot, &tau, &mut qddot).unwrap_err();
        match err {
            ModelError::NonFiniteInput { index: i, value } => {
                assert_eq!(i, index);
                assert!(!value.is_finite());
            }
            other => panic!("expected NonFiniteInput, got {other:?}"),
        }
        assert_eq!(qddot, sentinel, "qddot must be left unchanged on error");
    }
}
