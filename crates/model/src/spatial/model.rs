//! The constant description of a free-floating tree: bodies, joints, inertias and named frames
//! (the "model" half of Pinocchio's model/data split; the workspace is [`super::SpatialData`]).

use core::fmt;

use super::algebra::{Mat3, Motion, Pose, SpatialInertia, Vec3, rotation_about};
use super::{MAX_BODIES, MAX_FRAMES, MAX_JOINTS};

/// The kind of a one-degree-of-freedom joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (coordinate in rad, rate in rad/s, effort in N·m).
    Revolute,
    /// Translation along the axis (coordinate in m, rate in m/s, effort in N).
    Prismatic,
}

/// A one-degree-of-freedom joint between a body and its parent.
///
/// As in URDF, the joint frame is the child body's frame: at `q = 0` it sits at the body's
/// [`Body::placement`] in its parent, and the joint moves it about/along `axis` (a unit vector in
/// the child frame, which the motion leaves unchanged).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the child (joint) frame.
    pub axis: Vec3,
}

impl Joint {
    /// The joint's motion subspace `S` in the child frame: `(a, 0)` for a revolute joint whose
    /// axis passes through the child origin, `(0, a)` for a prismatic one.
    #[inline]
    pub fn motion_subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion::new(self.axis, Vec3::zeros()),
            JointKind::Prismatic => Motion::new(Vec3::zeros(), self.axis),
        }
    }

    /// The joint's own displacement at coordinate `q` (rad or m), as a pose of the moved child
    /// frame in the frame it had at `q = 0`.
    #[inline]
    pub fn displacement(&self, q: f64) -> Pose {
        match self.kind {
            JointKind::Revolute => Pose::new(rotation_about(&self.axis, q), Vec3::zeros()),
            JointKind::Prismatic => Pose::new(Mat3::identity(), self.axis * q),
        }
    }
}

/// One moving body of the tree. Body 0 is the base; every other body hangs from a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Index of the parent body (`parent < index`; unused for the base).
    pub parent: usize,
    /// The joint's frame at `q = 0` in the parent body's frame (URDF `<joint><origin>`).
    pub placement: Pose,
    /// The joint connecting this body to its parent (unused for the base).
    pub joint: Joint,
    /// The index of this joint's coordinate in `q` (0-based; unused for the base).
    pub coordinate: usize,
    /// The body's spatial inertia about its own frame origin, in its own coordinates, including
    /// everything rigidly fixed to it.
    pub inertia: SpatialInertia,
    /// Cached for the kinematics: the inertia as mass, centre of mass and tensor about it.
    pub(crate) com: Vec3,
    pub(crate) inertia_about_com: Mat3,
    /// Cached for the kinematics: `R_p [a]×` and `R_p [a]×²`, so that a revolute joint's local
    /// rotation is `R_p + sin q · R_p[a]× + (1 - cos q) · R_p[a]×²` (Rodrigues).
    pub(crate) rotation_k: Mat3,
    pub(crate) rotation_k2: Mat3,
}

impl Body {
    /// Refreshes the cached forms after the inertia or the joint changed.
    fn refresh(&mut self) {
        self.com = self.inertia.com();
        self.inertia_about_com = self.inertia.inertia_about_com();
        let k = super::algebra::skew(&self.joint.axis);
        self.rotation_k = self.placement.rotation * k;
        self.rotation_k2 = self.placement.rotation * (k * k);
    }
}

/// A named frame rigidly attached to a body (an end effector, a sensor, a merged link).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The body it is attached to.
    pub body: usize,
    /// Its pose in that body's frame.
    pub placement: Pose,
}

