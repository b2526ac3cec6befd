//! # spacearm-sim
//!
//! Sampled-data simulation of free-floating space manipulators (docs/SPEC.md §4), the paper's scenarios
//! (docs/SPEC.md §6), performance metrics (docs/SPEC.md §5) and result files.
//!
//! ## From a scenario to files
//!
//! ```
//! use spacearm_sim::{presets, run_scenario, write_results};
//!
//! let mut scenario = presets::case3();        // or Scenario::from_toml_str(..) / Scenario::load(..)
//! scenario.sim.duration = 0.5;                // any field can be changed in Rust
//! scenario.metrics.window = Some([0.0, 0.5]);
//! let checked = scenario.validate()?;         // the one place rules are checked
//! let outcome = run_scenario(&checked);       // one run per controller, in parallel
//! let wnn = outcome.run("NFTSMC-WNN").unwrap();
//! assert!(wnn.stop.is_none());
//! let q0 = wnn.series.column("q0").unwrap();  // plain column vectors
//! assert_eq!(q0.len(), 5000 / 10 + 1);
//! println!("{:?}", wnn.metrics.coordinates[0].rmse);
//! let dir = tempfile::tempdir()?;
//! write_results(&outcome, dir.path().join("case3"))?; // CSV, Parquet, JSON, atomically
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## The pieces, in the order data flows
//!
//! - [`source`] and [`overrides`]: a preset name or a TOML file as a tree, and `--set` key
//!   paths applied to it (the CLI and the Python package share both);
//! - [`scenario`]: the [`Scenario`] file format, checked by being built into a
//!   [`CheckedScenario`] that holds the plant, nominal model, settings and controllers already
//!   built for the robot's size; [`scenario::sized`] is the one place that size is dispatched
//!   ([`SizeVisitor`]); [`presets`] holds every case of the paper;
//! - [`trajectory`]: reference trajectories with analytic derivatives ([`Reference::paper`]);
//! - [`disturbance`]: `tau_d(t)`: the paper's, sinusoids, steps, seeded band-limited noise;
//! - [`plant`]: the plant the integrators see (exact model plus disturbance);
//! - [`integrator`]: fixed-step RK4 and adaptive Dormand–Prince 5(4) on one hold interval;
//! - [`simulation`]: the sampled-data loop, stepping one control sample at a time while
//!   [`Monitor`]s watch (argmin's solver/observer split); stops are data ([`StopError`]);
//! - [`record`] and [`metrics`]: monitors that record the columns of [`Signal`] and compute the
//!   docs/SPEC.md §5 metrics of [`Metric`] (the one list every table reads);
//! - [`run`]: [`run_scenario`] runs the controllers in parallel, deterministically;
//!   [`run_with`] runs any controller on a scenario's plant;
//! - [`output`]: [`write_results`] (CSV, Parquet, JSON; atomic) and result folder names;
//! - [`sweep`]: grid and seeded Monte Carlo sweeps over key paths, and their tables;
//! - [`error`]: [`InputError`], bad input as one type.
//!
//! The step loop allocates nothing and calls the plant, the integrator and the controller
//! without dynamic dispatch (the controller sees its nominal model as `&mut dyn Dynamics`).
pub mod disturbance;
pub mod drift;
pub mod error;
mod floating_attitude;
pub mod hardware;
pub mod integrator;
pub mod limits;
pub mod metrics;
pub mod numbers;
pub mod output;
pub mod overrides;
pub mod pinned;
pub mod plant;
pub mod presets;
pub mod record;
pub mod run;
pub mod scenario;
pub mod simulation;
pub mod source;
pub mod spatial;
pub mod sweep;
pub mod task;
pub mod task_layer;
pub mod task_space;
pub mod trajectory;
pub mod tune;
pub mod values;

pub use disturbance::{Disturbance, DisturbanceModel, DisturbanceTerm, NoDisturbance};
pub use drift::{Drift, DriftingPlant};
pub use error::{InputError, Problem};
pub use integrator::{
    AttitudeState, DopriSettings, Integrator, IntegratorStats, PlantState, State,
};
pub use metrics::{
    Convention, CoordinateMetrics, Improvement, Metric, MetricImprovements, MetricSettings,
    Metrics, MetricsMonitor, improvement,
};
pub use output::{OutputError, write_results};
pub use plant::{DisturbedPlant, ModelFromParams, Plant};
pub use record::{Column, CsvStream, Recorder, Signal, TIME_COLUMN, TimeSeries};
pub use run::{RunIdentity, RunOutcome, ScenarioOutcome, run_controller, run_scenario, run_with};
pub use scenario::{
    Built, CheckedScenario, ControllerEntry, InitialState, NominalSpec, ReferenceSpec, RobotSpec,
    Scenario, SizeVisitor,
};
pub use simulation::{Monitor, RunStats, Sample, SimSettings, Simulation, StopError};
pub use trajectory::{PaperReading, Reference, ReferenceSignal, Sinusoid, SinusoidSum, Trajectory};
pub use values::NumberOrList;
