//! The FMI 2.0 functions called as an importer calls them: the co-simulation of the plant and
//! controller FMUs reproduces `spacearm run`, and bad calls are refused with a logged message.
#![allow(unsafe_code)] // the tests call the C functions, as an importer does
#![allow(missing_docs)]

use spacearm_fmu::fmi2::*;
use spacearm_fmu::{Layout, Unit, write_resources};
use spacearm_sim::overrides::parse_override;
use spacearm_sim::{CheckedScenario, presets, run_scenario};
use std::ffi::{CStr, CString, c_char, c_int, c_void};

const OK: c_int = 0;
const ERROR: c_int = 3;

/// The log of one instance (the logger's component environment points to it).
#[derive(Default)]
struct Log(Vec<String>);

unsafe extern "C" fn logger(
    env: *mut c_void, _name: *const c_char, _status: c_int, _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is the `Log` the test handed to `fmi2Instantiate`; `message` a C string.
    let log = unsafe { &mut *env.cast::<Log>() };
    log.0.push(
        unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned(),
    );
}

/// An FMU instance with its resources in a temporary folder and its log.
struct Fmu {
    c: *mut c_void,
    log: Box<Log>,
    layout: Layout,
    _dir: tempfile::TempDir,
}

impl Fmu {
    fn new(scenario: &CheckedScenario, unit: Unit) -> Self {
        Self::with_guid(scenario, unit, None).unwrap_or_else(|log| panic!("{:?}", log.0))
    }

    /// Instantiates with `guid` (else the right one); `Err` holds the log of a refusal.
    fn with_guid(
        scenario: &CheckedScenario, unit: Unit, guid: Option<&str>,
    ) -> Result<Self, Box<Log>> {
        let dir = tempfile::tempdir().unwrap();
        let right = write_resources(dir.path(), scenario, &unit).unwrap();
        let mut log = Box::<Log>::default();
        let callbacks = CallbackFunctions {
            // SAFETY: called with exactly the five fixed arguments (the message is passed
            // pre-formatted), which the non-variadic function reads.
            logger: Some(unsafe {
                std::mem::transmute::<
                    unsafe extern "C" fn(
                        *mut c_void,
                        *const c_char,
                        c_int,
                        *const c_char,
                        *const c_char,
                    ),
                    unsafe extern "C" fn(
                        *mut c_void,
                        *const c_char,
                        c_int,
                        *const c_char,
                        *const c_char,
                        ...
                    ),
                >(logger)
            }),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: (&raw mut *log).cast(),
        };
        let uri = CString::new(format!("file://{}", dir.path().display())).unwrap();
        let guid = CString::new(guid.unwrap_or(&right)).unwrap();
        // SAFETY: valid strings and callbacks; the log outlives the instance (freed on drop).
        let c = unsafe {
            fmi2Instantiate(
                c"test".as_ptr(),
                1,
                guid.as_ptr(),
                uri.as_ptr(),
                &callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err(log);
        }
        let layout = Layout::new(scenario, &unit).unwrap();
        Ok(Self {
            c,
            log,
            layout,
            _dir: dir,
        })
    }

    fn vr(&self, name: &str) -> u32 {
        self.layout
            .variables
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}")) as u32
    }

    fn get(&self, names: &[String]) -> (c_int, Vec<f64>) {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: a live instance and arrays of the given length.
        let status = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (status, out)
    }

    fn set(&self, names: &[String], values: &[f64]) -> c_int {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        // SAFETY: as above.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    fn init(&self) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), OK, "{:?}", self.log.0);
        }
    }

    fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: a live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }

    fn last_message(&self) -> &str {
        self.log.0.last().map(String::as_str).unwrap_or("")
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: instantiated by `Fmu::new`, freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (0..n).map(|i| format!("{prefix}{i}")).collect()
}

/// Case 3 shortened to `duration` seconds.
fn case3(duration: f64) -> CheckedScenario {
    let mut s = presets::case3();
    s.sim.duration = duration;
    s.metrics.window = Some([0.0, duration]);
    s.validate().unwrap()
}

