//! Spatial robots in scenarios (docs/SPEC.md §7.7), checked against independent formulations:
//!
//! - a free-floating run (the reduced joint-space plant plus the recorded base motion) against
//!   the full floating system of the model crate (base pose, quaternion and twist as state, the
//!   same held torques, RK4 at the same step);
//! - the paper's robot as URDF, attitude-controlled, against the planar closed form of §1 under
//!   the same open-loop torques;
//! - the shipped 7-joint case converging on every joint; the scenario keys' errors.

use spacearm_control::{ControllerConfig, NftsmcConfig, OpenLoopConfig, TorqueSignal};
use spacearm_model::Vector;
use spacearm_model::spatial::{Efforts, FloatingState, SpatialData, frame_pose, rk4_step};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::{BaseMode, RobotSpec, Scenario};
use spacearm_sim::spatial::SpatialRobot;
use spacearm_sim::{NumberOrList, ReferenceSignal, TimeSeries};
use spacearm_urdf::Robot;

fn column<'a>(series: &'a TimeSeries, name: &str) -> &'a [f64] {
    series
        .column(name)
        .unwrap_or_else(|| panic!("column {name} recorded"))
}

/// The largest `|a - b|` over two equally long columns.
fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn free_floating_run_matches_the_full_floating_system() {
    let mut scenario = presets::spatial_open_loop();
    scenario.sim.duration = 5.0;
    scenario.metrics.window = Some([2.5, 5.0]);
    scenario.record.every = 1;
    let checked = scenario.validate().unwrap();
    let outcome = run_scenario(&checked);
    let run = &outcome.runs[0];
    assert!(run.completed(), "{:?}", run.stop);
    let series = &run.series;
    let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    let model = robot.model();
    let tool = robot.robot().frame("tool").unwrap();
    assert_eq!(robot.end_effector_links(), ["tool"]);

    // The full system from the same start (at rest at the origin, aligned with the world), with
    // the recorded (held) joint torques.
    const N: usize = 7;
    let q0: Vec<f64> = (0..N)
        .map(|i| column(series, &format!("q{i}"))[0])
        .collect();
    let mut state = FloatingState::<N>::at_rest(nalgebra::SVector::from_column_slice(&q0));
    let mut data = SpatialData::new();
    let dt = 1e-3;
    let rows = series.len();
    // q, qdot, base position (3), quaternion (4), angular velocity (3), tool position (3).
    let mut full: Vec<Vec<f64>> = vec![Vec::new(); 2 * N + 13];
    for k in 0..rows {
        let tool_at = frame_pose(model, &mut data, &state, tool).translation;
        let values = state
            .q
            .iter()
            .chain(state.qdot.iter())
            .copied()
            .chain(state.position.iter().copied())
            .chain(state.orientation)
            .chain(state.angular_velocity.iter().copied())
            .chain(tool_at.iter().copied());
        for (c, v) in full.iter_mut().zip(values) {
            c.push(v);
        }
        if k + 1 < rows {
            let tau: Vec<f64> = (0..N)
                .map(|i| column(series, &format!("tau{i}"))[k])
                .collect();
            let efforts = Efforts::joints(nalgebra::SVector::from_column_slice(&tau));
            state = rk4_step(model, &mut data, &state, &efforts, dt).unwrap();
        }
    }
    let mut names: Vec<String> = (0..N).map(|i| format!("q{i}")).collect();
    names.extend((0..N).map(|i| format!("qdot{i}")));
    names.extend(
        [
            "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz", "base_wx",
            "base_wy", "base_wz", "ee0_x", "ee0_y", "ee0_z",
        ]
        .map(String::from),
    );
    // Both are RK4 at 1 ms of the same motion, so they agree to the integrators' error; the
    // recorded attitude is integrated between samples from interpolated joint states (docs/SPEC.md
    // §7.7). Measured: at most 3e-14 over the 5 s (rad, m, rad/s).
    let mut worst = Vec::new();
    for (name, values) in names.iter().zip(&full) {
        let gap = max_gap(column(series, name), values);
        assert!(gap < 1e-11, "{name}: gap {gap:e}");
        worst.push((gap, name.clone()));
    }
    // The base really moves (so the comparison is not of zeros): by a few degrees and cm.
    let qz = column(series, "base_qz");
    assert!(qz.iter().any(|v| v.abs() > 0.02), "the base turns");
    assert!(column(series, "base_x").iter().any(|v| v.abs() > 0.005));
    // At zero momentum the recorded momentum stays zero (round-off of the elimination).
    for name in ["p_x", "p_y", "p_z", "L_x", "L_y", "L_z"] {
        let largest = column(series, name)
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest < 1e-10, "{name} = {largest:e}");
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("largest gaps: {:?}", &worst[..3]);
}

