//! The named controllers of docs/SPEC.md §3, each a composition of the pieces, and how each kind's
//! configuration builds its controller ([`BuildController`]; the registry lists the kinds).
//!
//! | kind | surface | reaching law | `rho` | `N` | observer |
//! |---|---|---|---|---|---|
//! | `nftsmc` | [`Nftsm`] | [`ConstantPlusProportional`] | [`StateBound`] | [`FixedGain`] | – |
//! | `nftsmc_wnn` | [`Nftsm`] | [`ConstantPlusProportional`] | [`WaveletNetwork`] | [`AdaptiveGain`] | – |
//! | `nftsmc_rbf` | [`Nftsm`] | [`ConstantPlusProportional`] | [`RbfNetwork`] | [`AdaptiveGain`] | – |
//! | `nftsmc_do` | [`Nftsm`] | [`ConstantPlusProportional`] | – | [`FixedGain`] | [`LumpedObserver`] |
//! | `hosmc` | [`Nftsm`] | [`SuperTwisting`] | – | – | – |
//! | `tsmc` | [`FastTsm`] with `alpha = 0` ([`crate::Tsm`]) | [`RateLaw`] | [`StateBound`] | – | – |
//! | `fast_tsmc` | [`FastTsm`] | [`RateLaw`] | [`StateBound`] | – | – |
//! | `nonsingular_tsmc` | [`Ntsm`] | [`RateLaw`] | [`StateBound`] | – | – |
//! | `computed_torque_pd` | [`ComputedTorquePd`] (no surface) | | | | |
//! | `open_loop` | [`crate::OpenLoop`] (no feedback) | | | | |

use crate::config::{
    ComputedTorquePdConfig, FastTsmcConfig, HosmcConfig, NftsmcConfig, NftsmcDoConfig,
    NftsmcRbfConfig, NftsmcWnnConfig, NonsingularTsmcConfig, TsmcConfig, resolve_limit,
};
use crate::error::ConfigError;
use crate::estimator::{
    AdaptiveGain, FixedGain, LumpedObserver, NoBound, NoGain, NoObserver, StateBound,
};
use crate::fixed_list::PerCoordinate;
use crate::network::{
    NetworkParams, NetworkSetup, ProductNetwork, RbfNetwork, Wavelet, WaveletNetwork,
};
use crate::pd::ComputedTorquePd;
use crate::reaching::{ConstantPlusProportional, RateLaw, SuperTwisting};
use crate::registry::BuildController;
use crate::sliding_mode::SlidingModeController;
use crate::surface::{FastTsm, Nftsm, Ntsm, Surface};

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

/// Fast TSMC: `s = edot + alpha e + beta sig(e)^(q/p)`, `-(rho + eps) sign(s)` (or another
/// [`RateLaw`]), singular term guarded.
pub type FastTsmc<const N: usize> =
    SlidingModeController<N, FastTsm, RateLaw, StateBound, NoGain, NoObserver>;

/// Classic TSMC: `s = edot + beta sig(e)^(q/p)`, `-(rho + eps) sign(s)`, singular term guarded:
/// the [`FastTsmc`] with `alpha = 0` (built from a [`crate::Tsm`]).
pub type Tsmc<const N: usize> = FastTsmc<N>;

/// Nonsingular TSMC (Feng–Yu–Man), Case 1's "TSMC": `s = e + (1/beta) sig(edot)^(p/q)`,
/// `-(rho + eps) sign(s)`.
pub type NonsingularTsmc<const N: usize> =
    SlidingModeController<N, Ntsm, RateLaw, StateBound, NoGain, NoObserver>;

impl<const N: usize> BuildController<N> for NftsmcConfig {
    type Controller = Nftsmc<N>;

    fn build_valid_into(&self, slot: &mut Nftsmc<N>) -> Result<(), ConfigError> {
        let n_gain = FixedGain::new(&self.reaching.n_gain, "reaching", "n_gain")?;
        let limit = resolve_limit(&self.torque_limit)?;
        let (surface, reaching) = (self.surface, self.reaching.law());
        slot.compose(surface, reaching, self.bound, n_gain, NoObserver, limit);
        Ok(())
    }
}

impl<const N: usize> BuildController<N> for NftsmcWnnConfig {
    type Controller = NftsmcWnn<N>;

