//! Sliding surfaces `s = sigma(e, edot)` per coordinate, with their analytic derivative terms
//! (docs/SPEC.md §3; paper eq. 13–16).
//!
//! Every surface here is a function of one coordinate's error `e = q - q_d` (rad) and its rate
//! `edot` (rad/s). Along any motion
//!
//! ```text
//! sdot = drift + ds_dedot * eddot,    drift = (∂s/∂e) edot,    ds_dedot = ∂s/∂edot >= 0,
//! ```
//!
//! and the *equivalent acceleration* `eq_accel` is the value of `eddot` that makes `sdot = 0`,
//! written analytically so that it stays finite where `ds_dedot = 0` (nonsingular surfaces).
//! A controller then asks for `eddot = eq_accel + r` with `r` from a reaching law, so that
//! `sdot = ds_dedot * (r + Gamma)` under a lumped uncertainty `Gamma` (paper eq. 24).
//!
//! Fractional powers always go through `|x|`. Each surface names its exponents once
//! ([`Surface::powers`]); a controller classifies them at construction ([`Exponent`]), so that
//! the paper's `|e|^(g1-1) = |e|` (`g1 = 2`) and `|edot|^(2/3)`, `|edot|^(1/3)` (`g2 = 5/3`) cost a
//! product and one `cbrt` instead of three general `powf` per coordinate.

use crate::error::{Check, ConfigError};
use spacearm_model::math::{Exponent, sign};

/// The terms of a sliding surface at one state of one coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SurfaceTerms {
    /// The sliding variable `s` (the surface's unit: rad for `e`-led surfaces, rad/s for
    /// `edot`-led ones).
    pub s: f64,
    /// `(∂s/∂e) edot`: the part of `sdot` that does not depend on `eddot` (unit of `s` per s).
    pub drift: f64,
    /// `∂s/∂edot >= 0`: how strongly `eddot` drives `sdot` (unit of `s` per rad/s). For the NFTSM
    /// surface this is the paper's `b2 g2 |edot|^(g2-1)`; the adaptive laws use it as their drive.
    pub ds_dedot: f64,
    /// The equivalent acceleration (rad/s²): `drift + ds_dedot * eq_accel = 0`.
    pub eq_accel: f64,
    /// Whether a singular term was guarded at this state (classic and fast TSM near `e = 0`).
    pub guarded: bool,
}

/// The exponents a surface raises `|e|` or `|edot|` to, classified once; unused slots are
/// [`Exponent::ONE`]. See [`Surface::powers`].
pub type SurfacePowers = [Exponent; 3];

/// A sliding surface, the same law on every coordinate.
pub trait Surface {
    /// Evaluates the surface and its derivative terms at error `e` (rad), rate `edot` (rad/s).
    fn eval(&self, e: f64, edot: f64) -> SurfaceTerms;

    /// The surface's exponents, classified ([`Exponent::new`]); a controller calls this once at
    /// construction and passes the result to every [`Surface::eval_with`]. The default (no
    /// powers) suits surfaces without fractional powers.
    fn powers(&self) -> SurfacePowers {
        [Exponent::ONE; 3]
    }

    /// [`Surface::eval`] with the exponents precomputed by [`Surface::powers`] of this same
    /// surface: the per-sample path. The default ignores them and calls `eval`.
    fn eval_with(&self, powers: &SurfacePowers, e: f64, edot: f64) -> SurfaceTerms {
        let _ = powers;
        self.eval(e, edot)
    }
}

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Linear surface `s = edot + lambda e` (rad/s): asymptotic convergence with time constant
/// `1/lambda` on the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Linear {
    /// Slope `lambda` (1/s), positive; typical 1–20.
    pub lambda: f64,
}

impl Default for Linear {
    fn default() -> Self {
        Self { lambda: 1.0 }
    }
}

impl Linear {
    /// Checks the parameters (paths under `surface`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        Check("surface").positive("lambda", self.lambda)
    }
}