/// A reference holding every coordinate at `value`.
fn held_at(value: f64, coordinates: usize) -> spacearm_sim::scenario::ReferenceSpec {
    spacearm_sim::scenario::ReferenceSpec::Custom {
        coordinates: vec![spacearm_sim::trajectory::Trajectory::Constant { value }; coordinates],
    }
}

/// Sets the torque signals of an open-loop scenario's one controller.
fn set_open_loop_torques(scenario: &mut Scenario, torques: &[TorqueSignal]) {
    let ControllerConfig::OpenLoop(config) = &mut scenario.controllers[0].controller else {
        panic!("the scenario runs open loop")
    };
    *config = OpenLoopConfig::new(torques);
}

/// The open-loop preset on `robot`, a spatial form of the paper's robot with an attitude-controlled
/// base: its coordinates are (θx, θy, θz, q1, q2), the planar base angle being θz.
fn open_loop_on_spatial_paper_robot(robot: RobotSpec) -> Scenario {
    let planar = presets::open_loop();
    let mut spatial = presets::open_loop();
    spatial.robot = robot;
    let NumberOrList::List(q0) = &planar.initial.q else {
        panic!("the open-loop preset lists its initial state")
    };
    spatial.initial.q = NumberOrList::List(vec![0.0, 0.0, q0[0], q0[1], q0[2]]);
    spatial.initial.qdot = NumberOrList::Number(0.0);
    spatial.reference = held_at(0.0, 5);
    // The planar open loop's three torque signals, after zero torque about x and y.
    let ControllerConfig::OpenLoop(config) = &planar.controllers[0].controller else {
        panic!("the open-loop preset runs open loop")
    };
    let mut signals = vec![TorqueSignal::default(); 2];
    signals.extend(config.torque.as_slice().iter().copied());
    set_open_loop_torques(&mut spatial, &signals);
    spatial
}

#[test]
fn paper_robot_as_urdf_attitude_controlled_reproduces_the_planar_closed_form() {
    let planar = presets::open_loop();
    let spatial = open_loop_on_spatial_paper_robot(RobotSpec::shipped(
        "paper-2link",
        BaseMode::AttitudeControlled,
    ));
    let a = run_scenario(&planar.validate().unwrap());
    let b = run_scenario(&spatial.validate().unwrap());
    let (a, b) = (&a.runs[0].series, &b.runs[0].series);
    assert!(b.len() > 100);
    let mut worst = 0.0f64;
    for (planar_i, spatial_i) in [(0, 2), (1, 3), (2, 4)] {
        for prefix in ["q", "qdot"] {
            let gap = max_gap(
                column(a, &format!("{prefix}{planar_i}")),
                column(b, &format!("{prefix}{spatial_i}")),
            );
            assert!(gap < 1e-12, "{prefix}{planar_i}: gap {gap:e}");
            worst = worst.max(gap);
        }
    }
    println!("largest gap to the planar closed form over 10 s: {worst:e}");
    for name in ["q0", "q1", "qdot0", "qdot1"] {
        let largest = column(b, name).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest < 1e-12, "out of plane {name} = {largest:e}");
    }
    // The base attitude is the rotation about z by the planar base angle.
    let psi = column(a, "q0");
    let (qw, qz) = (column(b, "base_qw"), column(b, "base_qz"));
    for k in 0..psi.len() {
        assert!((qw[k] - (psi[k] / 2.0).cos()).abs() < 1e-10);
        assert!((qz[k] - (psi[k] / 2.0).sin()).abs() < 1e-10);
    }
    // Attitude control changes the angular momentum; the linear momentum stays zero.
    let lz = column(b, "L_z");
    assert!(lz.iter().any(|v| v.abs() > 1e-3));
    for name in ["p_x", "p_y", "p_z"] {
        let largest = column(b, name).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest < 1e-10, "{name} = {largest:e}");
    }
}

