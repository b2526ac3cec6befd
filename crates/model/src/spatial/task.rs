//! End-effector tasks (docs/SPEC.md §7.9): the task error of a frame against a desired pose, the
//! damped-least-squares inverse of a task Jacobian with damping that grows near singularities,
//! the closed-loop task command of a resolved-rate layer and the minimum-jerk reference from a
//! start pose to a fixed target. `no_std`, no allocation; the task has `M = 3` rows (position
//! only) or `M = 6` (full pose: linear then angular, world axes, as the generalized Jacobian).

use nalgebra::{SMatrix, SVector};

use super::algebra::{Mat3, Pose, Vec3};
use super::chart::{exp_so3, log_so3, right_jacobian, right_jacobian_derivative};
use crate::math;

/// The task error of a frame at pose `pose` against the desired pose `desired` (both world):
/// `e_p = p - p_d` (m, world) and `e_o = log(R_dᵀ R)` (rad, the rotation vector of the frame's
/// attitude relative to the desired one, in the desired frame's axes), so that
/// `R = R_d exp([e_o]×)`.
pub fn task_error(pose: &Pose, desired: &Pose) -> (Vec3, Vec3) {
    (
        pose.translation - desired.translation,
        log_so3(&(desired.rotation.transpose() * pose.rotation)),
    )
}

/// The damping of the damped-least-squares inverse (Nakamura's and Chiaverini's rule):
/// `λ² = 0` while the smallest singular value `σ_min` of the task Jacobian is at least
/// `threshold`, else `(1 - (σ_min / threshold)²) λ_max²`, rising smoothly to `λ_max²` at a
/// singularity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// The singular value below which damping starts, `ε_s` (the Jacobian's units: m/rad for
    /// position rows, dimensionless for orientation rows).
    pub threshold: f64,
    /// The damping at a singularity, `λ_max` (same units).
    pub max: f64,
}

impl Damping {
    /// `λ²` for the smallest singular value `sigma_min`.
    pub fn lambda_squared(&self, sigma_min: f64) -> f64 {
        if sigma_min >= self.threshold {
            0.0
        } else {
            let r = sigma_min / self.threshold;
            (1.0 - r * r) * self.max * self.max
        }
    }
}

/// A damped-least-squares inverse `J# = Jᵀ (J Jᵀ + λ² I)⁻¹` (n × m) with the smallest singular
/// value of `J` where it set the damping, and the damping it was built with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedInverse<const M: usize, const N: usize> {
    /// `J#` (n × m).
    pub inverse: SMatrix<f64, N, M>,
    /// The smallest singular value of `J`, `sqrt(λ_min(J Jᵀ))`, when it is below the damping's
    /// threshold; `None` when it is above ([`smallest_singular_value_below`]: no damping, and
    /// no eigenvalues computed).
    pub sigma_min: Option<f64>,
    /// The damping used, `λ²`.
    pub lambda_squared: f64,
}

/// The smallest eigenvalue of a symmetric `M × M` matrix (`M` from 1 to 6), by nalgebra's
/// symmetric eigen-decomposition on the fixed-size type of that size; `None` for another `M`.
fn smallest_eigenvalue<const M: usize>(a: &SMatrix<f64, M, M>) -> Option<f64> {
    macro_rules! sized {
        ($($m:literal => $t:ty),*) => {
            match M {
                $($m => Some(<$t>::from_fn(|i, j| a[(i, j)]).symmetric_eigenvalues().min()),)*
                _ => None,
            }
        };
    }
    sized!(
        1 => nalgebra::Matrix1<f64>,
        2 => nalgebra::Matrix2<f64>,
        3 => nalgebra::Matrix3<f64>,
        4 => nalgebra::Matrix4<f64>,
        5 => nalgebra::Matrix5<f64>,
        6 => nalgebra::Matrix6<f64>
    )
}

/// The smallest singular value of `j` (m × n, `m` from 1 to 6) if it is at most `bound`, else
/// `None`: `J Jᵀ - bound² I` is then positive definite, which a Cholesky factorisation shows
/// for a few hundred operations, where the eigenvalues cost tens of times more. Also `None`
/// for `m` out of range. At `σ_min` within round-off of `bound` either answer may come, as
/// either classification of the eigenvalue itself would. `bound = ∞` always gives the value.
pub fn smallest_singular_value_below<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>, bound: f64,
) -> Option<f64> {
    gram_singular_value_below(&(j * j.transpose()), bound)
}

