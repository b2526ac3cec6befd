//! The controller registry: one row per controller kind, from which everything that lists the
//! kinds is generated.
//!
//! A row names the kind as scenario files write it, the enum variant, the configuration type
//! and the controller type it builds for a robot with `N` coordinates:
//!
//! ```text
//! /// Doc comment of both variants.
//! "nftsmc" => Nftsmc { config: NftsmcConfig, controller: Nftsmc<N> },
//! ```
//!
//! From the rows, the `controller_registry!` macro generates
//! - [`ControllerConfig`], the `kind`-tagged configuration of any kind (serde: the row's name is
//!   the `kind`), with [`ControllerConfig::KINDS`], [`ControllerConfig::kind`],
//!   [`ControllerConfig::default_for`], [`ControllerConfig::validate`],
//!   [`ControllerConfig::torque_limit`] and [`ControllerConfig::feedback_kinds`];
//! - [`AnyController`], the runtime enum of every kind's controller, with
//!   [`AnyController::new`], [`AnyController::build`], [`AnyController::build_into`],
//!   [`AnyController::kind`] and the [`Controller`] dispatch (a `match`:
//!   static dispatch, no allocation).
//!
//! # Adding a kind
//!
//! Write its configuration struct (for a feedback controller, with `config_struct!` in
//! `config.rs`, which also generates its [`KindConfig`]), implement [`BuildController`] for it
//! (how a validated configuration builds into its controller for `N` coordinates, usually
//! composing a [`crate::SlidingModeController`]; the controller needs a [`Blank`]), and add one
//! row below.

use crate::blank::Blank;
use crate::config::{
    ComputedTorquePdConfig, FastTsmcConfig, HosmcConfig, NftsmcConfig, NftsmcDoConfig,
    NftsmcRbfConfig, NftsmcWnnConfig, NonsingularTsmcConfig, TsmcConfig,
};
use crate::controllers::{
    FastTsmc, Hosmc, Nftsmc, NftsmcDo, NftsmcRbf, NftsmcWnn, NonsingularTsmc, Tsmc,
};
use crate::error::ConfigError;
use crate::fixed_list::PerCoordinate;
use crate::interface::{ControlError, ControlInput, Controller, Signals};
use crate::open_loop::{OpenLoop, OpenLoopConfig};
use crate::pd::ComputedTorquePd;
use spacearm_model::{Dynamics, Vector};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// What the registry asks of every kind's configuration, whatever the robot size.
pub trait KindConfig: Default {
    /// Whether the kind feeds back the measured state (`false` for open loop).
    const FEEDBACK: bool = true;

    /// Checks every value that does not depend on the robot size; paths are relative to the
    /// controller's table.
    fn validate(&self) -> Result<(), ConfigError>;

    /// The configured torque limit, if the kind has one.
    fn torque_limit(&self) -> Option<&PerCoordinate> {
        None
    }
}

/// How a kind's configuration builds its controller for `N` coordinates.
///
/// A controller is built in place ([`build_into`](Self::build_into)), into a slot that holds
/// any value of its type, e.g. [`Blank::BLANK`] in a static: nothing of the slot's previous
/// value survives, and a network's arrays are written element by element, never through a
/// temporary of their size. Building by value ([`build`](Self::build)) is that build into a
/// blank.
pub trait BuildController<const N: usize>: KindConfig {
    /// The controller it builds.
    type Controller: Controller<N> + Blank;

    /// Builds the controller of a configuration that passed [`KindConfig::validate`] into
    /// `slot`: resolves its per-coordinate values for `N` coordinates and checks only what
    /// depends on `N` (errors name the key), all before writing anything, so that on an error
    /// `slot` is unchanged. The registry calls it through [`AnyController::build`], with a
    /// [`ValidConfig`] as the proof.
    fn build_valid_into(&self, slot: &mut Self::Controller) -> Result<(), ConfigError>;

    /// [`build_valid_into`](Self::build_valid_into) a blank, returned by value.
    fn build_valid(&self) -> Result<Self::Controller, ConfigError> {
        let mut controller = Self::Controller::BLANK;
        self.build_valid_into(&mut controller)?;
        Ok(controller)
    }

    /// Validates the configuration, then builds it into `slot`
    /// ([`build_valid_into`](Self::build_valid_into)); on an error `slot` is unchanged.
    fn build_into(&self, slot: &mut Self::Controller) -> Result<(), ConfigError> {
        self.validate()?;
        self.build_valid_into(slot)
    }

