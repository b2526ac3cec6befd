//! The tuning study of the report: the paper's Case 3 gains of NFTSMC-WNN against gains tuned
//! for the same objective, on held-out draws. It runs `examples/tune-case3.toml` (docs/SPEC.md
//! §8: the summed RMSE plus a weighted energy, the mean over 16 draws of
//! `examples/sweep-kappa.toml`'s distributions, CMA-ES) through the tuner with a smaller budget
//! ([`BUDGET`]) so that `reproduce` stays quick, and compares the paper's gains with the best
//! ones found on the example's 32 fresh validation draws.

use anyhow::{Context, Result};
use spacearm_sim::InputError;
use spacearm_sim::numbers::format_number;
use spacearm_sim::overrides::Override;
use spacearm_sim::source::check_tree;
use spacearm_sim::sweep::SweepSpec;
use spacearm_sim::tune::{Dimension, Evaluation, TuneResult, TuneSpec, Tuner};
use std::path::Path;

use crate::compare::TextTable;
use crate::plots::render_svg;
use crate::tune_figures::convergence_figure;

/// The study's tune file, as shipped in `examples/` (one definition for the full tune and the
/// report's smaller one).
pub const TUNE_FILE: &str = include_str!("../../../examples/tune-case3.toml");

/// The example's path, for the commands the report prints.
pub const TUNE_PATH: &str = "examples/tune-case3.toml";

/// The sweep file whose distributions the tune file's draws use, as shipped beside it.
const SWEEP_FILE: &str = include_str!("../../../examples/sweep-kappa.toml");

/// The report's budget in evaluations (the example's is larger; the report keeps `reproduce`
/// quick): the paper's gains and three generations of CMA-ES's default population of 8 for
/// the five keys. Measured in docs/tuning.md.
pub const BUDGET: usize = 25;

/// What the study gave.
#[derive(Clone, Debug)]
pub struct Study {
    /// The tune's result (`tuning/evaluations.csv`, `validation.csv`, `best.toml`).
    pub result: TuneResult,
    /// The tuned keys' bounds and scales, for the gains figure.
    pub dimensions: Vec<Dimension>,
    /// The evaluations the example file asks for.
    pub planned: usize,
    /// The simulated duration of each run (s).
    pub duration: f64,
    /// Wall time of the tune and its validation (s).
    pub wall_time: f64,
}

/// The example tune as a self-contained spec: the sweep file's distributions, seed and `[set]`
/// inline (the same draws and the same scenario tree as the file gives), then `overrides` (the
/// report's `--duration`) and, if given, `budget`.
pub fn spec(overrides: &[Override], budget: Option<usize>) -> Result<TuneSpec> {
    let mut spec =
        TuneSpec::from_toml(TUNE_FILE).map_err(|e| InputError::new(format!("{TUNE_PATH}: {e}")))?;
    let sweep = SweepSpec::from_toml(SWEEP_FILE)
        .map_err(|e| InputError::new(format!("examples/sweep-kappa.toml: {e}")))?;
    spec.sweep = None;
    spec.parameters = sweep.parameters;
    spec.draw_seed = spec.draw_seed.or(Some(sweep.seed));
    for (k, v) in sweep.set {
        spec.set.entry(k).or_insert(v);
    }
    for o in overrides {
        spec.set.insert(o.key.clone(), o.value.clone());
    }
    if let Some(b) = budget {
        spec.budget = b;
    }
    Ok(spec)
}

/// The study's tuner: the example tune with the report's overrides and `budget`.
pub fn tuner(overrides: &[Override], budget: Option<usize>) -> Result<Tuner> {
    Ok(Tuner::new(spec(overrides, budget)?, Path::new(TUNE_PATH))?)
}

/// Runs the study with the report's `--duration` overrides and `budget` on `jobs` threads.
pub fn run(overrides: &[Override], budget: usize, jobs: Option<usize>) -> Result<Study> {
    let planned = spec(&[], None)?.budget;
    let tuner = tuner(overrides, Some(budget))?;
    let tree = tuner.tree_with(&tuner.starting_values())?;
    let duration = check_tree(tree, TUNE_PATH)?.sim().duration;
    let t0 = std::time::Instant::now();
    let result = tuner
        .run(jobs, None, Vec::new(), &|_, _, _| {})
        .context("the tuning study")?;
    Ok(Study {
        dimensions: tuner.dimensions().to_vec(),
        result,
        planned,
        duration,
        wall_time: t0.elapsed().as_secs_f64(),
    })
}

