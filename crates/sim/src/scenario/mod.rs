//! A whole experiment in one value: robot, nominal model, disturbance, reference, initial state,
//! labelled controllers, simulation, metric and recording settings.
//!
//! [`Scenario`] is the raw, serde form that users write (TOML) and presets return; every field
//! has a default so tiny files work, and unknown keys are rejected everywhere.
//! [`Scenario::validate`] is the one place that turns it into a [`CheckedScenario`], with errors
//! that name the key path, the value and the rule ([`InputError`]).
//!
//! ```toml
//! name = "case3"
//! description = "Case 3: kappa = 0.8 and tau_d; NFTSMC vs NFTSMC-WNN"
//!
//! [robot]
//! preset = "paper"            # or masses/inertias/lengths/com_offsets lists, base first
//!
//! [nominal]
//! kind = "scaled"             # "exact" | "scaled" {kappa} | "perturbed" {mass_error, inertia_error, length_error}
//! kappa = 0.8
//!
//! [[disturbance]]
//! kind = "paper"              # "paper" | "sinusoids" | "step" | "noise"; terms are summed
//!
//! [reference]
//! kind = "paper"              # or kind = "custom" with one trajectory per coordinate
//!
//! [initial]
//! q = 2.0                     # rad; one number or one per coordinate
//! qdot = 0.0
//!
//! [sim]
//! duration = 20.0             # s
//! dt = 1e-4                   # s, integrator step (DoPri: largest step)
//! control_period = 1e-4       # s, a whole multiple of dt
//! integrator = "rk4"          # or "dopri5", or { kind = "dopri5", rtol = 1e-8, atol = 1e-10 }
//!
//! [metrics]
//! delta = 1e-3                # rad
//! window = [5.0, 20.0]        # s (default [5, duration])
//!
//! [record]
//! every = 10
//!
//! [[controllers]]
//! label = "NFTSMC"
//! kind = "nftsmc"
//!
//! [[controllers]]
//! label = "NFTSMC-WNN"
//! kind = "nftsmc_wnn"
//! ```
//!
//! ## Where things are
//!
//! - this module: the file schema's top level ([`Scenario`]), reading and writing it;
//! - [`robot`]: the plant's parameters ([`RobotSpec`]) and the controllers' nominal model
//!   ([`NominalSpec`]);
//! - [`reference`]: the reference trajectory ([`ReferenceSpec`]) and the initial state;
//! - [`settings`]: simulation timing and bounds, metric and recording settings;
//! - [`controllers`]: the labelled `[[controllers]]` entries;
//! - [`check`]: every rule, turning a [`Scenario`] into a [`CheckedScenario`];
//! - [`sized`]: the one place the robot size is dispatched: a checked scenario holds its plant,
//!   nominal model, settings and controllers already built for its size, so running it cannot
//!   fail at setup.

pub mod check;
pub mod controllers;
pub mod reference;
pub mod robot;
pub mod settings;
pub mod sized;

pub use crate::spatial::BaseMode;
pub use check::{CheckedController, CheckedScenario, CheckedSim};
pub use controllers::{ControllerEntry, Follow};
pub use reference::{InitialState, ReferenceSpec};
pub use robot::{
    CheckedRobot, NominalParams, NominalSpec, ROBOT_FOLDER, RobotFile, RobotParams, RobotPreset,
    RobotSpec,
};
pub use settings::{BoundsSpec, MetricsSpec, RecordSpec, SimSpec};
pub use sized::{Built, BuiltController, RobotModel, SUPPORTED_SIZES, SizeVisitor};

use crate::disturbance::DisturbanceTerm;
use crate::error::InputError;
use crate::hardware::{ActuatorSpec, SensorSpec};
use serde::{Deserialize, Serialize};
use spacearm_control::{ControllerConfig, MAX_COORDINATES};
use std::path::Path;

/// Fewest bodies a planar robot may have (a base and one link).
pub const MIN_BODIES: usize = 2;
/// Most bodies a planar robot may have (the controllers' per-coordinate capacity).
pub const MAX_BODIES: usize = MAX_COORDINATES;

