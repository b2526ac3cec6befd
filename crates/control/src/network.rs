//! Product-basis networks that estimate the uncertainty bound `rho_hat` (docs/SPEC.md §3; paper eq. 20–23):
//! the Mexican-hat wavelet network (WNN) and the Gaussian RBF network with the same structure.
//!
//! One network per coordinate `i`, input `x_i = (e_i, edot_i, s_i)`, hidden nodes on the grid of
//! centres `{c_1, …, c_L}^3` (docs/SPEC.md: `{-1, 0, 1}^3`, 27 nodes), common dilation `b`:
//!
//! ```text
//! omega_j(x) = prod_{k=1..3} f((x_k - c_jk) / b)
//!     Mexican hat (WNN):  f(z) = (1 - z^2) exp(-z^2 / 2)
//!     Gaussian (RBF):     f(z) = exp(-z^2 / 2)   (so omega_j = exp(-|x - c_j|^2 / (2 b^2)))
//! rho_hat_i = psi_hat_i^T omega(x_i)
//! d/dt psi_hat_i = nW b2 g2 |edot_i|^(g2-1) |s_i| omega(x_i)  [- sigma (psi_hat_i - psi_hat_i(0))]
//! ```
//!
//! (`b2 g2 |edot|^(g2-1)` is the surface's `ds_dedot`; the bracket is the optional leakage, and
//! an optional projection clamps every weight into `[weight_min, weight_max]`.)
//!
//! Node `j` has the centre `(c_l0, c_l1, c_l2)` with `j = (l0 L + l1) L + l2`: `l0` indexes the
//! level on `e`, `l1` on `edot`, `l2` on `s`. Because the basis is a product, only the `3 L`
//! one-dimensional factors are evaluated (9 for the paper's grid), never `3 L^3`.
//!
//! Both mother functions are a prefactor times the Gaussian `g(z) = exp(-z^2/2)`, and on an evenly
//! spaced grid (`c_l = c_0 + l h`, so `z_l = z_m - (l - m) delta` with `delta = h/b`, `m` the
//! middle level) the Gaussians share their exponentials:
//!
//! ```text
//! g(z_(m+j+1)) = g(z_(m+j)) r_j,   r_0 = exp(delta z_m - delta^2/2),    r_(j+1) = r_j q,
//! g(z_(m-j-1)) = g(z_(m-j)) s_j,   s_0 = exp(-delta z_m - delta^2/2) = q / r_0,   s_(j+1) = s_j q,
//! q = exp(-delta^2)  (a constant),
//! ```
//!
//! and a node's product of three Gaussians needs `exp(-(z_0m^2 + z_1m^2 + z_2m^2)/2)` only once.
//! So one coordinate costs 4 `exp` (the common one and one `r_0` per input) instead of `3 L` (9),
//! for any `L`. Node values agree with the direct form to a few ulps times `1 + |z|^2` (tested;
//! the direct form's own rounding is of that order too); the direct form is kept for irregular
//! grids and, as a guard, for inputs more than 16 dilations from a centre (where the factors are
//! below 1e-55 and a ratio could overflow).
//!
//! Weights live in a fixed-capacity array ([`MAX_NODES`] per coordinate): no allocation, ever.

use crate::adaptive::{AdaptivePart, StepContext};
use crate::blank::{Blank, Place};
use crate::error::{Check, ConfigError, ConfigRule};
use crate::estimator::UncertaintyBound;
use crate::fixed_list::{CentreLevels, MAX_LEVELS, PerCoordinate};
use crate::interface::ControlError;
use core::marker::PhantomData;
pub(crate) use setup::NetworkSetup;
use spacearm_model::Vector;
use spacearm_model::math::{exp, sqrt};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Inputs of every network: `(e, edot, s)`.
pub const NETWORK_INPUTS: usize = 3;

/// Most hidden nodes per coordinate: [`MAX_LEVELS`]^3 = 125.
pub const MAX_NODES: usize = MAX_LEVELS * MAX_LEVELS * MAX_LEVELS;