/// [`smallest_singular_value_below`] of the `J` whose Gram matrix `J Jᵀ` is `a`.
fn gram_singular_value_below<const M: usize>(a: &SMatrix<f64, M, M>, bound: f64) -> Option<f64> {
    let a = *a;
    let mut shifted = a;
    for i in 0..M {
        shifted[(i, i)] -= bound * bound;
    }
    if shifted.cholesky().is_some() {
        return None;
    }
    Some(math::sqrt(smallest_eigenvalue(&a)?.max(0.0)))
}

/// The damped-least-squares inverse of the task Jacobian `j` (m × n, `m` from 1 to 6) with the
/// damping `damping`; `None` when `m` is out of range or `J Jᵀ + λ² I` is not positive definite
/// (a singular `J` with no damping). The eigenvalues are computed only where `σ_min` is below
/// the damping's threshold ([`smallest_singular_value_below`]).
pub fn damped_inverse<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>, damping: &Damping,
) -> Option<DampedInverse<M, N>> {
    if !(1..=6).contains(&M) {
        return None;
    }
    let mut a = j * j.transpose();
    let sigma_min = gram_singular_value_below(&a, damping.threshold);
    let lambda_squared = sigma_min.map_or(0.0, |s| damping.lambda_squared(s));
    for i in 0..M {
        a[(i, i)] += lambda_squared;
    }
    let factor = a.cholesky()?;
    Some(DampedInverse {
        inverse: factor.solve(j).transpose(),
        sigma_min,
        lambda_squared,
    })
}

/// A desired frame motion at one time: pose and twist (world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference {
    /// Desired pose `(p_d, R_d)`.
    pub pose: Pose,
    /// Desired linear velocity `v_d` of the frame origin (m/s).
    pub linear_velocity: Vec3,
    /// Desired angular velocity `w_d` (rad/s).
    pub angular_velocity: Vec3,
}

/// The closed-loop task command of a resolved-rate layer, `xi_c = xi_d - K e` in task rows
/// (world axes): `v_c = v_d - k_p e_p` and `w_c = w_d - k_o R_d e_o`. With the frame twist equal
/// to the command the error decays as `edot_p = -k_p e_p`, `edot_o = -k_o e_o` (the orientation
/// error's rate is `J_r(e_o)⁻¹ Rᵀ (w - w_d)` and `J_r(e_o) e_o = e_o`, `R e_o = R_d e_o`).
/// `M = 3` keeps the linear rows, `M = 6` all six; another `M` gives the first `M` rows.
pub fn task_command<const M: usize>(
    reference: &TaskReference, pose: &Pose, gain_position: f64, gain_orientation: f64,
) -> SVector<f64, M> {
    let (e_p, e_o) = task_error(pose, &reference.pose);
    let v = reference.linear_velocity - e_p * gain_position;
    let w = reference.angular_velocity - reference.pose.rotation * e_o * gain_orientation;
    let six = [v.x, v.y, v.z, w.x, w.y, w.z];
    SVector::<f64, M>::from_fn(|i, _| six.get(i).copied().unwrap_or(0.0))
}

/// The minimum-jerk profile `s(τ) = 10τ³ - 15τ⁴ + 6τ⁵` on `τ = clamp(t / T, 0, 1)` and its first
/// two time derivatives (1/s, 1/s²), zero outside `(0, T)`.
pub fn minimum_jerk_profile(t: f64, duration: f64) -> (f64, f64, f64) {
    if t <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if t >= duration {
        return (1.0, 0.0, 0.0);
    }
    let tau = t / duration;
    let (t2, t3) = (tau * tau, tau * tau * tau);
    let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
    let sd = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / duration;
    let sdd = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (duration * duration);
    (s, sd, sdd)
}

/// How a target frame moves (world): with a client spacecraft whose centre moves at a constant
/// velocity and which turns at a constant angular velocity about that centre, the target frame
/// being fixed on it. [`TargetMotion::STILL`] is a fixed target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetMotion {
    /// The client centre's velocity `v_c` (m/s).
    pub velocity: Vec3,
    /// The client's angular velocity `w_c` (rad/s).
    pub angular_velocity: Vec3,
    /// The client's centre `c_0` at `t = 0` (m): the point the target frame turns about.
    pub centre: Vec3,
}

impl TargetMotion {
    /// A target at rest.
    pub const STILL: Self = Self {
        velocity: Vec3::new(0.0, 0.0, 0.0),
        angular_velocity: Vec3::new(0.0, 0.0, 0.0),
        centre: Vec3::new(0.0, 0.0, 0.0),
    };

