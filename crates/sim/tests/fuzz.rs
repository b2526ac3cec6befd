//! The scenario fuzzer: one structure-aware harness (proptest on the stable toolchain) over
//! every text a user gives the scenario loader: scenario files, `--set` strings and sweep files.
//!
//! A scenario case starts from the TOML tree of a preset (the real key tree: every table and key
//! a scenario has, the spatial, hardware and task ones included) and applies a few mutations: a
//! value replaced by a hostile one (numbers at the float range's ends, NaN, infinities, huge and
//! negative counts, wrong types, long strings, big arrays, inline tables), a key removed, an
//! unknown key added, a key of another preset's tree set, an array of tables repeated into
//! thousands of entries, a value nested thousands of levels deep, a deeply dotted key; then the
//! text is edited line by line (lines replaced, removed, or `KEY = VALUE` lines, table headers and
//! arbitrary text inserted) and cut short. A `--set` case applies a few `KEY=VALUE` strings (real
//! and nonsense key paths, indices past the end, hostile values) to a preset; a sweep case is a
//! sweep file over case3 from mostly plausible parts (grid, Monte Carlo, ranges, distributions,
//! `[set]`). Each goes through the library as `spacearm` reads it: TOML parse, then
//! [`check_tree`] (deserialise and validate), [`apply_all`] or [`Sweep::new`]. Properties:
//! nothing panics, aborts or overflows a stack (the cases run on a test thread, whose stack is
//! smaller than the main thread's); every refusal is a short message naming a key or the TOML
//! syntax; the process's peak memory stays bounded.
//!
//! 2,000 cases by default (CI), from a fixed seed; the long run, which prints its progress, the
//! inputs, the time, the outcomes by class and the peak memory (`SPACEARM_FUZZ_SEED=N` draws
//! other cases):
//! `SPACEARM_FUZZ_CASES=1000000 cargo test --release -p spacearm-sim --test fuzz -- --nocapture`.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::Instant;

use proptest::prelude::*;
use spacearm_sim::overrides::{apply_all, parse_override};
use spacearm_sim::presets::PRESETS;
use spacearm_sim::source::{check_tree, scenario_tree};
use spacearm_sim::sweep::{Sweep, SweepSpec};
use spacearm_test_support::fuzz::{self, peak_kb};
use toml::{Table, Value};

fn cases() -> u32 {
    fuzz::cases(2000)
}

