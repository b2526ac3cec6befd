//! The pieces a sliding-mode controller composes besides its surface and reaching law
//! (docs/SPEC.md §3): an uncertainty bound `rho`, a proportional gain `N`, and a disturbance observer.
//!
//! Each comes fixed, adaptive, or absent:
//!
//! | slot | absent | fixed | adaptive |
//! |---|---|---|---|
//! | [`UncertaintyBound`] `rho` | [`NoBound`] | [`StateBound`] `a0 + a1 abs(e) + a2 abs(edot)` | [`crate::WaveletNetwork`], [`crate::RbfNetwork`] |
//! | [`GainSource`] `N` | [`NoGain`] | [`FixedGain`] | [`AdaptiveGain`] `N_hat` |
//! | [`DisturbanceObserver`] `Gamma_hat` | [`NoObserver`] | | [`LumpedObserver`] |
//!
//! Each slot's trait builds on [`AdaptivePart`], the two-phase step every adaptive piece follows.

use crate::adaptive::{AdaptivePart, StepContext};
use crate::blank::{Blank, zero_vector};
use crate::error::{Check, ConfigError};
use crate::fixed_list::PerCoordinate;
use crate::interface::ControlError;
use crate::network::{NetworkParams, bounds, resolve_within};
use spacearm_model::{Vector, solve_spd};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// An absent piece of a slot: a unit struct that adapts nothing and is zero in every coordinate
/// (`$method` returns 0), with its constant blank.
macro_rules! absent_piece {
    ($(#[$doc:meta])* $name:ident, $slot:ident, fn $method:ident($($params:tt)*)) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Default)]
        pub struct $name;

        impl<const N: usize> AdaptivePart<N> for $name {}

        impl<const N: usize> $slot<N> for $name {
            #[inline]
            fn $method($($params)*) -> f64 {
                0.0
            }
        }

        impl Blank for $name {
            const BLANK: Self = $name;
        }
    };
}

/// A source of the uncertainty bound `rho_i` (rad/s²) added to the switching gain; its
/// [`AdaptivePart::reports`] tells whether `rho` is recorded ([`crate::Signals::rho_hat`]).
pub trait UncertaintyBound<const N: usize>: AdaptivePart<N> {
    /// `rho_i` for coordinate `i` at error `e` (rad), rate `edot` (rad/s), sliding variable `s`.
    /// May remember what it needs for the next adaptive step.
    fn bound(&mut self, i: usize, e: f64, edot: f64, s: f64) -> f64;

    /// Per-coordinate norm of the adaptive weights, if any.
    fn weight_norms(&self) -> Option<Vector<N>> {
        None
    }
}

absent_piece!(
    /// No uncertainty bound: `rho = 0` (HOSMC, NFTSMC-DO).
    NoBound, UncertaintyBound, fn bound(&mut self, _i: usize, _e: f64, _edot: f64, _s: f64)
);

/// The state-dependent bound of Assumption 2, `rho = a0 + a1 |e| + a2 |edot|` elementwise
/// (docs/SPEC.md §3 **\[choice\]**), in rad/s².
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct StateBound {
    /// Constant part `a0` (rad/s²), non-negative; paper 1.
    pub a0: f64,
    /// Gain `a1` on `|e|` (1/s²), non-negative; paper 2.2.
    pub a1: f64,
    /// Gain `a2` on `|edot|` (1/s), non-negative; paper 2.8.
    pub a2: f64,
}

impl Default for StateBound {
    /// The paper's `a = (1, 2.2, 2.8)`.
    fn default() -> Self {
        Self {
            a0: 1.0,
            a1: 2.2,
            a2: 2.8,
        }
    }
}

impl StateBound {
    /// Checks the parameters (paths under `bound`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("bound");
        c.non_negative("a0", self.a0)?;
        c.non_negative("a1", self.a1)?;
        c.non_negative("a2", self.a2)
    }
}

impl<const N: usize> AdaptivePart<N> for StateBound {
    fn reports(&self) -> bool {
        true
    }
}

