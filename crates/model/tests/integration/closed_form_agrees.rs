//! The `N = 3` closed form (docs/SPEC.md §1's `a1…a6`) and the general-`N` chain agree to round-off on
//! random states and random valid parameters, not only the paper's.
//!
//! Both compute the same exact `D` and `H` by different algebra (the closed form expands the
//! products of `cos(phi_k - phi_l)` into `cos q1`, `cos q2`, `cos(q1 + q2)`), so they may differ
//! only by a few ulps of the matrices' natural scales: `max |D|` for `D` and `max |D| |qdot|_inf`
//! for `H`. Asserted: `1e-13` of that scale per entry.

use approx::relative_eq;
use proptest::prelude::*;
use spacearm_model::{ChainParams, Dynamics, Matrix, PlanarChain, TwoLinkClosedForm, Vector};

fn check(params: ChainParams<3>, q: Vector<3>, qdot: Vector<3>) -> Result<(), TestCaseError> {
    let mut chain = PlanarChain::new(params);
    let mut closed = TwoLinkClosedForm::new(params);
    let (mut d_chain, mut h_chain) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    let (mut d_closed, mut h_closed) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    chain.mass_and_coriolis(&q, &qdot, &mut d_chain, &mut h_chain);
    closed.mass_and_coriolis(&q, &qdot, &mut d_closed, &mut h_closed);

    let d_scale = spacearm_test_support::max_abs(&d_chain);
    prop_assert!(
        relative_eq!(
            d_chain,
            d_closed,
            epsilon = 1e-13 * d_scale,
            max_relative = 1e-13
        ),
        "D differs:\nchain {d_chain}\nclosed {d_closed}"
    );
    let h_scale = d_scale * qdot.amax();
    prop_assert!(
        relative_eq!(
            h_chain,
            h_closed,
            epsilon = 1e-13 * h_scale,
            max_relative = 1e-13
        ),
        "H differs:\nchain {h_chain}\nclosed {h_closed}"
    );

    // The closed form's separate entry points agree with its fused one exactly.
    let (mut d, mut h) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    closed.mass_matrix(&q, &mut d);
    closed.coriolis_matrix(&q, &qdot, &mut h);
    prop_assert_eq!(d, d_closed);
    prop_assert_eq!(h, h_closed);
    Ok(())
}

proptest! {
    #![proptest_config(crate::common::config(512))]

    #[test]
    fn closed_form_matches_chain_random_parameters(
        params in crate::common::params::<3>(),
        q in crate::common::angles::<3>(),
        qdot in crate::common::rates::<3>(),
    ) {
        check(params, q, qdot)?;
    }

    #[test]
    fn closed_form_matches_chain_paper_parameters(
        q in crate::common::angles::<3>(),
        qdot in crate::common::rates::<3>(),
    ) {
        check(ChainParams::paper(), q, qdot)?;
    }
}

/// Edge parameters the random strategy reaches only with probability zero: CoMs at the joints
/// (`Lci = 0`) and at the link tips (`Lci = Li`).
#[test]
fn closed_form_matches_chain_at_com_extremes() {
    let q = Vector::<3>::new(0.7, -2.1, 1.3);
    let qdot = Vector::<3>::new(-0.4, 1.1, 0.9);
    for com in [
        [0.0, 0.0, 0.0],
        [0.0, 0.8, 1.5],
        [0.0, 0.0, 1.5],
        [0.0, 0.8, 0.0],
    ] {
        let params = ChainParams::new([30.0, 5.0, 2.0], [10.0, 0.7, 0.3], [1.2, 0.8, 1.5], com)
            .expect("valid");
        check(params, q, qdot).unwrap();
    }
}
