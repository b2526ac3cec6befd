//! Reduced models: the free-floating joint-space model at zero momentum, and the
//! attitude-controlled model in the rotation-vector chart (docs/SPEC.md §7), with their Christoffel-form
//! Coriolis matrices, forward dynamics and the generalized Jacobian.
//!
//! **Reduction.** Partition the full equations `H u̇ + c = Q` (base-frame coordinates `u`) into
//! an eliminated block `e` (the 6 base coordinates when free floating; the 3 linear ones in the
//! attitude-controlled mode) and the kept block `k`. When the eliminated generalized forces vanish
//! and the eliminated momentum `H_ee u_e + H_ek u_k` is zero,
//!
//! ```text
//! u_e = -H_ee⁻¹ H_ek u_k,   M u̇_k + c_k - H_keH_ee⁻¹ c_e = Q_k,   M = H_kk - H_ke H_ee⁻¹ H_ek.
//! ```
//!
//! Both are coordinate-free in the base (a change of base coordinates is a congruence of the
//! `e` block), so `H*`, `c*` and `J*` do not depend on the base pose or on the frame `v0` is kept
//! in. With `H = L Lᵀ` (eliminated block first), `M = L_kk L_kkᵀ` and
//! `H_ke H_ee⁻¹ c_e = L_ke (L_ee⁻¹ c_e)`.
//!
//! **Nominal model with momentum.** The plant ([`super::forward_dynamics_full`]) keeps any initial
//! momentum exactly. The controllers' models here are those at zero momentum; with a non-zero
//! momentum the gyroscopic terms it adds (a drift of the base, and forces quadratic in it) are
//! not in `D` and `H` and act on the controller as a disturbance.

use nalgebra::SMatrix;

use super::algebra::{Force, Mat3, Motion, Vec3};
use super::chart::{right_jacobian, right_jacobian_derivative};
use super::data::{
    DofMatrix, SpatialData, aba, back_substitute, base_axis, crba, factorize, forward_substitute,
    joint_dof, kinematics, mass_matrix_derivative, rnea,
};
use super::floating::Quat;
use super::model::{SpatialError, SpatialModel};
use super::{MAX_DOF, MAX_JOINTS};
use crate::dynamics::Dynamics;
use crate::error::ModelError;
use crate::{Matrix, Vector};

/// The zero-momentum base twist `u_e = -H_ee⁻¹ H_ek u_k` for the first `e` base coordinates,
/// from the factor (after [`factorize`]); `u` holds `u_k` on entry (entries `>= e`) and gets
/// `u_e` written into its first `e` entries.
fn eliminated_velocity(model: &SpatialModel, data: &SpatialData, e: usize, u: &mut [f64]) {
    let n = model.dof();
    // r = H_ek u_k, then solve H_ee x = -r with H_ee = L_ee L_eeᵀ.
    let mut r = [0.0; MAX_DOF];
    for (a, ra) in r.iter_mut().enumerate().take(e) {
        *ra = -(e..n).map(|j| data.mass[a][j] * u[j]).sum::<f64>();
    }
    forward_substitute(&data.factor, &mut r, 0, e);
    back_substitute(&data.factor, &mut r, e);
    u[..e].copy_from_slice(&r[..e]);
}

/// `u` as a base twist (base coordinates).
fn base_twist_of(u: &[f64]) -> Motion {
    Motion::new(Vec3::new(u[3], u[4], u[5]), Vec3::new(u[0], u[1], u[2]))
}

/// The zero-momentum base twist of the free-floating robot, in base coordinates
/// (`(w0, Rᵀ v0)`), for joint rates `qdot` (after [`kinematics`], [`crba`], [`factorize`]).
pub fn zero_momentum_base_twist(model: &SpatialModel, data: &SpatialData, qdot: &[f64]) -> Motion {
    let mut u = [0.0; MAX_DOF];
    u[6..model.dof()].copy_from_slice(&qdot[..model.joint_count()]);
    eliminated_velocity(model, data, 6, &mut u);
    base_twist_of(&u)
}

/// Free-floating forward dynamics at zero momentum: `qddot = H*⁻¹ (tau - c*)` (rad/s² or m/s²)
/// for joint positions `q`, rates `qdot` and efforts `tau`, with no force or torque on the base.
/// All slices have the model's `n` entries (or more). This is the joint-space acceleration of the
/// whole floating system (the base moves so that the momentum stays zero).
pub fn free_floating_forward_dynamics(
    model: &SpatialModel, data: &mut SpatialData, q: &[f64], qdot: &[f64], tau: &[f64],
    qddot: &mut [f64],
) -> Result<(), ModelError> {
    kinematics(model, data, q);
    let twist = zero_momentum_twist_direct(model, data, qdot)?;
    aba(model, data, &twist, qdot, tau, &Force::ZERO, qddot)?;
    Ok(())
}

