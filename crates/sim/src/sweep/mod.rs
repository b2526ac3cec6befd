//! Sweeps: a sweep file ([`SweepSpec`], in [`plan`]) names a scenario and the keys to vary over a
//! grid or by seeded Monte Carlo draws; [`Sweep`] is it planned and checked, [`run_runs`] runs any
//! of its runs in parallel (recording failures instead of stopping), and [`write_sweep`] writes
//! the tables atomically. [`run_sweep`] does all of it in one call.
//!
//! Output files:
//! - `runs.csv`, `runs.parquet`: one row per run: `run`, `status` (`ok`, `stopped`, `invalid`),
//!   `error`, one column per swept key, then `<label>.<metric><i>` for every controller label
//!   and coordinate of the base scenario;
//! - `summary.csv`: per metric column, over the runs that produced it: count, mean, std, min,
//!   p5, p50, p95, max;
//! - `summary.json`: the same plus the failures with their errors.
//!
//! ## Surviving a kill: the journal
//!
//! The `spacearm sweep` command appends each finished run, as it finishes, to a journal beside
//! the output folder: `DIR.journal` for `--out DIR` ([`Journal`]; the format is in [`rows`]:
//! a header line with the sweep's [identity](Sweep::identity), then one JSON line per run, each
//! synced to disk). After a crash, `kill -9`, Ctrl-C or a reboot, `--resume` checks that the
//! journal is this sweep's (same identity and shard), ignores a record torn by the kill, runs only
//! the runs it lacks, and writes the same files, byte for byte, as an uninterrupted sweep. The
//! journal is removed once the final tables are in place; until then its presence makes a new
//! sweep into the same `DIR` stop and ask for `--resume` (or `--fresh` to discard it).
//!
//! ## Shards
//!
//! A sweep can be split into `N` shards ([`Shard`]: shard `I` holds the runs `k % N == I - 1`).
//! A shard's output folder holds `shard.jsonl`: the same header (with the shard) and records
//! as a journal, sorted by run. [`merge_shards`] checks that shards are of one sweep and hold
//! every run exactly once, and gives the same [`SweepResult`] as the unsharded sweep;
//! [`merge_rows`] does the same for rows held in memory (from [`run_runs`] on other workers).

mod journal;
pub mod plan;
pub mod rows;
pub mod shard;
mod tables;

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;
use toml::{Table, Value};
use twox_hash::XxHash3_128;

use crate::error::InputError;
use crate::metrics::Metric;
use crate::overrides::apply_all;
use crate::pinned::Pin;
use crate::run::run_controller;
use crate::source::{check_tree, scenario_tree};

pub use journal::{Journal, JournalOpened, JournalOptions, OpenError};
pub use plan::{Distribution, Parameter, Range, RunPlan, Scale, SweepMode, SweepSpec};
pub use rows::{
    FileDigest, RecordError, RowsFile, RowsHeader, parse_rows, read_rows, read_shard, rows_text,
    write_shard,
};
pub use shard::{MergeError, Shard, merge_rows, merge_shards};
pub use tables::{
    RunsColumn, RunsValues, SweepWriteError, runs_columns, value_text, write_sweep,
    write_sweep_with,
};

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The sweep file, its scenario or a swept key is invalid (the message names the key).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The worker threads could not be started.
    #[error("starting the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// The per-run callback failed (a journal could not be written, say); the sweep stopped.
    #[error("recording a finished run: {0}")]
    OnDone(Box<dyn std::error::Error + Send + Sync>),
}

/// Called once per finished run, from the worker thread that ran it (for progress bars).
pub type OnRunDone<'a> = &'a (dyn Fn() + Sync);

/// The result of one run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunRow {
    /// Run number.
    pub run: usize,
    /// `ok`, `stopped` (a controller stopped early) or `invalid` (the drawn scenario failed validation).
    pub status: &'static str,
    /// The error, if any.
    pub error: String,
    /// The swept values.
    #[serde(skip)]
    pub swept: Vec<Value>,
    /// One value per metric column (`None`: not available for this run).
    #[serde(skip)]
    pub metrics: Vec<Option<f64>>,
}

/// What separates the controllers' errors in [`RunRow::error`].
const ERROR_SEPARATOR: &str = "; ";

