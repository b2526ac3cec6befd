//! End-effector tasks (docs/SPEC.md §7.9): a reach through the resolved-rate layer converges;
//! the recorded task columns are the model's forward kinematics of the recorded base pose and
//! joints, and agree with Pinocchio's; the `[task]` keys' errors name the key.

use std::path::{Path, PathBuf};
use std::process::Command;

use spacearm_model::Vector;
use spacearm_model::spatial::chart::log_so3;
use spacearm_model::spatial::{
    FloatingState, FreeFloating, SpatialData, frame_pose, quaternion_to_rotation, task_error,
};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::{BaseMode, Scenario};
use spacearm_sim::spatial::SpatialRobot;
use spacearm_sim::task::{BaseAttitudeSource, NullSpace, TaskCoordinates};
use spacearm_sim::{RunOutcome, TimeSeries};

fn column<'a>(series: &'a TimeSeries, name: &str) -> &'a [f64] {
    series
        .column(name)
        .unwrap_or_else(|| panic!("column {name} recorded"))
}

fn task(run: &RunOutcome) -> spacearm_sim::task_layer::TaskMetrics {
    run.task
        .unwrap_or_else(|| panic!("{}: task metrics", run.label))
}

/// The recorded base pose and joints at row `k` as a floating state (rates unused).
fn state_at(series: &TimeSeries, k: usize) -> FloatingState<7> {
    let at = |name: &str| column(series, name)[k];
    let mut s = FloatingState::<7>::at_rest(Vector::<7>::from_fn(|i, _| at(&format!("q{i}"))));
    s.position = spacearm_model::spatial::Vec3::new(at("base_x"), at("base_y"), at("base_z"));
    s.orientation = [at("base_qw"), at("base_qx"), at("base_qy"), at("base_qz")];
    s
}

