//! What an FMU is: which unit of a scenario it holds ([`Unit`]), its variables in value-reference
//! order ([`Layout`]), its GUID and its `modelDescription.xml`. The export and the library read
//! the same functions, so the variables a master sees in the description are the ones the
//! library serves.

use spacearm_sim::scenario::CheckedScenario;
use spacearm_sim::spatial::base_motion_columns;
use std::fmt::Write as _;
use toml::{Table, Value};
use twox_hash::XxHash3_128;

/// The FMI model identifier: the shared library is `binaries/<platform>/spacearm_fmu.so`.
pub const MODEL_IDENTIFIER: &str = "spacearm_fmu";

/// Which part of a scenario an FMU holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Unit {
    /// The controller entry with this label.
    Controller(String),
    /// The scenario's plant (robot, disturbance, actuators, sensors, integrator).
    Plant,
}

impl Unit {
    /// The unit as the FMU's `resources/fmu.toml` holds it.
    pub fn to_toml(&self) -> String {
        match self {
            Unit::Controller(label) => {
                let mut table = Table::new();
                table.insert("unit".into(), Value::String("controller".into()));
                table.insert("label".into(), Value::String(label.clone()));
                toml::to_string(&table).expect("a table of strings serialises")
            }
            Unit::Plant => "unit = \"plant\"\n".into(),
        }
    }

    /// Reads `resources/fmu.toml`.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let table: Table = toml::from_str(text).map_err(|e| format!("fmu.toml: {e}"))?;
        match table.get("unit").and_then(Value::as_str) {
            Some("plant") => Ok(Unit::Plant),
            Some("controller") => match table.get("label").and_then(Value::as_str) {
                Some(label) => Ok(Unit::Controller(label.to_string())),
                None => Err("fmu.toml: `label` is missing (a controller's label)".into()),
            },
            other => Err(format!(
                "fmu.toml: unit = {other:?}, expected \"controller\" or \"plant\""
            )),
        }
    }
}

/// An FMI variable's causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the master.
    Input,
    /// Read by the master.
    Output,
    /// A controller gain: set before initialisation (`variability="fixed"`).
    Parameter,
}

/// One scalar `Real` variable; its value reference is its index in [`Layout::variables`].
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The name (`q0`, `tau1`, `controllers.NFTSMC-WNN.reaching.eps[0]`).
    pub name: String,
    /// Input, output or parameter.
    pub causality: Causality,
    /// The start value (inputs and parameters).
    pub start: Option<f64>,
    /// Outputs: the input value references it depends on directly (direct feedthrough).
    pub depends_on: Vec<usize>,
}

/// An FMU's variables: inputs, then outputs, then parameters, in value-reference order.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Every variable; the index is the value reference.
    pub variables: Vec<Variable>,
    /// How many inputs (value references `0..inputs`).
    pub inputs: usize,
    /// How many outputs (value references `inputs..inputs + outputs`).
    pub outputs: usize,
}

impl Layout {
    /// The variables of `unit` of `scenario`; an unknown label is an error naming the labels.
    pub fn new(scenario: &CheckedScenario, unit: &Unit) -> Result<Self, String> {
        let n = scenario.n();
        let mut variables = Vec::new();
        let mut push = |name: String, causality, start, depends_on| {
            variables.push(Variable {
                name,
                causality,
                start,
                depends_on,
            })
        };
        let numbered = |prefix: &'static str| (0..n).map(move |i| format!("{prefix}{i}"));
        match unit {
            Unit::Controller(label) => {
                let entry = controller_entry(scenario, label)?;
                for (name, start) in numbered("q").zip(&entry.q0) {
                    push(name, Causality::Input, Some(*start), vec![]);
                }
                for (name, start) in numbered("qdot").zip(&entry.qdot0) {
                    push(name, Causality::Input, Some(*start), vec![]);
                }
                for name in numbered("tau") {
                    push(name, Causality::Output, None, (0..2 * n).collect());
                }
                for name in numbered("qd") {
                    push(name, Causality::Output, None, vec![]);
                }
                for (name, start) in controller_parameters(scenario, label)? {
                    push(name, Causality::Parameter, Some(start), vec![]);
                }
            }
            Unit::Plant => {
                for name in numbered("tau") {
                    push(name, Causality::Input, Some(0.0), vec![]);
                }
                let mut outputs: Vec<String> = numbered("q").chain(numbered("qdot")).collect();
                if scenario.hardware().sensor.is_some() {
                    outputs.extend(numbered("q_meas").chain(numbered("qdot_meas")));
                }
                if let Some(robot) = scenario.robot().spatial() {
                    outputs.extend(base_motion_columns(robot));
                }
                for name in outputs {
                    push(name, Causality::Output, None, vec![]);
                }
            }
        }
        let count = |c| variables.iter().filter(|v| v.causality == c).count();
        let (inputs, outputs) = (count(Causality::Input), count(Causality::Output));
        Ok(Self {
            variables,
            inputs,
            outputs,
        })
    }

    /// The parameters' value references and variables.
    pub fn parameters(&self) -> impl Iterator<Item = (usize, &Variable)> {
        self.variables
            .iter()
            .enumerate()
            .skip(self.inputs + self.outputs)
    }
}

