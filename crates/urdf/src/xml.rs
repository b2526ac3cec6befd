//! The streaming reader: URDF text to the links and joints the model needs, with the line of
//! every element and value (quick-xml's pull parser; nothing here recurses, and the nesting
//! depth is checked at each start tag, so the stack never grows with the file).
//!
//! Read: `<robot name version>`; its `<link name>` children with their `<inertial>` (`<origin
//! xyz rpy>`, `<mass value>`, `<inertia ixx .. izz>`); its `<joint name type>` children with
//! `<origin xyz rpy>`, `<parent link>`, `<child link>`, `<axis xyz>` and `<mimic>` (refused); a
//! link's `<visual>` elements (see [`visual`]). Every
//! other element is skipped (checked only to be well-formed XML and within the depth limit),
//! and so are unknown attributes. An `<origin quat_xyzw>` is read from URDF version 1.1 on.

use std::collections::{HashMap, HashSet};

use quick_xml::events::{BytesStart, Event};
use spacearm_model::spatial::{Pose, Vec3, quaternion_to_rotation};

use crate::document::{Document, InertialSpec, JointSpec, LinkSpec, Number, check_ranges};
use crate::error::{UrdfError, shown};
use crate::limits::{LENGTH, MASS, MOMENT, PRODUCT, Range, ReadLimits};
use crate::{JointLimit, UrdfJointType};

mod visual;

/// Line numbers of byte offsets, counted from the last offset asked for (the reader asks in
/// nearly increasing order: backwards only within a tag), so the whole text is scanned about once.
struct Lines<'a> {
    text: &'a str,
    offset: usize,
    line: usize,
}

impl<'a> Lines<'a> {
    fn at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        let newlines = |a: usize, b: usize| {
            self.text.as_bytes()[a..b]
                .iter()
                .filter(|&&c| c == b'\n')
                .count()
        };
        if offset >= self.offset {
            self.line += newlines(self.offset, offset);
        } else {
            self.line -= newlines(offset, self.offset);
        }
        self.offset = offset;
        self.line
    }

    /// The offset of `part` when it is a slice of the text (the values quick-xml borrows).
    fn offset_of(&self, part: &[u8], fallback: usize) -> usize {
        let start = self.text.as_ptr() as usize;
        let at = part.as_ptr() as usize;
        if at >= start && at + part.len() <= start + self.text.len() {
            at - start
        } else {
            fallback
        }
    }
}

/// What an open element is to the reader.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Open {
    Robot,
    Link(usize),
    Inertial,
    Visual,
    Geometry,
    Joint(usize),
    Skipped,
}

/// A link's `<inertial>` while it is read.
#[derive(Default)]
struct InertialParts {
    origin: Option<(Pose, usize)>,
    mass: Option<Number>,
    inertia: Option<([Number; 6], usize)>,
}

/// A joint while it is read.
struct JointParts {
    name: String,
    line: usize,
    kind: UrdfJointType,
    origin: Option<(Pose, usize)>,
    parent: Option<(String, usize)>,
    child: Option<(String, usize)>,
    axis: Option<(Vec3, usize)>,
    limit: Option<(JointLimit, usize)>,
}

/// The attributes of one tag, decoded, with the offset of each value.
struct Tag {
    name: String,
    line: usize,
    attributes: Vec<(Vec<u8>, String, usize)>,
}

struct Reader<'a> {
    lines: Lines<'a>,
    version: (u32, u32),
    robot: Option<(String, usize)>,
    links: Vec<LinkSpec>,
    joints: Vec<JointSpec>,
    link_names: HashMap<String, usize>,
    joint_names: HashMap<String, usize>,
    inertial: Option<InertialParts>,
    /// The link of the last `<inertial>` opened, and its line.
    inertial_seen: Option<(usize, usize)>,
    /// The `<visual>` being read.
    visual: Option<visual::VisualParts>,
    joint: Option<JointParts>,
}

