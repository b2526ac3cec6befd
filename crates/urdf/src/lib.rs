//! # spacearm-urdf
//!
//! Loads a URDF file into [`spacearm_model::spatial::SpatialModel`], the exact free-floating model
//! of docs/SPEC.md §7, and describes it.
//!
//! What a file may contain, and how it is read:
//! - The **root link** (the one link that is no joint's child) is the base (the satellite); it
//!   floats freely (its six coordinates are the base pose, not part of `q`).
//! - **Joints**: `revolute` and `continuous` (both unlimited revolute joints of the model: limits
//!   are not part of the dynamics), `prismatic`, and `fixed`. A `fixed` joint merges its child's
//!   inertia into the parent body and makes the child link a frame of that body. Any axis
//!   (normalised; zero is rejected) and any `<origin xyz rpy>`.
//! - **Inertia**: mass and the full tensor about the centre of mass in the `<inertial><origin>`
//!   frame (any `xyz` and `rpy`). A link that is a moving body (the root, or the child of a
//!   movable joint) needs a positive mass and a physical tensor (symmetric positive definite,
//!   principal moments satisfying the triangle inequality). A link on a fixed joint may have no
//!   `<inertial>` (then it is only a frame, like a tool point); if it has one, it must be
//!   physical too.
//! - **Topology**: a tree (serial chains, or several arms on one base). Two parents for one link,
//!   closed loops, unknown link names and several roots are errors.
//! - **Coordinates** follow the movable joints in the order they appear in the file.
//! - Ignored (they do not enter the model's dynamics): `<limit>`, `<dynamics>` damping and
//!   friction, `<calibration>`, `<safety_controller>`, visuals, collisions, materials.
//!
//! Rejected with an [`UrdfError`] that names the element, the value and what was expected:
//! `floating`, `planar` and `spherical` joints, `<mimic>`, a zero axis, a moving link without
//! mass or with a non-physical inertia, non-finite numbers, and more links, joints or
//! coordinates than the model's fixed sizes ([`MAX_JOINTS`] coordinates, [`MAX_FRAMES`] links).

use std::collections::HashMap;
use std::fmt;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use spacearm_model::spatial::{
    JointKind, MAX_FRAMES, MAX_JOINTS, Pose, SpatialError, SpatialInertia, SpatialModel,
    rigid_inertia,
};