    /// The target frame at time `t` (s) with its twist, the frame being `initial` at `t = 0`:
    /// `R(t) = exp([w_c t]×) R_0`, `p(t) = p_0 + v_c t + (exp([w_c t]×) - I)(p_0 - c_0)`, the
    /// origin's velocity `v_c + w_c × (p(t) - c(t))` with `c(t) = c_0 + v_c t`, and `w_c`.
    pub fn at(&self, initial: &Pose, t: f64) -> (Pose, Vec3, Vec3) {
        let turn = exp_so3(&(self.angular_velocity * t));
        let arm = initial.translation - self.centre;
        let translation = initial.translation + self.velocity * t + (turn * arm - arm);
        let centre = self.centre + self.velocity * t;
        let velocity = self.velocity + self.angular_velocity.cross(&(translation - centre));
        (
            Pose::new(turn * initial.rotation, translation),
            velocity,
            self.angular_velocity,
        )
    }
}

/// A minimum-jerk approach from a start pose to a target over `duration` seconds, the target fixed
/// or moving ([`TargetMotion`]). With the target at `(p_T(t), R_T(t))` and twist `(v_T, w_T)`:
/// the position blends along the line to the target, `p_d = p_0 + s (p_T(t) - p_0)`, and the
/// attitude turns about the axis of `φ(t) = log(R_0ᵀ R_T(t))`, `R_d = R_0 exp(s [φ]×)`, so
/// `v_d = ṡ (p_T - p_0) + s v_T` and `w_d = ṡ R_0 φ + s R_d J_r(s φ) φ̇` with
/// `φ̇ = J_r(φ)⁻¹ R_Tᵀ w_T` (zero for a fixed target, when the axis `R_0 φ` is fixed in the world).
/// At rest at the start; on the target, with its twist, from `T` on. Valid while the attitude
/// between the start and the target stays below a half turn (`|φ| < π`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinimumJerk {
    start: Pose,
    target: Pose,
    motion: TargetMotion,
    /// `φ = log(R_0ᵀ R_T)` at `t = 0` (start-frame axes).
    turn: Vec3,
    duration: f64,
}

impl MinimumJerk {
    /// The path from `start` to the fixed `target` in `duration` seconds (positive).
    pub fn new(start: Pose, target: Pose, duration: f64) -> Self {
        Self::to_moving(start, target, TargetMotion::STILL, duration)
    }

    /// The path from `start` to a target that is `target` at `t = 0` and moves by `motion`.
    pub fn to_moving(start: Pose, target: Pose, motion: TargetMotion, duration: f64) -> Self {
        Self {
            start,
            target,
            motion,
            turn: log_so3(&(start.rotation.transpose() * target.rotation)),
            duration,
        }
    }

    /// The start pose.
    pub fn start(&self) -> &Pose {
        &self.start
    }

    /// The target pose at `t = 0`.
    pub fn target(&self) -> &Pose {
        &self.target
    }

    /// How the target moves.
    pub fn motion(&self) -> &TargetMotion {
        &self.motion
    }

    /// The target frame at time `t` (s) with its twist ([`TargetMotion::at`]; the target
    /// itself, at rest, when it does not move).
    fn target_at(&self, t: f64) -> (Pose, Vec3, Vec3) {
        if self.motion == TargetMotion::STILL {
            (self.target, Vec3::zeros(), Vec3::zeros())
        } else {
            self.motion.at(&self.target, t)
        }
    }

    /// `φ = log(R_0ᵀ R_T)` for the target frame `target` (the one computed at construction
    /// for a target that does not move).
    fn turn_to(&self, target: &Pose) -> Vec3 {
        if self.motion == TargetMotion::STILL {
            self.turn
        } else {
            log_so3(&(self.start.rotation.transpose() * target.rotation))
        }
    }

    /// The desired pose and twist at time `t` (s).
    pub fn at(&self, t: f64) -> TaskReference {
        self.at_clock(t, t).reference
    }

    /// The reference at time `t` (s) when the approach has progressed to the path time `clock`
    /// (s; `clock = t` is [`MinimumJerk::at`]): the profile `s`, `ṡ` at `clock`, the target's
    /// motion at `t`. The twist is the one at a full clock rate; [`ClockedReference::at_rate`]
    /// gives it for a clock that runs slower.
    pub fn at_clock(&self, t: f64, clock: f64) -> ClockedReference {
        let (target, target_v, target_w) = self.target_at(t);
        if clock >= self.duration {
            return ClockedReference {
                reference: TaskReference {
                    pose: target,
                    linear_velocity: target_v,
                    angular_velocity: target_w,
                },
                progress_linear: Vec3::zeros(),
                progress_angular: Vec3::zeros(),
            };
        }
        let (s, sd, _) = minimum_jerk_profile(clock, self.duration);
        let dp = target.translation - self.start.translation;
        let turn = self.turn_to(&target);
        let rotation = self.start.rotation * exp_so3(&(turn * s));
        let progress_linear = dp * sd;
        let progress_angular = self.start.rotation * turn * sd;
        let mut angular_velocity = progress_angular;
        if target_w != Vec3::zeros() {
            let turn_rate = right_jacobian(&turn)
                .try_inverse()
                .unwrap_or_else(Mat3::zeros)
                * (target.rotation.transpose() * target_w);
            angular_velocity += rotation * right_jacobian(&(turn * s)) * turn_rate * s;
        }
        ClockedReference {
            reference: TaskReference {
                pose: Pose::new(rotation, self.start.translation + dp * s),
                linear_velocity: progress_linear + target_v * s,
                angular_velocity,
            },
            progress_linear,
            progress_angular,
        }
    }

