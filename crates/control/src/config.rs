//! Runtime configuration of every controller: plain structs whose defaults are the paper's values
//! (SPEC §3), one [`ControllerConfig`] variant per controller, validated with errors that name
//! the key (see [`ConfigError`]).
//!
//! With the `serde` feature, a controller table in a scenario file reads like this (every key is
//! optional; `kind = "nftsmc_wnn"` alone is the paper's proposed controller):
//!
//! ```toml
//! kind = "nftsmc_wnn"
//! surface = { b1 = 1.0, b2 = 1.0, g1 = 2.0, g2 = 1.6666666666666667 }
//! reaching = { eps = 0.5, boundary = { kind = "sat", phi = 0.01 } }
//! wnn = { centres = [-1, 0, 1], dilation = 2, learning_rate = 0.01,
//!         initial_weights = [0.1, 0.2, 0.5], n_hat_initial = 20, n_learning_rate = 0.01,
//!         leakage = 0.0, weight_max = 50.0 }
//! torque_limit = [500, 200, 100]
//! ```
//!
//! Per-coordinate keys ([`PerCoordinate`]) take one number for every coordinate or a list with
//! one per coordinate; the robot size is checked when the controller is built
//! ([`crate::AnyController::new`]).

use crate::error::ConfigError;
use crate::estimator::{ObserverParams, StateBound};
use crate::fixed_list::PerCoordinate;
use crate::network::NetworkParams;
use crate::pd::PdGains;
use crate::reaching::{BoundaryLayer, ConstantPlusProportional, ConstantRate, SuperTwistingParams};
use crate::surface::{FastTsm, Nftsm, Ntsm, Tsm};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Checks an optional per-coordinate torque limit (positive, N·m) at `torque_limit`.
fn validate_limit(limit: &Option<PerCoordinate>) -> Result<(), ConfigError> {
    match limit {
        Some(l) => l.check_each("", "torque_limit", true),
        None => Ok(()),
    }
}

/// Resolves an optional per-coordinate torque limit for `N` coordinates.
pub(crate) fn resolve_limit<const N: usize>(
    limit: &Option<PerCoordinate>,
) -> Result<Option<[f64; N]>, ConfigError> {
    validate_limit(limit)?;
    limit
        .as_ref()
        .map(|l| l.resolve::<N>("", "torque_limit"))
        .transpose()
}

/// The `reaching` table of the model-based NFTSMC and NFTSMC-DO: the paper's
/// `-(rho + eps) sign(s) - N s` with a fixed `N` (SPEC §3, eq. 17–19).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct ProportionalReaching {
    /// Switching gain `eps` (rad/s²) on top of `rho`, non-negative; SPEC 0.5, typical 0.1–5.
    pub eps: f64,
    /// Proportional gain `N` (1/s²), non-negative: one value or one per coordinate; paper 20,
    /// typical 5–50.
    pub n_gain: PerCoordinate,
    /// Switching function in place of `sign(s)`.
    pub boundary: BoundaryLayer,
}

impl Default for ProportionalReaching {
    /// `eps = 0.5`, `N = 20`, pure sign.
    fn default() -> Self {
        Self {
            eps: 0.5,
            n_gain: PerCoordinate::splat(20.0),
            boundary: BoundaryLayer::SIGN,
        }
    }
}

impl ProportionalReaching {
    /// The reaching law without its gain (the gain becomes a [`crate::FixedGain`]).
    pub fn law(&self) -> ConstantPlusProportional {
        ConstantPlusProportional {
            eps: self.eps,
            boundary: self.boundary,
        }
    }

    /// Checks the parameters (paths under `reaching`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.law().validate()?;
        self.n_gain.check_each("reaching", "n_gain", false)
    }
}

