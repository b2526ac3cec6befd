//! Fixed-step RK4 and adaptive Dormand–Prince 5(4) on one zero-order-hold interval (docs/SPEC.md §4).
//!
//! Both advance the state from one control sample to the next with the control torque held
//! constant; neither ever steps over a sample instant. They work in place on a caller-owned
//! [`State`] and never allocate.

use crate::plant::Plant;
use crate::values::no_keys;
use serde::{Deserialize, Serialize};
use spacearm_model::spatial::normalize_quaternion;
use spacearm_model::{ModelError, Vector};

/// The plant state `(q, qdot)` (rad, rad/s) of a plant whose dynamics depend on its joints
/// alone: the state every run's plant has, and the joints of an [`AttitudeState`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<const N: usize> {
    /// Coordinates `q` (rad).
    pub q: Vector<N>,
    /// Rates `qdot` (rad/s).
    pub qdot: Vector<N>,
}

impl<const N: usize> State<N> {
    /// A state from coordinates and rates.
    pub fn new(q: Vector<N>, qdot: Vector<N>) -> Self {
        Self { q, qdot }
    }
}

/// The state of a plant whose dynamics also depend on the base attitude, a drifting
/// free-floating robot (docs/SPEC.md §7.7, [`Plant::carries_attitude`]): the joints and the
/// base attitude (world from base, unit quaternion `(w, x, y, z)`), integrated together in
/// every stage and renormalised after each step (docs/SPEC.md §7.5). In a rate
/// ([`Plant::rate_with`]) `attitude` is the quaternion's rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeState<const N: usize> {
    /// The joints `(q, qdot)`, or their rate `(qdot, qddot)`.
    pub joints: State<N>,
    /// The base attitude, or its rate.
    pub attitude: [f64; 4],
}

/// The identity attitude, where a drifting base starts.
pub const IDENTITY_ATTITUDE: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

/// What the integrators advance: [`State`] for a plant of joints alone and [`AttitudeState`] for
/// one that carries the base attitude. One integrator serves both; each state type brings its
/// own rate, linear combination and end-of-step rule, so a run whose plant has joints alone
/// never touches an attitude.
pub trait PlantState<const N: usize>: Copy {
    /// The joints' part `(q, qdot)` (what the runner checks and records).
    fn joints(&self) -> &State<N>;

    /// The state's rate at stage time `t` (s) under `tau` plus the disturbance `tau_d` (N·m).
    fn rate<P: Plant<N>>(
        plant: &mut P, t: f64, x: &Self, tau: &Vector<N>, tau_d: &Vector<N>,
    ) -> Result<Self, ModelError>;

    /// `self + Σ c k`.
    fn axpy(&self, terms: &[(f64, &Self)]) -> Self;

    /// `Σ c k` (the error estimate of an embedded pair).
    fn combination(terms: &[(f64, &Self)]) -> Self;

    /// What a completed step does to its result (an attitude is renormalised).
    fn finish_step(&mut self);

    /// The sum of `(e_i / (atol + rtol max(|a_i|, |b_i|)))²` over the components of the error
    /// `self` and the states `a`, `b` it is scaled by, and the number of components.
    fn scaled_error(&self, a: &Self, b: &Self, atol: f64, rtol: f64) -> (f64, usize);
}

/// One term of [`PlantState::scaled_error`] added to `sum`.
#[inline]
fn add_scaled(sum: &mut f64, e: f64, a: f64, b: f64, atol: f64, rtol: f64) {
    let scale = atol + rtol * a.abs().max(b.abs());
    *sum += (e / scale) * (e / scale);
}

impl<const N: usize> PlantState<N> for State<N> {
    #[inline]
    fn joints(&self) -> &State<N> {
        self
    }

    // Always inlined: called by value at every stage, its result built in place.
    #[inline(always)]
    fn rate<P: Plant<N>>(
        plant: &mut P, t: f64, x: &Self, tau: &Vector<N>, tau_d: &Vector<N>,
    ) -> Result<Self, ModelError> {
        let mut a = Vector::<N>::zeros();
        plant.acceleration_with(t, &x.q, &x.qdot, tau, tau_d, &mut a)?;
        Ok(State { q: x.qdot, qdot: a })
    }

    #[inline]
    fn axpy(&self, terms: &[(f64, &Self)]) -> Self {
        let mut out = *self;
        for &(c, k) in terms {
            out.q += c * k.q;
            out.qdot += c * k.qdot;
        }
        out
    }

    #[inline]
    fn combination(terms: &[(f64, &Self)]) -> Self {
        State::new(Vector::zeros(), Vector::zeros()).axpy(terms)
    }

    #[inline]
    fn finish_step(&mut self) {}