#[test]
fn a_reach_converges_and_records_the_forward_kinematics() {
    let mut scenario = presets::spatial_reach();
    scenario.record.every = 50;
    let checked = scenario.validate().unwrap();
    let outcome = run_scenario(&checked);
    for run in &outcome.runs {
        assert!(run.completed(), "{}: {:?}", run.label, run.stop);
        let t = task(run);
        println!("{}: {t:?}", run.label);
        assert!(t.sigma_min > 0.05, "{}: far from singular", run.label);
        let limits = run.limits.expect("the arm's URDF has limits");
        // The task-space entry has its own checks (`task_space.rs`).
        if run.label.starts_with("NFTSMC") && !run.label.ends_with("(task space)") {
            // Measured (release build, `spacearm run spatial-reach`): final errors of a few µm
            // and µrad, inside 1 mm and 1 mrad from 5.8 s on at the latest (NFTSMC-WNN from
            // t = 0), within the arm's rate and effort limits throughout. The tolerance leaves a
            // factor of 20 below the task's own 1 mm / 1 mrad.
            assert!(t.final_position_error < 5e-5, "{}: {t:?}", run.label);
            assert!(
                t.final_orientation_error.unwrap() < 5e-5,
                "{}: {t:?}",
                run.label
            );
            assert!(t.position_convergence_time.unwrap() <= 10.0, "{t:?}");
            assert!(t.orientation_convergence_time.unwrap() <= 10.0, "{t:?}");
            assert!(limits.peak_rate_ratio.unwrap() <= 1.0, "{limits:?}");
            assert!(limits.peak_effort_ratio.unwrap() <= 1.0, "{limits:?}");
            assert_eq!(limits.time_over_limits, 0.0, "{limits:?}");
        }
        if run.label == "NFTSMC-WNN" {
            assert_eq!(t.position_convergence_time, Some(0.0), "{t:?}");
            assert_eq!(t.orientation_convergence_time, Some(0.0), "{t:?}");
        }
        // The approach was slowed to keep the rates (by 1.1 s, measured), never stopped.
        assert!(t.path_delay > 0.5 && t.path_delay < 2.0, "{t:?}");
        assert_eq!(t.rate_saturation_time, 0.0, "{t:?}");
        // The base turns by reaction: an excursion of about 0.2 rad.
        assert!(t.base_attitude_excursion > 0.05, "{t:?}");
    }

    // The recorded pose is the plant's forward kinematics of the recorded base pose and joints;
    // the recorded error is that pose against the recorded target.
    let run = &outcome.runs[0];
    let series = &run.series;
    let robot = SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
    let tool = robot.robot().frame("tool").unwrap();
    let mut data = SpatialData::new();
    let rows = series.len();
    assert!(rows > 100);
    for k in 0..rows {
        let pose = frame_pose(robot.model(), &mut data, &state_at(series, k), tool);
        let at = |name: &str| column(series, name)[k];
        let recorded = [at("task_x"), at("task_y"), at("task_z")];
        for (axis, v) in recorded.iter().enumerate() {
            assert!((v - pose.translation[axis]).abs() < 1e-12, "row {k}");
        }
        let r = log_so3(&pose.rotation);
        assert!(
            (r - spacearm_model::spatial::Vec3::new(at("task_rx"), at("task_ry"), at("task_rz")))
                .norm()
                < 1e-12
        );
        // The error against the recorded target.
        let target = spacearm_model::spatial::Pose::new(
            spacearm_model::spatial::chart::exp_so3(&spacearm_model::spatial::Vec3::new(
                at("task_d_rx"),
                at("task_d_ry"),
                at("task_d_rz"),
            )),
            spacearm_model::spatial::Vec3::new(at("task_d_x"), at("task_d_y"), at("task_d_z")),
        );
        let (e_p, e_o) = task_error(&pose, &target);
        assert!((e_p.x - at("task_ex")).abs() < 1e-12 && (e_o.z - at("task_erz")).abs() < 1e-9);
    }
    // The target is the preset's at the end of the path.
    let last = rows - 1;
    let end = [
        column(series, "task_d_x")[last],
        column(series, "task_d_y")[last],
        column(series, "task_d_z")[last],
    ];
    assert_eq!(end, [2.1981, 1.0674, -1.6387]);

    oracle_forward_kinematics(series, rows);
}

/// Pinocchio's forward kinematics of the recorded base pose and joints (a free-flyer root) gives
/// the recorded tool position to 1e-9 m. Skipped, with a message, without an interpreter that
/// imports `pinocchio` (`SPACEARM_PYTHON`), unless `SPACEARM_REQUIRE_ORACLES=1`.
fn oracle_forward_kinematics(series: &TimeSeries, rows: usize) {
    let python = match std::env::var_os("SPACEARM_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => {
            assert_ne!(
                std::env::var("SPACEARM_REQUIRE_ORACLES").as_deref(),
                Ok("1"),
                "SPACEARM_REQUIRE_ORACLES=1 but no SPACEARM_PYTHON"
            );
            println!("SKIPPED: Pinocchio forward kinematics: no SPACEARM_PYTHON");
            return;
        }
    };
    let urdf =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/robots/satellite-7dof.urdf");
    let mut lines = String::new();
    for k in (0..rows).step_by(7) {
        let at = |name: &str| column(series, name)[k];
        // Pinocchio's free flyer: position, quaternion (x, y, z, w), then the joints.
        let mut q = vec![at("base_x"), at("base_y"), at("base_z")];
        q.extend([at("base_qx"), at("base_qy"), at("base_qz"), at("base_qw")]);
        q.extend((0..7).map(|i| at(&format!("q{i}"))));
        q.extend([at("task_x"), at("task_y"), at("task_z")]);
        lines.push_str(
            &q.iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" "),
        );
        lines.push('\n');
    }
    let script = r#"
