//! The open-loop "controller": no feedback, `tau_i(t) = offset_i + sum_k (a_k sin + b_k cos)`.

use crate::trajectory::SinusoidSum;
use crate::values::InvalidValue;
use serde::{Deserialize, Serialize};
use spacearm_control::{ControlError, ControlInput, Controller, Dynamics, Signals, Vector};

/// Settings of an open-loop entry (`kind = "open_loop"`): one torque sum per coordinate (N·m).
///
/// ```toml
/// [[controllers]]
/// label = "open loop"
/// kind = "open_loop"
/// torque = [
///     { terms = [{ omega = 1.3, sin = 3.0 }] },
///     { terms = [{ omega = 0.7, cos = 2.0 }] },
///     { offset = 0.5, terms = [{ omega = 2.1, sin = -1.5 }] },
/// ]
/// ```
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpenLoopConfig {
    /// One torque sum per coordinate, base first (N·m).
    #[serde(default)]
    pub torque: Vec<SinusoidSum>,
}

impl OpenLoopConfig {
    /// Checks the entry for a robot with `n` coordinates; paths are relative to the entry.
    pub fn validate(&self, n: usize) -> Result<(), InvalidValue> {
        if self.torque.len() != n {
            return Err(InvalidValue::new(
                "torque",
                format!("{} entries", self.torque.len()),
                format!("{n} entries (one torque sum per coordinate, base first)"),
            ));
        }
        for (i, sum) in self.torque.iter().enumerate() {
            sum.validate(&format!("torque[{i}]"))?;
        }
        Ok(())
    }
}

/// Open-loop torque source implementing [`Controller`]; it ignores the state.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoop<const N: usize> {
    torque: Vec<SinusoidSum>,
}

impl<const N: usize> OpenLoop<N> {
    /// Builds it from a validated config (missing coordinates give zero torque).
    pub fn new(config: &OpenLoopConfig) -> Self {
        Self {
            torque: config.torque.clone(),
        }
    }
}

impl<const N: usize> Controller<N> for OpenLoop<N> {
    fn update(
        &mut self,
        input: &ControlInput<N>,
        _nominal: &dyn Dynamics<N>,
        _period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        if !input.t.is_finite() {
            return Err(ControlError::NonFiniteInput {
                field: "t",
                index: 0,
                value: input.t,
            });
        }
        tau.fill(0.0);
        for (slot, sum) in tau.iter_mut().zip(&self.torque) {
            *slot = sum.value(input.t);
        }
        Ok(())
    }

    fn signals(&self) -> Signals<N> {
        Signals::default()
    }

    fn reset(&mut self) {}
}
