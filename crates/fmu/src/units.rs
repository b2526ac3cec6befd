//! The two units an FMU can hold, built for the scenario's size: the controller (one sample of
//! the runner's control update per communication step) and the plant (the runner's hold
//! intervals). Both reproduce what `spacearm run` computes at each sample (docs/SPEC.md §4):
//! the same calls in the same order, with the same times.

use crate::description::Unit;
use spacearm_control::{AnyController, ControlInput, Controller};
use spacearm_model::{Dynamics, ScaledModel, Vector};
use spacearm_sim::disturbance::DisturbanceModel;
use spacearm_sim::hardware::Hardware;
use spacearm_sim::simulation::{HoldCarry, MULTIPLE_TOLERANCE, check_state, integrate_hold};
use spacearm_sim::spatial::BaseMotion;
use spacearm_sim::trajectory::{Reference, ReferenceSignal};
use spacearm_sim::{
    Built, CheckedScenario, DisturbedPlant, Monitor, Sample, SimSettings, SizeVisitor, State,
};

/// A unit behind the FMI functions, size-erased. Inputs are passed in value-reference order.
pub(crate) trait Running {
    /// Output `index` (counted among the outputs) at the current communication point.
    fn output(&mut self, inputs: &[f64], index: usize) -> Result<f64, String>;
    /// Advances from communication point `t` by `h`.
    fn step(&mut self, inputs: &[f64], t: f64, h: f64) -> Result<(), String>;
    /// The current communication point (s).
    fn time(&self) -> f64;
    /// A copy of the unit's whole state (for `fmi2GetFMUstate`).
    fn boxed_clone(&self) -> Box<dyn Running>;
}

/// Builds `unit` of `scenario` for its size.
pub(crate) fn build(scenario: &CheckedScenario, unit: &Unit) -> Result<Box<dyn Running>, String> {
    struct Build<'a>(&'a Unit);
    impl SizeVisitor for Build<'_> {
        type Output = Result<Box<dyn Running>, String>;
        fn visit<const N: usize, M: Dynamics<N> + Clone + Sync + 'static>(
            self, scenario: &CheckedScenario, built: &Built<N, M>,
        ) -> Self::Output {
            match self.0 {
                Unit::Controller(label) => {
                    let index = scenario
                        .controllers()
                        .iter()
                        .position(|c| &c.label == label)
                        .ok_or_else(|| format!("no controller labelled {label:?}"))?;
                    if scenario.task().is_some() {
                        return Err("a scenario with an end-effector task makes its joint \
                                    reference from the measured state (a reference layer), \
                                    which a controller FMU does not hold"
                            .into());
                    }
                    Ok(Box::new(ControllerUnit::<N, M> {
                        committed: built.controllers[index].controller.clone(),
                        nominal: built.nominal.clone(),
                        reference: scenario.reference().clone(),
                        period: built.settings.control_period(),
                        k: 0,
                        tau: Vector::zeros(),
                        pending: None,
                    }))
                }
                Unit::Plant => {
                    if scenario.drift().is_some() {
                        return Err(
                            "a drifting base ([initial] h0) carries its attitude in the \
                                    plant's state, which the plant FMU does not hold"
                                .into(),
                        );
                    }
                    PlantUnit::<N, M>::new(scenario, built).map(|p| Box::new(p) as Box<dyn Running>)
                }
            }
        }
    }
    scenario.visit(Build(unit))
}

/// Whether communication point `t` is the unit's own time `expected` (relative tolerance
/// [`MULTIPLE_TOLERANCE`] of the larger of `expected` and the period).
fn check_time(t: f64, expected: f64, period: f64) -> Result<(), String> {
    if (t - expected).abs() <= MULTIPLE_TOLERANCE * expected.abs().max(period) {
        Ok(())
    } else {
        Err(format!(
            "fmi2DoStep at currentCommunicationPoint = {t:?} s, but the FMU is at t = {expected:?} s"
        ))
    }
}

