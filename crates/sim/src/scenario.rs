//! A whole experiment in one value: robot, nominal model, disturbance, reference, initial state,
//! labelled controllers, simulation, metric and recording settings.
//!
//! [`Scenario`] is the raw, serde form that users write (TOML) and presets return; every field
//! has a default so tiny files work, and unknown keys are rejected everywhere.
//! [`Scenario::validate`] is the one place that turns it into a [`CheckedScenario`], with errors
//! that name the key path, the value and the rule ([`InvalidValue`]).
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

use crate::disturbance::{DisturbanceModel, DisturbanceTerm};
use crate::integrator::Integrator;
use crate::metrics::MetricSettings;
use crate::runner::{SettingsError, whole_multiple};
use crate::trajectory::{Reference, Trajectory, paper_trajectories};
use crate::values::{InvalidValue, NumberOrList, finite, format_list, format_number, positive};
use serde::{Deserialize, Serialize};
use spacearm_control::{AnyController, ConfigError, ControllerConfig, MAX_COORDINATES};
use spacearm_model::{ChainParams, ParamError};
use std::path::{Path, PathBuf};

/// Fewest bodies a robot may have (a base and one link).
pub const MIN_BODIES: usize = 2;
/// Most bodies a robot may have (the controllers' per-coordinate capacity).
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
            controllers: default_controllers(),
        }
    }
}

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
/// com_offsets = [0.0, 0.5, 0.5]    # m: 0 for the base, Lc_i for the links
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
    /// 0 for the base, then each link's CoM offset from its joint (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com_offsets: Option<Vec<f64>>,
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
            masses: None,
            inertias: None,
            lengths: None,
            com_offsets: None,
        }
    }

    /// A robot from explicit lists (base first).
    pub fn lists(
        masses: Vec<f64>,
        inertias: Vec<f64>,
        lengths: Vec<f64>,
        com_offsets: Vec<f64>,
    ) -> Self {
        Self {
            preset: None,
            masses: Some(masses),
            inertias: Some(inertias),
            lengths: Some(lengths),
            com_offsets: Some(com_offsets),
        }
    }

    /// Resolves preset and overrides into checked parameters.
    fn resolve(&self) -> Result<RobotParams, InvalidValue> {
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
            |i: usize, name: &str, given: &Option<Vec<f64>>| -> Result<Vec<f64>, InvalidValue> {
                match (given, &base) {
                    (Some(v), _) => Ok(v.clone()),
                    (None, Some(b)) => Ok(b[i].clone()),
                    (None, None) => Err(InvalidValue::new(
                        format!("robot.{name}"),
                        "missing",
                        "a list (one per body, base first) when robot.preset is not given",
                    )),
                }
            };
        let masses = pick(0, "masses", &self.masses)?;
        let inertias = pick(1, "inertias", &self.inertias)?;
        let lengths = pick(2, "lengths", &self.lengths)?;
        let com_offsets = pick(3, "com_offsets", &self.com_offsets)?;
        let n = masses.len();
        if !(MIN_BODIES..=MAX_BODIES).contains(&n) {
            return Err(InvalidValue::new(
                "robot.masses",
                format_list(&masses),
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
                return Err(InvalidValue::new(
                    format!("robot.{name}"),
                    format_list(list),
                    format!("{n} values, like robot.masses (one per body, base first)"),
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

fn param_error(prefix: &str, e: ParamError) -> InvalidValue {
    InvalidValue::new(
        format!("{prefix}.{}[{}]", e.field, e.index),
        format_number(e.value),
        e.rule.expected(),
    )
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

    fn check(&self, prefix: &str) -> Result<(), InvalidValue> {
        macro_rules! check_n {
            ($($n:literal),*) => {
                match self.n() {
                    $($n => self.chain::<$n>().map(|_| ()),)*
                    _ => Ok(()),
                }
            };
        }
        check_n!(2, 3, 4, 5, 6, 7, 8).map_err(|e| param_error(prefix, e))
    }
}

/// The controllers' nominal model (SPEC §2).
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
#[serde(from = "NominalRepr", into = "NominalRepr")]
pub enum NominalSpec {
    /// The exact model (Cases 1–2).
    #[default]
    Exact,
    /// `D0 = kappa D`, `H0 = kappa H`.
    Scaled {
        /// The scale `kappa` (positive).
        kappa: f64,
    },
    /// The model built from perturbed physical parameters.
    Perturbed {
        /// Fractional mass errors (`> -1`); default 0.
        mass_error: NumberOrList,
        /// Fractional inertia errors (`> -1`); default 0.
        inertia_error: NumberOrList,
        /// Fractional length errors (`> -1`); `L_i` and `Lc_i` are scaled by the same factor;
        /// default 0.
        length_error: NumberOrList,
    },
}

/// The file form of [`NominalSpec`] (unit variant as an empty struct, so that unknown keys next
/// to `kind = "exact"` are rejected).
#[derive(Clone, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "nominal model",
    rename_all = "snake_case",
    deny_unknown_fields
)]
enum NominalRepr {
    Exact {},
    Scaled {
        kappa: f64,
    },
    Perturbed {
        #[serde(default, skip_serializing_if = "is_default")]
        mass_error: NumberOrList,
        #[serde(default, skip_serializing_if = "is_default")]
        inertia_error: NumberOrList,
        #[serde(default, skip_serializing_if = "is_default")]
        length_error: NumberOrList,
    },
}

impl From<NominalRepr> for NominalSpec {
    fn from(r: NominalRepr) -> Self {
        match r {
            NominalRepr::Exact {} => NominalSpec::Exact,
            NominalRepr::Scaled { kappa } => NominalSpec::Scaled { kappa },
            NominalRepr::Perturbed {
                mass_error,
                inertia_error,
                length_error,
            } => NominalSpec::Perturbed {
                mass_error,
                inertia_error,
                length_error,
            },
        }
    }
}

impl From<NominalSpec> for NominalRepr {
    fn from(n: NominalSpec) -> Self {
        match n {
            NominalSpec::Exact => NominalRepr::Exact {},
            NominalSpec::Scaled { kappa } => NominalRepr::Scaled { kappa },
            NominalSpec::Perturbed {
                mass_error,
                inertia_error,
                length_error,
            } => NominalRepr::Perturbed {
                mass_error,
                inertia_error,
                length_error,
            },
        }
    }
}

/// A checked nominal model: parameters and a scale.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NominalParams {
    /// The nominal model's physical parameters.
    pub params: RobotParams,
    /// The scale `kappa` applied to its `D` and `H` (1 unless [`NominalSpec::Scaled`]).
    pub kappa: f64,
}

impl NominalSpec {
    fn resolve(&self, robot: &RobotParams) -> Result<NominalParams, InvalidValue> {
        let n = robot.n();
        match self {
            NominalSpec::Exact => Ok(NominalParams {
                params: robot.clone(),
                kappa: 1.0,
            }),
            NominalSpec::Scaled { kappa } => Ok(NominalParams {
                params: robot.clone(),
                kappa: positive(*kappa, "nominal.kappa", "")?,
            }),
            NominalSpec::Perturbed {
                mass_error,
                inertia_error,
                length_error,
            } => {
                let rule = |v: f64| v.is_finite() && v > -1.0;
                let expected = "a finite fraction > -1";
                let me = mass_error.resolve(n, "nominal.mass_error", expected, rule)?;
                let ie = inertia_error.resolve(n, "nominal.inertia_error", expected, rule)?;
                let le = length_error.resolve(n, "nominal.length_error", expected, rule)?;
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
                Ok(NominalParams { params, kappa: 1.0 })
            }
        }
    }
}

/// The `reference` table.
///
/// ```toml
/// [reference]
/// kind = "custom"
/// coordinates = [
///     { kind = "exponentials", constant = 1.25, terms = [{ c = -1.4, lambda = 1.0 }, { c = 0.35, lambda = 4.0 }] },
///     { kind = "sinusoids", offset = 0.5, terms = [{ omega = 1.0, sin = 0.2 }] },
///     { kind = "constant", value = 0.0 },
/// ]
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(from = "ReferenceRepr", into = "ReferenceRepr")]
pub enum ReferenceSpec {
    /// The paper's trajectory (SPEC §2), for a base plus two links.
    #[default]
    Paper,
    /// One trajectory per coordinate, base first.
    Custom {
        /// The trajectories.
        coordinates: Vec<Trajectory>,
    },
}

/// The file form of [`ReferenceSpec`] (unit variant as an empty struct, so that unknown keys
/// next to `kind = "paper"` are rejected).
#[derive(Clone, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "reference",
    rename_all = "snake_case",
    deny_unknown_fields
)]
enum ReferenceRepr {
    Paper {},
    Custom { coordinates: Vec<Trajectory> },
}