macro_rules! config_struct {
    (
        $(#[$doc:meta])*
        $name:ident { $( $(#[$fdoc:meta])* $field:ident : $ty:ty ),* $(,)? }
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Default)]
        #[cfg_attr(
            feature = "serde",
            derive(Serialize, Deserialize),
            serde(default, deny_unknown_fields)
        )]
        pub struct $name {
            $( $(#[$fdoc])* pub $field: $ty, )*
            /// Optional per-coordinate torque limit `|tau_i| <= tau_max_i` (N·m, positive): one
            /// value or one per coordinate. Off by default (SPEC §3).
            #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
            pub torque_limit: Option<PerCoordinate>,
        }
    };
}

config_struct!(
    /// `kind = "nftsmc"`: the model-based NFTSMC (paper eq. 13, 22; SPEC §3).
    NftsmcConfig {
        /// The NFTSM surface (eq. 13).
        surface: Nftsm,
        /// `-(rho + eps) sign(s) - N s` with fixed `N`.
        reaching: ProportionalReaching,
        /// `rho = a0 + a1 |e| + a2 |edot|` (Assumption 2).
        bound: StateBound,
    }
);

config_struct!(
    /// `kind = "nftsmc_wnn"`: the paper's proposed NFTSMC with a wavelet network estimating
    /// `rho_hat` and an adaptive `N_hat` (eq. 20–24; SPEC §3).
    NftsmcWnnConfig {
        /// The NFTSM surface (eq. 13).
        surface: Nftsm,
        /// `-(rho_hat + eps) sign(s) - N_hat s`.
        reaching: ConstantPlusProportional,
        /// The wavelet network and the `N_hat` law (Table 5).
        wnn: NetworkParams,
    }
);

config_struct!(
    /// `kind = "nftsmc_rbf"`: NFTSMC-WNN with the Gaussian RBF basis (ref. \[35\], Case 4).
    NftsmcRbfConfig {
        /// The NFTSM surface (eq. 13).
        surface: Nftsm,
        /// `-(rho_hat + eps) sign(s) - N_hat s`.
        reaching: ConstantPlusProportional,
        /// The RBF network and the `N_hat` law (Table 5, same as the WNN's).
        rbf: NetworkParams,
    }
);

config_struct!(
    /// `kind = "nftsmc_do"`: NFTSMC with the lumped-uncertainty observer (Case 4; SPEC §3):
    /// `tau = D0 [v_eq - Gamma_hat - eps sign(s) - N s] + H0 qdot`.
    NftsmcDoConfig {
        /// The NFTSM surface (eq. 13).
        surface: Nftsm,
        /// `-eps sign(s) - N s` with fixed `N` (no `rho`).
        reaching: ProportionalReaching,
        /// The observer gain `L`.
        observer: ObserverParams,
    }
);

config_struct!(
    /// `kind = "hosmc"`: super-twisting on the NFTSM surface (Case 1, Fig. 6; SPEC §3):
    /// `tau = D0 [v_eq - k1 sig(s)^(1/2) + z] + H0 qdot`, `zdot = -k2 sign(s)`.
    HosmcConfig {
        /// The NFTSM surface (eq. 13).
        surface: Nftsm,
        /// Super-twisting gains `k1`, `k2`.
        reaching: SuperTwistingParams,
    }
);

config_struct!(
    /// `kind = "tsmc"`: classic TSMC `s = edot + beta sig(e)^(q/p)`, `0 < q/p < 1`, with the
    /// reaching law `-(rho + eps) sign(s)` and a guarded singular term (SPEC §3).
    TsmcConfig {
        /// The classic TSM surface.
        surface: Tsm,
        /// `-(rho + eps) sign(s)`.
        reaching: ConstantRate,
        /// `rho = a0 + a1 |e| + a2 |edot|`.
        bound: StateBound,
    }
);

config_struct!(
    /// `kind = "fast_tsmc"`: fast TSMC `s = edot + alpha e + beta sig(e)^(q/p)` with
    /// `-(rho + eps) sign(s)` and a guarded singular term (SPEC §3).
    FastTsmcConfig {
        /// The fast TSM surface.
        surface: FastTsm,
        /// `-(rho + eps) sign(s)`.
        reaching: ConstantRate,
        /// `rho = a0 + a1 |e| + a2 |edot|`.
        bound: StateBound,
    }
);

config_struct!(
    /// `kind = "nonsingular_tsmc"`: Feng–Yu–Man NTSMC, Case 1's "TSMC" (SPEC §3):
    /// `tau = D0 [qddot_d - beta (q/p) sig(edot)^(2-p/q) - (rho + eps) sign(s)] + H0 qdot`.
    NonsingularTsmcConfig {
        /// The NTSM surface (`beta = 1`, `p/q = 5/3`).
        surface: Ntsm,
        /// `-(rho + eps) sign(s)` (`eps` is SPEC's `eta = 0.5`).
        reaching: ConstantRate,
        /// `rho = a0 + a1 |e| + a2 |edot|`.
        bound: StateBound,
    }
);

config_struct!(
    /// `kind = "computed_torque_pd"`: `tau = D0 (qddot_d - Kd edot - Kp e) + H0 qdot` (SPEC §3).
    ComputedTorquePdConfig {
        /// `Kp`, `Kd`.
        gains: PdGains,
    }
);

impl NftsmcConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.bound.validate()?;
        validate_limit(&self.torque_limit)
    }
}

