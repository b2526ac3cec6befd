//! Gain tuning: a tune file ([`TuneSpec`], in [`spec`]) names a scenario, a controller, the keys
//! to tune with their bounds, an objective and the draws it is evaluated on; [`Tuner`] is it
//! loaded and checked, and [`Tuner::run`] optimises it ([`optimise`]: CMA-ES or Nelder–Mead in
//! the unit cube), evaluating each generation's candidates in parallel and telling the optimiser
//! their values in index order, so the result is the same whatever the thread count. The runs
//! go through one seam, a [`TaskRunner`] ([`tasks`]): a rayon pool by default
//! ([`Tuner::run`]), or any runner given to [`Tuner::run_on`], say one that sends them to a
//! cluster's workers.
//!
//! An evaluation applies the candidate's gains to the scenario (the tuned controller alone), runs
//! it on every draw of the distributions with the sweeps' run function, computes the objective
//! of each draw (a weighted sum of metrics, each summed or maxed over the coordinates) and
//! their statistic (mean, worst or a percentile). Evaluation 0 is the starting gains.
//!
//! ## Failed evaluations: the penalty (docs/SPEC.md §8)
//!
//! A draw fails when its scenario is invalid, its run stops (diverged, out of bounds), a metric
//! of the objective is unavailable or not finite, or its peak torque exceeds `torque_rating`. An
//! evaluation with a failed draw is `failed`, with the first failure as its reason, and its
//! objective is the penalty `W + 10 max(|W|, 1)`, where `W` is the worst objective of the `ok`
//! evaluations up to and including its generation (`1e12` if there is none): every failure
//! ranks below every success told with it, and the run goes on.
//!
//! ## The journal
//!
//! Each finished run of a draw is appended to the sweeps' journal ([`crate::sweep::Journal`],
//! one checksummed JSON record per run, synced): run `e * D + d` is draw `d` of evaluation `e`
//! for `D` draws, its swept values the candidate's gains then the draw's values. A resumed tune
//! replays the optimiser from its seed, takes every evaluation whose runs are all in the
//! journal (checking their gains are the replayed candidate's), runs the rest, and writes the
//! same bytes as an uninterrupted tune.

pub mod optimise;
pub mod spec;
mod tables;
pub mod tasks;

use std::collections::HashMap;
use std::path::Path;

use toml::{Table, Value};
use twox_hash::XxHash3_128;

use crate::error::InputError;
use crate::metrics::Metric;
use crate::overrides::{Override, apply_all, value_at};
use crate::source::check_tree;
use crate::sweep::rows::{FORMAT, FileDigest, RowsHeader, value_to_text};
use crate::sweep::{Journal, RunPlan, RunRow, SweepMode, SweepSpec, load_sweep, metric_column};

pub use optimise::{Cmaes, NelderMead, Optimiser};
pub use spec::{Dimension, OptimiserKind, Reduce, Statistic, Term, TuneSpec};
pub use tables::{TuneResult, Validation, write_tune};
pub use tasks::{Batch, DrawSet, LocalRunner, TaskRunner, TuneTask};

/// `return Err(InputError)` with a formatted message.
macro_rules! reject {
    ($($fmt:tt)*) => {
        return Err(InputError::new(format!($($fmt)*)))
    };
}

/// Why a tune could not finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TuneError {
    /// The tune file, its scenario, sweep or a key is invalid (the message names the key).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The worker threads could not be started.
    #[error("starting the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// A finished run could not be journaled.
    #[error("recording a finished run: {0}")]
    Journal(#[from] crate::sweep::RecordError),
    /// A task runner other than the local one failed (its message).
    #[error("running the tune's tasks: {0}")]
    Tasks(String),
}