    #[inline]
    fn scaled_error(&self, a: &Self, b: &Self, atol: f64, rtol: f64) -> (f64, usize) {
        let mut sum = 0.0;
        for (e, (a, b)) in self.q.iter().chain(self.qdot.iter()).zip(
            a.q.iter()
                .chain(a.qdot.iter())
                .zip(b.q.iter().chain(b.qdot.iter())),
        ) {
            add_scaled(&mut sum, *e, *a, *b, atol, rtol);
        }
        (sum, 2 * N)
    }
}

impl<const N: usize> PlantState<N> for AttitudeState<N> {
    #[inline]
    fn joints(&self) -> &State<N> {
        &self.joints
    }

    #[inline]
    fn rate<P: Plant<N>>(
        plant: &mut P, t: f64, x: &Self, tau: &Vector<N>, tau_d: &Vector<N>,
    ) -> Result<Self, ModelError> {
        plant.rate_with(t, x, tau, tau_d)
    }

    #[inline]
    fn axpy(&self, terms: &[(f64, &Self)]) -> Self {
        let mut out = *self;
        for &(c, k) in terms {
            out.joints.q += c * k.joints.q;
            out.joints.qdot += c * k.joints.qdot;
            for (a, r) in out.attitude.iter_mut().zip(k.attitude) {
                *a += c * r;
            }
        }
        out
    }

    #[inline]
    fn combination(terms: &[(f64, &Self)]) -> Self {
        AttitudeState {
            joints: State::new(Vector::zeros(), Vector::zeros()),
            attitude: [0.0; 4],
        }
        .axpy(terms)
    }

    #[inline]
    fn finish_step(&mut self) {
        // The quaternion rule of docs/SPEC.md §7.5: renormalised after each full step.
        self.attitude = normalize_quaternion(&self.attitude);
    }

    #[inline]
    fn scaled_error(&self, a: &Self, b: &Self, atol: f64, rtol: f64) -> (f64, usize) {
        let (mut sum, count) = self.joints.scaled_error(&a.joints, &b.joints, atol, rtol);
        for (e, (a, b)) in self
            .attitude
            .iter()
            .zip(a.attitude.iter().zip(b.attitude.iter()))
        {
            add_scaled(&mut sum, *e, *a, *b, atol, rtol);
        }
        (sum, count + 4)
    }
}

/// Which integrator advances the plant between control samples.
///
/// In a scenario file: `integrator = "rk4"` (the default), `integrator = "dopri5"` (default
/// tolerances) or a table `integrator = { kind = "dopri5", rtol = 1e-9, atol = 1e-12 }` (the
/// name alone is the table with nothing but its `kind`; see [`SimSpec`](crate::scenario::SimSpec)).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "integrator",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum Integrator {
    /// Classic fourth-order Runge–Kutta with the fixed step `dt`.
    #[default]
    #[serde(deserialize_with = "no_keys")]
    Rk4,
    /// Dormand–Prince 5(4) with error control, restarted at every sample (its first step in each
    /// sample is the last accepted step size of the previous one, never more than `dt`, so a
    /// step never crosses a sample instant).
    Dopri5(DopriSettings),
}

/// Tolerances and limits of [`Integrator::Dopri5`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DopriSettings {
    /// Relative tolerance (dimensionless), typically 1e-6 … 1e-12.
    pub rtol: f64,
    /// Absolute tolerance (rad and rad/s), typically 1e-8 … 1e-14.
    pub atol: f64,
    /// Smallest step before the run stops with an error (s).
    pub h_min: f64,
    /// Most accepted plus rejected steps within one control period.
    pub max_steps_per_sample: u32,
}

impl Default for DopriSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_min: 1e-12,
            max_steps_per_sample: 100_000,
        }
    }
}

/// Counters of integrator work, for reports and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct IntegratorStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected adaptive steps.
    pub rejected: u64,
    /// Right-hand-side (plant acceleration) evaluations.
    pub evaluations: u64,
}

/// Why an integration step failed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The plant could not be evaluated at stage time `t`.
    #[error("plant evaluation failed at t = {t} s: {source}")]
    Model {
        /// Stage time (s).
        t: f64,
        /// The model's error.
        source: ModelError,
    },
    /// The adaptive step fell below `h_min`.
    #[error("adaptive step size {h:e} s fell below h_min at t = {t} s")]
    StepTooSmall {
        /// Time (s).
        t: f64,
        /// The step size (s).
        h: f64,
    },
    /// The adaptive integrator needed more steps than allowed in one control period.
    #[error("more than {max} adaptive steps in the control period starting at t = {t} s")]
    TooManySteps {
        /// Start of the control period (s).
        t: f64,
        /// The limit.
        max: u32,
    },
}