/// Why a spatial model could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpatialError {
    /// More bodies (base included) than [`MAX_BODIES`], or joints than [`MAX_JOINTS`].
    TooManyBodies {
        /// The fixed maximum.
        max: usize,
    },
    /// More frames than [`MAX_FRAMES`].
    TooManyFrames {
        /// The fixed maximum.
        max: usize,
    },
    /// A parent index that is not an existing body.
    UnknownParent {
        /// The index given.
        parent: usize,
    },
    /// A coordinate index out of range or already taken.
    BadCoordinate {
        /// The index given.
        coordinate: usize,
    },
    /// The coordinates of the added bodies are not `0..n` each exactly once.
    IncompleteCoordinates,
    /// A joint axis of (nearly) zero or non-finite length.
    ZeroAxis {
        /// Its length.
        norm: f64,
    },
    /// A mass that is not finite and positive (kg).
    NonPositiveMass {
        /// The mass.
        mass: f64,
    },
    /// An inertia tensor about the centre of mass that is not symmetric positive definite, or
    /// breaks the triangle inequality `I1 + I2 >= I3` of its principal moments (kg·m²).
    NonPhysicalInertia {
        /// Which rule it broke, in words.
        rule: &'static str,
        /// The smallest principal value (kg·m²) of the matrix the rule tests (the inertia, or
        /// `tr(I)/2 · 1 - I` for the triangle inequality).
        smallest: f64,
    },
    /// A non-finite number in a pose or a centre of mass.
    NonFinite,
    /// A reduced model's coordinate count `N` does not fit the model.
    WrongSize {
        /// The size the model needs.
        expected: usize,
        /// The size asked for.
        got: usize,
    },
}

impl fmt::Display for SpatialError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpatialError::TooManyBodies { max } => {
                write!(
                    f,
                    "too many bodies: at most {max} (the base and {} joints)",
                    max - 1
                )
            }
            SpatialError::TooManyFrames { max } => write!(f, "too many frames: at most {max}"),
            SpatialError::UnknownParent { parent } => write!(f, "no body {parent} to attach to"),
            SpatialError::BadCoordinate { coordinate } => {
                write!(f, "coordinate {coordinate} is out of range or already used")
            }
            SpatialError::IncompleteCoordinates => {
                write!(f, "the joint coordinates are not 0..n, each exactly once")
            }
            SpatialError::ZeroAxis { norm } => {
                write!(
                    f,
                    "joint axis has length {norm}: expected a non-zero vector"
                )
            }
            SpatialError::NonPositiveMass { mass } => {
                write!(f, "mass {mass} kg: expected a finite positive mass")
            }
            SpatialError::NonPhysicalInertia { rule, smallest } => {
                write!(
                    f,
                    "inertia breaks `{rule}` (smallest principal value {smallest:e} kg·m²)"
                )
            }
            SpatialError::NonFinite => write!(f, "a pose or centre of mass is not finite"),
            SpatialError::WrongSize { expected, got } => {
                write!(f, "the model needs {expected} coordinates, not {got}")
            }
        }
    }
}

impl core::error::Error for SpatialError {}

