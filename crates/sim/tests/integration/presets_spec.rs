//! The paper's presets against docs/SPEC.md, number by number. Every expected value below is
//! typed in from SPEC (the section is cited at each), never read from the presets module: the
//! robot of §1.5 (Table 1), the nominal model's `kappa` of §2.1, the disturbance of §2.2, the
//! reference of §2.3, the initial states of §2.5 and §6 (Case 2), the controller values of
//! §3.2–3.8, the timing of §4 and §6 (`T = 20 s`, `Tc = 1e-4 s`), the metric settings of §5 and
//! the Fig. 3 variants of §6.

use spacearm_control::{ControllerConfig, Nftsm, PerCoordinate, RateLaw, StateBound, Vector};
use spacearm_sim::presets::preset;
use spacearm_sim::scenario::{CheckedController, CheckedScenario};
use spacearm_sim::{Disturbance, ReferenceSignal};

fn checked(name: &str) -> CheckedScenario {
    preset(name)
        .unwrap_or_else(|| panic!("preset {name}"))
        .validate()
        .unwrap_or_else(|e| panic!("preset {name}: {e}"))
}

fn per(v: &PerCoordinate) -> [f64; 3] {
    v.resolve::<3>("test", "value").unwrap()
}

/// SPEC §3.2: `b1 = b2 = 1`, `g1 = 2`, `g2 = 5/3`.
fn assert_paper_surface(s: &Nftsm, what: &str) {
    assert_eq!(
        (s.b1, s.b2, s.g1, s.g2),
        (1.0, 1.0, 2.0, 5.0 / 3.0),
        "{what}"
    );
}

/// SPEC §3.2: `(a0, a1, a2) = (1, 2.2, 2.8)`.
fn assert_paper_bound(b: &StateBound, what: &str) {
    assert_eq!((b.a0, b.a1, b.a2), (1.0, 2.2, 2.8), "{what}");
}

/// SPEC §3.2's NFTSMC: the surface and bound above, `eps = 0.5`, `N = 20`, no torque limit.
fn assert_paper_nftsmc(c: &ControllerConfig, what: &str) {
    let ControllerConfig::Nftsmc(c) = c else {
        panic!("{what}: not an NFTSMC: {c:?}")
    };
    assert_paper_surface(&c.surface, what);
    assert_paper_bound(&c.bound, what);
    assert_eq!(c.reaching.eps, 0.5, "{what}: eps");
    assert_eq!(per(&c.reaching.n_gain), [20.0; 3], "{what}: N");
    assert_eq!(c.torque_limit, None, "{what}: torque limit");
}

/// SPEC §3.3 (Table 5): 27 nodes on `{-1, 0, 1}^3`, dilation 2, `nW = 0.01`, initial weights
/// `[0.1, 0.2, 0.5]` per coordinate, `N_hat(0) = 20`, `nN = 0.01`; §3.4: every option off.
fn assert_paper_network(n: &spacearm_control::NetworkParams, what: &str) {
    assert_eq!(n.centres.as_slice(), [-1.0, 0.0, 1.0], "{what}: centres");
    assert_eq!(n.dilation, 2.0, "{what}: dilation");
    assert_eq!(n.learning_rate, 0.01, "{what}: nW");
    assert_eq!(per(&n.initial_weights), [0.1, 0.2, 0.5], "{what}: psi(0)");
    assert_eq!(per(&n.n_hat_initial), [20.0; 3], "{what}: N_hat(0)");
    assert_eq!(n.n_learning_rate, 0.01, "{what}: nN");
    assert_eq!((n.leakage, n.n_leakage), (0.0, 0.0), "{what}: leakage off");
    assert_eq!(
        (n.weight_min, n.weight_max),
        (None, None),
        "{what}: projection off"
    );
    assert_eq!(
        (n.n_hat_min, n.n_hat_max),
        (None, None),
        "{what}: projection off"
    );
    assert_eq!(n.rho_min, None, "{what}: no floor");
    assert!(!n.freeze_when_saturated, "{what}: anti-windup off");
}

