//! End-effector tasks (docs/SPEC.md §7.9): the task error of a frame against a desired pose, the
//! damped-least-squares inverse of a task Jacobian with damping that grows near singularities,
//! the closed-loop task command of a resolved-rate layer and the minimum-jerk reference from a
//! start pose to a fixed target. `no_std`, no allocation; the task has `M = 3` rows (position
//! only) or `M = 6` (full pose: linear then angular, world axes, as the generalized Jacobian).

use nalgebra::{SMatrix, SVector};

use super::algebra::{Mat3, Pose, Vec3};
use super::chart::{exp_so3, log_so3};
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
/// value of `J` and the damping it was built with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedInverse<const M: usize, const N: usize> {
    /// `J#` (n × m).
    pub inverse: SMatrix<f64, N, M>,
    /// The smallest singular value of `J`, `sqrt(λ_min(J Jᵀ))`.
    pub sigma_min: f64,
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

/// The damped-least-squares inverse of the task Jacobian `j` (m × n, `m` from 1 to 6) with the
/// damping `damping`; `None` when `m` is out of range or `J Jᵀ + λ² I` is not positive definite
/// (a singular `J` with no damping).
pub fn damped_inverse<const M: usize, const N: usize>(
    j: &SMatrix<f64, M, N>, damping: &Damping,
) -> Option<DampedInverse<M, N>> {
    let mut a = j * j.transpose();
    let sigma_min = math::sqrt(smallest_eigenvalue(&a)?.max(0.0));
    let lambda_squared = damping.lambda_squared(sigma_min);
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

/// A desired frame motion at one time: pose, twist and acceleration (world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference {
    /// Desired pose `(p_d, R_d)`.
    pub pose: Pose,
    /// Desired linear velocity `v_d` of the frame origin (m/s).
    pub linear_velocity: Vec3,
    /// Desired angular velocity `w_d` (rad/s).
    pub angular_velocity: Vec3,
    /// Desired linear acceleration `a_d` (m/s²).
    pub linear_acceleration: Vec3,
    /// Desired angular acceleration `alpha_d` (rad/s²).
    pub angular_acceleration: Vec3,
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

/// A minimum-jerk path from a start pose to a fixed target over `duration` seconds: the position
/// along the straight line, `p_d = p_0 + s (p_T - p_0)`, and the attitude about the fixed axis of
/// `φ = log(R_0ᵀ R_T)`, `R_d = R_0 exp(s [φ]×)`, so `w_d = ṡ R_0 φ` and `alpha_d = s̈ R_0 φ`
/// (the axis `R_0 φ` is fixed in the world). At rest at both ends; the target from `T` on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinimumJerk {
    start: Pose,
    target: Pose,
    /// `φ = log(R_0ᵀ R_T)` (start-frame axes).
    turn: Vec3,
    duration: f64,
}

impl MinimumJerk {
    /// The path from `start` to `target` in `duration` seconds (positive).
    pub fn new(start: Pose, target: Pose, duration: f64) -> Self {
        Self {
            start,
            target,
            turn: log_so3(&(start.rotation.transpose() * target.rotation)),
            duration,
        }
    }

    /// The start pose.
    pub fn start(&self) -> &Pose {
        &self.start
    }

    /// The target pose.
    pub fn target(&self) -> &Pose {
        &self.target
    }

    /// The desired pose, twist and acceleration at time `t` (s).
    pub fn at(&self, t: f64) -> TaskReference {
        let (s, sd, sdd) = minimum_jerk_profile(t, self.duration);
        let dp = self.target.translation - self.start.translation;
        let axis = self.start.rotation * self.turn;
        let (translation, rotation): (Vec3, Mat3) = if t >= self.duration {
            (self.target.translation, self.target.rotation)
        } else {
            (
                self.start.translation + dp * s,
                self.start.rotation * exp_so3(&(self.turn * s)),
            )
        };
        TaskReference {
            pose: Pose::new(rotation, translation),
            linear_velocity: dp * sd,
            angular_velocity: axis * sd,
            linear_acceleration: dp * sdd,
            angular_acceleration: axis * sdd,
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
        assert!(dls.sigma_min > damping.threshold);
        assert_eq!(dls.lambda_squared, 0.0);
        let svd = j.svd(false, false);
        let smallest = svd.singular_values.min();
        assert!(
            (dls.sigma_min - smallest).abs() < 1e-12,
            "{} {smallest}",
            dls.sigma_min
        );
        let pinv = j.pseudo_inverse(1e-12).unwrap();
        assert!((dls.inverse - pinv).norm() < 1e-12 * pinv.norm());
        assert!((j * dls.inverse - SMatrix::<f64, 6, 6>::identity()).norm() < 1e-12);
        // Position rows only.
        let jp: SMatrix<f64, 3, 7> = j.fixed_rows::<3>(0).into_owned();
        let dls3 = damped_inverse(&jp, &damping).unwrap();
        assert!((dls3.inverse - jp.pseudo_inverse(1e-12).unwrap()).norm() < 1e-12);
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
            assert!(
                dls.sigma_min < damping.threshold,
                "scale {scale}: {}",
                dls.sigma_min
            );
            let expected = damping.lambda_squared(dls.sigma_min);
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
            let acc = (c.linear_velocity - a.linear_velocity) / (2.0 * h);
            assert!((acc - b.linear_acceleration).norm() < 1e-8, "t = {t}");
            // Angular velocity (world): log(R(t+h) R(t-h)ᵀ) / 2h.
            let w = log_so3(&(c.pose.rotation * a.pose.rotation.transpose())) / (2.0 * h);
            assert!(
                (w - b.angular_velocity).norm() < 1e-9,
                "t = {t}: {w} {}",
                b.angular_velocity
            );
            let alpha = (c.angular_velocity - a.angular_velocity) / (2.0 * h);
            assert!((alpha - b.angular_acceleration).norm() < 1e-8, "t = {t}");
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

    #[test]
    fn the_task_command_makes_the_error_decay_at_its_gain() {
        // Move the frame with the commanded twist for a short time: each error shrinks by
        // (1 - k h) to first order.
        let reference = TaskReference {
            pose: Pose::new(rotation_rpy([0.2, 0.1, -0.4]), Vec3::new(0.5, 0.0, 0.2)),
            linear_velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            linear_acceleration: Vec3::zeros(),
            angular_acceleration: Vec3::zeros(),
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
