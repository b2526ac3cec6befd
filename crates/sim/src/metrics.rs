//! Per-coordinate performance metrics exactly as docs/SPEC.md §5 (the paper's Tables 2–8), computed
//! online by a monitor at the full control rate (independent of `record.every`).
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

use crate::simulation::{Monitor, MonitorError, Sample};
use serde::{Deserialize, Serialize};

/// Settings of the metrics: threshold and steady-state window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricSettings {
    /// Convergence threshold `delta` (rad); docs/SPEC.md default 1e-3.
    pub delta: f64,
    /// Start of the steady-state window `t_a` (s).
    pub window_start: f64,
    /// End of the steady-state window `t_b` (s).
    pub window_end: f64,
}

impl MetricSettings {
    /// docs/SPEC.md §5 defaults for a run of `duration` seconds: `delta = 1e-3 rad` and the
    /// window [`default_window`].
    pub fn for_duration(duration: f64) -> Self {
        let [window_start, window_end] = default_window(duration);
        Self {
            delta: 1e-3,
            window_start,
            window_end,
        }
    }
}

/// The default steady-state window of a run of `duration` seconds, docs/SPEC.md §5:
/// `[min(5 s, T/4), T]`, which is `[5 s, T]` from `T = 20 s` on (the paper's runs) and keeps the
/// last three quarters of a shorter run.
pub fn default_window(duration: f64) -> [f64; 2] {
    [(duration / 4.0).min(5.0), duration]
}

/// The docs/SPEC.md §5 metrics of one coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoordinateMetrics {
    /// Coordinate index (0 is the base).
    pub coordinate: usize,
    /// Convergence time `t_c` (s); `None` if not converged by the end.
    pub convergence_time: Option<f64>,
    /// Signed mean error over the window (rad).
    pub mean_error: Option<f64>,
    /// Mean of `|e|` over the window (rad): IAE over the window length. A chattering steady
    /// state's signed mean changes sign with round-off; this one does not (docs/SPEC.md §5).
    pub mean_abs_error: Option<f64>,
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
                // `av > delta >= a`: the fraction lies in [0, 1]; an infinite `av` has no line.
                let frac = if av.is_finite() {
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
        // Empty, or outside the window (`t1 <= t0` gives `b <= a` too).
        if b <= a {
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
            mean_abs_error: window(self.int_abs / length),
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
    settings: MetricSettings, t: &[f64], e: &[f64], tau: &[f64], qdot: &[f64],
) -> CoordinateMetrics {
    let mut acc = CoordinateAccumulator::new(settings);
    for k in 0..t.len().min(e.len()).min(tau.len()).min(qdot.len()) {
        acc.push(t[k], e[k], tau[k], qdot[k], true);
    }
    acc.finish(0)
}

/// Monitor computing [`Metrics`] at every control sample.
#[derive(Clone, Debug)]
pub struct MetricsMonitor<const N: usize> {
    settings: MetricSettings,
    end_time: f64,
    acc: [CoordinateAccumulator; N],
}

impl<const N: usize> MetricsMonitor<N> {
    /// A monitor with these settings.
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

impl<const N: usize> Monitor<N> for MetricsMonitor<N> {
    fn needs_signals(&self, _index: u64, _is_final: bool) -> bool {
        false
    }

    #[inline]
    fn watch(&mut self, s: &Sample<N>) -> Result<(), MonitorError> {
        self.end_time = s.t;
        for (i, acc) in self.acc.iter_mut().enumerate() {
            acc.push(s.t, s.e[i], s.tau[i], s.qdot[i], !s.is_final);
        }
        Ok(())
    }
}

/// One docs/SPEC.md §5 metric of a coordinate: the one list that result files, sweeps, the report and
/// the printed summary all read ([`Metric::ALL`], in file-column order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Metric {
    /// Convergence time `t_c` (s): the last entry into `|e| <= delta`.
    ConvergenceTime,
    /// Signed mean error over the steady-state window (rad); improvements compare magnitudes.
    MeanError,
    /// Mean of `|e|` over the window (rad), the robust companion of the signed mean (docs/SPEC.md §5).
    MeanAbsError,
    /// Root-mean-square error over the window (rad).
    Rmse,
    /// Integral of absolute error over the window (rad·s).
    Iae,
    /// Integral of time-weighted absolute error over the window (rad·s²).
    Itae,
    /// Energy `∫ |tau qdot| dt` over the run (J).
    Energy,
    /// Smoothness `∫ (dtau/dt)² dt` over the run (N²·m²/s).
    Smoothness,
    /// Peak `|tau|` over the run (N·m).
    PeakTorque,
    /// Total variation `sum |Δtau|` over the run (N·m).
    TorqueVariation,
}

/// How per-coordinate values become one improvement (docs/SPEC.md §5): the paper's Tables 2, 3, 4 and 6
/// average the per-coordinate percentages; Tables 7, 8 and the abstract take the improvement of
/// the sums over coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// The mean of the per-coordinate improvements.
    MeanOfCoordinates,
    /// The improvement of the values summed over coordinates.
    OfTotals,
}

