//! The adaptive laws and the NFTSM surface away from the special values where different
//! formulas agree, and the controller's torque limit, all against values written out here.
//!
//! - docs/SPEC.md §3.3 (paper eq. 23), per coordinate, one forward-Euler step of `Tc`:
//!   `psi_j += Tc nW b2 g2 |edot|^(g2-1) |s| omega_j(e, edot, s)` and
//!   `N_hat += Tc nN b2 g2 |edot|^(g2-1) s^2`. At `s = 1` the factors `|s|`, `s` and `s^2` all
//!   equal 1, so the existing hand-checked step (adaptive_laws.rs) cannot tell them apart; here
//!   `s = 0.3` (where `|s| != s^2`) and `s = -2` (where `|s| != s`, `s^2 != |s|`).
//! - docs/SPEC.md §3.2 (eq. 13): `s = e + b1 sig(e)^g1 + b2 sig(edot)^g2`, tested at `b1 != b2`
//!   (the paper's Fig. 3 variants run 0.5 and 2), so a swapped or dropped `b2` shows.
//! - docs/SPEC.md §3.1: `|tau_i| <= tau_max_i`, clipping each coordinate to its own limit and
//!   keeping its sign.
//!
//! Every expected value is computed in this file from those formulas (node values from the
//! Mexican hat / Gaussian written out below), never read back from the crate.

use crate::common::{paper_robot, sgn, sig};
use spacearm_control::{
    AnyController, CentreLevels, ComputedTorquePdConfig, ControlInput, Controller,
    ControllerConfig, MAX_LEVELS, NetworkParams, Nftsm, NftsmcConfig, NftsmcRbf, NftsmcRbfConfig,
    NftsmcWnn, NftsmcWnnConfig, PerCoordinate,
};
use spacearm_model::{Dynamics, Matrix, Vector};

const G1: f64 = 2.0;
const G2: f64 = 5.0 / 3.0;

/// eq. 13 with the given gains.
fn surface(b1: f64, b2: f64, e: f64, ed: f64) -> f64 {
    e + b1 * sig(e, G1) + b2 * sig(ed, G2)
}

/// `(e, edot)` of the three coordinates: with the paper's surface (b1 = b2 = 1), coordinate 0
/// has `s = sig(0.3^(3/5))^(5/3) = 0.3`, coordinate 1 `s = -(2^(3/5))^(5/3) = -2`, coordinate 2
/// `s = 0.2 + 0.04 - 0.5^(5/3) = -0.0749...`.
fn errors() -> [(f64, f64); 3] {
    [
        (0.0, 0.3f64.powf(0.6)),
        (0.0, -(2f64.powf(0.6))),
        (0.2, -0.5),
    ]
}

/// The controller input with `q_d = qdot_d = qddot_d = 0`, so `e = q` and `edot = qdot`.
fn input(errors: &[(f64, f64); 3]) -> ControlInput<3> {
    ControlInput {
        t: 0.0,
        q: Vector::<3>::from_fn(|i, _| errors[i].0),
        qdot: Vector::<3>::from_fn(|i, _| errors[i].1),
        q_d: Vector::zeros(),
        qdot_d: Vector::zeros(),
        qddot_d: Vector::zeros(),
    }
}

/// The 27 node values on the centres `{-1, 0, 1}^3` (node `j = 9 l0 + 3 l1 + l2`, `l0` for `e`,
/// `l1` for `edot`, `l2` for `s`), dilation 2, of the one-dimensional basis `f`.
fn nodes(f: impl Fn(f64) -> f64, x: [f64; 3]) -> Vec<f64> {
    let c = [-1.0, 0.0, 1.0];
    let mut out = Vec::new();
    for c0 in c {
        for c1 in c {
            for c2 in c {
                out.push(f((x[0] - c0) / 2.0) * f((x[1] - c1) / 2.0) * f((x[2] - c2) / 2.0));
            }
        }
    }
    out
}

fn mexican_hat(z: f64) -> f64 {
    (1.0 - z * z) * (-0.5 * z * z).exp()
}

fn gaussian(z: f64) -> f64 {
    (-0.5 * z * z).exp()
}

fn close(got: f64, expected: f64, what: &str) {
    assert!(
        (got - expected).abs() <= 1e-10 * expected.abs() + 1e-17,
        "{what}: {got} != {expected}"
    );
}

