//! Actuators between the controller and the plant: a rate limit, a first-order lag, output
//! quantization and faults from a time on, applied in that order to the torque the controller
//! commands (after `sim.torque_limit`), once per control period. The result is held over the
//! period like any torque (docs/SPEC.md §4's zero-order hold).
//!
//! Per coordinate `i` and control sample `k` (period `Tc`), with `u` the commanded torque:
//!
//! ```text
//! rate limit  r_k = r_(k-1) + clamp(u_k - r_(k-1), -R Tc, R Tc)      (r_(-1) = 0)
//! lag         l_k = l_(k-1) + (1 - exp(-Tc / T)) (r_k - l_(k-1))      (l_(-1) = 0)
//! quantize    q_k = Q round(l_k / Q)
//! faults      loss: f q_k;  bias: q_k + b;  stuck: the value held at the fault time
//! ```
//!
//! The lag is the exact discretisation of `T ydot = u - y` sampled at the control rate: its
//! step response is `1 - exp(-(k + 1) Tc / T)` at sample `k`.

use serde::{Deserialize, Serialize};
use spacearm_model::Vector;

use crate::error::InputError;
use crate::numbers::echo_number;
use crate::values::NumberOrList;

/// The `[actuator]` table; every element is off unless given.
///
/// ```toml
/// [actuator]
/// rate_limit = 2000.0     # N·m/s, one value or one per coordinate
/// lag = 0.005             # s, first-order time constant
/// quantum = 0.01          # N·m, output resolution
/// [[actuator.faults]]
/// coordinate = 1
/// time = 5.0              # s, from then on
/// kind = "loss"           # loss (factor), bias (value, N·m) or stuck
/// factor = 0.5
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Largest change of torque per second (N·m/s), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_limit: Option<NumberOrList>,
    /// First-order lag time constant (s), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lag: Option<NumberOrList>,
    /// Output resolution (N·m), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantum: Option<NumberOrList>,
    /// Faults, each on one coordinate from a time on.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<ActuatorFault>,
}

/// One actuator fault: what fails, on which coordinate, from when.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "actuator fault",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum ActuatorFault {
    /// Loss of effectiveness: the output is multiplied by `factor` (0 to 1; 0 is a dead motor).
    Loss {
        /// The coordinate (0 is the base).
        coordinate: usize,
        /// When it starts (s), non-negative.
        time: f64,
        /// Remaining effectiveness.
        factor: f64,
    },
    /// A constant torque `value` (N·m) added to the output.
    Bias {
        /// The coordinate (0 is the base).
        coordinate: usize,
        /// When it starts (s), non-negative.
        time: f64,
        /// The bias (N·m).
        value: f64,
    },
    /// The output stays at the torque it held when the fault began.
    Stuck {
        /// The coordinate (0 is the base).
        coordinate: usize,
        /// When it starts (s), non-negative.
        time: f64,
    },
}

impl ActuatorFault {
    /// The coordinate whose actuator fails (0 is the base).
    pub fn coordinate(&self) -> usize {
        match *self {
            ActuatorFault::Loss { coordinate, .. }
            | ActuatorFault::Bias { coordinate, .. }
            | ActuatorFault::Stuck { coordinate, .. } => coordinate,
        }
    }

    /// When the fault starts (s).
    pub fn time(&self) -> f64 {
        match *self {
            ActuatorFault::Loss { time, .. }
            | ActuatorFault::Bias { time, .. }
            | ActuatorFault::Stuck { time, .. } => time,
        }
    }
}

/// Resolves an optional per-coordinate positive value; `None` stays off.
fn positive(
    v: &Option<NumberOrList>, n: usize, path: &str, unit: &str,
) -> Result<Option<Vec<f64>>, InputError> {
    v.as_ref()
        .map(|v| {
            v.resolve(n, path, &format!("a positive number ({unit})"), |x| {
                x.is_finite() && x > 0.0
            })
        })
        .transpose()
}

impl ActuatorSpec {
    /// True when every element is off.
    pub fn is_off(&self) -> bool {
        self.rate_limit.is_none()
            && self.lag.is_none()
            && self.quantum.is_none()
            && self.faults.is_empty()
    }

