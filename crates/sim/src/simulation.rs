//! The sampled-data runner (docs/SPEC.md §4): the controller sampled every `Tc` with zero-order hold,
//! the plant integrated between samples, monitors watching from outside.
//!
//! The split follows argmin's solver/observer design (its observers are the monitors here):
//! [`Simulation::step`] advances one control
//! sample at a time and returns the [`Sample`] it produced; [`Simulation::run`] loops and hands
//! every sample to the [`Monitor`]s (recorders, metrics, streaming writers). Stopping is data:
//! a [`StopError`] says when, which coordinate and which value, and whatever the monitors
//! recorded until then stays theirs.

use crate::error::InputError;
use crate::hardware::{Hardware, HardwareParams};
use crate::integrator::{
    AttitudeState, DisturbanceCarry, DopriSettings, IDENTITY_ATTITUDE, Integrator, IntegratorStats,
    PlantState, State, StepError, StepTimes, dopri5_interval, rk4_step,
};
use crate::numbers::echo_number;
use crate::plant::Plant;
use crate::trajectory::ReferenceSignal;
use serde::Serialize;
use spacearm_control::{ControlError, ControlInput, Controller, Signals};
use spacearm_model::{Dynamics, Vector};
use std::fmt;

/// Relative tolerance for "`Tc` is a whole multiple of `dt`" and "`T` a whole multiple of `Tc`".
pub const MULTIPLE_TOLERANCE: f64 = 1e-9;

/// Returns `round(a / b)` if `a` is a whole multiple (at least 1) of `b` within
/// [`MULTIPLE_TOLERANCE`], else `None`.
pub fn whole_multiple(a: f64, b: f64) -> Option<u64> {
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) {
        return None;
    }
    let ratio = a / b;
    let rounded = ratio.round();
    if rounded >= 1.0 && (ratio - rounded).abs() <= MULTIPLE_TOLERANCE * rounded && rounded < 1e15 {
        Some(rounded as u64)
    } else {
        None
    }
}

/// A state quantity named in stop errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Coordinates `q` (rad).
    Q,
    /// Rates `qdot` (rad/s).
    Qdot,
    /// Control torque `tau` (N·m).
    Tau,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::Q => "q",
            Quantity::Qdot => "qdot",
            Quantity::Tau => "tau",
        })
    }
}

/// Why a run stopped before its end time. Every variant carries the simulated time (s).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StopError {
    /// A state or torque component stopped being a finite number.
    #[error("stopped at t = {t} s: {quantity}[{coordinate}] = {value} is not finite")]
    NonFinite {
        /// Time (s).
        t: f64,
        /// Which quantity.
        quantity: Quantity,
        /// Coordinate index (0 is the base).
        coordinate: usize,
        /// The value.
        value: f64,
    },
    /// A state component left its configured bound `|x_i| <= bound`.
    #[error(
        "stopped at t = {t} s: |{quantity}[{coordinate}]| = |{value}| exceeds the bound {bound}"
    )]
    OutOfBounds {
        /// Time (s).
        t: f64,
        /// Which quantity.
        quantity: Quantity,
        /// Coordinate index.
        coordinate: usize,
        /// The value.
        value: f64,
        /// The bound.
        bound: f64,
    },
    /// The controller failed.
    #[error("stopped at t = {t} s: controller error: {source}")]
    Controller {
        /// Sample time (s).
        t: f64,
        /// The controller's error.
        source: ControlError,
    },
    /// The integrator or the plant model failed.
    #[error("stopped at t = {t} s: {source}")]
    Integrator {
        /// Time of the sample whose interval failed (s).
        t: f64,
        /// The integrator's error.
        source: StepError,
    },
    /// The reference layer (a task's resolved-rate layer) failed.
    #[error("stopped at t = {t} s: reference layer: {message}")]
    Layer {
        /// Sample time (s).
        t: f64,
        /// What went wrong.
        message: String,
    },
    /// A monitor (recorder, writer) failed.
    #[error("stopped at t = {t} s: monitor failed: {message}")]
    Monitor {
        /// Sample time (s).
        t: f64,
        /// What went wrong.
        message: String,
    },
}