impl Surface for Linear {
    fn eval(&self, e: f64, edot: f64) -> SurfaceTerms {
        SurfaceTerms {
            s: edot + self.lambda * e,
            drift: self.lambda * edot,
            ds_dedot: 1.0,
            eq_accel: -self.lambda * edot,
            guarded: false,
        }
    }
}

/// `beta r max(|e|, e_min)^(r-1)`: the classic TSM's singular gain with `0 < r < 1`, guarded.
///
/// Returns the gain and whether the guard changed it (only counted when `edot != 0`, i.e. when
/// the singular term `|e|^(r-1) edot` would have been evaluated at a non-zero rate).
/// `r_minus_one` is the exponent `r - 1`.
#[inline]
fn guarded_terminal_gain(
    beta: f64, r: f64, r_minus_one: &Exponent, e_min: f64, e: f64, edot: f64,
) -> (f64, bool) {
    let ae = e.abs();
    let guarded = ae < e_min && edot != 0.0;
    (beta * r * r_minus_one.pow(ae.max(e_min)), guarded)
}

/// Classic terminal sliding surface (TSM) `s = edot + beta sig(e)^r`, `r = q/p` in `(0, 1)`
/// (rad/s; docs/SPEC.md §3, paper's introduction): the parameters of the `tsmc` kind's `surface` table.
/// It is evaluated as the [`FastTsm`] with `alpha = 0` (`FastTsm::from(tsm)`).
///
/// Its equivalent control contains `beta r |e|^(r-1) edot`, which is unbounded as `e -> 0` with
/// `edot != 0` (the TSM singularity). Here `|e|` is floored at `singularity_threshold` inside that
/// term; every guarded evaluation is flagged in [`SurfaceTerms::guarded`] and counted by the
/// controller ([`crate::Signals::singular_guard_hits`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Tsm {
    /// Gain `beta` (rad^(1-r)/s), positive; typical 0.5–5.
    pub beta: f64,
    /// Exponent `r = q/p` in `(0, 1)` (with odd `q < p` in the classic papers); typical 0.5–0.8.
    pub exponent: f64,
    /// Floor `e_min` (rad) on `|e|` inside the singular term, positive; typical 1e-8–1e-4.
    pub singularity_threshold: f64,
}

impl Default for Tsm {
    /// `beta = 1`, `r = 3/5` (the reciprocal of Case 1's `p/q = 5/3`), `e_min = 1e-6 rad`
    /// **\[choice\]**: far below the 1e-3 rad convergence threshold, and it caps the singular gain
    /// at `beta r e_min^(r-1) ≈ 151 /s`, so the sampled loop stays well damped for `Tc <= 1e-3 s`.
    /// (The sliding precision at `Tc = 1e-4 s` is about 1e-7 rad, so in steady state the guard is
    /// active and counted on most samples.)
    fn default() -> Self {
        Self {
            beta: 1.0,
            exponent: 3.0 / 5.0,
            singularity_threshold: 1e-6,
        }
    }
}

impl Tsm {
    /// Checks the parameters (paths under `surface`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("surface");
        c.positive("beta", self.beta)?;
        c.open("exponent", self.exponent, 0.0, 1.0)?;
        c.positive("singularity_threshold", self.singularity_threshold)
    }
}

impl From<Tsm> for FastTsm {
    /// The classic surface is the fast one without its linear term: `alpha = 0`.
    fn from(t: Tsm) -> Self {
        Self {
            alpha: 0.0,
            beta: t.beta,
            exponent: t.exponent,
            singularity_threshold: t.singularity_threshold,
        }
    }
}