    /// Checks the table for a robot with `n` coordinates; `path` is the table's key (`actuator`).
    pub fn check(&self, n: usize, path: &str) -> Result<ActuatorParams, InputError> {
        let rate_limit = positive(&self.rate_limit, n, &format!("{path}.rate_limit"), "N·m/s")?;
        let lag = positive(&self.lag, n, &format!("{path}.lag"), "s")?;
        let quantum = positive(&self.quantum, n, &format!("{path}.quantum"), "N·m")?;
        for (j, f) in self.faults.iter().enumerate() {
            let at = |key: &str| format!("{path}.faults[{j}].{key}");
            if f.coordinate() >= n {
                return Err(InputError::invalid(
                    at("coordinate"),
                    f.coordinate().to_string(),
                    format!("a coordinate index below {n} (0 is the base)"),
                ));
            }
            if !(f.time().is_finite() && f.time() >= 0.0) {
                return Err(InputError::invalid(
                    at("time"),
                    echo_number(f.time()),
                    "a non-negative time (s)",
                ));
            }
            match *f {
                ActuatorFault::Loss { factor, .. } if !(0.0..=1.0).contains(&factor) => {
                    return Err(InputError::invalid(
                        at("factor"),
                        echo_number(factor),
                        "a remaining effectiveness from 0 to 1",
                    ));
                }
                ActuatorFault::Bias { value, .. } if !value.is_finite() => {
                    return Err(InputError::invalid(
                        at("value"),
                        echo_number(value),
                        "a finite torque (N·m)",
                    ));
                }
                _ => {}
            }
        }
        Ok(ActuatorParams {
            rate_limit,
            lag,
            quantum,
            faults: self.faults.clone(),
        })
    }
}

/// Checked actuator settings for a robot whose size is known at run time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ActuatorParams {
    rate_limit: Option<Vec<f64>>,
    lag: Option<Vec<f64>>,
    quantum: Option<Vec<f64>>,
    faults: Vec<ActuatorFault>,
}

fn vector<const N: usize>(v: &Option<Vec<f64>>) -> Option<Vector<N>> {
    v.as_ref()
        .map(|v| Vector::<N>::from_fn(|i, _| v.get(i).copied().unwrap_or(f64::NAN)))
}

/// The actuators of one run: settings and state (allocation-free after construction).
#[derive(Clone, Debug)]
pub struct Actuators<const N: usize> {
    rate_limit: Option<Vector<N>>,
    /// `1 - exp(-Tc / T)` per coordinate.
    lag_gain: Option<Vector<N>>,
    quantum: Option<Vector<N>>,
    faults: Vec<ActuatorFault>,
    /// The rate limiter's output of the previous period.
    limited: Vector<N>,
    /// The torque held over the previous period.
    held: Vector<N>,
    /// The lag's state.
    lagged: Vector<N>,
    /// Per coordinate, the torque a stuck actuator keeps (once stuck).
    stuck: [Option<f64>; N],
}

impl<const N: usize> Actuators<N> {
    /// The actuators for control period `period` (s).
    pub fn new(params: &ActuatorParams, period: f64) -> Self {
        Self {
            rate_limit: vector(&params.rate_limit),
            lag_gain: vector::<N>(&params.lag).map(|t| t.map(|t| 1.0 - (-period / t).exp())),
            quantum: vector(&params.quantum),
            faults: params.faults.clone(),
            limited: Vector::zeros(),
            held: Vector::zeros(),
            lagged: Vector::zeros(),
            stuck: [None; N],
        }
    }

    /// Back to the state before the first sample.
    pub fn reset(&mut self) {
        self.limited = Vector::zeros();
        self.held = Vector::zeros();
        self.lagged = Vector::zeros();
        self.stuck = [None; N];
    }

