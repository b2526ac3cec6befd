//! Where a scenario comes from: a preset name or a TOML file, plus `--set` overrides.
//!
//! Both routes go through the same TOML tree, so an override means the same thing whether the
//! scenario came from a preset or a file, and `show PRESET` prints exactly what `run` reads.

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
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new(format!("could not read {}: {e}", path.display())))?;
    let mut tree: Table =
        toml::from_str(&text).map_err(|e| InputError::new(format!("{}: {e}", path.display())))?;
    crate::scenario::resolve_relative_paths(&mut tree, path);
    Ok(tree)
}

/// Turns a TOML tree into a validated scenario.
pub fn check_tree(tree: Table, origin: &str) -> Result<CheckedScenario, InputError> {
    let scenario =
        Scenario::from_toml_table(tree).map_err(|e| InputError::new(format!("{origin}: {e}")))?;
    scenario
        .validate()
        .map_err(|e| InputError::new(format!("{origin}: invalid scenario: {e}")))
}

/// Loads, overrides and validates a scenario.
pub fn load(source: &str, overrides: &[Override]) -> Result<CheckedScenario, InputError> {
    let mut tree = scenario_tree(source)?;
    apply_all(&mut tree, overrides).map_err(|e| InputError::new(format!("--set: {e}")))?;
    check_tree(tree, source)
}