/// Fast terminal sliding surface (FTSM) `s = edot + alpha e + beta sig(e)^r`, `0 < r < 1`
/// (rad/s; docs/SPEC.md §3). The linear term speeds up convergence far from the origin; the singular
/// term is guarded (see [`Tsm`]). With `alpha = 0` it is the classic [`Tsm`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct FastTsm {
    /// Linear gain `alpha` (1/s), positive; typical 0.5–10.
    pub alpha: f64,
    /// Terminal gain `beta` (rad^(1-r)/s), positive; typical 0.5–5.
    pub beta: f64,
    /// Exponent `r = q/p` in `(0, 1)`; typical 0.5–0.8.
    pub exponent: f64,
    /// Floor `e_min` (rad) on `|e|` inside the singular term, positive; typical 1e-8–1e-4.
    pub singularity_threshold: f64,
}

impl Default for FastTsm {
    /// `alpha = 1`, `beta = 1`, `r = 3/5`, `e_min = 1e-6 rad` **\[choice\]**, as for [`Tsm`].
    fn default() -> Self {
        Self {
            alpha: 1.0,
            beta: 1.0,
            exponent: 3.0 / 5.0,
            singularity_threshold: 1e-6,
        }
    }
}

impl FastTsm {
    /// Checks the parameters (paths under `surface`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("surface");
        c.positive("alpha", self.alpha)?;
        c.positive("beta", self.beta)?;
        c.open("exponent", self.exponent, 0.0, 1.0)?;
        c.positive("singularity_threshold", self.singularity_threshold)
    }
}

impl Surface for FastTsm {
    fn eval(&self, e: f64, edot: f64) -> SurfaceTerms {
        self.eval_with(&self.powers(), e, edot)
    }

    /// `[r, r - 1, -]`.
    fn powers(&self) -> SurfacePowers {
        let r = self.exponent;
        [Exponent::new(r), Exponent::new(r - 1.0), Exponent::ONE]
    }

    #[inline]
    fn eval_with(&self, p: &SurfacePowers, e: f64, edot: f64) -> SurfaceTerms {
        let r = self.exponent;
        let s = edot + self.alpha * e + self.beta * p[0].pow(e.abs()) * sign(e);
        let e_min = self.singularity_threshold;
        let (k, guarded) = guarded_terminal_gain(self.beta, r, &p[1], e_min, e, edot);
        let drift = (self.alpha + k) * edot;
        SurfaceTerms {
            s,
            drift,
            ds_dedot: 1.0,
            eq_accel: -drift,
            guarded,
        }
    }
}

/// Nonsingular terminal sliding surface (NTSM, Feng–Yu–Man 2002)
/// `s = e + (1/beta) sig(edot)^r`, `r = p/q` in `(1, 2)` (rad; docs/SPEC.md §3).
///
/// `ds_dedot = (r/beta) |edot|^(r-1)` and `eq_accel = -beta (1/r) sig(edot)^(2-r)`: both have
/// non-negative exponents, so nothing is singular.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Ntsm {
    /// Gain `beta` (rad^(r-1)/s^r, so that `s` is in rad), positive; typical 0.5–5.
    pub beta: f64,
    /// Exponent `r = p/q` in `(1, 2)`; typical 1.2–1.8.
    pub exponent: f64,
}

impl Default for Ntsm {
    /// Case 1's TSMC: `beta = 1`, `p/q = 5/3` (docs/SPEC.md §3 **\[choice\]**).
    fn default() -> Self {
        Self {
            beta: 1.0,
            exponent: 5.0 / 3.0,
        }
    }
}

impl Ntsm {
    /// Checks the parameters (paths under `surface`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("surface");
        c.positive("beta", self.beta)?;
        c.open("exponent", self.exponent, 1.0, 2.0)
    }
}

impl Surface for Ntsm {
    fn eval(&self, e: f64, edot: f64) -> SurfaceTerms {
        self.eval_with(&self.powers(), e, edot)
    }

    /// `[r - 1, 2 - r, -]` (Case 1: `2/3` and `1/3`, one `cbrt`).
    fn powers(&self) -> SurfacePowers {
        let r = self.exponent;
        [
            Exponent::new(r - 1.0),
            Exponent::new(2.0 - r),
            Exponent::ONE,
        ]
    }

