//! docs/SPEC.md §5 metrics on signals small enough to work out by hand, the online monitor's
//! treatment of the final sample, and the catalogue of metrics every table reads.

use spacearm_control::Signals;
use spacearm_model::Vector;
use spacearm_sim::metrics::{CoordinateAccumulator, Span, coordinate_metrics, improvement};
use spacearm_sim::{
    Convention, CoordinateMetrics, Metric, MetricSettings, Metrics, MetricsMonitor, Monitor, Sample,
};

fn window(delta: f64, start: f64, end: f64) -> MetricSettings {
    MetricSettings {
        delta,
        window_start: start,
        window_end: end,
    }
}

fn assert_near(got: Option<f64>, expected: f64, what: &str) {
    let got = got.unwrap_or_else(|| panic!("{what}: None, expected {expected}"));
    assert!(
        (got - expected).abs() <= 1e-14 * expected.abs().max(1.0),
        "{what}: {got}, expected {expected}"
    );
}

#[test]
fn one_interval_through_zero_integrates_each_side_of_its_root() {
    // e goes linearly from -1 at t = 0 to 3 at t = 1: its root is t = 1/4. Exactly:
    //   ∫ e = 1, ∫ e² = (1 - 3 + 9)/3 = 7/3, ∫ |e| = 1/8 + 9/8 = 5/4;
    //   ITAE, the trapezoid on t|e| over each side of the root: 0 + (1/2)(1)(3)(3/4) = 9/8.
    let zero = [0.0; 2];
    let m = coordinate_metrics(
        window(10.0, 0.0, 1.0),
        &[0.0, 1.0],
        &[-1.0, 3.0],
        &zero,
        &zero,
    );
    assert_near(m.mean_error, 1.0, "mean");
    assert_near(m.rmse, (7.0f64 / 3.0).sqrt(), "rmse");
    assert_near(m.iae, 1.25, "iae");
    assert_near(m.mean_abs_error, 1.25, "mean |e|");
    assert_near(m.itae, 1.125, "itae");
    // The window [0.1, 0.9] cuts the interval: e(0.1) = -0.6, e(0.9) = 2.6, root still 1/4.
    //   ∫ e = [2t² - t] = 0.8, ∫ e² = (0.36 - 1.56 + 6.76)/3 * 0.8, ∫ |e| = 0.045 + 0.845,
    //   ITAE = (1/2)(0.1)(0.6)(0.15) + (1/2)(0.9)(2.6)(0.65) = 0.0045 + 0.7605.
    let m = coordinate_metrics(
        window(10.0, 0.1, 0.9),
        &[0.0, 1.0],
        &[-1.0, 3.0],
        &zero,
        &zero,
    );
    assert_near(m.mean_error, 0.8 / 0.8, "mean, cut");
    assert_near(m.rmse, (5.56f64 / 3.0).sqrt(), "rmse, cut");
    assert_near(m.iae, 0.89, "iae, cut");
    assert_near(m.mean_abs_error, 0.89 / 0.8, "mean |e|, cut");
    assert_near(m.itae, 0.765, "itae, cut");
}

#[test]
fn an_error_that_does_not_change_sign_is_one_trapezoid_per_interval() {
    // e = 2, 4, 1 at t = 1, 2, 4: ∫ e = 3 + 5 = 8, ∫ e² = (4 + 8 + 16)/3 + 2 (16 + 4 + 1)/3,
    // ITAE = (1/2)(1*2 + 2*4) + (1/2)(2*4 + 4*1) * 2 = 5 + 12.
    let t = [1.0, 2.0, 4.0];
    let e = [2.0, 4.0, 1.0];
    let zero = [0.0; 3];
    let m = coordinate_metrics(window(10.0, 1.0, 4.0), &t, &e, &zero, &zero);
    assert_near(m.mean_error, 8.0 / 3.0, "mean");
    assert_near(m.iae, 8.0, "iae");
    assert_near(m.mean_abs_error, 8.0 / 3.0, "mean |e|");
    assert_near(m.rmse, ((28.0 / 3.0 + 14.0) / 3.0f64).sqrt(), "rmse");
    assert_near(m.itae, 17.0, "itae");
    // The same below zero: the signed mean changes sign, the others do not.
    let minus = e.map(|v| -v);
    let n = coordinate_metrics(window(10.0, 1.0, 4.0), &t, &minus, &zero, &zero);
    assert_near(n.mean_error, -8.0 / 3.0, "mean of -e");
    assert_eq!((n.iae, n.itae, n.rmse), (m.iae, m.itae, m.rmse));
}

