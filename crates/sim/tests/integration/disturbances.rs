//! A scenario's disturbance reaches the plant as torque added to the control torque
//! (docs/SPEC.md §1: `D qddot + H qdot = tau + tau_d`), with its sign, through the whole run.

use spacearm_control::{ControllerConfig, OpenLoopConfig, TorqueSignal};
use spacearm_sim::{DisturbanceTerm, NumberOrList, RunOutcome, presets, run_controller};

/// Half a second of the open-loop preset under constant torques and the given disturbance.
fn open_loop(torque: [f64; 3], disturbance: Vec<DisturbanceTerm>) -> RunOutcome {
    let mut s = presets::open_loop();
    s.sim.duration = 0.5;
    s.record.every = 1;
    s.disturbance = disturbance;
    s.controllers[0].controller = ControllerConfig::OpenLoop(OpenLoopConfig::new(
        &torque.map(|v| TorqueSignal::new(v, &[])),
    ));
    run_controller(&s.validate().unwrap(), 0)
}

#[test]
fn a_step_disturbance_moves_the_robot_as_the_same_constant_control_torque() {
    let value = [1.0, -2.0, 0.5];
    let step = DisturbanceTerm::Step {
        time: 0.0,
        value: NumberOrList::List(value.to_vec()),
    };
    let disturbed = open_loop([0.0; 3], vec![step]);
    let driven = open_loop(value, Vec::new());
    let still = open_loop([0.0; 3], Vec::new());
    for run in [&disturbed, &driven, &still] {
        assert!(run.stop.is_none(), "stopped: {:?}", run.stop);
    }
    // 0 + tau_d and tau + 0 are the same numbers, so the trajectories agree bit for bit.
    for name in ["q0", "q1", "q2", "qdot0", "qdot1", "qdot2"] {
        let (a, b) = (disturbed.series.column(name), driven.series.column(name));
        let (a, b) = (a.unwrap(), b.unwrap());
        assert_eq!(a.len(), 5_001, "{name}");
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert_eq!(x.to_bits(), y.to_bits(), "{name} at sample {i}: {x} vs {y}");
        }
    }
    // And the disturbance did move it: without it the robot stays where it started.
    for name in ["q0", "q1", "q2"] {
        let (moved, rest) = (
            disturbed.series.column(name).unwrap(),
            still.series.column(name).unwrap(),
        );
        assert_eq!(rest.first(), rest.last(), "{name} at rest");
        let shift = (moved.last().unwrap() - rest.last().unwrap()).abs();
        assert!(shift > 1e-3, "{name} moved by only {shift} rad");
    }
}
