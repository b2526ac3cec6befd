//! Result files, written atomically.
//!
//! Layout of a result directory:
//!
//! ```text
//! <dir>/scenario.toml              the scenario, as `run` accepts it
//! <dir>/robot/<name>.urdf          a copy of the robot file it read, which scenario.toml names
//! <dir>/summary.csv                one row per controller and coordinate
//! <dir>/<folder>/timeseries.csv    the recorded columns (see crate::record)
//! <dir>/<folder>/timeseries.parquet
//! <dir>/<folder>/metrics.json      status, stop error, metric settings, per-coordinate metrics
//!
//! <dir>/spacearm-manifest.txt      every file spacearm wrote into <dir> (see below)
//! ```
//!
//! `<folder>` is the label made safe ([`folder_name`]). Everything is first
//! written into a temporary (staging) directory next to `<dir>` and renamed into place when
//! complete, so `<dir>` either holds a whole result or is untouched. Files contain no
//! timestamps, wall times or paths: the same outcome gives the same bytes.
//!
//! ## Never deleting a file spacearm did not write
//!
//! Every folder written through [`write_dir_atomically`] (run results, sweep tables, shards,
//! reports) gets a [`MANIFEST`] listing, one relative path a line, every file spacearm put there.
//! An existing `<dir>` is replaced only if it is empty or if every file in it (at any depth) is
//! listed in its manifest; anything else (a folder without a manifest, a file the user added such
//! as `my.toml`, a symbolic link) is refused with [`OutputError::Unsafe`], naming the path and
//! why, and nothing is written. [`check_target`] applies the same rules, and also refuses the
//! current directory or one of its parents, a folder that contains an input file, and a path
//! that is a file or cannot be created or written; callers run it before simulating so that a
//! bad `--out` fails in a second, not after the run. Staging folders are removed on every error,
//! and [`remove_staging`] removes those still in progress (a signal handler calls it) and stops
//! any more from being made; writers make the folders inside a staging folder with
//! [`create_folder`], so none is made again after it ran.

mod files;
mod folder;

pub use files::{
    TASK_SUMMARY_COLUMNS, summary_columns, task_summary, write_csv, write_record_batch,
};
pub use folder::{
    MANIFEST, NAME_MAX, PATH_MAX, check_path_length, check_target, create_folder, interrupted,
    remove_staging, target_path, write_dir_atomically,
};

use crate::run::ScenarioOutcome;
use std::path::{Path, PathBuf};

/// Names that a result folder may not take (files and folders at the top of a result directory:
/// the result files, the robot files' folder, the manifest, and the `plots` folder the
/// command-line tool adds).
pub const RESERVED_FOLDERS: [&str; 5] = [
    "summary.csv",
    "scenario.toml",
    crate::scenario::ROBOT_FOLDER,
    "plots",
    MANIFEST,
];

/// The folder name for a label: ASCII letters, digits and `-_.+=` are kept, every other
/// character (space, `/`, `\`, `:`, non-ASCII, …) becomes `_`; a leading `.` becomes `_` (no
/// hidden folders, no `..`); at most 64 characters; an empty result is `run`. Two labels whose
/// folder names are equal ignoring ASCII case are rejected by validation.
pub fn folder_name(label: &str) -> String {
    let mut out: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.+=".contains(c) {
                c
            } else {
                '_'
            }
        })
        .take(64)
        .collect();
    if out.starts_with('.') {
        out.replace_range(0..1, "_");
    }
    if out.is_empty() {
        out.push_str("run");
    }
    out
}

/// Why result files could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A file-system operation failed. (The OS error is part of the message, not a separate
    /// source: an error chain prints it once.)
    #[error("{action} {}: {error}", path.display())]
    Io {
        /// What was being done.
        action: &'static str,
        /// On which path.
        path: PathBuf,
        /// The error.
        error: std::io::Error,
    },
    /// The Parquet writer failed.
    #[error("writing {}: {source}", path.display())]
    Parquet {
        /// The file.
        path: PathBuf,
        /// The error.
        source: parquet::errors::ParquetError,
    },
    /// JSON serialisation failed.
    #[error("writing {}: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The error.
        source: serde_json::Error,
    },
    /// The CSV writer failed.
    #[error("writing {}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The error.
        source: csv::Error,
    },
    /// The target may not be written or replaced (it holds files spacearm did not write, is the
    /// current directory, contains an input, is a file, …): nothing was written.
    #[error("refusing to {action} {}: {reason}", dir.display())]
    Unsafe {
        /// `"replace"` (the target exists) or `"create"`.
        action: &'static str,
        /// The target directory, as given.
        dir: PathBuf,
        /// Why, in words (names the offending path).
        reason: String,
    },
    /// The outcome's scenario is not a scenario file (it would not reproduce the results):
    /// nothing was written.
    #[error("refusing to write results whose scenario.toml is not a scenario ({reason})")]
    NotAScenario {
        /// Why the text does not read as a scenario.
        reason: String,
    },
    /// A writer of extra files (plots, reports) failed.
    #[error("{0}")]
    Extra(String),
    /// The results could not be put in place, but were kept whole elsewhere.
    #[error("the finished results were kept in {} because they could not be written to {}: {error}", kept.display(), dir.display())]
    Kept {
        /// Where they should have gone.
        dir: PathBuf,
        /// Where they are.
        kept: PathBuf,
        /// Why they are not in `dir`.
        error: Box<OutputError>,
    },
}

fn io<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> OutputError + 'a {
    move |error| OutputError::Io {
        action,
        path: path.to_path_buf(),
        error,
    }
}

/// Writes every result file of `outcome` into `dir`, atomically (see the module docs).
pub fn write_results(outcome: &ScenarioOutcome, dir: impl AsRef<Path>) -> Result<(), OutputError> {
    write_results_with(outcome, dir, |_| Ok(()))
}

/// As [`write_results`], then lets `extra` add files (plots, say) to the staged directory
/// before it is moved into place; if `extra` fails, nothing is moved.
pub fn write_results_with(
    outcome: &ScenarioOutcome, dir: impl AsRef<Path>,
    mut extra: impl FnMut(&Path) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<(), OutputError> {
    // The record of the run comes first: results whose scenario.toml would not run them again
    // (empty text reads as the default scenario) are not written.
    match crate::Scenario::from_toml_str(&outcome.scenario_toml) {
        Ok(recorded) if recorded.name == outcome.name => {}
        Ok(recorded) => {
            return Err(OutputError::NotAScenario {
                reason: format!(
                    "it describes scenario `{}`, the results are of `{}`",
                    recorded.name, outcome.name
                ),
            });
        }
        Err(e) => {
            return Err(OutputError::NotAScenario {
                reason: e.to_string().trim().to_string(),
            });
        }
    }
    write_dir_atomically(dir.as_ref(), "summary.csv", |staged| {
        files::write_tree(outcome, staged)?;
        extra(staged)
    })
}
