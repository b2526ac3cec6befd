//! Sensors between the plant and the controller: seeded noise, quantization, a velocity
//! estimate from the measured angle and a delay of whole control periods, applied in that order
//! at every control sample. The controller sees only what they produce; the metrics, the record
//! and the state checks use the true state.
//!
//! Per coordinate `i` at control sample `k` (period `Tc`), from the true `q`, `qdot`:
//!
//! ```text
//! noise      q~ = q + n_q(k),  qdot~ = qdot + n_qdot(k)      (white: N(0, std²) per sample;
//!                                                              band-limited: docs/SPEC.md-style cosines)
//! quantize   q~ = Q round(q~ / Q)   (likewise qdot~)
//! velocity   finite_difference: v_k = v_(k-1) + a ((q~_k - q~_(k-1)) / Tc - v_(k-1)),
//!            a = 1 - exp(-2 pi f_c Tc), v_0 = 0; it replaces qdot~
//! delay      the controller at sample k sees the measurement of sample max(k - d, 0)
//! ```
//!
//! The base's attitude sensor (`[sensor.base_attitude]`, [`AttitudeSensor`]) is read by an
//! end-effector task's resolved-rate layer (docs/SPEC.md §7.9, "The base pose the layer uses"):
//!
//! ```text
//! noise      R~ = R exp([n(k)]x)        (n: rad per base axis, white or band-limited as above)
//! quantize   R~ = exp([Q round(log R~ / Q)]x)   (per component of the world rotation vector)
//! delay      the layer at sample k sees the measurement of sample max(k - d, 0)
//! ```

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use spacearm_model::Vector;
use spacearm_model::spatial::chart::{attitude_from_error, log_quaternion};
use spacearm_model::spatial::{Quat, Vec3};

use crate::disturbance::{check_components, noise_components, noise_value};
use crate::error::InputError;
use crate::numbers::echo_number;
use crate::values::{NumberOrList, no_keys};

/// The `[sensor]` table; every element is off unless given.
///
/// ```toml
/// [sensor]
/// q_noise = { std = 1e-4, seed = 1 }                    # rad, white
/// qdot_noise = { std = 1e-3, seed = 2, bandwidth = 50 } # rad/s, band-limited to 50 Hz
/// q_quantum = 1e-4                                      # rad (encoder resolution)
/// delay = 2                                             # whole control periods
/// velocity = { kind = "finite_difference", cutoff = 50.0 }  # Hz; default "measured"
///
/// [sensor.base_attitude]                                # read by an end-effector task's layer
/// noise = { std = 2e-5, seed = 3 }                      # rad per base axis
/// quantum = 1e-5                                        # rad
/// delay = 1                                             # whole control periods
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Noise on the measured angles (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_noise: Option<NoiseSpec>,
    /// Noise on the measured rates (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qdot_noise: Option<NoiseSpec>,
    /// Angle resolution (rad), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_quantum: Option<NumberOrList>,
    /// Rate resolution (rad/s), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qdot_quantum: Option<NumberOrList>,
    /// Measurement delay in whole control periods.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub delay: usize,
    /// Where the controller's `qdot` comes from.
    #[serde(default, skip_serializing_if = "Velocity::is_measured")]
    pub velocity: Velocity,
    /// The base's attitude sensor, which an end-effector task's layer reads.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_attitude: Option<AttitudeSensorSpec>,
}

/// The `[sensor.base_attitude]` table: the attitude sensor on the base (a star tracker), read by
/// an end-effector task's resolved-rate layer with `task.base_attitude = "measured"`
/// (docs/SPEC.md §7.9). Ideal unless an element is given.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeSensorSpec {
    /// Noise on the measured attitude (rad per base axis): `R~ = R exp([n]x)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<NoiseSpec>,
    /// Resolution (rad) of each component of the reported rotation vector `log R~` (world).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantum: Option<f64>,
    /// Measurement delay in whole control periods.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub delay: usize,
}

fn is_zero(v: &usize) -> bool {
    *v == 0
}

