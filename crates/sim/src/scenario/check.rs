//! Every rule of a scenario, in one place: [`check_scenario`] turns a [`Scenario`] into a
//! [`CheckedScenario`] whose parts are built for the robot's size ([`super::sized`]), with errors
//! that name the key path, the value and the rule ([`InputError`]).

use super::Scenario;
use super::controllers::Follow;
use super::reference::ReferenceSpec;
use super::robot::RobotFile;
use super::sized::{Parts, SizeVisitor, SizedScenario};
use crate::disturbance::DisturbanceModel;
use crate::error::InputError;
use crate::hardware::HardwareParams;
use crate::integrator::Integrator;
use crate::metrics::MetricSettings;
use crate::numbers::{echo_list, echo_number, format_bytes, format_count};
use crate::output::{RESERVED_FOLDERS, folder_name};
use crate::record::Signal;
use crate::simulation::Timing;
use crate::spatial::BaseMode;
use crate::task::{BaseAttitudeSource, CheckedTask, TaskCoordinates};
use crate::trajectory::{Reference, Trajectory};
use crate::values::{NumberOrList, finite, positive};
use spacearm_control::{ControllerConfig, ValidConfig};

use super::robot::{CheckedRobot, NominalParams};

/// One checked controller entry.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedController {
    /// The label.
    pub label: String,
    /// The folder name derived from the label ([`folder_name`]).
    pub folder: String,
    /// The controller.
    pub controller: ControllerConfig,
    /// The same configuration, validated: what the sized build builds for the robot's size.
    pub(crate) valid: ValidConfig,
    /// With `follow = "task-space"`, the task's coordinates the controller acts on
    /// (docs/SPEC.md §7.9); `None` for a controller of the joint reference.
    pub task_space: Option<TaskCoordinates>,
    /// Initial coordinates (rad): the entry's own `initial`, else the scenario's.
    pub q0: Vec<f64>,
    /// Initial rates (rad/s).
    pub qdot0: Vec<f64>,
}

/// Checked simulation settings.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckedSim {
    /// The checked timing (the fields below repeat its values).
    pub timing: Timing,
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
    /// `source` as the scenario file that reads back as it (its robot file, if any, at the copy's
    /// path).
    file: String,
    /// The robot file it read, if any.
    robot_file: Option<RobotFile>,
    n: usize,
    robot: CheckedRobot,
    nominal: NominalParams,
    disturbance: DisturbanceModel,
    reference: Reference,
    /// The scenario's `[initial]` state, resolved per coordinate: `(q0, qdot0)`.
    initial: (Vec<f64>, Vec<f64>),
    /// `[initial] h0` when not zero (kg·m²/s, world axes): a drifting free-floating base.
    drift: Option<[f64; 3]>,
    sim: CheckedSim,
    metrics: MetricSettings,
    record_every: u64,
    hardware: HardwareParams,
    task: Option<CheckedTask>,
    controllers: Vec<CheckedController>,
    sized: SizedScenario,
}