    #[inline]
    fn eval_with(&self, p: &SurfacePowers, e: f64, edot: f64) -> SurfaceTerms {
        let r = self.exponent;
        let ad = edot.abs();
        let (pd, pq) = p[0].pow_pair(&p[1], ad); // |edot|^(r-1), |edot|^(2-r)
        SurfaceTerms {
            s: e + pd * edot / self.beta, // (1/beta) |edot|^r sign(edot)
            drift: edot,
            ds_dedot: r * pd / self.beta,
            eq_accel: -self.beta / r * pq * sign(edot),
            guarded: false,
        }
    }
}

/// The paper's nonsingular fast terminal sliding surface (NFTSM, eq. 13)
/// `s = e + b1 sig(e)^g1 + b2 sig(edot)^g2`, `1 < g2 < 2`, `g1 > g2` (rad; docs/SPEC.md §3).
///
/// Derivative terms (eq. 14, 16): `drift = (1 + b1 g1 |e|^(g1-1)) edot`,
/// `ds_dedot = b2 g2 |edot|^(g2-1)`, and
/// `eq_accel = -(1/(b2 g2)) (1 + b1 g1 |e|^(g1-1)) sig(edot)^(2-g2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Nftsm {
    /// Gain `b1` of the fast term `sig(e)^g1` (rad^(1-g1)), positive; paper 1, typical 0.5–2.
    pub b1: f64,
    /// Gain `b2` of the rate term `sig(edot)^g2` (rad^(1-g2) s^g2), positive; paper 1, typical 0.5–2.
    pub b2: f64,
    /// Exponent `g1 > g2` of the fast term; paper 2.
    pub g1: f64,
    /// Exponent `g2` in `(1, 2)` of the rate term; paper 5/3, typical 1.3–1.9.
    pub g2: f64,
}

impl Default for Nftsm {
    /// The paper's values: `b1 = b2 = 1`, `g1 = 2`, `g2 = 5/3` (docs/SPEC.md §3).
    fn default() -> Self {
        Self {
            b1: 1.0,
            b2: 1.0,
            g1: 2.0,
            g2: 5.0 / 3.0,
        }
    }
}

impl Nftsm {
    /// Checks the parameters (paths under `surface`): `b1, b2 > 0`, `g2` in `(1, 2)`, `g1 > g2`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = Check("surface");
        c.positive("b1", self.b1)?;
        c.positive("b2", self.b2)?;
        c.open("g2", self.g2, 1.0, 2.0)?;
        c.greater("g1", self.g1, "g2", self.g2)
    }
}

impl Surface for Nftsm {
    fn eval(&self, e: f64, edot: f64) -> SurfaceTerms {
        self.eval_with(&self.powers(), e, edot)
    }

    /// `[g1 - 1, g2 - 1, 2 - g2]`: for the paper's `g1 = 2`, `g2 = 5/3` that is `1`, `2/3`, `1/3`,
    /// so one `cbrt` per coordinate and no `powf`.
    fn powers(&self) -> SurfacePowers {
        [
            Exponent::new(self.g1 - 1.0),
            Exponent::new(self.g2 - 1.0),
            Exponent::new(2.0 - self.g2),
        ]
    }

    #[inline]
    fn eval_with(&self, p: &SurfacePowers, e: f64, edot: f64) -> SurfaceTerms {
        let (ae, ad) = (e.abs(), edot.abs());
        // Three powers; sig(x)^a is rebuilt from them as |x|^(a-1) x.
        let pe = p[0].pow(ae); // |e|^(g1-1)
        let (pd, pq) = p[1].pow_pair(&p[2], ad); // |edot|^(g2-1), |edot|^(2-g2)
        let b2g2 = self.b2 * self.g2;
        let lead = 1.0 + self.b1 * self.g1 * pe;
        SurfaceTerms {
            s: e + self.b1 * pe * e + self.b2 * pd * edot,
            drift: lead * edot,
            ds_dedot: b2g2 * pd,
            eq_accel: -lead * pq * sign(edot) / b2g2,
            guarded: false,
        }
    }
}

