//! # spacearm-sim
//!
//! Sampled-data simulation of free-floating space manipulators (SPEC §4), the paper's scenarios
//! (SPEC §6), performance metrics (SPEC §5) and result files.
//!
//! The pieces, in the order data flows:
//!
//! - [`trajectory`]: reference trajectories with analytic derivatives ([`Reference::paper`]);
//! - [`disturbance`]: `tau_d(t)`: the paper's, sinusoids, steps, seeded band-limited noise;
//! - [`plant`]: the plant the integrators see (exact model plus disturbance);
//! - [`integrator`]: fixed-step RK4 and adaptive Dormand–Prince 5(4) on one hold interval;
//! - [`runner`]: the sampled-data loop, stepping one control sample at a time while
//!   [`Observer`]s watch; stops are data ([`StopError`]);
//! - [`record`] and [`metrics`]: observers that record column vectors and compute SPEC §5.
pub mod disturbance;
pub mod integrator;
pub mod metrics;
pub mod open_loop;
pub mod plant;
pub mod record;
pub mod runner;
pub mod trajectory;
pub mod values;

pub use disturbance::{Disturbance, DisturbanceModel, DisturbanceTerm, NoDisturbance};
pub use integrator::{DopriSettings, Integrator, IntegratorStats, State};
pub use metrics::{CoordinateMetrics, Improvement, MetricSettings, Metrics, MetricsObserver};
pub use open_loop::{OpenLoop, OpenLoopConfig};
pub use plant::{DisturbedPlant, ModelFromParams, Plant};
pub use record::{Column, CsvStream, Recorder, TimeSeries};
pub use runner::{Observer, Sample, SimSettings, Simulation, StopError};
pub use trajectory::{Reference, ReferenceSignal, Sinusoid, SinusoidSum, Trajectory};
pub use values::{InvalidValue, NumberOrList};
pub mod output;
pub mod presets;
pub mod run;
pub mod scenario;

pub use output::{OutputError, write_results};
pub use run::{RunOutcome, ScenarioOutcome, run_controller, run_scenario};
pub use scenario::{
    CheckedScenario, ControllerEntry, ControllerSpec, InitialState, NominalSpec, ReferenceSpec,
    RobotSpec, Scenario, ScenarioError,
};
