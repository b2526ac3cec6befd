//! Per-coordinate performance metrics exactly as SPEC §5 (the paper's Tables 2–8), computed
//! online by an observer at the full control rate (independent of `record.every`).
//!
//! Conventions (all per coordinate `i`, samples `t_k = k Tc`):
//! - convergence time: the smallest `t_c` with `|e(t)| <= delta` for all later samples; the
//!   crossing is interpolated linearly between the last sample above `delta` and the next one.
//!   `0` if the error never exceeds `delta`, `None` if it is above `delta` at the last sample;
//! - over the window `[t_a, t_b]`, with `e` linear between samples (exact integrals of the
//!   interpolant, split at sign changes): signed mean `(1/(t_b-t_a)) ∫ e dt`,
//!   RMSE `sqrt((1/(t_b-t_a)) ∫ e² dt)`, IAE `∫ |e| dt`, ITAE `∫ t |e| dt` (trapezoid on
//!   `t |e|`); `None` if the run stopped before covering the window;
//! - over the whole run, with the torque held on `[t_k, t_k+1)`: energy `∫ |tau qdot| dt`
//!   (trapezoid in `qdot`), smoothness `∫ (dtau/dt)² dt ≈ sum (Δtau_k / Tc)² Tc`, peak `|tau|`,
//!   total variation `sum |Δtau_k|`.

use crate::runner::{Observer, ObserverError, Sample};
use serde::{Deserialize, Serialize};

/// Settings of the metrics: threshold and steady-state window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricSettings {
    /// Convergence threshold `delta` (rad); SPEC default 1e-3.
    pub delta: f64,
    /// Start of the steady-state window `t_a` (s).
    pub window_start: f64,
    /// End of the steady-state window `t_b` (s).
    pub window_end: f64,
}

impl MetricSettings {
    /// SPEC defaults for a run of `duration` seconds: `delta = 1e-3 rad`, window `[5 s, T]`
    /// (or `[0, T]` for runs of 5 s or less).
    pub fn for_duration(duration: f64) -> Self {
        Self {
            delta: 1e-3,
            window_start: if duration > 5.0 { 5.0 } else { 0.0 },
            window_end: duration,
        }
    }
}

/// The SPEC §5 metrics of one coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoordinateMetrics {
    /// Coordinate index (0 is the base).
    pub coordinate: usize,
    /// Convergence time `t_c` (s); `None` if not converged by the end.
    pub convergence_time: Option<f64>,
    /// Signed mean error over the window (rad).
    pub mean_error: Option<f64>,
    /// Root-mean-square error over the window (rad).
    pub rmse: Option<f64>,
    /// Integral of absolute error over the window (rad·s).
    pub iae: Option<f64>,
    /// Integral of time-weighted absolute error over the window (rad·s²).
    pub itae: Option<f64>,
    /// Energy `∫ |tau qdot| dt` over the run (J).
    pub energy: f64,
    /// Smoothness `∫ (dtau/dt)² dt` over the run (N²·m²/s).
    pub smoothness: f64,
    /// Peak `|tau|` (N·m).
    pub peak_torque: f64,
    /// Total variation `sum |Δtau|` (N·m).
    pub torque_variation: f64,
}

/// Online accumulator for one coordinate; feed samples in time order with [`push`](Self::push).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoordinateAccumulator {
    settings: MetricSettings,
    first_t: Option<f64>,
    prev: Option<(f64, f64, f64, f64)>, // (t, e, tau, qdot) of the previous sample
    prev_applied: Option<(f64, f64)>,   // (t, tau) of the previous applied torque
    violating: bool,
    last_violation: Option<(f64, f64)>,
    crossing: Option<f64>,
    int_e: f64,
    int_e2: f64,
    int_abs: f64,
    int_t_abs: f64,
    covered: f64,
    energy: f64,
    smoothness: f64,
    peak: f64,
    variation: f64,
}