/// A one-dimensional mother function `f(z)` of a product basis.
pub trait Wavelet: Copy + Default + core::fmt::Debug + PartialEq {
    /// Short name, e.g. `"mexican_hat"`.
    const NAME: &'static str;
    /// Whether `f(z) = prefactor(z) exp(-z^2/2)` for every `z`. Then a network on an evenly
    /// spaced grid shares exponentials between levels and inputs (module docs). Default `false`.
    const GAUSSIAN_ENVELOPE: bool = false;
    /// `f(z)`, dimensionless.
    fn eval(z: f64) -> f64;
    /// The `p(z)` of `f(z) = p(z) exp(-z^2/2)`; only called when
    /// [`Wavelet::GAUSSIAN_ENVELOPE`] is `true`.
    fn prefactor(_z: f64) -> f64 {
        1.0
    }
}

/// The Mexican hat `f(z) = (1 - z^2) exp(-z^2 / 2)` (paper eq. 20), the WNN's mother wavelet.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MexicanHat;

impl Wavelet for MexicanHat {
    const NAME: &'static str = "mexican_hat";
    const GAUSSIAN_ENVELOPE: bool = true;
    #[inline]
    fn eval(z: f64) -> f64 {
        let z2 = z * z;
        (1.0 - z2) * exp(-0.5 * z2)
    }
    #[inline]
    fn prefactor(z: f64) -> f64 {
        1.0 - z * z
    }
}

/// The Gaussian `f(z) = exp(-z^2 / 2)`, whose product is the RBF `exp(-|x - c|^2 / (2 b^2))`
/// (docs/SPEC.md §3, NFTSMC-RBF).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gaussian;

impl Wavelet for Gaussian {
    const NAME: &'static str = "gaussian";
    const GAUSSIAN_ENVELOPE: bool = true;
    #[inline]
    fn eval(z: f64) -> f64 {
        exp(-0.5 * z * z)
    }
}

/// Parameters of an adaptive network estimator and of the adaptive gain `N_hat` that goes with it
/// (docs/SPEC.md §3; the `wnn` or `rbf` table of a scenario file).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct NetworkParams {
    /// 1-D centre levels `c_l`, applied to each of the inputs `(e, edot, s)` (rad, rad/s, rad);
    /// 1 to 5 strictly increasing values. docs/SPEC.md `[-1, 0, 1]` (27 nodes).
    pub centres: CentreLevels,
    /// Common dilation (width) `b`, positive, same unit as the inputs; docs/SPEC.md 2, typical 0.5–5.
    pub dilation: f64,
    /// Weight learning rate `nW` (1/s per unit of `ds_dedot |s|`), non-negative (0 freezes the
    /// weights); docs/SPEC.md 0.01, typical 1e-3–1.
    pub learning_rate: f64,
    /// Initial weight `psi_hat_i(0)` (rad/s²) on every node of coordinate `i`: one value or one
    /// per coordinate. docs/SPEC.md `[0.1, 0.2, 0.5]` (so the default fits 3-coordinate robots only).
    pub initial_weights: PerCoordinate,
    /// Leakage `sigma` (1/s) pulling each weight back to its initial value (sigma-modification),
    /// non-negative; 0 is off (the paper). Keep `sigma Tc << 1`; typical 1e-3–1.
    pub leakage: f64,
    /// Projection: lower bound on every weight (rad/s²); none by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub weight_min: Option<f64>,
    /// Projection: upper bound on every weight (rad/s²); none by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub weight_max: Option<f64>,
    /// Initial adaptive gain `N_hat(0)` (1/s²): one value or one per coordinate; docs/SPEC.md 20.
    pub n_hat_initial: PerCoordinate,
    /// Gain learning rate `nN` (1/s per unit of `ds_dedot s^2`), non-negative; docs/SPEC.md 0.01.
    pub n_learning_rate: f64,
    /// Leakage (1/s) pulling `N_hat` back to `N_hat(0)`, non-negative; 0 is off (the paper).
    pub n_leakage: f64,
    /// Projection: lower bound on `N_hat` (1/s²); none by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub n_hat_min: Option<f64>,
    /// Projection: upper bound on `N_hat` (1/s²); none by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub n_hat_max: Option<f64>,
    /// Floor on the estimate used by the control law, `rho_hat >= rho_min` (rad/s²); none by
    /// default (the paper's law). With the paper's initial weights `rho_hat` starts negative on
    /// some coordinates, so `rho_hat + eps` can push away from the surface at first; 0 removes
    /// that (docs/SPEC.md §3). The weights themselves are not clipped.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub rho_min: Option<f64>,
    /// Anti-windup: on a coordinate whose torque the controller's `torque_limit` clipped this
    /// sample, neither its weights nor its `N_hat` change (docs/SPEC.md §3.4). Off by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "core::ops::Not::not"))]
    pub freeze_when_saturated: bool,
}