/// The checked controller entry labelled `label`.
fn controller_entry<'a>(
    scenario: &'a CheckedScenario, label: &str,
) -> Result<&'a spacearm_sim::scenario::CheckedController, String> {
    scenario
        .controllers()
        .iter()
        .find(|c| c.label == label)
        .ok_or_else(|| {
            let labels: Vec<&str> = scenario
                .controllers()
                .iter()
                .map(|c| c.label.as_str())
                .collect();
            format!("--controller {label:?}: the scenario's controllers are {labels:?}")
        })
}

/// The controller's gains as parameters: every floating-point value of its `[[controllers]]`
/// entry in the scenario file (lists element by element), named by the `--set` key path that
/// sets it (`controllers.NFTSMC-WNN.reaching.eps[0]`), with the file's value. Its initial state
/// is the FMU's inputs' start values, not a parameter.
fn controller_parameters(
    scenario: &CheckedScenario, label: &str,
) -> Result<Vec<(String, f64)>, String> {
    let tree: Table = toml::from_str(scenario.file()).map_err(|e| format!("scenario: {e}"))?;
    let entry = tree
        .get("controllers")
        .and_then(Value::as_array)
        .and_then(|entries| {
            entries
                .iter()
                .filter_map(Value::as_table)
                .find(|e| e.get("label").and_then(Value::as_str) == Some(label))
        })
        .ok_or_else(|| format!("the scenario file has no controller labelled {label:?}"))?;
    let mut out = Vec::new();
    for (key, value) in entry {
        if key != "initial" {
            flatten(&format!("controllers.{label}.{key}"), value, &mut out);
        }
    }
    Ok(out)
}

/// Appends every float leaf under `value` at key path `path`.
fn flatten(path: &str, value: &Value, out: &mut Vec<(String, f64)>) {
    match value {
        Value::Float(x) => out.push((path.to_string(), *x)),
        Value::Table(table) => {
            for (key, value) in table {
                flatten(&format!("{path}.{key}"), value, out);
            }
        }
        Value::Array(items) if items.iter().all(Value::is_float) => {
            for (i, item) in items.iter().enumerate() {
                flatten(&format!("{path}[{i}]"), item, out);
            }
        }
        _ => {}
    }
}

/// The GUID of an FMU with these resources: a 128-bit hash of `fmu.toml`, `scenario.toml` and
/// the robot files, written as a UUID. A library given another GUID refuses to instantiate.
pub fn guid(unit_toml: &str, scenario_toml: &str, robot_files: &[&[u8]]) -> String {
    let mut hasher = XxHash3_128::new();
    for part in [unit_toml.as_bytes(), scenario_toml.as_bytes()]
        .into_iter()
        .chain(robot_files.iter().copied())
    {
        hasher.write(&(part.len() as u64).to_le_bytes());
        hasher.write(part);
    }
    let h = hasher.finish_128();
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Escapes text for an XML attribute.
fn attr(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// A number as the description writes it: Rust's shortest round-trip form.
fn number(x: f64) -> String {
    format!("{x:?}")
}

/// The FMU's `modelDescription.xml` (FMI 2.0, co-simulation only).
pub fn model_description(
    scenario: &CheckedScenario, unit: &Unit, layout: &Layout, guid: &str,
) -> String {
    let sim = scenario.sim();
    let (name, what) = match unit {
        Unit::Controller(label) => (
            format!("{} {label} controller", scenario.name()),
            format!(
                "The {label} controller of scenario {}: tau from the measured q, qdot set at \
                 the same communication point; fmi2DoStep commits the controller's state; the \
                 step is the control period {} s",
                scenario.name(),
                number(sim.control_period)
            ),
        ),
        Unit::Plant => (
            format!("{} plant", scenario.name()),
            format!(
                "The plant of scenario {}: tau held over each step, integrated at dt = {} s; \
                 the step is a whole multiple of the control period {} s",
                scenario.name(),
                number(sim.dt),
                number(sim.control_period)
            ),
        ),
    };
    let mut xml = String::new();
    let w = &mut xml;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="spacearm {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        attr(&name),
        guid,
        attr(&what),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"/>"#
    );
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="0.0" stopTime="{}" stepSize="{}"/>"#,
        number(sim.duration),
        number(sim.control_period)
    );
    let _ = writeln!(w, "  <ModelVariables>");
    for (vr, v) in layout.variables.iter().enumerate() {
        let (causality, rest) = match v.causality {
            Causality::Input => ("input", r#" variability="continuous""#),
            Causality::Output => (
                "output",
                r#" variability="continuous" initial="calculated""#,
            ),
            Causality::Parameter => ("parameter", r#" variability="fixed" initial="exact""#),
        };
        let real = match v.start {
            Some(start) => format!(r#"<Real start="{}"/>"#, number(start)),
            None => "<Real/>".into(),
        };
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{vr}" causality="{causality}"{rest}>{real}</ScalarVariable>"#,
            attr(&v.name)
        );
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let _ = writeln!(w, "    <Outputs>");
    for (vr, v) in layout.variables.iter().enumerate() {
        if v.causality == Causality::Output {
            let deps: Vec<String> = v.depends_on.iter().map(|d| (d + 1).to_string()).collect();
            let kinds = vec!["dependent"; deps.len()];
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}" dependencies="{}" dependenciesKind="{}"/>"#,
                vr + 1,
                deps.join(" "),
                kinds.join(" ")
            );
        }
    }
    let _ = writeln!(w, "    </Outputs>");
    let _ = writeln!(w, "    <InitialUnknowns>");
    for (vr, v) in layout.variables.iter().enumerate() {
        if v.causality == Causality::Output {
            let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, vr + 1);
        }
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    xml
}