impl StopError {
    /// The simulated time at which the run stopped (s).
    pub fn time(&self) -> f64 {
        match self {
            StopError::NonFinite { t, .. }
            | StopError::OutOfBounds { t, .. }
            | StopError::Controller { t, .. }
            | StopError::Integrator { t, .. }
            | StopError::Layer { t, .. }
            | StopError::Monitor { t, .. } => *t,
        }
    }
}

/// A monitor's failure; it stops the run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct MonitorError(pub String);

/// The checked timing of one sampled-data run (docs/SPEC.md §4): `T`, `dt`, `Tc` and the
/// integrator, with `Tc` a whole multiple of `dt` and `T` of `Tc`. [`Timing::new`] is the one
/// place these rules are checked; its errors name the scenario keys (`sim.duration`, `sim.dt`,
/// `sim.control_period`, `sim.integrator.rtol`, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    duration: f64,
    dt: f64,
    control_period: f64,
    substeps: u64,
    samples: u64,
    integrator: Integrator,
}

impl Timing {
    /// Checks and builds the timing: `duration`, `dt`, `control_period` positive and finite,
    /// `control_period` a whole multiple of `dt` and `duration` of `control_period` (relative
    /// tolerance [`MULTIPLE_TOLERANCE`]), and a DoPri integrator's tolerances positive.
    pub fn new(
        duration: f64, dt: f64, control_period: f64, integrator: Integrator,
    ) -> Result<Self, InputError> {
        for (name, value) in [
            ("duration", duration),
            ("dt", dt),
            ("control_period", control_period),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(InputError::invalid(
                    format!("sim.{name}"),
                    echo_number(value),
                    "a positive finite number (s)",
                ));
            }
        }
        let substeps = whole_multiple(control_period, dt).ok_or_else(|| {
            InputError::invalid(
                "sim.control_period",
                echo_number(control_period),
                format!(
                    "a whole multiple of sim.dt = {} (relative tolerance 1e-9)",
                    echo_number(dt)
                ),
            )
        })?;
        let samples = whole_multiple(duration, control_period).ok_or_else(|| {
            InputError::invalid(
                "sim.duration",
                echo_number(duration),
                format!(
                    "a whole multiple of sim.control_period = {} (relative tolerance 1e-9)",
                    echo_number(control_period)
                ),
            )
        })?;
        if let Integrator::Dopri5(d) = &integrator {
            check_dopri(d)?;
        }
        Ok(Self {
            duration,
            dt,
            control_period,
            substeps,
            samples,
            integrator,
        })
    }

    /// End time `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// Integrator step `dt` (s); for DoPri the largest step.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Control period `Tc` (s).
    pub fn control_period(&self) -> f64 {
        self.control_period
    }
    /// RK4 steps per control period, `Tc / dt`.
    pub fn substeps(&self) -> u64 {
        self.substeps
    }
    /// Control periods in the run, `T / Tc`; samples are taken at `k Tc` for `k = 0..=periods`.
    pub fn periods(&self) -> u64 {
        self.samples
    }
    /// The integrator.
    pub fn integrator(&self) -> &Integrator {
        &self.integrator
    }
}

/// Checks DoPri tolerances: positive finite `rtol`, `atol`, `h_min`, at least one step.
fn check_dopri(d: &DopriSettings) -> Result<(), InputError> {
    for (name, value) in [("rtol", d.rtol), ("atol", d.atol), ("h_min", d.h_min)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(InputError::invalid(
                format!("sim.integrator.{name}"),
                echo_number(value),
                "a positive finite number",
            ));
        }
    }
    if d.max_steps_per_sample == 0 {
        return Err(InputError::invalid(
            "sim.integrator.max_steps_per_sample",
            "0",
            "at least 1",
        ));
    }
    Ok(())
}