/// What every planar preset of the paper's study shares (SPEC §6: "the robot of §1.5, the
/// reference of §2.3, `q(0)` of §2.5, the controller values of §3, and `T = 20 s`").
fn assert_common(s: &CheckedScenario, kappa: f64, disturbed: bool) {
    let name = s.name().to_string();
    // §1.5, Table 1.
    let robot = s.robot().planar().expect("a planar robot");
    assert_eq!(robot.lengths, [1.0, 1.0, 1.0], "{name}: L0, L1, L2");
    assert_eq!(robot.com_offsets, [0.0, 0.5, 0.5], "{name}: Lc1, Lc2");
    assert_eq!(robot.masses, [40.0, 4.0, 3.0], "{name}: m");
    assert_eq!(robot.inertias, [16.67, 1.5, 1.5], "{name}: I");
    // §2.1: D0 = kappa D with the same robot.
    assert_eq!(s.nominal().kappa, kappa, "{name}: kappa");
    assert_eq!(
        s.nominal().planar(),
        Some(robot),
        "{name}: the nominal robot"
    );
    // §2.2: tau_d = [0.5 sin t + 0.5 sin w, 0.5 cos t - 0.5 sin w, 0.5 cos t - 0.5 cos w],
    // w = 200 pi t, in Cases 3 and 4; none in Cases 1 and 2.
    for t in [0.0, 0.00125, 0.0031, 0.7, 3.3, 17.77] {
        let mut d = Vector::<3>::zeros();
        s.disturbance().torque(t, &mut d);
        let w = 200.0 * std::f64::consts::PI * t;
        let expected = if disturbed {
            Vector::<3>::new(
                0.5 * t.sin() + 0.5 * w.sin(),
                0.5 * t.cos() - 0.5 * w.sin(),
                0.5 * t.cos() - 0.5 * w.cos(),
            )
        } else {
            Vector::zeros()
        };
        assert!(
            (d - expected).amax() <= 1e-12,
            "{name}: tau_d({t}) = {d:?}, expected {expected:?}"
        );
    }
    // §2.3, the literal reading: q_d(0) = [0.2, 2.6, 1.3], qdot_d(0) = [0, -2, 0], settling to
    // [1.25, 1.35, 0.55]; at t = 1, q_d1 = 27/20 + e^-1 + 1/4 e^-4.
    let (mut q, mut qd, mut qdd) = (Vector::zeros(), Vector::zeros(), Vector::zeros());
    ReferenceSignal::<3>::evaluate(s.reference(), 0.0, &mut q, &mut qd, &mut qdd);
    assert!(
        (q - Vector::<3>::new(0.2, 2.6, 1.3)).amax() < 1e-14,
        "{name}: q_d(0) = {q:?}"
    );
    assert!(
        (qd - Vector::<3>::new(0.0, -2.0, 0.0)).amax() < 1e-14,
        "{name}: qdot_d(0)"
    );
    ReferenceSignal::<3>::evaluate(s.reference(), 1.0, &mut q, &mut qd, &mut qdd);
    let e1 = (-1f64).exp();
    let e4 = (-4f64).exp();
    assert!(
        (q[1] - (1.35 + e1 + 0.25 * e4)).abs() < 1e-14,
        "{name}: q_d1(1)"
    );
    assert!(
        (qdd[2] - (e1 - 4.0 * e4)).abs() < 1e-13,
        "{name}: qddot_d2(1)"
    );
    ReferenceSignal::<3>::evaluate(s.reference(), 60.0, &mut q, &mut qd, &mut qdd);
    assert!(
        (q - Vector::<3>::new(1.25, 1.35, 0.55)).amax() < 1e-12,
        "{name}: settles"
    );
    // §6: T = 20 s; §4: Tc = 1e-4 s (the presets integrate by RK4 at dt = Tc); no limits.
    let sim = s.sim();
    assert_eq!(
        (sim.duration, sim.dt, sim.control_period),
        (20.0, 1e-4, 1e-4),
        "{name}: timing"
    );
    assert_eq!(sim.torque_limit, None, "{name}: no actuator limits");
    // §5: delta = 1e-3 rad, window [5 s, T].
    let m = s.metrics();
    assert_eq!(
        (m.delta, m.window_start, m.window_end),
        (1e-3, 5.0, 20.0),
        "{name}: metric settings"
    );
}