/// One step of a path into a TOML tree.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every path (tables, arrays and leaves) of a tree, parents before children.
fn paths(value: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        Value::Table(t) => {
            for (k, v) in t {
                prefix.push(Step::Key(k.clone()));
                out.push(prefix.clone());
                paths(v, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push(prefix.clone());
                paths(v, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

/// The value at `path`'s parent and `path`'s last step, making tables (not array entries) on
/// the way if `create`.
fn parent<'a>(root: &'a mut Value, path: &[Step], create: bool) -> Option<(&'a mut Value, Step)> {
    let (last, init) = path.split_last()?;
    let mut at = root;
    for step in init {
        at = match (at, step) {
            (Value::Table(t), Step::Key(k)) => {
                if create && !t.contains_key(k) {
                    t.insert(k.clone(), Value::Table(Table::new()));
                }
                t.get_mut(k)?
            }
            (Value::Array(a), Step::Index(i)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some((at, last.clone()))
}

fn set(root: &mut Value, path: &[Step], value: Value, create: bool) {
    if let Some((p, last)) = parent(root, path, create) {
        match (p, last) {
            (Value::Table(t), Step::Key(k)) => {
                t.insert(k, value);
            }
            (Value::Array(a), Step::Index(i)) if i < a.len() => a[i] = value,
            _ => {}
        }
    }
}

fn get(root: &Value, path: &[Step]) -> Option<Value> {
    let mut at = root;
    for step in path {
        at = match (at, step) {
            (Value::Table(t), Step::Key(k)) => t.get(k)?,
            (Value::Array(a), Step::Index(i)) => a.get(*i)?,
            _ => return None,
        };
    }
    Some(at.clone())
}

fn remove(root: &mut Value, path: &[Step]) {
    if let Some((p, last)) = parent(root, path, false) {
        match (p, last) {
            (Value::Table(t), Step::Key(k)) => {
                t.remove(&k);
            }
            (Value::Array(a), Step::Index(i)) if i < a.len() => {
                a.remove(i);
            }
            _ => {}
        }
    }
}

/// A hostile value (or a plausible one: a valid scenario must stay reachable).
#[derive(Clone, Debug)]
enum Hostile {
    Float(f64),
    Int(i64),
    Str(String),
    Bool(bool),
    /// `n` copies of a value.
    Array(usize, Box<Hostile>),
    /// An inline table with one key.
    Table(String, Box<Hostile>),
    /// Nested arrays (`true`) or inline tables `depth` levels deep, spliced in as text.
    Deep(bool, usize),
}

/// The most bytes of text a case builds (its arrays are sized to fit).
const MAX_TEXT: usize = 4 << 20;

impl Hostile {
    /// About how many bytes of text the value takes.
    fn size(&self) -> usize {
        match self {
            Hostile::Str(s) => s.len() + 2,
            Hostile::Array(n, v) => 2 + n.saturating_mul(v.size() + 2),
            Hostile::Table(k, v) => k.len() + v.size() + 8,
            Hostile::Deep(_, depth) => depth * 6,
            _ => 24,
        }
    }

    /// `n` copies of `v`, fewer if they would not fit in [`MAX_TEXT`].
    fn array(n: usize, v: Hostile) -> Hostile {
        let n = n.min(MAX_TEXT / 4 / (v.size() + 2));
        Hostile::Array(n, Box::new(v))
    }

    fn value(&self) -> Value {
        match self {
            Hostile::Float(x) => Value::Float(*x),
            Hostile::Int(i) => Value::Integer(*i),
            Hostile::Str(s) => Value::String(s.clone()),
            Hostile::Bool(b) => Value::Boolean(*b),
            Hostile::Array(n, v) => Value::Array(vec![v.value(); *n]),
            Hostile::Table(k, v) => {
                let mut t = Table::new();
                t.insert(k.clone(), v.value());
                Value::Table(t)
            }
            Hostile::Deep(arrays, depth) => Value::String(format!("@@DEEP-{arrays}-{depth}@@")),
        }
    }
}

const FLOATS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    1e-3,
    1e-9,
    1e9,
    1e12,
    1e18,
    1e300,
    -1e300,
    1e308,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];
const INTS: &[i64] = &[
    0,
    1,
    2,
    3,
    7,
    -1,
    64,
    4096,
    4097,
    65_536,
    1_000_000,
    1_000_000_000,
    i32::MAX as i64,
    u32::MAX as i64,
    i64::MAX,
    i64::MIN,
];
const STRINGS: &[&str] = &[
    "",
    " ",
    "rk4",
    "euler",
    "dopri",
    "nftsmc",
    "nftsmc_wnn",
    "open_loop",
    "exact",
    "free-floating",
    "attitude-controlled",
    "satellite-7dof",
    "paper-2link",
    "paper",
    "uniform",
    "sine",
    "constant",
    "custom",
    "/",
    "/nonexistent.urdf",
    "/dev/null",
    "..",
    "NaN",
    "1e9",
    "é",
    "\u{0}",
    "a/b\\c:d",
];
/// Names for unknown keys, real ones from elsewhere in the tree among them.
const NAMES: &[&str] = &[
    "kappa",
    "eps",
    "dt",
    "duration",
    "components",
    "every",
    "q",
    "value",
    "kind",
    "label",
    "urdf",
    "shipped",
    "base",
    "limits",
    "samples",
    "seed",
    "x",
    "",
    " ",
    "é",
    "a.b",
];

fn hostile(depth: u32) -> BoxedStrategy<Hostile> {
    let leaf = prop_oneof![
        4 => prop::sample::select(FLOATS).prop_map(Hostile::Float),
        2 => any::<f64>().prop_map(Hostile::Float),
        4 => prop::sample::select(INTS).prop_map(Hostile::Int),
        1 => any::<i64>().prop_map(Hostile::Int),
        3 => prop::sample::select(STRINGS).prop_map(|s| Hostile::Str(s.to_string())),
        1 => prop_oneof![4 => 1usize..300, 1 => 300usize..100_000].prop_map(|n| Hostile::Str("x".repeat(n))),
        1 => any::<bool>().prop_map(Hostile::Bool),
        1 => (any::<bool>(), prop_oneof![3 => 1usize..100, 1 => 100usize..5_000]).prop_map(|(a, d)| Hostile::Deep(a, d)),
    ]
    .boxed();
    if depth == 0 {
        return leaf;
    }
    prop_oneof![
        6 => leaf,
        2 => (prop_oneof![6 => 0usize..8, 1 => 8usize..5_000], hostile(depth - 1))
            .prop_map(|(n, v)| Hostile::array(n, v)),
        1 => (prop::sample::select(NAMES), hostile(depth - 1))
            .prop_map(|(k, v)| Hostile::Table(k.to_string(), Box::new(v))),
    ]
    .boxed()
}

/// A mutation; `at` picks a path of the tree as it is when the mutation applies.
#[derive(Clone, Debug)]
enum Mutation {
    Set {
        at: usize,
        value: Hostile,
    },
    Remove {
        at: usize,
    },
    Unknown {
        at: usize,
        name: String,
        value: Hostile,
    },
    /// Sets a path of another preset's tree.
    Foreign {
        preset: usize,
        at: usize,
        value: Option<Hostile>,
    },
    /// Repeats the first entry of an array `n` times.
    Repeat {
        at: usize,
        n: usize,
    },
    /// A dotted key `depth` levels deep at the top.
    DottedKey {
        depth: usize,
    },
    /// Cuts the text to a fraction (per 1000) of its length.
    Cut {
        at: u16,
    },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = any::<usize>();
    prop_oneof![
        8 => (at, hostile(2)).prop_map(|(at, value)| Mutation::Set { at, value }),
        2 => at.prop_map(|at| Mutation::Remove { at }),
        2 => (at, prop::sample::select(NAMES), hostile(1)).prop_map(|(at, n, value)| {
            Mutation::Unknown { at, name: n.to_string(), value }
        }),
        4 => (0..PRESETS.len(), at, prop::option::weighted(0.5, hostile(1)))
            .prop_map(|(preset, at, value)| Mutation::Foreign { preset, at, value }),
        2 => (at, prop_oneof![3 => 0usize..10, 1 => 10usize..5_000])
            .prop_map(|(at, n)| Mutation::Repeat { at, n }),
        1 => prop_oneof![3 => 1usize..100, 1 => 100usize..5_000].prop_map(|depth| Mutation::DottedKey { depth }),
        1 => (0u16..1000).prop_map(|at| Mutation::Cut { at }),
    ]
}

/// An edit of the text: a line replaced (`true`) or one inserted at `at`, or (`None`) the line at
/// `at` removed.
type LineEdit = (prop::sample::Index, Option<String>, bool);

fn line_edit() -> impl Strategy<Value = LineEdit> {
    let at = any::<prop::sample::Index>();
    prop_oneof![
        (at.clone(), key(), value(), any::<bool>()).prop_map(|(i, k, v, replace)| (
            i,
            Some(format!("{k} = {v}")),
            replace
        )),
        (at.clone(), "\\[{1,2}[a-z_.]{0,12}\\]{1,2}").prop_map(|(i, h)| (i, Some(h), false)),
        at.clone().prop_map(|i| (i, None, true)),
        (at, "\\PC{0,8}").prop_map(|(i, s)| (i, Some(s), false)),
    ]
}

#[derive(Clone, Debug)]
struct Case {
    preset: usize,
    mutations: Vec<Mutation>,
    lines: Vec<LineEdit>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        0..PRESETS.len(),
        prop_oneof![1 => Just(0usize), 6 => 1usize..4, 1 => 4usize..10],
        prop_oneof![3 => Just(0usize), 1 => 1usize..6],
    )
        .prop_flat_map(|(preset, n, edits)| {
            (
                prop::collection::vec(mutation(), n),
                prop::collection::vec(line_edit(), edits),
            )
                .prop_map(move |(mutations, lines)| Case {
                    preset,
                    mutations,
                    lines,
                })
        })
}

/// Applies the line edits to `text`.
fn edit_lines(text: String, edits: &[LineEdit]) -> String {
    if edits.is_empty() {
        return text;
    }
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for (at, line, replace) in edits {
        let i = at.index(lines.len().max(1));
        match (line, replace) {
            (Some(t), true) if i < lines.len() => lines[i].clone_from(t),
            (Some(t), _) => lines.insert(i.min(lines.len()), t.clone()),
            (None, _) if i < lines.len() => {
                lines.remove(i);
            }
            _ => {}
        }
    }
    lines.join("\n")
}

fn pick<T>(items: &[T], at: usize) -> Option<&T> {
    (!items.is_empty()).then(|| &items[at % items.len()])
}

/// The case as scenario text.
fn render(c: &Case, trees: &[Value]) -> String {
    let mut tree = trees[c.preset].clone();
    let mut prefix = String::new();
    let mut cut = None;
    for m in &c.mutations {
        let mut all = Vec::new();
        paths(&tree, &mut Vec::new(), &mut all);
        match m {
            Mutation::Set { at, value } => {
                if let Some(path) = pick(&all, *at) {
                    set(&mut tree, &path.clone(), value.value(), false);
                }
            }
            Mutation::Remove { at } => {
                if let Some(path) = pick(&all, *at) {
                    remove(&mut tree, &path.clone());
                }
            }
            Mutation::Unknown { at, name, value } => {
                let tables: Vec<&Vec<Step>> = all
                    .iter()
                    .filter(|p| matches!(get(&tree, p), Some(Value::Table(_))))
                    .collect();
                let mut path = pick(&tables, *at).map_or_else(Vec::new, |p| (*p).clone());
                path.push(Step::Key(name.clone()));
                set(&mut tree, &path, value.value(), false);
            }
            Mutation::Foreign { preset, at, value } => {
                let mut theirs = Vec::new();
                paths(&trees[*preset], &mut Vec::new(), &mut theirs);
                if let Some(path) = pick(&theirs, *at) {
                    let v = match value {
                        Some(h) => Some(h.value()),
                        None => get(&trees[*preset], path),
                    };
                    if let Some(v) = v {
                        set(&mut tree, &path.clone(), v, true);
                    }
                }
            }
            Mutation::Repeat { at, n } => {
                let arrays: Vec<&Vec<Step>> = all
                    .iter()
                    .filter(|p| matches!(get(&tree, p), Some(Value::Array(a)) if !a.is_empty()))
                    .collect();
                if let Some(path) = pick(&arrays, *at).map(|p| (*p).clone())
                    && let Some(Value::Array(a)) = get(&tree, &path)
                {
                    let size = a[0].to_string().len() + 2;
                    let n = (*n).min(MAX_TEXT / 4 / size);
                    set(&mut tree, &path, Value::Array(vec![a[0].clone(); n]), false);
                }
            }
            Mutation::DottedKey { depth } => {
                prefix.push_str(&vec!["d"; *depth].join("."));
                prefix.push_str(" = 1\n");
            }
            Mutation::Cut { at } => cut = Some(*at),
        }
    }
    let Value::Table(table) = tree else {
        unreachable!("a preset is a table")
    };
    let mut text = prefix + &toml::to_string(&table).unwrap_or_else(|e| format!("# {e}\n"));
    // Deep values, spliced in where their placeholders are (while the text fits).
    let mut from = 0;
    while let Some(found) = text[from..].find("\"@@DEEP-") {
        let start = from + found;
        let end = start + text[start + 1..].find('"').unwrap_or(0) + 2;
        let inner = &text[start + 8..end - 3];
        let (arrays, depth) = inner.split_once('-').unwrap_or(("true", "1"));
        let depth: usize = depth.parse().unwrap_or(1);
        let deep = if arrays == "true" {
            format!("{}1{}", "[".repeat(depth), "]".repeat(depth))
        } else {
            format!("{}1{}", "{ a = ".repeat(depth), " }".repeat(depth))
        };
        if text.len() + deep.len() > MAX_TEXT {
            from = end;
            continue;
        }
        text.replace_range(start..end, &deep);
        from = start + deep.len();
    }
    let mut text = edit_lines(text, &c.lines);
    if let Some(at) = cut {
        let mut n = text.len() * usize::from(at) / 1000;
        while !text.is_char_boundary(n) {
            n -= 1;
        }
        text.truncate(n);
    }
    text
}

/// Key segments the generators combine: real ones and nonsense.
const SEGMENTS: &[&str] = &[
    "sim",
    "duration",
    "dt",
    "control_period",
    "integrator",
    "limits",
    "samples",
    "record_bytes",
    "bounds",
    "q",
    "qdot",
    "torque_limit",
    "robot",
    "masses",
    "inertias",
    "lengths",
    "com_offsets",
    "preset",
    "nominal",
    "kind",
    "kappa",
    "initial",
    "record",
    "every",
    "metrics",
    "delta",
    "window",
    "controllers",
    "*",
    "NFTSMC",
    "NFTSMC-WNN",
    "label",
    "reaching",
    "eps",
    "boundary",
    "surface",
    "wnn",
    "centres",
    "dilation",
    "learning_rate",
    "disturbance",
    "reference",
    "x",
    "",
    "[0]",
    "[1]",
    "[9]",
    "[99999999999999999999]",
];

/// Values, some valid, many not.
const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "0.05",
    "1e9",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "1e-300",
    "true",
    "\"text\"",
    "\"\"",
    "\"plots\"",
    "\"a\\u0007b\"",
    "[]",
    "[1, 2]",
    "[1, 2, 3]",
    "[1, \"a\"]",
    "[[1]]",
    "{}",
    "{ kind = \"bogus\" }",
    "{ kind = \"sat\", width = 0.1 }",
    "\"sat\"",
    "\"paper\"",
    "\"scaled\"",
    "\"dopri5\"",
    "9223372036854775807",
    "-9223372036854775808",
    "1979-05-27",
    "rk4",
    "=",
    "[",
];

fn key() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(SEGMENTS), 1..6).prop_map(|parts| {
        let mut key = String::new();
        for p in parts {
            if !p.starts_with('[') && !key.is_empty() {
                key.push('.');
            }
            key.push_str(p);
        }
        key
    })
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(VALUES).prop_map(str::to_string),
        1 => "\\PC{0,12}",
        1 => prop::collection::vec(-1e3f64..1e3, 0..12).prop_map(|v| format!("{v:?}")),
    ]
}

/// `KEY=VALUE` strings, and a few arbitrary ones.
fn set_string() -> impl Strategy<Value = SetString> {
    prop_oneof![
        4 => (key(), value()).prop_map(|(k, v)| SetString::Text(format!("{k}={v}"))),
        1 => "\\PC{0,30}".prop_map(SetString::Text),
        4 => (any::<usize>(), prop::option::weighted(0.6, value()))
            .prop_map(|(at, v)| SetString::Leaf(at, v)),
    ]
}

/// A `--set` string: text, or a path of the preset's own tree (its `at`-th leaf) set to its own
/// value (`None`) or another.
#[derive(Clone, Debug)]
enum SetString {
    Text(String),
    Leaf(usize, Option<String>),
}

impl SetString {
    fn text(&self, tree: &Value) -> String {
        let (at, v) = match self {
            SetString::Text(t) => return t.clone(),
            SetString::Leaf(at, v) => (*at, v),
        };
        let mut all = Vec::new();
        paths(tree, &mut Vec::new(), &mut all);
        let leaves: Vec<&Vec<Step>> = all
            .iter()
            .filter(|p| !matches!(get(tree, p), Some(Value::Table(_) | Value::Array(_))))
            .collect();
        let Some(path) = pick(&leaves, at) else {
            return String::new();
        };
        let mut key = String::new();
        for step in path.iter() {
            match step {
                Step::Key(k) if key.is_empty() => key.push_str(k),
                Step::Key(k) => key.push_str(&format!(".{k}")),
                Step::Index(i) => key.push_str(&format!("[{i}]")),
            }
        }
        let v = v
            .clone()
            .unwrap_or_else(|| get(tree, path).map_or_else(String::new, |v| v.to_string()));
        format!("{key}={v}")
    }
}

/// Keys of case3 a sweep may vary.
const SWEPT: &[&str] = &[
    "nominal.kappa",
    "initial.q",
    "initial.qdot",
    "metrics.delta",
    "record.every",
    "sim.duration",
    "controllers[0].surface.b1",
    "controllers[1].surface.g1",
];

/// Sweep file text over case3, from parts that are mostly plausible.
fn sweep_text() -> impl Strategy<Value = String> {
    // Mostly plausible numbers, so that some sweeps are valid.
    let number = || {
        prop_oneof![
            4 => prop::sample::select(&["0.1", "0.5", "0.8", "1", "2"][..]).prop_map(str::to_string),
            1 => value(),
        ]
    };
    let parameter = (
        prop_oneof![1 => key(), 3 => prop::sample::select(SWEPT).prop_map(str::to_string)],
        prop_oneof![
            3 => number().prop_map(|v| format!("values = [{v}]")),
            3 => (number(), number()).prop_map(|(a, b)| format!("values = [{a}, {b}]")),
            3 => (number(), number(), 0usize..40).prop_map(|(a, b, n)| format!(
                "range = {{ start = {a}, stop = {b}, steps = {n} }}"
            )),
            3 => (number(), number()).prop_map(|(a, b)| format!(
                "distribution = {{ kind = \"uniform\", low = {a}, high = {b} }}"
            )),
            1 => Just("values = []".to_string()),
        ],
    )
        .prop_map(|(k, v)| format!("[[parameters]]\nkey = \"{k}\"\n{v}\n"));
    (
        prop::sample::select(
            &[
                "",
                "mode = \"grid\"\n",
                "mode = \"monte_carlo\"\n",
                "mode = 3\n",
            ][..],
        ),
        prop::sample::select(&["", "runs = 3\n", "runs = 0\n", "runs = -1\n", "seed = 7\n"][..]),
        prop_oneof![3 => Just(0usize), 1 => 1usize..3]
            .prop_flat_map(|n| prop::collection::vec((key(), value()), n)),
        prop_oneof![1 => Just(0usize), 4 => 1usize..4]
            .prop_flat_map(move |n| prop::collection::vec(parameter.clone(), n)),
    )
        .prop_map(|(mode, runs, set, parameters)| {
            let mut text = format!("scenario = \"case3\"\n{mode}{runs}");
            text.push_str("[set]\n\"sim.duration\" = 0.01\n");
            for (k, v) in set {
                text.push_str(&format!("\"{k}\" = {v}\n"));
            }
            for p in parameters {
                text.push_str(&p);
            }
            text
        })
}

/// Words a refusal may name the key or the syntax with: the scenario's top-level keys and the
/// sweep file's.
const KEYS: &[&str] = &[
    "name",
    "description",
    "robot",
    "nominal",
    "disturbance",
    "reference",
    "initial",
    "sim",
    "metrics",
    "record",
    "actuator",
    "sensor",
    "task",
    "controllers",
    "scenario",
    "mode",
    "runs",
    "seed",
    "set",
    "parameters",
    "key `",
    "--set",
    "TOML parse error",
    "unknown field",
    "missing field",
];

/// The class of a refusal: the first key path it names and what it says, with digits and
/// quoted text folded.
fn class(message: &str) -> String {
    let m = message.strip_prefix("fuzz: ").unwrap_or(message);
    let m = m.strip_prefix("invalid scenario: ").unwrap_or(m);
    let mut out = String::new();
    let mut quote = None;
    for ch in m.chars().take(400) {
        match (quote, ch) {
            (None, '"' | '`' | '\'') => {
                quote = Some(if ch == '`' { '`' } else { ch });
                out.push('_');
            }
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, c) if c.is_ascii_digit() => {
                if !out.ends_with('#') {
                    out.push('#');
                }
            }
            (None, '\n') => out.push(' '),
            (None, c) => out.push(c),
        }
        if out.chars().count() >= 72 {
            break;
        }
    }
    out
}