/// Smallest eigenvalue of a symmetric 3 × 3 matrix (closed form, trigonometric method).
fn smallest_eigenvalue(a: &Mat3) -> f64 {
    let sq = |x: f64| x * x;
    let p1 = sq(a[(0, 1)]) + sq(a[(0, 2)]) + sq(a[(1, 2)]);
    let q = a.trace() / 3.0;
    if p1 == 0.0 {
        return a[(0, 0)].min(a[(1, 1)]).min(a[(2, 2)]);
    }
    let p2 = sq(a[(0, 0)] - q) + sq(a[(1, 1)] - q) + sq(a[(2, 2)] - q) + 2.0 * p1;
    let p = crate::math::sqrt(p2 / 6.0);
    let b = (a - Mat3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = crate::math::acos(r) / 3.0;
    // Eigenvalues q + 2p cos(phi + 2πk/3); the smallest is k = 1.
    q + 2.0 * p * crate::math::cos(phi + 2.0 * core::f64::consts::PI / 3.0)
}

/// A rigid body's inertial parameters as a file gives them, validated: mass (kg), centre of
/// mass (m, body frame) and inertia tensor about the centre of mass (kg·m², body frame).
///
/// Validation: the mass is finite and positive; the tensor is finite, symmetric (to 1e-12
/// relative), positive definite with its smallest principal moment above 1e-12 of the trace,
/// and its principal moments satisfy the triangle inequality `I1 + I2 >= I3` (equivalently,
/// `tr(I)/2 · 1 - I`, the second moment of the mass distribution, is positive semi-definite) to
/// 1e-12 of the trace, so that ideal laminae pass. Every rule is relative, and the tests run on the
/// tensor scaled by a power of two (exact) so that its largest entry is about 1: the verdict is
/// the same at every scale of the float range, subnormal to `f64::MAX`, and no square or product
/// overflows on the way. The inertia about the frame origin (`m |c|²` added) must be finite too.
pub fn rigid_inertia(
    mass: f64, com: Vec3, inertia_about_com: Mat3,
) -> Result<SpatialInertia, SpatialError> {
    if !(mass.is_finite() && mass > 0.0) {
        return Err(SpatialError::NonPositiveMass { mass });
    }
    if !com.iter().all(|x| x.is_finite()) {
        return Err(SpatialError::NonFinite);
    }
    let i = inertia_about_com;
    if !i.iter().all(|x| x.is_finite()) {
        return Err(SpatialError::NonPhysicalInertia {
            rule: "finite",
            smallest: f64::NAN,
        });
    }
    let largest = i.amax();
    if largest == 0.0 {
        return Err(SpatialError::NonPhysicalInertia {
            rule: "positive definite",
            smallest: 0.0,
        });
    }
    // 2^-e scales the largest entry into [0.5, 1): exact for every entry that stays normal, and
    // the entries that underflow are below 2^-1074 of the largest, far below every tolerance.
    let (_, e) = libm::frexp(largest);
    let s = i.map(|x| libm::scalbn(x, -e));
    let unscaled = |x: f64| libm::scalbn(x, e);
    if (s - s.transpose()).amax() > 1e-12 * s.amax() {
        return Err(SpatialError::NonPhysicalInertia {
            rule: "symmetric",
            smallest: f64::NAN,
        });
    }
    let s = (s + s.transpose()) * 0.5;
    let tol = 1e-12 * s.trace();
    let not_definite = |smallest: f64| SpatialError::NonPhysicalInertia {
        rule: "positive definite",
        smallest: unscaled(smallest),
    };
    let principal = smallest_eigenvalue(&s);
    if principal.is_nan() || principal <= 0.0 {
        return Err(not_definite(principal));
    }
    let sigma = Mat3::identity() * (0.5 * s.trace()) - s;
    let smallest = smallest_eigenvalue(&sigma);
    if smallest.is_nan() || smallest < -tol {
        return Err(SpatialError::NonPhysicalInertia {
            rule: "I1 + I2 >= I3 (triangle inequality)",
            smallest: unscaled(smallest),
        });
    }
    // Definite to the tolerance too (checked after the triangle inequality, the rule a tensor
    // such as diag(1e308, 1.5, 1.5) breaks first).
    if principal <= tol {
        return Err(not_definite(principal));
    }
    // Kept as given, symmetrised: (I + Iᵀ)/2, or I/2 + Iᵀ/2 where the sum overflows.
    let symmetric = (i + i.transpose()) * 0.5;
    let symmetric = if symmetric.iter().all(|x| x.is_finite()) {
        symmetric
    } else {
        i * 0.5 + i.transpose() * 0.5
    };
    let inertia = SpatialInertia::from_mass_com_inertia(mass, com, symmetric);
    if !(inertia.first_moment.iter().all(|x| x.is_finite())
        && inertia.rotational.iter().all(|x| x.is_finite()))
    {
        return Err(SpatialError::NonPhysicalInertia {
            rule: "finite about the frame origin (m |c|² overflows)",
            smallest: f64::NAN,
        });
    }
    Ok(inertia)
}

/// A free-floating tree of rigid bodies: the base (body 0, six unactuated or base-actuated
/// degrees of freedom) and up to [`MAX_JOINTS`] bodies on one-degree-of-freedom joints, plus up
/// to [`MAX_FRAMES`] named frames. Constant after building; fixed size, no allocation.
///
/// Bodies are stored parents first (`parent < index`), which every recursion relies on; the
/// joint coordinates may be numbered in any order ([`Body::coordinate`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialModel {
    pub(crate) n_bodies: usize,
    pub(crate) bodies: [Body; MAX_BODIES],
    /// `ancestors[i]` has bit `j` set when body `j` is body `i` or one of its ancestors.
    pub(crate) ancestors: [u32; MAX_BODIES],
    /// `body_of[k]`: the body whose joint has coordinate `k`.
    pub(crate) body_of: [usize; MAX_JOINTS],
    pub(crate) n_frames: usize,
    pub(crate) frames: [Frame; MAX_FRAMES],
    pub(crate) total_mass: f64,
}

