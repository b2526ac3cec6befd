//! The exact model of a planar free-floating chain for any number of links (docs/SPEC.md §1).
//!
//! Derivation used here. With absolute angles `phi = A q` (`A` lower-triangular ones), every body
//! CoM relative to the fixed system CoM is a constant combination of unit vectors,
//! `c_i = sum_k G_ik u(phi_k)`, where `G_ik = r_ik - (1/M) sum_j m_j r_jk` and `r_ik` is the
//! lever (`L0`, `Lk` or `Lci`) with which `u(phi_k)` enters the position of body i. Hence
//!
//! ```text
//! T = 1/2 phidot^T P(phi) phidot,   P_kl = W_kl cos(phi_k - phi_l) + delta_kl I_k,
//! W_kl = sum_i m_i G_ik G_il,       D(q) = A^T P A.
//! ```
//!
//! The Christoffel matrix of `P` in the absolute angles is `S diag(phidot)` with
//! `S_kl = W_kl sin(phi_k - phi_l)` (antisymmetric; the diagonal Christoffel terms cancel), and a
//! linear change of coordinates carries it over: `H(q, qdot) = A^T S diag(A qdot) A`. Both are
//! analytic and exact; one `sin_cos` per body per evaluation.

use crate::dynamics::Dynamics;
use crate::math::sin_cos;
use crate::params::ChainParams;
use crate::{Matrix, Point2, Vector};

/// Exact dynamics and kinematics of a base plus `N - 1` links, free floating (docs/SPEC.md §1).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarChain<const N: usize> {
    params: ChainParams<N>,
    /// `G_ik`: coefficient (m) of `u(phi_k)` in the CoM position of body i.
    com_coefficients: Matrix<N>,
    /// `W_kl = sum_i m_i G_ik G_il` (kg·m²).
    coupling: Matrix<N>,
}

/// Positions in the inertial frame whose origin is the (fixed) system centre of mass (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainPositions<const N: usize> {
    /// Centre of mass of each body; index 0 is the base.
    pub body_com: [Point2; N],
    /// The chain's points from the base outwards: `chain[i]` is joint `i + 1` for `i < N - 1`,
    /// and `chain[N - 1]` is the end-effector (tip of the last link).
    pub chain: [Point2; N],
}

impl<const N: usize> PlanarChain<N> {
    /// Builds the model and precomputes its constant coefficients.
    pub fn new(params: ChainParams<N>) -> Self {
        let m = params.masses();
        let l = params.lengths();
        let lc = params.com_offsets();
        // r_ik: lever of u(phi_k) in body i's position relative to the base CoM.
        let mut lever = Matrix::<N>::zeros();
        for i in 1..N {
            lever[(i, 0)] = l[0];
            for k in 1..i {
                lever[(i, k)] = l[k];
            }
            lever[(i, i)] = lc[i];
        }
        let total = params.total_mass();
        let mut g = lever;
        for k in 0..N {
            let mean: f64 = (0..N).map(|j| m[j] * lever[(j, k)]).sum::<f64>() / total;
            for i in 0..N {
                g[(i, k)] -= mean;
            }
        }
        let mut w = Matrix::<N>::zeros();
        for k in 0..N {
            for l2 in 0..N {
                w[(k, l2)] = (0..N).map(|i| m[i] * g[(i, k)] * g[(i, l2)]).sum();
            }
        }
        Self {
            params,
            com_coefficients: g,
            coupling: w,
        }
    }

    /// The physical parameters this model was built from.
    pub fn params(&self) -> &ChainParams<N> {
        &self.params
    }

    /// The constant coupling matrix `W` of the derivation above (kg·m²).
    pub fn coupling(&self) -> &Matrix<N> {
        &self.coupling
    }

    /// Absolute angles `phi_k = q0 + … + qk` as `(sin, cos)` pairs.
    fn unit_vectors(q: &Vector<N>) -> [(f64, f64); N] {
        let mut out = [(0.0, 1.0); N];
        let mut phi = 0.0;
        for k in 0..N {
            phi += q[k];
            out[k] = sin_cos(phi);
        }
        out
    }