    fn build_valid_into(&self, slot: &mut NftsmcWnn<N>) -> Result<(), ConfigError> {
        network_controller(
            slot,
            self.surface,
            self.reaching,
            &self.wnn,
            "wnn",
            &self.torque_limit,
        )
    }
}

impl<const N: usize> BuildController<N> for NftsmcRbfConfig {
    type Controller = NftsmcRbf<N>;

    fn build_valid_into(&self, slot: &mut NftsmcRbf<N>) -> Result<(), ConfigError> {
        network_controller(
            slot,
            self.surface,
            self.reaching,
            &self.rbf,
            "rbf",
            &self.torque_limit,
        )
    }
}

/// The network controllers' composition, built in place: the network's setup, the adaptive gain
/// and the torque limit are checked (in this order) before anything is written, then the
/// network is built in its slot element by element.
fn network_controller<const N: usize, F: Wavelet>(
    slot: &mut SlidingModeController<
        N,
        Nftsm,
        ConstantPlusProportional,
        ProductNetwork<N, F>,
        AdaptiveGain<N>,
        NoObserver,
    >,
    surface: Nftsm, reaching: ConstantPlusProportional, params: &NetworkParams,
    section: &'static str, torque_limit: &Option<PerCoordinate>,
) -> Result<(), ConfigError> {
    let network = NetworkSetup::<N>::new::<F>(params, section)?;
    let gain = AdaptiveGain::from_network_params(params, section)?;
    let limit = resolve_limit(torque_limit)?;
    slot.compose(surface, reaching, network, gain, NoObserver, limit);
    Ok(())
}

impl<const N: usize> BuildController<N> for NftsmcDoConfig {
    type Controller = NftsmcDo<N>;

    fn build_valid_into(&self, slot: &mut NftsmcDo<N>) -> Result<(), ConfigError> {
        let n_gain = FixedGain::new(&self.reaching.n_gain, "reaching", "n_gain")?;
        let observer = LumpedObserver::new(&self.observer)?;
        let limit = resolve_limit(&self.torque_limit)?;
        let (surface, reaching) = (self.surface, self.reaching.law());
        slot.compose(surface, reaching, NoBound, n_gain, observer, limit);
        Ok(())
    }
}

impl<const N: usize> BuildController<N> for HosmcConfig {
    type Controller = Hosmc<N>;

    fn build_valid_into(&self, slot: &mut Hosmc<N>) -> Result<(), ConfigError> {
        let reaching = SuperTwisting::new(self.reaching)?;
        let limit = resolve_limit(&self.torque_limit)?;
        slot.compose(self.surface, reaching, NoBound, NoGain, NoObserver, limit);
        Ok(())
    }
}

/// The TSMC family's composition, built in place: a surface with a rate law and a state bound,
/// no gain, no observer (the classic TSMC's surface converts into the fast one's).
fn terminal<const N: usize, S: Surface>(
    slot: &mut SlidingModeController<N, S, RateLaw, StateBound, NoGain, NoObserver>,
    surface: impl Into<S>, reaching: RateLaw, bound: StateBound,
    torque_limit: &Option<PerCoordinate>,
) -> Result<(), ConfigError> {
    let limit = resolve_limit(torque_limit)?;
    slot.compose(surface.into(), reaching, bound, NoGain, NoObserver, limit);
    Ok(())
}

/// Each TSMC-family kind's builder: its configuration's surface, rate law, bound and torque
/// limit composed by [`terminal`].
macro_rules! terminal_builders {
    ($($config:ty => $controller:ident),+ $(,)?) => {$(
        impl<const N: usize> BuildController<N> for $config {
            type Controller = $controller<N>;

            fn build_valid_into(&self, slot: &mut $controller<N>) -> Result<(), ConfigError> {
                terminal(slot, self.surface, self.reaching, self.bound, &self.torque_limit)
            }
        }
    )+};
}

terminal_builders!(
    TsmcConfig => Tsmc,
    FastTsmcConfig => FastTsmc,
    NonsingularTsmcConfig => NonsingularTsmc,
);

impl<const N: usize> BuildController<N> for ComputedTorquePdConfig {
    type Controller = ComputedTorquePd<N>;

    fn build_valid_into(&self, slot: &mut ComputedTorquePd<N>) -> Result<(), ConfigError> {
        *slot = ComputedTorquePd::new(&self.gains, resolve_limit(&self.torque_limit)?)?;
        Ok(())
    }
}
