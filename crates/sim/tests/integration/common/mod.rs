//! Shared helpers for the integration tests: the paper robot's open and closed loops, a PD
//! controller. (They name the simulator's types, so they live here rather than in
//! `spacearm_test_support`, whose types the simulator's own unit tests could not share.)
#![allow(dead_code)]

use spacearm_control::{
    ControlError, ControlInput, Controller, Dynamics, Harmonic, OpenLoop, OpenLoopConfig, Signals,
    TorqueSignal, Vector,
};
use spacearm_model::{ChainParams, Matrix, TwoLinkClosedForm};
use spacearm_sim::trajectory::Jet;
use spacearm_sim::{
    DisturbedPlant, Integrator, Monitor, NoDisturbance, Plant, Reference, Sample, SimSettings,
    Simulation, State, StopError,
};
use std::sync::LazyLock;

/// The open-loop preset's torque: `[3 sin(1.3 t), 2 cos(0.7 t), -1.5 sin(2.1 t) + 0.5]` N·m.
pub fn open_loop_config() -> OpenLoopConfig {
    OpenLoopConfig::new(&[
        TorqueSignal::new(0.0, &[Harmonic::sin(3.0, 1.3)]),
        TorqueSignal::new(0.0, &[Harmonic::cos(2.0, 0.7)]),
        TorqueSignal::new(0.5, &[Harmonic::sin(-1.5, 2.1)]),
    ])
}

/// The paper robot (closed form) without disturbance.
pub fn paper_plant() -> DisturbedPlant<TwoLinkClosedForm, NoDisturbance> {
    DisturbedPlant {
        model: TwoLinkClosedForm::new(ChainParams::paper()),
        disturbance: NoDisturbance,
    }
}

/// The open-loop initial state `q = [0.3, 0.5, -0.4]`, `qdot = 0`.
pub fn open_loop_initial() -> State<3> {
    State::new(Vector::<3>::new(0.3, 0.5, -0.4), Vector::zeros())
}

/// A zero reference.
pub fn zero_reference(_t: f64) -> [Jet; 3] {
    [(0.0, 0.0, 0.0); 3]
}

/// Runs the open-loop plant and returns the final state.
pub fn open_loop_final(
    duration: f64, dt: f64, control_period: f64, integrator: Integrator,
) -> Result<State<3>, StopError> {
    let mut plant = paper_plant();
    let mut controller = OpenLoop::<3>::new(&open_loop_config()).unwrap();
    let settings = SimSettings::new(duration, dt, control_period, integrator).unwrap();
    let reference = zero_reference;
    let mut nominal = plant.model;
    let mut sim = Simulation::new(
        &mut plant,
        &mut nominal,
        &mut controller,
        &reference,
        open_loop_initial(),
        settings,
    );
    sim.run(&mut [])?;
    Ok(*sim.state())
}

/// The paper's reference (docs/SPEC.md §2), for [`paper_loop`]'s runs to borrow.
pub static PAPER_REFERENCE: LazyLock<Reference> = LazyLock::new(Reference::paper);

/// The paper robot's closed loop: `plant` (the [`paper_plant`], or one built on it) under
/// `controller`, with the closed form as the nominal model and the paper's reference, from
/// `q = (2, 2, 2)` at rest, over `duration` s with the step `dt` and the control period `tc`.
pub fn paper_loop<P: Plant<3>, C: Controller<3>>(
    plant: P, controller: &mut C, duration: f64, dt: f64, tc: f64, integrator: Integrator,
) -> Simulation<'_, 3, P, TwoLinkClosedForm, C, Reference> {
    let settings = SimSettings::new(duration, dt, tc, integrator).unwrap();
    let initial = State::new(Vector::<3>::new(2.0, 2.0, 2.0), Vector::zeros());
    let nominal = paper_plant().model;
    Simulation::new(
        plant,
        nominal,
        controller,
        &PAPER_REFERENCE,
        initial,
        settings,
    )
}

/// Max-norm distance between two states.
pub fn distance(a: &State<3>, b: &State<3>) -> f64 {
    (a.q - b.q).amax().max((a.qdot - b.qdot).amax())
}

/// Computed-torque PD `tau = D0 (qddot_d - kd edot - kp e) + H0 qdot`, for tests only; a
/// `poison_at` time makes it return NaN torques from then on.
#[derive(Clone, Debug)]
pub struct TestPd {
    pub kp: f64,
    pub kd: f64,
    pub poison_at: Option<f64>,
}

impl TestPd {
    /// `kp = 25`, `kd = 10` (critically damped at 5 rad/s), poisoned from `poison_at` if given.
    pub fn new(poison_at: Option<f64>) -> Self {
        TestPd {
            kp: 25.0,
            kd: 10.0,
            poison_at,
        }
    }
}

impl Controller<3> for TestPd {
    fn update(
        &mut self, input: &ControlInput<3>, nominal: &mut dyn Dynamics<3>, _period: f64,
        tau: &mut Vector<3>,
    ) -> Result<(), ControlError> {
        let e = input.q - input.q_d;
        let edot = input.qdot - input.qdot_d;
        let mut d = Matrix::<3>::zeros();
        let mut h = Matrix::<3>::zeros();
        nominal.mass_and_coriolis(&input.q, &input.qdot, &mut d, &mut h);
        *tau = d * (input.qddot_d - self.kd * edot - self.kp * e) + h * input.qdot;
        if self.poison_at.is_some_and(|t| input.t >= t) {
            tau[1] = f64::NAN;
        }
        Ok(())
    }
    fn signals(&self) -> Signals<3> {
        Signals::default()
    }
    fn reset(&mut self) {}
}

/// Keeps every sample it sees.
#[derive(Default)]
pub struct KeepAll(pub Vec<Sample<3>>);

impl Monitor<3> for KeepAll {
    fn watch(&mut self, s: &Sample<3>) -> Result<(), spacearm_sim::simulation::MonitorError> {
        self.0.push(*s);
        Ok(())
    }
}
