//! The `Dynamics` trait's own code: its default methods, the forwarding impl for `&M`, and the
//! paper's nominal model `ScaledModel` (`D0 = kappa D`, `H0 = kappa H`, docs/SPEC.md §2).
//!
//! Expected values come from a hand-made model whose matrices are written out below, and, for
//! the forwarding and the scaling, from the unwrapped model itself (the code under test is only
//! the wrapper).

use spacearm_model::{
    ChainParams, Dynamics, Matrix, ModelError, PlanarChain, ScaledModel, TwoLinkClosedForm, Vector,
};

/// A model that implements only the two required methods, so that `mass_and_coriolis` and
/// `acceleration` are the trait's defaults:
/// `D(q) = [[2 + cos q1, 0.5], [0.5, 1]]` (positive definite for every `q`),
/// `H(q, qdot) = [[-qdot1 sin q1, 0], [0.5 qdot0 sin q1, 0]]`, or a `D` that is not positive
/// definite when `broken`.
struct HandModel {
    broken: bool,
}

impl Dynamics<2> for HandModel {
    fn mass_matrix(&mut self, q: &Vector<2>, d: &mut Matrix<2>) {
        let d00 = if self.broken { -1.0 } else { 2.0 + q[1].cos() };
        *d = Matrix::<2>::new(d00, 0.5, 0.5, 1.0);
    }
    fn coriolis_matrix(&mut self, q: &Vector<2>, qdot: &Vector<2>, h: &mut Matrix<2>) {
        let s = q[1].sin();
        *h = Matrix::<2>::new(-qdot[1] * s, 0.0, 0.5 * qdot[0] * s, 0.0);
    }
}

fn two_link() -> TwoLinkClosedForm {
    TwoLinkClosedForm::new(ChainParams::<3>::paper())
}

#[test]
fn the_default_mass_and_coriolis_writes_both_matrices() {
    let mut model = HandModel { broken: false };
    let (q, qdot) = (Vector::<2>::new(0.3, 1.1), Vector::<2>::new(-0.7, 2.0));
    let (mut d, mut h) = (Matrix::<2>::zeros(), Matrix::<2>::zeros());
    model.mass_and_coriolis(&q, &qdot, &mut d, &mut h);
    let (c, s) = (1.1f64.cos(), 1.1f64.sin());
    assert_eq!(d, Matrix::<2>::new(2.0 + c, 0.5, 0.5, 1.0));
    assert_eq!(h, Matrix::<2>::new(-2.0 * s, 0.0, 0.5 * -0.7 * s, 0.0));
}

#[test]
fn the_default_acceleration_solves_d_qddot_equals_tau_minus_h_qdot() {
    let mut model = HandModel { broken: false };
    let (q, qdot) = (Vector::<2>::new(0.3, 1.1), Vector::<2>::new(-0.7, 2.0));
    let tau = Vector::<2>::new(1.5, -0.25);
    let mut qddot = Vector::<2>::zeros();
    model.acceleration(&q, &qdot, &tau, &mut qddot).unwrap();
    // The 2x2 system by Cramer's rule.
    let (c, s) = (1.1f64.cos(), 1.1f64.sin());
    let (a, b, dd) = (2.0 + c, 0.5, 1.0);
    let rhs = [1.5 - (-2.0 * s) * -0.7, -0.25 - 0.5 * -0.7 * s * -0.7];
    let det = a * dd - b * b;
    let want = [
        (rhs[0] * dd - b * rhs[1]) / det,
        (a * rhs[1] - b * rhs[0]) / det,
    ];
    for i in 0..2 {
        assert!(
            (qddot[i] - want[i]).abs() <= 1e-14,
            "qddot[{i}] = {}, by hand {}",
            qddot[i],
            want[i]
        );
    }
    // A matrix that is not positive definite is refused and `qddot` left as it was.
    let mut broken = HandModel { broken: true };
    let before = qddot;
    let err = broken
        .acceleration(&q, &qdot, &tau, &mut qddot)
        .unwrap_err();
    assert!(matches!(err, ModelError::NotPositiveDefinite), "{err:?}");
    assert_eq!(qddot, before);
}

