//! Small functions that a sample of `cargo mutants` on this crate found unchecked, against
//! closed forms: `math::exp`, the quaternion of a rotation by more than 120° (where the trace
//! is negative and Shepperd's method takes its other branches), the rotation vector of a
//! quaternion of a tiny angle, the parallel-axis theorem of a spatial inertia; then Rodrigues'
//! rotation, roll-pitch-yaw, principal rotation vectors for either quaternion sign, and spatial
//! inertias adding as bodies do.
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

/// Rodrigues' formula written out: `R = I + sin a K + (1 - cos a) K²`, `K` the cross-product
/// matrix of the unit axis `u`.
fn rodrigues(u: &Vec3, a: f64) -> Mat3 {
    let k = Mat3::new(0.0, -u[2], u[1], u[2], 0.0, -u[0], -u[1], u[0], 0.0);
    Mat3::identity() + a.sin() * k + (1.0 - a.cos()) * k * k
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
    for axis in [[4.0, 1.0, 2.0], [1.0, 2.0, 2.0], [2.0, 1.0, 4.0]] {
        let u = Vec3::from(axis).normalize();
        let a = 3.0f64;
        let r = rodrigues(&u, a);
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

/// `|a - b|` entry by entry, at most `tol`.
fn near(a: &Mat3, b: &Mat3, tol: f64) -> bool {
    (a - b).amax() <= tol
}

#[test]
fn rodrigues_rotation_about_an_axis_is_the_right_hand_rotation() {
    use spacearm_model::spatial::algebra::rotation_about;
    for (k, axis) in [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
    ]
    .iter()
    .enumerate()
    {
        for a in [0.3, std::f64::consts::FRAC_PI_2, 2.5, -1.1] {
            assert!(
                near(&rotation_about(axis, a), &about(k, a), 1e-15),
                "about axis {k} by {a}"
            );
        }
    }
    // A general unit axis: the axis is fixed, a perpendicular vector turns by the angle.
    let u = Vec3::new(2.0, -1.0, 2.0) / 3.0;
    let r = rotation_about(&u, 0.8);
    assert!((r * u - u).amax() <= 1e-15);
    let p = Vec3::new(1.0, 2.0, 0.0) / 5f64.sqrt(); // p · u = 0
    let turned = r * p;
    assert!((turned.dot(&p) - 0.8f64.cos()).abs() <= 1e-15);
    // Right-handed: p turns towards u × p.
    assert!((turned.dot(&u.cross(&p)) - 0.8f64.sin()).abs() <= 1e-15);
}

#[test]
fn roll_pitch_yaw_is_rz_ry_rx_and_the_origin_keeps_it() {
    use spacearm_model::spatial::Pose;
    use spacearm_model::spatial::algebra::rotation_rpy;
    let (roll, pitch, yaw) = (0.4, -0.9, 2.1);
    let want = about(2, yaw) * about(1, pitch) * about(0, roll);
    assert!(near(&rotation_rpy([roll, pitch, yaw]), &want, 1e-15));
    // Roll first: y turns to z under roll = 90°, then z to x under pitch = 90°.
    let r = rotation_rpy([
        std::f64::consts::FRAC_PI_2,
        std::f64::consts::FRAC_PI_2,
        0.0,
    ]);
    assert!((r * Vec3::new(0.0, 1.0, 0.0) - Vec3::new(1.0, 0.0, 0.0)).amax() <= 1e-15);
    let pose = Pose::from_xyz_rpy([0.3, -1.2, 0.7], [roll, pitch, yaw]);
    assert_eq!(pose.translation, Vec3::new(0.3, -1.2, 0.7));
    assert!(near(&pose.rotation, &want, 1e-15));
}

#[test]
fn rotation_vectors_are_principal_for_either_quaternion_sign() {
    use spacearm_model::spatial::chart::{exp_so3, log_so3};
    // The quaternion of 0.6 rad about u = (2, -1, 2)/3 and its negative (the same rotation).
    let u = Vec3::new(2.0, -1.0, 2.0) / 3.0;
    let (s, c) = 0.3f64.sin_cos();
    for q in [
        [c, s * u[0], s * u[1], s * u[2]],
        [-c, -s * u[0], -s * u[1], -s * u[2]],
    ] {
        let theta = log_quaternion(&q);
        assert!((theta - u * 0.6).amax() <= 1e-15, "{q:?}: {theta}");
    }
    // log and exp invert each other below pi.
    let theta = Vec3::new(0.5, -1.2, 0.9);
    assert!((log_so3(&exp_so3(&theta)) - theta).amax() <= 1e-14);
    assert!(near(
        &exp_so3(&theta),
        &spacearm_model::spatial::algebra::rotation_about(&theta.normalize(), theta.norm()),
        1e-15
    ));
}

#[test]
fn inertias_add_as_bodies_do_and_a_massless_one_has_no_velocity() {
    use spacearm_model::spatial::{Force, rigid_inertia};
    // Two small balls: 2 kg at (1, 0, 0) and 1 kg at (0, 2, 0), each 0.1 kg·m² about its CoM.
    let zero = Mat3::zeros();
    let ball = Mat3::identity() * 0.1;
    let a = rigid_inertia(2.0, Vec3::new(1.0, 0.0, 0.0), ball).unwrap();
    let b = rigid_inertia(1.0, Vec3::new(0.0, 2.0, 0.0), ball).unwrap();
    let sum = a + b;
    assert_eq!(sum.mass, 3.0);
    assert!((sum.com() - Vec3::new(2.0 / 3.0, 2.0 / 3.0, 0.0)).amax() <= 1e-15);
    // About the origin: the sum of I_c + m (|c|² 1 - c cᵀ), written out.
    let want = Mat3::new(4.2, 0.0, 0.0, 0.0, 2.2, 0.0, 0.0, 0.0, 6.2);
    assert!(near(&sum.rotational, &want, 1e-14), "{}", sum.rotational);
    // A massless inertia: its CoM is the origin and no twist carries a momentum.
    let massless = rigid_inertia(0.0, Vec3::zeros(), zero).unwrap_or(SpatialInertia::ZERO);
    assert_eq!(massless.com(), Vec3::zeros());
    let f = Force::new(Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
    assert!(SpatialInertia::ZERO.solve(&f).is_none());
    let nan = SpatialInertia {
        mass: f64::NAN,
        ..sum
    };
    assert!(nan.solve(&f).is_none());
    // A negative mass is refused even when the rest would factor.
    let negative = SpatialInertia {
        mass: -2.0,
        first_moment: Vec3::zeros(),
        rotational: Mat3::identity(),
    };
    assert!(negative.solve(&f).is_none());
    // A proper body: solve inverts the inertia.
    let body = rigid_inertia(2.0, Vec3::new(0.1, 0.2, 0.3), Mat3::identity() * 0.5).unwrap();
    let v = body.solve(&f).unwrap();
    let back = body.matrix()
        * nalgebra::Vector6::new(
            v.angular[0],
            v.angular[1],
            v.angular[2],
            v.linear[0],
            v.linear[1],
            v.linear[2],
        );
    for i in 0..3 {
        assert!((back[i] - f.angular[i]).abs() <= 1e-14);
        assert!((back[i + 3] - f.linear[i]).abs() <= 1e-14);
    }
}

#[test]
fn attitude_errors_are_rotation_vectors_relative_to_the_reference() {
    use spacearm_model::spatial::chart::{attitude_error, attitude_from_error};
    // Reference: 0.5 rad about x. Orientation: the reference, then 0.6 rad about u (in the base
    // frame), so the error is 0.6 u; its quaternion is the product, written out.
    let (sr, cr) = 0.25f64.sin_cos();
    let reference = [cr, sr, 0.0, 0.0];
    let u = Vec3::new(2.0, -1.0, 2.0) / 3.0;
    let (s, c) = 0.3f64.sin_cos();
    let e = [c, s * u[0], s * u[1], s * u[2]];
    // Hamilton product reference * e.
    let orientation = [
        reference[0] * e[0] - reference[1] * e[1],
        reference[0] * e[1] + reference[1] * e[0],
        reference[0] * e[2] - reference[1] * e[3],
        reference[0] * e[3] + reference[1] * e[2],
    ];
    let theta = attitude_error(&reference, &orientation);
    assert!((theta - u * 0.6).amax() <= 1e-15, "{theta}");
    let back = attitude_from_error(&reference, &(u * 0.6));
    let sign = if back[0] * orientation[0] < 0.0 {
        -1.0
    } else {
        1.0
    };
    for i in 0..4 {
        assert!((back[i] * sign - orientation[i]).abs() <= 1e-15, "{back:?}");
    }
}

#[test]
fn a_quaternion_is_normalised_before_it_becomes_a_rotation() {
    use spacearm_model::spatial::quaternion_to_rotation;
    // 0.8 rad about x, scaled by 3: still the rotation about x by 0.8.
    let (s, c) = 0.4f64.sin_cos();
    let r = quaternion_to_rotation(&[3.0 * c, 3.0 * s, 0.0, 0.0]);
    assert!(near(&r, &about(0, 0.8), 1e-15), "{r}");
    // And normalising divides by the Euclidean norm: (3, 1.5, 2.5, 5) / sqrt(42.5). No entry is
    // 1 or 2, where x * x equals x / x or x + x.
    let n = spacearm_model::spatial::normalize_quaternion(&[3.0, 1.5, 2.5, 5.0]);
    let norm = 42.5f64.sqrt();
    for (got, want) in n.iter().zip([3.0, 1.5, 2.5, 5.0]) {
        assert!((got - want / norm).abs() <= 1e-16, "{n:?}");
    }
}

#[test]
fn quaternions_within_a_micro_radian_of_half_a_turn_stay_accurate() {
    // At pi - 1e-6 the trace is -1 + 1e-12: the trace branch would divide by sqrt(1 + trace),
    // known only to about 1e-4 relative. Shepperd's choice of the largest diagonal entry keeps
    // the quaternion exact to round-off; each axis below has a different largest entry and a
    // zero component, so that choosing by the trace anywhere shows.
    let a = std::f64::consts::PI - 1e-6;
    for axis in [[0.0, 0.6, 0.8], [0.6, 0.8, 0.0], [0.8, 0.0, 0.6]] {
        let u = Vec3::from(axis);
        let r = rodrigues(&u, a);
        let q = rotation_to_quaternion(&r);
        let h = (a / 2.0).sin();
        let expected = [(a / 2.0).cos(), h * u[0], h * u[1], h * u[2]];
        for (got, want) in q.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "axis {axis:?}: {q:?}");
        }
    }
}

#[test]
fn joints_move_their_child_frame_about_or_along_the_axis() {
    use spacearm_model::spatial::{Joint, JointKind};
    let axis = Vec3::new(0.0, 0.6, 0.8);
    let revolute = Joint {
        kind: JointKind::Revolute,
        axis,
    };
    let s = revolute.motion_subspace();
    assert_eq!((s.angular, s.linear), (axis, Vec3::zeros()));
    let moved = revolute.displacement(0.9);
    assert!(near(&moved.rotation, &rodrigues(&axis, 0.9), 1e-15));
    assert_eq!(moved.translation, Vec3::zeros());
    let prismatic = Joint {
        kind: JointKind::Prismatic,
        axis,
    };
    let s = prismatic.motion_subspace();
    assert_eq!((s.angular, s.linear), (Vec3::zeros(), axis));
    let moved = prismatic.displacement(-0.5);
    assert_eq!(moved.rotation, Mat3::identity());
    assert!((moved.translation - Vec3::new(0.0, -0.3, -0.4)).amax() <= 1e-16);
}
