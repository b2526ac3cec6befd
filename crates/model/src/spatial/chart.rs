//! The attitude chart of the attitude-controlled mode: the **rotation vector** (exponential
//! coordinates) of the base attitude relative to a reference attitude,
//! `R = R_ref exp([θ]×)` (`θ` in rad, in the base frame).
//!
//! Why this chart: it is defined and smooth for every attitude error up to 180° (uniquely,
//! `|θ| ≤ π`) and its rate map stays invertible up to `|θ| < 2π`; for a rotation about one fixed
//! axis it is exactly the rotation angle along that axis (`θ = ψ e_z` for a yaw `ψ`), so the
//! planar robot's base angle `q0` is a chart coordinate and docs/SPEC.md §1's model is reproduced
//! exactly. (Modified Rodrigues parameters would also reach 180° but measure a yaw as
//! `4 tan(ψ/4)`, which would change `D`.)
//!
//! Rates: `ω = J_r(θ) θ̇` with the right Jacobian of SO(3),
//! `J_r(θ) = 1 - a(t) [θ]× + b(t) [θ]×²`, `t = |θ|`, `a = (1 - cos t)/t²`, `b = (t - sin t)/t³`.

use super::algebra::{Mat3, Vec3, skew};
use super::quaternion::{Quat, quaternion_to_rotation, rotation_to_quaternion};
use crate::math;

/// Below this angle the chart's scalar functions are evaluated by their Taylor series.
const SERIES_BELOW: f64 = 0.5;

