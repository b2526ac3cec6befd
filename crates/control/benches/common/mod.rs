//! The paper's Case 3 closed loop, written out for the benchmarks (the simulator crate is a
//! separate layer and is not a dependency of this one).
//!
//! Plant: the exact two-link robot ([`TwoLinkClosedForm`], docs/SPEC.md §1) under docs/SPEC.md §2's external
//! disturbance. Controller: any docs/SPEC.md §3 controller with its default (paper) parameters and the
//! nominal model `D0 = 0.8 D`, `H0 = 0.8 H`. Reference: docs/SPEC.md §2. Sampled data (docs/SPEC.md §4): the
//! controller runs every `Tc = 1e-4 s`, its torque is held, and the plant takes one RK4 step of
//! `dt = Tc` per sample; the disturbance is evaluated at the RK4 stage times.
#![allow(dead_code)] // each bench binary uses a different part

use spacearm_control::{AnyController, ControlInput, Controller, ControllerConfig};
use spacearm_model::{
    ChainParams, Dynamics, ScaledModel, TwoLinkClosedForm, Vector, forward_dynamics,
};

/// Control period `Tc` = RK4 step `dt` (s).
pub const PERIOD: f64 = 1e-4;

/// Simulated time (s) before the "mid-transient" snapshot: the paper's Case 3 errors converge in
/// about 2–3 s, so at 1 s every coordinate is still moving and every adaptive law is active.
pub const MID_TRANSIENT: f64 = 1.0;

// docs/SPEC.md §2's reference and disturbance, from the tests' harness (one definition for both).
#[path = "../../tests/integration/common/mod.rs"]
mod paper;
pub use paper::{disturbance, reference};

/// The Case 3 loop: plant state, held torque, controller and both models.
#[derive(Clone, Debug)]
pub struct Case3 {
    /// The exact plant.
    pub plant: TwoLinkClosedForm,
    /// The controller's nominal model, `kappa = 0.8`.
    pub nominal: ScaledModel<TwoLinkClosedForm>,
    /// The controller under test.
    pub controller: AnyController<3>,
    /// Index of the next sample (its time is `k Tc`).
    pub k: u64,
    /// Coordinates (rad).
    pub q: Vector<3>,
    /// Rates (rad/s).
    pub qdot: Vector<3>,
    /// The torque held since the last sample (N·m).
    pub tau: Vector<3>,
}

impl Case3 {
    /// The loop at `t = 0`: docs/SPEC.md §2's `q(0) = [2, 2, 2] rad`, at rest, with controller `kind`.
    pub fn start(kind: &str) -> Self {
        let plant = TwoLinkClosedForm::new(ChainParams::paper());
        let config = ControllerConfig::default_for(kind).expect("a known kind");
        Self {
            plant,
            nominal: ScaledModel {
                model: plant,
                kappa: 0.8,
            },
            controller: AnyController::new(&config).expect("default configuration"),
            k: 0,
            q: Vector::<3>::new(2.0, 2.0, 2.0),
            qdot: Vector::<3>::zeros(),
            tau: Vector::<3>::zeros(),
        }
    }

    /// The loop after [`MID_TRANSIENT`] seconds of simulated time.
    pub fn mid_transient(kind: &str) -> Self {
        let mut run = Self::start(kind);
        let steps = (MID_TRANSIENT / PERIOD).round() as usize;
        for _ in 0..steps {
            run.step();
        }
        run
    }

    /// Time (s) of the next sample.
    #[inline]
    pub fn t(&self) -> f64 {
        self.k as f64 * PERIOD
    }

    /// The controller's input at the current sample.
    #[inline]
    pub fn input(&self) -> ControlInput<3> {
        let t = self.t();
        let (q_d, qdot_d, qddot_d) = reference(t);
        ControlInput {
            t,
            q: self.q,
            qdot: self.qdot,
            q_d,
            qdot_d,
            qddot_d,
        }
    }

    /// One closed-loop step: reference, controller update, one RK4 step of the plant with the
    /// torque held and the disturbance at the stage times `t`, `t + dt/2` (shared by the two
    /// middle stages) and `t + dt`.
    #[inline]
    pub fn step(&mut self) {
        let input = self.input();
        self.controller
            .update(&input, &mut self.nominal, PERIOD, &mut self.tau)
            .expect("controller update");
        let (h, t) = (PERIOD, input.t);
        let (d1, d2, d4) = (disturbance(t), disturbance(t + 0.5 * h), disturbance(t + h));
        let mut accel = |q: &Vector<3>, qd: &Vector<3>, tau_d: &Vector<3>| {
            let mut a = Vector::<3>::zeros();
            forward_dynamics(&mut self.plant, q, qd, &(self.tau + tau_d), &mut a)
                .expect("plant dynamics");
            a
        };
        let (q, v) = (self.q, self.qdot);
        let k1v = accel(&q, &v, &d1);
        let k1x = v;
        let (q2, v2) = (q + 0.5 * h * k1x, v + 0.5 * h * k1v);
        let k2v = accel(&q2, &v2, &d2);
        let (q3, v3) = (q + 0.5 * h * v2, v + 0.5 * h * k2v);
        let k3v = accel(&q3, &v3, &d2);
        let (q4, v4) = (q + h * v3, v + h * k3v);
        let k4v = accel(&q4, &v4, &d4);
        self.q += h / 6.0 * (k1x + 2.0 * v2 + 2.0 * v3 + v4);
        self.qdot += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        self.k += 1;
    }

    /// The controller inputs of the next `n` samples (the loop advances).
    pub fn record_inputs(&mut self, n: usize) -> Vec<ControlInput<3>> {
        (0..n)
            .map(|_| {
                let input = self.input();
                self.step();
                input
            })
            .collect()
    }

    /// The nominal model as the controllers see it.
    pub fn nominal(&mut self) -> &mut dyn Dynamics<3> {
        &mut self.nominal
    }
}
