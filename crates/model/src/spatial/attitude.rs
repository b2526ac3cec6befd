//! The attitude-controlled robot's model in the rotation-vector chart ([`AttitudeControlled`],
//! docs/SPEC.md §7.4): a body torque on the base and the joint torques, zero linear momentum, on
//! a workspace built once and reused by every evaluation.

use core::borrow::BorrowMut;
use core::fmt;

use super::algebra::{Mat3, Motion, Vec3};
use super::chart::{right_jacobian, right_jacobian_derivative};
use super::crba::crba;
use super::data::{SpatialData, joint_dof};
use super::derivative::mass_matrix_derivative;
use super::factorization::{back_substitute, factorize, forward_substitute};
use super::kinematics::kinematics;
use super::model::{SpatialError, SpatialModel};
use super::quaternion::Quat;
use super::reduction::{
    ReducedData, base_twist_of, christoffel, eliminated_velocity, elimination_map, reduced_bias,
    reduced_mass, reduced_mass_derivative,
};
use super::rnea::rnea;
use super::{MAX_DOF, MAX_JOINTS};
use crate::dynamics::Dynamics;
use crate::error::ModelError;
use crate::{Matrix, Vector};

/// Attitude-controlled forward dynamics at zero linear momentum: given the base angular velocity
/// `omega` (rad/s, base frame), the joint state, a base torque (N·m, base frame) and joint
/// efforts, writes `(ω̇, q̈)` into `out` (3 + n entries).
#[allow(clippy::too_many_arguments)]
pub fn attitude_forward_dynamics(
    model: &SpatialModel, data: &mut SpatialData, q: &[f64], omega: &Vec3, qdot: &[f64],
    base_torque: &Vec3, tau: &[f64], out: &mut [f64],
) -> Result<(), ModelError> {
    let n = model.joint_count();
    kinematics(model, data, q);
    crba(model, data);
    factorize(model, data)?;
    let dof = model.dof();
    let mut u = [0.0; MAX_DOF];
    u[3..6].copy_from_slice(omega.as_slice());
    u[6..dof].copy_from_slice(&qdot[..n]);
    eliminated_velocity(model, data, 3, &mut u);
    rnea(model, data, &base_twist_of(&u), qdot, &Motion::ZERO, None);
    let mut b = [0.0; MAX_DOF];
    for (i, bi) in b.iter_mut().enumerate().take(dof) {
        *bi = -data.bias[i];
    }
    for a in 0..3 {
        b[3 + a] += base_torque[a];
    }
    for k in 0..n {
        b[joint_dof(k)] += tau[k];
    }
    forward_substitute(&data.factor, &mut b, 0, dof);
    back_substitute(&data.factor, &mut b, dof);
    out[..3 + n].copy_from_slice(&b[3..dof]);
    Ok(())
}

/// The attitude-controlled robot's model in the rotation-vector chart (see [`super::chart`]):
/// coordinates `x = (θ, q)` (3 + n), `D = Tᵀ M T` with `T = diag(J_r(θ), 1)` and `M` the inertia
/// of `(ω_b, qdot)` at zero linear momentum, and the Christoffel-form `H`. `N` must be
/// `3 + n`. `θ` is the attitude error relative to [`reference`](Self::reference).
///
/// The workspace `W` is a [`ReducedData`], owned or borrowed, as for
/// [`FreeFloating`](super::FreeFloating).
#[derive(Clone)]
pub struct AttitudeControlled<'a, const N: usize, W = ReducedData> {
    model: &'a SpatialModel,
    reference: Quat,
    workspace: W,
}

impl<'a, const N: usize> AttitudeControlled<'a, N> {
    /// Wraps `model` with the chart centred on `reference` (world-from-base quaternion) and a
    /// workspace of its own; fails unless the model has `N - 3` joint coordinates.
    pub fn new(model: &'a SpatialModel, reference: Quat) -> Result<Self, SpatialError> {
        Self::with_workspace(model, reference, ReducedData::new())
    }
}

impl<const N: usize, W> fmt::Debug for AttitudeControlled<'_, N, W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("AttitudeControlled")
            .field("model", self.model)
            .field("reference", &self.reference)
            .finish_non_exhaustive()
    }
}

