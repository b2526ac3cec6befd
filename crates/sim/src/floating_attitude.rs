//! The attitude of a free-floating base between control samples (docs/SPEC.md §7.7): it is not
//! a function of the joint state (the zero-momentum constraint is non-holonomic), so it is
//! integrated from the joint motion.

use spacearm_model::Vector;
use spacearm_model::spatial::{
    SpatialData, SpatialModel, Vec3, attitude_step, zero_momentum_twist,
};

use crate::simulation::MonitorError;
use crate::spatial::IDENTITY;

/// The previous control sample of a free-floating run: time, joint state and base angular
/// velocity (base frame).
#[derive(Clone, Copy)]
struct Previous<const N: usize> {
    t: f64,
    q: Vector<N>,
    qdot: Vector<N>,
    omega: Vec3,
}

/// The attitude of a free-floating base, integrated from the joint motion at the control samples
/// (docs/SPEC.md §7.7): starts aligned with the world; each [`advance`](Self::advance) steps it by
/// RK4 on `Q̇ = ½ Q ⊗ (0, ω(t))` from the previous sample, with `ω` the zero-momentum base rate
/// of `model` at the joint state interpolated by cubic Hermite interpolation. The recorder runs
/// it on the true state and the plant's model; a task layer on the measured joints and the
/// nominal model.
#[derive(Clone)]
pub(crate) struct FloatingAttitude<const N: usize> {
    data: Box<SpatialData>,
    orientation: [f64; 4],
    previous: Option<Previous<N>>,
}

impl<const N: usize> FloatingAttitude<N> {
    /// Aligned with the world, before the first sample.
    pub(crate) fn new() -> Self {
        Self {
            data: Box::new(SpatialData::new()),
            orientation: IDENTITY,
            previous: None,
        }
    }

    /// The attitude (world from base) at the last sample.
    pub(crate) fn orientation(&self) -> &[f64; 4] {
        &self.orientation
    }

    /// The zero-momentum base angular velocity of a free-floating robot (rad/s, base frame).
    pub(crate) fn rate(
        &mut self, model: &SpatialModel, q: &Vector<N>, qdot: &Vector<N>,
    ) -> Result<Vec3, MonitorError> {
        zero_momentum_twist(model, &mut self.data, q.as_slice(), qdot.as_slice())
            .map(|twist| twist.angular)
            .map_err(|e| MonitorError(format!("base motion: the system inertia is singular ({e})")))
    }

    /// Advances the attitude from the previous sample to the joint state `(q, qdot)` at `t`;
    /// returns the base angular velocity there.
    pub(crate) fn advance(
        &mut self, model: &SpatialModel, t: f64, q: &Vector<N>, qdot: &Vector<N>,
    ) -> Result<Vec3, MonitorError> {
        let omega1 = self.rate(model, q, qdot)?;
        if let Some(p) = self.previous {
            let h = t - p.t;
            // Cubic Hermite interpolation of the joint state at the interval's midpoint.
            let q_mid = (p.q + q) * 0.5 + (p.qdot - qdot) * (h / 8.0);
            let qdot_mid = (q - p.q) * (1.5 / h) - (p.qdot + qdot) * 0.25;
            let omega_mid = self.rate(model, &q_mid, &qdot_mid)?;
            self.orientation = attitude_step(&self.orientation, &[p.omega, omega_mid, omega1], h);
        }
        self.previous = Some(Previous {
            t,
            q: *q,
            qdot: *qdot,
            omega: omega1,
        });
        Ok(omega1)
    }
}
