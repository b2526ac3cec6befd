//! The free-floating robot's joint-space model at zero momentum ([`FreeFloating`], docs/SPEC.md
//! §7.3): its inertia `H*`, Christoffel-form Coriolis matrix, bias, forward dynamics and the
//! generalized Jacobian, on a workspace built once and reused by every evaluation.

use core::borrow::BorrowMut;
use core::fmt;

use nalgebra::SMatrix;

use super::aba::aba;
use super::algebra::{Force, Mat3, Motion, Vec3};
use super::crba::{composite_inertias, crba};
use super::data::SpatialData;
use super::derivative::mass_matrix_derivative;
use super::factorization::factorize;
use super::kinematics::kinematics;
use super::model::{SpatialError, SpatialModel};
use super::momentum::{zero_momentum_base_twist, zero_momentum_twist_direct};
use super::reduction::{
    ReducedData, christoffel, elimination_map, reduced_bias, reduced_mass, reduced_mass_derivative,
};
use super::rnea::rnea;
use super::{MAX_DOF, MAX_JOINTS};
use crate::dynamics::Dynamics;
use crate::error::ModelError;
use crate::{Matrix, Vector};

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

/// The free-floating robot's joint-space model at zero momentum, as a [`Dynamics`] for the
/// controllers: `D = H*(q)` (n × n, SI units) and the Christoffel-form `H(q, qdot)`, with
/// `H qdot = c*` (tested against Newton–Euler). `N` must equal the model's joint count.
///
/// The model is the constant [`SpatialModel`] and the workspace `W` a [`ReducedData`]: owned by
/// default ([`new`](Self::new) builds it, once), or borrowed from a caller that keeps one
/// ([`with_workspace`](Self::with_workspace) with a `&mut ReducedData`), so that no evaluation
/// builds or zeroes a workspace.
#[derive(Clone)]
pub struct FreeFloating<'a, const N: usize, W = ReducedData> {
    model: &'a SpatialModel,
    workspace: W,
}

impl<'a, const N: usize> FreeFloating<'a, N> {
    /// Wraps `model` with a workspace of its own; fails when the model does not have `N` joint
    /// coordinates.
    pub fn new(model: &'a SpatialModel) -> Result<Self, SpatialError> {
        Self::with_workspace(model, ReducedData::new())
    }
}

impl<const N: usize, W> fmt::Debug for FreeFloating<'_, N, W> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FreeFloating")
            .field("model", self.model)
            .finish_non_exhaustive()
    }
}

impl<'a, const N: usize, W: BorrowMut<ReducedData>> FreeFloating<'a, N, W> {
    /// Wraps `model` with the workspace `workspace` (a [`ReducedData`], owned or `&mut`); fails
    /// when the model does not have `N` joint coordinates.
    pub fn with_workspace(model: &'a SpatialModel, workspace: W) -> Result<Self, SpatialError> {
        if model.joint_count() != N || N > MAX_JOINTS {
            return Err(SpatialError::WrongSize {
                expected: model.joint_count(),
                got: N,
            });
        }
        Ok(FreeFloating { model, workspace })
    }

