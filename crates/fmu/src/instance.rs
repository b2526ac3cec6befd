//! One FMU instance in safe Rust: its resources, its variables and the FMI 2.0 co-simulation
//! state machine. The C functions ([`crate::fmi2`]) convert pointers and call these methods; every
//! refusal is a [`Failure`] with the status to return and the message to log.

use crate::description::{Causality, Layout, Unit, guid};
use crate::units::{Running, build};
use spacearm_sim::CheckedScenario;
use spacearm_sim::overrides::Override;
use spacearm_sim::source::{check_tree, load_tree, read_file};
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// An FMI status other than `fmi2OK`, with what went wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// `fmi2Discard` or `fmi2Error`.
    pub status: Status,
    /// The message for the logger.
    pub message: String,
}

/// The FMI 2.0 status codes (`fmi2Status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub enum Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
    /// `fmi2Pending`.
    Pending = 5,
}

/// A refusal with `fmi2Error`.
pub(crate) fn error(message: impl Into<String>) -> Failure {
    Failure {
        status: Status::Error,
        message: message.into(),
    }
}

/// Where an instance is in the FMI 2.0 co-simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Stepping (`fmi2DoStep` allowed).
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`: only reading, `fmi2SetFMUstate`, `fmi2Reset`,
    /// `fmi2Terminate` and `fmi2FreeInstance` remain.
    Error,
}

/// The FMU's resources as read at instantiation.
#[derive(Clone)]
struct Resources {
    unit: Unit,
    tree: Table,
    origin: String,
    scenario: CheckedScenario,
    layout: Layout,
}

/// A state of an instance (`fmi2GetFMUstate`), or its history for serialisation.
#[derive(Clone)]
pub struct Snapshot {
    mode: Mode,
    values: Vec<f64>,
    unit: Option<Box<dyn Running>>,
    history: Vec<Step>,
}

impl Clone for Box<dyn Running> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}

/// One committed `fmi2DoStep`: the inputs it used, its communication point and step size.
#[derive(Clone, Debug, PartialEq)]
struct Step {
    inputs: Vec<f64>,
    t: f64,
    h: f64,
}

/// An instance of the controller or plant FMU.
pub struct Instance {
    resources: Resources,
    mode: Mode,
    /// The value of every input and parameter, by value reference (outputs hold NaN).
    values: Vec<f64>,
    /// Built at the first read or step after the parameters are final.
    unit: Option<Box<dyn Running>>,
    /// Every step since initialisation: the serialised state (replayed from the parameters).
    history: Vec<Step>,
}

/// The folder of a `file://` URI (`file:///tmp/x/resources`, `file:/tmp/x`, `file://localhost/…`),
/// percent-decoded.
pub fn uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))
        .ok_or_else(|| format!("fmuResourceLocation = {uri:?} is not a file:// URI"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).unwrap_or("");
            if let Ok(b) = u8::from_str_radix(hex, 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8(out)
        .map(PathBuf::from)
        .map_err(|_| format!("fmuResourceLocation = {uri:?} is not UTF-8 after decoding"))
}

/// Reads a resource file to text.
fn read(dir: &Path, name: &str) -> Result<String, String> {
    let path = dir.join(name);
    std::fs::read_to_string(&path).map_err(|e| format!("could not read {}: {e}", path.display()))
}

impl Instance {
    /// Reads the FMU's resources from `resources` and checks `fmu_guid` against them.
    pub fn new(resources: &Path, fmu_guid: &str) -> Result<Self, Failure> {
        let unit_text = read(resources, "fmu.toml").map_err(error)?;
        let unit = Unit::from_toml(&unit_text).map_err(error)?;
        let scenario_path = resources.join("scenario.toml");
        let scenario_text = read(resources, "scenario.toml").map_err(error)?;
        let origin = scenario_path.display().to_string();
        let tree = read_file(&scenario_path).map_err(|e| error(e.to_string()))?;
        let scenario = check_tree(tree.clone(), &origin).map_err(|e| error(e.to_string()))?;
        let robot_bytes: Vec<&[u8]> = scenario.robot_file().iter().map(|f| &f.bytes[..]).collect();
        let expected = guid(&unit_text, &scenario_text, &robot_bytes);
        if fmu_guid != expected {
            return Err(error(format!(
                "fmuGUID = {fmu_guid:?} is not this FMU's GUID {expected:?} (the \
                 modelDescription.xml belongs to another FMU or another version of its resources)"
            )));
        }
        let layout = Layout::new(&scenario, &unit).map_err(error)?;
        let resources = Resources {
            unit,
            tree,
            origin,
            scenario,
            layout,
        };
        let mut instance = Self {
            values: Vec::new(),
            resources,
            mode: Mode::Instantiated,
            unit: None,
            history: Vec::new(),
        };
        instance.reset_values();
        Ok(instance)
    }

    /// The variables.
    pub fn layout(&self) -> &Layout {
        &self.resources.layout
    }

    /// Where the instance is in the state machine.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    fn reset_values(&mut self) {
        self.values = self
            .resources
            .layout
            .variables
            .iter()
            .map(|v| v.start.unwrap_or(f64::NAN))
            .collect();
    }

    /// Refuses `call` unless the instance is in one of `allowed`.
    fn expect(&self, call: &str, allowed: &[Mode]) -> Result<(), Failure> {
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            Err(error(format!(
                "{call} is not allowed in state {:?} (allowed in {allowed:?})",
                self.mode
            )))
        }
    }

    /// Records a failure: an `fmi2Error` puts the instance in its error state.
    fn fail<T>(&mut self, result: Result<T, Failure>) -> Result<T, Failure> {
        if let Err(f) = &result {
            if f.status == Status::Error {
                self.mode = Mode::Error;
            }
        }
        result
    }

    /// `fmi2SetupExperiment`: only a start time of 0 is supported (the scenario's own time).
    pub fn setup_experiment(&mut self, start_time: f64) -> Result<(), Failure> {
        let r = self
            .expect("fmi2SetupExperiment", &[Mode::Instantiated])
            .and_then(|()| {
                if start_time == 0.0 {
                    Ok(())
                } else {
                    Err(error(format!(
                        "startTime = {start_time:?} s: the scenario's time starts at 0"
                    )))
                }
            });
        self.fail(r)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Result<(), Failure> {
        let r = self.expect("fmi2EnterInitializationMode", &[Mode::Instantiated]);
        self.fail(r)?;
        self.mode = Mode::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: builds the unit with the parameters as set.
    pub fn exit_initialization(&mut self) -> Result<(), Failure> {
        let r = self
            .expect("fmi2ExitInitializationMode", &[Mode::Initialization])
            .and_then(|()| self.ensure_unit());
        self.fail(r)?;
        self.mode = Mode::StepComplete;
        Ok(())
    }

    /// The scenario with the parameters applied as `--set` overrides (one code path with
    /// `--set`), checked.
    fn scenario_with_parameters(&self) -> Result<Option<CheckedScenario>, Failure> {
        let overrides: Vec<Override> = self
            .resources
            .layout
            .parameters()
            .filter(|(vr, v)| v.start.map(f64::to_bits) != Some(self.values[*vr].to_bits()))
            .map(|(vr, v)| Override {
                key: v.name.clone(),
                value: Value::Float(self.values[vr]),
            })
            .collect();
        if overrides.is_empty() {
            return Ok(None);
        }
        load_tree(
            self.resources.tree.clone(),
            &self.resources.origin,
            &overrides,
        )
        .map(Some)
        .map_err(|e| error(e.to_string()))
    }

    fn ensure_unit(&mut self) -> Result<(), Failure> {
        if self.unit.is_none() {
            let changed = self.scenario_with_parameters()?;
            let scenario = changed.as_ref().unwrap_or(&self.resources.scenario);
            self.unit = Some(build(scenario, &self.resources.unit).map_err(error)?);
        }
        Ok(())
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Failure> {
        let r = self.set_real_checked(vrs, values);
        self.fail(r)
    }

    fn set_real_checked(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Failure> {
        self.expect(
            "fmi2SetReal",
            &[Mode::Instantiated, Mode::Initialization, Mode::StepComplete],
        )?;
        for (&vr, &value) in vrs.iter().zip(values) {
            let variable = self
                .resources
                .layout
                .variables
                .get(vr as usize)
                .ok_or_else(|| {
                    error(format!("fmi2SetReal: no variable has valueReference {vr}"))
                })?;
            match variable.causality {
                Causality::Output => {
                    return Err(error(format!(
                        "fmi2SetReal: {} (valueReference {vr}) is an output",
                        variable.name
                    )));
                }
                Causality::Parameter if self.mode == Mode::StepComplete => {
                    return Err(error(format!(
                        "fmi2SetReal: {} (valueReference {vr}) is a fixed parameter: set it \
                         before fmi2ExitInitializationMode",
                        variable.name
                    )));
                }
                Causality::Parameter => self.unit = None,
                Causality::Input => {}
            }
            if !value.is_finite() {
                return Err(error(format!(
                    "fmi2SetReal: {} = {value:?} is not a finite number",
                    variable.name
                )));
            }
            self.values[vr as usize] = value;
        }
        Ok(())
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Failure> {
        let r = self.get_real_checked(vrs, out);
        self.fail(r)
    }

    fn get_real_checked(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Failure> {
        self.expect(
            "fmi2GetReal",
            &[
                Mode::Initialization,
                Mode::StepComplete,
                Mode::Terminated,
                Mode::Error,
            ],
        )?;
        let first_output = self.resources.layout.inputs;
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let causality = self
                .resources
                .layout
                .variables
                .get(vr as usize)
                .ok_or_else(|| error(format!("fmi2GetReal: no variable has valueReference {vr}")))?
                .causality;
            *slot = if causality == Causality::Output {
                if self.mode == Mode::Error && self.unit.is_none() {
                    f64::NAN
                } else {
                    self.ensure_unit()?;
                    let inputs = &self.values[..first_output];
                    let unit = self.unit.as_mut().expect("built above");
                    unit.output(inputs, vr as usize - first_output)
                        .map_err(error)?
                }
            } else {
                self.values[vr as usize]
            };
        }
        Ok(())
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        let r = self.do_step_checked(t, h);
        self.fail(r)
    }

    fn do_step_checked(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        self.expect("fmi2DoStep", &[Mode::StepComplete])?;
        let inputs = self.values[..self.resources.layout.inputs].to_vec();
        let unit = self
            .unit
            .as_mut()
            .expect("built at fmi2ExitInitializationMode");
        unit.step(&inputs, t, h).map_err(error)?;
        self.history.push(Step { inputs, t, h });
        Ok(())
    }

    /// The unit's current communication point (s), once built.
    pub fn time(&self) -> Option<f64> {
        self.unit.as_ref().map(|u| u.time())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), Failure> {
        let r = self.expect("fmi2Terminate", &[Mode::StepComplete, Mode::Error]);
        self.fail(r)?;
        self.mode = Mode::Terminated;
        Ok(())
    }

    /// Puts the instance in its error state (after a caught panic).
    pub(crate) fn poison(&mut self) {
        self.mode = Mode::Error;
    }

    /// `fmi2Reset`: back to the state after `fmi2Instantiate`, start values included.
    pub fn reset(&mut self) {
        self.mode = Mode::Instantiated;
        self.unit = None;
        self.history.clear();
        self.reset_values();
    }

    /// `fmi2GetFMUstate`.
    pub fn snapshot(&mut self) -> Result<Snapshot, Failure> {
        let r = self.expect(
            "fmi2GetFMUstate",
            &[Mode::Initialization, Mode::StepComplete, Mode::Terminated],
        );
        self.fail(r)?;
        Ok(Snapshot {
            mode: self.mode,
            values: self.values.clone(),
            unit: self.unit.clone(),
            history: self.history.clone(),
        })
    }

    /// `fmi2SetFMUstate`.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), Failure> {
        let r = self.expect(
            "fmi2SetFMUstate",
            &[
                Mode::Initialization,
                Mode::StepComplete,
                Mode::Terminated,
                Mode::Error,
            ],
        );
        self.fail(r)?;
        self.mode = snapshot.mode;
        self.values.clone_from(&snapshot.values);
        self.unit.clone_from(&snapshot.unit);
        self.history.clone_from(&snapshot.history);
        Ok(())
    }

    /// `fmi2SerializeFMUstate`'s bytes: a header, the values, then every step's inputs, time
    /// and size (little-endian `f64`s). De-serialising replays the steps from the parameters,
    /// which reproduces the state exactly: every unit is deterministic.
    pub fn serialize(snapshot: &Snapshot) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(MAGIC);
        let mode = Mode::ALL
            .iter()
            .position(|m| *m == snapshot.mode)
            .unwrap_or(0) as u64;
        for word in [
            mode,
            snapshot.values.len() as u64,
            snapshot.history.len() as u64,
        ] {
            out.extend_from_slice(&word.to_le_bytes());
        }
        let built = u64::from(snapshot.unit.is_some());
        out.extend_from_slice(&built.to_le_bytes());
        let floats = snapshot.values.iter().chain(
            snapshot
                .history
                .iter()
                .flat_map(|s| s.inputs.iter().chain([&s.t, &s.h])),
        );
        for x in floats {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out
    }

    /// `fmi2DeSerializeFMUstate`: the state `bytes` describe, rebuilt on this instance.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot, Failure> {
        let bad = |what: &str| error(format!("fmi2DeSerializeFMUstate: {what}"));
        let body = bytes
            .strip_prefix(MAGIC)
            .ok_or_else(|| bad("not a serialised spacearm FMU state"))?;
        let mut words = body
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")));
        let mut next = || words.next().ok_or_else(|| bad("the data ends early"));
        let mode = *Mode::ALL
            .get(next()? as usize)
            .ok_or_else(|| bad("unknown state"))?;
        let (count, steps, built) = (next()? as usize, next()? as usize, next()? == 1);
        let inputs = self.resources.layout.inputs;
        if count != self.values.len() {
            return Err(bad(
                "the state is of another FMU (its variable count differs)",
            ));
        }
        let mut float = || next().map(f64::from_bits);
        let values = (0..count).map(|_| float()).collect::<Result<Vec<_>, _>>()?;
        let mut history = Vec::with_capacity(steps.min(1 << 20));
        for _ in 0..steps {
            let step_inputs = (0..inputs)
                .map(|_| float())
                .collect::<Result<Vec<_>, _>>()?;
            history.push(Step {
                inputs: step_inputs,
                t: float()?,
                h: float()?,
            });
        }
        // Replay on a scratch instance state, then hand the result back.
        let saved = (
            self.mode,
            self.values.clone(),
            self.unit.take(),
            std::mem::take(&mut self.history),
        );
        self.values = values.clone();
        let replayed = (|| {
            if built {
                self.ensure_unit()?;
                let unit = self.unit.as_mut().expect("built above");
                for step in &history {
                    unit.step(&step.inputs, step.t, step.h).map_err(error)?;
                }
            }
            Ok::<_, Failure>(self.unit.take())
        })();
        (self.mode, self.values, self.unit, self.history) = saved;
        Ok(Snapshot {
            mode,
            values,
            unit: replayed?,
            history,
        })
    }
}

/// The first bytes of a serialised state.
const MAGIC: &[u8; 8] = b"SPARMFS1";

impl Mode {
    const ALL: [Mode; 5] = [
        Mode::Instantiated,
        Mode::Initialization,
        Mode::StepComplete,
        Mode::Terminated,
        Mode::Error,
    ];
}
