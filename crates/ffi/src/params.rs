//! The controllers' parameters as C structs: one `#[repr(C)]` struct per controller kind, its
//! parts named as the keys of a scenario's controller table (`surface`, `reaching`, `wnn`, …),
//! per-coordinate values as fixed arrays of [`SPACEARM_MAX_COORDINATES`] of which the first `n`
//! are used. Each converts into the control crate's configuration ([`ControllerConfig`]), whose
//! own validation then checks every value; nothing here parses or allocates (except an error's
//! message).
//!
//! Conventions C has no types for: a choice is a `uint32_t` constant (`SPACEARM_BOUNDARY_SAT`,
//! `SPACEARM_RATE_POWER`, …); an optional bound is off at `-INFINITY` (a lower one) or
//! `INFINITY` (an upper one); a `torque_limit` whose first `n` entries are all `INFINITY` is no
//! limit.

use crate::SPACEARM_MAX_COORDINATES;
use spacearm_control::{
    BoundaryKind, BoundaryLayer, CentreLevels, ComputedTorquePdConfig, ConstantPlusProportional,
    ConstantRate, ControllerConfig, ExponentialRate, FastTsm, FastTsmcConfig, HosmcConfig,
    MAX_LEVELS, NetworkParams, Nftsm, NftsmcConfig, NftsmcDoConfig, NftsmcRbfConfig,
    NftsmcWnnConfig, NonsingularTsmcConfig, Ntsm, ObserverParams, PdGains, PerCoordinate,
    PowerRate, ProportionalReaching, RateLaw, StateBound, SuperTwistingParams, Tsm, TsmcConfig,
};

/// The most centre levels per network input (`centres` holds this many).
pub const SPACEARM_MAX_LEVELS: usize = 5;
const _: () = assert!(SPACEARM_MAX_LEVELS == MAX_LEVELS);

/// `sign(s)` (the paper's switching function).
pub const SPACEARM_BOUNDARY_SIGN: u32 = 0;
/// `sat(s / phi)`.
pub const SPACEARM_BOUNDARY_SAT: u32 = 1;
/// `tanh(s / phi)`.
pub const SPACEARM_BOUNDARY_TANH: u32 = 2;

/// The constant rate `-(rho + eps) sw(s)` (the TSMC kinds' default).
pub const SPACEARM_RATE_CONSTANT: u32 = 0;
/// The exponential rate (`eps`, `delta0`, `alpha`, `power`).
pub const SPACEARM_RATE_EXPONENTIAL: u32 = 1;
/// The power rate (`k`, `alpha`).
pub const SPACEARM_RATE_POWER: u32 = 2;

/// The switching function in place of `sign(s)` (`reaching.boundary`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmBoundary {
    /// `SPACEARM_BOUNDARY_SIGN`, `_SAT` or `_TANH`.
    pub kind: u32,
    /// Layer width `phi` (the surface's unit), non-negative; 0 is pure sign whatever the kind.
    pub phi: f64,
}

/// The paper's NFTSM surface `s = e + b1 sig(e)^g1 + b2 sig(edot)^g2` (`surface`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNftsm {
    /// `b1 > 0` (paper 1).
    pub b1: f64,
    /// `b2 > 0` (paper 1).
    pub b2: f64,
    /// `g1 > g2` (paper 2).
    pub g1: f64,
    /// `g2` in `(1, 2)` (paper 5/3).
    pub g2: f64,
}

/// The classic TSM surface `s = edot + beta sig(e)^exponent` (`surface` of `tsmc`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmTsm {
    /// `beta > 0`.
    pub beta: f64,
    /// `exponent` in `(0, 1)`.
    pub exponent: f64,
    /// Floor on `|e|` (rad) inside the singular term, positive.
    pub singularity_threshold: f64,
}

/// The fast TSM surface `s = edot + alpha e + beta sig(e)^exponent` (`surface` of `fast_tsmc`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmFastTsm {
    /// `alpha > 0` (1/s).
    pub alpha: f64,
    /// `beta > 0`.
    pub beta: f64,
    /// `exponent` in `(0, 1)`.
    pub exponent: f64,
    /// Floor on `|e|` (rad) inside the singular term, positive.
    pub singularity_threshold: f64,
}

