//! Result files: layout, contents, atomic replacement, and bit-identical output for the same
//! scenario whatever the thread count.

use arrow_array::Float64Array;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use spacearm_sim::{ScenarioOutcome, presets, run_scenario, write_results};
use spacearm_test_support::folder::{differences, snapshot};
use std::fs;

/// Case 4 (three controllers) shortened to 1.5 s, recorded every 20th sample.
fn short_case4() -> ScenarioOutcome {
    let mut s = presets::case4();
    s.sim.duration = 1.5;
    s.record.every = 20;
    run_scenario(&s.validate().unwrap())
}

#[test]
fn results_have_the_documented_layout_and_contents() {
    let outcome = short_case4();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("case4");
    write_results(&outcome, &dir).unwrap();
    let files = snapshot(&dir);
    let names: Vec<&str> = files.keys().map(String::as_str).collect();
    for label in ["NFTSMC-WNN", "NFTSMC-RBF", "NFTSMC-DO"] {
        for f in ["timeseries.csv", "timeseries.parquet", "metrics.json"] {
            assert!(
                names.contains(&format!("{label}/{f}").as_str()),
                "{names:?}"
            );
        }
    }
    assert!(names.contains(&"summary.csv") && names.contains(&"scenario.toml"));
    // The manifest lists every other file: the ones a later run may replace.
    let manifest = String::from_utf8(files[spacearm_sim::output::MANIFEST].clone()).unwrap();
    assert_eq!(manifest.lines().filter(|l| !l.starts_with('#')).count(), 11);
    assert_eq!(files.len(), 12);
    // Nothing but the result directory is left next to it.
    let siblings: Vec<_> = fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(siblings.len(), 1);

    // The scenario file reads back to the scenario that ran.
    let text = String::from_utf8(files["scenario.toml"].clone()).unwrap();
    let back = spacearm_sim::Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back.sim.duration, 1.5);

    // CSV: header with at least the required columns, one row per recorded sample.
    let run = outcome.run("NFTSMC-DO").unwrap();
    let csv = String::from_utf8(files["NFTSMC-DO/timeseries.csv"].clone()).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in ["t", "q0", "qdot1", "qd2", "e0", "s1", "tau2", "Gamma_hat0"] {
        assert!(header.contains(&c), "{c} missing from {header:?}");
    }
    assert_eq!(lines.count(), run.series.len());
    assert_eq!(run.series.len(), 15_000 / 20 + 1);

    // Parquet: the same columns and values, bit for bit.
    let file = fs::File::open(dir.join("NFTSMC-DO/timeseries.parquet")).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut rows = 0;
    for batch in reader {
        let batch = batch.unwrap();
        for (i, column) in run.series.columns.iter().enumerate() {
            assert_eq!(batch.schema().field(i).name(), &column.name);
            let values = batch
                .column(i)
                .as_any()
                .downcast_ref::<Float64Array>()
                .unwrap();
            for r in 0..batch.num_rows() {
                assert_eq!(
                    values.value(r).to_bits(),
                    column.values[rows + r].to_bits(),
                    "{} row {}",
                    column.name,
                    rows + r
                );
            }
        }
        rows += batch.num_rows();
    }
    assert_eq!(rows, run.series.len());

    // Metrics JSON and summary CSV.
    let json: serde_json::Value =
        serde_json::from_slice(&files["NFTSMC-WNN/metrics.json"]).unwrap();
    assert_eq!(json["status"], "completed");
    assert_eq!(json["controller"], "nftsmc_wnn");
    assert_eq!(json["coordinates"].as_array().unwrap().len(), 3);
    let summary = String::from_utf8(files["summary.csv"].clone()).unwrap();
    assert_eq!(summary.lines().count(), 1 + 3 * 3);
    assert!(summary.starts_with("label,controller,status,coordinate,convergence_time"));
}

#[test]
fn the_same_scenario_gives_identical_bytes_whatever_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let mut trees = Vec::new();
    for (i, threads) in [1usize, 2, 3].into_iter().enumerate() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let outcome = pool.install(short_case4);
        let dir = tmp.path().join(format!("run{i}"));
        write_results(&outcome, &dir).unwrap();
        trees.push(snapshot(&dir));
    }
    assert!(!trees[0].is_empty());
    for t in &trees[1..] {
        let differ = differences(&trees[0], t);
        assert!(differ.is_empty(), "{differ:?} differ between runs");
    }
}

