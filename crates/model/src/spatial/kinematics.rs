//! Forward kinematics: every body's pose, joint axis and inertia in the base frame (the first
//! pass of every algorithm; see [`super::data`] for the frame convention).

use super::algebra::{Motion, Pose, SpatialInertia, Vec3};
use super::data::SpatialData;
use super::model::{JointKind, SpatialModel};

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