/// The improvement on the held-out draws (percent), if both statistics exist.
pub fn improvement(study: &Study) -> Option<f64> {
    study.result.validation.as_ref()?.improvement()
}

/// What the study shows, in one sentence.
pub fn finding(study: &Study) -> String {
    let r = &study.result;
    let Some(v) = &r.validation else {
        return "Tuning: no evaluation succeeded, so there are no tuned gains to compare.".into();
    };
    let show = |x: &Result<f64, String>| match x {
        Ok(x) => format!("{x:.4}"),
        Err(why) => format!("failed ({why})"),
    };
    format!(
        "Tuning: NFTSMC-WNN's gains tuned by CMA-ES in {} evaluations for Case 3's summed RMSE plus a weighted energy give a {} objective of {} on {} against {} for the paper's gains ({}).",
        r.evaluations.len(),
        r.statistic,
        show(&v.tuned),
        v.seed_note,
        show(&v.start),
        improvement(study).map_or("no improvement to state".into(), |p| format!(
            "{p:.1} % lower"
        ))
    )
}

/// The convergence figure as SVG text.
pub fn convergence_svg(study: &Study) -> Result<String> {
    render_svg(&convergence_figure(&study.result))
}

/// The table: each tuned key's paper and tuned value, then the objective on the tuning draws
/// and on the held-out draws.
pub fn table(study: &Study) -> TextTable {
    let r = &study.result;
    let start = r.evaluations.first();
    let best = r.best();
    let cell = |e: Option<&Evaluation>, k: usize| {
        e.and_then(|e| e.values.get(k))
            .map_or("—".into(), |&v| format_number(v))
    };
    let mut rows: Vec<Vec<String>> = r
        .keys
        .iter()
        .enumerate()
        .map(|(k, key)| vec![format!("`{key}`"), cell(start, k), cell(best, k)])
        .collect();
    let objective = |e: Option<&Evaluation>| {
        e.map_or("—".into(), |e| {
            if e.status == "ok" {
                format_number(e.objective)
            } else {
                format!("failed: {}", e.reason)
            }
        })
    };
    rows.push(vec![
        format!("objective, {} of the {} tuning draws", r.statistic, r.draws),
        objective(start),
        objective(best),
    ]);
    if let Some(v) = &r.validation {
        let show = |x: &Result<f64, String>| match x {
            Ok(x) => format_number(*x),
            Err(why) => format!("failed: {why}"),
        };
        rows.push(vec![
            format!("objective, {} of {}", r.statistic, v.seed_note),
            show(&v.start),
            show(&v.tuned),
        ]);
    }
    TextTable {
        id: "tuning".into(),
        title: format!(
            "Tuning: the paper's Case 3 gains of NFTSMC-WNN against tuned ones ({} evaluations, {} s runs)",
            r.evaluations.len(),
            study.duration
        ),
        note: "Objective: the RMSE summed over the three coordinates plus 1e-3 times the summed energy, over the metric window, for each draw of the nominal model's kappa and the switching gain eps; lower is better. The held-out draws are fresh draws of the same distributions with another seed; the tuned gains are the best evaluation on the tuning draws.".into(),
        header: vec!["key".into(), "paper".into(), "tuned".into()],
        rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With the file's budget, the report's self-contained tune is the example file's tune:
    /// the identity hashes the scenario tree with `[set]`, the keys, objective, optimiser,
    /// budget, seed and every draw's values.
    #[test]
    fn the_report_runs_the_example_files_tune() {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/tune-case3.toml");
        let from_file = Tuner::load(&file).unwrap();
        let ours = tuner(&[], None).unwrap();
        assert_eq!(ours.identity(), from_file.identity());
        assert_eq!(ours.draws_per_evaluation(), 16);
        // A smaller budget changes the identity and nothing else the tune is made of.
        let smaller = tuner(&[], Some(BUDGET)).unwrap();
        assert_ne!(smaller.identity(), from_file.identity());
        assert_eq!(smaller.spec().budget, BUDGET);
        assert_eq!(smaller.starting_values(), from_file.starting_values());
    }

    /// `--duration` reaches the tune's runs (and their metric window).
    #[test]
    fn the_duration_overrides_reach_the_runs() {
        let t = tuner(&crate::duration_overrides(Some(0.4)), Some(2)).unwrap();
        let tree = t.tree_with(&t.starting_values()).unwrap();
        let scenario = check_tree(tree, TUNE_PATH).unwrap();
        assert_eq!(scenario.sim().duration, 0.4);
    }
}