/// The nonsingular TSM surface `s = e + (1/beta) sig(edot)^exponent` (`surface` of
/// `nonsingular_tsmc`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNtsm {
    /// `beta > 0`.
    pub beta: f64,
    /// `exponent` in `(1, 2)`.
    pub exponent: f64,
}

/// `-(rho + eps) sw(s) - N s` with a fixed `N` (`reaching` of `nftsmc` and `nftsmc_do`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmProportionalReaching {
    /// Switching gain `eps` (rad/s²).
    pub eps: f64,
    /// Proportional gain `N` (1/s²) per coordinate, non-negative.
    pub n_gain: [f64; SPACEARM_MAX_COORDINATES],
    /// Switching function.
    pub boundary: SpacearmBoundary,
}

/// `-(rho_hat + eps) sw(s) - N_hat s` (`reaching` of the network controllers).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmReaching {
    /// Switching gain `eps` (rad/s²).
    pub eps: f64,
    /// Switching function.
    pub boundary: SpacearmBoundary,
}

/// The TSMC kinds' rate law (`reaching`): `kind` chooses which fields are read.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmRateLaw {
    /// `SPACEARM_RATE_CONSTANT`, `_EXPONENTIAL` or `_POWER`.
    pub kind: u32,
    /// Constant and exponential: `eps` (rad/s²), non-negative.
    pub eps: f64,
    /// Exponential: `delta0` in `(0, 1]`.
    pub delta0: f64,
    /// Exponential: `alpha > 0`; power: `alpha` in `(0, 1)`.
    pub alpha: f64,
    /// Exponential: `power > 0`.
    pub power: f64,
    /// Power: `k > 0`.
    pub k: f64,
    /// Switching function.
    pub boundary: SpacearmBoundary,
}

/// The super-twisting gains (`reaching` of `hosmc`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmSuperTwisting {
    /// `k1 > 0` on `sig(s)^(1/2)`.
    pub k1: f64,
    /// `k2 > 0` (rad/s³).
    pub k2: f64,
    /// Switching function.
    pub boundary: SpacearmBoundary,
}

/// `rho = a0 + a1 |e| + a2 |edot|` (`bound`), each non-negative.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmStateBound {
    /// `a0` (rad/s²).
    pub a0: f64,
    /// `a1` (1/s²).
    pub a1: f64,
    /// `a2` (1/s).
    pub a2: f64,
}

/// A network estimator and its adaptive gain `N_hat` (`wnn` or `rbf`; docs/SPEC.md §3).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNetwork {
    /// How many of `centres` are used, 1 to `SPACEARM_MAX_LEVELS`.
    pub levels: usize,
    /// 1-D centre levels, strictly increasing (paper `-1, 0, 1`).
    pub centres: [f64; SPACEARM_MAX_LEVELS],
    /// Dilation `b > 0` (paper 2).
    pub dilation: f64,
    /// Weight learning rate, non-negative (paper 0.01).
    pub learning_rate: f64,
    /// Initial weight per coordinate (rad/s²).
    pub initial_weights: [f64; SPACEARM_MAX_COORDINATES],
    /// Weight leakage (1/s), non-negative.
    pub leakage: f64,
    /// Lower bound on every weight, or `-INFINITY` for none.
    pub weight_min: f64,
    /// Upper bound on every weight, or `INFINITY` for none.
    pub weight_max: f64,
    /// Initial `N_hat` per coordinate (1/s², paper 20).
    pub n_hat_initial: [f64; SPACEARM_MAX_COORDINATES],
    /// `N_hat` learning rate, non-negative (paper 0.01).
    pub n_learning_rate: f64,
    /// `N_hat` leakage (1/s), non-negative.
    pub n_leakage: f64,
    /// Lower bound on `N_hat`, or `-INFINITY` for none.
    pub n_hat_min: f64,
    /// Upper bound on `N_hat`, or `INFINITY` for none.
    pub n_hat_max: f64,
    /// Floor on the `rho_hat` the law uses, or `-INFINITY` for none.
    pub rho_min: f64,
    /// 1: no adaptation on a coordinate whose torque was clipped this sample; 0: off.
    pub freeze_when_saturated: u32,
}

/// The lumped-uncertainty observer (`observer` of `nftsmc_do`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmObserver {
    /// Observer gain `L` (1/s) per coordinate, positive.
    pub gain: [f64; SPACEARM_MAX_COORDINATES],
}