#[cfg(test)]
mod tests {
    //! Hand-computed values. Where a power is not exact, it is written out in the comment.
    use super::*;
    use crate::error::ConfigPath;
    use approx::assert_relative_eq;

    const EPS: f64 = 1e-14;

    #[test]
    fn linear_by_hand() {
        // lambda = 2, e = 0.5, edot = -3: s = -3 + 1 = -2, drift = 2 * -3 = -6, eq = 6.
        let t = Linear { lambda: 2.0 }.eval(0.5, -3.0);
        assert_eq!(
            (t.s, t.drift, t.ds_dedot, t.eq_accel),
            (-2.0, -6.0, 1.0, 6.0)
        );
        // The per-sample path (the trait's defaults: no powers) gives the same terms.
        let linear = Linear { lambda: 2.0 };
        let u = linear.eval_with(&linear.powers(), 0.5, -3.0);
        assert_eq!(
            (u.s, u.drift, u.ds_dedot, u.eq_accel),
            (t.s, t.drift, t.ds_dedot, t.eq_accel)
        );
        // lambda must be positive.
        assert!(linear.validate().is_ok());
        for lambda in [0.0, -1.0, f64::NAN] {
            let e = Linear { lambda }.validate().unwrap_err();
            assert_eq!(e.path, ConfigPath::new("surface", "lambda"), "{lambda}");
        }
    }

    #[test]
    fn nftsm_by_hand() {
        // Paper surface b1 = b2 = 1, g1 = 2, g2 = 5/3 at e = -0.5, edot = 8:
        //   sig(e)^2 = -0.25; |8|^(2/3) = 4, so sig(edot)^(5/3) = 4 * 8 = 32, |8|^(1/3) = 2.
        //   s = -0.5 - 0.25 + 32 = 31.25
        //   drift = (1 + 2 * 0.5) * 8 = 16
        //   ds_dedot = (5/3) * 4 = 20/3
        //   eq = -(1/(5/3)) * 2 * 2 = -12/5 = -2.4;  check: 16 + (20/3)(-2.4) = 0.
        let t = Nftsm::default().eval(-0.5, 8.0);
        assert_relative_eq!(t.s, 31.25, epsilon = EPS);
        assert_relative_eq!(t.drift, 16.0, epsilon = EPS);
        assert_relative_eq!(t.ds_dedot, 20.0 / 3.0, epsilon = EPS);
        assert_relative_eq!(t.eq_accel, -2.4, epsilon = EPS);
        // At edot = 0 the surface is nonsingular: eq = 0, ds_dedot = 0.
        let t = Nftsm::default().eval(1.0, 0.0);
        assert_eq!((t.s, t.drift, t.ds_dedot, t.eq_accel), (2.0, 0.0, 0.0, 0.0));
    }

    #[test]
    fn ntsm_by_hand() {
        // beta = 2, r = 3/2 at e = 1, edot = -4: |edot|^(1/2) = 2, sig(edot)^(3/2) = -8.
        //   s = 1 + (1/2)(-8) = -3;  drift = -4;  ds_dedot = (3/2)(2)/2 = 1.5
        //   eq = -2 (2/3) sig(-4)^(1/2) = -(4/3)(-2) = 8/3;  check: -4 + 1.5 * 8/3 = 0.
        let t = Ntsm {
            beta: 2.0,
            exponent: 1.5,
        }
        .eval(1.0, -4.0);
        assert_relative_eq!(t.s, -3.0, epsilon = EPS);
        assert_relative_eq!(t.drift, -4.0, epsilon = EPS);
        assert_relative_eq!(t.ds_dedot, 1.5, epsilon = EPS);
        assert_relative_eq!(t.eq_accel, 8.0 / 3.0, epsilon = EPS);
    }