impl Default for NetworkParams {
    /// docs/SPEC.md §3 / Table 5: centres `{-1, 0, 1}`, `b = 2`, `nW = 0.01`, `psi_hat(0) = [0.1, 0.2, 0.5]`,
    /// `N_hat(0) = 20`, `nN = 0.01`, no leakage, no projection.
    fn default() -> Self {
        Self {
            centres: CentreLevels::PAPER,
            dilation: 2.0,
            learning_rate: 0.01,
            initial_weights: PerCoordinate::from_slice(&[0.1, 0.2, 0.5]).expect("3 values"),
            leakage: 0.0,
            weight_min: None,
            weight_max: None,
            n_hat_initial: PerCoordinate::splat(20.0),
            n_learning_rate: 0.01,
            n_leakage: 0.0,
            n_hat_min: None,
            n_hat_max: None,
            rho_min: None,
            freeze_when_saturated: false,
        }
    }
}

/// Checks an optional `[min, max]` pair and returns it with infinite defaults.
pub(crate) fn check_bounds(
    section: &'static str, (min_name, min): (&'static str, Option<f64>),
    (max_name, max): (&'static str, Option<f64>),
) -> Result<(f64, f64), ConfigError> {
    let c = Check(section);
    if let Some(v) = min {
        c.finite(min_name, v)?;
    }
    if let Some(v) = max {
        c.finite(max_name, v)?;
    }
    let (lo, hi) = bounds(min, max);
    if hi < lo {
        return Err(ConfigError::number(
            section,
            max_name,
            hi,
            ConfigRule::AtLeast {
                other: min_name,
                bound: lo,
            },
        ));
    }
    Ok((lo, hi))
}

/// The interval of optional bounds: `-inf` and `inf` where one is not given.
pub(crate) fn bounds(min: Option<f64>, max: Option<f64>) -> (f64, f64) {
    (
        min.unwrap_or(f64::NEG_INFINITY),
        max.unwrap_or(f64::INFINITY),
    )
}

/// Resolves a per-coordinate initial value (finite: checked by the table's `validate`) for `N`
/// coordinates and checks it lies in `[lo, hi]`.
pub(crate) fn resolve_within<const N: usize>(
    values: &PerCoordinate, section: &'static str, field: &'static str,
    (lo_name, lo): (&'static str, f64), (hi_name, hi): (&'static str, f64),
) -> Result<[f64; N], ConfigError> {
    debug_assert!(values.check_finite(section, field).is_ok());
    let out = values.resolve::<N>(section, field)?;
    // A broadcast value resolves to equal entries, so the first one to fail is entry 0, the
    // index of the one value given.
    for (i, &v) in out.iter().enumerate() {
        if v < lo {
            let rule = ConfigRule::AtLeast {
                other: lo_name,
                bound: lo,
            };
            return Err(ConfigError::number(section, field, v, rule).at(i));
        }
        if v > hi {
            let rule = ConfigRule::AtMost {
                other: hi_name,
                bound: hi,
            };
            return Err(ConfigError::number(section, field, v, rule).at(i));
        }
    }
    Ok(out)
}

impl NetworkParams {
    /// Checks everything that does not depend on the robot size; paths under `section`
    /// (`"wnn"` or `"rbf"`).
    pub fn validate(&self, section: &'static str) -> Result<(), ConfigError> {
        let c = Check(section);
        self.centres.validate(section)?;
        c.positive("dilation", self.dilation)?;
        c.non_negative("learning_rate", self.learning_rate)?;
        self.initial_weights
            .check_finite(section, "initial_weights")?;
        c.non_negative("leakage", self.leakage)?;
        check_bounds(
            section,
            ("weight_min", self.weight_min),
            ("weight_max", self.weight_max),
        )?;
        self.n_hat_initial.check_finite(section, "n_hat_initial")?;
        c.non_negative("n_learning_rate", self.n_learning_rate)?;
        c.non_negative("n_leakage", self.n_leakage)?;
        check_bounds(
            section,
            ("n_hat_min", self.n_hat_min),
            ("n_hat_max", self.n_hat_max),
        )?;
        if let Some(v) = self.rho_min {
            c.finite("rho_min", v)?;
        }
        Ok(())
    }
}