/// Checks one step of the weights and of `N_hat` against eq. 23, coordinate by coordinate.
fn check_step(
    weights: impl Fn(usize) -> Vec<f64>, n_hat: Vector<3>, f: &dyn Fn(f64) -> f64, b1: f64,
    b2: f64, tc: f64,
) {
    let (nw, nn) = (0.01, 0.01);
    for (i, &(e, ed)) in errors().iter().enumerate() {
        let s = surface(b1, b2, e, ed);
        let gain = b2 * G2 * ed.abs().powf(G2 - 1.0);
        let omega = nodes(f, [e, ed, s]);
        let w = weights(i);
        let w0 = [0.1, 0.2, 0.5][i];
        assert_eq!(w.len(), 27);
        for (j, (&wj, &oj)) in w.iter().zip(&omega).enumerate() {
            close(
                wj - w0,
                tc * nw * gain * s.abs() * oj,
                &format!("coordinate {i} (s = {s}), node {j}"),
            );
        }
        // N_hat = 20 + (a step of order 1e-5): compare the sum, to the round-off of 20.
        let expected = 20.0 + tc * nn * gain * s * s;
        assert!(
            (n_hat[i] - expected).abs() <= 1e-14,
            "N_hat of coordinate {i} (s = {s}): {} != {expected}",
            n_hat[i]
        );
    }
}

fn surface_config(b1: f64, b2: f64) -> Nftsm {
    Nftsm {
        b1,
        b2,
        ..Nftsm::default()
    }
}

#[test]
fn wnn_step_at_s_of_a_third_and_minus_two() {
    // The samples' s really are 0.3 and -2 (the point of the test).
    let [c0, c1, _] = errors();
    close(surface(1.0, 1.0, c0.0, c0.1), 0.3, "s of coordinate 0");
    close(surface(1.0, 1.0, c1.0, c1.1), -2.0, "s of coordinate 1");
    let tc = 0.01;
    // The paper's surface, and b1 = 0.5, b2 = 2 (b2 scales the drive b2 g2 |edot|^(g2-1)).
    for (b1, b2) in [(1.0, 1.0), (0.5, 2.0)] {
        let config = NftsmcWnnConfig {
            surface: surface_config(b1, b2),
            ..Default::default()
        };
        let mut c = NftsmcWnn::<3>::from_config(&config).unwrap();
        let mut tau = Vector::<3>::zeros();
        c.update(&input(&errors()), &mut paper_robot(), tc, &mut tau)
            .unwrap();
        let s = c.signals().s.unwrap();
        for (i, &(e, ed)) in errors().iter().enumerate() {
            close(s[i], surface(b1, b2, e, ed), "reported s");
        }
        check_step(
            |i| c.bound().weights(i).to_vec(),
            *c.gain().value(),
            &mexican_hat,
            b1,
            b2,
            tc,
        );
    }
}

#[test]
fn rbf_step_at_s_of_a_third_and_minus_two() {
    let tc = 0.01;
    for (b1, b2) in [(1.0, 1.0), (2.0, 0.5)] {
        let config = NftsmcRbfConfig {
            surface: surface_config(b1, b2),
            ..Default::default()
        };
        let mut c = NftsmcRbf::<3>::from_config(&config).unwrap();
        let mut tau = Vector::<3>::zeros();
        c.update(&input(&errors()), &mut paper_robot(), tc, &mut tau)
            .unwrap();
        check_step(
            |i| c.bound().weights(i).to_vec(),
            *c.gain().value(),
            &gaussian,
            b1,
            b2,
            tc,
        );
    }
}

/// docs/SPEC.md §3.2's NFTSMC torque, computed from the formula with gains `b1`, `b2`.
fn nftsmc_torque(b1: f64, b2: f64, x: &ControlInput<3>) -> Vector<3> {
    let mut plant = paper_robot();
    let mut d = Matrix::<3>::zeros();
    let mut h = Matrix::<3>::zeros();
    plant.mass_and_coriolis(&x.q, &x.qdot, &mut d, &mut h);
    let (a, eps, n) = ([1.0, 2.2, 2.8], 0.5, 20.0);
    let mut v = Vector::<3>::zeros();
    for i in 0..3 {
        let e = x.q[i] - x.q_d[i];
        let ed = x.qdot[i] - x.qdot_d[i];
        let s = surface(b1, b2, e, ed);
        let rho = a[0] + a[1] * e.abs() + a[2] * ed.abs();
        v[i] = x.qddot_d[i]
            - (1.0 / (b2 * G2)) * (1.0 + b1 * G1 * e.abs().powf(G1 - 1.0)) * sig(ed, 2.0 - G2)
            - (rho + eps) * sgn(s)
            - n * s;
    }
    d * v + h * x.qdot
}

