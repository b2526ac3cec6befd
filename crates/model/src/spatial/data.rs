//! The workspace of the algorithms ("data" in Pinocchio's model/data split) and the recursions
//! that fill it: forward kinematics, the composite-rigid-body algorithm (CRBA) for the inertia
//! matrix, recursive Newton–Euler (RNEA) for the bias forces, the `LLᵀ` factorisation, and the
//! partial derivatives of the inertia matrix.
//!
//! Everything here is expressed in the **base frame** (body 0) at the current instant. Because no
//! external field acts, the base pose never enters the dynamics, and with all quantities in one
//! frame the composite inertias are plain sums. (At one instant, base coordinates are a fixed
//! coordinate change of inertial ones, so spatial identities such as `Ṡ_i = V_i × S_i` hold
//! unchanged.)
//!
//! Velocity coordinates inside this module (`u`): `[v_b (3), ω_b (3), qdot (n)]` with `v_b` the
//! velocity of the base origin and `ω_b` the angular velocity, both in base coordinates
//! (Pinocchio's free-flyer convention). The public full-system functions convert to the docs/SPEC.md's
//! `[v0 (world), w0 (base), qdot]` (see [`super::floating`]).

use nalgebra::{Matrix6, Vector6};

use super::algebra::{Force, Motion, Pose, SpatialInertia, Vec3};
use super::model::{JointKind, SpatialModel};
use super::{MAX_BODIES, MAX_DOF};
use crate::error::ModelError;

/// A square matrix of the largest system, used up to the model's size (`6 + n`).
pub type DofMatrix = [[f64; MAX_DOF]; MAX_DOF];

/// The workspace of every spatial algorithm: fixed size, reused between calls, never allocating.
/// A `SpatialData` can serve any [`SpatialModel`]; its contents are only meaningful after the
/// functions that fill them (documented at each use).
#[derive(Clone, Debug)]
pub struct SpatialData {
    /// Pose of each body in the base frame.
    pub(crate) pose: [Pose; MAX_BODIES],
    /// Each joint's motion subspace `S_i` in base coordinates (entry 0 unused).
    pub(crate) axis: [Motion; MAX_BODIES],
    /// Each body's spatial inertia in base coordinates.
    pub(crate) inertia: [SpatialInertia; MAX_BODIES],
    /// Composite inertia of the subtree rooted at each body, base coordinates.
    pub(crate) composite: [SpatialInertia; MAX_BODIES],
    /// `F_i = I^c_i S_i`, base coordinates.
    pub(crate) column: [Force; MAX_BODIES],
    /// Body twists (base coordinates) from the last [`rnea`].
    pub(crate) velocity: [Motion; MAX_BODIES],
    /// Body accelerations, then wrenches (base coordinates), from the last [`rnea`].
    pub(crate) acceleration: [Motion; MAX_BODIES],
    pub(crate) force: [Force; MAX_BODIES],
    /// The inertia matrix `H_u` (velocity coordinates `u`), from [`crba`].
    pub(crate) mass: DofMatrix,
    /// The bias or inverse-dynamics forces in `u` coordinates, from [`rnea`].
    pub(crate) bias: [f64; MAX_DOF],
    /// Lower-triangular `L` with `H_u = L Lᵀ`, from [`factorize`].
    pub(crate) factor: DofMatrix,
    /// Articulated-body algorithm: articulated inertias and bias forces (base coordinates,
    /// angular first), `U_i = I^A_i S_i`, `1/D_i` with `D_i = S_iᵀ U_i`, `u_i = τ_i - S_iᵀ p^A_i`, the
    /// velocity-product accelerations `c_i = V_i × S_i q̇_i` and the body accelerations.
    pub(crate) articulated: [Matrix6<f64>; MAX_BODIES],
    pub(crate) articulated_bias: [Vector6<f64>; MAX_BODIES],
    pub(crate) aba_u: [Vector6<f64>; MAX_BODIES],
    pub(crate) aba_d: [f64; MAX_BODIES],
    pub(crate) aba_tau: [f64; MAX_BODIES],
    pub(crate) aba_c: [Vector6<f64>; MAX_BODIES],
    pub(crate) aba_acc: [Vector6<f64>; MAX_BODIES],
}

