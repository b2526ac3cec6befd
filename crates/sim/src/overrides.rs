//! `--set KEY=VALUE` overrides applied to a scenario's TOML tree before it is validated.
//!
//! A key is a dotted path: `sim.duration`, `robot.masses[0]`, `controllers[1].wnn.dilation`.
//! Inside an array of tables whose entries carry a `label`, a segment may name the entry by its
//! label (`controllers.NFTSMC-WNN.reaching.eps`; case-insensitive when unambiguous), and `*` applies the rest of the path to every entry
//! (`controllers.*.reaching.eps=1`). Missing table keys are created, so a default that a file
//! leaves out can still be set. The value is read as a TOML value (`1e-3`, `[1, 2]`, `true`,
//! `"text"`); anything that is not valid TOML is taken as a plain string (`rk4`). An index into a
//! list the tree does not spell out is made to work: `robot.masses[0]=35` on a preset's robot
//! first writes out the preset's `masses`, and `initial.q[1]=1.5` where `q` is one number first
//! makes it one number per coordinate (see [`apply`]).

use toml::{Table, Value};

use crate::error::InputError;

type Result<T> = std::result::Result<T, InputError>;

/// `return Err(..)` with a formatted message about `key` (the error's path).
macro_rules! fail {
    ($key:expr, $($fmt:tt)*) => {
        return Err(InputError::at($key.to_string(), format!($($fmt)*)))
    };
}

/// An [`InputError`] about `key` with a formatted message.
macro_rules! error {
    ($key:expr, $($fmt:tt)*) => {
        InputError::at($key.to_string(), format!($($fmt)*))
    };
}

/// One parsed override: the key path as typed and the value.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The key path as the user typed it.
    pub key: String,
    /// The parsed value.
    pub value: Value,
}

/// A step of a key path.
#[derive(Clone, Debug, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// Parses `KEY=VALUE`.
pub fn parse_override(text: &str) -> Result<Override> {
    let (key, raw) = text.split_once('=').ok_or_else(|| {
        error!(
            text,
            "--set `{text}`: expected KEY=VALUE, e.g. sim.duration=5"
        )
    })?;
    let key = key.trim();
    if key.is_empty() {
        fail!(text, "--set `{text}`: the key before `=` is empty");
    }
    parse_path(key)?;
    Ok(Override {
        key: key.to_string(),
        value: parse_value(raw.trim()),
    })
}

/// Reads a value as TOML, falling back to a plain string.
pub fn parse_value(raw: &str) -> Value {
    toml::from_str::<Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| Value::String(raw.to_string()))
}

fn parse_path(key: &str) -> Result<Vec<Segment>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            if out.is_empty() {
                fail!(key, "key `{key}`: a path starts with a name, e.g. sim.dt");
            }
            fail!(
                key,
                "key `{key}`: every `.` must be followed by a name (an empty step, a doubled or trailing `.`, is not a key)"
            );
        }
        out.push(Segment::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .filter(|_| rest.starts_with('['))
                .ok_or_else(|| error!(key, "key `{key}`: malformed index in `{part}`"))?;
            let index: usize = rest[1..close]
                .parse()
                .map_err(|_| error!(key, "key `{key}`: `{}` is not an index", &rest[1..close]))?;
            out.push(Segment::Index(index));
            rest = &rest[close + 1..];
        }
    }
    Ok(out)
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "a list",
        Value::Table(_) => "a table",
    }
}