/// Seeded measurement noise: white unless `bandwidth` is given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Standard deviation per coordinate.
    pub std: NumberOrList,
    /// Seed of the random stream (the same seed gives the same noise on every platform).
    pub seed: u64,
    /// Band-limited to `(0, bandwidth]` Hz (sum of `components` cosines, as the disturbance's
    /// noise term); white per sample when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bandwidth: Option<f64>,
    /// Cosines per coordinate of band-limited noise; default 32.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub components: Option<usize>,
}

/// The controller's joint rates: measured, or estimated from the measured angles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "velocity",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum Velocity {
    /// The (noisy, quantized) rate sensor.
    #[default]
    #[serde(deserialize_with = "no_keys")]
    Measured,
    /// A backward difference of the measured angle through a first-order low-pass filter.
    FiniteDifference {
        /// The filter's cut-off frequency (Hz), positive.
        cutoff: f64,
    },
}

impl Velocity {
    fn is_measured(&self) -> bool {
        *self == Velocity::Measured
    }
}

/// The longest delay accepted (control periods).
pub const MAX_DELAY: usize = 10_000;

impl SensorSpec {
    /// True when every element is off.
    pub fn is_off(&self) -> bool {
        *self == SensorSpec::default()
    }

    /// Checks the table for a robot with `n` coordinates; `path` is the table's key (`sensor`).
    pub fn check(&self, n: usize, path: &str) -> Result<SensorParams, InputError> {
        let noise = |spec: &Option<NoiseSpec>, key: &str| {
            check_noise(spec.as_ref(), n, &format!("{path}.{key}"))
        };
        let quantum = |v: &Option<NumberOrList>, key: &str| {
            v.as_ref()
                .map(|v| {
                    v.resolve(n, &format!("{path}.{key}"), "a positive resolution", |x| {
                        x.is_finite() && x > 0.0
                    })
                })
                .transpose()
        };
        check_delay(self.delay, &format!("{path}.delay"))?;
        if let Velocity::FiniteDifference { cutoff } = self.velocity {
            if !(cutoff.is_finite() && cutoff > 0.0) {
                return Err(InputError::invalid(
                    format!("{path}.velocity.cutoff"),
                    echo_number(cutoff),
                    "a positive frequency (Hz)",
                ));
            }
        }
        Ok(SensorParams {
            q_noise: noise(&self.q_noise, "q_noise")?,
            qdot_noise: noise(&self.qdot_noise, "qdot_noise")?,
            q_quantum: quantum(&self.q_quantum, "q_quantum")?,
            qdot_quantum: quantum(&self.qdot_quantum, "qdot_quantum")?,
            delay: self.delay,
            velocity: self.velocity,
            base_attitude: self
                .base_attitude
                .as_ref()
                .map(|b| b.check(&format!("{path}.base_attitude")))
                .transpose()?,
        })
    }
}

impl AttitudeSensorSpec {
    /// Checks the table; `path` is its key (`sensor.base_attitude`).
    pub fn check(&self, path: &str) -> Result<AttitudeSensorParams, InputError> {
        let quantum = match self.quantum {
            Some(q) if !(q.is_finite() && q > 0.0) => {
                return Err(InputError::invalid(
                    format!("{path}.quantum"),
                    echo_number(q),
                    "a positive resolution (rad)",
                ));
            }
            q => q,
        };
        check_delay(self.delay, &format!("{path}.delay"))?;
        Ok(AttitudeSensorParams {
            noise: check_noise(self.noise.as_ref(), 3, &format!("{path}.noise"))?,
            quantum,
            delay: self.delay,
        })
    }
}

/// Checks a noise table of `n` coordinates at key `path`.
fn check_noise(
    spec: Option<&NoiseSpec>, n: usize, path: &str,
) -> Result<Option<Noise>, InputError> {
    let Some(spec) = spec else { return Ok(None) };
    let at = |k: &str| format!("{path}.{k}");
    let std = spec
        .std
        .resolve(n, &at("std"), "a non-negative standard deviation", |x| {
            x.is_finite() && x >= 0.0
        })?;
    let Some(bandwidth) = spec.bandwidth else {
        return Ok(Some(Noise::White {
            std,
            seed: spec.seed,
        }));
    };
    if !(bandwidth.is_finite() && bandwidth > 0.0) {
        return Err(InputError::invalid(
            at("bandwidth"),
            echo_number(bandwidth),
            "a positive frequency (Hz)",
        ));
    }
    let components = spec.components.unwrap_or(32);
    check_components(components, &at("components"))?;
    Ok(Some(Noise::Band(noise_components(
        spec.seed, &std, bandwidth, components,
    ))))
}