/// The computed-torque PD gains (`gains`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmPdGains {
    /// `Kp` (1/s²) per coordinate, positive.
    pub kp: [f64; SPACEARM_MAX_COORDINATES],
    /// `Kd` (1/s) per coordinate, positive.
    pub kd: [f64; SPACEARM_MAX_COORDINATES],
}

/// A kind's parameter struct: its scenario `kind`, its `n`, and its configuration.
pub(crate) trait KindParams {
    /// The scenario's `kind` (the first key of every error's path).
    const KIND: &'static str;
    /// The number of coordinates the struct says.
    fn n(&self) -> usize;
    /// The control crate's configuration (not yet validated) for a checked `n`; a value C
    /// encodes that the configuration cannot hold (an unknown choice) is refused here.
    fn config(&self) -> Result<ControllerConfig, String>;
}

/// What every part's conversion needs: the kind (for error paths) and the checked `n`.
struct Parts {
    kind: &'static str,
    n: usize,
}

impl Parts {
    fn per(&self, values: &[f64; SPACEARM_MAX_COORDINATES]) -> PerCoordinate {
        // `n` is checked to be 1..=SPACEARM_MAX_COORDINATES before any conversion.
        PerCoordinate::from_slice(&values[..self.n]).unwrap_or(PerCoordinate::splat(f64::NAN))
    }

    fn limit(&self, values: &[f64; SPACEARM_MAX_COORDINATES]) -> Option<PerCoordinate> {
        let given = &values[..self.n];
        (!given.iter().all(|&v| v == f64::INFINITY)).then(|| self.per(values))
    }

    fn boundary(&self, b: &SpacearmBoundary) -> Result<BoundaryLayer, String> {
        let kind = match b.kind {
            SPACEARM_BOUNDARY_SIGN => BoundaryKind::Sign,
            SPACEARM_BOUNDARY_SAT => BoundaryKind::Sat,
            SPACEARM_BOUNDARY_TANH => BoundaryKind::Tanh,
            other => {
                return Err(format!(
                    "`{}.reaching.boundary.kind` = {other}: expected {SPACEARM_BOUNDARY_SIGN} \
                     (sign), {SPACEARM_BOUNDARY_SAT} (sat) or {SPACEARM_BOUNDARY_TANH} (tanh)",
                    self.kind
                ));
            }
        };
        Ok(BoundaryLayer { kind, phi: b.phi })
    }

    fn nftsm(&self, s: &SpacearmNftsm) -> Nftsm {
        Nftsm {
            b1: s.b1,
            b2: s.b2,
            g1: s.g1,
            g2: s.g2,
        }
    }

    fn proportional(
        &self, r: &SpacearmProportionalReaching,
    ) -> Result<ProportionalReaching, String> {
        Ok(ProportionalReaching {
            eps: r.eps,
            n_gain: self.per(&r.n_gain),
            boundary: self.boundary(&r.boundary)?,
        })
    }

    fn reaching(&self, r: &SpacearmReaching) -> Result<ConstantPlusProportional, String> {
        Ok(ConstantPlusProportional {
            eps: r.eps,
            boundary: self.boundary(&r.boundary)?,
        })
    }

    fn rate(&self, r: &SpacearmRateLaw) -> Result<RateLaw, String> {
        let boundary = self.boundary(&r.boundary)?;
        Ok(match r.kind {
            SPACEARM_RATE_CONSTANT => RateLaw::Constant(ConstantRate {
                eps: r.eps,
                boundary,
            }),
            SPACEARM_RATE_EXPONENTIAL => RateLaw::Exponential(ExponentialRate {
                eps: r.eps,
                delta0: r.delta0,
                alpha: r.alpha,
                power: r.power,
                boundary,
            }),
            SPACEARM_RATE_POWER => RateLaw::Power(PowerRate {
                k: r.k,
                alpha: r.alpha,
                boundary,
            }),
            other => {
                return Err(format!(
                    "`{}.reaching.kind` = {other}: expected {SPACEARM_RATE_CONSTANT} (constant \
                     rate), {SPACEARM_RATE_EXPONENTIAL} (exponential rate) or \
                     {SPACEARM_RATE_POWER} (power rate)",
                    self.kind
                ));
            }
        })
    }

    fn bound(&self, b: &SpacearmStateBound) -> StateBound {
        StateBound {
            a0: b.a0,
            a1: b.a1,
            a2: b.a2,
        }
    }

