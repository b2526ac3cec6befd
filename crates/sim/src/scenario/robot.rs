//! The `robot` and `nominal` tables: the plant's physical parameters and the controllers' own
//! model of them (docs/SPEC.md §1, §2).

use super::{MAX_BODIES, MIN_BODIES, is_default};
use crate::error::InputError;
use crate::numbers::echo_list;
use crate::spatial::{BaseMode, SpatialRobot};
use crate::values::{NumberOrList, no_keys, positive};
use serde::{Deserialize, Serialize};
use spacearm_model::{ChainParams, ParamError, check_chain_values};
use spacearm_urdf::limits::{LENGTH, MASS, MOMENT};
use spacearm_urdf::{ReadLimits, Robot};
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

/// A named robot parameter set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotPreset {
    /// The paper's Table 1 robot: a base and two links.
    Paper,
}

/// The `robot` table: a preset, explicit lists (base first), or a preset with some lists
/// overridden. With neither, the paper's robot.
///
/// ```toml
/// [robot]
/// masses = [40.0, 4.0, 3.0]        # kg
/// inertias = [16.67, 1.5, 1.5]     # kg m^2, about each body's CoM
/// lengths = [1.0, 1.0, 1.0]        # m: L0 (base CoM to joint 1), L1, L2
/// com_offsets = [0.5, 0.5]         # m: Lc_i for the links (a leading 0 for the base may be given)
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// A named parameter set; explicit lists override its entries.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<RobotPreset>,
    /// Body masses (kg), base first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub masses: Option<Vec<f64>>,
    /// Body inertias about each CoM (kg·m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertias: Option<Vec<f64>>,
    /// `L0` then the link lengths (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lengths: Option<Vec<f64>>,
    /// Each link's CoM offset from its joint (m), one per link; a list one longer starts with
    /// the base's, which must be 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com_offsets: Option<Vec<f64>>,
    /// A spatial robot from a URDF file (the root link is the base). A relative path is read
    /// from the scenario file's folder. Excludes the planar keys above.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub urdf: Option<String>,
    /// A spatial robot shipped with spacearm, by name ([`crate::spatial::SHIPPED_ROBOTS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shipped: Option<String>,
    /// How a spatial robot's base moves (free floating unless given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseMode>,
}

impl Default for RobotSpec {
    fn default() -> Self {
        Self::paper()
    }
}

impl RobotSpec {
    /// The paper's robot (Table 1).
    pub fn paper() -> Self {
        Self {
            preset: Some(RobotPreset::Paper),
            ..Self::empty()
        }
    }

    /// A spatial robot from a URDF file, with its base mode.
    pub fn urdf(path: impl Into<String>, base: BaseMode) -> Self {
        Self {
            urdf: Some(path.into()),
            base: Some(base),
            ..Self::empty()
        }
    }

    /// One of the spatial robots shipped with spacearm, with its base mode.
    pub fn shipped(name: impl Into<String>, base: BaseMode) -> Self {
        Self {
            shipped: Some(name.into()),
            base: Some(base),
            ..Self::empty()
        }
    }

    /// No key given (not a valid robot by itself: the constructors fill it in).
    fn empty() -> Self {
        Self {
            preset: None,
            masses: None,
            inertias: None,
            lengths: None,
            com_offsets: None,
            urdf: None,
            shipped: None,
            base: None,
        }
    }

    /// A robot from explicit lists (base first).
    pub fn lists(
        masses: Vec<f64>, inertias: Vec<f64>, lengths: Vec<f64>, com_offsets: Vec<f64>,
    ) -> Self {
        Self {
            masses: Some(masses),
            inertias: Some(inertias),
            lengths: Some(lengths),
            com_offsets: Some(com_offsets),
            ..Self::empty()
        }
    }

    /// Resolves the table into a checked robot: planar parameters or a loaded spatial robot.
    pub(super) fn resolve(&self) -> Result<CheckedRobot, InputError> {
        let spatial_source = match (&self.urdf, &self.shipped) {
            (Some(_), Some(_)) => {
                return Err(InputError::invalid(
                    "robot.shipped",
                    format!("{:?}", self.shipped.as_deref().unwrap_or_default()),
                    "either robot.urdf or robot.shipped, not both",
                ));
            }
            (Some(path), None) => Some(("robot.urdf", path)),
            (None, Some(name)) => Some(("robot.shipped", name)),
            (None, None) => None,
        };
        let Some((key, value)) = spatial_source else {
            if let Some(base) = self.base {
                return Err(InputError::invalid(
                    "robot.base",
                    format!("{:?}", base.name()),
                    "no robot.base for the planar robot (it needs robot.urdf or robot.shipped)",
                ));
            }
            return self.resolve_planar().map(CheckedRobot::Planar);
        };
        let planar = [
            ("robot.preset", self.preset.is_some()),
            ("robot.masses", self.masses.is_some()),
            ("robot.inertias", self.inertias.is_some()),
            ("robot.lengths", self.lengths.is_some()),
            ("robot.com_offsets", self.com_offsets.is_some()),
        ];
        if let Some((planar_key, _)) = planar.iter().find(|(_, given)| *given) {
            return Err(InputError::invalid(
                *planar_key,
                "given",
                format!("no planar robot key next to {key} (the URDF file describes the robot)"),
            ));
        }
        let base = self.base.unwrap_or_default();
        let robot = if key == "robot.urdf" {
            SpatialRobot::from_file(Path::new(value), base, key)?
        } else {
            SpatialRobot::shipped(value, base, key)?
        };
        Ok(CheckedRobot::Spatial(robot))
    }

