//! Which runs a sweep plans: a grid is the Cartesian product of its keys' values, every
//! combination exactly once; a Monte Carlo run's draws depend on the sweep's seed and the run's
//! own index only (docs/SPEC.md §4, "Random draws in sweeps come from a stream per run"), so the
//! same run draws the same values whichever runs are planned around it or in which shard it
//! lands, and different runs draw differently.

use spacearm_sim::sweep::{RunPlan, Shard, SweepSpec};
use std::collections::BTreeMap;

fn plan(text: &str) -> Vec<RunPlan> {
    SweepSpec::from_toml(text).unwrap().plan().unwrap()
}

/// A value as text, so that integers, floats and strings compare alike.
fn text(v: &toml::Value) -> String {
    v.to_string()
}

#[test]
fn a_two_key_grid_runs_every_combination_exactly_once() {
    // 3 values of a, 4 of b: 12 runs, one per (a, b) pair, indices 0..12, the last key fastest
    // (as the sweep module documents: run k has a = k / 4, b = k % 4).
    let runs = plan(
        r#"
        scenario = "case3"
        [[parameters]]
        key = "nominal.kappa"
        values = [0.6, 0.8, 1.0]
        [[parameters]]
        key = "controllers.*.reaching.eps"
        range = { start = 0.5, stop = 2.0, steps = 4 }
        "#,
    );
    let a = [0.6, 0.8, 1.0];
    // range 0.5 .. 2.0 in 4 steps: 0.5, 1.0, 1.5, 2.0.
    let b = [0.5, 1.0, 1.5, 2.0];
    assert_eq!(runs.len(), 12);
    let mut count: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for (k, run) in runs.iter().enumerate() {
        assert_eq!(run.index, k);
        assert_eq!(run.swept.len(), 2);
        assert_eq!(run.swept[0].key, "nominal.kappa");
        assert_eq!(run.swept[1].key, "controllers.*.reaching.eps");
        let x = run.swept[0].value.as_float().unwrap();
        let y = run.swept[1].value.as_float().unwrap();
        // Which of the listed values each one is (within round-off of the range's spacing).
        let ia = a
            .iter()
            .position(|v| (v - x).abs() < 1e-12)
            .expect("a listed kappa");
        let ib = b
            .iter()
            .position(|v| (v - y).abs() < 1e-12)
            .expect("a point of the range");
        assert_eq!((ia, ib), (k / 4, k % 4), "run {k}: ({x}, {y})");
        *count.entry((ia, ib)).or_default() += 1;
    }
    for (ia, x) in a.iter().enumerate() {
        for (ib, y) in b.iter().enumerate() {
            assert_eq!(count.get(&(ia, ib)), Some(&1), "({x}, {y}) once");
        }
    }
    assert_eq!(count.len(), 12);
}

fn monte_carlo(runs: usize, seed: u64, extra: &str) -> String {
    format!(
        r#"
        scenario = "case3"
        mode = "monte_carlo"
        runs = {runs}
        seed = {seed}
        [[parameters]]
        key = "nominal.kappa"
        distribution = {{ kind = "uniform", low = 0.6, high = 1.0 }}
        {extra}
        "#
    )
}

fn kappas(plan: &[RunPlan]) -> Vec<f64> {
    plan.iter()
        .map(|r| r.swept[0].value.as_float().unwrap())
        .collect()
}

#[test]
fn each_monte_carlo_run_draws_from_its_own_stream() {
    let forty = plan(&monte_carlo(40, 5, ""));
    let k40 = kappas(&forty);
    // Different runs get different draws.
    let mut sorted = k40.clone();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    assert_eq!(sorted.len(), 40, "every run draws its own kappa");
    assert!(k40.iter().all(|k| (0.6..1.0).contains(k)));
    // The same run index gets the same draw however many runs the sweep has.
    let ten = kappas(&plan(&monte_carlo(10, 5, "")));
    assert_eq!(ten[..], k40[..10]);
    // ... and whatever is drawn for other keys: adding a second swept key after the first does
    // not move any run's kappa. (One stream shared in run order would: run 1 would start where
    // run 0's two draws ended, not its one.)
    let with_more = plan(&monte_carlo(
        40,
        5,
        r#"[[parameters]]
        key = "controllers.*.reaching.eps"
        distribution = { kind = "normal", mean = 0.5, std = 0.1 }
        [[parameters]]
        key = "sim.seed_of_something"
        distribution = { kind = "integer", low = 0, high = 1000000 }"#,
    ));
    assert_eq!(kappas(&with_more), k40);
    // The second key's draws differ between runs too.
    let eps: Vec<String> = with_more.iter().map(|r| text(&r.swept[1].value)).collect();
    let distinct: std::collections::BTreeSet<&String> = eps.iter().collect();
    assert_eq!(distinct.len(), 40);
    // A shard plans the same runs as the whole sweep and takes its own share: the runs of
    // shard 2/3 are 1, 4, 7, ... with the draws the unsharded sweep gives them.
    let shard = Shard::new(2, 3).unwrap();
    let runs: Vec<usize> = shard.runs(40).collect();
    assert_eq!(runs, (1..40).step_by(3).collect::<Vec<_>>());
    for k in runs {
        assert!(shard.contains(k));
        assert_eq!(forty[k].index, k);
    }
    // Another seed gives other draws for the same runs.
    let other = kappas(&plan(&monte_carlo(40, 6, "")));
    assert!(other.iter().zip(&k40).all(|(a, b)| a != b));
}

