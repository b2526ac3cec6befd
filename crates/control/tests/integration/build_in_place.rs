//! Building a controller in place (`BuildController::build_into`, `AnyController::build_into`)
//! gives the controller that building by value gives, field for field and torque for torque,
//! whatever the slot held before; a rejected configuration leaves the slot as it was.

use crate::common::{paper_robot, reference};
use spacearm_control::{
    AnyController, Blank, BuildController, CentreLevels, ControlInput, Controller,
    ControllerConfig, Harmonic, NftsmcRbf, NftsmcRbfConfig, NftsmcWnn, NftsmcWnnConfig,
    OpenLoopConfig, PerCoordinate, TorqueSignal, Vector,
};

const PERIOD: f64 = 1e-3;

/// The sample at step `k`: the docs/SPEC.md reference with a decaying, oscillating error.
fn sample(k: usize) -> ControlInput<3> {
    let t = k as f64 * PERIOD;
    let (q_d, qdot_d, qddot_d) = reference(t);
    let decay = (-2.0 * t).exp();
    let e = Vector::<3>::new(
        1.5 * decay,
        -0.8 * decay * (3.0 * t).cos(),
        0.6 * (5.0 * t).sin(),
    );
    let edot = Vector::<3>::new(
        -3.0 * decay,
        2.4 * decay * (3.0 * t).sin(),
        3.0 * (5.0 * t).cos(),
    );
    ControlInput {
        t,
        q: q_d + e,
        qdot: qdot_d + edot,
        q_d,
        qdot_d,
        qddot_d,
    }
}

/// Every torque (as bits) and the signals' weight norms and `N_hat` over `steps` samples.
fn trajectory<C: Controller<3>>(c: &mut C, steps: usize) -> Vec<([u64; 3], String)> {
    let mut nominal = paper_robot();
    (0..steps)
        .map(|k| {
            let mut tau = Vector::<3>::zeros();
            c.update(&sample(k), &mut nominal, PERIOD, &mut tau)
                .unwrap();
            let bits = [tau[0].to_bits(), tau[1].to_bits(), tau[2].to_bits()];
            (bits, format!("{:?}", c.signals()))
        })
        .collect()
}

/// Every kind's paper configuration (open loop with one signal per coordinate).
fn every_kind() -> Vec<ControllerConfig> {
    ControllerConfig::KINDS
        .iter()
        .map(|kind| match ControllerConfig::default_for(kind).unwrap() {
            ControllerConfig::OpenLoop(_) => ControllerConfig::OpenLoop(OpenLoopConfig::new(&[
                TorqueSignal::new(1.0, &[Harmonic::sin(2.0, 3.0)]),
                TorqueSignal::new(-0.5, &[]),
                TorqueSignal::new(0.0, &[Harmonic::sin(1.0, 0.5)]),
            ])),
            config => config,
        })
        .collect()
}

/// A WNN configuration that differs from the paper's in every network value: 5 levels,
/// leakage, projection, floor, anti-windup, another `N_hat`, a torque limit.
fn other_wnn() -> NftsmcWnnConfig {
    let mut c = NftsmcWnnConfig {
        torque_limit: Some(PerCoordinate::splat(50.0)),
        ..Default::default()
    };
    c.wnn.centres = CentreLevels::from_slice(&[-2.0, -1.0, 0.0, 1.0, 2.0]).unwrap();
    c.wnn.dilation = 0.7;
    c.wnn.learning_rate = 3.0;
    c.wnn.initial_weights = PerCoordinate::from_slice(&[1.0, -2.0, 3.0]).unwrap();
    c.wnn.leakage = 0.2;
    c.wnn.weight_min = Some(-5.0);
    c.wnn.weight_max = Some(5.0);
    c.wnn.n_hat_initial = PerCoordinate::splat(7.0);
    c.wnn.rho_min = Some(0.1);
    c.wnn.freeze_when_saturated = true;
    c
}

