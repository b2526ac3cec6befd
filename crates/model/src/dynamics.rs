//! The model interface shared by controllers and simulators, and forward dynamics.

use crate::error::ModelError;
use crate::{Matrix, Vector};

/// A rigid-body model `D(q) qddot + H(q, qdot) qdot = tau` on `N` coordinates.
///
/// Implementations write into caller-owned matrices and never allocate. `H` is the Christoffel
/// form, so `Ddot - 2H` is skew-symmetric.
///
/// The methods take `&mut self` so that a model value may keep a workspace that it builds once
/// and reuses for every evaluation (the spatial models do: [`crate::spatial`]); a model without
/// one (the planar models) simply does not mutate. Results never depend on earlier calls. Whoever
/// evaluates a model holds it mutably: the plant, each controller's nominal model and each
/// observer its own value (clone a model to evaluate it from several places at once).
pub trait Dynamics<const N: usize> {
    /// Writes the inertia matrix `D(q)` (kg·m²) for configuration `q` (rad).
    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>);

    /// Writes the Coriolis/centrifugal matrix `H(q, qdot)` (kg·m²/s).
    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>);

    /// Writes both `D` and `H`; implementations may share work between them.
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        self.mass_matrix(q, d);
        self.coriolis_matrix(q, qdot, h);
    }

    /// Writes `D(q)` and the bias `b = H(q, qdot) qdot` (N·m), what a control law needs when it
    /// uses `H` only in that product. The default forms the Christoffel `H` and multiplies; a model
    /// with a cheaper exact route (Newton–Euler for a spatial robot) overrides it and says so in
    /// [`direct_bias`](Self::direct_bias).
    fn mass_and_bias(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        let mut h = Matrix::<N>::zeros();
        self.mass_and_coriolis(q, qdot, d, &mut h);
        *b = h * qdot;
    }

    /// Whether [`mass_and_bias`](Self::mass_and_bias) has a route of its own rather than the
    /// default product `H qdot`. A wrapper that scales a model reads it to scale the bias itself
    /// only where that is the cheaper route, so the planar models' results keep their bits.
    fn direct_bias(&self) -> bool {
        false
    }

    /// Writes the accelerations `qddot = D⁻¹ (tau - H qdot)` (rad/s²) for the total
    /// generalized torque `tau` (N·m), without checking the inputs (see [`forward_dynamics`]).
    /// Fails on an inertia matrix that is not numerically positive definite, leaving `qddot`
    /// unchanged. The default forms `D` and `H` and solves by `LDLᵀ` ([`solve_spd`]); a model with
    /// a cheaper exact route (the articulated-body algorithm of a spatial robot) overrides it.
    fn acceleration(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let mut d = Matrix::<N>::zeros();
        let mut h = Matrix::<N>::zeros();
        self.mass_and_coriolis(q, qdot, &mut d, &mut h);
        let mut rhs = tau - h * qdot;
        solve_spd(&d, &mut rhs)?;
        *qddot = rhs;
        Ok(())
    }
}

