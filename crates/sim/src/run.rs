//! Running a checked scenario: one run per controller, in parallel, deterministic.
//!
//! A [`CheckedScenario`] holds its plant, nominal model, settings and controllers already built
//! for its size ([`crate::scenario::sized`]); running visits them with the size as a constant,
//! so the step loop is fully monomorphised and a run cannot fail at setup. [`run_with`] runs any
//! [`Controller`] (a Python one, say) on the same plant, reference, metrics and recording.

use crate::drift::{Drift, DriftingPlant};
use crate::integrator::State;
use crate::limits::{LimitMetrics, LimitMonitor, controlled_limits};
use crate::metrics::{Metrics, MetricsMonitor};
use crate::record::{Recorder, TimeSeries};
use crate::scenario::{Built, CheckedScenario, RobotFile, SizeVisitor};
use crate::simulation::{Monitor, RunStats, Simulation, StopError};
use crate::spatial::BaseMotion;
use crate::task_layer::{SharedTaskSample, TaskLayer, TaskMetrics, TaskMonitor};
use crate::task_space::TaskSpaceController;
use rayon::prelude::*;
use serde::Serialize;
use spacearm_control::Controller;
use spacearm_model::Dynamics;
use spacearm_model::spatial::Vec3;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// Counters reported with a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RunCounters {
    /// Samples produced, integrator work.
    #[serde(flatten)]
    pub stats: RunStats,
    /// Singular-term guards the controller applied (classic TSMC), in total.
    pub singular_guard_hits: u64,
    /// Torque components the controller clipped, in total.
    pub controller_torque_clips: u64,
}

/// The result of one controller's run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    /// The entry's label.
    pub label: String,
    /// Folder name for result files (see [`crate::output::folder_name`]).
    pub folder: String,
    /// The controller's kind (`nftsmc_wnn`, `open_loop`, …).
    pub kind: String,
    /// The recorded time series (up to the stop, if it stopped).
    pub series: TimeSeries,
    /// docs/SPEC.md §5 metrics over what was simulated.
    pub metrics: Metrics,
    /// Why the run stopped early, if it did.
    pub stop: Option<StopError>,
    /// The end-effector task's metrics, if the scenario has a task.
    pub task: Option<TaskMetrics>,
    /// The margins to the robot's joint limits, if its URDF gives any (docs/SPEC.md §7.10).
    pub limits: Option<LimitMetrics>,
    /// Work counters.
    pub counters: RunCounters,
    /// Wall-clock time of the run (not written to result files, which stay deterministic).
    pub wall_time: Duration,
}

impl RunOutcome {
    /// True if the run reached its end time.
    pub fn completed(&self) -> bool {
        self.stop.is_none()
    }
}

/// The result of a whole scenario: one [`RunOutcome`] per controller, in scenario order.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioOutcome {
    /// Scenario name.
    pub name: String,
    /// Scenario description.
    pub description: String,
    /// Number of coordinates.
    pub n: usize,
    /// The scenario as TOML (written next to the results).
    pub scenario_toml: String,
    /// The robot files it read, which `scenario_toml` names at their copies' paths (written
    /// next to the results too).
    pub robot_files: Vec<RobotFile>,
    /// The runs.
    pub runs: Vec<RunOutcome>,
}

impl ScenarioOutcome {
    /// The outcome of `scenario`'s `runs`, with its name, description, size and file.
    pub fn new(scenario: &CheckedScenario, runs: Vec<RunOutcome>) -> Self {
        Self {
            name: scenario.name().to_string(),
            description: scenario.source().description.clone(),
            n: scenario.n(),
            scenario_toml: scenario.file().to_string(),
            robot_files: scenario.robot_file().into_iter().cloned().collect(),
            runs,
        }
    }

    /// The run with this label.
    pub fn run(&self, label: &str) -> Option<&RunOutcome> {
        self.runs.iter().find(|r| r.label == label)
    }
}