import sys, numpy as np, pinocchio as pin
model = pin.buildModelFromUrdf(sys.argv[1], pin.JointModelFreeFlyer())
data = model.createData()
frame = model.getFrameId("tool")
worst = 0.0
for line in sys.stdin:
    v = np.array([float(x) for x in line.split()])
    q, recorded = v[:14], v[14:]
    q[3:7] /= np.linalg.norm(q[3:7])
    pin.framesForwardKinematics(model, data, q)
    worst = max(worst, np.abs(data.oMf[frame].translation - recorded).max())
print(worst)
"#;
    let mut child = Command::new(&python)
        .args(["-c", script, &urdf.display().to_string()])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the oracle interpreter runs");
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(lines.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let worst: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    println!("Pinocchio forward kinematics: largest gap {worst:e} m");
    assert!(worst < 1e-9, "largest gap {worst} m");
}

/// The smallest singular value of `j` (m × 7) by nalgebra's SVD.
fn smallest_singular_value<const M: usize>(j: &nalgebra::SMatrix<f64, M, 7>) -> f64 {
    nalgebra::DMatrix::from_column_slice(M, 7, j.as_slice())
        .svd(false, false)
        .singular_values
        .min()
}

#[test]
fn the_recorded_sigma_min_is_that_of_the_plants_generalized_jacobian_at_the_true_state() {
    // The monitor computes `J*` on the plant's model at the true joints, the base attitude that
    // of the plant's integration (the one the base columns record), and records its smallest
    // singular value at every recorded sample, the least of which is the metric. Recomputed
    // here from the recorded state by an SVD; the same with the controllers' nominal model
    // (masses and inertias 10 % off) differs.
    let mut scenario = presets::spatial_reach();
    scenario.controllers.truncate(1);
    scenario.sim.duration = 3.0;
    scenario.metrics.window = Some([2.0, 3.0]);
    scenario.record.every = 100;
    let errors: Vec<f64> = (0..8)
        .map(|i| if i % 2 == 0 { 0.1 } else { -0.1 })
        .collect();
    let inertia: Vec<f64> = errors.iter().map(|e| -e).collect();
    for coordinates in [TaskCoordinates::Pose, TaskCoordinates::Position] {
        let spec = scenario.task.as_mut().unwrap();
        spec.coordinates = coordinates;
        if coordinates == TaskCoordinates::Position {
            spec.target.as_mut().unwrap().rotation_vector = None;
        }
        let outcome = run_scenario(&scenario.validate().unwrap());
        let run = &outcome.runs[0];
        assert!(run.completed(), "{:?}", run.stop);
        let series = &run.series;
        let recorded = column(series, "task_sigma_min");
        let plant =
            SpatialRobot::shipped("satellite-7dof", BaseMode::FreeFloating, "robot").unwrap();
        let nominal = plant.perturbed(&errors, &inertia).unwrap();
        let tool = plant.robot().frame("tool").unwrap();
        let sigma = |robot: &SpatialRobot, k: usize| {
            let state = state_at(series, k);
            let rotation = quaternion_to_rotation(&state.orientation);
            let j = FreeFloating::<7>::new(robot.model())
                .unwrap()
                .generalized_jacobian(&state.q, &rotation, tool)
                .unwrap();
            match coordinates {
                TaskCoordinates::Pose => smallest_singular_value(&j),
                TaskCoordinates::Position => {
                    smallest_singular_value(&j.fixed_rows::<3>(0).into_owned())
                }
            }
        };
        let rows = series.len();
        assert!(rows > 20, "{rows}");
        let (mut gap, mut worst): (f64, f64) = (0.0, 0.0);
        let mut rises = 0;
        for k in (0..rows).step_by(3) {
            let expected = sigma(&plant, k);
            let relative = (recorded[k] - expected).abs() / expected;
            assert!(
                relative <= 1e-12,
                "{coordinates:?} row {k}: recorded {} against the SVD's {expected}",
                recorded[k]
            );
            worst = worst.max(relative);
            gap = gap.max((sigma(&nominal, k) - expected).abs() / expected);
            // A value above an earlier one: not the running minimum.
            if k > 0 && recorded[k] > recorded[..k].iter().copied().fold(f64::INFINITY, f64::min) {
                rises += 1;
            }
        }
        println!(
            "{coordinates:?}: recorded against the SVD: largest relative gap {worst:e}; the \
             nominal model's sigma_min is off by up to {gap:e}"
        );
        assert!(
            gap > 1e-6,
            "{coordinates:?}: the nominal model gives {gap:e}"
        );
        assert!(rises > 0, "{coordinates:?}: {recorded:?}");
        // The metric is the least over the recorded samples, bit for bit.
        let least = recorded.iter().copied().fold(f64::INFINITY, f64::min);
        let metric = task(run).sigma_min;
        assert_eq!(metric.to_bits(), least.to_bits(), "{metric} {least}");
    }
}

