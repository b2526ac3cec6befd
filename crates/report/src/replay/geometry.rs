//! What the replay draws of each body, in the body's frame: the URDF's `<visual>` shapes, an
//! inertia-equivalent box where a body has none (or only meshes), or the planar robot's boxes
//! from its lengths.

use serde_json::{Value, json};
use spacearm_model::spatial::{Mat3, Pose, SpatialInertia, Vec3, rotation_to_quaternion};
use spacearm_sim::scenario::{CheckedScenario, RobotParams};
use spacearm_sim::spatial::SpatialRobot;
use spacearm_urdf::Geometry;

/// A drawable shape's kind and size (m).
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// Edge lengths along the shape frame's x, y, z.
    Box([f64; 3]),
    /// Along the shape frame's z.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length.
        length: f64,
    },
    /// Centred on the shape frame.
    Sphere {
        /// Radius.
        radius: f64,
    },
}

/// One shape of a body, placed in the body frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Kind and size.
    pub kind: ShapeKind,
    /// The shape's frame in the body frame.
    pub pose: Pose,
}

/// The scene's fixed part: each body's name and shapes, where the end effectors sit, what was
/// drawn in place of what, and a length that sets the axes and the camera.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneGeometry {
    /// Per model body (base first): its name and shapes.
    pub bodies: Vec<(String, Vec<Shape>)>,
    /// Each end effector: its body and its point in the body frame (m).
    pub end_effectors: Vec<(usize, [f64; 3])>,
    /// Sentences the page shows about the drawing (inertia-equivalent boxes, meshes).
    pub notes: Vec<String>,
    /// The robot's size (m): the largest distance of a body origin or shape from the base at the
    /// reference configuration, at least 0.1.
    pub scale: f64,
}

impl SceneGeometry {
    /// The bodies as the page's JSON (`shapes` with `kind`, sizes, `p` and `q` x y z w).
    pub fn bodies_json(&self) -> Value {
        Value::Array(
            self.bodies
                .iter()
                .map(|(name, shapes)| {
                    let shapes: Vec<Value> = shapes
                        .iter()
                        .map(|s| {
                            let [w, x, y, z] = rotation_to_quaternion(&s.pose.rotation);
                            let t = s.pose.translation;
                            let mut v = match s.kind {
                                ShapeKind::Box(size) => json!({"kind": "box", "size": size}),
                                ShapeKind::Cylinder { radius, length } => {
                                    json!({"kind": "cylinder", "radius": radius, "length": length})
                                }
                                ShapeKind::Sphere { radius } => {
                                    json!({"kind": "sphere", "radius": radius})
                                }
                            };
                            v["p"] = json!([t.x, t.y, t.z]);
                            v["q"] = json!([x, y, z, w]);
                            v
                        })
                        .collect();
                    json!({"name": name, "shapes": shapes})
                })
                .collect(),
        )
    }
}

/// The box of the same mass and principal moments as `inertia` (its edges along the principal
/// axes, centred on the centre of mass): `a² = 6 (I₂ + I₃ - I₁) / m` and likewise.
pub fn inertia_box(inertia: &SpatialInertia) -> Shape {
    let m = inertia.mass;
    let eigen = inertia.inertia_about_com().symmetric_eigen();
    let mut axes: Mat3 = eigen.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.set_column(2, &(-axes.column(2)));
    }
    let i = eigen.eigenvalues;
    let side = |a: usize, b: usize, c: usize| (6.0 * (i[b] + i[c] - i[a]) / m).max(0.0).sqrt();
    let size = [side(0, 1, 2), side(1, 2, 0), side(2, 0, 1)];
    // A degenerate (rod or plate) body keeps a visible thickness.
    let thick = size.iter().cloned().fold(0.0, f64::max) * 0.02;
    Shape {
        kind: ShapeKind::Box(size.map(|s| s.max(thick).max(1e-4))),
        pose: Pose::new(axes, inertia.com()),
    }
}

fn spatial_geometry(robot: &SpatialRobot) -> SceneGeometry {
    let model = robot.model();
    let info = &robot.robot().bodies;
    let mut notes = Vec::new();
    let mut boxed = Vec::new();
    let bodies = info
        .iter()
        .zip(model.bodies())
        .map(|(body, model_body)| {
            let mut shapes = Vec::new();
            let mut meshes = Vec::new();
            for v in &body.visuals {
                let kind = match &v.geometry {
                    Geometry::Box { size } => ShapeKind::Box(*size),
                    Geometry::Cylinder { radius, length } => ShapeKind::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    Geometry::Sphere { radius } => ShapeKind::Sphere { radius: *radius },
                    Geometry::Mesh { filename, .. } => {
                        meshes.push(format!("`{filename}` (link {})", v.link));
                        continue;
                    }
                };
                shapes.push(Shape { kind, pose: v.pose });
            }
            if !meshes.is_empty() {
                notes.push(format!(
                    "Body {}: the mesh {} is drawn as the body's inertia-equivalent box (mesh \
                     files are not read).",
                    body.link,
                    meshes.join(", ")
                ));
            }
            if shapes.is_empty() {
                if meshes.is_empty() {
                    boxed.push(body.link.clone());
                }
                shapes.push(inertia_box(&model_body.inertia));
            }
            (body.link.clone(), shapes)
        })
        .collect();
    if !boxed.is_empty() {
        notes.insert(
            0,
            format!(
                "No <visual> in the URDF for {}: each is drawn as its inertia-equivalent box (the \
                 box of the same mass whose principal moments equal the body's).",
                boxed.join(", ")
            ),
        );
    }
    let end_effectors = robot
        .end_effector_links()
        .iter()
        .filter_map(|link| robot.robot().frame(link))
        .map(|f| {
            let frame = model.frames()[f];
            let p = frame.placement.translation;
            (frame.body, [p.x, p.y, p.z])
        })
        .collect();
    SceneGeometry {
        bodies,
        end_effectors,
        notes,
        scale: 1.0,
    }
}