/// The zero-momentum base twist without the CRBA (after [`kinematics`] only): the momentum of
/// the motion relative to the base, `h = Σ_i I_i V_i^rel` with `V_i^rel = Σ_{k ≼ i} S_k q̇_k`, must
/// be cancelled by the base: `I^c_0 V_0 = -h`, `I^c_0 = Σ_i I_i` (all in base coordinates).
fn zero_momentum_twist_direct(
    model: &SpatialModel, data: &mut SpatialData, qdot: &[f64],
) -> Result<Motion, ModelError> {
    let nb = model.n_bodies;
    let mut total = data.inertia[0];
    let mut h = Force::ZERO;
    data.velocity[0] = Motion::ZERO;
    for i in 1..nb {
        let body = &model.bodies[i];
        let v = data.velocity[body.parent] + data.axis[i] * qdot[body.coordinate];
        data.velocity[i] = v;
        h += data.inertia[i].mul_motion(&v);
        total += data.inertia[i];
    }
    total.solve(&(-h)).ok_or(ModelError::NotPositiveDefinite)
}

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

/// The reduced inertia `M = L_kk L_kkᵀ` of the kept block `e..6+n` into `out` (leading block).
#[allow(clippy::needless_range_loop)] // matrix index notation reads as the formula
fn reduced_mass(model: &SpatialModel, data: &SpatialData, e: usize, out: &mut DofMatrix) {
    let dof = model.dof();
    let m = dof - e;
    for i in 0..m {
        for j in 0..=i {
            let s: f64 = (e..=e + j)
                .map(|k| data.factor[e + i][k] * data.factor[e + j][k])
                .sum();
            out[i][j] = s;
            out[j][i] = s;
        }
    }
}

/// The reduced bias `c_k - L_ke L_ee⁻¹ c_e` into `out` (after [`rnea`] at the consistent twist).
fn reduced_bias(model: &SpatialModel, data: &SpatialData, e: usize, out: &mut [f64]) {
    let dof = model.dof();
    let mut y = [0.0; MAX_DOF];
    y[..e].copy_from_slice(&data.bias[..e]);
    forward_substitute(&data.factor, &mut y, 0, e);
    for i in e..dof {
        let s: f64 = (0..e).map(|k| data.factor[i][k] * y[k]).sum();
        out[i - e] = data.bias[i] - s;
    }
}

/// `A = H_ee⁻¹ H_ek` (e × (dof - e)) into `a` (after [`factorize`]).
fn elimination_map(
    model: &SpatialModel, data: &SpatialData, e: usize, a: &mut [[f64; MAX_DOF]; 6],
) {
    let dof = model.dof();
    for j in e..dof {
        let mut col = [0.0; MAX_DOF];
        for (r, c) in col.iter_mut().enumerate().take(e) {
            *c = data.mass[r][j];
        }
        forward_substitute(&data.factor, &mut col, 0, e);
        back_substitute(&data.factor, &mut col, e);
        for r in 0..e {
            a[r][j - e] = col[r];
        }
    }
}

/// `∂M/∂q_i` of the reduced inertia, `∂H_kk - ∂H_keA - Aᵀ∂H_ek + Aᵀ∂H_ee A`, into `out`, given
/// `∂H` of the full matrix in `dh` and `A` from [`elimination_map`].
fn reduced_mass_derivative(
    model: &SpatialModel, e: usize, a: &[[f64; MAX_DOF]; 6], dh: &DofMatrix, out: &mut DofMatrix,
) {
    let m = model.dof() - e;
    // t = ∂H_ee A (e × m).
    let mut t = [[0.0; MAX_DOF]; 6];
    for r in 0..e {
        for j in 0..m {
            t[r][j] = (0..e).map(|s| dh[r][s] * a[s][j]).sum();
        }
    }
    for i in 0..m {
        for j in 0..=i {
            let mut v = dh[e + i][e + j];
            for r in 0..e {
                v -= dh[r][e + i] * a[r][j] + a[r][i] * dh[r][e + j];
                v += a[r][i] * t[r][j];
            }
            out[i][j] = v;
            out[j][i] = v;
        }
    }
}