impl RunRow {
    /// Whether the controller `label` failed in this run: the run is `invalid` (nothing ran),
    /// or it `stopped` and its error names `label` (each controller's error reads
    /// `<label>: <why>`; the others of a stopped run may have finished).
    pub fn failed_for(&self, label: &str) -> bool {
        match self.status {
            "ok" => false,
            "stopped" => {
                let prefix = format!("{label}: ");
                self.error
                    .split(ERROR_SEPARATOR)
                    .any(|e| e.starts_with(&prefix))
            }
            _ => true,
        }
    }
}

/// The name of a sweep's metric column: `<label>.<metric><coordinate>`, e.g.
/// `NFTSMC-WNN.rmse0`.
pub fn metric_column(label: &str, metric: Metric, coordinate: usize) -> String {
    format!("{label}.{}{coordinate}", metric.name())
}

/// The controller label, metric and coordinate of a column named by [`metric_column`].
pub fn parse_metric_column(column: &str) -> Option<(&str, Metric, usize)> {
    let (label, rest) = column.rsplit_once('.')?;
    let digits = rest.len() - rest.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (name, coordinate) = rest.split_at(rest.len() - digits);
    Some((label, Metric::from_name(name)?, coordinate.parse().ok()?))
}

/// Statistics of one metric column over the runs that produced it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ColumnSummary {
    /// Column name.
    pub column: String,
    /// Number of runs with a value.
    pub count: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation.
    pub std: Option<f64>,
    /// Minimum.
    pub min: Option<f64>,
    /// 5th percentile.
    pub p5: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 95th percentile.
    pub p95: Option<f64>,
    /// Maximum.
    pub max: Option<f64>,
}

/// How one statistic is read from a [`ColumnSummary`].
pub type ReadStatistic = fn(&ColumnSummary) -> Option<f64>;

/// The statistics of a summary row after its `column` and `count`, in table order, each with how
/// it is read from a [`ColumnSummary`] (`summary.csv` and the Python package's tables).
pub const SUMMARY_STATISTICS: [(&str, ReadStatistic); 7] = [
    ("mean", |c| c.mean),
    ("std", |c| c.std),
    ("min", |c| c.min),
    ("p5", |c| c.p5),
    ("p50", |c| c.p50),
    ("p95", |c| c.p95),
    ("max", |c| c.max),
];

/// A finished sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepResult {
    /// Swept keys, in order.
    pub keys: Vec<String>,
    /// Metric column names.
    pub metric_columns: Vec<String>,
    /// One row per run.
    pub rows: Vec<RunRow>,
    /// Per-column statistics.
    pub summary: Vec<ColumnSummary>,
}

/// Linear-interpolation percentile of sorted data, `p` in `[0, 1]`.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    match sorted.len() {
        0 => None,
        1 => Some(sorted[0]),
        n => {
            let x = p * (n - 1) as f64;
            let i = x.floor() as usize;
            let f = x - i as f64;
            Some(if i + 1 < n {
                sorted[i] * (1.0 - f) + sorted[i + 1] * f
            } else {
                sorted[n - 1]
            })
        }
    }
}

fn summarise(column: &str, values: &mut [f64]) -> ColumnSummary {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let mean = (n > 0).then(|| values.iter().sum::<f64>() / n as f64);
    let std = mean
        .filter(|_| n > 1)
        .map(|m| (values.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64).sqrt());
    ColumnSummary {
        column: column.to_string(),
        count: n,
        mean,
        std,
        min: values.first().copied(),
        p5: percentile(values, 0.05),
        p50: percentile(values, 0.5),
        p95: percentile(values, 0.95),
        max: values.last().copied(),
    }
}