impl From<ReferenceRepr> for ReferenceSpec {
    fn from(r: ReferenceRepr) -> Self {
        match r {
            ReferenceRepr::Paper {} => ReferenceSpec::Paper,
            ReferenceRepr::Custom { coordinates } => ReferenceSpec::Custom { coordinates },
        }
    }
}

impl From<ReferenceSpec> for ReferenceRepr {
    fn from(r: ReferenceSpec) -> Self {
        match r {
            ReferenceSpec::Paper => ReferenceRepr::Paper {},
            ReferenceSpec::Custom { coordinates } => ReferenceRepr::Custom { coordinates },
        }
    }
}

impl ReferenceSpec {
    fn resolve(&self, n: usize) -> Result<Reference, InvalidValue> {
        match self {
            ReferenceSpec::Paper => {
                if n != 3 {
                    return Err(InvalidValue::new(
                        "reference.kind",
                        "\"paper\"",
                        format!(
                            "a robot with 3 bodies (this one has {n}); give kind = \"custom\" with one trajectory per coordinate"
                        ),
                    ));
                }
                Ok(Reference::new(paper_trajectories()))
            }
            ReferenceSpec::Custom { coordinates } => {
                if coordinates.len() != n {
                    return Err(InvalidValue::new(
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

/// The initial state (SPEC §2: `q(0) = 2 rad` in every coordinate, `qdot(0) = 0`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// `q(0)` (rad): one number or one per coordinate.
    #[serde(default = "default_q0")]
    pub q: NumberOrList,
    /// `qdot(0)` (rad/s).
    #[serde(default)]
    pub qdot: NumberOrList,
}

impl Default for InitialState {
    fn default() -> Self {
        Self {
            q: default_q0(),
            qdot: NumberOrList::Number(0.0),
        }
    }
}

impl InitialState {
    /// `q(0) = q`, `qdot(0) = 0` in every coordinate.
    pub fn uniform(q: f64) -> Self {
        Self {
            q: NumberOrList::Number(q),
            qdot: NumberOrList::Number(0.0),
        }
    }

    fn resolve(&self, n: usize, path: &str) -> Result<(Vec<f64>, Vec<f64>), InvalidValue> {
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

/// Optional state bounds: leaving them stops a run (`|q_i| <= q_i`, `|qdot_i| <= qdot_i`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    /// Bound on `|q_i|` (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<NumberOrList>,
    /// Bound on `|qdot_i|` (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qdot: Option<NumberOrList>,
}

/// The `sim` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSpec {
    /// Simulated time `T` (s), a whole multiple of `control_period`; default 20.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Integrator step (s); for DoPri the largest step; default 1e-4.
    #[serde(default = "default_step")]
    pub dt: f64,
    /// Control period `Tc` (s), a whole multiple of `dt`; default 1e-4.
    #[serde(default = "default_step")]
    pub control_period: f64,
    /// The integrator: `"rk4"` (default), `"dopri5"`, or `{ kind = "dopri5", rtol, atol, h_min,
    /// max_steps_per_sample }`.
    #[serde(default)]
    pub integrator: Integrator,
    /// State bounds (none by default; non-finite states always stop a run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<BoundsSpec>,
    /// Actuator limits `|tau_i| <= torque_limit_i` (N·m) on every controller's output.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<NumberOrList>,
}

fn default_duration() -> f64 {
    20.0
}

fn default_step() -> f64 {
    1e-4
}

impl Default for SimSpec {
    fn default() -> Self {
        Self {
            duration: default_duration(),
            dt: default_step(),
            control_period: default_step(),
            integrator: Integrator::Rk4,
            bounds: None,
            torque_limit: None,
        }
    }
}

/// The `metrics` table (SPEC §5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// Convergence threshold `delta` (rad); default 1e-3.
    #[serde(default = "default_delta")]
    pub delta: f64,
    /// Steady-state window `[t_a, t_b]` (s); default `[5, duration]` (`[0, duration]` when the
    /// run is 5 s or shorter).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<[f64; 2]>,
}

fn default_delta() -> f64 {
    1e-3
}

impl Default for MetricsSpec {
    fn default() -> Self {
        Self {
            delta: default_delta(),
            window: None,
        }
    }
}

/// The `record` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// Keep every k-th control sample (and the last); default 10.
    #[serde(default = "default_every")]
    pub every: u64,
}

fn default_every() -> u64 {
    10
}

impl Default for RecordSpec {
    fn default() -> Self {
        Self {
            every: default_every(),
        }
    }
}

/// One `[[controllers]]` entry: a label, an optional initial-state override, and the
/// controller's configuration flattened into the same table.
///
/// ```toml
/// [[controllers]]
/// label = "q0 = 1.5"                # unique; also names the result folder
/// kind = "nftsmc"                   # any ControllerConfig kind, including "open_loop"
/// initial = { q = 1.5 }             # optional: overrides the scenario's [initial]
/// reaching = { eps = 0.5 }          # the controller's own keys (see spacearm-control)
/// ```
///
/// A missing `label` defaults to the `kind`. Errors in the controller's keys name the entry's
/// label.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Table")]
pub struct ControllerEntry {
    /// The label (unique within the scenario, non-empty).
    pub label: String,
    /// The controller.
    #[serde(flatten)]
    pub controller: ControllerConfig,
    /// Per-controller initial state; `None` uses the scenario's `initial` (Case 2 compares three
    /// initial states as three entries of one scenario).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialState>,
}

impl ControllerEntry {
    /// An entry without an initial-state override.
    pub fn new(label: impl Into<String>, controller: ControllerConfig) -> Self {
        Self {
            label: label.into(),
            initial: None,
            controller,
        }
    }
}

impl TryFrom<toml::Table> for ControllerEntry {
    type Error = String;

    /// Reads the label and `initial`, then the controller's own keys, so that every error names
    /// the entry.
    fn try_from(mut table: toml::Table) -> Result<Self, String> {
        let kinds = || ControllerConfig::KINDS.join(", ");
        let kind = match table.get("kind") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(format!(
                    "controller `kind` = {other}: expected a string, one of {}",
                    kinds()
                ));
            }
            None => {
                return Err(format!(
                    "controller entry without `kind`: expected one of {}",
                    kinds()
                ));
            }
        };
        let label = match table.remove("label") {
            Some(toml::Value::String(s)) => s,
            Some(other) => return Err(format!("controller `label` = {other}: expected a string")),
            None => kind.clone(),
        };
        if !ControllerConfig::KINDS.contains(&kind.as_str()) {
            return Err(format!(
                "controller `{label}`: kind = \"{kind}\": expected one of {}",
                kinds()
            ));
        }
        let initial = table
            .remove("initial")
            .map(toml::Value::try_into::<InitialState>)
            .transpose()
            .map_err(|e| format!("controller `{label}`: initial: {e}"))?;
        let controller = toml::Value::Table(table)
            .try_into::<ControllerConfig>()
            .map_err(|e| format!("controller `{label}`: {e}"))?;
        Ok(Self {
            label,
            initial,
            controller,
        })
    }
}

/// Errors from reading or validating a scenario.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("could not read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not a valid scenario (TOML syntax, unknown key, wrong type); the message
    /// shows the line.
    #[error("{0}")]
    Parse(#[from] toml::de::Error),
    /// A value broke a rule.
    #[error("invalid scenario: {0}")]
    Invalid(#[from] InvalidValue),
}

impl Scenario {
    /// Parses a scenario from TOML text (no validation yet).
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        Ok(toml::from_str(text)?)
    }

    /// Parses a scenario from an already parsed TOML table (e.g. after `--set` overrides).
    pub fn from_toml_table(table: toml::Table) -> Result<Self, ScenarioError> {
        Ok(toml::Value::Table(table).try_into()?)
    }

    /// Reads and parses a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text)
    }

    /// The scenario as TOML text that [`from_toml_str`](Self::from_toml_str) reads back equal.
    pub fn to_toml_string(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// Checks every rule and builds the typed, checked scenario (the one place validation
    /// happens).
    pub fn validate(&self) -> Result<CheckedScenario, InvalidValue> {
        check_scenario(self)
    }
}

/// One checked controller entry.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedController {
    /// The label.
    pub label: String,
    /// The folder name derived from the label ([`folder_name`]).
    pub folder: String,
    /// The controller.
    pub controller: ControllerConfig,
    /// Initial coordinates (rad).
    pub q0: Vec<f64>,
    /// Initial rates (rad/s).
    pub qdot0: Vec<f64>,
}

/// Checked simulation settings.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedSim {
    /// `T` (s).
    pub duration: f64,
    /// `dt` (s).
    pub dt: f64,
    /// `Tc` (s).
    pub control_period: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// `|q_i|` bounds (rad).
    pub q_bound: Option<Vec<f64>>,
    /// `|qdot_i|` bounds (rad/s).
    pub qdot_bound: Option<Vec<f64>>,
    /// Actuator limits (N·m).
    pub torque_limit: Option<Vec<f64>>,
}

