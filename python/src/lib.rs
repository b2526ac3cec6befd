//! # spacearm-python
//!
//! The extension module `spacearm._spacearm`: a thin pyo3 layer over the library crates (no
//! subprocess, no argument parsing). The pure-Python package `spacearm` (in `spacearm/` beside
//! this crate) wraps what it returns in `Results`, `Run`, `SweepResult` and `Model`; the
//! functions here take and give plain Python data (dicts, lists, numpy arrays).
//!
//! - scenarios come from `spacearm_sim::source` (presets, files, `--set` overrides), or from a
//!   dict that is the same TOML tree;
//! - runs go through `spacearm_sim::run`, sweeps through `spacearm_sim::sweep`, the report
//!   through `spacearm_report`;
//! - every Rust error maps to a Python exception in [`errors`]; bad input is `ScenarioError`
//!   (a `ValueError`) with the message the command prints;
//! - the GIL is released while Rust runs (`Python::detach`).

mod cluster;
mod controller;
mod convert;
mod dynamics;
mod errors;
mod outcome;
mod replay;
mod sized;
mod tune;

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use spacearm_sim::InputError;
use spacearm_sim::output::folder_name;
use spacearm_sim::output::write_results;
use spacearm_sim::overrides::Override;
use spacearm_sim::presets::PRESETS;
use spacearm_sim::run::{ScenarioOutcome, run_scenario};
use spacearm_sim::scenario::CheckedScenario;
use spacearm_sim::source::{load, load_tree, scenario_tree};
use spacearm_sim::sweep::{SweepError, SweepSpec, load_sweep, run_sweep_spec};
use toml::{Table, Value};

use crate::convert::{dict_to_table, overrides, table_to_py};
use crate::errors::{ScenarioError, anyhow_error, input_error, write_error};

/// A scenario argument: a preset name or a path (str or `os.PathLike`), or a dict.
enum Source {
    Named(String),
    Tree(Table, String),
}

/// A path-like argument as a string.
pub(crate) fn path_string(value: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Some(s.to_cow()?.into_owned()));
    }
    if value.hasattr("__fspath__")? {
        let p = value.call_method0("__fspath__")?;
        return Ok(Some(p.extract()?));
    }
    Ok(None)
}

fn source(scenario: &Bound<'_, PyAny>) -> PyResult<Source> {
    if let Some(s) = path_string(scenario)? {
        return Ok(Source::Named(s));
    }
    if let Ok(dict) = scenario.cast::<PyDict>() {
        let tree = dict_to_table(dict, "")?;
        // Messages name a dict scenario by its `name`, as they name a preset.
        let origin = tree
            .get("name")
            .and_then(Value::as_str)
            .unwrap_or("<dict>")
            .to_string();
        return Ok(Source::Tree(tree, origin));
    }
    Err(PyTypeError::new_err(format!(
        "scenario: expected a preset name, a path or a dict, not {}",
        scenario.get_type().name()?
    )))
}

/// Loads, overrides and validates a scenario exactly as `spacearm run SOURCE --set ..` does.
fn checked(source: Source, set: &[Override]) -> Result<CheckedScenario, InputError> {
    match source {
        Source::Named(name) => load(&name, set),
        Source::Tree(tree, origin) => load_tree(tree, &origin, set),
    }
}

/// An optional `out=` folder (a str or `os.PathLike`).
pub(crate) fn out_dir(out: Option<&Bound<'_, PyAny>>) -> PyResult<Option<PathBuf>> {
    Ok(out
        .map(path_string)
        .transpose()?
        .flatten()
        .map(PathBuf::from))
}

/// Reads, overrides and validates a scenario, with the GIL released.
fn load_scenario(
    py: Python<'_>, scenario: &Bound<'_, PyAny>, set: Option<&Bound<'_, PyAny>>,
) -> PyResult<CheckedScenario> {
    let source = source(scenario)?;
    let set = overrides(set)?;
    py.detach(move || checked(source, &set))
        .map_err(input_error)
}

fn pool(jobs: Option<usize>) -> PyResult<rayon::ThreadPool> {
    if jobs == Some(0) {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "jobs = 0: expected at least 1 thread (or None for all cores)",
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!("starting the worker threads: {e}"))
        })
}

/// The names of the built-in scenarios, in the order `spacearm presets` lists them.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.name).collect()
}

/// `(name, description)` of every built-in scenario.
#[pyfunction]
fn preset_descriptions() -> Vec<(&'static str, &'static str)> {
    PRESETS.iter().map(|p| (p.name, p.description)).collect()
}

/// The whole scenario as a dict: what `spacearm show SOURCE --set ..` prints, as a TOML tree.
#[pyfunction]
#[pyo3(signature = (scenario, set=None))]
fn scenario<'py>(
    py: Python<'py>, scenario: &Bound<'py, PyAny>, set: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let checked = load_scenario(py, scenario, set)?;
    let tree = Table::try_from(checked.source()).map_err(|e| {
        ScenarioError::new_err(format!("could not write the scenario as TOML: {e}"))
    })?;
    table_to_py(py, &tree)
}

