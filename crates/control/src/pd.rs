//! The computed-torque PD baseline (docs/SPEC.md §3): `tau = D0 (qddot_d - Kd edot - Kp e) + H0 qdot`.

use crate::blank::Blank;
use crate::error::ConfigError;
use crate::fixed_list::PerCoordinate;
use crate::interface::{ControlError, ControlInput, Controller, Signals};
use crate::sliding_mode::{checked_nominal, clip_count, finish_torque};
use spacearm_model::{Dynamics, Vector};

/// PD gains of the computed-torque baseline (the `gains` table).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct PdGains {
    /// Stiffness `Kp` (1/s²), positive: one value or one per coordinate. Default 25.
    pub kp: PerCoordinate,
    /// Damping `Kd` (1/s), positive: one value or one per coordinate. Default 10.
    pub kd: PerCoordinate,
}

impl Default for PdGains {
    /// `Kp = 25 /s²`, `Kd = 10 /s` **\[choice\]**: with the exact model every coordinate's error
    /// obeys `eddot + 10 edot + 25 e = 0`, critically damped at 5 rad/s, so an initial error of
    /// 1.8 rad falls below 1e-3 rad in about 2 s, comparable with the NFTSMC of Case 1.
    fn default() -> Self {
        Self {
            kp: PerCoordinate::splat(25.0),
            kd: PerCoordinate::splat(10.0),
        }
    }
}

impl PdGains {
    /// Checks the gains (paths under `gains`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.kp.check_each("gains", "kp", true)?;
        self.kd.check_each("gains", "kd", true)
    }
}

/// Computed-torque PD control with the nominal model (docs/SPEC.md §3's baseline). Never allocates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComputedTorquePd<const N: usize> {
    kp: [f64; N],
    kd: [f64; N],
    torque_limit: Option<[f64; N]>,
    torque_clips: u64,
}

impl<const N: usize> ComputedTorquePd<N> {
    /// Validates `gains` ([`PdGains::validate`]) and resolves them for `N` coordinates;
    /// `torque_limit[i]` (N·m) bounds `|tau_i|`.
    pub fn new(gains: &PdGains, torque_limit: Option<[f64; N]>) -> Result<Self, ConfigError> {
        gains.validate()?;
        Ok(Self {
            kp: gains.kp.resolve::<N>("gains", "kp")?,
            kd: gains.kd.resolve::<N>("gains", "kd")?,
            torque_limit,
            torque_clips: 0,
        })
    }
}

impl<const N: usize> Blank for ComputedTorquePd<N> {
    const BLANK: Self = Self {
        kp: [0.0; N],
        kd: [0.0; N],
        torque_limit: None,
        torque_clips: 0,
    };
}

impl<const N: usize> Controller<N> for ComputedTorquePd<N> {
    fn update(
        &mut self, input: &ControlInput<N>, nominal: &mut dyn Dynamics<N>, period: f64,
        tau: &mut Vector<N>,
    ) -> Result<(), ControlError> {
        let (d0, h0_qdot) = checked_nominal(input, nominal, period)?;
        let v = Vector::<N>::from_fn(|i, _| {
            let e = input.q[i] - input.q_d[i];
            let edot = input.qdot[i] - input.qdot_d[i];
            input.qddot_d[i] - self.kd[i] * edot - self.kp[i] * e
        });
        let mut out = d0 * v + h0_qdot;
        self.torque_clips += clip_count(&finish_torque(&mut out, &self.torque_limit)?);
        *tau = out;
        Ok(())
    }

    fn signals(&self) -> Signals<N> {
        Signals {
            torque_clips: self.torque_clips,
            ..Signals::default()
        }
    }

    fn reset(&mut self) {
        self.torque_clips = 0;
    }
}