fn describe(path: &[Segment]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Segment::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn set_in(target: &mut Value, path: &[Segment], done: &[Segment], value: &Value) -> Result<()> {
    let Some((head, rest)) = path.split_first() else {
        *target = value.clone();
        return Ok(());
    };
    let mut here = done.to_vec();
    here.push(head.clone());
    match (target, head) {
        (Value::Table(table), Segment::Key(k)) => {
            if !table.contains_key(k) && matches!(rest.first(), Some(Segment::Index(_))) {
                fail!(
                    describe(&here),
                    "key `{}`: there is no list `{}` to index; set the whole list, e.g. --set '{}=[…]'",
                    describe(&here),
                    describe(&here),
                    describe(&here)
                );
            }
            let child = table.entry(k.clone()).or_insert_with(|| {
                if rest.is_empty() {
                    value.clone()
                } else {
                    Value::Table(Table::new())
                }
            });
            set_in(child, rest, &here, value)
        }
        (Value::Array(items), Segment::Index(i)) => {
            let len = items.len();
            let child = items.get_mut(*i).ok_or_else(|| {
                error!(
                    describe(&here),
                    "key `{}`: index {i} is out of range (`{}` has {len} entries)",
                    describe(&here),
                    describe(done)
                )
            })?;
            set_in(child, rest, &here, value)
        }
        (Value::Array(items), Segment::Key(k)) if k == "*" => {
            for (i, item) in items.iter_mut().enumerate() {
                let mut at = done.to_vec();
                at.push(Segment::Index(i));
                set_in(item, rest, &at, value)?;
            }
            Ok(())
        }
        (Value::Array(items), Segment::Key(label)) => {
            let labels: Vec<String> = items
                .iter()
                .filter_map(|v| v.get("label").and_then(Value::as_str).map(str::to_string))
                .collect();
            let label_of = |v: &Value| v.get("label").and_then(Value::as_str).map(str::to_string);
            // An exact label wins; otherwise a case-insensitive match if it is unique.
            let exact = items
                .iter()
                .position(|v| label_of(v).as_deref() == Some(label.as_str()));
            let folded: Vec<usize> = (0..items.len())
                .filter(|&i| label_of(&items[i]).is_some_and(|l| l.eq_ignore_ascii_case(label)))
                .collect();
            let position = exact
                .or(if folded.len() == 1 {
                    Some(folded[0])
                } else {
                    None
                })
                .ok_or_else(|| {
                    error!(
                        describe(&here),
                        "key `{}`: no entry of `{}` is labelled `{label}` (labels: {})",
                        describe(&here),
                        describe(done),
                        if labels.is_empty() {
                            "none".to_string()
                        } else {
                            labels.join(", ")
                        }
                    )
                })?;
            let mut at = done.to_vec();
            at.push(Segment::Index(position));
            set_in(&mut items[position], rest, &at, value)
        }
        (other, Segment::Index(_)) => fail!(
            describe(&here),
            "key `{}`: `{}` is {}, not a list",
            describe(&here),
            describe(done),
            kind_of(other)
        ),
        (other, Segment::Key(_)) => fail!(
            describe(&here),
            "key `{}`: `{}` is {}, not a table",
            describe(&here),
            describe(done),
            kind_of(other)
        ),
    }
}

/// The robot's lists, resolved from a scenario tree's `robot` table (a preset's included), if it
/// is a valid robot.
fn robot_lists(root: &Value) -> Option<crate::scenario::RobotParams> {
    let spec: crate::scenario::RobotSpec = match root.get("robot") {
        Some(v) => v.clone().try_into().ok()?,
        None => crate::scenario::RobotSpec::default(),
    };
    let scenario = crate::scenario::Scenario {
        robot: spec,
        ..crate::scenario::Scenario::default()
    };
    scenario.validate().ok()?.robot().planar().cloned()
}

/// Makes an indexed override apply to a value written in short form: before `robot.masses[0]`
/// sets one element, a robot given by its preset gets its `masses` list written out (the
/// preset's values); before `initial.q[1]` sets one element, a single number for every
/// coordinate becomes the list of that number, one per coordinate. Steps by label or `*` are
/// left to [`set_in`].
fn materialise(root: &mut Value, path: &[Segment]) {
    for split in 1..path.len() {
        let (head, rest) = path.split_at(split);
        if !matches!(rest.first(), Some(Segment::Index(_))) {
            continue;
        }
        let robot_list = match head {
            [Segment::Key(r), Segment::Key(name)] if r == "robot" => {
                ["masses", "inertias", "lengths", "com_offsets"]
                    .iter()
                    .position(|l| l == name)
            }
            _ => None,
        };
        let current = lookup(root, head);
        let filled = match (current, robot_list) {
            (None, Some(i)) => robot_lists(root).map(|r| {
                [r.masses, r.inertias, r.lengths, r.com_offsets][i]
                    .iter()
                    .map(|&x| Value::Float(x))
                    .collect::<Vec<_>>()
            }),
            (Some(v @ (Value::Float(_) | Value::Integer(_))), _) => {
                let v = v.clone();
                robot_lists(root).map(|r| vec![v; r.masses.len()])
            }
            _ => None,
        };
        if let Some(list) = filled {
            if let (Value::Table(t), Some(_)) = (&mut *root, robot_list) {
                // A robot table with no preset and no lists is the default, the paper's robot:
                // say so, so that the one list written out does not stand alone.
                let robot = t
                    .entry("robot")
                    .or_insert_with(|| Value::Table(Table::new()));
                if let Value::Table(r) = robot {
                    let lists = ["masses", "inertias", "lengths", "com_offsets"];
                    if !r.contains_key("preset") && !lists.iter().any(|l| r.contains_key(*l)) {
                        r.insert("preset".into(), Value::String("paper".into()));
                    }
                }
            }
            let (last, parents) = head.split_last().expect("split >= 1");
            if let (Some(Value::Table(t)), Segment::Key(k)) = (lookup_mut(root, parents), last) {
                t.insert(k.clone(), Value::Array(list));
            } else if let (Some(Value::Array(a)), Segment::Index(i)) =
                (lookup_mut(root, parents), last)
            {
                if let Some(slot) = a.get_mut(*i) {
                    *slot = Value::Array(list);
                }
            }
        }
    }
}

/// The value at a path of plain keys and indices (`None` past a label or `*` step).
fn lookup<'a>(root: &'a Value, path: &[Segment]) -> Option<&'a Value> {
    path.iter().try_fold(root, |v, seg| match (v, seg) {
        (Value::Table(t), Segment::Key(k)) => t.get(k),
        (Value::Array(a), Segment::Index(i)) => a.get(*i),
        _ => None,
    })
}

