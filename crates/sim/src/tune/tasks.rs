//! The runs of a tune as tasks: [`Tuner::run_on`] hands each generation's runs (and the
//! validation's) to a [`TaskRunner`] as a [`Batch`] of [`TuneTask`]s, a candidate's gains on
//! one draw each, and gets their [`RunRow`]s back. [`LocalRunner`] runs them on a rayon pool
//! (what [`Tuner::run`] uses); another runner may send them elsewhere, say to a cluster's
//! workers, which rebuild the [`Tuner`] from the same tune file and run their part with
//! [`Tuner::run_tasks`]. Rows cross as the text of the sweeps' rows files
//! ([`crate::sweep::rows`]): [`Tuner::tasks_text`] writes it, [`Tuner::rows_of_texts`] reads it
//! back and checks it is this tune's and these tasks' (docs/SPEC.md §8).
//!
//! A task's row is its journal record: run `e * D + d` for draw `d` of evaluation `e` of `D`
//! draws (validation: `c * V + d`, `c = 0` the starting gains and 1 the tuned ones, of `V`
//! draws), its swept values the gains then the draw's values.

use std::collections::HashMap;
use std::path::Path;

use rayon::prelude::*;
use toml::Value;

use super::{TuneError, Tuner};
use crate::error::InputError;
use crate::metrics::Metric;
use crate::sweep::rows::{RowsHeader, parse_rows, rows_text, value_to_text};
use crate::sweep::{RunPlan, RunRow};

/// Which draws a task runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DrawSet {
    /// The draws every evaluation is assessed on.
    Tuning,
    /// The fresh draws of the validation.
    Validation,
}

/// One run of a tune: a candidate's gains on one draw.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneTask {
    /// Its run number (the module's numbering).
    pub run: usize,
    /// The tuned keys' values, in key order.
    pub values: Vec<f64>,
    /// The draw, an index into the draw set.
    pub draw: usize,
}

/// Rows a batch's run hands on as each finishes (to the journal).
pub type OnRow<'a> = &'a (dyn Fn(&RunRow) -> Result<(), TuneError> + Sync);

/// The runs of one generation (or of the validation) for a [`TaskRunner`].
pub struct Batch<'a> {
    /// Which draws the tasks run on.
    pub set: DrawSet,
    /// The generation (0: the starting gains); the validation's is the number of generations.
    pub generation: usize,
    /// The tasks, in run order.
    pub tasks: &'a [TuneTask],
    /// To be called with each task's row once it has finished (in any order).
    pub on_row: OnRow<'a>,
}

/// Runs batches of tune tasks.
pub trait TaskRunner {
    /// The rows of `batch.tasks`, in task order (any order is put right by run number), each
    /// passed to `batch.on_row` when it is known.
    fn run_batch(&mut self, tuner: &Tuner, batch: Batch<'_>) -> Result<Vec<RunRow>, TuneError>;
}

/// Runs tasks on a rayon pool of its own.
pub struct LocalRunner {
    pool: rayon::ThreadPool,
}

impl LocalRunner {
    /// A pool of `jobs` threads (all cores if `None`).
    pub fn new(jobs: Option<usize>) -> Result<Self, TuneError> {
        Ok(Self {
            pool: rayon::ThreadPoolBuilder::new()
                .num_threads(jobs.unwrap_or(0))
                .build()?,
        })
    }
}

impl TaskRunner for LocalRunner {
    fn run_batch(&mut self, tuner: &Tuner, batch: Batch<'_>) -> Result<Vec<RunRow>, TuneError> {
        self.pool.install(|| {
            batch
                .tasks
                .par_iter()
                .map(|task| {
                    let row = tuner.run_task(batch.set, task);
                    (batch.on_row)(&row)?;
                    Ok(row)
                })
                .collect()
        })
    }
}

impl Tuner {
    fn plans(&self, set: DrawSet) -> &[RunPlan] {
        match set {
            DrawSet::Tuning => &self.draws,
            DrawSet::Validation => &self.validation,
        }
    }