    /// Resolves preset and overrides into checked planar parameters.
    fn resolve_planar(&self) -> Result<RobotParams, InputError> {
        let paper = ChainParams::<3>::paper();
        let none_given = self.masses.is_none()
            && self.inertias.is_none()
            && self.lengths.is_none()
            && self.com_offsets.is_none();
        let base: Option<[Vec<f64>; 4]> = match (self.preset, none_given) {
            (Some(RobotPreset::Paper), _) | (None, true) => Some([
                paper.masses().to_vec(),
                paper.inertias().to_vec(),
                paper.lengths().to_vec(),
                paper.com_offsets().to_vec(),
            ]),
            (None, false) => None,
        };
        let pick =
            |i: usize, name: &str, given: &Option<Vec<f64>>| -> Result<Vec<f64>, InputError> {
                match (given, &base) {
                    (Some(v), _) => Ok(v.clone()),
                    (None, Some(b)) => Ok(b[i].clone()),
                    (None, None) => Err(InputError::invalid(
                        format!("robot.{name}"),
                        "missing",
                        "a list (one per body, base first) when robot.preset is not given",
                    )),
                }
            };
        let masses = pick(0, "masses", &self.masses)?;
        let inertias = pick(1, "inertias", &self.inertias)?;
        let lengths = pick(2, "lengths", &self.lengths)?;
        let mut com_offsets = pick(3, "com_offsets", &self.com_offsets)?;
        let n = masses.len();
        if com_offsets.len() + 1 == n {
            // Links only: the base's offset is 0 by definition.
            com_offsets.insert(0, 0.0);
        }
        if !(MIN_BODIES..=MAX_BODIES).contains(&n) {
            return Err(InputError::invalid(
                "robot.masses",
                echo_list(&masses),
                format!(
                    "{MIN_BODIES} to {MAX_BODIES} bodies (a base and 1 to {} links)",
                    MAX_BODIES - 1
                ),
            ));
        }
        for (name, list) in [
            ("inertias", &inertias),
            ("lengths", &lengths),
            ("com_offsets", &com_offsets),
        ] {
            if list.len() != n {
                return Err(InputError::invalid(
                    format!("robot.{name}"),
                    echo_list(list),
                    if name == "com_offsets" {
                        format!("{} values (one per link) or {n} starting with 0", n - 1)
                    } else {
                        format!("{n} values, like robot.masses (one per body, base first)")
                    },
                ));
            }
        }
        let params = RobotParams {
            masses,
            inertias,
            lengths,
            com_offsets,
        };
        params.check("robot")?;
        Ok(params)
    }
}

/// A robot file a scenario read, as its result folder keeps a copy of it: the copy's path inside
/// the folder (`robot/<file name>`) and the bytes the robot was loaded from.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotFile {
    /// The copy's path, relative to the result folder (and so to its `scenario.toml`).
    pub copy: String,
    /// The file's content, as loaded.
    pub bytes: Arc<[u8]>,
}

/// The folder of a result folder that holds its robot files.
pub const ROBOT_FOLDER: &str = "robot";

