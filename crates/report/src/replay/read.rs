//! A result folder of `spacearm run` read back for its replay: `scenario.toml` (checked again,
//! with the robot file copied beside it) and each controller's `<folder>/timeseries.csv`.

use std::path::Path;

use anyhow::{Context, Result};
use spacearm_sim::InputError;
use spacearm_sim::record::{Column, TimeSeries};
use spacearm_sim::scenario::{CheckedScenario, Scenario};

/// Reads a `timeseries.csv` as written by `spacearm run` (a header of column names, `t` first,
/// then one row of numbers per recorded sample). A cell that is not a number is bad input
/// naming the file, the row and the column.
pub fn read_timeseries_csv(path: &Path) -> Result<TimeSeries> {
    let shown = path.display().to_string();
    let mut reader = csv::Reader::from_path(path)
        .map_err(|e| InputError::invalid(&shown, "", format!("a readable CSV file ({e})")))?;
    let headers = reader
        .headers()
        .map_err(|e| InputError::invalid(&shown, "", format!("a CSV header ({e})")))?
        .clone();
    if headers.get(0) != Some("t") {
        return Err(InputError::invalid(
            &shown,
            headers.get(0).unwrap_or("").to_string(),
            "a time series whose first column is `t`",
        )
        .into());
    }
    let mut columns: Vec<Column> = headers
        .iter()
        .map(|name| Column {
            name: name.to_string(),
            values: Vec::new(),
        })
        .collect();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| {
            InputError::invalid(
                format!("{shown}, row {}", row + 1),
                "",
                format!("a CSV row ({e})"),
            )
        })?;
        for (column, cell) in columns.iter_mut().zip(record.iter()) {
            let value = cell.trim().parse::<f64>().map_err(|_| {
                InputError::invalid(
                    format!("{shown}, row {}, column `{}`", row + 1, column.name),
                    cell.to_string(),
                    "a number",
                )
            })?;
            column.values.push(value);
        }
    }
    Ok(TimeSeries { columns })
}

/// The checked scenario and every controller's label and recorded samples of the result folder
/// `dir` (written by `spacearm run`, or a case folder of `spacearm reproduce`).
pub fn read_result_folder(dir: &Path) -> Result<(CheckedScenario, Vec<(String, TimeSeries)>)> {
    let file = dir.join("scenario.toml");
    if !file.is_file() {
        return Err(InputError::invalid(
            "RESULT_DIR",
            dir.display().to_string(),
            "a result folder of `spacearm run` (with scenario.toml and one folder per \
             controller); a sweep keeps no time series: run one of its points with \
             `spacearm run` to replay it",
        )
        .into());
    }
    let scenario = Scenario::load(&file)?
        .validate()
        .map_err(|e| e.context(file.display()))?;
    let runs = scenario
        .controllers()
        .iter()
        .map(|c| {
            let csv = dir.join(&c.folder).join("timeseries.csv");
            read_timeseries_csv(&csv)
                .with_context(|| format!("the samples of controller `{}`", c.label))
                .map(|series| (c.label.clone(), series))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((scenario, runs))
}