/// Why a URDF could not be loaded into the model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The XML is not a URDF that `urdf-rs` understands.
    #[error("not a valid URDF: {0}")]
    Parse(String),
    /// The robot has no `<link>`.
    #[error("the robot has no <link>: expected at least the base link")]
    NoLinks,
    /// Two links share a name.
    #[error("two links are named '{0}': expected unique link names")]
    DuplicateLink(String),
    /// A joint refers to a link that does not exist.
    #[error("joint '{joint}' names {role} link '{link}', which is not a <link> of this robot")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints (a closed loop or a link with two parents).
    #[error(
        "link '{link}' is the child of joint '{first}' and of joint '{second}': expected one parent \
         per link (closed loops are not supported)"
    )]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second one.
        second: String,
    },
    /// Every link has a parent: the joints form a loop.
    #[error(
        "every link is some joint's child (a closed loop): expected exactly one root link, the base"
    )]
    NoRoot,
    /// More than one link has no parent.
    #[error(
        "links '{first}' and '{second}' both have no parent joint: expected exactly one root link, \
         the base (connect the others to it)"
    )]
    SeveralRoots {
        /// One root.
        first: String,
        /// Another.
        second: String,
    },
    /// Links that cannot be reached from the root (they form a loop among themselves).
    #[error(
        "links {links:?} are not connected to the base '{root}' (their joints form a closed loop): \
         expected a tree"
    )]
    Disconnected {
        /// The base link.
        root: String,
        /// The unreachable links.
        links: Vec<String>,
    },
    /// A joint type the model cannot honour.
    #[error(
        "joint '{joint}' has type '{kind}': expected revolute, continuous, prismatic or fixed \
         (only the base floats)"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A `<mimic>` joint.
    #[error(
        "joint '{joint}' mimics joint '{other}': expected independent joints (mimic is not supported)"
    )]
    Mimic {
        /// The joint.
        joint: String,
        /// The joint it mimics.
        other: String,
    },
    /// A zero (or non-finite) joint axis.
    #[error("joint '{joint}' has axis {axis:?}: expected a finite non-zero vector")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A moving link without mass.
    #[error(
        "link '{link}' has no <inertial> (or a zero mass and tensor) but is a moving body ({role}): \
         expected an <inertial> with a positive mass"
    )]
    NoInertial {
        /// The link.
        link: String,
        /// Why it moves: the base, or the child of which joint.
        role: String,
    },
    /// A mass that is not finite and positive.
    #[error("link '{link}' has mass {mass} kg: expected a finite positive mass")]
    NonPositiveMass {
        /// The link.
        link: String,
        /// The mass.
        mass: f64,
    },
    /// An inertia tensor that no rigid body has.
    #[error(
        "link '{link}' has inertia ixx={ixx} iyy={iyy} izz={izz} ixy={ixy} ixz={ixz} iyz={iyz} kg·m² \
         (principal moments {principal:?}): it is not {rule}; expected a symmetric positive definite \
         tensor whose principal moments satisfy I1 + I2 >= I3"
    )]
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// Which rule it breaks.
        rule: &'static str,
        /// The tensor's entries as written.
        ixx: f64,
        /// `iyy`.
        iyy: f64,
        /// `izz`.
        izz: f64,
        /// `ixy`.
        ixy: f64,
        /// `ixz`.
        ixz: f64,
        /// `iyz`.
        iyz: f64,
        /// Its principal moments (kg·m²), ascending.
        principal: [f64; 3],
    },
    /// A non-finite number in an origin or an inertial.
    #[error("{element} has a non-finite value in {field}: {value:?}")]
    NonFinite {
        /// `joint 'name'` or `link 'name'`.
        element: String,
        /// Which attribute.
        field: &'static str,
        /// The values.
        value: Vec<f64>,
    },
    /// More movable joints than the model holds.
    #[error(
        "joint '{joint}' is movable joint number {count}: the model holds at most {max} joint \
         coordinates (spacearm_model::spatial::MAX_JOINTS)"
    )]
    TooManyJoints {
        /// The first joint over the limit.
        joint: String,
        /// Its number (1-based).
        count: usize,
        /// The limit.
        max: usize,
    },
    /// More links than the model's frames.
    #[error(
        "the robot has {count} links: the model holds at most {max} (each link is a named frame; \
         spacearm_model::spatial::MAX_FRAMES)"
    )]
    TooManyLinks {
        /// The number of links.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// The model rejected an element (should not happen after the checks above).
    #[error("{element}: {source}")]
    Model {
        /// The element.
        element: String,
        /// The model's error.
        source: SpatialError,
    },
}

/// The URDF joint types the loader accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfJointType {
    /// A revolute joint (its limits are ignored).
    Revolute,
    /// An unlimited revolute joint.
    Continuous,
    /// A prismatic joint (its limits are ignored).
    Prismatic,
    /// A rigid connection: the child is merged into the parent body.
    Fixed,
}

impl fmt::Display for UrdfJointType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            UrdfJointType::Revolute => "revolute",
            UrdfJointType::Continuous => "continuous",
            UrdfJointType::Prismatic => "prismatic",
            UrdfJointType::Fixed => "fixed",
        })
    }
}

/// One joint of the file, as loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    /// The joint's name.
    pub name: String,
    /// Its type.
    pub kind: UrdfJointType,
    /// Parent link name.
    pub parent: String,
    /// Child link name.
    pub child: String,
    /// The unit axis in the joint (child) frame; meaningless for fixed joints.
    pub axis: [f64; 3],
    /// Its coordinate index in `q` (movable joints only).
    pub coordinate: Option<usize>,
}

/// One moving body of the model and the links merged into it.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInfo {
    /// The link that defines the body's frame.
    pub link: String,
    /// Links on fixed joints merged into this body (their inertia included).
    pub merged: Vec<String>,
    /// Mass of the body with everything merged into it (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: [f64; 3],
}

/// A URDF robot loaded into the spatial model, with the names the model itself does not keep.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The `<robot name>`.
    pub name: String,
    /// The exact free-floating model (body 0 is the root link).
    pub model: SpatialModel,
    /// Per model body (same indices), its links and mass.
    pub bodies: Vec<BodyInfo>,
    /// Every joint of the file, in file order.
    pub joints: Vec<JointInfo>,
    /// Names of the joints in coordinate order (`q[k]` is `coordinates[k]`).
    pub coordinates: Vec<String>,
    /// Link names in file order; link `i`'s frame is model frame `i`.
    pub links: Vec<String>,
}