#[test]
fn spatial_case3_converges_on_every_joint() {
    let checked = presets::spatial_case3().validate().unwrap();
    assert_eq!(checked.n(), 7);
    let outcome = run_scenario(&checked);
    for run in &outcome.runs {
        assert!(run.completed(), "{}: {:?}", run.label, run.stop);
        for c in &run.metrics.coordinates {
            let i = c.coordinate;
            let t = c
                .convergence_time
                .unwrap_or_else(|| panic!("{} joint {i} does not converge", run.label));
            assert!(t < 3.0, "{} joint {i} converges late: {t} s", run.label);
            let rmse = c.rmse.unwrap();
            assert!(rmse < 1e-4, "{} joint {i}: RMSE {rmse:e}", run.label);
        }
    }
}

/// The joint-limit margins (docs/SPEC.md §7.10) are those of the recorded true state and held
/// torque against examples/robots/satellite-7dof.urdf's limits (±6.2832 rad, 0.2 rad/s,
/// 200 N·m), recomputed here from every sample's columns.
#[test]
fn the_joint_limit_margins_are_those_of_the_recorded_samples() {
    let mut scenario = presets::spatial_case3();
    scenario.sim.duration = 1.0;
    scenario.metrics.window = Some([0.0, 1.0]);
    scenario.record.every = 1;
    let outcome = run_scenario(&scenario.validate().unwrap());
    let bound: f64 = "6.2832".parse().unwrap();
    for run in &outcome.runs {
        let got = run.limits.expect("the arm's URDF has limits");
        let (mut margin, mut rate, mut effort, mut over) = (f64::INFINITY, 0.0f64, 0.0f64, 0u64);
        let samples = column(&run.series, "t").len();
        for k in 0..samples {
            let mut exceeded = false;
            for i in 0..7 {
                let q = column(&run.series, &format!("q{i}"))[k];
                let m = (q + bound).min(bound - q);
                margin = margin.min(m);
                let r = column(&run.series, &format!("qdot{i}"))[k].abs() / 0.2;
                let e = column(&run.series, &format!("tau{i}"))[k].abs() / 200.0;
                rate = rate.max(r);
                effort = effort.max(e);
                exceeded |= m < 0.0 || r > 1.0 || e > 1.0;
            }
            if exceeded && k + 1 < samples {
                over += 1;
            }
        }
        assert_eq!(got.position_margin, Some(margin), "{}", run.label);
        assert_eq!(got.peak_rate_ratio, Some(rate), "{}", run.label);
        assert_eq!(got.peak_effort_ratio, Some(effort), "{}", run.label);
        assert_eq!(
            got.time_over_limits,
            over as f64 * 1e-3,
            "{}: {got:?}",
            run.label
        );
        // Every joint starts 0.2 rad from its reference: the rates pass the URDF's 0.2 rad/s.
        assert!(
            rate > 1.0 && got.time_over_limits > 0.0,
            "{}: {got:?}",
            run.label
        );
    }
}

