//! Runs and sweeps as plain Python data (dicts, lists, numpy arrays) that the pure-Python
//! package wraps in `Results`, `Run` and `SweepResult`.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spacearm_sim::metrics::Metric;
use spacearm_sim::output::{TASK_SUMMARY_COLUMNS, task_summary};
use spacearm_sim::run::{RunOutcome, ScenarioOutcome};
use spacearm_sim::simulation::StopError;
use spacearm_sim::sweep::{RunsValues, SUMMARY_STATISTICS, SweepResult, runs_columns};

use crate::convert::toml_to_py;

/// Why a run stopped, as a dict: `kind`, `time` (s), `quantity` (`q`, `qdot`, `tau` or None),
/// `coordinate`, `value`, `bound` (None where the kind has none) and `message` (as the CLI
/// prints it).
pub fn stop_to_py<'py>(py: Python<'py>, stop: &StopError) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let none = py.None();
    let (kind, quantity, coordinate, value, bound) = match stop {
        StopError::NonFinite {
            quantity,
            coordinate,
            value,
            ..
        } => (
            "non_finite",
            Some(quantity.to_string()),
            Some(*coordinate),
            Some(*value),
            None,
        ),
        StopError::OutOfBounds {
            quantity,
            coordinate,
            value,
            bound,
            ..
        } => (
            "out_of_bounds",
            Some(quantity.to_string()),
            Some(*coordinate),
            Some(*value),
            Some(*bound),
        ),
        StopError::Controller { .. } => ("controller", None, None, None, None),
        StopError::Integrator { .. } => ("integrator", None, None, None, None),
        StopError::Monitor { .. } => ("monitor", None, None, None, None),
        _ => ("other", None, None, None, None),
    };
    d.set_item("kind", kind)?;
    d.set_item("time", stop.time())?;
    d.set_item("quantity", quantity)?;
    d.set_item("coordinate", coordinate)?;
    d.set_item("value", value)?;
    d.set_item("bound", bound)?;
    d.set_item("message", stop.to_string())?;
    d.set_item("traceback", &none)?;
    Ok(d)
}

/// One run as a dict (`task_metrics`: a task run's metrics, else None); its columns move into
/// numpy arrays without a copy.
pub fn run_to_py<'py>(py: Python<'py>, run: RunOutcome, n: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("label", &run.label)?;
    d.set_item("folder", &run.folder)?;
    d.set_item("kind", &run.kind)?;
    d.set_item("status", if run.completed() { "ok" } else { "stopped" })?;
    match &run.stop {
        Some(stop) => d.set_item("stop", stop_to_py(py, stop)?)?,
        None => d.set_item("stop", py.None())?,
    }
    let metrics = PyDict::new(py);
    for metric in Metric::ALL {
        let values: Vec<Option<f64>> = (0..n)
            .map(|i| {
                run.metrics
                    .coordinates
                    .iter()
                    .find(|c| c.coordinate == i)
                    .and_then(|c| metric.of(c))
            })
            .collect();
        metrics.set_item(metric.name(), values)?;
    }
    d.set_item("metrics", metrics)?;
    // An end-effector task's metrics (docs/SPEC.md §7.9) by their `summary.csv` column names;
    // None without a task.
    match &run.task {
        Some(task) => {
            let values = PyDict::new(py);
            for (name, value) in TASK_SUMMARY_COLUMNS.iter().zip(task_summary(Some(task))) {
                values.set_item(name, value)?;
            }
            d.set_item("task_metrics", values)?;
        }
        None => d.set_item("task_metrics", py.None())?,
    }
    let settings = PyDict::new(py);
    settings.set_item("delta", run.metrics.settings.delta)?;
    settings.set_item(
        "window",
        (
            run.metrics.settings.window_start,
            run.metrics.settings.window_end,
        ),
    )?;
    d.set_item("metric_settings", settings)?;
    d.set_item("end_time", run.metrics.end_time)?;
    let counters = PyDict::new(py);
    let c = &run.counters;
    counters.set_item("samples", c.stats.samples)?;
    counters.set_item("plant_steps", c.stats.integrator.steps)?;
    counters.set_item("rejected_steps", c.stats.integrator.rejected)?;
    counters.set_item("rhs_evaluations", c.stats.integrator.evaluations)?;
    counters.set_item("actuator_clips", c.stats.actuator_clips)?;
    counters.set_item("singular_guard_hits", c.singular_guard_hits)?;
    counters.set_item("controller_torque_clips", c.controller_torque_clips)?;
    d.set_item("counters", counters)?;
    d.set_item("wall_time", run.wall_time.as_secs_f64())?;
    let columns = PyDict::new(py);
    for column in run.series.columns {
        let array = PyArray1::from_vec(py, column.values);
        array.readwrite().make_nonwriteable();
        columns.set_item(column.name, array)?;
    }
    d.set_item("columns", columns)?;
    Ok(d)
}