impl Robot {
    /// Loads a URDF file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Robot, UrdfError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| UrdfError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Robot::from_urdf_str(&text)
    }

    /// Loads a URDF document from a string.
    pub fn from_urdf_str(xml: &str) -> Result<Robot, UrdfError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| UrdfError::Parse(e.to_string()))?;
        build(&robot)
    }

    /// The model frame index of link `name` (its frame, on the body it belongs to).
    pub fn frame(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l == name)
    }

    /// The coordinate index of joint `name`, if it is movable.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c == name)
    }

    /// Links that have no child joint (end effectors, in file order).
    pub fn leaf_links(&self) -> Vec<&str> {
        self.links
            .iter()
            .filter(|l| !self.joints.iter().any(|j| &j.parent == *l))
            .map(String::as_str)
            .collect()
    }

    /// A human-readable description: bodies (with merged links, masses, CoM), joints (type,
    /// parent, child, axis, coordinate), total mass, the coordinate list and the leaf frames.
    pub fn describe(&self) -> String {
        self.to_string()
    }
}

fn fmt_vec(v: &[f64; 3]) -> String {
    format!("[{:.6} {:.6} {:.6}]", v[0], v[1], v[2])
}

impl fmt::Display for Robot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "robot '{}': {} links, {} joints, {} bodies (base + {} moving), {} joint coordinates",
            self.name,
            self.links.len(),
            self.joints.len(),
            self.bodies.len(),
            self.bodies.len() - 1,
            self.coordinates.len()
        )?;
        writeln!(f, "total mass: {:.6} kg", self.model.total_mass())?;
        writeln!(f, "bodies (mass with merged links, CoM in the body frame):")?;
        for (i, b) in self.bodies.iter().enumerate() {
            let role = if i == 0 { "base" } else { "body" };
            write!(
                f,
                "  {i:>2} {role} '{}': {:.6} kg, CoM {} m",
                b.link,
                b.mass,
                fmt_vec(&b.com)
            )?;
            if !b.merged.is_empty() {
                write!(f, ", merged: {}", b.merged.join(", "))?;
            }
            writeln!(f)?;
        }
        writeln!(f, "joints (file order):")?;
        for j in &self.joints {
            write!(
                f,
                "  {:<24} {:<10} {} -> {}",
                j.name,
                j.kind.to_string(),
                j.parent,
                j.child
            )?;
            if j.kind != UrdfJointType::Fixed {
                write!(f, ", axis {}", fmt_vec(&j.axis))?;
            }
            if let Some(k) = j.coordinate {
                write!(f, ", q[{k}]")?;
            }
            writeln!(f)?;
        }
        writeln!(f, "coordinates (q, in file order of the movable joints):")?;
        for (k, c) in self.coordinates.iter().enumerate() {
            let unit = match self.joints.iter().find(|j| &j.name == c).map(|j| j.kind) {
                Some(UrdfJointType::Prismatic) => "m",
                _ => "rad",
            };
            writeln!(f, "  q[{k}] {c} ({unit})")?;
        }
        writeln!(
            f,
            "end-effector frames (leaf links): {}",
            self.leaf_links().join(", ")
        )?;
        write!(
            f,
            "base coordinates: position (m, world), quaternion (w, x, y, z, world from base), \
             v0 (m/s, world), w0 (rad/s, base frame)"
        )
    }
}

fn finite(
    element: impl FnOnce() -> String, field: &'static str, v: &[f64],
) -> Result<(), UrdfError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(UrdfError::NonFinite {
            element: element(),
            field,
            value: v.to_vec(),
        })
    }
}

fn pose_of(origin: &urdf_rs::Pose, element: impl Fn() -> String) -> Result<Pose, UrdfError> {
    finite(&element, "origin xyz", &origin.xyz.0)?;
    finite(&element, "origin rpy", &origin.rpy.0)?;
    Ok(Pose::from_xyz_rpy(origin.xyz.0, origin.rpy.0))
}

/// Whether a link's inertial is absent (urdf-rs fills in zeros) or explicitly all zero.
fn is_massless(link: &urdf_rs::Link) -> bool {
    let i = &link.inertial.inertia;
    link.inertial.mass.value == 0.0
        && [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz]
            .iter()
            .all(|&x| x == 0.0)
}

