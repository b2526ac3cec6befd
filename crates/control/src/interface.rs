//! The one interface every controller implements, and the signals it exposes for recording.

use core::fmt;
use spacearm_model::{Dynamics, Vector};

/// One control sample: time, measured state and reference (docs/SPEC.md §3, `e = q - q_d`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlInput<const N: usize> {
    /// Sample time (s).
    pub t: f64,
    /// Measured coordinates `q` (rad).
    pub q: Vector<N>,
    /// Measured rates `qdot` (rad/s).
    pub qdot: Vector<N>,
    /// Reference `q_d` (rad).
    pub q_d: Vector<N>,
    /// Reference rate `qdot_d` (rad/s).
    pub qdot_d: Vector<N>,
    /// Reference acceleration `qddot_d` (rad/s²).
    pub qddot_d: Vector<N>,
}

/// Internal signals of a controller after its latest update, for recording and plots.
///
/// `None` means the controller has no such signal (or has not run since construction or
/// [`Controller::reset`]). `s`, `rho_hat`, `n_hat` and `disturbance_estimate` are the values the
/// latest torque was computed from. Fixed size: reading it never allocates.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Signals<const N: usize> {
    /// Sliding variable `s` per coordinate (units of the surface, rad for NFTSM).
    pub s: Option<Vector<N>>,
    /// Estimated uncertainty bound `rho_hat` (or the fixed `rho`) per coordinate (rad/s²).
    pub rho_hat: Option<Vector<N>>,
    /// Adaptive compensation gain `N_hat` (or the fixed `N`) per coordinate (1/s²).
    pub n_hat: Option<Vector<N>>,
    /// Observer estimate of the lumped uncertainty `Gamma_hat` (rad/s²).
    pub disturbance_estimate: Option<Vector<N>>,
    /// A summary of each coordinate's network weights: their Euclidean norm (rad/s²), after the
    /// latest adaptive step.
    pub weight_norm: Option<Vector<N>>,
    /// Internal state of the reaching law, if it has one: the super-twisting integral `z`
    /// (rad/s²), after the latest step.
    pub reaching_state: Option<Vector<N>>,
    /// How many times a singular term was guarded (classic TSMC's `|e|^(q/p-1) edot`), in total.
    pub singular_guard_hits: u64,
    /// How many torque components were clipped by torque limits, in total.
    pub torque_clips: u64,
}

/// Why a controller could not produce a torque. The torque buffer is left unchanged.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ControlError {
    /// An input held a NaN or infinite value.
    NonFiniteInput {
        /// Which input: `"q"`, `"qdot"`, `"q_d"`, `"qdot_d"`, `"qddot_d"` or `"t"`.
        field: &'static str,
        /// Coordinate index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The computed torque or an internal state became non-finite (a numerical failure).
    NonFiniteOutput {
        /// Which quantity: `"tau"`, `"weights"`, `"n_hat"`, `"observer"`, …
        field: &'static str,
        /// Coordinate index.
        index: usize,
    },
    /// The nominal inertia matrix `D0` was not positive definite where an inverse was needed.
    NominalNotPositiveDefinite,
    /// The control period was not a positive finite number.
    InvalidPeriod(f64),
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::NonFiniteInput {
                field,
                index,
                value,
            } => write!(f, "non-finite controller input {field}[{index}] = {value}"),
            ControlError::NonFiniteOutput { field, index } => {
                write!(f, "controller produced a non-finite {field}[{index}]")
            }
            ControlError::NominalNotPositiveDefinite => {
                write!(f, "nominal inertia matrix D0 is not positive definite")
            }
            ControlError::InvalidPeriod(p) => {
                write!(f, "control period {p} s: expected a positive finite number")
            }
        }
    }
}

impl core::error::Error for ControlError {}

/// A feedback controller on `N` coordinates, sampled every `period` seconds.
///
/// Object safe, so a simulator can hold `Box<dyn Controller<N>>`; allocation-free.
pub trait Controller<const N: usize> {
    /// Computes the torque for this sample into `tau` (N·m), then advances the adaptive states
    /// (weights, gains, observer) by forward Euler over `period` (s).
    ///
    /// `nominal` is the controller's own model (`D0`, `H0`), not the plant; it is lent mutably
    /// because a model evaluates on its own reusable workspace ([`Dynamics`]). On error `tau` and
    /// the internal state are left as they were.
    fn update(
        &mut self, input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError>;

    /// The internal signals after the latest update.
    fn signals(&self) -> Signals<N>;

    /// Returns the controller to its initial state (initial weights, gains, observer).
    fn reset(&mut self);
}
