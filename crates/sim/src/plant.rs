//! The plant seen by the integrators: accelerations from state, held control torque and time.

use crate::disturbance::Disturbance;
use crate::integrator::{AttitudeState, State};
use spacearm_model::{ChainParams, Dynamics, ModelError, PlanarChain, TwoLinkClosedForm, Vector};

/// The simulated plant: `qddot = f(t, q, qdot, tau)` for the held control torque `tau` (N·m).
///
/// The runner calls this at every integrator stage with the stage time, so time-varying
/// disturbances are evaluated where the integrator needs them (docs/SPEC.md §4). The time-dependent part
/// is split out ([`Plant::disturbance`]) so that an integrator can evaluate it once per distinct
/// stage time: RK4's two middle stages share a time, and its last stage's time is the next
/// step's first. Generic (not `dyn`) so each stage is a direct call.
pub trait Plant<const N: usize> {
    /// Writes the external disturbance torque `tau_d(t)` (N·m) at time `t` (s) into `out`. It
    /// must depend on `t` alone: integrators reuse the value for the same `t`.
    fn disturbance(&self, t: f64, out: &mut Vector<N>);

    /// Writes the accelerations (rad/s²) under the control torque `tau` plus the disturbance
    /// torque `tau_d` that [`Plant::disturbance`] gave for the stage time `t` (s). Fails on a
    /// non-finite input or an inertia matrix that is not positive definite.
    fn acceleration_with(
        &mut self, t: f64, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, tau_d: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError>;

    /// The rate of the joints and base attitude `x` at stage time `t` (s) under `tau` plus
    /// `tau_d`, for the integrators of a plant that
    /// [carries the base attitude](Plant::carries_attitude): `(qdot, qddot)` and the
    /// quaternion's rate. By default [`Plant::acceleration_with`] with the attitude at rest (the
    /// dynamics of a plant that does not carry it do not depend on it).
    #[inline]
    fn rate_with(
        &mut self, t: f64, x: &AttitudeState<N>, tau: &Vector<N>, tau_d: &Vector<N>,
    ) -> Result<AttitudeState<N>, ModelError> {
        let mut a = Vector::<N>::zeros();
        self.acceleration_with(t, &x.joints.q, &x.joints.qdot, tau, tau_d, &mut a)?;
        Ok(AttitudeState {
            joints: State::new(x.joints.qdot, a),
            attitude: [0.0; 4],
        })
    }

    /// Whether the plant's dynamics depend on the base attitude (a drifting free-floating
    /// robot): its runs integrate an [`AttitudeState`], the joints and the attitude together,
    /// renormalising the attitude after each step (docs/SPEC.md §7.5); every other plant's
    /// integrate the joints' [`State`] alone. False by default.
    #[inline]
    fn carries_attitude(&self) -> bool {
        false
    }

    /// Writes the accelerations (rad/s²) at stage time `t` (s): the disturbance and
    /// [`Plant::acceleration_with`] in one call.
    #[inline]
    fn acceleration(
        &mut self, t: f64, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let mut tau_d = Vector::<N>::zeros();
        self.disturbance(t, &mut tau_d);
        self.acceleration_with(t, q, qdot, tau, &tau_d, qddot)
    }
}

impl<const N: usize, P: Plant<N> + ?Sized> Plant<N> for &mut P {
    #[inline]
    fn disturbance(&self, t: f64, out: &mut Vector<N>) {
        (**self).disturbance(t, out)
    }

    #[inline]
    fn acceleration_with(
        &mut self, t: f64, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, tau_d: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        (**self).acceleration_with(t, q, qdot, tau, tau_d, qddot)
    }

    #[inline]
    fn rate_with(
        &mut self, t: f64, x: &AttitudeState<N>, tau: &Vector<N>, tau_d: &Vector<N>,
    ) -> Result<AttitudeState<N>, ModelError> {
        (**self).rate_with(t, x, tau, tau_d)
    }

