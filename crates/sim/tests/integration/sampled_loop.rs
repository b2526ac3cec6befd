//! The sampled-data loop of docs/SPEC.md §4, from the outside: the torque held over
//! `[t_k, t_k + Tc)` is the one computed from the state at `t_k`, and the simulation's actuator
//! limit (`sim.torque_limit`) clips what the plant receives.
//!
//! zero_order_hold.rs checks that every integrator stage inside a period sees the torque of
//! the sample that began it. What it cannot see is which state that torque was computed from:
//! a loop that fed the controller the previous sample's state, or a state from inside the last
//! period, would pass it. Here a probe controller records the state it is handed, and the test
//!
//! - compares it with the state the simulator records at `t_k` (bit for bit: no sensors are
//!   configured, so the controller sees the true state, docs/SPEC.md §4.1), and
//! - integrates the plant itself, by the tests' reference RK4 (`spacearm_test_support`) on the
//!   model crate's forward dynamics, from the recorded state at `t_k` with the recorded torque
//!   held, and arrives at the recorded state at `t_k + Tc` (to round-off).

use crate::common::{KeepAll, TestPd, paper_loop, paper_plant};
use spacearm_control::{
    ControlError, ControlInput, Controller, Dynamics, OpenLoop, OpenLoopConfig, Signals,
    TorqueSignal, Vector,
};
use spacearm_model::ModelError;
use spacearm_sim::{Integrator, Plant, Reference, SimSettings, Simulation, State};
use spacearm_test_support::rk4_held;
use std::cell::RefCell;

/// What the probe was handed at one sample, and what it returned.
#[derive(Clone, Copy, Debug)]
struct Seen {
    t: f64,
    q: Vector<3>,
    qdot: Vector<3>,
    tau: Vector<3>,
}

/// The common computed-torque PD (`Kp = 25`, `Kd = 10`), recording every input it is given.
struct Probe<'a> {
    pd: TestPd,
    seen: &'a RefCell<Vec<Seen>>,
}

impl<'a> Probe<'a> {
    fn new(seen: &'a RefCell<Vec<Seen>>) -> Self {
        let pd = TestPd::new(None);
        Probe { pd, seen }
    }
}

impl Controller<3> for Probe<'_> {
    fn update(
        &mut self, input: &ControlInput<3>, nominal: &mut dyn Dynamics<3>, period: f64,
        tau: &mut Vector<3>,
    ) -> Result<(), ControlError> {
        self.pd.update(input, nominal, period, tau)?;
        self.seen.borrow_mut().push(Seen {
            t: input.t,
            q: input.q,
            qdot: input.qdot,
            tau: *tau,
        });
        Ok(())
    }
    fn signals(&self) -> Signals<3> {
        Signals::default()
    }
    fn reset(&mut self) {}
}

#[test]
fn the_held_torque_is_computed_from_the_state_at_its_sample() {
    let (dt, tc, duration) = (2.5e-3, 1e-2, 0.5);
    let mut nominal = paper_plant().model;
    let seen = RefCell::new(Vec::new());
    let mut probe = Probe::new(&seen);
    let mut sim = paper_loop(paper_plant(), &mut probe, duration, dt, tc, Integrator::Rk4);
    let mut keep = KeepAll::default();
    sim.run(&mut [&mut keep]).unwrap();
    let samples = keep.0;
    let seen = seen.into_inner();
    // 50 periods: 51 samples, the last one (t = T) computes no torque.
    assert_eq!(samples.len(), 51);
    assert_eq!(seen.len(), 50);
    assert!(samples[50].is_final);
    let mut worst: f64 = 0.0;
    for (k, (s, p)) in samples.iter().zip(&seen).enumerate() {
        assert_eq!(s.t, k as f64 * tc, "sample {k} time");
        assert_eq!(p.t, s.t, "the controller's time at sample {k}");
        assert_eq!(p.q, s.q, "the controller's q at sample {k}");
        assert_eq!(p.qdot, s.qdot, "the controller's qdot at sample {k}");
        assert_eq!(
            p.tau, s.tau,
            "the recorded torque is the controller's at sample {k}"
        );
        // That torque, held from t_k over Tc (4 RK4 steps of dt), carries the recorded state at
        // t_k to the recorded state at t_k + Tc.
        let (mut q, mut v) = (s.q, s.qdot);
        for _ in 0..4 {
            rk4_held(&mut nominal, &mut q, &mut v, &s.tau, dt);
        }
        let next = &samples[k + 1];
        let gap = (q - next.q).amax().max((v - next.qdot).amax());
        worst = worst.max(gap);
        assert!(gap <= 1e-12, "period {k}: reconstructed state off by {gap}");
    }
    // The state and the torque really move (a frozen loop would pass the comparisons).
    assert!((samples[50].q - samples[0].q).amax() > 0.1);
    assert!(seen.windows(2).all(|w| w[0].tau != w[1].tau));
    println!("largest gap between the reconstructed and recorded states: {worst:e}");
}

/// A plant that records every torque it is asked to accelerate with.
struct TorqueLog<'a, P> {
    inner: P,
    log: &'a RefCell<Vec<Vector<3>>>,
}

impl<P: Plant<3>> Plant<3> for TorqueLog<'_, P> {
    fn disturbance(&self, t: f64, out: &mut Vector<3>) {
        self.inner.disturbance(t, out);
    }

    fn acceleration_with(
        &mut self, t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>, tau_d: &Vector<3>,
        qddot: &mut Vector<3>,
    ) -> Result<(), ModelError> {
        self.log.borrow_mut().push(*tau);
        self.inner.acceleration_with(t, q, qdot, tau, tau_d, qddot)
    }
}

#[test]
fn the_simulations_torque_limit_clips_what_the_plant_receives() {
    // A constant open-loop command [3, -7, 0.5] N·m against limits [2, 5, 1] N·m: by hand,
    // clamp(3, -2, 2) = 2, clamp(-7, -5, 5) = -5, and 0.5 is inside its limit. Two components
    // are clipped at each of the 20 samples that compute a torque.
    let log = RefCell::new(Vec::new());
    let mut plant = TorqueLog {
        inner: paper_plant(),
        log: &log,
    };
    let mut nominal = paper_plant().model;
    let config = OpenLoopConfig::new(&[
        TorqueSignal::new(3.0, &[]),
        TorqueSignal::new(-7.0, &[]),
        TorqueSignal::new(0.5, &[]),
    ]);
    let mut open = OpenLoop::<3>::new(&config).unwrap();
    let reference = Reference::paper();
    let mut settings = SimSettings::new(0.2, 2.5e-3, 1e-2, Integrator::Rk4).unwrap();
    settings.torque_limit = Some(Vector::<3>::new(2.0, 5.0, 1.0));
    let initial = State::new(Vector::<3>::new(0.3, 0.5, -0.4), Vector::zeros());
    let mut sim = Simulation::new(
        &mut plant,
        &mut nominal,
        &mut open,
        &reference,
        initial,
        settings,
    );
    let mut keep = KeepAll::default();
    let stats = sim.run(&mut [&mut keep]).unwrap();
    let expected = Vector::<3>::new(2.0, -5.0, 0.5);
    for s in keep.0.iter().filter(|s| !s.is_final) {
        assert_eq!(s.tau, expected, "recorded torque at t = {}", s.t);
    }
    let log = log.into_inner();
    assert_eq!(log.len(), 20 * 4 * 4, "4 RK4 steps of 4 stages per period");
    assert!(
        log.iter().all(|tau| *tau == expected),
        "the plant saw an unclipped torque"
    );
    assert_eq!(stats.actuator_clips, 2 * 20);
}
