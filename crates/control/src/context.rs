//! What the adaptive pieces see when they advance by one control period.

use spacearm_model::{Matrix, Vector};

/// One sample's signals, handed to every adaptive piece (reaching-law states, estimators,
/// observer) after the torque has been computed, so it can advance by forward Euler.
///
/// Pieces compute their next state from this without changing their visible state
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
    /// adaptive laws (SPEC §3).
    pub ds_dedot: &'a Vector<N>,
    /// Measured rates `qdot` (rad/s).
    pub qdot: &'a Vector<N>,
    /// Nominal inertia `D0(q)` (kg·m²).
    pub d0: &'a Matrix<N>,
    /// Nominal Coriolis/centrifugal matrix `H0(q, qdot)` (kg·m²/s).
    pub h0: &'a Matrix<N>,
    /// The torque actually applied this sample, after any torque limit (N·m).
    pub tau: &'a Vector<N>,
    /// Control period `Tc` (s), the forward-Euler step.
    pub period: f64,
}
