//! The task figures draw the recorded columns: written for a run with a task and only then, the
//! error norms computed from `task_e*`, the paths and `task_sigma_min` as recorded, the target
//! where the scenario puts it.

use super::*;
use crate::figures::write_figures;
use spacearm_sim::presets;
use spacearm_sim::run::run_scenario;

/// `spatial-reach` over its first `duration` seconds, recorded every 10th sample.
fn reach(duration: f64) -> ScenarioOutcome {
    let mut scenario = presets::spatial_reach();
    scenario.sim.duration = duration;
    scenario.metrics.window = None;
    scenario.record.every = 10;
    run_scenario(&scenario.validate().expect("a valid scenario"))
}

fn column<'a>(series: &'a TimeSeries, name: &str) -> &'a [f64] {
    series.column(name).expect(name)
}

#[test]
fn the_task_figures_are_written_for_a_task_run_and_not_for_a_joint_space_one() {
    let dir = tempfile::tempdir().unwrap();
    let outcome = reach(0.5);
    let written = write_figures(&outcome, dir.path(), ImageFormat::Svg).unwrap();
    for stem in TASK_FIGURES {
        let path = dir.path().join(format!("{stem}.svg"));
        assert!(written.contains(&path), "{stem} in {written:?}");
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("NFTSMC-WNN"),
            "{stem}"
        );
    }
    // The path names the target, the error figure the tolerances.
    let read = |stem: &str| std::fs::read_to_string(dir.path().join(format!("{stem}.svg")));
    assert!(read("task_path").unwrap().contains("target"));
    let error = read("task_error").unwrap();
    assert!(error.contains("tolerance 1 mm") && error.contains("tolerance 1 mrad"));
    assert!(
        read("task_sigma")
            .unwrap()
            .contains("damping threshold 0.02")
    );

    // A spatial robot without a task: the spatial figures, none of the task's.
    let dir = tempfile::tempdir().unwrap();
    let mut scenario = presets::spatial_case3();
    scenario.sim.duration = 0.2;
    scenario.metrics.window = None;
    let outcome = run_scenario(&scenario.validate().unwrap());
    let written = write_figures(&outcome, dir.path(), ImageFormat::Svg).unwrap();
    assert!(
        written.iter().any(|p| p.ends_with("base_motion.svg")),
        "{written:?}"
    );
    for stem in TASK_FIGURES {
        assert!(!dir.path().join(format!("{stem}.svg")).exists(), "{stem}");
    }
    assert!(task_figures(&outcome).is_empty());
}

#[test]
fn the_figures_draw_the_recorded_columns() {
    let outcome = reach(0.6);
    let figures = task_figures(&outcome);
    let stems: Vec<_> = figures.iter().map(|(s, _)| *s).collect();
    assert_eq!(stems, TASK_FIGURES);
    let [(_, path), (_, error), (_, sigma)] = &figures[..] else {
        panic!("three figures");
    };
    assert_eq!(
        error.panels.len(),
        2,
        "a full-pose task: position and orientation"
    );
    assert_eq!(outcome.runs.len(), 4);
    for (r, run) in outcome.runs.iter().enumerate() {
        let s = &run.series;
        let rows = s.len();
        assert!(rows > 50, "{rows}");
        let t = column(s, "t");
        for k in [0, 1, rows / 3, rows / 2, rows - 1] {
            let at = |name: &str| column(s, name)[k];
            let e_p =
                (at("task_ex").powi(2) + at("task_ey").powi(2) + at("task_ez").powi(2)).sqrt();
            let e_o =
                (at("task_erx").powi(2) + at("task_ery").powi(2) + at("task_erz").powi(2)).sqrt();
            let line = |panel: usize| &error.panels[panel].lines[r];
            assert_eq!(line(0).label, run.label);
            assert_eq!((line(0).x[k], line(0).y[k]), (t[k], e_p), "run {r} row {k}");
            assert_eq!((line(1).x[k], line(1).y[k]), (t[k], e_o), "run {r} row {k}");
            // x–y, x–z, y–z.
            for (panel, (a, b)) in [
                ("task_x", "task_y"),
                ("task_x", "task_z"),
                ("task_y", "task_z"),
            ]
            .into_iter()
            .enumerate()
            {
                let line = &path.panels[panel].lines[r];
                assert_eq!((line.x[k], line.y[k]), (at(a), at(b)), "{a}–{b} row {k}");
            }
            let line = &sigma.panels[0].lines[r];
            assert_eq!((line.x[k], line.y[k]), (t[k], at("task_sigma_min")));
        }
        // Moving along the path: the error is not identically zero, sigma is a number.
        let ex = error.panels[0].lines[r]
            .y
            .iter()
            .copied()
            .fold(0.0, f64::max);
        assert!(ex > 0.0 && ex.is_finite(), "{}: {ex}", run.label);
        assert!(
            column(s, "task_sigma_min")
                .iter()
                .all(|v| v.is_finite() && *v > 0.0)
        );
    }
    // The reference (dashed) is the first run's task_d, and the target the scenario's, a point.
    let first = &outcome.runs[0].series;
    let lines = &path.panels[2].lines;
    let runs = outcome.runs.len();
    let reference = &lines[runs];
    assert!(reference.dashed && reference.label.is_empty());
    assert_eq!(&reference.x[..], column(first, "task_d_y"));
    assert_eq!(&reference.y[..], column(first, "task_d_z"));
    let target = &path.panels[0].lines[runs + 1];
    assert_eq!(target.label, "target (grey dot)");
    assert_eq!(
        (&target.x[..], &target.y[..]),
        (&[2.1981][..], &[1.0674][..])
    );
    // The tolerances and the damping threshold are drawn where they are.
    let guide = |figure: &Figure, panel: usize| figure.panels[panel].lines.last().unwrap().y[0];
    assert_eq!(guide(error, 0), TASK_POSITION_TOLERANCE);
    assert_eq!(guide(error, 1), TASK_ORIENTATION_TOLERANCE);
    assert_eq!(guide(sigma, 0), 0.02);
}