/// Over which part of the run a metric is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Span {
    /// The steady-state window `[t_a, t_b]` ([`MetricSettings`]).
    Window,
    /// The whole run.
    WholeRun,
    /// Defined by the error's last entry into the band (convergence time).
    Convergence,
}

impl Metric {
    /// Every metric, in the order of result-file columns.
    pub const ALL: [Metric; 10] = [
        Metric::ConvergenceTime,
        Metric::MeanError,
        Metric::MeanAbsError,
        Metric::Rmse,
        Metric::Iae,
        Metric::Itae,
        Metric::Energy,
        Metric::Smoothness,
        Metric::PeakTorque,
        Metric::TorqueVariation,
    ];

    /// Column name in result files (`summary.csv`, sweep tables), e.g. `"rmse"`.
    pub const fn name(self) -> &'static str {
        match self {
            Metric::ConvergenceTime => "convergence_time",
            Metric::MeanError => "mean_error",
            Metric::MeanAbsError => "mean_abs_error",
            Metric::Rmse => "rmse",
            Metric::Iae => "iae",
            Metric::Itae => "itae",
            Metric::Energy => "energy",
            Metric::Smoothness => "smoothness",
            Metric::PeakTorque => "peak_torque",
            Metric::TorqueVariation => "torque_variation",
        }
    }

    /// Unit of the value.
    pub const fn unit(self) -> &'static str {
        match self {
            Metric::ConvergenceTime => "s",
            Metric::MeanError | Metric::MeanAbsError | Metric::Rmse => "rad",
            Metric::Iae => "rad·s",
            Metric::Itae => "rad·s²",
            Metric::Energy => "J",
            Metric::Smoothness => "N²m²/s",
            Metric::PeakTorque | Metric::TorqueVariation => "N·m",
        }
    }

    /// Name in prose, e.g. `"RMSE"`, `"convergence time"`.
    pub const fn title(self) -> &'static str {
        match self {
            Metric::ConvergenceTime => "convergence time",
            Metric::MeanError => "mean error",
            Metric::MeanAbsError => "mean |e|",
            Metric::Rmse => "RMSE",
            Metric::Iae => "IAE",
            Metric::Itae => "ITAE",
            Metric::Energy => "energy",
            Metric::Smoothness => "smoothness",
            Metric::PeakTorque => "peak torque",
            Metric::TorqueVariation => "torque variation",
        }
    }

    /// How it is computed, in one line (docs/SPEC.md §5).
    pub const fn definition(self) -> &'static str {
        match self {
            Metric::ConvergenceTime => "smallest t_c with |e(t)| <= delta for all t >= t_c",
            Metric::MeanError => "(1/(t_b - t_a)) ∫ e dt over the window",
            Metric::MeanAbsError => "(1/(t_b - t_a)) ∫ |e| dt over the window",
            Metric::Rmse => "sqrt((1/(t_b - t_a)) ∫ e² dt) over the window",
            Metric::Iae => "∫ |e| dt over the window",
            Metric::Itae => "∫ t |e| dt over the window",
            Metric::Energy => "∫ |tau qdot| dt over the run",
            Metric::Smoothness => "∫ (dtau/dt)² dt over the run (held torque differences)",
            Metric::PeakTorque => "max |tau| over the run",
            Metric::TorqueVariation => "sum |Δtau| over the run",
        }
    }

    /// Over which part of the run it is computed.
    pub const fn span(self) -> Span {
        match self {
            Metric::ConvergenceTime => Span::Convergence,
            Metric::MeanError
            | Metric::MeanAbsError
            | Metric::Rmse
            | Metric::Iae
            | Metric::Itae => Span::Window,
            _ => Span::WholeRun,
        }
    }

    /// The convention of the paper's tables that report this metric: convergence times
    /// (Tables 2, 4, 6) average the per-coordinate percentages; the error and torque metrics
    /// (Tables 7, 8) take the improvement of the sums. Table 3 averages per coordinate for its
    /// mean error too; its table data says so.
    pub const fn paper_convention(self) -> Convention {
        match self {
            Metric::ConvergenceTime => Convention::MeanOfCoordinates,
            _ => Convention::OfTotals,
        }
    }

    /// The metric named `name` in result files.
    pub fn from_name(name: &str) -> Option<Metric> {
        Metric::ALL.into_iter().find(|m| m.name() == name)
    }

    /// This metric's value in `m` (`None`: not available, e.g. not converged).
    pub fn of(self, m: &CoordinateMetrics) -> Option<f64> {
        match self {
            Metric::ConvergenceTime => m.convergence_time,
            Metric::MeanError => m.mean_error,
            Metric::MeanAbsError => m.mean_abs_error,
            Metric::Rmse => m.rmse,
            Metric::Iae => m.iae,
            Metric::Itae => m.itae,
            Metric::Energy => Some(m.energy),
            Metric::Smoothness => Some(m.smoothness),
            Metric::PeakTorque => Some(m.peak_torque),
            Metric::TorqueVariation => Some(m.torque_variation),
        }
    }

    /// The value improvements compare: the magnitude for the signed mean error (as the paper's
    /// Table 3 does), the value itself otherwise.
    fn compared(self, v: Option<f64>) -> Option<f64> {
        if self == Metric::MeanError {
            v.map(f64::abs)
        } else {
            v
        }
    }

    /// Improvement of `value` over `baseline` for one coordinate, in percent (docs/SPEC.md §5).
    pub fn improvement(self, value: Option<f64>, baseline: Option<f64>) -> Option<f64> {
        improvement(self.compared(value), self.compared(baseline))
    }

    /// One improvement of `values` over `baselines` (one per coordinate each) by `convention`;
    /// `None` where any value needed is missing. For the signed mean error under
    /// [`Convention::OfTotals`], the magnitudes of the sums are compared.
    pub fn overall_improvement(
        self, convention: Convention, values: &[Option<f64>], baselines: &[Option<f64>],
    ) -> Option<f64> {
        if values.is_empty() || values.len() != baselines.len() {
            return None;
        }
        match convention {
            Convention::MeanOfCoordinates => {
                let mut sum = 0.0;
                for (a, b) in values.iter().zip(baselines) {
                    sum += self.improvement(*a, *b)?;
                }
                Some(sum / values.len() as f64)
            }
            Convention::OfTotals => {
                let total = |v: &[Option<f64>]| -> Option<f64> { v.iter().copied().sum() };
                self.improvement(total(values), total(baselines))
            }
        }
    }
}