/// Reads a URDF document within `limits` (the size is checked by the caller, who knows whether
/// it is a file).
pub(crate) fn read(text: &str, limits: &ReadLimits) -> Result<Document, UrdfError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut xml = quick_xml::Reader::from_str(text);
    xml.config_mut().check_end_names = true;
    let mut r = Reader {
        lines: Lines {
            text,
            offset: 0,
            line: 1,
        },
        version: (1, 0),
        robot: None,
        links: Vec::new(),
        joints: Vec::new(),
        link_names: HashMap::new(),
        joint_names: HashMap::new(),
        inertial: None,
        inertial_seen: None,
        visual: None,
        joint: None,
    };
    // The open elements, innermost last: what each is and where it started.
    let mut open: Vec<(Open, usize, String)> = Vec::new();
    let mut seen_robot = false;
    loop {
        let start = xml.buffer_position() as usize;
        let event = match xml.read_event() {
            Ok(event) => event,
            Err(e) => {
                let line = r.lines.at(xml.error_position() as usize);
                return Err(UrdfError::Xml {
                    line,
                    within: r.within(&open),
                    message: shown(&e.to_string()),
                });
            }
        };
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let empty = matches!(event, Event::Empty(_));
                let line = r.lines.at(start);
                let depth = open.len() + 1;
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                if depth > limits.max_depth {
                    return Err(UrdfError::TooDeep {
                        line,
                        tag: shown(&name),
                        depth,
                        limit: limits.max_depth,
                    });
                }
                let tag = r.tag(e, name, line, start, &open)?;
                let parent = open.last().map(|(o, _, _)| *o);
                let kind = match parent {
                    None => {
                        if seen_robot || tag.name != "robot" {
                            return Err(UrdfError::NotRobot {
                                line,
                                found: format!("<{}> at the top level", shown(&tag.name)),
                            });
                        }
                        seen_robot = true;
                        r.robot_start(&tag)?;
                        Open::Robot
                    }
                    Some(parent) => r.child(parent, &tag)?,
                };
                if empty {
                    r.close(kind, line)?;
                } else {
                    open.push((kind, line, tag.name));
                }
            }
            Event::End(_) => {
                if let Some((kind, line, _)) = open.pop() {
                    r.close(kind, line)?;
                }
            }
            Event::Text(ref t) if open.is_empty() => {
                if let Some(at) = t.iter().position(|b| !b.is_ascii_whitespace()) {
                    return Err(UrdfError::NotRobot {
                        line: r.lines.at(start + at),
                        found: "text outside <robot>".into(),
                    });
                }
            }
            Event::CData(_) | Event::GeneralRef(_) if open.is_empty() => {
                return Err(UrdfError::NotRobot {
                    line: r.lines.at(start),
                    found: "text outside <robot>".into(),
                });
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if let Some((_, line, name)) = open.last() {
        return Err(UrdfError::Xml {
            line: *line,
            within: r.within(&open),
            message: format!("<{}> is not closed before the end", shown(name)),
        });
    }
    let Some((name, line)) = r.robot else {
        return Err(UrdfError::NotRobot {
            line: r.lines.at(text.len()),
            found: "no element".into(),
        });
    };
    Ok(Document {
        name,
        line,
        links: r.links,
        joints: r.joints,
    })
}

/// `<tag attribute="value">`'s error.
fn attribute_error(
    tag: &Tag, element: &str, attribute: &'static str, value: &str, line: usize,
    expected: impl Into<String>,
) -> UrdfError {
    UrdfError::Attribute {
        line,
        element: element.to_string(),
        tag: shown(&tag.name),
        attribute,
        value: shown(value),
        expected: expected.into(),
    }
}

/// A child element that may appear once, seen again at `tag` (`first`: the line of the first).
fn only_once(tag: &Tag, element: &str, first: Option<usize>) -> Result<(), UrdfError> {
    match first {
        Some(first_line) => Err(UrdfError::Repeated {
            line: tag.line,
            element: element.to_string(),
            tag: tag.name.clone(),
            first_line,
        }),
        None => Ok(()),
    }
}