/// The controller: the committed controller state after the last step, and the update computed
/// for the inputs set at this communication point (kept until they change or the step commits it).
#[derive(Clone)]
struct ControllerUnit<const N: usize, M> {
    committed: AnyController<N>,
    nominal: ScaledModel<M>,
    reference: Reference,
    period: f64,
    /// Index of the current sample: the unit is at `t_k = k Tc`.
    k: u64,
    /// The last committed torque (the runner hands the held torque to the update).
    tau: Vector<N>,
    pending: Option<Pending<N>>,
}

/// One sample's update, for the inputs it was computed from.
#[derive(Clone)]
struct Pending<const N: usize> {
    q: Vector<N>,
    qdot: Vector<N>,
    controller: AnyController<N>,
    tau: Vector<N>,
}

impl<const N: usize, M: Dynamics<N> + Clone + 'static> ControllerUnit<N, M> {
    fn t(&self) -> f64 {
        self.k as f64 * self.period
    }

    /// The update for `inputs` at this sample, computed once per distinct input.
    fn pending(&mut self, inputs: &[f64]) -> Result<&Pending<N>, String> {
        let q = Vector::<N>::from_column_slice(&inputs[..N]);
        let qdot = Vector::<N>::from_column_slice(&inputs[N..2 * N]);
        let fresh = match &self.pending {
            Some(p) => p.q != q || p.qdot != qdot,
            None => true,
        };
        if fresh {
            let t = self.t();
            let mut input = ControlInput {
                t,
                q,
                qdot,
                q_d: Vector::zeros(),
                qdot_d: Vector::zeros(),
                qddot_d: Vector::zeros(),
            };
            self.reference
                .evaluate(t, &mut input.q_d, &mut input.qdot_d, &mut input.qddot_d);
            let mut controller = self.committed.clone();
            let mut tau = self.tau;
            controller
                .update(&input, &mut self.nominal, self.period, &mut tau)
                .map_err(|e| format!("controller error at t = {t:?} s: {e}"))?;
            self.pending = Some(Pending {
                q,
                qdot,
                controller,
                tau,
            });
        }
        Ok(self.pending.as_ref().expect("computed above"))
    }
}

impl<const N: usize, M: Dynamics<N> + Clone + 'static> Running for ControllerUnit<N, M> {
    fn output(&mut self, inputs: &[f64], index: usize) -> Result<f64, String> {
        if index < N {
            return Ok(self.pending(inputs)?.tau[index]);
        }
        let (mut q_d, mut qdot_d, mut qddot_d) =
            (Vector::zeros(), Vector::zeros(), Vector::zeros());
        ReferenceSignal::<N>::evaluate(
            &self.reference,
            self.t(),
            &mut q_d,
            &mut qdot_d,
            &mut qddot_d,
        );
        Ok(q_d[index - N])
    }

    fn step(&mut self, inputs: &[f64], t: f64, h: f64) -> Result<(), String> {
        let period = self.period;
        if (h - period).abs() > MULTIPLE_TOLERANCE * period {
            return Err(format!(
                "communicationStepSize = {h:?} s is not the control period {period:?} s \
                 (relative tolerance 1e-9): a controller FMU steps one sample at a time"
            ));
        }
        check_time(t, self.t(), period)?;
        self.pending(inputs)?;
        let done = self.pending.take().expect("computed above");
        self.committed = done.controller;
        self.tau = done.tau;
        self.k += 1;
        Ok(())
    }

    fn time(&self) -> f64 {
        self.t()
    }

    fn boxed_clone(&self) -> Box<dyn Running> {
        Box::new(self.clone())
    }
}

/// The plant: the state at the current sample and what the runner carries between intervals.
#[derive(Clone)]
struct PlantUnit<const N: usize, M> {
    plant: DisturbedPlant<M, DisturbanceModel>,
    settings: SimSettings<N>,
    state: State<N>,
    hold: HoldCarry<N>,
    hardware: Hardware<N>,
    sensors: bool,
    /// The sensors' reading at this sample.
    measured: (Vector<N>, Vector<N>),
    base: Option<BaseMotion<N>>,
    /// The base motion's columns at this sample.
    base_row: Vec<f64>,
    /// Index of the current sample.
    k: u64,
}