impl core::fmt::Display for Metric {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Improvement of `value` over `baseline` in percent: `(B - A) / B * 100` (docs/SPEC.md §5); `None`
/// when the baseline is zero or either value is missing or not finite.
pub fn improvement(value: Option<f64>, baseline: Option<f64>) -> Option<f64> {
    let (a, b) = (value?, baseline?);
    let r = (b - a) / b * 100.0;
    (b != 0.0 && r.is_finite()).then_some(r)
}

/// Percent improvements of one run over a baseline, one per [`Metric`] (positive: better).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MetricImprovements([Option<f64>; Metric::ALL.len()]);

impl MetricImprovements {
    /// The improvement in `metric` (%).
    pub fn get(&self, metric: Metric) -> Option<f64> {
        self.0[metric as usize]
    }

    fn from_fn(mut f: impl FnMut(Metric) -> Option<f64>) -> Self {
        Self(Metric::ALL.map(&mut f))
    }
}

/// Improvements per coordinate and overall, under both conventions of docs/SPEC.md §5.
#[derive(Clone, Debug, PartialEq)]
pub struct Improvement {
    /// One entry per coordinate.
    pub coordinates: Vec<MetricImprovements>,
    /// [`Convention::MeanOfCoordinates`] (the paper's Tables 2, 4 and 6); `None` where any
    /// coordinate's is missing.
    pub overall: MetricImprovements,
    /// [`Convention::OfTotals`] (the paper's Tables 7 and 8 and its abstract); `None` where any
    /// coordinate's value is missing.
    pub of_totals: MetricImprovements,
}

impl CoordinateMetrics {
    /// Improvements of these metrics over `baseline`'s.
    pub fn improvement_over(&self, baseline: &CoordinateMetrics) -> MetricImprovements {
        MetricImprovements::from_fn(|m| m.improvement(m.of(self), m.of(baseline)))
    }
}

impl Metrics {
    /// The values of `metric`, one per coordinate, base first.
    pub fn values(&self, metric: Metric) -> Vec<Option<f64>> {
        self.coordinates.iter().map(|c| metric.of(c)).collect()
    }

    /// Improvement of this run over `baseline`, per coordinate and overall (docs/SPEC.md §5).
    pub fn improvement_over(&self, baseline: &Metrics) -> Improvement {
        let coordinates = self
            .coordinates
            .iter()
            .zip(&baseline.coordinates)
            .map(|(a, b)| a.improvement_over(b))
            .collect();
        let overall = |convention| {
            MetricImprovements::from_fn(|m| {
                m.overall_improvement(convention, &self.values(m), &baseline.values(m))
            })
        };
        Improvement {
            coordinates,
            overall: overall(Convention::MeanOfCoordinates),
            of_totals: overall(Convention::OfTotals),
        }
    }
}