/// A second link or joint named `name`.
fn duplicate(kind: &'static str, name: &str, line: usize, first_line: usize) -> UrdfError {
    UrdfError::DuplicateName {
        kind,
        name: shown(name),
        line,
        first_line,
    }
}

/// `<tag>` lacks `key`.
fn missing_attribute(tag: &Tag, element: &str, key: &str, expected: &str) -> UrdfError {
    UrdfError::Missing {
        line: tag.line,
        element: element.to_string(),
        tag: shown(&tag.name),
        missing: format!("attribute '{key}'"),
        expected: expected.to_string(),
    }
}

impl<'a> Reader<'a> {
    /// `"link 'arm': "` or `"joint 'elbow': "` inside one, else nothing (for XML errors).
    fn within(&self, open: &[(Open, usize, String)]) -> String {
        for (kind, _, _) in open.iter().rev() {
            match kind {
                Open::Link(i) => return format!("link '{}': ", shown(&self.links[*i].name)),
                Open::Joint(_) => {
                    let name = self.joint.as_ref().map(|j| shown(&j.name));
                    return format!("joint '{}': ", name.unwrap_or_default());
                }
                _ => {}
            }
        }
        String::new()
    }

    /// Decodes a tag's attributes (well-formed, no duplicates, known entities only).
    fn tag(
        &mut self, e: &BytesStart<'_>, name: String, line: usize, start: usize,
        open: &[(Open, usize, String)],
    ) -> Result<Tag, UrdfError> {
        let mut attributes = Vec::new();
        // quick-xml's own check for repeated attributes compares each with every one before it
        // (quadratic: minutes for a tag of 4 MiB); a set of the keys is linear.
        let mut keys = HashSet::new();
        let mut attrs = e.attributes();
        attrs.with_checks(false);
        for attr in attrs {
            let attr = attr.map_err(|err| UrdfError::Xml {
                line,
                within: self.within(open),
                message: format!("<{}>: {}", shown(&name), shown(&err.to_string())),
            })?;
            let offset = self.lines.offset_of(&attr.value, start);
            if !keys.insert(attr.key.as_ref().to_vec()) {
                return Err(UrdfError::Xml {
                    line: self.lines.at(offset),
                    within: self.within(open),
                    message: format!(
                        "<{}>: attribute '{}' is given twice",
                        shown(&name),
                        shown(&String::from_utf8_lossy(attr.key.as_ref()))
                    ),
                });
            }
            let value = match attr.unescape_value() {
                Ok(v) => v.into_owned(),
                Err(err) => {
                    let line = self.lines.at(offset);
                    return Err(UrdfError::Xml {
                        line,
                        within: self.within(open),
                        message: format!(
                            "<{}> attribute '{}': {}",
                            shown(&name),
                            shown(&String::from_utf8_lossy(attr.key.as_ref())),
                            shown(&err.to_string())
                        ),
                    });
                }
            };
            attributes.push((attr.key.as_ref().to_vec(), value, offset));
        }
        Ok(Tag {
            name,
            line,
            attributes,
        })
    }

    /// The value and line of `tag`'s attribute `key`, if present.
    fn get(&mut self, tag: &Tag, key: &str) -> Option<(String, usize)> {
        let (_, value, offset) = tag
            .attributes
            .iter()
            .find(|(k, _, _)| k == key.as_bytes())?;
        Some((value.clone(), self.lines.at(*offset)))
    }

    /// A required attribute.
    fn require(
        &mut self, tag: &Tag, element: &str, key: &'static str, expected: &str,
    ) -> Result<(String, usize), UrdfError> {
        self.get(tag, key)
            .ok_or_else(|| missing_attribute(tag, element, key, expected))
    }

    /// A required non-empty name.
    fn name(
        &mut self, tag: &Tag, element: &str, key: &'static str, what: &str,
    ) -> Result<(String, usize), UrdfError> {
        let expected = format!("the name of {what}");
        let (name, line) = self.require(tag, element, key, &expected)?;
        if name.trim().is_empty() {
            return Err(attribute_error(tag, element, key, &name, line, expected));
        }
        Ok((name, line))
    }