/// The spatial presets as their docs describe them: they step at `dt = Tc = 1 ms` (the 7-joint
/// arm's modes are slow), and that step is accurate: on the open-loop preset, RK4 at 1 ms and at
/// 0.1 ms (the same held torques, sampled every 1 ms) agree to 1e-9 rad over 2 s. spatial-case3's
/// reference moves on five joints, and every joint starts 0.2 rad from it.
#[test]
fn the_spatial_presets_step_at_one_millisecond_which_is_accurate_here() {
    for s in [presets::spatial_open_loop(), presets::spatial_case3()] {
        assert_eq!((s.sim.dt, s.sim.control_period), (1e-3, 1e-3), "{}", s.name);
        assert_eq!(s.sim.duration, 10.0, "{}", s.name);
    }
    // spatial-case3 tracks slow sinusoids on five joints (constants on the two light rolls)
    // from a start 0.2 rad away from the reference in every joint.
    let case = presets::spatial_case3().validate().unwrap();
    let reference = |t: f64| {
        let (mut q, mut qd, mut qdd) = (Vector::<7>::zeros(), Vector::zeros(), Vector::zeros());
        ReferenceSignal::<7>::evaluate(case.reference(), t, &mut q, &mut qd, &mut qdd);
        q
    };
    let (start, later) = (reference(0.0), reference(2.0));
    for j in 0..7 {
        let moves = (later[j] - start[j]).abs() > 0.05;
        assert_eq!(
            moves,
            ![4, 6].contains(&j),
            "joint {j}: q_d(0) {} q_d(2) {}",
            start[j],
            later[j]
        );
        let gap = case.controllers()[0].q0[j] - start[j];
        assert!(
            (gap.abs() - 0.2).abs() < 1e-12,
            "joint {j} starts {gap} rad off"
        );
    }
    let run = |dt: f64| {
        let mut s = presets::spatial_open_loop();
        s.sim.duration = 2.0;
        s.sim.dt = dt;
        s.metrics.window = Some([1.0, 2.0]);
        let outcome = run_scenario(&s.validate().unwrap());
        outcome.runs.into_iter().next().unwrap()
    };
    let (coarse, fine) = (run(1e-3), run(1e-4));
    assert_eq!(coarse.series.len(), fine.series.len());
    for j in 0..7 {
        let name = format!("q{j}");
        let gap = max_gap(column(&coarse.series, &name), column(&fine.series, &name));
        assert!(gap < 1e-9, "{name}: 1 ms and 0.1 ms differ by {gap:e} rad");
    }
}

#[test]
fn dual_arm_attitude_controlled_runs_with_sixteen_coordinates() {
    let mut s = presets::spatial_open_loop();
    s.robot = RobotSpec::shipped("satellite-dual-arm", BaseMode::AttitudeControlled);
    s.sim.duration = 1.0;
    s.metrics.window = Some([0.5, 1.0]);
    s.initial.q = NumberOrList::Number(0.1);
    s.reference = held_at(0.1, 16);
    s.controllers = vec![spacearm_sim::scenario::ControllerEntry::new(
        "NFTSMC",
        ControllerConfig::Nftsmc(NftsmcConfig::default()),
    )];
    let checked = s.validate().unwrap();
    assert_eq!(checked.n(), 16);
    let outcome = run_scenario(&checked);
    let run = &outcome.runs[0];
    assert!(run.completed(), "{:?}", run.stop);
    // Two arms: two end effectors recorded (the antenna on the bus is not one).
    assert!(run.series.column("ee1_z").is_some() && run.series.column("ee2_x").is_none());
}

fn invalid(text: &str) -> String {
    Scenario::from_toml_str(text)
        .unwrap()
        .validate()
        .unwrap_err()
        .to_string()
}

