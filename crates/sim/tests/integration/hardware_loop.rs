//! Actuators and sensors in the loop: the controller sees the measured state, the plant gets the
//! delivered torque, and the record and metrics keep the true state; with every element off a
//! run is bit-identical to one without them.

use crate::common::{TestPd, paper_loop, paper_plant};
use spacearm_control::{ControlError, ControlInput, Controller, Dynamics, Signals, Vector};
use spacearm_sim::hardware::{ActuatorSpec, HardwareParams, SensorSpec};
use spacearm_sim::simulation::MonitorError;
use spacearm_sim::{Integrator, Monitor, Sample, Scenario, run_scenario};

/// The PD of the tests, logging the state it is handed at every sample.
struct LoggingPd {
    inner: TestPd,
    seen: Vec<(Vector<3>, Vector<3>)>,
}

impl Controller<3> for LoggingPd {
    fn update(
        &mut self, input: &ControlInput<3>, nominal: &mut dyn Dynamics<3>, period: f64,
        tau: &mut Vector<3>,
    ) -> Result<(), ControlError> {
        self.seen.push((input.q, input.qdot));
        self.inner.update(input, nominal, period, tau)
    }
    fn signals(&self) -> Signals<3> {
        Signals::default()
    }
    fn reset(&mut self) {}
}

/// Every sample's true state and held torque.
#[derive(Default)]
struct Log(Vec<(Vector<3>, Vector<3>, Vector<3>)>);

impl Monitor<3> for Log {
    fn watch(&mut self, s: &Sample<3>) -> Result<(), MonitorError> {
        self.0.push((s.q, s.qdot, s.tau));
        Ok(())
    }
}

type Seen = Vec<(Vector<3>, Vector<3>)>;
type Logged = Vec<(Vector<3>, Vector<3>, Vector<3>)>;

fn run(hardware: Option<HardwareParams>) -> (Seen, Logged) {
    let mut pd = LoggingPd {
        inner: TestPd::new(None),
        seen: Vec::new(),
    };
    let mut log = Log::default();
    {
        let sim = paper_loop(paper_plant(), &mut pd, 0.5, 1e-3, 1e-2, Integrator::Rk4);
        let mut sim = match &hardware {
            Some(h) => sim.with_hardware(h),
            None => sim,
        };
        sim.run(&mut [&mut log]).unwrap();
    }
    (pd.seen, log.0)
}

fn params(actuator: &str, sensor: &str) -> HardwareParams {
    let a: ActuatorSpec = toml::from_str(actuator).unwrap();
    let s: SensorSpec = toml::from_str(sensor).unwrap();
    HardwareParams {
        actuator: Some(a.check(3, "actuator").unwrap()),
        sensor: Some(s.check(3, "sensor").unwrap()),
    }
}

#[test]
fn with_every_element_off_a_run_is_bit_identical() {
    let ideal = run(None);
    let off = run(Some(params("", "")));
    assert_eq!(ideal.0, off.0);
    assert_eq!(ideal.1, off.1);
}

#[test]
fn the_controller_sees_the_delayed_state_and_the_record_keeps_the_true_one() {
    let (seen, log) = run(Some(params("", "delay = 3")));
    let ideal = run(None);
    // The controller at sample k saw the true state of sample k - 3 (the first one before that).
    for (k, (q, qdot)) in seen.iter().enumerate() {
        let j = k.saturating_sub(3);
        assert_eq!((*q, *qdot), (log[j].0, log[j].1), "sample {k}");
    }
    // The run differs from the ideal one, and the record is the true state, not the measured.
    assert_ne!(log, ideal.1);
    assert_ne!(seen[10].0, log[10].0);
}

#[test]
fn a_sample_holds_the_plant_state_and_the_controller_the_measured_one() {
    // Noise on both sensors: at every sample the monitors' `q` and `qdot` are the integrator's
    // state, and the controller was handed something else.
    let mut pd = LoggingPd {
        inner: TestPd::new(None),
        seen: Vec::new(),
    };
    let noisy = params(
        "",
        "q_noise = { std = 1e-2, seed = 1 }\nqdot_noise = { std = 1e-2, seed = 2 }",
    );
    let mut samples = Vec::new();
    {
        let mut sim = paper_loop(paper_plant(), &mut pd, 0.1, 1e-3, 1e-2, Integrator::Rk4)
            .with_hardware(&noisy);
        while let Some(sample) = sim.step().unwrap() {
            let sample = *sample;
            assert_eq!((sample.q, sample.qdot), (sim.state().q, sim.state().qdot));
            samples.push(sample);
        }
    }
    assert_eq!(samples.len(), 11);
    for (k, (q, qdot)) in pd.seen.iter().enumerate() {
        assert_ne!(*q, samples[k].q, "sample {k}");
        assert_ne!(*qdot, samples[k].qdot, "sample {k}");
    }
}

#[test]
fn the_plant_gets_the_delivered_torque() {
    // A dead actuator on coordinate 2 from t = 0.2 s: from then on the held torque is 0 there,
    // and the other coordinates still get theirs.
    let dead = "[[faults]]\ncoordinate = 2\ntime = 0.2\nkind = \"loss\"\nfactor = 0.0";
    let (_, log) = run(Some(params(dead, "")));
    for (k, (_, _, tau)) in log.iter().enumerate().take(log.len() - 1) {
        let t = k as f64 * 1e-2;
        if t >= 0.2 - 1e-12 {
            assert_eq!(tau[2], 0.0, "t = {t}");
            assert_ne!(tau[1], 0.0, "t = {t}");
        } else {
            assert_ne!(tau[2], 0.0, "t = {t}");
        }
    }
}