/// Timing and limits of one sampled-data run: a checked [`Timing`], plus optional state bounds
/// and actuator limits.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSettings<const N: usize> {
    timing: Timing,
    /// Optional bounds `|q_i| <= q_bound_i` (rad); leaving them stops the run.
    pub q_bound: Option<Vector<N>>,
    /// Optional bounds `|qdot_i| <= qdot_bound_i` (rad/s).
    pub qdot_bound: Option<Vector<N>>,
    /// Optional actuator limits `|tau_i| <= torque_limit_i` (N·m) applied to the controller's
    /// output before it is held.
    pub torque_limit: Option<Vector<N>>,
}

impl<const N: usize> SimSettings<N> {
    /// Checks the timing ([`Timing::new`]) and builds the settings; bounds and torque limits
    /// start off.
    pub fn new(
        duration: f64, dt: f64, control_period: f64, integrator: Integrator,
    ) -> Result<Self, InputError> {
        Timing::new(duration, dt, control_period, integrator).map(Self::from_timing)
    }

    /// The settings of an already checked timing; bounds and torque limits start off.
    pub fn from_timing(timing: Timing) -> Self {
        Self {
            timing,
            q_bound: None,
            qdot_bound: None,
            torque_limit: None,
        }
    }

    /// The timing.
    pub fn timing(&self) -> &Timing {
        &self.timing
    }
    /// End time `T` (s).
    pub fn duration(&self) -> f64 {
        self.timing.duration
    }
    /// Integrator step `dt` (s); for DoPri the largest step.
    pub fn dt(&self) -> f64 {
        self.timing.dt
    }
    /// Control period `Tc` (s).
    pub fn control_period(&self) -> f64 {
        self.timing.control_period
    }
    /// RK4 steps per control period, `Tc / dt`.
    pub fn substeps(&self) -> u64 {
        self.timing.substeps
    }
    /// Control periods in the run, `T / Tc`; samples are taken at `k Tc` for `k = 0..=samples`.
    pub fn periods(&self) -> u64 {
        self.timing.samples
    }
    /// The integrator.
    pub fn integrator(&self) -> &Integrator {
        &self.timing.integrator
    }
    /// Time of sample `k`: `k Tc` (s), computed without accumulating round-off.
    #[inline]
    pub fn sample_time(&self, k: u64) -> f64 {
        k as f64 * self.timing.control_period
    }
}

/// What monitors see at every control sample `t_k = k Tc`.
///
/// For `k < K` the torque is the one the controller just computed, held over `[t_k, t_k + Tc)`.
/// The final sample (`is_final`, `t = T`) repeats the last held torque and signals: no new
/// control is computed, and nothing is applied after it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize> {
    /// Sample index `k`.
    pub index: u64,
    /// Time `t_k` (s).
    pub t: f64,
    /// Control period `Tc` (s).
    pub period: f64,
    /// The plant's coordinates at `t_k` (rad): the true state, which every monitor needs (the
    /// record, the metrics, a spatial robot's base pose). The controller sees the sensors'
    /// measurement of it instead ([`Simulation::with_hardware`]).
    pub q: Vector<N>,
    /// The plant's rates at `t_k` (rad/s), the true state like [`Sample::q`].
    pub qdot: Vector<N>,
    /// The plant's base attitude at `t_k` (world from base) if the plant carries it (a drifting
    /// free-floating robot, [`AttitudeState::attitude`]); else the identity.
    pub attitude: [f64; 4],
    /// Reference `q_d` (rad).
    pub q_d: Vector<N>,
    /// Reference rate (rad/s).
    pub qdot_d: Vector<N>,
    /// Reference acceleration (rad/s²).
    pub qddot_d: Vector<N>,
    /// Tracking error `e = q - q_d` (rad).
    pub e: Vector<N>,
    /// Rate error `edot = qdot - qdot_d` (rad/s).
    pub edot: Vector<N>,
    /// The held torque (N·m), after actuator limits.
    pub tau: Vector<N>,
    /// The controller's internal signals after this sample's update (refreshed only when an
    /// monitor [needs them](Monitor::needs_signals) at this sample).
    pub signals: Signals<N>,
    /// True for the last sample, at `t = T`.
    pub is_final: bool,
}