/// The raw TOML tree of a preset or file, before defaults are filled in and before validation.
#[pyfunction]
fn scenario_source<'py>(
    py: Python<'py>, source: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let name = path_string(source)?
        .ok_or_else(|| PyTypeError::new_err("expected a preset name or a path"))?;
    let tree = py
        .detach(move || scenario_tree(&name))
        .map_err(input_error)?;
    table_to_py(py, &tree)
}

/// Runs a scenario's controllers and returns the outcome as plain data; `out` also writes the
/// result folder `spacearm run --no-plots` writes.
#[pyfunction]
#[pyo3(signature = (scenario, set=None, jobs=None, out=None))]
fn run<'py>(
    py: Python<'py>, scenario: &Bound<'py, PyAny>, set: Option<&Bound<'py, PyAny>>,
    jobs: Option<usize>, out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let checked = load_scenario(py, scenario, set)?;
    let out = out_dir(out)?;
    let pool = pool(jobs)?;
    let outcome: ScenarioOutcome = py.detach(|| pool.install(|| run_scenario(&checked)));
    if let Some(dir) = &out {
        py.detach(|| write_results(&outcome, dir))
            .map_err(|e| write_error(format!("writing results to {}: {e}", dir.display())))?;
    }
    outcome::outcome_to_py(py, outcome)
}

/// Runs a scenario's controllers and a Python controller after them (or alone when
/// `builtins` is false), in parallel; `out` also writes the result folder.
///
/// An exception in the Python controller stops its run; with `raise_errors` it is raised from
/// here once every run is done (nothing is written), else the run is kept as stopped with the
/// traceback in its stop.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the Python wrapper takes them as keywords
fn run_with<'py>(
    py: Python<'py>, scenario: &Bound<'py, PyAny>, set: Option<&Bound<'py, PyAny>>,
    jobs: Option<usize>, out: Option<&Bound<'py, PyAny>>, controller: &Bound<'py, PyAny>,
    label: &str, builtins: bool, raise_errors: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let checked = load_scenario(py, scenario, set)?;
    let folder = folder_name(label);
    if let Some(taken) = checked
        .controllers()
        .iter()
        .find(|c| c.label == label || c.folder.eq_ignore_ascii_case(&folder))
    {
        return Err(ScenarioError::new_err(format!(
            "label `{label}`: scenario `{}` already has a controller labelled `{}` (result folder `{}`); pass another label=",
            checked.name(),
            taken.label,
            taken.folder
        )));
    }
    let out = out_dir(out)?;
    let pool = pool(jobs)?;
    let object = controller.clone().unbind();
    let job = sized::RunPython {
        label,
        folder: &folder,
        object: &object,
    };
    let (outcome, python) = py.detach(|| {
        pool.install(|| {
            rayon::join(
                || builtins.then(|| run_scenario(&checked)),
                || checked.visit(job),
            )
        })
    });
    let mut outcome = outcome.unwrap_or_else(|| ScenarioOutcome::new(&checked, Vec::new()));
    let (run, error) = python?;
    let stop_time = run.stop.as_ref().map(|s| s.time());
    outcome.runs.push(run);
    let python_stop = match error {
        Some((t, e)) if raise_errors => {
            let value = e.value(py);
            if value.hasattr("add_note")? {
                value.call_method1(
                    "add_note",
                    (format!(
                        "raised by controller `{label}` at t = {t} s of spacearm.run"
                    ),),
                )?;
            }
            return Err(e);
        }
        Some((t, e)) => Some(controller::stop_from_exception(
            py,
            label,
            stop_time.unwrap_or(t),
            &e,
        )?),
        None => None,
    };
    if let Some(dir) = &out {
        py.detach(|| write_results(&outcome, dir))
            .map_err(|e| write_error(format!("writing results to {}: {e}", dir.display())))?;
    }
    let data = outcome::outcome_to_py(py, outcome)?;
    if let Some(stop) = python_stop {
        let runs = data
            .get_item("runs")?
            .ok_or_else(|| PyTypeError::new_err("runs"))?;
        let last = runs.get_item(-1)?;
        last.set_item("stop", stop)?;
    }
    Ok(data)
}

/// The plant (or the nominal model) of a scenario.
#[pyfunction(name = "model")]
#[pyo3(signature = (scenario, set=None, nominal=false))]
fn build_model(
    py: Python<'_>, scenario: &Bound<'_, PyAny>, set: Option<&Bound<'_, PyAny>>, nominal: bool,
) -> PyResult<dynamics::Model> {
    let checked = load_scenario(py, scenario, set)?;
    Ok(dynamics::Model::new(checked, nominal))
}

/// A sweep spec, its scenario's tree, and the file it came from.
type LoadedSweep = (SweepSpec, Table, Option<PathBuf>);