#[test]
fn scenario_files_turn_the_elements_on() {
    let text = r#"
        [sim]
        duration = 0.2
        [sensor]
        q_noise = { std = 1e-3, seed = 4 }
        delay = 1
        [actuator]
        lag = 0.01
        [[controllers]]
        kind = "nftsmc"
    "#;
    let noisy = Scenario::from_toml_str(text).unwrap().validate().unwrap();
    let ideal_text = text
        .replace(
            "[sensor]\n        q_noise = { std = 1e-3, seed = 4 }\n        delay = 1",
            "",
        )
        .replace("[actuator]\n        lag = 0.01", "");
    let ideal = Scenario::from_toml_str(&ideal_text)
        .unwrap()
        .validate()
        .unwrap();
    assert!(noisy.hardware().sensor.is_some() && noisy.hardware().actuator.is_some());
    assert!(ideal.hardware().sensor.is_none() && ideal.hardware().actuator.is_none());
    let a = run_scenario(&noisy);
    let b = run_scenario(&ideal);
    let q =
        |o: &spacearm_sim::run::ScenarioOutcome| o.runs[0].series.column("q0").unwrap().to_vec();
    assert_eq!(
        q(&a)[0],
        q(&b)[0],
        "the record starts from the same true state"
    );
    assert_ne!(q(&a), q(&b));
    // Round trip: the tables are written back and read again unchanged.
    let again = Scenario::from_toml_str(&noisy.source().to_toml_string().unwrap()).unwrap();
    assert_eq!(&again, noisy.source());
    // An element off writes nothing (presets keep their files).
    assert!(
        !ideal
            .source()
            .to_toml_string()
            .unwrap()
            .contains("[sensor]")
    );
    // Bad values name their key.
    let e = Scenario::from_toml_str("[sensor]\ndelay = 2\nq_quantum = [1, 2]")
        .unwrap()
        .validate()
        .unwrap_err();
    assert_eq!(e.path, "sensor.q_quantum");
}

/// The sensor and actuator tables' bounds, at the bound and beside it (sensor.rs's table doc):
/// resolutions and the velocity filter's cut-off positive and finite, the delay at most
/// `MAX_DELAY` control periods, a bias fault finite. And a finite-difference velocity is kept
/// in the TOML a result folder's scenario.toml is written from: serialised and read back, the
/// table is as it was.
#[test]
fn sensor_and_actuator_limits_hold_at_the_bound_and_a_velocity_filter_round_trips() {
    use spacearm_sim::hardware::sensor::MAX_DELAY;
    let sensor = |text: &str| toml::from_str::<SensorSpec>(text).unwrap();
    let refused = |text: &str| match sensor(text).check(3, "sensor") {
        Ok(_) => panic!("{text}: accepted"),
        Err(e) => (e.path.clone(), e.expected().unwrap().to_string()),
    };
    for (text, path) in [
        ("q_quantum = 0.0", "sensor.q_quantum"),
        ("q_quantum = -0.001", "sensor.q_quantum"),
        ("qdot_quantum = inf", "sensor.qdot_quantum"),
        ("qdot_quantum = [1e-3, 0.0, 1e-3]", "sensor.qdot_quantum[1]"),
    ] {
        let (at, expected) = refused(text);
        assert_eq!(at, path, "{text}");
        assert!(expected.contains("positive"), "{text}: {expected}");
    }
    let (at, expected) = refused(r#"velocity = { kind = "finite_difference", cutoff = 0.0 }"#);
    assert_eq!(at, "sensor.velocity.cutoff");
    assert!(expected.contains("positive"), "{expected}");
    let (at, expected) = refused(&format!("delay = {}", MAX_DELAY + 1));
    assert_eq!(at, "sensor.delay");
    assert!(expected.contains(&MAX_DELAY.to_string()), "{expected}");
    // At the bounds: the longest delay, and the smallest positive resolution and cut-off.
    for text in [
        format!("delay = {MAX_DELAY}"),
        "q_quantum = 5e-324".to_string(),
        r#"velocity = { kind = "finite_difference", cutoff = 5e-324 }"#.to_string(),
    ] {
        assert!(sensor(&text).check(3, "sensor").is_ok(), "{text}: refused");
    }

    let actuator = |value: &str| {
        let text = format!(
            "faults = [{{ kind = \"bias\", coordinate = 1, time = 0.5, value = {value} }}]"
        );
        toml::from_str::<ActuatorSpec>(&text)
            .unwrap()
            .check(3, "actuator")
    };
    for value in ["nan", "inf", "-inf"] {
        let e = actuator(value).map(|_| ()).unwrap_err();
        assert_eq!(e.path, "actuator.faults[0].value", "{value}");
    }
    assert!(actuator("-1e300").is_ok());

    let filtered = sensor(r#"velocity = { kind = "finite_difference", cutoff = 25.0 }"#);
    let written = toml::to_string(&filtered).unwrap();
    assert!(written.contains("finite_difference"), "{written}");
    assert_eq!(sensor(&written), filtered, "{written}");
}