/// `(sin t / t, a(t), b(t), a'(t)/t, b'(t)/t)` for `t = |θ|`, accurate near 0.
fn chart_scalars(t: f64) -> [f64; 5] {
    if t < SERIES_BELOW {
        // Alternating series in t^{2m}: sin t/t = Σ (-1)^m t^{2m}/(2m+1)!,
        // a = Σ (-1)^m t^{2m}/(2m+2)!, b = Σ (-1)^m t^{2m}/(2m+3)!, and term by term
        // a'/t = Σ (-1)^{m+1} (2m+2) t^{2m}/(2m+4)!, b'/t = Σ (-1)^{m+1} (2m+2) t^{2m}/(2m+5)!.
        // Ten terms leave less than t^20/20! < 1e-24 for t < 0.5.
        let t2 = t * t;
        let mut fact = [1.0f64; 26];
        for n in 1..26 {
            fact[n] = fact[n - 1] * n as f64;
        }
        let (mut sinc, mut a, mut b, mut a1, mut b1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut pw = 1.0;
        let mut sign = 1.0;
        for m in 0..10 {
            let k = 2 * m;
            sinc += sign * pw / fact[k + 1];
            a += sign * pw / fact[k + 2];
            b += sign * pw / fact[k + 3];
            a1 -= sign * (k + 2) as f64 * pw / fact[k + 4];
            b1 -= sign * (k + 2) as f64 * pw / fact[k + 5];
            pw *= t2;
            sign = -sign;
        }
        [sinc, a, b, a1, b1]
    } else {
        let (s, c) = math::sin_cos(t);
        let t2 = t * t;
        let a = (1.0 - c) / t2;
        let b = (t - s) / (t2 * t);
        let a1 = (t * s - 2.0 * (1.0 - c)) / (t2 * t2);
        let b1 = (t * (1.0 - c) - 3.0 * (t - s)) / (t2 * t2 * t);
        [s / t, a, b, a1, b1]
    }
}

/// `exp([θ]×)`, the rotation by `|θ|` about `θ/|θ|`.
pub fn exp_so3(theta: &Vec3) -> Mat3 {
    let [sinc, a, ..] = chart_scalars(theta.norm());
    let k = skew(theta);
    Mat3::identity() + k * sinc + k * k * a
}

/// The principal rotation vector of `r` (`|θ| ≤ π`): `exp([θ]×) = r`.
pub fn log_so3(r: &Mat3) -> Vec3 {
    log_quaternion(&rotation_to_quaternion(r))
}

/// The principal rotation vector of the unit quaternion `q` (either sign).
pub fn log_quaternion(q: &Quat) -> Vec3 {
    let (w, v) = if q[0] < 0.0 {
        (-q[0], Vec3::new(-q[1], -q[2], -q[3]))
    } else {
        (q[0], Vec3::new(q[1], q[2], q[3]))
    };
    let s = v.norm();
    if s < 1e-12 {
        // θ = 2 atan2(s, w) v/s = (2/w)(1 - s²/(3w²) + …) v.
        v * (2.0 / w)
    } else {
        v * (2.0 * math::atan2(s, w) / s)
    }
}

/// The right Jacobian `J_r(θ)`: the body angular velocity is `ω = J_r(θ) θ̇`.
pub fn right_jacobian(theta: &Vec3) -> Mat3 {
    let [_, a, b, ..] = chart_scalars(theta.norm());
    let k = skew(theta);
    Mat3::identity() - k * a + k * k * b
}

/// `∂J_r/∂θ_j` (for the Christoffel form of the chart's inertia matrix).
pub fn right_jacobian_derivative(theta: &Vec3, j: usize) -> Mat3 {
    let [_, a, b, a1, b1] = chart_scalars(theta.norm());
    let k = skew(theta);
    let mut e = Vec3::zeros();
    e[j] = 1.0;
    let ej = skew(&e);
    // ∂a/∂θ_j = a'(t) θ_j / t = a1 θ_j, likewise b.
    -k * (a1 * theta[j]) - ej * a + k * k * (b1 * theta[j]) + (ej * k + k * ej) * b
}

/// The chart coordinates of attitude `orientation` relative to `reference` (both world-from-base
/// quaternions): `θ = log(R_refᵀ R)`.
pub fn attitude_error(reference: &Quat, orientation: &Quat) -> Vec3 {
    let r = quaternion_to_rotation(reference).transpose() * quaternion_to_rotation(orientation);
    log_so3(&r)
}

/// The attitude `R_ref exp([θ]×)` as a world-from-base quaternion.
pub fn attitude_from_error(reference: &Quat, theta: &Vec3) -> Quat {
    rotation_to_quaternion(&(quaternion_to_rotation(reference) * exp_so3(theta)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_and_closed_forms_agree_at_the_switch() {
        let lo = chart_scalars(f64::from_bits(SERIES_BELOW.to_bits() - 1));
        let hi = chart_scalars(SERIES_BELOW);
        for (x, y) in lo.iter().zip(hi.iter()) {
            assert!((x - y).abs() < 1e-14, "{lo:?} {hi:?}");
        }
        let z = chart_scalars(0.0);
        assert_eq!(z, [1.0, 0.5, 1.0 / 6.0, -1.0 / 12.0, -1.0 / 60.0]);
    }

    #[test]
    fn exp_log_and_jacobian() {
        for theta in [
            Vec3::new(0.3, -0.2, 0.9),
            Vec3::new(1e-9, 2e-9, 0.0),
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::new(0.1, 0.2, 0.3),
        ] {
            let r = exp_so3(&theta);
            assert!((log_so3(&r) - theta).norm() < 1e-12);
            // ω = J_r θ̇ from [ω]× = Rᵀ Ṙ by central differences.
            let thetadot = Vec3::new(0.7, -0.4, 0.25);
            let h = 1e-6;
            let rdot =
                (exp_so3(&(theta + thetadot * h)) - exp_so3(&(theta - thetadot * h))) / (2.0 * h);
            let w = r.transpose() * rdot;
            let w = Vec3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            assert!((right_jacobian(&theta) * thetadot - w).norm() < 1e-9);
            for j in 0..3 {
                let mut e = Vec3::zeros();
                e[j] = h;
                let fd = (right_jacobian(&(theta + e)) - right_jacobian(&(theta - e))) / (2.0 * h);
                assert!((right_jacobian_derivative(&theta, j) - fd).norm() < 1e-8);
            }
        }
        // Planar: θ = ψ e_z maps a yaw rate to itself.
        let j = right_jacobian(&Vec3::new(0.0, 0.0, 2.0));
        assert!((j * Vec3::z() - Vec3::z()).norm() < 1e-15);
    }
}
