//! The paper's Case 3 (docs/SPEC.md §6) with NFTSMC-WNN converges, and runs that go wrong stop with a
//! clear error and keep what they recorded.

use crate::common::{KeepAll, TestPd, paper_loop, paper_plant};
use spacearm_control::{ControllerConfig, OpenLoopConfig, TorqueSignal};
use spacearm_sim::simulation::Quantity;
use spacearm_sim::{Integrator, Recorder, Scenario, StopError, presets, run_controller};

#[test]
fn case3_nftsmc_wnn_converges_within_4_s_with_small_steady_state_error() {
    let checked = presets::case3().validate().unwrap();
    let index = checked
        .controllers()
        .iter()
        .position(|c| c.label == "NFTSMC-WNN")
        .unwrap();
    let run = run_controller(&checked, index);
    assert!(run.stop.is_none(), "stopped: {:?}", run.stop);
    assert_eq!(run.metrics.end_time, 20.0);
    assert_eq!(run.counters.stats.integrator.steps, 200_000);
    for c in &run.metrics.coordinates {
        let tc = c.convergence_time.expect("converged");
        assert!(tc < 4.0, "q{} converged at {tc} s", c.coordinate);
        let rmse = c.rmse.unwrap();
        assert!(
            rmse < 1e-4,
            "q{} steady-state RMSE {rmse} rad",
            c.coordinate
        );
    }
    // The record holds every 10th sample plus the last, with the estimator signals.
    assert_eq!(run.series.len(), 20_001);
    for name in [
        "t", "q0", "qdot2", "qd1", "e0", "s2", "tau1", "rho_hat0", "N_hat2",
    ] {
        assert!(run.series.column(name).is_some(), "missing column {name}");
    }
    let t = run.series.column("t").unwrap();
    assert_eq!(t[1], 1e-3);
    assert_eq!(*t.last().unwrap(), 20.0);
}

#[test]
fn a_diverging_scenario_stops_with_the_error_and_keeps_its_partial_record() {
    // A constant 50 N·m on the last joint, no feedback: q2 leaves |q| <= 3 rad within a second.
    let mut s = presets::open_loop();
    s.sim.duration = 5.0;
    s.sim.bounds = Some(spacearm_sim::scenario::BoundsSpec {
        q: Some(3.0.into()),
        qdot: None,
    });
    s.controllers[0].controller = ControllerConfig::OpenLoop(OpenLoopConfig::new(&[
        TorqueSignal::default(),
        TorqueSignal::default(),
        TorqueSignal::new(50.0, &[]),
    ]));
    let checked = s.validate().unwrap();
    let run = run_controller(&checked, 0);
    let stop = run.stop.clone().expect("the run must stop");
    match &stop {
        StopError::OutOfBounds {
            t,
            quantity,
            coordinate,
            value,
            bound,
        } => {
            assert_eq!(*quantity, Quantity::Q);
            assert!(*coordinate <= 2);
            assert!(value.abs() > 3.0 && *bound == 3.0);
            assert!(*t > 0.0 && *t < 5.0, "stopped at {t}");
        }
        other => panic!("unexpected stop {other}"),
    }
    let message = stop.to_string();
    assert!(message.contains("exceeds the bound 3"), "{message}");
    // The partial record is kept: it runs up to the last sample before the stop.
    let t = run.series.column("t").unwrap();
    assert!(t.len() > 10);
    let last = *t.last().unwrap();
    assert!(last < stop.time() && stop.time() - last <= 10.0 * 1e-4 + 1e-12);
    assert!(run.metrics.end_time <= stop.time());
    assert_eq!(run.metrics.coordinates.len(), 3);
    assert!(
        run.metrics.coordinates[0].rmse.is_none(),
        "window not covered"
    );
}

#[test]
fn a_non_finite_torque_stops_the_run_naming_time_coordinate_and_value() {
    let mut pd = TestPd::new(Some(0.25));
    let mut sim = paper_loop(paper_plant(), &mut pd, 1.0, 1e-3, 1e-2, Integrator::Rk4);
    let mut keep = KeepAll::default();
    let mut recorder = Recorder::new(1, 100);
    let err = sim.run(&mut [&mut keep, &mut recorder]).unwrap_err();
    match err {
        StopError::NonFinite {
            t,
            quantity,
            coordinate,
            value,
        } => {
            assert!((t - 0.25).abs() < 1e-12, "t = {t}");
            assert_eq!(quantity, Quantity::Tau);
            assert_eq!(coordinate, 1);
            assert!(value.is_nan());
        }
        other => panic!("unexpected {other}"),
    }
    assert_eq!(keep.0.len(), 25, "samples 0..0.24 were observed");
    assert_eq!(recorder.series().len(), 25);
    assert!(sim.run_stats().samples >= 25);
}

#[test]
fn a_scenario_rejects_what_would_stop_it_at_once() {
    // Non-finite numbers never reach the runner: validation names them first.
    let s = Scenario::from_toml_str("[initial]\nq = [2, inf, 2]").unwrap();
    assert_eq!(s.validate().unwrap_err().path, "initial.q[1]");
}