/// A grid over `nominal.kappa` (`values`, a TOML list) on the preset `scenario`, each run
/// `duration` seconds long.
fn kappa_sweep(scenario: &str, duration: f64, values: &str) -> SweepSpec {
    SweepSpec::from_toml(&format!(
        "scenario = \"{scenario}\"\n[set]\n\"sim.duration\" = {duration}\n\
         [[parameters]]\nkey = \"nominal.kappa\"\nvalues = {values}\n"
    ))
    .unwrap()
}

/// Every metric cell of a sweep's row against the same scenario run on its own: the cell named
/// `<label>.<metric><i>` holds that controller's metric for coordinate `i`. Case 4 has three
/// controllers and three coordinates, so a cell taken from another controller's slot, another
/// coordinate or another metric shows.
#[test]
fn each_metric_cell_is_its_own_controllers_metric_for_its_coordinate() {
    use spacearm_sim::metrics::Metric;
    use spacearm_sim::overrides::parse_override;
    use spacearm_sim::sweep::{parse_metric_column, run_sweep_spec};

    let spec = kappa_sweep("case4", 0.5, "[0.6, 0.9]");
    let base = spacearm_sim::source::scenario_tree("case4").unwrap();
    let result = run_sweep_spec(&spec, base, Some(1), &|| {}).unwrap();
    assert_eq!(result.rows.len(), 2);
    assert_eq!(result.metric_columns.len(), 3 * 3 * Metric::ALL.len());
    for (row, kappa) in result.rows.iter().zip(["0.6", "0.9"]) {
        assert_eq!(row.status, "ok", "{}", row.error);
        let overrides = [
            parse_override("sim.duration=0.5").unwrap(),
            parse_override(&format!("nominal.kappa={kappa}")).unwrap(),
        ];
        let alone =
            spacearm_sim::run_scenario(&spacearm_sim::source::load("case4", &overrides).unwrap());
        let mut compared = 0;
        for (column, cell) in result.metric_columns.iter().zip(&row.metrics) {
            let (label, metric, i) = parse_metric_column(column).unwrap();
            let run = alone.run(label).unwrap();
            let coordinate = run.metrics.coordinates.iter().find(|c| c.coordinate == i);
            let expected = metric.of(coordinate.unwrap());
            assert_eq!(*cell, expected, "run {}, {column}", row.run);
            compared += usize::from(expected.is_some());
        }
        // Most metrics are defined after half a second, and differ between the slots.
        assert!(
            compared >= row.metrics.len() / 2,
            "{compared} cells defined"
        );
        let rmse = |label: &str, i: usize| {
            let name = spacearm_sim::sweep::metric_column(label, Metric::Rmse, i);
            row.metrics[result
                .metric_columns
                .iter()
                .position(|c| *c == name)
                .unwrap()]
        };
        assert_ne!(rmse("NFTSMC-WNN", 1), rmse("NFTSMC-RBF", 1));
        assert_ne!(rmse("NFTSMC-DO", 0), rmse("NFTSMC-DO", 2));
    }
}