impl Default for SpatialData {
    fn default() -> Self {
        Self::new()
    }
}

impl SpatialData {
    /// A zeroed workspace (about 31 KB).
    pub fn new() -> Self {
        SpatialData {
            pose: [Pose::IDENTITY; MAX_BODIES],
            axis: [Motion::ZERO; MAX_BODIES],
            inertia: [SpatialInertia::ZERO; MAX_BODIES],
            composite: [SpatialInertia::ZERO; MAX_BODIES],
            column: [Force::ZERO; MAX_BODIES],
            velocity: [Motion::ZERO; MAX_BODIES],
            acceleration: [Motion::ZERO; MAX_BODIES],
            force: [Force::ZERO; MAX_BODIES],
            mass: [[0.0; MAX_DOF]; MAX_DOF],
            bias: [0.0; MAX_DOF],
            factor: [[0.0; MAX_DOF]; MAX_DOF],
            articulated: [Matrix6::zeros(); MAX_BODIES],
            articulated_bias: [Vector6::zeros(); MAX_BODIES],
            aba_u: [Vector6::zeros(); MAX_BODIES],
            aba_d: [0.0; MAX_BODIES],
            aba_tau: [0.0; MAX_BODIES],
            aba_c: [Vector6::zeros(); MAX_BODIES],
            aba_acc: [Vector6::zeros(); MAX_BODIES],
        }
    }

    /// Pose of body `i` in the base frame (after [`kinematics`]).
    pub fn body_pose(&self, i: usize) -> &Pose {
        &self.pose[i]
    }

    /// The inertia matrix `H_u` in base-frame coordinates `u = (v_b, ω_b, qdot)` (after
    /// [`crba`]; leading `(6 + n)²` block).
    pub fn inertia_matrix_local(&self) -> &DofMatrix {
        &self.mass
    }

    /// The generalized forces in `u` coordinates from the last [`rnea`] (leading `6 + n`).
    pub fn generalized_forces_local(&self) -> &[f64] {
        &self.bias
    }

    /// Composite inertia of the whole system about the base origin, base coordinates
    /// (after [`crba`]).
    pub fn system_inertia(&self) -> &SpatialInertia {
        &self.composite[0]
    }
}

/// The velocity index of joint coordinate `k` in `u` (and in the docs/SPEC.md's full coordinates).
#[inline]
pub(crate) fn joint_dof(k: usize) -> usize {
    6 + k
}

/// The motion vector of base velocity coordinate `d < 6` in base coordinates: `d < 3` is the
/// linear velocity along axis `d`, `3 <= d < 6` the angular velocity about axis `d - 3`.
#[inline]
pub(crate) fn base_axis(d: usize) -> Motion {
    let mut e = Vec3::zeros();
    e[d % 3] = 1.0;
    if d < 3 {
        Motion::new(Vec3::zeros(), e)
    } else {
        Motion::new(e, Vec3::zeros())
    }
}

/// The `u` components of a wrench on the base: `[f; n]`.
#[inline]
pub(crate) fn base_components(f: &Force) -> [f64; 6] {
    [
        f.linear.x,
        f.linear.y,
        f.linear.z,
        f.angular.x,
        f.angular.y,
        f.angular.z,
    ]
}

