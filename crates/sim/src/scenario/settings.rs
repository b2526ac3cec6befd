//! The `sim`, `metrics` and `record` tables: timing, integrator, bounds, metric window and
//! recording interval.

use crate::integrator::Integrator;
use crate::values::NumberOrList;
use serde::{Deserialize, Serialize};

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
