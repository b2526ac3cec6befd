//! The protocol every adaptive part of a sliding-mode controller follows (reaching-law states,
//! uncertainty bounds, gains, observers), and the [`StepContext`] it advances from.
//!
//! Per sample the controller first computes the torque from the parts' current states, then
//! advances them in two phases: every part [`prepare`](AdaptivePart::prepare)s its next state by
//! forward Euler (checking it is finite) without changing the current one, and only when all of
//! them succeeded does the controller [`commit`](AdaptivePart::commit) every part. A failed
//! sample therefore leaves the whole controller as it was.

use crate::interface::ControlError;
use spacearm_model::{Matrix, Vector};

/// One sample's signals, handed to every adaptive part (reaching-law states, estimators,
/// observer) after the torque has been computed, so it can advance by forward Euler.
///
/// Parts compute their next state from this without changing their visible state
/// (`prepare`), and the controller commits all of them only when all succeeded.
#[derive(Clone, Copy, Debug)]
pub struct StepContext<'a, const N: usize> {
    /// Tracking error `e = q - q_d` (rad).
    pub e: &'a Vector<N>,
    /// Error rate `edot = qdot - qdot_d` (rad/s).
    pub edot: &'a Vector<N>,
    /// Sliding variable `s` (the surface's unit).
    pub s: &'a Vector<N>,
    /// `∂s/∂edot` per coordinate (for the NFTSM surface `b2 g2 |edot|^(g2-1)`), the drive of the
    /// adaptive laws (docs/SPEC.md §3).
    pub ds_dedot: &'a Vector<N>,
    /// Measured rates `qdot` (rad/s).
    pub qdot: &'a Vector<N>,
    /// Nominal inertia `D0(q)` (kg·m²).
    pub d0: &'a Matrix<N>,
    /// Nominal bias `H0(q, qdot) qdot` (N·m), the Coriolis/centrifugal torque.
    pub h0_qdot: &'a Vector<N>,
    /// The torque actually applied this sample, after any torque limit (N·m).
    pub tau: &'a Vector<N>,
    /// Per coordinate, whether the controller's torque limit clipped this sample's torque (for
    /// adaptive laws that stop learning while the actuator saturates).
    pub saturated: &'a [bool; N],
    /// Control period `Tc` (s), the forward-Euler step.
    pub period: f64,
}

/// A part of a controller on `N` coordinates that may carry adaptive state: the two-phase step
/// (see the [module docs](self)), a reset, and whether its signal is worth recording.
///
/// Stateless parts (`NoBound`, `FixedGain`, the constant reaching laws, …) keep every default.
/// [`crate::UncertaintyBound`], [`crate::GainSource`], [`crate::DisturbanceObserver`] and
/// [`crate::ReachingLaw`] build on it.
pub trait AdaptivePart<const N: usize> {
    /// Computes the next state from `ctx` without changing the current one.
    fn prepare(&mut self, _ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        Ok(())
    }

    /// Makes the state from the last successful `prepare` current.
    fn commit(&mut self) {}

    /// Returns to the initial state.
    fn reset(&mut self) {}

    /// Whether the part's signal is worth recording in [`crate::Signals`] (`rho_hat`, `n_hat`,
    /// `disturbance_estimate`); `false` for absent parts.
    fn reports(&self) -> bool {
        false
    }
}