    #[test]
    fn tsm_by_hand_and_guarded() {
        // beta = 3, r = 1/2 at e = 4, edot = 1: sig(4)^(1/2) = 2, s = 1 + 6 = 7;
        //   drift = 3 (1/2) 4^(-1/2) * 1 = 0.75, eq = -0.75.
        let surf = FastTsm::from(Tsm {
            beta: 3.0,
            exponent: 0.5,
            singularity_threshold: 1e-4,
        });
        let t = surf.eval(4.0, 1.0);
        assert_relative_eq!(t.s, 7.0, epsilon = EPS);
        assert_relative_eq!(t.drift, 0.75, epsilon = EPS);
        assert_relative_eq!(t.eq_accel, -0.75, epsilon = EPS);
        assert!(!t.guarded);
        // At e = 0, edot = 1 the raw term is infinite; guarded: 3 (1/2) (1e-4)^(-1/2) = 150.
        let t = surf.eval(0.0, 1.0);
        assert!(t.guarded);
        assert_relative_eq!(t.drift, 150.0, epsilon = 1e-10);
        assert!(t.eq_accel.is_finite());
        // e = 0, edot = 0 is not a guard hit (the term is 0 * finite).
        assert!(!surf.eval(0.0, 0.0).guarded);
        // |e| exactly at the threshold is not floored: no hit, on either side.
        assert!(!surf.eval(1e-4, 1.0).guarded);
        assert!(!surf.eval(-1e-4, 1.0).guarded);
        assert!(surf.eval(0.99e-4, 1.0).guarded);
    }

    #[test]
    fn fast_tsm_by_hand() {
        // alpha = 2, beta = 3, r = 1/2 at e = -4, edot = 2: s = 2 - 8 - 6 = -12;
        //   drift = (2 + 3 (1/2) 4^(-1/2)) * 2 = (2 + 0.75) * 2 = 5.5.
        let t = FastTsm {
            alpha: 2.0,
            beta: 3.0,
            exponent: 0.5,
            singularity_threshold: 1e-4,
        }
        .eval(-4.0, 2.0);
        assert_relative_eq!(t.s, -12.0, epsilon = EPS);
        assert_relative_eq!(t.drift, 5.5, epsilon = EPS);
        assert_relative_eq!(t.eq_accel, -5.5, epsilon = EPS);
    }

    #[test]
    fn equivalent_acceleration_cancels_drift() {
        let surfaces: [&dyn Surface; 5] = [
            &Linear::default(),
            &FastTsm::from(Tsm::default()),
            &FastTsm::default(),
            &Ntsm::default(),
            &Nftsm::default(),
        ];
        for surf in surfaces {
            for &(e, edot) in &[(0.3, -0.7), (-1.8, 0.2), (2.0, 3.0), (-0.01, -0.05)] {
                let t = surf.eval(e, edot);
                assert_relative_eq!(
                    t.drift + t.ds_dedot * t.eq_accel,
                    0.0,
                    epsilon = 1e-12 * (1.0 + t.drift.abs())
                );
            }
        }
    }

    #[test]
    fn validation_names_fields() {
        let mut n = Nftsm {
            g2: 2.5,
            ..Nftsm::default()
        };
        assert_eq!(
            n.validate().unwrap_err().to_string(),
            "`surface.g2` = 2.5: expected in (1, 2)"
        );
        n.g2 = 1.5;
        n.g1 = 1.2;
        assert_eq!(
            n.validate().unwrap_err().to_string(),
            "`surface.g1` = 1.2: expected > g2 (= 1.5)"
        );
        assert!(Tsm::default().validate().is_ok());
        assert!(FastTsm::default().validate().is_ok());
        assert!(Ntsm::default().validate().is_ok());
        assert!(Linear::default().validate().is_ok());
    }
}
