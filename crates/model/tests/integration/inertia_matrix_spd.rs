//! `D(q)` is symmetric positive definite, with an explicit lower bound on its smallest
//! eigenvalue, and does not depend on the base attitude `q0` (docs/SPEC.md §1), for 1…5 links.
//!
//! Derivation of the bound. `T = 1/2 qdot^T D qdot = sum_i 1/2 m_i |c_i dot|^2 + 1/2 I_i phidot_i^2`
//! with `phidot = A qdot` (`A` lower-triangular ones). The translational part is `>= 0`, so
//! `qdot^T D qdot >= sum_i I_i phidot_i^2 >= min_i I_i |A qdot|^2 >= min_i I_i sigma_min(A)^2 |qdot|^2`.
//! `A^-1` is bidiagonal (1 on the diagonal, -1 below), so `|A^-1|_2 <= 2`, `sigma_min(A) >= 1/2`:
//!
//! ```text
//! lambda_min(D) >= min_i I_i / 4.
//! ```
//!
//! The test checks it by a Cholesky factorisation of `D - 0.999 (min_i I_i / 4) Id`.
//! Independence of `q0`: rotating the whole system about its fixed CoM changes no relative
//! velocity or angular rate, so `T` (hence `D`) cannot depend on `q0`.

use approx::relative_eq;
use proptest::prelude::*;
use spacearm_model::{ChainParams, Dynamics, Matrix, PlanarChain, Vector};

fn check_spd<const N: usize>(params: ChainParams<N>, q: Vector<N>) -> Result<(), TestCaseError> {
    let mut chain = PlanarChain::new(params);
    let mut d = Matrix::<N>::zeros();
    chain.mass_matrix(&q, &mut d);
    let scale = spacearm_test_support::max_abs(&d);
    prop_assert!(d.iter().all(|v| v.is_finite()), "D not finite: {d}");
    // Symmetry to round-off (the suffix sums add the two triangles in different orders).
    prop_assert!(
        relative_eq!(
            d,
            d.transpose(),
            epsilon = 1e-14 * scale,
            max_relative = 1e-14
        ),
        "D not symmetric: {d}"
    );
    let bound = params
        .inertias()
        .iter()
        .fold(f64::INFINITY, |m, &v| m.min(v))
        / 4.0;
    let shifted = d - Matrix::<N>::identity() * (0.999 * bound);
    prop_assert!(
        shifted.cholesky().is_some(),
        "lambda_min(D) < min I / 4 = {bound}: D = {d}"
    );
    Ok(())
}

fn check_q0_free<const N: usize>(
    params: ChainParams<N>, q: Vector<N>, other_q0: f64,
) -> Result<(), TestCaseError> {
    let mut chain = PlanarChain::new(params);
    let (mut d, mut d_rot) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
    chain.mass_matrix(&q, &mut d);
    let mut q_rot = q;
    q_rot[0] = other_q0;
    chain.mass_matrix(&q_rot, &mut d_rot);
    // Only round-off of the absolute angles phi_k = q0 + … separates the two.
    let scale = spacearm_test_support::max_abs(&d);
    prop_assert!(
        relative_eq!(d, d_rot, epsilon = 1e-13 * scale, max_relative = 1e-13),
        "D depends on q0: {d} vs {d_rot}"
    );
    Ok(())
}

macro_rules! spd_for {
    ($($name:ident, $q0_name:ident: $n:literal;)*) => {
        proptest! {
            #![proptest_config(crate::common::config(128))]
            $(
                #[test]
                fn $name(params in crate::common::params::<$n>(), q in crate::common::angles::<$n>()) {
                    check_spd(params, q)?;
                }

                #[test]
                fn $q0_name(
                    params in crate::common::params::<$n>(),
                    q in crate::common::angles::<$n>(),
                    other_q0 in -10.0f64..10.0,
                ) {
                    check_q0_free(params, q, other_q0)?;
                }
            )*
        }
    };
}

spd_for! {
    spd_one_link, q0_free_one_link: 2;
    spd_two_links, q0_free_two_links: 3;
    spd_three_links, q0_free_three_links: 4;
    spd_four_links, q0_free_four_links: 5;
    spd_five_links, q0_free_five_links: 6;
}

/// The paper's robot, at the configurations where the arm is folded back on itself.
#[test]
fn paper_robot_spd_when_folded() {
    let params = ChainParams::paper();
    for q in [
        [0.0, 0.0, 0.0],
        [0.0, core::f64::consts::PI, 0.0],
        [1.0, 3.1, -3.1],
    ] {
        check_spd(params, Vector::<3>::from(q)).unwrap();
    }
}