/// Runs every controller of the scenario, in parallel on the rayon pool; results come back in
/// scenario order and are bit-identical whatever the thread count (each run is sequential and
/// shares nothing mutable).
pub fn run_scenario(scenario: &CheckedScenario) -> ScenarioOutcome {
    let runs = (0..scenario.controllers().len())
        .into_par_iter()
        .map(|i| run_controller(scenario, i))
        .collect();
    ScenarioOutcome::new(scenario, runs)
}

/// Runs controller `index` of the scenario alone (on the calling thread).
///
/// # Panics
/// If `index` is out of range.
pub fn run_controller(scenario: &CheckedScenario, index: usize) -> RunOutcome {
    /// Runs one of the scenario's own controllers, from its initial state.
    struct RunEntry(usize);
    impl SizeVisitor for RunEntry {
        type Output = RunOutcome;
        fn visit<const N: usize, M: Dynamics<N> + Clone + Sync>(
            self, scenario: &CheckedScenario, built: &Built<N, M>,
        ) -> RunOutcome {
            let entry = &scenario.controllers()[self.0];
            let prepared = &built.controllers[self.0];
            let identity = RunIdentity {
                label: &entry.label,
                folder: &entry.folder,
                kind: entry.controller.kind(),
            };
            // A controller that follows the task in task space reads the layer's samples.
            let task_space = prepared.task_space.as_ref().and_then(|law| {
                let task = scenario.task()?;
                let nominal = scenario.nominal().robot.spatial()?;
                let sample = SharedTaskSample::default();
                let mut controller =
                    TaskSpaceController::new(law.clone(), task, nominal, Rc::clone(&sample));
                if let Some(h0) = scenario.drift() {
                    controller.set_drift(Vec3::from(h0));
                }
                Some((controller, sample))
            });
            match task_space {
                Some((mut controller, sample)) => run_observed(
                    scenario,
                    built,
                    identity,
                    &mut controller,
                    prepared.initial,
                    Some(sample),
                ),
                None => {
                    let mut controller = prepared.controller.clone();
                    run_with(scenario, built, identity, &mut controller, prepared.initial)
                }
            }
        }
    }
    let start = Instant::now();
    let mut outcome = scenario.visit(RunEntry(index));
    outcome.wall_time = start.elapsed();
    outcome
}

/// How a run is named in its outcome and result files.
#[derive(Clone, Copy, Debug)]
pub struct RunIdentity<'a> {
    /// The label (unique within the scenario).
    pub label: &'a str,
    /// The result folder's name ([`crate::output::folder_name`] of the label).
    pub folder: &'a str,
    /// The controller's kind, e.g. `nftsmc_wnn` (or `python` for a Python controller).
    pub kind: &'a str,
}

/// Runs `controller` from `initial` on the scenario's built plant, nominal model and settings,
/// with its reference, metrics and recording: exactly what a scenario's own entry gets. The
/// caller may pass any [`Controller`] of the scenario's size (inside a [`SizeVisitor`]).
pub fn run_with<const N: usize, M: Dynamics<N> + Clone, C: Controller<N>>(
    scenario: &CheckedScenario, built: &Built<N, M>, identity: RunIdentity<'_>, controller: &mut C,
    initial: State<N>,
) -> RunOutcome {
    run_observed(scenario, built, identity, controller, initial, None)
}

