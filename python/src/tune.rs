//! Gain tuning from Python: the package's `tune(...)` calls [`tune`], which runs a tune file
//! (or a dict with its content) as `spacearm tune FILE --out DIR` does, locally or, given a
//! Python `runner`, with each generation's runs handed to it: the package's Dask runner sends
//! them to a cluster's workers as [`tune_tasks`] calls, whose rows come back as the text of the
//! sweeps' rows files (docs/SPEC.md §8). Either way the files are the command's, byte for byte.

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spacearm_sim::output::{check_target, target_path};
use spacearm_sim::sweep::{Journal, JournalOpened, JournalOptions, OpenError, RecordError, RunRow};
use spacearm_sim::tune::{
    Batch, DrawSet, TaskRunner, TuneError, TuneResult, TuneSpec, TuneTask, Tuner, write_tune,
};

use crate::convert::dict_to_table;
use crate::errors::{input_error, scenario_error, write_error};
use crate::outcome::masked;
use crate::path_string;

/// A tune argument: a tune file (its paths relative to it), or a dict with a file's content
/// (its paths relative to the working directory). Returns the tuner and the file.
fn load(py: Python<'_>, spec: &Bound<'_, PyAny>) -> PyResult<(Tuner, Option<PathBuf>)> {
    if let Some(file) = path_string(spec)? {
        let file = PathBuf::from(file);
        let tuner = py.detach(|| Tuner::load(&file)).map_err(input_error)?;
        return Ok((tuner, Some(file)));
    }
    let dict = spec
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err("tune: expected a tune file path or a dict"))?;
    let text = toml::to_string(&dict_to_table(dict, "")?)
        .map_err(|e| scenario_error(format!("reading the tune dict: {e}")))?;
    // A dict has no folder of its own: its paths are relative to the working directory.
    let tuner = py
        .detach(|| TuneSpec::from_toml(&text).and_then(|s| Tuner::new(s, Path::new("<dict>"))))
        .map_err(input_error)?;
    Ok((tuner, None))
}

fn tasks_of(tasks: Vec<(usize, Vec<f64>, usize)>) -> Vec<TuneTask> {
    tasks
        .into_iter()
        .map(|(run, values, draw)| TuneTask { run, values, draw })
        .collect()
}

fn set_of(validation: bool) -> DrawSet {
    if validation {
        DrawSet::Validation
    } else {
        DrawSet::Tuning
    }
}

/// Runs tasks `(run, gains, draw)` of a tune (file or dict) on the tuning draws (or the
/// validation's) on `jobs` threads; returns their rows as a rows file's text.
#[pyfunction]
#[pyo3(signature = (spec, validation, tasks, jobs=None))]
pub fn tune_tasks(
    py: Python<'_>, spec: &Bound<'_, PyAny>, validation: bool,
    tasks: Vec<(usize, Vec<f64>, usize)>, jobs: Option<usize>,
) -> PyResult<String> {
    let (tuner, _) = load(py, spec)?;
    let tasks = tasks_of(tasks);
    py.detach(|| tuner.tasks_text(set_of(validation), &tasks, jobs))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// Hands each batch to a Python callable `runner(identity, validation, generation, tasks) ->
/// [text]` (the tune's identity, each task `(run, gains, draw)`, the texts [`tune_tasks`]'s),
/// with the GIL held only for the call, and reads the rows back from its texts.
struct PyRunner<'a> {
    runner: &'a Py<PyAny>,
    /// The Python exception the runner raised, to raise again once the tune has stopped.
    error: Option<PyErr>,
}

impl TaskRunner for PyRunner<'_> {
    fn run_batch(&mut self, tuner: &Tuner, batch: Batch<'_>) -> Result<Vec<RunRow>, TuneError> {
        let texts = Python::attach(|py| -> PyResult<Vec<String>> {
            let tasks = PyList::empty(py);
            for t in batch.tasks {
                tasks.append((t.run, t.values.clone(), t.draw))?;
            }
            let validation = batch.set == DrawSet::Validation;
            self.runner
                .call1(py, (tuner.identity(), validation, batch.generation, tasks))?
                .extract(py)
        });
        let texts = texts.map_err(|e| {
            let message = e.to_string();
            self.error = Some(e);
            TuneError::Tasks(message)
        })?;
        let rows = tuner.rows_of_texts(batch.set, batch.tasks, &texts)?;
        for row in &rows {
            (batch.on_row)(row)?;
        }
        Ok(rows)
    }
}

