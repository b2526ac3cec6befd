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
//! or preset, `--set`, `invalid scenario`. [`read_file`] is the one reader of scenario files.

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

/// Reads a scenario file into its TOML tree, with the paths it names made relative to its own
/// folder ([`resolve_relative_paths`]); errors name the file.
pub fn read_file(path: &Path) -> Result<Table, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new(format!("could not read {}: {e}", path.display())))?;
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