impl<const N: usize> UncertaintyBound<N> for StateBound {
    #[inline]
    fn bound(&mut self, _i: usize, e: f64, edot: f64, _s: f64) -> f64 {
        self.a0 + self.a1 * e.abs() + self.a2 * edot.abs()
    }
}

/// A source of the proportional reaching gain `N_i` (per unit of `s` per s², for NFTSM 1/s²);
/// its [`AdaptivePart::reports`] tells whether `N` is recorded ([`crate::Signals::n_hat`]).
pub trait GainSource<const N: usize>: AdaptivePart<N> {
    /// `N_i` for coordinate `i`.
    fn gain(&self, i: usize) -> f64;
}

absent_piece!(
    /// No proportional gain: `N = 0`.
    NoGain, GainSource, fn gain(&self, _i: usize)
);

/// A fixed proportional gain per coordinate (the paper's `N = 20`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedGain<const N: usize>(pub [f64; N]);

impl<const N: usize> FixedGain<N> {
    /// Checks the gain at `section.field` (finite and non-negative) and resolves it for `N`
    /// coordinates.
    pub fn new(
        values: &PerCoordinate, section: &'static str, field: &'static str,
    ) -> Result<Self, ConfigError> {
        values.check_each(section, field, false)?;
        Ok(Self(values.resolve::<N>(section, field)?))
    }
}

impl<const N: usize> AdaptivePart<N> for FixedGain<N> {
    fn reports(&self) -> bool {
        true
    }
}

impl<const N: usize> GainSource<N> for FixedGain<N> {
    #[inline]
    fn gain(&self, i: usize) -> f64 {
        self.0[i]
    }
}

/// The paper's adaptive compensation gain (eq. 23):
/// `d/dt N_hat_i = nN ds_dedot_i s_i^2 [- sigma_N (N_hat_i - N_hat_i(0))]`, forward Euler, then
/// projection onto `[n_hat_min, n_hat_max]`. For NFTSM, `ds_dedot = b2 g2 |edot|^(g2-1)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveGain<const N: usize> {
    initial: [f64; N],
    rate: f64,
    leakage: f64,
    min: f64,
    max: f64,
    freeze_when_saturated: bool,
    value: Vector<N>,
    next: Vector<N>,
}

impl<const N: usize> AdaptiveGain<N> {
    /// Validates a network table ([`NetworkParams::validate`], paths under `section`) and
    /// builds the gain from its `n_*` fields for `N` coordinates.
    pub fn from_network_params(
        params: &NetworkParams, section: &'static str,
    ) -> Result<Self, ConfigError> {
        params.validate(section)?;
        let (min, max) = bounds(params.n_hat_min, params.n_hat_max);
        let initial = resolve_within::<N>(
            &params.n_hat_initial,
            section,
            "n_hat_initial",
            ("n_hat_min", min),
            ("n_hat_max", max),
        )?;
        Ok(Self {
            initial,
            rate: params.n_learning_rate,
            leakage: params.n_leakage,
            min,
            max,
            freeze_when_saturated: params.freeze_when_saturated,
            value: Vector::from(initial),
            next: Vector::from(initial),
        })
    }

    /// The current `N_hat` (1/s² for NFTSM).
    pub fn value(&self) -> &Vector<N> {
        &self.value
    }
}

impl<const N: usize> Blank for AdaptiveGain<N> {
    const BLANK: Self = Self {
        initial: [0.0; N],
        rate: 0.0,
        leakage: 0.0,
        min: 0.0,
        max: 0.0,
        freeze_when_saturated: false,
        value: zero_vector(),
        next: zero_vector(),
    };
}

impl<const N: usize> GainSource<N> for AdaptiveGain<N> {
    #[inline]
    fn gain(&self, i: usize) -> f64 {
        self.value[i]
    }
}

/// `v` when finite, else the error naming `field[index]`.
fn finite_output(field: &'static str, index: usize, v: f64) -> Result<f64, ControlError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ControlError::NonFiniteOutput { field, index })
    }
}