pub(crate) fn run_one(base: &Table, plan: &RunPlan, labels: &[String], n: usize) -> RunRow {
    let swept: Vec<Value> = plan.swept.iter().map(|o| o.value.clone()).collect();
    let empty = vec![None; labels.len() * n * Metric::ALL.len()];
    let mut tree = base.clone();
    let checked = apply_all(&mut tree, &plan.swept)
        .map_err(|e| e.to_string())
        .and_then(|()| check_tree(tree, &format!("run {}", plan.index)).map_err(|e| e.to_string()));
    let scenario = match checked {
        Ok(s) => s,
        Err(error) => {
            return RunRow {
                run: plan.index,
                status: "invalid",
                error,
                swept,
                metrics: empty,
            };
        }
    };
    let mut metrics = empty;
    let mut errors = Vec::new();
    // The run's controllers are separate tasks too: with two threads and an odd number of runs
    // left, the last run's controllers still run side by side (results come back in order).
    let outcomes: Vec<_> = (0..scenario.controllers().len())
        .into_par_iter()
        .map(|c| run_controller(&scenario, c))
        .collect();
    for (entry, outcome) in scenario.controllers().iter().zip(outcomes) {
        if let Some(stop) = &outcome.stop {
            errors.push(format!("{}: {stop}", entry.label));
        }
        let Some(slot) = labels.iter().position(|l| *l == entry.label) else {
            continue;
        };
        for cm in outcome
            .metrics
            .coordinates
            .iter()
            .filter(|cm| cm.coordinate < n)
        {
            for (m, metric) in Metric::ALL.into_iter().enumerate() {
                metrics[(slot * n + cm.coordinate) * Metric::ALL.len() + m] = metric.of(cm);
            }
        }
    }
    RunRow {
        run: plan.index,
        status: if errors.is_empty() { "ok" } else { "stopped" },
        error: errors.join(ERROR_SEPARATOR),
        swept,
        metrics,
    }
}

/// Resolves the sweep's scenario (a preset, or a file relative to the sweep file).
fn base_tree(spec: &SweepSpec, sweep_file: &Path) -> Result<Table, InputError> {
    scenario_beside(&spec.scenario, sweep_file)
}

/// The tree of `scenario` named in `file` (a sweep or tune file): a preset, or a scenario file
/// relative to `file`'s folder (else to the working directory).
pub(crate) fn scenario_beside(scenario: &str, file: &Path) -> Result<Table, InputError> {
    let relative = file.parent().map(|d| d.join(scenario));
    match relative {
        Some(p) if crate::presets::preset(scenario).is_none() && p.exists() => {
            scenario_tree(&p.to_string_lossy())
        }
        _ => scenario_tree(scenario),
    }
}

/// Pins the robot files `paths` names for as long as the pins live ([`crate::pinned`]), within
/// the URDF reader's size limit (a file that cannot be pinned is read as usual, and its run
/// reports why).
pub(crate) fn pin_files<S: AsRef<str>>(paths: &[S]) -> Result<Vec<Pin>, InputError> {
    let limits = spacearm_urdf::ReadLimits::from_env()
        .map_err(|e| InputError::new(format!("robot.urdf: {e}")))?;
    Ok(paths
        .iter()
        .filter_map(|p| Pin::new(Path::new(p.as_ref()), limits.max_bytes))
        .collect())
}

/// Reads a sweep file and resolves its scenario: the spec and the scenario's TOML tree.
pub fn load_sweep(file: &Path) -> Result<(SweepSpec, Table), InputError> {
    let text = crate::source::read_text(file)?;
    let spec = SweepSpec::from_toml(&text).map_err(|e| e.context(file.display().to_string()))?;
    let base = base_tree(&spec, file)?;
    Ok((spec, base))
}

/// Plans and runs a sweep file on `jobs` threads (all cores if `None`).
pub fn run_sweep(
    file: &Path, jobs: Option<usize>, on_done: OnRunDone<'_>,
) -> Result<SweepResult, SweepError> {
    let (spec, base) = load_sweep(file)?;
    run_sweep_spec(&spec, base, jobs, on_done).map_err(|e| match e {
        SweepError::Input(e) => SweepError::Input(e.context(file.display())),
        other => other,
    })
}

/// Runs an in-memory sweep over `base` (a scenario TOML tree, e.g. from
/// [`scenario_tree`]): applies the spec's fixed `[set]` overrides, plans it and runs it on
/// `jobs` threads. `spec.scenario` is used only to name the scenario in messages.
pub fn run_sweep_spec(
    spec: &SweepSpec, base: Table, jobs: Option<usize>, on_done: OnRunDone<'_>,
) -> Result<SweepResult, SweepError> {
    Sweep::new(spec, base)?.run_all(jobs, on_done)
}