/// Forward kinematics: every body's pose, joint axis and inertia in the base frame, for joint
/// coordinates `q` (rad or m, indexed by coordinate; `q.len() >= n`).
pub fn kinematics(model: &SpatialModel, data: &mut SpatialData, q: &[f64]) {
    let nb = model.n_bodies;
    data.pose[0] = Pose::IDENTITY;
    data.inertia[0] = model.bodies[0].inertia;
    for i in 1..nb {
        let body = &model.bodies[i];
        let qi = q[body.coordinate];
        // The joint frame in the parent: placement ∘ joint displacement.
        let local = match body.joint.kind {
            JointKind::Revolute => {
                let (s, c) = crate::math::sin_cos(qi);
                Pose::new(
                    body.placement.rotation + body.rotation_k * s + body.rotation_k2 * (1.0 - c),
                    body.placement.translation,
                )
            }
            JointKind::Prismatic => Pose::new(
                body.placement.rotation,
                body.placement.translation + body.placement.rotation * (body.joint.axis * qi),
            ),
        };
        let pose = data.pose[body.parent].compose(&local);
        let a = pose.rotation * body.joint.axis;
        data.axis[i] = match body.joint.kind {
            JointKind::Revolute => Motion::new(a, pose.translation.cross(&a)),
            JointKind::Prismatic => Motion::new(Vec3::zeros(), a),
        };
        // The inertia in base coordinates through its centre of mass:
        // c' = p + R c, I_o' = R I_c Rᵀ + m (|c'|² 1 - c' c'ᵀ).
        let m = body.inertia.mass;
        let c = pose.act_point(&body.com);
        let ri = pose.rotation * body.inertia_about_com;
        let mut rot = ri * pose.rotation.transpose();
        let cc = c.dot(&c);
        for r in 0..3 {
            for k in 0..3 {
                rot[(r, k)] -= m * c[r] * c[k];
            }
            rot[(r, r)] += m * cc;
        }
        data.inertia[i] = SpatialInertia {
            mass: m,
            first_moment: c * m,
            rotational: rot,
        };
        data.pose[i] = pose;
    }
}

/// The composite-rigid-body algorithm: fills the composite inertias, the columns
/// `F_i = I^c_i S_i` and the inertia matrix `H_u` (after [`kinematics`]).
///
/// `H_u` has the base block `I^c_0`, base-to-joint columns `F_j`, and joint entries
/// `H_kl = S_k · F_l` when body k is body l or one of its ancestors (zero across branches).
pub fn crba(model: &SpatialModel, data: &mut SpatialData) {
    let nb = model.n_bodies;
    data.composite[..nb].copy_from_slice(&data.inertia[..nb]);
    for i in (1..nb).rev() {
        let c = data.composite[i];
        data.composite[model.bodies[i].parent] += c;
    }
    let h = &mut data.mass;
    // Base block: I^c_0 in u coordinates (linear first).
    let total = &data.composite[0];
    for (a, row) in h.iter_mut().enumerate().take(6) {
        let f = total.mul_motion(&base_axis(a));
        // Row a of the symmetric block is column a.
        let col = base_components(&f);
        row[..6].copy_from_slice(&col);
    }
    // Entries of bodies on different branches stay zero.
    let dof = model.dof();
    for row in h.iter_mut().take(dof).skip(6) {
        row[6..dof].fill(0.0);
    }
    for j in 1..nb {
        let f = data.composite[j].mul_motion(&data.axis[j]);
        data.column[j] = f;
        let dj = joint_dof(model.bodies[j].coordinate);
        let col = base_components(&f);
        for a in 0..6 {
            h[a][dj] = col[a];
            h[dj][a] = col[a];
        }
        // Walk from j to the base: H_kj = S_k · F_j for every ancestor k (and k = j).
        let mut k = j;
        while k != 0 {
            let dk = joint_dof(model.bodies[k].coordinate);
            let v = data.axis[k].dot(&f);
            h[dk][dj] = v;
            h[dj][dk] = v;
            k = model.bodies[k].parent;
        }
    }
}

