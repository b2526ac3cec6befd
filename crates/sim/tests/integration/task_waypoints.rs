//! Timed waypoints of an end-effector task (docs/SPEC.md §7.9): the desired pose passes each
//! waypoint at its time along minimum-jerk segments at rest at every waypoint, the clock that
//! keeps the joint rate limits runs through the segments, a closed loop passes each waypoint,
//! and bad waypoints are refused naming the key path.

use spacearm_model::spatial::chart::{exp_so3, log_so3};
use spacearm_model::spatial::{Pose, Vec3, task_error};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::Scenario;
use spacearm_sim::task::{TaskCoordinates, TaskSpec, WaypointSpec};
use spacearm_sim::{RunOutcome, TimeSeries};

fn column<'a>(series: &'a TimeSeries, name: &str) -> &'a [f64] {
    series
        .column(name)
        .unwrap_or_else(|| panic!("column {name} recorded"))
}

/// The three waypoints of examples/reach-waypoints.toml: halfway there in attitude, the turn
/// finished, then the grasp pose of `spatial-reach` (s, m, rad).
fn waypoints() -> Vec<WaypointSpec> {
    let w = |time, position, rotation_vector| WaypointSpec {
        time,
        position,
        rotation_vector: Some(rotation_vector),
        quaternion: None,
    };
    vec![
        w(3.0, [2.3681, 0.8574, -1.7437], [-0.0252, -2.8633, -0.493]),
        w(6.0, [2.2581, 0.9774, -1.6537], [0.0354, -2.7457, -0.2695]),
        w(9.0, [2.1981, 1.0674, -1.6387], [0.0777, -2.6472, -0.1112]),
    ]
}

/// `spatial-reach` (one controller, NFTSMC-WNN) through [`waypoints`] instead of its target.
fn through_waypoints() -> Scenario {
    let mut s = presets::spatial_reach();
    s.controllers.truncate(1);
    let task = s.task.as_mut().unwrap();
    task.target = None;
    task.duration = None;
    task.waypoints = Some(waypoints());
    s
}

fn only_run(scenario: &Scenario) -> RunOutcome {
    let outcome = run_scenario(&scenario.validate().unwrap());
    let run = outcome.runs.into_iter().next().unwrap();
    assert!(run.completed(), "{:?}", run.stop);
    run
}

fn pose_of(w: &WaypointSpec) -> Pose {
    Pose::new(
        exp_so3(&Vec3::from(w.rotation_vector.unwrap())),
        Vec3::from(w.position),
    )
}

/// Row `k`'s pose in the columns `{prefix}_x, ..., {prefix}_rz`.
fn recorded_pose(series: &TimeSeries, prefix: &str, k: usize) -> Pose {
    let at = |a: &str| column(series, &format!("{prefix}_{a}"))[k];
    Pose::new(
        exp_so3(&Vec3::new(at("rx"), at("ry"), at("rz"))),
        Vec3::new(at("x"), at("y"), at("z")),
    )
}

