//! What `SpatialData` holds after each pass, on the paper robot built in 3D, against hand
//! kinematics and statics: body poses after `kinematics`, the system's composite inertia after
//! `crba`, and `rnea`'s generalized forces as the inertia matrix times a unit acceleration.
//!
//! The robot (docs/SPEC.md §1): a 40 kg base, joint 1 at 1 m on its x axis, two 1 m links of
//! 4 kg and 3 kg with their CoMs at 0.5 m, every joint axis z.

use crate::spatial_support::paper_model;
use spacearm_model::spatial::{Mat3, Motion, SpatialData, Vec3, crba, kinematics, rnea};

fn rz(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

#[test]
fn body_poses_follow_the_joint_angles() {
    let model = paper_model();
    let mut data = SpatialData::new();
    let (q1, q2) = (0.7, -1.9);
    kinematics(&model, &mut data, &[q1, q2]);
    let base = data.body_pose(0);
    assert_eq!(base.rotation, Mat3::identity());
    assert_eq!(base.translation, Vec3::zeros());
    let link1 = data.body_pose(1);
    assert!((link1.rotation - rz(q1)).amax() <= 1e-15);
    assert!((link1.translation - Vec3::new(1.0, 0.0, 0.0)).amax() <= 1e-15);
    let link2 = data.body_pose(2);
    assert!((link2.rotation - rz(q1 + q2)).amax() <= 1e-15);
    let joint2 = Vec3::new(1.0 + q1.cos(), q1.sin(), 0.0);
    assert!((link2.translation - joint2).amax() <= 1e-15);
}

#[test]
fn the_system_inertia_is_the_whole_robot_about_the_base_origin() {
    let model = paper_model();
    let mut data = SpatialData::new();
    kinematics(&model, &mut data, &[0.0, 0.0]);
    crba(&model, &mut data);
    let system = data.system_inertia();
    assert!((system.mass - 47.0).abs() <= 1e-13);
    // Stretched along x: CoMs at 0, 1.5 and 2.5 m.
    let com = (4.0 * 1.5 + 3.0 * 2.5) / 47.0;
    assert!((system.com() - Vec3::new(com, 0.0, 0.0)).amax() <= 1e-15);
    // About z through the base origin: 16.67 + (1.5 + 4 * 1.5²) + (1.5 + 3 * 2.5²).
    let izz = 16.67 + 1.5 + 4.0 * 2.25 + 1.5 + 3.0 * 6.25;
    assert!((system.rotational[(2, 2)] - izz).abs() <= 1e-12);
}

#[test]
fn rnea_forces_are_the_inertia_matrix_times_the_acceleration() {
    let model = paper_model();
    let mut data = SpatialData::new();
    let q = [0.4, 1.1];
    kinematics(&model, &mut data, &q);
    crba(&model, &mut data);
    let dof = model.dof();
    assert_eq!(dof, 8);
    let h: Vec<Vec<f64>> = (0..dof)
        .map(|i| {
            (0..dof)
                .map(|j| data.inertia_matrix_local()[i][j])
                .collect()
        })
        .collect();
    // At rest, with no gravity: the forces of a unit acceleration of each kind are the
    // inertia matrix's column for it. u = (v_b, w_b, qdot).
    let rest = Motion::ZERO;
    for (k, base_acc) in [
        (0, Motion::new(Vec3::zeros(), Vec3::new(1.0, 0.0, 0.0))),
        (5, Motion::new(Vec3::new(0.0, 0.0, 1.0), Vec3::zeros())),
    ] {
        rnea(
            &model,
            &mut data,
            &rest,
            &[0.0, 0.0],
            &base_acc,
            Some(&[0.0, 0.0]),
        );
        let f = data.generalized_forces_local();
        assert!(f.len() >= dof, "{} entries", f.len());
        for i in 0..dof {
            assert!(
                (f[i] - h[i][k]).abs() <= 1e-12 * 47.0,
                "u-acceleration {k}: f[{i}] = {}, H[{i}][{k}] = {}",
                f[i],
                h[i][k]
            );
        }
        assert!(f[..dof].iter().any(|v| v.abs() > 1.0));
    }
    // A joint acceleration alone: the column of joint 2.
    rnea(
        &model,
        &mut data,
        &rest,
        &[0.0, 0.0],
        &Motion::ZERO,
        Some(&[0.0, 1.0]),
    );
    let f = data.generalized_forces_local();
    for i in 0..dof {
        assert!((f[i] - h[i][7]).abs() <= 1e-12 * 47.0, "f[{i}]");
    }
}
