//! The runner on a plant whose answers are known in closed form (`qddot = tau`, a unit double
//! integrator per coordinate) and a scripted controller: what it counts, when it stops, which
//! signals it asks for, and the timing rules of [`SimSettings`].

use crate::common::KeepAll;
use spacearm_control::{ControlError, ControlInput, Controller, Dynamics, Signals, Vector};
use spacearm_model::{ChainParams, ModelError, TwoLinkClosedForm};
use spacearm_sim::simulation::{MonitorError, Quantity, whole_multiple};
use spacearm_sim::trajectory::Jet;
use spacearm_sim::{
    DisturbedPlant, DopriSettings, Integrator, IntegratorStats, Monitor, Plant, RunStats, Sample,
    SimSettings, Simulation, State, StopError,
};
use spacearm_test_support::models::UnitMasses;
use std::cell::Cell;
use std::sync::LazyLock;

/// `qddot = tau + tau_d(t)`, a unit double integrator per coordinate, pushed by `tau_d`.
type DoubleIntegrator = DisturbedPlant<UnitMasses, fn(f64) -> Vector<3>>;

/// No disturbance.
const UNPUSHED: DoubleIntegrator = DisturbedPlant {
    model: UnitMasses,
    disturbance: |_| Vector::zeros(),
};

/// Returns `torque(t)` whatever the state, and counts how often its signals are read.
struct Scripted<F> {
    torque: F,
    signal_reads: Cell<u64>,
    updates: u64,
}

impl<F: Fn(f64) -> Vector<3>> Scripted<F> {
    fn new(torque: F) -> Self {
        Self {
            torque,
            signal_reads: Cell::new(0),
            updates: 0,
        }
    }
}

impl<F: Fn(f64) -> Vector<3>> Controller<3> for Scripted<F> {
    fn update(
        &mut self, input: &ControlInput<3>, _nominal: &mut dyn Dynamics<3>, _period: f64,
        tau: &mut Vector<3>,
    ) -> Result<(), ControlError> {
        *tau = (self.torque)(input.t);
        self.updates += 1;
        Ok(())
    }

    fn signals(&self) -> Signals<3> {
        self.signal_reads.set(self.signal_reads.get() + 1);
        // The number of the update the signals belong to, in `s[0]`.
        Signals {
            s: Some(Vector::<3>::repeat(self.updates as f64)),
            ..Signals::default()
        }
    }

    fn reset(&mut self) {}
}

fn zero_reference(_t: f64) -> [Jet; 3] {
    [(0.0, 0.0, 0.0); 3]
}

/// The zero reference, and the paper robot as the nominal model (the scripted controller never
/// reads it), for every run here.
static ZERO: fn(f64) -> [Jet; 3] = zero_reference;
static NOMINAL: LazyLock<TwoLinkClosedForm> =
    LazyLock::new(|| TwoLinkClosedForm::new(ChainParams::paper()));

type Run<'a, F> =
    Simulation<'a, 3, DoubleIntegrator, TwoLinkClosedForm, Scripted<F>, fn(f64) -> [Jet; 3]>;

/// A run of the double integrator under `controller`.
fn simulate<F: Fn(f64) -> Vector<3>>(
    controller: &mut Scripted<F>, initial: State<3>, settings: SimSettings<3>,
) -> Run<'_, F> {
    Simulation::new(UNPUSHED, *NOMINAL, controller, &ZERO, initial, settings)
}

fn start() -> State<3> {
    State::new(
        Vector::<3>::new(1.0, -2.0, 0.5),
        Vector::<3>::new(0.5, 0.25, -1.0),
    )
}

fn settings(duration: f64, dt: f64, tc: f64) -> SimSettings<3> {
    SimSettings::new(duration, dt, tc, Integrator::Rk4).unwrap()
}

