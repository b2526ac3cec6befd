//! The named controllers of SPEC §3, each a composition of the pieces, and [`AnyController`],
//! which builds any of them from a [`ControllerConfig`] at run time.
//!
//! | kind | surface | reaching law | `rho` | `N` | observer |
//! |---|---|---|---|---|---|
//! | `nftsmc` | [`Nftsm`] | [`ConstantPlusProportional`] | [`StateBound`] | [`FixedGain`] | – |
//! | `nftsmc_wnn` | [`Nftsm`] | [`ConstantPlusProportional`] | [`WaveletNetwork`] | [`AdaptiveGain`] | – |
//! | `nftsmc_rbf` | [`Nftsm`] | [`ConstantPlusProportional`] | [`RbfNetwork`] | [`AdaptiveGain`] | – |
//! | `nftsmc_do` | [`Nftsm`] | [`ConstantPlusProportional`] | – | [`FixedGain`] | [`LumpedObserver`] |
//! | `hosmc` | [`Nftsm`] | [`SuperTwisting`] | – | – | – |
//! | `tsmc` | [`Tsm`] | [`ConstantRate`] | [`StateBound`] | – | – |
//! | `fast_tsmc` | [`FastTsm`] | [`ConstantRate`] | [`StateBound`] | – | – |
//! | `nonsingular_tsmc` | [`Ntsm`] | [`ConstantRate`] | [`StateBound`] | – | – |
//! | `computed_torque_pd` | [`ComputedTorquePd`] (no surface) | | | | |

use crate::config::{
    ControllerConfig, FastTsmcConfig, HosmcConfig, NftsmcConfig, NftsmcDoConfig, NftsmcRbfConfig,
    NftsmcWnnConfig, NonsingularTsmcConfig, TsmcConfig, resolve_limit,
};
use crate::error::ConfigError;
use crate::estimator::{
    AdaptiveGain, FixedGain, LumpedObserver, NoBound, NoGain, NoObserver, StateBound,
};
use crate::interface::{ControlError, ControlInput, Controller, Signals};
use crate::network::{RbfNetwork, WaveletNetwork};
use crate::pd::ComputedTorquePd;
use crate::reaching::{ConstantPlusProportional, ConstantRate, SuperTwisting};
use crate::sliding_mode::SlidingModeController;
use crate::surface::{FastTsm, Nftsm, Ntsm, Tsm};
use spacearm_model::{Dynamics, Vector};

/// Model-based NFTSMC (paper eq. 22): `-(rho + eps) sign(s) - N s` on the NFTSM surface with
/// `rho = a0 + a1 |e| + a2 |edot|`.
pub type Nftsmc<const N: usize> =
    SlidingModeController<N, Nftsm, ConstantPlusProportional, StateBound, FixedGain<N>, NoObserver>;

/// The paper's proposed NFTSMC-WNN (eq. 24): `rho_hat` from a Mexican-hat wavelet network and an
/// adaptive `N_hat` (eq. 23).
pub type NftsmcWnn<const N: usize> = SlidingModeController<
    N,
    Nftsm,
    ConstantPlusProportional,
    WaveletNetwork<N>,
    AdaptiveGain<N>,
    NoObserver,
>;

/// NFTSMC-RBF (Case 4): NFTSMC-WNN with a Gaussian RBF network.
pub type NftsmcRbf<const N: usize> = SlidingModeController<
    N,
    Nftsm,
    ConstantPlusProportional,
    RbfNetwork<N>,
    AdaptiveGain<N>,
    NoObserver,
>;

/// NFTSMC-DO (Case 4): the observer estimate `Gamma_hat` replaces `rho`:
/// `tau = D0 [v_eq - Gamma_hat - eps sign(s) - N s] + H0 qdot`.
pub type NftsmcDo<const N: usize> = SlidingModeController<
    N,
    Nftsm,
    ConstantPlusProportional,
    NoBound,
    FixedGain<N>,
    LumpedObserver<N>,
>;

/// HOSMC (Case 1, Fig. 6): super-twisting on the NFTSM surface.
pub type Hosmc<const N: usize> =
    SlidingModeController<N, Nftsm, SuperTwisting<N>, NoBound, NoGain, NoObserver>;

/// Classic TSMC: `s = edot + beta sig(e)^(q/p)`, `-(rho + eps) sign(s)`, singular term guarded.
pub type Tsmc<const N: usize> =
    SlidingModeController<N, Tsm, ConstantRate, StateBound, NoGain, NoObserver>;

/// Fast TSMC: `s = edot + alpha e + beta sig(e)^(q/p)`, `-(rho + eps) sign(s)`, guarded.
pub type FastTsmc<const N: usize> =
    SlidingModeController<N, FastTsm, ConstantRate, StateBound, NoGain, NoObserver>;

/// Nonsingular TSMC (Feng–Yu–Man), Case 1's "TSMC": `s = e + (1/beta) sig(edot)^(p/q)`,
/// `-(rho + eps) sign(s)`.
pub type NonsingularTsmc<const N: usize> =
    SlidingModeController<N, Ntsm, ConstantRate, StateBound, NoGain, NoObserver>;