/// A sweep argument: a sweep file, or a dict with the file's content (its `scenario` may be a
/// preset name, a path, or a scenario dict).
pub(crate) fn sweep_source(spec: &Bound<'_, PyAny>) -> PyResult<Result<LoadedSweep, InputError>> {
    if let Some(file) = path_string(spec)? {
        let file = PathBuf::from(file);
        return Ok(load_sweep(&file).map(|(s, b)| (s, b, Some(file))));
    }
    let dict = spec
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err("sweep: expected a sweep file path or a dict"))?;
    let mut table = dict_to_table(dict, "")?;
    let base = match table.get("scenario") {
        Some(Value::Table(t)) => {
            let t = t.clone();
            let name = t
                .get("name")
                .and_then(Value::as_str)
                .unwrap_or("<dict>")
                .to_string();
            table.insert("scenario".into(), Value::String(name));
            Some(t)
        }
        _ => None,
    };
    let text = toml::to_string(&table)
        .map_err(|e| ScenarioError::new_err(format!("reading the sweep dict: {e}")))?;
    Ok(SweepSpec::from_toml(&text).and_then(|spec| {
        let base = match base {
            Some(b) => b,
            None => scenario_tree(&spec.scenario)?,
        };
        Ok((spec, base, None))
    }))
}

/// Plans and runs a sweep (file or dict); `out` also writes the folder `spacearm sweep` writes
/// (its figures too with `plots`, as the command without `--no-plots`).
#[pyfunction]
#[pyo3(signature = (spec, jobs=None, out=None, plots=true))]
fn sweep<'py>(
    py: Python<'py>, spec: &Bound<'py, PyAny>, jobs: Option<usize>,
    out: Option<&Bound<'py, PyAny>>, plots: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (spec, base, file) = sweep_source(spec)?.map_err(input_error)?;
    let out = out_dir(out)?;
    if jobs == Some(0) {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "jobs = 0: expected at least 1 thread (or None for all cores)",
        ));
    }
    let result = py
        .detach(|| run_sweep_spec(&spec, base, jobs, &|| {}))
        .map_err(|e| match e {
            // As `spacearm sweep FILE` reports it: the file in front of the message.
            SweepError::Input(e) => input_error(match &file {
                Some(f) => e.context(f.display()),
                None => e,
            }),
            other => pyo3::exceptions::PyRuntimeError::new_err(other.to_string()),
        })?;
    if let Some(dir) = &out {
        py.detach(|| spacearm_report::sweep_figures::write_sweep_folder(&result, dir, plots))
            .map_err(|e| write_error(format!("{e:#}")))?;
    }
    outcome::sweep_to_py(py, &result)
}

/// Reproduces the paper's study into `out` (the report `spacearm reproduce` writes); returns
/// the command's exit status (1 if a run stopped early) and its log.
#[pyfunction]
#[pyo3(signature = (out, duration=None, jobs=None, sensitivity=true, quiet=false, record_every=None, robustness=true, tuning=true, tuning_budget=None))]
#[allow(clippy::too_many_arguments)]
fn reproduce(
    py: Python<'_>, out: &Bound<'_, PyAny>, duration: Option<f64>, jobs: Option<usize>,
    sensitivity: bool, quiet: bool, record_every: Option<u64>, robustness: bool, tuning: bool,
    tuning_budget: Option<usize>,
) -> PyResult<(u8, String)> {
    let out = path_string(out)?
        .map(PathBuf::from)
        .ok_or_else(|| PyTypeError::new_err("out: expected a path"))?;
    let options = spacearm_report::Options {
        duration,
        jobs,
        no_sensitivity: !sensitivity,
        no_robustness: !robustness,
        no_tuning: !tuning,
        tuning_budget,
        quiet,
        record_every,
    };
    let (report, log) = py
        .detach(|| {
            let mut log = Vec::new();
            spacearm_report::reproduce(&out, &options, &mut log).map(|r| (r, log))
        })
        .map_err(anyhow_error)?;
    let code = if report.stopped.is_empty() { 0 } else { 1 };
    Ok((code, String::from_utf8_lossy(&log).into_owned()))
}

/// The native core of the `spacearm` package; use the package, not this module.
#[pymodule]
fn _spacearm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(preset_descriptions, m)?)?;
    m.add_function(wrap_pyfunction!(scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_source, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_with, m)?)?;
    m.add_function(wrap_pyfunction!(build_model, m)?)?;
    m.add_class::<dynamics::Model>()?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(cluster::sweep_shard, m)?)?;
    m.add_function(wrap_pyfunction!(cluster::sweep_merge, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune_tasks, m)?)?;
    m.add_function(wrap_pyfunction!(reproduce, m)?)?;
    m.add_function(wrap_pyfunction!(replay::replay_html, m)?)?;
    let metric_names: Vec<&str> = spacearm_sim::metrics::Metric::ALL
        .iter()
        .map(|m| m.name())
        .collect();
    m.add("METRICS", PyList::new(m.py(), metric_names)?)?;
    m.add(
        "TASK_METRICS",
        PyList::new(m.py(), spacearm_sim::output::TASK_SUMMARY_COLUMNS)?,
    )?;
    let signals: Vec<&str> = spacearm_sim::record::Signal::ALWAYS
        .iter()
        .chain(spacearm_sim::record::Signal::OPTIONAL.iter())
        .map(|s| s.prefix())
        .collect();
    m.add("SIGNALS", PyList::new(m.py(), signals)?)?;
    m.add("TIME_COLUMN", spacearm_sim::record::TIME_COLUMN)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