#[inline]
fn rhs<const N: usize, P: Plant<N>, S: PlantState<N>>(
    plant: &mut P, t: f64, x: &S, tau: &Vector<N>, stats: &mut IntegratorStats,
) -> Result<S, StepError> {
    let tau_d = disturbance_at(plant, t);
    rhs_with(plant, t, x, tau, &tau_d, stats)
}

/// The plant's disturbance torque at `t` (N·m).
#[inline]
fn disturbance_at<const N: usize, P: Plant<N>>(plant: &P, t: f64) -> Vector<N> {
    let mut tau_d = Vector::<N>::zeros();
    plant.disturbance(t, &mut tau_d);
    tau_d
}

/// [`rhs`] with the disturbance torque at `t` already evaluated.
#[inline(always)]
fn rhs_with<const N: usize, P: Plant<N>, S: PlantState<N>>(
    plant: &mut P, t: f64, x: &S, tau: &Vector<N>, tau_d: &Vector<N>, stats: &mut IntegratorStats,
) -> Result<S, StepError> {
    stats.evaluations += 1;
    S::rate(plant, t, x, tau, tau_d).map_err(|source| StepError::Model { t, source })
}

/// The times of one RK4 step: it starts at `start`, has the size `h` and ends at `end`, which is
/// `start + h` up to rounding. `end` is passed separately so that it can be computed exactly as
/// the next step's `start` will be (from the sample time, never accumulated): then the
/// disturbance evaluated for this step's last stage is the one the next step's first stage needs,
/// bit for bit, and [`DisturbanceCarry`] hands it over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTimes {
    /// Start time (s).
    pub start: f64,
    /// Step size (s).
    pub h: f64,
    /// End time (s), `start + h` up to rounding.
    pub end: f64,
}

/// The disturbance torque at the end of the last RK4 step, kept for the next step's first stage
/// (used only when the next step starts at exactly that time).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DisturbanceCarry<const N: usize> {
    last: Option<(f64, Vector<N>)>,
}

impl<const N: usize> DisturbanceCarry<N> {
    /// The disturbance at `t`: the carried value if it was evaluated at exactly `t`, else fresh.
    #[inline]
    fn at<P: Plant<N>>(&self, plant: &P, t: f64) -> Vector<N> {
        match self.last {
            Some((carried, tau_d)) if carried == t => tau_d,
            _ => disturbance_at(plant, t),
        }
    }
}

/// One classic RK4 step over `times`, torque `tau` held (docs/SPEC.md §4).
///
/// The disturbance is evaluated once per distinct stage time: at the start (or taken from
/// `carry`), once for the two middle stages, and at the end (kept in `carry`). So a step costs
/// four model evaluations but only two disturbance evaluations when steps follow each other.
#[inline]
pub fn rk4_step<const N: usize, P: Plant<N>, S: PlantState<N>>(
    plant: &mut P, times: StepTimes, tau: &Vector<N>, x: &mut S, stats: &mut IntegratorStats,
    carry: &mut DisturbanceCarry<N>,
) -> Result<(), StepError> {
    let StepTimes { start: t, h, end } = times;
    let half = 0.5 * h;
    let t_mid = t + half;
    let d_start = carry.at(plant, t);
    let d_mid = disturbance_at(plant, t_mid);
    let d_end = disturbance_at(plant, end);
    let k1 = rhs_with(plant, t, x, tau, &d_start, stats)?;
    let k2 = rhs_with(plant, t_mid, &x.axpy(&[(half, &k1)]), tau, &d_mid, stats)?;
    let k3 = rhs_with(plant, t_mid, &x.axpy(&[(half, &k2)]), tau, &d_mid, stats)?;
    let k4 = rhs_with(plant, end, &x.axpy(&[(h, &k3)]), tau, &d_end, stats)?;
    carry.last = Some((end, d_end));
    let sixth = h / 6.0;
    *x = x.axpy(&[
        (sixth, &k1),
        (2.0 * sixth, &k2),
        (2.0 * sixth, &k3),
        (sixth, &k4),
    ]);
    x.finish_step();
    stats.steps += 1;
    Ok(())
}