impl<const N: usize> Nftsmc<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &NftsmcConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "nftsmc",
            c.surface,
            c.reaching.law(),
            c.bound,
            FixedGain::new(&c.reaching.n_gain, "reaching", "n_gain")?,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> NftsmcWnn<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &NftsmcWnnConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "nftsmc_wnn",
            c.surface,
            c.reaching,
            WaveletNetwork::new(&c.wnn, "wnn")?,
            AdaptiveGain::from_network_params(&c.wnn, "wnn")?,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> NftsmcRbf<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &NftsmcRbfConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "nftsmc_rbf",
            c.surface,
            c.reaching,
            RbfNetwork::new(&c.rbf, "rbf")?,
            AdaptiveGain::from_network_params(&c.rbf, "rbf")?,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> NftsmcDo<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &NftsmcDoConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "nftsmc_do",
            c.surface,
            c.reaching.law(),
            NoBound,
            FixedGain::new(&c.reaching.n_gain, "reaching", "n_gain")?,
            LumpedObserver::new(&c.observer)?,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> Hosmc<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &HosmcConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "hosmc",
            c.surface,
            SuperTwisting::new(c.reaching)?,
            NoBound,
            NoGain,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> Tsmc<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &TsmcConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "tsmc",
            c.surface,
            c.reaching,
            c.bound,
            NoGain,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> FastTsmc<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &FastTsmcConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "fast_tsmc",
            c.surface,
            c.reaching,
            c.bound,
            NoGain,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

impl<const N: usize> NonsingularTsmc<N> {
    /// Builds the controller from its configuration (validated; robot size checked).
    pub fn from_config(c: &NonsingularTsmcConfig) -> Result<Self, ConfigError> {
        c.validate()?;
        Ok(Self::from_parts(
            "nonsingular_tsmc",
            c.surface,
            c.reaching,
            c.bound,
            NoGain,
            NoObserver,
            resolve_limit(&c.torque_limit)?,
        ))
    }
}

/// Any of the named controllers, chosen at run time from a [`ControllerConfig`]; no `Box`, no
/// allocation. Its size is that of the largest variant (the network controllers hold
/// `2 × N × 125` weights).
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // no allocation by design: the network weights live inline
pub enum AnyController<const N: usize> {
    /// Model-based NFTSMC.
    Nftsmc(Nftsmc<N>),
    /// NFTSMC-WNN, the paper's proposed controller.
    NftsmcWnn(NftsmcWnn<N>),
    /// NFTSMC-RBF.
    NftsmcRbf(NftsmcRbf<N>),
    /// NFTSMC-DO.
    NftsmcDo(NftsmcDo<N>),
    /// HOSMC (super-twisting).
    Hosmc(Hosmc<N>),
    /// Classic TSMC.
    Tsmc(Tsmc<N>),
    /// Fast TSMC.
    FastTsmc(FastTsmc<N>),
    /// Nonsingular TSMC.
    NonsingularTsmc(NonsingularTsmc<N>),
    /// Computed-torque PD.
    ComputedTorquePd(ComputedTorquePd<N>),
}

macro_rules! each {
    ($self:expr, $c:ident => $body:expr) => {
        match $self {
            AnyController::Nftsmc($c) => $body,
            AnyController::NftsmcWnn($c) => $body,
            AnyController::NftsmcRbf($c) => $body,
            AnyController::NftsmcDo($c) => $body,
            AnyController::Hosmc($c) => $body,
            AnyController::Tsmc($c) => $body,
            AnyController::FastTsmc($c) => $body,
            AnyController::NonsingularTsmc($c) => $body,
            AnyController::ComputedTorquePd($c) => $body,
        }
    };
}

impl<const N: usize> AnyController<N> {
    /// Validates `config` (paths relative to the controller's table), resolves its per-coordinate
    /// values for `N` coordinates, and builds the controller.
    pub fn new(config: &ControllerConfig) -> Result<Self, ConfigError> {
        Ok(match config {
            ControllerConfig::Nftsmc(c) => AnyController::Nftsmc(Nftsmc::from_config(c)?),
            ControllerConfig::NftsmcWnn(c) => AnyController::NftsmcWnn(NftsmcWnn::from_config(c)?),
            ControllerConfig::NftsmcRbf(c) => AnyController::NftsmcRbf(NftsmcRbf::from_config(c)?),
            ControllerConfig::NftsmcDo(c) => AnyController::NftsmcDo(NftsmcDo::from_config(c)?),
            ControllerConfig::Hosmc(c) => AnyController::Hosmc(Hosmc::from_config(c)?),
            ControllerConfig::Tsmc(c) => AnyController::Tsmc(Tsmc::from_config(c)?),
            ControllerConfig::FastTsmc(c) => AnyController::FastTsmc(FastTsmc::from_config(c)?),
            ControllerConfig::NonsingularTsmc(c) => {
                AnyController::NonsingularTsmc(NonsingularTsmc::from_config(c)?)
            }
            ControllerConfig::ComputedTorquePd(c) => {
                c.validate()?;
                AnyController::ComputedTorquePd(ComputedTorquePd::new(
                    &c.gains,
                    resolve_limit(&c.torque_limit)?,
                )?)
            }
        })
    }

    /// The controller's kind, e.g. `"nftsmc_wnn"` (the scenario-file `kind`).
    pub fn kind(&self) -> &'static str {
        each!(self, c => c.name())
    }
}

impl<const N: usize> Controller<N> for AnyController<N> {
    #[inline]
    fn update(
        &mut self,
        input: &ControlInput<N>,
        nominal: &dyn Dynamics<N>,
        period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        each!(self, c => c.update(input, nominal, period, tau))
    }

    fn signals(&self) -> Signals<N> {
        each!(self, c => c.signals())
    }

    fn reset(&mut self) {
        each!(self, c => c.reset())
    }
}
