//! Unit quaternions for the base attitude: conversions, the kinematic rate
//! `Q̇ = ½ Q ⊗ (0, ω)` with `ω` in the base frame, and one RK4 step of the attitude alone for a
//! known angular velocity (docs/SPEC.md §7).

use super::algebra::{Mat3, Vec3};

/// A unit quaternion `(w, x, y, z)`, scalar first.
pub type Quat = [f64; 4];

/// The rotation matrix of `Q / |Q|` (maps base coordinates to world coordinates).
pub fn quaternion_to_rotation(q: &Quat) -> Mat3 {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let s = 2.0 / n2;
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    Mat3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        1.0 - s * (x * x + y * y),
    )
}

/// A unit quaternion for a rotation matrix (Shepperd's method), with `w >= 0`.
pub fn rotation_to_quaternion(r: &Mat3) -> Quat {
    let t = r.trace();
    let q = if t > r[(0, 0)] && t > r[(1, 1)] && t > r[(2, 2)] {
        let s = 2.0 * crate::math::sqrt(1.0 + t);
        [
            0.25 * s,
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        ]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = 2.0 * crate::math::sqrt(1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]);
        [
            (r[(2, 1)] - r[(1, 2)]) / s,
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
        ]
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = 2.0 * crate::math::sqrt(1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)]);
        [
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
        ]
    } else {
        let s = 2.0 * crate::math::sqrt(1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)]);
        [
            (r[(1, 0)] - r[(0, 1)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
        ]
    };
    if q[0] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// The quaternion rate `½ Q ⊗ (0, ω)` for a body-frame angular velocity `ω` (rad/s).
#[inline]
pub fn quaternion_rate(q: &Quat, w: &Vec3) -> Quat {
    [
        0.5 * (-q[1] * w.x - q[2] * w.y - q[3] * w.z),
        0.5 * (q[0] * w.x + q[2] * w.z - q[3] * w.y),
        0.5 * (q[0] * w.y + q[3] * w.x - q[1] * w.z),
        0.5 * (q[0] * w.z + q[1] * w.y - q[2] * w.x),
    ]
}

/// `Q / |Q|`.
#[inline]
pub fn normalize_quaternion(q: &Quat) -> Quat {
    let n = crate::math::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// One classical RK4 step of length `h` (s) of the attitude alone, `Q̇ = ½ Q ⊗ (0, ω(t))`, for a
/// base-frame angular velocity (rad/s) known at the step's start, midpoint and end
/// (`omega = [ω(t), ω(t + h/2), ω(t + h)]`; the two middle stages share the midpoint's), then
/// renormalised. The free-floating base's attitude is integrated this way between control
/// samples (docs/SPEC.md §7.7): its rate is a function of the joint motion, not of the attitude.
pub fn attitude_step(q: &Quat, omega: &[Vec3; 3], h: f64) -> Quat {
    let add = |a: &Quat, k: &Quat, s: f64| {
        [
            a[0] + s * k[0],
            a[1] + s * k[1],
            a[2] + s * k[2],
            a[3] + s * k[3],
        ]
    };
    let k1 = quaternion_rate(q, &omega[0]);
    let k2 = quaternion_rate(&add(q, &k1, 0.5 * h), &omega[1]);
    let k3 = quaternion_rate(&add(q, &k2, 0.5 * h), &omega[1]);
    let k4 = quaternion_rate(&add(q, &k3, h), &omega[2]);
    let mut next = *q;
    for i in 0..4 {
        next[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    normalize_quaternion(&next)
}