/// Recursive Newton–Euler: the generalized forces (`u` coordinates, into `data.bias`) that give
/// base acceleration `base_acceleration` (base coordinates, `d/dt` of `u`'s base part) and joint
/// accelerations `qddot` at base twist `base_twist` (base coordinates) and joint rates `qdot`
/// (after [`kinematics`]). With zero accelerations it is the bias `c(q, u)`.
///
/// Forward: `V_i = V_λ + S_i q̇_i`, `a_i = a_λ + S_i q̈_i + V_i × S_i q̇_i`,
/// `f_i = I_i a_i + V_i ×* I_i V_i`; backward: `τ_i = S_i · f_i`, `f_λ += f_i`.
pub fn rnea(
    model: &SpatialModel, data: &mut SpatialData, base_twist: &Motion, qdot: &[f64],
    base_acceleration: &Motion, qddot: Option<&[f64]>,
) {
    let nb = model.n_bodies;
    data.velocity[0] = *base_twist;
    data.acceleration[0] = *base_acceleration;
    let i0 = &data.inertia[0];
    data.force[0] =
        i0.mul_motion(base_acceleration) + base_twist.cross_force(&i0.mul_motion(base_twist));
    for i in 1..nb {
        let body = &model.bodies[i];
        let s = data.axis[i];
        let qd = qdot[body.coordinate];
        let v = data.velocity[body.parent] + s * qd;
        let mut a = data.acceleration[body.parent] + v.cross(&s) * qd;
        if let Some(qdd) = qddot {
            a += s * qdd[body.coordinate];
        }
        let inertia = &data.inertia[i];
        data.force[i] = inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
        data.velocity[i] = v;
        data.acceleration[i] = a;
    }
    for i in (1..nb).rev() {
        let body = &model.bodies[i];
        let f = data.force[i];
        data.bias[joint_dof(body.coordinate)] = data.axis[i].dot(&f);
        data.force[body.parent] += f;
    }
    data.bias[..6].copy_from_slice(&base_components(&data.force[0]));
}

/// `L Lᵀ = H_u` (after [`crba`]), into `data.factor` (lower triangle). Fails when `H_u` is not
/// numerically positive definite. The leading `k × k` block of `L` factors the leading block of
/// `H_u`, and the trailing block `L₂₂` gives its Schur complement, `L₂₂ L₂₂ᵀ = H₂₂ - H₂₁ H₁₁⁻¹ H₁₂`.
pub fn factorize(model: &SpatialModel, data: &mut SpatialData) -> Result<(), ModelError> {
    cholesky(&data.mass, model.dof(), &mut data.factor)
}

/// `L Lᵀ = a` for the leading `n × n` block.
pub(crate) fn cholesky(a: &DofMatrix, n: usize, l: &mut DofMatrix) -> Result<(), ModelError> {
    #[inline(always)]
    fn dot(x: &[f64], y: &[f64]) -> f64 {
        x.iter().zip(y).map(|(a, b)| a * b).sum()
    }
    for j in 0..n {
        let (done, rest) = l.split_at_mut(j + 1);
        let lj = &mut done[j];
        let d = a[j][j] - dot(&lj[..j], &lj[..j]);
        if d.is_nan() || d <= 0.0 {
            return Err(ModelError::NotPositiveDefinite);
        }
        let d = crate::math::sqrt(d);
        lj[j] = d;
        let inv = 1.0 / d;
        let lj = &done[j];
        for (i, li) in rest.iter_mut().take(n - j - 1).enumerate() {
            li[j] = (a[j + 1 + i][j] - dot(&li[..j], &lj[..j])) * inv;
        }
    }
    Ok(())
}

/// Solves `L y = b` for rows `from..to` of `L` (rows `< from` of `b` are already final).
#[inline]
pub(crate) fn forward_substitute(l: &DofMatrix, b: &mut [f64], from: usize, to: usize) {
    for i in from..to {
        let (done, rest) = b.split_at_mut(i);
        let s: f64 = l[i][..i].iter().zip(done.iter()).map(|(x, y)| x * y).sum();
        rest[0] = (rest[0] - s) / l[i][i];
    }
}