#[test]
fn spatial_keys_are_checked_with_their_paths() {
    let e = invalid("[robot]\nshipped = \"satellite-7dof\"\nmasses = [1.0, 2.0]");
    assert!(
        e.starts_with("robot.masses = given: expected no planar robot key next to robot.shipped"),
        "{e}"
    );
    let e = invalid("[robot]\nurdf = \"/no/such/robot.urdf\"");
    assert!(
        e.starts_with("robot.urdf = \"/no/such/robot.urdf\": expected a loadable URDF file"),
        "{e}"
    );
    assert!(e.contains("No such file"), "{e}");
    let e = invalid("[robot]\nshipped = \"hubble\"");
    assert!(e.contains("robot.shipped = \"hubble\": expected one of the shipped robots [\"paper-2link\", \"satellite-7dof\", \"satellite-dual-arm\"]"), "{e}");
    let e = invalid("[robot]\nbase = \"attitude-controlled\"");
    assert!(
        e.starts_with(
            "robot.base = \"attitude-controlled\": expected no robot.base for the planar robot"
        ),
        "{e}"
    );
    let e = invalid("[robot]\nurdf = \"a.urdf\"\nshipped = \"satellite-7dof\"");
    assert!(
        e.contains("either robot.urdf or robot.shipped, not both"),
        "{e}"
    );
    let err = Scenario::from_toml_str("[robot]\nshipped = \"satellite-7dof\"\nbase = \"tumbling\"")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unknown variant `tumbling`") && err.contains("free-floating"),
        "{err}"
    );
    // A perturbed nominal model of a URDF robot scales masses and inertias, not lengths.
    let base = "[robot]\nshipped = \"satellite-7dof\"\n[reference]\nkind = \"custom\"\ncoordinates = [{ kind = \"constant\", value = 0.0 }, { kind = \"constant\", value = 0.0 }, { kind = \"constant\", value = 0.0 }, { kind = \"constant\", value = 0.0 }, { kind = \"constant\", value = 0.0 }, { kind = \"constant\", value = 0.0 }, { kind = \"constant\", value = 0.0 }]\n[initial]\nq = 0.1\n[[controllers]]\nlabel = \"a\"\nkind = \"nftsmc\"\n";
    let e = invalid(&format!(
        "{base}[nominal]\nkind = \"perturbed\"\nlength_error = 0.1\n"
    ));
    assert!(e.starts_with("nominal.length_error = "), "{e}");
    let e = invalid(&format!(
        "{base}[nominal]\nkind = \"perturbed\"\nmass_error = [0.1, 0.2]\n"
    ));
    assert!(e.contains("nominal.mass_error") && e.contains('8'), "{e}");
    let ok = Scenario::from_toml_str(&format!(
        "{base}[nominal]\nkind = \"perturbed\"\nmass_error = 0.1\ninertia_error = -0.1\n"
    ))
    .unwrap()
    .validate()
    .unwrap();
    let nominal = ok.nominal().robot.spatial().unwrap().model();
    let plant = ok.robot().spatial().unwrap().model();
    assert!((nominal.total_mass() - 1.1 * plant.total_mass()).abs() < 1e-9);
}

#[test]
fn a_relative_urdf_path_is_read_from_the_scenario_files_folder() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir(&robots).unwrap();
    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    );
    std::fs::copy(shipped, robots.join("arm.urdf")).unwrap();
    let mut s = presets::spatial_case3();
    s.robot = RobotSpec::urdf("robots/arm.urdf", BaseMode::FreeFloating);
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, s.to_toml_string().unwrap()).unwrap();
    // Loaded from elsewhere: the path is the file's folder's, not the working directory's.
    let loaded = Scenario::load(&file).unwrap();
    assert_eq!(
        loaded.robot.urdf.as_deref(),
        Some(robots.join("arm.urdf").to_string_lossy().as_ref())
    );
    let checked = loaded.validate().unwrap();
    let shipped = Robot::from_file(shipped).unwrap();
    assert_eq!(checked.robot().spatial().unwrap().model(), &shipped.model);
    let tree = spacearm_sim::source::scenario_tree(&file.to_string_lossy()).unwrap();
    assert_eq!(
        tree["robot"]["urdf"].as_str(),
        Some(robots.join("arm.urdf").to_string_lossy().as_ref())
    );
}

#[test]
fn a_urdf_robot_keeps_the_base_mode_it_is_given() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/paper-2link.urdf"
    );
    let scenario =
        open_loop_on_spatial_paper_robot(RobotSpec::urdf(file, BaseMode::AttitudeControlled));
    let checked = scenario.validate().unwrap();
    let robot = checked.robot().spatial().unwrap();
    assert_eq!(robot.base(), BaseMode::AttitudeControlled);
    // Three attitude coordinates before the two joints.
    assert_eq!(checked.n(), 5);
    let shipped = SpatialRobot::shipped("paper-2link", BaseMode::AttitudeControlled, "robot");
    assert_eq!(robot.model(), shipped.unwrap().model());
    // And so does its scenario file.
    let back = Scenario::from_toml_str(&scenario.to_toml_string().unwrap()).unwrap();
    assert_eq!(back.robot.base, Some(BaseMode::AttitudeControlled));
}

