//! docs/SPEC.md §5 metrics against signals with closed-form answers.
//!
//! With `e(t) = e^-t` on `[t_a, t_b]` (`L = t_b - t_a`):
//! `mean = (e^-ta - e^-tb) / L`, `RMSE = sqrt((e^-2ta - e^-2tb) / (2L))`,
//! `IAE = e^-ta - e^-tb`, `ITAE = (ta + 1) e^-ta - (tb + 1) e^-tb`, and the convergence time for
//! threshold `delta` is `ln(1/delta)`.

use approx::assert_relative_eq;
use spacearm_sim::metrics::{coordinate_metrics, improvement};
use spacearm_sim::{Metric, MetricSettings, Metrics};

fn grid(t_end: f64, h: f64) -> Vec<f64> {
    let n = (t_end / h).round() as usize;
    (0..=n).map(|k| k as f64 * h).collect()
}

#[test]
fn decaying_exponential_error_has_closed_form_window_metrics() {
    let h = 1e-4;
    let t = grid(10.0, h);
    let e: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
    let zero = vec![0.0; t.len()];
    let (ta, tb) = (1.0, 6.0);
    let settings = MetricSettings {
        delta: 1e-3,
        window_start: ta,
        window_end: tb,
    };
    let m = coordinate_metrics(settings, &t, &e, &zero, &zero);
    let l = tb - ta;
    let (ea, eb): (f64, f64) = ((-ta).exp(), (-tb).exp());
    // Trapezoid-type rules: relative error O(h^2) ~ 1e-9.
    let eps = 1e-8;
    assert_relative_eq!(m.mean_error.unwrap(), (ea - eb) / l, max_relative = eps);
    assert_relative_eq!(
        m.rmse.unwrap(),
        ((ea * ea - eb * eb) / (2.0 * l)).sqrt(),
        max_relative = eps
    );
    assert_relative_eq!(m.iae.unwrap(), ea - eb, max_relative = eps);
    assert_relative_eq!(
        m.itae.unwrap(),
        (ta + 1.0) * ea - (tb + 1.0) * eb,
        max_relative = eps
    );
    // |e| crosses delta once, at ln(1000); linear interpolation between samples.
    assert_relative_eq!(
        m.convergence_time.unwrap(),
        1000f64.ln(),
        max_relative = 1e-8
    );
}

#[test]
fn window_edges_between_samples_and_sign_changes_are_exact_for_linear_error() {
    // e(t) = t - 2.05 on samples every 0.1 s; window [1.03, 3.01] (edges off the grid, root at
    // 2.05 off the grid): all window integrals of a linear signal are exact.
    let t = grid(4.0, 0.1);
    let e: Vec<f64> = t.iter().map(|t| t - 2.05).collect();
    let zero = vec![0.0; t.len()];
    let (ta, tb) = (1.03, 3.01);
    let settings = MetricSettings {
        delta: 10.0,
        window_start: ta,
        window_end: tb,
    };
    let m = coordinate_metrics(settings, &t, &e, &zero, &zero);
    let f = |t: f64| t - 2.05;
    let l = tb - ta;
    let int_e = 0.5 * (f(tb) * f(tb) - f(ta) * f(ta));
    let int_e2 = (f(tb).powi(3) - f(ta).powi(3)) / 3.0;
    let int_abs = 0.5 * (f(ta) * f(ta) + f(tb) * f(tb));
    assert_relative_eq!(m.mean_error.unwrap(), int_e / l, max_relative = 1e-12);
    assert_relative_eq!(m.rmse.unwrap(), (int_e2 / l).sqrt(), max_relative = 1e-12);
    assert_relative_eq!(m.iae.unwrap(), int_abs, max_relative = 1e-12);
    assert_eq!(
        m.convergence_time,
        Some(0.0),
        "never above delta: converged from the start"
    );
}

#[test]
fn torque_metrics_match_their_integrals() {
    // tau = sin t, qdot = cos t over [0, 2 pi]:
    // energy = ∫|sin t cos t| = 2, smoothness = ∫cos² = pi, peak = 1, total variation = 4.
    let h = 1e-4;
    let two_pi = 2.0 * std::f64::consts::PI;
    let n = (two_pi / h).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * two_pi / n as f64).collect();
    let tau: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let qdot: Vec<f64> = t.iter().map(|t| t.cos()).collect();
    let e = vec![0.0; t.len()];
    let m = coordinate_metrics(MetricSettings::for_duration(two_pi), &t, &e, &tau, &qdot);
    // The torque is held over each step: each step's error is first order in h, but over a
    // whole period those terms cancel and what is left is second order (h^2 / 12 = 8.3e-10 of
    // each, measured), so both hold to h^2 = 1e-8.
    assert_relative_eq!(m.energy, 2.0, max_relative = h * h);
    assert_relative_eq!(m.smoothness, std::f64::consts::PI, max_relative = h * h);
    assert_relative_eq!(m.peak_torque, 1.0, max_relative = 1e-8);
    assert_relative_eq!(m.torque_variation, 4.0, max_relative = 1e-7);
}

#[test]
fn not_converged_and_uncovered_window_are_none() {
    let t = grid(2.0, 0.01);
    let e: Vec<f64> = t.iter().map(|t| 1.0 + t).collect();
    let z = vec![0.0; t.len()];
    let settings = MetricSettings {
        delta: 1e-3,
        window_start: 1.0,
        window_end: 5.0,
    };
    let m = coordinate_metrics(settings, &t, &e, &z, &z);
    assert_eq!(m.convergence_time, None);
    assert_eq!(m.rmse, None, "the window [1, 5] is not covered by [0, 2]");
}

#[test]
fn improvement_is_relative_to_the_baseline_in_percent() {
    assert_relative_eq!(
        improvement(Some(6.6), Some(10.2)).unwrap(),
        35.294117647058826
    );
    assert_eq!(improvement(Some(1.0), Some(0.0)), None);
    assert_eq!(improvement(None, Some(1.0)), None);
    // The paper's Table 2 overall figure is the mean of the per-joint improvements.
    let t = |c: [f64; 3]| {
        let set = MetricSettings::for_duration(20.0);
        let coords = c
            .iter()
            .enumerate()
            .map(|(i, &tc)| {
                let mut m = coordinate_metrics(set, &[0.0], &[0.0], &[0.0], &[0.0]);
                m.coordinate = i;
                m.convergence_time = Some(tc);
                m
            })
            .collect();
        Metrics {
            settings: set,
            end_time: 20.0,
            coordinates: coords,
        }
    };
    let nftsmc = t([2.7, 1.8, 2.1]);
    let tsmc = t([3.6, 3.7, 2.9]);
    let imp = nftsmc.improvement_over(&tsmc);
    assert_relative_eq!(
        imp.coordinates[1].get(Metric::ConvergenceTime).unwrap(),
        51.35135135135135
    );
    assert_relative_eq!(
        imp.overall.get(Metric::ConvergenceTime).unwrap(),
        34.65,
        max_relative = 1e-3
    );
    // Summed over the joints instead: (10.2 - 6.6) / 10.2.
    assert_relative_eq!(
        imp.of_totals.get(Metric::ConvergenceTime).unwrap(),
        35.294117647058826,
        max_relative = 1e-12
    );
}
