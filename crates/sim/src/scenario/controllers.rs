//! The `[[controllers]]` entries: a label, an optional initial state, and any controller kind of
//! the control crate's registry (open loop included).

use super::reference::InitialState;
use crate::values::shorten;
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
/// `follow` says how the entry follows an end-effector task (docs/SPEC.md §7.9): `"resolved-rate"`
/// (the default: the joint reference of the resolved-rate layer) or `"task-space"` (the
/// task-space NFTSMC or NFTSMC-WNN on the task error; refused at check time without a `[task]`
/// or for another kind).
///
/// A missing `label` defaults to the `kind`. Errors in the controller's keys name the full key
/// path through the entry's label, e.g. `controllers.NFTSMC.reaching.boundary.kind` (the form
/// `--set` accepts; the entry's index is not known while one entry is read).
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
    /// How the controller follows the scenario's `[task]`, if it has one.
    #[serde(default, skip_serializing_if = "Follow::is_resolved_rate")]
    pub follow: Follow,
}

/// How a controller follows an end-effector task (docs/SPEC.md §7.9).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Follow {
    /// The joint-space controller tracks the joint reference of the resolved-rate layer.
    #[default]
    #[serde(rename = "resolved-rate")]
    ResolvedRate,
    /// The controller's surface and reaching law act on the task error itself, through the
    /// operational-space inertia of the nominal model (NFTSMC and NFTSMC-WNN only).
    #[serde(rename = "task-space")]
    TaskSpace,
}

impl Follow {
    /// The names a scenario file writes.
    pub const NAMES: [&'static str; 2] = ["resolved-rate", "task-space"];

    /// The name a scenario file writes.
    pub fn name(self) -> &'static str {
        match self {
            Follow::ResolvedRate => "resolved-rate",
            Follow::TaskSpace => "task-space",
        }
    }

    fn is_resolved_rate(&self) -> bool {
        *self == Follow::ResolvedRate
    }
}

impl ControllerEntry {
    /// An entry without an initial-state override.
    pub fn new(label: impl Into<String>, controller: ControllerConfig) -> Self {
        Self {
            label: label.into(),
            initial: None,
            controller,
            follow: Follow::ResolvedRate,
        }
    }

    /// The same entry following the task in task space ([`Follow::TaskSpace`]).
    pub fn task_space(mut self) -> Self {
        self.follow = Follow::TaskSpace;
        self
    }
}

impl TryFrom<toml::Table> for ControllerEntry {
    type Error = String;

    /// Reads the label and `initial`, then the controller's own keys, so that every error names
    /// the entry and the full key path inside it (`controllers.NFTSMC.reaching.boundary.kind`,
    /// see [`entry_path`] and [`locate`]).
    fn try_from(mut table: toml::Table) -> Result<Self, String> {
        let kinds = || ControllerConfig::KINDS.join(", ");
        let label = match table.remove("label") {
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(format!(
                    "controllers[].label = {}: expected a string",
                    shorten(&other.to_string())
                ));
            }
            None => match table.get("kind") {
                Some(toml::Value::String(s)) => s.clone(),
                _ => String::new(),
            },
        };
        let at = entry_path(&label);
        let kind = match table.get("kind") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(format!(
                    "{at}.kind = {}: expected a string, one of {}",
                    shorten(&other.to_string()),
                    kinds()
                ));
            }
            None => {
                return Err(format!(
                    "{at}: a controller entry without `kind`: expected one of {}",
                    kinds()
                ));
            }
        };
        if !ControllerConfig::KINDS.contains(&kind.as_str()) {
            return Err(format!(
                "{at}.kind = {}: expected one of {}",
                shorten(&format!("{kind:?}")),
                kinds()
            ));
        }
        let initial = match table.remove("initial") {
            None => None,
            Some(value) => {
                let parse = |v: &toml::Value| {
                    v.clone()
                        .try_into::<InitialState>()
                        .map_err(|e| e.to_string())
                };
                match parse(&value) {
                    Ok(i) => Some(i),
                    Err(e) => {
                        let check = |v: &toml::Value| parse(v).map(drop);
                        let inner = locate(&value, &[], &check, &e);
                        return Err(format!("{at}.initial{inner}: {}", message(&e)));
                    }
                }
            }
        };
        let follow = match table.remove("follow") {
            None => Follow::ResolvedRate,
            Some(toml::Value::String(name)) if name == "resolved-rate" => Follow::ResolvedRate,
            Some(toml::Value::String(name)) if name == "task-space" => Follow::TaskSpace,
            Some(other) => {
                return Err(format!(
                    "{at}.follow = {}: expected \"resolved-rate\" or \"task-space\"",
                    shorten(&other.to_string())
                ));
            }
        };
        let value = toml::Value::Table(table);
        let parse = |v: &toml::Value| {
            v.clone()
                .try_into::<ControllerConfig>()
                .map_err(|e| e.to_string())
        };
        let controller = parse(&value).map_err(|e| {
            let check = |v: &toml::Value| parse(v).map(drop);
            let inner = locate(&value, &["kind"], &check, &e);
            format!("{at}{inner}: {}", message(&e))
        })?;
        Ok(Self {
            label,
            initial,
            controller,
            follow,
        })
    }
}