#[test]
fn a_controller_built_in_place_equals_the_one_built_by_value_whatever_the_slot_held() {
    let paper = NftsmcWnnConfig::default();
    let by_value: NftsmcWnn<3> = paper.build().unwrap();
    let expected = trajectory(&mut by_value.clone(), 300);

    // Into a blank.
    let mut slot = NftsmcWnn::<3>::BLANK;
    paper.build_into(&mut slot).unwrap();
    assert_eq!(slot, by_value);

    // Into a slot that held another configuration and ran with it (weights learnt on a
    // 125-node grid, torque clips counted, latest signals kept).
    let mut slot: NftsmcWnn<3> = other_wnn().build().unwrap();
    let held = trajectory(&mut slot, 300);
    assert_ne!(
        held, expected,
        "the other configuration must act differently"
    );
    assert_ne!(slot, by_value);
    paper.build_into(&mut slot).unwrap();
    assert_eq!(slot, by_value);
    assert_eq!(trajectory(&mut slot, 300), expected);

    // The same for the RBF network, on a slot that held the RBF form of the other configuration.
    let other_rbf = NftsmcRbfConfig {
        rbf: other_wnn().wnn,
        torque_limit: other_wnn().torque_limit,
        ..Default::default()
    };
    let paper_rbf = NftsmcRbfConfig::default();
    let by_value: NftsmcRbf<3> = paper_rbf.build().unwrap();
    let mut slot: NftsmcRbf<3> = other_rbf.build().unwrap();
    trajectory(&mut slot, 300);
    paper_rbf.build_into(&mut slot).unwrap();
    assert_eq!(slot, by_value);
    assert_eq!(
        trajectory(&mut slot, 300),
        trajectory(&mut by_value.clone(), 300)
    );
}

#[test]
fn every_kind_builds_in_place_into_a_slot_of_any_other_kind() {
    let kinds = every_kind();
    for config in &kinds {
        let valid = config.checked().unwrap();
        let by_value = AnyController::<3>::build(&valid).unwrap();
        let expected = trajectory(&mut by_value.clone(), 200);
        for previous in &kinds {
            // The slot holds `previous`'s controller after a run.
            let mut slot = AnyController::<3>::build(&previous.checked().unwrap()).unwrap();
            trajectory(&mut slot, 200);
            slot.build_into(&valid).unwrap();
            assert_eq!(slot, by_value, "{} into {}", config.kind(), previous.kind());
            assert_eq!(
                trajectory(&mut slot, 200),
                expected,
                "{} into {}",
                config.kind(),
                previous.kind()
            );
        }
    }
}

#[test]
fn a_rejected_configuration_gives_builds_error_and_leaves_the_slot_unchanged() {
    // Valid for any size, but with 2 initial weights it fits 2 coordinates, not 3: found only
    // when built for N = 3, after the network's other values were read.
    let mut wrong = NftsmcWnnConfig::default();
    wrong.wnn.initial_weights = PerCoordinate::from_slice(&[0.1, 0.2]).unwrap();
    let mut slot: NftsmcWnn<3> = other_wnn().build().unwrap();
    trajectory(&mut slot, 100);
    let before = slot.clone();
    let error = BuildController::<3>::build(&wrong).unwrap_err();
    assert_eq!(wrong.build_into(&mut slot).unwrap_err(), error);
    assert_eq!(slot, before);
    // A torque limit of the wrong length: found after the network and the gain were checked.
    let wrong = NftsmcWnnConfig {
        torque_limit: Some(PerCoordinate::from_slice(&[1.0, 2.0]).unwrap()),
        ..Default::default()
    };
    let error = BuildController::<3>::build(&wrong).unwrap_err();
    assert_eq!(wrong.build_into(&mut slot).unwrap_err(), error);
    assert_eq!(slot, before);
    // A value no size accepts: validation's error, the slot untouched.
    let mut wrong = NftsmcWnnConfig::default();
    wrong.wnn.dilation = -1.0;
    let error = BuildController::<3>::build(&wrong).unwrap_err();
    assert_eq!(wrong.build_into(&mut slot).unwrap_err(), error);
    assert_eq!(slot, before);
    assert_eq!(
        trajectory(&mut slot.clone(), 50),
        trajectory(&mut before.clone(), 50)
    );
}
