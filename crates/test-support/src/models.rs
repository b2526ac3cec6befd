//! Small model-level fixtures.

use spacearm_model::{Dynamics, Matrix, ModelError, Vector};

/// A unit double integrator per coordinate, `qddot = tau`: `D = I`, `H = 0`, so that a run's
/// answers are known in closed form (a constant torque moves along a parabola). Its
/// [`Dynamics::acceleration`] returns `tau` exactly.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UnitMasses;

impl<const N: usize> Dynamics<N> for UnitMasses {
    fn mass_matrix(&mut self, _q: &Vector<N>, d: &mut Matrix<N>) {
        *d = Matrix::<N>::identity();
    }

    fn coriolis_matrix(&mut self, _q: &Vector<N>, _qdot: &Vector<N>, h: &mut Matrix<N>) {
        h.fill(0.0);
    }

    fn acceleration(
        &mut self, _q: &Vector<N>, _qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        *qddot = *tau;
        Ok(())
    }
}
