//! The paper's control law (eq. 22, 24) reproduced term by term.
//!
//! Derivation. With `s = e + b1 sig(e)^g1 + b2 sig(edot)^g2` (eq. 13),
//! `sdot = (1 + b1 g1 |e|^(g1-1)) edot + b2 g2 |edot|^(g2-1) eddot` (eq. 14). With the exact model
//! (`D0 = D`, `H0 = H`, no disturbance) the plant gives `qddot = D^-1 (tau - H qdot)`, and the law
//!
//! ```text
//! tau = D0 [ qddot_d - (1/(b2 g2)) (1 + b1 g1 |e|^(g1-1)) sig(edot)^(2-g2)
//!            - (rho + eps) sign(s) - N s ] + H0 qdot
//! ```
//!
//! makes `eddot = -(1/(b2 g2)) (1 + b1 g1 |e|^(g1-1)) sig(edot)^(2-g2) - (rho + eps) sign(s) - N s`.
//! Multiplying by `b2 g2 |edot|^(g2-1)` turns the first term into `-(1 + b1 g1 |e|^(g1-1)) edot`
//! (since `|edot|^(g2-1) |edot|^(2-g2) sign(edot) = edot`), which cancels the drift, leaving
//!
//! ```text
//! sdot = b2 g2 |edot|^(g2-1) ( -(rho + eps) sign(s) - N s ).
//! ```
//!
//! Everything below is computed here from the formulas, independently of the crate's pieces; the
//! plant's acceleration comes from the model crate's forward dynamics.

use crate::common::{sgn, sig};
use approx::assert_relative_eq;
use proptest::prelude::*;
use spacearm_control::{
    AnyController, ControlInput, Controller, ControllerConfig, Nftsmc, NftsmcConfig, NftsmcWnn,
    NftsmcWnnConfig,
};
use spacearm_model::{ChainParams, Dynamics, Matrix, TwoLinkClosedForm, Vector, forward_dynamics};

const B1: f64 = 1.0;
const B2: f64 = 1.0;
const G1: f64 = 2.0;
const G2: f64 = 5.0 / 3.0;
const EPS: f64 = 0.5;
const N_GAIN: f64 = 20.0;
const A: [f64; 3] = [1.0, 2.2, 2.8];

fn input(v: &[f64; 15]) -> ControlInput<3> {
    let vec = |k: usize| Vector::<3>::new(v[k], v[k + 1], v[k + 2]);
    ControlInput {
        t: 0.0,
        q: vec(0),
        qdot: vec(3),
        q_d: vec(6),
        qdot_d: vec(9),
        qddot_d: vec(12),
    }
}

/// The docs/SPEC.md §3 torque for given `rho`, `N` (per coordinate), computed from the formula.
fn paper_torque(
    plant: &mut TwoLinkClosedForm, x: &ControlInput<3>, rho: &Vector<3>, n: &Vector<3>,
) -> Vector<3> {
    let mut d = Matrix::<3>::zeros();
    let mut h = Matrix::<3>::zeros();
    plant.mass_and_coriolis(&x.q, &x.qdot, &mut d, &mut h);
    let mut v = Vector::<3>::zeros();
    for i in 0..3 {
        let e = x.q[i] - x.q_d[i];
        let ed = x.qdot[i] - x.qdot_d[i];
        let s = e + B1 * sig(e, G1) + B2 * sig(ed, G2);
        v[i] = x.qddot_d[i]
            - (1.0 / (B2 * G2)) * (1.0 + B1 * G1 * e.abs().powf(G1 - 1.0)) * sig(ed, 2.0 - G2)
            - (rho[i] + EPS) * sgn(s)
            - n[i] * s;
    }
    d * v + h * x.qdot
}

/// Checks `sdot = b2 g2 |edot|^(g2-1) (-(rho + eps) sign(s) - N s)` for the plant driven by `tau`.
fn check_sdot(
    plant: &mut TwoLinkClosedForm, x: &ControlInput<3>, tau: &Vector<3>, rho: &Vector<3>,
    n: &Vector<3>,
) {
    let mut qddot = Vector::<3>::zeros();
    forward_dynamics(plant, &x.q, &x.qdot, tau, &mut qddot).unwrap();
    for i in 0..3 {
        let e = x.q[i] - x.q_d[i];
        let ed = x.qdot[i] - x.qdot_d[i];
        let edd = qddot[i] - x.qddot_d[i];
        let s = e + B1 * sig(e, G1) + B2 * sig(ed, G2);
        let drift = (1.0 + B1 * G1 * e.abs().powf(G1 - 1.0)) * ed;
        let gain = B2 * G2 * ed.abs().powf(G2 - 1.0);
        let sdot = drift + gain * edd;
        let expected = gain * (-(rho[i] + EPS) * sgn(s) - n[i] * s);
        // Round-off scale: the largest term that cancelled.
        let scale = 1.0 + drift.abs() + (gain * edd).abs();
        assert!(
            (sdot - expected).abs() <= 1e-11 * scale,
            "coordinate {i}: sdot = {sdot}, expected {expected} (scale {scale})"
        );
    }
}