impl<const N: usize> AdaptivePart<N> for AdaptiveGain<N> {
    fn prepare(&mut self, ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        for i in 0..N {
            let n = self.value[i];
            if self.freeze_when_saturated && ctx.saturated[i] {
                self.next[i] = n;
                continue;
            }
            let s = ctx.s[i];
            let rate = self.rate * ctx.ds_dedot[i] * s * s - self.leakage * (n - self.initial[i]);
            let v = (n + ctx.period * rate).clamp(self.min, self.max);
            self.next[i] = finite_output("n_hat", i, v)?;
        }
        Ok(())
    }

    fn commit(&mut self) {
        self.value = self.next;
    }

    fn reset(&mut self) {
        self.value = Vector::from(self.initial);
    }

    fn reports(&self) -> bool {
        true
    }
}

/// A disturbance observer: an estimate `Gamma_hat_i` (rad/s²) of the lumped uncertainty that the
/// controller subtracts from its acceleration demand; its [`AdaptivePart::reports`] tells
/// whether the observer exists ([`crate::Signals::disturbance_estimate`]).
pub trait DisturbanceObserver<const N: usize>: AdaptivePart<N> {
    /// `Gamma_hat_i` at the current sample, given the measured rate `qdot_i` (rad/s).
    fn estimate(&self, i: usize, qdot_i: f64) -> f64;
}

absent_piece!(
    /// No observer: `Gamma_hat = 0`.
    NoObserver, DisturbanceObserver, fn estimate(&self, _i: usize, _qdot_i: f64)
);

/// Parameters of the lumped-uncertainty observer (docs/SPEC.md §3, NFTSMC-DO; the `observer` table).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ObserverParams {
    /// Observer gain `L` (1/s, the diagonal of `L`): one value or one per coordinate, positive;
    /// docs/SPEC.md 50. The estimate follows `Gamma` with time constant `1/L`; keep `L Tc << 1`.
    pub gain: PerCoordinate,
}

impl Default for ObserverParams {
    /// `L = 50 I` (docs/SPEC.md §3 **\[choice\]**).
    fn default() -> Self {
        Self {
            gain: PerCoordinate::splat(50.0),
        }
    }
}

impl ObserverParams {
    /// Checks the parameters (paths under `observer`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.gain.check_each("observer", "gain", true)
    }
}

/// The lumped-uncertainty observer (Chen et al. 2000 form, docs/SPEC.md §3), in acceleration units:
///
/// ```text
/// Gamma_hat = z + L qdot,    zdot = -L z - L (D0^-1 (tau - H0 qdot) + L qdot)
/// ```
///
/// so that `d/dt Gamma_hat = L (Gamma - Gamma_hat)` for `qddot = D0^-1 (tau - H0 qdot) + Gamma`.
/// `Gamma_hat(0) = 0`, i.e. `z` starts at `-L qdot` of the first sample. `tau` is the applied
/// (possibly clipped) torque; `D0^-1` is applied by an `LDLᵀ` solve
/// ([`spacearm_model::solve_spd`]), never an inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LumpedObserver<const N: usize> {
    gain: [f64; N],
    z: Vector<N>,
    next: Vector<N>,
    started: bool,
}

impl<const N: usize> LumpedObserver<N> {
    /// Validates `params` ([`ObserverParams::validate`]) and resolves them for `N` coordinates.
    pub fn new(params: &ObserverParams) -> Result<Self, ConfigError> {
        params.validate()?;
        Ok(Self {
            gain: params.gain.resolve::<N>("observer", "gain")?,
            z: Vector::zeros(),
            next: Vector::zeros(),
            started: false,
        })
    }
}

impl<const N: usize> Blank for LumpedObserver<N> {
    const BLANK: Self = Self {
        gain: [0.0; N],
        z: zero_vector(),
        next: zero_vector(),
        started: false,
    };
}

impl<const N: usize> DisturbanceObserver<N> for LumpedObserver<N> {
    #[inline]
    fn estimate(&self, i: usize, qdot_i: f64) -> f64 {
        if self.started {
            self.z[i] + self.gain[i] * qdot_i
        } else {
            0.0
        }
    }
}