#[test]
fn dead_reckoning_the_base_with_the_nominal_model_is_offered_and_reported() {
    // The same reach with the base pose estimated from the measured joints and the nominal
    // model (10 % off per body): the run completes, and its task metrics say how far it got.
    let mut scenario = presets::spatial_reach();
    scenario.controllers.truncate(1);
    if let Some(task) = &mut scenario.task {
        task.base_attitude = BaseAttitudeSource::Estimated;
    }
    let outcome = run_scenario(&scenario.validate().unwrap());
    let t = task(&outcome.runs[0]);
    println!("estimated base: {t:?}");
    assert!(t.final_position_error.is_finite());
    // The estimate differs from the plant's attitude, so the true error is not the one the
    // layer drives to zero: it is larger than with the attitude sensor.
    assert!(t.final_position_error > 1e-4, "{t:?}");
}

#[test]
fn a_position_only_task_reports_no_orientation_metrics() {
    let mut scenario = presets::spatial_reach();
    scenario.controllers.truncate(1);
    scenario.sim.duration = 2.0;
    scenario.metrics.window = Some([1.0, 2.0]);
    let task = scenario.task.as_mut().unwrap();
    task.coordinates = TaskCoordinates::Position;
    task.target.as_mut().unwrap().rotation_vector = None;
    let outcome = run_scenario(&scenario.validate().unwrap());
    let t = task_metrics(&outcome.runs[0]);
    assert_eq!(t.final_orientation_error, None);
    assert_eq!(t.orientation_convergence_time, None);
    assert!(t.final_position_error < 1e-3, "{t:?}");
}

#[test]
fn the_reaction_null_space_keeps_the_base_stiller_on_a_position_reach() {
    // The reach of `spatial-reach`, position only (3 task rows on 7 joints leave 4 free), with
    // the null space spent on joint centring and then on the reaction null space: both reach the
    // target; the reaction null space turns the base less, and at a lower peak rate.
    let metrics = |null_space| {
        let mut scenario = presets::spatial_reach();
        scenario.controllers.truncate(1);
        let task = scenario.task.as_mut().unwrap();
        task.coordinates = TaskCoordinates::Position;
        task.target.as_mut().unwrap().rotation_vector = None;
        task.null_space = null_space;
        let outcome = run_scenario(&scenario.validate().unwrap());
        assert!(outcome.runs[0].completed(), "{:?}", outcome.runs[0].stop);
        task_metrics(&outcome.runs[0])
    };
    let centring = metrics(NullSpace::Centring);
    let reaction = metrics(NullSpace::Reaction);
    println!("centring: {centring:?}\nreaction: {reaction:?}");
    for t in [&centring, &reaction] {
        assert!(t.final_position_error < 1e-3, "{t:?}");
        assert_eq!(t.position_convergence_time, Some(0.0), "{t:?}");
    }
    // Measured (release build): excursion 0.058 rad against 0.077 rad (-25 %), peak rate 0.016
    // rad/s against 0.019 rad/s. The base's third axis is one the four spare joints can hardly
    // turn it about (the smallest singular value of `J_w P` is below 1e-2), so it stays.
    assert!(
        reaction.base_attitude_excursion < 0.85 * centring.base_attitude_excursion,
        "reaction {} vs centring {}",
        reaction.base_attitude_excursion,
        centring.base_attitude_excursion
    );
    assert!(reaction.base_peak_rate < centring.base_peak_rate);
}