    /// Positions of every body CoM, joint and the end-effector for configuration `q` (rad).
    pub fn positions(&self, q: &Vector<N>) -> ChainPositions<N> {
        let u = Self::unit_vectors(q);
        let mut body_com = [Point2::zeros(); N];
        for (i, com) in body_com.iter_mut().enumerate() {
            for (k, &(s, c)) in u.iter().enumerate() {
                *com += self.com_coefficients[(i, k)] * Point2::new(c, s);
            }
        }
        let l = self.params.lengths();
        let mut chain = [Point2::zeros(); N];
        let mut point = body_com[0];
        for k in 0..N {
            let (s, c) = u[k];
            point += l[k] * Point2::new(c, s);
            chain[k] = point;
        }
        ChainPositions { body_com, chain }
    }

    /// Base CoM position in the inertial frame (m); it follows from `q` alone.
    pub fn base_position(&self, q: &Vector<N>) -> Point2 {
        self.positions(q).body_com[0]
    }

    /// End-effector position in the inertial frame (m).
    pub fn end_effector(&self, q: &Vector<N>) -> Point2 {
        self.positions(q).chain[N - 1]
    }

    /// Kinetic energy `T = 1/2 qdot^T D qdot` (J).
    pub fn kinetic_energy(&self, q: &Vector<N>, qdot: &Vector<N>) -> f64 {
        let mut d = Matrix::<N>::zeros();
        self.mass_from(&Self::unit_vectors(q), &mut d);
        0.5 * qdot.dot(&(d * qdot))
    }

    /// Angular momentum of the whole system about its centre of mass, `(D qdot)_0` (kg·m²/s).
    pub fn angular_momentum(&self, q: &Vector<N>, qdot: &Vector<N>) -> f64 {
        let mut d = Matrix::<N>::zeros();
        self.mass_from(&Self::unit_vectors(q), &mut d);
        (d * qdot)[0]
    }

    /// `out = A^T x A`: `out_ij = sum_{k>=i} sum_{l>=j} x_kl` by suffix sums in place, O(N²).
    fn congruence_with_ones(x: &mut Matrix<N>, out: &mut Matrix<N>) {
        for j in 0..N {
            for k in (0..N - 1).rev() {
                x[(k, j)] += x[(k + 1, j)];
            }
        }
        for i in 0..N {
            for l in (0..N - 1).rev() {
                x[(i, l)] += x[(i, l + 1)];
            }
        }
        out.copy_from(x);
    }

    /// `D = A^T P A` with `P_kl = W_kl cos(phi_k - phi_l) + delta_kl I_k`, from the unit vectors.
    fn mass_from(&self, u: &[(f64, f64); N], d: &mut Matrix<N>) {
        let inertias = self.params.inertias();
        let mut p = Matrix::<N>::zeros();
        for k in 0..N {
            for l in 0..N {
                let cos_kl = u[k].1 * u[l].1 + u[k].0 * u[l].0;
                p[(k, l)] = self.coupling[(k, l)] * cos_kl;
            }
            p[(k, k)] += inertias[k];
        }
        Self::congruence_with_ones(&mut p, d);
    }

    /// `H = A^T S diag(A qdot) A` with `S_kl = W_kl sin(phi_k - phi_l)`, from the unit vectors.
    fn coriolis_from(&self, u: &[(f64, f64); N], qdot: &Vector<N>, h: &mut Matrix<N>) {
        let mut x = Matrix::<N>::zeros();
        let mut phidot = 0.0;
        for l in 0..N {
            phidot += qdot[l];
            for k in 0..N {
                let sin_kl = u[k].0 * u[l].1 - u[k].1 * u[l].0;
                x[(k, l)] = self.coupling[(k, l)] * sin_kl * phidot;
            }
        }
        Self::congruence_with_ones(&mut x, h);
    }
}

impl<const N: usize> Dynamics<N> for PlanarChain<N> {
    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>) {
        self.mass_from(&Self::unit_vectors(q), d);
    }

    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        self.coriolis_from(&Self::unit_vectors(q), qdot, h);
    }

    /// Both matrices from one set of unit vectors (`N` `sin_cos` calls instead of `2N`).
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        let u = Self::unit_vectors(q);
        self.mass_from(&u, d);
        self.coriolis_from(&u, qdot, h);
    }
}