/// One input of the harness.
#[derive(Clone, Debug)]
enum Input {
    /// A preset's tree, mutated, as scenario text.
    Scenario(Case),
    /// `--set` strings applied to a preset.
    Sets { preset: usize, sets: Vec<SetString> },
    /// A sweep file over case3.
    Sweep(String),
}

impl Input {
    fn kind(&self) -> &'static str {
        match self {
            Input::Scenario(_) => "scenario",
            Input::Sets { .. } => "set",
            Input::Sweep(_) => "sweep",
        }
    }
}

fn input() -> impl Strategy<Value = Input> {
    prop_oneof![
        6 => case().prop_map(Input::Scenario),
        1 => (0..PRESETS.len(), prop::collection::vec(set_string(), 1..4))
            .prop_map(|(preset, sets)| Input::Sets { preset, sets }),
        1 => sweep_text().prop_map(Input::Sweep),
    ]
}

/// Checks a refusal's message: short, and naming a key or the syntax.
fn refusal(message: &str) -> Result<String, TestCaseError> {
    prop_assert!(
        message.len() <= 4000,
        "a long message, {} bytes: {}…",
        message.len(),
        message.chars().take(600).collect::<String>()
    );
    prop_assert!(
        KEYS.iter().any(|k| message.contains(k)),
        "names no key: {}",
        message
    );
    Ok(class(message))
}