#[test]
fn a_tumbling_client_is_matched_in_pose_and_twist() {
    // `spatial-capture`: the servicer's base drifts at 1 deg/s, the grasp frame drifts and
    // tumbles; NFTSMC-WNN follows it within 1 mm and 1 mrad from 4.9 s on, within the arm's
    // limits, and matches its twist over the last second to 1 mm/s and 1 mrad/s (measured:
    // 6.6e-4 m, 3.8e-4 rad, 4.4e-4 m/s, 4.5e-4 rad/s at the end). The recorded target is where
    // the client's motion puts the grasp frame at the end.
    let mut scenario = presets::spatial_capture();
    scenario.controllers.truncate(1);
    let checked = scenario.validate().unwrap();
    let outcome = run_scenario(&checked);
    let run = &outcome.runs[0];
    assert!(run.completed(), "{:?}", run.stop);
    let t = task(run);
    println!("{t:?}");
    assert!(t.position_convergence_time.unwrap() <= 10.0, "{t:?}");
    assert!(t.orientation_convergence_time.unwrap() <= 10.0, "{t:?}");
    assert!(t.final_position_error < 1e-3, "{t:?}");
    assert!(t.final_orientation_error.unwrap() < 1e-3, "{t:?}");
    assert!(checked.drift().is_some());
    let limits = run.limits.unwrap();
    assert!(limits.peak_rate_ratio.unwrap() <= 1.0, "{limits:?}");
    assert_eq!(limits.time_over_limits, 0.0, "{limits:?}");
    assert!(t.final_relative_speed.unwrap() < 1e-3, "{t:?}");
    assert!(t.final_relative_angular_speed.unwrap() < 1e-3, "{t:?}");
    let task = checked.task().unwrap();
    let series = &run.series;
    let last = column(series, "t").len() - 1;
    let end = column(series, "t")[last];
    let (pose, _, _) = task.motion.at(task.target().unwrap(), end);
    let recorded = spacearm_model::spatial::Vec3::new(
        column(series, "task_d_x")[last],
        column(series, "task_d_y")[last],
        column(series, "task_d_z")[last],
    );
    assert!(
        (recorded - pose.translation).norm() < 1e-12,
        "{recorded} vs {}",
        pose.translation
    );
    // The client moved: the grasp frame is centimetres from where it started.
    assert!((pose.translation - task.target().unwrap().translation).norm() > 0.05);
}

