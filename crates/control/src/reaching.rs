//! Reaching laws and boundary layers (docs/SPEC.md §3; paper eq. 17–19).
//!
//! A reaching law gives, per coordinate, the *reaching acceleration* `r` (rad/s²) that a
//! controller adds to the surface's equivalent acceleration, so that with the exact model the
//! closed loop obeys `sdot = ds_dedot * r` (and `ds_dedot * (r + Gamma)` under a lumped
//! uncertainty `Gamma`). Two inputs come from the controller's other pieces:
//!
//! - `rho >= 0`, an uncertainty bound (fixed, from a network, or 0) added to the law's own
//!   switching gain, as in the paper's `-(rho + eps) sign(s)`;
//! - `n_gain`, the proportional gain `N` (fixed or adaptive) of laws with a `- N s` term.
//!
//! Every `sign(s)` goes through a [`BoundaryLayer`], which can replace it by `sat(s/phi)` or
//! `tanh(s/phi)`.

use crate::adaptive::{AdaptivePart, StepContext};
use crate::blank::{Blank, zero_vector};
use crate::error::{Check, ConfigError};
use crate::interface::ControlError;
use spacearm_model::Vector;
use spacearm_model::math::{exp, powf, sign, sqrt, tanh};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Which switching function a [`BoundaryLayer`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum BoundaryKind {
    /// `sign(s)` (the paper): discontinuous, chattering under sampling.
    #[default]
    Sign,
    /// `sat(s/phi) = clamp(s/phi, -1, 1)`: linear inside the layer `|s| < phi`.
    Sat,
    /// `tanh(s/phi)`: smooth everywhere.
    Tanh,
}

/// The switching function used in place of `sign(s)`; `phi = 0` means pure `sign` (docs/SPEC.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct BoundaryLayer {
    /// `sign`, `sat` or `tanh`.
    pub kind: BoundaryKind,
    /// Layer width `phi` (the surface's unit), non-negative; 0 means pure sign whatever the kind.
    /// Typical 1e-3–1e-1.
    pub phi: f64,
}

impl BoundaryLayer {
    /// Pure `sign(s)`, the paper's choice.
    pub const SIGN: Self = Self {
        kind: BoundaryKind::Sign,
        phi: 0.0,
    };

    /// `sat(s/phi)`.
    pub const fn sat(phi: f64) -> Self {
        Self {
            kind: BoundaryKind::Sat,
            phi,
        }
    }

    /// `tanh(s/phi)`.
    pub const fn tanh(phi: f64) -> Self {
        Self {
            kind: BoundaryKind::Tanh,
            phi,
        }
    }

    /// The switching value in `[-1, 1]` at `s`.
    #[inline]
    pub fn switch(&self, s: f64) -> f64 {
        if self.phi > 0.0 {
            match self.kind {
                BoundaryKind::Sign => sign(s),
                BoundaryKind::Sat => (s / self.phi).clamp(-1.0, 1.0),
                BoundaryKind::Tanh => tanh(s / self.phi),
            }
        } else {
            sign(s)
        }
    }

    /// Checks `phi` (path `<section>.phi`, e.g. `reaching.boundary.phi`).
    pub fn validate(&self, section: &'static str) -> Result<(), ConfigError> {
        Check(section).non_negative("phi", self.phi)
    }
}

/// A reaching law on `N` coordinates, possibly with internal state (super-twisting, advanced
/// through its [`AdaptivePart`] step).
pub trait ReachingLaw<const N: usize>: AdaptivePart<N> {
    /// The reaching acceleration `r_i` (rad/s²) at sliding variable `s`, for coordinate `i`,
    /// given the uncertainty bound `rho` (rad/s², added to the switching gain) and the
    /// proportional gain `n_gain` (per unit of `s` per s²; ignored by laws without a `- N s` term).
    fn accel(&self, i: usize, s: f64, rho: f64, n_gain: f64) -> f64;