impl NftsmcWnnConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.wnn.validate("wnn")?;
        validate_limit(&self.torque_limit)
    }
}

impl NftsmcRbfConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.rbf.validate("rbf")?;
        validate_limit(&self.torque_limit)
    }
}

impl NftsmcDoConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.observer.validate()?;
        validate_limit(&self.torque_limit)
    }
}

impl HosmcConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        validate_limit(&self.torque_limit)
    }
}

impl TsmcConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.bound.validate()?;
        validate_limit(&self.torque_limit)
    }
}

impl FastTsmcConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.bound.validate()?;
        validate_limit(&self.torque_limit)
    }
}

impl NonsingularTsmcConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.surface.validate()?;
        self.reaching.validate()?;
        self.bound.validate()?;
        validate_limit(&self.torque_limit)
    }
}

impl ComputedTorquePdConfig {
    /// Checks everything that does not depend on the robot size.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.gains.validate()?;
        validate_limit(&self.torque_limit)
    }
}

/// Every controller's configuration; in a scenario file, tagged by `kind` (snake_case).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(tag = "kind", rename_all = "snake_case")
)]
pub enum ControllerConfig {
    /// `kind = "nftsmc"`: model-based NFTSMC.
    Nftsmc(NftsmcConfig),
    /// `kind = "nftsmc_wnn"`: the paper's proposed controller.
    NftsmcWnn(NftsmcWnnConfig),
    /// `kind = "nftsmc_rbf"`: NFTSMC with an RBF network.
    NftsmcRbf(NftsmcRbfConfig),
    /// `kind = "nftsmc_do"`: NFTSMC with a disturbance observer.
    NftsmcDo(NftsmcDoConfig),
    /// `kind = "hosmc"`: super-twisting (higher-order) SMC.
    Hosmc(HosmcConfig),
    /// `kind = "tsmc"`: classic terminal SMC (singular, guarded).
    Tsmc(TsmcConfig),
    /// `kind = "fast_tsmc"`: fast terminal SMC (singular, guarded).
    FastTsmc(FastTsmcConfig),
    /// `kind = "nonsingular_tsmc"`: nonsingular terminal SMC (Case 1's TSMC).
    NonsingularTsmc(NonsingularTsmcConfig),
    /// `kind = "computed_torque_pd"`: computed-torque PD baseline.
    ComputedTorquePd(ComputedTorquePdConfig),
}

impl Default for ControllerConfig {
    /// The paper's proposed NFTSMC-WNN with every value from SPEC §3.
    fn default() -> Self {
        ControllerConfig::NftsmcWnn(NftsmcWnnConfig::default())
    }
}

