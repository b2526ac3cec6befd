//! Models for the unit tests of the algorithms.

use super::algebra::{Mat3, Pose, Vec3, rotation_rpy};
use super::model::{JointKind, SpatialModel, rigid_inertia};

/// A small tree: base, a two-link arm and a one-link branch, one joint prismatic.
pub(crate) fn tree() -> SpatialModel {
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