/// A sweep's `scenario` is a preset name or a scenario file beside the sweep file (not in the
/// working directory); a preset name wins over a file of that name.
#[test]
fn a_sweep_reads_its_scenario_from_beside_it_unless_it_names_a_preset() {
    use spacearm_sim::sweep::load_sweep;

    let dir = tempfile::tempdir().unwrap();
    let mut beside = spacearm_sim::source::scenario_tree("case3").unwrap();
    beside.insert("name".into(), "beside".into());
    let beside = toml::to_string(&beside).unwrap();
    std::fs::write(dir.path().join("beside.toml"), &beside).unwrap();
    std::fs::write(dir.path().join("case3"), &beside).unwrap();
    let name_of = |scenario: &str| {
        let file = dir.path().join("sweep.toml");
        let sweep = format!(
            "scenario = \"{scenario}\"\n[[parameters]]\nkey = \"nominal.kappa\"\nvalues = [0.7]\n"
        );
        std::fs::write(&file, sweep).unwrap();
        let (_, base) = load_sweep(&file).unwrap();
        base["name"].as_str().unwrap().to_string()
    };
    assert_eq!(name_of("beside.toml"), "beside");
    assert_eq!(name_of("case3"), "case3");
    assert_eq!(name_of("case4"), "case4");
}

/// What a planned sweep says of itself (its size, keys, columns and plans) against the spec it
/// was built from, and when a result counts as all failed: a run whose value breaks a rule
/// fails alone.
#[test]
fn a_planned_sweep_describes_its_runs_and_columns_and_counts_its_failures() {
    use spacearm_sim::metrics::Metric;
    use spacearm_sim::sweep::{Sweep, metric_column, run_runs};

    let spec = kappa_sweep("case3", 0.05, "[0.8, -1.0, 0.9]");
    let base = spacearm_sim::source::scenario_tree("case3").unwrap();
    let sweep = Sweep::new(&spec, base.clone()).unwrap();
    assert_eq!((sweep.len(), sweep.is_empty()), (3, false));
    assert_eq!(sweep.keys(), ["nominal.kappa"]);
    assert_eq!(sweep.plans(), spec.plan().unwrap());
    let mut columns = Vec::new();
    for label in ["NFTSMC", "NFTSMC-WNN"] {
        for i in 0..3 {
            for metric in Metric::ALL {
                columns.push(metric_column(label, metric, i));
            }
        }
    }
    assert_eq!(sweep.metric_columns(), columns);

    let rows = run_runs(&sweep, &[0, 1, 2], Some(1), &|_| Ok(())).unwrap();
    let statuses: Vec<&str> = rows.iter().map(|r| r.status).collect();
    assert_eq!(statuses, ["ok", "invalid", "ok"]);
    assert!(!sweep.result(rows.clone()).all_failed());
    assert!(sweep.result(vec![rows[1].clone()]).all_failed());
    assert!(
        !sweep.result(Vec::new()).all_failed(),
        "no runs: nothing failed"
    );

    let none = Sweep::from_plans(base, "case3", vec!["nominal.kappa".into()], Vec::new()).unwrap();
    assert_eq!((none.len(), none.is_empty()), (0, true));
}