#[test]
fn nftsm_surface_and_torque_with_unequal_b1_and_b2() {
    // Hand values of s at b1 = 0.5, b2 = 2 and e = 0.6, edot = -0.8 (g1 = 2, g2 = 5/3):
    //   s = 0.6 + 0.5 * 0.36 - 2 * 0.8^(5/3) = 0.78 - 2 * 0.689472... = -0.598944...
    // and with the gains swapped (b1 = 2, b2 = 0.5): 0.6 + 0.72 - 0.344736... = 0.975263...
    let x = ControlInput {
        t: 0.3,
        q: Vector::<3>::new(0.6, -1.2, 0.05),
        qdot: Vector::<3>::new(-0.8, 0.4, 1.7),
        q_d: Vector::<3>::new(0.0, 0.1, -0.2),
        qdot_d: Vector::<3>::new(0.0, -0.3, 0.2),
        qddot_d: Vector::<3>::new(0.5, -1.0, 0.25),
    };
    let p = 0.8f64.powf(5.0 / 3.0);
    for (b1, b2, s0) in [
        (0.5, 2.0, 0.6 + 0.5 * 0.36 - 2.0 * p),
        (2.0, 0.5, 0.6 + 2.0 * 0.36 - 0.5 * p),
    ] {
        let config = NftsmcConfig {
            surface: surface_config(b1, b2),
            ..Default::default()
        };
        let mut c = AnyController::<3>::new(&ControllerConfig::Nftsmc(config)).unwrap();
        let mut tau = Vector::<3>::zeros();
        c.update(&x, &mut paper_robot(), 1e-4, &mut tau).unwrap();
        let s = c.signals().s.unwrap();
        close(
            s[0],
            s0,
            &format!("s of coordinate 0 at b1 = {b1}, b2 = {b2}"),
        );
        for i in 0..3 {
            let e = x.q[i] - x.q_d[i];
            let ed = x.qdot[i] - x.qdot_d[i];
            close(s[i], surface(b1, b2, e, ed), &format!("s[{i}]"));
        }
        let expected = nftsmc_torque(b1, b2, &x);
        for i in 0..3 {
            assert!(
                (tau[i] - expected[i]).abs() <= 1e-10 * (1.0 + expected.amax()),
                "b1 = {b1}, b2 = {b2}: tau[{i}] = {}, expected {}",
                tau[i],
                expected[i]
            );
        }
    }
}

#[test]
fn the_controllers_torque_limit_clips_each_coordinate_to_its_own_limit_keeping_the_sign() {
    // Computed-torque PD (Kp = 25, Kd = 10) at q = qdot = 0, where H = 0 and D is docs/SPEC.md
    // §1.5's State 1. With q_d = [0.1, 0, -0.04] the error is e = [-0.1, 0, 0.04], so
    // v = -Kp e = [2.5, 0, -1] and tau = D v:
    //   tau0 = 2.5 * 43.54234042553191  - 4.819148936170213  = 104.03670212765957
    //   tau1 = 2.5 * 15.382978723404255 - 3.5425531914893615 = 34.91489361702128
    //   tau2 = 2.5 * 4.819148936170213  - 2.202127659574468  = 9.845744680851064
    // Limits [100, 50, 5]: coordinates 0 and 2 clip (to 100 and 5), coordinate 1 passes.
    let unclipped = [104.03670212765957, 34.91489361702128, 9.845744680851064];
    let config = ComputedTorquePdConfig {
        torque_limit: Some(PerCoordinate::from_slice(&[100.0, 50.0, 5.0]).unwrap()),
        ..Default::default()
    };
    let mut limited = AnyController::<3>::new(&ControllerConfig::ComputedTorquePd(config)).unwrap();
    let mut free = AnyController::<3>::new(&ControllerConfig::ComputedTorquePd(
        ComputedTorquePdConfig::default(),
    ))
    .unwrap();
    let mut plant = paper_robot();
    for (sign, clips) in [(1.0, 2), (-1.0, 4)] {
        let x = ControlInput {
            t: 0.0,
            q: Vector::zeros(),
            qdot: Vector::zeros(),
            q_d: sign * Vector::<3>::new(0.1, 0.0, -0.04),
            qdot_d: Vector::zeros(),
            qddot_d: Vector::zeros(),
        };
        let mut tau = Vector::<3>::zeros();
        free.update(&x, &mut plant, 1e-4, &mut tau).unwrap();
        for i in 0..3 {
            close(tau[i], sign * unclipped[i], &format!("unlimited tau[{i}]"));
        }
        limited.update(&x, &mut plant, 1e-4, &mut tau).unwrap();
        assert_eq!(tau[0], sign * 100.0);
        close(tau[1], sign * unclipped[1], "tau[1] under its limit");
        assert_eq!(tau[2], sign * 5.0);
        assert_eq!(
            limited.signals().torque_clips,
            clips,
            "two clipped coordinates per sample, counted"
        );
    }
}