const PLACEHOLDER_BODY: Body = Body {
    parent: 0,
    placement: Pose::IDENTITY,
    joint: Joint {
        kind: JointKind::Revolute,
        axis: Vec3::new(0.0, 0.0, 1.0),
    },
    coordinate: usize::MAX,
    inertia: SpatialInertia::ZERO,
    com: Vec3::new(0.0, 0.0, 0.0),
    inertia_about_com: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    rotation_k: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    rotation_k2: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
};

impl SpatialModel {
    /// A model with only the base, of the given inertia (in the base frame; see
    /// [`rigid_inertia`]).
    pub fn new(base_inertia: SpatialInertia) -> Self {
        let mut bodies = [PLACEHOLDER_BODY; MAX_BODIES];
        bodies[0].inertia = base_inertia;
        bodies[0].refresh();
        let mut ancestors = [0u32; MAX_BODIES];
        ancestors[0] = 1;
        SpatialModel {
            n_bodies: 1,
            bodies,
            ancestors,
            body_of: [usize::MAX; MAX_JOINTS],
            n_frames: 0,
            frames: [Frame {
                body: 0,
                placement: Pose::IDENTITY,
            }; MAX_FRAMES],
            total_mass: base_inertia.mass,
        }
    }

    /// Adds a body on a joint and returns its index. `placement` is the joint frame at `q = 0`
    /// in the parent's frame, `axis` is normalised (it must not be zero), `coordinate` is the
    /// index of this joint in `q`, and `inertia` is about the new body's origin, in its frame.
    pub fn add_body(
        &mut self, parent: usize, placement: Pose, kind: JointKind, axis: Vec3, coordinate: usize,
        inertia: SpatialInertia,
    ) -> Result<usize, SpatialError> {
        if self.n_bodies >= MAX_BODIES {
            return Err(SpatialError::TooManyBodies { max: MAX_BODIES });
        }
        if parent >= self.n_bodies {
            return Err(SpatialError::UnknownParent { parent });
        }
        if coordinate >= MAX_JOINTS || self.body_of[coordinate] != usize::MAX {
            return Err(SpatialError::BadCoordinate { coordinate });
        }
        let norm = axis.norm();
        if !(norm.is_finite() && norm > 1e-12) {
            return Err(SpatialError::ZeroAxis { norm });
        }
        if !(placement.rotation.iter().all(|x| x.is_finite())
            && placement.translation.iter().all(|x| x.is_finite()))
        {
            return Err(SpatialError::NonFinite);
        }
        let index = self.n_bodies;
        self.bodies[index] = Body {
            parent,
            placement,
            joint: Joint {
                kind,
                axis: axis / norm,
            },
            coordinate,
            inertia,
            ..PLACEHOLDER_BODY
        };
        self.bodies[index].refresh();
        self.ancestors[index] = self.ancestors[parent] | (1 << index);
        self.body_of[coordinate] = index;
        self.n_bodies += 1;
        self.total_mass += inertia.mass;
        Ok(index)
    }

    /// Rigidly adds `inertia` (given in a frame placed at `placement` in `body`'s frame) to
    /// `body`: how a link on a fixed joint is merged into its parent.
    pub fn add_fixed_inertia(
        &mut self, body: usize, placement: &Pose, inertia: &SpatialInertia,
    ) -> Result<(), SpatialError> {
        if body >= self.n_bodies {
            return Err(SpatialError::UnknownParent { parent: body });
        }
        self.bodies[body].inertia += inertia.act(placement);
        self.bodies[body].refresh();
        self.total_mass += inertia.mass;
        Ok(())
    }

