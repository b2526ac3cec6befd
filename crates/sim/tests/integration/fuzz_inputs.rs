//! A stable fuzz harness (proptest) over the three kinds of input: scenario TOML text, sweep
//! files and `--set` strings, through the library's own parse and check functions. Properties:
//! nothing panics, and every rejection is an error whose text names a key (or says the text is
//! not TOML).
//!
//! 256 cases per property by default (CI); `SPACEARM_FUZZ_CASES=1000000 cargo test --release -p
//! spacearm-sim --test integration fuzz_inputs` for a long run.

use proptest::prelude::*;
use spacearm_sim::overrides::{apply_all, parse_override};
use spacearm_sim::source::{check_tree, scenario_tree};
use spacearm_sim::sweep::{Sweep, SweepSpec};

fn cases() -> u32 {
    spacearm_test_support::fuzz::cases(256)
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Names a rejection may point at: the scenario's and the sweep file's keys.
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
    "controllers",
    "scenario",
    "mode",
    "runs",
    "seed",
    "set",
    "parameters",
    "key `",
    "--set",
];

fn names_a_key(message: &str) -> bool {
    message.contains("TOML parse error") || KEYS.iter().any(|k| message.contains(k))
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
fn set_string() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => (key(), value()).prop_map(|(k, v)| format!("{k}={v}")),
        1 => "\\PC{0,30}",
    ]
}

/// A valid scenario that the text generator breaks.
const SCENARIO: &str = r#"name = "fuzz"
[robot]
preset = "paper"
[nominal]
kind = "scaled"
kappa = 0.8
[[disturbance]]
kind = "paper"
[initial]
q = 2.0
[sim]
duration = 0.01
dt = 1e-4
control_period = 1e-4
[record]
every = 10
[[controllers]]
label = "NFTSMC"
kind = "nftsmc"
reaching = { eps = 0.5, boundary = { kind = "sat", width = 0.1 } }
[[controllers]]
label = "NFTSMC-WNN"
kind = "nftsmc_wnn"
wnn = { centres = [-1, 0, 1], dilation = 2.0 }
"#;

/// Scenario text: the valid one with lines replaced, inserted or removed, or bytes spliced in.
fn scenario_text() -> impl Strategy<Value = String> {
    let edit = prop_oneof![
        (any::<prop::sample::Index>(), key(), value()).prop_map(|(i, k, v)| (
            i,
            Some(format!("{k} = {v}")),
            true
        )),
        (any::<prop::sample::Index>(), key(), value()).prop_map(|(i, k, v)| (
            i,
            Some(format!("{k} = {v}")),
            false
        )),
        (
            any::<prop::sample::Index>(),
            "\\[{1,2}[a-z_.]{0,12}\\]{1,2}"
        )
            .prop_map(|(i, h)| (i, Some(h), false)),
        any::<prop::sample::Index>().prop_map(|i| (i, None, true)),
        (any::<prop::sample::Index>(), "\\PC{0,8}").prop_map(|(i, s)| (i, Some(s), false)),
    ];
    prop::collection::vec(edit, 0..6).prop_map(|edits| {
        let mut lines: Vec<String> = SCENARIO.lines().map(str::to_string).collect();
        for (at, text, replace) in edits {
            let i = at.index(lines.len().max(1));
            match (text, replace) {
                (Some(t), true) if i < lines.len() => lines[i] = t,
                (Some(t), _) => lines.insert(i.min(lines.len()), t),
                (None, _) if i < lines.len() => {
                    lines.remove(i);
                }
                _ => {}
            }
        }
        lines.join("\n")
    })
}

/// Sweep file text over case3, from parts that are mostly plausible.
fn sweep_text() -> impl Strategy<Value = String> {
    let parameter = (
        key(),
        prop_oneof![
            value().prop_map(|v| format!("values = [{v}]")),
            (value(), value()).prop_map(|(a, b)| format!("values = [{a}, {b}]")),
            (value(), value(), 0usize..40).prop_map(|(a, b, n)| format!(
                "range = {{ start = {a}, stop = {b}, steps = {n} }}"
            )),
            (value(), value()).prop_map(|(a, b)| format!(
                "distribution = {{ kind = \"uniform\", low = {a}, high = {b} }}"
            )),
            Just("values = []".to_string()),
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
        prop::collection::vec((key(), value()), 0..3),
        prop::collection::vec(parameter, 0..3),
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

/// Parses and checks scenario text as `spacearm check FILE` does.
fn check_scenario_text(text: &str) -> Result<(), String> {
    let tree: toml::Table = toml::from_str(text).map_err(|e| format!("fuzz.toml: {e}"))?;
    check_tree(tree, "fuzz.toml")
        .map(drop)
        .map_err(|e| e.to_string())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn scenario_text_never_panics_and_rejections_name_a_key(text in scenario_text()) {
        if let Err(message) = check_scenario_text(&text) {
            prop_assert!(names_a_key(&message), "no key in {message:?} for\n{text}");
            prop_assert!(message.len() < 4000, "{} bytes", message.len());
        }
    }

    #[test]
    fn set_strings_never_panic_and_rejections_name_a_key(
        sets in prop::collection::vec(set_string(), 1..4),
        preset in prop::sample::select(&["case1", "case3", "case4", "open-loop"][..]),
    ) {
        let mut tree = scenario_tree(preset).unwrap();
        let parsed: Result<Vec<_>, _> = sets.iter().map(|s| parse_override(s)).collect();
        let result = parsed
            .map_err(|e| e.to_string())
            .and_then(|o| apply_all(&mut tree, &o).map_err(|e| e.to_string()))
            .and_then(|()| check_tree(tree, preset).map(drop).map_err(|e| e.to_string()));
        if let Err(message) = result {
            prop_assert!(names_a_key(&message), "no key in {message:?} for {sets:?}");
            prop_assert!(message.len() < 4000, "{} bytes", message.len());
        }
    }

    #[test]
    fn sweep_files_never_panic_and_rejections_name_a_key(text in sweep_text()) {
        let base = scenario_tree("case3").unwrap();
        let result = SweepSpec::from_toml(&text)
            .map_err(|e| e.to_string())
            .and_then(|spec| Sweep::new(&spec, base).map(drop).map_err(|e| e.to_string()));
        if let Err(message) = result {
            prop_assert!(names_a_key(&message), "no key in {message:?} for\n{text}");
            prop_assert!(message.len() < 4000, "{} bytes", message.len());
        }
    }
}