/// [`run_with`], the task's layer publishing each sample's pose and reference to `sample` (for a
/// controller that follows the task in task space).
fn run_observed<const N: usize, M: Dynamics<N> + Clone, C: Controller<N>>(
    scenario: &CheckedScenario, built: &Built<N, M>, identity: RunIdentity<'_>, controller: &mut C,
    initial: State<N>, sample: Option<SharedTaskSample>,
) -> RunOutcome {
    let settings = built.settings.clone();
    let mut recorder = Recorder::new(scenario.record_every(), settings.periods());
    let mut metrics = MetricsMonitor::<N>::new(*scenario.metrics());
    // A drifting base (`[initial] h0`, docs/SPEC.md §7.7): the plant integrates its attitude with
    // the joints, the recorder reads it, the task layer uses the drift term.
    let drift = scenario
        .drift()
        .zip(scenario.robot().spatial())
        .map(|(h0, robot)| (Vec3::from(h0), robot));
    let mut base_motion = scenario.robot().spatial().map(|robot| {
        let base = BaseMotion::<N>::new(robot, scenario.record_every(), settings.periods());
        match drift {
            Some((h0, _)) => base.drifting(h0),
            None => base,
        }
    });
    // A task: its layer on the nominal robot, its monitor on the plant's; one path for both,
    // from the frame's pose at the run's initial joints.
    let (mut layer, mut watch) = match scenario.task().and_then(|task| {
        let plant = scenario.robot().spatial()?;
        let nominal = scenario.nominal().robot.spatial()?;
        Some((task, plant, nominal))
    }) {
        Some((task, plant, nominal)) => {
            let path = task.path(plant.model(), initial.q.as_slice());
            let rates: Option<Vec<Option<f64>>> =
                controlled_limits(plant).map(|limits| limits.iter().map(|l| l.velocity).collect());
            let mut layer = TaskLayer::<N>::new(
                task,
                path.clone(),
                nominal,
                plant,
                initial.q,
                rates.as_deref(),
                scenario
                    .hardware()
                    .sensor
                    .as_ref()
                    .and_then(|s| s.base_attitude()),
            );
            let mut watch = TaskMonitor::<N>::new(
                task,
                path,
                plant,
                scenario.record_every(),
                settings.duration(),
                layer.clock(),
            );
            if let Some(sample) = sample {
                layer.publish_to(sample);
            }
            // The plant's base attitude is integrated once, by the base-motion recorder.
            if let Some(base) = &base_motion {
                let attitude = base.attitude();
                layer.share_plant_attitude(&attitude);
                watch.share_plant_attitude(&attitude);
            }
            if let Some((h0, _)) = drift {
                layer.set_drift(h0);
                watch.set_drift(h0);
            }
            (Some(layer), Some(watch))
        }
        None => (None, None),
    };
    // The run's own plant and nominal model: each carries the workspace it evaluates on, reused
    // over the whole run (the scenario's are shared by runs on other threads).
    let plant = DriftingPlant {
        plant: built.plant.clone(),
        drift: drift.map(|(h0, robot)| Drift::new(robot.model(), h0)),
    };
    let simulation = Simulation::new(
        plant,
        built.nominal.clone(),
        controller,
        scenario.reference(),
        initial,
        settings,
    )
    .with_hardware(scenario.hardware());
    let mut simulation = match &mut layer {
        Some(layer) => simulation.with_layer(layer),
        None => simulation,
    };
    let mut limits = scenario
        .robot()
        .spatial()
        .and_then(controlled_limits)
        .map(LimitMonitor::new);
    let mut monitors: Vec<&mut dyn Monitor<N>> = vec![&mut recorder, &mut metrics];
    if let Some(base) = &mut base_motion {
        monitors.push(base);
    }
    if let Some(watch) = &mut watch {
        monitors.push(watch);
    }
    if let Some(limits) = &mut limits {
        monitors.push(limits);
    }
    let result = simulation.run(&mut monitors);
    let stats = simulation.run_stats();
    let signals = controller.signals();
    let mut series = recorder.into_series();
    if let Some(base) = base_motion {
        series.columns.extend(base.into_columns());
    }
    let task = watch.and_then(|watch| {
        let metrics = watch.metrics();
        series.columns.extend(watch.into_columns());
        metrics
    });
    RunOutcome {
        label: identity.label.to_string(),
        folder: identity.folder.to_string(),
        kind: identity.kind.to_string(),
        series,
        metrics: metrics.metrics(),
        stop: result.err(),
        task,
        limits: limits.map(|l| l.metrics()),
        counters: RunCounters {
            stats,
            singular_guard_hits: signals.singular_guard_hits,
            controller_torque_clips: signals.torque_clips,
        },
        wall_time: Duration::ZERO,
    }
}