/// Checks a delay in control periods at key `path`.
fn check_delay(delay: usize, path: &str) -> Result<(), InputError> {
    if delay > MAX_DELAY {
        return Err(InputError::invalid(
            path,
            delay.to_string(),
            format!("at most {MAX_DELAY} control periods"),
        ));
    }
    Ok(())
}

/// Checked noise of one signal.
#[derive(Clone, Debug, PartialEq)]
enum Noise {
    /// Gaussian, independent from sample to sample.
    White { std: Vec<f64>, seed: u64 },
    /// Per coordinate, the `(omega, phase, amplitude)` of its cosines.
    Band(Vec<Vec<(f64, f64, f64)>>),
}

/// Checked sensor settings for a robot whose size is known at run time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorParams {
    q_noise: Option<Noise>,
    qdot_noise: Option<Noise>,
    q_quantum: Option<Vec<f64>>,
    qdot_quantum: Option<Vec<f64>>,
    delay: usize,
    velocity: Velocity,
    base_attitude: Option<AttitudeSensorParams>,
}

impl SensorParams {
    /// The base's attitude sensor, if `[sensor.base_attitude]` was given.
    pub fn base_attitude(&self) -> Option<&AttitudeSensorParams> {
        self.base_attitude.as_ref()
    }
}

/// Checked settings of the base's attitude sensor.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AttitudeSensorParams {
    noise: Option<Noise>,
    quantum: Option<f64>,
    delay: usize,
}

impl AttitudeSensorParams {
    /// True when no element is on: the sensor reports the attitude exactly.
    pub fn is_ideal(&self) -> bool {
        self.noise.is_none() && self.quantum.is_none() && self.delay == 0
    }
}

/// The base's attitude sensor during one run (nothing allocated after construction): what an
/// end-effector task's layer reads of the true base attitude.
#[derive(Clone, Debug)]
pub struct AttitudeSensor {
    noise: Option<NoiseSource>,
    quantum: Option<f64>,
    /// The last `delay + 1` measurements, a ring indexed by sample number.
    history: Vec<Quat>,
    samples: usize,
}

impl AttitudeSensor {
    /// The sensor of `params`.
    pub fn new(params: &AttitudeSensorParams) -> Self {
        Self {
            noise: params.noise.as_ref().map(NoiseSource::new),
            quantum: params.quantum,
            history: vec![[1.0, 0.0, 0.0, 0.0]; params.delay + 1],
            samples: 0,
        }
    }

    /// What the sensor reports at the sample at `t` (s) of the true attitude `q` (a unit
    /// world-from-base quaternion): noise in base axes, then the rotation vector's resolution,
    /// then the delay.
    pub fn measure(&mut self, t: f64, q: &Quat) -> Quat {
        let mut measured = *q;
        if let Some(noise) = &mut self.noise {
            let mut n = Vector::<3>::zeros();
            noise.add(t, &mut n);
            measured = attitude_from_error(&measured, &Vec3::new(n[0], n[1], n[2]));
        }
        if let Some(quantum) = self.quantum {
            let theta = log_quaternion(&measured).map(|x| quantum * (x / quantum).round());
            measured = attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &theta);
        }
        let depth = self.history.len();
        self.history[self.samples % depth] = measured;
        let seen = self.samples.saturating_sub(depth - 1);
        self.samples += 1;
        self.history[seen % depth]
    }
}

/// One signal's noise source during a run.
#[derive(Clone, Debug)]
enum NoiseSource {
    White {
        std: Vec<f64>,
        rng: Box<ChaCha8Rng>,
        seed: u64,
    },
    Band(Vec<Vec<(f64, f64, f64)>>),
}

impl NoiseSource {
    fn new(noise: &Noise) -> Self {
        match noise {
            Noise::White { std, seed } => NoiseSource::White {
                std: std.clone(),
                rng: Box::new(ChaCha8Rng::seed_from_u64(*seed)),
                seed: *seed,
            },
            Noise::Band(c) => NoiseSource::Band(c.clone()),
        }
    }