#[test]
fn a_zero_error_has_zero_window_metrics_not_nan() {
    let t = [0.0, 0.5, 1.0, 1.5];
    let zero = [0.0; 4];
    let m = coordinate_metrics(window(1e-3, 0.0, 1.5), &t, &zero, &zero, &zero);
    for metric in [
        Metric::MeanError,
        Metric::MeanAbsError,
        Metric::Rmse,
        Metric::Iae,
        Metric::Itae,
    ] {
        assert_eq!(metric.of(&m), Some(0.0), "{metric}");
    }
    assert_eq!(m.convergence_time, Some(0.0));
}

#[test]
fn an_empty_window_has_no_window_metrics() {
    let t = [0.0, 1.0, 2.0];
    let e = [1.0, 2.0, 3.0];
    let m = coordinate_metrics(window(10.0, 1.0, 1.0), &t, &e, &e, &e);
    assert_eq!(
        (m.mean_error, m.mean_abs_error, m.rmse, m.iae, m.itae),
        (None, None, None, None, None)
    );
}

#[test]
fn a_window_covered_to_within_round_off_is_complete() {
    // Ten steps of 0.1 add up to 0.9999999999999999, not 1: still the whole window.
    let t: Vec<f64> = (0..=10).map(|k| k as f64 * 0.1).collect();
    let mut sum = 0.0;
    let ts: Vec<f64> = std::iter::once(0.0)
        .chain((0..10).map(|_| {
            sum += 0.1;
            sum
        }))
        .collect();
    assert!(ts[10] < 1.0);
    let ones = vec![1.0; t.len()];
    let m = coordinate_metrics(window(10.0, 0.0, 1.0), &ts, &ones, &ones, &ones);
    assert_near(m.mean_error, ts[10], "mean");
    // A run that stops a step short is not.
    let m = coordinate_metrics(window(10.0, 0.0, 1.0), &t[..10], &ones, &ones, &ones);
    assert_eq!(m.mean_error, None);
}

#[test]
fn a_run_that_never_leaves_the_band_converges_at_its_first_sample() {
    let t = [0.5, 1.0, 1.5];
    let e = [0.1, -0.2, 0.0];
    let m = coordinate_metrics(window(1.0, 0.5, 1.5), &t, &e, &e, &e);
    assert_eq!(m.convergence_time, Some(0.5));
}

#[test]
fn a_crossing_from_an_infinite_or_nan_error_is_at_the_first_sample_inside() {
    // No straight line runs from an infinite (or NaN) error into the band: the crossing is the
    // first sample inside, not an interpolated point.
    for outside in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        let t = [0.0, 1.0, 2.0, 3.0];
        let e = [0.0, outside, 0.5, 0.25];
        let m = coordinate_metrics(window(1.0, 0.0, 3.0), &t, &e, &[0.0; 4], &[0.0; 4]);
        assert_eq!(m.convergence_time, Some(2.0), "from {outside}");
    }
}

#[test]
fn a_repeated_sample_time_adds_its_step_to_the_variation_but_not_to_the_smoothness() {
    // The integrand of ∫ (dtau/dt)² would be infinite at a jump in no time; the variation
    // counts the jump.
    let t = [0.0, 1.0, 1.0, 3.0];
    let tau = [0.0, 1.0, 3.0, 5.0];
    let zero = [0.0; 4];
    let m = coordinate_metrics(window(1.0, 0.0, 3.0), &t, &zero, &tau, &zero);
    assert_eq!(m.torque_variation, 5.0);
    assert_eq!(m.smoothness, 1.0 + 4.0 / 2.0);
    assert_eq!(m.peak_torque, 5.0);
    assert_eq!(m.iae, Some(0.0));
}

