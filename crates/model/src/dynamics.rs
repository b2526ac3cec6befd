//! The model interface shared by controllers and simulators, and forward dynamics.

use crate::error::ModelError;
use crate::{Matrix, Vector};

/// A rigid-body model `D(q) qddot + H(q, qdot) qdot = tau` on `N` coordinates.
///
/// Implementations write into caller-owned matrices and never allocate. `H` is the Christoffel
/// form, so `Ddot - 2H` is skew-symmetric.
pub trait Dynamics<const N: usize> {
    /// Writes the inertia matrix `D(q)` (kg·m²) for configuration `q` (rad).
    fn mass_matrix(&self, q: &Vector<N>, d: &mut Matrix<N>);

    /// Writes the Coriolis/centrifugal matrix `H(q, qdot)` (kg·m²/s).
    fn coriolis_matrix(&self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>);

    /// Writes both `D` and `H`; implementations may share work between them.
    fn mass_and_coriolis(
        &self,
        q: &Vector<N>,
        qdot: &Vector<N>,
        d: &mut Matrix<N>,
        h: &mut Matrix<N>,
    ) {
        self.mass_matrix(q, d);
        self.coriolis_matrix(q, qdot, h);
    }
}

impl<const N: usize, M: Dynamics<N> + ?Sized> Dynamics<N> for &M {
    fn mass_matrix(&self, q: &Vector<N>, d: &mut Matrix<N>) {
        (**self).mass_matrix(q, d)
    }
    fn coriolis_matrix(&self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        (**self).coriolis_matrix(q, qdot, h)
    }
    fn mass_and_coriolis(
        &self,
        q: &Vector<N>,
        qdot: &Vector<N>,
        d: &mut Matrix<N>,
        h: &mut Matrix<N>,
    ) {
        (**self).mass_and_coriolis(q, qdot, d, h)
    }
}

fn check_finite<const N: usize>(v: &Vector<N>) -> Result<(), ModelError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(ModelError::NonFiniteInput {
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

/// Forward dynamics: writes `qddot = D^-1 (tau - H qdot)` (rad/s²) by a Cholesky solve.
///
/// `tau` is the total generalized torque (N·m), control plus disturbance. Fails on non-finite
/// inputs or an inertia matrix that is not numerically positive definite; `qddot` is then left
/// unchanged.
pub fn forward_dynamics<const N: usize, M: Dynamics<N> + ?Sized>(
    model: &M,
    q: &Vector<N>,
    qdot: &Vector<N>,
    tau: &Vector<N>,
    qddot: &mut Vector<N>,
) -> Result<(), ModelError> {
    check_finite(q)?;
    check_finite(qdot)?;
    check_finite(tau)?;
    let mut d = Matrix::<N>::zeros();
    let mut h = Matrix::<N>::zeros();
    model.mass_and_coriolis(q, qdot, &mut d, &mut h);
    let mut rhs = tau - h * qdot;
    let chol = d.cholesky().ok_or(ModelError::NotPositiveDefinite)?;
    chol.solve_mut(&mut rhs);
    *qddot = rhs;
    Ok(())
}

/// Kinetic energy `1/2 qdot^T D(q) qdot` (J) of any model.
pub fn kinetic_energy<const N: usize, M: Dynamics<N> + ?Sized>(
    model: &M,
    q: &Vector<N>,
    qdot: &Vector<N>,
) -> f64 {
    let mut d = Matrix::<N>::zeros();
    model.mass_matrix(q, &mut d);
    0.5 * qdot.dot(&(d * qdot))
}

/// The paper's nominal model: `D0 = kappa D`, `H0 = kappa H` (SPEC §2; `kappa = 0.8` in Cases 3–4).
#[derive(Clone, Debug, PartialEq)]
pub struct ScaledModel<M> {
    /// The model being scaled.
    pub model: M,
    /// The scale factor `kappa` (dimensionless, positive; 1 is the exact model).
    pub kappa: f64,
}

impl<const N: usize, M: Dynamics<N>> Dynamics<N> for ScaledModel<M> {
    fn mass_matrix(&self, q: &Vector<N>, d: &mut Matrix<N>) {
        self.model.mass_matrix(q, d);
        *d *= self.kappa;
    }
    fn coriolis_matrix(&self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        self.model.coriolis_matrix(q, qdot, h);
        *h *= self.kappa;
    }
    fn mass_and_coriolis(
        &self,
        q: &Vector<N>,
        qdot: &Vector<N>,
        d: &mut Matrix<N>,
        h: &mut Matrix<N>,
    ) {
        self.model.mass_and_coriolis(q, qdot, d, h);
        *d *= self.kappa;
        *h *= self.kappa;
    }
}