/// A scenario that passed every rule: sizes agree, numbers are finite, timing is consistent,
/// labels are unique. Build it with [`Scenario::validate`]; run it with
/// [`crate::run_scenario`].
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedScenario {
    source: Scenario,
    n: usize,
    robot: RobotParams,
    nominal: NominalParams,
    disturbance: DisturbanceModel,
    reference: Reference,
    sim: CheckedSim,
    metrics: MetricSettings,
    record_every: u64,
    controllers: Vec<CheckedController>,
}

impl CheckedScenario {
    /// The scenario it was checked from.
    pub fn source(&self) -> &Scenario {
        &self.source
    }
    /// Scenario name.
    pub fn name(&self) -> &str {
        &self.source.name
    }
    /// Number of bodies and coordinates `N`.
    pub fn n(&self) -> usize {
        self.n
    }
    /// The plant's parameters.
    pub fn robot(&self) -> &RobotParams {
        &self.robot
    }
    /// The controllers' nominal model.
    pub fn nominal(&self) -> &NominalParams {
        &self.nominal
    }
    /// The disturbance.
    pub fn disturbance(&self) -> &DisturbanceModel {
        &self.disturbance
    }
    /// The reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    /// Simulation settings.
    pub fn sim(&self) -> &CheckedSim {
        &self.sim
    }
    /// Metric settings.
    pub fn metrics(&self) -> &MetricSettings {
        &self.metrics
    }
    /// Record every k-th sample.
    pub fn record_every(&self) -> u64 {
        self.record_every
    }
    /// The controllers.
    pub fn controllers(&self) -> &[CheckedController] {
        &self.controllers
    }
}