/// One coordinate's 1-D factors `f((x_k - c_l) / b)`, `[input][level]`.
pub type Factors = [[f64; MAX_LEVELS]; NETWORK_INPUTS];

/// Beyond this many dilations from a centre the shared form falls back to the direct one.
/// With every `|z| <= 16`, each 1-D Gaussian is at least `exp(-128)`, the common factor at least
/// `exp(-384)` and each product of ratios (a quotient of two Gaussians) at most `exp(128)`, so
/// nothing overflows or becomes subnormal on the way.
const SHARED_RANGE: f64 = 16.0;

/// An evenly spaced centre grid in units of the dilation, for the shared exponentials.
#[derive(Clone, Copy, Debug, PartialEq)]
struct EvenGrid {
    /// `delta = h / b`, the level spacing in units of the dilation.
    delta: f64,
    /// `delta^2 / 2`.
    half_delta_sq: f64,
    /// `q = exp(-delta^2)`, the constant ratio between successive ratios.
    ratio_step: f64,
}

impl EvenGrid {
    /// The grid of `centres` if they are evenly spaced (to 4 ulps of their magnitude).
    fn detect(centres: &[f64], inv_dilation: f64) -> Option<Self> {
        let l = centres.len();
        if l < 2 {
            // One level: no ratios, only the shared exponential.
            return Some(Self {
                delta: 0.0,
                half_delta_sq: 0.0,
                ratio_step: 1.0,
            });
        }
        let (first, last) = (centres[0], centres[l - 1]);
        let h = (last - first) / (l - 1) as f64;
        let scale = first.abs().max(last.abs());
        let even = centres
            .iter()
            .enumerate()
            .all(|(m, &c)| (first + m as f64 * h - c).abs() <= 4.0 * f64::EPSILON * scale);
        even.then(|| {
            let delta = h * inv_dilation;
            Self {
                delta,
                half_delta_sq: 0.5 * delta * delta,
                ratio_step: exp(-delta * delta),
            }
        })
    }
}

/// The scalars of the weight adaptation law.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Adaptation {
    learning_rate: f64,
    leakage: f64,
    weight_min: f64,
    weight_max: f64,
}

/// The node values `out[j] = f[0][l0] f[1][l1] f[2][l2]` (node order in the module docs) of
/// factors `f` on `L` levels, into `out[..L^3]`. `L` is a constant so that every loop here has a
/// known trip count (unrolled, no bounds checks); [`with_levels!`] picks it at run time.
#[inline]
fn fill_basis<const L: usize>(f: &Factors, out: &mut [f64; MAX_NODES]) {
    let mut j = 0;
    for &f0 in &f[0][..L] {
        for &f1 in &f[1][..L] {
            let f01 = f0 * f1;
            for &f2 in &f[2][..L] {
                out[j] = f01 * f2;
                j += 1;
            }
        }
    }
}

/// Calls `$body` with the const `$l` bound to the run-time level count `$levels` (1 to
/// [`MAX_LEVELS`]), so that the node loops are compiled once per grid size.
macro_rules! with_levels {
    ($levels:expr, $l:ident => $body:expr) => {
        match $levels {
            1 => {
                const $l: usize = 1;
                $body
            }
            2 => {
                const $l: usize = 2;
                $body
            }
            3 => {
                const $l: usize = 3;
                $body
            }
            4 => {
                const $l: usize = 4;
                $body
            }
            _ => {
                const $l: usize = MAX_LEVELS;
                $body
            }
        }
    };
}

