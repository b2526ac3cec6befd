//! A finished tune's files: `evaluations.csv` and `.parquet` (every evaluation), `best.toml`
//! (the scenario with the best gains, runnable as is), `validation.csv` and `summary.md`.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};

use super::{Evaluation, Tuner};
use crate::numbers::format_number;
use crate::output::OutputError;

type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// The tuned gains against the starting ones on the validation draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// What the draws are (`32 fresh draws`).
    pub seed_note: String,
    /// The starting gains' objective per draw (`None`: failed).
    pub start_draws: Vec<Option<f64>>,
    /// The tuned gains' objective per draw.
    pub tuned_draws: Vec<Option<f64>>,
    /// The starting gains' statistic, or why it failed.
    pub start: Result<f64, String>,
    /// The tuned gains'.
    pub tuned: Result<f64, String>,
}

impl Validation {
    /// The improvement of the tuned gains over the starting ones, in percent (docs/SPEC.md §5).
    pub fn improvement(&self) -> Option<f64> {
        crate::metrics::improvement(self.tuned.clone().ok(), self.start.clone().ok())
    }
}

/// A finished tune.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneResult {
    /// The tuned keys.
    pub keys: Vec<String>,
    /// The controller label.
    pub label: String,
    /// The optimiser's name.
    pub optimiser: &'static str,
    /// The statistic over the draws, as written.
    pub statistic: String,
    /// The number of draws per evaluation.
    pub draws: usize,
    /// Every evaluation, in order.
    pub evaluations: Vec<Evaluation>,
    /// The best `ok` evaluation's index (first of equals), if any succeeded.
    pub best: Option<usize>,
    /// The scenario with the best gains, as TOML (`None` if none succeeded).
    pub best_toml: Option<String>,
    /// The validation, if the tune has validation draws and an evaluation succeeded.
    pub validation: Option<Validation>,
}

/// The best `ok` evaluation (the first of equals).
pub(super) fn best_of(evaluations: &[Evaluation]) -> Option<&Evaluation> {
    evaluations
        .iter()
        .filter(|e| e.status == "ok")
        .min_by(|a, b| {
            a.objective
                .total_cmp(&b.objective)
                .then(a.index.cmp(&b.index))
        })
}

impl TuneResult {
    pub(super) fn new(
        tuner: &Tuner, evaluations: Vec<Evaluation>, validation: Option<Validation>,
    ) -> Self {
        let best = best_of(&evaluations).map(|e| e.index);
        let best_toml = best.and_then(|b| {
            let tree = tuner.tree_with(&evaluations[b].values).ok()?;
            let mut text = format!(
                "# spacearm tune: the scenario `{}` with the best gains found for `{}` \
                 (evaluation {b}, objective {}).\n# Run it with: spacearm run best.toml --out DIR\n\n",
                tuner.origin,
                tuner.label,
                format_number(evaluations[b].objective)
            );
            text.push_str(&toml::to_string(&tree).ok()?);
            Some(text)
        });
        Self {
            keys: tuner.dims.iter().map(|d| d.key.clone()).collect(),
            label: tuner.label.clone(),
            optimiser: tuner.spec.optimiser.name(),
            statistic: tuner.spec.statistic.clone(),
            draws: tuner.draws.len(),
            evaluations,
            best,
            best_toml,
            validation,
        }
    }

    /// The best evaluation, if any succeeded.
    pub fn best(&self) -> Option<&Evaluation> {
        self.best.map(|b| &self.evaluations[b])
    }