/// The paper's robot as URDF (examples/robots/paper-2link.urdf) with a third link of 2 kg,
/// `izz = 1` kg·m², 1 m long with its centre of mass at 0.5 m, every joint axis along z. Its
/// joint comes after the other two in the file, so it is the third coordinate (file order).
fn planar_three_link_urdf() -> String {
    let shipped = spacearm_sim::spatial::SHIPPED_ROBOTS
        .iter()
        .find(|(name, _)| *name == "paper-2link")
        .unwrap()
        .1;
    let tip_joint = r#"<joint name="tip_frame" type="fixed">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="link2"/>"#;
    let link3_then_tip_joint = r#"<link name="link3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tip_frame" type="fixed">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="link3"/>"#;
    assert!(shipped.contains(tip_joint));
    shipped.replace(tip_joint, link3_then_tip_joint)
}

#[test]
fn a_free_floating_urdf_robot_of_three_joints_is_the_planar_chain_with_a_free_base() {
    // Three coordinates is also the size of the paper's planar robot, whose closed form the
    // scenario tries first: a spatial robot of three joints must still run on its spatial
    // model. Checked against an independent formulation: the planar chain of the same four
    // bodies (SPEC §1) with no torque on its base, whose base then turns freely at zero
    // momentum as the free-floating base does, under the same joint torques.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three-link.urdf");
    std::fs::write(&path, planar_three_link_urdf()).unwrap();
    let torques = [
        TorqueSignal::new(0.0, &[spacearm_control::Harmonic::sin(3.0, 1.3)]),
        TorqueSignal::new(0.0, &[spacearm_control::Harmonic::cos(2.0, 0.7)]),
        TorqueSignal::new(0.5, &[spacearm_control::Harmonic::sin(-1.5, 2.1)]),
    ];
    let mut spatial = presets::open_loop();
    spatial.sim.duration = 3.0;
    spatial.metrics.window = Some([1.5, 3.0]);
    spatial.robot = RobotSpec::urdf(path.to_str().unwrap(), BaseMode::FreeFloating);
    // No disturbance: the paper's acts per coordinate, and the coordinates differ by the base.
    spatial.disturbance = Vec::new();
    spatial.initial.q = NumberOrList::List(vec![0.3, 0.5, -0.4]);
    spatial.reference = held_at(0.0, 3);
    set_open_loop_torques(&mut spatial, &torques);

    let mut planar = spatial.clone();
    planar.robot = RobotSpec::lists(
        vec![40.0, 4.0, 3.0, 2.0],
        vec![16.67, 1.5, 1.5, 1.0],
        vec![1.0; 4],
        vec![0.0, 0.5, 0.5, 0.5],
    );
    planar.initial.q = NumberOrList::List(vec![0.0, 0.3, 0.5, -0.4]);
    planar.reference = held_at(0.0, 4);
    let mut with_free_base = vec![TorqueSignal::default()];
    with_free_base.extend(torques);
    set_open_loop_torques(&mut planar, &with_free_base);

    let a = run_scenario(&planar.validate().unwrap());
    let b = run_scenario(&spatial.validate().unwrap());
    let (a, b) = (&a.runs[0].series, &b.runs[0].series);
    assert!(b.len() > 100);
    let mut worst = 0.0f64;
    for joint in 0..3 {
        for prefix in ["q", "qdot"] {
            let gap = max_gap(
                column(a, &format!("{prefix}{}", joint + 1)),
                column(b, &format!("{prefix}{joint}")),
            );
            assert!(gap < 1e-9, "{prefix}{joint}: gap {gap:e}");
            worst = worst.max(gap);
        }
    }
    println!("largest gap to the planar chain over 3 s: {worst:e}");
    // The base turns by reaction, as the planar base angle does, at zero momentum.
    let psi = column(a, "q0");
    assert!(psi.iter().any(|v| v.abs() > 0.01), "the base turns");
    let qz = column(b, "base_qz");
    for k in 0..psi.len() {
        assert!(
            (qz[k] - (psi[k] / 2.0).sin()).abs() < 1e-9,
            "base yaw at row {k}"
        );
    }
    for name in ["p_x", "p_y", "p_z", "L_x", "L_y", "L_z"] {
        let largest = column(b, name).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest < 1e-10, "{name} = {largest:e}");
    }
}