impl<'a, const N: usize, W: BorrowMut<ReducedData>> AttitudeControlled<'a, N, W> {
    /// Wraps `model` with the chart centred on `reference` and the workspace `workspace` (a
    /// [`ReducedData`], owned or `&mut`); fails unless the model has `N - 3` joint coordinates.
    pub fn with_workspace(
        model: &'a SpatialModel, reference: Quat, workspace: W,
    ) -> Result<Self, SpatialError> {
        if model.joint_count() + 3 != N || N > MAX_JOINTS + 3 {
            return Err(SpatialError::WrongSize {
                expected: model.joint_count() + 3,
                got: N,
            });
        }
        Ok(AttitudeControlled {
            model,
            reference,
            workspace,
        })
    }

    /// The chart's reference attitude (world-from-base quaternion).
    pub fn reference(&self) -> &Quat {
        &self.reference
    }

    /// `T = diag(J_r(θ), 1)` for chart coordinates `x`.
    pub fn rate_map(&self, x: &Vector<N>) -> Matrix<N> {
        let jr = right_jacobian(&Vec3::new(x[0], x[1], x[2]));
        let mut t = Matrix::<N>::identity();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&jr);
        t
    }

    /// `M(q)` of `(ω_b, qdot)` ((3 + n)², SI units), leaving the factored data in the workspace.
    fn inner_mass(&mut self, x: &Vector<N>) -> Result<Matrix<N>, ModelError> {
        let (model, ws) = (self.model, self.workspace.borrow_mut());
        let data = &mut ws.spatial;
        kinematics(model, data, &x.as_slice()[3..]);
        crba(model, data);
        factorize(model, data)?;
        reduced_mass(model, data, 3, &mut ws.reduced);
        Ok(Matrix::<N>::from_fn(|i, j| ws.reduced[i][j]))
    }

    /// The chart-coordinate bias `c_x = Tᵀ (M Ṫ ẋ + c_r)` from Newton–Euler (`c_r` the reduced
    /// bias of `(ω_b, qdot)` at zero linear momentum), so that `D ẍ + c_x = Tᵀ (n_b, tau)`.
    pub fn bias(&mut self, x: &Vector<N>, xdot: &Vector<N>) -> Vector<N> {
        match self.inner_mass(x) {
            Ok(m) => self.factored_bias(x, xdot, &m),
            Err(_) => Vector::<N>::from_element(f64::NAN),
        }
    }

    /// [`Self::bias`] on a workspace already factored at `x`, whose `M` is `m`.
    fn factored_bias(&mut self, x: &Vector<N>, xdot: &Vector<N>, m: &Matrix<N>) -> Vector<N> {
        let t = self.rate_map(x);
        let s = t * xdot;
        let model = self.model;
        let data = &mut self.workspace.borrow_mut().spatial;
        let mut u = [0.0; MAX_DOF];
        u[3..3 + N].copy_from_slice(s.as_slice());
        eliminated_velocity(model, data, 3, &mut u);
        rnea(
            model,
            data,
            &base_twist_of(&u),
            &s.as_slice()[3..],
            &Motion::ZERO,
            None,
        );
        let mut cr = [0.0; MAX_DOF];
        reduced_bias(model, data, 3, &mut cr);
        let cr = Vector::<N>::from_fn(|i, _| cr[i]);
        let mut tdot = Matrix::<N>::zeros();
        let theta = Vec3::new(x[0], x[1], x[2]);
        let mut jdot = Mat3::zeros();
        for j in 0..3 {
            jdot += right_jacobian_derivative(&theta, j) * xdot[j];
        }
        tdot.fixed_view_mut::<3, 3>(0, 0).copy_from(&jdot);
        t.transpose() * (m * (tdot * xdot) + cr)
    }
}