    /// Validates the configuration, then builds it ([`build_valid`](Self::build_valid)).
    fn build(&self) -> Result<Self::Controller, ConfigError> {
        self.validate()?;
        self.build_valid()
    }
}

/// A [`ControllerConfig`] that passed [`ControllerConfig::validate`]: what
/// [`AnyController::build`] takes, so that building it for a robot size checks only what
/// depends on the size (each rule is checked once). Made by [`ControllerConfig::checked`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidConfig(ControllerConfig);

impl ValidConfig {
    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.0
    }
}

/// Generates [`ControllerConfig`] and [`AnyController`] from the registry's rows (see the
/// [module docs](self)).
macro_rules! controller_registry {
    ($(
        $(#[$doc:meta])*
        $kind:literal => $variant:ident { config: $config:ty, controller: $controller:ty $(,)? }
    ),+ $(,)?) => {
        /// Every controller kind's configuration; in a scenario file, tagged by `kind`.
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant)] // fixed capacity by design (no_std, no allocation)
        #[cfg_attr(
            feature = "serde",
            derive(Serialize, Deserialize),
            serde(tag = "kind")
        )]
        pub enum ControllerConfig {
            $(
                $(#[$doc])*
                #[cfg_attr(feature = "serde", serde(rename = $kind))]
                $variant($config),
            )+
        }

        impl ControllerConfig {
            /// Every `kind` string, in registry order.
            pub const KINDS: [&'static str; [$($kind),+].len()] = [$($kind),+];

            /// Whether each kind of [`ControllerConfig::KINDS`] is a feedback controller.
            const FEEDBACK: [bool; [$($kind),+].len()] = [$(<$config as KindConfig>::FEEDBACK),+];

            /// The `kind` strings of the feedback controllers (every kind but open loop).
            pub fn feedback_kinds() -> impl Iterator<Item = &'static str> {
                Self::KINDS
                    .into_iter()
                    .zip(Self::FEEDBACK)
                    .filter_map(|(kind, feedback)| feedback.then_some(kind))
            }

            /// The scenario-file `kind` of this configuration, e.g. `"nftsmc_wnn"`.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(ControllerConfig::$variant(_) => $kind,)+
                }
            }

            /// The paper's (docs/SPEC.md §3) configuration of the controller of this `kind`, or `None`
            /// for an unknown kind.
            pub fn default_for(kind: &str) -> Option<Self> {
                match kind {
                    $($kind => Some(ControllerConfig::$variant(<$config>::default())),)+
                    _ => None,
                }
            }

            /// Checks every value that does not depend on the robot size; paths are relative to
            /// the controller's table. [`AnyController::new`] also checks what depends on it.
            pub fn validate(&self) -> Result<(), ConfigError> {
                match self {
                    $(ControllerConfig::$variant(c) => KindConfig::validate(c),)+
                }
            }

            /// Checks every value that does not depend on the robot size, once
            /// ([`validate`](Self::validate)), and gives the configuration back as a
            /// [`ValidConfig`] for [`AnyController::build`].
            pub fn checked(self) -> Result<ValidConfig, ConfigError> {
                self.validate()?;
                Ok(ValidConfig(self))
            }

            /// The configured torque limit, if any.
            pub fn torque_limit(&self) -> Option<&PerCoordinate> {
                match self {
                    $(ControllerConfig::$variant(c) => c.torque_limit(),)+
                }
            }
        }

        /// Any kind's controller, chosen at run time from a [`ControllerConfig`]; no `Box`, no
        /// allocation, static dispatch. Its size is that of the largest variant (the network
        /// controllers hold `2 × N × 125` weights).
        #[derive(Clone, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant)] // no allocation by design: the weights live inline
        pub enum AnyController<const N: usize> {
            $(
                $(#[$doc])*
                $variant($controller),
            )+
        }

        impl<const N: usize> AnyController<N> {
            /// Validates `config` (paths relative to the controller's table), resolves its
            /// per-coordinate values for `N` coordinates, and builds the controller.
            pub fn new(config: &ControllerConfig) -> Result<Self, ConfigError> {
                Self::build(&config.checked()?)
            }

            /// Builds the controller of a validated configuration for `N` coordinates: resolves
            /// its per-coordinate values and checks only what depends on `N`.
            pub fn build(config: &ValidConfig) -> Result<Self, ConfigError> {
                Ok(match &config.0 {
                    $(ControllerConfig::$variant(c) => {
                        AnyController::$variant(<$config as BuildController<N>>::build_valid(c)?)
                    })+
                })
            }

            /// [`build`](Self::build) in place: builds the controller of a validated
            /// configuration into `self` (see [`BuildController::build_into`]). When `self` holds
            /// another kind it first becomes that kind's [`Blank::BLANK`]; on an error it is then
            /// that blank, and otherwise unchanged.
            pub fn build_into(&mut self, config: &ValidConfig) -> Result<(), ConfigError> {
                match &config.0 {
                    $(ControllerConfig::$variant(c) => {
                        if !matches!(self, AnyController::$variant(_)) {
                            *self = AnyController::$variant(<$controller as Blank>::BLANK);
                        }
                        match self {
                            AnyController::$variant(slot) => {
                                <$config as BuildController<N>>::build_valid_into(c, slot)
                            }
                            // `self` was made this kind just above.
                            _ => Ok(()),
                        }
                    })+
                }
            }

            /// The controller's kind, e.g. `"nftsmc_wnn"` (the scenario-file `kind`).
            pub fn kind(&self) -> &'static str {
                match self {
                    $(AnyController::$variant(_) => $kind,)+
                }
            }
        }

        impl<const N: usize> Controller<N> for AnyController<N> {
            #[inline]
            fn update(
                &mut self,
                input: &ControlInput<N>,
                nominal: &mut dyn Dynamics<N>,
                period: f64,
                tau: &mut Vector<N>,
            ) -> Result<(), ControlError> {
                match self {
                    $(AnyController::$variant(c) => {
                        Controller::<N>::update(c, input, nominal, period, tau)
                    })+
                }
            }

            fn signals(&self) -> Signals<N> {
                match self {
                    $(AnyController::$variant(c) => Controller::<N>::signals(c),)+
                }
            }

            fn reset(&mut self) {
                match self {
                    $(AnyController::$variant(c) => Controller::<N>::reset(c),)+
                }
            }
        }
    };
}

