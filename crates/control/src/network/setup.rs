//! A network's checked setup, and building a network in place from it.

use super::{
    Adaptation, EvenGrid, MAX_NODES, NetworkParams, ProductNetwork, Wavelet, bounds, resolve_within,
};
use crate::blank::{Blank, Place};
use crate::error::ConfigError;
use crate::fixed_list::CentreLevels;
use core::marker::PhantomData;

/// What a network's configuration fixes for `N` coordinates, checked: everything but its
/// weights and scratch, so that a network is built in place from it ([`Place`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NetworkSetup<const N: usize> {
    pub(super) levels: CentreLevels,
    pub(super) inv_dilation: f64,
    /// `Some` when the factors can share exponentials (Gaussian envelope, even grid).
    pub(super) shared: Option<EvenGrid>,
    pub(super) law: Adaptation,
    pub(super) initial: [f64; N],
    /// The floor on `rho_hat` used by the law (`-inf` when off).
    pub(super) rho_min: f64,
    /// Whether a saturated coordinate's weights hold still ([`NetworkParams::freeze_when_saturated`]).
    pub(super) freeze_when_saturated: bool,
}

impl<const N: usize> NetworkSetup<N> {
    /// The setup of validated `params` ([`NetworkParams::validate`], paths under `section`)
    /// for a network with mother function `F`, checking only what depends on `N` (one initial
    /// weight per coordinate, each within the weight bounds).
    pub(crate) fn new<F: Wavelet>(
        params: &NetworkParams, section: &'static str,
    ) -> Result<Self, ConfigError> {
        debug_assert!(params.validate(section).is_ok());
        let (weight_min, weight_max) = bounds(params.weight_min, params.weight_max);
        let initial = resolve_within::<N>(
            &params.initial_weights,
            section,
            "initial_weights",
            ("weight_min", weight_min),
            ("weight_max", weight_max),
        )?;
        let inv_dilation = 1.0 / params.dilation;
        let shared = if F::GAUSSIAN_ENVELOPE {
            EvenGrid::detect(params.centres.as_slice(), inv_dilation)
        } else {
            None
        };
        Ok(Self {
            levels: params.centres,
            inv_dilation,
            shared,
            law: Adaptation {
                learning_rate: params.learning_rate,
                leakage: params.leakage,
                weight_min,
                weight_max,
            },
            initial,
            rho_min: params.rho_min.unwrap_or(f64::NEG_INFINITY),
            freeze_when_saturated: params.freeze_when_saturated,
        })
    }
}

impl<const N: usize, F: Wavelet> Place<ProductNetwork<N, F>> for NetworkSetup<N> {
    /// Writes the setup, zeroes the scratch and sets every weight to its initial value, element
    /// by element.
    fn place(self, slot: &mut ProductNetwork<N, F>) {
        slot.setup = self;
        for row in &mut slot.omega {
            row.fill(0.0);
        }
        slot.reset_weights();
    }
}

impl<const N: usize, F: Wavelet> Blank for ProductNetwork<N, F> {
    const BLANK: Self = Self {
        setup: NetworkSetup {
            levels: CentreLevels::EMPTY,
            inv_dilation: 0.0,
            shared: None,
            law: Adaptation {
                learning_rate: 0.0,
                leakage: 0.0,
                weight_min: 0.0,
                weight_max: 0.0,
            },
            initial: [0.0; N],
            rho_min: 0.0,
            freeze_when_saturated: false,
        },
        weights: [[[0.0; MAX_NODES]; N]; 2],
        active: 0,
        omega: [[0.0; MAX_NODES]; N],
        basis: PhantomData,
    };
}
