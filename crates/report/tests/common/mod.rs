//! Helpers shared by the report's tests: write a report through the library and read it back.
#![allow(dead_code)]

pub mod browser;
pub mod content;

use std::path::Path;

use spacearm_report::{Options, Report, reproduce};

/// `reproduce` into `dir` with `options`: the report value and what it logged.
pub fn reproduce_into(dir: &Path, options: &Options) -> anyhow::Result<(Report, String)> {
    let mut log = Vec::new();
    let report = reproduce(dir, options, &mut log)?;
    Ok((report, String::from_utf8(log).expect("the log is UTF-8")))
}

/// Options for a quick report of `duration` seconds per case.
pub fn short(duration: f64) -> Options {
    Options {
        duration: Some(duration),
        ..Options::default()
    }
}

/// The text of a file the report wrote.
pub fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The rows of a CSV file as cells (quoted cells with commas kept whole).
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    r.records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect()
}
