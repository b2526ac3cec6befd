//! The plant seen by the integrators: accelerations from state, held control torque and time.

use crate::disturbance::Disturbance;
use spacearm_model::{
    ChainParams, Dynamics, Matrix, ModelError, PlanarChain, TwoLinkClosedForm, Vector,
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
        // Same contract as `spacearm_model::forward_dynamics`, with a Cholesky solve written
        // for small fixed N (about twice as fast at N = 3 as the generic decomposition).
        for v in [q, qdot] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(ModelError::NonFiniteInput {
                    index,
                    value: v[index],
                });
            }
        }
        let mut tau_d = Vector::<N>::zeros();
        self.disturbance.torque(t, &mut tau_d);
        let mut d = Matrix::<N>::zeros();
        let mut h = Matrix::<N>::zeros();
        self.model.mass_and_coriolis(q, qdot, &mut d, &mut h);
        let mut rhs = tau + tau_d - h * qdot;
        solve_spd(&d, &mut rhs)?;
        *qddot = rhs;
        Ok(())
    }
}

/// Solves `D x = b` in place for a symmetric positive definite `D` (reads the lower triangle)
/// by Cholesky, `D = L L^T`. Fails, leaving `b` unspecified, if a pivot is not positive.
#[inline]
#[allow(clippy::needless_range_loop)] // index form mirrors the textbook algorithm, N is tiny
pub fn solve_spd<const N: usize>(d: &Matrix<N>, b: &mut Vector<N>) -> Result<(), ModelError> {
    let mut l = [[0.0f64; N]; N];
    let mut inv_diag = [0.0f64; N];
    for j in 0..N {
        let mut pivot = d[(j, j)];
        for k in 0..j {
            pivot -= l[j][k] * l[j][k];
        }
        if pivot.is_nan() || pivot <= 0.0 {
            return Err(ModelError::NotPositiveDefinite);
        }
        let inv = 1.0 / pivot.sqrt();
        inv_diag[j] = inv;
        for i in j + 1..N {
            let mut v = d[(i, j)];
            for k in 0..j {
                v -= l[i][k] * l[j][k];
            }
            l[i][j] = v * inv;
        }
    }
    for i in 0..N {
        let mut v = b[i];
        for k in 0..i {
            v -= l[i][k] * b[k];
        }
        b[i] = v * inv_diag[i];
    }
    for i in (0..N).rev() {
        let mut v = b[i];
        for k in i + 1..N {
            v -= l[k][i] * b[k];
        }
        b[i] = v * inv_diag[i];
    }
    Ok(())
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

    #[test]
    fn spd_solve_agrees_with_the_model_crates_forward_dynamics() {
        let chain = PlanarChain::new(
            ChainParams::<5>::new(
                [40.0, 4.0, 3.0, 2.0, 1.0],
                [16.67, 1.5, 1.5, 0.8, 0.3],
                [1.0, 1.0, 1.0, 0.8, 0.5],
                [0.0, 0.5, 0.5, 0.4, 0.25],
            )
            .unwrap(),
        );
        let plant = DisturbedPlant {
            model: &chain,
            disturbance: crate::disturbance::NoDisturbance,
        };
        let q = Vector::<5>::new(0.3, -1.2, 0.7, 2.0, -0.4);
        let qdot = Vector::<5>::new(0.5, -0.3, 1.1, 0.2, -2.0);
        let tau = Vector::<5>::new(3.0, -1.0, 0.5, 0.2, -0.1);
        let (mut a, mut b) = (Vector::<5>::zeros(), Vector::<5>::zeros());
        plant.acceleration(0.0, &q, &qdot, &tau, &mut a).unwrap();
        forward_dynamics(&chain, &q, &qdot, &tau, &mut b).unwrap();
        assert!((a - b).amax() < 1e-12 * (1.0 + b.amax()), "{a} vs {b}");
        let mut not_spd = Matrix::<2>::new(1.0, 2.0, 2.0, 1.0);
        let mut rhs = Vector::<2>::new(1.0, 1.0);
        assert_eq!(
            solve_spd(&not_spd, &mut rhs),
            Err(ModelError::NotPositiveDefinite)
        );
        not_spd[(0, 0)] = f64::NAN;
        assert!(solve_spd(&not_spd, &mut rhs).is_err());
    }
}