/// The Dormand–Prince 5(4) tableau (Hairer, Nørsett, Wanner, Table II.5.2), laid out as printed:
/// stage `i`'s node `Ci` and row `Ai` (its weights on stages 1 to `i - 1`); the fifth-order
/// weights `B` and the error weights `E = b - b_hat` on stages 1 and 3 to 6 (7 for `E`), the
/// second stage's being zero.
#[rustfmt::skip]
mod tableau {
    pub(super) const C2: f64 = 1.0 / 5.0;
    pub(super) const C3: f64 = 3.0 / 10.0;
    pub(super) const C4: f64 = 4.0 / 5.0;
    pub(super) const C5: f64 = 8.0 / 9.0;
    pub(super) const A2: [f64; 1] = [1.0 / 5.0];
    pub(super) const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
    pub(super) const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
    pub(super) const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
    pub(super) const A6: [f64; 5] = [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
    pub(super) const B: [f64; 5] = [35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
    pub(super) const E: [f64; 6] = [71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
}
use tableau::{A2, A3, A4, A5, A6, B, C2, C3, C4, C5, E};

/// Integrates from `t0` to `t1` with Dormand–Prince 5(4), torque `tau` held, step control on
/// the mixed error norm `rms(err_i / (atol + rtol max(|x_i|, |x_new_i|)))`.
///
/// `h` is the proposed first step (updated to the proposal for the next interval); steps are
/// never larger than `h_max` and the last one lands exactly on `t1`. `after_step` sees every
/// accepted state and may stop the integration.
#[allow(clippy::too_many_arguments)]
pub fn dopri5_interval<const N: usize, P: Plant<N>, S: PlantState<N>, E>(
    plant: &mut P, t0: f64, t1: f64, tau: &Vector<N>, x: &mut S, h: &mut f64, h_max: f64,
    settings: &DopriSettings, stats: &mut IntegratorStats,
    mut after_step: impl FnMut(f64, &S) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<StepError>,
{
    let mut t = t0;
    let mut k1 = rhs(plant, t, x, tau, stats)?;
    let mut tries = 0u32;
    let span = t1 - t0;
    while t < t1 {
        tries += 1;
        if tries > settings.max_steps_per_sample {
            return Err(StepError::TooManySteps {
                t: t0,
                max: settings.max_steps_per_sample,
            }
            .into());
        }
        let mut step = h.min(h_max);
        let last = t + step >= t1 - 1e-12 * span;
        if last {
            step = t1 - t;
        }
        let hs = step;
        let k2 = rhs(
            plant,
            t + C2 * hs,
            &x.axpy(&[(hs * A2[0], &k1)]),
            tau,
            stats,
        )?;
        let k3 = rhs(
            plant,
            t + C3 * hs,
            &x.axpy(&[(hs * A3[0], &k1), (hs * A3[1], &k2)]),
            tau,
            stats,
        )?;
        let k4 = rhs(
            plant,
            t + C4 * hs,
            &x.axpy(&[(hs * A4[0], &k1), (hs * A4[1], &k2), (hs * A4[2], &k3)]),
            tau,
            stats,
        )?;
        let k5 = rhs(
            plant,
            t + C5 * hs,
            &x.axpy(&[
                (hs * A5[0], &k1),
                (hs * A5[1], &k2),
                (hs * A5[2], &k3),
                (hs * A5[3], &k4),
            ]),
            tau,
            stats,
        )?;
        let k6 = rhs(
            plant,
            t + hs,
            &x.axpy(&[
                (hs * A6[0], &k1),
                (hs * A6[1], &k2),
                (hs * A6[2], &k3),
                (hs * A6[3], &k4),
                (hs * A6[4], &k5),
            ]),
            tau,
            stats,
        )?;
        let x_new = x.axpy(&[
            (hs * B[0], &k1),
            (hs * B[1], &k3),
            (hs * B[2], &k4),
            (hs * B[3], &k5),
            (hs * B[4], &k6),
        ]);
        let t_new = if last { t1 } else { t + hs };
        let k7 = rhs(plant, t_new, &x_new, tau, stats)?;
        let err = S::combination(&[
            (hs * E[0], &k1),
            (hs * E[1], &k3),
            (hs * E[2], &k4),
            (hs * E[3], &k5),
            (hs * E[4], &k6),
            (hs * E[5], &k7),
        ]);
        let (sum, count) = err.scaled_error(x, &x_new, settings.atol, settings.rtol);
        let norm = (sum / count as f64).sqrt();
        if norm <= 1.0 {
            *x = x_new;
            x.finish_step();
            t = t_new;
            k1 = k7; // first-same-as-last within the sample
            stats.steps += 1;
            after_step(t, x)?;
            let factor = if norm == 0.0 {
                5.0
            } else {
                (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0)
            };
            // A clipped last step says nothing about the natural size: keep the larger one.
            *h = if last {
                h.max(hs * factor)
            } else {
                hs * factor
            }
            .min(h_max);
        } else {
            stats.rejected += 1;
            let factor = if norm.is_finite() {
                (0.9 * norm.powf(-0.2)).clamp(0.2, 1.0)
            } else {
                0.2
            };
            *h = hs * factor;
            if *h < settings.h_min {
                return Err(StepError::StepTooSmall { t, h: *h }.into());
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
