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
//!   inertia into the parent body and makes the child link a frame of that body. Any finite,
//!   non-zero axis (normalised) and any `<origin xyz rpy>` (or, from `<robot version="1.1">` on,
//!   `quat_xyzw` instead of `rpy`).
//! - **Inertia**: mass and the full tensor about the centre of mass in the `<inertial><origin>`
//!   frame (any `xyz` and `rpy`). A link that is a moving body (the root, or the child of a
//!   movable joint) needs a positive mass and a physical tensor (symmetric positive definite,
//!   principal moments satisfying the triangle inequality; `spacearm_model::spatial::rigid_inertia`).
//!   A link on a fixed joint may have no `<inertial>`, or one of zero mass and tensor (then it is
//!   only a frame, like a tool point); otherwise it must be physical too.
//! - **Numbers** within the ranges of [`limits::RANGES`] (masses 1e-9 to 1e9 kg, moments of
//!   inertia 1e-24 to 1e24 kg·m², lengths up to 1e6 m): any robot built from them has finite
//!   dynamics (the ranges' documentation gives the bound). Angles and axes: any finite values.
//! - **Topology**: a tree (serial chains, or several arms on one base). Two parents for one link,
//!   closed loops, unknown link names, several roots, and two links or two joints of one name are
//!   errors.
//! - **Coordinates** follow the movable joints in the order they appear in the file.
//! - **Limits**: a movable joint's `<limit lower upper effort velocity>` is read into
//!   [`JointInfo::limit`] ([`JointLimit`]; every attribute optional, each a finite number,
//!   `lower <= upper` with URDF's default 0 for either, `effort` and `velocity` at least 0). They
//!   do not enter the dynamics; the simulator reports a run's margins to them. A position range
//!   needs `lower < upper` on a revolute or prismatic joint (`lower = upper`, as exporters write
//!   `0 0` for "none", and a continuous joint have none), and an effort or velocity of 0 means no
//!   limit. A fixed joint's `<limit>` is not read.
//! - **Visuals**: each link's `<visual>` shapes (`box`, `cylinder`, `sphere`, `mesh` by file name
//!   and scale; the mesh file itself is not read) with their `<origin>`, kept per model body in
//!   the body's frame ([`BodyInfo::visuals`]) for drawing; they do not enter the dynamics.
//! - Ignored (they do not enter the model's dynamics): `<dynamics>` damping and
//!   friction, `<calibration>`, `<safety_controller>`, collisions, materials, and every
//!   element or attribute this list does not name (only checked to be well-formed XML).
//! - **Size**: at most [`ReadLimits::DEFAULT_MAX_BYTES`] (4 MiB) and
//!   [`ReadLimits::DEFAULT_MAX_DEPTH`] (500) levels of nesting, checked as the text streams in,
//!   before anything is built; the reader never recurses, so a file gets the same answer on every
//!   thread. Both limits can be raised: [`ReadLimits`] in the library, the environment variables
//!   `SPACEARM_URDF_MAX_BYTES` and `SPACEARM_URDF_MAX_DEPTH` for every program that uses
//!   [`Robot::from_file`] (the `spacearm` command, Python).
//!
//! Rejected with an [`UrdfError`] that names the line, the element (link or joint), and for a
//! value the attribute, the value as written and what was expected: `floating`, `planar` and
//! `spherical` joints, `<mimic>`, a zero axis, a moving link without mass or with a non-physical
//! inertia, numbers that do not parse, are not finite or lie outside their range, a missing or
//! repeated element, and more links, joints or coordinates than the model's fixed sizes
//! ([`MAX_JOINTS`](spacearm_model::spatial::MAX_JOINTS) coordinates,
//! [`MAX_FRAMES`](spacearm_model::spatial::MAX_FRAMES) links).

use std::fmt;
use std::io::Read;
use std::path::Path;

use spacearm_model::spatial::SpatialModel;

mod build;
mod document;
mod error;
pub mod limits;
mod xml;

pub use error::UrdfError;
pub use limits::ReadLimits;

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
    /// Its `<limit>` (none for a fixed joint).
    pub limit: JointLimit,
}

/// A movable joint's limits from its `<limit>` (see the crate documentation for how the
/// attributes are read); each `None` where the file gives none.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointLimit {
    /// The position range `(lower, upper)` (rad or m), `lower < upper`.
    pub position: Option<(f64, f64)>,
    /// The largest rate magnitude (rad/s or m/s), positive.
    pub velocity: Option<f64>,
    /// The largest effort magnitude (N·m or N), positive.
    pub effort: Option<f64>,
}