#[test]
fn a_position_only_task_has_no_orientation_panel() {
    let mut scenario = presets::spatial_reach();
    scenario.sim.duration = 0.05;
    scenario.metrics.window = None;
    let task = scenario.task.as_mut().unwrap();
    task.coordinates = TaskCoordinates::Position;
    task.target.as_mut().unwrap().rotation_vector = None;
    scenario.controllers.truncate(1);
    let outcome = run_scenario(&scenario.validate().unwrap());
    let figures = task_figures(&outcome);
    assert_eq!(figures[1].1.panels.len(), 1);
    assert_eq!(figures[1].1.panels[0].y.label, "|e_p| (m)");
}

#[test]
fn a_moving_target_is_drawn_along_its_path() {
    let spec = presets::spatial_capture().task.unwrap();
    let t: Vec<f64> = (0..=20).map(f64::from).collect();
    let path = target_positions(&spec, &t).unwrap();
    assert_eq!(path.len(), t.len());
    assert_eq!(path[0], spec.target.as_ref().unwrap().position);
    // A point of the client, turning about its drifting centre: its distance from the centre
    // stays, and it moves.
    let v = spec.target.as_ref().unwrap().velocity.unwrap();
    let c0 = spec.target.as_ref().unwrap().centre.unwrap();
    let distance = |k: usize| {
        (0..3)
            .map(|i| (path[k][i] - c0[i] - v[i] * t[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    for k in 1..t.len() {
        assert!((distance(k) - distance(0)).abs() < 1e-12, "{k}");
    }
    assert!(
        (0..3).any(|i| (path[20][i] - path[0][i]).abs() > 0.05),
        "{path:?}"
    );
    // A fixed target is one point.
    let fixed = presets::spatial_reach().task.unwrap();
    assert_eq!(
        target_positions(&fixed, &t).unwrap(),
        vec![fixed.target.as_ref().unwrap().position]
    );
}

#[test]
fn a_log_scale_when_the_values_span_a_decade() {
    assert!(spans_decades([0.01, 0.1]));
    assert!(!spans_decades([0.02, 0.15, f64::NAN, 0.0]));
    assert!(!spans_decades([]));
}

#[test]
fn waypoints_are_drawn_from_the_start_in_order() {
    // examples/reach-waypoints.toml's three waypoints, over a short run.
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/reach-waypoints.toml"
    );
    let mut scenario = Scenario::load(file).expect("the example loads");
    scenario.sim.duration = 0.05;
    scenario.metrics.window = None;
    scenario.controllers.truncate(1);
    let spec = scenario.task.clone().unwrap();
    let waypoints = spec.waypoints.clone().unwrap();
    assert_eq!(waypoints.len(), 3);
    let outcome = run_scenario(&scenario.validate().unwrap());
    let series = &outcome.runs[0].series;
    let start = [
        column(series, "task_x")[0],
        column(series, "task_y")[0],
        column(series, "task_z")[0],
    ];
    let marks = target_marks(&spec, column(series, spacearm_sim::TIME_COLUMN), start).unwrap();
    let mut expected = vec![start];
    expected.extend(waypoints.iter().map(|w| w.position));
    assert_eq!(marks, TargetMarks::Waypoints(expected.clone()));
    // The figure's grey line is those points, in every projection.
    let figures = task_figures(&outcome);
    let (stem, path) = &figures[0];
    assert_eq!(*stem, "task_path");
    for (panel, (a, b)) in path.panels.iter().zip([(0, 1), (0, 2), (1, 2)]) {
        let line = panel
            .lines
            .iter()
            .find(|l| l.colour == GREY && l.markers == Markers::Every)
            .expect("the waypoints' line");
        let xs: Vec<f64> = expected.iter().map(|p| p[a]).collect();
        let ys: Vec<f64> = expected.iter().map(|p| p[b]).collect();
        assert_eq!((&*line.x, &*line.y), (xs.as_slice(), ys.as_slice()));
    }
    assert!(path.caption.contains("waypoints"), "{}", path.caption);
    // A fixed target stays one point, a moving one a path.
    let t: Vec<f64> = (0..=20).map(f64::from).collect();
    let fixed = presets::spatial_reach().task.unwrap();
    assert!(matches!(
        target_marks(&fixed, &t, start),
        Some(TargetMarks::Fixed(_))
    ));
    let moving = presets::spatial_capture().task.unwrap();
    assert!(matches!(
        target_marks(&moving, &t, start),
        Some(TargetMarks::Moving(p)) if p.len() == t.len()
    ));
}