/// §2.5: `q(0) = [2, 2, 2]` rad at rest, unless Case 2 says otherwise.
fn assert_initial(c: &CheckedController, q: f64) {
    assert_eq!(c.q0, [q; 3], "{}: q(0)", c.label);
    assert_eq!(c.qdot0, [0.0; 3], "{}: qdot(0)", c.label);
}

fn labels(s: &CheckedScenario) -> Vec<&str> {
    s.controllers().iter().map(|c| c.label.as_str()).collect()
}

#[test]
fn case1_is_nftsmc_against_the_nonsingular_tsmc_with_the_exact_model() {
    let s = checked("case1");
    assert_common(&s, 1.0, false);
    assert_eq!(labels(&s), ["NFTSMC", "TSMC"]);
    let c = s.controllers();
    assert_paper_nftsmc(&c[0].controller, "case1 NFTSMC");
    // §3.8: Case 1's TSMC is the nonsingular TSMC with beta = 1, p/q = 5/3, eta = 0.5, on the
    // bound of §3.2.
    let ControllerConfig::NonsingularTsmc(t) = &c[1].controller else {
        panic!("case1 TSMC: {:?}", c[1].controller)
    };
    assert_eq!((t.surface.beta, t.surface.exponent), (1.0, 5.0 / 3.0));
    let RateLaw::Constant(rate) = &t.reaching else {
        panic!("case1 TSMC: a constant rate, {:?}", t.reaching)
    };
    assert_eq!(rate.eps, 0.5, "eta");
    assert_paper_bound(&t.bound, "case1 TSMC");
    for c in c {
        assert_initial(c, 2.0);
    }
}

#[test]
fn case1_hosmc_uses_the_super_twisting_gains_of_spec() {
    let s = checked("case1-hosmc");
    assert_common(&s, 1.0, false);
    assert_eq!(labels(&s), ["NFTSMC", "HOSMC"]);
    let c = s.controllers();
    assert_paper_nftsmc(&c[0].controller, "case1-hosmc NFTSMC");
    // §3.7: k1 = 10, k2 = 20 on the same surface.
    let ControllerConfig::Hosmc(h) = &c[1].controller else {
        panic!("HOSMC: {:?}", c[1].controller)
    };
    assert_paper_surface(&h.surface, "HOSMC");
    assert_eq!((h.reaching.k1, h.reaching.k2), (10.0, 20.0));
    for c in c {
        assert_initial(c, 2.0);
    }
}

#[test]
fn case1_params_runs_the_paper_values_and_the_six_fig3_variants() {
    // §6 [choice]: the paper's values and six variants, each changing one thing: g2 = 1.3,
    // g2 = 1.9, N = 5, N = 50, b1 = b2 = 0.5, b1 = b2 = 2.
    let s = checked("case1-params");
    assert_common(&s, 1.0, false);
    let c = s.controllers();
    assert_eq!(c.len(), 7);
    assert_paper_nftsmc(&c[0].controller, "case1-params paper");
    // (g2, N, b1, b2) of each variant; everything else is the paper's.
    let expected = [
        (1.3, 20.0, 1.0, 1.0),
        (1.9, 20.0, 1.0, 1.0),
        (5.0 / 3.0, 5.0, 1.0, 1.0),
        (5.0 / 3.0, 50.0, 1.0, 1.0),
        (5.0 / 3.0, 20.0, 0.5, 0.5),
        (5.0 / 3.0, 20.0, 2.0, 2.0),
    ];
    for (entry, (g2, n, b1, b2)) in c[1..].iter().zip(expected) {
        let ControllerConfig::Nftsmc(v) = &entry.controller else {
            panic!("{}: {:?}", entry.label, entry.controller)
        };
        let what = entry.label.as_str();
        assert_eq!(
            (v.surface.b1, v.surface.b2, v.surface.g1, v.surface.g2),
            (b1, b2, 2.0, g2),
            "{what}: surface"
        );
        assert_eq!(per(&v.reaching.n_gain), [n; 3], "{what}: N");
        assert_eq!(v.reaching.eps, 0.5, "{what}: eps");
        assert_paper_bound(&v.bound, what);
        assert_initial(entry, 2.0);
    }
}

