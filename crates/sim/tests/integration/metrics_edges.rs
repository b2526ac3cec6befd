//! Edge cases of the docs/SPEC.md §5 metrics, with expected values worked out by hand.
//!
//! Convergence time (SPEC §5): "the earliest time after which the error stays inside the band
//! for the rest of the run, `|e_i(t)| <= delta` for all `t >= t_c`", and "a coordinate that is
//! outside the band at the end has not converged" (`None`). Between samples the error is taken
//! as linear (the metrics module's stated convention), so the entry into the band is the point
//! where the line from the last sample above `delta` to the next sample meets `delta`:
//! `t_c = t_a + (|e_a| - delta) / (|e_a| - |e_b|) (t_b - t_a)`.
//!
//! Energy (SPEC §5, `∫ |tau qdot| dt`) with the torque of sample `k` held over `[t_k, t_k+1)`
//! (SPEC §4, zero-order hold) and `qdot` linear between samples.

use spacearm_sim::MetricSettings;
use spacearm_sim::metrics::coordinate_metrics;

/// The convergence time of `e` sampled at `t = 0, 1, 2, …` with `delta = 1`.
fn t_c(e: &[f64]) -> Option<f64> {
    let t: Vec<f64> = (0..e.len()).map(|k| k as f64).collect();
    let z = vec![0.0; e.len()];
    let settings = MetricSettings {
        delta: 1.0,
        window_start: 0.0,
        window_end: (e.len() - 1) as f64,
    };
    coordinate_metrics(settings, &t, e, &z, &z).convergence_time
}

fn assert_close(got: Option<f64>, expected: f64, what: &str) {
    let got = got.unwrap_or_else(|| panic!("{what}: not converged, expected {expected}"));
    assert!(
        (got - expected).abs() <= 1e-12,
        "{what}: t_c = {got}, expected {expected}"
    );
}

#[test]
fn leaving_the_band_and_coming_back_counts_the_last_entry() {
    // In at t = 2/3 (from 2 at t = 0 to 0.5 at t = 1: (2 - 1) / (2 - 0.5) = 2/3), out again at
    // t = 3, back in between t = 4 (|e| = 2) and t = 5 (0.5): t_c = 4 + 2/3. The first entry
    // (2/3) is not the answer: the error does not stay inside after it.
    assert_close(
        t_c(&[2.0, 0.5, 0.5, 2.0, 2.0, 0.5, 0.5, 0.5]),
        4.0 + 2.0 / 3.0,
        "re-entry",
    );
    // The same with the sign of the error flipping (the band is on |e|): out at t = 3 on the
    // negative side (-3), in between t = 3 and t = 4 (|e| from 3 to 0): 3 + (3 - 1) / 3.
    assert_close(
        t_c(&[2.0, 0.5, -0.5, -3.0, 0.0, 0.25, -0.25]),
        3.0 + 2.0 / 3.0,
        "re-entry from below",
    );
}

#[test]
fn an_error_exactly_on_delta_is_inside_the_band() {
    // |e| <= delta: a sample at exactly delta is inside. From 3 at t = 0 to exactly 1 at t = 1,
    // the line meets delta at t = 1.
    assert_close(t_c(&[3.0, 1.0, 1.0, -1.0, 1.0]), 1.0, "ends on delta");
    // Never above delta (on it all the time, either sign): converged from the first sample.
    assert_close(t_c(&[1.0, -1.0, 1.0, 1.0]), 0.0, "always on delta");
    // Just above delta at the end: not converged.
    assert_eq!(
        t_c(&[3.0, 1.0, 1.0, 1.0 + 1e-12]),
        None,
        "ends just above delta"
    );
}

#[test]
fn entering_only_at_the_last_sample_is_converged_at_the_crossing() {
    // Above delta until t = 3 (|e| = 2), inside at t = 4, the last sample: 3 + (2 - 1)/(2 - 0.5).
    assert_close(
        t_c(&[2.0, 2.0, 2.0, 2.0, 0.5]),
        3.0 + 2.0 / 3.0,
        "last-sample entry",
    );
    // Reaching delta itself at the last sample: the line from 2 to 1 meets it at t = 4.
    assert_close(
        t_c(&[2.0, 2.0, 2.0, 2.0, -1.0]),
        4.0,
        "last sample on delta",
    );
}

#[test]
fn never_entering_or_leaving_at_the_end_is_not_converged() {
    // SPEC §5: outside the band at the end means not converged, whatever came before.
    assert_eq!(t_c(&[2.0, 3.0, 4.0, 5.0]), None, "never inside");
    assert_eq!(
        t_c(&[2.0, 0.5, 0.5, 0.5, 1.5]),
        None,
        "leaves at the last sample"
    );
    assert_eq!(
        t_c(&[0.0, 0.0, 0.0, f64::NAN]),
        None,
        "NaN at the end is not inside"
    );
}

#[test]
fn energy_holds_each_torque_over_the_interval_after_its_sample() {
    // Samples at t = 0, 1, 2, 3; tau = [0, 2, 0, 0]; qdot = [0, 0, 3, 3].
    // Held on [t_k, t_k+1): only [1, 2) carries a torque, 2, while qdot goes linearly from 0
    // to 3, so E = ∫_1^2 |2 * 3 (t - 1)| dt = 3 (the trapezoid on |tau qdot| is exact here).
    // Held on the wrong side, (t_k-1, t_k], the torque 2 would act over [0, 1) where qdot = 0:
    // E = 0. A rectangle rule on the left end would also give 0, on the right end 6.
    let t = [0.0, 1.0, 2.0, 3.0];
    let tau = [0.0, 2.0, 0.0, 0.0];
    let qdot = [0.0, 0.0, 3.0, 3.0];
    let e = [0.0; 4];
    let m = coordinate_metrics(MetricSettings::for_duration(3.0), &t, &e, &tau, &qdot);
    assert!((m.energy - 3.0).abs() <= 1e-15, "energy {}", m.energy);
    // A second pulse, tau = [0, 0, 2, 0] with qdot = [1, 1, 3, 5]: held on [2, 3), where qdot
    // goes from 3 to 5, E = 2 (3 + 5) / 2 = 8. Held on the wrong side ([1, 2), qdot 1 to 3) it
    // would be 4; rectangles on the left or right end give 6 or 10.
    let tau = [0.0, 0.0, 2.0, 0.0];
    let qdot = [1.0, 1.0, 3.0, 5.0];
    let m = coordinate_metrics(MetricSettings::for_duration(3.0), &t, &e, &tau, &qdot);
    assert!((m.energy - 8.0).abs() <= 1e-15, "energy {}", m.energy);
    // The sign of tau qdot does not matter (|tau qdot|): a negative pulse gives the same.
    let tau = [0.0, -2.0, 0.0, 0.0];
    let qdot = [0.0, 0.0, 3.0, 3.0];
    let m = coordinate_metrics(MetricSettings::for_duration(3.0), &t, &e, &tau, &qdot);
    assert!((m.energy - 3.0).abs() <= 1e-15, "energy {}", m.energy);
    // Smoothness: (Δtau / h)^2 h summed = (2^2 + 2^2) / 1 = 8; variation 4; peak 2.
    assert!(
        (m.smoothness - 8.0).abs() <= 1e-15,
        "smoothness {}",
        m.smoothness
    );
    assert_eq!(m.torque_variation, 4.0);
    assert_eq!(m.peak_torque, 2.0);
}
