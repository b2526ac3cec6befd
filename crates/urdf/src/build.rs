//! The links and joints read from a file into the model: topology (one root, one parent per
//! link, a tree), coordinates in file order, inertias validated, fixed links merged.

use std::collections::HashMap;

use spacearm_model::spatial::{
    JointKind, MAX_JOINTS, Pose, SpatialError, SpatialInertia, SpatialModel, rigid_inertia,
};

use crate::document::{Document, LinkSpec, tensor};
use crate::error::{UrdfError, shown};
use crate::{BodyInfo, JointInfo, Robot, UrdfJointType};

/// The link's spatial inertia about its own frame origin, in its own frame, validated (`None`
/// for a link that is only a frame).
fn link_inertia(link: &LinkSpec) -> Result<Option<SpatialInertia>, UrdfError> {
    let Some(inertial) = &link.inertial else {
        return Ok(None);
    };
    let frame = inertial.frame;
    let t = tensor(&inertial.inertia);
    // The tensor is about the CoM, in the inertial frame; express it in the link frame.
    let r = frame.rotation;
    let line = inertial.inertia_line;
    rigid_inertia(
        inertial.mass.value,
        frame.translation,
        r * t * r.transpose(),
    )
    .map(Some)
    .map_err(|e| match e {
        SpatialError::NonPhysicalInertia { rule, .. } => {
            let mut principal: Vec<f64> = t.symmetric_eigen().eigenvalues.iter().copied().collect();
            principal.sort_by(f64::total_cmp);
            let keys = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"];
            let tensor = keys
                .iter()
                .zip(&inertial.inertia)
                .map(|(k, n)| format!("{k}=\"{}\"", shown(&n.text)))
                .collect::<Vec<_>>()
                .join(" ");
            UrdfError::NonPhysicalInertia {
                link: shown(&link.name),
                line,
                rule,
                tensor,
                principal: [principal[0], principal[1], principal[2]],
            }
        }
        source => UrdfError::Model {
            element: format!("link '{}'", shown(&link.name)),
            line,
            source,
        },
    })
}