#[test]
fn a_constant_torque_moves_the_double_integrator_along_its_parabola() {
    // RK4 is exact on a quadratic: q(T) = q0 + v0 T + tau T^2 / 2, v(T) = v0 + tau T.
    let tau = Vector::<3>::new(2.0, -1.0, 0.5);
    let mut controller = Scripted::new(|_| tau);
    let (duration, dt, tc) = (0.5, 0.025, 0.1);
    let mut sim = simulate(&mut controller, start(), settings(duration, dt, tc));
    assert_eq!(sim.run_stats(), RunStats::default());
    let mut seen = KeepAll::default();
    let stats = sim.run(&mut [&mut seen]).unwrap();
    let x = *sim.state();
    let expected_q = start().q + start().qdot * duration + tau * (duration * duration / 2.0);
    assert!((x.q - expected_q).amax() < 1e-14, "{:?}", x.q);
    assert!((x.qdot - (start().qdot + tau * duration)).amax() < 1e-14);
    // Five periods of four steps, four evaluations each; six samples, the last at T.
    assert_eq!(
        stats,
        RunStats {
            samples: 6,
            last_time: duration,
            integrator: IntegratorStats {
                steps: 20,
                rejected: 0,
                evaluations: 80
            },
            actuator_clips: 0,
        }
    );
    assert_eq!(sim.stats(), stats.integrator);
    assert_eq!(
        controller.updates, 5,
        "no control is computed at the final sample"
    );
    let times: Vec<f64> = seen.0.iter().map(|s| s.t).collect();
    assert_eq!(times, [0.0, 0.1, 0.2, 0.30000000000000004, 0.4, 0.5]);
    let finals: Vec<bool> = seen.0.iter().map(|s| s.is_final).collect();
    assert_eq!(finals, [false, false, false, false, false, true]);
    for (k, s) in seen.0.iter().enumerate() {
        assert_eq!(s.index, k as u64);
        assert_eq!(s.period, tc);
        assert_eq!(s.tau, tau, "the final sample repeats the last held torque");
        assert_eq!(s.e, s.q, "zero reference");
        assert_eq!(s.edot, s.qdot);
    }
}

/// `tau_d = (1 + 2t, 3t^2, -t)`, quadratic in time: RK4 integrates the double integrator under it
/// exactly (Simpson's rule in time) if, and only if, each stage sees it at its own stage time.
const PUSHED: DoubleIntegrator = DisturbedPlant {
    model: UnitMasses,
    disturbance: |t| Vector::<3>::new(1.0 + 2.0 * t, 3.0 * t * t, -t),
};

/// `q_d = (t, t^2 / 2, 0)`: a reference with non-zero rates.
fn moving_reference(t: f64) -> [Jet; 3] {
    [(t, 1.0, 0.0), (0.5 * t * t, t, 1.0), (0.0, 0.0, 0.0)]
}

static MOVING: fn(f64) -> [Jet; 3] = moving_reference;

#[test]
fn every_rk4_stage_sees_the_disturbance_at_its_own_time() {
    // Four RK4 steps per control period, so the step times inside a period are exercised too.
    let mut controller = Scripted::new(|_| Vector::zeros());
    let (duration, dt, tc) = (1.0, 0.025, 0.1);
    let mut sim = Simulation::new(
        PUSHED,
        *NOMINAL,
        &mut controller,
        &MOVING,
        start(),
        settings(duration, dt, tc),
    );
    let mut seen = KeepAll::default();
    sim.run(&mut [&mut seen]).unwrap();
    assert_eq!(seen.0.len(), 11);
    // q = q0 + v0 t + a t^2/2 + b t^3/6 + c t^4/12 for tau_d = a + b t + c t^2.
    let (a, b, c) = (
        Vector::<3>::new(1.0, 0.0, 0.0),
        Vector::<3>::new(2.0, 0.0, -1.0),
        Vector::<3>::new(0.0, 3.0, 0.0),
    );
    let (q0, v0) = (start().q, start().qdot);
    for sample in &seen.0 {
        let t = sample.t;
        let q = q0 + v0 * t + a * (t * t / 2.0) + b * (t.powi(3) / 6.0) + c * (t.powi(4) / 12.0);
        let qdot = v0 + a * t + b * (t * t / 2.0) + c * (t.powi(3) / 3.0);
        assert!(
            (sample.q - q).amax() < 1e-13,
            "q at {t}: {:?} vs {q:?}",
            sample.q
        );
        assert!((sample.qdot - qdot).amax() < 1e-13, "qdot at {t}");
        // The errors the monitors see: state minus reference, at the sample time.
        let [r0, r1, r2] = moving_reference(t);
        let (q_d, qdot_d) = (
            Vector::<3>::new(r0.0, r1.0, r2.0),
            Vector::<3>::new(r0.1, r1.1, r2.1),
        );
        assert_eq!(
            (sample.q_d, sample.qdot_d),
            (q_d, qdot_d),
            "reference at {t}"
        );
        assert_eq!(sample.e, sample.q - q_d, "e at {t}");
        assert_eq!(sample.edot, sample.qdot - qdot_d, "edot at {t}");
    }
}

