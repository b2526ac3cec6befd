//! Running a checked scenario: one run per controller, in parallel, deterministic.
//!
//! The robot size is known only at run time; [`run_scenario`] dispatches once to a runner
//! generic over `N` (2 to 8) and the model type (the closed form for `N = 3`, the general chain
//! otherwise), so the step loop itself is fully monomorphised.

use crate::integrator::State;
use crate::metrics::{Metrics, MetricsObserver};
use crate::plant::{DisturbedPlant, ModelFromParams};
use crate::record::{Recorder, TimeSeries};
use crate::runner::{RunStats, SimSettings, Simulation, StopError};
use crate::scenario::{CheckedController, CheckedScenario};
use crate::values::to_vector;
use rayon::prelude::*;
use serde::Serialize;
use spacearm_control::{AnyController, Controller};
use spacearm_model::{PlanarChain, ScaledModel, TwoLinkClosedForm};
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
    /// Folder name for result files (see [`crate::scenario::folder_name`]).
    pub folder: String,
    /// The controller's kind (`nftsmc_wnn`, `open_loop`, …).
    pub kind: String,
    /// The recorded time series (up to the stop, if it stopped).
    pub series: TimeSeries,
    /// SPEC §5 metrics over what was simulated.
    pub metrics: Metrics,
    /// Why the run stopped early, if it did.
    pub stop: Option<StopError>,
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
    /// The runs.
    pub runs: Vec<RunOutcome>,
}

impl ScenarioOutcome {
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
    ScenarioOutcome {
        name: scenario.name().to_string(),
        description: scenario.source().description.clone(),
        n: scenario.n(),
        scenario_toml: scenario.source().to_toml_string().unwrap_or_default(),
        runs,
    }
}

/// Runs controller `index` of the scenario alone (on the calling thread).
///
/// # Panics
/// If `index` is out of range.
pub fn run_controller(scenario: &CheckedScenario, index: usize) -> RunOutcome {
    let entry = &scenario.controllers()[index];
    let start = Instant::now();
    let mut outcome = match scenario.n() {
        2 => run_sized::<2, PlanarChain<2>>(scenario, entry),
        3 => run_sized::<3, TwoLinkClosedForm>(scenario, entry),
        4 => run_sized::<4, PlanarChain<4>>(scenario, entry),
        5 => run_sized::<5, PlanarChain<5>>(scenario, entry),
        6 => run_sized::<6, PlanarChain<6>>(scenario, entry),
        7 => run_sized::<7, PlanarChain<7>>(scenario, entry),
        8 => run_sized::<8, PlanarChain<8>>(scenario, entry),
        n => failed(
            scenario,
            entry,
            StopError::Setup {
                message: format!("unsupported robot size {n}"),
            },
        ),
    };
    outcome.wall_time = start.elapsed();
    outcome
}

fn failed(scenario: &CheckedScenario, entry: &CheckedController, stop: StopError) -> RunOutcome {
    RunOutcome {
        label: entry.label.clone(),
        folder: entry.folder.clone(),
        kind: entry.controller.kind().to_string(),
        series: TimeSeries::default(),
        metrics: Metrics {
            settings: *scenario.metrics(),
            end_time: 0.0,
            coordinates: Vec::new(),
        },
        stop: Some(stop),
        counters: RunCounters::default(),
        wall_time: Duration::ZERO,
    }
}

/// Builds the sized plant, nominal model, controller and settings and runs them.
fn run_sized<const N: usize, M: ModelFromParams<N>>(
    scenario: &CheckedScenario,
    entry: &CheckedController,
) -> RunOutcome {
    match prepare_and_run::<N, M>(scenario, entry) {
        Ok(outcome) => outcome,
        Err(stop) => failed(scenario, entry, stop),
    }
}

fn prepare_and_run<const N: usize, M: ModelFromParams<N>>(
    scenario: &CheckedScenario,
    entry: &CheckedController,
) -> Result<RunOutcome, StopError> {
    let setup = |e: &dyn std::fmt::Display| StopError::Setup {
        message: e.to_string(),
    };
    let params = scenario.robot().chain::<N>().map_err(|e| setup(&e))?;
    let nominal_params = scenario
        .nominal()
        .params
        .chain::<N>()
        .map_err(|e| setup(&e))?;
    let plant = DisturbedPlant {
        model: M::from_params(params),
        disturbance: scenario.disturbance().clone(),
    };
    let nominal = ScaledModel {
        model: M::from_params(nominal_params),
        kappa: scenario.nominal().kappa,
    };
    let mut controller = AnyController::<N>::new(&entry.controller).map_err(|e| setup(&e))?;
    let sim = scenario.sim();
    let mut settings =
        SimSettings::<N>::new(sim.duration, sim.dt, sim.control_period, sim.integrator)
            .map_err(|e| setup(&e))?;
    settings.q_bound = sim.q_bound.as_deref().map(to_vector::<N>);
    settings.qdot_bound = sim.qdot_bound.as_deref().map(to_vector::<N>);
    settings.torque_limit = sim.torque_limit.as_deref().map(to_vector::<N>);
    let initial = State::new(to_vector::<N>(&entry.q0), to_vector::<N>(&entry.qdot0));
    let reference = scenario.reference();

    let mut recorder = Recorder::new(scenario.record_every(), settings.periods());
    let mut metrics = MetricsObserver::<N>::new(*scenario.metrics());
    let mut simulation = Simulation::new(
        &plant,
        &nominal,
        &mut controller,
        reference,
        initial,
        settings,
    );
    let result = simulation.run(&mut [&mut recorder, &mut metrics]);
    let stats = simulation.run_stats();
    let signals = controller.signals();
    Ok(RunOutcome {
        label: entry.label.clone(),
        folder: entry.folder.clone(),
        kind: entry.controller.kind().to_string(),
        series: recorder.into_series(),
        metrics: metrics.metrics(),
        stop: result.err(),
        counters: RunCounters {
            stats,
            singular_guard_hits: signals.singular_guard_hits,
            controller_torque_clips: signals.torque_clips,
        },
        wall_time: Duration::ZERO,
    })
}