/// The link's spatial inertia about its own frame origin, in its own frame, validated.
fn link_inertia(link: &urdf_rs::Link) -> Result<SpatialInertia, UrdfError> {
    let name = || format!("link '{}'", link.name);
    let inertial = &link.inertial;
    let frame = pose_of(&inertial.origin, name)?;
    let i = &inertial.inertia;
    let entries = [i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz];
    finite(name, "inertia", &entries)?;
    let mass = inertial.mass.value;
    if !(mass.is_finite() && mass > 0.0) {
        return Err(UrdfError::NonPositiveMass {
            link: link.name.clone(),
            mass,
        });
    }
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    // The tensor is about the CoM, in the inertial frame; express it in the link frame.
    let r = frame.rotation;
    rigid_inertia(mass, frame.translation, r * tensor * r.transpose()).map_err(|e| match e {
        SpatialError::NonPhysicalInertia { rule, .. } => {
            let mut principal: Vec<f64> = tensor
                .symmetric_eigen()
                .eigenvalues
                .iter()
                .copied()
                .collect();
            principal.sort_by(f64::total_cmp);
            UrdfError::NonPhysicalInertia {
                link: link.name.clone(),
                rule,
                ixx: i.ixx,
                iyy: i.iyy,
                izz: i.izz,
                ixy: i.ixy,
                ixz: i.ixz,
                iyz: i.iyz,
                principal: [principal[0], principal[1], principal[2]],
            }
        }
        source => UrdfError::Model {
            element: name(),
            source,
        },
    })
}

fn joint_type(joint: &urdf_rs::Joint) -> Result<UrdfJointType, UrdfError> {
    use urdf_rs::JointType as J;
    Ok(match joint.joint_type {
        J::Revolute => UrdfJointType::Revolute,
        J::Continuous => UrdfJointType::Continuous,
        J::Prismatic => UrdfJointType::Prismatic,
        J::Fixed => UrdfJointType::Fixed,
        ref other => {
            return Err(UrdfError::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            });
        }
    })
}