impl JointLimit {
    /// Whether the joint has any limit.
    pub fn is_some(&self) -> bool {
        self.position.is_some() || self.velocity.is_some() || self.effort.is_some()
    }
}

/// A `<visual>` shape (m).
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box of these edge lengths, centred on its frame.
    Box {
        /// Edge lengths along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder along its frame's z axis, centred on its frame.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file (not read: its extent is unknown here).
    Mesh {
        /// The `filename` as written.
        filename: String,
        /// The `scale`, if given.
        scale: Option<[f64; 3]>,
    },
}

/// One `<visual>` of a link, placed on the model body the link belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// The link it was given in.
    pub link: String,
    /// The shape's frame in the body frame (the link's fixed-joint placement composed with the
    /// visual's `<origin>`).
    pub pose: spacearm_model::spatial::Pose,
    /// The shape.
    pub geometry: Geometry,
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
    /// The `<visual>` shapes of its link and of the links merged into it, in file order.
    pub visuals: Vec<Visual>,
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
    /// Loads a URDF file within the limits of [`ReadLimits::from_env`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Robot, UrdfError> {
        Robot::read_file(path, &ReadLimits::from_env()?)
    }

    /// Loads a URDF document from a string within the limits of [`ReadLimits::from_env`].
    pub fn from_urdf_str(xml: &str) -> Result<Robot, UrdfError> {
        Robot::read_str(xml, &ReadLimits::from_env()?)
    }

    /// Loads a URDF file within `limits`: a larger file is refused before it is parsed (and a
    /// stream, such as a pipe, is read only up to the limit).
    pub fn read_file(path: impl AsRef<Path>, limits: &ReadLimits) -> Result<Robot, UrdfError> {
        let path = path.as_ref();
        let io = |source| UrdfError::Io {
            path: path.display().to_string(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let size = file.metadata().map_err(io)?.len();
        if size > limits.max_bytes {
            return Err(UrdfError::TooLarge {
                what: path.display().to_string(),
                size: Some(size),
                limit: limits.max_bytes,
            });
        }
        let mut bytes = Vec::new();
        file.take(limits.max_bytes.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(io)?;
        Robot::read_bytes(bytes, &path.display().to_string(), limits)
    }

    /// Loads a URDF document from the bytes of a file (`what` names it in errors) within
    /// `limits`, as [`Robot::read_file`] does once it has read them.
    pub fn read_bytes(bytes: Vec<u8>, what: &str, limits: &ReadLimits) -> Result<Robot, UrdfError> {
        if bytes.len() as u64 > limits.max_bytes {
            return Err(UrdfError::TooLarge {
                what: what.to_string(),
                size: None,
                limit: limits.max_bytes,
            });
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            UrdfError::Xml {
                line: 1 + valid.iter().filter(|&&b| b == b'\n').count(),
                within: String::new(),
                message: "the text is not UTF-8".into(),
            }
        })?;
        build::build(xml::read(&text, limits)?)
    }

    /// Loads a URDF document from a string within `limits`.
    pub fn read_str(xml: &str, limits: &ReadLimits) -> Result<Robot, UrdfError> {
        if xml.len() as u64 > limits.max_bytes {
            return Err(UrdfError::TooLarge {
                what: "the URDF text".into(),
                size: Some(xml.len() as u64),
                limit: limits.max_bytes,
            });
        }
        build::build(xml::read(xml, limits)?)
    }

    /// The model frame index of link `name` (its frame, on the body it belongs to).
    pub fn frame(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l == name)
    }

    /// The coordinate index of joint `name`, if it is movable.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c == name)
    }

    /// The limits of each joint coordinate, in coordinate order.
    pub fn coordinate_limits(&self) -> Vec<JointLimit> {
        let mut limits = vec![JointLimit::default(); self.coordinates.len()];
        for j in &self.joints {
            if let Some(c) = j.coordinate {
                limits[c] = j.limit;
            }
        }
        limits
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
            write!(f, "  q[{k}] {c} ({unit})")?;
            let limit = self.joints.iter().find(|j| &j.name == c).map(|j| j.limit);
            if let Some(l) = limit.filter(JointLimit::is_some) {
                let rate = if unit == "m" { "m/s" } else { "rad/s" };
                let force = if unit == "m" { "N" } else { "N·m" };
                let mut parts = Vec::new();
                if let Some((lo, hi)) = l.position {
                    parts.push(format!("[{lo}, {hi}] {unit}"));
                }
                if let Some(v) = l.velocity {
                    parts.push(format!("|rate| <= {v} {rate}"));
                }
                if let Some(e) = l.effort {
                    parts.push(format!("|effort| <= {e} {force}"));
                }
                write!(f, ", limits {}", parts.join(", "))?;
            }
            writeln!(f)?;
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