    /// Adds a frame fixed to `body` at `placement` and returns its index.
    pub fn add_frame(&mut self, body: usize, placement: Pose) -> Result<usize, SpatialError> {
        if self.n_frames >= MAX_FRAMES {
            return Err(SpatialError::TooManyFrames { max: MAX_FRAMES });
        }
        if body >= self.n_bodies {
            return Err(SpatialError::UnknownParent { parent: body });
        }
        self.frames[self.n_frames] = Frame { body, placement };
        self.n_frames += 1;
        Ok(self.n_frames - 1)
    }

    /// Checks that the joint coordinates are exactly `0..n` (call after the last
    /// [`add_body`](Self::add_body)); returns the model.
    pub fn finish(self) -> Result<Self, SpatialError> {
        if (0..self.joint_count()).any(|k| self.body_of[k] == usize::MAX) {
            return Err(SpatialError::IncompleteCoordinates);
        }
        Ok(self)
    }

    /// Number of bodies including the base.
    pub fn body_count(&self) -> usize {
        self.n_bodies
    }

    /// Number of joint coordinates `n` (one per body after the base).
    pub fn joint_count(&self) -> usize {
        self.n_bodies - 1
    }

    /// Number of velocity coordinates of the whole floating system, `6 + n`.
    pub fn dof(&self) -> usize {
        5 + self.n_bodies
    }

