//! The base's attitude sensor that an end-effector task's layer reads (`[sensor.base_attitude]`,
//! docs/SPEC.md §7.9): the layer drives the error of the pose it measures to zero, so at rest the
//! true task error is the sensor's own error, carried to the frame by a rotation about the fixed
//! system centre of mass; and only a layer that reads the sensor may be given one.

use spacearm_model::Vector;
use spacearm_model::spatial::chart::{attitude_from_error, exp_so3, log_quaternion, log_so3};
use spacearm_model::spatial::{
    Mat3, SpatialData, Vec3, composite_inertias, kinematics, quaternion_to_rotation,
};
use spacearm_sim::hardware::{AttitudeSensorSpec, NoiseSpec};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::{BaseMode, Scenario};
use spacearm_sim::spatial::SpatialRobot;
use spacearm_sim::task::BaseAttitudeSource;
use spacearm_sim::{NumberOrList, RunOutcome, TimeSeries};

fn column<'a>(series: &'a TimeSeries, name: &str) -> &'a [f64] {
    series
        .column(name)
        .unwrap_or_else(|| panic!("column {name} recorded"))
}

/// `spatial-reach` with NFTSMC-WNN alone and the base's attitude sensor `sensor`.
fn reach_with(sensor: AttitudeSensorSpec) -> RunOutcome {
    let mut scenario = presets::spatial_reach();
    scenario.controllers.truncate(1);
    scenario.sensor.base_attitude = Some(sensor);
    run_scenario(&scenario.validate().unwrap()).runs.remove(0)
}

#[test]
fn at_rest_the_true_task_error_is_the_attitude_sensors_own() {
    // A sensor that reports the rotation vector `log R_b` to 2 mrad per component: the layer
    // sees `R_m = exp(Q round(log R_b / Q))`. It computes the frame's pose with the base at
    // `R_m` about the fixed centre of mass `c`, `p_m = c + R_m R_bᵀ (p - c)` and
    // `R_f,m = R_m R_bᵀ R_f`, and drives that pose to the target.
    let quantum = 2e-3;
    let run = reach_with(AttitudeSensorSpec {
        quantum: Some(quantum),
        ..AttitudeSensorSpec::default()
    });
    assert!(run.completed(), "{:?}", run.stop);
    let series = &run.series;
    let k = series.len() - 1;
    let at = |name: &str| column(series, name)[k];
    let vec = |names: [&str; 3]| Vec3::new(at(names[0]), at(names[1]), at(names[2]));

    // The centre of mass where the run starts: base at the origin, aligned with the world.
    let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    let mut data = SpatialData::new();
    let q0 = Vector::<7>::from_column_slice(&[0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2]);
    kinematics(robot.model(), &mut data, q0.as_slice());
    composite_inertias(robot.model(), &mut data);
    let com = data.system_inertia().com();

    let base = [at("base_qw"), at("base_qx"), at("base_qy"), at("base_qz")];
    let r_b = quaternion_to_rotation(&base);
    let reported = log_quaternion(&base).map(|x| quantum * (x / quantum).round());
    let r_m = quaternion_to_rotation(&attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &reported));
    let sensor_error = log_so3(&(r_m * r_b.transpose()));
    println!("the sensor's error at the end: {sensor_error:?} rad");
    // The base has turned to where the rounding matters (the test would prove nothing if the
    // reading were exact).
    assert!(sensor_error.norm() > 3e-4, "{sensor_error:?}");

    let p = vec(["task_x", "task_y", "task_z"]);
    let r_f = exp_so3(&vec(["task_rx", "task_ry", "task_rz"]));
    let p_t = vec(["task_d_x", "task_d_y", "task_d_z"]);
    let r_t = exp_so3(&vec(["task_d_rx", "task_d_ry", "task_d_rz"]));
    let carry: Mat3 = r_m * r_b.transpose();
    let p_m = com + carry * (p - com);
    let r_fm = carry * r_f;
    // What the layer sees: at the target to the accuracy of an ideal sensor's run (5e-5,
    // end_effector_tasks.rs).
    let seen_p = (p_m - p_t).norm();
    let seen_o = log_so3(&(r_t.transpose() * r_fm)).norm();
    assert!(
        seen_p < 5e-5 && seen_o < 5e-5,
        "seen {seen_p} m, {seen_o} rad"
    );
    // The truth: the sensor's error, carried to the frame.
    let e_p = vec(["task_ex", "task_ey", "task_ez"]);
    let e_o = vec(["task_erx", "task_ery", "task_erz"]);
    let predicted_p = (carry.transpose() - Mat3::identity()) * (p_t - com);
    println!(
        "true error {:.3e} m, {:.3e} rad; the layer's own {seen_p:.3e} m, {seen_o:.3e} rad",
        e_p.norm(),
        e_o.norm()
    );
    assert!(
        (e_p - predicted_p).norm() < 5e-5,
        "{e_p:?} against {predicted_p:?}"
    );
    assert!(
        (e_o.norm() - sensor_error.norm()).abs() < 5e-5,
        "{} against {}",
        e_o.norm(),
        sensor_error.norm()
    );
    assert!(e_p.norm() > 20.0 * seen_p, "{e_p:?}");
}

