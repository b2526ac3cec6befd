//! External disturbance torques `tau_d(t)` (docs/SPEC.md §2), evaluated at the integrator's stage times.
//!
//! A scenario lists [`DisturbanceTerm`]s that are summed; validation compiles them into a
//! [`DisturbanceModel`] that evaluates without allocating.

use crate::error::InputError;
use crate::trajectory::SinusoidSum;
use crate::values::{NumberOrList, finite, no_keys, positive};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use spacearm_model::Vector;
use spacearm_model::math::{cos, sin_cos};
use std::f64::consts::PI;

/// A disturbance source: adds nothing by itself, writes `tau_d(t)` (N·m).
pub trait Disturbance<const N: usize> {
    /// Writes the disturbance torque at time `t` (s) into `out` (N·m), overwriting it.
    fn torque(&self, t: f64, out: &mut Vector<N>);
}

/// No disturbance: `tau_d = 0`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoDisturbance;

impl<const N: usize> Disturbance<N> for NoDisturbance {
    #[inline]
    fn torque(&self, _t: f64, out: &mut Vector<N>) {
        out.fill(0.0);
    }
}

impl<const N: usize, F: Fn(f64) -> Vector<N>> Disturbance<N> for F {
    #[inline]
    fn torque(&self, t: f64, out: &mut Vector<N>) {
        *out = self(t);
    }
}

/// The paper's disturbance (docs/SPEC.md §2), `w = 200 pi t`:
/// `tau_d = [0.5 sin t + 0.5 sin w, 0.5 cos t - 0.5 sin w, 0.5 cos t - 0.5 cos w]` (N·m).
#[inline]
pub fn paper_disturbance(t: f64) -> [f64; 3] {
    let (s, c) = sin_cos(t);
    let (sw, cw) = sin_cos(200.0 * PI * t);
    [0.5 * s + 0.5 * sw, 0.5 * c - 0.5 * sw, 0.5 * c - 0.5 * cw]
}

/// One summed term of a scenario's `disturbance` list.
///
/// ```toml
/// [[disturbance]]
/// kind = "paper"                                  # docs/SPEC.md §2, needs a 3-body robot
///
/// [[disturbance]]
/// kind = "sinusoids"                              # one sum per coordinate
/// coordinates = [{ offset = 0.1, terms = [{ omega = 2.0, sin = 0.3 }] }, {}, {}]
///
/// [[disturbance]]
/// kind = "step"                                   # value from `time` on
/// time = 5.0
/// value = [0.0, 1.0, 0.0]                         # or one number for every coordinate
///
/// [[disturbance]]
/// kind = "noise"                                  # seeded band-limited noise
/// seed = 7
/// std = 0.2                                       # N·m, per coordinate or one number
/// bandwidth = 20.0                                # Hz
/// components = 32
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename = "disturbance term",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum DisturbanceTerm {
    /// The paper's `tau_d` (docs/SPEC.md §2); only for a base plus two links.
    #[serde(deserialize_with = "no_keys")]
    Paper,
    /// One [`SinusoidSum`] per coordinate (N·m).
    Sinusoids {
        /// One sum per coordinate, base first.
        coordinates: Vec<SinusoidSum>,
    },
    /// `value` (N·m) from `time` (s) on, zero before.
    Step {
        /// Switching time (s).
        time: f64,
        /// Step height per coordinate (N·m).
        value: NumberOrList,
    },
    /// Band-limited Gaussian-like noise: per coordinate, `components` cosines with frequencies
    /// stratified uniformly over `(0, bandwidth]` Hz and random phases, scaled so the standard
    /// deviation is `std`. Smooth, defined at every time (so adaptive steps see the same signal),
    /// and the same `seed` gives the same signal on every platform (ChaCha8).
    Noise {
        /// Seed of the random frequencies and phases.
        seed: u64,
        /// Standard deviation per coordinate (N·m).
        std: NumberOrList,
        /// Highest frequency (Hz).
        bandwidth: f64,
        /// Cosines per coordinate (more: closer to Gaussian, slower); default 32.
        #[serde(default = "default_components")]
        components: usize,
    },
}

fn default_components() -> usize {
    32
}

/// A compiled, validated term.
#[derive(Clone, Debug, PartialEq)]
enum Compiled {
    Paper,
    Sinusoids(Vec<SinusoidSum>),
    Step {
        time: f64,
        value: Vec<f64>,
    },
    /// Per coordinate: `(omega rad/s, phase rad, amplitude N·m)`.
    Noise(Vec<Vec<(f64, f64, f64)>>),
}

/// The summed, validated disturbance of a scenario; evaluates on any `N` it was validated for.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DisturbanceModel {
    terms: Vec<Compiled>,
}

