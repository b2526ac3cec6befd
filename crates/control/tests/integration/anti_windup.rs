//! Anti-windup (`wnn.freeze_when_saturated`): while the controller's torque limit clips a
//! coordinate, that coordinate's weights and `N_hat` stay where they are; the other coordinates
//! keep learning, and with the option off every coordinate learns as before. A command held
//! downstream (`SlidingModeController::update_held`) holds every coordinate.

use crate::common::{Run, paper_robot, reference, run};
use spacearm_control::{
    BuildController, ControlError, ControlInput, Controller, NftsmcWnn, NftsmcWnnConfig,
    PerCoordinate, Vector,
};

/// NFTSMC-WNN with a torque limit that only coordinate 0 (the base, which needs about 2,000 N·m
/// at first) hits: 5 N·m on the base, 10,000 N·m on the links.
fn controller(freeze: bool) -> NftsmcWnn<3> {
    let mut config = NftsmcWnnConfig {
        torque_limit: Some(PerCoordinate::from_slice(&[5.0, 1e4, 1e4]).unwrap()),
        ..Default::default()
    };
    config.wnn.freeze_when_saturated = freeze;
    config.build().unwrap()
}

/// Weight norms and `N_hat` after each of the first `samples` control periods.
fn learning(freeze: bool, samples: usize) -> Vec<(Vector<3>, Vector<3>, u64)> {
    let mut c = controller(freeze);
    let mut nominal = paper_robot();
    let mut opts = Run {
        q0: Vector::<3>::new(2.0, 2.0, 2.0),
        t_end: samples as f64 * 1e-3,
        period: 1e-3,
        nominal: &mut nominal,
        disturbance: false,
    };
    let mut seen = Vec::new();
    run(&mut c, &mut opts, |_, _, _, c: &NftsmcWnn<3>| {
        let s = c.signals();
        seen.push((s.weight_norm.unwrap(), s.n_hat.unwrap(), s.torque_clips));
    })
    .unwrap();
    seen
}

#[test]
fn a_saturated_coordinate_stops_learning_and_the_others_do_not() {
    let initial = controller(true).signals().weight_norm.unwrap();
    let frozen = learning(true, 50);
    let free = learning(false, 50);
    let (w, n, clips) = frozen.last().copied().unwrap();
    assert!(
        clips >= 50,
        "the base saturates every sample: {clips} clips"
    );
    // The base (clipped every sample) kept its initial weights and gain, bit for bit.
    assert_eq!(w[0], initial[0]);
    assert_eq!(n[0], 20.0);
    // The links (never clipped) learned exactly as without the option.
    let (w_free, n_free, _) = free.last().copied().unwrap();
    assert_ne!(w[1], initial[1]);
    assert_ne!(n[2], 20.0);
    // Without the option the base learns too.
    assert_ne!(w_free[0], initial[0]);
    assert_ne!(n_free[0], 20.0);
}

/// NFTSMC-WNN with the anti-windup option and no torque limit of its own: only a command held
/// downstream (`update_held`) can count as saturated.
fn unlimited() -> NftsmcWnn<3> {
    let mut config = NftsmcWnnConfig::default();
    config.wnn.freeze_when_saturated = true;
    config.build().unwrap()
}

/// One fixed sample off the reference: the same input at every call.
fn off_reference() -> ControlInput<3> {
    let t = 0.5;
    let (q_d, qdot_d, qddot_d) = reference(t);
    ControlInput {
        t,
        q: q_d + Vector::<3>::new(0.1, -0.2, 0.05),
        qdot: qdot_d + Vector::<3>::new(0.3, 0.1, -0.2),
        q_d,
        qdot_d,
        qddot_d,
    }
}

/// A command that the task-space mapping saturated downstream (`held` says so) holds every
/// coordinate's weights and `N_hat` (docs/SPEC.md §3.4), though the controller's own limit clips
/// nothing and no clip is counted; `held` sees the torque the controller returns; a `held` that
/// never holds is `update` exactly; an error from `held` is returned and changes nothing.
#[test]
fn a_command_held_downstream_freezes_every_coordinate_and_counts_no_clip() {
    let input = off_reference();
    let period = 1e-3;
    let mut nominal = paper_robot();
    let mut plain = unlimited();
    let mut never = unlimited();
    let mut held = unlimited();
    // The weights as built; `N_hat` as the first torque used it (it is shown once a torque
    // has been computed from it).
    let initial_weights = held.signals().weight_norm.unwrap();
    let mut initial_n_hat = None;
    let mut first = None;
    for _ in 0..20 {
        let mut tau = Vector::<3>::zeros();
        plain
            .update(&input, &mut nominal, period, &mut tau)
            .unwrap();
        initial_n_hat.get_or_insert(plain.signals().n_hat.unwrap());
        let mut tau_never = Vector::<3>::zeros();
        never
            .update_held(&input, &mut nominal, period, &mut tau_never, |_| Ok(false))
            .unwrap();
        assert_eq!(tau_never, tau);
        assert_eq!(never, plain);

        let mut tau_held = Vector::<3>::zeros();
        let mut seen = None;
        held.update_held(&input, &mut nominal, period, &mut tau_held, |f| {
            seen = Some(*f);
            Ok(true)
        })
        .unwrap();
        assert_eq!(seen, Some(tau_held), "held sees the returned torque");
        // Nothing adapts, so the same input gives the same torque at every sample: the one
        // the unheld controller gave from the same (initial) states at the first.
        let first = *first.get_or_insert(tau);
        assert_eq!(tau_held, first);
    }
    let initial_n_hat = initial_n_hat.unwrap();
    let s = held.signals();
    assert_eq!(s.weight_norm, Some(initial_weights));
    assert_eq!(s.n_hat, Some(initial_n_hat));
    assert_eq!(s.torque_clips, 0);
    // Unheld, the same 20 samples learn in every coordinate.
    let learned = plain.signals();
    for i in 0..3 {
        assert_ne!(learned.weight_norm.unwrap()[i], initial_weights[i]);
        assert_ne!(learned.n_hat.unwrap()[i], initial_n_hat[i]);
    }

    // An error from `held`: returned as it is, the torque buffer and the controller untouched.
    let before = plain.clone();
    let mut tau = Vector::<3>::new(7.0, 8.0, 9.0);
    let refused = ControlError::NonFiniteOutput {
        field: "tau",
        index: 4,
    };
    assert_eq!(
        plain.update_held(&input, &mut nominal, period, &mut tau, |_| Err(refused)),
        Err(refused)
    );
    assert_eq!(tau, Vector::<3>::new(7.0, 8.0, 9.0));
    assert_eq!(plain, before);
}