/// Solves `Lᵀ x = y` for the leading `n × n` block.
#[inline]
pub(crate) fn back_substitute(l: &DofMatrix, b: &mut [f64], n: usize) {
    for i in (0..n).rev() {
        let mut s = b[i];
        for (k, row) in l.iter().enumerate().take(n).skip(i + 1) {
            s -= row[i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// The articulated-body algorithm (Featherstone's ABA with a floating base), in base
/// coordinates: the base acceleration `a_0` (base coordinates, `d/dt` of the base twist's
/// components) and the joint accelerations (into `qddot`, indexed by coordinate) for base twist
/// `base_twist`, joint rates `qdot`, joint efforts `tau` and a wrench `base_wrench` on the base
/// (base coordinates, about the base origin), after [`kinematics`]. O(n); it solves the same
/// equations as [`crba`] + [`rnea`] + [`factorize`] (tested against them).
///
/// With all quantities in one frame no transforms are needed between levels:
/// backward, `U_i = I^A_i S_i`, `D_i = S_i·U_i`, `u_i = τ_i - S_i·p^A_i`,
/// `I^A_λ += I^A_i - U_i U_iᵀ/D_i`, `p^A_λ += p^A_i + (I^A_i - U_iU_iᵀ/D_i) c_i + U_i u_i/D_i`
/// (starting from `I^A_i = I_i`, `p^A_i = V_i ×* I_i V_i`); then `I^A_0 a_0 = f_b - p^A_0`; forward,
/// `q̈_i = (u_i - U_i·(a_λ + c_i))/D_i`, `a_i = a_λ + c_i + S_i q̈_i`.
pub fn aba(
    model: &SpatialModel, data: &mut SpatialData, base_twist: &Motion, qdot: &[f64], tau: &[f64],
    base_wrench: &Force, qddot: &mut [f64],
) -> Result<Motion, ModelError> {
    let nb = model.n_bodies;
    // Velocities, velocity-product accelerations and bias forces.
    data.velocity[0] = *base_twist;
    for i in 0..nb {
        let v = if i == 0 {
            *base_twist
        } else {
            let body = &model.bodies[i];
            let s = data.axis[i];
            let qd = qdot[body.coordinate];
            let vp = data.velocity[body.parent];
            data.aba_c[i] = vp.cross(&s).to_vector() * qd;
            data.aba_tau[i] = tau[body.coordinate];
            let v = vp + s * qd;
            data.velocity[i] = v;
            v
        };
        let inertia = &data.inertia[i];
        write_matrix(inertia, &mut data.articulated[i]);
        data.articulated_bias[i] = v.cross_force(&inertia.mul_motion(&v)).to_vector();
    }
    // Articulated inertias are symmetric: only their lower triangles are kept and read.
    for i in (1..nb).rev() {
        let s = data.axis[i].to_vector();
        let parent = model.bodies[i].parent;
        let (ia, ip) = pair(&mut data.articulated, i, parent);
        let u_vec = symmetric_mul(ia, &s);
        let d = s.dot(&u_vec);
        let u = data.aba_tau[i] - s.dot(&data.articulated_bias[i]);
        let inv_d = 1.0 / d;
        // I^a = I^A - U Uᵀ / D, in place, then added to the parent's.
        let scaled = u_vec * inv_d;
        for c in 0..6 {
            for r in c..6 {
                let v = ia[(r, c)] - scaled[r] * u_vec[c];
                ia[(r, c)] = v;
                ip[(r, c)] += v;
            }
        }
        let pa = data.articulated_bias[i] + symmetric_mul(ia, &data.aba_c[i]) + scaled * u;
        data.articulated_bias[parent] += pa;
        data.aba_u[i] = u_vec;
        data.aba_d[i] = inv_d;
        data.aba_tau[i] = u;
    }
    let mut a0 = base_wrench.to_vector() - data.articulated_bias[0];
    crate::dynamics::solve_spd(&data.articulated[0], &mut a0)?;
    data.aba_acc[0] = a0;
    for i in 1..nb {
        let body = &model.bodies[i];
        let a = data.aba_acc[body.parent] + data.aba_c[i];
        let qdd = (data.aba_tau[i] - data.aba_u[i].dot(&a)) * data.aba_d[i];
        qddot[body.coordinate] = qdd;
        data.aba_acc[i] = a + data.axis[i].to_vector() * qdd;
    }
    Ok(Motion::new(
        Vec3::new(a0[0], a0[1], a0[2]),
        Vec3::new(a0[3], a0[4], a0[5]),
    ))
}

/// Mutable references to two different entries (`a != b`).
fn pair<T>(x: &mut [T], a: usize, b: usize) -> (&mut T, &mut T) {
    debug_assert_ne!(a, b);
    if a < b {
        let (lo, hi) = x.split_at_mut(b);
        (&mut lo[a], &mut hi[0])
    } else {
        let (lo, hi) = x.split_at_mut(a);
        (&mut hi[0], &mut lo[b])
    }
}

/// `a x` for a symmetric `a` of which only the lower triangle is read.
#[inline]
fn symmetric_mul(a: &Matrix6<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let mut y = Vector6::zeros();
    for c in 0..6 {
        y[c] += a[(c, c)] * x[c];
        for r in c + 1..6 {
            let v = a[(r, c)];
            y[r] += v * x[c];
            y[c] += v * x[r];
        }
    }
    y
}

/// The lower triangle of the 6 × 6 matrix of a spatial inertia (angular first) into `m`:
/// `I_o` top left, `[h]×ᵀ` bottom left, `m·1` bottom right.
#[inline]
fn write_matrix(i: &SpatialInertia, m: &mut Matrix6<f64>) {
    let h = &i.first_moment;
    for c in 0..3 {
        for r in c..3 {
            m[(r, c)] = i.rotational[(r, c)];
            m[(r + 3, c + 3)] = if r == c { i.mass } else { 0.0 };
        }
    }
    // [h]×ᵀ = -[h]×.
    let hxt = [[0.0, h.z, -h.y], [-h.z, 0.0, h.x], [h.y, -h.x, 0.0]];
    for (r, row) in hxt.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            m[(r + 3, c)] = v;
        }
    }
}

/// `∂H_u/∂q_i` for joint coordinate `i` into `out` (after [`crba`]).
///
/// Derivation. In base coordinates the base axes are constant and `H_kl = S_k · (I^c_l S_l)`
/// for `k ≼ l` (k an ancestor of l or equal to it; a base axis is an ancestor of every joint).
/// Moving joint i (body b) turns every motion axis below it, `∂S_k/∂q_i = S_i × S_k` for
/// `b ≺ k`, and every inertia below it, `∂I/∂q_i = S_i ×* I - I S_i ×`. For `k ≼ l`:
/// - `b ≼ k`: everything in `H_kl` turns together: 0;
/// - `k ≺ b ≼ l`: only `S_k` stays, `∂H_kl = -(S_i × S_k) · F_l`;
/// - `l ≺ b`: only the subtree of b turns inside `I^c_l`:
///   `∂H_kl = -(S_i × S_k) · I^c_b S_l - S_k · I^c_b (S_i × S_l)`;
/// - otherwise (different branches) 0.
pub fn mass_matrix_derivative(
    model: &SpatialModel, data: &SpatialData, i: usize, out: &mut DofMatrix,
) {
    let n = model.dof();
    let b = model.body_of[i];
    let si = data.axis[b];
    let ib = &data.composite[b];
    // Per velocity coordinate d: its body, its axis, and S_i × S_d.
    let mut body = [0usize; MAX_DOF];
    let mut axes = [Motion::ZERO; MAX_DOF];
    for (d, (bd, ax)) in body.iter_mut().zip(axes.iter_mut()).enumerate().take(6) {
        *bd = 0;
        *ax = base_axis(d);
    }
    for j in 1..model.n_bodies {
        let d = joint_dof(model.bodies[j].coordinate);
        body[d] = j;
        axes[d] = data.axis[j];
    }
    for row in out.iter_mut().take(n) {
        row[..n].fill(0.0);
    }
    for k in 0..n {
        let bk = body[k];
        if model.is_ancestor(b, bk) {
            // b ≼ k: row and column vanish for every l with k ≼ l; for l ≺ k the entry is
            // handled from l's side (by symmetry).
            continue;
        }
        let x_k = si.cross(&axes[k]);
        for l in 0..n {
            let bl = body[l];
            // Require k ≼ l (ties between base axes or equal bodies included).
            if !model.is_ancestor(bk, bl) {
                continue;
            }
            let v = if model.is_ancestor(b, bl) {
                // k ≺ b ≼ l.
                let fl = if bl == 0 {
                    data.composite[0].mul_motion(&axes[l])
                } else {
                    data.column[bl]
                };
                -x_k.dot(&fl)
            } else if model.is_ancestor(bl, b) {
                // l ≺ b.
                -x_k.dot(&ib.mul_motion(&axes[l]))
                    - axes[k].dot(&ib.mul_motion(&si.cross(&axes[l])))
            } else {
                0.0
            };
            out[k][l] = v;
            out[l][k] = v;
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrix entries by index, as in the formulas
mod tests {
    use super::*;
    use crate::spatial::JointKind;
    use crate::spatial::algebra::{Mat3, rotation_rpy};
    use crate::spatial::model::rigid_inertia;

    /// A small tree: base, a two-link arm and a one-link branch, one joint prismatic.
    fn tree() -> SpatialModel {
        let i = |m: f64, c: Vec3| {
            let r = rotation_rpy([0.3 * m, -0.2, 0.7]);
            let d = Mat3::from_diagonal(&Vec3::new(0.3, 0.4, 0.5)) * m;
            rigid_inertia(m, c, r * d * r.transpose()).unwrap()
        };
        let mut m = SpatialModel::new(i(100.0, Vec3::new(0.1, -0.05, 0.02)));
        let p = |x: f64, y: f64| Pose::from_xyz_rpy([x, y, 0.3], [0.2, -0.4, 1.1]);
        let a = Vec3::new(0.3, -0.5, 0.8);
        m.add_body(
            0,
            p(1.0, 0.2),
            JointKind::Revolute,
            a,
            2,
            i(5.0, Vec3::new(0.3, 0.0, 0.1)),
        )
        .unwrap();
        m.add_body(
            1,
            p(0.8, -0.1),
            JointKind::Prismatic,
            Vec3::new(1.0, 0.2, 0.0),
            0,
            i(3.0, Vec3::new(0.2, 0.1, 0.0)),
        )
        .unwrap();
        m.add_body(
            0,
            p(-1.0, 0.4),
            JointKind::Revolute,
            Vec3::new(0.0, 1.0, 0.1),
            1,
            i(4.0, Vec3::new(-0.2, 0.1, 0.3)),
        )
        .unwrap();
        m.finish().unwrap()
    }

    /// `H_u = Σ_i J_iᵀ I_i J_i` with each body's Jacobian `J_i` (base coordinates: the base axes
    /// and the axes of the joints on its path), against the CRBA.
    #[test]
    fn crba_equals_the_sum_over_bodies() {
        let model = tree();
        let mut data = SpatialData::new();
        let q = [0.4, -1.1, 2.0];
        kinematics(&model, &mut data, &q);
        crba(&model, &mut data);
        let n = model.dof();
        let mut brute = [[0.0; MAX_DOF]; MAX_DOF];
        for i in 0..model.n_bodies {
            let mut cols = [Motion::ZERO; MAX_DOF];
            for (d, c) in cols.iter_mut().enumerate().take(6) {
                *c = base_axis(d);
            }
            for j in 1..model.n_bodies {
                if model.is_ancestor(j, i) {
                    cols[joint_dof(model.bodies[j].coordinate)] = data.axis[j];
                }
            }
            for a in 0..n {
                let f = data.inertia[i].mul_motion(&cols[a]);
                for (b, col) in cols.iter().enumerate().take(n) {
                    brute[a][b] += col.dot(&f);
                }
            }
        }
        for a in 0..n {
            for b in 0..n {
                assert!((brute[a][b] - data.mass[a][b]).abs() < 1e-12, "{a} {b}");
            }
        }
    }

    /// Inverse dynamics is linear in the accelerations with the CRBA matrix as its slope:
    /// `rnea(u̇ = e_j) - rnea(0) = H_u e_j`.
    #[test]
    fn rnea_slope_is_the_crba_matrix() {
        let model = tree();
        let mut data = SpatialData::new();
        let q = [0.4, -1.1, 2.0];
        let qd = [0.3, 0.7, -0.5];
        let twist = Motion::new(Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.5, 0.1, -0.4));
        kinematics(&model, &mut data, &q);
        crba(&model, &mut data);
        rnea(&model, &mut data, &twist, &qd, &Motion::ZERO, None);
        let bias = data.bias;
        let n = model.dof();
        for j in 0..n {
            let (acc, qdd) = if j < 6 {
                (base_axis(j), [0.0; 3])
            } else {
                let mut e = [0.0; 3];
                e[j - 6] = 1.0;
                (Motion::ZERO, e)
            };
            rnea(&model, &mut data, &twist, &qd, &acc, Some(&qdd));
            for i in 0..n {
                let slope = data.bias[i] - bias[i];
                assert!((slope - data.mass[i][j]).abs() < 1e-11, "{i} {j}");
            }
        }
    }
}