/// One forward-Euler step of one coordinate's weights `w` into `out` (the first `omega.len()`
/// nodes), from the node values `omega` and the drive `ds_dedot |s|`, leaking toward `init`, then
/// projected. Returns whether every new weight is finite.
///
/// One flat pass over the nodes, so that the compiler vectorises it; leakage and clamp are only
/// applied when configured (they are the identity otherwise, but cost four operations a node).
#[inline]
fn euler_step(
    law: &Adaptation, init: f64, w: &[f64], omega: &[f64], drive: f64, period: f64, out: &mut [f64],
) -> bool {
    let gain = period * law.learning_rate * drive;
    let pull = period * law.leakage;
    let (lo, hi) = (law.weight_min, law.weight_max);
    let plain = law.leakage == 0.0 && lo == f64::NEG_INFINITY && hi == f64::INFINITY;
    let nodes = out.iter_mut().zip(w).zip(omega);
    if plain {
        // The paper's law: no leakage, no projection. The general form gives the same values
        // (only the sign of an exactly zero weight could differ).
        for ((next, &wj), &oj) in nodes {
            *next = wj + gain * oj;
        }
    } else {
        for ((next, &wj), &oj) in nodes {
            *next = (wj + gain * oj - pull * (wj - init)).clamp(lo, hi);
        }
    }
    // Separate pass: keeps the update loop free of the flag so that it vectorises.
    gain.is_finite() && out.iter().all(|v| v.is_finite())
}

/// An adaptive product-basis network per coordinate, estimating `rho_hat_i` (rad/s²).
///
/// Use [`WaveletNetwork`] (Mexican hat, the paper's WNN) or [`RbfNetwork`] (Gaussian). The
/// weights are double-buffered so that an adaptive step can be computed, checked and then made
/// current atomically (see [`AdaptivePart::prepare`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ProductNetwork<const N: usize, F: Wavelet> {
    setup: NetworkSetup<N>,
    /// Two weight buffers `[buffer][coordinate][node]`; `active` is current.
    weights: [[[f64; MAX_NODES]; N]; 2],
    active: usize,
    /// The node values `omega(x)` of the latest [`ProductNetwork::estimate`] per coordinate
    /// (scratch for the adaptive step).
    omega: [[f64; MAX_NODES]; N],
    basis: PhantomData<F>,
}

/// The paper's wavelet neural network (Mexican-hat product basis).
pub type WaveletNetwork<const N: usize> = ProductNetwork<N, MexicanHat>;

/// The Gaussian RBF network with the WNN's structure (ref. \[35\], Case 4).
pub type RbfNetwork<const N: usize> = ProductNetwork<N, Gaussian>;

impl<const N: usize, F: Wavelet> ProductNetwork<N, F> {
    /// Validates `params` (paths under `section`) and builds the network with every node of
    /// coordinate `i` at `initial_weights[i]`: [`configure`](Self::configure) on a blank.
    pub fn new(params: &NetworkParams, section: &'static str) -> Result<Self, ConfigError> {
        let mut net = Self::BLANK;
        net.configure(params, section)?;
        Ok(net)
    }

    /// [`new`](Self::new) in place: validates `params` and rebuilds this network from them,
    /// its arrays element by element, whatever it held before. On an error it is unchanged.
    pub fn configure(
        &mut self, params: &NetworkParams, section: &'static str,
    ) -> Result<(), ConfigError> {
        params.validate(section)?;
        NetworkSetup::<N>::new::<F>(params, section)?.place(self);
        Ok(())
    }

    fn reset_weights(&mut self) {
        for buffer in &mut self.weights {
            for (w, &init) in buffer.iter_mut().zip(&self.setup.initial) {
                w.fill(init);
            }
        }
        self.active = 0;
    }

    /// Hidden nodes per coordinate, `L^3`.
    pub fn nodes(&self) -> usize {
        let l = self.setup.levels.len();
        l * l * l
    }

    /// The centre levels.
    pub fn levels(&self) -> &[f64] {
        self.setup.levels.as_slice()
    }

    /// The 1-D factors `f((x_k - c_l) / b)` of input `x = (e, edot, s)`.
    #[inline]
    pub fn factors(&self, x: [f64; NETWORK_INPUTS]) -> Factors {
        let mut out = [[0.0; MAX_LEVELS]; NETWORK_INPUTS];
        for (row, &xk) in out.iter_mut().zip(&x) {
            for (f, &c) in row.iter_mut().zip(self.setup.levels.as_slice()) {
                *f = F::eval((xk - c) * self.setup.inv_dilation);
            }
        }
        out
    }