    /// The underlying model.
    pub fn model(&self) -> &'a SpatialModel {
        self.model
    }

    /// Kinematics, CRBA and factorisation at `q` into the workspace.
    fn factored(&mut self, q: &Vector<N>) -> Result<&mut ReducedData, ModelError> {
        let (m, ws) = (self.model, self.workspace.borrow_mut());
        kinematics(m, &mut ws.spatial, q.as_slice());
        crba(m, &mut ws.spatial);
        factorize(m, &mut ws.spatial)?;
        Ok(ws)
    }

    /// `c*(q, qdot)` from Newton–Euler at the zero-momentum base twist (N·m or N); NaN when the
    /// system inertia is not positive definite.
    pub fn bias(&mut self, q: &Vector<N>, qdot: &Vector<N>) -> Vector<N> {
        let m = self.model;
        match self.factored(q) {
            Ok(ws) => factored_bias(m, &mut ws.spatial, qdot),
            Err(_) => Vector::<N>::from_element(f64::NAN),
        }
    }

    /// The zero-momentum base twist for `(q, qdot)`, base coordinates (`(w0, Rᵀ v0)`); NaN when
    /// the system inertia is not positive definite.
    pub fn base_twist(&mut self, q: &Vector<N>, qdot: &Vector<N>) -> Motion {
        let m = self.model;
        match self.factored(q) {
            Ok(ws) => zero_momentum_base_twist(m, &ws.spatial, qdot.as_slice()),
            Err(_) => Motion::new(Vec3::from_element(f64::NAN), Vec3::from_element(f64::NAN)),
        }
    }

    /// The generalized Jacobian `J* = J_m - J_b H_b⁻¹ H_bm` (6 × n) of frame `frame` of the model:
    /// rows 0..3 the linear velocity of the frame origin, rows 3..6 its angular velocity, both in
    /// the world frame for base rotation `rotation` (base to world). At zero momentum the frame's
    /// twist is `J* qdot`.
    pub fn generalized_jacobian(
        &mut self, q: &Vector<N>, rotation: &Mat3, frame: usize,
    ) -> Result<SMatrix<f64, 6, N>, ModelError> {
        Ok(self.task_jacobians(q, rotation, frame)?.0)
    }

    /// [`Self::generalized_jacobian`] of `frame` and, from the same solves, the base's reaction
    /// Jacobian `J_w = -[H_b⁻¹ H_bm]_w` (3 × n, world axes): at zero momentum the base's angular
    /// velocity is `J_w qdot`, so joint rates in its null space turn the base not at all (the
    /// reaction null space, docs/SPEC.md §7.9).
    ///
    /// `H_b` is the system's composite inertia `I^c_0` and column `k` of `H_bm` is
    /// `F_k = I^c_k S_k` (the CRBA's base rows), so the base twist per unit rate of joint `k` is
    /// `-I^c_0⁻¹ F_k`, one solve with a factor computed once, and the frame's column is the
    /// twist of its origin under that base motion plus `S_k` where joint `k` carries the frame.
    /// Leaves the kinematics and the composite inertias at `q` in the workspace
    /// ([`ReducedData::spatial`]), as
    /// [`frame_bias_acceleration`](super::frame_bias_acceleration) needs them.
    #[allow(clippy::needless_range_loop)] // matrix index notation reads as the formula
    pub fn task_jacobians(
        &mut self, q: &Vector<N>, rotation: &Mat3, frame: usize,
    ) -> Result<(SMatrix<f64, 6, N>, SMatrix<f64, 3, N>), ModelError> {
        let model = self.model;
        let ws = self.workspace.borrow_mut();
        kinematics(model, &mut ws.spatial, q.as_slice());
        composite_inertias(model, &mut ws.spatial);
        let data = &ws.spatial;
        let system = data.composite[0]
            .factor()
            .ok_or(ModelError::NotPositiveDefinite)?;
        let f = model.frames()[frame];
        let p = data.pose[f.body].act_point(&f.placement.translation);
        let mut j = SMatrix::<f64, 6, N>::zeros();
        let mut base = SMatrix::<f64, 3, N>::zeros();
        for k in 0..N {
            let b = model.body_of[k];
            let s = data.axis[b];
            let reaction = -system.solve(&data.composite[b].mul_motion(&s));
            let m = if model.is_ancestor(b, f.body) {
                reaction + s
            } else {
                reaction
            };
            // The frame's twist (world axes: the velocity of point p, then the angular one).
            let lin = rotation * (m.linear + m.angular.cross(&p));
            let ang = rotation * m.angular;
            let turn = rotation * reaction.angular;
            for r in 0..3 {
                j[(r, k)] = lin[r];
                j[(3 + r, k)] = ang[r];
                base[(r, k)] = turn[r];
            }
        }
        Ok((j, base))
    }
}