fn lookup_mut<'a>(root: &'a mut Value, path: &[Segment]) -> Option<&'a mut Value> {
    path.iter().try_fold(root, |v, seg| match (v, seg) {
        (Value::Table(t), Segment::Key(k)) => t.get_mut(k),
        (Value::Array(a), Segment::Index(i)) => a.get_mut(*i),
        _ => None,
    })
}

/// The value a key path names in a tree, resolving labels (exactly, else case-insensitively when
/// unambiguous) as [`apply`] does; a `*` step gives the entries' common value. `Ok(None)`: the
/// tree does not spell that key out (or the entries `*` reaches differ).
pub fn value_at(tree: &Table, key: &str) -> Result<Option<Value>> {
    fn walk(v: &Value, path: &[Segment]) -> Option<Value> {
        let Some((head, rest)) = path.split_first() else {
            return Some(v.clone());
        };
        match (v, head) {
            (Value::Table(t), Segment::Key(k)) => walk(t.get(k)?, rest),
            (Value::Array(a), Segment::Index(i)) => walk(a.get(*i)?, rest),
            (Value::Array(a), Segment::Key(k)) if k == "*" => {
                let all: Vec<Value> = a
                    .iter()
                    .map(|item| walk(item, rest))
                    .collect::<Option<_>>()?;
                let first = all.first()?.clone();
                all.iter().all(|x| *x == first).then_some(first)
            }
            (Value::Array(a), Segment::Key(label)) => {
                let label_of =
                    |v: &Value| v.get("label").and_then(Value::as_str).map(str::to_string);
                let exact = a
                    .iter()
                    .position(|v| label_of(v).as_deref() == Some(label.as_str()));
                let folded: Vec<usize> = (0..a.len())
                    .filter(|&i| label_of(&a[i]).is_some_and(|l| l.eq_ignore_ascii_case(label)))
                    .collect();
                let at = exact.or((folded.len() == 1).then(|| folded[0]))?;
                walk(&a[at], rest)
            }
            _ => None,
        }
    }
    let path = parse_path(key)?;
    Ok(walk(&Value::Table(tree.clone()), &path))
}

