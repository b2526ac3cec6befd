//! The one pass from text to a checked, sized scenario: where a scenario comes from (a preset
//! name or a TOML file), the `--set` overrides applied to it, and its check.
//!
//! ```text
//! preset or file ──scenario_tree──▶ TOML tree ──apply_all(--set)──▶ tree
//!     ──Scenario::from_toml_table──▶ Scenario ──Scenario::validate──▶ CheckedScenario
//! ```
//!
//! Every route goes through the same TOML tree, so an override means the same thing whether the
//! scenario came from a preset, a file or a Python dict, and `show PRESET` prints exactly what
//! `run` reads. Every step reports an [`InputError`] with the context it was read in: the file
//! or preset, `--set`, `invalid scenario`. [`read_file`] is the one reader of scenario files,
//! and [`read_text`] of scenario and sweep files' text (bounded in size).

use std::path::Path;

use toml::Table;

use crate::error::InputError;
use crate::overrides::{Override, apply_all};
use crate::presets;
use crate::scenario::{CheckedScenario, Scenario};

/// Reads a preset (by name) or a scenario file into a TOML tree.
pub fn scenario_tree(source: &str) -> Result<Table, InputError> {
    if let Some(scenario) = presets::preset(source) {
        return Table::try_from(&scenario)
            .map_err(|e| InputError::new(format!("preset `{source}` did not serialise: {e}")));
    }
    let path = Path::new(source);
    if !path.exists() {
        let names: Vec<&str> = presets::PRESETS.iter().map(|p| p.name).collect();
        return Err(InputError::new(format!(
            "`{source}` is neither a preset ({}) nor an existing file",
            names.join(", ")
        )));
    }
    read_file(path)
}

/// The largest scenario or sweep file read by default (1 MiB; the shipped ones are under 5 KB):
/// a larger file is refused before it is parsed, so no file can make the reader spend unbounded
/// memory or time. [`MAX_FILE_BYTES_VAR`] raises or lowers it.
pub const DEFAULT_MAX_FILE_BYTES: u64 = 1 << 20;

/// The environment variable that sets the largest scenario or sweep file (a whole number of
/// bytes, at least 1).
pub const MAX_FILE_BYTES_VAR: &str = "SPACEARM_SCENARIO_MAX_BYTES";

/// The largest scenario or sweep file: [`MAX_FILE_BYTES_VAR`] if set, else
/// [`DEFAULT_MAX_FILE_BYTES`]; a value that is not a whole number of at least 1 is an error
/// naming the variable.
pub fn max_file_bytes() -> Result<u64, InputError> {
    let Some(value) = std::env::var_os(MAX_FILE_BYTES_VAR) else {
        return Ok(DEFAULT_MAX_FILE_BYTES);
    };
    let text = value.to_string_lossy().into_owned();
    match text.trim().parse::<u64>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(InputError::new(format!(
            "the environment variable {MAX_FILE_BYTES_VAR} is `{text}`: expected a whole number \
             of bytes of at least 1"
        ))),
    }
}

/// The text of a scenario or sweep file, refused past [`max_file_bytes`] (checked on the file's
/// size, and on what is read, so a file that grows while it is read is refused too) and when it
/// is not UTF-8; errors name the file.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    use std::io::Read;
    let limit = max_file_bytes()?;
    let io = |e: std::io::Error| InputError::new(format!("could not read {}: {e}", path.display()));
    let too_large = |size: String| {
        InputError::new(format!(
            "{} is {size}: scenario and sweep files are read up to {limit} bytes (raise it with \
             the environment variable {MAX_FILE_BYTES_VAR}=BYTES)",
            path.display()
        ))
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let size = file.metadata().map_err(io)?.len();
    if size > limit {
        return Err(too_large(format!("{size} bytes")));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(format!("more than {limit} bytes")));
    }
    String::from_utf8(bytes).map_err(|e| {
        InputError::new(format!(
            "could not read {}: the text is not UTF-8 (at byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Reads a scenario file into its TOML tree, with the paths it names made relative to its own
/// folder ([`resolve_relative_paths`]); errors name the file.
pub fn read_file(path: &Path) -> Result<Table, InputError> {
    let text = read_text(path)?;
    let mut tree: Table =
        toml::from_str(&text).map_err(|e| InputError::syntax(&e).context(path.display()))?;
    resolve_relative_paths(&mut tree, path);
    Ok(tree)
}

/// Turns a TOML tree into a checked scenario; `origin` (the file, preset or dict it came from)
/// goes in front of every error.
pub fn check_tree(tree: Table, origin: &str) -> Result<CheckedScenario, InputError> {
    let scenario = Scenario::from_toml_table(tree).map_err(|e| e.context(origin))?;
    scenario
        .validate()
        .map_err(|e| e.context("invalid scenario").context(origin))
}

/// Applies `overrides` to a scenario's tree, then checks it ([`check_tree`]).
pub fn load_tree(
    mut tree: Table, origin: &str, overrides: &[Override],
) -> Result<CheckedScenario, InputError> {
    apply_all(&mut tree, overrides).map_err(|e| e.context("--set"))?;
    check_tree(tree, origin)
}

/// Loads, overrides and checks a scenario: a preset name or a file.
pub fn load(source: &str, overrides: &[Override]) -> Result<CheckedScenario, InputError> {
    load_tree(scenario_tree(source)?, source, overrides)
}

/// Makes the file paths a scenario file names (`robot.urdf`) relative to the file's folder
/// rather than to the working directory, in the file's TOML tree: a scenario keeps meaning the
/// same robot wherever it is run from. Absolute paths and other values are left as they are.
pub fn resolve_relative_paths(tree: &mut Table, scenario_file: &Path) {
    let Some(dir) = scenario_file.parent() else {
        return;
    };
    if let Some(toml::Value::String(urdf)) = tree
        .get_mut("robot")
        .and_then(toml::Value::as_table_mut)
        .and_then(|robot| robot.get_mut("urdf"))
    {
        let given = Path::new(urdf.as_str());
        if given.is_relative() && !dir.as_os_str().is_empty() {
            *urdf = dir.join(given).to_string_lossy().into_owned();
        }
    }
}