/// Runs planned runs over `base`: `keys` names the swept keys, and every plan's `swept`
/// overrides must list exactly those keys in that order (a one-factor-at-a-time study whose
/// levels change two keys together, say `sim.dt` and `sim.control_period`, builds its plans
/// by hand and comes here).
pub fn run_sweep_plans(
    base: &Table, origin: &str, keys: Vec<String>, plan: &[RunPlan], jobs: Option<usize>,
    on_done: OnRunDone<'_>,
) -> Result<SweepResult, SweepError> {
    Sweep::from_plans(base.clone(), origin, keys, plan.to_vec())?.run_all(jobs, on_done)
}

/// A planned, checked sweep: the base scenario tree (with `[set]` applied), the swept keys,
/// every run's plan, the metric columns and the sweep's identity. Running a part of it
/// ([`run_runs`]) and merging the parts ([`merge_rows`]) gives the same result as running it
/// whole.
#[derive(Clone, Debug)]
pub struct Sweep {
    base: Table,
    origin: String,
    keys: Vec<String>,
    plans: Vec<RunPlan>,
    labels: Vec<String>,
    n: usize,
    metric_columns: Vec<String>,
    robot_files: Vec<FileDigest>,
    identity: String,
    /// The robot files, read once for every run and the identity ([`crate::pinned`]).
    _pins: Vec<Pin>,
}

impl Sweep {
    /// Reads, plans and checks a sweep file; errors name the file.
    pub fn load(file: &Path) -> Result<Self, SweepError> {
        let (spec, base) = load_sweep(file)?;
        Self::new(&spec, base).map_err(|e| match e {
            SweepError::Input(e) => SweepError::Input(e.context(file.display())),
            other => other,
        })
    }

    /// Plans and checks `spec` over `base` (its scenario's TOML tree): applies the fixed
    /// `[set]` overrides, then plans every run.
    pub fn new(spec: &SweepSpec, mut base: Table) -> Result<Self, SweepError> {
        apply_all(&mut base, &spec.fixed_overrides())
            .map_err(|e| InputError::new(format!("[set]: {e}")))?;
        let plan = spec.plan()?;
        let keys = spec.parameters.iter().map(|p| p.key.clone()).collect();
        Self::from_plans(base, &spec.scenario, keys, plan)
    }