/// `H = ½ (Ḋ + G - Gᵀ)` with `Ḋ = Σ_j ẋ_j ∂_jD` and `G_kj = (∂_jD ẋ)_k`: the Christoffel form
/// `H_kj = Σ_i ½ (∂_iD_kj + ∂_jD_ki - ∂_kD_ij) ẋ_i`. `derivative(j, out)` writes `∂_jD`.
fn christoffel<const N: usize>(
    xdot: &Vector<N>, mut derivative: impl FnMut(usize, &mut DofMatrix), h: &mut Matrix<N>,
) {
    let mut ddot = Matrix::<N>::zeros();
    let mut g = Matrix::<N>::zeros();
    let mut dd = [[0.0; MAX_DOF]; MAX_DOF];
    for j in 0..N {
        derivative(j, &mut dd);
        for r in 0..N {
            let mut s = 0.0;
            for c in 0..N {
                ddot[(r, c)] += xdot[j] * dd[r][c];
                s += dd[r][c] * xdot[c];
            }
            g[(r, j)] = s;
        }
    }
    *h = (ddot + g - g.transpose()) * 0.5;
}

/// The free-floating robot's joint-space model at zero momentum, as a [`Dynamics`] for the
/// controllers: `D = H*(q)` (n × n, SI units) and the Christoffel-form `H(q, qdot)`, with
/// `H qdot = c*` (tested against Newton–Euler). `N` must equal the model's joint count.
///
/// Each call runs on a fresh [`SpatialData`] on the stack (about 31 KB).
#[derive(Clone, Copy, Debug)]
pub struct FreeFloating<'a, const N: usize> {
    model: &'a SpatialModel,
}

impl<'a, const N: usize> FreeFloating<'a, N> {
    /// Wraps `model`; fails when it does not have `N` joint coordinates.
    pub fn new(model: &'a SpatialModel) -> Result<Self, SpatialError> {
        if model.joint_count() != N || N > MAX_JOINTS {
            return Err(SpatialError::WrongSize {
                expected: model.joint_count(),
                got: N,
            });
        }
        Ok(FreeFloating { model })
    }

    /// The underlying model.
    pub fn model(&self) -> &'a SpatialModel {
        self.model
    }

    /// `c*(q, qdot)` from Newton–Euler at the zero-momentum base twist (N·m or N).
    pub fn bias(&self, q: &Vector<N>, qdot: &Vector<N>) -> Vector<N> {
        let mut data = SpatialData::new();
        let m = self.model;
        kinematics(m, &mut data, q.as_slice());
        crba(m, &mut data);
        let _ = factorize(m, &mut data);
        let twist = zero_momentum_base_twist(m, &data, qdot.as_slice());
        rnea(m, &mut data, &twist, qdot.as_slice(), &Motion::ZERO, None);
        let mut out = [0.0; MAX_DOF];
        reduced_bias(m, &data, 6, &mut out);
        Vector::<N>::from_fn(|i, _| out[i])
    }

    /// The zero-momentum base twist for `(q, qdot)`, base coordinates (`(w0, Rᵀ v0)`).
    pub fn base_twist(&self, q: &Vector<N>, qdot: &Vector<N>) -> Motion {
        let mut data = SpatialData::new();
        kinematics(self.model, &mut data, q.as_slice());
        crba(self.model, &mut data);
        let _ = factorize(self.model, &mut data);
        zero_momentum_base_twist(self.model, &data, qdot.as_slice())
    }

    /// The generalized Jacobian `J* = J_m - J_b H_b⁻¹ H_bm` (6 × n) of frame `frame` of the model:
    /// rows 0..3 the linear velocity of the frame origin, rows 3..6 its angular velocity, both in
    /// the world frame for base rotation `rotation` (base to world). At zero momentum the frame's
    /// twist is `J* qdot`.
    pub fn generalized_jacobian(
        &self, q: &Vector<N>, rotation: &Mat3, frame: usize,
    ) -> Result<SMatrix<f64, 6, N>, ModelError> {
        let mut data = SpatialData::new();
        let mut j = SMatrix::<f64, 6, N>::zeros();
        generalized_jacobian(
            self.model,
            &mut data,
            q.as_slice(),
            rotation,
            frame,
            |r, c, v| j[(r, c)] = v,
        )?;
        Ok(j)
    }
}