#[test]
fn case2_runs_nftsmc_from_the_three_initial_states_at_rest() {
    // §6 Case 2 and §2.5: NFTSMC alone from 1.5, 2 and 2.5 rad in every coordinate, at rest.
    let s = checked("case2");
    assert_common(&s, 1.0, false);
    let c = s.controllers();
    assert_eq!(c.len(), 3);
    for (entry, q) in c.iter().zip([1.5, 2.0, 2.5]) {
        assert_paper_nftsmc(&entry.controller, &entry.label);
        assert_initial(entry, q);
    }
}

#[test]
fn case3_adds_kappa_0_8_and_the_disturbance_for_nftsmc_and_the_wnn() {
    let s = checked("case3");
    // §2.1: kappa = 0.8 in Cases 3 and 4; §2.2: the disturbance acts.
    assert_common(&s, 0.8, true);
    assert_eq!(labels(&s), ["NFTSMC", "NFTSMC-WNN"]);
    let c = s.controllers();
    assert_paper_nftsmc(&c[0].controller, "case3 NFTSMC");
    let ControllerConfig::NftsmcWnn(w) = &c[1].controller else {
        panic!("WNN: {:?}", c[1].controller)
    };
    assert_paper_surface(&w.surface, "WNN");
    assert_eq!(w.reaching.eps, 0.5, "WNN eps");
    assert_paper_network(&w.wnn, "WNN");
    assert_eq!(w.torque_limit, None);
    for c in c {
        assert_initial(c, 2.0);
    }
}

#[test]
fn case4_compares_the_wnn_the_rbf_network_and_the_observer() {
    let s = checked("case4");
    assert_common(&s, 0.8, true);
    assert_eq!(labels(&s), ["NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"]);
    let c = s.controllers();
    let ControllerConfig::NftsmcWnn(w) = &c[0].controller else {
        panic!("WNN: {:?}", c[0].controller)
    };
    assert_paper_network(&w.wnn, "WNN");
    // §3.5: the same network hyperparameters with the Gaussian basis.
    let ControllerConfig::NftsmcRbf(r) = &c[1].controller else {
        panic!("RBF: {:?}", c[1].controller)
    };
    assert_paper_surface(&r.surface, "RBF");
    assert_paper_network(&r.rbf, "RBF");
    // §3.6: L = 50, eps and N as in §3.2.
    let ControllerConfig::NftsmcDo(d) = &c[2].controller else {
        panic!("DO: {:?}", c[2].controller)
    };
    assert_paper_surface(&d.surface, "DO");
    assert_eq!(per(&d.observer.gain), [50.0; 3], "L");
    assert_eq!(d.reaching.eps, 0.5);
    assert_eq!(per(&d.reaching.n_gain), [20.0; 3]);
    for c in c {
        assert_initial(c, 2.0);
    }
}

#[test]
fn every_listed_preset_is_built_once_under_its_own_name_and_description() {
    use spacearm_sim::presets::{PRESETS, all};
    let built = all();
    assert_eq!(built.len(), PRESETS.len());
    for ((info, scenario), listed) in built.iter().zip(PRESETS.iter()) {
        assert_eq!(info, listed);
        assert_eq!(scenario.name, info.name);
        assert_eq!(scenario.description, info.description, "{}", info.name);
        assert_eq!(preset(info.name).as_ref(), Some(scenario), "{}", info.name);
        if let Err(e) = scenario.validate() {
            panic!("preset {} does not validate: {e}", info.name);
        }
    }
    let mut names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), PRESETS.len(), "a name is listed twice");
    assert!(preset("case5").is_none());
}