    /// A sweep of hand-built plans over `base` (see [`run_sweep_plans`]); run `k` is
    /// `plans[k]`. `origin` names the scenario in messages.
    pub fn from_plans(
        base: Table, origin: &str, keys: Vec<String>, plans: Vec<RunPlan>,
    ) -> Result<Self, SweepError> {
        let paths = robot_files(&base, &plans);
        let pins = pin_files(&paths)?;
        let checked = check_tree(base.clone(), origin)?;
        // A key that cannot be applied, or that names no scenario setting (a misspelling such as
        // `nominal.kapa`), is a mistake in the sweep, not a failed run: check them all on the
        // first run's values. A value that breaks a rule only fails its own run.
        if let Some(first) = plans.first() {
            let mut probe = base.clone();
            apply_all(&mut probe, &first.swept)
                .map_err(|e| InputError::new(format!("{origin}: parameters: {e}")))?;
            crate::scenario::Scenario::from_toml_table(probe).map_err(|e| {
                InputError::new(format!(
                    "{origin}: parameters: the swept keys do not fit the scenario ({}): {e}",
                    first
                        .swept
                        .iter()
                        .map(|o| o.key.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
        }
        let labels: Vec<String> = checked
            .controllers()
            .iter()
            .map(|c| c.label.clone())
            .collect();
        let n = checked.n();
        let mut metric_columns = Vec::new();
        for label in &labels {
            for i in 0..n {
                for metric in Metric::ALL {
                    metric_columns.push(metric_column(label, metric, i));
                }
            }
        }
        let robot_files: Vec<FileDigest> = paths.iter().map(|path| FileDigest::of(path)).collect();
        let identity = identity(&base, &keys, &plans, &robot_files);
        Ok(Self {
            base,
            origin: origin.to_string(),
            keys,
            plans,
            labels,
            n,
            metric_columns,
            robot_files,
            identity,
            _pins: pins,
        })
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.plans.len()
    }

    /// Whether the sweep has no run.
    pub fn is_empty(&self) -> bool {
        self.plans.is_empty()
    }

    /// The swept keys, in order.
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// The metric column names, in order.
    pub fn metric_columns(&self) -> &[String] {
        &self.metric_columns
    }

    /// Every run's plan, in order.
    pub fn plans(&self) -> &[RunPlan] {
        &self.plans
    }

    /// The sweep's identity: 32 hex digits of an XXH3-128 hash of the program version, the base
    /// scenario tree with `[set]` applied, the swept keys, every run's swept values (exact
    /// bits) and the content of every robot file the runs read ([`Sweep::robot_files`]). Two
    /// sweeps with the same identity run the same runs; the sweep file's comments, layout and
    /// path do not count.
    pub fn identity(&self) -> &str {
        &self.identity
    }

    /// Every robot file (`robot.urdf`) the sweep's runs read, with its content hash, in the
    /// order the runs first name them.
    pub fn robot_files(&self) -> &[FileDigest] {
        &self.robot_files
    }

    /// The header of this sweep's (or shard's) rows files.
    pub fn header(&self, shard: Option<Shard>) -> RowsHeader {
        RowsHeader {
            format: rows::FORMAT.to_string(),
            identity: self.identity.clone(),
            scenario: self.origin.clone(),
            runs: self.len(),
            keys: self.keys.clone(),
            metric_columns: self.metric_columns.clone(),
            shard,
            robot_files: self.robot_files.clone(),
        }
    }

    /// Builds the sweep's result from rows (any order; one per run is expected).
    pub fn result(&self, mut rows: Vec<RunRow>) -> SweepResult {
        rows.sort_by_key(|r| r.run);
        SweepResult::from_rows(self.keys.clone(), self.metric_columns.clone(), rows)
    }

    fn run_all(
        &self, jobs: Option<usize>, on_done: OnRunDone<'_>,
    ) -> Result<SweepResult, SweepError> {
        let all: Vec<usize> = (0..self.len()).collect();
        let rows = run_runs(self, &all, jobs, &|_| {
            on_done();
            Ok(())
        })?;
        Ok(SweepResult::from_rows(
            self.keys.clone(),
            self.metric_columns.clone(),
            rows,
        ))
    }
}

/// Called once per finished run with its row, from the worker thread that ran it (to journal
/// it, or for progress). An error stops the sweep: runs not yet started are not started.
pub type OnRow<'a> =
    &'a (dyn Fn(&RunRow) -> Result<(), Box<dyn std::error::Error + Send + Sync>> + Sync);

/// Runs the runs `runs` (indices into [`Sweep::plans`]) of `sweep` on `jobs` threads (all cores
/// if `None`), calling `on_done` as each finishes; returns their rows in the order of `runs`.
/// A run's row does not depend on which other runs run with it, nor on the thread count.
pub fn run_runs(
    sweep: &Sweep, runs: &[usize], jobs: Option<usize>, on_done: OnRow<'_>,
) -> Result<Vec<RunRow>, SweepError> {
    if let Some(&k) = runs.iter().find(|&&k| k >= sweep.len()) {
        return Err(InputError::new(format!(
            "run {k} is not in the sweep ({} runs)",
            sweep.len()
        ))
        .into());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()?;
    pool.install(|| {
        runs.par_iter()
            .map(|&k| {
                let row = run_one(&sweep.base, &sweep.plans[k], &sweep.labels, sweep.n);
                on_done(&row).map_err(SweepError::OnDone)?;
                Ok(row)
            })
            .collect()
    })
}

/// Feeds `bytes` to `h`, length first, so that concatenations cannot collide.
fn feed(h: &mut XxHash3_128, bytes: &[u8]) {
    h.write(&(bytes.len() as u64).to_le_bytes());
    h.write(bytes);
}

/// The robot file paths (`robot.urdf`) of the base tree and of every run's tree, each once.
fn robot_files(base: &Table, plans: &[RunPlan]) -> Vec<String> {
    fn urdf(tree: &Table) -> Option<String> {
        tree.get("robot")?
            .as_table()?
            .get("urdf")?
            .as_str()
            .map(str::to_string)
    }
    let mut paths: Vec<String> = urdf(base).into_iter().collect();
    // Only a swept `robot` key can name another file: the other runs read the base's.
    for plan in plans
        .iter()
        .filter(|p| p.swept.iter().any(|o| o.key.starts_with("robot")))
    {
        let mut tree = base.clone();
        if apply_all(&mut tree, &plan.swept).is_ok()
            && let Some(path) = urdf(&tree)
            && !paths.contains(&path)
        {
            paths.push(path);
        }
    }
    paths
}

fn identity(base: &Table, keys: &[String], plans: &[RunPlan], files: &[FileDigest]) -> String {
    let mut h = XxHash3_128::new();
    feed(&mut h, b"spacearm-sweep-identity/2");
    feed(&mut h, env!("CARGO_PKG_VERSION").as_bytes());
    let base_text = toml::to_string(base).unwrap_or_else(|_| format!("{base:?}"));
    feed(&mut h, base_text.as_bytes());
    h.write(&(keys.len() as u64).to_le_bytes());
    for key in keys {
        feed(&mut h, key.as_bytes());
    }
    h.write(&(plans.len() as u64).to_le_bytes());
    for plan in plans {
        h.write(&(plan.index as u64).to_le_bytes());
        h.write(&(plan.swept.len() as u64).to_le_bytes());
        for o in &plan.swept {
            feed(&mut h, o.key.as_bytes());
            feed(&mut h, rows::value_to_text(&o.value).as_bytes());
        }
    }
    h.write(&(files.len() as u64).to_le_bytes());
    for file in files {
        feed(&mut h, file.path.as_bytes());
        feed(&mut h, file.xxh3.as_bytes());
    }
    format!("{:032x}", h.finish_128())
}

impl SweepResult {
    /// A result from its rows (in table order): computes the per-column statistics. The sweep
    /// run whole and the same rows merged from shards give equal results.
    pub fn from_rows(keys: Vec<String>, metric_columns: Vec<String>, rows: Vec<RunRow>) -> Self {
        let summary = metric_columns
            .iter()
            .enumerate()
            .map(|(c, name)| {
                let mut values: Vec<f64> = rows
                    .iter()
                    .filter_map(|r| r.metrics[c])
                    .filter(|v| v.is_finite())
                    .collect();
                summarise(name, &mut values)
            })
            .collect();
        Self {
            keys,
            metric_columns,
            rows,
            summary,
        }
    }

    /// Whether the sweep had runs and every one failed (`stopped` or `invalid`).
    pub fn all_failed(&self) -> bool {
        !self.rows.is_empty() && self.rows.iter().all(|r| r.status != "ok")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overrides::parse_override;

    const SHORT: &str = r#"
scenario = "case3"
mode = "monte_carlo"
runs = 5
seed = 2
[set]
"sim.duration" = 0.02
"metrics.window" = [0.0, 0.02]
[[parameters]]
key = "nominal.kappa"
distribution = { kind = "uniform", low = 0.6, high = 1.0 }
"#;

    fn sweep_of(text: &str, base: &Table) -> Sweep {
        Sweep::new(&SweepSpec::from_toml(text).unwrap(), base.clone()).unwrap()
    }

    #[test]
    fn shards_merge_to_the_whole_sweep() {
        let base = scenario_tree("case3").unwrap();
        let sweep = sweep_of(SHORT, &base);
        let whole = sweep.run_all(Some(1), &|| {}).unwrap();
        assert_eq!(whole.rows.len(), 5);
        let parts: Vec<Vec<RunRow>> = (1..=2)
            .map(|i| {
                let runs: Vec<usize> = Shard::new(i, 2).unwrap().runs(5).collect();
                run_runs(&sweep, &runs, Some(2), &|_| Ok(())).unwrap()
            })
            .collect();
        let merged =
            merge_rows(&sweep.header(None), &[("b", &parts[1]), ("a", &parts[0])]).unwrap();
        assert_eq!(format!("{merged:?}"), format!("{whole:?}"));
        let e = run_runs(&sweep, &[5], None, &|_| Ok(())).unwrap_err();
        assert!(
            e.to_string().contains("run 5 is not in the sweep (5 runs)"),
            "{e}"
        );
        // A failing callback stops the sweep with its error.
        let e = run_runs(&sweep, &[0], Some(1), &|_| Err("disk full".into())).unwrap_err();
        assert!(e.to_string().contains("disk full"), "{e}");
    }

    #[test]
    fn the_identity_follows_the_plan_not_the_text() {
        let base = scenario_tree("case3").unwrap();
        let sweep = sweep_of(SHORT, &base);
        assert_eq!(sweep.identity().len(), 32);
        let commented = sweep_of(&format!("# a comment\n{SHORT}"), &base);
        assert_eq!(commented.identity(), sweep.identity());
        for changed in [
            SHORT.replace("seed = 2", "seed = 3"),
            SHORT.replace("runs = 5", "runs = 6"),
            SHORT.replace("= 0.02\n", "= 0.03\n"),
            SHORT.replace("high = 1.0", "high = 0.9"),
        ] {
            assert_ne!(
                sweep_of(&changed, &base).identity(),
                sweep.identity(),
                "{changed}"
            );
        }
        let mut other = base.clone();
        apply_all(&mut other, &[parse_override("sim.dt=5e-5").unwrap()]).unwrap();
        assert_ne!(sweep_of(SHORT, &other).identity(), sweep.identity());
    }

    #[test]
    fn metric_columns_parse_back_and_failures_name_their_controller() {
        for label in ["NFTSMC", "g2=1.3", "a.b"] {
            for metric in Metric::ALL {
                let name = metric_column(label, metric, 12);
                assert_eq!(parse_metric_column(&name), Some((label, metric, 12)));
            }
        }
        assert_eq!(parse_metric_column("NFTSMC.rmse"), None);
        assert_eq!(parse_metric_column("NFTSMC.nope0"), None);
        let row = |status, error: &str| RunRow {
            run: 0,
            status,
            error: error.into(),
            swept: vec![],
            metrics: vec![],
        };
        let stopped = row(
            "stopped",
            "NFTSMC-WNN: stopped at t = 1 s; NFTSMC-DO: diverged",
        );
        assert!(stopped.failed_for("NFTSMC-WNN") && stopped.failed_for("NFTSMC-DO"));
        assert!(
            !stopped.failed_for("NFTSMC"),
            "a prefix of a label is not the label"
        );
        assert!(row("invalid", "bad").failed_for("NFTSMC"));
        assert!(!row("ok", "").failed_for("NFTSMC"));
    }

    #[test]
    fn percentiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.5), Some(3.0));
        assert_eq!(percentile(&v, 0.0), Some(1.0));
        assert_eq!(percentile(&v, 1.0), Some(5.0));
        assert!((percentile(&v, 0.05).unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(percentile(&[], 0.5), None);
        let mut w = vec![2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let s = summarise("x", &mut w);
        assert_eq!(s.mean, Some(5.0));
        assert!((s.std.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn summaries_sort_their_values_and_need_two_for_a_std() {
        // 1..=5 given out of order: mean 3, sample std sqrt(10 / 4), percentiles on the sorted
        // values (p5 = 1 + 0.05 * 4 * (2 - 1) = 1.2, p95 = 4 + 0.8 * (5 - 4) = 4.8).
        let s = summarise("c", &mut [5.0, 1.0, 4.0, 2.0, 3.0]);
        assert_eq!((s.column.as_str(), s.count), ("c", 5));
        assert_eq!(
            (s.mean, s.min, s.p50, s.max),
            (Some(3.0), Some(1.0), Some(3.0), Some(5.0))
        );
        assert!((s.std.unwrap() - 2.5f64.sqrt()).abs() < 1e-15);
        assert!((s.p5.unwrap() - 1.2).abs() < 1e-15 && (s.p95.unwrap() - 4.8).abs() < 1e-15);
        // One value: every statistic is that value but the std, which needs two.
        let one = summarise("c", &mut [7.0]);
        assert_eq!(one.count, 1);
        assert_eq!(one.std, None);
        for v in [one.mean, one.min, one.p5, one.p50, one.p95, one.max] {
            assert_eq!(v, Some(7.0));
        }
        let none = summarise("c", &mut []);
        assert_eq!(none.count, 0);
        for v in [
            none.mean, none.std, none.min, none.p5, none.p50, none.p95, none.max,
        ] {
            assert_eq!(v, None);
        }
    }

    #[test]
    fn the_std_is_computed_from_deviations_and_stays_accurate_far_from_zero() {
        // 1e8, 1e8 and 1e8 + 1: sample variance 1/3 exactly. The mean 1e8 + 1/3 is rounded (to
        // 2^-26 here); deviations from it keep that error second order, while the algebraically
        // equal sum of v^2 - m^2 multiplies it by 2 n m and gives a variance of about 1.8.
        let s = summarise("c", &mut [1e8, 1e8, 1e8 + 1.0]);
        let std = s.std.unwrap();
        assert!((std - (1.0f64 / 3.0).sqrt()).abs() < 1e-9, "{std}");
    }
}
