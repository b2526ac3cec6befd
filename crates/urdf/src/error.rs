//! Why a URDF could not be loaded: every error names the line, the element (the link or joint),
//! and for a value the attribute, the value as written and what was expected.

use spacearm_model::spatial::SpatialError;

use crate::limits::ReadLimits;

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
    /// The file is larger than [`ReadLimits::max_bytes`].
    #[error(
        "{what} is {size}: the URDF reader accepts at most {limit} bytes (raise it with the \
         environment variable {var}=BYTES, or ReadLimits::max_bytes in the library)",
        size = match size { Some(n) => format!("{n} bytes"), None => format!("more than {limit} bytes") },
        var = ReadLimits::MAX_BYTES_VAR
    )]
    TooLarge {
        /// The file, or "the URDF text".
        what: String,
        /// Its size, when known (a stream is read only up to the limit and one byte).
        size: Option<u64>,
        /// The limit.
        limit: u64,
    },
    /// Elements nested deeper than [`ReadLimits::max_depth`].
    #[error(
        "line {line}: <{tag}> is nested {depth} elements deep: the URDF reader accepts a depth of \
         at most {limit} (raise it with the environment variable {var}=LEVELS, or \
         ReadLimits::max_depth in the library)",
        var = ReadLimits::MAX_DEPTH_VAR
    )]
    TooDeep {
        /// The line of the start tag past the limit.
        line: usize,
        /// Its name.
        tag: String,
        /// Its depth (`<robot>` is 1).
        depth: usize,
        /// The limit.
        limit: usize,
    },
    /// A limit's environment variable that is not a whole number of at least 1.
    #[error("{variable} = {value:?}: expected a whole number of at least 1")]
    BadLimit {
        /// The variable.
        variable: &'static str,
        /// Its value.
        value: String,
    },
    /// The text is not well-formed XML, or not UTF-8.
    #[error("line {line}: {within}not well-formed XML: {message}")]
    Xml {
        /// Where the parser stopped.
        line: usize,
        /// The link or joint it was in (`"link 'arm': "`), or nothing.
        within: String,
        /// What it found.
        message: String,
    },
    /// The document is XML but not a `<robot>`.
    #[error("line {line}: {found}: expected a URDF document, one <robot> element")]
    NotRobot {
        /// Where.
        line: usize,
        /// What was found instead.
        found: String,
    },
    /// An attribute whose value is not what the element needs.
    #[error("line {line}: {element}: <{tag} {attribute}=\"{value}\">: expected {expected}")]
    Attribute {
        /// The line of the attribute's value.
        line: usize,
        /// The link or joint (`link 'arm'`, `joint 'elbow'`, or `robot 'name'`).
        element: String,
        /// The tag that holds the attribute (`mass`, `origin`, ...).
        tag: String,
        /// The attribute.
        attribute: &'static str,
        /// The value as written (shortened past 80 characters).
        value: String,
        /// What it should be.
        expected: String,
    },
    /// A required attribute or child element is missing.
    #[error("line {line}: {element}: <{tag}> has no {missing}: expected {expected}")]
    Missing {
        /// The line of the element that lacks it.
        line: usize,
        /// The link or joint.
        element: String,
        /// The element that lacks it.
        tag: String,
        /// What is missing (`attribute 'value'`, `<mass>`).
        missing: String,
        /// What it should have.
        expected: String,
    },
    /// A child element that may appear once appears again.
    #[error(
        "line {line}: {element}: a second <{tag}> (the first is on line {first_line}): expected at \
         most one"
    )]
    Repeated {
        /// The second one's line.
        line: usize,
        /// The link or joint.
        element: String,
        /// The repeated tag.
        tag: String,
        /// The first one's line.
        first_line: usize,
    },
    /// Two links, or two joints, share a name.
    #[error(
        "line {line}: two {kind}s are named '{name}' (the first is on line {first_line}): expected \
         unique {kind} names"
    )]
    DuplicateName {
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The name.
        name: String,
        /// The second one's line.
        line: usize,
        /// The first one's line.
        first_line: usize,
    },
    /// The robot has no `<link>`.
    #[error("line {line}: robot '{robot}' has no <link>: expected at least the base link")]
    NoLinks {
        /// The `<robot>` line.
        line: usize,
        /// The robot's name.
        robot: String,
    },
    /// More links than the model's frames.
    #[error(
        "line {line}: link '{link}' is the robot's link number {count}: the model holds at most \
         {max} links (each link is a named frame; spacearm_model::spatial::MAX_FRAMES)"
    )]
    TooManyLinks {
        /// The first link over the limit.
        link: String,
        /// Its line.
        line: usize,
        /// Its number (1-based).
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A joint refers to a link that does not exist.
    #[error(
        "line {line}: joint '{joint}' names {role} link '{link}', which is not a <link> of this robot"
    )]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The line of its `<parent>` or `<child>`.
        line: usize,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints (a closed loop or a link with two parents).
    #[error(
        "line {line}: link '{link}' is the child of joint '{first}' (line {first_line}) and of \
         joint '{second}': expected one parent per link (closed loops are not supported)"
    )]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// That joint's line.
        first_line: usize,
        /// The second one.
        second: String,
        /// Its line.
        line: usize,
    },
    /// Every link has a parent: the joints form a loop.
    #[error(
        "line {line}: every link is some joint's child, link '{link}' of joint '{joint}' too (a \
         closed loop): expected exactly one root link, the base"
    )]
    NoRoot {
        /// The first joint.
        joint: String,
        /// Its line.
        line: usize,
        /// Its child.
        link: String,
    },
    /// More than one link has no parent.
    #[error(
        "line {second_line}: links '{first}' (line {first_line}) and '{second}' both have no \
         parent joint: expected exactly one root link, the base (connect the others to it)"
    )]
    SeveralRoots {
        /// One root.
        first: String,
        /// Its line.
        first_line: usize,
        /// Another.
        second: String,
        /// Its line.
        second_line: usize,
    },
    /// Links that cannot be reached from the root (they form a loop among themselves).
    #[error(
        "line {line}: links {links:?}{} are not connected to the base '{root}' (their joints form \
         a closed loop): expected a tree",
        if *more > 0 { format!(" and {more} more") } else { String::new() }
    )]
    Disconnected {
        /// The base link.
        root: String,
        /// The first eight unreachable links.
        links: Vec<String>,
        /// How many more there are.
        more: usize,
        /// The first unreachable link's line.
        line: usize,
    },
    /// A `<mimic>` joint.
    #[error(
        "line {line}: joint '{joint}' mimics joint '{other}': expected independent joints (mimic \
         is not supported)"
    )]
    Mimic {
        /// The joint.
        joint: String,
        /// The `<mimic>` line.
        line: usize,
        /// The joint it mimics.
        other: String,
    },
    /// A moving link without mass.
    #[error(
        "line {line}: link '{link}' has no <inertial> (or a zero mass and tensor) but is a moving \
         body ({role}): expected an <inertial> with a positive mass"
    )]
    NoInertial {
        /// The link.
        link: String,
        /// Its line.
        line: usize,
        /// Why it moves: the base, or the child of which joint.
        role: String,
    },
    /// An inertia tensor that no rigid body has.
    #[error(
        "line {line}: link '{link}': <inertia {tensor}> (principal moments {principal:?} kg·m²) \
         is not {rule}: expected a symmetric positive definite tensor whose principal moments \
         satisfy I1 + I2 >= I3"
    )]
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// The `<inertia>` line.
        line: usize,
        /// Which rule it breaks.
        rule: &'static str,
        /// The tensor's attributes as written (`ixx="1" iyy="1" ...`).
        tensor: String,
        /// Its principal moments (kg·m²), ascending.
        principal: [f64; 3],
    },
    /// More movable joints than the model holds.
    #[error(
        "line {line}: joint '{joint}' is movable joint number {count}: the model holds at most \
         {max} joint coordinates (spacearm_model::spatial::MAX_JOINTS)"
    )]
    TooManyJoints {
        /// The first joint over the limit.
        joint: String,
        /// Its line.
        line: usize,
        /// Its number (1-based).
        count: usize,
        /// The limit.
        max: usize,
    },
    /// The model refused an element (not expected after the checks above).
    #[error("line {line}: {element}: {source}")]
    Model {
        /// The element.
        element: String,
        /// Its line.
        line: usize,
        /// The model's error.
        source: SpatialError,
    },
}

/// `text`, shortened to its first 80 characters and its length when longer (values and names
/// in messages: a hostile file must not make a message as large as itself).
pub(crate) fn shown(text: &str) -> String {
    const MAX: usize = 80;
    if text.chars().count() <= MAX {
        text.to_string()
    } else {
        let head: String = text.chars().take(MAX).collect();
        format!("{head}... ({} bytes)", text.len())
    }
}
