//! A link's `<visual>` elements: `<origin>` and one `<geometry>` shape (`<box size>`,
//! `<cylinder radius length>`, `<sphere radius>`, `<mesh filename scale>`). Materials and
//! names are skipped. Only drawn (the replay page); the dynamics never read them.

use spacearm_model::spatial::Pose;

use super::{Open, Reader, Tag, attribute_error, missing_attribute, only_once};
use crate::document::VisualSpec;
use crate::error::{UrdfError, shown};
use crate::{Geometry, limits::LENGTH};

/// A `<visual>` while it is read.
#[derive(Default)]
pub(super) struct VisualParts {
    pub origin: Option<(Pose, usize)>,
    pub geometry: Option<(Geometry, usize)>,
    /// The line of the `<geometry>` element, once opened.
    pub geometry_line: Option<usize>,
}

/// What a size is expected to be.
fn positive_length() -> String {
    format!("a positive length of at most {:e} m", LENGTH.max)
}

impl Reader<'_> {
    fn link_element(&self) -> String {
        let link = self
            .links
            .last()
            .map(|l| shown(&l.name))
            .unwrap_or_default();
        format!("link '{link}'")
    }

    /// One positive length attribute.
    fn positive(&mut self, tag: &Tag, element: &str, key: &'static str) -> Result<f64, UrdfError> {
        let expected = positive_length();
        let (text, line) = self.require(tag, element, key, &expected)?;
        match text.trim().parse::<f64>() {
            Ok(v) if v > 0.0 && v <= LENGTH.max => Ok(v),
            _ => Err(attribute_error(tag, element, key, &text, line, expected)),
        }
    }

    /// A `<visual>` opening in a link, or an element inside one: what it opens.
    pub(super) fn visual_child(&mut self, parent: Open, tag: &Tag) -> Result<Open, UrdfError> {
        Ok(match (parent, tag.name.as_str()) {
            (Open::Link(_), _) => {
                self.visual = Some(VisualParts::default());
                Open::Visual
            }
            (Open::Visual, "origin" | "geometry") => {
                self.visual_part(tag)?;
                if tag.name == "geometry" {
                    Open::Geometry
                } else {
                    Open::Skipped
                }
            }
            (Open::Geometry, "box" | "cylinder" | "sphere" | "mesh") => {
                self.shape(tag)?;
                Open::Skipped
            }
            _ => Open::Skipped,
        })
    }

    /// A child of `<visual>`: its `<origin>`, or `<geometry>` opening.
    fn visual_part(&mut self, tag: &Tag) -> Result<(), UrdfError> {
        let element = self.link_element();
        let mut parts = self.visual.take().expect("inside <visual>");
        let first = match tag.name.as_str() {
            "origin" => parts.origin.as_ref().map(|o| o.1),
            _ => parts.geometry_line,
        };
        only_once(tag, &element, first)?;
        match tag.name.as_str() {
            "origin" => parts.origin = Some(self.origin(tag, &element)?),
            _ => parts.geometry_line = Some(tag.line),
        }
        self.visual = Some(parts);
        Ok(())
    }

    /// A shape inside `<geometry>`.
    fn shape(&mut self, tag: &Tag) -> Result<(), UrdfError> {
        let element = self.link_element();
        let mut parts = self.visual.take().expect("inside <visual>");
        if let Some((_, first_line)) = parts.geometry {
            return Err(UrdfError::Repeated {
                line: tag.line,
                element,
                tag: "geometry".into(),
                first_line,
            });
        }
        let lengths = format!("three numbers x y z, each {}", positive_length());
        let geometry = match tag.name.as_str() {
            "box" => {
                let size = self.vector::<3>(tag, &element, "size", &lengths, |v| {
                    v.iter().all(|&x| x > 0.0 && x <= LENGTH.max)
                })?;
                let Some((size, _)) = size else {
                    return Err(missing_attribute(tag, &element, "size", &lengths));
                };
                Geometry::Box { size }
            }
            "cylinder" => Geometry::Cylinder {
                radius: self.positive(tag, &element, "radius")?,
                length: self.positive(tag, &element, "length")?,
            },
            "sphere" => Geometry::Sphere {
                radius: self.positive(tag, &element, "radius")?,
            },
            _ => {
                let (filename, _) = self.name(tag, &element, "filename", "the mesh file")?;
                let scale = self.vector::<3>(tag, &element, "scale", &lengths, |v| {
                    v.iter().all(|&x| x > 0.0 && x <= LENGTH.max)
                })?;
                Geometry::Mesh {
                    filename,
                    scale: scale.map(|(s, _)| s),
                }
            }
        };
        parts.geometry = Some((geometry, tag.line));
        self.visual = Some(parts);
        Ok(())
    }

    /// `</visual>`: the visual is complete.
    pub(super) fn close_visual(&mut self, line: usize) -> Result<(), UrdfError> {
        let parts = self.visual.take().expect("inside <visual>");
        let element = self.link_element();
        let Some((geometry, _)) = parts.geometry else {
            return Err(UrdfError::Missing {
                line,
                element,
                tag: "visual".into(),
                missing: "<geometry> with a shape".into(),
                expected: "<geometry><box size=\"X Y Z\"/></geometry> (or <cylinder>, <sphere>, \
                           <mesh>)"
                    .into(),
            });
        };
        let link = self.links.last_mut().expect("inside <link>");
        link.visuals.push(VisualSpec {
            origin: parts.origin.map_or(Pose::IDENTITY, |(p, _)| p),
            geometry,
        });
        Ok(())
    }
}