    /// The internal state, if the law has one (super-twisting's integral term, rad/s²).
    fn state(&self) -> Option<Vector<N>> {
        None
    }
}

/// Checks a reaching law's switching gain: `eps > 0` (docs/SPEC.md §3.2, the paper's
/// requirement: `eps` is the strict margin by which the switching gain `rho + eps` exceeds the
/// uncertainty bound `rho`). The one place this rule is checked; errors name `reaching.eps`.
fn check_eps(eps: f64) -> Result<(), ConfigError> {
    Check("reaching").positive("eps", eps)
}

/// Constant-rate law `r = -(rho + eps) sw(s)` (Gao's constant rate; docs/SPEC.md's TSMC family with
/// `eps` = docs/SPEC.md's `eta`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ConstantRate {
    /// Switching gain `eps` (rad/s²) on top of `rho`, positive (docs/SPEC.md §3.2); 0.5 by
    /// default, typical 0.1–5.
    pub eps: f64,
    /// Switching function in place of `sign(s)`.
    pub boundary: BoundaryLayer,
}

impl Default for ConstantRate {
    /// `eps = 0.5`, pure sign (docs/SPEC.md §3, Case 1's `eta`).
    fn default() -> Self {
        Self {
            eps: 0.5,
            boundary: BoundaryLayer::SIGN,
        }
    }
}

impl ConstantRate {
    /// Checks the parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_eps(self.eps)?;
        self.boundary.validate("reaching.boundary")
    }
}

impl<const N: usize> AdaptivePart<N> for ConstantRate {}

impl<const N: usize> ReachingLaw<N> for ConstantRate {
    #[inline]
    fn accel(&self, _i: usize, s: f64, rho: f64, _n_gain: f64) -> f64 {
        -(rho + self.eps) * self.boundary.switch(s)
    }
}

/// Constant rate plus proportional, the paper's law `r = -(rho + eps) sw(s) - N s`
/// (eq. 17–19, 22). This is also what Gao calls the *exponential* reaching law.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ConstantPlusProportional {
    /// Switching gain `eps` (rad/s²) on top of `rho`, positive (docs/SPEC.md §3.2); 0.5 by
    /// default, typical 0.1–5.
    pub eps: f64,
    /// Switching function in place of `sign(s)`.
    pub boundary: BoundaryLayer,
}

impl Default for ConstantPlusProportional {
    /// `eps = 0.5`, pure sign (docs/SPEC.md §3).
    fn default() -> Self {
        Self {
            eps: 0.5,
            boundary: BoundaryLayer::SIGN,
        }
    }
}

impl ConstantPlusProportional {
    /// Checks the parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_eps(self.eps)?;
        self.boundary.validate("reaching.boundary")
    }
}

impl<const N: usize> AdaptivePart<N> for ConstantPlusProportional {}

impl<const N: usize> ReachingLaw<N> for ConstantPlusProportional {
    #[inline]
    fn accel(&self, _i: usize, s: f64, rho: f64, n_gain: f64) -> f64 {
        -(rho + self.eps) * self.boundary.switch(s) - n_gain * s
    }
}

/// Exponential reaching law (Fallaha et al. 2011)
/// `r = -(rho + eps) / (delta0 + (1 - delta0) exp(-alpha |s|^p)) sw(s)`.
///
/// The switching gain rises from `rho + eps` at `s = 0` to `(rho + eps)/delta0` far from the
/// surface: fast reaching with little chattering. (Gao's "exponential" law `-eps sign(s) - k s`
/// is [`ConstantPlusProportional`].)
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ExponentialRate {
    /// Switching gain `eps` (rad/s²) at `s = 0`, on top of `rho`; positive (docs/SPEC.md §3.2),
    /// typical 0.1–5.
    pub eps: f64,
    /// `delta0` in `(0, 1]`: the ratio of the gain at `s = 0` to the gain far away; typical 0.1–0.5.
    pub delta0: f64,
    /// Rate `alpha` (per unit of `|s|^p`), positive; typical 1–100.
    pub alpha: f64,
    /// Exponent `p` on `|s|`, positive; typical 1–2.
    pub power: f64,
    /// Switching function in place of `sign(s)`.
    pub boundary: BoundaryLayer,
}