impl<const N: usize> Default for Sample<N> {
    /// Sample 0 at `t = 0` with every value zero and no signals.
    fn default() -> Self {
        let zero = Vector::<N>::zeros();
        Sample {
            index: 0,
            t: 0.0,
            period: 0.0,
            q: zero,
            qdot: zero,
            attitude: [1.0, 0.0, 0.0, 0.0],
            q_d: zero,
            qdot_d: zero,
            qddot_d: zero,
            e: zero,
            edot: zero,
            tau: zero,
            signals: Signals::default(),
            is_final: false,
        }
    }
}

/// Watches a run sample by sample (recording, metrics, streaming). Called once per control
/// sample, in order, from the thread that runs the simulation.
pub trait Monitor<const N: usize> {
    /// Sees one sample; an error stops the run.
    fn watch(&mut self, sample: &Sample<N>) -> Result<(), MonitorError>;

    /// Whether this monitor reads [`Sample::signals`] at sample `index` (`is_final` for the
    /// last one). The runner only asks the controller for its signals when some monitor does
    /// (they can be costly, e.g. network weight norms); otherwise the sample carries the
    /// signals of an earlier sample. Default: always.
    fn needs_signals(&self, index: u64, is_final: bool) -> bool {
        let _ = (index, is_final);
        true
    }
}

/// A layer between the measured state and the controller that makes the joint reference
/// itself, at each control sample, from the measured state (a task's resolved-rate layer,
/// docs/SPEC.md §7.9). The controller then tracks the layer's reference, and the sample records
/// it as `q_d` (its error `e` is the error against it).
pub trait ReferenceLayer<const N: usize> {
    /// The joint reference at control sample `t` (period `period`) from the measured state
    /// `measured = (q, qdot)`, written over the reference signal's `(q_d, qdot_d, qddot_d)`.
    /// `plant` is the plant's true state `(q, qdot, attitude)` ([`Sample::attitude`]), for a
    /// layer that models a sensor of its own (an attitude sensor on the base, say); a layer must
    /// not read it otherwise.
    #[allow(clippy::too_many_arguments)]
    fn update(
        &mut self, t: f64, period: f64, measured: (&Vector<N>, &Vector<N>),
        plant: (&Vector<N>, &Vector<N>, &[f64; 4]), q_d: &mut Vector<N>, qdot_d: &mut Vector<N>,
        qddot_d: &mut Vector<N>,
    ) -> Result<(), String>;

    /// The joint reference at the final sample (`t = T`, where no control is computed): the
    /// layer's own `q_d` there, with the last rate and acceleration.
    fn last(&self, q_d: &mut Vector<N>, qdot_d: &mut Vector<N>, qddot_d: &mut Vector<N>);
}

/// Summary of a finished (or stopped) run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RunStats {
    /// Control samples produced (including the final one).
    pub samples: u64,
    /// Time of the last sample produced (s).
    pub last_time: f64,
    /// Integrator work.
    pub integrator: IntegratorStats,
    /// Torque components clipped by the simulation's actuator limits (`sim.torque_limit`).
    pub actuator_clips: u64,
}

/// A sampled-data simulation in progress (docs/SPEC.md §4).
///
/// Generic over the plant, the controller and the reference so that every RK4 stage and every
/// control sample is a direct call; the controller sees its nominal model as `&mut dyn Dynamics`.
/// The simulation holds the plant `P` and the nominal model `M` it runs (a caller that wants them
/// back passes `&mut` ones): each evaluates on its own workspace, built before the run and reused
/// by every stage and sample. Nothing is allocated after construction.
pub struct Simulation<'a, const N: usize, P, M, C, R> {
    plant: P,
    nominal: M,
    controller: &'a mut C,
    reference: &'a R,
    settings: SimSettings<N>,
    state: State<N>,
    /// The base attitude of a plant that [carries it](Plant::carries_attitude), integrated with
    /// `state`; the identity for any other plant.
    attitude: [f64; 4],
    /// Index of the next sample to produce.
    k: u64,
    sample: Sample<N>,
    /// Whether the interval after `sample` still has to be integrated.
    pending: bool,
    /// The integration's carry between hold intervals.
    hold: HoldCarry<N>,
    clips: u64,
    /// Actuators and sensors (ideal unless [`Simulation::with_hardware`] sets them).
    hardware: Hardware<N>,
    /// The layer that makes the joint reference from the measured state, if any.
    layer: Option<&'a mut dyn ReferenceLayer<N>>,
}