    /// The header of a draw set's rows: the journal's for the tuning draws; for the validation,
    /// the same with its own run count.
    pub fn task_header(&self, set: DrawSet) -> RowsHeader {
        let mut header = self.header();
        if set == DrawSet::Validation {
            header.runs = 2 * self.validation.len();
        }
        header
    }

    /// Runs one task: its row as the journal records it.
    pub fn run_task(&self, set: DrawSet, task: &TuneTask) -> RunRow {
        let plans = self.plans(set);
        let gains = task.values.iter().map(|&x| Value::Float(x));
        let Some(plan) = plans.get(task.draw) else {
            return RunRow {
                run: task.run,
                status: "invalid",
                error: format!("draw {} is not one of the {} draws", task.draw, plans.len()),
                swept: gains.collect(),
                metrics: vec![None; self.n * Metric::ALL.len()],
            };
        };
        let mut row = match self.tree_with(&task.values) {
            Ok(tree) => {
                crate::sweep::run_one(&tree, plan, std::slice::from_ref(&self.label), self.n)
            }
            Err(e) => RunRow {
                run: task.draw,
                status: "invalid",
                error: e.to_string(),
                swept: plan.swept.iter().map(|o| o.value.clone()).collect(),
                metrics: vec![None; self.n * Metric::ALL.len()],
            },
        };
        row.run = task.run;
        row.swept = gains.chain(row.swept).collect();
        row
    }

    /// Runs `tasks` on `jobs` threads (all cores if `None`): their rows, in task order.
    pub fn run_tasks(
        &self, set: DrawSet, tasks: &[TuneTask], jobs: Option<usize>,
    ) -> Result<Vec<RunRow>, TuneError> {
        LocalRunner::new(jobs)?.run_batch(
            self,
            Batch {
                set,
                generation: 0,
                tasks,
                on_row: &|_| Ok(()),
            },
        )
    }

    /// [`Tuner::run_tasks`]'s rows as the text of a rows file (header and rows).
    pub fn tasks_text(
        &self, set: DrawSet, tasks: &[TuneTask], jobs: Option<usize>,
    ) -> Result<String, TuneError> {
        let rows = self.run_tasks(set, tasks, jobs)?;
        Ok(rows_text(&self.task_header(set), &rows))
    }

    /// The rows of `tasks`, in task order, from rows texts ([`Tuner::tasks_text`]'s, any
    /// number and order). A text of another tune or draw set, a row that is no task's or has
    /// other gains, and a task without a row are errors.
    pub fn rows_of_texts(
        &self, set: DrawSet, tasks: &[TuneTask], texts: &[String],
    ) -> Result<Vec<RunRow>, InputError> {
        let header = self.task_header(set);
        let mut rows: HashMap<usize, RunRow> = HashMap::new();
        for (i, text) in texts.iter().enumerate() {
            let name = format!("task rows {}", i + 1);
            let file = parse_rows(text.as_bytes(), Path::new(&name))
                .map_err(|e| InputError::new(e.to_string()))?;
            if file.header != header {
                return Err(InputError::new(format!(
                    "{name}: rows of another tune or draw set (identity {}, {} runs), expected \
                     this tune's {} ({} runs)",
                    file.header.identity, file.header.runs, header.identity, header.runs
                )));
            }
            rows.extend(file.rows.into_iter().map(|r| (r.run, r)));
        }
        tasks
            .iter()
            .map(|task| {
                let row = rows.remove(&task.run).ok_or_else(|| {
                    InputError::new(format!("run {}: no task rows hold it", task.run))
                })?;
                let expected: Vec<String> = task
                    .values
                    .iter()
                    .map(|&x| value_to_text(&Value::Float(x)))
                    .collect();
                let got: Vec<String> = row
                    .swept
                    .iter()
                    .take(expected.len())
                    .map(value_to_text)
                    .collect();
                if got != expected {
                    return Err(InputError::new(format!(
                        "run {}: the rows have the gains [{}], the task [{}]",
                        task.run,
                        got.join(", "),
                        expected.join(", ")
                    )));
                }
                Ok(row)
            })
            .collect()
    }
}
