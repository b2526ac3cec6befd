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
    #[serde(default, with = "crate::values::kind_or_table")]
    pub integrator: Integrator,
    /// State bounds (none by default; non-finite states always stop a run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<BoundsSpec>,
    /// Actuator limits `|tau_i| <= torque_limit_i` (N·m) on every controller's output.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<NumberOrList>,
    /// Size limits checked with the scenario (`[sim.limits]`); raise them to run bigger.
    #[serde(default, skip_serializing_if = "LimitsSpec::is_default")]
    pub limits: LimitsSpec,
}

/// The `[sim.limits]` table: what a scenario may ask for before it is refused at check time
/// (by `spacearm check` as by `run`), so that a typo such as `sim.duration = 1e9` fails in a
/// second with a message naming the key, the size and the limit instead of exhausting memory.
/// Raise a limit explicitly to run bigger:
///
/// ```toml
/// [sim.limits]
/// samples = 1_000_000_000       # most integration steps, sim.duration / sim.dt (default 1e9)
/// record_bytes = 2_147_483_648  # most memory for the recorded time series (default 2 GiB)
/// ```
///
/// or on the command line `--set sim.limits.samples=5e9` (a whole number). `record_bytes` bounds
/// (controllers × recorded rows × columns × 8 bytes), with rows = sim.duration /
/// sim.control_period / record.every + 2 and the most columns a controller can record; a larger
/// `record.every` records less. The number of runs of a sweep has its own limit: `spacearm sweep
/// --max-runs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Most integration steps (`sim.duration / sim.dt`) of a run; default [`Self::SAMPLES`].
    #[serde(default = "default_samples", deserialize_with = "whole_number")]
    pub samples: u64,
    /// Most bytes the recorded time series of all controllers may take; default
    /// [`Self::RECORD_BYTES`].
    #[serde(default = "default_record_bytes", deserialize_with = "whole_number")]
    pub record_bytes: u64,
}

impl LimitsSpec {
    /// Default for `samples`: 10^9 integration steps (about an hour of computing for a 3-body
    /// robot).
    pub const SAMPLES: u64 = 1_000_000_000;
    /// Default for `record_bytes`: 2 GiB.
    pub const RECORD_BYTES: u64 = 2 << 30;

    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

impl Default for LimitsSpec {
    fn default() -> Self {
        Self {
            samples: Self::SAMPLES,
            record_bytes: Self::RECORD_BYTES,
        }
    }
}

/// A whole number >= 1, written as an integer or as a whole float (`5e9`).
fn whole_number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    struct V;
    impl serde::de::Visitor<'_> for V {
        type Value = u64;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a whole number >= 1 (e.g. 5000000000 or 5e9)")
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<u64, E> {
            if v >= 1 {
                Ok(v)
            } else {
                Err(E::invalid_value(serde::de::Unexpected::Unsigned(v), &self))
            }
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<u64, E> {
            u64::try_from(v)
                .map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
                .and_then(|v| self.visit_u64(v))
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<u64, E> {
            if v.fract() == 0.0 && (1.0..1.8e19).contains(&v) {
                Ok(v as u64)
            } else {
                Err(E::invalid_value(serde::de::Unexpected::Float(v), &self))
            }
        }
    }
    d.deserialize_any(V)
}

fn default_samples() -> u64 {
    LimitsSpec::SAMPLES
}

fn default_record_bytes() -> u64 {
    LimitsSpec::RECORD_BYTES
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
            limits: LimitsSpec::default(),
        }
    }
}

/// The `metrics` table (docs/SPEC.md §5).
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