/// The key path of the entry labelled `label`, as `--set` accepts it: `controllers.NFTSMC` (a
/// label made of letters, digits and `-_+=`), else `controllers[label = "…"]`.
pub fn entry_path(label: &str) -> String {
    if !label.is_empty()
        && label.len() <= 64
        && label
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_+=".contains(c))
    {
        format!("controllers.{label}")
    } else {
        format!("controllers[label = {}]", shorten(&format!("{label:?}")))
    }
}

/// A serde message on one line, without a long echoed value.
fn message(e: &str) -> String {
    shorten_message(e.trim().lines().next().unwrap_or_default())
}

/// `text` cut to 400 characters with `… (N characters)`.
fn shorten_message(text: &str) -> String {
    const MAX: usize = 400;
    let n = text.chars().count();
    if n <= MAX {
        text.to_string()
    } else {
        let head: String = text.chars().take(MAX).collect();
        format!("{head}… ({n} characters)")
    }
}

/// Lists and tables larger than this are not searched entry by entry.
const MAX_SEARCHED: usize = 64;

/// Where in `value` the deserialisation error `error` comes from, as a key path suffix
/// (`.reaching.boundary.kind`, `.wnn.centres`; empty when it cannot be narrowed down).
///
/// serde reports the first error without a path for a flattened, internally tagged
/// configuration, so the path is found by probing: a child is at fault when removing it changes
/// the error, and the search follows the one such child, level by level. `skip` names top-level
/// keys never removed (the `kind` tag).
fn locate(
    value: &toml::Value, skip: &[&str], parse: &dyn Fn(&toml::Value) -> Result<(), String>,
    error: &str,
) -> String {
    let mut path: Vec<Step> = Vec::new();
    while let Some(node) = get(value, &path) {
        let children: Vec<Step> = match node {
            toml::Value::Table(t) if t.len() <= MAX_SEARCHED => t
                .keys()
                .filter(|k| !(path.is_empty() && skip.contains(&k.as_str())))
                .map(|k| Step::Key(k.clone()))
                .collect(),
            toml::Value::Array(a) if a.len() <= MAX_SEARCHED => {
                (0..a.len()).map(Step::Index).collect()
            }
            _ => break,
        };
        let at_fault: Vec<Step> = children
            .into_iter()
            .filter(|child| {
                let mut probe = value.clone();
                remove(&mut probe, &path, child);
                parse(&probe).err().as_deref() != Some(error)
            })
            .collect();
        match <[Step; 1]>::try_from(at_fault) {
            Ok([child]) => path.push(child),
            Err(_) => break,
        }
    }
    path.iter()
        .map(|s| match s {
            Step::Key(k) => format!(".{k}"),
            Step::Index(i) => format!("[{i}]"),
        })
        .collect()
}

/// A step of a path inside a TOML value.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn get<'a>(value: &'a toml::Value, path: &[Step]) -> Option<&'a toml::Value> {
    path.iter().try_fold(value, |v, step| match (v, step) {
        (toml::Value::Table(t), Step::Key(k)) => t.get(k),
        (toml::Value::Array(a), Step::Index(i)) => a.get(*i),
        _ => None,
    })
}