fn default_name() -> String {
    "scenario".into()
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// A whole experiment, as written in a scenario file (see the [module docs](self)).
///
/// Built in Rust from the defaults (the paper's robot, reference and initial state):
///
/// ```
/// use spacearm_control::{ControllerConfig, NftsmcConfig};
/// use spacearm_sim::scenario::{ControllerEntry, NominalSpec, Scenario, SimSpec};
/// use spacearm_sim::{DisturbanceTerm, NumberOrList};
///
/// let scenario = Scenario {
///     name: "kappa-0.9".into(),
///     nominal: NominalSpec::Scaled { kappa: 0.9 },
///     disturbance: vec![
///         DisturbanceTerm::Paper,
///         DisturbanceTerm::Step { time: 1.0, value: NumberOrList::List(vec![0.0, 0.5, 0.0]) },
///     ],
///     sim: SimSpec { duration: 2.0, ..SimSpec::default() },
///     metrics: spacearm_sim::scenario::MetricsSpec { delta: 1e-3, window: Some([1.0, 2.0]) },
///     controllers: vec![
///         ControllerEntry::new("NFTSMC", ControllerConfig::Nftsmc(NftsmcConfig::default())),
///         ControllerEntry::new("NFTSMC-WNN", ControllerConfig::default()),
///     ],
///     ..Scenario::default()
/// };
/// let checked = scenario.validate()?;
/// assert_eq!(checked.n(), 3);
/// // The same scenario as a file that `Scenario::from_toml_str` reads back equal:
/// let text = scenario.to_toml_string()?;
/// assert_eq!(Scenario::from_toml_str(&text)?, scenario);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used in result files.
    #[serde(default = "default_name")]
    pub name: String,
    /// One or a few sentences on what the scenario shows.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The robot (the plant's physical parameters).
    #[serde(default)]
    pub robot: RobotSpec,
    /// The controllers' nominal model.
    #[serde(default)]
    pub nominal: NominalSpec,
    /// External disturbance terms, summed (none by default).
    #[serde(default)]
    pub disturbance: Vec<DisturbanceTerm>,
    /// Reference trajectory (the paper's by default).
    #[serde(default)]
    pub reference: ReferenceSpec,
    /// Initial state (the paper's `q = 2`, `qdot = 0` by default).
    #[serde(default)]
    pub initial: InitialState,
    /// Simulation timing, integrator, bounds.
    #[serde(default)]
    pub sim: SimSpec,
    /// Metric settings.
    #[serde(default)]
    pub metrics: MetricsSpec,
    /// Recording settings.
    #[serde(default)]
    pub record: RecordSpec,
    /// Non-ideal actuators between controller and plant (ideal unless given).
    #[serde(default, skip_serializing_if = "ActuatorSpec::is_off")]
    pub actuator: ActuatorSpec,
    /// Non-ideal sensors between plant and controller (ideal unless given).
    #[serde(default, skip_serializing_if = "SensorSpec::is_off")]
    pub sensor: SensorSpec,
    /// An end-effector task (spatial free-floating robots): every controller then tracks the
    /// joint reference of the task's resolved-rate layer (docs/SPEC.md §7.9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<crate::task::TaskSpec>,
    /// The controllers to compare, each run on its own copy of the plant (default: one
    /// NFTSMC-WNN, the paper's proposed controller).
    #[serde(default = "default_controllers")]
    pub controllers: Vec<ControllerEntry>,
}

fn default_controllers() -> Vec<ControllerEntry> {
    vec![ControllerEntry::new(
        "NFTSMC-WNN",
        ControllerConfig::default(),
    )]
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: default_name(),
            description: String::new(),
            robot: RobotSpec::default(),
            nominal: NominalSpec::default(),
            disturbance: Vec::new(),
            reference: ReferenceSpec::default(),
            initial: InitialState::default(),
            sim: SimSpec::default(),
            metrics: MetricsSpec::default(),
            record: RecordSpec::default(),
            actuator: ActuatorSpec::default(),
            sensor: SensorSpec::default(),
            task: None,
            controllers: default_controllers(),
        }
    }
}

impl Scenario {
    /// Parses a scenario from TOML text (no validation yet).
    pub fn from_toml_str(text: &str) -> Result<Self, InputError> {
        toml::from_str(text).map_err(|e| InputError::syntax(&e))
    }

    /// Parses a scenario from an already parsed TOML table (e.g. after `--set` overrides).
    pub fn from_toml_table(table: toml::Table) -> Result<Self, InputError> {
        toml::Value::Table(table)
            .try_into()
            .map_err(|e| InputError::syntax(&e))
    }

    /// Reads and parses a scenario file (no validation yet), as [`crate::source::read_file`]
    /// reads it: a relative `robot.urdf` path is resolved against the file's folder, and errors
    /// name the file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, InputError> {
        let path = path.as_ref();
        let tree = crate::source::read_file(path)?;
        Self::from_toml_table(tree).map_err(|e| e.context(path.display()))
    }

    /// The scenario as TOML text that [`from_toml_str`](Self::from_toml_str) reads back equal.
    pub fn to_toml_string(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// Checks every rule and builds the typed, checked scenario (the one place validation
    /// happens).
    pub fn validate(&self) -> Result<CheckedScenario, InputError> {
        check::check_scenario(self)
    }
}