impl Default for ExponentialRate {
    /// `eps = 0.5`, `delta0 = 0.2`, `alpha = 10`, `p = 1` **\[choice\]**.
    fn default() -> Self {
        Self {
            eps: 0.5,
            delta0: 0.2,
            alpha: 10.0,
            power: 1.0,
            boundary: BoundaryLayer::SIGN,
        }
    }
}

impl ExponentialRate {
    /// Checks the parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("reaching");
        check_eps(self.eps)?;
        c.open_closed("delta0", self.delta0, 0.0, 1.0)?;
        c.positive("alpha", self.alpha)?;
        c.positive("power", self.power)?;
        self.boundary.validate("reaching.boundary")
    }
}

impl<const N: usize> AdaptivePart<N> for ExponentialRate {}

impl<const N: usize> ReachingLaw<N> for ExponentialRate {
    #[inline]
    fn accel(&self, _i: usize, s: f64, rho: f64, _n_gain: f64) -> f64 {
        let den = self.delta0 + (1.0 - self.delta0) * exp(-self.alpha * powf(s.abs(), self.power));
        -(rho + self.eps) / den * self.boundary.switch(s)
    }
}

/// Power-rate law `r = -(rho + k) |s|^alpha sw(s)`, `0 < alpha < 1` (Gao): the rate falls
/// smoothly to zero on the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct PowerRate {
    /// Gain `k` (rad/s² per unit of `|s|^alpha`), positive; typical 1–20.
    pub k: f64,
    /// Exponent `alpha` in `(0, 1)`; typical 0.3–0.7.
    pub alpha: f64,
    /// Switching function in place of `sign(s)`.
    pub boundary: BoundaryLayer,
}

impl Default for PowerRate {
    /// `k = 5`, `alpha = 0.5` **\[choice\]**.
    fn default() -> Self {
        Self {
            k: 5.0,
            alpha: 0.5,
            boundary: BoundaryLayer::SIGN,
        }
    }
}

impl PowerRate {
    /// Checks the parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("reaching");
        c.positive("k", self.k)?;
        c.open("alpha", self.alpha, 0.0, 1.0)?;
        self.boundary.validate("reaching.boundary")
    }
}

impl<const N: usize> AdaptivePart<N> for PowerRate {}

impl<const N: usize> ReachingLaw<N> for PowerRate {
    #[inline]
    fn accel(&self, _i: usize, s: f64, rho: f64, _n_gain: f64) -> f64 {
        -(rho + self.k) * powf(s.abs(), self.alpha) * self.boundary.switch(s)
    }
}

/// The reaching law of the TSMC kinds (`tsmc`, `fast_tsmc`, `nonsingular_tsmc`): a constant,
/// exponential or power rate, chosen by the optional `reaching.kind` (docs/SPEC.md §3's constant rate
/// when it is absent).
///
/// ```toml
/// reaching = { eps = 0.5 }                                          # ConstantRate (default)
/// reaching = { kind = "exponential_rate", eps = 0.5, delta0 = 0.2, alpha = 10, power = 1 }
/// reaching = { kind = "power_rate", k = 5, alpha = 0.5, boundary = { kind = "tanh", phi = 0.01 } }
/// ```
///
/// The constant rate is written without `kind`, so files and presets from before the choice
/// existed read and print as they did.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(try_from = "rate_file::RateLawFile", into = "rate_file::RateLawFile")
)]
pub enum RateLaw {
    /// `kind = "constant_rate"` (or no `kind`): `r = -(rho + eps) sw(s)`.
    Constant(ConstantRate),
    /// `kind = "exponential_rate"`: [`ExponentialRate`].
    Exponential(ExponentialRate),
    /// `kind = "power_rate"`: [`PowerRate`].
    Power(PowerRate),
}

