//! The open-loop "controller": no feedback, `tau_i(t) = offset_i + sum_k (a_k sin + b_k cos)`.
//!
//! It is one more controller kind (`kind = "open_loop"`), so a simulator drives a plant with it
//! exactly as with a feedback controller. Fixed capacity: one torque signal per coordinate (at
//! most [`MAX_COORDINATES`]), each with at most [`MAX_HARMONICS`] terms.

use crate::blank::Blank;
use crate::error::{ConfigError, ConfigPath, ConfigRule, ConfigValue};
use crate::fixed_list::{BoundedList, MAX_COORDINATES};
use crate::interface::{ControlError, ControlInput, Controller, Signals};
use crate::registry::{BuildController, KindConfig};
use spacearm_model::math::sin_cos;
use spacearm_model::{Dynamics, Vector};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// The most harmonics one coordinate's open-loop torque may have.
pub const MAX_HARMONICS: usize = 8;

#[cfg(feature = "serde")]
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// One harmonic `sin * sin(omega t) + cos * cos(omega t)` of an open-loop torque (N·m).
///
/// In a scenario file: `{ omega = 1.3, sin = 3.0 }` is `3 sin(1.3 t)`; `{ omega = 0.7, cos = 2.0 }`
/// is `2 cos(0.7 t)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Harmonic {
    /// Angular frequency `omega` (rad/s).
    pub omega: f64,
    /// Coefficient of `sin(omega t)` (N·m).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    pub sin: f64,
    /// Coefficient of `cos(omega t)` (N·m).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    pub cos: f64,
}

impl Harmonic {
    /// `amplitude sin(omega t)`.
    pub const fn sin(amplitude: f64, omega: f64) -> Self {
        Self {
            omega,
            sin: amplitude,
            cos: 0.0,
        }
    }

    /// `amplitude cos(omega t)`.
    pub const fn cos(amplitude: f64, omega: f64) -> Self {
        Self {
            omega,
            sin: 0.0,
            cos: amplitude,
        }
    }
}

/// One coordinate's open-loop torque `offset + sum_k (a_k sin(w_k t) + b_k cos(w_k t))` (N·m).
///
/// In a scenario file: `{ offset = 0.5, terms = [{ omega = 2.1, sin = -1.5 }] }`; both keys are
/// optional (`{}` is no torque).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct TorqueSignal {
    /// Constant part (N·m).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    pub offset: f64,
    /// The harmonics, at most [`MAX_HARMONICS`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub terms: BoundedList<Harmonic, MAX_HARMONICS>,
}

impl TorqueSignal {
    /// A signal with the given offset and terms (more than [`MAX_HARMONICS`] fail validation).
    pub fn new(offset: f64, terms: &[Harmonic]) -> Self {
        Self {
            offset,
            terms: BoundedList::from_slice(terms),
        }
    }

    /// The torque at `t` (s).
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.offset
            + self
                .terms
                .as_slice()
                .iter()
                .map(|h| {
                    let (s, c) = sin_cos(h.omega * t);
                    h.sin * s + h.cos * c
                })
                .sum::<f64>()
    }

    /// Checks the capacity and that every number is finite; `path` is this signal's
    /// (`torque[i]`).
    fn validate(&self, path: ConfigPath) -> Result<(), ConfigError> {
        let finite = |path: ConfigPath, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ConfigError::number_at(path, v, ConfigRule::Finite))
            }
        };
        finite(path.key("offset"), self.offset)?;
        self.terms.check_capacity(path.key("terms"))?;
        for (k, h) in self.terms.as_slice().iter().enumerate() {
            let term = path.key("terms").at(k);
            finite(term.key("omega"), h.omega)?;
            finite(term.key("sin"), h.sin)?;
            finite(term.key("cos"), h.cos)?;
        }
        Ok(())
    }
}

/// `kind = "open_loop"`: one torque signal per coordinate, base first (N·m).
///
/// ```toml
/// kind = "open_loop"
/// torque = [
///     { terms = [{ omega = 1.3, sin = 3.0 }] },
///     { terms = [{ omega = 0.7, cos = 2.0 }] },
///     { offset = 0.5, terms = [{ omega = 2.1, sin = -1.5 }] },
/// ]
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct OpenLoopConfig {
    /// One torque signal per coordinate, base first; exactly as many as the robot has
    /// coordinates (checked when built).
    #[cfg_attr(feature = "serde", serde(default))]
    pub torque: BoundedList<TorqueSignal, MAX_COORDINATES>,
}

impl OpenLoopConfig {
    /// A configuration with these signals, base first.
    pub fn new(torque: &[TorqueSignal]) -> Self {
        Self {
            torque: BoundedList::from_slice(torque),
        }
    }
}

impl KindConfig for OpenLoopConfig {
    const FEEDBACK: bool = false;