#[test]
fn a_reference_to_a_model_is_the_model() {
    fn check<const N: usize, M: Dynamics<N>>(model: &mut M, q: Vector<N>, qdot: Vector<N>) {
        let tau = Vector::<N>::from_fn(|i, _| 0.5 - i as f64);
        let (mut d, mut h) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        let (mut d_ref, mut h_ref) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        model.mass_matrix(&q, &mut d);
        Dynamics::mass_matrix(&mut &mut *model, &q, &mut d_ref);
        assert_eq!(d_ref, d);
        assert_ne!(d, Matrix::<N>::zeros());
        model.coriolis_matrix(&q, &qdot, &mut h);
        Dynamics::coriolis_matrix(&mut &mut *model, &q, &qdot, &mut h_ref);
        assert_eq!(h_ref, h);
        assert_ne!(h, Matrix::<N>::zeros());
        let (mut d2, mut h2) = (Matrix::<N>::zeros(), Matrix::<N>::zeros());
        Dynamics::mass_and_coriolis(&mut &mut *model, &q, &qdot, &mut d2, &mut h2);
        assert_eq!((d2, h2), (d, h));
        let (mut a, mut a_ref) = (Vector::<N>::zeros(), Vector::<N>::zeros());
        model.acceleration(&q, &qdot, &tau, &mut a).unwrap();
        Dynamics::acceleration(&mut &mut *model, &q, &qdot, &tau, &mut a_ref).unwrap();
        assert_eq!(a_ref, a);
        assert_ne!(a, Vector::<N>::zeros());
    }
    check(
        &mut two_link(),
        Vector::<3>::new(0.1, 0.8, -0.6),
        Vector::<3>::new(0.3, -1.0, 0.7),
    );
    let mut chain = PlanarChain::new(ChainParams::<3>::paper());
    check(
        &mut chain,
        Vector::<3>::new(0.1, 0.8, -0.6),
        Vector::<3>::new(0.3, -1.0, 0.7),
    );
    // The forwarding passes failures through: a broken model refused by reference too.
    let mut broken = HandModel { broken: true };
    let mut by_ref = &mut broken;
    let mut qddot = Vector::<2>::new(7.0, 8.0);
    let err = Dynamics::acceleration(
        &mut by_ref,
        &Vector::<2>::zeros(),
        &Vector::<2>::zeros(),
        &Vector::<2>::zeros(),
        &mut qddot,
    )
    .unwrap_err();
    assert!(matches!(err, ModelError::NotPositiveDefinite), "{err:?}");
    assert_eq!(qddot, Vector::<2>::new(7.0, 8.0));
}

#[test]
fn the_scaled_model_is_kappa_times_the_model_in_every_entry_point() {
    let mut exact = two_link();
    let mut nominal = ScaledModel {
        model: two_link(),
        kappa: 0.8,
    };
    let (q, qdot) = (
        Vector::<3>::new(0.2, -0.9, 1.4),
        Vector::<3>::new(-0.5, 0.6, 1.2),
    );
    let (mut d, mut h) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    exact.mass_and_coriolis(&q, &qdot, &mut d, &mut h);
    let (want_d, want_h) = (d * 0.8, h * 0.8);

    let (mut d0, mut h0) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    nominal.mass_matrix(&q, &mut d0);
    assert_eq!(d0, want_d);
    nominal.coriolis_matrix(&q, &qdot, &mut h0);
    assert_eq!(h0, want_h);
    let (mut d1, mut h1) = (Matrix::<3>::zeros(), Matrix::<3>::zeros());
    nominal.mass_and_coriolis(&q, &qdot, &mut d1, &mut h1);
    assert_eq!((d1, h1), (want_d, want_h));
    // The bias of a model without a route of its own is `(kappa H) qdot`, bit for bit the
    // product the controllers formed before they asked for the bias alone.
    assert!(!nominal.direct_bias());
    let mut b0 = Vector::<3>::zeros();
    nominal.mass_and_bias(&q, &qdot, &mut d1, &mut b0);
    assert_eq!((d1, b0), (want_d, want_h * qdot));
    assert_ne!(
        b0,
        (h * qdot) * 0.8,
        "the two orders differ in the last bit here"
    );
    // The default route on the model itself, and through a `&mut` reference: `H qdot`.
    let (mut d2, mut b2) = (Matrix::<3>::zeros(), Vector::<3>::zeros());
    exact.mass_and_bias(&q, &qdot, &mut d2, &mut b2);
    assert_eq!((d2, b2), (d, h * qdot));
    let by_ref = &mut exact;
    assert!(!Dynamics::<3>::direct_bias(&by_ref));
    let (mut d3, mut b3) = (Matrix::<3>::zeros(), Vector::<3>::zeros());
    Dynamics::<3>::mass_and_bias(&mut &mut *by_ref, &q, &qdot, &mut d3, &mut b3);
    assert_eq!((d3, b3), (d, h * qdot));

    // Scaling D and H by kappa leaves the accelerations unchanged under kappa tau.
    let tau = Vector::<3>::new(2.0, -1.0, 0.5);
    let (mut a, mut a0) = (Vector::<3>::zeros(), Vector::<3>::zeros());
    exact.acceleration(&q, &qdot, &tau, &mut a).unwrap();
    nominal
        .acceleration(&q, &qdot, &(tau * 0.8), &mut a0)
        .unwrap();
    assert!((a - a0).amax() <= 1e-12 * a.amax(), "{a} against {a0}");
}