    #[inline]
    fn carries_attitude(&self) -> bool {
        (**self).carries_attitude()
    }
}

/// A rigid-body model driven by the control torque plus an external disturbance:
/// `D(q) qddot + H(q, qdot) qdot = tau + tau_d(t)` (docs/SPEC.md §1).
#[derive(Clone, Debug, PartialEq)]
pub struct DisturbedPlant<M, D> {
    /// The exact dynamics of the robot.
    pub model: M,
    /// The external disturbance `tau_d(t)` (N·m).
    pub disturbance: D,
}

impl<const N: usize, M: Dynamics<N>, D: Disturbance<N>> Plant<N> for DisturbedPlant<M, D> {
    #[inline]
    fn disturbance(&self, t: f64, out: &mut Vector<N>) {
        self.disturbance.torque(t, out);
    }

    #[inline]
    fn acceleration_with(
        &mut self, _t: f64, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, tau_d: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        // Same contract and arithmetic as `spacearm_model::forward_dynamics`, with the
        // disturbance passed in rather than evaluated here.
        for v in [q, qdot] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(ModelError::NonFiniteInput {
                    index,
                    value: v[index],
                });
            }
        }
        self.model.acceleration(q, qdot, &(tau + tau_d), qddot)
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

#[cfg(test)]
mod tests {
    use super::*;
    use spacearm_model::forward_dynamics;

    fn chain5() -> PlanarChain<5> {
        PlanarChain::new(
            ChainParams::<5>::new(
                [40.0, 4.0, 3.0, 2.0, 1.0],
                [16.67, 1.5, 1.5, 0.8, 0.3],
                [1.0, 1.0, 1.0, 0.8, 0.5],
                [0.0, 0.5, 0.5, 0.4, 0.25],
            )
            .unwrap(),
        )
    }

    #[test]
    fn plant_is_the_model_crates_forward_dynamics_under_tau_plus_tau_d() {
        let mut chain = chain5();
        let q = Vector::<5>::new(0.3, -1.2, 0.7, 2.0, -0.4);
        let qdot = Vector::<5>::new(0.5, -0.3, 1.1, 0.2, -2.0);
        let tau = Vector::<5>::new(3.0, -1.0, 0.5, 0.2, -0.1);
        let (mut a, mut b) = (Vector::<5>::zeros(), Vector::<5>::zeros());
        let mut quiet = DisturbedPlant {
            model: chain.clone(),
            disturbance: crate::disturbance::NoDisturbance,
        };
        quiet.acceleration(0.0, &q, &qdot, &tau, &mut a).unwrap();
        forward_dynamics(&mut chain, &q, &qdot, &tau, &mut b).unwrap();
        assert_eq!(a, b);
        // tau_d(t) = (t, -t, 2t, 0, 1): the split and the one-call forms agree bit for bit.
        let mut disturbed = DisturbedPlant {
            model: chain.clone(),
            disturbance: |t: f64| Vector::<5>::new(t, -t, 2.0 * t, 0.0, 1.0),
        };
        let mut tau_d = Vector::<5>::zeros();
        disturbed.disturbance(0.25, &mut tau_d);
        assert_eq!(tau_d, Vector::<5>::new(0.25, -0.25, 0.5, 0.0, 1.0));
        disturbed
            .acceleration_with(0.25, &q, &qdot, &tau, &tau_d, &mut a)
            .unwrap();
        let mut c = Vector::<5>::zeros();
        disturbed
            .acceleration(0.25, &q, &qdot, &tau, &mut c)
            .unwrap();
        assert_eq!(a, c);
        forward_dynamics(&mut chain, &q, &qdot, &(tau + tau_d), &mut b).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn plant_rejects_non_finite_states() {
        let chain = chain5();
        let mut plant = DisturbedPlant {
            model: chain,
            disturbance: crate::disturbance::NoDisturbance,
        };
        let mut q = Vector::<5>::zeros();
        q[3] = f64::NAN;
        let mut a = Vector::<5>::zeros();
        let err = plant
            .acceleration(0.0, &q, &Vector::zeros(), &Vector::zeros(), &mut a)
            .unwrap_err();
        assert!(matches!(err, ModelError::NonFiniteInput { index: 3, .. }));
    }
}