/// Steps the plant and controller FMUs as the master of docs/fmi.md does, for `periods`
/// periods; returns `(q, tau)` at every sample.
fn cosimulate(
    plant: &Fmu, controller: &Fmu, n: usize, tc: f64, periods: u64,
) -> Vec<(Vec<f64>, Vec<f64>)> {
    let (q, qdot, tau) = (names("q", n), names("qdot", n), names("tau", n));
    let states: Vec<String> = q.iter().chain(&qdot).cloned().collect();
    let mut out = Vec::new();
    for k in 0..periods {
        let t = k as f64 * tc;
        let (status, x) = plant.get(&states);
        assert_eq!(status, OK);
        assert_eq!(controller.set(&states, &x), OK);
        let (status, u) = controller.get(&tau);
        assert_eq!(status, OK, "{:?}", controller.log.0);
        assert_eq!(plant.set(&tau, &u), OK);
        assert_eq!(plant.step(t, tc), OK, "{:?}", plant.log.0);
        assert_eq!(controller.step(t, tc), OK, "{:?}", controller.log.0);
        out.push((x[..n].to_vec(), u));
    }
    out
}

#[test]
fn the_cosimulation_of_the_case3_fmus_is_the_run_bit_for_bit() {
    let scenario = case3(0.2);
    let run = run_scenario(&scenario);
    let wnn = run.run("NFTSMC-WNN").unwrap();
    let plant = Fmu::new(&scenario, Unit::Plant);
    let controller = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    plant.init();
    controller.init();
    let tc = scenario.sim().control_period;
    let periods = scenario.sim().timing.periods();
    let samples = cosimulate(&plant, &controller, 3, tc, periods);
    let every = scenario.record_every() as usize;
    let time = wnn.series.column("t").unwrap();
    for (row, &t) in time.iter().enumerate().take(time.len() - 1) {
        let k = row * every;
        assert_eq!(t, k as f64 * tc);
        for i in 0..3 {
            let q = wnn.series.column(&format!("q{i}")).unwrap()[row];
            let tau = wnn.series.column(&format!("tau{i}")).unwrap()[row];
            assert_eq!(samples[k].0[i].to_bits(), q.to_bits(), "q{i} at t = {t}");
            assert_eq!(
                samples[k].1[i].to_bits(),
                tau.to_bits(),
                "tau{i} at t = {t}"
            );
        }
    }
    // The reference output is the scenario's.
    let (_, qd) = controller.get(&names("qd", 3));
    let last = wnn.series.column("qd0").unwrap().last().copied().unwrap();
    assert_eq!(qd[0].to_bits(), last.to_bits());
}

#[test]
fn a_second_read_gives_the_same_torque_and_new_inputs_recompute_it() {
    let scenario = case3(0.01);
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    c.init();
    let tau = names("tau", 3);
    let (_, first) = c.get(&tau);
    let (_, again) = c.get(&tau);
    assert_eq!(first, again);
    assert_eq!(c.set(&names("q", 3), &[1.0, 1.0, 1.0]), OK);
    let (_, moved) = c.get(&tau);
    assert_ne!(first, moved);
    assert_eq!(c.set(&names("q", 3), &[2.0, 2.0, 2.0]), OK);
    let (_, back) = c.get(&tau);
    assert_eq!(
        first, back,
        "the committed state did not change while reading"
    );
}

#[test]
fn a_gain_set_as_a_parameter_is_the_same_as_set_on_the_command_line() {
    let scenario = case3(0.01);
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    let name = "controllers.NFTSMC-WNN.reaching.eps".to_string();
    assert!(c.layout.variables.iter().any(|v| v.name == name));
    assert_eq!(
        c.set(std::slice::from_ref(&name), &[3.5]),
        OK,
        "{:?}",
        c.log.0
    );
    c.init();
    let (_, tau) = c.get(&names("tau", 3));
    let over = parse_override(&format!("{name}=3.5")).unwrap();
    let changed = spacearm_sim::source::load("case3", &[over]).unwrap();
    let run = spacearm_sim::run_controller(&changed, 1);
    assert_eq!(run.label, "NFTSMC-WNN");
    let expected = run.series.column("tau0").unwrap()[0];
    assert_eq!(tau[0].to_bits(), expected.to_bits());
    let (_, unchanged) = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()))
        .tap_init()
        .get(&names("tau", 3));
    assert_ne!(tau[0], unchanged[0], "the gain changed the torque");
    // After initialisation a fixed parameter is refused.
    assert_eq!(c.set(std::slice::from_ref(&name), &[1.0]), ERROR);
    assert!(
        c.last_message().contains("fixed parameter"),
        "{}",
        c.last_message()
    );
}