/// docs/SPEC.md, "Beyond the paper: Case 3 on realistic hardware": Case 3's conditions with the
/// hardware of §4.1 at the values listed there, and NFTSMC, NFTSMC-WNN, NFTSMC-RBF and NFTSMC-DO
/// at their Case 3/4 values plus the ratings.
#[test]
fn case3_robust_adds_the_hardware_of_spec_to_case3_and_nothing_else() {
    use spacearm_sim::NumberOrList::{List, Number};
    use spacearm_sim::hardware::{ActuatorFault, ActuatorSpec, NoiseSpec, SensorSpec};
    let scenario = preset("case3-robust").unwrap();
    let s = checked("case3-robust");
    // Case 3's robot, nominal model, disturbance, reference and initial state.
    let case3 = preset("case3").unwrap();
    assert_eq!(
        (&scenario.robot, &scenario.nominal, &scenario.disturbance),
        (&case3.robot, &case3.nominal, &case3.disturbance)
    );
    assert_eq!(
        (&scenario.reference, &scenario.initial, &scenario.metrics),
        (&case3.reference, &case3.initial, &case3.metrics)
    );
    assert_eq!(s.nominal().kappa, 0.8);
    // Ratings [150, 80, 40] N·m in the plant.
    let rating = [150.0, 80.0, 40.0];
    assert_eq!(scenario.sim.torque_limit, Some(List(rating.to_vec())));
    assert_eq!(
        (
            scenario.sim.duration,
            scenario.sim.dt,
            scenario.sim.control_period
        ),
        (20.0, 1e-4, 1e-4)
    );
    // 17-bit encoders with white noise of 2e-5 rad (seed 1), rate sensors with 1e-3 rad/s
    // (seed 2), a delay of 2 control periods.
    let white = |std: f64, seed: u64| NoiseSpec {
        std: Number(std),
        seed,
        bandwidth: None,
        components: None,
    };
    assert_eq!(
        scenario.sensor,
        SensorSpec {
            q_noise: Some(white(2e-5, 1)),
            qdot_noise: Some(white(1e-3, 2)),
            q_quantum: Some(Number(4.8e-5)),
            delay: 2,
            ..SensorSpec::default()
        }
    );
    // A 2 ms first-order lag, and coordinate 1 at 50 % from t = 10 s.
    assert_eq!(
        scenario.actuator,
        ActuatorSpec {
            lag: Some(Number(0.002)),
            faults: vec![ActuatorFault::Loss {
                coordinate: 1,
                time: 10.0,
                factor: 0.5,
            }],
            ..ActuatorSpec::default()
        }
    );
    // Each controller: its Case 3/4 self, clipped to the ratings, the networks frozen while a
    // joint saturates (§3.4).
    assert_eq!(
        labels(&s),
        ["NFTSMC", "NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"]
    );
    let paper: Vec<_> = preset("case3")
        .unwrap()
        .controllers
        .into_iter()
        .chain(preset("case4").unwrap().controllers)
        .collect();
    for entry in &scenario.controllers {
        let what = &entry.label;
        let limit = entry.controller.torque_limit().map(per);
        assert_eq!(limit, Some(rating), "{what}: torque limit");
        let mut plain = entry.controller;
        match &mut plain {
            ControllerConfig::Nftsmc(c) => c.torque_limit = None,
            ControllerConfig::NftsmcDo(c) => c.torque_limit = None,
            ControllerConfig::NftsmcWnn(c) => {
                assert!(c.wnn.freeze_when_saturated, "{what}: anti-windup");
                c.wnn.freeze_when_saturated = false;
                c.torque_limit = None;
            }
            ControllerConfig::NftsmcRbf(c) => {
                assert!(c.rbf.freeze_when_saturated, "{what}: anti-windup");
                c.rbf.freeze_when_saturated = false;
                c.torque_limit = None;
            }
            other => panic!("{what}: {other:?}"),
        }
        let same = paper.iter().find(|p| &p.label == what).unwrap();
        assert_eq!(
            plain, same.controller,
            "{what}: otherwise its Case 3/4 values"
        );
    }
}
