//! A drifting free-floating robot in a run (docs/SPEC.md §7.7): the system's angular momentum
//! `h0` (`[initial] h0`) is not zero, so the joint dynamics depend on the base attitude and the
//! plant integrates it with the joints ([`DriftingPlant`]).

use spacearm_model::spatial::{
    SpatialData, SpatialModel, Vec3, drifting_forward_dynamics, quaternion_rate,
};
use spacearm_model::{ModelError, Vector};

use crate::integrator::{AttitudeState, IDENTITY_ATTITUDE, State};
use crate::plant::Plant;

/// The drift of a free-floating robot: its model and momentum, with a workspace of its own.
#[derive(Clone, Debug)]
pub struct Drift {
    model: SpatialModel,
    data: Box<SpatialData>,
    /// The system's angular momentum about its centre of mass (kg·m²/s, world axes).
    h0: Vec3,
}

impl Drift {
    /// The drift of `model` with angular momentum `h0` (kg·m²/s, world axes).
    pub fn new(model: &SpatialModel, h0: Vec3) -> Self {
        Self {
            model: model.clone(),
            data: Box::new(SpatialData::new()),
            h0,
        }
    }
}

/// The run's plant `P` (the joint-space plant of the scenario, with its disturbance) or, with a
/// [`Drift`], the drifting free-floating robot under the same disturbance: the base attitude is
/// then a state ([`AttitudeState::attitude`]) integrated with the joints in every stage, the
/// joints' accelerations and the attitude's rate from the full floating system of
/// docs/SPEC.md §7.2 at that attitude ([`drifting_forward_dynamics`]). Without a drift it is
/// `P`, bit for bit, and its runs integrate the joints alone.
#[derive(Clone, Debug)]
pub struct DriftingPlant<P> {
    /// The scenario's plant (its model at zero momentum, and the disturbance).
    pub plant: P,
    /// The drift, if the momentum is not zero.
    pub drift: Option<Drift>,
}

impl<P> DriftingPlant<P> {
    /// The accelerations and the attitude's rate of the drifting robot at `x` under the joint
    /// efforts `effort` (N·m or N). Out of line, so that the plant without a drift stays a
    /// branch in front of `P`'s own, inlined, evaluation.
    #[inline(never)]
    fn drifting_rate<const N: usize>(
        drift: &mut Drift, x: &AttitudeState<N>, effort: &Vector<N>,
    ) -> Result<AttitudeState<N>, ModelError> {
        let joints = &x.joints;
        for v in [&joints.q, &joints.qdot] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(ModelError::NonFiniteInput {
                    index,
                    value: v[index],
                });
            }
        }
        let mut qddot = Vector::<N>::zeros();
        let twist = drifting_forward_dynamics(
            &drift.model,
            &mut drift.data,
            &x.attitude,
            &drift.h0,
            joints.q.as_slice(),
            joints.qdot.as_slice(),
            effort.as_slice(),
            qddot.as_mut_slice(),
        )?;
        Ok(AttitudeState {
            joints: State::new(joints.qdot, qddot),
            attitude: quaternion_rate(&x.attitude, &twist.angular),
        })
    }
}

impl<P> DriftingPlant<P> {
    /// The joint accelerations of the drifting robot at the joints `(q, qdot)` and the
    /// world-aligned attitude under the joint efforts `effort`. Out of line, as
    /// [`drifting_rate`](Self::drifting_rate) is.
    #[inline(never)]
    fn drifting_acceleration<const N: usize>(
        drift: &mut Drift, q: &Vector<N>, qdot: &Vector<N>, effort: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let at_identity = AttitudeState {
            joints: State::new(*q, *qdot),
            attitude: IDENTITY_ATTITUDE,
        };
        *qddot = Self::drifting_rate(drift, &at_identity, effort)?
            .joints
            .qdot;
        Ok(())
    }
}

impl<const N: usize, P: Plant<N>> Plant<N> for DriftingPlant<P> {
    #[inline]
    fn disturbance(&self, t: f64, out: &mut Vector<N>) {
        self.plant.disturbance(t, out);
    }

    /// Without a drift, `P`'s. With one, the joint accelerations at the world-aligned attitude
    /// (a drifting robot's depend on the attitude, which only [`Plant::rate_with`] is given: the
    /// integrators call that).
    #[inline]
    fn acceleration_with(
        &mut self, t: f64, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, tau_d: &Vector<N>,
        qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        match &mut self.drift {
            None => self.plant.acceleration_with(t, q, qdot, tau, tau_d, qddot),
            Some(drift) => Self::drifting_acceleration(drift, q, qdot, &(tau + tau_d), qddot),
        }
    }

    #[inline]
    fn rate_with(
        &mut self, t: f64, x: &AttitudeState<N>, tau: &Vector<N>, tau_d: &Vector<N>,
    ) -> Result<AttitudeState<N>, ModelError> {
        match &mut self.drift {
            None => self.plant.rate_with(t, x, tau, tau_d),
            Some(drift) => Self::drifting_rate(drift, x, &(tau + tau_d)),
        }
    }

    #[inline]
    fn carries_attitude(&self) -> bool {
        self.drift.is_some()
    }
}