impl Default for RateLaw {
    /// docs/SPEC.md §3's constant rate, `eps = 0.5`, pure sign.
    fn default() -> Self {
        RateLaw::Constant(ConstantRate::default())
    }
}

impl RateLaw {
    /// Checks the chosen law's parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            RateLaw::Constant(law) => law.validate(),
            RateLaw::Exponential(law) => law.validate(),
            RateLaw::Power(law) => law.validate(),
        }
    }
}

impl<const N: usize> AdaptivePart<N> for RateLaw {}

impl<const N: usize> ReachingLaw<N> for RateLaw {
    #[inline]
    fn accel(&self, i: usize, s: f64, rho: f64, n_gain: f64) -> f64 {
        match self {
            RateLaw::Constant(law) => ReachingLaw::<N>::accel(law, i, s, rho, n_gain),
            RateLaw::Exponential(law) => ReachingLaw::<N>::accel(law, i, s, rho, n_gain),
            RateLaw::Power(law) => ReachingLaw::<N>::accel(law, i, s, rho, n_gain),
        }
    }
}

/// The file form of [`RateLaw`]: every key of the three laws, each optional, so that a missing
/// `kind` means the constant rate; converting checks that only the chosen law's keys are given.
#[cfg(feature = "serde")]
mod rate_file {
    use super::{BoundaryLayer, ConstantRate, ExponentialRate, PowerRate, RateLaw};
    use core::fmt;
    use serde::{Deserialize, Serialize};

    /// The `kind` values, named like the laws' types.
    #[derive(Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
    pub(super) enum RateKind {
        #[serde(rename = "constant_rate")]
        Constant,
        #[serde(rename = "exponential_rate")]
        Exponential,
        #[serde(rename = "power_rate")]
        Power,
    }

    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub(super) struct RateLawFile {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kind: Option<RateKind>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        eps: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        k: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        delta0: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        alpha: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        power: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        boundary: Option<BoundaryLayer>,
    }

    /// A key that the chosen reaching law does not have.
    pub(super) struct ForeignKey {
        key: &'static str,
        kind: &'static str,
        keys: &'static str,
    }

    impl fmt::Display for ForeignKey {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(
                f,
                "unknown field `{}` for reaching kind \"{}\", expected one of {}",
                self.key, self.kind, self.keys
            )
        }
    }

    impl TryFrom<RateLawFile> for RateLaw {
        type Error = ForeignKey;

        fn try_from(file: RateLawFile) -> Result<Self, ForeignKey> {
            let given = [
                ("eps", file.eps.is_some()),
                ("k", file.k.is_some()),
                ("delta0", file.delta0.is_some()),
                ("alpha", file.alpha.is_some()),
                ("power", file.power.is_some()),
            ];
            let chosen = file.kind.unwrap_or(RateKind::Constant);
            let (kind, own, keys): (_, &[&str], _) = match chosen {
                RateKind::Constant => ("constant_rate", &["eps"], "eps, boundary"),
                RateKind::Exponential => (
                    "exponential_rate",
                    &["eps", "delta0", "alpha", "power"],
                    "eps, delta0, alpha, power, boundary",
                ),
                RateKind::Power => ("power_rate", &["k", "alpha"], "k, alpha, boundary"),
            };
            if let Some(&(key, _)) = given.iter().find(|(k, on)| *on && !own.contains(k)) {
                return Err(ForeignKey { key, kind, keys });
            }
            let boundary = file.boundary.unwrap_or(BoundaryLayer::SIGN);
            Ok(match chosen {
                RateKind::Constant => {
                    let d = ConstantRate::default();
                    RateLaw::Constant(ConstantRate {
                        eps: file.eps.unwrap_or(d.eps),
                        boundary,
                    })
                }
                RateKind::Exponential => {
                    let d = ExponentialRate::default();
                    RateLaw::Exponential(ExponentialRate {
                        eps: file.eps.unwrap_or(d.eps),
                        delta0: file.delta0.unwrap_or(d.delta0),
                        alpha: file.alpha.unwrap_or(d.alpha),
                        power: file.power.unwrap_or(d.power),
                        boundary,
                    })
                }
                RateKind::Power => {
                    let d = PowerRate::default();
                    RateLaw::Power(PowerRate {
                        k: file.k.unwrap_or(d.k),
                        alpha: file.alpha.unwrap_or(d.alpha),
                        boundary,
                    })
                }
            })
        }
    }

    impl From<RateLaw> for RateLawFile {
        fn from(law: RateLaw) -> Self {
            let none = RateLawFile {
                kind: None,
                eps: None,
                k: None,
                delta0: None,
                alpha: None,
                power: None,
                boundary: None,
            };
            match law {
                RateLaw::Constant(c) => RateLawFile {
                    eps: Some(c.eps),
                    boundary: Some(c.boundary),
                    ..none
                },
                RateLaw::Exponential(e) => RateLawFile {
                    kind: Some(RateKind::Exponential),
                    eps: Some(e.eps),
                    delta0: Some(e.delta0),
                    alpha: Some(e.alpha),
                    power: Some(e.power),
                    boundary: Some(e.boundary),
                    ..none
                },
                RateLaw::Power(p) => RateLawFile {
                    kind: Some(RateKind::Power),
                    k: Some(p.k),
                    alpha: Some(p.alpha),
                    boundary: Some(p.boundary),
                    ..none
                },
            }
        }
    }
}