/// The planar robot from its lengths: the base a plate `2 L0` long with joint 1 on its face (its
/// width from its inertia, `m (a² + b²) / 12 = I`, where that is real, else `L0`; a fifth of
/// that thick), each link a bar of its length, `L / 10` wide.
fn planar_geometry(params: &RobotParams) -> SceneGeometry {
    let l = &params.lengths;
    let a = 2.0 * l[0];
    let b2 = 12.0 * params.inertias[0] / params.masses[0] - a * a;
    let b = if b2 > 0.0 { b2.sqrt() } else { l[0] };
    let mut bodies = vec![(
        "base".to_string(),
        vec![Shape {
            kind: ShapeKind::Box([a, b, b / 5.0]),
            pose: Pose::IDENTITY,
        }],
    )];
    for (k, &length) in l.iter().enumerate().skip(1) {
        bodies.push((
            format!("link {k}"),
            vec![Shape {
                kind: ShapeKind::Box([length, length / 10.0, length / 10.0]),
                pose: Pose::new(Mat3::identity(), Vec3::new(length / 2.0, 0.0, 0.0)),
            }],
        ));
    }
    let last = l.len() - 1;
    SceneGeometry {
        bodies,
        end_effectors: vec![(last, [l[last], 0.0, 0.0])],
        notes: vec![format!(
            "The planar robot drawn from its lengths: the base a plate {a} m long with joint 1 \
             on its face, {b:.3} m wide; each link a bar of its length; positions relative to the \
             system's centre of mass, in the plane z = 0."
        )],
        scale: 1.0,
    }
}

/// What the page draws of `scenario`'s robot.
pub fn geometry(scenario: &CheckedScenario) -> SceneGeometry {
    let mut scene = match (scenario.robot().spatial(), scenario.robot().planar()) {
        (Some(robot), _) => spatial_geometry(robot),
        (None, Some(params)) => planar_geometry(params),
        (None, None) => unreachable!("a robot is planar or spatial"),
    };
    scene.scale = scale(scenario, &scene);
    scene
}

/// The largest distance from the base of a body origin or shape centre at `q = 0` (spatial)
/// or of the chain stretched out (planar), at least 0.1 m.
fn scale(scenario: &CheckedScenario, scene: &SceneGeometry) -> f64 {
    let reach = match (scenario.robot().spatial(), scenario.robot().planar()) {
        (Some(robot), _) => {
            let model = robot.model();
            let mut data = Box::new(spacearm_model::spatial::SpatialData::new());
            spacearm_model::spatial::kinematics(model, &mut data, &vec![0.0; model.joint_count()]);
            scene
                .bodies
                .iter()
                .enumerate()
                .flat_map(|(i, (_, shapes))| {
                    let pose = *data.body_pose(i);
                    shapes
                        .iter()
                        .map(move |s| pose.act_point(&s.pose.translation).norm())
                        .chain([pose.translation.norm()])
                })
                .fold(0.0, f64::max)
        }
        (None, Some(params)) => params.lengths.iter().sum(),
        (None, None) => 1.0,
    };
    reach.max(0.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inertia_box_has_the_body_s_mass_and_principal_moments() {
        // A 2 kg box of 0.3 x 0.2 x 0.1 m, turned and offset.
        let (m, s) = (2.0, [0.3, 0.2, 0.1]);
        let moments = [
            m * (s[1] * s[1] + s[2] * s[2]) / 12.0,
            m * (s[0] * s[0] + s[2] * s[2]) / 12.0,
            m * (s[0] * s[0] + s[1] * s[1]) / 12.0,
        ];
        let r = Pose::from_xyz_rpy([0.0; 3], [0.3, -0.2, 1.1]).rotation;
        let tensor = r * Mat3::from_diagonal(&Vec3::from(moments)) * r.transpose();
        let com = Vec3::new(0.1, -0.4, 0.25);
        let inertia = SpatialInertia::from_mass_com_inertia(m, com, tensor);
        let shape = inertia_box(&inertia);
        let ShapeKind::Box(size) = shape.kind else {
            panic!("a box")
        };
        let mut got = size;
        got.sort_by(f64::total_cmp);
        for (g, w) in got.iter().zip([0.1, 0.2, 0.3]) {
            assert!((g - w).abs() < 1e-12, "{size:?}");
        }
        assert!((shape.pose.translation - com).norm() < 1e-12);
        assert!((shape.pose.rotation.determinant() - 1.0).abs() < 1e-12);
        // The box's own tensor, turned by its axes, is the body's.
        let own = Mat3::from_diagonal(&Vec3::new(
            m * (size[1] * size[1] + size[2] * size[2]) / 12.0,
            m * (size[0] * size[0] + size[2] * size[2]) / 12.0,
            m * (size[0] * size[0] + size[1] * size[1]) / 12.0,
        ));
        let back = shape.pose.rotation * own * shape.pose.rotation.transpose();
        assert!((back - tensor).norm() < 1e-12, "{back} vs {tensor}");
    }
}