    fn network(&self, p: &SpacearmNetwork, key: &str) -> Result<NetworkParams, String> {
        let centres = p
            .centres
            .get(..p.levels)
            .and_then(CentreLevels::from_slice)
            .ok_or_else(|| {
                format!(
                    "`{}.{key}.levels` = {}: expected 1 to {SPACEARM_MAX_LEVELS} centre levels",
                    self.kind, p.levels
                )
            })?;
        let freeze_when_saturated = match p.freeze_when_saturated {
            0 => false,
            1 => true,
            other => {
                return Err(format!(
                    "`{}.{key}.freeze_when_saturated` = {other}: expected 0 (off) or 1 (on)",
                    self.kind
                ));
            }
        };
        let lower = |v: f64| (v != f64::NEG_INFINITY).then_some(v);
        let upper = |v: f64| (v != f64::INFINITY).then_some(v);
        Ok(NetworkParams {
            centres,
            dilation: p.dilation,
            learning_rate: p.learning_rate,
            initial_weights: self.per(&p.initial_weights),
            leakage: p.leakage,
            weight_min: lower(p.weight_min),
            weight_max: upper(p.weight_max),
            n_hat_initial: self.per(&p.n_hat_initial),
            n_learning_rate: p.n_learning_rate,
            n_leakage: p.n_leakage,
            n_hat_min: lower(p.n_hat_min),
            n_hat_max: upper(p.n_hat_max),
            rho_min: lower(p.rho_min),
            freeze_when_saturated,
        })
    }
}