/// A scenario's outcome as a dict: `name`, `description`, `n`, `scenario_toml` and `runs`.
pub fn outcome_to_py<'py>(
    py: Python<'py>, outcome: ScenarioOutcome,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &outcome.name)?;
    d.set_item("description", &outcome.description)?;
    d.set_item("n", outcome.n)?;
    d.set_item("scenario_toml", &outcome.scenario_toml)?;
    let runs = PyList::empty(py);
    for run in outcome.runs {
        runs.append(run_to_py(py, run, outcome.n)?)?;
    }
    d.set_item("runs", runs)?;
    Ok(d)
}

/// A float column and its validity mask.
pub(crate) type Masked<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<bool>>);

/// Values with a mask: NaN where a value is missing, and `valid` false there.
pub(crate) fn masked<'py>(
    py: Python<'py>, values: impl Iterator<Item = Option<f64>>,
) -> Masked<'py> {
    let (v, m): (Vec<f64>, Vec<bool>) =
        values.map(|x| (x.unwrap_or(f64::NAN), x.is_some())).unzip();
    (PyArray1::from_vec(py, v), PyArray1::from_vec(py, m))
}

/// A sweep's tables as ordered column lists: `runs` and `summary` are lists of
/// `(name, values, valid)` where `values` is a numpy array (float or int) or a list (str,
/// mixed), and `valid` a bool array or None when nothing is missing.
pub fn sweep_to_py<'py>(py: Python<'py>, result: &SweepResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let runs = PyList::empty(py);
    let none = py.None();
    for column in runs_columns(result) {
        let name = column.name;
        match column.values {
            RunsValues::Run(v) => {
                let v: Vec<i64> = v.into_iter().map(|r| r as i64).collect();
                runs.append((name, PyArray1::from_vec(py, v), &none))?
            }
            RunsValues::Text(v) => runs.append((name, v, &none))?,
            RunsValues::Swept {
                values,
                numeric: true,
            } => runs.append((
                name,
                PyArray1::from_vec(py, RunsValues::numbers(&values)),
                &none,
            ))?,
            RunsValues::Swept { values, .. } => {
                let list = PyList::empty(py);
                for v in values {
                    list.append(toml_to_py(py, v)?)?;
                }
                runs.append((name, list, &none))?
            }
            RunsValues::Metric(v) => {
                let (values, valid) = masked(py, v.into_iter());
                runs.append((name, values, valid))?
            }
        }
    }
    d.set_item("runs", runs)?;

    let summary = PyList::empty(py);
    let s = &result.summary;
    let names: Vec<&str> = s.iter().map(|c| c.column.as_str()).collect();
    summary.append(("column", names, &none))?;
    let counts: Vec<i64> = s.iter().map(|c| c.count as i64).collect();
    summary.append(("count", PyArray1::from_vec(py, counts), &none))?;
    for (name, stat) in SUMMARY_STATISTICS {
        let (values, valid) = masked(py, s.iter().map(stat));
        summary.append((name, values, valid))?;
    }
    d.set_item("summary", summary)?;
    d.set_item("keys", result.keys.clone())?;
    d.set_item("metric_columns", result.metric_columns.clone())?;
    Ok(d)
}
