//! The `reference` and `initial` tables: what the controllers track and where each run starts.

use super::is_default;
use crate::error::InputError;
use crate::trajectory::{PaperReading, Reference, Trajectory, paper_trajectories};
use crate::values::NumberOrList;
use serde::{Deserialize, Serialize};

/// The `reference` table: the paper's trajectory, in its default literal reading or the earlier
/// zero-velocity one (docs/SPEC.md §2), or one trajectory per coordinate.
///
/// ```toml
/// [reference]
/// kind = "paper"
/// reading = "zero_velocity"   # optional; "literal" (the default) or "zero_velocity"
///
/// [reference]
/// kind = "custom"
/// coordinates = [
///     { kind = "exponentials", constant = 1.25, terms = [{ c = -1.4, lambda = 1.0 }, { c = 0.35, lambda = 4.0 }] },
///     { kind = "sinusoids", offset = 0.5, terms = [{ omega = 1.0, sin = 0.2 }] },
///     { kind = "constant", value = 0.0 },
/// ]
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "reference",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum ReferenceSpec {
    /// The paper's trajectory (docs/SPEC.md §2), for a base plus two links.
    Paper {
        /// Which reading of the paper's damaged formula.
        #[serde(default, skip_serializing_if = "is_default")]
        reading: PaperReading,
    },
    /// One trajectory per coordinate, base first.
    Custom {
        /// The trajectories.
        coordinates: Vec<Trajectory>,
    },
}

impl Default for ReferenceSpec {
    /// The paper's trajectory in its default, literal reading.
    fn default() -> Self {
        ReferenceSpec::Paper {
            reading: PaperReading::default(),
        }
    }
}

impl ReferenceSpec {
    pub(super) fn resolve(&self, n: usize) -> Result<Reference, InputError> {
        match self {
            ReferenceSpec::Paper { reading } => {
                if n != 3 {
                    return Err(InputError::invalid(
                        "reference.kind",
                        "\"paper\"",
                        format!(
                            "a robot with 3 coordinates (this one has {n}); give kind = \"custom\" with one trajectory per coordinate"
                        ),
                    ));
                }
                Ok(Reference::new(paper_trajectories(*reading)))
            }
            ReferenceSpec::Custom { coordinates } => {
                if coordinates.len() != n {
                    return Err(InputError::invalid(
                        "reference.coordinates",
                        format!("{} trajectories", coordinates.len()),
                        format!("{n} trajectories (one per coordinate, base first)"),
                    ));
                }
                for (i, tr) in coordinates.iter().enumerate() {
                    tr.validate(&format!("reference.coordinates[{i}]"))?;
                }
                Ok(Reference::new(coordinates.clone()))
            }
        }
    }
}

fn default_q0() -> NumberOrList {
    NumberOrList::Number(2.0)
}

/// The initial state (docs/SPEC.md §2: `q(0) = 2 rad` in every coordinate, `qdot(0) = 0`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// `q(0)` (rad): one number or one per coordinate.
    #[serde(default = "default_q0")]
    pub q: NumberOrList,
    /// `qdot(0)` (rad/s).
    #[serde(default)]
    pub qdot: NumberOrList,
    /// The system's angular momentum about its centre of mass, `[hx, hy, hz]` (kg·m²/s, world
    /// axes), of a free-floating spatial robot: a drifting base (docs/SPEC.md §7.7). Absent (or
    /// zero): zero momentum. The linear momentum is always zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h0: Option<Vec<f64>>,
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            q: default_q0(),
            qdot: NumberOrList::Number(0.0),
            h0: None,
        }
    }
}

impl InitialState {
    /// `q(0) = q`, `qdot(0) = 0` in every coordinate.
    pub fn uniform(q: f64) -> Self {
        Self {
            q: NumberOrList::Number(q),
            qdot: NumberOrList::Number(0.0),
            h0: None,
        }
    }

    pub(super) fn resolve(&self, n: usize, path: &str) -> Result<(Vec<f64>, Vec<f64>), InputError> {
        let q = self.q.resolve(
            n,
            &format!("{path}.q"),
            "a finite number (rad)",
            f64::is_finite,
        )?;
        let qdot = self.qdot.resolve(
            n,
            &format!("{path}.qdot"),
            "a finite number (rad/s)",
            f64::is_finite,
        )?;
        Ok((q, qdot))
    }
}