#[test]
fn a_finished_run_steps_no_further() {
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut sim = simulate(&mut controller, start(), settings(0.2, 0.1, 0.1));
    let mut count = 0;
    while let Some(s) = sim.step().unwrap() {
        assert_eq!(s.index, count);
        count += 1;
    }
    assert_eq!(count, 3);
    assert!(sim.step().unwrap().is_none());
    assert_eq!(sim.run_stats().samples, 3);
    assert_eq!(sim.run_stats().last_time, 0.2);
}

/// Asks for the signals at every third sample and at the final one.
#[derive(Default)]
struct EveryThird(Vec<(u64, f64)>);

impl Monitor<3> for EveryThird {
    fn needs_signals(&self, index: u64, is_final: bool) -> bool {
        index % 3 == 0 || is_final
    }

    fn watch(&mut self, s: &Sample<3>) -> Result<(), MonitorError> {
        self.0
            .push((s.index, s.signals.s.map_or(f64::NAN, |s| s[0])));
        Ok(())
    }
}

#[test]
fn signals_are_read_only_at_the_samples_a_monitor_needs_them() {
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut monitor = EveryThird::default();
    let mut sim = simulate(&mut controller, start(), settings(0.7, 0.1, 0.1));
    sim.run(&mut [&mut monitor]).unwrap();
    // Samples 0..=7; read at 0, 3, 6 and the final 7, after that sample's update (none at 7).
    assert_eq!(controller.signal_reads.get(), 4);
    let s: Vec<f64> = monitor.0.iter().map(|&(_, s)| s).collect();
    assert_eq!(s, [1.0, 1.0, 1.0, 4.0, 4.0, 4.0, 7.0, 7.0]);
    // No monitor that needs them: never read.
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut sim = simulate(&mut controller, start(), settings(0.7, 0.1, 0.1));
    sim.run(&mut [&mut KeepAllQuietly]).unwrap();
    assert_eq!(controller.signal_reads.get(), 0);
}

#[test]
fn a_monitor_that_does_not_say_gets_the_signals_at_every_sample() {
    // `KeepAll` keeps `Monitor::needs_signals`'s default.
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut monitor = KeepAll::default();
    let mut sim = simulate(&mut controller, start(), settings(0.3, 0.1, 0.1));
    sim.run(&mut [&mut monitor]).unwrap();
    assert_eq!(controller.signal_reads.get(), 4);
    let s: Vec<f64> = monitor.0.iter().map(|x| x.signals.s.unwrap()[0]).collect();
    assert_eq!(s, [1.0, 2.0, 3.0, 3.0]);
}

/// Watches without reading signals.
struct KeepAllQuietly;

impl Monitor<3> for KeepAllQuietly {
    fn needs_signals(&self, _index: u64, _is_final: bool) -> bool {
        false
    }

    fn watch(&mut self, _s: &Sample<3>) -> Result<(), MonitorError> {
        Ok(())
    }
}

#[test]
fn the_torque_limit_counts_each_clipped_component_but_not_one_on_the_limit() {
    // Coordinate 0 always above its limit, 1 exactly on it, 2 below it then above it.
    let mut controller =
        Scripted::new(|t| Vector::<3>::new(-5.0, 1.0, if t < 0.25 { 0.5 } else { 3.0 }));
    let mut s = settings(0.5, 0.1, 0.1);
    s.torque_limit = Some(Vector::<3>::new(2.0, 1.0, 1.5));
    let mut seen = KeepAll::default();
    let mut sim = simulate(&mut controller, start(), s);
    let stats = sim.run(&mut [&mut seen]).unwrap();
    // Five updates: coordinate 0 clipped five times, coordinate 2 at t = 0.3 and 0.4.
    assert_eq!(stats.actuator_clips, 7);
    assert_eq!(seen.0[0].tau, Vector::<3>::new(-2.0, 1.0, 0.5));
    assert_eq!(seen.0[4].tau, Vector::<3>::new(-2.0, 1.0, 1.5));
    // The plant received the clipped torque: v(T) = v0 + sum of held torques * Tc.
    let v = sim.state().qdot;
    assert!((v[0] - (0.5 - 2.0 * 0.5)).abs() < 1e-14);
    assert!(
        (v[2] - (-1.0 + 0.5 * 0.3 + 1.5 * 0.2)).abs() < 1e-14,
        "{v:?}"
    );
}