/// One evaluation of a candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Its number, from 0 (the starting gains).
    pub index: usize,
    /// Its generation (0: the starting gains).
    pub generation: usize,
    /// The tuned keys' values.
    pub values: Vec<f64>,
    /// The candidate in the unit cube.
    pub unit: Vec<f64>,
    /// `ok` or `failed`.
    pub status: &'static str,
    /// Why it failed (empty if ok).
    pub reason: String,
    /// The objective (the penalty if failed).
    pub objective: f64,
    /// Each draw's objective (`None`: that draw failed).
    pub draws: Vec<Option<f64>>,
}

/// The objective of each draw of a candidate, or why it failed.
pub type DrawResult = Result<f64, String>;

/// A loaded, checked tune.
#[derive(Clone, Debug)]
pub struct Tuner {
    spec: TuneSpec,
    origin: String,
    base: Table,
    label: String,
    n: usize,
    dims: Vec<Dimension>,
    start: Vec<f64>,
    start_values: Vec<f64>,
    terms: Vec<Term>,
    draws: Vec<RunPlan>,
    validation: Vec<RunPlan>,
    drawn_keys: Vec<String>,
    robot_files: Vec<FileDigest>,
    identity: String,
    /// The robot file, read once for every run and the identity ([`crate::pinned`]).
    _pins: Vec<crate::pinned::Pin>,
}

/// Keeps only the controller labelled `label` (exactly, else case-insensitively when unique);
/// returns its label as the scenario spells it.
fn keep_controller(tree: &mut Table, label: &str) -> Result<String, InputError> {
    let Some(Value::Array(items)) = tree.get_mut("controllers") else {
        reject!("controller = \"{label}\": the scenario has no [[controllers]]")
    };
    let label_of = |v: &Value| v.get("label").and_then(Value::as_str).map(str::to_string);
    let labels: Vec<String> = items.iter().filter_map(label_of).collect();
    let folded: Vec<usize> = (0..items.len())
        .filter(|&i| label_of(&items[i]).is_some_and(|l| l.eq_ignore_ascii_case(label)))
        .collect();
    let at = items
        .iter()
        .position(|v| label_of(v).as_deref() == Some(label))
        .or((folded.len() == 1).then(|| folded[0]));
    let Some(at) = at else {
        reject!(
            "controller = \"{label}\": no controller of the scenario is labelled so (labels: {})",
            labels.join(", ")
        )
    };
    let kept = items.swap_remove(at);
    let name = label_of(&kept).unwrap_or_default();
    *items = vec![kept];
    Ok(name)
}

fn feed(h: &mut XxHash3_128, bytes: &[u8]) {
    h.write(&(bytes.len() as u64).to_le_bytes());
    h.write(bytes);
}