/// Parameters of the super-twisting law (docs/SPEC.md §3, HOSMC).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SuperTwistingParams {
    /// Proportional gain `k1` on `sig(s)^(1/2)` (rad/s² per unit of `|s|^(1/2)`), positive;
    /// docs/SPEC.md 10, typical 2–30.
    pub k1: f64,
    /// Integral gain `k2` (rad/s³), positive; docs/SPEC.md 20, typical 5–100.
    pub k2: f64,
    /// Switching function in place of `sign(s)` (both in `sig(s)^(1/2)` and in `zdot`).
    pub boundary: BoundaryLayer,
}

impl Default for SuperTwistingParams {
    /// `k1 = 10`, `k2 = 20`, pure sign (docs/SPEC.md §3 **\[choice\]**).
    fn default() -> Self {
        Self {
            k1: 10.0,
            k2: 20.0,
            boundary: BoundaryLayer::SIGN,
        }
    }
}

impl SuperTwistingParams {
    /// Checks the parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("reaching");
        c.positive("k1", self.k1)?;
        c.positive("k2", self.k2)?;
        self.boundary.validate("reaching.boundary")
    }
}

/// Super-twisting law (HOSMC, docs/SPEC.md §3): `r = -k1 |s|^(1/2) sw(s) + z`, `zdot = -k2 sw(s)`,
/// `z(0) = 0`, advanced by forward Euler. Ignores `rho` and `n_gain`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuperTwisting<const N: usize> {
    params: SuperTwistingParams,
    z: Vector<N>,
    next: Vector<N>,
}

