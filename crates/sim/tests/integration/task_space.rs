//! Task-space NFTSMC-WNN (docs/SPEC.md §7.9, "Task-space sliding-mode control"): the closed loop
//! on `spatial-reach` meets the task's must-hold, and a `follow` key that cannot hold is refused
//! at check time, naming the key path.

use spacearm_control::{ComputedTorquePdConfig, ControllerConfig};
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;
use spacearm_sim::scenario::{Follow, Scenario};
use spacearm_sim::task_layer::{TASK_ORIENTATION_TOLERANCE, TASK_POSITION_TOLERANCE};

/// The label of the preset's task-space entry.
const TASK_SPACE: &str = "NFTSMC-WNN (task space)";

/// `preset` with its task-space entry alone.
fn task_space_only(mut s: Scenario) -> Scenario {
    s.controllers.retain(|c| c.follow == Follow::TaskSpace);
    assert_eq!(s.controllers.len(), 1);
    assert_eq!(s.controllers[0].label, TASK_SPACE);
    s
}

/// `spatial-reach` with its task-space entry alone.
fn task_space_reach() -> Scenario {
    task_space_only(presets::spatial_reach())
}

/// Runs `s` (one entry), recording every `every`-th sample, and checks what both presets'
/// must-hold asks of the pose and the limits: within 1 mm and 1 mrad at the end and from
/// `settled` s on, within the URDF's joint rate and effort limits.
fn run_within_limits(
    mut s: Scenario, every: u64, settled: f64, what: &str,
) -> spacearm_sim::task_layer::TaskMetrics {
    s.record.every = every;
    let outcome = run_scenario(&s.validate().unwrap());
    let run = &outcome.runs[0];
    assert!(run.completed(), "{:?}", run.stop);
    let t = run.task.expect("a task run has task metrics");
    let limits = run.limits.expect("the arm's URDF has limits");
    println!("{TASK_SPACE}{what}: {t:?}\n{limits:?}");
    assert!(t.final_position_error < TASK_POSITION_TOLERANCE, "{t:?}");
    assert!(
        t.final_orientation_error.unwrap() < TASK_ORIENTATION_TOLERANCE,
        "{t:?}"
    );
    assert!(t.position_convergence_time.unwrap() <= settled, "{t:?}");
    assert!(t.orientation_convergence_time.unwrap() <= settled, "{t:?}");
    assert!(limits.peak_rate_ratio.unwrap() <= 1.0, "{limits:?}");
    assert!(limits.peak_effort_ratio.unwrap() <= 1.0, "{limits:?}");
    assert_eq!(limits.time_over_limits, 0.0, "{limits:?}");
    t
}

#[test]
fn the_task_space_reach_holds_the_target_within_the_joint_limits() {
    // The must-hold of spatial-reach: within 1 mm and 1 mrad of the target from 10 s on (the
    // target is reached at 8 s plus the clock's delay), under the preset's disturbance and
    // perturbed model, within the URDF's joint rate and effort limits.
    let t = run_within_limits(task_space_reach(), 100, 10.0, "");
    // The same clocked path as the resolved-rate way: slowed to keep the rates, never stopped.
    assert!(t.path_delay > 0.0 && t.path_delay < 2.0, "{t:?}");
}

#[test]
fn the_task_space_capture_matches_the_tumbling_grasp_frame() {
    // The must-hold of spatial-capture: within 1 mm and 1 mrad of the moving grasp frame from
    // 15 s on, with the relative twist over the last second under 1 mm/s and 1 mrad/s, within
    // the joint limits.
    let s = task_space_only(presets::spatial_capture());
    let t = run_within_limits(s, 500, 15.0, " (capture)");
    assert!(t.final_relative_speed.unwrap() < 1e-3, "{t:?}");
    assert!(t.final_relative_angular_speed.unwrap() < 1e-3, "{t:?}");
}

#[test]
fn following_in_task_space_is_refused_where_it_cannot_hold() {
    let refused = |s: Scenario| s.validate().expect_err("refused").to_string();
    let expect = |e: String, parts: &[&str]| {
        assert!(parts.iter().all(|p| e.contains(p)), "{e}");
    };
    // No [task]: the spatial-case3 joint reference with a task-space entry.
    let mut s = presets::preset("spatial-case3").unwrap();
    s.controllers[0].follow = Follow::TaskSpace;
    expect(
        refused(s),
        &["controllers[0].follow", "task-space", "without a [task]"],
    );
    // A kind other than NFTSMC and NFTSMC-WNN.
    let mut s = task_space_reach();
    s.controllers[0].controller =
        ControllerConfig::ComputedTorquePd(ComputedTorquePdConfig::default());
    expect(
        refused(s),
        &[
            "controllers[0].follow",
            "task-space",
            "computed_torque_pd",
            "only nftsmc and nftsmc_wnn",
        ],
    );
    // The key as a file writes it reads back; an unknown value is refused naming it.
    let text = toml::to_string(&task_space_reach()).unwrap();
    assert!(text.contains("follow = \"task-space\""), "{text}");
    let back = Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back.controllers[0].follow, Follow::TaskSpace);
    let e = Scenario::from_toml_str(&text.replace("\"task-space\"", "\"joints\""))
        .expect_err("refused")
        .to_string();
    expect(
        e,
        &[
            "controllers[label = \"NFTSMC-WNN (task space)\"].follow",
            "joints",
            "\"resolved-rate\" or \"task-space\"",
        ],
    );
}
