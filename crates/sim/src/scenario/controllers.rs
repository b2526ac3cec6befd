//! The `[[controllers]]` entries: a label, an optional initial state, and any controller kind of
//! the control crate's registry (open loop included).

use super::reference::InitialState;
use serde::{Deserialize, Serialize};
use spacearm_control::ControllerConfig;

/// One `[[controllers]]` entry: a label, an optional initial-state override, and the
/// controller's configuration flattened into the same table.
///
/// ```toml
/// [[controllers]]
/// label = "q0 = 1.5"                # unique; also names the result folder
/// kind = "nftsmc"                   # any ControllerConfig kind, including "open_loop"
/// initial = { q = 1.5 }             # optional: overrides the scenario's [initial]
/// reaching = { eps = 0.5 }          # the controller's own keys (see spacearm-control)
/// ```
///
/// A missing `label` defaults to the `kind`. Errors in the controller's keys name the entry's
/// label.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Table")]
pub struct ControllerEntry {
    /// The label (unique within the scenario, non-empty).
    pub label: String,
    /// The controller.
    #[serde(flatten)]
    pub controller: ControllerConfig,
    /// Per-controller initial state; `None` uses the scenario's `initial` (Case 2 compares three
    /// initial states as three entries of one scenario).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialState>,
}

impl ControllerEntry {
    /// An entry without an initial-state override.
    pub fn new(label: impl Into<String>, controller: ControllerConfig) -> Self {
        Self {
            label: label.into(),
            initial: None,
            controller,
        }
    }
}

impl TryFrom<toml::Table> for ControllerEntry {
    type Error = String;

    /// Reads the label and `initial`, then the controller's own keys, so that every error names
    /// the entry.
    fn try_from(mut table: toml::Table) -> Result<Self, String> {
        let kinds = || ControllerConfig::KINDS.join(", ");
        let kind = match table.get("kind") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(format!(
                    "controller `kind` = {other}: expected a string, one of {}",
                    kinds()
                ));
            }
            None => {
                return Err(format!(
                    "controller entry without `kind`: expected one of {}",
                    kinds()
                ));
            }
        };
        let label = match table.remove("label") {
            Some(toml::Value::String(s)) => s,
            Some(other) => return Err(format!("controller `label` = {other}: expected a string")),
            None => kind.clone(),
        };
        if !ControllerConfig::KINDS.contains(&kind.as_str()) {
            return Err(format!(
                "controller `{label}`: kind = \"{kind}\": expected one of {}",
                kinds()
            ));
        }
        let initial = table
            .remove("initial")
            .map(toml::Value::try_into::<InitialState>)
            .transpose()
            .map_err(|e| format!("controller `{label}`: initial: {e}"))?;
        let controller = toml::Value::Table(table)
            .try_into::<ControllerConfig>()
            .map_err(|e| format!("controller `{label}`: {e}"))?;
        Ok(Self {
            label,
            initial,
            controller,
        })
    }
}