/// The journal beside `out`, as `spacearm tune --out` keeps it ([`Journal::open_beside`]): a
/// new one, or with `resume` the existing one and its runs (`fresh` discards it first). An
/// existing journal without either is refused.
fn open_journal(
    tuner: &Tuner, out: &Path, resume: bool, fresh: bool,
) -> PyResult<(Journal, Vec<RunRow>)> {
    let header = tuner.header();
    let options = JournalOptions {
        what: "tune",
        resume,
        fresh,
        out_spelled: "out =",
        resume_spelled: "pass resume=True",
        fresh_spelled: "fresh=True",
    };
    let path = match Journal::open_beside(out, &header, &options) {
        Ok(JournalOpened::New(journal)) => return Ok((journal, Vec::new())),
        Ok(JournalOpened::Resume(path)) => path,
        Err(OpenError::Refused(e)) => return Err(scenario_error(e.to_string())),
        Err(OpenError::Record(e)) => return Err(PyOSError::new_err(e.to_string())),
    };
    Journal::resume(&path, &header, &[]).map_err(|e| match e {
        RecordError::Io { .. } => PyOSError::new_err(e.to_string()),
        other => scenario_error(format!(
            "{other}; {} is not the journal of this tune as it is now: pass fresh=True to \
             discard it and start over",
            path.display()
        )),
    })
}

/// Runs a tune (file or dict) as `spacearm tune FILE --out DIR` does and returns its result as
/// plain data; `out` also writes the command's folder (its figures too with `plots`) and keeps
/// its journal. `runner`: a callable given each batch of runs (see [`PyRunner`]); None runs
/// them here on `jobs` threads.
#[pyfunction]
#[pyo3(signature = (spec, jobs=None, out=None, resume=false, fresh=false, plots=true, runner=None))]
#[allow(clippy::too_many_arguments)] // the Python wrapper takes them as keywords
pub fn tune<'py>(
    py: Python<'py>, spec: &Bound<'py, PyAny>, jobs: Option<usize>,
    out: Option<&Bound<'py, PyAny>>, resume: bool, fresh: bool, plots: bool,
    runner: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    if jobs == Some(0) {
        return Err(PyValueError::new_err(
            "jobs = 0: expected at least 1 thread (or None for all cores)",
        ));
    }
    if resume && fresh {
        return Err(PyValueError::new_err(
            "resume=True and fresh=True: give one (finish the journal's tune, or discard it)",
        ));
    }
    let (tuner, file) = load(py, spec)?;
    let out = match crate::out_dir(out)? {
        Some(dir) => {
            let named = |e: spacearm_sim::output::OutputError| scenario_error(format!("out: {e}"));
            let folder = target_path(&dir).map_err(named)?;
            let inputs: Vec<&Path> = file.as_deref().into_iter().collect();
            check_target(&folder, &inputs).map_err(named)?;
            Some(folder)
        }
        None => None,
    };
    let (journal, done) = match &out {
        Some(dir) => {
            let (j, d) = open_journal(&tuner, dir, resume, fresh)?;
            (Some(j), d)
        }
        None => (None, Vec::new()),
    };
    let mut python = runner.as_ref().map(|runner| PyRunner {
        runner,
        error: None,
    });
    let ran = py.detach(|| match &mut python {
        None => tuner.run(jobs, journal.as_ref(), done, &|_, _, _| {}),
        Some(runner) => tuner.run_on(runner, journal.as_ref(), done, &|_, _, _| {}),
    });
    let result = match ran {
        Ok(r) => r,
        Err(e) => {
            if let Some(error) = python.and_then(|p| p.error) {
                return Err(error);
            }
            return Err(match e {
                TuneError::Input(e) => input_error(e),
                TuneError::Journal(e) => PyOSError::new_err(e.to_string()),
                other => PyRuntimeError::new_err(other.to_string()),
            });
        }
    };
    if let (Some(dir), Some(journal)) = (&out, journal) {
        py.detach(|| {
            write_tune(&result, dir, |d| {
                if !plots {
                    return Ok(());
                }
                spacearm_report::tune_figures::write_tune_figures(&result, tuner.dimensions(), d)
            })
        })
        .map_err(|e| {
            write_error(format!(
                "writing the tune's files to {}: {e}",
                dir.display()
            ))
        })?;
        journal.remove().map_err(|e| {
            write_error(format!(
                "the output is complete, but its journal could not be removed: {e}"
            ))
        })?;
    }
    let d = result_to_py(py, &result)?;
    d.set_item("out", out.map(|o| o.display().to_string()))?;
    Ok(d)
}

