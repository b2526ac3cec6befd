//! The 3D replay page of runs from Python (`Run.replay`, `Results.replay`): the same page
//! `spacearm run` writes as `plots/replay.html`.

use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spacearm_report::replay::{ReplayRun, replay_html as page};
use spacearm_sim::record::{Column, TimeSeries};
use spacearm_sim::scenario::Scenario;

use crate::errors::{anyhow_error, input_error, scenario_error};

/// The replay page of `runs` (label and recorded columns, name to a 1-D float array, `t`
/// first) of the scenario `scenario_toml` (as a result's `scenario.toml` holds it).
#[pyfunction]
pub fn replay_html(
    scenario_toml: &str, runs: Vec<(String, Bound<'_, PyDict>)>,
) -> PyResult<String> {
    let scenario = Scenario::from_toml_str(scenario_toml)
        .and_then(|s| s.validate())
        .map_err(input_error)?;
    let series = runs
        .iter()
        .map(|(label, columns)| {
            let columns = columns
                .iter()
                .map(|(name, values)| {
                    let name: String = name.extract()?;
                    let values = values.extract::<PyReadonlyArray1<'_, f64>>().map_err(|_| {
                        scenario_error(format!(
                            "run `{label}`, column `{name}`: expected a 1-D float array"
                        ))
                    })?;
                    Ok(Column {
                        name,
                        values: values.as_array().iter().copied().collect(),
                    })
                })
                .collect::<PyResult<Vec<_>>>()?;
            Ok((label.clone(), TimeSeries { columns }))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let runs: Vec<ReplayRun<'_>> = series
        .iter()
        .map(|(label, series)| ReplayRun { label, series })
        .collect();
    page(&scenario, &runs).map_err(anyhow_error)
}