#[test]
fn the_desired_pose_is_each_waypoint_at_its_time_and_its_velocity_is_continuous() {
    // On the run's own clock (the rate limits not kept), the recorded desired pose at each
    // waypoint's time is the waypoint, to round-off.
    let mut scenario = through_waypoints();
    scenario.sim.duration = 10.0;
    scenario.metrics.window = None;
    scenario.task.as_mut().unwrap().keep_rate_limits = false;
    let run = only_run(&scenario);
    let t = column(&run.series, "t");
    for w in waypoints() {
        let k = t.iter().position(|&t| t == w.time).expect("a recorded row");
        let (e_p, e_o) = task_error(&recorded_pose(&run.series, "task_d", k), &pose_of(&w));
        assert!(
            e_p.norm() < 1e-14 && e_o.norm() < 1e-12,
            "t = {}: {e_p} {e_o}",
            w.time
        );
        assert_eq!(column(&run.series, "task_clock")[k], w.time);
    }
    // The path itself: at rest at every waypoint, from either side, and its velocity the
    // derivative of its position (central differences, to their truncation error) everywhere,
    // across the waypoints too.
    let checked = scenario.validate().unwrap();
    let task = checked.task().unwrap();
    let robot = checked.robot().spatial().unwrap();
    let path = task.path(robot.model(), &[0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2]);
    for w in waypoints() {
        for side in [-1.0, 1.0] {
            for h in [1e-3, 1e-4] {
                let v = path.at(w.time + side * h);
                // Min-jerk: the speed near a rest point falls as h², with the segment's scale.
                let scale = 60.0 * 0.3 / 9.0 * h * h;
                assert!(
                    v.linear_velocity.norm() <= scale && v.angular_velocity.norm() <= scale,
                    "{} {side} {h}: {} {}",
                    w.time,
                    v.linear_velocity.norm(),
                    v.angular_velocity.norm()
                );
            }
        }
    }
    let h = 1e-5;
    let mut worst = 0.0f64;
    for k in 1..1000 {
        let t = 0.01 * k as f64;
        let (a, b) = (path.at(t - h).pose, path.at(t + h).pose);
        let v = (b.translation - a.translation) / (2.0 * h);
        let w = a.rotation * log_so3(&(a.rotation.transpose() * b.rotation)) / (2.0 * h);
        let r = path.at(t);
        worst = worst
            .max((v - r.linear_velocity).norm())
            .max((w - r.angular_velocity).norm());
    }
    assert!(worst < 1e-7, "{worst}");
}

#[test]
fn a_closed_loop_passes_each_waypoint_with_the_clock_keeping_the_rates() {
    // NFTSMC-WNN behind the layer, under the disturbance and the perturbed nominal model, with
    // the rate limits kept: the clock runs slow in more than one segment, the joints stay within
    // their rate limits, and the tool passes each waypoint (the recorded true pose where the
    // recorded clock is nearest the waypoint's time). Measured (this test with --nocapture):
    // within 5.6e-5 m and 1.8e-5 rad of the first, 7.0e-5 m and 2.6e-5 rad of the second,
    // 1.1e-4 m and 4.9e-5 rad of the third, and 7.0e-6 m, 8.2e-6 rad from it at the end; the
    // tolerances are twice the largest.
    let run = only_run(&through_waypoints());
    let (clock, t) = (column(&run.series, "task_clock"), column(&run.series, "t"));
    let metrics = run.task.unwrap();
    let limits = run.limits.unwrap();
    assert!(limits.peak_rate_ratio.unwrap() <= 1.0, "{limits:?}");
    assert!(metrics.path_delay > 0.1, "{metrics:?}");
    for w in waypoints() {
        let k = (0..clock.len())
            .min_by(|&a, &b| {
                (clock[a] - w.time)
                    .abs()
                    .total_cmp(&(clock[b] - w.time).abs())
            })
            .unwrap();
        let (e_p, e_o) = task_error(&recorded_pose(&run.series, "task", k), &pose_of(&w));
        println!(
            "waypoint at {} s: passed at t = {} s (clock {}), {:.2e} m, {:.2e} rad",
            w.time,
            t[k],
            clock[k],
            e_p.norm(),
            e_o.norm()
        );
        assert!(e_p.norm() < 2.2e-4 && e_o.norm() < 1e-4, "{e_p} {e_o}");
        // The clock ran slow on the way to this waypoint: it is passed after its time.
        assert!(t[k] > w.time, "{} {}", t[k], w.time);
    }
    println!("{metrics:?}");
    assert!(
        metrics.final_position_error < 1.4e-5 && metrics.final_orientation_error.unwrap() < 1.7e-5,
        "{metrics:?}"
    );
}

#[test]
fn the_walkthroughs_waypoints_file_is_the_same_task() {
    // examples/reach-waypoints.toml gives, in TOML, the waypoints these tests use.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/reach-waypoints.toml"
    );
    let scenario = Scenario::load(path).unwrap();
    assert_eq!(scenario.task.unwrap().waypoints, Some(waypoints()));
    // And a scenario with waypoints reads back from its own TOML.
    let s = through_waypoints();
    assert_eq!(
        Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap(),
        s
    );
}

