//! The plant seen by the integrators: accelerations from state, held control torque and time.

use crate::disturbance::Disturbance;
use spacearm_model::{
    ChainParams, Dynamics, ModelError, PlanarChain, TwoLinkClosedForm, Vector, forward_dynamics,
};

/// The simulated plant: `qddot = f(t, q, qdot, tau)` for the held control torque `tau` (N·m).
///
/// The runner calls this at every integrator stage with the stage time, so time-varying
/// disturbances are evaluated where the integrator needs them (SPEC §4). Generic (not `dyn`)
/// so each stage is a direct call.
pub trait Plant<const N: usize> {
    /// Writes the accelerations (rad/s²) at stage time `t` (s). Fails on a non-finite input or
    /// an inertia matrix that is not positive definite.
    fn acceleration(
        &self,
        t: f64,
        q: &Vector<N>,
        qdot: &Vector<N>,
        tau: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError>;
}

/// A rigid-body model driven by the control torque plus an external disturbance:
/// `D(q) qddot + H(q, qdot) qdot = tau + tau_d(t)` (SPEC §1).
#[derive(Clone, Debug, PartialEq)]
pub struct DisturbedPlant<M, D> {
    /// The exact dynamics of the robot.
    pub model: M,
    /// The external disturbance `tau_d(t)` (N·m).
    pub disturbance: D,
}

impl<const N: usize, M: Dynamics<N>, D: Disturbance<N>> Plant<N> for DisturbedPlant<M, D> {
    #[inline]
    fn acceleration(
        &self,
        t: f64,
        q: &Vector<N>,
        qdot: &Vector<N>,
        tau: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let mut tau_d = Vector::<N>::zeros();
        self.disturbance.torque(t, &mut tau_d);
        let total = tau + tau_d;
        forward_dynamics(&self.model, q, qdot, &total, qddot)
    }
}

/// A model type that can be built from physical parameters: the plant and the nominal model of
/// a scenario are both of this type, chosen once per robot size (the closed form for `N = 3`).
pub trait ModelFromParams<const N: usize>: Dynamics<N> + Sized {
    /// Builds the model.
    fn from_params(params: ChainParams<N>) -> Self;
}

impl<const N: usize> ModelFromParams<N> for PlanarChain<N> {
    fn from_params(params: ChainParams<N>) -> Self {
        PlanarChain::new(params)
    }
}

impl ModelFromParams<3> for TwoLinkClosedForm {
    fn from_params(params: ChainParams<3>) -> Self {
        TwoLinkClosedForm::new(params)
    }
}