    fn reset(&mut self) {
        if let NoiseSource::White { rng, seed, .. } = self {
            **rng = ChaCha8Rng::seed_from_u64(*seed);
        }
    }

    /// Adds this sample's noise to `x`.
    fn add<const N: usize>(&mut self, t: f64, x: &mut Vector<N>) {
        match self {
            NoiseSource::White { std, rng, .. } => {
                for (xi, &sigma) in x.iter_mut().zip(std.iter()) {
                    // Box–Muller: u1 in (0, 1] keeps the logarithm finite.
                    let u1 = 1.0 - rng.random::<f64>();
                    let u2: f64 = rng.random();
                    let z = (-2.0 * u1.ln()).sqrt() * (2.0 * core::f64::consts::PI * u2).cos();
                    *xi += sigma * z;
                }
            }
            NoiseSource::Band(per_coordinate) => {
                for (xi, c) in x.iter_mut().zip(per_coordinate.iter()) {
                    *xi += noise_value(c, t);
                }
            }
        }
    }
}

fn quantize<const N: usize>(x: &mut Vector<N>, quantum: &Option<Vec<f64>>) {
    if let Some(q) = quantum {
        for (xi, &qi) in x.iter_mut().zip(q.iter()) {
            *xi = qi * (*xi / qi).round();
        }
    }
}

/// The sensors of one run: settings and state (nothing allocated after construction).
#[derive(Clone, Debug)]
pub struct Sensors<const N: usize> {
    q_noise: Option<NoiseSource>,
    qdot_noise: Option<NoiseSource>,
    q_quantum: Option<Vec<f64>>,
    qdot_quantum: Option<Vec<f64>>,
    /// The low-pass gain of the velocity estimate, if estimated.
    velocity_gain: Option<f64>,
    /// The previous measured angle and the current estimate (velocity estimate).
    previous_q: Option<Vector<N>>,
    estimate: Vector<N>,
    /// The last `delay + 1` measurements, a ring indexed by sample number.
    history: Vec<(Vector<N>, Vector<N>)>,
    samples: usize,
}

impl<const N: usize> Sensors<N> {
    /// The sensors for control period `period` (s).
    pub fn new(params: &SensorParams, period: f64) -> Self {
        Self {
            q_noise: params.q_noise.as_ref().map(NoiseSource::new),
            qdot_noise: params.qdot_noise.as_ref().map(NoiseSource::new),
            q_quantum: params.q_quantum.clone(),
            qdot_quantum: params.qdot_quantum.clone(),
            velocity_gain: match params.velocity {
                Velocity::Measured => None,
                Velocity::FiniteDifference { cutoff } => {
                    Some(1.0 - (-2.0 * core::f64::consts::PI * cutoff * period).exp())
                }
            },
            previous_q: None,
            estimate: Vector::zeros(),
            history: vec![(Vector::zeros(), Vector::zeros()); params.delay + 1],
            samples: 0,
        }
    }

    /// Back to the state before the first sample (the same noise again).
    pub fn reset(&mut self) {
        for n in [&mut self.q_noise, &mut self.qdot_noise]
            .into_iter()
            .flatten()
        {
            n.reset();
        }
        self.previous_q = None;
        self.estimate = Vector::zeros();
        self.samples = 0;
    }