    /// Factors whose products are the node values: `omega_j(x) = f[0][l0] f[1][l1] f[2][l2]`.
    ///
    /// With shared exponentials (module docs) row `k` holds `p(z_kl) exp((z_km^2 - z_kl^2)/2)`
    /// (`m` the middle level) and row 0 also carries the common `exp(-(z_0m^2 + z_1m^2 + z_2m^2)/2)`,
    /// so the rows are not the 1-D factors themselves ([`ProductNetwork::factors`] gives those); otherwise they are the 1-D
    /// factors.
    pub fn node_factors(&self, x: [f64; NETWORK_INPUTS]) -> Factors {
        with_levels!(self.setup.levels.len(), L => self.node_factors_on::<L>(x))
    }

    /// [`ProductNetwork::node_factors`] on `L` levels (the number of levels).
    #[inline]
    fn node_factors_on<const L: usize>(&self, x: [f64; NETWORK_INPUTS]) -> Factors {
        let l = L;
        let Some(grid) = self.setup.shared else {
            return self.factors(x);
        };
        let centres = &self.setup.levels.as_slice()[..l];
        let mut z = [[0.0; MAX_LEVELS]; NETWORK_INPUTS];
        // Reference level: the middle one, so that the shared exponents stay small.
        let m = (l - 1) / 2;
        let mut envelope = 0.0;
        for (row, &xk) in z.iter_mut().zip(&x) {
            for (zl, &c) in row.iter_mut().zip(centres) {
                *zl = (xk - c) * self.setup.inv_dilation;
            }
            // z is monotone in the level: the ends bound every level.
            let near = |z: f64| z.abs() <= SHARED_RANGE; // false for NaN
            if !(near(row[0]) && near(row[l - 1])) {
                return self.factors(x); // far from every centre (or NaN): direct form
            }
            envelope += row[m] * row[m];
        }
        let q = grid.ratio_step;
        let mut out = [[0.0; MAX_LEVELS]; NETWORK_INPUTS];
        for (row, zk) in out.iter_mut().zip(&z) {
            row[m] = F::prefactor(zk[m]);
            if l == 1 {
                continue;
            }
            // Upwards: g_(m+j+1) = g_(m+j) r_j, r_0 = exp(delta z_m - delta^2/2), r_(j+1) = r_j q.
            let up = exp(grid.delta * zk[m] - grid.half_delta_sq);
            let (mut ratio, mut gaussian) = (up, 1.0);
            for level in m + 1..l {
                gaussian *= ratio;
                ratio *= q;
                row[level] = F::prefactor(zk[level]) * gaussian;
            }
            // Downwards: g_(m-j-1) = g_(m-j) s_j, s_0 = exp(-delta z_m - delta^2/2) = q / r_0.
            if m > 0 {
                let (mut ratio, mut gaussian) = (q / up, 1.0);
                for level in (0..m).rev() {
                    gaussian *= ratio;
                    ratio *= q;
                    row[level] = F::prefactor(zk[level]) * gaussian;
                }
            }
        }
        let common = exp(-0.5 * envelope);
        for f in &mut out[0][..l] {
            *f *= common;
        }
        out
    }

    /// Writes the node values `omega_j(x)` into `out[..nodes()]` (node order in the module docs).
    ///
    /// # Panics
    /// If `out` is shorter than [`ProductNetwork::nodes`].
    pub fn basis(&self, x: [f64; NETWORK_INPUTS], out: &mut [f64]) {
        let mut all = [0.0; MAX_NODES];
        let f = self.factors(x);
        with_levels!(self.setup.levels.len(), L => fill_basis::<L>(&f, &mut all));
        let nodes = self.nodes();
        out[..nodes].copy_from_slice(&all[..nodes]);
    }

    /// `psi^T omega` for the given weights and factors on `L` levels, sharing the factor
    /// products.
    #[inline]
    fn dot<const L: usize>(w: &[f64; MAX_NODES], f: &Factors) -> f64 {
        let mut total = 0.0;
        let mut j = 0;
        for &f0 in &f[0][..L] {
            let mut inner0 = 0.0;
            for &f1 in &f[1][..L] {
                let mut inner1 = 0.0;
                for &f2 in &f[2][..L] {
                    inner1 += w[j] * f2;
                    j += 1;
                }
                inner0 += f1 * inner1;
            }
            total += f0 * inner0;
        }
        total
    }

    /// [`ProductNetwork::estimate`] on `L` levels.
    #[inline]
    fn estimate_on<const L: usize>(&mut self, i: usize, x: [f64; NETWORK_INPUTS]) -> f64 {
        let f = self.node_factors_on::<L>(x);
        fill_basis::<L>(&f, &mut self.omega[i]);
        Self::dot::<L>(&self.weights[self.active][i], &f)
    }