#[test]
fn the_layer_keeps_the_joint_rates_by_slowing_the_approach() {
    // The reach without the torque limits, so that only the layer keeps to the arm's limits:
    // left to the minimum-jerk schedule the joints pass the 0.2 rad/s limit by about 40 %; with
    // the layer's clock the reference keeps to 0.85 of it and the joints to the limit, the
    // approach ending later by the clock's delay. The recorded clock never runs backwards or
    // faster than the run, and ends `path_delay` behind it.
    let run = |keep: bool| {
        let mut scenario = presets::spatial_reach();
        scenario.controllers.truncate(1);
        scenario.sim.torque_limit = None;
        scenario.task.as_mut().unwrap().keep_rate_limits = keep;
        let outcome = run_scenario(&scenario.validate().unwrap());
        let run = outcome.runs.into_iter().next().unwrap();
        assert!(run.completed(), "{:?}", run.stop);
        run
    };
    let free = run(false);
    let kept = run(true);
    let (free_limits, kept_limits) = (free.limits.unwrap(), kept.limits.unwrap());
    println!("free: {free_limits:?}\nkept: {kept_limits:?}");
    assert!(
        free_limits.peak_rate_ratio.unwrap() > 1.3,
        "{free_limits:?}"
    );
    assert!(
        kept_limits.peak_rate_ratio.unwrap() <= 1.0,
        "{kept_limits:?}"
    );
    let (tf, tk) = (task(&free), task(&kept));
    assert_eq!((tf.path_delay, tf.slowed_time), (0.0, 0.0), "{tf:?}");
    assert!(
        tk.path_delay > 0.5 && tk.slowed_time > tk.path_delay,
        "{tk:?}"
    );
    // The same reference rates as recorded: the layer's reference is within 0.85 of the limit.
    for i in 0..7 {
        let peak = column(&kept.series, &format!("qdot_d{i}"))
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak <= 0.85 * 0.2 * (1.0 + 1e-12), "joint {i}: {peak}");
    }
    let (t, clock) = (
        column(&kept.series, "t"),
        column(&kept.series, "task_clock"),
    );
    let free_clock = column(&free.series, "task_clock");
    assert_eq!(column(&free.series, "t"), free_clock);
    for k in 1..t.len() {
        let advance = clock[k] - clock[k - 1];
        assert!(
            advance >= 0.0 && advance <= (t[k] - t[k - 1]) * (1.0 + 1e-9),
            "row {k}: {advance}"
        );
    }
    let last = t.len() - 1;
    assert!((t[last] - clock[last] - tk.path_delay).abs() < 1e-9);
    // Both reach the target: from 10 s on within 1 mm and 1 mrad.
    for tm in [&tf, &tk] {
        assert!(tm.position_convergence_time.unwrap() <= 10.0, "{tm:?}");
        assert!(tm.final_position_error < 5e-5, "{tm:?}");
    }
}

#[test]
fn the_walkthroughs_reach_from_a_urdf_file_gets_there_within_the_limits() {
    // docs/reaching.md: examples/reach.toml, written by hand with its robot from a URDF file, no
    // disturbance and the exact model. Measured (release build): within 1 mm and 1 mrad of the
    // path throughout, ending 1.2e-6 m and 8.1e-7 rad from the target, the approach 1.09 s
    // late, at most 0.86 of the rate limit and at the 200 N·m clip.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/reach.toml");
    let scenario = Scenario::load(path).unwrap();
    let outcome = run_scenario(&scenario.validate().unwrap());
    let run = &outcome.runs[0];
    assert!(run.completed(), "{:?}", run.stop);
    let t = task(run);
    println!("{t:?}\n{:?}", run.limits);
    assert_eq!(t.position_convergence_time, Some(0.0), "{t:?}");
    assert_eq!(t.orientation_convergence_time, Some(0.0), "{t:?}");
    assert!(t.final_position_error < 5e-5 && t.final_orientation_error.unwrap() < 5e-5);
    assert!(t.path_delay > 0.5, "{t:?}");
    let limits = run.limits.unwrap();
    assert!(limits.peak_rate_ratio.unwrap() <= 1.0, "{limits:?}");
    assert!(limits.peak_effort_ratio.unwrap() <= 1.0, "{limits:?}");
    assert_eq!(limits.time_over_limits, 0.0);
}

#[test]
fn a_moving_target_that_leaves_the_reach_is_refused_with_when() {
    let with = |f: &dyn Fn(&mut spacearm_sim::task::TargetSpec)| {
        let mut scenario = presets::spatial_capture();
        f(scenario.task.as_mut().unwrap().target.as_mut().unwrap());
        refused(&scenario)
    };
    let e = with(&|t| t.velocity = Some([0.5, 0.0, 0.0]));
    assert!(
        e.contains("task.target.position") && e.contains("at t = "),
        "{e}"
    );
    let e = with(&|t| t.angular_velocity = Some([f64::NAN, 0.0, 0.0]));
    assert!(e.contains("task.target.angular_velocity"), "{e}");
}

