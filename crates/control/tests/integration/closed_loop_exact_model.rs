//! Every controller, with its default (paper / docs/SPEC.md §3) parameters and the exact nominal model
//! (`kappa = 1`, no disturbance: Case 1), drives every `|e_i|` below 1e-3 rad within 5 s from
//! docs/SPEC.md's initial state `q(0) = [2, 2, 2] rad`, `qdot(0) = 0`, and keeps it there until 20 s.
//!
//! Sampled data as in docs/SPEC.md §4: `Tc = 1e-4 s`, zero-order hold, one RK4 step per period. Run with
//! `--nocapture` to see the measured convergence times (the last sample with `|e_i| > 1e-3`).

use crate::common::{Run, paper_robot, run};
use spacearm_control::{AnyController, Controller, ControllerConfig};
use spacearm_model::Vector;

#[test]
fn every_controller_converges_within_5_s_and_stays() {
    let mut plant = paper_robot();
    let mut opts = Run {
        q0: Vector::<3>::new(2.0, 2.0, 2.0),
        t_end: 20.0,
        period: 1e-4,
        nominal: &mut plant,
        disturbance: false,
    };
    println!(
        "controller           t_c (s) per coordinate      max |e| after 5 s (rad)        peak |tau| (N·m)"
    );
    let mut failures = Vec::new();
    for kind in ControllerConfig::feedback_kinds() {
        let config = ControllerConfig::default_for(kind).unwrap();
        let mut controller = AnyController::<3>::new(&config).unwrap();
        assert_eq!(controller.kind(), kind);
        let out = run(&mut controller, &mut opts, |_, _, tau, _| {
            assert!(tau.iter().all(|x| x.is_finite()));
        })
        .unwrap_or_else(|e| panic!("{kind}: {e}"));
        println!(
            "{kind:20} [{:.4}, {:.4}, {:.4}]   [{:.1e}, {:.1e}, {:.1e}]   [{:.0}, {:.0}, {:.0}]   guards {}",
            out.last_above[0],
            out.last_above[1],
            out.last_above[2],
            out.max_after_5s[0],
            out.max_after_5s[1],
            out.max_after_5s[2],
            out.peak_torque[0],
            out.peak_torque[1],
            out.peak_torque[2],
            controller.signals().singular_guard_hits,
        );
        for i in 0..3 {
            if out.last_above[i] >= 5.0 || out.max_after_5s[i] >= 1e-3 {
                failures.push(format!(
                    "{kind}: coordinate {i} t_c = {} s, max |e| after 5 s = {}",
                    out.last_above[i], out.max_after_5s[i]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