impl RobotSpec {
    /// The file `robot.urdf` names, as `robot` (its checked robot) was loaded from: read again
    /// and checked to give the same model, so that the copy a result folder keeps is the robot
    /// that ran (a file changed between the two reads is refused). `None` for another robot.
    pub(super) fn robot_file(&self, robot: &CheckedRobot) -> Result<Option<RobotFile>, InputError> {
        let (Some(path), Some(spatial)) = (&self.urdf, robot.spatial()) else {
            return Ok(None);
        };
        let shown = format!("{path:?}");
        let changed = |why: String| {
            InputError::invalid(
                "robot.urdf",
                &shown,
                format!("a file that does not change while it is read ({why})"),
            )
        };
        let name = Path::new(path)
            .file_name()
            .map_or_else(|| "robot.urdf".into(), |n| n.to_string_lossy().into_owned());
        let copy = format!("{ROBOT_FOLDER}/{}", crate::output::folder_name(&name));
        // A pinned file (crate::pinned) is the bytes the robot was loaded from.
        if let Some(bytes) = crate::pinned::pinned(Path::new(path)) {
            return Ok(Some(RobotFile { copy, bytes }));
        }
        let limits = ReadLimits::from_env()
            .map_err(|e| InputError::invalid("robot.urdf", &shown, e.to_string()))?;
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| {
                f.take(limits.max_bytes.saturating_add(1))
                    .read_to_end(&mut bytes)
            })
            .map_err(|e| changed(format!("reading it again: {e}")))?;
        let same = std::str::from_utf8(&bytes)
            .ok()
            .and_then(|text| Robot::read_str(text, &limits).ok())
            .is_some_and(|again| again.model == *spatial.model());
        if !same {
            return Err(changed(
                "it no longer reads as the robot loaded from it".into(),
            ));
        }
        Ok(Some(RobotFile {
            copy,
            bytes: bytes.into(),
        }))
    }
}

/// A checked robot: a planar chain (docs/SPEC.md §1) or a spatial robot from URDF (§7).
#[derive(Clone, Debug, PartialEq)]
pub enum CheckedRobot {
    /// The planar chain's parameters.
    Planar(RobotParams),
    /// A spatial robot and its base mode.
    Spatial(SpatialRobot),
}

impl CheckedRobot {
    /// Number of controlled coordinates.
    pub fn n(&self) -> usize {
        match self {
            CheckedRobot::Planar(p) => p.n(),
            CheckedRobot::Spatial(r) => r.n(),
        }
    }

    /// The planar parameters, if planar.
    pub fn planar(&self) -> Option<&RobotParams> {
        match self {
            CheckedRobot::Planar(p) => Some(p),
            CheckedRobot::Spatial(_) => None,
        }
    }

    /// The spatial robot, if spatial.
    pub fn spatial(&self) -> Option<&SpatialRobot> {
        match self {
            CheckedRobot::Planar(_) => None,
            CheckedRobot::Spatial(r) => Some(r),
        }
    }

    /// What coordinate 0 is, for messages that number coordinates, when it is not the base
    /// (as for the planar chain, `None`): a free-floating spatial robot's first joint, or an
    /// attitude-controlled one's first attitude coordinate.
    pub fn first_coordinate(&self) -> Option<String> {
        let spatial = self.spatial()?;
        let names = spatial.coordinate_names();
        let first = names.first()?;
        Some(match spatial.base() {
            BaseMode::AttitudeControlled => format!("{first}, the base's attitude"),
            BaseMode::FreeFloating => format!("joint `{first}`"),
        })
    }

    /// Number of bodies, base included.
    pub fn bodies(&self) -> usize {
        match self {
            CheckedRobot::Planar(p) => p.n(),
            CheckedRobot::Spatial(r) => r.model().body_count(),
        }
    }
}

/// Physical parameters of a robot whose size is known at run time (checked).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotParams {
    /// Body masses (kg), base first.
    pub masses: Vec<f64>,
    /// Body inertias (kg·m²).
    pub inertias: Vec<f64>,
    /// `L0`, then link lengths (m).
    pub lengths: Vec<f64>,
    /// 0, then link CoM offsets (m).
    pub com_offsets: Vec<f64>,
}

impl RobotParams {
    /// Number of bodies (and coordinates).
    pub fn n(&self) -> usize {
        self.masses.len()
    }

    /// The fixed-size parameters; errors if the size is not `N` or a value is invalid.
    pub fn chain<const N: usize>(&self) -> Result<ChainParams<N>, ParamError> {
        let arr = |v: &[f64]| -> [f64; N] {
            let mut a = [f64::NAN; N];
            for (slot, &x) in a.iter_mut().zip(v) {
                *slot = x;
            }
            a
        };
        if self.n() != N {
            return Err(ParamError {
                field: "masses",
                index: self.n().min(N),
                value: f64::NAN,
                rule: spacearm_model::ParamRule::Finite,
            });
        }
        ChainParams::new(
            arr(&self.masses),
            arr(&self.inertias),
            arr(&self.lengths),
            arr(&self.com_offsets),
        )
    }