#[test]
fn the_runs_table_writes_each_swept_value_and_metric_as_text_by_its_rule() {
    use spacearm_sim::sweep::{RunRow, SweepResult, write_sweep};
    use toml::Value;
    // A string without quotes, a float in shortest round-trip form, other values as TOML; a
    // metric as its number, or empty when the run has none.
    let row = |run: usize, swept: Vec<Value>, metrics: Vec<Option<f64>>| RunRow {
        run,
        status: "ok",
        error: String::new(),
        swept,
        metrics,
    };
    let rows = vec![
        row(
            0,
            vec![
                Value::String("rk4".into()),
                Value::Float(0.1),
                Value::Integer(3),
                Value::Boolean(true),
            ],
            vec![Some(1.5), None],
        ),
        row(
            1,
            vec![
                Value::String("dopri5".into()),
                Value::Float(-2.0),
                Value::Integer(-4),
                Value::Boolean(false),
            ],
            vec![Some(1e-20), Some(f64::INFINITY)],
        ),
    ];
    let result = SweepResult::from_rows(
        ["integrator", "gain", "n", "flag"]
            .map(String::from)
            .to_vec(),
        vec!["iae".into(), "energy".into()],
        rows,
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    write_sweep(&result, &out).unwrap();
    let table = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(
        table,
        "run,status,error,integrator,gain,n,flag,iae,energy\n\
         0,ok,,rk4,0.1,3,true,1.5,\n\
         1,ok,,dopri5,-2,-4,false,1e-20,inf\n"
    );
    // The same table as Parquet: numeric keys (integers included) as floats, others as text,
    // a missing metric as null.
    let file = std::fs::File::open(out.join("runs.parquet")).unwrap();
    let mut reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let batch = reader.next().unwrap().unwrap();
    assert!(reader.next().is_none());
    let floats = |name: &str| -> Vec<Option<f64>> {
        let column = batch.column_by_name(name).unwrap();
        let values = column
            .as_any()
            .downcast_ref::<arrow_array::Float64Array>()
            .unwrap_or_else(|| panic!("{name} is a float column"));
        values.iter().collect()
    };
    let texts = |name: &str| -> Vec<String> {
        let column = batch.column_by_name(name).unwrap();
        let values = column
            .as_any()
            .downcast_ref::<arrow_array::StringArray>()
            .unwrap_or_else(|| panic!("{name} is a text column"));
        values.iter().map(|v| v.unwrap().to_string()).collect()
    };
    assert_eq!(texts("integrator"), ["rk4", "dopri5"]);
    assert_eq!(texts("flag"), ["true", "false"]);
    assert_eq!(floats("gain"), [Some(0.1), Some(-2.0)]);
    assert_eq!(floats("n"), [Some(3.0), Some(-4.0)]);
    assert_eq!(floats("iae"), [Some(1.5), Some(1e-20)]);
    assert_eq!(floats("energy"), [None, Some(f64::INFINITY)]);
    // And the summary: one row per metric column, over the runs with a finite value (an
    // infinite one is left out as a missing one is): for iae the mean of 1.5 and 1e-20, their
    // sample standard deviation 1.5 / sqrt(2), and the smaller as min.
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = summary.lines();
    assert_eq!(
        lines.next(),
        Some("column,count,mean,std,min,p5,p50,p95,max")
    );
    let iae = format!("iae,2,0.75,{},1e-20,", 1.5 / 2f64.sqrt());
    assert!(lines.next().unwrap().starts_with(&iae), "{summary}");
    assert_eq!(lines.next(), Some("energy,0,,,,,,,"), "{summary}");
    assert_eq!(lines.next(), None);
}

#[test]
fn the_summary_json_counts_the_ok_runs_and_lists_each_failure_with_its_error() {
    use spacearm_sim::sweep::{RunRow, SweepResult, write_sweep};
    let row = |run: usize, status: &'static str, error: &str, iae: Option<f64>| RunRow {
        run,
        status,
        error: error.into(),
        swept: vec![toml::Value::Float(0.5 * run as f64)],
        metrics: vec![iae],
    };
    let result = SweepResult::from_rows(
        vec!["gain".into()],
        vec!["iae".into()],
        vec![
            row(0, "ok", "", Some(2.0)),
            row(
                1,
                "stopped",
                "stopped at t = 0.25 s: a state is not finite",
                None,
            ),
            row(2, "ok", "", Some(4.0)),
            row(3, "invalid", "controllers.ours.k: -1, expected > 0", None),
            row(4, "ok", "", Some(6.0)),
        ],
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    assert_eq!(write_sweep(&result, &out).unwrap(), out);
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["runs"], 5, "{text}");
    assert_eq!(json["ok"], 3, "{text}");
    assert_eq!(
        json["failures"],
        serde_json::json!([
            {"run": 1, "status": "stopped", "error": "stopped at t = 0.25 s: a state is not finite"},
            {"run": 3, "status": "invalid", "error": "controllers.ours.k: -1, expected > 0"},
        ]),
        "{text}"
    );
    // The columns are summary.csv's, over the three runs with a value: mean 4, min 2, max 6.
    let columns = json["columns"].as_array().unwrap();
    assert_eq!(columns.len(), 1, "{text}");
    assert_eq!(columns[0]["column"], "iae");
    assert_eq!(columns[0]["count"], 3);
    assert_eq!(columns[0]["mean"], 4.0);
    assert_eq!(columns[0]["min"], 2.0);
    assert_eq!(columns[0]["max"], 6.0);
    assert!(text.ends_with("}\n"), "one line end after the object");
}