    /// The estimate `rho_hat_i = psi_hat_i^T omega(x)` (rad/s²) for coordinate `i` at input
    /// `x = (e, edot, s)`; remembers the basis for the next adaptive step.
    #[inline]
    pub fn estimate(&mut self, i: usize, x: [f64; NETWORK_INPUTS]) -> f64 {
        with_levels!(self.setup.levels.len(), L => self.estimate_on::<L>(i, x))
    }

    /// The current weights of coordinate `i` (rad/s²), `nodes()` of them.
    pub fn weights(&self, i: usize) -> &[f64] {
        &self.weights[self.active][i][..self.nodes()]
    }

    /// Euclidean norm of coordinate `i`'s weights (rad/s²).
    pub fn weight_norm(&self, i: usize) -> f64 {
        sqrt(self.weights(i).iter().map(|w| w * w).sum())
    }

    /// A stand-alone adaptive step for coordinate `i`:
    /// `psi += period (nW drive omega(x) - sigma (psi - psi(0)))`, then projection, where
    /// `drive = ds_dedot |s|` (for NFTSM `b2 g2 |edot|^(g2-1) |s|`).
    ///
    /// The controllers use the equivalent two-phase [`AdaptivePart::prepare`]/`commit`.
    pub fn step(&mut self, i: usize, x: [f64; NETWORK_INPUTS], drive: f64, period: f64) {
        let nodes = self.nodes();
        let mut omega = [0.0; MAX_NODES];
        let f = self.node_factors(x);
        with_levels!(self.setup.levels.len(), L => fill_basis::<L>(&f, &mut omega));
        let w = &mut self.weights[self.active][i];
        let current = *w;
        let (law, init) = (&self.setup.law, self.setup.initial[i]);
        let omega = &omega[..nodes];
        euler_step(
            law,
            init,
            &current[..nodes],
            omega,
            drive,
            period,
            &mut w[..nodes],
        );
    }
}

impl<const N: usize, F: Wavelet> ProductNetwork<N, F> {
    /// [`AdaptivePart::prepare`] on `L` levels: writes the next weights straight into the
    /// inactive buffer (no copies).
    #[inline]
    fn prepare_on<const L: usize>(&mut self, ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        let [first, second] = &mut self.weights;
        let (current, next) = if self.active == 0 {
            (&*first, second)
        } else {
            (&*second, first)
        };
        let (law, initial, omega) = (&self.setup.law, &self.setup.initial, &self.omega);
        let nodes = L * L * L;
        for i in 0..N {
            let (w, om) = (&current[i][..nodes], &omega[i][..nodes]);
            let out = &mut next[i][..nodes];
            if self.setup.freeze_when_saturated && ctx.saturated[i] {
                out.copy_from_slice(w);
                continue;
            }
            let drive = ctx.ds_dedot[i] * ctx.s[i].abs();
            if !euler_step(law, initial[i], w, om, drive, ctx.period, out) {
                return Err(ControlError::NonFiniteOutput {
                    field: "weights",
                    index: i,
                });
            }
        }
        Ok(())
    }
}

impl<const N: usize, F: Wavelet> UncertaintyBound<N> for ProductNetwork<N, F> {
    #[inline]
    fn bound(&mut self, i: usize, e: f64, edot: f64, s: f64) -> f64 {
        let rho_hat = self.estimate(i, [e, edot, s]);
        // The floor, written so that a NaN estimate stays NaN (and is reported).
        if rho_hat < self.setup.rho_min {
            self.setup.rho_min
        } else {
            rho_hat
        }
    }

    fn weight_norms(&self) -> Option<Vector<N>> {
        Some(Vector::from_fn(|i, _| self.weight_norm(i)))
    }
}

impl<const N: usize, F: Wavelet> AdaptivePart<N> for ProductNetwork<N, F> {
    fn prepare(&mut self, ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        with_levels!(self.setup.levels.len(), L => self.prepare_on::<L>(ctx))
    }

    fn commit(&mut self) {
        self.active = 1 - self.active;
    }

    fn reset(&mut self) {
        self.reset_weights();
    }

    fn reports(&self) -> bool {
        true
    }
}

mod setup;
#[cfg(test)]
mod tests;