#[test]
fn smoothness_divides_each_step_by_its_own_interval() {
    // Steps of 2 over 0.5 s and of -1 over 2 s: 4 / 0.5 + 1 / 2.
    let t = [0.0, 0.5, 2.5];
    let tau = [1.0, 3.0, 2.0];
    let zero = [0.0; 3];
    let m = coordinate_metrics(window(1.0, 0.0, 2.5), &t, &zero, &tau, &zero);
    assert_eq!(m.smoothness, 8.5);
    assert_eq!(m.torque_variation, 3.0);
}

fn sample(index: u64, t: f64, e: f64, tau: f64, qdot: f64, is_final: bool) -> Sample<1> {
    let v = |x: f64| Vector::<1>::new(x);
    Sample {
        index,
        t,
        period: 1.0,
        q: v(e),
        qdot: v(qdot),
        attitude: [1.0, 0.0, 0.0, 0.0],
        q_d: v(0.0),
        qdot_d: v(0.0),
        qddot_d: v(0.0),
        e: v(e),
        edot: v(qdot),
        tau: v(tau),
        signals: Signals::default(),
        is_final,
    }
}

#[test]
fn the_monitor_holds_no_torque_after_the_final_sample() {
    // Torques 1, -2 held over [0, 1) and [1, 2); the final sample at t = 2 carries a torque
    // that is never applied (the run ends there): it must not count in the peak, the variation
    // or the smoothness. Energy: trapezoid of |tau qdot| with qdot = 1, 1, 3: 1 + (2 + 6)/2.
    let mut monitor = MetricsMonitor::<1>::new(window(0.5, 0.0, 2.0));
    assert!(!monitor.needs_signals(0, false) && !monitor.needs_signals(2, true));
    for s in [
        sample(0, 0.0, 1.0, 1.0, 1.0, false),
        sample(1, 1.0, 0.25, -2.0, 1.0, false),
        sample(2, 2.0, 0.0, 10.0, 3.0, true),
    ] {
        monitor.watch(&s).unwrap();
    }
    let metrics = monitor.metrics();
    assert_eq!(metrics.end_time, 2.0);
    assert_eq!(metrics.settings, window(0.5, 0.0, 2.0));
    let m = &metrics.coordinates[0];
    assert_eq!(m.coordinate, 0);
    assert_eq!(m.peak_torque, 2.0);
    assert_eq!(m.torque_variation, 3.0);
    assert_eq!(m.smoothness, 9.0);
    assert_eq!(m.energy, 5.0);
    // e = 1 -> 0.25 crosses delta = 0.5 at t = (1 - 0.5) / (1 - 0.25) = 2/3.
    assert_near(m.convergence_time, 2.0 / 3.0, "t_c");
    // The accumulator pushed by hand with the same flags gives the same metrics.
    let mut acc = CoordinateAccumulator::new(window(0.5, 0.0, 2.0));
    acc.push(0.0, 1.0, 1.0, 1.0, true);
    acc.push(1.0, 0.25, -2.0, 1.0, true);
    acc.push(2.0, 0.0, 10.0, 3.0, false);
    assert_eq!(acc.finish(0), *m);
    // Coordinates keep their own indices.
    let mut two = MetricsMonitor::<2>::new(window(0.5, 0.0, 1.0));
    let mut s = Sample {
        index: 0,
        t: 0.0,
        period: 1.0,
        q: Vector::zeros(),
        qdot: Vector::zeros(),
        attitude: [1.0, 0.0, 0.0, 0.0],
        q_d: Vector::zeros(),
        qdot_d: Vector::zeros(),
        qddot_d: Vector::zeros(),
        e: Vector::<2>::new(0.0, 1.0),
        edot: Vector::zeros(),
        tau: Vector::<2>::new(1.0, 4.0),
        signals: Signals::default(),
        is_final: false,
    };
    two.watch(&s).unwrap();
    s.t = 1.0;
    s.is_final = true;
    two.watch(&s).unwrap();
    let metrics = two.metrics();
    assert_eq!(metrics.coordinates.len(), 2);
    assert_eq!(metrics.coordinates[1].coordinate, 1);
    assert_eq!(metrics.coordinates[0].peak_torque, 1.0);
    assert_eq!(metrics.coordinates[1].peak_torque, 4.0);
    assert_eq!(metrics.coordinates[1].convergence_time, None);
}