    /// The torque the actuators deliver over the period starting at `t` (s), for the command
    /// `command` (N·m), period `period` (s).
    pub fn apply(&mut self, t: f64, period: f64, command: &Vector<N>) -> Vector<N> {
        let mut y = *command;
        if let Some(r) = &self.rate_limit {
            for i in 0..N {
                let step = r[i] * period;
                y[i] = self.limited[i] + (y[i] - self.limited[i]).clamp(-step, step);
            }
            self.limited = y;
        }
        if let Some(g) = &self.lag_gain {
            for i in 0..N {
                self.lagged[i] += g[i] * (y[i] - self.lagged[i]);
            }
            y = self.lagged;
        }
        if let Some(q) = &self.quantum {
            for i in 0..N {
                y[i] = q[i] * (y[i] / q[i]).round();
            }
        }
        for f in &self.faults {
            if t < f.time() {
                continue;
            }
            let i = f.coordinate();
            match *f {
                ActuatorFault::Loss { factor, .. } => y[i] *= factor,
                ActuatorFault::Bias { value, .. } => y[i] += value,
                ActuatorFault::Stuck { .. } => y[i] = *self.stuck[i].get_or_insert(self.held[i]),
            }
        }
        self.held = y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(toml_text: &str, n: usize) -> ActuatorParams {
        let spec: ActuatorSpec = toml::from_str(toml_text).unwrap();
        spec.check(n, "actuator").unwrap()
    }

    fn run(a: &mut Actuators<1>, commands: &[f64], period: f64) -> Vec<f64> {
        commands
            .iter()
            .enumerate()
            .map(|(k, &u)| a.apply(k as f64 * period, period, &Vector::<1>::new(u))[0])
            .collect()
    }

    #[test]
    fn a_lag_has_the_exponential_step_response() {
        let tc = 1e-3;
        let mut a = Actuators::<1>::new(&params("lag = 0.02", 1), tc);
        let y = run(&mut a, &[1.0; 100], tc);
        for (k, y) in y.iter().enumerate() {
            let exact = 1.0 - (-((k + 1) as f64) * tc / 0.02).exp();
            assert!((y - exact).abs() < 1e-14, "k = {k}: {y} vs {exact}");
        }
    }

    #[test]
    fn a_rate_limit_ramps_at_its_rate() {
        let tc = 1e-3;
        let mut a = Actuators::<1>::new(&params("rate_limit = 100.0", 1), tc);
        // 0.1 N·m per period: a step to 1 takes 10 periods, a step back down as many.
        let y = run(&mut a, &[1.0; 12], tc);
        for (k, y) in y.iter().enumerate() {
            let exact = (0.1 * (k + 1) as f64).min(1.0);
            assert!((y - exact).abs() < 1e-12, "k = {k}: {y}");
        }
        let down = run(&mut a, &[-1.0], tc);
        assert!((down[0] - 0.9).abs() < 1e-12);
    }

    #[test]
    fn the_rate_limit_ramps_on_its_own_output_not_the_faulted_torque() {
        let tc = 1e-3;
        let text = "rate_limit = 100.0\n[[faults]]\ncoordinate = 0\ntime = 0.0\nkind = \"loss\"\nfactor = 0.5";
        let mut a = Actuators::<1>::new(&params(text, 1), tc);
        let y = run(&mut a, &[1.0; 4], tc);
        for (k, y) in y.iter().enumerate() {
            assert!((y - 0.05 * (k + 1) as f64).abs() < 1e-12, "k = {k}: {y}");
        }
    }

    #[test]
    fn quantization_rounds_to_the_nearest_step() {
        let mut a = Actuators::<1>::new(&params("quantum = 0.25", 1), 1e-3);
        let y = run(&mut a, &[0.1, 0.13, -0.38, 1.0, 0.374], 1e-3);
        assert_eq!(y, [0.0, 0.25, -0.5, 1.0, 0.25]);
    }

    #[test]
    fn faults_act_from_their_time_on() {
        let tc = 0.5;
        let loss = "[[faults]]\ncoordinate = 0\ntime = 1.0\nkind = \"loss\"\nfactor = 0.25";
        let mut a = Actuators::<1>::new(&params(loss, 1), tc);
        assert_eq!(run(&mut a, &[2.0, 2.0, 2.0, 2.0], tc), [2.0, 2.0, 0.5, 0.5]);

        let bias = "[[faults]]\ncoordinate = 0\ntime = 0.5\nkind = \"bias\"\nvalue = -1.0";
        let mut a = Actuators::<1>::new(&params(bias, 1), tc);
        assert_eq!(run(&mut a, &[2.0, 2.0, 3.0], tc), [2.0, 1.0, 2.0]);

        let stuck = "[[faults]]\ncoordinate = 0\ntime = 1.0\nkind = \"stuck\"";
        let mut a = Actuators::<1>::new(&params(stuck, 1), tc);
        assert_eq!(
            run(&mut a, &[1.0, 3.0, 5.0, -7.0], tc),
            [1.0, 3.0, 3.0, 3.0]
        );
        a.reset();
        assert_eq!(run(&mut a, &[4.0, 6.0, 8.0], tc), [4.0, 6.0, 6.0]);
    }

    #[test]
    fn off_passes_the_command_through_bit_for_bit() {
        let mut a = Actuators::<1>::new(&params("", 1), 1e-3);
        let u = [0.1 + 0.2, -1e-300, 12345.678901234567];
        assert_eq!(run(&mut a, &u, 1e-3), u);
        assert!(ActuatorSpec::default().is_off());
    }

    #[test]
    fn bad_settings_name_their_key() {
        let bad = |text: &str| {
            let spec: ActuatorSpec = toml::from_str(text).unwrap();
            spec.check(3, "actuator").unwrap_err().path
        };
        assert_eq!(bad("lag = -1.0"), "actuator.lag");
        assert_eq!(bad("rate_limit = [1.0, 2.0]"), "actuator.rate_limit");
        assert_eq!(bad("quantum = [1.0, 0.0, 1.0]"), "actuator.quantum[1]");
        let fault = |body: &str| bad(&format!("[[faults]]\n{body}"));
        assert_eq!(
            fault("coordinate = 3\ntime = 0.0\nkind = \"stuck\""),
            "actuator.faults[0].coordinate"
        );
        assert_eq!(
            fault("coordinate = 0\ntime = -1.0\nkind = \"stuck\""),
            "actuator.faults[0].time"
        );
        assert_eq!(
            fault("coordinate = 0\ntime = 1.0\nkind = \"loss\"\nfactor = 1.5"),
            "actuator.faults[0].factor"
        );
        assert!(
            toml::from_str::<ActuatorSpec>(
                "[[faults]]\ncoordinate = 0\ntime = 1.0\nkind = \"stuck\"\nfactor = 0.5"
            )
            .is_err(),
            "an unknown key beside a unit kind is rejected"
        );
    }
}