    /// The bodies, base first, parents before children.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies[..self.n_bodies]
    }

    /// The body moved by joint coordinate `k`.
    pub fn body_of_coordinate(&self, k: usize) -> usize {
        self.body_of[k]
    }

    /// The named frames.
    pub fn frames(&self) -> &[Frame] {
        &self.frames[..self.n_frames]
    }

    /// Total mass of the system (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// Whether body `a` is body `b` or one of its ancestors.
    #[inline]
    pub fn is_ancestor(&self, a: usize, b: usize) -> bool {
        self.ancestors[b] >> a & 1 == 1
    }

    /// The leaves of the tree (bodies without children), in index order, as a bit set.
    pub fn leaves(&self) -> u32 {
        let mut has_child = 0u32;
        for b in &self.bodies[1..self.n_bodies] {
            has_child |= 1 << b.parent;
        }
        let all = if self.n_bodies == 32 {
            u32::MAX
        } else {
            (1u32 << self.n_bodies) - 1
        };
        all & !has_child
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_validation() {
        let com = Vec3::zeros();
        let ok = Mat3::from_diagonal(&Vec3::new(1.0, 2.0, 2.5));
        assert!(rigid_inertia(2.0, com, ok).is_ok());
        // A lamina: I3 = I1 + I2 exactly passes.
        assert!(rigid_inertia(2.0, com, Mat3::from_diagonal(&Vec3::new(1.0, 2.0, 3.0))).is_ok());
        assert!(matches!(
            rigid_inertia(0.0, com, ok),
            Err(SpatialError::NonPositiveMass { .. })
        ));
        assert!(matches!(
            rigid_inertia(f64::NAN, com, ok),
            Err(SpatialError::NonPositiveMass { .. })
        ));
        assert!(matches!(
            rigid_inertia(1.0, com, Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 2.5))),
            Err(SpatialError::NonPhysicalInertia { rule, .. }) if rule.starts_with("I1")
        ));
        assert!(matches!(
            rigid_inertia(1.0, com, Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 0.5))),
            Err(SpatialError::NonPhysicalInertia {
                rule: "positive definite",
                ..
            })
        ));
        let mut asym = ok;
        asym[(0, 1)] = 0.1;
        assert!(matches!(
            rigid_inertia(1.0, com, asym),
            Err(SpatialError::NonPhysicalInertia {
                rule: "symmetric",
                ..
            })
        ));
        // Smallest eigenvalue of a rotated tensor.
        let r = rotation_about(&Vec3::new(0.6, 0.0, 0.8), 0.9);
        let i = r * Mat3::from_diagonal(&Vec3::new(0.7, 2.0, 2.5)) * r.transpose();
        assert!((smallest_eigenvalue(&i) - 0.7).abs() < 1e-13);
    }

    fn verdict(mass: f64, com: Vec3, i: Mat3) -> Result<(), &'static str> {
        match rigid_inertia(mass, com, i) {
            Ok(_) => Ok(()),
            Err(SpatialError::NonPhysicalInertia { rule, .. }) => Err(rule),
            Err(e) => panic!("unexpected {e:?}"),
        }
    }

    const TRIANGLE: &str = "I1 + I2 >= I3 (triangle inequality)";

    #[test]
    fn the_top_and_the_bottom_of_the_float_range_get_the_exact_verdict() {
        let z = Vec3::zeros();
        let diag = |a: f64, b: f64, c: f64| Mat3::from_diagonal(&Vec3::new(a, b, c));
        // Symmetrising (I + Iᵀ)/2 overflowed to infinity here, and the NaN it made passed.
        assert_eq!(verdict(4.0, z, diag(1e308, 1.5, 1.5)), Err(TRIANGLE));
        assert_eq!(verdict(4.0, z, diag(f64::MAX, 1.5, 1.5)), Err(TRIANGLE));
        assert_eq!(verdict(4.0, z, diag(1e300, 1.5, 1.5)), Err(TRIANGLE));
        // Physical at the top of the range: accepted, and its spatial inertia is finite.
        let top = rigid_inertia(1.0, z, diag(f64::MAX, f64::MAX, f64::MAX)).unwrap();
        assert!(top.matrix().iter().all(|x| x.is_finite()));
        assert_eq!(
            verdict(1.0, z, diag(f64::MAX, f64::MAX / 2.0, f64::MAX / 2.0)),
            Ok(())
        );
        // A lamina at both ends, and in subnormal numbers exact multiples of 2^-1074.
        let tiny = f64::from_bits(1);
        assert_eq!(verdict(1.0, z, diag(1e307, 2e307, 3e307)), Ok(()));
        assert_eq!(
            verdict(1.0, z, diag(3.0 * tiny, 4.0 * tiny, 7.0 * tiny)),
            Ok(())
        );
        assert_eq!(
            verdict(1.0, z, diag(3.0 * tiny, 4.0 * tiny, 5.0 * tiny)),
            Ok(())
        );
        assert_eq!(verdict(1.0, z, diag(tiny, tiny, 3.0 * tiny)), Err(TRIANGLE));
        assert_eq!(
            verdict(1.0, z, diag(0.0, tiny, tiny)),
            Err("positive definite")
        );
        assert_eq!(verdict(1.0, z, Mat3::zeros()), Err("positive definite"));
        // Mixed scales: a moment 1e-14 of the trace is not positive definite to 1e-12.
        assert_eq!(
            verdict(1.0, z, diag(1.0, 1.0, 1e-14)),
            Err("positive definite")
        );
        assert_eq!(
            verdict(1.0, z, diag(1e308, 1e308, 1e-308)),
            Err("positive definite")
        );
        assert_eq!(verdict(1.0, z, diag(1.0, 1.0, 1e-9)), Ok(()));
        // Non-finite entries, and an inertia about the origin whose m |c|² overflows.
        assert_eq!(
            verdict(1.0, z, diag(f64::INFINITY, 1.0, 1.0)),
            Err("finite")
        );
        assert_eq!(verdict(1.0, z, diag(f64::NAN, 1.0, 1.0)), Err("finite"));
        let far = Vec3::new(1e200, 0.0, 0.0);
        assert!(
            verdict(1.0, far, diag(1.0, 1.0, 1.0))
                .unwrap_err()
                .starts_with("finite about")
        );
        // Asymmetry is relative at every scale.
        let mut asym = diag(1e300, 1e300, 1e300);
        asym[(0, 1)] = 1e289;
        assert_eq!(verdict(1.0, z, asym), Err("symmetric"));
        asym[(0, 1)] = 1e287;
        assert_eq!(verdict(1.0, z, asym), Ok(()));
    }

    const PD: Result<(), &str> = Err("positive definite");
    const BREAKS_TRIANGLE: Result<(), &str> = Err(TRIANGLE);

    /// What a tensor with principal moments `l` (any order) is, exactly, in the order the rules
    /// are checked: accepted when positive definite with a margin and within the triangle
    /// inequality or on it, else the rule it breaks first (either, for a moment within rounding
    /// of zero that also breaks the triangle inequality); `None` near a tolerance (undecided).
    fn exact(l: [f64; 3]) -> Option<&'static [Result<(), &'static str>]> {
        let mut l = l;
        l.sort_by(f64::total_cmp);
        let trace = l[0] + l[1] + l[2];
        let slack = l[0] + l[1] - l[2];
        if l[0] <= 0.0 {
            Some(&[PD])
        } else if slack < -1e-9 * trace {
            Some(if l[0] < 1e-11 * trace {
                &[PD, BREAKS_TRIANGLE]
            } else {
                &[BREAKS_TRIANGLE]
            })
        } else if slack != 0.0 && slack <= 1e-9 * trace {
            None
        } else if l[0] < 1e-13 * trace {
            Some(&[PD])
        } else if l[0] < 1e-11 * trace {
            None
        } else {
            Some(&[Ok(())])
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 4000,
            failure_persistence: None,
            ..Default::default()
        })]

        /// Tensors of known principal moments, turned by any rotation and scaled by any power of
        /// two that keeps every moment above 2^-1040 (30 bits of precision left in subnormals,
        /// within the 1e-9 margins) and finite: the check's verdict is the exact one at every scale, and
        /// what it accepts has a finite spatial inertia and a finite inertia matrix.
        #[test]
        fn the_verdict_is_exact_at_every_scale(
            a in 1e-3f64..1.0, b in 1e-3f64..1.0, c in 1e-3f64..2.0,
            lamina in proptest::bool::weighted(0.2), thin in proptest::bool::weighted(0.1),
            axis in proptest::array::uniform3(-1.0f64..1.0), angle in -3.2f64..3.2,
            k in -1030i32..1022, mass in 1e-300f64..1e300,
        ) {
            let c = if lamina { a + b } else { c };
            let a = if thin { a * 1e-14 } else { a };
            let l = [a, b, c];
            let Some(expected) = exact(l) else { return Ok(()) };
            let axis = Vec3::from(axis);
            let r = if axis.norm() > 1e-3 { rotation_about(&axis.normalize(), angle) } else { Mat3::identity() };
            let exactly_diagonal = axis.norm() <= 1e-3;
            let d = Mat3::from_diagonal(&Vec3::from(l));
            let turned = if exactly_diagonal { d } else { r * d * r.transpose() };
            // A lamina turned by a rotation is a lamina only to rounding: skip the band.
            if lamina && !exactly_diagonal {
                return Ok(());
            }
            let scaled = turned.map(|x| libm::scalbn(x, k));
            let least = l.iter().fold(f64::INFINITY, |m, x| m.min(*x));
            proptest::prop_assume!(libm::scalbn(least, k) >= libm::scalbn(1.0, -1040));
            proptest::prop_assume!(scaled.iter().all(|x| x.is_finite()));
            let com = Vec3::zeros();
            let got = verdict(mass, com, scaled);
            proptest::prop_assert!(expected.contains(&got), "{:?} 2^{}: {:?}", l, k, got);
            if got.is_ok() {
                let inertia = rigid_inertia(mass, com, scaled).unwrap();
                proptest::prop_assert!(inertia.matrix().iter().all(|x| x.is_finite()));
                let model = SpatialModel::new(inertia);
                let mut data = super::super::SpatialData::new();
                super::super::kinematics(&model, &mut data, &[]);
                super::super::crba(&model, &mut data);
                let h = &data.mass;
                proptest::prop_assert!((0..6).all(|i| (0..6).all(|j| h[i][j].is_finite())));
            }
        }
    }
}
