//! What the reader accepts: the size and nesting of a file ([`ReadLimits`], configurable), and
//! the range of every number that enters the dynamics ([`RANGES`], fixed).

use crate::error::UrdfError;

/// How large a URDF the reader accepts: its size in bytes and the depth of its XML nesting.
///
/// Both are checked while the file streams through the reader, before anything is built: the
/// size before the first byte is parsed, the depth at each start tag. Nothing in the reader
/// recurses, so a file gets the same answer on every thread, whatever its stack size, and a
/// raised limit costs memory in proportion to the file, never stack.
///
/// [`ReadLimits::default`] holds [`ReadLimits::DEFAULT_MAX_BYTES`] and
/// [`ReadLimits::DEFAULT_MAX_DEPTH`]; [`ReadLimits::from_env`] (what [`crate::Robot::from_file`]
/// and [`crate::Robot::from_urdf_str`] use) lets the environment variables
/// [`ReadLimits::MAX_BYTES_VAR`] and [`ReadLimits::MAX_DEPTH_VAR`] raise or lower them, for the
/// command line and Python as for a library.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReadLimits {
    /// The largest file read, in bytes.
    pub max_bytes: u64,
    /// The deepest nesting of elements, `<robot>` being depth 1 (a `<mesh>` in
    /// `<robot><link><visual><geometry>` is at depth 5).
    pub max_depth: usize,
}

impl ReadLimits {
    /// 4 MiB: over 300 times the largest shipped robot (13 KB), and more than any robot the
    /// model holds ([`spacearm_model::spatial::MAX_FRAMES`] links) needs, with visuals and
    /// comments.
    pub const DEFAULT_MAX_BYTES: u64 = 4 << 20;
    /// 500 levels, the element depth past which TinyXML-2 (`TINYXML2_MAX_ELEMENT_DEPTH` of its
    /// current releases; the XML parser of urdfdom and of Bullet's URDF importer) refuses a
    /// document, so a file this reader accepts is not refused there for its nesting. URDF's own
    /// elements nest 5 deep; plugins and extensions add a few levels.
    pub const DEFAULT_MAX_DEPTH: usize = 500;
    /// The environment variable that sets [`ReadLimits::max_bytes`] (a whole number of bytes).
    pub const MAX_BYTES_VAR: &'static str = "SPACEARM_URDF_MAX_BYTES";
    /// The environment variable that sets [`ReadLimits::max_depth`] (a whole number of levels).
    pub const MAX_DEPTH_VAR: &'static str = "SPACEARM_URDF_MAX_DEPTH";

    /// The defaults, with each limit replaced by its environment variable when that is set.
    /// A variable that is not a whole number of at least 1 is an error naming it.
    pub fn from_env() -> Result<ReadLimits, UrdfError> {
        let read = |variable: &'static str| -> Result<Option<u64>, UrdfError> {
            let Some(value) = std::env::var_os(variable) else {
                return Ok(None);
            };
            let text = value.to_string_lossy().into_owned();
            match text.trim().parse::<u64>() {
                Ok(n) if n >= 1 => Ok(Some(n)),
                _ => Err(UrdfError::BadLimit {
                    variable,
                    value: text,
                }),
            }
        };
        let mut limits = ReadLimits::default();
        if let Some(n) = read(Self::MAX_BYTES_VAR)? {
            limits.max_bytes = n;
        }
        if let Some(n) = read(Self::MAX_DEPTH_VAR)? {
            limits.max_depth = usize::try_from(n).unwrap_or(usize::MAX);
        }
        Ok(limits)
    }
}

impl Default for ReadLimits {
    fn default() -> Self {
        ReadLimits {
            max_bytes: Self::DEFAULT_MAX_BYTES,
            max_depth: Self::DEFAULT_MAX_DEPTH,
        }
    }
}

/// One kind of number a URDF gives the dynamics, and the magnitudes accepted for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// What it is, in words.
    pub quantity: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// The smallest magnitude accepted (0 when zero is allowed).
    pub min: f64,
    /// The largest magnitude accepted.
    pub max: f64,
    /// Whether negative values are accepted (with magnitudes in the same range).
    pub signed: bool,
}

impl Range {
    /// Whether `x` lies in the range.
    pub fn contains(&self, x: f64) -> bool {
        let m = if self.signed { x.abs() } else { x };
        m <= self.max && (m >= self.min || (self.min == 0.0 && m == 0.0))
    }

    /// What the range accepts, in words ("a mass in [1e-9, 1e9] kg").
    pub fn expected(&self) -> String {
        if self.signed {
            format!(
                "{} of magnitude at most {:e} {}",
                self.quantity, self.max, self.unit
            )
        } else {
            format!(
                "{} in [{:e}, {:e}] {}",
                self.quantity, self.min, self.max, self.unit
            )
        }
    }
}

/// A link's mass (`<mass value>`).
pub const MASS: Range = Range {
    quantity: "a mass",
    unit: "kg",
    min: 1e-9,
    max: 1e9,
    signed: false,
};
/// A moment of inertia about the centre of mass (`ixx`, `iyy`, `izz`; the products `ixy`,
/// `ixz`, `iyz` are bounded by them, the tensor being positive definite).
pub const MOMENT: Range = Range {
    quantity: "a moment of inertia",
    unit: "kg·m²",
    min: 1e-24,
    max: 1e24,
    signed: false,
};
/// A product of inertia (`ixy`, `ixz`, `iyz`).
pub const PRODUCT: Range = Range {
    quantity: "a product of inertia",
    unit: "kg·m²",
    min: 0.0,
    max: 1e24,
    signed: true,
};
/// A component of an `<origin xyz>` (a joint's placement, or a centre of mass).
pub const LENGTH: Range = Range {
    quantity: "a length",
    unit: "m",
    min: 0.0,
    max: 1e6,
    signed: true,
};

/// Every range, for the documentation and the tests.
///
/// Why these: any robot the model holds (at most [`spacearm_model::spatial::MAX_FRAMES`] links)
/// built from numbers within them has finite dynamics, with room to spare.
/// - At the top, a point at most `32 · 2 · √3 · 1e6 m ≈ 1.1e8 m` from the base carries at most
///   `1e9 kg`, so no entry of the inertia matrix exceeds `32 · (3e24 + 1e9 · (1.1e8)²) ≈ 4e26`
///   (kg·m², kg·m or kg) at any configuration, and the bias forces stay finite for rates up to
///   about 1e140 rad/s.
/// - At the bottom, a joint's articulated inertia is (in exact arithmetic) at least its body's
///   mass (prismatic) or smallest principal moment (revolute), and the model refuses a smallest
///   moment below 1e-12 of the trace, so at least `1e-12 · 3e-24 = 3e-36`: efforts below 1e270
///   give finite accelerations. Zero and subnormal masses and moments, which make the
///   accelerations of the smallest effort infinite, are refused.
///
/// Angles (`rpy`) may be any finite number and axes any finite non-zero vector (both are
/// normalised: a rotation is always finite). The ranges are far beyond any spacecraft (the
/// International Space Station is 4.2e5 kg and 109 m across) and are not configurable.
/// `tests/ranges.rs` checks each end, and that robots drawn across them have finite dynamics.
pub const RANGES: [Range; 4] = [MASS, MOMENT, PRODUCT, LENGTH];