/// The largest network, five levels per input (125 nodes), evenly and unevenly spaced: the
/// first sample's `rho_hat_i = psi_i(0) sum_j omega_j(x_i)` with every node written out here.
#[test]
fn five_level_networks_sum_all_125_nodes() {
    assert_eq!(MAX_LEVELS, 5);
    let x = input(&errors());
    for levels in [[-2.0, -1.0, 0.0, 1.0, 2.0], [-2.0, -0.5, 0.0, 1.0, 3.0]] {
        let config = NftsmcWnnConfig {
            wnn: NetworkParams {
                centres: CentreLevels::from_slice(&levels).unwrap(),
                ..NetworkParams::default()
            },
            ..Default::default()
        };
        let mut c = NftsmcWnn::<3>::from_config(&config).unwrap();
        let mut tau = Vector::<3>::zeros();
        c.update(&x, &mut paper_robot(), 0.01, &mut tau).unwrap();
        let rho_hat = c.signals().rho_hat.unwrap();
        for (i, &(e, ed)) in errors().iter().enumerate() {
            let s = surface(1.0, 1.0, e, ed);
            let mut sum = 0.0;
            let mut count = 0;
            for c0 in levels {
                for c1 in levels {
                    for c2 in levels {
                        let (z0, z1, z2) = ((e - c0) / 2.0, (ed - c1) / 2.0, (s - c2) / 2.0);
                        sum += mexican_hat(z0) * mexican_hat(z1) * mexican_hat(z2);
                        count += 1;
                    }
                }
            }
            assert_eq!(count, 125);
            close(
                rho_hat[i],
                [0.1, 0.2, 0.5][i] * sum,
                &format!("{levels:?}, coordinate {i}"),
            );
            assert_eq!(c.bound().weights(i).len(), 125);
        }
    }
}

/// docs/SPEC.md §3.4's leakage on the weights, over two steps at the same input: the first step
/// starts at `psi(0)`, where `- sigma (psi - psi(0))` vanishes, so only the second shows it:
/// `psi2_j = psi1_j + Tc nW g |s| omega_j - Tc sigma (psi1_j - psi(0))`.
#[test]
fn weight_leakage_pulls_back_towards_the_initial_weights() {
    let (tc, nw, sigma) = (0.01, 0.5, 40.0);
    let config = NftsmcWnnConfig {
        wnn: NetworkParams {
            learning_rate: nw,
            leakage: sigma,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut c = NftsmcWnn::<3>::from_config(&config).unwrap();
    let x = input(&errors());
    let mut tau = Vector::<3>::zeros();
    c.update(&x, &mut paper_robot(), tc, &mut tau).unwrap();
    c.update(&x, &mut paper_robot(), tc, &mut tau).unwrap();
    for (i, &(e, ed)) in errors().iter().enumerate() {
        let s = surface(1.0, 1.0, e, ed);
        let step = tc * nw * G2 * ed.abs().powf(G2 - 1.0) * s.abs();
        let w0 = [0.1, 0.2, 0.5][i];
        for (j, (&w, &o)) in c
            .bound()
            .weights(i)
            .iter()
            .zip(&nodes(mexican_hat, [e, ed, s]))
            .enumerate()
        {
            let w1 = w0 + step * o;
            let w2 = w1 + step * o - tc * sigma * (w1 - w0);
            close(w - w0, w2 - w0, &format!("coordinate {i}, node {j}"));
        }
    }
}

/// Projection bounds may coincide (`weight_max >= weight_min`): every weight is then pinned.
#[test]
fn equal_weight_bounds_pin_every_weight() {
    let config = NftsmcWnnConfig {
        wnn: NetworkParams {
            initial_weights: PerCoordinate::splat(0.3),
            weight_min: Some(0.3),
            weight_max: Some(0.3),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut c = NftsmcWnn::<3>::from_config(&config).unwrap();
    let mut tau = Vector::<3>::zeros();
    c.update(&input(&errors()), &mut paper_robot(), 0.01, &mut tau)
        .unwrap();
    for i in 0..3 {
        assert!(
            c.bound().weights(i).iter().all(|&w| w == 0.3),
            "coordinate {i}"
        );
    }
}