    /// The reference's acceleration (world: the origin's linear acceleration, m/s², and the
    /// angular acceleration, rad/s²) at time `t` with the approach's clock at `clock` running at
    /// the constant rate `rate`: the time derivative of [`MinimumJerk::at_clock`]'s twist at that
    /// rate ([`ClockedReference::at_rate`]). With `s`, `ṡ`, `s̈` at `clock` and the target's
    /// origin accelerating as a point of the tumbling client, `a_T = w_c × (v_T - v_c)`:
    /// `a_d = r² s̈ (p_T - p_0) + 2 r ṡ v_T + s a_T`, and, with `g = J_r(s φ) φ̇`,
    /// `ẇ_d = r² s̈ R_0 φ + r ṡ R_0 φ̇ + r ṡ R_d g + s w_d × (R_d g) + s R_d ġ`, where
    /// `ġ = Σ_j ∂_j J_r(s φ) (r ṡ φ + s φ̇)_j φ̇ + J_r(s φ) φ̈` and `φ̈ = -J_r(φ)⁻¹ Σ_j ∂_j J_r(φ) φ̇_j φ̇`
    /// (`J_r(φ) φ̇ = R_Tᵀ w_T` is constant: the client turns about a fixed axis at a fixed rate).
    /// For a fixed target the terms in `φ̇` vanish; from `T` on it is the target's own.
    pub fn acceleration_at_clock(&self, t: f64, clock: f64, rate: f64) -> (Vec3, Vec3) {
        let still = self.motion == TargetMotion::STILL;
        let (target, target_v, target_w) = self.target_at(t);
        let centre_v = self.motion.velocity;
        let target_a = target_w.cross(&(target_v - centre_v));
        if clock >= self.duration {
            return (target_a, Vec3::zeros());
        }
        let (s, sd, sdd) = minimum_jerk_profile(clock, self.duration);
        let dp = target.translation - self.start.translation;
        let linear = dp * (rate * rate * sdd) + target_v * (2.0 * rate * sd) + target_a * s;
        if still {
            return (
                linear,
                self.start.rotation * self.turn * (rate * rate * sdd),
            );
        }
        let turn = self.turn_to(&target);
        let inverse = right_jacobian(&turn)
            .try_inverse()
            .unwrap_or_else(Mat3::zeros);
        let turn_rate = inverse * (target.rotation.transpose() * target_w);
        let turn_derivative = |theta: &Vec3, rate: &Vec3| {
            (0..3).fold(Mat3::zeros(), |m, j| {
                m + right_jacobian_derivative(theta, j) * rate[j]
            })
        };
        let turn_acceleration = -(inverse * (turn_derivative(&turn, &turn_rate) * turn_rate));
        let theta = turn * s;
        let theta_rate = turn * (rate * sd) + turn_rate * s;
        let rotation = self.start.rotation * exp_so3(&theta);
        let g = right_jacobian(&theta) * turn_rate;
        let g_rate = turn_derivative(&theta, &theta_rate) * turn_rate
            + right_jacobian(&theta) * turn_acceleration;
        let rg = rotation * g;
        let w = self.start.rotation * turn * (rate * sd) + rg * s;
        let angular = self.start.rotation * (turn * (rate * rate * sdd) + turn_rate * (rate * sd))
            + rg * (rate * sd)
            + w.cross(&rg) * s
            + rotation * g_rate * s;
        (linear, angular)
    }
}

/// A reference on a path whose approach runs on its own clock ([`MinimumJerk::at_clock`]): the
/// pose and the twist at a full clock rate, and the part of that twist the approach's progress
/// makes (`ṡ (p_T - p_0)` and `ṡ R_0 φ`; the rest is the target's own motion). With the clock
/// running at the rate `r` (path seconds per second) the progress part scales by `r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClockedReference {
    /// The pose, and the twist at the clock rate 1.
    pub reference: TaskReference,
    /// The approach's part of the linear velocity at the clock rate 1 (m/s).
    pub progress_linear: Vec3,
    /// The approach's part of the angular velocity at the clock rate 1 (rad/s).
    pub progress_angular: Vec3,
}