/// Loads `text` as `spacearm run FILE` does; returns the outcome's class.
fn check(text: &str) -> Result<String, TestCaseError> {
    let outcome = toml::from_str::<Table>(text)
        .map_err(|e| spacearm_sim::InputError::syntax(&e).context("fuzz"))
        .and_then(|tree| check_tree(tree, "fuzz"));
    match outcome {
        Ok(scenario) => {
            prop_assert!(scenario.n() >= 1 && !scenario.controllers().is_empty());
            Ok("accepted".into())
        }
        Err(e) => refusal(&e.to_string()),
    }
}

/// Applies `sets` to a preset and checks the result, as `spacearm run PRESET --set ...` does.
fn check_sets(preset: &Value, sets: &[SetString]) -> Result<String, TestCaseError> {
    let Value::Table(tree) = preset else {
        unreachable!("a preset is a table")
    };
    let mut tree = tree.clone();
    let parsed: Result<Vec<_>, _> = sets
        .iter()
        .map(|s| parse_override(&s.text(preset)))
        .collect();
    let outcome = parsed
        .map_err(|e| e.to_string())
        .and_then(|o| apply_all(&mut tree, &o).map_err(|e| e.to_string()))
        .and_then(|()| check_tree(tree, "fuzz").map_err(|e| e.to_string()));
    match outcome {
        Ok(_) => Ok("accepted".into()),
        Err(message) => refusal(&message),
    }
}