    /// The column names of `evaluations.csv`.
    pub fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = ["evaluation", "generation", "status", "objective", "best"]
            .map(String::from)
            .to_vec();
        c.extend(self.keys.iter().cloned());
        c.extend((0..self.draws).map(|d| format!("draw{d}")));
        c.push("reason".into());
        c
    }

    /// Best so far after each evaluation (`None` until one succeeded).
    pub fn best_so_far(&self) -> Vec<Option<f64>> {
        let mut best: Option<f64> = None;
        self.evaluations
            .iter()
            .map(|e| {
                if e.status == "ok" {
                    best = Some(best.map_or(e.objective, |b| b.min(e.objective)));
                }
                best
            })
            .collect()
    }

    /// `evaluations.csv` as text.
    pub fn evaluations_csv(&self) -> Result<String, BoxError> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(self.columns())?;
        for (e, best) in self.evaluations.iter().zip(self.best_so_far()) {
            let mut r: Vec<String> = vec![
                e.index.to_string(),
                e.generation.to_string(),
                e.status.to_string(),
                format_number(e.objective),
                best.map(format_number).unwrap_or_default(),
            ];
            r.extend(e.values.iter().map(|&v| format_number(v)));
            r.extend(
                e.draws
                    .iter()
                    .map(|d| d.map(format_number).unwrap_or_default()),
            );
            r.push(e.reason.clone());
            w.write_record(&r)?;
        }
        Ok(String::from_utf8(w.into_inner()?)?)
    }

    fn evaluations_batch(&self) -> Result<RecordBatch, BoxError> {
        let ev = &self.evaluations;
        let mut fields = vec![
            Field::new("evaluation", DataType::UInt64, false),
            Field::new("generation", DataType::UInt64, false),
            Field::new("status", DataType::Utf8, false),
            Field::new("objective", DataType::Float64, false),
            Field::new("best", DataType::Float64, true),
        ];
        let mut columns: Vec<ArrayRef> = vec![
            Arc::new(UInt64Array::from_iter_values(
                ev.iter().map(|e| e.index as u64),
            )),
            Arc::new(UInt64Array::from_iter_values(
                ev.iter().map(|e| e.generation as u64),
            )),
            Arc::new(StringArray::from_iter_values(ev.iter().map(|e| e.status))),
            Arc::new(Float64Array::from_iter_values(
                ev.iter().map(|e| e.objective),
            )),
            Arc::new(Float64Array::from(self.best_so_far())),
        ];
        for (k, key) in self.keys.iter().enumerate() {
            fields.push(Field::new(key, DataType::Float64, false));
            columns.push(Arc::new(Float64Array::from_iter_values(
                ev.iter().map(|e| e.values[k]),
            )));
        }
        for d in 0..self.draws {
            fields.push(Field::new(format!("draw{d}"), DataType::Float64, true));
            columns.push(Arc::new(Float64Array::from(
                ev.iter()
                    .map(|e| e.draws.get(d).copied().flatten())
                    .collect::<Vec<_>>(),
            )));
        }
        fields.push(Field::new("reason", DataType::Utf8, false));
        columns.push(Arc::new(StringArray::from_iter_values(
            ev.iter().map(|e| e.reason.as_str()),
        )));
        Ok(RecordBatch::try_new(
            Arc::new(Schema::new(fields)),
            columns,
        )?)
    }

    /// `validation.csv` as text: per validation draw, the starting and the tuned gains'
    /// objectives (empty: that draw failed), then the statistic.
    pub fn validation_csv(&self) -> Option<String> {
        let v = self.validation.as_ref()?;
        let cell = |x: Option<f64>| x.map(format_number).unwrap_or_default();
        let mut text = String::from("draw,start,tuned\n");
        for (d, (a, b)) in v.start_draws.iter().zip(&v.tuned_draws).enumerate() {
            let _ = writeln!(text, "{d},{},{}", cell(*a), cell(*b));
        }
        let _ = writeln!(
            text,
            "{},{},{}",
            self.statistic,
            cell(v.start.clone().ok()),
            cell(v.tuned.clone().ok())
        );
        Some(text)
    }

    /// `summary.md` as text: the best gains against the starting ones, and the validation.
    pub fn summary_md(&self) -> String {
        let mut s = format!(
            "# Tuning `{}` ({}, {} evaluations, {} of {} draw(s))\n\n",
            self.label,
            self.optimiser,
            self.evaluations.len(),
            self.statistic,
            self.draws
        );
        let failed = self.evaluations.iter().filter(|e| e.status != "ok").count();
        let _ = writeln!(s, "Failed evaluations: {failed}.\n");
        let Some(best) = self.best() else {
            s.push_str("No evaluation succeeded: there are no tuned gains.\n");
            return s;
        };
        let start = &self.evaluations[0];
        let _ = writeln!(s, "| key | start | tuned |\n|---|---|---|");
        for (k, key) in self.keys.iter().enumerate() {
            let _ = writeln!(
                s,
                "| `{key}` | {} | {} |",
                format_number(start.values[k]),
                format_number(best.values[k])
            );
        }
        let _ = writeln!(
            s,
            "| objective (tuning draws) | {} | {} (evaluation {}) |\n",
            if start.status == "ok" {
                format_number(start.objective)
            } else {
                format!("failed: {}", start.reason)
            },
            format_number(best.objective),
            best.index
        );
        if let Some(v) = &self.validation {
            let show = |r: &Result<f64, String>| match r {
                Ok(x) => format_number(*x),
                Err(why) => format!("failed: {why}"),
            };
            let _ = writeln!(
                s,
                "Validation on {}: {} objective, starting gains {}, tuned gains {}; improvement {}.",
                v.seed_note,
                self.statistic,
                show(&v.start),
                show(&v.tuned),
                v.improvement()
                    .map_or("n/a".to_string(), |p| format!("{p:.1} %"))
            );
        }
        s
    }
}

/// Writes a tune's files into `out`, atomically; `extra` may add files (figures) to the staged
/// folder before it is moved into place.
pub fn write_tune(
    result: &TuneResult, out: &Path, mut extra: impl FnMut(&Path) -> Result<(), BoxError>,
) -> Result<(), OutputError> {
    crate::output::write_dir_atomically(out, "evaluations.csv", |dir| {
        std::fs::write(dir.join("evaluations.csv"), result.evaluations_csv()?)?;
        crate::output::write_record_batch(
            &result.evaluations_batch()?,
            &dir.join("evaluations.parquet"),
        )?;
        if let Some(best) = &result.best_toml {
            std::fs::write(dir.join("best.toml"), best)?;
        }
        if let Some(v) = result.validation_csv() {
            std::fs::write(dir.join("validation.csv"), v)?;
        }
        std::fs::write(dir.join("summary.md"), result.summary_md())?;
        extra(dir)
    })
}
