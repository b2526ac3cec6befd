//! What the reader hands the builder: the links and joints of a document, each value with its
//! line and its text as written.

use spacearm_model::spatial::{Mat3, Pose, Vec3};

use crate::error::{UrdfError, shown};
use crate::limits::{MASS, MOMENT, PRODUCT};
use crate::{JointLimit, UrdfJointType};

/// A number as the file gives it.
#[derive(Clone, Debug)]
pub(crate) struct Number {
    pub value: f64,
    pub text: String,
    pub line: usize,
}

/// A link's `<inertial>`.
#[derive(Clone, Debug)]
pub(crate) struct InertialSpec {
    /// The inertial frame in the link frame.
    pub frame: Pose,
    pub mass: Number,
    /// `ixx, iyy, izz, ixy, ixz, iyz`.
    pub inertia: [Number; 6],
    /// The `<inertia>` line.
    pub inertia_line: usize,
}

impl InertialSpec {
    /// A mass and tensor of zeros: the link is only a frame.
    pub fn is_zero(&self) -> bool {
        self.mass.value == 0.0 && self.inertia.iter().all(|n| n.value == 0.0)
    }
}

/// A `<link>`.
#[derive(Clone, Debug)]
pub(crate) struct LinkSpec {
    pub name: String,
    pub line: usize,
    /// `None` without `<inertial>`, or with one of zero mass and tensor.
    pub inertial: Option<InertialSpec>,
    /// Its `<visual>` elements in file order.
    pub visuals: Vec<VisualSpec>,
}

/// A link's `<visual>`: the shape and its frame in the link frame.
#[derive(Clone, Debug)]
pub(crate) struct VisualSpec {
    pub origin: Pose,
    pub geometry: crate::Geometry,
}

/// A `<joint>`.
#[derive(Clone, Debug)]
pub(crate) struct JointSpec {
    pub name: String,
    pub line: usize,
    pub kind: UrdfJointType,
    pub origin: Pose,
    /// Link name and the line of `<parent>`.
    pub parent: (String, usize),
    /// Link name and the line of `<child>`.
    pub child: (String, usize),
    /// The axis, finite with a norm above 1e-6 (x without `<axis>`; normalised by the model).
    pub axis: Vec3,
    /// The `<limit>` (none without one, and for a fixed joint).
    pub limit: JointLimit,
}

/// What the model needs of a URDF document.
#[derive(Clone, Debug)]
pub(crate) struct Document {
    pub name: String,
    pub line: usize,
    pub links: Vec<LinkSpec>,
    pub joints: Vec<JointSpec>,
}

/// The mass and the tensor's entries within their ranges (named by attribute and line).
pub(crate) fn check_ranges(spec: &InertialSpec, element: &str) -> Result<(), UrdfError> {
    let keys = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"];
    let checks = std::iter::once((&spec.mass, "mass", "value", &MASS)).chain(
        spec.inertia
            .iter()
            .zip(keys)
            .enumerate()
            .map(|(k, (n, key))| (n, "inertia", key, if k < 3 { &MOMENT } else { &PRODUCT })),
    );
    for (n, tag, key, range) in checks {
        if !range.contains(n.value) {
            return Err(UrdfError::Attribute {
                line: n.line,
                element: element.to_string(),
                tag: tag.into(),
                attribute: key,
                value: shown(&n.text),
                expected: range.expected(),
            });
        }
    }
    Ok(())
}

/// The tensor `ixx .. iyz` as a matrix.
pub(crate) fn tensor(i: &[Number; 6]) -> Mat3 {
    let [xx, yy, zz, xy, xz, yz] = [0, 1, 2, 3, 4, 5].map(|k| i[k].value);
    Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}