impl ControllerConfig {
    /// Every `kind` string, in declaration order.
    pub const KINDS: [&'static str; 9] = [
        "nftsmc",
        "nftsmc_wnn",
        "nftsmc_rbf",
        "nftsmc_do",
        "hosmc",
        "tsmc",
        "fast_tsmc",
        "nonsingular_tsmc",
        "computed_torque_pd",
    ];

    /// The scenario-file `kind` of this configuration, e.g. `"nftsmc_wnn"`.
    pub fn kind(&self) -> &'static str {
        Self::KINDS[self.index()]
    }

    fn index(&self) -> usize {
        match self {
            ControllerConfig::Nftsmc(_) => 0,
            ControllerConfig::NftsmcWnn(_) => 1,
            ControllerConfig::NftsmcRbf(_) => 2,
            ControllerConfig::NftsmcDo(_) => 3,
            ControllerConfig::Hosmc(_) => 4,
            ControllerConfig::Tsmc(_) => 5,
            ControllerConfig::FastTsmc(_) => 6,
            ControllerConfig::NonsingularTsmc(_) => 7,
            ControllerConfig::ComputedTorquePd(_) => 8,
        }
    }

    /// The paper's (SPEC §3) configuration of the controller of this `kind`, or `None` for an
    /// unknown kind.
    pub fn default_for(kind: &str) -> Option<Self> {
        Some(match kind {
            "nftsmc" => ControllerConfig::Nftsmc(Default::default()),
            "nftsmc_wnn" => ControllerConfig::NftsmcWnn(Default::default()),
            "nftsmc_rbf" => ControllerConfig::NftsmcRbf(Default::default()),
            "nftsmc_do" => ControllerConfig::NftsmcDo(Default::default()),
            "hosmc" => ControllerConfig::Hosmc(Default::default()),
            "tsmc" => ControllerConfig::Tsmc(Default::default()),
            "fast_tsmc" => ControllerConfig::FastTsmc(Default::default()),
            "nonsingular_tsmc" => ControllerConfig::NonsingularTsmc(Default::default()),
            "computed_torque_pd" => ControllerConfig::ComputedTorquePd(Default::default()),
            _ => return None,
        })
    }

    /// Checks every value that does not depend on the robot size; paths are relative to the
    /// controller's table. [`crate::AnyController::new`] also checks per-coordinate lengths.
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            ControllerConfig::Nftsmc(c) => c.validate(),
            ControllerConfig::NftsmcWnn(c) => c.validate(),
            ControllerConfig::NftsmcRbf(c) => c.validate(),
            ControllerConfig::NftsmcDo(c) => c.validate(),
            ControllerConfig::Hosmc(c) => c.validate(),
            ControllerConfig::Tsmc(c) => c.validate(),
            ControllerConfig::FastTsmc(c) => c.validate(),
            ControllerConfig::NonsingularTsmc(c) => c.validate(),
            ControllerConfig::ComputedTorquePd(c) => c.validate(),
        }
    }

    /// The configured torque limit, if any.
    pub fn torque_limit(&self) -> Option<&PerCoordinate> {
        match self {
            ControllerConfig::Nftsmc(c) => c.torque_limit.as_ref(),
            ControllerConfig::NftsmcWnn(c) => c.torque_limit.as_ref(),
            ControllerConfig::NftsmcRbf(c) => c.torque_limit.as_ref(),
            ControllerConfig::NftsmcDo(c) => c.torque_limit.as_ref(),
            ControllerConfig::Hosmc(c) => c.torque_limit.as_ref(),
            ControllerConfig::Tsmc(c) => c.torque_limit.as_ref(),
            ControllerConfig::FastTsmc(c) => c.torque_limit.as_ref(),
            ControllerConfig::NonsingularTsmc(c) => c.torque_limit.as_ref(),
            ControllerConfig::ComputedTorquePd(c) => c.torque_limit.as_ref(),
        }
    }
}