#[test]
fn a_state_on_its_bound_runs_on_and_one_past_it_stops_with_where_and_what() {
    // tau = (1, 0, 0) from v0 = (0.5, 0, -1): v_0(t) = 0.5 + t reaches 0.75 at t = 0.25, and
    // q_1 stays at exactly -2.
    let torque = |_| Vector::<3>::new(1.0, 0.0, 0.0);
    let initial = State::new(
        Vector::<3>::new(1.0, -2.0, 0.5),
        Vector::<3>::new(0.5, 0.0, -1.0),
    );
    let run = |q_bound: Option<Vector<3>>, qdot_bound: Option<Vector<3>>| {
        let mut controller = Scripted::new(torque);
        let mut s = settings(0.5, 0.05, 0.05);
        s.q_bound = q_bound;
        s.qdot_bound = qdot_bound;
        let mut sim = simulate(&mut controller, initial, s);
        sim.run(&mut []).map(|_| ())
    };
    // |q_1| = 2 on its bound of 2 all along: allowed.
    run(Some(Vector::<3>::new(10.0, 2.0, 10.0)), None).unwrap();
    let err = run(None, Some(Vector::<3>::new(0.75 - 1e-9, 1.0, 2.0))).unwrap_err();
    let StopError::OutOfBounds {
        t,
        quantity,
        coordinate,
        value,
        bound,
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(
        (quantity, coordinate, bound),
        (Quantity::Qdot, 0, 0.75 - 1e-9)
    );
    assert!(
        (t - 0.25).abs() < 1e-12 && (value - 0.75).abs() < 1e-12,
        "{t} {value}"
    );
    assert_eq!(err.time(), t);
    // The initial state is checked too, at t = 0: q_1 = -2 against a bound of 1.5.
    let err = run(Some(Vector::<3>::new(10.0, 1.5, 10.0)), None).unwrap_err();
    assert_eq!(
        err,
        StopError::OutOfBounds {
            t: 0.0,
            quantity: Quantity::Q,
            coordinate: 1,
            value: -2.0,
            bound: 1.5
        }
    );
}

#[test]
fn non_finite_states_and_torques_stop_the_run() {
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut initial = start();
    initial.qdot[2] = f64::INFINITY;
    let mut sim = simulate(&mut controller, initial, settings(0.2, 0.1, 0.1));
    let err = sim.run(&mut []).unwrap_err();
    assert_eq!(
        err,
        StopError::NonFinite {
            t: 0.0,
            quantity: Quantity::Qdot,
            coordinate: 2,
            value: f64::INFINITY
        }
    );
    let mut controller =
        Scripted::new(|t| Vector::<3>::new(0.0, if t > 0.15 { f64::NAN } else { 1.0 }, 0.0));
    let mut seen = KeepAll::default();
    let mut sim = simulate(&mut controller, start(), settings(0.5, 0.1, 0.1));
    let err = sim.run(&mut [&mut seen]).unwrap_err();
    let StopError::NonFinite {
        t,
        quantity: Quantity::Tau,
        coordinate: 1,
        value,
    } = err
    else {
        panic!("{err:?}")
    };
    assert!((t - 0.2).abs() < 1e-15 && value.is_nan());
    // What was seen before the stop stays with the monitor.
    assert_eq!(seen.0.len(), 2);
    // Two samples were produced; the third failed.
    assert_eq!(sim.run_stats().samples, 2);
    assert_eq!(sim.run_stats().last_time, 0.1);
}

/// Fails at its third sample.
struct FailsAtThird(u32);

impl Monitor<3> for FailsAtThird {
    fn watch(&mut self, _s: &Sample<3>) -> Result<(), MonitorError> {
        self.0 += 1;
        if self.0 == 3 {
            return Err(MonitorError("disk full".into()));
        }
        Ok(())
    }
}

#[test]
fn a_monitor_failure_stops_the_run_at_its_sample() {
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut sim = simulate(&mut controller, start(), settings(1.0, 0.25, 0.25));
    let err = sim.run(&mut [&mut FailsAtThird(0)]).unwrap_err();
    assert_eq!(
        err,
        StopError::Monitor {
            t: 0.5,
            message: "disk full".into()
        }
    );
    assert_eq!(err.time(), 0.5);
}

#[test]
fn a_dopri_run_checks_every_accepted_state() {
    let mut controller = Scripted::new(|_| Vector::<3>::new(1.0, 0.0, 0.0));
    // Steps of at most dt = 0.1 in one control period of 0.5.
    let mut s =
        SimSettings::new(0.5, 0.1, 0.5, Integrator::Dopri5(DopriSettings::default())).unwrap();
    s.qdot_bound = Some(Vector::<3>::new(0.65, 1.0, 2.0));
    let mut sim = simulate(&mut controller, start(), s);
    // v = 0.5 + t passes 0.65 between the steps ending at 0.1 and 0.2: the stop names the
    // accepted step's time, inside the period, not the period's start or end.
    let err = sim.run(&mut []).unwrap_err();
    let StopError::OutOfBounds {
        t,
        quantity: Quantity::Qdot,
        coordinate: 0,
        ..
    } = err
    else {
        panic!("{err:?}")
    };
    assert!((t - 0.2).abs() < 1e-12, "{t}");
    // An integrator failure names the start of its control period.
    let mut controller = Scripted::new(|_| Vector::<3>::new(1.0, 0.0, 0.0));
    let tight = DopriSettings {
        max_steps_per_sample: 1,
        ..DopriSettings::default()
    };
    let s = SimSettings::new(1.0, 0.1, 0.5, Integrator::Dopri5(tight)).unwrap();
    let mut sim = simulate(&mut controller, start(), s);
    let err = sim.run(&mut []).unwrap_err();
    assert!(
        matches!(err, StopError::Integrator { t, .. } if t == 0.0),
        "{err:?}"
    );
}

#[test]
fn whole_multiples_are_recognised_to_a_relative_1e_9() {
    assert_eq!(whole_multiple(1.0, 0.1), Some(10));
    assert_eq!(
        whole_multiple(0.3, 0.1),
        Some(3),
        "0.3 / 0.1 = 2.9999999999999996"
    );
    assert_eq!(whole_multiple(2.0, 2.0), Some(1));
    assert_eq!(whole_multiple(10.0 * (1.0 + 5e-10), 1.0), Some(10));
    assert_eq!(whole_multiple(10.0 * (1.0 + 2e-9), 1.0), None);
    assert_eq!(whole_multiple(10.0 * (1.0 - 2e-9), 1.0), None);
    assert_eq!(whole_multiple(0.15, 0.1), None);
    assert_eq!(whole_multiple(0.04, 0.1), None, "less than one period");
    assert_eq!(whole_multiple(1e15 - 1.0, 1.0), Some(999_999_999_999_999));
    assert_eq!(
        whole_multiple(1e15, 1.0),
        None,
        "too many to count in a u64 reliably"
    );
    for (a, b) in [
        (0.0, 1.0),
        (1.0, 0.0),
        (-1.0, -0.5),
        (f64::NAN, 1.0),
        (1.0, f64::NAN),
        (f64::INFINITY, 1.0),
        (1.0, f64::INFINITY),
    ] {
        assert_eq!(whole_multiple(a, b), None, "{a} / {b}");
    }
}

#[test]
fn settings_refuse_bad_timing_and_say_which() {
    let rk4 = Integrator::Rk4;
    for (name, args) in [
        ("duration", (0.0, 0.1, 0.1)),
        ("duration", (f64::INFINITY, 0.1, 0.1)),
        ("dt", (1.0, -0.1, 0.1)),
        ("dt", (1.0, f64::NAN, 0.1)),
        ("control_period", (1.0, 0.1, 0.0)),
    ] {
        let err = SimSettings::<3>::new(args.0, args.1, args.2, rk4).unwrap_err();
        assert_eq!(err.path, format!("sim.{name}"), "{err}");
        assert_eq!(
            err.expected(),
            Some("a positive finite number (s)"),
            "{err}"
        );
    }
    let err = SimSettings::<3>::new(1.0, 0.03, 0.1, rk4).unwrap_err();
    assert_eq!(
        err.to_string(),
        "sim.control_period = 0.1: expected a whole multiple of sim.dt = 0.03 (relative \
         tolerance 1e-9)"
    );
    let err = SimSettings::<3>::new(1.05, 0.1, 0.1, rk4).unwrap_err();
    assert_eq!(
        err.to_string(),
        "sim.duration = 1.05: expected a whole multiple of sim.control_period = 0.1 (relative \
         tolerance 1e-9)"
    );
    let s = SimSettings::<3>::new(2.0, 0.025, 0.1, rk4).unwrap();
    assert_eq!(
        (
            s.duration(),
            s.dt(),
            s.control_period(),
            s.substeps(),
            s.periods()
        ),
        (2.0, 0.025, 0.1, 4, 20)
    );
    assert_eq!(s.integrator(), &rk4);
    let dopri = Integrator::Dopri5(DopriSettings::default());
    let adaptive = SimSettings::<3>::new(2.0, 0.025, 0.1, dopri).unwrap();
    assert_eq!(adaptive.integrator(), &dopri);
    assert_eq!(s.sample_time(3), 3.0 * 0.1);
    assert_eq!(
        (s.q_bound, s.qdot_bound, s.torque_limit),
        (None, None, None)
    );
    for (name, bad) in [
        (
            "rtol",
            DopriSettings {
                rtol: 0.0,
                ..DopriSettings::default()
            },
        ),
        (
            "atol",
            DopriSettings {
                atol: f64::NAN,
                ..DopriSettings::default()
            },
        ),
        (
            "h_min",
            DopriSettings {
                h_min: -1.0,
                ..DopriSettings::default()
            },
        ),
        (
            "max_steps_per_sample",
            DopriSettings {
                max_steps_per_sample: 0,
                ..DopriSettings::default()
            },
        ),
    ] {
        let err = SimSettings::<3>::new(1.0, 0.1, 0.1, Integrator::Dopri5(bad)).unwrap_err();
        assert_eq!(err.path, format!("sim.integrator.{name}"), "{err}");
    }
    SimSettings::<3>::new(1.0, 0.1, 0.1, Integrator::Dopri5(DopriSettings::default())).unwrap();
}

#[test]
fn every_stop_knows_its_time() {
    use spacearm_sim::integrator::StepError;
    let errors = [
        StopError::Controller {
            t: 1.5,
            source: ControlError::NonFiniteInput {
                field: "q",
                index: 0,
                value: f64::NAN,
            },
        },
        StopError::Integrator {
            t: 1.5,
            source: StepError::TooManySteps { t: 1.5, max: 1 },
        },
    ];
    for err in errors {
        assert_eq!(err.time(), 1.5, "{err:?}");
    }
}

/// [`PUSHED`]'s disturbance, counting how often it is evaluated.
struct CountingPushes(Cell<u64>);

impl Plant<3> for CountingPushes {
    fn disturbance(&self, t: f64, out: &mut Vector<3>) {
        self.0.set(self.0.get() + 1);
        PUSHED.disturbance(t, out);
    }

    fn acceleration_with(
        &mut self, t: f64, q: &Vector<3>, qdot: &Vector<3>, tau: &Vector<3>, tau_d: &Vector<3>,
        qddot: &mut Vector<3>,
    ) -> Result<(), ModelError> {
        let mut pushed = PUSHED;
        pushed.acceleration_with(t, q, qdot, tau, tau_d, qddot)
    }
}

#[test]
fn rk4_evaluates_the_disturbance_twice_a_step_where_the_step_times_round() {
    // Each RK4 step needs tau_d at its start, middle and end; its end is the next step's start,
    // so consecutive steps share that evaluation: 1 + 2 per step in all. That holds only if the
    // last step of each period ends at the next sample time bit for bit, computed as the next
    // period computes its start (k Tc), not as t0 + substeps dt: with Tc = 0.1 and dt = 0.025
    // the two differ in the last bit at 27 of the first 100 sample times (5 × 0.1 + 4 × 0.025
    // = 0.6, but 6 × 0.1 = 0.6000000000000001).
    let (duration, dt, tc) = (10.0, 0.025, 0.1);
    let mismatches = (0..100)
        .filter(|&k| k as f64 * tc + 4.0 * dt != (k + 1) as f64 * tc)
        .count();
    assert!(
        mismatches > 0,
        "the premise: some sample times round differently"
    );
    let mut plant = CountingPushes(Cell::new(0));
    let mut controller = Scripted::new(|_| Vector::zeros());
    let mut sim = Simulation::new(
        &mut plant,
        *NOMINAL,
        &mut controller,
        &ZERO,
        start(),
        settings(duration, dt, tc),
    );
    let stats = sim.run(&mut []).unwrap();
    assert_eq!(stats.integrator.steps, 400);
    assert_eq!(plant.0.get(), 1 + 2 * 400);
}

#[test]
fn a_references_coordinates_are_the_trajectories_it_was_given_in_order() {
    use spacearm_sim::trajectory::{Reference, Trajectory};
    let given = vec![
        Trajectory::Constant { value: 0.5 },
        Trajectory::Constant { value: -1.0 },
        Trajectory::Constant { value: 2.0 },
    ];
    assert_eq!(
        Reference::new(given.clone()).coordinates(),
        given.as_slice()
    );
    assert_eq!(
        Reference::paper().coordinates().len(),
        3,
        "base and two joints"
    );
}