/// `c*` at `qdot` on a workspace already factored at `q` ([`FreeFloating::bias`]).
fn factored_bias<const N: usize>(
    model: &SpatialModel, data: &mut SpatialData, qdot: &Vector<N>,
) -> Vector<N> {
    let twist = zero_momentum_base_twist(model, data, qdot.as_slice());
    rnea(model, data, &twist, qdot.as_slice(), &Motion::ZERO, None);
    let mut out = [0.0; MAX_DOF];
    reduced_bias(model, data, 6, &mut out);
    Vector::<N>::from_fn(|i, _| out[i])
}

impl<const N: usize, W: BorrowMut<ReducedData>> Dynamics<N> for FreeFloating<'_, N, W> {
    /// `H* qddot = tau - c*` by the articulated-body algorithm (see
    /// [`free_floating_forward_dynamics`]), not through `D` and the Christoffel `H`.
    fn acceleration(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, tau: &Vector<N>, qddot: &mut Vector<N>,
    ) -> Result<(), ModelError> {
        let mut out = Vector::<N>::zeros();
        free_floating_forward_dynamics(
            self.model,
            &mut self.workspace.borrow_mut().spatial,
            q.as_slice(),
            qdot.as_slice(),
            tau.as_slice(),
            out.as_mut_slice(),
        )?;
        *qddot = out;
        Ok(())
    }

    fn mass_matrix(&mut self, q: &Vector<N>, d: &mut Matrix<N>) {
        let m = self.model;
        let Ok(ws) = self.factored(q) else {
            d.fill(f64::NAN);
            return;
        };
        reduced_mass(m, &ws.spatial, 6, &mut ws.reduced);
        *d = Matrix::<N>::from_fn(|i, j| ws.reduced[i][j]);
    }

    fn coriolis_matrix(&mut self, q: &Vector<N>, qdot: &Vector<N>, h: &mut Matrix<N>) {
        let mut d = Matrix::<N>::zeros();
        self.mass_and_coriolis(q, qdot, &mut d, h);
    }

    /// `H*` and `c*` from one kinematics, CRBA and factorisation, `c*` by Newton–Euler: no
    /// Christoffel matrix is formed.
    fn mass_and_bias(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, b: &mut Vector<N>,
    ) {
        let m = self.model;
        let Ok(ws) = self.factored(q) else {
            d.fill(f64::NAN);
            b.fill(f64::NAN);
            return;
        };
        reduced_mass(m, &ws.spatial, 6, &mut ws.reduced);
        *d = Matrix::<N>::from_fn(|i, j| ws.reduced[i][j]);
        *b = factored_bias(m, &mut ws.spatial, qdot);
    }

    fn direct_bias(&self) -> bool {
        true
    }

    /// Both from one kinematics, CRBA and factorisation.
    fn mass_and_coriolis(
        &mut self, q: &Vector<N>, qdot: &Vector<N>, d: &mut Matrix<N>, h: &mut Matrix<N>,
    ) {
        let m = self.model;
        let Ok(ws) = self.factored(q) else {
            d.fill(f64::NAN);
            h.fill(f64::NAN);
            return;
        };
        reduced_mass(m, &ws.spatial, 6, &mut ws.reduced);
        *d = Matrix::<N>::from_fn(|i, j| ws.reduced[i][j]);
        elimination_map(m, &ws.spatial, 6, &mut ws.elimination);
        let ReducedData {
            spatial,
            elimination,
            elimination_derivative,
            derivative,
            term,
            ..
        } = ws;
        christoffel(
            qdot,
            |j, out| {
                mass_matrix_derivative(m, spatial, j, derivative);
                reduced_mass_derivative(m, 6, elimination, derivative, elimination_derivative, out);
            },
            term,
            h,
        );
    }
}