impl<const N: usize> AdaptivePart<N> for LumpedObserver<N> {
    fn prepare(&mut self, ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        // a_nom = D0^-1 (tau - H0 qdot)
        let mut a_nom = ctx.tau - ctx.h0_qdot;
        solve_spd(ctx.d0, &mut a_nom).map_err(|_| ControlError::NominalNotPositiveDefinite)?;
        for i in 0..N {
            let l = self.gain[i];
            let qd = ctx.qdot[i];
            let z = if self.started { self.z[i] } else { -l * qd };
            let v = z + ctx.period * (-l * z - l * (a_nom[i] + l * qd));
            self.next[i] = finite_output("observer", i, v)?;
        }
        Ok(())
    }

    fn commit(&mut self) {
        self.z = self.next;
        self.started = true;
    }

    fn reset(&mut self) {
        self.z = Vector::zeros();
        self.started = false;
    }

    fn reports(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use spacearm_model::Matrix;

    #[test]
    fn state_bound_by_hand() {
        // 1 + 2.2 * 0.5 + 2.8 * 2 = 1 + 1.1 + 5.6 = 7.7
        let mut b = StateBound::default();
        assert_relative_eq!(
            UncertaintyBound::<1>::bound(&mut b, 0, -0.5, 2.0, 9.0),
            7.7,
            epsilon = 1e-14
        );
    }

    #[test]
    fn adaptive_gain_step_by_hand() {
        // N_hat = 20, nN = 0.01, ds_dedot = 5/3, s = 3, Tc = 0.1:
        //   N_hat+ = 20 + 0.1 * 0.01 * (5/3) * 9 = 20.015
        let mut g =
            AdaptiveGain::<1>::from_network_params(&NetworkParams::default(), "wnn").unwrap();
        let (s, b, z) = (
            Vector::<1>::new(3.0),
            Vector::<1>::new(5.0 / 3.0),
            Vector::<1>::zeros(),
        );
        let m = Matrix::<1>::identity();
        let ctx = StepContext {
            e: &z,
            edot: &z,
            s: &s,
            ds_dedot: &b,
            qdot: &z,
            d0: &m,
            h0_qdot: &z,
            tau: &z,
            saturated: &[false; 1],
            period: 0.1,
        };
        g.prepare(&ctx).unwrap();
        assert_eq!(g.gain(0), 20.0);
        g.commit();
        assert_relative_eq!(g.gain(0), 20.015, epsilon = 1e-13);
        g.reset();
        assert_eq!(g.gain(0), 20.0);
    }

    #[test]
    fn observer_tracks_a_constant_uncertainty() {
        // One coordinate, D0 = 2, H0 = 0, tau = 4 so D0^-1 tau = 2, and the true acceleration is
        // 2 + Gamma with Gamma = 0.7. Integrating qdot exactly between samples, Gamma_hat obeys
        // (Euler) Gamma_hat+ = Gamma_hat + L Tc (Gamma - Gamma_hat): after k steps the error is
        // 0.7 (1 - L Tc)^k.
        let mut obs = LumpedObserver::<1>::new(&ObserverParams::default()).unwrap();
        let (d0, h0_qdot) = (Matrix::<1>::new(2.0), Vector::<1>::zeros());
        let tau = Vector::<1>::new(4.0);
        let tc = 1e-3;
        let mut qdot = 0.1;
        let zero = Vector::<1>::zeros();
        for _ in 0..100 {
            let q = Vector::<1>::new(qdot);
            let ctx = StepContext {
                e: &zero,
                edot: &zero,
                s: &zero,
                ds_dedot: &zero,
                qdot: &q,
                d0: &d0,
                h0_qdot: &h0_qdot,
                tau: &tau,
                saturated: &[false; 1],
                period: tc,
            };
            obs.prepare(&ctx).unwrap();
            obs.commit();
            qdot += tc * (2.0 + 0.7);
        }
        let expected = 0.7 * (1.0 - (1.0 - 50.0 * tc).powi(100));
        assert_relative_eq!(obs.estimate(0, qdot), expected, epsilon = 1e-12);
    }
}
