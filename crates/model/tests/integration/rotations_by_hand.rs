//! Small functions that a sample of `cargo mutants` on this crate found unchecked, against
//! closed forms: `math::exp`, the quaternion of a rotation by more than 120° (where the trace
//! is negative and Shepperd's method takes its other branches), the rotation vector of a
//! quaternion of a tiny angle, and the parallel-axis theorem of a spatial inertia.
//!
//! A rotation by `a` about the unit axis `u` has the quaternion `(cos(a/2), sin(a/2) u)`
//! (scalar first) and the rotation vector `a u`.

use spacearm_model::math;
use spacearm_model::spatial::chart::log_quaternion;
use spacearm_model::spatial::{Mat3, SpatialInertia, Vec3, rotation_to_quaternion};

#[test]
fn exp_is_e_to_the_x() {
    assert!((math::exp(1.0) - std::f64::consts::E).abs() < 1e-15);
    assert!((math::exp(-2.0) - 1.0 / (std::f64::consts::E * std::f64::consts::E)).abs() < 1e-16);
}

/// The rotation matrix by `a` about axis `k` (0 = x, 1 = y, 2 = z), written out.
fn about(k: usize, a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    match k {
        0 => Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        1 => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        _ => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

#[test]
fn quaternions_of_large_rotations_about_each_axis() {
    // 2.5 rad (143°): trace = 1 + 2 cos 2.5 < 0, so the largest diagonal entry (the axis's, 1)
    // picks the branch; and a tilted axis at 3 rad for a mixed case.
    for k in 0..3 {
        for a in [2.5, -2.9, 0.7] {
            let q = rotation_to_quaternion(&about(k, a));
            let mut expected = [(a / 2.0).cos(), 0.0, 0.0, 0.0];
            expected[k + 1] = (a / 2.0).sin();
            for (got, want) in q.iter().zip(expected) {
                assert!((got - want).abs() < 1e-14, "axis {k}, angle {a}: {q:?}");
            }
        }
    }
    // Tilted axes, angle 3 rad, each with a different largest diagonal entry (x, y, then z
    // dominant), so that every branch also sees non-zero off-diagonal sums.
    // Rodrigues: R = I + sin a K + (1 - cos a) K^2, K the cross-product matrix of u.
    for axis in [[4.0, 1.0, 2.0], [1.0, 2.0, 2.0], [2.0, 1.0, 4.0]] {
        let u = Vec3::from(axis).normalize();
        let a = 3.0f64;
        let k = Mat3::new(0.0, -u[2], u[1], u[2], 0.0, -u[0], -u[1], u[0], 0.0);
        let r = Mat3::identity() + a.sin() * k + (1.0 - a.cos()) * k * k;
        let q = rotation_to_quaternion(&r);
        let h = (a / 2.0).sin();
        let expected = [(a / 2.0).cos(), h * u[0], h * u[1], h * u[2]];
        for (got, want) in q.iter().zip(expected) {
            assert!((got - want).abs() < 1e-14, "axis {axis:?}: {q:?}");
        }
    }
}

#[test]
fn rotation_vector_of_a_tiny_rotation() {
    // a = 1e-13 rad about (0, 0.6, 0.8): the series branch, theta = a u.
    let a = 1e-13;
    let u = [0.0, 0.6, 0.8];
    let q = [
        (a / 2.0f64).cos(),
        0.0,
        u[1] * (a / 2.0f64).sin(),
        u[2] * (a / 2.0f64).sin(),
    ];
    let theta = log_quaternion(&q);
    for i in 0..3 {
        assert!((theta[i] - a * u[i]).abs() < 1e-26, "{theta:?}");
    }
    // The other sign of the same attitude gives the same vector.
    let minus = [-q[0], -q[1], -q[2], -q[3]];
    assert_eq!(log_quaternion(&minus), theta);
}

#[test]
fn spatial_inertia_shifts_by_the_parallel_axis_theorem() {
    // m = 2 kg at c = (0.3, -0.1, 0.2) m: h = m c = (0.6, -0.2, 0.4);
    // I_o = I_c + m (|c|^2 1 - c c^T), |c|^2 = 0.14.
    let (m, c) = (2.0, Vec3::new(0.3, -0.1, 0.2));
    let ic = Mat3::new(0.5, 0.01, 0.0, 0.01, 0.4, 0.02, 0.0, 0.02, 0.3);
    let si = SpatialInertia::from_mass_com_inertia(m, c, ic);
    assert_eq!(si.mass, 2.0);
    assert!((si.first_moment - Vec3::new(0.6, -0.2, 0.4)).amax() < 1e-15);
    let expected = ic
        + 2.0
            * Mat3::new(
                0.14 - 0.09,
                0.03,
                -0.06,
                0.03,
                0.14 - 0.01,
                0.02,
                -0.06,
                0.02,
                0.14 - 0.04,
            );
    assert!(
        (si.rotational - expected).amax() < 1e-15,
        "{}",
        si.rotational
    );
}