fn task_metrics(run: &RunOutcome) -> spacearm_sim::task_layer::TaskMetrics {
    task(run)
}

/// The error of `scenario`, as text.
fn refused(scenario: &Scenario) -> String {
    scenario.validate().expect_err("refused").to_string()
}

#[test]
fn bad_task_keys_are_refused_naming_the_key() {
    let base = presets::spatial_reach();
    let with = |f: &dyn Fn(&mut spacearm_sim::task::TaskSpec)| {
        let mut s = base.clone();
        f(s.task.as_mut().unwrap());
        refused(&s)
    };
    let e = with(&|t| t.frame = "elbow".into());
    assert!(
        e.contains("task.frame") && e.contains("\"elbow\"") && e.contains("a link"),
        "{e}"
    );
    let e = with(&|t| t.frame = "bus".into());
    assert!(
        e.contains("task.frame") && e.contains("fixed to the base"),
        "{e}"
    );
    let e = with(&|t| t.duration = Some(0.0));
    assert!(e.contains("task.duration") && e.contains("positive"), "{e}");
    let e = with(&|t| t.duration = Some(f64::NAN));
    assert!(e.contains("task.duration"), "{e}");
    let e = with(&|t| t.target.as_mut().unwrap().position = [40.0, 0.0, 0.0]);
    assert!(
        e.contains("task.target.position") && e.contains("reach"),
        "{e}"
    );
    let e = with(&|t| t.target.as_mut().unwrap().quaternion = Some([1.0, 0.0, 0.0, 0.0]));
    assert!(
        e.contains("task.target") && e.contains("one target attitude"),
        "{e}"
    );
    let e = with(&|t| {
        t.target.as_mut().unwrap().rotation_vector = None;
        t.target.as_mut().unwrap().quaternion = Some([1.0, 1.0, 0.0, 0.0]);
    });
    assert!(
        e.contains("task.target.quaternion") && e.contains("unit"),
        "{e}"
    );
    let e = with(&|t| t.gain = -1.0);
    assert!(e.contains("task.gain"), "{e}");
    for margin in [0.0, 1.5, f64::NAN, -0.2] {
        let e = with(&|t| t.rate_margin = margin);
        assert!(
            e.contains("task.rate_margin") && e.contains("(0, 1]"),
            "{e}"
        );
    }
    let e = with(&|t| t.coordinates = TaskCoordinates::Position);
    assert!(e.contains("task.target.rotation_vector"), "{e}");
    // Only on spatial, free-floating robots.
    let mut planar = presets::case3();
    planar.task = base.task.clone();
    let e = refused(&planar);
    assert!(e.contains("task") && e.contains("spatial robot"), "{e}");
    // A target within reach but given as a unit quaternion is accepted; so is the same file
    // read back.
    let mut s = base.clone();
    let text = s.to_toml_string().unwrap();
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    let t = s.task.as_mut().unwrap();
    t.target.as_mut().unwrap().rotation_vector = None;
    t.target.as_mut().unwrap().quaternion = Some([0.0, 0.0, 1.0, 0.0]);
    s.validate().unwrap();
    // A task scenario need not give a joint reference (the layer makes it): the default, the
    // paper's three-coordinate one, then holds the 7 initial joints instead of being refused.
    let mut s = base.clone();
    s.reference = spacearm_sim::scenario::ReferenceSpec::default();
    let checked = s.validate().unwrap();
    let held: Vec<f64> = checked
        .reference()
        .coordinates()
        .iter()
        .map(|c| c.jet(3.0).0)
        .collect();
    assert_eq!(held, vec![0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2]);
    // Without a task it is refused, naming the key.
    s.task = None;
    assert!(refused(&s).contains("reference.kind"));
}