fn build(robot: &urdf_rs::Robot) -> Result<Robot, UrdfError> {
    let links = &robot.links;
    if links.is_empty() {
        return Err(UrdfError::NoLinks);
    }
    if links.len() > MAX_FRAMES {
        return Err(UrdfError::TooManyLinks {
            count: links.len(),
            max: MAX_FRAMES,
        });
    }
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in links.iter().enumerate() {
        if index.insert(l.name.as_str(), i).is_some() {
            return Err(UrdfError::DuplicateLink(l.name.clone()));
        }
    }
    // Topology: one parent joint per link, one root, everything reachable.
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    let mut kinds = Vec::with_capacity(robot.joints.len());
    for (j, joint) in robot.joints.iter().enumerate() {
        let kind = joint_type(joint)?;
        if let Some(m) = &joint.mimic {
            return Err(UrdfError::Mimic {
                joint: joint.name.clone(),
                other: m.joint.clone(),
            });
        }
        let find = |name: &str, role| {
            index
                .get(name)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: name.to_string(),
                })
        };
        let p = find(&joint.parent.link, "parent")?;
        let c = find(&joint.child.link, "child")?;
        if let Some(first) = parent_joint[c] {
            return Err(UrdfError::TwoParents {
                link: links[c].name.clone(),
                first: robot.joints[first].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
        kinds.push(kind);
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => return Err(UrdfError::NoRoot),
        [r] => *r,
        [a, b, ..] => {
            return Err(UrdfError::SeveralRoots {
                first: links[*a].name.clone(),
                second: links[*b].name.clone(),
            });
        }
    };
    // Coordinates in file order of the movable joints.
    let mut coordinate_of = vec![None; robot.joints.len()];
    let mut coordinates = Vec::new();
    for (j, joint) in robot.joints.iter().enumerate() {
        if kinds[j] != UrdfJointType::Fixed {
            if coordinates.len() == MAX_JOINTS {
                return Err(UrdfError::TooManyJoints {
                    joint: joint.name.clone(),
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
    if is_massless(root_link) {
        return Err(UrdfError::NoInertial {
            link: root_link.name.clone(),
            role: "the base: the root link".into(),
        });
    }
    let base = link_inertia(root_link)?;
    let mut model = SpatialModel::new(base);
    let mut bodies = vec![BodyInfo {
        link: root_link.name.clone(),
        merged: Vec::new(),
        mass: 0.0,
        com: [0.0; 3],
    }];
    // Per link: (body, pose of the link frame in the body frame), once placed.
    let mut placed: Vec<Option<(usize, Pose)>> = vec![None; links.len()];
    placed[root] = Some((0, Pose::IDENTITY));
    let mut joint_info: Vec<Option<JointInfo>> = vec![None; robot.joints.len()];
    // Depth-first from the root, children in file order, so parents precede children.
    let mut stack: Vec<usize> = children[root].iter().rev().copied().collect();
    while let Some(j) = stack.pop() {
        let joint = &robot.joints[j];
        let jname = || format!("joint '{}'", joint.name);
        let p = index[joint.parent.link.as_str()];
        let c = index[joint.child.link.as_str()];
        let (body, in_body) = placed[p].expect("parent placed before child");
        let placement = in_body.compose(&pose_of(&joint.origin, jname)?);
        let axis = joint.axis.xyz.0;
        let child = &links[c];
        let kind = kinds[j];
        let axis_norm = Vector3::from(axis).norm();
        if kind != UrdfJointType::Fixed && !(axis_norm.is_finite() && axis_norm > 1e-12) {
            return Err(UrdfError::ZeroAxis {
                joint: joint.name.clone(),
                axis,
            });
        }
        let unit = if kind == UrdfJointType::Fixed {
            axis
        } else {
            [
                axis[0] / axis_norm,
                axis[1] / axis_norm,
                axis[2] / axis_norm,
            ]
        };
        match kind {
            UrdfJointType::Fixed => {
                if !is_massless(child) {
                    let inertia = link_inertia(child)?;
                    model
                        .add_fixed_inertia(body, &placement, &inertia)
                        .map_err(|source| UrdfError::Model {
                            element: jname(),
                            source,
                        })?;
                }
                bodies[body].merged.push(child.name.clone());
                placed[c] = Some((body, placement));
            }
            _ => {
                if is_massless(child) {
                    return Err(UrdfError::NoInertial {
                        link: child.name.clone(),
                        role: format!("child of {} joint '{}'", kind, joint.name),
                    });
                }
                let inertia = link_inertia(child)?;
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
                        Vector3::from(axis),
                        coordinate_of[j].expect("movable"),
                        inertia,
                    )
                    .map_err(|source| UrdfError::Model {
                        element: jname(),
                        source,
                    })?;
                bodies.push(BodyInfo {
                    link: child.name.clone(),
                    merged: Vec::new(),
                    mass: 0.0,
                    com: [0.0; 3],
                });
                debug_assert_eq!(new + 1, bodies.len());
                placed[c] = Some((new, Pose::IDENTITY));
            }
        }
        joint_info[j] = Some(JointInfo {
            name: joint.name.clone(),
            kind,
            parent: joint.parent.link.clone(),
            child: child.name.clone(),
            axis: unit,
            coordinate: coordinate_of[j],
        });
        stack.extend(children[c].iter().rev().copied());
    }
    let unreached: Vec<String> = (0..links.len())
        .filter(|&i| placed[i].is_none())
        .map(|i| links[i].name.clone())
        .collect();
    if !unreached.is_empty() {
        return Err(UrdfError::Disconnected {
            root: root_link.name.clone(),
            links: unreached,
        });
    }
    for (i, placed) in placed.iter().enumerate() {
        let (body, pose) = placed.expect("all placed");
        model
            .add_frame(body, pose)
            .map_err(|source| UrdfError::Model {
                element: format!("link '{}'", links[i].name),
                source,
            })?;
    }
    let model = model.finish().map_err(|source| UrdfError::Model {
        element: format!("robot '{}'", robot.name),
        source,
    })?;
    for (info, body) in bodies.iter_mut().zip(model.bodies()) {
        info.mass = body.inertia.mass;
        let c = body.inertia.com();
        info.com = [c.x, c.y, c.z];
    }
    Ok(Robot {
        name: robot.name.clone(),
        model,
        bodies,
        joints: joint_info
            .into_iter()
            .map(|j| j.expect("all joints placed"))
            .collect(),
        coordinates,
        links: links.iter().map(|l| l.name.clone()).collect(),
    })
}
