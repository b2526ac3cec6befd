//! # spacearm-control
//!
//! Sliding-mode controllers for free-floating space robots and the estimators that learn their
//! uncertainty bounds (docs/SPEC.md §3): the paper's NFTSMC with a wavelet network, its RBF and
//! disturbance-observer variants, HOSMC, the TSMC family, a computed-torque PD baseline and an
//! open-loop torque source.
//!
//! Every controller implements [`Controller`]: given one sample of the measured state, the
//! reference and the controller's own nominal model, it writes the torque into a caller buffer
//! and advances its adaptive states by forward Euler over the control period. The crate is
//! `no_std` without the `std` feature and never allocates after construction.
//!
//! ## Pieces
//!
//! Controllers are compositions ([`SlidingModeController`]) of:
//! - a sliding [`Surface`]: [`Linear`], [`FastTsm`] (the classic [`Tsm`] is its `alpha = 0`),
//!   [`Ntsm`] (Feng–Yu–Man) and the paper's [`Nftsm`] (eq. 13), each with its analytic
//!   derivative terms ([`SurfaceTerms`]);
//! - a [`ReachingLaw`]: [`ConstantRate`], [`ConstantPlusProportional`] (the paper's),
//!   [`ExponentialRate`], [`PowerRate`] (the TSMC kinds choose one of these three as a
//!   [`RateLaw`] with `reaching.kind`), [`SuperTwisting`], each with a [`BoundaryLayer`];
//! - an [`UncertaintyBound`] (`rho`): [`StateBound`], [`WaveletNetwork`], [`RbfNetwork`], [`NoBound`];
//! - a [`GainSource`] (`N`): [`FixedGain`], [`AdaptiveGain`], [`NoGain`];
//! - a [`DisturbanceObserver`]: [`LumpedObserver`], [`NoObserver`].
//!
//! The adaptive ones among them follow one protocol, [`AdaptivePart`]: `prepare` the next state
//! from a [`StepContext`], `commit` it when every part prepared, `reset`, and whether the part's
//! signal is recorded.
//!
//! The named controllers are aliases of compositions ([`Nftsmc`], [`NftsmcWnn`], [`NftsmcRbf`],
//! [`NftsmcDo`], [`Hosmc`], [`Tsmc`], [`FastTsmc`], [`NonsingularTsmc`]) plus
//! [`ComputedTorquePd`] and [`OpenLoop`].
//!
//! ## The registry: one row per kind
//!
//! [`registry`] lists every controller kind once: its name in scenario files, its configuration
//! type and its controller type. From that list it generates [`ControllerConfig`] (any kind's
//! configuration, `kind`-tagged, defaults the paper's values), [`AnyController`] (any kind's
//! controller, statically dispatched), the kind names, validation and torque limits. To add a
//! kind, write its configuration struct, implement [`BuildController`] for it (how it validates
//! and builds for `N` coordinates), and add its row to [`registry`].
//!
//! ## Building in place
//!
//! A network controller holds its weights inline, 9.5 KB for three coordinates. A program with a
//! small stack keeps it in a static that starts as the type's constant [`Blank::BLANK`] and
//! builds the configuration into it with [`BuildController::build_into`] (or
//! [`AnyController::build_into`]): the same checks and errors as [`BuildController::build`],
//! nothing of the slot's previous value kept, the arrays written element by element, and on an
//! error the slot unchanged. Building by value is that same build into a blank.
//!
//! ## Example
//!
//! ```
//! use spacearm_control::{AnyController, ControlInput, Controller, ControllerConfig};
//! use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm, Vector};
//!
//! // The paper's proposed controller with every docs/SPEC.md §3 default, for the 3-coordinate robot.
//! let mut controller = AnyController::<3>::new(&ControllerConfig::default())?;
//! // Its own nominal model: D0 = 0.8 D, H0 = 0.8 H (Cases 3–4).
//! let mut nominal = ScaledModel { model: TwoLinkClosedForm::new(ChainParams::paper()), kappa: 0.8 };
//! let input = ControlInput {
//!     t: 0.0,
//!     q: Vector::<3>::new(2.0, 2.0, 2.0),
//!     qdot: Vector::<3>::zeros(),
//!     q_d: Vector::<3>::new(0.2, 0.6, 0.2),
//!     qdot_d: Vector::<3>::zeros(),
//!     qddot_d: Vector::<3>::zeros(),
//! };
//! let mut tau = Vector::<3>::zeros();
//! controller.update(&input, &mut nominal, 1e-4, &mut tau)?; // torque (N·m), then one Euler step
//! let signals = controller.signals(); // s, rho_hat, N_hat, weight norms: no allocation
//! assert!(tau.iter().all(|t| t.is_finite()) && signals.rho_hat.is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Numerical safety
//!
//! Fractional powers always go through `|x|`. The classic TSM singular term is guarded and
//! counted ([`Signals::singular_guard_hits`]). Non-finite inputs, a non-finite torque or a
//! non-finite adaptive state give a [`ControlError`], never a torque; the state is then unchanged.
#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "spacearm-control needs either the `std` or the `libm` feature for its math functions"
);

mod adaptive;
mod blank;
mod config;
mod controllers;
mod error;
mod estimator;
mod fixed_list;
mod interface;
mod network;
mod open_loop;
mod pd;
mod reaching;
pub mod registry;
mod sliding_mode;
mod surface;

pub use adaptive::{AdaptivePart, StepContext};
pub use blank::Blank;
pub use config::{
    ComputedTorquePdConfig, FastTsmcConfig, HosmcConfig, NftsmcConfig, NftsmcDoConfig,
    NftsmcRbfConfig, NftsmcWnnConfig, NonsingularTsmcConfig, ProportionalReaching, TsmcConfig,
};
pub use controllers::{
    FastTsmc, Hosmc, Nftsmc, NftsmcDo, NftsmcRbf, NftsmcWnn, NonsingularTsmc, Tsmc,
};
pub use error::{ConfigError, ConfigPath, ConfigRule, ConfigValue, MAX_PATH_KEYS};
pub use estimator::{
    AdaptiveGain, DisturbanceObserver, FixedGain, GainSource, LumpedObserver, NoBound, NoGain,
    NoObserver, ObserverParams, StateBound, UncertaintyBound,
};
pub use fixed_list::{BoundedList, CentreLevels, MAX_COORDINATES, MAX_LEVELS, PerCoordinate};
pub use interface::{ControlError, ControlInput, Controller, Signals};
pub use network::{
    Factors, Gaussian, MAX_NODES, MexicanHat, NETWORK_INPUTS, NetworkParams, ProductNetwork,
    RbfNetwork, Wavelet, WaveletNetwork,
};
pub use open_loop::{Harmonic, MAX_HARMONICS, OpenLoop, OpenLoopConfig, TorqueSignal};
pub use pd::{ComputedTorquePd, PdGains};
pub use reaching::{
    BoundaryKind, BoundaryLayer, ConstantPlusProportional, ConstantRate, ExponentialRate,
    PowerRate, RateLaw, ReachingLaw, SuperTwisting, SuperTwistingParams,
};
pub use registry::{AnyController, BuildController, ControllerConfig, KindConfig, ValidConfig};
pub use sliding_mode::SlidingModeController;
pub use spacearm_model::{Dynamics, Matrix, Vector};
pub use surface::{FastTsm, Linear, Nftsm, Ntsm, Surface, SurfacePowers, SurfaceTerms, Tsm};
