//! The `case3-robust` preset: Case 3 with realistic hardware. It validates with every element
//! on, a short version of it runs for all four controllers, the delivered torque never exceeds
//! the actuator ratings, and the non-ideal loop changes the result of the same controllers on
//! the ideal loop.

use spacearm_sim::presets::{self, ROBUST_TORQUE_LIMIT};
use spacearm_sim::{Scenario, run_scenario};

const LABELS: [&str; 4] = ["NFTSMC", "NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"];

/// The preset cut to `duration` seconds, metrics over the whole run.
fn short(mut s: Scenario, duration: f64) -> Scenario {
    s.sim.duration = duration;
    s.metrics.window = Some([0.0, duration]);
    s
}

#[test]
fn the_preset_validates_with_every_element_on() {
    let s = presets::preset("case3-robust").expect("listed");
    let checked = s.validate().unwrap();
    let labels: Vec<&str> = checked
        .controllers()
        .iter()
        .map(|c| c.label.as_str())
        .collect();
    assert_eq!(labels, LABELS);
    assert!(!s.sensor.is_off() && !s.actuator.is_off());
    let hw = checked.hardware();
    assert_eq!(hw.sensor, Some(s.sensor.check(3, "sensor").unwrap()));
    assert_eq!(hw.actuator, Some(s.actuator.check(3, "actuator").unwrap()));
    assert_eq!(s.sensor.delay, 2);
    assert_eq!(s.actuator.faults.len(), 1);
    assert_eq!(
        checked.sim().torque_limit.as_deref(),
        Some(&ROBUST_TORQUE_LIMIT[..])
    );
}

#[test]
fn a_short_run_respects_the_ratings_and_differs_from_the_ideal_loop() {
    // 0.3 s: well inside the reaching phase, where the limits bind.
    let robust = short(presets::case3_robust(), 0.3);
    let outcome = run_scenario(&robust.validate().unwrap());
    assert_eq!(outcome.runs.len(), 4);
    // The same four controllers and the same uncertainty on the ideal loop.
    let mut ideal = robust.clone();
    ideal.sensor = Default::default();
    ideal.actuator = Default::default();
    ideal.sim.torque_limit = None;
    for c in &mut ideal.controllers {
        c.controller = presets::case4()
            .controllers
            .iter()
            .chain(&presets::case3().controllers)
            .find(|e| e.label == c.label)
            .expect("every controller of case3-robust is in case3 or case4")
            .controller;
    }
    let ideal = run_scenario(&ideal.validate().unwrap());
    for (run, ideal_run) in outcome.runs.iter().zip(&ideal.runs) {
        assert!(run.stop.is_none(), "{}: {:?}", run.label, run.stop);
        for (i, cm) in run.metrics.coordinates.iter().enumerate() {
            assert!(
                cm.peak_torque <= ROBUST_TORQUE_LIMIT[i],
                "{} joint {i}: peak {} over the rating {}",
                run.label,
                cm.peak_torque,
                ROBUST_TORQUE_LIMIT[i]
            );
        }
        // On the ideal loop the reaching phase asks for far more than the rating.
        let ideal_peak = ideal_run.metrics.coordinates[0].peak_torque;
        assert!(
            ideal_peak > 2.0 * ROBUST_TORQUE_LIMIT[0],
            "{}: ideal base peak {ideal_peak}",
            run.label
        );
        let e = |r: &spacearm_sim::run::RunOutcome| r.metrics.coordinates[1].iae.unwrap();
        assert_ne!(e(run), e(ideal_run), "{}: the hardware acts", run.label);
    }
}