fn plans_text(plans: &[RunPlan]) -> String {
    plans
        .iter()
        .map(|p| {
            p.swept
                .iter()
                .map(|o| format!("{}={}", o.key, value_to_text(&o.value)))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join(";")
}

impl Tuner {
    /// Reads and checks a tune file: its scenario, sweep file, keys and draws. Errors name the
    /// file and the key.
    pub fn load(file: &Path) -> Result<Self, InputError> {
        let text = crate::source::read_text(file)?;
        let spec = TuneSpec::from_toml(&text).map_err(|e| e.context(file.display()))?;
        Self::new(spec, file).map_err(|e| e.context(file.display()))
    }

    /// Checks `spec`, whose relative paths are relative to `file`'s folder.
    pub fn new(spec: TuneSpec, file: &Path) -> Result<Self, InputError> {
        let (sweep, sweep_base) = match &spec.sweep {
            Some(name) => {
                let path = file.parent().map_or_else(|| name.into(), |d| d.join(name));
                let (s, b) = load_sweep(&path).map_err(|e| e.context(format!("sweep = {name}")))?;
                (Some(s), Some(b))
            }
            None => (None, None),
        };
        let (origin, mut base) = match (&spec.scenario, sweep_base) {
            (Some(s), _) => (s.clone(), crate::sweep::scenario_beside(s, file)?),
            (None, Some(b)) => (
                sweep
                    .as_ref()
                    .map(|s| s.scenario.clone())
                    .unwrap_or_default(),
                b,
            ),
            (None, None) => reject!(
                "scenario: expected a preset or scenario file (or a sweep file that names one)"
            ),
        };
        if let Some(s) = &sweep {
            apply_all(&mut base, &s.fixed_overrides())
                .map_err(|e| InputError::new(format!("the sweep file's [set]: {e}")))?;
        }
        let set: Vec<Override> = spec
            .set
            .iter()
            .map(|(k, v)| Override {
                key: k.clone(),
                value: v.clone(),
            })
            .collect();
        apply_all(&mut base, &set).map_err(|e| InputError::new(format!("[set]: {e}")))?;
        let label = keep_controller(&mut base, &spec.controller)?;
        let robot_paths: Vec<String> = base
            .get("robot")
            .and_then(|r| r.get("urdf"))
            .and_then(Value::as_str)
            .map(str::to_string)
            .into_iter()
            .collect();
        let pins = crate::sweep::pin_files(&robot_paths)?;
        let checked = check_tree(base.clone(), &origin)?;
        let n = checked.n();
        let full: Table = toml::from_str(checked.file())
            .map_err(|e| InputError::new(format!("{origin}: reading the scenario back: {e}")))?;
        let dims: Vec<Dimension> = spec.keys.iter().map(Dimension::from).collect();
        let mut start = Vec::with_capacity(dims.len());
        let mut start_values = Vec::with_capacity(dims.len());
        for (i, (k, d)) in spec.keys.iter().zip(&dims).enumerate() {
            let at = format!("keys[{i}] `{}`", k.key);
            let mut probe = base.clone();
            apply_all(&mut probe, &[float(&k.key, d.low)])
                .and_then(|()| crate::scenario::Scenario::from_toml_table(probe).map(|_| ()))
                .map_err(|e| {
                    InputError::new(format!("{at}: the key does not fit the scenario: {e}"))
                })?;
            let value = match k.start {
                Some(s) => s,
                None => match value_at(&full, &k.key)? {
                    Some(Value::Float(v)) => v,
                    Some(Value::Integer(v)) => v as f64,
                    other => reject!(
                        "{at}: the scenario has {} there, not one number: give `start = VALUE`",
                        other.map_or("no value".to_string(), |v| format!("`{v}`"))
                    ),
                },
            };
            if !(d.low..=d.high).contains(&value) {
                reject!(
                    "{at}: the scenario's value {value} is outside [low, high] = [{}, {}]: widen \
                     the bounds or give `start`",
                    d.low,
                    d.high
                )
            }
            start.push(d.unit(value));
            start_values.push(value);
        }
        let mut tuned = base.clone();
        apply_all(&mut tuned, &gains(&dims, &start_values))?;
        check_tree(tuned, &format!("{origin} with the starting gains"))?;
        let (parameters, default_seed) = match &sweep {
            Some(s) => (s.parameters.clone(), s.seed),
            None => (spec.parameters.clone(), 0),
        };
        let draw_seed = spec.draw_seed.unwrap_or(default_seed);
        let validation_seed = spec.validation_seed.unwrap_or(draw_seed.wrapping_add(1));
        if spec.validation_draws > 0 && validation_seed == draw_seed {
            reject!(
                "validation_seed = {validation_seed}: expected a seed other than the draws' \
                 ({draw_seed}): validation draws are fresh"
            )
        }
        let plan = |runs: usize, seed: u64| -> Result<Vec<RunPlan>, InputError> {
            if parameters.is_empty() {
                return Ok(vec![RunPlan {
                    index: 0,
                    swept: vec![],
                }]);
            }
            let s = SweepSpec {
                scenario: origin.clone(),
                mode: SweepMode::MonteCarlo,
                runs: Some(runs.max(1)),
                seed,
                set: Table::new(),
                parameters: parameters.clone(),
            };
            s.plan()
        };
        let draws = plan(spec.draws, draw_seed)?;
        let validation = if spec.validation_draws > 0 || parameters.is_empty() {
            plan(spec.validation_draws, validation_seed)?
        } else {
            Vec::new()
        };
        let drawn_keys: Vec<String> = parameters.iter().map(|p| p.key.clone()).collect();
        if let Some(first) = draws.first().filter(|p| !p.swept.is_empty()) {
            let mut probe = base.clone();
            apply_all(&mut probe, &first.swept)
                .and_then(|()| crate::scenario::Scenario::from_toml_table(probe).map(|_| ()))
                .map_err(|e| {
                    InputError::new(format!(
                        "parameters: the drawn keys do not fit the scenario: {e}"
                    ))
                })?;
            // A tuned key that a drawn key also sets would be overwritten by the draw.
            for (i, (k, d)) in spec.keys.iter().zip(&dims).enumerate() {
                let (mut a, mut b) = (base.clone(), base.clone());
                let mid = float(&k.key, d.value(0.5));
                apply_all(&mut a, std::slice::from_ref(&mid))?;
                apply_all(&mut a, &first.swept)?;
                apply_all(&mut b, &first.swept)?;
                apply_all(&mut b, &[mid])?;
                if a != b {
                    reject!(
                        "keys[{i}] `{}`: the draws' distributions set this key too (parameters: \
                         {}); tune it or draw it, not both",
                        k.key,
                        drawn_keys.join(", ")
                    )
                }
            }
        }
        let robot_files: Vec<FileDigest> = robot_paths.iter().map(|p| FileDigest::of(p)).collect();
        let terms = spec.terms();
        let mut h = XxHash3_128::new();
        feed(&mut h, b"spacearm-tune-identity/1");
        feed(&mut h, env!("CARGO_PKG_VERSION").as_bytes());
        feed(
            &mut h,
            toml::to_string(&base).unwrap_or_default().as_bytes(),
        );
        for part in [
            format!("{dims:?}"),
            format!("{start_values:?}"),
            format!("{terms:?}"),
            format!("{:?}", spec.statistic()),
            format!(
                "{:?} {} {} {:?} {:?} {:?}",
                spec.optimiser,
                spec.budget,
                spec.seed,
                spec.population,
                spec.sigma,
                spec.torque_rating
            ),
            plans_text(&draws),
            plans_text(&validation),
            format!("{robot_files:?}"),
        ] {
            feed(&mut h, part.as_bytes());
        }
        let identity = format!("{:032x}", h.finish_128());
        Ok(Self {
            spec,
            origin,
            base,
            label,
            n,
            dims,
            start,
            start_values,
            terms,
            draws,
            validation,
            drawn_keys,
            robot_files,
            identity,
            _pins: pins,
        })
    }

    /// The tune file as read.
    pub fn spec(&self) -> &TuneSpec {
        &self.spec
    }

    /// The tuned keys.
    pub fn dimensions(&self) -> &[Dimension] {
        &self.dims
    }

    /// The objective's terms.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// The tuned controller's label.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The starting gains, in key order (exactly as the file or the scenario gives them).
    pub fn starting_values(&self) -> Vec<f64> {
        self.start_values.clone()
    }

    /// The key values of a point of the unit cube.
    pub fn values(&self, unit: &[f64]) -> Vec<f64> {
        self.dims
            .iter()
            .zip(unit)
            .map(|(d, &u)| d.value(u))
            .collect()
    }

    /// The number of runs per evaluation (1 for the scenario itself).
    pub fn draws_per_evaluation(&self) -> usize {
        self.draws.len()
    }

    /// The tune's identity: 32 hex digits of an XXH3-128 hash of the program version, the
    /// scenario tree (with `[set]`, the tuned controller alone), the keys, start, objective,
    /// optimiser settings, budget, seed, every draw's values and the robot file's content.
    pub fn identity(&self) -> &str {
        &self.identity
    }

    /// The header of this tune's journal.
    pub fn header(&self) -> RowsHeader {
        let mut metric_columns = Vec::new();
        for i in 0..self.n {
            for metric in Metric::ALL {
                metric_columns.push(metric_column(&self.label, metric, i));
            }
        }
        RowsHeader {
            format: FORMAT.to_string(),
            identity: self.identity.clone(),
            scenario: self.origin.clone(),
            runs: self.spec.budget * self.draws.len(),
            keys: self
                .dims
                .iter()
                .map(|d| d.key.clone())
                .chain(self.drawn_keys.iter().cloned())
                .collect(),
            metric_columns,
            shard: None,
            robot_files: self.robot_files.clone(),
        }
    }

    /// The scenario tree with `values` for the tuned keys (the tuned controller alone).
    pub fn tree_with(&self, values: &[f64]) -> Result<Table, InputError> {
        let mut tree = self.base.clone();
        apply_all(&mut tree, &gains(&self.dims, values))?;
        Ok(tree)
    }

    /// One draw's objective from its run's row.
    fn draw_objective(&self, row: &RunRow) -> DrawResult {
        if row.status != "ok" {
            return Err(format!("{}: {}", row.status, row.error));
        }
        let per = Metric::ALL.len();
        let at = |metric: Metric, i: usize| {
            let m = Metric::ALL.iter().position(|&x| x == metric).unwrap_or(0);
            row.metrics.get(i * per + m).copied().flatten()
        };
        if let Some(rating) = self.spec.torque_rating {
            for i in 0..self.n {
                let peak = at(Metric::PeakTorque, i).unwrap_or(f64::NAN);
                if peak.is_nan() || peak > rating {
                    return Err(format!(
                        "peak torque {peak} N·m on coordinate {i} exceeds torque_rating = {rating}"
                    ));
                }
            }
        }
        let mut total = 0.0;
        for term in &self.terms {
            let mut reduced: Option<f64> = None;
            for i in 0..self.n {
                let v = at(term.metric, i)
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "{} of coordinate {i} is not available or not finite",
                            term.metric.name()
                        )
                    })?;
                reduced = Some(match (reduced, term.reduce) {
                    (None, _) => v,
                    (Some(r), Reduce::Sum) => r + v,
                    (Some(r), Reduce::Max) => r.max(v),
                });
            }
            total += term.weight * reduced.unwrap_or(0.0);
        }
        if total.is_finite() {
            Ok(total)
        } else {
            Err(format!("the objective is {total}"))
        }
    }

    /// A candidate's draw objectives and their statistic (or why it failed).
    fn assess(&self, rows: &[RunRow]) -> (Vec<Option<f64>>, Result<f64, String>) {
        let results: Vec<DrawResult> = rows.iter().map(|r| self.draw_objective(r)).collect();
        let draws: Vec<Option<f64>> = results.iter().map(|r| r.as_ref().ok().copied()).collect();
        if let Some((d, Err(why))) = results.iter().enumerate().find(|(_, r)| r.is_err()) {
            let reason = if rows.len() > 1 {
                format!("draw {d}: {why}")
            } else {
                why.clone()
            };
            return (draws, Err(reason));
        }
        let values: Vec<f64> = draws.iter().flatten().copied().collect();
        let stat = self.spec.statistic().of(&values).unwrap_or(f64::NAN);
        (draws, Ok(stat))
    }

    fn optimiser(&self) -> Box<dyn Optimiser> {
        match self.spec.optimiser {
            OptimiserKind::Cmaes => Box::new(Cmaes::new(
                &self.start,
                self.spec.sigma.unwrap_or(0.25),
                self.spec
                    .population
                    .unwrap_or_else(|| Cmaes::default_population(self.dims.len())),
                self.spec.seed,
            )),
            OptimiserKind::NelderMead => Box::new(NelderMead::new(
                &self.start,
                self.spec.sigma.unwrap_or(0.25),
                self.spec.seed,
            )),
        }
    }

    /// Runs the tune on `jobs` threads (all cores if `None`). `journal`: appends every finished
    /// run, and `done` holds the runs a resumed journal already has. `on_generation(evaluations
    /// so far, budget, best so far)` is called after each generation.
    pub fn run(
        &self, jobs: Option<usize>, journal: Option<&Journal>, done: Vec<RunRow>,
        on_generation: &dyn Fn(usize, usize, f64),
    ) -> Result<TuneResult, TuneError> {
        self.run_on(&mut LocalRunner::new(jobs)?, journal, done, on_generation)
    }

    /// [`Tuner::run`] with the runs made by `runner` ([`tasks`]): the same result, whoever
    /// runs them and in whatever order, since the optimiser is told in evaluation order.
    pub fn run_on(
        &self, runner: &mut dyn TaskRunner, journal: Option<&Journal>, done: Vec<RunRow>,
        on_generation: &dyn Fn(usize, usize, f64),
    ) -> Result<TuneResult, TuneError> {
        let per = self.draws.len();
        let mut held: HashMap<usize, RunRow> = done.into_iter().map(|r| (r.run, r)).collect();
        let mut optimiser = self.optimiser();
        let mut evaluations: Vec<Evaluation> = Vec::new();
        let mut generation = 0;
        let budget = self.spec.budget;
        while evaluations.len() < budget {
            let asked = if generation == 0 {
                vec![self.start.clone()]
            } else {
                optimiser.ask()
            };
            let first = evaluations.len();
            let units: Vec<Vec<f64>> = asked.into_iter().take(budget - first).collect();
            let values: Vec<Vec<f64>> = if generation == 0 {
                vec![self.start_values.clone()]
            } else {
                units.iter().map(|u| self.values(u)).collect()
            };
            // Evaluations whose every run is journaled come from the journal.
            let mut rows: Vec<Option<Vec<RunRow>>> = Vec::with_capacity(units.len());
            for (c, v) in values.iter().enumerate() {
                let e = first + c;
                let found: Option<Vec<RunRow>> =
                    (0..per).map(|d| held.remove(&(e * per + d))).collect();
                if let Some(found) = &found {
                    let expected: Vec<String> =
                        v.iter().map(|&x| value_to_text(&Value::Float(x))).collect();
                    for row in found {
                        let got: Vec<String> =
                            row.swept.iter().take(v.len()).map(value_to_text).collect();
                        if got != expected {
                            return Err(InputError::new(format!(
                                "the journal's run {} has the gains [{}], but the tune replays \
                                 [{}] for evaluation {e}: it is not this tune's; rerun with \
                                 --fresh",
                                row.run,
                                got.join(", "),
                                expected.join(", ")
                            ))
                            .into());
                        }
                    }
                }
                rows.push(found);
            }
            let todo: Vec<usize> = (0..units.len()).filter(|&c| rows[c].is_none()).collect();
            let tasks: Vec<TuneTask> = todo
                .iter()
                .flat_map(|&c| {
                    let values = &values[c];
                    (0..per).map(move |d| TuneTask {
                        run: (first + c) * per + d,
                        values: values.clone(),
                        draw: d,
                    })
                })
                .collect();
            let on_row = |row: &RunRow| -> Result<(), TuneError> {
                if let Some(journal) = journal {
                    journal.append(row)?;
                }
                Ok(())
            };
            let ran = self.batch(
                runner,
                Batch {
                    set: DrawSet::Tuning,
                    generation,
                    tasks: &tasks,
                    on_row: &on_row,
                },
            )?;
            for (c, r) in todo.into_iter().zip(ran.chunks(per.max(1))) {
                rows[c] = Some(r.to_vec());
            }
            let assessed: Vec<_> = rows
                .iter()
                .map(|r| self.assess(r.as_deref().unwrap_or(&[])))
                .collect();
            let worst = evaluations
                .iter()
                .filter(|e| e.status == "ok")
                .map(|e| e.objective)
                .chain(
                    assessed
                        .iter()
                        .filter_map(|(_, r)| r.as_ref().ok().copied()),
                )
                .reduce(f64::max);
            let penalty = worst.map_or(1e12, |w| w + 10.0 * w.abs().max(1.0));
            let mut told = Vec::with_capacity(units.len());
            for (c, (draws, result)) in assessed.into_iter().enumerate() {
                let (status, reason, objective) = match result {
                    Ok(v) => ("ok", String::new(), v),
                    Err(why) => ("failed", why, penalty),
                };
                told.push(objective);
                evaluations.push(Evaluation {
                    index: first + c,
                    generation,
                    values: values[c].clone(),
                    unit: units[c].clone(),
                    status,
                    reason,
                    objective,
                    draws,
                });
            }
            if generation > 0 && evaluations.len() < budget {
                optimiser.tell(&told);
            }
            let best = evaluations
                .iter()
                .filter(|e| e.status == "ok")
                .map(|e| e.objective)
                .reduce(f64::min)
                .unwrap_or(f64::NAN);
            on_generation(evaluations.len(), budget, best);
            generation += 1;
        }
        let validation = self.validate(runner, generation, &evaluations)?;
        Ok(TuneResult::new(self, evaluations, validation))
    }

    /// Runs a batch on `runner`: its rows in task order, by run number, one per task.
    fn batch(
        &self, runner: &mut dyn TaskRunner, batch: Batch<'_>,
    ) -> Result<Vec<RunRow>, TuneError> {
        let tasks = batch.tasks;
        if tasks.is_empty() {
            return Ok(Vec::new());
        }
        let mut by_run: HashMap<usize, RunRow> = runner
            .run_batch(self, batch)?
            .into_iter()
            .map(|r| (r.run, r))
            .collect();
        tasks
            .iter()
            .map(|t| {
                by_run.remove(&t.run).ok_or_else(|| {
                    TuneError::Tasks(format!("the task runner gave no row for run {}", t.run))
                })
            })
            .collect()
    }

    /// The starting and the best gains on the validation draws.
    fn validate(
        &self, runner: &mut dyn TaskRunner, generation: usize, evaluations: &[Evaluation],
    ) -> Result<Option<Validation>, TuneError> {
        let Some(best) = tables::best_of(evaluations) else {
            return Ok(None);
        };
        if self.validation.is_empty() {
            return Ok(None);
        }
        let per = self.validation.len();
        let tasks: Vec<TuneTask> = [self.starting_values(), best.values.clone()]
            .into_iter()
            .enumerate()
            .flat_map(|(c, values)| {
                (0..per).map(move |d| TuneTask {
                    run: c * per + d,
                    values: values.clone(),
                    draw: d,
                })
            })
            .collect();
        let rows = self.batch(
            runner,
            Batch {
                set: DrawSet::Validation,
                generation,
                tasks: &tasks,
                on_row: &|_| Ok(()),
            },
        )?;
        let (start, tuned) = (self.assess(&rows[..per]), self.assess(&rows[per..]));
        Ok(Some(Validation {
            seed_note: if self.drawn_keys.is_empty() {
                "the scenario itself (no distributions to draw from)".into()
            } else {
                format!("{} fresh draws", self.validation.len())
            },
            start_draws: start.0,
            tuned_draws: tuned.0,
            start: start.1,
            tuned: tuned.1,
        }))
    }
}

fn float(key: &str, v: f64) -> Override {
    Override {
        key: key.to_string(),
        value: Value::Float(v),
    }
}

fn gains(dims: &[Dimension], values: &[f64]) -> Vec<Override> {
    dims.iter()
        .zip(values)
        .map(|(d, &v)| float(&d.key, v))
        .collect()
}