    fn check(&self, prefix: &str) -> Result<(), InputError> {
        check_chain_values(
            &self.masses,
            &self.inertias,
            &self.lengths,
            &self.com_offsets,
        )
        .map_err(|e| InputError::from_param(prefix, e))?;
        // The spatial robot's ranges (spacearm_urdf::limits), within which the dynamics stay
        // finite: a body of 1e308 kg·m² passes the rules above but overflows the controller's
        // first torque.
        for (key, values, range) in [
            ("masses", &self.masses, &MASS),
            ("inertias", &self.inertias, &MOMENT),
            ("lengths", &self.lengths, &LENGTH),
        ] {
            if let Some((i, &v)) = values
                .iter()
                .enumerate()
                .find(|(_, v)| !range.contains(**v))
            {
                return Err(InputError::invalid(
                    format!("{prefix}.{key}[{i}]"),
                    format!("{v:e}"),
                    range.expected(),
                ));
            }
        }
        Ok(())
    }
}

/// The controllers' nominal model (docs/SPEC.md §2).
///
/// ```toml
/// [nominal]
/// kind = "scaled"      # D0 = kappa D, H0 = kappa H (the paper's Cases 3-4: kappa = 0.8)
/// kappa = 0.8
///
/// [nominal]
/// kind = "perturbed"   # a model of the same robot with parameters off by fractions
/// mass_error = [0.1, -0.2, 0.05]   # m0_i = (1 + error_i) m_i; one number or one per body
/// inertia_error = 0.1
/// length_error = 0.0               # L and Lc scaled together
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(
    tag = "kind",
    rename = "nominal model",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum NominalSpec {
    /// The exact model (Cases 1–2).
    #[default]
    #[serde(deserialize_with = "no_keys")]
    Exact,
    /// `D0 = kappa D`, `H0 = kappa H`.
    Scaled {
        /// The scale `kappa` (positive).
        kappa: f64,
    },
    /// The model built from perturbed physical parameters.
    Perturbed {
        /// Fractional mass errors (`> -1`); default 0.
        #[serde(default, skip_serializing_if = "is_default")]
        mass_error: NumberOrList,
        /// Fractional inertia errors (`> -1`); default 0.
        #[serde(default, skip_serializing_if = "is_default")]
        inertia_error: NumberOrList,
        /// Fractional length errors (`> -1`); `L_i` and `Lc_i` are scaled by the same factor;
        /// default 0.
        #[serde(default, skip_serializing_if = "is_default")]
        length_error: NumberOrList,
    },
}

/// A checked nominal model: a robot (the plant's, or one with perturbed parameters) and a scale.
#[derive(Clone, Debug, PartialEq)]
pub struct NominalParams {
    /// The nominal model's robot.
    pub robot: CheckedRobot,
    /// The scale `kappa` applied to its `D` and `H` (1 unless [`NominalSpec::Scaled`]).
    pub kappa: f64,
}

impl NominalParams {
    /// The nominal planar parameters, if the robot is planar.
    pub fn planar(&self) -> Option<&RobotParams> {
        self.robot.planar()
    }
}

impl NominalSpec {
    pub(super) fn resolve(&self, robot: &CheckedRobot) -> Result<NominalParams, InputError> {
        let bodies = robot.bodies();
        match self {
            NominalSpec::Exact => Ok(NominalParams {
                robot: robot.clone(),
                kappa: 1.0,
            }),
            NominalSpec::Scaled { kappa } => Ok(NominalParams {
                robot: robot.clone(),
                kappa: positive(*kappa, "nominal.kappa", "")?,
            }),
            NominalSpec::Perturbed {
                mass_error,
                inertia_error,
                length_error,
            } => {
                let rule = |v: f64| v.is_finite() && v > -1.0;
                let expected = "a finite fraction > -1";
                let me = mass_error.resolve(bodies, "nominal.mass_error", expected, rule)?;
                let ie = inertia_error.resolve(bodies, "nominal.inertia_error", expected, rule)?;
                let le = length_error.resolve(bodies, "nominal.length_error", expected, rule)?;
                let robot = match robot {
                    CheckedRobot::Planar(robot) => {
                        let scale = |v: &[f64], e: &[f64]| -> Vec<f64> {
                            v.iter().zip(e).map(|(x, e)| x * (1.0 + e)).collect()
                        };
                        let params = RobotParams {
                            masses: scale(&robot.masses, &me),
                            inertias: scale(&robot.inertias, &ie),
                            lengths: scale(&robot.lengths, &le),
                            com_offsets: scale(&robot.com_offsets, &le),
                        };
                        params.check("nominal (perturbed)")?;
                        CheckedRobot::Planar(params)
                    }
                    CheckedRobot::Spatial(robot) => {
                        if le.iter().any(|&e| e != 0.0) {
                            return Err(InputError::invalid(
                                "nominal.length_error",
                                echo_list(&le),
                                "0 for a URDF robot (its geometry is the file's; mass_error and \
                                 inertia_error act per body, base first)",
                            ));
                        }
                        CheckedRobot::Spatial(robot.perturbed(&me, &ie)?)
                    }
                };
                Ok(NominalParams { robot, kappa: 1.0 })
            }
        }
    }
}
