//! Product-basis networks that estimate the uncertainty bound `rho_hat` (SPEC §3; paper eq. 20–23):
//! the Mexican-hat wavelet network (WNN) and the Gaussian RBF network with the same structure.
//!
//! One network per coordinate `i`, input `x_i = (e_i, edot_i, s_i)`, hidden nodes on the grid of
//! centres `{c_1, …, c_L}^3` (SPEC: `{-1, 0, 1}^3`, 27 nodes), common dilation `b`:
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
//! Weights live in a fixed-capacity array ([`MAX_NODES`] per coordinate): no allocation, ever.

use crate::context::StepContext;
use crate::error::{Check, ConfigError, ConfigRule};
use crate::estimator::UncertaintyBound;
use crate::interface::ControlError;
use crate::list::{CentreLevels, MAX_LEVELS, PerCoordinate};
use core::marker::PhantomData;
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
    /// `f(z)`, dimensionless.
    fn eval(z: f64) -> f64;
}

/// The Mexican hat `f(z) = (1 - z^2) exp(-z^2 / 2)` (paper eq. 20), the WNN's mother wavelet.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MexicanHat;

impl Wavelet for MexicanHat {
    const NAME: &'static str = "mexican_hat";
    #[inline]
    fn eval(z: f64) -> f64 {
        let z2 = z * z;
        (1.0 - z2) * exp(-0.5 * z2)
    }
}

/// The Gaussian `f(z) = exp(-z^2 / 2)`, whose product is the RBF `exp(-|x - c|^2 / (2 b^2))`
/// (SPEC §3, NFTSMC-RBF).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gaussian;

impl Wavelet for Gaussian {
    const NAME: &'static str = "gaussian";
    #[inline]
    fn eval(z: f64) -> f64 {
        exp(-0.5 * z * z)
    }
}

/// Parameters of an adaptive network estimator and of the adaptive gain `N_hat` that goes with it
/// (SPEC §3; the `wnn` or `rbf` table of a scenario file).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct NetworkParams {
    /// 1-D centre levels `c_l`, applied to each of the inputs `(e, edot, s)` (rad, rad/s, rad);
    /// 1 to 5 strictly increasing values. SPEC `[-1, 0, 1]` (27 nodes).
    pub centres: CentreLevels,
    /// Common dilation (width) `b`, positive, same unit as the inputs; SPEC 2, typical 0.5–5.
    pub dilation: f64,
    /// Weight learning rate `nW` (1/s per unit of `ds_dedot |s|`), non-negative (0 freezes the
    /// weights); SPEC 0.01, typical 1e-3–1.
    pub learning_rate: f64,
    /// Initial weight `psi_hat_i(0)` (rad/s²) on every node of coordinate `i`: one value or one
    /// per coordinate. SPEC `[0.1, 0.2, 0.5]` (so the default fits 3-coordinate robots only).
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
    /// Initial adaptive gain `N_hat(0)` (1/s²): one value or one per coordinate; SPEC 20.
    pub n_hat_initial: PerCoordinate,
    /// Gain learning rate `nN` (1/s per unit of `ds_dedot s^2`), non-negative; SPEC 0.01.
    pub n_learning_rate: f64,
    /// Leakage (1/s) pulling `N_hat` back to `N_hat(0)`, non-negative; 0 is off (the paper).
    pub n_leakage: f64,
    /// Projection: lower bound on `N_hat` (1/s²); none by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub n_hat_min: Option<f64>,
    /// Projection: upper bound on `N_hat` (1/s²); none by default.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub n_hat_max: Option<f64>,
}

impl Default for NetworkParams {
    /// SPEC §3 / Table 5: centres `{-1, 0, 1}`, `b = 2`, `nW = 0.01`, `psi_hat(0) = [0.1, 0.2, 0.5]`,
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
        }
    }
}

