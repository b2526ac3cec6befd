//! Malformed scenarios and arguments: each exits with status 2, names the offending key, and
//! leaves `--out` untouched.

mod common;

use common::spacearm;
use spacearm_test_support::cli::stderr;

/// A valid minimal scenario that each case breaks in one place.
const BASE: &str = r#"
name = "bad-input"
[sim]
duration = 0.01
dt = 1e-4
control_period = 1e-4
[[controllers]]
label = "wnn"
kind = "nftsmc_wnn"
"#;

/// (what is wrong, scenario text, what the message must contain: the key path with the value as
/// written, and the rule it broke, in the form `path = value: expected rule`).
#[allow(clippy::type_complexity)]
fn cases() -> Vec<(&'static str, String, &'static [&'static str])> {
    let with = |extra: &str| format!("{BASE}{extra}");
    let replace = |from: &str, to: &str| BASE.replace(from, to);
    vec![
        ("TOML syntax", "name = \n".into(), &["line 1", "name = "]),
        (
            "unknown top-level key",
            format!("bogus_key = 1\n{BASE}"),
            &["unknown field `bogus_key`"],
        ),
        (
            "unknown sim key",
            replace("dt = 1e-4", "dt = 1e-4\ndtt = 1"),
            &["unknown field `dtt`"],
        ),
        (
            "negative dt",
            replace("dt = 1e-4", "dt = -1e-4"),
            &["sim.dt = -0.0001: expected a positive finite number"],
        ),
        (
            "zero dt",
            replace("dt = 1e-4", "dt = 0.0"),
            &["sim.dt = 0: expected a positive finite number"],
        ),
        (
            "period not a multiple",
            replace("control_period = 1e-4", "control_period = 1.5e-4"),
            &["sim.control_period = 0.00015: expected a whole multiple of sim.dt = 0.0001"],
        ),
        (
            "negative duration",
            replace("duration = 0.01", "duration = -5.0"),
            &["sim.duration = -5: expected a positive finite number"],
        ),
        (
            "NaN duration",
            replace("duration = 0.01", "duration = nan"),
            &["sim.duration = nan: expected a positive finite number"],
        ),
        (
            "duration as text",
            replace("duration = 0.01", "duration = \"long\""),
            &["\"long\"", "duration", "expected"],
        ),
        (
            "negative mass",
            with(
                "[robot]\nmasses = [-40.0, 4.0, 3.0]\ninertias = [16.67, 1.5, 1.5]\nlengths = [1.0, 1.0, 1.0]\ncom_offsets = [0.0, 0.5, 0.5]\n",
            ),
            &["robot.masses[0] = -40: expected", "positive"],
        ),
        (
            "zero inertia",
            with(
                "[robot]\nmasses = [40.0, 4.0, 3.0]\ninertias = [16.67, 0.0, 1.5]\nlengths = [1.0, 1.0, 1.0]\ncom_offsets = [0.0, 0.5, 0.5]\n",
            ),
            &["robot.inertias[1] = 0: expected", "positive"],
        ),
        (
            "CoM beyond its link",
            with(
                "[robot]\nmasses = [40.0, 4.0, 3.0]\ninertias = [16.67, 1.5, 1.5]\nlengths = [1.0, 1.0, 1.0]\ncom_offsets = [0.0, 1.5, 0.5]\n",
            ),
            &["robot.com_offsets[1] = 1.5: expected"],
        ),
        (
            "list lengths disagree",
            with(
                "[robot]\nmasses = [40.0, 4.0]\ninertias = [16.67, 1.5, 1.5]\nlengths = [1.0, 1.0, 1.0]\ncom_offsets = [0.0, 0.5, 0.5]\n",
            ),
            &["robot."],
        ),
        (
            "unknown robot preset",
            with("[robot]\npreset = \"hubble\"\n"),
            &["unknown variant `hubble`, expected `paper`", "robot.preset"],
        ),
        (
            "negative kappa",
            with("[nominal]\nkind = \"scaled\"\nkappa = -0.8\n"),
            &["nominal.kappa = -0.8: expected", "positive"],
        ),
        (
            "unknown nominal kind",
            with("[nominal]\nkind = \"guessed\"\n"),
            &["`guessed`", "exact", "scaled", "perturbed"],
        ),
        (
            "initial q wrong length",
            with("[initial]\nq = [1.0, 2.0]\n"),
            &["initial.q = [1, 2]: expected", "3 numbers"],
        ),
        (
            "initial qdot infinite",
            with("[initial]\nqdot = inf\n"),
            &["initial.qdot = inf: expected a finite number"],
        ),
        (
            "metrics delta zero",
            with("[metrics]\ndelta = 0.0\n"),
            &["metrics.delta = 0: expected", "positive"],
        ),
        (
            "metrics window beyond the run",
            with("[metrics]\nwindow = [0.0, 50.0]\n"),
            &["metrics.window = [0, 50]: expected"],
        ),
        (
            "record every zero",
            with("[record]\nevery = 0\n"),
            &["record.every = 0: expected"],
        ),
        (
            "unknown integrator",
            replace(
                "control_period = 1e-4",
                "control_period = 1e-4\nintegrator = { kind = \"euler\" }",
            ),
            &["`euler`", "rk4", "dopri5"],
        ),
        (
            "negative tolerance",
            replace(
                "control_period = 1e-4",
                "control_period = 1e-4\nintegrator = { kind = \"dopri5\", rtol = -1e-9 }",
            ),
            &["sim.integrator.rtol = -0.000000001: expected", "positive"],
        ),
        (
            "negative noise std",
            with("[[disturbance]]\nkind = \"noise\"\nseed = 1\nstd = -0.5\nbandwidth = 10.0\n"),
            &["disturbance[0].std = -0.5: expected a non-negative finite number"],
        ),
        (
            "unknown disturbance",
            with("[[disturbance]]\nkind = \"solar_storm\"\n"),
            &["`solar_storm`", "paper"],
        ),
        (
            "unknown controller kind",
            replace("kind = \"nftsmc_wnn\"", "kind = \"pid_plus\""),
            &["kind = \"pid_plus\": expected one of nftsmc, nftsmc_wnn"],
        ),
        (
            "g2 above 2",
            with("[controllers.surface]\ng2 = 2.5\n"),
            &["controllers[0].surface.g2 = 2.5: expected in (1, 2)"],
        ),
        (
            "g2 at 1",
            with("[controllers.surface]\ng2 = 1.0\n"),
            &["controllers[0].surface.g2 = 1: expected in (1, 2)"],
        ),
        (
            "g1 below g2",
            with("[controllers.surface]\ng1 = 1.5\n"),
            &["controllers[0].surface.g1 = 1.5: expected > g2 (= 1.6666666666666667)"],
        ),
        (
            "negative dilation",
            with("[controllers.wnn]\ndilation = -2.0\n"),
            &["controllers[0].wnn.dilation = -2: expected positive"],
        ),
        (
            "NaN learning rate",
            with("[controllers.wnn]\nlearning_rate = nan\n"),
            &["controllers[0].wnn.learning_rate = NaN: expected a finite number"],
        ),
        (
            "negative eps",
            with("[controllers.reaching]\neps = -1.0\n"),
            &["controllers[0].reaching.eps = -1: expected positive"],
        ),
        (
            "zero eps (docs/SPEC.md §3.2 requires eps > 0)",
            with("[controllers.reaching]\neps = 0.0\n"),
            &["controllers[0].reaching.eps = 0: expected positive"],
        ),
        (
            "unknown controller key",
            with("[controllers.wnn]\nwidth = 3.0\n"),
            &["unknown field `width`", "dilation"],
        ),
        (
            "duplicate labels",
            with("[[controllers]]\nlabel = \"wnn\"\nkind = \"nftsmc\"\n"),
            &["controllers[1].label = \"wnn\": expected a unique label (controllers[0] has it)"],
        ),
        (
            "empty label",
            replace("label = \"wnn\"", "label = \"\""),
            &["controllers[0].label = \"\": expected"],
        ),
        (
            "empty controller list",
            format!(
                "controllers = []\n{}",
                BASE.split("[[controllers]]").next().unwrap()
            ),
            &["controllers = []: expected at least one [[controllers]] entry"],
        ),
        (
            "negative torque limit",
            with("torque_limit = -5.0\n"),
            &["controllers[0].torque_limit[0] = -5: expected positive"],
        ),
        (
            "task waypoints out of time order",
            WAYPOINTS.into(),
            &[
                "task.waypoints[1].time = 2: expected a time after task.waypoints[0].time (3 s)",
                "strictly increasing",
            ],
        ),
    ]
}

/// A task on the shipped 7-joint arm through two waypoints, the second before the first.
const WAYPOINTS: &str = r#"
name = "bad-waypoints"
[robot]
shipped = "satellite-7dof"
[initial]
q = [0.2, 0.4, 0.2, 1.0, 0.2, 0.3, -0.2]
[sim]
duration = 0.01
dt = 1e-3
control_period = 1e-3
[task]
frame = "tool"
waypoints = [
    { time = 3.0, position = [2.3681, 0.8574, -1.7437], rotation_vector = [-0.0252, -2.8633, -0.493] },
    { time = 2.0, position = [2.1981, 1.0674, -1.6387], rotation_vector = [0.0777, -2.6472, -0.1112] },
]
[[controllers]]
label = "wnn"
kind = "nftsmc_wnn"
wnn.initial_weights = 0.1
"#;

#[test]
fn malformed_scenarios_exit_2_and_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases = cases();
    assert!(cases.len() >= 30);
    let mut failures = Vec::new();
    for (i, (what, text, needle)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("case{i}.toml"));
        std::fs::write(&file, text).unwrap();
        let out_dir = dir.path().join(format!("out{i}"));
        let out = spacearm(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
            "-q",
        ]);
        let message = stderr(&out);
        if out.status.code() != Some(2) {
            failures.push(format!(
                "{what}: exit {:?}, stderr: {message}",
                out.status.code()
            ));
        } else if let Some(needle) = needle.iter().find(|n| !message.contains(*n)) {
            failures.push(format!(
                "{what}: message does not contain `{needle}`: {message}"
            ));
        } else if message.lines().filter(|l| !l.trim().is_empty()).count() > 8 {
            failures.push(format!("{what}: message is not short: {message}"));
        }
        if out_dir.exists() {
            failures.push(format!("{what}: --out was created"));
        }
    }
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(
        leftovers.is_empty(),
        "temporary folders left behind: {leftovers:?}"
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn bad_arguments_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let o = out_dir.to_str().unwrap();
    for (args, needle) in [
        (vec!["run", "case9", "--out", o], "case9"),
        (
            vec!["run", "case3", "--out", o, "--set", "sim.duration"],
            "KEY=VALUE",
        ),
        (
            vec![
                "run",
                "case3",
                "--out",
                o,
                "--set",
                "controllers.nope.reaching.eps=1",
            ],
            "nope",
        ),
        (
            vec!["run", "case3", "--out", o, "--set", "sim.duration.x=1"],
            "sim.duration",
        ),
        (
            vec!["run", "case3", "--out", o, "--set", "sim.dt=-1"],
            "sim.dt",
        ),
        (
            vec![
                "run",
                "case3",
                "--out",
                o,
                "--set",
                "controllers[1].wnn.dilation=0",
            ],
            "controllers[1].wnn.dilation",
        ),
        (vec!["run", "case3"], "--out"),
        (vec!["frobnicate"], "frobnicate"),
    ] {
        let out = spacearm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(!out_dir.exists(), "{args:?} created --out");
    }
}

