//! The traced controllers: which run of `spacearm` each trace comes from, and how the firmware
//! builds the same controller and nominal model for it.
//!
//! Each configuration below is the one in its scenario (`spacearm_sim::presets`); the host tool
//! refuses to record a trace when the preset's configuration, nominal model or size differs from
//! these, and replays every trace through them on the host before the firmware sees it.

use core::borrow::BorrowMut;
use spacearm_control::{
    ControllerConfig, HosmcConfig, NftsmcConfig, NftsmcDoConfig, NftsmcRbfConfig, NftsmcWnnConfig,
    PerCoordinate,
};

use spacearm_model::spatial::{FreeFloating, ReducedData, SpatialError, SpatialModel};
use spacearm_model::{ChainParams, ScaledModel, TwoLinkClosedForm};

/// One traced controller: a controller of a preset scenario.
#[derive(Clone, Copy, Debug)]
pub struct Traced {
    /// The trace's name (file names, the firmware image, the trace header).
    pub name: &'static str,
    /// The preset scenario it runs in (`spacearm run NAME`).
    pub preset: &'static str,
    /// The controller's label in that scenario.
    pub label: &'static str,
    /// Controlled coordinates.
    pub n: usize,
    /// The nominal model's scale `kappa` (`D0 = kappa D`, `H0 = kappa H`).
    pub kappa: f64,
    /// The controller's configuration.
    pub config: fn() -> ControllerConfig,
}

/// Case 3's NFTSMC.
pub fn case3_nftsmc() -> NftsmcConfig {
    NftsmcConfig::default()
}

/// Case 3's NFTSMC-WNN, the paper's proposed controller.
pub fn case3_nftsmc_wnn() -> NftsmcWnnConfig {
    NftsmcWnnConfig::default()
}

/// Case 1's HOSMC (Fig. 6).
pub fn case1_hosmc() -> HosmcConfig {
    HosmcConfig::default()
}

/// Case 4's NFTSMC-RBF.
pub fn case4_nftsmc_rbf() -> NftsmcRbfConfig {
    NftsmcRbfConfig::default()
}

/// Case 4's NFTSMC-DO.
pub fn case4_nftsmc_do() -> NftsmcDoConfig {
    NftsmcDoConfig::default()
}

/// spatial-case3's NFTSMC-WNN on the 7-joint arm: every joint's network starts from the weight
/// 0.1.
pub fn spatial_case3_nftsmc_wnn() -> NftsmcWnnConfig {
    let mut config = NftsmcWnnConfig::default();
    config.wnn.initial_weights = PerCoordinate::splat(0.1);
    config
}

/// Every traced controller, in the order the firmware check runs them.
pub const TRACED: [Traced; 6] = [
    Traced {
        name: "case3-nftsmc",
        preset: "case3",
        label: "NFTSMC",
        n: 3,
        kappa: 0.8,
        config: || ControllerConfig::Nftsmc(case3_nftsmc()),
    },
    Traced {
        name: "case3-nftsmc-wnn",
        preset: "case3",
        label: "NFTSMC-WNN",
        n: 3,
        kappa: 0.8,
        config: || ControllerConfig::NftsmcWnn(case3_nftsmc_wnn()),
    },
    Traced {
        name: "case1-hosmc",
        preset: "case1-hosmc",
        label: "HOSMC",
        n: 3,
        kappa: 1.0,
        config: || ControllerConfig::Hosmc(case1_hosmc()),
    },
    Traced {
        name: "case4-nftsmc-rbf",
        preset: "case4",
        label: "NFTSMC-RBF",
        n: 3,
        kappa: 0.8,
        config: || ControllerConfig::NftsmcRbf(case4_nftsmc_rbf()),
    },
    Traced {
        name: "case4-nftsmc-do",
        preset: "case4",
        label: "NFTSMC-DO",
        n: 3,
        kappa: 0.8,
        config: || ControllerConfig::NftsmcDo(case4_nftsmc_do()),
    },
    Traced {
        name: "spatial-case3-nftsmc-wnn",
        preset: "spatial-case3",
        label: "NFTSMC-WNN",
        n: 7,
        kappa: 0.8,
        config: || ControllerConfig::NftsmcWnn(spatial_case3_nftsmc_wnn()),
    },
];

/// The traced controller called `name`.
pub fn by_name(name: &str) -> Option<&'static Traced> {
    TRACED.iter().find(|t| t.name == name)
}

/// The planar controllers' nominal model: the paper's robot (docs/SPEC.md §1, Table 1) in its
/// closed form, scaled by `kappa` (docs/SPEC.md §2).
pub fn planar_nominal(kappa: f64) -> ScaledModel<TwoLinkClosedForm> {
    ScaledModel {
        model: TwoLinkClosedForm::new(ChainParams::paper()),
        kappa,
    }
}

/// The 7-joint controller's nominal model: the free-floating joint-space model of `model` at zero
/// momentum (docs/SPEC.md §7.3), scaled by `kappa`, evaluating on `workspace` (a
/// [`ReducedData`], owned or `&mut`: the firmware keeps it in a static).
pub fn spatial_nominal<W: BorrowMut<ReducedData>>(
    model: &SpatialModel, kappa: f64, workspace: W,
) -> Result<ScaledModel<FreeFloating<'_, 7, W>>, SpatialError> {
    Ok(ScaledModel {
        model: FreeFloating::<7, W>::with_workspace(model, workspace)?,
        kappa,
    })
}
