//! Sweeps spread over a cluster: the package's `sweep(..., client=...)` sends
//! [`sweep_shard`] calls to the workers, each running one shard of the sweep (the same runs and
//! the same rows `spacearm sweep --shard I/N` gives), and [`sweep_merge`] checks the shards'
//! texts (the same sweep, every run exactly once) and merges them into the tables a local sweep
//! gives, byte for byte.

use std::path::Path;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spacearm_report::sweep_figures::write_sweep_folder;
use spacearm_sim::sweep::{
    MergeError, Shard, Sweep, merge_shards, parse_rows, rows_text, run_runs,
};

use crate::errors::{ScenarioError, input_error, write_error};
use crate::{out_dir, outcome, sweep_source};

/// The planned sweep of a sweep argument (file or dict).
fn planned(spec: &Bound<'_, PyAny>) -> PyResult<Sweep> {
    let (spec, base, file) = sweep_source(spec)?.map_err(input_error)?;
    Sweep::new(&spec, base).map_err(|e| {
        let message = match &file {
            Some(f) => format!("{}: {e}", f.display()),
            None => e.to_string(),
        };
        ScenarioError::new_err(message)
    })
}

/// Runs shard `index` of `count` (1-based, runs `k % count == index - 1`) of a sweep on `jobs`
/// threads; returns the shard's rows file as text (what `spacearm sweep --shard` writes).
#[pyfunction]
#[pyo3(signature = (spec, index, count, jobs=None))]
pub fn sweep_shard(
    py: Python<'_>, spec: &Bound<'_, PyAny>, index: usize, count: usize, jobs: Option<usize>,
) -> PyResult<String> {
    let sweep = planned(spec)?;
    let shard = Shard::new(index, count).map_err(input_error)?;
    let runs: Vec<usize> = shard.runs(sweep.len()).collect();
    let rows = py
        .detach(|| run_runs(&sweep, &runs, jobs, &|_| Ok(())))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(rows_text(&sweep.header(Some(shard)), &rows))
}

/// Merges shard texts of a sweep ([`sweep_shard`]'s results, any order) into its tables; `out`
/// also writes the folder `spacearm sweep` writes (its figures too with `plots`). A shard
/// missing, given twice or of another sweep is a `ScenarioError` and writes nothing.
#[pyfunction]
#[pyo3(signature = (spec, shards, out=None, plots=true))]
pub fn sweep_merge<'py>(
    py: Python<'py>, spec: &Bound<'py, PyAny>, shards: Vec<String>,
    out: Option<&Bound<'py, PyAny>>, plots: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let sweep = planned(spec)?;
    let out = out_dir(out)?;
    let files = shards
        .iter()
        .enumerate()
        .map(|(i, text)| {
            parse_rows(text.as_bytes(), Path::new(&format!("shard text {}", i + 1)))
                .map_err(|e| ScenarioError::new_err(e.to_string()))
        })
        .collect::<PyResult<Vec<_>>>()?;
    if let Some(f) = files.iter().find(|f| f.header.identity != sweep.identity()) {
        return Err(ScenarioError::new_err(format!(
            "{}: rows of another sweep (identity {}, scenario `{}`), expected this sweep's {}",
            f.path.display(),
            f.header.identity,
            f.header.scenario,
            sweep.identity()
        )));
    }
    let result = merge_shards(&files).map_err(|e: MergeError| {
        let message = e.to_string();
        ScenarioError::new_err(message)
    })?;
    if let Some(dir) = &out {
        py.detach(|| write_sweep_folder(&result, dir, plots))
            .map_err(|e| write_error(format!("{e:#}")))?;
    }
    outcome::sweep_to_py(py, &result)
}