fn remove(value: &mut toml::Value, path: &[Step], child: &Step) {
    let mut node = value;
    for step in path {
        node = match (node, step) {
            (toml::Value::Table(t), Step::Key(k)) => match t.get_mut(k) {
                Some(v) => v,
                None => return,
            },
            (toml::Value::Array(a), Step::Index(i)) => match a.get_mut(*i) {
                Some(v) => v,
                None => return,
            },
            _ => return,
        };
    }
    match (node, child) {
        (toml::Value::Table(t), Step::Key(k)) => {
            t.remove(k);
        }
        (toml::Value::Array(a), Step::Index(i)) if *i < a.len() => {
            a.remove(*i);
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_entry_is_named_by_a_dotted_label_where_set_can_take_one() {
        assert_eq!(entry_path("NFTSMC"), "controllers.NFTSMC");
        assert_eq!(entry_path("a-b_c+d=9"), "controllers.a-b_c+d=9");
        let longest = "a".repeat(64);
        assert_eq!(entry_path(&longest), format!("controllers.{longest}"));
        // Too long, empty, or with a character `--set` would read as syntax: quoted.
        let too_long = "a".repeat(65);
        assert_eq!(
            entry_path(&too_long),
            format!("controllers[label = \"{too_long}\"]")
        );
        assert_eq!(entry_path(""), "controllers[label = \"\"]");
        assert_eq!(
            entry_path("my controller"),
            "controllers[label = \"my controller\"]"
        );
        assert_eq!(entry_path("a.b"), "controllers[label = \"a.b\"]");
    }

    /// The error reading one `[[controllers]]` table written as TOML.
    fn entry_error(text: &str) -> String {
        ControllerEntry::try_from(text.parse::<toml::Table>().unwrap()).unwrap_err()
    }

    #[test]
    fn an_error_names_the_key_path_inside_the_entry() {
        let err = entry_error(
            "label = \"NFTSMC\"\nkind = \"nftsmc\"\nreaching = { boundary = { kind = \"cube\" } }",
        );
        assert!(
            err.starts_with("controllers.NFTSMC.reaching.boundary.kind: "),
            "{err}"
        );
        let err = entry_error("kind = \"nftsmc_wnn\"\nwnn = { centres = [1, \"a\"] }");
        assert!(
            err.starts_with("controllers.nftsmc_wnn.wnn.centres[1]: "),
            "{err}"
        );
        let err = entry_error("kind = \"nftsmc\"\ninitial = { q = [1, \"a\"] }");
        assert!(
            err.starts_with("controllers.nftsmc.initial.q[1]: "),
            "{err}"
        );
    }

    #[test]
    fn lists_and_tables_of_more_than_64_entries_are_not_searched() {
        // A list ending in a string, and a table of unknown keys (the first in order is reported).
        let list = |n: usize| {
            let mut entries = vec!["0"; n - 1];
            entries.push("\"a\"");
            entry_error(&format!(
                "kind = \"nftsmc\"\ninitial = {{ q = [{}] }}",
                entries.join(", ")
            ))
        };
        let table = |n: usize| {
            let keys: Vec<String> = (0..n).map(|i| format!("a{i:02} = 0")).collect();
            entry_error(&format!(
                "kind = \"nftsmc\"\ninitial = {{ {} }}",
                keys.join(", ")
            ))
        };
        let (err, long) = (list(64), list(65));
        assert!(
            err.starts_with("controllers.nftsmc.initial.q[63]: "),
            "{err}"
        );
        assert!(long.starts_with("controllers.nftsmc.initial.q: "), "{long}");
        let (err, long) = (table(64), table(65));
        assert!(err.starts_with("controllers.nftsmc.initial.a00: "), "{err}");
        assert!(long.starts_with("controllers.nftsmc.initial: "), "{long}");
    }

    #[test]
    fn a_serde_message_is_its_first_line_cut_to_400_characters() {
        assert_eq!(
            message("  unknown field `kd`\n  at line 3\n"),
            "unknown field `kd`"
        );
        let longest = "x".repeat(400);
        assert_eq!(message(&longest), longest);
        assert_eq!(
            message(&"x".repeat(401)),
            format!("{}… (401 characters)", "x".repeat(400))
        );
        assert_eq!(message(""), "");
    }
}