    /// One finite number, of the quantity `range` describes (its bounds are checked later).
    fn number(
        &mut self, tag: &Tag, element: &str, key: &'static str, range: &Range,
    ) -> Result<Number, UrdfError> {
        let (text, line) = self.require(tag, element, key, &range.expected())?;
        match text.trim().parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(Number { value, text, line }),
            _ => Err(attribute_error(
                tag,
                element,
                key,
                &text,
                line,
                range.expected(),
            )),
        }
    }

    /// An optional vector of `N` finite numbers; `check` refuses some (with what it expects).
    fn vector<const N: usize>(
        &mut self, tag: &Tag, element: &str, key: &'static str, expected: &str,
        check: impl Fn(&[f64; N]) -> bool,
    ) -> Result<Option<([f64; N], usize)>, UrdfError> {
        let Some((text, line)) = self.get(tag, key) else {
            return Ok(None);
        };
        let mut v = [0.0; N];
        let mut count = 0;
        let mut ok = true;
        for word in text.split_ascii_whitespace() {
            match word.parse::<f64>() {
                Ok(x) if x.is_finite() && count < N => v[count] = x,
                _ => ok = false,
            }
            count += 1;
        }
        if !(ok && count == N && check(&v)) {
            return Err(attribute_error(tag, element, key, &text, line, expected));
        }
        Ok(Some((v, line)))
    }

    /// An `<origin>`: `xyz` (lengths), `rpy` (finite angles) or, from version 1.1, `quat_xyzw`.
    fn origin(&mut self, tag: &Tag, element: &str) -> Result<(Pose, usize), UrdfError> {
        let lengths = format!(
            "three numbers x y z, each {}",
            LENGTH.expected().replacen("a length ", "", 1)
        );
        let xyz = self.vector::<3>(tag, element, "xyz", &lengths, |v| {
            v.iter().all(|&x| LENGTH.contains(x))
        })?;
        let rpy = self.vector::<3>(
            tag,
            element,
            "rpy",
            "three finite angles roll pitch yaw (rad)",
            |_| true,
        )?;
        let translation = xyz.map_or([0.0; 3], |(v, _)| v);
        let mut pose = Pose::from_xyz_rpy(translation, rpy.map_or([0.0; 3], |(v, _)| v));
        if self.version >= (1, 1) {
            let quat = self.vector::<4>(
                tag,
                element,
                "quat_xyzw",
                "four finite numbers x y z w, not all zero (a quaternion)",
                |q| q.iter().any(|&x| x != 0.0),
            )?;
            if let Some((q, line)) = quat {
                if let Some((_, _)) = rpy {
                    let (text, _) = self.get(tag, "quat_xyzw").unwrap_or_default();
                    return Err(attribute_error(
                        tag,
                        element,
                        "quat_xyzw",
                        &text,
                        line,
                        "either rpy or quat_xyzw, not both",
                    ));
                }
                // Scaled by its largest component first, so that |q|² cannot overflow.
                let s = q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let r = quaternion_to_rotation(&[q[3] / s, q[0] / s, q[1] / s, q[2] / s]);
                pose = Pose::new(r, Vec3::from(translation));
            }
        }
        Ok((pose, tag.line))
    }

    fn robot_start(&mut self, tag: &Tag) -> Result<(), UrdfError> {
        let (name, _) = self.name(tag, "robot", "name", "the robot")?;
        let element = format!("robot '{}'", shown(&name));
        if let Some((text, line)) = self.get(tag, "version") {
            let parsed = text
                .trim()
                .split_once('.')
                .and_then(|(a, b)| Some((a.parse::<u32>().ok()?, b.parse::<u32>().ok()?)));
            match parsed {
                Some(v @ (1, _)) => self.version = v,
                _ => {
                    return Err(attribute_error(
                        tag,
                        &element,
                        "version",
                        &text,
                        line,
                        "a URDF version 1.MINOR (such as 1.0)",
                    ));
                }
            }
        }
        self.robot = Some((name, tag.line));
        Ok(())
    }

    /// The element a child tag opens under `parent`, read.
    fn child(&mut self, parent: Open, tag: &Tag) -> Result<Open, UrdfError> {
        Ok(match (parent, tag.name.as_str()) {
            (Open::Robot, "link") => self.link_start(tag)?,
            (Open::Robot, "joint") => self.joint_start(tag)?,
            (Open::Link(i), "inertial") => {
                if let Some((link, first_line)) = self.inertial_seen {
                    if link == i {
                        return Err(UrdfError::Repeated {
                            line: tag.line,
                            element: format!("link '{}'", shown(&self.links[i].name)),
                            tag: "inertial".into(),
                            first_line,
                        });
                    }
                }
                self.inertial_seen = Some((i, tag.line));
                self.inertial = Some(InertialParts::default());
                Open::Inertial
            }
            (Open::Inertial, "origin" | "mass" | "inertia") => {
                self.inertial_part(tag)?;
                Open::Skipped
            }
            (Open::Link(_), "visual") | (Open::Visual | Open::Geometry, _) => {
                self.visual_child(parent, tag)?
            }
            (Open::Joint(_), "origin" | "parent" | "child" | "axis" | "limit" | "mimic") => {
                self.joint_part(tag)?;
                Open::Skipped
            }
            _ => Open::Skipped,
        })
    }

    fn link_start(&mut self, tag: &Tag) -> Result<Open, UrdfError> {
        let (name, _) = self.name(tag, "link", "name", "the link")?;
        if let Some(&first) = self.link_names.get(&name) {
            return Err(duplicate("link", &name, tag.line, self.links[first].line));
        }
        let max = spacearm_model::spatial::MAX_FRAMES;
        if self.links.len() == max {
            return Err(UrdfError::TooManyLinks {
                link: shown(&name),
                line: tag.line,
                count: max + 1,
                max,
            });
        }
        self.link_names.insert(name.clone(), self.links.len());
        self.links.push(LinkSpec {
            name,
            line: tag.line,
            inertial: None,
            visuals: Vec::new(),
        });
        Ok(Open::Link(self.links.len() - 1))
    }

    fn joint_start(&mut self, tag: &Tag) -> Result<Open, UrdfError> {
        let (name, _) = self.name(tag, "joint", "name", "the joint")?;
        let element = format!("joint '{}'", shown(&name));
        if let Some(&first) = self.joint_names.get(&name) {
            return Err(duplicate("joint", &name, tag.line, self.joints[first].line));
        }
        let expected = "revolute, continuous, prismatic or fixed (only the base floats)";
        let (text, line) = self.require(tag, &element, "type", expected)?;
        let kind = match text.as_str() {
            "revolute" => UrdfJointType::Revolute,
            "continuous" => UrdfJointType::Continuous,
            "prismatic" => UrdfJointType::Prismatic,
            "fixed" => UrdfJointType::Fixed,
            _ => {
                return Err(attribute_error(
                    tag, &element, "type", &text, line, expected,
                ));
            }
        };
        self.joint = Some(JointParts {
            name,
            line: tag.line,
            kind,
            origin: None,
            parent: None,
            child: None,
            axis: None,
            limit: None,
        });
        Ok(Open::Joint(self.joints.len()))
    }

    fn inertial_part(&mut self, tag: &Tag) -> Result<(), UrdfError> {
        let link = self
            .links
            .last()
            .map(|l| shown(&l.name))
            .unwrap_or_default();
        let element = format!("link '{link}'");
        let parts = self.inertial.take().expect("inside <inertial>");
        let first = match tag.name.as_str() {
            "origin" => parts.origin.as_ref().map(|o| o.1),
            "mass" => parts.mass.as_ref().map(|m| m.line),
            _ => parts.inertia.as_ref().map(|i| i.1),
        };
        only_once(tag, &element, first)?;
        let mut parts = parts;
        match tag.name.as_str() {
            "origin" => parts.origin = Some(self.origin(tag, &element)?),
            // Ranges are checked when the <inertial> closes: all zeros make the link a frame.
            "mass" => parts.mass = Some(self.number(tag, &element, "value", &MASS)?),
            _ => {
                let mut read = |key, range: &Range| self.number(tag, &element, key, range);
                let entries = [
                    read("ixx", &MOMENT)?,
                    read("iyy", &MOMENT)?,
                    read("izz", &MOMENT)?,
                    read("ixy", &PRODUCT)?,
                    read("ixz", &PRODUCT)?,
                    read("iyz", &PRODUCT)?,
                ];
                parts.inertia = Some((entries, tag.line));
            }
        }
        self.inertial = Some(parts);
        Ok(())
    }

    /// A joint's `<limit lower upper effort velocity>`, every attribute optional (see
    /// [`JointLimit`] for what each means here).
    fn limit(
        &mut self, tag: &Tag, element: &str, kind: UrdfJointType,
    ) -> Result<JointLimit, UrdfError> {
        let mut value =
            |key: &'static str, expected: &str, ok: fn(f64) -> bool| match self.get(tag, key) {
                None => Ok(None),
                Some((text, line)) => match text.trim().parse::<f64>() {
                    Ok(v) if v.is_finite() && ok(v) => Ok(Some((v, text, line))),
                    _ => Err(attribute_error(tag, element, key, &text, line, expected)),
                },
            };
        let any = |_: f64| true;
        let non_negative = |v: f64| v >= 0.0;
        let lower = value("lower", "a finite number (rad or m)", any)?;
        let upper = value("upper", "a finite number (rad or m)", any)?;
        let rate = "a finite number of at least 0 (rad/s or m/s; 0 means no limit)";
        let velocity = value("velocity", rate, non_negative)?;
        let force = "a finite number of at least 0 (N·m or N; 0 means no limit)";
        let effort = value("effort", force, non_negative)?;
        let (lo, hi) = (
            lower.as_ref().map_or(0.0, |l| l.0),
            upper.as_ref().map_or(0.0, |u| u.0),
        );
        if lo > hi {
            // Named by `upper` when the file gives it, else by `lower` (URDF's default upper is 0).
            let lower_text = lower.as_ref().map_or("0", |l| l.1.as_str());
            return Err(match &upper {
                Some((_, text, line)) => {
                    let expected = format!("a number of at least lower = {}", shown(lower_text));
                    attribute_error(tag, element, "upper", text, *line, expected)
                }
                None => {
                    let line = lower.as_ref().map_or(tag.line, |l| l.2);
                    let expected = "a number of at most upper (0, as upper is not given)";
                    attribute_error(tag, element, "lower", lower_text, line, expected)
                }
            });
        }
        let bounded = matches!(kind, UrdfJointType::Revolute | UrdfJointType::Prismatic);
        let positive = |v: Option<(f64, String, usize)>| v.map(|v| v.0).filter(|&v| v > 0.0);
        Ok(JointLimit {
            position: (bounded && lo < hi).then_some((lo, hi)),
            velocity: positive(velocity),
            effort: positive(effort),
        })
    }

    fn joint_part(&mut self, tag: &Tag) -> Result<(), UrdfError> {
        let mut joint = self.joint.take().expect("inside <joint>");
        let element = format!("joint '{}'", shown(&joint.name));
        let first = match tag.name.as_str() {
            "origin" => joint.origin.as_ref().map(|o| o.1),
            "parent" => joint.parent.as_ref().map(|p| p.1),
            "child" => joint.child.as_ref().map(|c| c.1),
            "axis" => joint.axis.as_ref().map(|a| a.1),
            "limit" => joint.limit.as_ref().map(|l| l.1),
            _ => None,
        };
        only_once(tag, &element, first)?;
        match tag.name.as_str() {
            "origin" => joint.origin = Some(self.origin(tag, &element)?),
            "parent" => joint.parent = Some(self.name(tag, &element, "link", "the parent link")?),
            "child" => joint.child = Some(self.name(tag, &element, "link", "the child link")?),
            // A fixed joint has no axis that means anything: not read.
            "axis" if joint.kind == UrdfJointType::Fixed => {}
            "axis" => {
                let expected = "three finite numbers x y z, not all zero (the axis direction)";
                let Some((v, line)) = self.vector::<3>(tag, &element, "xyz", expected, |v| {
                    v.iter().any(|&x| x != 0.0)
                })?
                else {
                    return Err(missing_attribute(tag, &element, "xyz", expected));
                };
                // As written, or divided by its largest component where its norm would overflow
                // or fall below the model's 1e-12 (the direction is what counts).
                let v = Vec3::from(v);
                let norm = v.norm();
                let v = if norm.is_finite() && norm > 1e-6 {
                    v
                } else {
                    v / v.amax()
                };
                joint.axis = Some((v, line));
            }
            // Nor a limit.
            "limit" if joint.kind == UrdfJointType::Fixed => {}
            "limit" => joint.limit = Some((self.limit(tag, &element, joint.kind)?, tag.line)),
            _ => {
                let other = self.get(tag, "joint").map(|(o, _)| o).unwrap_or_default();
                return Err(UrdfError::Mimic {
                    joint: shown(&joint.name),
                    line: tag.line,
                    other: shown(&other),
                });
            }
        }
        self.joint = Some(joint);
        Ok(())
    }

    /// An element ends: a link's inertial or a joint is complete.
    fn close(&mut self, kind: Open, line: usize) -> Result<(), UrdfError> {
        match kind {
            Open::Inertial => {
                let parts = self.inertial.take().expect("inside <inertial>");
                let link = self.links.last_mut().expect("inside <link>");
                let element = format!("link '{}'", shown(&link.name));
                let missing = |what: &str, expected: &str| UrdfError::Missing {
                    line,
                    element: element.clone(),
                    tag: "inertial".into(),
                    missing: format!("<{what}>"),
                    expected: expected.into(),
                };
                let mass = parts
                    .mass
                    .ok_or_else(|| missing("mass", "<mass value=\"KG\"/>"))?;
                let (inertia, inertia_line) = parts.inertia.ok_or_else(|| {
                    missing(
                        "inertia",
                        "<inertia ixx=\"..\" iyy=\"..\" izz=\"..\" ixy=\"..\" ixz=\"..\" iyz=\"..\"/>",
                    )
                })?;
                let spec = InertialSpec {
                    frame: parts.origin.map_or(Pose::IDENTITY, |(p, _)| p),
                    mass,
                    inertia,
                    inertia_line,
                };
                if !spec.is_zero() {
                    check_ranges(&spec, &element)?;
                    link.inertial = Some(spec);
                }
            }
            Open::Visual => self.close_visual(line)?,
            Open::Joint(_) => {
                let j = self.joint.take().expect("inside <joint>");
                let element = format!("joint '{}'", shown(&j.name));
                let missing = |what: &str| UrdfError::Missing {
                    line: j.line,
                    element: element.clone(),
                    tag: "joint".into(),
                    missing: format!("<{what}>"),
                    expected: format!("<{what} link=\"NAME\"/>"),
                };
                let parent = j.parent.ok_or_else(|| missing("parent"))?;
                let child = j.child.ok_or_else(|| missing("child"))?;
                let origin = j.origin.map_or(Pose::IDENTITY, |(p, _)| p);
                self.joint_names.insert(j.name.clone(), self.joints.len());
                self.joints.push(JointSpec {
                    name: j.name,
                    line: j.line,
                    kind: j.kind,
                    origin,
                    parent,
                    child,
                    axis: j.axis.map_or(Vec3::x(), |(a, _)| a),
                    limit: j.limit.map(|(l, _)| l).unwrap_or_default(),
                });
            }
            _ => {}
        }
        Ok(())
    }
}
