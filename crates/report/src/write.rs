//! Writing a built [`Report`] into its output directory, atomically: `index.html`, `report.md`,
//! `tables/*.csv` (every table section, plus the claims), `figures/*.svg` (every figure
//! section's SVG text), `cases/<case>/` (each case's result folder as `spacearm run` writes it,
//! with the 3D replay page only for [`crate::REPLAY_CASE`])
//! `sensitivity/<factor>/` (the sweep tables), `tuning/` (the tuning study's files, as
//! `spacearm tune` writes them) and `robustness/` (the robustness study's tables
//! and figures). The only I/O of the report.

use std::path::Path;

use anyhow::{Context, Result};
use spacearm_sim::output::{create_folder, write_dir_atomically, write_results_with};

use crate::build::{Case, Inputs};
use crate::compare::TextTable;
use crate::document::{Report, Section};
use crate::figures::write_figures;
use crate::plots::ImageFormat;
use crate::render;
use spacearm_sim::run::{RunOutcome, ScenarioOutcome};
use spacearm_sim::sweep::{write_sweep, write_sweep_with};

/// Writes `t` as CSV.
pub fn write_csv(t: &TextTable, path: &Path) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
    w.write_record(&t.header)?;
    for r in &t.rows {
        w.write_record(r)?;
    }
    w.flush()?;
    Ok(())
}

/// The case's outcome as its folder holds it: every `every`-th control sample of the runs
/// (a whole multiple of what they recorded), with a `scenario.toml` that says so.
fn thinned(case: &Case, every: u64) -> ScenarioOutcome {
    let own = case.scenario.record_every().max(1);
    let k = usize::try_from(every / own).unwrap_or(1);
    let o = &case.outcome;
    let mut source = case.scenario.source().clone();
    source.record.every = every.max(own);
    // The folder keeps a copy of a robot file its scenario read: the record names the copy.
    if let Some(file) = case.scenario.robot_file() {
        source.robot.urdf = Some(file.copy.clone());
    }
    // The runs' own series are thinned, not copied whole first.
    let runs = o
        .runs
        .iter()
        .map(|r| RunOutcome {
            label: r.label.clone(),
            folder: r.folder.clone(),
            kind: r.kind.clone(),
            series: r.series.every_nth_row(k),
            metrics: r.metrics.clone(),
            task: r.task,
            limits: r.limits,
            stop: r.stop.clone(),
            counters: r.counters,
            wall_time: r.wall_time,
        })
        .collect();
    ScenarioOutcome {
        name: o.name.clone(),
        description: o.description.clone(),
        n: o.n,
        scenario_toml: source
            .to_toml_string()
            .unwrap_or_else(|_| o.scenario_toml.clone()),
        robot_files: o.robot_files.clone(),
        runs,
    }
}

/// Writes `report`, built from `input`, into `out_dir` (replaced as a whole, or left as it was).
pub fn write(report: &Report, input: &Inputs, out_dir: &Path) -> Result<()> {
    write_dir_atomically(out_dir, "index.html", |dir| {
        let tables = dir.join("tables");
        create_folder(&tables)?;
        create_folder(&dir.join("figures"))?;
        for case in input.cases {
            let thinned = thinned(case, input.record_every);
            write_results_with(&thinned, dir.join("cases").join(case.def.name), |d| {
                let plots = d.join("plots");
                create_folder(&plots)?;
                write_figures(&case.outcome, &plots, ImageFormat::Svg)
                    .map_err(|e| format!("{e:#}"))?;
                // The replay of the case's folder, as `spacearm replay` would write it.
                if case.def.name == crate::REPLAY_CASE {
                    let page = crate::replay::replay_outcome(&case.scenario, &thinned)
                        .map_err(|e| format!("{e:#}"))?;
                    std::fs::write(d.join(crate::REPLAY_PAGE), page)?;
                }
                Ok(())
            })?;
        }
        for r in input.sensitivity.unwrap_or_default() {
            write_sweep(&r.sweep, &dir.join("sensitivity").join(r.factor.name))
                .map_err(|e| format!("{e:#}"))?;
        }
        if let Some(study) = input.robustness {
            write_sweep_with(&study.sweep, &dir.join("robustness"), |d| {
                let figures = d.join(crate::sweep_figures::FIGURES_DIR);
                create_folder(&figures)?;
                for f in &study.figures {
                    std::fs::write(figures.join(format!("{}.svg", f.stem)), &f.svg)?;
                }
                Ok(())
            })
            .map_err(|e| format!("{e:#}"))?;
        }
        if let Some(study) = input.tuning {
            spacearm_sim::tune::write_tune(&study.result, &dir.join("tuning"), |d| {
                crate::tune_figures::write_tune_figures(&study.result, &study.dimensions, d)
            })
            .map_err(|e| format!("{e:#}"))?;
        }
        write_csv(&report.claims_table(), &tables.join("claims.csv"))?;
        write_csv(&report.counts_table(), &tables.join("counts.csv"))?;
        for section in &report.sections {
            match section {
                Section::Table(t) => write_csv(t, &tables.join(format!("{}.csv", t.id)))?,
                Section::Figure(f) => std::fs::write(dir.join(&f.file), &f.svg)?,
                _ => {}
            }
        }
        std::fs::write(dir.join("report.md"), render::markdown(report))?;
        std::fs::write(dir.join("index.html"), render::html(report))?;
        Ok(())
    })
    .with_context(|| format!("writing the report to {}", out_dir.display()))
}