/// Names that a result folder may not take (files at the top of a result directory).
pub const RESERVED_FOLDERS: [&str; 2] = ["summary.csv", "scenario.toml"];

/// The folder name for a label: ASCII letters, digits and `-_.+=` are kept, every other
/// character (space, `/`, `\`, `:`, non-ASCII, …) becomes `_`; a leading `.` becomes `_` (no
/// hidden folders, no `..`); at most 64 characters; an empty result is `run`. Two labels whose
/// folder names are equal ignoring ASCII case are rejected by validation.
pub fn folder_name(label: &str) -> String {
    let mut out: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.+=".contains(c) {
                c
            } else {
                '_'
            }
        })
        .take(64)
        .collect();
    if out.starts_with('.') {
        out.replace_range(0..1, "_");
    }
    if out.is_empty() {
        out.push_str("run");
    }
    out
}

fn config_error(index: usize, e: ConfigError) -> InvalidValue {
    InvalidValue::new(
        format!("controllers[{index}].{}", e.path),
        e.value.to_string(),
        e.rule.to_string(),
    )
}

fn settings_error(e: SettingsError) -> InvalidValue {
    match e {
        SettingsError::NotPositive { name, value } => InvalidValue::new(
            format!("sim.{name}"),
            format_number(value),
            "a positive finite number (s)",
        ),
        SettingsError::PeriodNotMultipleOfStep { control_period, dt } => InvalidValue::new(
            "sim.control_period",
            format_number(control_period),
            format!(
                "a whole multiple of sim.dt = {} (relative tolerance 1e-9)",
                format_number(dt)
            ),
        ),
        SettingsError::DurationNotMultipleOfPeriod {
            duration,
            control_period,
        } => InvalidValue::new(
            "sim.duration",
            format_number(duration),
            format!(
                "a whole multiple of sim.control_period = {} (relative tolerance 1e-9)",
                format_number(control_period)
            ),
        ),
        SettingsError::Dopri {
            name,
            value,
            expected,
        } => InvalidValue::new(
            format!("sim.integrator.{name}"),
            format_number(value),
            expected,
        ),
    }
}