    /// Checks what does not depend on the robot size: capacities and finite numbers.
    fn validate(&self) -> Result<(), ConfigError> {
        let torque = ConfigPath::new("", "torque");
        self.torque.check_capacity(torque)?;
        for (i, signal) in self.torque.as_slice().iter().enumerate() {
            signal.validate(torque.at(i))?;
        }
        Ok(())
    }
}

impl<const N: usize> BuildController<N> for OpenLoopConfig {
    type Controller = OpenLoop<N>;

    /// Checks there is one signal per coordinate.
    fn build_valid_into(&self, slot: &mut OpenLoop<N>) -> Result<(), ConfigError> {
        let given = self.torque.as_slice();
        if given.len() != N {
            return Err(ConfigError {
                path: ConfigPath::new("", "torque"),
                value: ConfigValue::Count(given.len()),
                rule: ConfigRule::OnePerCoordinate { coordinates: N },
            });
        }
        slot.torque.copy_from_slice(given);
        Ok(())
    }
}

impl<const N: usize> Blank for OpenLoop<N> {
    const BLANK: Self = {
        let silent = TorqueSignal {
            offset: 0.0,
            terms: BoundedList::empty(Harmonic {
                omega: 0.0,
                sin: 0.0,
                cos: 0.0,
            }),
        };
        Self {
            torque: [silent; N],
        }
    };
}

/// Open-loop torque source implementing [`Controller`]; it ignores the state. Never allocates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenLoop<const N: usize> {
    torque: [TorqueSignal; N],
}

impl<const N: usize> OpenLoop<N> {
    /// Builds it from `config` ([`BuildController::build`]: validated, one signal per
    /// coordinate).
    pub fn new(config: &OpenLoopConfig) -> Result<Self, ConfigError> {
        config.build()
    }
}

impl<const N: usize> Controller<N> for OpenLoop<N> {
    fn update(
        &mut self, input: &ControlInput<N>, _nominal: &mut dyn Dynamics<N>, _period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        if !input.t.is_finite() {
            return Err(ControlError::NonFiniteInput {
                field: "t",
                index: 0,
                value: input.t,
            });
        }
        for (slot, signal) in tau.iter_mut().zip(&self.torque) {
            *slot = signal.value(input.t);
        }
        Ok(())
    }

    fn signals(&self) -> Signals<N> {
        Signals::default()
    }

    fn reset(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_by_hand_and_size_checked() {
        // 0.5 + 2 sin(0) + 3 cos(0) = 3.5
        let signal = TorqueSignal::new(0.5, &[Harmonic::sin(2.0, 1.0), Harmonic::cos(3.0, 4.0)]);
        assert_eq!(signal.value(0.0), 3.5);
        let config = OpenLoopConfig::new(&[signal, TorqueSignal::default()]);
        assert!(OpenLoop::<2>::new(&config).is_ok());
        assert_eq!(
            OpenLoop::<3>::new(&config).unwrap_err().to_string(),
            "`torque` = 2 values: expected 3 values (one per coordinate, base first)"
        );
    }

    #[test]
    fn torque_by_hand_away_from_t_zero() {
        // At t = 0.5: 0.5 + 2 sin(0.5) + 3 cos(2) = 0.5 + 0.958851077208406 - 1.2484405096414273.
        let signal = TorqueSignal::new(0.5, &[Harmonic::sin(2.0, 1.0), Harmonic::cos(3.0, 4.0)]);
        let expected = 0.5 + 2.0 * 0.479425538604203 + 3.0 * -0.4161468365471424;
        assert!(
            (signal.value(0.5) - expected).abs() < 1e-15,
            "{}",
            signal.value(0.5)
        );
    }

    #[cfg(feature = "serde")]
    #[test]
    fn zero_amplitudes_and_offsets_are_left_out_when_written() {
        let signal = TorqueSignal::new(0.0, &[Harmonic::sin(2.0, 1.5)]);
        let json = serde_json::to_string(&signal).unwrap();
        assert_eq!(json, r#"{"terms":[{"omega":1.5,"sin":2.0}]}"#);
        let signal = TorqueSignal::new(0.25, &[Harmonic::cos(1.0, 3.0)]);
        let json = serde_json::to_string(&signal).unwrap();
        assert_eq!(json, r#"{"offset":0.25,"terms":[{"omega":3.0,"cos":1.0}]}"#);
    }

    #[test]
    fn too_many_terms_or_a_non_finite_number_name_the_key() {
        let many = TorqueSignal::new(0.0, &[Harmonic::sin(1.0, 1.0); MAX_HARMONICS + 1]);
        let config = OpenLoopConfig::new(&[TorqueSignal::default(), many]);
        assert_eq!(
            config.validate().unwrap_err().to_string(),
            "`torque[1].terms` = 9 values: expected 0 to 8 values"
        );
        let nan = TorqueSignal::new(0.0, &[Harmonic::cos(1.0, f64::NAN)]);
        assert_eq!(
            OpenLoopConfig::new(&[nan])
                .validate()
                .unwrap_err()
                .to_string(),
            "`torque[0].terms[0].omega` = NaN: expected a finite number"
        );
    }
}
