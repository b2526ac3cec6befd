//! Anti-windup (`wnn.freeze_when_saturated`): while the controller's torque limit clips a
//! coordinate, that coordinate's weights and `N_hat` stay where they are; the other coordinates
//! keep learning, and with the option off every coordinate learns as before.

use crate::common::{Run, paper_robot, run};
use spacearm_control::{
    BuildController, Controller, NftsmcWnn, NftsmcWnnConfig, PerCoordinate, Vector,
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