impl<const N: usize, M: Dynamics<N> + ?Sized> Dynamics<N> for &mut M {
    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>) {
        (**self).mass_matrix(q, d)
    }
    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        (**self).coriolis_matrix(q, qdot, h)
    }
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        (**self).mass_and_coriolis(q, qdot, d, h)
    }
    fn mass_and_bias(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        (**self).mass_and_bias(q, qdot, d, b)
    }
    fn direct_bias(&self) -> bool {
        (**self).direct_bias()
    }
    fn acceleration(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        (**self).acceleration(q, qdot, tau, qddot)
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

/// Forward dynamics: writes `qddot = D^-1 (tau - H qdot)` (rad/s²) by an `LDLᵀ` solve
/// ([`solve_spd`]).
///
/// `tau` is the total generalized torque (N·m), control plus disturbance. Fails on non-finite
/// inputs or an inertia matrix that is not numerically positive definite; `qddot` is then left
/// unchanged.
pub fn forward_dynamics<const N: usize, M: Dynamics<N> + ?Sized>(
    model: &mut M, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
) -> Result<(), ModelError> {
    check_finite(q)?;
    check_finite(qdot)?;
    check_finite(tau)?;
    model.acceleration(q, qdot, tau, qddot)
}

/// Solves `a x = b` in place (`b` becomes `x`) for a symmetric positive definite `a`, by an
/// `LDLᵀ` factorisation on the stack: no square roots, no allocation, and only the lower
/// triangle of `a` is read.
///
/// Fails with [`ModelError::NotPositiveDefinite`] when a pivot is not positive (or is NaN),
/// leaving `b` unchanged. For the small matrices here it agrees with nalgebra's generic Cholesky
/// to round-off (tested) and is several times faster (criterion `spd_solve_*` in
/// `crates/model/benches`: about 17 ns against 100 ns for `N = 3`, 140 ns against 360 ns for `N = 6`).
pub fn solve_spd<const N: usize>(a: &Matrix<N>, b: &mut Vector<N>) -> Result<(), ModelError> {
    // a = L D Lᵀ with L unit lower triangular: `l[i][k]` (k < i) and `ld[i][k] = l[i][k] d[k]`.
    let mut l = [[0.0; N]; N];
    let mut ld = [[0.0; N]; N];
    let mut inv_d = [0.0; N];
    for j in 0..N {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[j][k] * ld[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(ModelError::NotPositiveDefinite);
        }
        inv_d[j] = 1.0 / d;
        for i in j + 1..N {
            let mut c = a[(i, j)];
            for k in 0..j {
                c -= l[i][k] * ld[j][k];
            }
            ld[i][j] = c;
            l[i][j] = c * inv_d[j];
        }
    }
    // L y = b, then D z = y, then Lᵀ x = z.
    let mut x = *b;
    for i in 0..N {
        for k in 0..i {
            x[i] -= l[i][k] * x[k];
        }
    }
    for i in 0..N {
        x[i] *= inv_d[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            x[i] -= l[k][i] * x[k];
        }
    }
    *b = x;
    Ok(())
}

/// Kinetic energy `1/2 qdot^T D(q) qdot` (J) of any model.
pub fn kinetic_energy<const N: usize, M: Dynamics<N> + ?Sized>(
    model: &mut M, q: &Vector<N>, qdot: &Vector<N>,
) -> f64 {
    let mut d = Matrix::<N>::zeros();
    model.mass_matrix(q, &mut d);
    0.5 * qdot.dot(&(d * qdot))
}

/// The paper's nominal model: `D0 = kappa D`, `H0 = kappa H` (docs/SPEC.md §2; `kappa = 0.8` in Cases 3–4).
#[derive(Clone, Debug, PartialEq)]
pub struct ScaledModel<M> {
    /// The model being scaled.
    pub model: M,
    /// The scale factor `kappa` (dimensionless, positive; 1 is the exact model).
    pub kappa: f64,
}

impl<const N: usize, M: Dynamics<N>> Dynamics<N> for ScaledModel<M> {
    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>) {
        self.model.mass_matrix(q, d);
        *d *= self.kappa;
    }
    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        self.model.coriolis_matrix(q, qdot, h);
        *h *= self.kappa;
    }
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        self.model.mass_and_coriolis(q, qdot, d, h);
        *d *= self.kappa;
        *h *= self.kappa;
    }
    /// `kappa D` and `kappa (H qdot)` where the model has a direct bias; otherwise the default
    /// product `(kappa H) qdot`, bit for bit what the planar models have always given.
    fn mass_and_bias(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        if self.model.direct_bias() {
            self.model.mass_and_bias(q, qdot, d, b);
            *d *= self.kappa;
            *b *= self.kappa;
        } else {
            let mut h = Matrix::<N>::zeros();
            self.mass_and_coriolis(q, qdot, d, &mut h);
            *b = h * qdot;
        }
    }
    fn direct_bias(&self) -> bool {
        self.model.direct_bias()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random-looking SPD matrix `B Bᵀ + shift I` from a fixed recurrence.
    fn spd<const N: usize>(seed: u64, shift: f64) -> Matrix<N> {
        let mut state = seed;
        let b = Matrix::<N>::from_fn(|_, _| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        });
        b * b.transpose() + shift * Matrix::<N>::identity()
    }

    fn agrees_with_nalgebra<const N: usize>() {
        for seed in 0..200 {
            let a = spd::<N>(seed, 0.05 + (seed % 7) as f64);
            let rhs = Vector::<N>::from_fn(|i, _| {
                (i as f64 + 1.0) * if seed % 2 == 0 { 1.0 } else { -0.7 }
            });
            let mut ours = rhs;
            solve_spd(&a, &mut ours).unwrap();
            let reference = a.cholesky().unwrap().solve(&rhs);
            // Both are backward stable, so they agree to about cond(a) eps; by construction
            // (entries of B within ±0.5, shift >= 0.05) cond(a) <= 20 N^2 + 1 < 1e3.
            let err = (ours - reference).norm() / reference.norm();
            assert!(err <= 1e3 * f64::EPSILON, "N = {N}, seed {seed}: {err:e}");
            // And the residual is round-off small.
            assert!((a * ours - rhs).norm() <= 1e-13 * a.norm() * ours.norm() + 1e-13 * rhs.norm());
        }
    }

    #[test]
    fn ldlt_solve_agrees_with_nalgebra_cholesky() {
        agrees_with_nalgebra::<1>();
        agrees_with_nalgebra::<3>();
        agrees_with_nalgebra::<6>();
    }

    #[test]
    fn ldlt_solve_rejects_indefinite_and_nan_leaving_b_unchanged() {
        let b0 = Vector::<3>::new(1.0, 2.0, 3.0);
        let indefinite = Matrix::<3>::new(2.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0);
        let singular = Matrix::<3>::new(1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let mut nan = Matrix::<3>::identity();
        nan[(2, 2)] = f64::NAN;
        for a in [indefinite, singular, nan] {
            let mut b = b0;
            assert_eq!(solve_spd(&a, &mut b), Err(ModelError::NotPositiveDefinite));
            assert_eq!(b, b0);
        }
        // Exact on a diagonal matrix.
        let mut b = b0;
        solve_spd(
            &Matrix::<3>::from_diagonal(&Vector::<3>::new(2.0, 4.0, 8.0)),
            &mut b,
        )
        .unwrap();
        assert_eq!(b, Vector::<3>::new(0.5, 0.5, 0.375));
    }
}