impl CoordinateAccumulator {
    /// An empty accumulator.
    pub fn new(settings: MetricSettings) -> Self {
        Self {
            settings,
            first_t: None,
            prev: None,
            prev_applied: None,
            violating: false,
            last_violation: None,
            crossing: None,
            int_e: 0.0,
            int_e2: 0.0,
            int_abs: 0.0,
            int_t_abs: 0.0,
            covered: 0.0,
            energy: 0.0,
            smoothness: 0.0,
            peak: 0.0,
            variation: 0.0,
        }
    }

    /// Adds the sample at time `t`: error `e` (rad), torque `tau` (N·m) held from `t` on if
    /// `applied`, and rate `qdot` (rad/s).
    #[inline]
    pub fn push(&mut self, t: f64, e: f64, tau: f64, qdot: f64, applied: bool) {
        if self.first_t.is_none() {
            self.first_t = Some(t);
        }
        // Convergence.
        let a = e.abs();
        if a.is_nan() || a > self.settings.delta {
            self.violating = true;
            self.last_violation = Some((t, a));
            self.crossing = None;
        } else if self.violating {
            self.violating = false;
            if let Some((tv, av)) = self.last_violation {
                let d = self.settings.delta;
                let frac = if av.is_finite() && av > a {
                    ((av - d) / (av - a)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                self.crossing = Some(tv + frac * (t - tv));
            }
        }
        if let Some((tp, ep, taup, qdotp)) = self.prev {
            let h = t - tp;
            self.window_interval(tp, ep, t, e);
            // Energy with the previous torque held over [tp, t).
            if self.prev_applied.is_some_and(|(ta, _)| ta == tp) {
                self.energy += 0.5 * ((taup * qdotp).abs() + (taup * qdot).abs()) * h;
            }
        }
        if applied {
            if let Some((ta, taua)) = self.prev_applied {
                let d = tau - taua;
                let h = t - ta;
                self.variation += d.abs();
                if h > 0.0 {
                    self.smoothness += d * d / h;
                }
            }
            self.peak = self.peak.max(tau.abs());
            self.prev_applied = Some((t, tau));
        }
        self.prev = Some((t, e, tau, qdot));
    }

    /// Exact integrals of the linear interpolant of `e` over `[t0, t1] ∩ [t_a, t_b]`.
    fn window_interval(&mut self, t0: f64, e0: f64, t1: f64, e1: f64) {
        let (wa, wb) = (self.settings.window_start, self.settings.window_end);
        let a = t0.max(wa);
        let b = t1.min(wb);
        if b <= a || t1 <= t0 || b.is_nan() || a.is_nan() {
            return;
        }
        let (ea, eb) = if a == t0 && b == t1 {
            (e0, e1)
        } else {
            let at = |t: f64| e0 + (e1 - e0) * (t - t0) / (t1 - t0);
            (at(a), at(b))
        };
        let h = b - a;
        self.covered += h;
        self.int_e += 0.5 * (ea + eb) * h;
        self.int_e2 += (ea * ea + ea * eb + eb * eb) / 3.0 * h;
        if ea * eb < 0.0 {
            // Split at the root so |e| is linear on each part.
            let r = a + h * ea.abs() / (ea.abs() + eb.abs());
            self.int_abs += 0.5 * ea.abs() * (r - a) + 0.5 * eb.abs() * (b - r);
            self.int_t_abs += 0.5 * a * ea.abs() * (r - a) + 0.5 * b * eb.abs() * (b - r);
        } else {
            self.int_abs += 0.5 * (ea.abs() + eb.abs()) * h;
            self.int_t_abs += 0.5 * (a * ea.abs() + b * eb.abs()) * h;
        }
    }

    /// The metrics of coordinate `coordinate` from what was pushed.
    pub fn finish(&self, coordinate: usize) -> CoordinateMetrics {
        let convergence_time = if self.violating {
            None
        } else if self.last_violation.is_none() {
            self.first_t
        } else {
            self.crossing
        };
        let length = self.settings.window_end - self.settings.window_start;
        let complete = length > 0.0 && self.covered >= length * (1.0 - 1e-9);
        let window = |v: f64| complete.then_some(v);
        CoordinateMetrics {
            coordinate,
            convergence_time,
            mean_error: window(self.int_e / length),
            rmse: window((self.int_e2.max(0.0) / length).sqrt()),
            iae: window(self.int_abs),
            itae: window(self.int_t_abs),
            energy: self.energy,
            smoothness: self.smoothness,
            peak_torque: self.peak,
            torque_variation: self.variation,
        }
    }
}

/// Metrics of a whole run: settings, how far it got, one entry per coordinate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// The settings used.
    pub settings: MetricSettings,
    /// Time of the last sample seen (s).
    pub end_time: f64,
    /// One entry per coordinate, base first.
    pub coordinates: Vec<CoordinateMetrics>,
}

/// Computes the metrics of one coordinate from sampled signals (all samples treated as applied
/// torques). Useful for data from elsewhere and for checking against analytic signals.
pub fn coordinate_metrics(
    settings: MetricSettings,
    t: &[f64],
    e: &[f64],
    tau: &[f64],
    qdot: &[f64],
) -> CoordinateMetrics {
    let mut acc = CoordinateAccumulator::new(settings);
    for k in 0..t.len().min(e.len()).min(tau.len()).min(qdot.len()) {
        acc.push(t[k], e[k], tau[k], qdot[k], true);
    }
    acc.finish(0)
}

/// Observer computing [`Metrics`] at every control sample.
#[derive(Clone, Debug)]
pub struct MetricsObserver<const N: usize> {
    settings: MetricSettings,
    end_time: f64,
    acc: [CoordinateAccumulator; N],
}

impl<const N: usize> MetricsObserver<N> {
    /// An observer with these settings.
    pub fn new(settings: MetricSettings) -> Self {
        Self {
            settings,
            end_time: 0.0,
            acc: [CoordinateAccumulator::new(settings); N],
        }
    }

