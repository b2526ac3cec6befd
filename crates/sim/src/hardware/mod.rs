//! The non-ideal loop: [`actuator`]s between the controller's torque and the plant, and
//! [`sensor`]s between the plant's state and the controller. Both are off unless a scenario's
//! `[actuator]` or `[sensor]` table turns an element on; with both off a run is bit-identical to
//! one without them.

pub mod actuator;
pub mod sensor;

pub use actuator::{ActuatorFault, ActuatorParams, ActuatorSpec, Actuators};
pub use sensor::{
    AttitudeSensor, AttitudeSensorParams, AttitudeSensorSpec, NoiseSpec, SensorParams, SensorSpec,
    Sensors, Velocity,
};

use spacearm_model::Vector;

/// Checked actuator and sensor settings of a scenario (`None`: that side is ideal).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HardwareParams {
    /// The actuators, if any element is on.
    pub actuator: Option<ActuatorParams>,
    /// The sensors, if any element is on.
    pub sensor: Option<SensorParams>,
}

/// The actuators and sensors of one run.
#[derive(Clone, Debug, Default)]
pub struct Hardware<const N: usize> {
    actuators: Option<Actuators<N>>,
    sensors: Option<Sensors<N>>,
}

impl<const N: usize> Hardware<N> {
    /// The elements of `params` for control period `period` (s).
    pub fn new(params: &HardwareParams, period: f64) -> Self {
        Self {
            actuators: params.actuator.as_ref().map(|a| Actuators::new(a, period)),
            sensors: params.sensor.as_ref().map(|s| Sensors::new(s, period)),
        }
    }

    /// What the controller sees of the true state at `t` (s).
    #[inline]
    pub fn measure(
        &mut self, t: f64, period: f64, q: &Vector<N>, qdot: &Vector<N>,
    ) -> (Vector<N>, Vector<N>) {
        match &mut self.sensors {
            Some(s) => s.measure(t, period, q, qdot),
            None => (*q, *qdot),
        }
    }

    /// The torque delivered over the period from `t` (s) for the command `tau`.
    #[inline]
    pub fn actuate(&mut self, t: f64, period: f64, tau: &Vector<N>) -> Vector<N> {
        match &mut self.actuators {
            Some(a) => a.apply(t, period, tau),
            None => *tau,
        }
    }
}