trait TapInit {
    fn tap_init(self) -> Self;
}
impl TapInit for Fmu {
    fn tap_init(self) -> Self {
        self.init();
        self
    }
}

#[test]
fn a_wrong_guid_is_refused_with_a_message() {
    let scenario = case3(0.01);
    let log = Fmu::with_guid(
        &scenario,
        Unit::Plant,
        Some("{00000000-0000-0000-0000-000000000000}"),
    )
    .err()
    .expect("refused");
    assert!(log.0[0].contains("is not this FMU's GUID"), "{:?}", log.0);
}

#[test]
fn a_step_that_is_not_the_control_period_is_an_error_with_a_message() {
    let scenario = case3(0.01);
    let tc = scenario.sim().control_period;
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    c.init();
    assert_eq!(c.step(0.0, 2.0 * tc), ERROR);
    assert!(
        c.last_message().contains("is not the control period"),
        "{}",
        c.last_message()
    );
    // The instance is in its error state now: stepping again is refused; reset recovers.
    assert_eq!(c.step(0.0, tc), ERROR);
    assert!(
        c.last_message().contains("not allowed in state Error"),
        "{}",
        c.last_message()
    );
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi2Reset(c.c) }, OK);
    c.init();
    assert_eq!(c.step(0.0, tc), OK);
    // The plant takes whole multiples of the period, and refuses a wrong communication point.
    let p = Fmu::new(&scenario, Unit::Plant);
    p.init();
    assert_eq!(p.step(0.0, 3.0 * tc), OK);
    assert_eq!(p.step(3.0 * tc, 1.5 * tc), ERROR);
    assert!(
        p.last_message().contains("not a whole multiple"),
        "{}",
        p.last_message()
    );
    let p = Fmu::new(&scenario, Unit::Plant);
    p.init();
    assert_eq!(p.step(5.0 * tc, tc), ERROR);
    assert!(
        p.last_message().contains("currentCommunicationPoint"),
        "{}",
        p.last_message()
    );
}

#[test]
fn calls_in_the_wrong_state_are_refused_with_a_message() {
    let scenario = case3(0.01);
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    assert_eq!(c.step(0.0, 1e-4), ERROR);
    assert!(
        c.last_message()
            .contains("fmi2DoStep is not allowed in state Instantiated")
    );
    // SAFETY: a live instance (a fresh one: the first is in its error state).
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(c.c), ERROR);
    }
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    assert_eq!(c.get(&names("tau", 1)).0, ERROR);
    assert!(
        c.last_message()
            .contains("fmi2GetReal is not allowed in state Instantiated")
    );
    let c = Fmu::new(&scenario, Unit::Plant);
    c.init();
    assert_eq!(c.set(&names("q", 1), &[1.0]), ERROR, "an output");
    assert!(c.last_message().contains("is an output"));
    // A null instance is an error, never a crash.
    // SAFETY: null is allowed.
    assert_eq!(
        unsafe { fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-4, 0) },
        ERROR
    );
}

#[test]
fn a_nan_input_is_refused_with_a_message() {
    let scenario = case3(0.01);
    let c = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    c.init();
    assert_eq!(c.set(&names("qdot", 1), &[f64::NAN]), ERROR);
    assert!(
        c.last_message()
            .contains("qdot0 = NaN is not a finite number"),
        "{}",
        c.last_message()
    );
    let p = Fmu::new(&scenario, Unit::Plant);
    p.init();
    assert_eq!(p.set(&names("tau", 1), &[f64::INFINITY]), ERROR);
    assert!(
        p.last_message()
            .contains("tau0 = inf is not a finite number"),
        "{}",
        p.last_message()
    );
}