impl<const N: usize> SuperTwisting<N> {
    /// Validates `params` ([`SuperTwistingParams::validate`]) and starts with `z = 0`.
    pub fn new(params: SuperTwistingParams) -> Result<Self, ConfigError> {
        params.validate()?;
        Ok(Self {
            params,
            z: Vector::zeros(),
            next: Vector::zeros(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SuperTwistingParams {
        &self.params
    }
}

impl<const N: usize> Blank for SuperTwisting<N> {
    const BLANK: Self = Self {
        params: SuperTwistingParams {
            k1: 0.0,
            k2: 0.0,
            boundary: BoundaryLayer::BLANK,
        },
        z: zero_vector(),
        next: zero_vector(),
    };
}

impl<const N: usize> ReachingLaw<N> for SuperTwisting<N> {
    #[inline]
    fn accel(&self, i: usize, s: f64, _rho: f64, _n_gain: f64) -> f64 {
        -self.params.k1 * sqrt(s.abs()) * self.params.boundary.switch(s) + self.z[i]
    }

    fn state(&self) -> Option<Vector<N>> {
        Some(self.z)
    }
}

impl<const N: usize> AdaptivePart<N> for SuperTwisting<N> {
    fn prepare(&mut self, ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        for i in 0..N {
            let z = self.z[i] - ctx.period * self.params.k2 * self.params.boundary.switch(ctx.s[i]);
            if !z.is_finite() {
                return Err(ControlError::NonFiniteOutput {
                    field: "reaching_state",
                    index: i,
                });
            }
            self.next[i] = z;
        }
        Ok(())
    }

    fn commit(&mut self) {
        self.z = self.next;
    }

    fn reset(&mut self) {
        self.z = Vector::zeros();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use spacearm_model::Matrix;

    fn r<L: ReachingLaw<1>>(law: &L, s: f64, rho: f64, n: f64) -> f64 {
        law.accel(0, s, rho, n)
    }

    /// A one-coordinate step in which every signal (the bias too) is `v` and the inertia is `m`.
    fn uniform_context<'a>(v: &'a Vector<1>, m: &'a Matrix<1>, period: f64) -> StepContext<'a, 1> {
        StepContext {
            e: v,
            edot: v,
            s: v,
            ds_dedot: v,
            qdot: v,
            d0: m,
            h0_qdot: v,
            tau: v,
            saturated: &[false; 1],
            period,
        }
    }

    #[test]
    fn boundary_layers_by_hand() {
        assert_eq!(BoundaryLayer::SIGN.switch(-3.0), -1.0);
        assert_eq!(BoundaryLayer::SIGN.switch(0.0), 0.0);
        // sat(0.05 / 0.1) = 0.5; sat(0.3 / 0.1) = 1.
        assert_eq!(BoundaryLayer::sat(0.1).switch(0.05), 0.5);
        assert_eq!(BoundaryLayer::sat(0.1).switch(-0.3), -1.0);
        // tanh(0.1 / 0.2) = tanh(0.5) = 0.46211715726000974.
        assert_relative_eq!(
            BoundaryLayer::tanh(0.2).switch(0.1),
            0.46211715726000974,
            epsilon = 1e-15
        );
        // phi = 0 is pure sign whatever the kind.
        assert_eq!(BoundaryLayer::sat(0.0).switch(1e-9), 1.0);
    }

    #[test]
    fn constant_laws_by_hand() {
        // -(rho + eps) sign(s) - N s with rho = 2, eps = 0.5, N = 20, s = 0.1: -2.5 - 2 = -4.5.
        let cp = ConstantPlusProportional::default();
        assert_relative_eq!(r(&cp, 0.1, 2.0, 20.0), -4.5, epsilon = 1e-15);
        assert_relative_eq!(r(&cp, -0.1, 2.0, 20.0), 4.5, epsilon = 1e-15);
        // Constant rate ignores N: -2.5.
        assert_relative_eq!(
            r(&ConstantRate::default(), 0.1, 2.0, 20.0),
            -2.5,
            epsilon = 1e-15
        );
        // With a sat layer phi = 0.2: -(2.5)(0.5) - 2 = -3.25.
        let cp = ConstantPlusProportional {
            boundary: BoundaryLayer::sat(0.2),
            ..cp
        };
        assert_relative_eq!(r(&cp, 0.1, 2.0, 20.0), -3.25, epsilon = 1e-15);
    }

    #[test]
    fn exponential_and_power_by_hand() {
        // eps = 1, delta0 = 0.5, alpha = ln 2, p = 1, s = 1, rho = 1:
        //   den = 0.5 + 0.5 exp(-ln 2) = 0.75;  r = -2 / 0.75 = -8/3.
        let law = ExponentialRate {
            eps: 1.0,
            delta0: 0.5,
            alpha: core::f64::consts::LN_2,
            power: 1.0,
            boundary: BoundaryLayer::SIGN,
        };
        assert_relative_eq!(r(&law, 1.0, 1.0, 0.0), -8.0 / 3.0, epsilon = 1e-14);
        // At s = 0+ the gain is rho + eps: den = 1.
        assert_relative_eq!(r(&law, 1e-300, 1.0, 0.0), -2.0, epsilon = 1e-14);
        // Power rate k = 3, alpha = 1/2, s = -4, rho = 1: -(4)(2)(-1) = 8.
        let law = PowerRate {
            k: 3.0,
            alpha: 0.5,
            boundary: BoundaryLayer::SIGN,
        };
        assert_relative_eq!(r(&law, -4.0, 1.0, 0.0), 8.0, epsilon = 1e-14);
    }

    #[test]
    fn every_rate_law_scales_with_its_boundary_layer() {
        // Inside a sat layer of phi = 2, at s = 1: sw = 1/2, which a product and a quotient by
        // sw tell apart (with sign(s) = +-1 they agree).
        let half = BoundaryLayer::sat(2.0);
        // Exponential: eps = 1, delta0 = 0.5, alpha = ln 2, p = 1, rho = 1: den = 0.75 as above;
        // r = -(2 / 0.75) (1/2) = -4/3.
        let law = ExponentialRate {
            eps: 1.0,
            delta0: 0.5,
            alpha: core::f64::consts::LN_2,
            power: 1.0,
            boundary: half,
        };
        assert_relative_eq!(r(&law, 1.0, 1.0, 0.0), -4.0 / 3.0, epsilon = 1e-14);
        // Power: k = 3, alpha = 1/2, rho = 1: -(4)(1)(1/2) = -2.
        let law = PowerRate {
            k: 3.0,
            alpha: 0.5,
            boundary: half,
        };
        assert_relative_eq!(r(&law, 1.0, 1.0, 0.0), -2.0, epsilon = 1e-14);
        // Super-twisting, z = 0: -10 (1) (1/2) = -5.
        let law = SuperTwisting::<1>::new(SuperTwistingParams {
            boundary: half,
            ..SuperTwistingParams::default()
        })
        .unwrap();
        assert_relative_eq!(law.accel(0, 1.0, 0.0, 0.0), -5.0, epsilon = 1e-14);
        assert_eq!(law.params().boundary, half);
        assert_eq!(law.params().k1, 10.0);
        // Its integral too: z = 0 - Tc k2 sw(s) = -0.01 (20) (1/2) = -0.1.
        let mut law = law;
        let (v, m) = (Vector::<1>::new(1.0), Matrix::<1>::identity());
        law.prepare(&uniform_context(&v, &m, 0.01)).unwrap();
        law.commit();
        assert_relative_eq!(law.state().unwrap()[0], -0.1, epsilon = 1e-15);
    }

    #[test]
    fn super_twisting_by_hand() {
        // k1 = 10, k2 = 20: at s = 4, z = 0: r = -10 * 2 = -20; after Tc = 0.01, z = -0.2.
        let mut law = SuperTwisting::<1>::new(SuperTwistingParams::default()).unwrap();
        assert_relative_eq!(law.accel(0, 4.0, 0.0, 0.0), -20.0, epsilon = 1e-14);
        let (v, m) = (Vector::<1>::new(4.0), Matrix::<1>::identity());
        law.prepare(&uniform_context(&v, &m, 0.01)).unwrap();
        assert_eq!(
            law.state().unwrap()[0],
            0.0,
            "prepare must not change the state"
        );
        law.commit();
        assert_relative_eq!(law.state().unwrap()[0], -0.2, epsilon = 1e-15);
        assert_relative_eq!(law.accel(0, 4.0, 0.0, 0.0), -20.2, epsilon = 1e-14);
        law.reset();
        assert_eq!(law.state().unwrap()[0], 0.0);
    }
}