impl<const N: usize> Dynamics<N> for FreeFloating<'_, N> {
    /// `H* qddot = tau - c*` by the articulated-body algorithm (see
    /// [`free_floating_forward_dynamics`]), not through `D` and the Christoffel `H`.
    fn acceleration(
        &self, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let mut data = SpatialData::new();
        let mut out = Vector::<N>::zeros();
        free_floating_forward_dynamics(
            self.model,
            &mut data,
            q.as_slice(),
            qdot.as_slice(),
            tau.as_slice(),
            out.as_mut_slice(),
        )?;
        *qddot = out;
        Ok(())
    }

    fn mass_matrix(&self, q: &Vector<N>, d: &mut Matrix<N>) {
        let mut data = SpatialData::new();
        kinematics(self.model, &mut data, q.as_slice());
        crba(self.model, &mut data);
        if factorize(self.model, &mut data).is_err() {
            d.fill(f64::NAN);
            return;
        }
        let mut out = [[0.0; MAX_DOF]; MAX_DOF];
        reduced_mass(self.model, &data, 6, &mut out);
        *d = Matrix::<N>::from_fn(|i, j| out[i][j]);
    }

    fn coriolis_matrix(&self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        let mut d = Matrix::<N>::zeros();
        self.mass_and_coriolis(q, qdot, &mut d, h);
    }

    /// Both from one kinematics, CRBA and factorisation.
    fn mass_and_coriolis(
        &self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        let m = self.model;
        let mut data = SpatialData::new();
        kinematics(m, &mut data, q.as_slice());
        crba(m, &mut data);
        if factorize(m, &mut data).is_err() {
            d.fill(f64::NAN);
            h.fill(f64::NAN);
            return;
        }
        let mut out = [[0.0; MAX_DOF]; MAX_DOF];
        reduced_mass(m, &data, 6, &mut out);
        *d = Matrix::<N>::from_fn(|i, j| out[i][j]);
        let mut a = [[0.0; MAX_DOF]; 6];
        elimination_map(m, &data, 6, &mut a);
        let mut dh = [[0.0; MAX_DOF]; MAX_DOF];
        christoffel(
            qdot,
            |j, out| {
                mass_matrix_derivative(m, &data, j, &mut dh);
                reduced_mass_derivative(m, 6, &a, &dh, out);
            },
            h,
        );
    }
}

/// Writes the generalized Jacobian of `frame` entry by entry through `set(row, col, value)`.
#[allow(clippy::needless_range_loop)] // matrix index notation reads as the formula
fn generalized_jacobian(
    model: &SpatialModel, data: &mut SpatialData, q: &[f64], rotation: &Mat3, frame: usize,
    mut set: impl FnMut(usize, usize, f64),
) -> Result<(), ModelError> {
    kinematics(model, data, q);
    crba(model, data);
    factorize(model, data)?;
    let f = model.frames()[frame];
    let p = data.pose[f.body].act_point(&f.placement.translation);
    let n = model.joint_count();
    let mut a = [[0.0; MAX_DOF]; 6];
    elimination_map(model, data, 6, &mut a);
    // The frame's twist (world-aligned base coordinates: angular, and the velocity of point p)
    // per unit rate of velocity coordinate d.
    let point_twist = |m: &Motion| (m.linear + m.angular.cross(&p), m.angular);
    for k in 0..n {
        let b = model.body_of[k];
        let (mut lin, mut ang) = if model.is_ancestor(b, f.body) {
            point_twist(&data.axis[b])
        } else {
            (Vec3::zeros(), Vec3::zeros())
        };
        for d in 0..6 {
            let (l, w) = point_twist(&base_axis(d));
            lin -= l * a[d][k];
            ang -= w * a[d][k];
        }
        let lin = rotation * lin;
        let ang = rotation * ang;
        for r in 0..3 {
            set(r, k, lin[r]);
            set(3 + r, k, ang[r]);
        }
    }
    Ok(())
}

/// The attitude-controlled robot's model in the rotation-vector chart (see [`super::chart`]):
/// coordinates `x = (θ, q)` (3 + n), `D = Tᵀ M T` with `T = diag(J_r(θ), 1)` and `M` the inertia
/// of `(ω_b, qdot)` at zero linear momentum, and the Christoffel-form `H`. `N` must be
/// `3 + n`. `θ` is the attitude error relative to [`reference`](Self::reference).
#[derive(Clone, Copy, Debug)]
pub struct AttitudeControlled<'a, const N: usize> {
    model: &'a SpatialModel,
    reference: Quat,
}