    /// What the controller sees at the sample at `t` (s), period `period` (s), of the true
    /// state `(q, qdot)`: `(q, qdot)` as measured.
    pub fn measure(
        &mut self, t: f64, period: f64, q: &Vector<N>, qdot: &Vector<N>,
    ) -> (Vector<N>, Vector<N>) {
        let (mut mq, mut mqdot) = (*q, *qdot);
        if let Some(n) = &mut self.q_noise {
            n.add(t, &mut mq);
        }
        if let Some(n) = &mut self.qdot_noise {
            n.add(t, &mut mqdot);
        }
        quantize(&mut mq, &self.q_quantum);
        quantize(&mut mqdot, &self.qdot_quantum);
        if let Some(a) = self.velocity_gain {
            if let Some(previous) = self.previous_q {
                let difference = (mq - previous) / period;
                self.estimate += (difference - self.estimate) * a;
            }
            self.previous_q = Some(mq);
            mqdot = self.estimate;
        }
        let depth = self.history.len();
        self.history[self.samples % depth] = (mq, mqdot);
        // The oldest kept measurement, or the first while fewer than `delay` have passed.
        let seen = self.samples.saturating_sub(depth - 1);
        self.samples += 1;
        self.history[seen % depth]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensors(text: &str, period: f64) -> Sensors<1> {
        let spec: SensorSpec = toml::from_str(text).unwrap();
        Sensors::new(&spec.check(1, "sensor").unwrap(), period)
    }

    fn measure(s: &mut Sensors<1>, k: usize, period: f64, q: f64, qdot: f64) -> (f64, f64) {
        let (a, b) = s.measure(
            k as f64 * period,
            period,
            &Vector::<1>::new(q),
            &Vector::<1>::new(qdot),
        );
        (a[0], b[0])
    }

    #[test]
    fn band_limited_noise_holds_one_to_the_most_components() {
        for (components, ok) in [
            (0, false),
            (1, true),
            (4096, true),
            (4097, false),
            (1 << 30, false),
        ] {
            let text = format!(
                "q_noise = {{ std = 0.01, bandwidth = 5, components = {components}, seed = 1 }}"
            );
            let spec: SensorSpec = toml::from_str(&text).unwrap();
            match spec.check(1, "sensor") {
                Ok(_) => assert!(ok, "{components} accepted"),
                Err(e) => {
                    assert!(!ok, "{components} refused: {e}");
                    assert_eq!(e.path, "sensor.q_noise.components");
                    assert_eq!(e.value(), Some(components.to_string().as_str()));
                    assert_eq!(e.expected(), Some("an integer in 1..=4096"));
                }
            }
        }
    }

    #[test]
    fn a_delay_shifts_by_whole_periods() {
        let mut s = sensors("delay = 3", 0.01);
        let seen: Vec<f64> = (0..8)
            .map(|k| measure(&mut s, k, 0.01, k as f64, -(k as f64)).0)
            .collect();
        // The first measurement until three periods have passed, then exactly three behind.
        assert_eq!(seen, [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn quantization_rounds_each_signal_to_its_step() {
        let mut s = sensors("q_quantum = 0.125\nqdot_quantum = 0.5", 0.01);
        assert_eq!(measure(&mut s, 0, 0.01, 0.3, 0.74), (0.25, 0.5));
        assert_eq!(measure(&mut s, 1, 0.01, -0.2, -0.76), (-0.25, -1.0));
    }

    #[test]
    fn white_noise_has_its_statistics_and_repeats_with_its_seed() {
        let mut s = sensors("q_noise = { std = 0.01, seed = 7 }", 0.001);
        let n = 20_000;
        let draws: Vec<f64> = (0..n)
            .map(|k| measure(&mut s, k, 0.001, 1.0, 0.0).0 - 1.0)
            .collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: mean 0.01 / sqrt(n) = 7e-5, std about 0.01 / sqrt(2n) = 5e-5.
        assert!(mean.abs() < 4.0 * 7.1e-5, "mean {mean}");
        assert!((var.sqrt() - 0.01).abs() < 4.0 * 5e-5, "std {}", var.sqrt());
        // Successive draws are uncorrelated (lag-1 correlation within 4 standard errors).
        let lag1 = draws
            .windows(2)
            .map(|w| (w[0] - mean) * (w[1] - mean))
            .sum::<f64>()
            / ((n - 1) as f64 * var);
        assert!(
            lag1.abs() < 4.0 / (n as f64).sqrt(),
            "lag-1 correlation {lag1}"
        );
        let mut again = sensors("q_noise = { std = 0.01, seed = 7 }", 0.001);
        assert_eq!(measure(&mut again, 0, 0.001, 1.0, 0.0).0 - 1.0, draws[0]);
        s.reset();
        assert_eq!(measure(&mut s, 0, 0.001, 1.0, 0.0).0 - 1.0, draws[0]);
    }

    #[test]
    fn band_limited_noise_has_its_standard_deviation() {
        let mut s = sensors(
            "qdot_noise = { std = 0.2, seed = 3, bandwidth = 20.0, components = 64 }",
            0.001,
        );
        let n = 100_000;
        let draws: Vec<f64> = (0..n)
            .map(|k| measure(&mut s, k, 0.001, 0.0, 0.0).1)
            .collect();
        let rms = (draws.iter().map(|d| d * d).sum::<f64>() / n as f64).sqrt();
        assert!((rms - 0.2).abs() < 0.02, "rms {rms}");
    }

    #[test]
    fn the_velocity_estimate_follows_a_ramp() {
        // q = 2 t: the backward difference is exactly 2 from the second sample, and the low-pass
        // estimate approaches it as 2 (1 - (1 - a)^k).
        let tc = 0.001;
        let mut s = sensors(
            "velocity = { kind = \"finite_difference\", cutoff = 10.0 }",
            tc,
        );
        let a = 1.0 - (-2.0 * core::f64::consts::PI * 10.0 * tc).exp();
        for k in 0..500 {
            let v = measure(&mut s, k, tc, 2.0 * k as f64 * tc, 99.0).1;
            let exact = 2.0 * (1.0 - (1.0 - a).powi(k as i32));
            assert!((v - exact).abs() < 1e-9, "k = {k}: {v} vs {exact}");
        }
    }

    #[test]
    fn off_passes_the_state_through_bit_for_bit() {
        let mut s = sensors("", 0.01);
        assert_eq!(
            measure(&mut s, 0, 0.01, 0.1 + 0.2, -1e-300),
            (0.1 + 0.2, -1e-300)
        );
        assert!(SensorSpec::default().is_off());
    }

    #[test]
    fn bad_settings_name_their_key() {
        let bad = |text: &str| {
            let spec: SensorSpec = toml::from_str(text).unwrap();
            spec.check(3, "sensor").unwrap_err().path
        };
        assert_eq!(
            bad("q_noise = { std = -1, seed = 1 }"),
            "sensor.q_noise.std"
        );
        assert_eq!(
            bad("qdot_noise = { std = 1, seed = 1, bandwidth = 0 }"),
            "sensor.qdot_noise.bandwidth"
        );
        assert_eq!(bad("q_quantum = [1, 1]"), "sensor.q_quantum");
        assert_eq!(bad("delay = 10001"), "sensor.delay");
        assert_eq!(
            bad("velocity = { kind = \"finite_difference\", cutoff = -5 }"),
            "sensor.velocity.cutoff"
        );
    }

    fn attitude_sensor(text: &str) -> AttitudeSensor {
        let spec: SensorSpec = toml::from_str(text).unwrap();
        let params = spec.check(7, "sensor").unwrap();
        AttitudeSensor::new(params.base_attitude().expect("a base attitude sensor"))
    }

    /// The rotation vector `log(R_aᵀ R_b)` between two attitudes (rad, base axes of `a`).
    fn between(a: &Quat, b: &Quat) -> Vec3 {
        spacearm_model::spatial::chart::attitude_error(a, b)
    }

    /// A unit quaternion turned by `theta` (rad, world) from the identity.
    fn turned(theta: [f64; 3]) -> Quat {
        attitude_from_error(&[1.0, 0.0, 0.0, 0.0], &Vec3::from(theta))
    }

    #[test]
    fn the_attitude_sensors_noise_is_a_rotation_in_base_axes_with_its_statistics() {
        let mut s =
            attitude_sensor("[base_attitude]\nnoise = { std = [1e-3, 2e-3, 5e-4], seed = 9 }");
        let truth = turned([0.4, -0.3, 1.1]);
        let n = 20_000;
        let errors: Vec<Vec3> = (0..n)
            .map(|k| between(&truth, &s.measure(k as f64 * 1e-3, &truth)))
            .collect();
        for (axis, sigma) in [1e-3, 2e-3, 5e-4].into_iter().enumerate() {
            let draws: Vec<f64> = errors.iter().map(|e| e[axis]).collect();
            let mean = draws.iter().sum::<f64>() / n as f64;
            let std =
                (draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
            // Standard errors sigma / sqrt(n) (mean) and about sigma / sqrt(2n) (std).
            assert!(
                mean.abs() < 4.0 * sigma / (n as f64).sqrt(),
                "axis {axis}: mean {mean}"
            );
            assert!(
                (std - sigma).abs() < 4.0 * sigma / (2.0 * n as f64).sqrt(),
                "axis {axis}: std {std} against {sigma}"
            );
        }
        // The reading is still a unit quaternion.
        let q = s.measure(99.0, &truth);
        let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "norm {norm}");
    }

    #[test]
    fn the_attitude_sensor_reports_the_rotation_vector_to_its_resolution() {
        let mut s = attitude_sensor("[base_attitude]\nquantum = 0.01");
        let truth = turned([0.4237, -0.3051, 1.1049]);
        let theta = log_quaternion(&s.measure(0.0, &truth));
        for (got, want) in theta.iter().zip([0.42, -0.31, 1.10]) {
            assert!((got - want).abs() < 1e-14, "{got} against {want}");
        }
    }

    #[test]
    fn the_attitude_sensor_delays_by_whole_periods_and_is_exact_when_ideal() {
        let mut s = attitude_sensor("[base_attitude]\ndelay = 2");
        let q: Vec<Quat> = (0..6).map(|k| turned([0.1 * k as f64, 0.0, 0.0])).collect();
        let seen: Vec<Quat> = (0..6).map(|k| s.measure(k as f64, &q[k])).collect();
        assert_eq!(seen, [q[0], q[0], q[0], q[1], q[2], q[3]]);
        let spec: SensorSpec = toml::from_str("[base_attitude]").unwrap();
        let params = spec.check(7, "sensor").unwrap();
        assert!(params.base_attitude().unwrap().is_ideal());
        assert!(!spec.is_off(), "a base attitude table is a sensor entry");
    }

    #[test]
    fn bad_attitude_sensor_settings_name_their_key() {
        let bad = |text: &str| {
            let spec: SensorSpec = toml::from_str(text).unwrap();
            spec.check(7, "sensor").unwrap_err()
        };
        let e = bad("[base_attitude]\nquantum = 0");
        assert_eq!(e.path, "sensor.base_attitude.quantum");
        assert_eq!(e.value(), Some("0"));
        assert_eq!(e.expected(), Some("a positive resolution (rad)"));
        assert_eq!(
            bad("[base_attitude]\nnoise = { std = [1, 1], seed = 1 }").path,
            "sensor.base_attitude.noise.std"
        );
        assert_eq!(
            bad("[base_attitude]\nnoise = { std = 1e-4, seed = 1, bandwidth = -2 }").path,
            "sensor.base_attitude.noise.bandwidth"
        );
        assert_eq!(
            bad("[base_attitude]\ndelay = 10001").path,
            "sensor.base_attitude.delay"
        );
        assert!(toml::from_str::<SensorSpec>("[base_attitude]\nbias = 1").is_err());
    }

    #[test]
    fn noise_is_added_to_the_sample_as_drawn() {
        // White: the Box-Muller draw z = sqrt(-2 ln u1) cos(2 pi u2) (Box and Muller, 1958) over
        // the seed's ChaCha8 stream, u1 taken in (0, 1]; the sample is x + std z.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let u1 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        let z = (-2.0 * u1.ln()).sqrt() * (2.0 * core::f64::consts::PI * u2).cos();
        let mut white = NoiseSource::new(&Noise::White {
            std: vec![0.5],
            seed: 7,
        });
        let mut x = Vector::<1>::new(2.0);
        white.add(0.0, &mut x);
        assert!(z.abs() > 1e-3, "too small a draw to tell + from -: {z}");
        let expected = 2.0 + 0.5 * z;
        assert!((x[0] - expected).abs() < 1e-15, "{} vs {expected}", x[0]);
        // Band: at t = 0.25, 3 cos(2 t + 0.5) = 3 cos(1) is added.
        let mut band = NoiseSource::new(&Noise::Band(vec![vec![(2.0, 0.5, 3.0)]]));
        let mut x = Vector::<1>::new(2.0);
        band.add(0.25, &mut x);
        let expected = 2.0 + 3.0 * 0.5403023058681398;
        assert!((x[0] - expected).abs() < 1e-15, "{} vs {expected}", x[0]);
    }
}