#[test]
fn a_saved_state_rolls_back_and_a_serialised_one_forks_the_same_run() {
    let scenario = case3(0.01);
    let tc = scenario.sim().control_period;
    let plant = Fmu::new(&scenario, Unit::Plant);
    let controller = Fmu::new(&scenario, Unit::Controller("NFTSMC-WNN".into()));
    plant.init();
    controller.init();
    let _ = cosimulate(&plant, &controller, 3, tc, 5);
    let mut saved = [std::ptr::null_mut(); 2];
    for (fmu, slot) in [&plant, &controller].into_iter().zip(&mut saved) {
        // SAFETY: a live instance and a writable slot.
        assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, slot) }, OK);
    }
    let continue_from = |k: u64| {
        let mut out = Vec::new();
        for j in 0..5 {
            let t = (k + j) as f64 * tc;
            let states: Vec<String> = names("q", 3).into_iter().chain(names("qdot", 3)).collect();
            let (_, x) = plant.get(&states);
            controller.set(&states, &x);
            let (_, u) = controller.get(&names("tau", 3));
            plant.set(&names("tau", 3), &u);
            assert_eq!(plant.step(t, tc), OK);
            assert_eq!(controller.step(t, tc), OK);
            out.push((x, u));
        }
        out
    };
    let first = continue_from(5);
    for (fmu, state) in [&plant, &controller].into_iter().zip(saved) {
        // SAFETY: a state from this instance.
        assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, state) }, OK);
    }
    assert_eq!(continue_from(5), first, "rolled back");
    // Serialised, de-serialised into the saved slot, restored: the same continuation.
    for (fmu, state) in [&plant, &controller].into_iter().zip(saved) {
        let mut size = 0;
        // SAFETY: a live instance, a state of it and buffers of the given sizes.
        unsafe {
            assert_eq!(fmi2SerializedFMUstateSize(fmu.c, state, &mut size), OK);
            let mut bytes = vec![0 as c_char; size];
            assert_eq!(
                fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr(), size),
                OK
            );
            let mut fresh = std::ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr(), size, &mut fresh),
                OK
            );
            assert_eq!(fmi2SetFMUstate(fmu.c, fresh), OK);
            assert_eq!(fmi2FreeFMUstate(fmu.c, &mut fresh), OK);
            assert!(fresh.is_null());
            let garbage = [1 as c_char; 16];
            let mut none = std::ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(fmu.c, garbage.as_ptr(), 16, &mut none),
                ERROR
            );
            assert!(
                fmu.last_message()
                    .contains("not a serialised spacearm FMU state")
            );
        }
    }
    // De-serialising failed: the instances are in their error state; restore the saved one.
    for (fmu, mut state) in [&plant, &controller].into_iter().zip(saved) {
        // SAFETY: as above.
        unsafe {
            assert_eq!(fmi2SetFMUstate(fmu.c, state), OK);
            assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
        }
    }
    assert_eq!(continue_from(5), first, "after de-serialisation");
}

#[test]
fn the_spatial_plant_reports_its_base_and_end_effectors() {
    let mut s = presets::spatial_case3();
    s.sim.duration = 0.01;
    s.metrics.window = Some([0.0, 0.01]);
    let scenario = s.validate().unwrap();
    let plant = Fmu::new(&scenario, Unit::Plant);
    plant.init();
    let names: Vec<String> = plant
        .layout
        .variables
        .iter()
        .skip(plant.layout.inputs)
        .take(plant.layout.outputs)
        .map(|v| v.name.clone())
        .collect();
    assert!(names.iter().any(|n| n == "ee0_x"), "{names:?}");
    let (status, values) = plant.get(&names);
    assert_eq!(status, OK);
    assert!(values.iter().all(|v| v.is_finite()), "{values:?}");
}