impl<'a, const N: usize, P, M, C, R> Simulation<'a, N, P, M, C, R>
where
    P: Plant<N>,
    M: Dynamics<N>,
    C: Controller<N>,
    R: ReferenceSignal<N>,
{
    /// Sets up a run from `initial` at `t = 0`. The controller is used as it is (call `reset`
    /// first to rerun one).
    pub fn new(
        plant: P, nominal: M, controller: &'a mut C, reference: &'a R, initial: State<N>,
        settings: SimSettings<N>,
    ) -> Self {
        let hold = HoldCarry::new(&settings.timing);
        Self {
            plant,
            nominal,
            controller,
            reference,
            settings,
            state: initial,
            attitude: IDENTITY_ATTITUDE,
            k: 0,
            sample: Sample::default(),
            pending: false,
            hold,
            clips: 0,
            hardware: Hardware::default(),
            layer: None,
        }
    }

    /// The same run with the joint reference made by `layer` from the measured state at each
    /// control sample ([`ReferenceLayer`]).
    pub fn with_layer(mut self, layer: &'a mut dyn ReferenceLayer<N>) -> Self {
        self.layer = Some(layer);
        self
    }

    /// The same run through non-ideal actuators and sensors: the controller sees the measured
    /// state and the plant gets the delivered torque (recorded as `tau`); the record, the
    /// metrics and the state checks keep the true state.
    pub fn with_hardware(mut self, params: &HardwareParams) -> Self {
        self.hardware = Hardware::new(params, self.settings.timing.control_period);
        self
    }

    /// The settings of this run.
    pub fn settings(&self) -> &SimSettings<N> {
        &self.settings
    }

    /// The current plant state.
    pub fn state(&self) -> &State<N> {
        &self.state
    }

    /// Integrator work so far.
    pub fn stats(&self) -> IntegratorStats {
        self.hold.stats
    }

    /// Samples produced so far, the last sample's time, the integrator work and actuator clips.
    pub fn run_stats(&self) -> RunStats {
        RunStats {
            samples: self.k,
            // Sample k - 1 was the last one produced (a sample whose control failed was not).
            last_time: match self.k {
                0 => 0.0,
                k => self.settings.sample_time(k - 1),
            },
            integrator: self.hold.stats,
            actuator_clips: self.clips,
        }
    }

    /// Advances to the next control sample and returns it; `Ok(None)` once the final sample
    /// (at `t = T`) has been returned. The interval after a sample is integrated at the next
    /// call, so monitors always see a sample before its interval can fail.
    pub fn step(&mut self) -> Result<Option<&Sample<N>>, StopError> {
        self.step_with(true)
    }

    /// [`step`](Self::step), reading the controller's signals only if `signals` is true.
    pub fn step_with(&mut self, signals: bool) -> Result<Option<&Sample<N>>, StopError> {
        if self.pending {
            self.integrate_interval()?;
            self.pending = false;
        }
        let periods = self.settings.timing.samples;
        if self.k > periods {
            return Ok(None);
        }
        let k = self.k;
        let t = self.settings.sample_time(k);
        let is_final = k == periods;
        // Every later state was checked where the integrator produced it, at this same time.
        if k == 0 {
            check_state(t, &self.state, &self.settings)?;
        }
        let s = &mut self.sample;
        s.index = k;
        s.t = t;
        s.period = self.settings.timing.control_period;
        s.q = self.state.q;
        s.qdot = self.state.qdot;
        s.attitude = self.attitude;
        s.is_final = is_final;
        self.reference
            .evaluate(t, &mut s.q_d, &mut s.qdot_d, &mut s.qddot_d);
        if is_final {
            if let Some(layer) = &self.layer {
                layer.last(&mut s.q_d, &mut s.qdot_d, &mut s.qddot_d);
            }
        }
        s.e = s.q - s.q_d;
        s.edot = s.qdot - s.qdot_d;
        if !is_final {
            let period = self.settings.timing.control_period;
            let (q, qdot) = self.hardware.measure(t, period, &s.q, &s.qdot);
            if let Some(layer) = &mut self.layer {
                layer
                    .update(
                        t,
                        period,
                        (&q, &qdot),
                        (&s.q, &s.qdot, &s.attitude),
                        &mut s.q_d,
                        &mut s.qdot_d,
                        &mut s.qddot_d,
                    )
                    .map_err(|message| StopError::Layer { t, message })?;
                s.e = s.q - s.q_d;
                s.edot = s.qdot - s.qdot_d;
            }
            let input = ControlInput {
                t,
                q,
                qdot,
                q_d: s.q_d,
                qdot_d: s.qdot_d,
                qddot_d: s.qddot_d,
            };
            let mut tau = s.tau;
            self.controller
                .update(&input, &mut self.nominal, period, &mut tau)
                .map_err(|source| StopError::Controller { t, source })?;
            if let Some(limit) = &self.settings.torque_limit {
                for i in 0..N {
                    let clipped = tau[i].clamp(-limit[i], limit[i]);
                    if clipped != tau[i] {
                        self.clips += 1;
                    }
                    tau[i] = clipped;
                }
            }
            let tau = self.hardware.actuate(t, period, &tau);
            if let Some(i) = tau.iter().position(|v| !v.is_finite()) {
                return Err(StopError::NonFinite {
                    t,
                    quantity: Quantity::Tau,
                    coordinate: i,
                    value: tau[i],
                });
            }
            s.tau = tau;
            self.pending = true;
        }
        if signals {
            // After the update; at the final sample, the signals of the last update.
            s.signals = self.controller.signals();
        }
        self.k += 1;
        Ok(Some(&self.sample))
    }

    /// Integrates the plant over `[t_k, t_k + Tc)` with the held torque: its joints alone, or
    /// its joints and base attitude together if the plant carries the attitude.
    fn integrate_interval(&mut self) -> Result<(), StopError> {
        let tau = self.sample.tau;
        let k = self.sample.index;
        if !self.plant.carries_attitude() {
            return integrate_hold(
                &mut self.plant,
                &self.settings,
                k,
                &tau,
                &mut self.state,
                &mut self.hold,
            );
        }
        let mut x = AttitudeState {
            joints: self.state,
            attitude: self.attitude,
        };
        let result = integrate_hold(
            &mut self.plant,
            &self.settings,
            k,
            &tau,
            &mut x,
            &mut self.hold,
        );
        // Kept on failure too, as far as the integration got.
        self.state = x.joints;
        self.attitude = x.attitude;
        result
    }

    /// Runs to the end (or the first error), handing every sample to every monitor in order.
    ///
    /// On error the monitors keep what they saw; the error says when and why.
    pub fn run(&mut self, monitors: &mut [&mut dyn Monitor<N>]) -> Result<RunStats, StopError> {
        loop {
            let k = self.k;
            let is_final = k == self.settings.timing.samples;
            let signals = monitors.iter().any(|o| o.needs_signals(k, is_final));
            let Some(sample) = self.step_with(signals)? else {
                break;
            };
            for monitor in monitors.iter_mut() {
                monitor.watch(sample).map_err(|e| StopError::Monitor {
                    t: sample.t,
                    message: e.0,
                })?;
            }
        }
        Ok(self.run_stats())
    }
}