impl DisturbanceModel {
    /// Validates the terms for a robot with `n` coordinates and compiles them. `path` is the key
    /// of the list (`disturbance`).
    pub fn compile(terms: &[DisturbanceTerm], n: usize, path: &str) -> Result<Self, InputError> {
        let mut out = Vec::with_capacity(terms.len());
        for (k, term) in terms.iter().enumerate() {
            let at = format!("{path}[{k}]");
            out.push(match term {
                DisturbanceTerm::Paper => {
                    if n != 3 {
                        return Err(InputError::invalid(
                            format!("{at}.kind"),
                            "\"paper\"",
                            format!("a robot with 3 coordinates (the paper's disturbance has 3 components; this robot has {n})"),
                        ));
                    }
                    Compiled::Paper
                }
                DisturbanceTerm::Sinusoids { coordinates } => {
                    if coordinates.len() != n {
                        return Err(InputError::invalid(
                            format!("{at}.coordinates"),
                            format!("{} entries", coordinates.len()),
                            format!("{n} entries (one sum per coordinate, base first)"),
                        ));
                    }
                    for (i, sum) in coordinates.iter().enumerate() {
                        sum.validate(&format!("{at}.coordinates[{i}]"))?;
                    }
                    Compiled::Sinusoids(coordinates.clone())
                }
                DisturbanceTerm::Step { time, value } => {
                    let time = finite(*time, &format!("{at}.time"))?;
                    let value = value.resolve(
                        n,
                        &format!("{at}.value"),
                        "a finite number (N·m)",
                        f64::is_finite,
                    )?;
                    Compiled::Step { time, value }
                }
                DisturbanceTerm::Noise {
                    seed,
                    std,
                    bandwidth,
                    components,
                } => {
                    let std = std.resolve(
                        n,
                        &format!("{at}.std"),
                        "a non-negative finite number (N·m)",
                        |v| v.is_finite() && v >= 0.0,
                    )?;
                    let bandwidth = positive(*bandwidth, &format!("{at}.bandwidth"), " (Hz)")?;
                    check_components(*components, &format!("{at}.components"))?;
                    Compiled::Noise(noise_components(*seed, &std, bandwidth, *components))
                }
            });
        }
        Ok(Self { terms: out })
    }

    /// True when no term is present (`tau_d = 0`).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}

/// Most cosines a band-limited noise may sum (the disturbance's and the sensors' `components`):
/// each holds a frequency, a phase and an amplitude per coordinate.
pub const MAX_NOISE_COMPONENTS: usize = 4096;

/// Checks a band-limited noise's `components` (at the key `path`): 1 to
/// [`MAX_NOISE_COMPONENTS`].
pub(crate) fn check_components(components: usize, path: &str) -> Result<(), InputError> {
    if components == 0 || components > MAX_NOISE_COMPONENTS {
        return Err(InputError::invalid(
            path.to_string(),
            components.to_string(),
            format!("an integer in 1..={MAX_NOISE_COMPONENTS}"),
        ));
    }
    Ok(())
}

/// Draws the frequencies and phases of seeded band-limited noise: per entry of `std`, the
/// `(omega, phase, amplitude)` of `components` cosines (see [`DisturbanceTerm::Noise`]).
pub(crate) fn noise_components(
    seed: u64, std: &[f64], bandwidth: f64, components: usize,
) -> Vec<Vec<(f64, f64, f64)>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let amplitude_scale = (2.0 / components as f64).sqrt();
    std.iter()
        .map(|&sigma| {
            (0..components)
                .map(|j| {
                    let u: f64 = rng.random();
                    let phase: f64 = rng.random::<f64>() * 2.0 * PI;
                    // Stratified: one frequency in each of `components` equal bands.
                    let f_hz = bandwidth * (j as f64 + u) / components as f64;
                    (2.0 * PI * f_hz, phase, sigma * amplitude_scale)
                })
                .collect()
        })
        .collect()
}

/// The value at `t` (s) of one coordinate's [`noise_components`].
#[inline]
pub(crate) fn noise_value(components: &[(f64, f64, f64)], t: f64) -> f64 {
    components
        .iter()
        .map(|&(w, phase, a)| a * cos(w * t + phase))
        .sum::<f64>()
}