#[test]
fn writing_replaces_a_previous_result_but_never_a_foreign_directory() {
    let outcome = short_case4();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    write_results(&outcome, &dir).unwrap();
    fs::write(dir.join("summary.csv"), "stale").unwrap();
    write_results(&outcome, &dir).unwrap();
    assert_ne!(fs::read(dir.join("summary.csv")).unwrap(), b"stale");
    assert_eq!(
        fs::read_dir(tmp.path()).unwrap().count(),
        1,
        "no temporary leftovers"
    );

    // A directory that is not a result directory is left alone.
    let foreign = tmp.path().join("notes");
    fs::create_dir(&foreign).unwrap();
    fs::write(foreign.join("thesis.tex"), "precious").unwrap();
    let err = write_results(&outcome, &foreign).unwrap_err();
    assert!(err.to_string().contains("refusing"), "{err}");
    assert_eq!(fs::read(foreign.join("thesis.tex")).unwrap(), b"precious");

    // A failure before completion leaves nothing that looks like a result.
    let blocked = tmp.path().join("file-not-dir");
    fs::write(&blocked, "x").unwrap();
    assert!(write_results(&outcome, blocked.join("out")).is_err());
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 3);
}

#[test]
fn a_stopped_run_is_marked_as_stopped_in_its_files() {
    let mut s = presets::open_loop();
    s.sim.duration = 2.0;
    s.sim.bounds = Some(spacearm_sim::scenario::BoundsSpec {
        q: None,
        qdot: Some(0.5.into()),
    });
    let outcome = run_scenario(&s.validate().unwrap());
    assert!(outcome.runs[0].stop.is_some());
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("stopped");
    write_results(&outcome, &dir).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&fs::read(dir.join("open-loop/metrics.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "stopped");
    assert!(json["stop"]["message"].as_str().unwrap().contains("qdot"));
    let summary = fs::read_to_string(dir.join("summary.csv")).unwrap();
    assert!(summary.lines().nth(1).unwrap().contains(",stopped,"));
}

#[test]
fn any_record_batch_is_written_as_zstd_parquet_that_reads_back_the_same() {
    use arrow_array::{ArrayRef, RecordBatch, StringArray, UInt64Array};
    use parquet::basic::Compression;
    use std::sync::Arc;
    let batch = RecordBatch::try_from_iter([
        (
            "label",
            Arc::new(StringArray::from(vec!["a", "b", "c"])) as ArrayRef,
        ),
        (
            "seed",
            Arc::new(UInt64Array::from(vec![1, 2, u64::MAX])) as ArrayRef,
        ),
        (
            "iae",
            Arc::new(Float64Array::from(vec![0.5, -0.0, 1e-300])) as ArrayRef,
        ),
    ])
    .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("runs.parquet");
    spacearm_sim::output::write_record_batch(&batch, &path).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(fs::File::open(&path).unwrap()).unwrap();
    let meta = builder.metadata().clone();
    assert_eq!(meta.file_metadata().created_by(), Some("spacearm"));
    for column in meta.row_group(0).columns() {
        assert!(
            matches!(column.compression(), Compression::ZSTD(_)),
            "{:?}",
            column.compression()
        );
    }
    let read: Vec<RecordBatch> = builder.build().unwrap().map(Result::unwrap).collect();
    assert_eq!(read, [batch]);
}

#[test]
fn results_whose_scenario_is_not_a_scenario_file_are_not_written() {
    // An outcome whose scenario text is empty (what a failed serialisation used to leave, and
    // which reads as the default scenario) or not a scenario would write a result folder that
    // cannot be run again: nothing is written.
    let mut outcome = short_case4();
    let tmp = tempfile::tempdir().unwrap();
    for text in ["", "name = 3\n"] {
        outcome.scenario_toml = text.to_string();
        let dir = tmp.path().join("r");
        let e = write_results(&outcome, &dir).unwrap_err();
        assert!(
            e.to_string().contains("scenario.toml is not a scenario"),
            "{e}"
        );
        assert!(!dir.exists());
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 0);
    }
    // A run records its checked scenario's file, which reads back as the scenario.
    let mut s = presets::case3();
    s.sim.duration = 0.01;
    s.metrics.window = Some([0.0, 0.01]);
    s.description = "two lines\nwith \"quotes\" and a tab\t".into();
    let checked = s.validate().unwrap();
    let outcome = run_scenario(&checked);
    assert_eq!(outcome.scenario_toml, checked.file());
    write_results(&outcome, tmp.path().join("r")).unwrap();
    let text = fs::read_to_string(tmp.path().join("r/scenario.toml")).unwrap();
    assert_eq!(spacearm_sim::Scenario::from_toml_str(&text).unwrap(), s);
}