pub(crate) fn build(doc: Document) -> Result<Robot, UrdfError> {
    let links = &doc.links;
    let joints = &doc.joints;
    if links.is_empty() {
        return Err(UrdfError::NoLinks {
            line: doc.line,
            robot: shown(&doc.name),
        });
    }
    let index: HashMap<&str, usize> = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    // Topology: one parent joint per link, one root, everything reachable.
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    let mut ends = Vec::with_capacity(joints.len());
    for (j, joint) in joints.iter().enumerate() {
        let find = |(name, line): &(String, usize), role| {
            index
                .get(name.as_str())
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: shown(&joint.name),
                    line: *line,
                    role,
                    link: shown(name),
                })
        };
        let p = find(&joint.parent, "parent")?;
        let c = find(&joint.child, "child")?;
        if let Some(first) = parent_joint[c] {
            return Err(UrdfError::TwoParents {
                link: shown(&links[c].name),
                first: shown(&joints[first].name),
                first_line: joints[first].line,
                second: shown(&joint.name),
                line: joint.line,
            });
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
        ends.push((p, c));
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => {
            let j = &joints[0];
            return Err(UrdfError::NoRoot {
                joint: shown(&j.name),
                line: j.line,
                link: shown(&j.child.0),
            });
        }
        [r] => *r,
        [a, b, ..] => {
            return Err(UrdfError::SeveralRoots {
                first: shown(&links[*a].name),
                first_line: links[*a].line,
                second: shown(&links[*b].name),
                second_line: links[*b].line,
            });
        }
    };
    // Coordinates in file order of the movable joints.
    let mut coordinate_of = vec![None; joints.len()];
    let mut coordinates = Vec::new();
    for (j, joint) in joints.iter().enumerate() {
        if joint.kind != UrdfJointType::Fixed {
            if coordinates.len() == MAX_JOINTS {
                return Err(UrdfError::TooManyJoints {
                    joint: shown(&joint.name),
                    line: joint.line,
                    count: coordinates.len() + 1,
                    max: MAX_JOINTS,
                });
            }
            coordinate_of[j] = Some(coordinates.len());
            coordinates.push(joint.name.clone());
        }
    }

    // The base.
    let root_link = &links[root];
    let Some(base) = link_inertia(root_link)? else {
        return Err(UrdfError::NoInertial {
            link: shown(&root_link.name),
            line: root_link.line,
            role: "the base: the root link".into(),
        });
    };
    let mut model = SpatialModel::new(base);
    let mut bodies = vec![BodyInfo {
        link: root_link.name.clone(),
        merged: Vec::new(),
        mass: 0.0,
        com: [0.0; 3],
        visuals: Vec::new(),
    }];
    // Per link: (body, pose of the link frame in the body frame), once placed.
    let mut placed: Vec<Option<(usize, Pose)>> = vec![None; links.len()];
    placed[root] = Some((0, Pose::IDENTITY));
    let mut joint_info: Vec<Option<JointInfo>> = vec![None; joints.len()];
    // Depth-first from the root, children in file order, so parents precede children.
    let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
    while let Some(j) = stack.pop() {
        let joint = &joints[j];
        let model_error = |source| UrdfError::Model {
            element: format!("joint '{}'", shown(&joint.name)),
            line: joint.line,
            source,
        };
        let (p, c) = ends[j];
        let (body, in_body) = placed[p].expect("parent placed before child");
        let placement = in_body.compose(&joint.origin);
        let child = &links[c];
        match joint.kind {
            UrdfJointType::Fixed => {
                if let Some(inertia) = link_inertia(child)? {
                    model
                        .add_fixed_inertia(body, &placement, &inertia)
                        .map_err(model_error)?;
                }
                bodies[body].merged.push(child.name.clone());
                placed[c] = Some((body, placement));
            }
            kind => {
                let Some(inertia) = link_inertia(child)? else {
                    return Err(UrdfError::NoInertial {
                        link: shown(&child.name),
                        line: child.line,
                        role: format!("child of {} joint '{}'", kind, shown(&joint.name)),
                    });
                };
                let joint_kind = if kind == UrdfJointType::Prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                };
                let new = model
                    .add_body(
                        body,
                        placement,
                        joint_kind,
                        joint.axis,
                        coordinate_of[j].expect("movable"),
                        inertia,
                    )
                    .map_err(model_error)?;
                bodies.push(BodyInfo {
                    link: child.name.clone(),
                    merged: Vec::new(),
                    mass: 0.0,
                    com: [0.0; 3],
                    visuals: Vec::new(),
                });
                debug_assert_eq!(new + 1, bodies.len());
                placed[c] = Some((new, Pose::IDENTITY));
            }
        }
        joint_info[j] = Some(JointInfo {
            name: joint.name.clone(),
            kind: joint.kind,
            parent: joint.parent.0.clone(),
            child: child.name.clone(),
            axis: (joint.axis / joint.axis.norm()).into(),
            coordinate: coordinate_of[j],
            limit: joint.limit,
        });
        stack.extend(children[c].iter().rev().copied());
    }
    let unreached: Vec<usize> = (0..links.len()).filter(|&i| placed[i].is_none()).collect();
    if let Some(&first) = unreached.first() {
        return Err(UrdfError::Disconnected {
            root: shown(&root_link.name),
            links: unreached
                .iter()
                .map(|&i| shown(&links[i].name))
                .take(8)
                .collect(),
            more: unreached.len().saturating_sub(8),
            line: links[first].line,
        });
    }
    for (i, placed) in placed.iter().enumerate() {
        let (body, pose) = placed.expect("all placed");
        bodies[body]
            .visuals
            .extend(links[i].visuals.iter().map(|v| crate::Visual {
                link: links[i].name.clone(),
                pose: pose.compose(&v.origin),
                geometry: v.geometry.clone(),
            }));
        model
            .add_frame(body, pose)
            .map_err(|source| UrdfError::Model {
                element: format!("link '{}'", shown(&links[i].name)),
                line: links[i].line,
                source,
            })?;
    }
    let model = model.finish().map_err(|source| UrdfError::Model {
        element: format!("robot '{}'", shown(&doc.name)),
        line: doc.line,
        source,
    })?;
    for (info, body) in bodies.iter_mut().zip(model.bodies()) {
        info.mass = body.inertia.mass;
        let c = body.inertia.com();
        info.com = [c.x, c.y, c.z];
    }
    Ok(Robot {
        name: doc.name,
        model,
        bodies,
        joints: joint_info
            .into_iter()
            .map(|j| j.expect("all joints placed"))
            .collect(),
        coordinates,
        links: doc.links.into_iter().map(|l| l.name).collect(),
    })
}
