//! `H(q, qdot)` is the Christoffel form of `D(q)` (docs/SPEC.md §1), so `Ddot - 2H` is skew-symmetric,
//! for 1…5 links, with `D`'s derivatives taken by central finite differences inside the test.
//!
//! Derivation. With `H_kj = sum_i 1/2 (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) qdot_i`,
//! `(H + H^T)_kj = sum_i dD_kj/dq_i qdot_i = Ddot_kj` (the last two terms cancel against their
//! transposes), hence `(Ddot - 2H) + (Ddot - 2H)^T = 2 Ddot - 2 (H + H^T) = 0`.
//! The skew test alone cannot tell `H` from `H^T`, so a second test checks `H` entry by entry
//! against the Christoffel sum built from finite-difference `dD/dq_i`.
//!
//! Tolerance. Every entry of `D` is a sum of terms `W_kl cos(phi_k - phi_l)` plus constants
//! (chain.rs), so with `S = sum_kl |W_kl|` the third derivative of an entry along a direction
//! in which `phi_k - phi_l` moves at rate at most `r` is at most `S r^3`. A central difference
//! with step `h` then errs by at most `h^2 S r^3 / 6` (truncation) plus `c eps S / h` (round-off
//! of the two evaluations, `c = 4 N^2` is generous), and the test asserts twice that total.

use proptest::prelude::*;
use spacearm_model::{ChainParams, Dynamics, Matrix, PlanarChain, Vector};

/// `sum_kl |W_kl| + sum_k I_k`: bounds every entry of `D` and each of its derivatives' prefactors.
fn coefficient_scale<const N: usize>(chain: &PlanarChain<N>) -> f64 {
    chain.coupling().iter().map(|w| w.abs()).sum::<f64>()
        + chain.params().inertias().iter().sum::<f64>()
}

fn mass<const N: usize>(chain: &mut PlanarChain<N>, q: &Vector<N>) -> Matrix<N> {
    let mut d = Matrix::<N>::zeros();
    chain.mass_matrix(q, &mut d);
    d
}

/// Central-difference error bound for a step `h` along a direction of rate `r` (see module doc).
fn fd_error_bound<const N: usize>(scale: f64, h: f64, r: f64) -> f64 {
    let round_off = 4.0 * (N * N) as f64 * f64::EPSILON * scale / h;
    h * h * scale * r.powi(3) / 6.0 + round_off
}

fn check_skew<const N: usize>(
    params: ChainParams<N>, q: Vector<N>, qdot: Vector<N>,
) -> Result<(), TestCaseError> {
    let mut chain = PlanarChain::new(params);
    let scale = coefficient_scale(&chain);
    // Along qdot, phi_k - phi_l moves at rate <= 2 |qdot|_1.
    let r = 2.0 * qdot.lp_norm(1);
    let h = 1e-4 / r.max(1.0);
    let ddot = (mass(&mut chain, &(q + h * qdot)) - mass(&mut chain, &(q - h * qdot))) / (2.0 * h);
    let mut hm = Matrix::<N>::zeros();
    chain.coriolis_matrix(&q, &qdot, &mut hm);
    let n = ddot - 2.0 * hm;
    let sym = n + n.transpose();
    let tol = 2.0 * (2.0 * fd_error_bound::<N>(scale, h, r) + 8.0 * f64::EPSILON * scale * r);
    let worst = spacearm_test_support::max_abs(&sym);
    prop_assert!(
        worst <= tol,
        "Ddot - 2H not skew: max |N + N^T| = {worst:e} > {tol:e}\nN = {n}"
    );
    Ok(())
}

fn check_christoffel<const N: usize>(
    params: ChainParams<N>, q: Vector<N>, qdot: Vector<N>,
) -> Result<(), TestCaseError> {
    let mut chain = PlanarChain::new(params);
    let scale = coefficient_scale(&chain);
    // Along a coordinate axis, phi_k - phi_l moves at rate <= 1.
    let h = 1e-4;
    let partial: [Matrix<N>; N] = core::array::from_fn(|i| {
        let mut step = Vector::<N>::zeros();
        step[i] = h;
        (mass(&mut chain, &(q + step)) - mass(&mut chain, &(q - step))) / (2.0 * h)
    });
    let mut expected = Matrix::<N>::zeros();
    for k in 0..N {
        for j in 0..N {
            expected[(k, j)] = (0..N)
                .map(|i| {
                    0.5 * (partial[i][(k, j)] + partial[j][(k, i)] - partial[k][(i, j)]) * qdot[i]
                })
                .sum();
        }
    }
    let mut hm = Matrix::<N>::zeros();
    chain.coriolis_matrix(&q, &qdot, &mut hm);
    // Each H entry sums three derivative errors per |qdot_i|, halved.
    let tol = 2.0 * 1.5 * fd_error_bound::<N>(scale, h, 1.0) * qdot.lp_norm(1)
        + 8.0 * f64::EPSILON * scale * qdot.lp_norm(1);
    let worst = spacearm_test_support::max_abs(&(hm - expected));
    prop_assert!(
        worst <= tol,
        "H differs from the Christoffel form of D by {worst:e} > {tol:e}\nH = {hm}\nexpected = {expected}"
    );
    Ok(())
}

macro_rules! christoffel_for {
    ($($skew:ident, $form:ident: $n:literal;)*) => {
        proptest! {
            #![proptest_config(crate::common::config(64))]
            $(
                #[test]
                fn $skew(
                    params in crate::common::params::<$n>(),
                    q in crate::common::angles::<$n>(),
                    qdot in crate::common::rates::<$n>(),
                ) {
                    check_skew(params, q, qdot)?;
                }

                #[test]
                fn $form(
                    params in crate::common::params::<$n>(),
                    q in crate::common::angles::<$n>(),
                    qdot in crate::common::rates::<$n>(),
                ) {
                    check_christoffel(params, q, qdot)?;
                }
            )*
        }
    };
}

christoffel_for! {
    skew_one_link, christoffel_form_one_link: 2;
    skew_two_links, christoffel_form_two_links: 3;
    skew_three_links, christoffel_form_three_links: 4;
    skew_four_links, christoffel_form_four_links: 5;
    skew_five_links, christoffel_form_five_links: 6;
}