/// A shard's output is written through the staging folders, so its test lives here, in a
/// process of its own (see `spacearm_sim::output`'s unit tests).
#[test]
fn a_shard_is_written_whole_read_back_in_run_order_and_refused_when_damaged() {
    use spacearm_sim::sweep::rows::{FORMAT, SHARD_FILE};
    use spacearm_sim::sweep::{Journal, RowsHeader, RunRow, read_shard, write_shard};
    let row = |run: usize| RunRow {
        run,
        status: "ok",
        error: String::new(),
        swept: vec![toml::Value::Integer(run as i64)],
        metrics: vec![Some(run as f64)],
    };
    let header = |shard| RowsHeader {
        format: FORMAT.into(),
        identity: "abc".into(),
        scenario: "case3".into(),
        runs: 9,
        keys: vec!["k".into()],
        metric_columns: vec!["m".into()],
        shard,
        robot_files: Vec::new(),
    };
    let h = header(Some(Shard::new(2, 3).unwrap()));
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("part-2");
    write_shard(&out, &h, &[7, 1, 4].map(row)).unwrap();
    // The folder and its file both read as the shard, the rows sorted by run.
    for path in [out.clone(), out.join(SHARD_FILE)] {
        let read = read_shard(&path).unwrap();
        assert_eq!(read.header, h);
        assert_eq!(read.rows, [1, 4, 7].map(row));
    }
    // A last line cut off is damage, named at its line: the header is line 1 and the three
    // whole rows lines 2 to 4.
    let file = out.join(SHARD_FILE);
    let mut torn = std::fs::read_to_string(&file).unwrap();
    torn.push_str("{\"run\":10,\"sta");
    std::fs::write(&file, torn).unwrap();
    let e = read_shard(&out).unwrap_err().to_string();
    assert!(e.contains(": line 5: the last line is cut off"), "{e}");
    // An unsharded sweep's journal is not a shard, and a missing path is named.
    let journal = dir.path().join("sweep.journal");
    drop(Journal::create(&journal, &header(None)).unwrap());
    let e = read_shard(&journal).unwrap_err().to_string();
    assert!(
        e.contains(": line 1: this is the journal of an unsharded sweep"),
        "{e}"
    );
    let missing = dir.path().join("part-9");
    let e = read_shard(&missing).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "reading the shard {}: no such file or folder",
            missing.display()
        )
    );
}

/// A sweep reads its robot file once: the runs and the identity use the file as it was when the
/// sweep was planned, even if it is edited before (or while) the runs go, and a sweep planned
/// after the first is dropped reads the file as it is then.
#[test]
fn a_sweep_runs_the_robot_file_as_it_was_planned() {
    use spacearm_sim::overrides::{Override, apply_all};
    use spacearm_sim::source::scenario_tree;
    use spacearm_sim::sweep::{Sweep, run_runs};
    use toml::Value;

    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("arm.urdf");
    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/satellite-7dof.urdf"
    );
    let original = std::fs::read_to_string(shipped).unwrap();
    // Another robot of the same shape: a heavier base.
    let edited = original.replacen("<mass value=\"", "<mass value=\"1", 1);
    assert_ne!(edited, original);
    std::fs::write(&urdf, &original).unwrap();
    let mut base = scenario_tree("spatial-open-loop").unwrap();
    let robot = base.get_mut("robot").unwrap().as_table_mut().unwrap();
    robot.remove("shipped");
    robot.insert("urdf".into(), Value::String(urdf.display().to_string()));
    let set = |key: &str, value: Value| Override {
        key: key.into(),
        value,
    };
    apply_all(
        &mut base,
        &[
            set("sim.duration", Value::Float(0.05)),
            set(
                "metrics.window",
                Value::Array(vec![Value::Float(0.0), Value::Float(0.04)]),
            ),
        ],
    )
    .unwrap();
    let plans: Vec<RunPlan> = [0.04, 0.05]
        .iter()
        .enumerate()
        .map(|(index, &t)| RunPlan {
            index,
            swept: vec![set("sim.duration", Value::Float(t))],
        })
        .collect();
    let keys = vec!["sim.duration".to_string()];
    let sweep = || Sweep::from_plans(base.clone(), "arm", keys.clone(), plans.clone()).unwrap();
    let metrics = |s: &Sweep| -> Vec<Vec<Option<f64>>> {
        run_runs(s, &[0, 1], Some(2), &|_| Ok(()))
            .unwrap()
            .into_iter()
            .map(|r| {
                assert_eq!(r.status, "ok", "{}", r.error);
                r.metrics
            })
            .collect()
    };
    let planned = sweep();
    std::fs::write(&urdf, &edited).unwrap();
    let ran = metrics(&planned);
    let identity = planned.identity().to_string();
    drop(planned);
    // The edited file is another robot: another identity, other metrics.
    let heavier = sweep();
    assert_ne!(heavier.identity(), identity);
    assert_ne!(metrics(&heavier), ran, "the base mass changes the runs");
    drop(heavier);
    // The file as planned gives the planned sweep back, identity and runs.
    std::fs::write(&urdf, &original).unwrap();
    let again = sweep();
    assert_eq!(again.identity(), identity);
    assert_eq!(metrics(&again), ran);
}
