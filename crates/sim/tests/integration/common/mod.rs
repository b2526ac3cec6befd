//! Shared helpers for the integration tests: the paper robot open loop, a PD controller.
#![allow(dead_code)]

use spacearm_control::{
    ControlError, ControlInput, Controller, Dynamics, Harmonic, OpenLoop, OpenLoopConfig, Signals,
    TorqueSignal, Vector,
};
use spacearm_model::{ChainParams, Matrix, TwoLinkClosedForm};
use spacearm_sim::trajectory::Jet;
use spacearm_sim::{
    DisturbedPlant, Integrator, Monitor, NoDisturbance, Sample, SimSettings, Simulation, State,
    StopError,
};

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

/// Every file under `dir`, by path relative to `dir`, with its bytes.
pub fn read_tree(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}