/// Reads a sweep file and plans it over case3, as `spacearm sweep FILE` does before it runs.
fn check_sweep(text: &str, base: &Value) -> Result<String, TestCaseError> {
    let Value::Table(base) = base else {
        unreachable!("a preset is a table")
    };
    let outcome = SweepSpec::from_toml(text)
        .map_err(|e| e.to_string())
        .and_then(|spec| Sweep::new(&spec, base.clone()).map_err(|e| e.to_string()));
    match outcome {
        Ok(_) => Ok("accepted".into()),
        Err(message) => refusal(&message),
    }
}

#[test]
fn the_loader_survives_hostile_scenarios_set_strings_and_sweep_files() {
    let trees: Vec<Value> = PRESETS
        .iter()
        .map(|p| Value::Table(scenario_tree(p.name).unwrap()))
        .collect();
    let case3 = Value::Table(scenario_tree("case3").unwrap());
    let seed = fuzz::seed();
    let mut runner = fuzz::runner(cases(), seed);
    let tally: Mutex<BTreeMap<String, u64>> = Mutex::new(BTreeMap::new());
    let bytes = Mutex::new(0u64);
    let started = Instant::now();
    let result = runner.run(&input(), |input| {
        let class = match &input {
            Input::Scenario(c) => {
                let text = render(c, &trees);
                *bytes.lock().unwrap() += text.len() as u64;
                check(&text)?
            }
            Input::Sets { preset, sets } => check_sets(&trees[*preset], sets)?,
            Input::Sweep(text) => check_sweep(text, &case3)?,
        };
        let mut tally = tally.lock().unwrap();
        *tally
            .entry(format!("{}: {class}", input.kind()))
            .or_default() += 1;
        let done: u64 = tally.values().sum();
        if done % 100_000 == 0 {
            eprintln!(
                "{done} inputs in {:.0} s, peak memory {} MB",
                started.elapsed().as_secs_f64(),
                peak_kb().unwrap_or(0) >> 10
            );
        }
        Ok(())
    });
    let elapsed = started.elapsed();
    let tally = tally.into_inner().unwrap();
    let total: u64 = tally.values().sum();
    println!(
        "seed {seed}: {total} inputs ({} MB of scenario TOML) in {:.1} s, peak memory {} MB; {} classes:",
        bytes.into_inner().unwrap() >> 20,
        elapsed.as_secs_f64(),
        peak_kb().unwrap_or(0) >> 10,
        tally.len()
    );
    for (class, n) in &tally {
        println!("{n:>9}  {class}");
    }
    result.unwrap();
    assert_eq!(total, u64::from(cases()));
    // Every kind is drawn, and both ends are reached: inputs accepted, and refusals of many
    // classes.
    let of = |prefix: &str| -> u64 {
        tally
            .iter()
            .filter(|(c, _)| c.starts_with(prefix))
            .map(|(_, n)| n)
            .sum()
    };
    for kind in ["scenario", "set", "sweep"] {
        let all = of(&format!("{kind}: "));
        let accepted = of(&format!("{kind}: accepted"));
        assert!(
            accepted * 50 > all && accepted < all,
            "{kind}: {accepted} of {all} accepted"
        );
    }
    assert!(tally.len() > 30, "{} classes", tally.len());
    assert!(peak_kb().unwrap_or(0) < 4 << 20, "peak memory over 4 GiB");
}