    /// The metrics so far.
    pub fn metrics(&self) -> Metrics {
        Metrics {
            settings: self.settings,
            end_time: self.end_time,
            coordinates: self
                .acc
                .iter()
                .enumerate()
                .map(|(i, a)| a.finish(i))
                .collect(),
        }
    }
}

impl<const N: usize> Observer<N> for MetricsObserver<N> {
    fn needs_signals(&self, _index: u64, _is_final: bool) -> bool {
        false
    }

    #[inline]
    fn observe(&mut self, s: &Sample<N>) -> Result<(), ObserverError> {
        self.end_time = s.t;
        for (i, acc) in self.acc.iter_mut().enumerate() {
            acc.push(s.t, s.e[i], s.tau[i], s.qdot[i], !s.is_final);
        }
        Ok(())
    }
}

/// Improvement of `value` over `baseline` in percent: `(B - A) / B * 100` (SPEC §5); `None`
/// when the baseline is zero or either value is missing or not finite.
pub fn improvement(value: Option<f64>, baseline: Option<f64>) -> Option<f64> {
    let (a, b) = (value?, baseline?);
    let r = (b - a) / b * 100.0;
    (b != 0.0 && r.is_finite()).then_some(r)
}

/// Percent improvements of one run over a baseline, per metric (positive: better).
///
/// For the signed mean error the magnitudes are compared (as in the paper's Table 3).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct MetricImprovements {
    /// Convergence time (%).
    pub convergence_time: Option<f64>,
    /// `|mean error|` (%).
    pub mean_error: Option<f64>,
    /// RMSE (%).
    pub rmse: Option<f64>,
    /// IAE (%).
    pub iae: Option<f64>,
    /// ITAE (%).
    pub itae: Option<f64>,
    /// Energy (%).
    pub energy: Option<f64>,
    /// Smoothness (%).
    pub smoothness: Option<f64>,
    /// Peak torque (%).
    pub peak_torque: Option<f64>,
    /// Torque total variation (%).
    pub torque_variation: Option<f64>,
}