/// What the integration carries from one hold interval to the next: DoPri's step size, RK4's
/// disturbance at the end of the last step, and the integrator's work counters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoldCarry<const N: usize> {
    dopri_h: f64,
    carry: DisturbanceCarry<N>,
    stats: IntegratorStats,
}

impl<const N: usize> HoldCarry<N> {
    /// The carry at the start of a run on `timing` (DoPri's first step is `dt`).
    pub fn new(timing: &Timing) -> Self {
        Self {
            dopri_h: timing.dt,
            carry: DisturbanceCarry::default(),
            stats: IntegratorStats::default(),
        }
    }

    /// Integrator work so far.
    pub fn stats(&self) -> IntegratorStats {
        self.stats
    }
}

/// Integrates `plant` from `state` over the hold interval after sample `k`, `[k Tc, (k + 1) Tc)`,
/// with the held torque `tau` (docs/SPEC.md §4): RK4 steps of `dt` whose times are computed from
/// the sample time (never accumulated; the last ends at exactly the next sample time), or one
/// DoPri interval; every state is checked against the settings' bounds where it is produced.
/// The one integration of a hold interval: the runner and the plant FMU both call it, with the
/// joints' [`State`] or, for a plant that carries the base attitude, an [`AttitudeState`].
pub fn integrate_hold<const N: usize, P: Plant<N>, S: PlantState<N>>(
    plant: &mut P, settings: &SimSettings<N>, k: u64, tau: &Vector<N>, state: &mut S,
    hold: &mut HoldCarry<N>,
) -> Result<(), StopError> {
    let t0 = settings.sample_time(k);
    match settings.timing.integrator {
        Integrator::Rk4 => {
            let dt = settings.timing.dt;
            let substeps = settings.timing.substeps;
            for j in 0..substeps {
                let times = StepTimes {
                    start: t0 + j as f64 * dt,
                    h: dt,
                    end: if j + 1 == substeps {
                        settings.sample_time(k + 1)
                    } else {
                        t0 + (j + 1) as f64 * dt
                    },
                };
                rk4_step(plant, times, tau, state, &mut hold.stats, &mut hold.carry)
                    .map_err(|source| StopError::Integrator { t: t0, source })?;
                check_state(times.end, state.joints(), settings)?;
            }
        }
        Integrator::Dopri5(d) => {
            let t1 = settings.sample_time(k + 1);
            dopri5_interval(
                plant,
                t0,
                t1,
                tau,
                state,
                &mut hold.dopri_h,
                settings.timing.dt,
                &d,
                &mut hold.stats,
                |t, x: &S| check_state(t, x.joints(), settings).map_err(IntervalError::Stop),
            )
            .map_err(|e: IntervalError| match e {
                IntervalError::Step(source) => StopError::Integrator { t: t0, source },
                IntervalError::Stop(stop) => stop,
            })?;
        }
    }
    Ok(())
}

/// Internal error of the DoPri interval: the integrator's own or a state check's.
enum IntervalError {
    Step(StepError),
    Stop(StopError),
}

impl From<StepError> for IntervalError {
    fn from(e: StepError) -> Self {
        IntervalError::Step(e)
    }
}

/// Non-finite and bound checks on a state at time `t`: the error the run stops with.
#[inline]
pub fn check_state<const N: usize>(
    t: f64, x: &State<N>, settings: &SimSettings<N>,
) -> Result<(), StopError> {
    for (quantity, v, bound) in [
        (Quantity::Q, &x.q, &settings.q_bound),
        (Quantity::Qdot, &x.qdot, &settings.qdot_bound),
    ] {
        for i in 0..N {
            let value = v[i];
            if !value.is_finite() {
                return Err(StopError::NonFinite {
                    t,
                    quantity,
                    coordinate: i,
                    value,
                });
            }
            if let Some(b) = bound {
                if value.abs() > b[i] {
                    return Err(StopError::OutOfBounds {
                        t,
                        quantity,
                        coordinate: i,
                        value,
                        bound: b[i],
                    });
                }
            }
        }
    }
    Ok(())
}