impl ClockedReference {
    /// The reference with the clock running at `rate` (path seconds per second): the progress
    /// part of the twist scaled by `rate`. At `rate = 1` the reference itself, bit for bit.
    pub fn at_rate(&self, rate: f64) -> TaskReference {
        if rate == 1.0 {
            return self.reference;
        }
        let slow = 1.0 - rate;
        TaskReference {
            pose: self.reference.pose,
            linear_velocity: self.reference.linear_velocity - self.progress_linear * slow,
            angular_velocity: self.reference.angular_velocity - self.progress_angular * slow,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::algebra::{rotation_about, rotation_rpy};

    #[test]
    fn the_orientation_error_is_the_rotation_vector_of_a_known_rotation() {
        let desired = Pose::new(rotation_rpy([0.3, -0.7, 1.2]), Vec3::new(0.1, 0.2, 0.3));
        let axis = Vec3::new(1.0, -2.0, 0.5).normalize();
        let angle = 0.4;
        let pose = Pose::new(
            desired.rotation * rotation_about(&axis, angle),
            Vec3::new(0.4, -0.1, 0.35),
        );
        let (e_p, e_o) = task_error(&pose, &desired);
        assert!((e_p - Vec3::new(0.3, -0.3, 0.05)).norm() < 1e-15);
        assert!((e_o - axis * angle).norm() < 1e-14, "{e_o}");
        // Seen from the world, the same turn about the world axis R_d a.
        let world_axis = desired.rotation * axis;
        let turned = Pose::new(
            rotation_about(&world_axis, angle) * desired.rotation,
            desired.translation,
        );
        assert!((task_error(&turned, &desired).1 - axis * angle).norm() < 1e-14);
        assert_eq!(
            task_error(&desired, &desired),
            (Vec3::zeros(), Vec3::zeros())
        );
    }

    fn jacobian(scale_last: f64) -> SMatrix<f64, 6, 7> {
        let mut j = SMatrix::<f64, 6, 7>::from_fn(|r, c| {
            ((r * 7 + c) as f64 * 0.37).sin() + if r == c { 1.5 } else { 0.0 }
        });
        // Make the last row nearly the first (times scale): a near-singular J.
        if scale_last < 1.0 {
            let first = j.row(0).into_owned();
            let last = j.row(5).into_owned();
            j.set_row(5, &(first + (last - first) * scale_last));
        }
        j
    }

    #[test]
    fn damped_inverse_is_the_pseudo_inverse_away_from_singularities() {
        let j = jacobian(1.0);
        let damping = Damping {
            threshold: 0.05,
            max: 0.1,
        };
        let dls = damped_inverse(&j, &damping).unwrap();
        assert_eq!(dls.sigma_min, None, "above the threshold");
        assert_eq!(dls.lambda_squared, 0.0);
        let svd = j.svd(false, false);
        let smallest = svd.singular_values.min();
        assert!(smallest > damping.threshold, "{smallest}");
        let pinv = j.pseudo_inverse(1e-12).unwrap();
        assert!((dls.inverse - pinv).norm() < 1e-12 * pinv.norm());
        assert!((j * dls.inverse - SMatrix::<f64, 6, 6>::identity()).norm() < 1e-12);
        // Position rows only.
        let jp: SMatrix<f64, 3, 7> = j.fixed_rows::<3>(0).into_owned();
        let dls3 = damped_inverse(&jp, &damping).unwrap();
        assert!((dls3.inverse - jp.pseudo_inverse(1e-12).unwrap()).norm() < 1e-12);
    }

    #[test]
    fn the_smallest_singular_value_is_given_exactly_when_it_is_below_the_bound() {
        for scale in [1.0, 1e-2] {
            let j = jacobian(scale);
            let smallest = j.svd(false, false).singular_values.min();
            // Just above the value: given, and equal to the SVD's to round-off.
            let below = smallest_singular_value_below(&j, smallest * (1.0 + 1e-6)).unwrap();
            assert!(
                (below - smallest).abs() < 1e-12,
                "{scale}: {below} {smallest}"
            );
            // Just below it, and far below: certified above, no value.
            assert_eq!(
                smallest_singular_value_below(&j, smallest * (1.0 - 1e-6)),
                None
            );
            assert_eq!(smallest_singular_value_below(&j, 0.0), None);
            // The position rows alone: their own smallest singular value.
            let jp: SMatrix<f64, 3, 7> = j.fixed_rows::<3>(0).into_owned();
            let smallest_p = jp.svd(false, false).singular_values.min();
            let value = smallest_singular_value_below(&jp, 2.0 * smallest_p).unwrap();
            assert!((value - smallest_p).abs() < 1e-12, "{value} {smallest_p}");
        }
    }

    #[test]
    fn damped_inverse_stays_bounded_near_a_singularity() {
        let damping = Damping {
            threshold: 0.05,
            max: 0.1,
        };
        let mut last_norm = 0.0;
        for scale in [1e-2, 1e-4, 1e-6, 0.0] {
            let j = jacobian(scale);
            let dls = damped_inverse(&j, &damping).unwrap();
            let sigma_min = dls.sigma_min.expect("below the threshold");
            assert!(sigma_min < damping.threshold, "scale {scale}: {sigma_min}");
            // The eigenvalue of J Jᵀ is the square, exact to round-off of the matrix's entries.
            let svd_min = j.svd(false, false).singular_values.min();
            assert!(
                (sigma_min * sigma_min - svd_min * svd_min).abs() < 1e-13,
                "{sigma_min} {svd_min}"
            );
            let expected = damping.lambda_squared(sigma_min);
            assert_eq!(dls.lambda_squared, expected);
            assert!(expected > 0.0 && expected <= damping.max * damping.max);
            // Each singular value σ of J becomes σ / (σ² + λ²) in J#: at most 1 / (2 λ) for the
            // damped ones, 1 / σ for the others.
            let svd = j.svd(false, false);
            let lambda = expected.sqrt();
            let bound = svd
                .singular_values
                .iter()
                .map(|&s| s / (s * s + expected))
                .fold(0.0f64, f64::max);
            let norm = dls.inverse.svd(false, false).singular_values.max();
            assert!((norm - bound).abs() < 1e-9 * bound, "{norm} vs {bound}");
            assert!(norm <= (1.0 / (2.0 * lambda)).max(1.0 / damping.threshold) + 1e-9);
            last_norm = norm;
        }
        // The undamped pseudo-inverse of the singular J does not exist; the damped one is finite.
        assert!(last_norm.is_finite());
        assert!(
            damped_inverse(
                &jacobian(0.0),
                &Damping {
                    threshold: 0.0,
                    max: 0.0
                }
            )
            .is_none_or(|d| d.inverse.norm() > 1e8)
        );
    }

    #[test]
    fn the_minimum_jerk_path_has_the_derivatives_it_states() {
        let start = Pose::new(rotation_rpy([0.1, 0.2, -0.3]), Vec3::new(1.0, 0.5, -0.2));
        let target = Pose::new(rotation_rpy([0.5, -0.1, 0.2]), Vec3::new(1.3, 0.2, 0.1));
        let duration = 8.0;
        let path = MinimumJerk::new(start, target, duration);
        let h = 1e-5;
        for t in [0.3, 2.0, 4.0, 5.5, 7.9] {
            let (a, b, c) = (path.at(t - h), path.at(t), path.at(t + h));
            let v = (c.pose.translation - a.pose.translation) / (2.0 * h);
            assert!((v - b.linear_velocity).norm() < 1e-9, "t = {t}");
            // Angular velocity (world): log(R(t+h) R(t-h)ᵀ) / 2h.
            let w = log_so3(&(c.pose.rotation * a.pose.rotation.transpose())) / (2.0 * h);
            assert!(
                (w - b.angular_velocity).norm() < 1e-9,
                "t = {t}: {w} {}",
                b.angular_velocity
            );
        }
        // Ends: at the start at rest, at the target at rest.
        let begin = path.at(0.0);
        assert_eq!(begin.pose, start);
        assert_eq!(begin.linear_velocity, Vec3::zeros());
        let end = path.at(duration);
        assert_eq!(end.pose, target);
        assert_eq!(end.angular_velocity, Vec3::zeros());
        let nearly = path.at(duration - 1e-9);
        assert!((nearly.pose.translation - target.translation).norm() < 1e-12);
        assert!(task_error(&nearly.pose, &target).1.norm() < 1e-12);
        // The profile's own derivatives.
        for t in [0.5, 3.0, 6.0] {
            let (_, sd, sdd) = minimum_jerk_profile(t, duration);
            let (sm, sdm, _) = minimum_jerk_profile(t - h, duration);
            let (sp, sdp, _) = minimum_jerk_profile(t + h, duration);
            assert!((sd - (sp - sm) / (2.0 * h)).abs() < 1e-10);
            assert!((sdd - (sdp - sdm) / (2.0 * h)).abs() < 1e-10);
        }
        assert_eq!(minimum_jerk_profile(4.0, 8.0).0, 0.5);
    }

    /// A start pose, a target pose and a client that turns at about 2 deg/s about a centre 0.4 m
    /// from the target frame while drifting at about 1 cm/s.
    fn client_approach() -> (Pose, Pose, TargetMotion) {
        let start = Pose::new(rotation_rpy([0.1, 0.2, -0.3]), Vec3::new(1.0, 0.5, -0.2));
        let target = Pose::new(rotation_rpy([0.5, -0.1, 0.2]), Vec3::new(1.3, 0.2, 0.1));
        let motion = TargetMotion {
            velocity: Vec3::new(0.01, -0.005, 0.002),
            angular_velocity: Vec3::new(0.01, 0.03, -0.02),
            centre: Vec3::new(1.5, 0.4, -0.1),
        };
        (start, target, motion)
    }

    /// The twist `b` states is the central difference of the poses `a` and `c`, `h` either side
    /// of it, to 1e-9.
    fn assert_twist_is_the_derivative(
        a: &TaskReference, b: &TaskReference, c: &TaskReference, h: f64, at: &str,
    ) {
        let v = (c.pose.translation - a.pose.translation) / (2.0 * h);
        assert!(
            (v - b.linear_velocity).norm() < 1e-9,
            "{at}: {v} {}",
            b.linear_velocity
        );
        let w = log_so3(&(c.pose.rotation * a.pose.rotation.transpose())) / (2.0 * h);
        assert!(
            (w - b.angular_velocity).norm() < 1e-9,
            "{at}: {w} {}",
            b.angular_velocity
        );
    }

    #[test]
    fn a_path_to_a_moving_target_has_the_twist_it_states_and_ends_on_it() {
        // A client turning at 2 deg/s about an axis through its centre, 0.4 m from the target
        // frame, and drifting at 1 cm/s: the approach's stated twist is its pose's derivative
        // (central differences) before, at and after the end of the approach, the target's own
        // motion is a rigid one, and from T on the path is the target with its twist.
        let (start, target, motion) = client_approach();
        let duration = 8.0;
        let path = MinimumJerk::to_moving(start, target, motion, duration);
        let h = 1e-5;
        for t in [0.3, 2.0, 4.0, 7.9, 8.5, 12.0] {
            let (a, b, c) = (path.at(t - h), path.at(t), path.at(t + h));
            assert_twist_is_the_derivative(&a, &b, &c, h, &format!("t = {t}"));
            let (p, pv, pw) = motion.at(&target, t);
            // A point fixed on the client keeps its distance from the centre.
            let centre = motion.centre + motion.velocity * t;
            let arm = (target.translation - motion.centre).norm();
            assert!(((p.translation - centre).norm() - arm).abs() < 1e-14);
            assert_eq!(pw, motion.angular_velocity);
            if t >= duration {
                assert_eq!((b.pose, b.linear_velocity, b.angular_velocity), (p, pv, pw));
            }
        }
        assert_eq!(path.at(0.0).pose.translation, start.translation);
        assert!(task_error(&path.at(0.0).pose, &start).1.norm() < 1e-15);
        assert_eq!(path.at(0.0).linear_velocity, Vec3::zeros());
        assert_eq!(path.at(0.0).angular_velocity, Vec3::zeros());
        // A still target is the fixed-target path, bit for bit.
        let fixed = MinimumJerk::new(start, target, duration);
        let still = MinimumJerk::to_moving(start, target, TargetMotion::STILL, duration);
        for t in [0.0, 3.0, 8.0, 9.0] {
            assert_eq!(fixed.at(t), still.at(t));
        }
    }

    #[test]
    fn a_slowed_clock_gives_the_twist_of_the_path_it_makes() {
        // The approach on a clock that runs at the rate r from the path time c0 at t0,
        // clock(t) = c0 + r (t - t0), to a moving target: the pose at (t, clock(t)) moves with
        // the twist `at_rate(r)` states (central differences), for rates from stopped to full,
        // before and after the clock passes the approach's end; at r = 1 it is `at`.
        let (start, target, motion) = client_approach();
        let path = MinimumJerk::to_moving(start, target, motion, 8.0);
        let h = 1e-5;
        for (t0, c0) in [(3.0, 2.0), (6.5, 5.9), (11.0, 8.6)] {
            for r in [0.0, 0.3, 0.75, 1.0] {
                let clock = |t: f64| c0 + r * (t - t0);
                let at = |t: f64| path.at_clock(t, clock(t)).at_rate(r);
                let (a, b, c) = (at(t0 - h), at(t0), at(t0 + h));
                assert_twist_is_the_derivative(&a, &b, &c, h, &format!("t0 = {t0}, r = {r}"));
            }
        }
        // The progress part is the approach's alone: zero once the clock is past the end.
        let done = path.at_clock(9.0, 8.0);
        assert_eq!(done.progress_linear, Vec3::zeros());
        assert_eq!(done.at_rate(0.2), done.reference);
        for t in [0.0, 2.5, 7.99, 8.0, 10.0] {
            assert_eq!(path.at_clock(t, t).at_rate(1.0), path.at(t));
        }
    }

    #[test]
    fn the_stated_acceleration_is_the_rate_of_the_twist_on_a_clock_at_a_constant_rate() {
        // Central differences of the twist `at_rate(r)` states along clock(t) = c0 + r (t - t0),
        // to a moving and to a fixed target, before and after the approach's end.
        let (start, target, motion) = client_approach();
        for path in [
            MinimumJerk::to_moving(start, target, motion, 8.0),
            MinimumJerk::new(start, target, 8.0),
        ] {
            let h = 1e-5;
            for (t0, c0) in [(0.5, 0.0), (1.0, 1.0), (3.0, 2.0), (6.5, 5.9), (11.0, 8.6)] {
                for r in [0.0, 0.3, 1.0] {
                    let at = |t: f64| path.at_clock(t, c0 + r * (t - t0)).at_rate(r);
                    let (a, c) = (at(t0 - h), at(t0 + h));
                    let linear = (c.linear_velocity - a.linear_velocity) / (2.0 * h);
                    let angular = (c.angular_velocity - a.angular_velocity) / (2.0 * h);
                    let (gl, ga) = path.acceleration_at_clock(t0, c0, r);
                    let what = format!("t0 = {t0}, r = {r}, moving: {}", path.motion() == &motion);
                    // At the start (s = 0) the difference straddles the profile's jump in jerk,
                    // an O(h) error there.
                    let tolerance = if c0 == 0.0 { 1e-6 } else { 1e-8 };
                    assert!((gl - linear).norm() < tolerance, "{what}: {gl} {linear}");
                    assert!((ga - angular).norm() < tolerance, "{what}: {ga} {angular}");
                    if r == 1.0 && c0 > 0.0 && c0 < 8.0 {
                        assert!(gl.norm() > 1e-4 && ga.norm() > 1e-5, "{what}: {gl} {ga}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_task_command_makes_the_error_decay_at_its_gain() {
        // Move the frame with the commanded twist for a short time: each error shrinks by
        // (1 - k h) to first order.
        let reference = TaskReference {
            pose: Pose::new(rotation_rpy([0.2, 0.1, -0.4]), Vec3::new(0.5, 0.0, 0.2)),
            linear_velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
        };
        let pose = Pose::new(
            reference.pose.rotation * exp_so3(&Vec3::new(0.05, -0.02, 0.03)),
            Vec3::new(0.52, -0.01, 0.21),
        );
        let (kp, ko, h) = (2.0, 3.0, 1e-6);
        let xi = task_command::<6>(&reference, &pose, kp, ko);
        let v = Vec3::new(xi[0], xi[1], xi[2]);
        let w = Vec3::new(xi[3], xi[4], xi[5]);
        let moved = Pose::new(exp_so3(&(w * h)) * pose.rotation, pose.translation + v * h);
        let (e0p, e0o) = task_error(&pose, &reference.pose);
        let (e1p, e1o) = task_error(&moved, &reference.pose);
        assert!(((e1p - e0p) / h + e0p * kp).norm() < 1e-9);
        assert!(
            ((e1o - e0o) / h + e0o * ko).norm() < 1e-6,
            "{}",
            (e1o - e0o) / h
        );
        let xi3 = task_command::<3>(&reference, &pose, kp, ko);
        assert_eq!(xi3.as_slice(), &xi.as_slice()[..3]);
    }

    #[test]
    fn the_orientation_error_moves_as_its_rate_formula_says() {
        // R = R_d exp([e]x) with R_d and R turning at w_d and w (world): the error's rate is
        // edot = J_r(e)^-1 R^T (w - w_d), checked by central differences.
        use crate::spatial::chart::right_jacobian;
        let rd0 = rotation_rpy([0.3, -0.2, 0.8]);
        let r0 = rd0 * exp_so3(&Vec3::new(0.4, -0.3, 0.5));
        let (w_d, w) = (Vec3::new(0.2, -0.5, 0.1), Vec3::new(-0.3, 0.4, 0.7));
        let at = |t: f64| {
            let rd = exp_so3(&(w_d * t)) * rd0;
            let r = exp_so3(&(w * t)) * r0;
            task_error(&Pose::new(r, Vec3::zeros()), &Pose::new(rd, Vec3::zeros())).1
        };
        let h = 1e-6;
        let fd = (at(h) - at(-h)) / (2.0 * h);
        let e = at(0.0);
        let formula = right_jacobian(&e).try_inverse().unwrap() * r0.transpose() * (w - w_d);
        assert!((fd - formula).norm() < 1e-8, "{fd} vs {formula}");
    }
}