/// `kind = "nftsmc"`: the model-based NFTSMC (paper eq. 22).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNftsmcParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The NFTSM surface.
    pub surface: SpacearmNftsm,
    /// `-(rho + eps) sw(s) - N s`.
    pub reaching: SpacearmProportionalReaching,
    /// `rho = a0 + a1 |e| + a2 |edot|`.
    pub bound: SpacearmStateBound,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "nftsmc_wnn"`: the paper's proposed NFTSMC with a wavelet network (eq. 24).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNftsmcWnnParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The NFTSM surface.
    pub surface: SpacearmNftsm,
    /// `-(rho_hat + eps) sw(s) - N_hat s`.
    pub reaching: SpacearmReaching,
    /// The wavelet network and the `N_hat` law.
    pub wnn: SpacearmNetwork,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "nftsmc_rbf"`: NFTSMC with a Gaussian RBF network.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNftsmcRbfParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The NFTSM surface.
    pub surface: SpacearmNftsm,
    /// `-(rho_hat + eps) sw(s) - N_hat s`.
    pub reaching: SpacearmReaching,
    /// The RBF network and the `N_hat` law.
    pub rbf: SpacearmNetwork,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "nftsmc_do"`: NFTSMC with the lumped-uncertainty observer.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNftsmcDoParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The NFTSM surface.
    pub surface: SpacearmNftsm,
    /// `-eps sw(s) - N s`.
    pub reaching: SpacearmProportionalReaching,
    /// The observer gain.
    pub observer: SpacearmObserver,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "hosmc"`: super-twisting on the NFTSM surface.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmHosmcParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The NFTSM surface.
    pub surface: SpacearmNftsm,
    /// The super-twisting gains.
    pub reaching: SpacearmSuperTwisting,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "tsmc"`: classic terminal SMC.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmTsmcParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The classic TSM surface.
    pub surface: SpacearmTsm,
    /// The rate law.
    pub reaching: SpacearmRateLaw,
    /// `rho = a0 + a1 |e| + a2 |edot|`.
    pub bound: SpacearmStateBound,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "fast_tsmc"`: fast terminal SMC.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmFastTsmcParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The fast TSM surface.
    pub surface: SpacearmFastTsm,
    /// The rate law.
    pub reaching: SpacearmRateLaw,
    /// `rho = a0 + a1 |e| + a2 |edot|`.
    pub bound: SpacearmStateBound,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "nonsingular_tsmc"`: nonsingular terminal SMC (Case 1's TSMC).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmNonsingularTsmcParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// The nonsingular TSM surface.
    pub surface: SpacearmNtsm,
    /// The rate law.
    pub reaching: SpacearmRateLaw,
    /// `rho = a0 + a1 |e| + a2 |edot|`.
    pub bound: SpacearmStateBound,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// `kind = "computed_torque_pd"`: the computed-torque PD baseline.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SpacearmComputedTorquePdParams {
    /// The number of coordinates, the model's (2 to `SPACEARM_MAX_COORDINATES`).
    pub n: usize,
    /// `Kp`, `Kd`.
    pub gains: SpacearmPdGains,
    /// Torque limit `|tau_i| <= torque_limit[i]` (N·m, positive), or `INFINITY` on every
    /// coordinate for none.
    pub torque_limit: [f64; SPACEARM_MAX_COORDINATES],
}

/// Implements [`KindParams`] for each kind's struct: its `kind` and its conversion, where `p` is
/// the struct and `x` its [`Parts`].
macro_rules! kind_params {
    ($($name:ident => $kind:literal, |$p:ident, $x:ident| $config:block;)+) => {$(
        impl KindParams for $name {
            const KIND: &'static str = $kind;
            fn n(&self) -> usize {
                self.n
            }
            fn config(&self) -> Result<ControllerConfig, String> {
                let ($p, $x) = (self, Parts { kind: $kind, n: self.n });
                $config
            }
        }
    )+};
}

kind_params! {
    SpacearmNftsmcParams => "nftsmc", |p, x| {
    Ok(ControllerConfig::Nftsmc(NftsmcConfig {
        surface: x.nftsm(&p.surface),
        reaching: x.proportional(&p.reaching)?,
        bound: x.bound(&p.bound),
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmNftsmcWnnParams => "nftsmc_wnn", |p, x| {
    Ok(ControllerConfig::NftsmcWnn(NftsmcWnnConfig {
        surface: x.nftsm(&p.surface),
        reaching: x.reaching(&p.reaching)?,
        wnn: x.network(&p.wnn, "wnn")?,
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmNftsmcRbfParams => "nftsmc_rbf", |p, x| {
    Ok(ControllerConfig::NftsmcRbf(NftsmcRbfConfig {
        surface: x.nftsm(&p.surface),
        reaching: x.reaching(&p.reaching)?,
        rbf: x.network(&p.rbf, "rbf")?,
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmNftsmcDoParams => "nftsmc_do", |p, x| {
    Ok(ControllerConfig::NftsmcDo(NftsmcDoConfig {
        surface: x.nftsm(&p.surface),
        reaching: x.proportional(&p.reaching)?,
        observer: ObserverParams { gain: x.per(&p.observer.gain) },
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmHosmcParams => "hosmc", |p, x| {
    Ok(ControllerConfig::Hosmc(HosmcConfig {
        surface: x.nftsm(&p.surface),
        reaching: SuperTwistingParams {
            k1: p.reaching.k1,
            k2: p.reaching.k2,
            boundary: x.boundary(&p.reaching.boundary)?,
        },
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmTsmcParams => "tsmc", |p, x| {
    Ok(ControllerConfig::Tsmc(TsmcConfig {
        surface: Tsm {
            beta: p.surface.beta,
            exponent: p.surface.exponent,
            singularity_threshold: p.surface.singularity_threshold,
        },
        reaching: x.rate(&p.reaching)?,
        bound: x.bound(&p.bound),
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmFastTsmcParams => "fast_tsmc", |p, x| {
    Ok(ControllerConfig::FastTsmc(FastTsmcConfig {
        surface: FastTsm {
            alpha: p.surface.alpha,
            beta: p.surface.beta,
            exponent: p.surface.exponent,
            singularity_threshold: p.surface.singularity_threshold,
        },
        reaching: x.rate(&p.reaching)?,
        bound: x.bound(&p.bound),
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmNonsingularTsmcParams => "nonsingular_tsmc", |p, x| {
    Ok(ControllerConfig::NonsingularTsmc(NonsingularTsmcConfig {
        surface: Ntsm {
            beta: p.surface.beta,
            exponent: p.surface.exponent,
        },
        reaching: x.rate(&p.reaching)?,
        bound: x.bound(&p.bound),
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
    SpacearmComputedTorquePdParams => "computed_torque_pd", |p, x| {
    Ok(ControllerConfig::ComputedTorquePd(ComputedTorquePdConfig {
        gains: PdGains { kp: x.per(&p.gains.kp), kd: x.per(&p.gains.kd) },
        torque_limit: x.limit(&p.torque_limit),
    }))
    };
}