impl<const N: usize, M: Dynamics<N> + Clone + 'static> PlantUnit<N, M> {
    fn new(scenario: &CheckedScenario, built: &Built<N, M>) -> Result<Self, String> {
        let settings = built.settings.clone();
        let period = settings.control_period();
        check_state(0.0, &built.initial, &settings).map_err(|e| e.to_string())?;
        let mut unit = Self {
            plant: built.plant.clone(),
            hold: HoldCarry::new(settings.timing()),
            hardware: Hardware::new(scenario.hardware(), period),
            sensors: scenario.hardware().sensor.is_some(),
            measured: (built.initial.q, built.initial.qdot),
            base: scenario
                .robot()
                .spatial()
                .map(|robot| BaseMotion::new(robot, 1, 0)),
            base_row: Vec::new(),
            state: built.initial,
            settings,
            k: 0,
        };
        unit.arrive()?;
        Ok(unit)
    }

    /// What the plant reports at a new sample: the sensors' reading, the base motion.
    fn arrive(&mut self) -> Result<(), String> {
        let t = self.settings.sample_time(self.k);
        let period = self.settings.control_period();
        let (q, qdot) = (self.state.q, self.state.qdot);
        if self.sensors {
            self.measured = self.hardware.measure(t, period, &q, &qdot);
        }
        if let Some(base) = &mut self.base {
            let sample = Sample {
                index: self.k,
                t,
                period,
                q,
                qdot,
                ..Sample::default()
            };
            base.watch(&sample).map_err(|e| e.0)?;
            self.base_row = base.take_last_row();
        }
        Ok(())
    }
}

impl<const N: usize, M: Dynamics<N> + Clone + 'static> Running for PlantUnit<N, M> {
    fn output(&mut self, _inputs: &[f64], index: usize) -> Result<f64, String> {
        let x = &self.state;
        let sensors = if self.sensors { 2 * N } else { 0 };
        Ok(match index {
            i if i < N => x.q[i],
            i if i < 2 * N => x.qdot[i - N],
            i if i < 2 * N + sensors && i < 3 * N => self.measured.0[i - 2 * N],
            i if i < 2 * N + sensors => self.measured.1[i - 3 * N],
            i => self.base_row[i - 2 * N - sensors],
        })
    }

    fn step(&mut self, inputs: &[f64], t: f64, h: f64) -> Result<(), String> {
        let period = self.settings.control_period();
        let intervals = spacearm_sim::simulation::whole_multiple(h, period).ok_or_else(|| {
            format!(
                "communicationStepSize = {h:?} s is not a whole multiple of the control period \
                 {period:?} s (relative tolerance 1e-9; the plant integrates at sim.dt = {:?} s \
                 within each period)",
                self.settings.dt()
            )
        })?;
        check_time(t, self.settings.sample_time(self.k), period)?;
        let command = Vector::<N>::from_column_slice(&inputs[..N]);
        for _ in 0..intervals {
            let mut tau = command;
            if let Some(limit) = &self.settings.torque_limit {
                for i in 0..N {
                    tau[i] = tau[i].clamp(-limit[i], limit[i]);
                }
            }
            let t_k = self.settings.sample_time(self.k);
            let tau = self.hardware.actuate(t_k, period, &tau);
            integrate_hold(
                &mut self.plant,
                &self.settings,
                self.k,
                &tau,
                &mut self.state,
                &mut self.hold,
            )
            .map_err(|e| e.to_string())?;
            self.k += 1;
            self.arrive()?;
        }
        Ok(())
    }

    fn time(&self) -> f64 {
        self.settings.sample_time(self.k)
    }

    fn boxed_clone(&self) -> Box<dyn Running> {
        Box::new(self.clone())
    }
}