impl CheckedScenario {
    /// The scenario it was checked from.
    pub fn source(&self) -> &Scenario {
        &self.source
    }
    /// The scenario as a scenario file (TOML) that reads back as [`source`](Self::source):
    /// what a result folder records as `scenario.toml`. A scenario that reads a robot file
    /// names its copy instead ([`RobotFile::copy`], a path relative to the result folder), so
    /// that the folder runs again by itself.
    pub fn file(&self) -> &str {
        &self.file
    }
    /// The robot file the scenario read (`robot.urdf`), with the path of its copy in a result
    /// folder; `None` for a planar or shipped robot.
    pub fn robot_file(&self) -> Option<&RobotFile> {
        self.robot_file.as_ref()
    }
    /// Scenario name.
    pub fn name(&self) -> &str {
        &self.source.name
    }
    /// Number of controlled coordinates `N` (for a planar robot, also its number of bodies).
    pub fn n(&self) -> usize {
        self.n
    }
    /// The plant's robot: planar parameters or a spatial robot.
    pub fn robot(&self) -> &CheckedRobot {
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

    /// The actuators and sensors between controller and plant.
    pub fn hardware(&self) -> &HardwareParams {
        &self.hardware
    }
    /// The reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    /// The scenario's `[initial]` state, one value per coordinate: `q(0)` (rad) and `qdot(0)`
    /// (rad/s). An entry with its own `initial` has its own ([`CheckedController::q0`]).
    pub fn initial(&self) -> (&[f64], &[f64]) {
        (&self.initial.0, &self.initial.1)
    }
    /// The system's initial angular momentum `[initial] h0` (kg·m²/s, world axes, about the
    /// centre of mass) of a drifting free-floating robot; `None` at zero momentum (absent or
    /// zero: the run is the zero-momentum one, docs/SPEC.md §7.7).
    pub fn drift(&self) -> Option<[f64; 3]> {
        self.drift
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
    /// The end-effector task, if any.
    pub fn task(&self) -> Option<&CheckedTask> {
        self.task.as_ref()
    }
    /// The controllers.
    pub fn controllers(&self) -> &[CheckedController] {
        &self.controllers
    }
    /// Hands the parts built for the robot's size (plant, nominal model, settings,
    /// controllers) to `visitor`, with the size as a constant: the one dispatch on robot size.
    pub fn visit<V: SizeVisitor>(&self, visitor: V) -> V::Output {
        self.sized.visit(self, visitor)
    }
}

/// The limits of `[sim.limits]` ([`LimitsSpec`](super::settings::LimitsSpec)): integration steps and the recorded time
/// series' memory, each refused with the key, the size, the limit and how to raise it. Runs after
/// the timing rules (so `sim.dt` and `sim.control_period` are positive and consistent).
fn check_sizes(s: &Scenario, n: usize) -> Result<(), InputError> {
    let limits = &s.sim.limits;
    let steps = s.sim.duration / s.sim.dt;
    // NaN-safe: a NaN size is refused too.
    if steps.is_nan() || steps > limits.samples as f64 {
        return Err(InputError::invalid(
            "sim.duration",
            echo_number(s.sim.duration),
            format!(
                "at most sim.limits.samples = {} integration steps, but sim.duration / sim.dt = \
                 {} / {} = {} steps; shorten sim.duration, or raise the limit with \
                 `--set sim.limits.samples=N` ([sim.limits] samples = N)",
                format_count(limits.samples as f64),
                echo_number(s.sim.duration),
                echo_number(s.sim.dt),
                format_count(steps)
            ),
        ));
    }
    let every = s.record.every.max(1) as f64;
    let rows = (s.sim.duration / s.sim.control_period / every).floor() + 2.0;
    let columns = (1 + (Signal::ALWAYS.len() + Signal::OPTIONAL.len()) * n) as f64;
    let controllers = s.controllers.len().max(1) as f64;
    let bytes = controllers * rows * columns * 8.0;
    if bytes.is_nan() || bytes > limits.record_bytes as f64 {
        return Err(InputError::invalid(
            "record.every",
            s.record.every.to_string(),
            format!(
                "a record within sim.limits.record_bytes = {}, but {} controller(s) × {} rows × \
                 up to {} columns × 8 bytes = {}; record less (raise record.every or shorten \
                 sim.duration), or raise the limit with `--set sim.limits.record_bytes=N` \
                 ([sim.limits] record_bytes = N)",
                format_bytes(limits.record_bytes as f64),
                controllers,
                format_count(rows),
                columns,
                format_bytes(bytes)
            ),
        ));
    }
    Ok(())
}

/// The scenario as a scenario file that reads back as the same scenario: the record a result
/// folder keeps (`scenario.toml`), made once here so that no writer has to.
fn scenario_file(s: &Scenario) -> Result<String, InputError> {
    let refused = |why: String| {
        InputError::new(format!(
            "the scenario cannot be recorded as a scenario file ({why})"
        ))
    };
    let text = s.to_toml_string().map_err(|e| refused(e.to_string()))?;
    match Scenario::from_toml_str(&text) {
        Ok(back) if back == *s => Ok(text),
        Ok(_) => Err(refused("its file reads back as another scenario".into())),
        Err(e) => Err(refused(format!("its file does not read back: {e}"))),
    }
}

/// `[initial] h0`, the system's angular momentum (docs/SPEC.md §7.7): three finite numbers
/// (kg·m²/s), on a free-floating spatial robot; `None` when absent or zero. With a task, the
/// layer must read the base's attitude sensor (dead reckoning does not integrate a drift).
fn check_drift(s: &Scenario, robot: &CheckedRobot) -> Result<Option<[f64; 3]>, InputError> {
    let Some(h0) = &s.initial.h0 else {
        return Ok(None);
    };
    let path = "initial.h0";
    let value = echo_list(h0);
    let h: [f64; 3] = h0.as_slice().try_into().map_err(|_| {
        InputError::invalid(
            path,
            value.clone(),
            format!(
                "three numbers [hx, hy, hz] (kg·m²/s, world axes), not {}",
                h0.len()
            ),
        )
    })?;
    if let Some(x) = h.iter().find(|x| !x.is_finite()) {
        return Err(InputError::invalid(
            path,
            value,
            format!("finite numbers (kg·m²/s); {} is not", echo_number(*x)),
        ));
    }
    if h.iter().all(|&x| x == 0.0) {
        return Ok(None);
    }
    match robot.spatial().map(|r| r.base()) {
        None => Err(InputError::invalid(
            path,
            value,
            "zero on a planar robot (an initial momentum needs a free-floating spatial robot)",
        )),
        Some(BaseMode::AttitudeControlled) => Err(InputError::invalid(
            path,
            value,
            "zero on an attitude-controlled base (its attitude is a controlled coordinate; an \
             initial momentum needs base = \"free-floating\")",
        )),
        Some(BaseMode::FreeFloating) => {
            if let Some(task) = &s.task {
                if task.base_attitude == BaseAttitudeSource::Estimated {
                    return Err(InputError::invalid(
                        path,
                        value,
                        "zero with [task] base_attitude = \"estimated\" (dead reckoning does not \
                         integrate a drift; read the attitude sensor, \"measured\")",
                    ));
                }
            }
            Ok(Some(h))
        }
    }
}

pub(super) fn check_scenario(s: &Scenario) -> Result<CheckedScenario, InputError> {
    if s.name.trim().is_empty() {
        return Err(InputError::invalid("name", "\"\"", "a non-empty name"));
    }
    let robot = s.robot.resolve()?;
    // The rules that number coordinates are written for the planar chain, whose coordinate 0 is
    // the base; their messages say what coordinate 0 is for this robot.
    let first = robot.first_coordinate();
    check_for_robot(s, robot).map_err(|e| e.numbered_from(first.as_deref()))
}

fn check_for_robot(s: &Scenario, robot: CheckedRobot) -> Result<CheckedScenario, InputError> {
    let n = robot.n();
    let nominal = s.nominal.resolve(&robot)?;
    let disturbance = DisturbanceModel::compile(&s.disturbance, n, "disturbance")?;
    let initial = s.initial.resolve(n, "initial")?;
    let drift = check_drift(s, &robot)?;
    // With a task the layer makes the joint reference (docs/SPEC.md §7.9) and the scenario's is
    // not used: one left at its default (the paper's, for three coordinates) holds the initial
    // joints instead, so a task scenario need not give one that fits its robot.
    let reference = if s.task.is_some() && s.reference == ReferenceSpec::default() {
        Reference::new(
            initial
                .0
                .iter()
                .map(|&value| Trajectory::Constant { value })
                .collect(),
        )
    } else {
        s.reference.resolve(n)?
    };
    let task = s
        .task
        .as_ref()
        .map(|t| t.check(&robot, &initial.0, s.sim.duration))
        .transpose()?;
    // The base's attitude sensor is read by a task's layer alone (docs/SPEC.md §7.9).
    if s.sensor.base_attitude.is_some() {
        let reader = match &task {
            None => Some("a scenario without a [task] table"),
            Some(t) if t.base_attitude == BaseAttitudeSource::Estimated => {
                Some("a task with base_attitude = \"estimated\" (dead reckoning)")
            }
            Some(_) => None,
        };
        if let Some(reader) = reader {
            return Err(InputError::invalid(
                "sensor.base_attitude",
                "a table",
                format!(
                    "no [sensor.base_attitude] on {reader}: only an end-effector task's layer \
                     with base_attitude = \"measured\" reads the base's attitude sensor"
                ),
            ));
        }
    }
    let hardware = HardwareParams {
        actuator: (!s.actuator.is_off())
            .then(|| s.actuator.check(n, "actuator"))
            .transpose()?,
        sensor: (!s.sensor.is_off())
            .then(|| s.sensor.check(n, "sensor"))
            .transpose()?,
    };

    // Timing, checked once: the runner's settings are built from it.
    let timing = Timing::new(
        s.sim.duration,
        s.sim.dt,
        s.sim.control_period,
        s.sim.integrator,
    )?;
    check_sizes(s, n)?;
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
        timing,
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
        return Err(InputError::invalid(
            "metrics.window",
            echo_list(&[ta, tb]),
            format!(
                "[t_a, t_b] with 0 <= t_a < t_b <= sim.duration = {}",
                echo_number(s.sim.duration)
            ),
        ));
    }
    let metrics = MetricSettings {
        delta,
        window_start: ta,
        window_end: tb.min(s.sim.duration),
    };
    if s.record.every == 0 {
        return Err(InputError::invalid("record.every", "0", "an integer >= 1"));
    }

    if s.controllers.is_empty() {
        return Err(InputError::invalid(
            "controllers",
            "[]",
            "at least one [[controllers]] entry",
        ));
    }
    let mut controllers: Vec<CheckedController> = Vec::with_capacity(s.controllers.len());
    for (i, entry) in s.controllers.iter().enumerate() {
        let at = format!("controllers[{i}]");
        if entry.label.trim().is_empty() {
            return Err(InputError::invalid(
                format!("{at}.label"),
                format!("{:?}", entry.label),
                "a non-empty label",
            ));
        }
        if let Some(c) = entry.label.chars().find(|c| c.is_control()) {
            return Err(InputError::invalid(
                format!("{at}.label"),
                format!("{:?}", entry.label),
                format!(
                    "a label without control characters (it holds U+{:04X}; labels are written \
                     into summary.csv and the plots)",
                    c as u32
                ),
            ));
        }
        let folder = folder_name(&entry.label);
        for (j, other) in controllers.iter().enumerate() {
            if other.label == entry.label {
                return Err(InputError::invalid(
                    format!("{at}.label"),
                    format!("{:?}", entry.label),
                    format!("a unique label (controllers[{j}] has it)"),
                ));
            }
            if other.folder.eq_ignore_ascii_case(&folder) {
                return Err(InputError::invalid(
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
            return Err(InputError::invalid(
                format!("{at}.label"),
                format!("{:?}", entry.label),
                format!(
                    "a label whose folder name ({folder:?}) is none of {} (names of the result \
                     folder's own files and folders, ignoring case)",
                    RESERVED_FOLDERS.join(", ")
                ),
            ));
        }
        let valid = entry
            .controller
            .checked()
            .map_err(|e| InputError::from_config(&at, e))?;
        let task_space = match entry.follow {
            Follow::ResolvedRate => None,
            Follow::TaskSpace => {
                let value = format!("{:?}", Follow::TaskSpace.name());
                let Some(task) = &task else {
                    return Err(InputError::invalid(
                        format!("{at}.follow"),
                        value,
                        "\"resolved-rate\" on a scenario without a [task] table (a controller \
                         follows a task in task space only where there is one)",
                    ));
                };
                if !matches!(
                    entry.controller,
                    ControllerConfig::Nftsmc(_) | ControllerConfig::NftsmcWnn(_)
                ) {
                    return Err(InputError::invalid(
                        format!("{at}.follow"),
                        value,
                        format!(
                            "\"resolved-rate\" for kind {:?} (only nftsmc and nftsmc_wnn follow \
                             a task in task space)",
                            entry.controller.kind()
                        ),
                    ));
                }
                Some(task.coordinates)
            }
        };
        let (cq0, cqdot0) = match &entry.initial {
            Some(init) => {
                if let Some(h0) = &init.h0 {
                    return Err(InputError::invalid(
                        format!("{at}.initial.h0"),
                        echo_list(h0),
                        "no h0 in an entry's initial state: the momentum is the scenario's \
                         ([initial] h0)",
                    ));
                }
                init.resolve(n, &format!("{at}.initial"))?
            }
            None => initial.clone(),
        };
        controllers.push(CheckedController {
            label: entry.label.clone(),
            folder,
            controller: entry.controller,
            valid,
            task_space,
            q0: cq0,
            qdot0: cqdot0,
        });
    }

    let sized = SizedScenario::build(
        n,
        &Parts {
            robot: &robot,
            nominal: &nominal,
            disturbance: &disturbance,
            initial: &initial,
            sim: &sim,
            controllers: &controllers,
        },
    )?;
    let robot_file = s.robot.robot_file(&robot)?;
    let file = match &robot_file {
        Some(copy) => {
            let mut record = s.clone();
            record.robot.urdf = Some(copy.copy.clone());
            scenario_file(&record)?
        }
        None => scenario_file(s)?,
    };
    Ok(CheckedScenario {
        source: s.clone(),
        file,
        robot_file,
        n,
        robot,
        nominal,
        disturbance,
        reference,
        initial,
        drift,
        sim,
        metrics,
        record_every: s.record.every,
        hardware,
        task,
        controllers,
        sized,
    })
}