#[test]
fn an_existing_foreign_directory_is_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let precious = dir.path().join("precious.txt");
    std::fs::write(&precious, "keep me").unwrap();
    let out = spacearm(&[
        "run",
        "case3",
        "--out",
        dir.path().to_str().unwrap(),
        "--set",
        "sim.duration=0.01",
        "--no-plots",
        "-q",
    ]);
    assert_ne!(out.status.code(), Some(0));
    assert!(
        stderr(&out).contains("refusing to replace"),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "keep me");
}

#[test]
fn bad_tune_files_exit_2_and_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let good = common::case3_tune(4, 1, 1);
    let b1 = "key = \"controllers.NFTSMC-WNN.surface.b1\"\nlow = 0.2\nhigh = 5.0";
    for (what, text, needles) in [
        (
            "unknown key path",
            good.replace("surface.b1", "surface.bb1"),
            vec!["keys[0] `controllers.NFTSMC-WNN.surface.bb1`", "bb1"],
        ),
        (
            "unknown field",
            good.replace("budget = 4", "budget = 4\nbudgte = 5"),
            vec!["unknown field `budgte`"],
        ),
        (
            "empty bounds",
            good.replace(b1, &b1.replace("high = 5.0", "high = 0.2")),
            vec![
                "keys[0] `controllers.NFTSMC-WNN.surface.b1`",
                "expected low < high",
            ],
        ),
        (
            "inverted bounds",
            good.replace(b1, &b1.replace("high = 5.0", "high = 0.1")),
            vec!["keys[0]", "low = 0.2 and high = 0.1: expected low < high"],
        ),
        (
            "log scale over zero",
            good.replace(b1, &b1.replace("low = 0.2", "low = 0.0")),
            vec![
                "keys[0]",
                "scale = \"log\" with low = 0: expected positive bounds",
            ],
        ),
        (
            "unknown metric",
            good.replace("metric = \"rmse\"", "metric = \"rmsd\""),
            vec!["objective[0].metric = \"rmsd\": expected one of", "rmse"],
        ),
        (
            "budget 0",
            good.replace("budget = 4", "budget = 0"),
            vec!["budget = 0"],
        ),
        (
            "unknown controller",
            good.replace("controller = \"NFTSMC-WNN\"", "controller = \"PID\""),
            vec!["controller = \"PID\"", "labels: NFTSMC, NFTSMC-WNN"],
        ),
        (
            "unknown optimiser",
            good.replace("population = 4", "population = 4\noptimiser = \"pso\""),
            vec!["optimiser", "unknown variant `pso`", "cmaes"],
        ),
        (
            "start outside the bounds",
            good.replace(b1, &format!("{b1}\nstart = 9.0")),
            vec!["keys[0]", "start = 9: expected a value within [low, high]"],
        ),
        (
            "unknown statistic",
            good.replace("budget = 4", "budget = 4\nstatistic = \"median\""),
            vec!["statistic = \"median\""],
        ),
    ] {
        let file = dir.path().join("tune.toml");
        std::fs::write(&file, &text).unwrap();
        let out_dir = dir.path().join("out");
        let out = spacearm(&[
            "tune",
            file.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{what}: {}", stderr(&out));
        for needle in needles {
            assert!(stderr(&out).contains(needle), "{what}: {}", stderr(&out));
        }
        assert!(
            stderr(&out).contains("tune.toml"),
            "{what}: {}",
            stderr(&out)
        );
        assert!(!out_dir.exists(), "{what} created --out");
        assert!(
            !dir.path().join("out.journal").exists(),
            "{what} left a journal"
        );
    }
}