#[test]
fn the_default_window_starts_at_5_s_or_a_quarter_of_a_shorter_run() {
    assert_eq!(MetricSettings::for_duration(20.0), window(1e-3, 5.0, 20.0));
    assert_eq!(MetricSettings::for_duration(40.0), window(1e-3, 5.0, 40.0));
    assert_eq!(MetricSettings::for_duration(5.0), window(1e-3, 1.25, 5.0));
    assert_eq!(MetricSettings::for_duration(10.0), window(1e-3, 2.5, 10.0));
    // Continuous in T: no jump at 5 s.
    assert_eq!(MetricSettings::for_duration(5.5), window(1e-3, 1.375, 5.5));
}

// ---------------------------------------------------------------------------------------------
// The catalogue

#[test]
fn every_metric_has_its_column_unit_and_span() {
    // docs/SPEC.md §5: the result-file columns in order, their units, and where each is taken.
    let expected = [
        ("convergence_time", "s", Span::Convergence),
        ("mean_error", "rad", Span::Window),
        ("mean_abs_error", "rad", Span::Window),
        ("rmse", "rad", Span::Window),
        ("iae", "rad·s", Span::Window),
        ("itae", "rad·s²", Span::Window),
        ("energy", "J", Span::WholeRun),
        ("smoothness", "N²m²/s", Span::WholeRun),
        ("peak_torque", "N·m", Span::WholeRun),
        ("torque_variation", "N·m", Span::WholeRun),
    ];
    assert_eq!(Metric::ALL.len(), expected.len());
    for (metric, (name, unit, span)) in Metric::ALL.into_iter().zip(expected) {
        assert_eq!(metric.name(), name);
        assert_eq!(metric.to_string(), name);
        assert_eq!(metric.unit(), unit, "{name}");
        assert_eq!(metric.span(), span, "{name}");
        assert_eq!(Metric::from_name(name), Some(metric));
    }
    assert_eq!(Metric::from_name("RMSE"), None);
    assert_eq!(Metric::from_name(""), None);
}

#[test]
fn titles_and_definitions_tell_the_metrics_apart() {
    // Tables and legends print these: each must be present and its own.
    for texts in [
        Metric::ALL.map(Metric::title),
        Metric::ALL.map(Metric::definition),
    ] {
        for (i, a) in texts.iter().enumerate() {
            assert!(!a.trim().is_empty());
            assert!(texts[..i].iter().all(|b| b != a), "{a:?} twice");
        }
    }
    assert_eq!(Metric::Rmse.title(), "RMSE");
    assert!(Metric::Energy.definition().contains("|tau qdot|"));
}

#[test]
fn only_convergence_times_average_their_coordinates_percentages() {
    // docs/SPEC.md §5: Tables 2, 4 and 6 (convergence times) average per-coordinate
    // improvements; Tables 7 and 8 take the improvement of the sums.
    for metric in Metric::ALL {
        let expected = if metric == Metric::ConvergenceTime {
            Convention::MeanOfCoordinates
        } else {
            Convention::OfTotals
        };
        assert_eq!(metric.paper_convention(), expected, "{metric}");
    }
}

/// Coordinate metrics whose every field holds its own value: `base + k` for the `k`-th metric.
fn distinct(base: f64) -> CoordinateMetrics {
    let v = |k: usize| base + k as f64;
    CoordinateMetrics {
        coordinate: 0,
        convergence_time: Some(v(0)),
        mean_error: Some(v(1)),
        mean_abs_error: Some(v(2)),
        rmse: Some(v(3)),
        iae: Some(v(4)),
        itae: Some(v(5)),
        energy: v(6),
        smoothness: v(7),
        peak_torque: v(8),
        torque_variation: v(9),
    }
}

#[test]
fn each_metric_reads_its_own_field_and_improves_on_its_own_baseline() {
    let m = distinct(10.0);
    let baseline = distinct(20.0);
    let improvements = m.improvement_over(&baseline);
    for (k, metric) in Metric::ALL.into_iter().enumerate() {
        assert_eq!(metric.of(&m), Some(10.0 + k as f64), "{metric}");
        // (B - A) / B with B = 20 + k and A = 10 + k.
        let expected = 10.0 / (20.0 + k as f64) * 100.0;
        let got = improvements.get(metric).unwrap();
        assert!(
            (got - expected).abs() < 1e-12,
            "{metric}: {got}, expected {expected}"
        );
    }
}