/// A finished tune as plain data: `evaluations` as `(name, values, valid)` columns (the columns
/// of `evaluations.csv`), the best gains and objective, the validation, `best.toml` and
/// `summary.md` as text.
fn result_to_py<'py>(py: Python<'py>, result: &TuneResult) -> PyResult<Bound<'py, PyDict>> {
    let ev = &result.evaluations;
    let none = py.None();
    let columns = PyList::empty(py);
    let ints = |f: &dyn Fn(&spacearm_sim::tune::Evaluation) -> usize| {
        numpy::PyArray1::from_vec(py, ev.iter().map(|e| f(e) as i64).collect())
    };
    columns.append(("evaluation", ints(&|e| e.index), &none))?;
    columns.append(("generation", ints(&|e| e.generation), &none))?;
    let status: Vec<&str> = ev.iter().map(|e| e.status).collect();
    columns.append(("status", status, &none))?;
    let objective: Vec<f64> = ev.iter().map(|e| e.objective).collect();
    columns.append(("objective", numpy::PyArray1::from_vec(py, objective), &none))?;
    let (best, valid) = masked(py, result.best_so_far().into_iter());
    columns.append(("best", best, valid))?;
    for (k, key) in result.keys.iter().enumerate() {
        let v: Vec<f64> = ev.iter().map(|e| e.values[k]).collect();
        columns.append((key, numpy::PyArray1::from_vec(py, v), &none))?;
    }
    for d in 0..result.draws {
        let (v, valid) = masked(py, ev.iter().map(|e| e.draws.get(d).copied().flatten()));
        columns.append((format!("draw{d}"), v, valid))?;
    }
    let reason: Vec<&str> = ev.iter().map(|e| e.reason.as_str()).collect();
    columns.append(("reason", reason, &none))?;

    let d = PyDict::new(py);
    d.set_item("evaluations", columns)?;
    d.set_item("keys", result.keys.clone())?;
    d.set_item("label", &result.label)?;
    d.set_item("optimiser", result.optimiser)?;
    d.set_item("statistic", &result.statistic)?;
    d.set_item("draws", result.draws)?;
    match result.best() {
        Some(best) => {
            let gains = PyDict::new(py);
            for (key, v) in result.keys.iter().zip(&best.values) {
                gains.set_item(key, v)?;
            }
            d.set_item("best", gains)?;
            d.set_item("best_objective", best.objective)?;
            d.set_item("best_evaluation", best.index)?;
        }
        None => {
            d.set_item("best", &none)?;
            d.set_item("best_objective", &none)?;
            d.set_item("best_evaluation", &none)?;
        }
    }
    match &result.validation {
        Some(v) => {
            let out = PyDict::new(py);
            out.set_item("note", &v.seed_note)?;
            out.set_item("start", v.start.clone().ok())?;
            out.set_item("tuned", v.tuned.clone().ok())?;
            out.set_item("start_error", v.start.clone().err())?;
            out.set_item("tuned_error", v.tuned.clone().err())?;
            out.set_item("improvement", v.improvement())?;
            out.set_item("start_draws", v.start_draws.clone())?;
            out.set_item("tuned_draws", v.tuned_draws.clone())?;
            d.set_item("validation", out)?;
        }
        None => d.set_item("validation", &none)?,
    }
    d.set_item("best_toml", result.best_toml.clone())?;
    d.set_item("summary_md", result.summary_md())?;
    Ok(d)
}