#[test]
fn a_noisy_delayed_attitude_sensor_still_reaches_and_repeats_with_its_seed() {
    // White noise of 20 µrad per axis, a 2-period delay: the tool still gets within 1 mm and
    // 1 mrad, and the same seed gives the same run bit for bit.
    let sensor = AttitudeSensorSpec {
        noise: Some(NoiseSpec {
            std: NumberOrList::Number(2e-5),
            seed: 11,
            bandwidth: None,
            components: None,
        }),
        quantum: None,
        delay: 2,
    };
    let a = reach_with(sensor.clone());
    let t = a.task.expect("task metrics");
    println!("noisy sensor: {t:?}");
    assert!(a.completed(), "{:?}", a.stop);
    assert!(t.final_position_error < 1e-3, "{t:?}");
    assert!(t.final_orientation_error.unwrap() < 1e-3, "{t:?}");
    // The noise reaches the tool: it ends farther from the target than with an ideal sensor.
    let ideal = reach_with(AttitudeSensorSpec::default()).task.unwrap();
    assert!(
        t.final_orientation_error.unwrap() > 2.0 * ideal.final_orientation_error.unwrap(),
        "{t:?} against {ideal:?}"
    );
    let b = reach_with(sensor);
    assert_eq!(a.series, b.series);
}

#[test]
fn an_empty_attitude_sensor_table_is_the_ideal_sensor_bit_for_bit() {
    let with = reach_with(AttitudeSensorSpec::default());
    let mut scenario = presets::spatial_reach();
    scenario.controllers.truncate(1);
    let without = run_scenario(&scenario.validate().unwrap()).runs.remove(0);
    assert_eq!(with.series, without.series);
}

fn refused(scenario: &Scenario) -> String {
    scenario.validate().expect_err("refused").to_string()
}

#[test]
fn an_attitude_sensor_nothing_reads_is_refused_naming_the_key() {
    let sensor = Some(AttitudeSensorSpec {
        quantum: Some(1e-4),
        ..AttitudeSensorSpec::default()
    });
    let mut no_task = presets::spatial_case3();
    no_task.sensor.base_attitude = sensor.clone();
    let e = refused(&no_task);
    assert!(
        e.contains("sensor.base_attitude") && e.contains("without a [task]"),
        "{e}"
    );
    let mut dead_reckoning = presets::spatial_reach();
    dead_reckoning.task.as_mut().unwrap().base_attitude = BaseAttitudeSource::Estimated;
    dead_reckoning.sensor.base_attitude = sensor;
    let e = refused(&dead_reckoning);
    assert!(
        e.contains("sensor.base_attitude") && e.contains("estimated"),
        "{e}"
    );
    let mut bad = presets::spatial_reach();
    bad.sensor.base_attitude = Some(AttitudeSensorSpec {
        quantum: Some(-1.0),
        ..AttitudeSensorSpec::default()
    });
    let e = refused(&bad);
    assert!(e.contains("sensor.base_attitude.quantum"), "{e}");
}