controller_registry! {
    /// `kind = "nftsmc"`: model-based NFTSMC.
    "nftsmc" => Nftsmc { config: NftsmcConfig, controller: Nftsmc<N> },
    /// `kind = "nftsmc_wnn"`: the paper's proposed controller.
    "nftsmc_wnn" => NftsmcWnn { config: NftsmcWnnConfig, controller: NftsmcWnn<N> },
    /// `kind = "nftsmc_rbf"`: NFTSMC with an RBF network.
    "nftsmc_rbf" => NftsmcRbf { config: NftsmcRbfConfig, controller: NftsmcRbf<N> },
    /// `kind = "nftsmc_do"`: NFTSMC with a disturbance observer.
    "nftsmc_do" => NftsmcDo { config: NftsmcDoConfig, controller: NftsmcDo<N> },
    /// `kind = "hosmc"`: super-twisting (higher-order) SMC.
    "hosmc" => Hosmc { config: HosmcConfig, controller: Hosmc<N> },
    /// `kind = "tsmc"`: classic terminal SMC (singular, guarded).
    "tsmc" => Tsmc { config: TsmcConfig, controller: Tsmc<N> },
    /// `kind = "fast_tsmc"`: fast terminal SMC (singular, guarded).
    "fast_tsmc" => FastTsmc { config: FastTsmcConfig, controller: FastTsmc<N> },
    /// `kind = "nonsingular_tsmc"`: nonsingular terminal SMC (Case 1's TSMC).
    "nonsingular_tsmc" => NonsingularTsmc {
        config: NonsingularTsmcConfig,
        controller: NonsingularTsmc<N>,
    },
    /// `kind = "computed_torque_pd"`: computed-torque PD baseline.
    "computed_torque_pd" => ComputedTorquePd {
        config: ComputedTorquePdConfig,
        controller: ComputedTorquePd<N>,
    },
    /// `kind = "open_loop"`: a torque signal per coordinate, no feedback.
    "open_loop" => OpenLoop { config: OpenLoopConfig, controller: OpenLoop<N> },
}

impl Default for ControllerConfig {
    /// The paper's proposed NFTSMC-WNN with every value from docs/SPEC.md §3.
    fn default() -> Self {
        ControllerConfig::NftsmcWnn(NftsmcWnnConfig::default())
    }
}