/// Improvements per coordinate and overall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Improvement {
    /// One entry per coordinate.
    pub coordinates: Vec<MetricImprovements>,
    /// The mean of the per-coordinate improvements (the paper's "overall improvement" in
    /// Tables 2, 4 and 6 is this mean); `None` where any coordinate's is missing.
    pub overall: MetricImprovements,
    /// The improvement of the metric summed over coordinates (the convention of the paper's
    /// Tables 7 and 8 and its abstract; for the signed mean error, of `|sum of means|`);
    /// `None` where any coordinate's value is missing.
    pub of_totals: MetricImprovements,
}

impl CoordinateMetrics {
    /// Improvements of these metrics over `baseline`'s.
    pub fn improvement_over(&self, baseline: &CoordinateMetrics) -> MetricImprovements {
        MetricImprovements {
            convergence_time: improvement(self.convergence_time, baseline.convergence_time),
            mean_error: improvement(
                self.mean_error.map(f64::abs),
                baseline.mean_error.map(f64::abs),
            ),
            rmse: improvement(self.rmse, baseline.rmse),
            iae: improvement(self.iae, baseline.iae),
            itae: improvement(self.itae, baseline.itae),
            energy: improvement(Some(self.energy), Some(baseline.energy)),
            smoothness: improvement(Some(self.smoothness), Some(baseline.smoothness)),
            peak_torque: improvement(Some(self.peak_torque), Some(baseline.peak_torque)),
            torque_variation: improvement(
                Some(self.torque_variation),
                Some(baseline.torque_variation),
            ),
        }
    }
}

impl Metrics {
    /// Improvement of this run over `baseline`, per coordinate and overall (SPEC §5).
    pub fn improvement_over(&self, baseline: &Metrics) -> Improvement {
        let coordinates: Vec<MetricImprovements> = self
            .coordinates
            .iter()
            .zip(&baseline.coordinates)
            .map(|(a, b)| a.improvement_over(b))
            .collect();
        let mean = |f: fn(&MetricImprovements) -> Option<f64>| -> Option<f64> {
            if coordinates.is_empty() {
                return None;
            }
            let mut sum = 0.0;
            for c in &coordinates {
                sum += f(c)?;
            }
            Some(sum / coordinates.len() as f64)
        };
        let overall = MetricImprovements {
            convergence_time: mean(|c| c.convergence_time),
            mean_error: mean(|c| c.mean_error),
            rmse: mean(|c| c.rmse),
            iae: mean(|c| c.iae),
            itae: mean(|c| c.itae),
            energy: mean(|c| c.energy),
            smoothness: mean(|c| c.smoothness),
            peak_torque: mean(|c| c.peak_torque),
            torque_variation: mean(|c| c.torque_variation),
        };
        let total = |m: &Metrics, f: fn(&CoordinateMetrics) -> Option<f64>| -> Option<f64> {
            let mut sum = 0.0;
            for c in &m.coordinates {
                sum += f(c)?;
            }
            (!m.coordinates.is_empty()).then_some(sum)
        };
        let of = |f: fn(&CoordinateMetrics) -> Option<f64>| {
            improvement(total(self, f), total(baseline, f))
        };
        let of_totals = MetricImprovements {
            convergence_time: of(|c| c.convergence_time),
            mean_error: improvement(
                total(self, |c| c.mean_error).map(f64::abs),
                total(baseline, |c| c.mean_error).map(f64::abs),
            ),
            rmse: of(|c| c.rmse),
            iae: of(|c| c.iae),
            itae: of(|c| c.itae),
            energy: of(|c| Some(c.energy)),
            smoothness: of(|c| Some(c.smoothness)),
            peak_torque: of(|c| Some(c.peak_torque)),
            torque_variation: of(|c| Some(c.torque_variation)),
        };
        Improvement {
            coordinates,
            overall,
            of_totals,
        }
    }
}