/// The error of `spatial-reach` with its task changed by `f`, as text.
fn refused(f: &dyn Fn(&mut TaskSpec)) -> String {
    let mut s = through_waypoints();
    f(s.task.as_mut().unwrap());
    s.validate().expect_err("refused").to_string()
}

#[test]
fn bad_waypoints_are_refused_naming_the_key_path() {
    let expect = |e: String, parts: &[&str]| {
        assert!(parts.iter().all(|p| e.contains(p)), "{e}");
    };
    let waypoint = |k: usize, f: &dyn Fn(&mut WaypointSpec)| {
        refused(&|t| f(&mut t.waypoints.as_mut().unwrap()[k]))
    };
    expect(
        waypoint(2, &|w| w.time = 6.0),
        &["task.waypoints[2].time", "6", "strictly increasing"],
    );
    expect(
        waypoint(1, &|w| w.time = 2.5),
        &[
            "task.waypoints[1].time",
            "2.5",
            "after task.waypoints[0].time",
        ],
    );
    expect(
        waypoint(0, &|w| w.time = 0.0),
        &["task.waypoints[0].time", "positive"],
    );
    expect(
        waypoint(0, &|w| w.time = f64::NAN),
        &["task.waypoints[0].time", "nan"],
    );
    expect(
        waypoint(1, &|w| w.position = [40.0, 0.0, 0.0]),
        &["task.waypoints[1].position", "40", "reach"],
    );
    expect(
        waypoint(2, &|w| w.position = [f64::INFINITY, 0.0, 0.0]),
        &["task.waypoints[2].position", "finite"],
    );
    expect(
        waypoint(1, &|w| w.rotation_vector = None),
        &["task.waypoints[1]", "no attitude", "\"pose\""],
    );
    expect(
        waypoint(0, &|w| w.quaternion = Some([1.0, 0.0, 0.0, 0.0])),
        &["task.waypoints[0]", "both", "one target attitude"],
    );
    expect(
        waypoint(2, &|w| {
            w.rotation_vector = None;
            w.quaternion = Some([0.9, 0.0, 0.0, 0.0]);
        }),
        &["task.waypoints[2].quaternion", "unit quaternion"],
    );
    expect(
        refused(&|t| t.coordinates = TaskCoordinates::Position),
        &["task.waypoints[0].rotation_vector", "given", "\"position\""],
    );
    expect(
        refused(&|t| t.waypoints = Some(Vec::new())),
        &["task.waypoints", "at least one waypoint"],
    );
    expect(
        refused(&|t| t.duration = Some(8.0)),
        &["task.duration", "no duration with task.waypoints"],
    );
    // A target, moving or not, with waypoints: one or the other.
    let target = presets::spatial_capture().task.unwrap().target;
    expect(
        refused(&|t| t.target = target.clone()),
        &["task.waypoints", "given with task.target", "not both"],
    );
    expect(
        refused(&|t| t.waypoints = None),
        &["task.target", "missing", "task.waypoints"],
    );
    // A position-only task through waypoints without attitudes is accepted.
    let mut s = through_waypoints();
    let task = s.task.as_mut().unwrap();
    task.coordinates = TaskCoordinates::Position;
    for w in task.waypoints.as_mut().unwrap() {
        w.rotation_vector = None;
    }
    s.validate().unwrap();
    // A target without a duration.
    let mut s = presets::spatial_reach();
    s.task.as_mut().unwrap().duration = None;
    let e = s.validate().expect_err("refused").to_string();
    expect(e, &["task.duration", "missing"]);
    // From a file: a moving waypoint is not a key.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/reach-waypoints.toml"
    );
    let text = std::fs::read_to_string(path).unwrap().replacen(
        "{ time = 3.0,",
        "{ time = 3.0, velocity = [0.1, 0.0, 0.0],",
        1,
    );
    assert!(text.contains("velocity"), "{text}");
    let e = Scenario::from_toml_str(&text)
        .expect_err("refused")
        .to_string();
    expect(e, &["velocity"]);
}