#[test]
fn the_signed_mean_error_improves_by_its_magnitude() {
    // -1 against a baseline of -4 is a 75 % improvement (the paper's Table 3 compares |mean|);
    // every other metric compares the signed value.
    assert_eq!(
        Metric::MeanError.improvement(Some(-1.0), Some(-4.0)),
        Some(75.0)
    );
    assert_eq!(
        Metric::MeanError.improvement(Some(1.0), Some(-4.0)),
        Some(75.0)
    );
    assert_eq!(Metric::Iae.improvement(Some(-1.0), Some(-4.0)), Some(75.0));
    assert_eq!(Metric::Iae.improvement(Some(1.0), Some(-4.0)), Some(125.0));
    // Of totals: the magnitude of the sum, not the sum of magnitudes: |-1 + 3| against |-4 + 0|.
    assert_eq!(
        Metric::MeanError.overall_improvement(
            Convention::OfTotals,
            &[Some(-1.0), Some(3.0)],
            &[Some(-4.0), Some(0.0)]
        ),
        Some(50.0)
    );
}

#[test]
fn overall_improvements_need_every_coordinate() {
    let values = [Some(1.0), Some(3.0), Some(2.0)];
    let baselines = [Some(2.0), Some(4.0), Some(8.0)];
    // Per coordinate: 50, 25 and 75 %: their mean is 50 %; of the totals: (14 - 6) / 14.
    assert_eq!(
        Metric::Rmse.overall_improvement(Convention::MeanOfCoordinates, &values, &baselines),
        Some(50.0)
    );
    let of_totals = Metric::Rmse
        .overall_improvement(Convention::OfTotals, &values, &baselines)
        .unwrap();
    assert!((of_totals - 800.0 / 14.0).abs() < 1e-12, "{of_totals}");
    for convention in [Convention::MeanOfCoordinates, Convention::OfTotals] {
        let missing = [Some(1.0), None, Some(2.0)];
        assert_eq!(
            Metric::Rmse.overall_improvement(convention, &missing, &baselines),
            None
        );
        assert_eq!(
            Metric::Rmse.overall_improvement(convention, &values, &missing),
            None
        );
        assert_eq!(
            Metric::Rmse.overall_improvement(convention, &values[..2], &baselines),
            None
        );
        assert_eq!(Metric::Rmse.overall_improvement(convention, &[], &[]), None);
    }
}

#[test]
fn improvements_over_a_run_compare_coordinate_by_coordinate_and_overall() {
    let run = |values: [f64; 2]| Metrics {
        settings: MetricSettings::for_duration(1.0),
        end_time: 1.0,
        coordinates: values
            .iter()
            .enumerate()
            .map(|(i, &v)| CoordinateMetrics {
                coordinate: i,
                ..distinct(v)
            })
            .collect(),
    };
    let (a, b) = (run([1.0, 3.0]), run([2.0, 12.0]));
    assert_eq!(a.values(Metric::Rmse), vec![Some(4.0), Some(6.0)]);
    let imp = a.improvement_over(&b);
    assert_eq!(imp.coordinates.len(), 2);
    // RMSE is field 3: 4 against 5 and 6 against 15.
    assert_eq!(imp.coordinates[0].get(Metric::Rmse), Some(20.0));
    assert_eq!(imp.coordinates[1].get(Metric::Rmse), Some(60.0));
    assert_eq!(imp.overall.get(Metric::Rmse), Some(40.0));
    assert_eq!(imp.of_totals.get(Metric::Rmse), Some(50.0));
}

#[test]
fn an_improvement_over_an_infinite_or_zero_baseline_is_none() {
    assert_eq!(improvement(Some(1.0), Some(0.0)), None);
    assert_eq!(improvement(Some(1.0), Some(f64::INFINITY)), None);
    assert_eq!(improvement(Some(f64::INFINITY), Some(1.0)), None);
    assert_eq!(improvement(Some(f64::NAN), Some(1.0)), None);
    assert_eq!(improvement(Some(1.0), None), None);
    assert_eq!(improvement(Some(0.0), Some(-2.0)), Some(100.0));
}