impl<const N: usize, W: BorrowMut<ReducedData>> Dynamics<N> for AttitudeControlled<'_, N, W> {
    /// `D ẍ + H ẋ = tau` solved through the body rates: `ω = J_r θ̇`, the base torque
    /// `n_b = J_r⁻ᵀ tau_θ`, `(ω̇, q̈)` from [`attitude_forward_dynamics`], then
    /// `θ̈ = J_r⁻¹ (ω̇ - J̇_r θ̇)`; no Christoffel form is built.
    fn acceleration(
        &mut self, x: &Vector<N>, xdot: &Vector<N>, tau: &Vector<N>, xddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let theta = Vec3::new(x[0], x[1], x[2]);
        let theta_dot = Vec3::new(xdot[0], xdot[1], xdot[2]);
        let jr = right_jacobian(&theta);
        let jr_inv = jr.try_inverse().ok_or(ModelError::NotPositiveDefinite)?;
        let omega = jr * theta_dot;
        let base_torque = jr_inv.transpose() * Vec3::new(tau[0], tau[1], tau[2]);
        let mut out = [0.0; MAX_DOF];
        attitude_forward_dynamics(
            self.model,
            &mut self.workspace.borrow_mut().spatial,
            &x.as_slice()[3..],
            &omega,
            &xdot.as_slice()[3..],
            &base_torque,
            &tau.as_slice()[3..],
            &mut out,
        )?;
        let mut jr_dot = Mat3::zeros();
        for j in 0..3 {
            jr_dot += right_jacobian_derivative(&theta, j) * theta_dot[j];
        }
        let omega_dot = Vec3::new(out[0], out[1], out[2]);
        let theta_ddot = jr_inv * (omega_dot - jr_dot * theta_dot);
        let mut result = Vector::<N>::zeros();
        for a in 0..3 {
            result[a] = theta_ddot[a];
        }
        result.as_mut_slice()[3..].copy_from_slice(&out[3..N]);
        *xddot = result;
        Ok(())
    }

    fn mass_matrix(&mut self, x: &Vector<N>, d: &mut Matrix<N>) {
        match self.inner_mass(x) {
            Ok(m) => {
                let t = self.rate_map(x);
                *d = t.transpose() * m * t;
            }
            Err(_) => d.fill(f64::NAN),
        }
    }

    fn coriolis_matrix(&mut self, x: &Vector<N>, xdot: &Vector<N>, h: &mut Matrix<N>) {
        let mut d = Matrix::<N>::zeros();
        self.mass_and_coriolis(x, xdot, &mut d, h);
    }

    /// `D` and the chart bias from one kinematics, CRBA and factorisation, the bias by
    /// Newton–Euler ([`Self::bias`]): no Christoffel matrix is formed.
    fn mass_and_bias(
        &mut self, x: &Vector<N>, xdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        match self.inner_mass(x) {
            Ok(m) => {
                let t = self.rate_map(x);
                *d = t.transpose() * m * t;
                *b = self.factored_bias(x, xdot, &m);
            }
            Err(_) => {
                d.fill(f64::NAN);
                b.fill(f64::NAN);
            }
        }
    }

    fn direct_bias(&self) -> bool {
        true
    }

    /// Both from one kinematics, CRBA and factorisation.
    fn mass_and_coriolis(
        &mut self, x: &Vector<N>, xdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        let model = self.model;
        let Ok(m) = self.inner_mass(x) else {
            d.fill(f64::NAN);
            h.fill(f64::NAN);
            return;
        };
        let t = self.rate_map(x);
        *d = t.transpose() * m * t;
        let theta = Vec3::new(x[0], x[1], x[2]);
        let ws = self.workspace.borrow_mut();
        elimination_map(model, &ws.spatial, 3, &mut ws.elimination);
        let ReducedData {
            spatial,
            elimination,
            elimination_derivative,
            derivative,
            reduced_derivative,
            term,
            ..
        } = ws;
        christoffel(
            xdot,
            |j, out| {
                let dd = if j < 3 {
                    // ∂D/∂θ_j = ∂Tᵀ M T + Tᵀ M ∂T.
                    let mut dt = Matrix::<N>::zeros();
                    dt.fixed_view_mut::<3, 3>(0, 0)
                        .copy_from(&right_jacobian_derivative(&theta, j));
                    let x = t.transpose() * m * dt;
                    x + x.transpose()
                } else {
                    mass_matrix_derivative(model, spatial, j - 3, derivative);
                    reduced_mass_derivative(
                        model,
                        3,
                        elimination,
                        derivative,
                        elimination_derivative,
                        reduced_derivative,
                    );
                    let dmn = Matrix::<N>::from_fn(|r, c| reduced_derivative[r][c]);
                    t.transpose() * dmn * t
                };
                for r in 0..N {
                    for c in 0..N {
                        out[r][c] = dd[(r, c)];
                    }
                }
            },
            term,
            h,
        );
    }
}

/// Joint-space rates to chart rates: `θ̇ = J_r(θ)⁻¹ ω` (rad/s), for a base angular velocity
/// `omega` in the base frame.
pub fn chart_rate(theta: &Vec3, omega: &Vec3) -> Vec3 {
    right_jacobian(theta)
        .try_inverse()
        .map(|j| j * omega)
        .unwrap_or_else(|| Vec3::from_element(f64::NAN))
}