impl<const N: usize> Disturbance<N> for DisturbanceModel {
    #[inline]
    fn torque(&self, t: f64, out: &mut Vector<N>) {
        out.fill(0.0);
        for term in &self.terms {
            match term {
                Compiled::Paper => {
                    let d = paper_disturbance(t);
                    for (slot, v) in out.iter_mut().zip(d) {
                        *slot += v;
                    }
                }
                Compiled::Sinusoids(sums) => {
                    for (slot, sum) in out.iter_mut().zip(sums) {
                        *slot += sum.value(t);
                    }
                }
                Compiled::Step { time, value } => {
                    if t >= *time {
                        for (slot, v) in out.iter_mut().zip(value) {
                            *slot += v;
                        }
                    }
                }
                Compiled::Noise(per_coordinate) => {
                    for (slot, comps) in out.iter_mut().zip(per_coordinate) {
                        *slot += noise_value(comps, t);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The torque written into a buffer that holds NaN before: `torque` must overwrite it.
    fn eval(model: &DisturbanceModel, t: f64) -> Vector<3> {
        let mut v = Vector::<3>::repeat(f64::NAN);
        model.torque(t, &mut v);
        v
    }

    #[test]
    fn no_disturbance_overwrites_with_zero() {
        let mut v = Vector::<3>::repeat(7.0);
        NoDisturbance.torque(0.5, &mut v);
        assert_eq!(v, Vector::<3>::zeros());
    }

    #[test]
    fn a_closure_is_a_disturbance_that_writes_its_value_at_the_time_asked() {
        let push = |t: f64| Vector::<2>::new(1.0 + 2.0 * t, -t * t);
        let mut v = Vector::<2>::repeat(f64::NAN);
        push.torque(1.5, &mut v);
        assert_eq!(v, Vector::<2>::new(4.0, -2.25));
    }

    #[test]
    fn paper_terms_match_spec() {
        let m = DisturbanceModel::compile(&[DisturbanceTerm::Paper], 3, "disturbance").unwrap();
        let t = 0.123;
        let w = 200.0 * PI * t;
        let v = eval(&m, t);
        // Against the platform's sin and cos (the model uses libm's: an ulp apart at most).
        let close = |a: f64, b: f64| assert!((a - b).abs() <= 2e-16, "{a} vs {b}");
        close(v[0], 0.5 * t.sin() + 0.5 * w.sin());
        close(v[1], 0.5 * t.cos() - 0.5 * w.sin());
        close(v[2], 0.5 * t.cos() - 0.5 * w.cos());
        let err =
            DisturbanceModel::compile(&[DisturbanceTerm::Paper], 4, "disturbance").unwrap_err();
        assert_eq!(err.path, "disturbance[0].kind");
    }

    #[test]
    fn steps_and_sums_add_up() {
        let terms = [
            DisturbanceTerm::Step {
                time: 1.0,
                value: NumberOrList::List(vec![1.0, 2.0, 3.0]),
            },
            DisturbanceTerm::Sinusoids {
                coordinates: vec![
                    SinusoidSum::new(0.5, vec![]),
                    SinusoidSum::default(),
                    SinusoidSum::default(),
                ],
            },
        ];
        let m = DisturbanceModel::compile(&terms, 3, "disturbance").unwrap();
        assert_eq!(eval(&m, 0.5), Vector::<3>::new(0.5, 0.0, 0.0));
        assert_eq!(eval(&m, 1.0), Vector::<3>::new(1.5, 2.0, 3.0));
    }

    #[test]
    fn noise_components_are_stratified_in_the_band_with_uniform_phases() {
        // std per coordinate 0.3 and 1.2, bandwidth 50 Hz, 32 components: component j of each
        // coordinate has a frequency in [j, j + 1) * 50/32 Hz, a phase in [0, 2 pi) and the
        // amplitude sigma sqrt(2/32) = sigma / 4 (so its variance sum is sigma^2).
        let (bandwidth, k) = (50.0, 32);
        let comps = noise_components(5, &[0.3, 1.2], bandwidth, k);
        assert_eq!(comps.len(), 2);
        let mut phases = Vec::new();
        for (sigma, coordinate) in [0.3, 1.2].into_iter().zip(&comps) {
            assert_eq!(coordinate.len(), k);
            for (j, &(omega, phase, amplitude)) in coordinate.iter().enumerate() {
                let f_hz = omega / (2.0 * PI);
                let band = bandwidth / k as f64;
                assert!(
                    f_hz >= j as f64 * band && f_hz < (j + 1) as f64 * band,
                    "{j}: {f_hz}"
                );
                assert!((0.0..2.0 * PI).contains(&phase), "{j}: {phase}");
                assert_eq!(amplitude, sigma / 4.0);
                phases.push(phase);
            }
        }
        // 64 uniform phases: mean pi within 4 standard errors (2 pi / sqrt(12 * 64) = 0.23
        // each), spread over the whole turn.
        let mean = phases.iter().sum::<f64>() / phases.len() as f64;
        assert!((mean - PI).abs() < 0.9, "mean phase {mean}");
        assert!(phases.iter().any(|&p| p > 1.5 * PI) && phases.iter().any(|&p| p < 0.5 * PI));
    }

    #[test]
    fn noise_value_by_hand() {
        // 3 cos(2 (0.25) + 0.5) + 0.5 cos(10 (0.25) - 1) = 3 cos(1) + 0.5 cos(1.5).
        let comps = [(2.0, 0.5, 3.0), (10.0, -1.0, 0.5)];
        let expected = 3.0 * 0.5403023058681398 + 0.5 * 0.0707372016677029;
        assert!((noise_value(&comps, 0.25) - expected).abs() < 1e-15);
        assert_eq!(noise_value(&[], 0.25), 0.0);
    }

    #[test]
    fn seeded_noise_is_reproducible_and_has_its_std() {
        let term = |seed| DisturbanceTerm::Noise {
            seed,
            std: NumberOrList::Number(0.3),
            bandwidth: 50.0,
            components: 64,
        };
        let a = DisturbanceModel::compile(&[term(11)], 3, "d").unwrap();
        let b = DisturbanceModel::compile(&[term(11)], 3, "d").unwrap();
        let c = DisturbanceModel::compile(&[term(12)], 3, "d").unwrap();
        let mut sum2 = 0.0;
        let samples = 20_000;
        for k in 0..samples {
            let t = k as f64 * 1e-2;
            let (va, vb, vc) = (eval(&a, t), eval(&b, t), eval(&c, t));
            assert_eq!(va, vb, "same seed, same signal");
            if k == 7 {
                assert_ne!(va, vc, "another seed, another signal");
            }
            sum2 += va[1] * va[1];
        }
        let std = (sum2 / samples as f64).sqrt();
        assert!((std - 0.3).abs() < 0.03, "sample std {std}");
    }

    #[test]
    fn noise_adds_its_value_to_the_other_terms() {
        // A step of (1, 2, 3) from t = 0 plus seeded noise: the torque is the step plus each
        // coordinate's noise_value, sign included, at every time.
        let terms = [
            DisturbanceTerm::Step {
                time: 0.0,
                value: NumberOrList::List(vec![1.0, 2.0, 3.0]),
            },
            DisturbanceTerm::Noise {
                seed: 11,
                std: NumberOrList::List(vec![0.3, 0.0, 1.0]),
                bandwidth: 50.0,
                components: 16,
            },
        ];
        let m = DisturbanceModel::compile(&terms, 3, "d").unwrap();
        let comps = noise_components(11, &[0.3, 0.0, 1.0], 50.0, 16);
        for t in [0.0, 0.013, 0.5, 2.75] {
            let v = eval(&m, t);
            for i in 0..3 {
                assert_eq!(v[i], (i + 1) as f64 + noise_value(&comps[i], t), "{t}, {i}");
            }
        }
        assert_ne!(noise_value(&comps[0], 0.013), 0.0);
    }

    #[test]
    fn a_noise_term_without_components_has_32() {
        let term: DisturbanceTerm =
            toml::from_str("kind = \"noise\"\nseed = 7\nstd = 0.2\nbandwidth = 20.0").unwrap();
        assert_eq!(
            term,
            DisturbanceTerm::Noise {
                seed: 7,
                std: NumberOrList::Number(0.2),
                bandwidth: 20.0,
                components: 32,
            }
        );
    }

    #[test]
    fn noise_terms_check_their_std_and_component_count() {
        let noise = |std: NumberOrList, components| DisturbanceTerm::Noise {
            seed: 1,
            std,
            bandwidth: 5.0,
            components,
        };
        let refused = |term: DisturbanceTerm| {
            DisturbanceModel::compile(&[DisturbanceTerm::Paper, term], 3, "d").unwrap_err()
        };
        let err = refused(noise(NumberOrList::List(vec![0.1, -0.1, 0.0]), 8));
        assert_eq!(
            (err.path.as_str(), err.value().unwrap()),
            ("d[1].std[1]", "-0.1")
        );
        assert_eq!(
            err.expected().unwrap(),
            "a non-negative finite number (N·m)"
        );
        let err = refused(noise(NumberOrList::Number(f64::INFINITY), 8));
        assert_eq!(err.path, "d[1].std");
        for components in [0, 4097] {
            let err = refused(noise(NumberOrList::Number(0.1), components));
            assert_eq!(
                (
                    err.path.as_str(),
                    err.value().unwrap(),
                    err.expected().unwrap()
                ),
                (
                    "d[1].components",
                    components.to_string().as_str(),
                    "an integer in 1..=4096"
                )
            );
        }
        // Both ends of 1..=4096, and a zero std, are accepted.
        for components in [1, 4096] {
            DisturbanceModel::compile(&[noise(NumberOrList::Number(0.0), components)], 3, "d")
                .unwrap();
        }
    }

    #[test]
    fn a_model_is_empty_only_without_terms() {
        assert!(DisturbanceModel::compile(&[], 3, "d").unwrap().is_empty());
        assert!(DisturbanceModel::default().is_empty());
        let paper = DisturbanceModel::compile(&[DisturbanceTerm::Paper], 3, "d").unwrap();
        assert!(!paper.is_empty());
    }
}