/// Checks an optional `[min, max]` pair and returns it with infinite defaults.
pub(crate) fn check_bounds(
    section: &'static str,
    (min_name, min): (&'static str, Option<f64>),
    (max_name, max): (&'static str, Option<f64>),
) -> Result<(f64, f64), ConfigError> {
    let c = Check(section);
    if let Some(v) = min {
        c.finite(min_name, v)?;
    }
    if let Some(v) = max {
        c.finite(max_name, v)?;
    }
    let (lo, hi) = (
        min.unwrap_or(f64::NEG_INFINITY),
        max.unwrap_or(f64::INFINITY),
    );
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

/// Resolves a per-coordinate initial value and checks it lies in `[lo, hi]`.
pub(crate) fn resolve_within<const N: usize>(
    values: &PerCoordinate,
    section: &'static str,
    field: &'static str,
    (lo_name, lo): (&'static str, f64),
    (hi_name, hi): (&'static str, f64),
) -> Result<[f64; N], ConfigError> {
    values.check_finite(section, field)?;
    let out = values.resolve::<N>(section, field)?;
    let index = |i: usize| if values.is_broadcast() { 0 } else { i };
    for (i, &v) in out.iter().enumerate() {
        if v < lo {
            let rule = ConfigRule::AtLeast {
                other: lo_name,
                bound: lo,
            };
            return Err(ConfigError::number(section, field, v, rule).at(index(i)));
        }
        if v > hi {
            let rule = ConfigRule::AtMost {
                other: hi_name,
                bound: hi,
            };
            return Err(ConfigError::number(section, field, v, rule).at(index(i)));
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
        Ok(())
    }
}

/// One coordinate's 1-D factors `f((x_k - c_l) / b)`, `[input][level]`.
pub type Factors = [[f64; MAX_LEVELS]; NETWORK_INPUTS];

/// The scalars of the weight adaptation law.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Adaptation {
    learning_rate: f64,
    leakage: f64,
    weight_min: f64,
    weight_max: f64,
}

/// One forward-Euler step of one coordinate's weights `w` into `out` (first `l^3` nodes), from
/// the factors `f` and the drive `ds_dedot |s|`, leaking toward `init`, then projected. Returns
/// whether every new weight is finite.
#[inline]
#[allow(clippy::too_many_arguments)]
fn euler_step(
    law: &Adaptation,
    l: usize,
    init: f64,
    w: &[f64; MAX_NODES],
    f: &Factors,
    drive: f64,
    period: f64,
    out: &mut [f64; MAX_NODES],
) -> bool {
    let gain = period * law.learning_rate * drive;
    let pull = period * law.leakage;
    let (lo, hi) = (law.weight_min, law.weight_max);
    let mut finite = gain.is_finite();
    let mut j = 0;
    for &f0 in &f[0][..l] {
        for &f1 in &f[1][..l] {
            let g01 = gain * f0 * f1;
            for &f2 in &f[2][..l] {
                let v = (w[j] + g01 * f2 - pull * (w[j] - init)).clamp(lo, hi);
                finite &= v.is_finite();
                out[j] = v;
                j += 1;
            }
        }
    }
    finite
}

/// An adaptive product-basis network per coordinate, estimating `rho_hat_i` (rad/s²).
///
/// Use [`WaveletNetwork`] (Mexican hat, the paper's WNN) or [`RbfNetwork`] (Gaussian). The
/// weights are double-buffered so that an adaptive step can be computed, checked and then made
/// current atomically (see [`UncertaintyBound::prepare`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ProductNetwork<const N: usize, F: Wavelet> {
    levels: CentreLevels,
    inv_dilation: f64,
    law: Adaptation,
    initial: [f64; N],
    /// Two weight buffers `[buffer][coordinate][node]`; `active` is current.
    weights: [[[f64; MAX_NODES]; N]; 2],
    active: usize,
    /// The factors of the latest [`ProductNetwork::estimate`] per coordinate (scratch).
    factors: [Factors; N],
    basis: PhantomData<F>,
}

/// The paper's wavelet neural network (Mexican-hat product basis).
pub type WaveletNetwork<const N: usize> = ProductNetwork<N, MexicanHat>;

/// The Gaussian RBF network with the WNN's structure (ref. \[35\], Case 4).
pub type RbfNetwork<const N: usize> = ProductNetwork<N, Gaussian>;

impl<const N: usize, F: Wavelet> ProductNetwork<N, F> {
    /// Validates `params` (paths under `section`) and builds the network with every node of
    /// coordinate `i` at `initial_weights[i]`.
    pub fn new(params: &NetworkParams, section: &'static str) -> Result<Self, ConfigError> {
        params.validate(section)?;
        let (weight_min, weight_max) = check_bounds(
            section,
            ("weight_min", params.weight_min),
            ("weight_max", params.weight_max),
        )?;
        let initial = resolve_within::<N>(
            &params.initial_weights,
            section,
            "initial_weights",
            ("weight_min", weight_min),
            ("weight_max", weight_max),
        )?;
        let mut net = Self {
            levels: params.centres,
            inv_dilation: 1.0 / params.dilation,
            law: Adaptation {
                learning_rate: params.learning_rate,
                leakage: params.leakage,
                weight_min,
                weight_max,
            },
            initial,
            weights: [[[0.0; MAX_NODES]; N]; 2],
            active: 0,
            factors: [[[0.0; MAX_LEVELS]; NETWORK_INPUTS]; N],
            basis: PhantomData,
        };
        net.reset_weights();
        Ok(net)
    }

    fn reset_weights(&mut self) {
        for buffer in &mut self.weights {
            for (w, &init) in buffer.iter_mut().zip(&self.initial) {
                *w = [init; MAX_NODES];
            }
        }
        self.active = 0;
    }

    /// Hidden nodes per coordinate, `L^3`.
    pub fn nodes(&self) -> usize {
        let l = self.levels.len();
        l * l * l
    }

    /// The centre levels.
    pub fn levels(&self) -> &[f64] {
        self.levels.as_slice()
    }

    /// The 1-D factors `f((x_k - c_l) / b)` of input `x = (e, edot, s)`.
    #[inline]
    pub fn factors(&self, x: [f64; NETWORK_INPUTS]) -> Factors {
        let mut out = [[0.0; MAX_LEVELS]; NETWORK_INPUTS];
        for (row, &xk) in out.iter_mut().zip(&x) {
            for (f, &c) in row.iter_mut().zip(self.levels.as_slice()) {
                *f = F::eval((xk - c) * self.inv_dilation);
            }
        }
        out
    }

    /// Writes the node values `omega_j(x)` into `out[..nodes()]` (node order in the module docs).
    ///
    /// # Panics
    /// If `out` is shorter than [`ProductNetwork::nodes`].
    pub fn basis(&self, x: [f64; NETWORK_INPUTS], out: &mut [f64]) {
        let f = self.factors(x);
        let l = self.levels.len();
        let mut j = 0;
        for &f0 in &f[0][..l] {
            for &f1 in &f[1][..l] {
                for &f2 in &f[2][..l] {
                    out[j] = f0 * f1 * f2;
                    j += 1;
                }
            }
        }
    }

    /// `psi^T omega` for the given weights and factors, sharing the factor products.
    #[inline]
    fn dot(l: usize, w: &[f64; MAX_NODES], f: &Factors) -> f64 {
        let mut total = 0.0;
        let mut j = 0;
        for &f0 in &f[0][..l] {
            let mut inner0 = 0.0;
            for &f1 in &f[1][..l] {
                let mut inner1 = 0.0;
                for &f2 in &f[2][..l] {
                    inner1 += w[j] * f2;
                    j += 1;
                }
                inner0 += f1 * inner1;
            }
            total += f0 * inner0;
        }
        total
    }

    /// The estimate `rho_hat_i = psi_hat_i^T omega(x)` (rad/s²) for coordinate `i` at input
    /// `x = (e, edot, s)`; remembers the basis for the next adaptive step.
    #[inline]
    pub fn estimate(&mut self, i: usize, x: [f64; NETWORK_INPUTS]) -> f64 {
        self.factors[i] = self.factors(x);
        Self::dot(
            self.levels.len(),
            &self.weights[self.active][i],
            &self.factors[i],
        )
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
    /// The controllers use the equivalent two-phase [`UncertaintyBound::prepare`]/`commit`.
    pub fn step(&mut self, i: usize, x: [f64; NETWORK_INPUTS], drive: f64, period: f64) {
        let f = self.factors(x);
        let w = &mut self.weights[self.active][i];
        let current = *w;
        let l = self.levels.len();
        euler_step(
            &self.law,
            l,
            self.initial[i],
            &current,
            &f,
            drive,
            period,
            w,
        );
    }
}

impl<const N: usize, F: Wavelet> UncertaintyBound<N> for ProductNetwork<N, F> {
    #[inline]
    fn bound(&mut self, i: usize, e: f64, edot: f64, s: f64) -> f64 {
        self.estimate(i, [e, edot, s])
    }

    fn prepare(&mut self, ctx: &StepContext<'_, N>) -> Result<(), ControlError> {
        // Write the next weights straight into the inactive buffer (no copies).
        let l = self.levels.len();
        let [first, second] = &mut self.weights;
        let (current, next) = if self.active == 0 {
            (&*first, second)
        } else {
            (&*second, first)
        };
        for i in 0..N {
            let drive = ctx.ds_dedot[i] * ctx.s[i].abs();
            let (w, f, init) = (&current[i], &self.factors[i], self.initial[i]);
            if !euler_step(&self.law, l, init, w, f, drive, ctx.period, &mut next[i]) {
                return Err(ControlError::NonFiniteOutput {
                    field: "weights",
                    index: i,
                });
            }
        }
        Ok(())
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

    fn weight_norms(&self) -> Option<Vector<N>> {
        Some(Vector::from_fn(|i, _| self.weight_norm(i)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mother_functions_by_hand() {
        // f(0) = 1; f(1) = 0; f(0.5) = 0.75 e^-0.125 = 0.6618726769384466;
        // f(2) = -3 e^-2 = -0.40600584970983811.
        assert_eq!(MexicanHat::eval(0.0), 1.0);
        assert_eq!(MexicanHat::eval(1.0), 0.0);
        assert_relative_eq!(MexicanHat::eval(0.5), 0.6618726769384466, epsilon = 1e-15);
        assert_relative_eq!(MexicanHat::eval(-2.0), -0.4060058497098381, epsilon = 1e-15);
        // Gaussian: g(0) = 1, g(1) = e^-0.5 = 0.6065306597126334.
        assert_eq!(Gaussian::eval(0.0), 1.0);
        assert_relative_eq!(Gaussian::eval(-1.0), 0.6065306597126334, epsilon = 1e-15);
    }

    #[test]
    fn product_basis_by_hand() {
        let net = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
        assert_eq!(net.nodes(), 27);
        let mut omega = [0.0; 27];
        // x = (0, 1, 1), b = 2. Node 13 = (l0, l1, l2) = (1, 1, 1), centre (0, 0, 0):
        //   z = (0, 0.5, 0.5): omega = 1 * 0.75 e^-0.125 * 0.75 e^-0.125 = 0.5625 e^-0.25
        //     = 0.43807544047766522.
        // Node 26 = (2, 2, 2), centre (1, 1, 1): z = (-0.5, 0, 0): 0.75 e^-0.125 = 0.66187267693844.
        // Node 0 = (0, 0, 0), centre (-1, -1, -1): z = (0.5, 1, 1): 0 (f(1) = 0).
        net.basis([0.0, 1.0, 1.0], &mut omega);
        assert_relative_eq!(omega[13], 0.5625 * (-0.25f64).exp(), epsilon = 1e-15);
        assert_relative_eq!(omega[13], 0.4380754404776652, epsilon = 1e-15);
        assert_relative_eq!(omega[26], 0.6618726769384466, epsilon = 1e-15);
        assert_eq!(omega[0], 0.0);
        // Gaussian at node 13: exp(-(0 + 0.25 + 0.25)/2) = e^-0.25 = 0.7788007830714049.
        let rbf = RbfNetwork::<3>::new(&NetworkParams::default(), "rbf").unwrap();
        rbf.basis([0.0, 1.0, 1.0], &mut omega);
        assert_relative_eq!(omega[13], 0.7788007830714049, epsilon = 1e-15);
    }

    #[test]
    fn estimate_is_weights_dot_basis() {
        let mut net = WaveletNetwork::<3>::new(&NetworkParams::default(), "wnn").unwrap();
        let x = [0.3, -0.7, 1.1];
        let mut omega = [0.0; 27];
        net.basis(x, &mut omega);
        for (i, w0) in [0.1, 0.2, 0.5].into_iter().enumerate() {
            let direct: f64 = omega.iter().map(|o| w0 * o).sum();
            assert_relative_eq!(net.estimate(i, x), direct, epsilon = 1e-14);
        }
    }

    #[test]
    fn validation_names_fields() {
        let p = NetworkParams {
            dilation: 0.0,
            ..NetworkParams::default()
        };
        assert_eq!(
            WaveletNetwork::<3>::new(&p, "wnn").unwrap_err().to_string(),
            "`wnn.dilation` = 0: expected positive"
        );
        let p = NetworkParams {
            weight_max: Some(0.15),
            ..NetworkParams::default()
        };
        assert_eq!(
            WaveletNetwork::<3>::new(&p, "wnn").unwrap_err().to_string(),
            "`wnn.initial_weights[1]` = 0.2: expected <= weight_max (= 0.15)"
        );
        assert_eq!(
            WaveletNetwork::<2>::new(&NetworkParams::default(), "wnn")
                .unwrap_err()
                .to_string(),
            "`wnn.initial_weights` = 3 values: expected 1 value or 2 values (one per coordinate)"
        );
    }
}