/// Checks what depends on the robot size `N`: controller per-coordinate lengths.
fn check_sized<const N: usize>(
    index: usize,
    config: &ControllerConfig,
) -> Result<(), InvalidValue> {
    AnyController::<N>::new(config)
        .map(|_| ())
        .map_err(|e| config_error(index, e))
}

fn check_scenario(s: &Scenario) -> Result<CheckedScenario, InvalidValue> {
    if s.name.trim().is_empty() {
        return Err(InvalidValue::new("name", "\"\"", "a non-empty name"));
    }
    let robot = s.robot.resolve()?;
    let n = robot.n();
    let nominal = s.nominal.resolve(&robot)?;
    let disturbance = DisturbanceModel::compile(&s.disturbance, n, "disturbance")?;
    let reference = s.reference.resolve(n)?;
    let (q0, qdot0) = s.initial.resolve(n, "initial")?;

    // Timing: the same rules as the runner's settings, reported with key paths.
    crate::runner::SimSettings::<1>::new(
        s.sim.duration,
        s.sim.dt,
        s.sim.control_period,
        s.sim.integrator,
    )
    .map_err(settings_error)?;
    debug_assert!(whole_multiple(s.sim.control_period, s.sim.dt).is_some());
    let bound = |v: &Option<NumberOrList>, path: &str, unit: &str| {
        v.as_ref()
            .map(|b| {
                b.resolve(n, path, &format!("a positive number{unit}"), |x| {
                    x > 0.0 && !x.is_nan()
                })
            })
            .transpose()
    };
    let (q_bound, qdot_bound) = match &s.sim.bounds {
        Some(b) => (
            bound(&b.q, "sim.bounds.q", " (rad)")?,
            bound(&b.qdot, "sim.bounds.qdot", " (rad/s)")?,
        ),
        None => (None, None),
    };
    let torque_limit = bound(&s.sim.torque_limit, "sim.torque_limit", " (N·m)")?;
    let sim = CheckedSim {
        duration: s.sim.duration,
        dt: s.sim.dt,
        control_period: s.sim.control_period,
        integrator: s.sim.integrator,
        q_bound,
        qdot_bound,
        torque_limit,
    };

    let delta = positive(s.metrics.delta, "metrics.delta", " (rad)")?;
    let [ta, tb] = s.metrics.window.unwrap_or_else(|| {
        let d = MetricSettings::for_duration(s.sim.duration);
        [d.window_start, d.window_end]
    });
    finite(ta, "metrics.window[0]")?;
    finite(tb, "metrics.window[1]")?;
    if !(0.0 <= ta && ta < tb && tb <= s.sim.duration * (1.0 + 1e-12)) {
        return Err(InvalidValue::new(
            "metrics.window",
            format_list(&[ta, tb]),
            format!(
                "[t_a, t_b] with 0 <= t_a < t_b <= sim.duration = {}",
                format_number(s.sim.duration)
            ),
        ));
    }
    let metrics = MetricSettings {
        delta,
        window_start: ta,
        window_end: tb.min(s.sim.duration),
    };
    if s.record.every == 0 {
        return Err(InvalidValue::new("record.every", "0", "an integer >= 1"));
    }

    if s.controllers.is_empty() {
        return Err(InvalidValue::new(
            "controllers",
            "[]",
            "at least one [[controllers]] entry",
        ));
    }
    let mut controllers: Vec<CheckedController> = Vec::with_capacity(s.controllers.len());
    for (i, entry) in s.controllers.iter().enumerate() {
        let at = format!("controllers[{i}]");
        if entry.label.trim().is_empty() {
            return Err(InvalidValue::new(
                format!("{at}.label"),
                format!("{:?}", entry.label),
                "a non-empty label",
            ));
        }
        let folder = folder_name(&entry.label);
        for (j, other) in controllers.iter().enumerate() {
            if other.label == entry.label {
                return Err(InvalidValue::new(
                    format!("{at}.label"),
                    format!("{:?}", entry.label),
                    format!("a unique label (controllers[{j}] has it)"),
                ));
            }
            if other.folder.eq_ignore_ascii_case(&folder) {
                return Err(InvalidValue::new(
                    format!("{at}.label"),
                    format!("{:?}", entry.label),
                    format!(
                        "a label whose folder name differs from controllers[{j}]'s ({:?} vs {:?}, ignoring case)",
                        folder, other.folder
                    ),
                ));
            }
        }
        if RESERVED_FOLDERS
            .iter()
            .any(|r| r.eq_ignore_ascii_case(&folder))
        {
            return Err(InvalidValue::new(
                format!("{at}.label"),
                format!("{:?}", entry.label),
                format!("a label other than {RESERVED_FOLDERS:?} (result files)"),
            ));
        }
        let config = &entry.controller;
        config.validate().map_err(|e| config_error(i, e))?;
        macro_rules! sized {
            ($($n:literal),*) => {
                match n {
                    $($n => check_sized::<$n>(i, config)?,)*
                    _ => {}
                }
            };
        }
        sized!(2, 3, 4, 5, 6, 7, 8);
        let (cq0, cqdot0) = match &entry.initial {
            Some(init) => init.resolve(n, &format!("{at}.initial"))?,
            None => (q0.clone(), qdot0.clone()),
        };
        controllers.push(CheckedController {
            label: entry.label.clone(),
            folder,
            controller: entry.controller,
            q0: cq0,
            qdot0: cqdot0,
        });
    }

    Ok(CheckedScenario {
        source: s.clone(),
        n,
        robot,
        nominal,
        disturbance,
        reference,
        sim,
        metrics,
        record_every: s.record.every,
        controllers,
    })
}