fn state() -> impl Strategy<Value = [f64; 15]> {
    // q, qdot, q_d, qdot_d, qddot_d within a few rad, rad/s, rad/s².
    prop::array::uniform15(-3.0f64..3.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn nftsmc_torque_and_sdot_term_by_term(v in state()) {
        let mut plant = TwoLinkClosedForm::new(ChainParams::paper());
        let x = input(&v);
        let mut c = Nftsmc::<3>::from_config(&NftsmcConfig::default()).unwrap();
        let mut tau = Vector::<3>::zeros();
        c.update(&x, &mut plant, 1e-4, &mut tau).unwrap();
        let e = x.q - x.q_d;
        let ed = x.qdot - x.qdot_d;
        let rho = Vector::<3>::from_fn(|i, _| A[0] + A[1] * e[i].abs() + A[2] * ed[i].abs());
        let n = Vector::<3>::repeat(N_GAIN);
        let expected = paper_torque(&mut plant, &x, &rho, &n);
        for i in 0..3 {
            assert_relative_eq!(tau[i], expected[i], epsilon = 1e-10 * (1.0 + expected.amax()));
        }
        let sig = c.signals();
        assert_eq!(sig.rho_hat.unwrap(), rho);
        assert_eq!(sig.n_hat.unwrap(), n);
        check_sdot(&mut plant, &x, &tau, &rho, &n);
    }

    #[test]
    fn nftsmc_wnn_torque_and_sdot_term_by_term(v in state()) {
        let mut plant = TwoLinkClosedForm::new(ChainParams::paper());
        let x = input(&v);
        let mut c = NftsmcWnn::<3>::from_config(&NftsmcWnnConfig::default()).unwrap();
        let mut tau = Vector::<3>::zeros();
        c.update(&x, &mut plant, 1e-4, &mut tau).unwrap();
        // rho_hat_i = psi_i(0)^T omega(x_i), with all 27 nodes written out here.
        let mh = |z: f64| (1.0 - z * z) * (-0.5 * z * z).exp();
        let mut rho = Vector::<3>::zeros();
        for i in 0..3 {
            let e = x.q[i] - x.q_d[i];
            let ed = x.qdot[i] - x.qdot_d[i];
            let s = e + B1 * sig(e, G1) + B2 * sig(ed, G2);
            let mut sum = 0.0;
            for c0 in [-1.0, 0.0, 1.0] {
                for c1 in [-1.0, 0.0, 1.0] {
                    for c2 in [-1.0, 0.0, 1.0] {
                        sum += mh((e - c0) / 2.0) * mh((ed - c1) / 2.0) * mh((s - c2) / 2.0);
                    }
                }
            }
            rho[i] = [0.1, 0.2, 0.5][i] * sum;
        }
        let sig = c.signals();
        let rho_hat = sig.rho_hat.unwrap();
        for i in 0..3 {
            assert_relative_eq!(rho_hat[i], rho[i], epsilon = 1e-13);
        }
        let n = Vector::<3>::repeat(20.0);
        assert_eq!(sig.n_hat.unwrap(), n);
        let expected = paper_torque(&mut plant, &x, &rho, &n);
        for i in 0..3 {
            assert_relative_eq!(tau[i], expected[i], epsilon = 1e-10 * (1.0 + expected.amax()));
        }
        check_sdot(&mut plant, &x, &tau, &rho, &n);
    }
}

/// The same identity holds at every sample of a closed-loop run, with the adaptive `rho_hat`,
/// `N_hat` the controller reports, for both network controllers.
#[test]
fn sdot_identity_along_a_run_with_adaptive_gains() {
    let mut plant = TwoLinkClosedForm::new(ChainParams::paper());
    for kind in ["nftsmc_wnn", "nftsmc_rbf"] {
        let mut c = AnyController::<3>::new(&ControllerConfig::default_for(kind).unwrap()).unwrap();
        let mut q = Vector::<3>::new(2.0, 2.0, 2.0);
        let mut qdot = Vector::<3>::zeros();
        let h = 1e-3;
        for k in 0..3000 {
            let t = k as f64 * h;
            let x = ControlInput {
                t,
                q,
                qdot,
                q_d: Vector::<3>::new(0.2 * t.cos(), 0.1 * t.sin(), 0.0),
                qdot_d: Vector::<3>::new(-0.2 * t.sin(), 0.1 * t.cos(), 0.0),
                qddot_d: Vector::<3>::new(-0.2 * t.cos(), -0.1 * t.sin(), 0.0),
            };
            let mut tau = Vector::<3>::zeros();
            c.update(&x, &mut plant, h, &mut tau).unwrap();
            let sig = c.signals();
            check_sdot(
                &mut plant,
                &x,
                &tau,
                &sig.rho_hat.unwrap(),
                &sig.n_hat.unwrap(),
            );
            // Semi-implicit Euler is enough to move the state around.
            let mut a = Vector::<3>::zeros();
            forward_dynamics(&mut plant, &q, &qdot, &tau, &mut a).unwrap();
            qdot += h * a;
            q += h * qdot;
        }
        // The gains did adapt.
        assert!(c.signals().n_hat.unwrap()[0] > 20.0, "{kind}");
    }
}