/// Applies one override to a scenario tree.
pub fn apply(tree: &mut Table, item: &Override) -> Result<()> {
    let path = parse_path(&item.key)?;
    let mut root = Value::Table(std::mem::take(tree));
    materialise(&mut root, &path);
    let result = set_in(&mut root, &path, &[], &item.value);
    if let Value::Table(t) = root {
        *tree = t;
    }
    result
}

/// Applies overrides in order.
pub fn apply_all(tree: &mut Table, items: &[Override]) -> Result<()> {
    items.iter().try_for_each(|o| apply(tree, o))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree() -> Table {
        toml::from_str(
            r#"
            [sim]
            duration = 20.0
            [robot]
            masses = [40.0, 4.0, 3.0]
            [[controllers]]
            label = "nftsmc"
            kind = "nftsmc"
            [[controllers]]
            label = "nftsmc-wnn"
            kind = "nftsmc_wnn"
            wnn = { dilation = 2.0 }
            "#,
        )
        .unwrap()
    }

    fn set(t: &mut Table, s: &str) -> Result<()> {
        apply(t, &parse_override(s)?)
    }

    #[test]
    fn sets_scalars_lists_and_new_keys() {
        let mut t = tree();
        set(&mut t, "sim.duration=5").unwrap();
        assert_eq!(t["sim"]["duration"].as_integer(), Some(5));
        set(&mut t, "robot.masses[1]=4.5").unwrap();
        assert_eq!(t["robot"]["masses"][1].as_float(), Some(4.5));
        set(&mut t, "sim.integrator=dopri5").unwrap();
        assert_eq!(t["sim"]["integrator"].as_str(), Some("dopri5"));
        set(&mut t, "metrics.window=[5, 20]").unwrap();
        assert_eq!(t["metrics"]["window"].as_array().unwrap().len(), 2);
    }

    #[test]
    fn selects_entries_by_index_label_and_wildcard() {
        let mut t = tree();
        set(&mut t, "controllers[1].wnn.dilation=3").unwrap();
        assert_eq!(t["controllers"][1]["wnn"]["dilation"].as_integer(), Some(3));
        set(&mut t, "controllers.nftsmc-wnn.wnn.learning_rate=0.02").unwrap();
        assert_eq!(
            t["controllers"][1]["wnn"]["learning_rate"].as_float(),
            Some(0.02)
        );
        set(&mut t, "controllers.NFTSMC-wnn.wnn.dilation=4").unwrap();
        assert_eq!(t["controllers"][1]["wnn"]["dilation"].as_integer(), Some(4));
        set(&mut t, "controllers.*.reaching.eps=1.5").unwrap();
        for i in 0..2 {
            assert_eq!(t["controllers"][i]["reaching"]["eps"].as_float(), Some(1.5));
        }
    }

    #[test]
    fn indexes_a_presets_list_and_a_broadcast_number() {
        let mut t: Table =
            toml::from_str("[robot]\npreset = \"paper\"\n[initial]\nq = 2.0\n").unwrap();
        set(&mut t, "robot.masses[0]=35").unwrap();
        let masses = t["robot"]["masses"].as_array().unwrap();
        assert_eq!(masses.len(), 3);
        assert_eq!(masses[0].as_integer(), Some(35));
        assert_eq!(masses[1].as_float(), Some(4.0));
        set(&mut t, "initial.q[1]=1.5").unwrap();
        let q = t["initial"]["q"].as_array().unwrap();
        assert_eq!(q.len(), 3);
        assert_eq!(q[1].as_float(), Some(1.5));
        assert_eq!(q[0].as_float(), Some(2.0));
        // With no robot table at all the defaults are the paper's robot too.
        let mut t = Table::new();
        set(&mut t, "robot.lengths[2]=1.2").unwrap();
        assert_eq!(t["robot"]["lengths"].as_array().unwrap().len(), 3);
        let e = set(&mut t, "sim.nothing[0]=1").unwrap_err().to_string();
        assert!(
            e.contains("key `sim.nothing`") && e.contains("no list"),
            "{e}"
        );
        // A list named like one of the robot's, outside `robot`, is not taken from the robot.
        let mut t: Table = toml::from_str("[initial]\nq = 2.0\n").unwrap();
        let e = set(&mut t, "initial.masses[0]=1").unwrap_err().to_string();
        assert!(e.contains("no list"), "{e}");
        assert!(!t.contains_key("robot"), "{t:?}");
    }

    #[test]
    fn applies_overrides_in_order_up_to_the_first_error() {
        let mut t: Table = toml::from_str(
            "[robot]\npreset = \"paper\"\n[[controllers]]\nlabel = \"a\"\nkind = \"nftsmc\"\n\
             [controllers.reaching]\nn_gain = 20.0\n",
        )
        .unwrap();
        let items = [
            "sim.duration=5",
            "sim.duration=7",
            // A number for every coordinate, inside a list of tables, becomes one per coordinate.
            "controllers[0].reaching.n_gain[2]=4",
            "sim.nothing[0]=1",
            "sim.duration=9",
        ]
        .map(|s| parse_override(s).unwrap());
        let e = apply_all(&mut t, &items).unwrap_err();
        assert_eq!(e.path, "sim.nothing", "{e}");
        assert_eq!(t["sim"]["duration"].as_integer(), Some(7));
        let n_gain: Vec<f64> = t["controllers"][0]["reaching"]["n_gain"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().or(v.as_integer().map(|i| i as f64)).unwrap())
            .collect();
        assert_eq!(n_gain, [20.0, 20.0, 4.0]);
    }

    #[test]
    fn explains_bad_keys() {
        let mut t = tree();
        let e = set(&mut t, "controllers.nope.eps=1")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("labelled `nope`") && e.contains("nftsmc-wnn"),
            "{e}"
        );
        let e = set(&mut t, "sim.duration.x=1").unwrap_err().to_string();
        assert!(
            e.contains("`sim.duration` is an integer") || e.contains("is a number"),
            "{e}"
        );
        let e = set(&mut t, "robot.masses[7]=1").unwrap_err().to_string();
        assert!(e.contains("out of range"), "{e}");
        assert!(parse_override("sim.duration").is_err());
        assert!(parse_override("=3").is_err());
        assert!(parse_override("a[x]=3").is_err());
        for key in ["sim..duration", "sim.duration.", ".sim", "sim.[0]"] {
            let e = parse_override(&format!("{key}=1")).unwrap_err().to_string();
            assert!(e.contains(&format!("key `{key}`")), "{key}: {e}");
        }
    }

    #[test]
    fn a_planar_list_is_not_written_out_for_a_spatial_robot() {
        // A spatial robot has no masses list to index: the override is refused where it is
        // made, not filled in from the paper's planar robot and left for a later check.
        let mut t: Table = toml::from_str("[robot]\nshipped = \"satellite-7dof\"\n").unwrap();
        let e = set(&mut t, "robot.masses[0]=35").unwrap_err().to_string();
        assert!(
            e.contains("key `robot.masses`") && e.contains("no list"),
            "{e}"
        );
        assert!(
            !t["robot"].as_table().unwrap().contains_key("masses"),
            "{t:?}"
        );
    }

    #[test]
    fn an_indexed_robot_list_on_no_robot_table_names_the_paper_preset_beside_it() {
        // One list alone, without a preset, would be an incomplete robot: the preset it stood
        // for is written with it, and the tree is the paper's robot with that one entry changed.
        let mut t = Table::new();
        set(&mut t, "robot.lengths[2]=1.2").unwrap();
        assert_eq!(t["robot"]["preset"].as_str(), Some("paper"));
        let checked = crate::Scenario::from_toml_table(t)
            .unwrap()
            .validate()
            .unwrap();
        assert_eq!(checked.robot().planar().unwrap().lengths, [1.0, 1.0, 1.2]);
    }
}