impl<'a, const N: usize> AttitudeControlled<'a, N> {
    /// Wraps `model` with the chart centred on `reference` (world-from-base quaternion); fails
    /// unless the model has `N - 3` joint coordinates.
    pub fn new(model: &'a SpatialModel, reference: Quat) -> Result<Self, SpatialError> {
        if model.joint_count() + 3 != N || N > MAX_JOINTS + 3 {
            return Err(SpatialError::WrongSize {
                expected: model.joint_count() + 3,
                got: N,
            });
        }
        Ok(AttitudeControlled { model, reference })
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

    /// `M(q)` of `(ω_b, qdot)` ((3 + n)², SI units) and the factored data.
    fn inner_mass(&self, x: &Vector<N>, data: &mut SpatialData) -> Result<Matrix<N>, ModelError> {
        kinematics(self.model, data, &x.as_slice()[3..]);
        crba(self.model, data);
        factorize(self.model, data)?;
        let mut out = [[0.0; MAX_DOF]; MAX_DOF];
        reduced_mass(self.model, data, 3, &mut out);
        Ok(Matrix::<N>::from_fn(|i, j| out[i][j]))
    }

    /// The chart-coordinate bias `c_x = Tᵀ (M Ṫ ẋ + c_r)` from Newton–Euler (`c_r` the reduced
    /// bias of `(ω_b, qdot)` at zero linear momentum), so that `D ẍ + c_x = Tᵀ (n_b, tau)`.
    pub fn bias(&self, x: &Vector<N>, xdot: &Vector<N>) -> Vector<N> {
        let mut data = SpatialData::new();
        let Ok(m) = self.inner_mass(x, &mut data) else {
            return Vector::<N>::from_element(f64::NAN);
        };
        let t = self.rate_map(x);
        let s = t * xdot;
        let model = self.model;
        let mut u = [0.0; MAX_DOF];
        u[3..3 + N].copy_from_slice(s.as_slice());
        eliminated_velocity(model, &data, 3, &mut u);
        rnea(
            model,
            &mut data,
            &base_twist_of(&u),
            &s.as_slice()[3..],
            &Motion::ZERO,
            None,
        );
        let mut cr = [0.0; MAX_DOF];
        reduced_bias(model, &data, 3, &mut cr);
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

impl<const N: usize> Dynamics<N> for AttitudeControlled<'_, N> {
    /// `D ẍ + H ẋ = tau` solved through the body rates: `ω = J_r θ̇`, the base torque
    /// `n_b = J_r⁻ᵀ tau_θ`, `(ω̇, q̈)` from [`attitude_forward_dynamics`], then
    /// `θ̈ = J_r⁻¹ (ω̇ - J̇_r θ̇)`; no Christoffel form is built.
    fn acceleration(
        &self, x: &Vector<N>, xdot: &Vector<N>, tau: &Vector<N>, xddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let theta = Vec3::new(x[0], x[1], x[2]);
        let theta_dot = Vec3::new(xdot[0], xdot[1], xdot[2]);
        let jr = right_jacobian(&theta);
        let jr_inv = jr.try_inverse().ok_or(ModelError::NotPositiveDefinite)?;
        let omega = jr * theta_dot;
        let base_torque = jr_inv.transpose() * Vec3::new(tau[0], tau[1], tau[2]);
        let mut data = SpatialData::new();
        let mut out = [0.0; MAX_DOF];
        attitude_forward_dynamics(
            self.model,
            &mut data,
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

    fn mass_matrix(&self, x: &Vector<N>, d: &mut Matrix<N>) {
        let mut data = SpatialData::new();
        match self.inner_mass(x, &mut data) {
            Ok(m) => {
                let t = self.rate_map(x);
                *d = t.transpose() * m * t;
            }
            Err(_) => d.fill(f64::NAN),
        }
    }

    fn coriolis_matrix(&self, x: &Vector<N>, xdot: &Vector<N>, h: &mut Matrix<N>) {
        let mut d = Matrix::<N>::zeros();
        self.mass_and_coriolis(x, xdot, &mut d, h);
    }

    /// Both from one kinematics, CRBA and factorisation.
    fn mass_and_coriolis(
        &self, x: &Vector<N>, xdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        let model = self.model;
        let mut data = SpatialData::new();
        let Ok(m) = self.inner_mass(x, &mut data) else {
            d.fill(f64::NAN);
            h.fill(f64::NAN);
            return;
        };
        let t = self.rate_map(x);
        *d = t.transpose() * m * t;
        let theta = Vec3::new(x[0], x[1], x[2]);
        let mut a = [[0.0; MAX_DOF]; 6];
        elimination_map(model, &data, 3, &mut a);
        let mut dh = [[0.0; MAX_DOF]; MAX_DOF];
        let mut dm = [[0.0; MAX_DOF]; MAX_DOF];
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
                    mass_matrix_derivative(model, &data, j - 3, &mut dh);
                    reduced_mass_derivative(model, 3, &a, &dh, &mut dm);
                    let dmn = Matrix::<N>::from_fn(|r, c| dm[r][c]);
                    t.transpose() * dmn * t
                };
                for r in 0..N {
                    for c in 0..N {
                        out[r][c] = dd[(r, c)];
                    }
                }
            },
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
