//! How well-conditioned our numbers are (docs/SPEC.md §5, "Conditioning"): every case whose
//! runs a claim or a table reads is run again as an ensemble of [`ENSEMBLE`] × 2 members, each
//! a copy of the case with one tiny change, and every metric of every controller and coordinate
//! gets its spread (max − min over the nominal run and the members).
//!
//! - [`Perturbation::InitialUlp`]`(k)`, `k = 1..=8`: `q(0)` moved up by `k` ulp in every
//!   coordinate (the scenario's `initial.q` and every controller's own);
//! - [`Perturbation::Step`]`(k)`, `k = 1..=8`: `dt` and the control period both scaled by
//!   `1 + k · 1e-12` ([`STEP_RELATIVE`]), so their ratio and the number of samples stay.
//!
//! A metric is *ill-conditioned* when its spread exceeds [`FRACTION`] of its nominal magnitude,
//! or when it is defined in some members and not in others ([`Spread::ill_conditioned`]). The
//! ensemble runs only the controllers the paper's tables name ([`ensembled_labels`]), with
//! nothing recorded but the metrics. Pure, except [`Plan::run`].

use std::collections::BTreeMap;

use anyhow::Result;
use rayon::prelude::*;
use spacearm_sim::InputError;
use spacearm_sim::run::{RunOutcome, ScenarioOutcome, run_controller};
use spacearm_sim::scenario::CheckedScenario;
use spacearm_sim::source::check_tree;
use toml::{Table, Value};

use crate::CaseDef;
use crate::compare::{Claim, TextTable, Verdict};
use crate::metric::{Metric, MetricText, known};
use crate::paper;
use spacearm_sim::PaperReading;

/// Members of each kind of ensemble (`k = 1..=ENSEMBLE`).
pub const ENSEMBLE: u32 = 8;

/// The relative change of `dt` (and the control period) per step of [`Perturbation::Step`].
pub const STEP_RELATIVE: f64 = 1e-12;

/// A metric whose spread exceeds this fraction of its nominal magnitude is ill-conditioned.
/// Measured at the paper's settings (`spacearm reproduce`, the conditioning table): NFTSMC's
/// window metrics in Cases 1 and 2 and every metric of NFTSMC-WNN and NFTSMC-RBF except the
/// signed mean spread by at most about 1.2e-5 of their value (a few 1e-15 rad on steady errors
/// of a few 1e-9 rad: round-off), while HOSMC's, TSMC's and Case 3 NFTSMC's window metrics
/// spread by 4e-4 or more (their chattering amplifies round-off). 1e-4 lies between the two,
/// and it is the resolution at which the tables print (5 significant digits): a metric above it
/// can print differently on another compiler or target, whose round-off differs as the
/// ensemble's does.
pub const FRACTION: f64 = 1e-4;

/// What a rebuilt table's spread columns hold, appended to its note.
pub fn spread_note() -> String {
    format!(
        " Spread: max − min of ours over the nominal run and the case's ensemble of {} ({}); a \
         metric whose spread exceeds {FRACTION:e} of its value is ill-conditioned (last column; \
         docs/SPEC.md §5), and a claim resting on it is fragile (ill-conditioned).",
        2 * ENSEMBLE,
        ensemble_words()
    )
}

/// `q(0) moved up by 1 to 8 ulp in every coordinate; dt and the control period scaled by
/// 1 + k·1e-12, k = 1 to 8`.
pub fn ensemble_words() -> String {
    format!(
        "q(0) moved up by 1 to {ENSEMBLE} ulp in every coordinate; dt and the control period \
         scaled together by 1 + k·{STEP_RELATIVE:e}, k = 1 to {ENSEMBLE}"
    )
}

/// One member's change to its case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Perturbation {
    /// `q(0)` moved up by `k` ulp in every coordinate.
    InitialUlp(u32),
    /// `dt` and the control period scaled by `1 + k · STEP_RELATIVE`.
    Step(u32),
}

impl Perturbation {
    /// Every member, the `q(0)` ones first: `k = 1..=ENSEMBLE` of each.
    pub fn all() -> Vec<Perturbation> {
        (1..=ENSEMBLE)
            .map(Perturbation::InitialUlp)
            .chain((1..=ENSEMBLE).map(Perturbation::Step))
            .collect()
    }

    /// Applies the change to a scenario tree; `Err` names the key that is missing or not a number.
    pub fn apply(self, tree: &mut Table) -> Result<(), String> {
        match self {
            Perturbation::InitialUlp(k) => {
                let moved = |v: &mut Value| ulps_up(v, k);
                let initial = tree
                    .get_mut("initial")
                    .and_then(Value::as_table_mut)
                    .and_then(|t| t.get_mut("q"))
                    .ok_or("initial.q: missing")?;
                moved(initial).map_err(|e| format!("initial.q: {e}"))?;
                if let Some(list) = tree.get_mut("controllers").and_then(Value::as_array_mut) {
                    for (i, c) in list.iter_mut().enumerate() {
                        if let Some(q) = c
                            .get_mut("initial")
                            .and_then(Value::as_table_mut)
                            .and_then(|t| t.get_mut("q"))
                        {
                            moved(q).map_err(|e| format!("controllers[{i}].initial.q: {e}"))?;
                        }
                    }
                }
                Ok(())
            }
            Perturbation::Step(k) => {
                let scale = 1.0 + f64::from(k) * STEP_RELATIVE;
                let sim = tree
                    .get_mut("sim")
                    .and_then(Value::as_table_mut)
                    .ok_or("sim: missing")?;
                for key in ["dt", "control_period"] {
                    let v = sim.get_mut(key).ok_or(format!("sim.{key}: missing"))?;
                    let x = number(v).ok_or(format!("sim.{key}: expected a number"))?;
                    *v = Value::Float(x * scale);
                }
                Ok(())
            }
        }
    }

    /// `q(0) + 3 ulp`, `dt × (1 + 3e-12)`.
    pub fn describe(self) -> String {
        match self {
            Perturbation::InitialUlp(k) => format!("q(0) + {k} ulp"),
            Perturbation::Step(k) => format!("dt × (1 + {k}e-12)"),
        }
    }
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The next number above a finite `x` (`f64::next_up`, which needs a newer Rust than the
/// workspace's minimum).
fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

/// Moves a number, or every number of a list, up by `k` ulp.
fn ulps_up(v: &mut Value, k: u32) -> Result<(), &'static str> {
    match v {
        Value::Array(items) => items.iter_mut().try_for_each(|x| ulps_up(x, k)),
        other => {
            let mut x = number(other).ok_or("expected a number or a list of numbers")?;
            for _ in 0..k {
                x = next_up(x);
            }
            *other = Value::Float(x);
            Ok(())
        }
    }
}

/// The labels of `def`'s controllers that the ensemble runs: those named by a paper table with
/// a steady-state or effort metric (Tables 3, 7 and 8), under the default reading. Empty: the
/// case is not ensembled. Convergence times alone are not: over the full ensemble of every
/// case their spread was at most 4e-9 of their value, far inside the rule, and running every
/// case's ensemble takes several times the report's cost budget.
pub fn ensembled_labels(def: &CaseDef, scenario: &CheckedScenario) -> Vec<String> {
    scenario
        .controllers()
        .iter()
        .map(|c| c.label.clone())
        .filter(|label| {
            def.reading == PaperReading::default()
                && paper::TABLES.iter().any(|t| {
                    t.metrics.iter().any(|m| *m != Metric::ConvergenceTime)
                        && t.columns
                            .iter()
                            .any(|c| c.preset == def.preset && c.label == label)
                })
        })
        .collect()
}

/// One member of the ensemble: its change and the outcomes of the ensembled cases under it
/// (their ensembled controllers only), by case name.
#[derive(Clone, Debug)]
pub struct Member {
    /// The change.
    pub perturbation: Perturbation,
    /// Outcomes by case name.
    pub outcomes: BTreeMap<&'static str, ScenarioOutcome>,
}

/// The member scenarios of one case: its tree (with the case's overrides) changed by each
/// perturbation, cut to `labels`, recording nothing but the metrics.
fn member_scenarios(
    name: &str, tree: &Table, labels: &[String],
) -> Result<Vec<(Perturbation, CheckedScenario)>> {
    let mut tree = tree.clone();
    if let Some(list) = tree.get_mut("controllers").and_then(Value::as_array_mut) {
        list.retain(|c| {
            c.get("label")
                .and_then(Value::as_str)
                .is_some_and(|l| labels.iter().any(|x| x == l))
        });
    }
    let record = tree
        .entry("record")
        .or_insert_with(|| Value::Table(Table::new()));
    if let Some(r) = record.as_table_mut() {
        r.insert("every".into(), Value::Integer(i64::from(u32::MAX)));
    }
    Perturbation::all()
        .into_iter()
        .map(|p| {
            let mut t = tree.clone();
            p.apply(&mut t)
                .map_err(|e| InputError::new(format!("{name} ({}): {e}", p.describe())))?;
            Ok((p, check_tree(t, name)?))
        })
        .collect()
}

/// The member scenarios of every case in `cases` (definition, scenario tree with the case's
/// overrides, checked scenario) that has ensembled controllers.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    /// Member index (into [`Perturbation::all`]), case name, scenario.
    scenarios: Vec<(usize, &'static str, CheckedScenario)>,
}

impl Plan {
    /// Plans the ensemble of `cases`; fails only if a perturbed scenario is refused.
    pub fn of(cases: &[(CaseDef, Table, CheckedScenario)]) -> Result<Self> {
        let mut scenarios = Vec::new();
        for (def, tree, scenario) in cases {
            let labels = ensembled_labels(def, scenario);
            if labels.is_empty() {
                continue;
            }
            for (m, (_, s)) in member_scenarios(def.name, tree, &labels)?
                .into_iter()
                .enumerate()
            {
                scenarios.push((m, def.name, s));
            }
        }
        Ok(Self { scenarios })
    }

    /// How many runs it holds.
    pub fn runs(&self) -> usize {
        self.scenarios
            .iter()
            .map(|(_, _, s)| s.controllers().len())
            .sum()
    }

    /// Runs every member, each run a job on the current rayon pool.
    pub fn run(&self) -> Vec<Member> {
        let jobs: Vec<(usize, usize)> = self
            .scenarios
            .iter()
            .enumerate()
            .flat_map(|(j, (_, _, s))| (0..s.controllers().len()).map(move |i| (j, i)))
            .collect();
        // `collect` keeps the jobs' order: each scenario's controllers come back in its order.
        let runs: Vec<(usize, RunOutcome)> = jobs
            .par_iter()
            .map(|&(j, i)| (j, run_controller(&self.scenarios[j].2, i)))
            .collect();
        let mut by_scenario: Vec<Vec<RunOutcome>> =
            self.scenarios.iter().map(|_| Vec::new()).collect();
        for (j, r) in runs {
            by_scenario[j].push(r);
        }
        let mut members: Vec<Member> = Perturbation::all()
            .into_iter()
            .map(|perturbation| Member {
                perturbation,
                outcomes: BTreeMap::new(),
            })
            .collect();
        for ((m, name, s), runs) in self.scenarios.iter().zip(by_scenario) {
            members[*m]
                .outcomes
                .insert(name, ScenarioOutcome::new(s, runs));
        }
        members
    }
}

/// The spread of one metric over the nominal run and the ensemble.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// The nominal value (`None`: missing or NaN).
    pub nominal: Option<f64>,
    /// Smallest and largest defined value, the nominal included.
    pub min: f64,
    /// See `min`.
    pub max: f64,
    /// How many values (nominal and members) are defined.
    pub defined: usize,
    /// How many are missing (a coordinate that did not converge, a NaN).
    pub missing: usize,
}

impl Spread {
    /// The spread of `nominal` and `members` (NaN is missing); `None` when every value is missing.
    pub fn of(
        nominal: Option<f64>, members: impl IntoIterator<Item = Option<f64>>,
    ) -> Option<Self> {
        let nominal = known(nominal);
        let mut s = Spread {
            nominal,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            defined: 0,
            missing: 0,
        };
        for v in std::iter::once(nominal).chain(members.into_iter().map(known)) {
            match v {
                Some(x) => {
                    s.defined += 1;
                    s.min = s.min.min(x);
                    s.max = s.max.max(x);
                }
                None => s.missing += 1,
            }
        }
        (s.defined > 0).then_some(s)
    }

    /// `max − min`.
    pub fn width(&self) -> f64 {
        self.max - self.min
    }

    /// The width as a fraction of the nominal magnitude (infinite when the nominal is 0 or
    /// missing and the width is not 0).
    pub fn relative(&self) -> f64 {
        let w = self.width();
        match self.nominal {
            _ if w == 0.0 => 0.0,
            Some(n) if n != 0.0 => w / n.abs(),
            _ => f64::INFINITY,
        }
    }

    /// Ill-conditioned: defined in some members and not in others, or wider than [`FRACTION`]
    /// of the nominal magnitude.
    pub fn ill_conditioned(&self) -> bool {
        self.missing > 0 || self.relative() > FRACTION
    }
}

/// Where a metric sits: case name, controller label, coordinate, metric.
pub type MetricKey = (&'static str, String, usize, Metric);

/// Every metric's spread, for the ensembled cases.
#[derive(Clone, Debug, Default)]
pub struct Conditioning {
    /// The members' changes, in order.
    pub members: Vec<Perturbation>,
    /// The spreads.
    pub spreads: BTreeMap<MetricKey, Spread>,
}

impl Conditioning {
    /// The spreads of every metric of the ensembled runs: the nominal from `nominal` (by case
    /// name), the members from `members`.
    pub fn of(nominal: &BTreeMap<&'static str, &ScenarioOutcome>, members: &[Member]) -> Self {
        let mut values: BTreeMap<MetricKey, Vec<Option<f64>>> = BTreeMap::new();
        for m in members {
            for (name, outcome) in &m.outcomes {
                for run in &outcome.runs {
                    for (i, c) in run.metrics.coordinates.iter().enumerate() {
                        for metric in Metric::ALL {
                            values
                                .entry((name, run.label.clone(), i, metric))
                                .or_default()
                                .push(metric.get(c));
                        }
                    }
                }
            }
        }
        let spreads = values
            .into_iter()
            .filter_map(|(key, v)| {
                let (name, label, i, metric) = &key;
                let nominal = nominal
                    .get(name)
                    .and_then(|o| o.run(label))
                    .and_then(|r| r.metrics.coordinates.get(*i))
                    .and_then(|c| metric.get(c));
                Spread::of(nominal, v).map(|s| (key, s))
            })
            .collect();
        Self {
            members: members.iter().map(|m| m.perturbation).collect(),
            spreads,
        }
    }

    /// The spread of one metric, if it was ensembled.
    pub fn get(&self, case: &str, label: &str, i: usize, metric: Metric) -> Option<&Spread> {
        self.spreads
            .iter()
            .find(|((c, l, k, m), _)| *c == case && l == label && *k == i && *m == metric)
            .map(|(_, s)| s)
    }

    /// The spread of one metric of a paper table's column (`preset`, `label`) under `reading`:
    /// the case that ran that preset under that reading.
    pub fn of_column(
        &self, preset: &str, reading: PaperReading, label: &str, i: usize, metric: Metric,
    ) -> Option<&Spread> {
        let case = paper::CASES
            .iter()
            .find(|c| c.preset == preset && c.reading == reading)?;
        self.get(case.name, label, i, metric)
    }

    /// Every coordinate's spread of one metric of a column (as [`Self::of_column`]).
    pub fn of_metric(
        &self, preset: &str, reading: PaperReading, label: &str, metric: Metric,
    ) -> Vec<(usize, &Spread)> {
        let Some(case) = paper::CASES
            .iter()
            .find(|c| c.preset == preset && c.reading == reading)
        else {
            return Vec::new();
        };
        self.spreads
            .iter()
            .filter(|((c, l, _, m), _)| *c == case.name && l == label && *m == metric)
            .map(|((_, _, i, _), s)| (*i, s))
            .collect()
    }

    /// Whether anything was ensembled.
    pub fn is_empty(&self) -> bool {
        self.spreads.is_empty()
    }
}

/// A spread in a table cell: its width (`0` when none, `—` when not ensembled or undefined in
/// some member).
pub fn spread_cell(s: Option<&Spread>) -> String {
    match s {
        Some(s) if s.missing == 0 && s.width() == 0.0 => "0".into(),
        Some(s) if s.missing == 0 => format!("{:.1e}", s.width()),
        _ => "—".into(),
    }
}

/// Why a metric is ill-conditioned, in words: `HOSMC q1 mean error: spread 3.9e-5 rad over 17
/// runs (4.0e-2 of its value)`.
pub fn spread_words(label: &str, i: usize, metric: Metric, s: &Spread) -> String {
    if s.missing > 0 {
        format!(
            "{label} q{i} {}: defined in {} of {} runs",
            metric.short(),
            s.defined,
            s.defined + s.missing
        )
    } else {
        format!(
            "{label} q{i} {}: spread {:.1e} {} over {} runs ({:.1e} of its value)",
            metric.short(),
            s.width(),
            metric.unit(),
            s.defined,
            s.relative()
        )
    }
}

/// Marks the claims the ensemble shows to be ill-conditioned: a claim (not "not comparable")
/// that rests on an ill-conditioned metric, or whose verdict in some member (`members[m][i]`
/// is claim `i` judged on member `m`'s runs; only where every metric the claim reads was
/// ensembled) differs from its own, becomes
/// [`Verdict::IllConditioned`], with the spreads and the members' verdicts in its reason.
pub fn judge(claims: &mut [Claim], members: &[Vec<Claim>], cond: &Conditioning) {
    for (i, c) in claims.iter_mut().enumerate() {
        if c.verdict == Verdict::NotComparable {
            continue;
        }
        let mut ill: Vec<(f64, String)> = Vec::new();
        for (preset, label, metric) in &c.rests_on {
            for (k, s) in cond.of_metric(preset, c.reading, label, *metric) {
                if s.ill_conditioned() {
                    ill.push((s.relative(), spread_words(label, k, *metric, s)));
                }
            }
        }
        // The members judge a claim only if every metric it reads was ensembled (elsewhere a
        // member has no run to judge it on).
        let ensembled = !c.rests_on.is_empty()
            && c.rests_on
                .iter()
                .all(|(p, l, m)| !cond.of_metric(p, c.reading, l, *m).is_empty());
        let verdicts: Vec<Verdict> = std::iter::once(c.verdict)
            .chain(
                members
                    .iter()
                    .filter(|_| ensembled)
                    .filter_map(|m| m.get(i))
                    .filter(|m| m.source == c.source && m.statement == c.statement)
                    .map(|m| m.verdict),
            )
            .collect();
        let changed = verdicts.iter().any(|v| *v != c.verdict);
        if !changed && ill.is_empty() {
            continue;
        }
        let mut why = Vec::new();
        if changed {
            let mut seen: Vec<(Verdict, usize)> = Vec::new();
            for v in &verdicts {
                match seen.iter_mut().find(|(w, _)| w == v) {
                    Some((_, n)) => *n += 1,
                    None => seen.push((*v, 1)),
                }
            }
            why.push(format!(
                "the verdict changes inside the ensemble: {} of {} runs",
                seen.iter()
                    .map(|(v, n)| format!("{} in {n}", v.word()))
                    .collect::<Vec<_>>()
                    .join(", "),
                verdicts.len()
            ));
        }
        if !ill.is_empty() {
            ill.sort_by(|a, b| b.0.total_cmp(&a.0));
            let shown: Vec<&str> = ill.iter().take(2).map(|(_, w)| w.as_str()).collect();
            let more = if ill.len() > 2 {
                format!(" and {} more", ill.len() - 2)
            } else {
                String::new()
            };
            why.push(format!(
                "it rests on ill-conditioned metrics (spread over {FRACTION:e} of the value): {}{more}",
                shown.join("; ")
            ));
        }
        c.reason = format!(
            "{} ({}); ill-conditioned: {}",
            c.verdict.word(),
            c.reason,
            why.join("; ")
        );
        c.verdict = Verdict::IllConditioned;
    }
}

/// The metrics the paper's tables show: the first eight of [`Metric::ALL`] (the last two, peak
/// torque and total variation, are beyond the paper), in file-column order.
pub const SHOWN: &[Metric] = Metric::ALL.split_at(8).0;

/// Per ensembled case and controller: the largest relative spread of each metric over the
/// coordinates, and the metrics that are ill-conditioned.
pub fn table(cond: &Conditioning) -> TextTable {
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut runs: Vec<(&'static str, &str)> = Vec::new();
    for (case, label, _, _) in cond.spreads.keys() {
        if !runs.contains(&(case, label.as_str())) {
            runs.push((case, label));
        }
    }
    for (case, label) in runs {
        let mut row = vec![format!("`{case}`"), label.to_string()];
        let mut ill = Vec::new();
        for &metric in SHOWN {
            let spreads: Vec<&Spread> = cond
                .spreads
                .iter()
                .filter(|((c, l, _, m), _)| *c == case && l == label && *m == metric)
                .map(|(_, s)| s)
                .collect();
            if spreads.iter().any(|s| s.ill_conditioned()) {
                ill.push(metric.short());
            }
            row.push(if spreads.iter().any(|s| s.missing > 0) {
                "—".into()
            } else {
                spreads
                    .iter()
                    .map(|s| s.relative())
                    .fold(None, |a: Option<f64>, r| Some(a.map_or(r, |a| a.max(r))))
                    .map_or("—".into(), relative_cell)
            });
        }
        row.push(if ill.is_empty() {
            "—".into()
        } else {
            ill.join(", ")
        });
        rows.push(row);
    }
    let mut header = vec!["Case".to_string(), "Controller".to_string()];
    header.extend(SHOWN.iter().map(|m| m.short().to_string()));
    header.push(crate::compare::ILL_HEADING.into());
    TextTable {
        id: "conditioning".into(),
        title: "Conditioning: the largest relative spread of each metric".into(),
        note: format!(
            "Per case and controller, the largest spread (max − min over the nominal run and the \
             ensemble) over the coordinates, as a fraction of the nominal value; `—` where a \
             member has no value (a coordinate that converges in some members only). \
             Ill-conditioned: over {FRACTION:e}. Ensemble: {}.",
            ensemble_words()
        ),
        header,
        rows,
    }
}

/// `4.4e-16`, or `0` for no spread.
fn relative_cell(r: f64) -> String {
    if r == 0.0 {
        "0".into()
    } else {
        format!("{r:.1e}")
    }
}

/// The finding on conditioning: which controllers' metrics are ill-conditioned, and how small
/// the others' spreads are. `None` when nothing was ensembled.
pub fn finding(cond: &Conditioning) -> Option<String> {
    if cond.is_empty() {
        return None;
    }
    let mut ill: Vec<String> = Vec::new();
    let mut worst_ok = 0.0f64;
    let t = table(cond);
    for row in &t.rows {
        match row.last().map(String::as_str) {
            Some("—") | None => {}
            Some(list) => ill.push(format!("{} in {} ({list})", row[1], row[0])),
        }
    }
    for s in cond.spreads.values().filter(|s| !s.ill_conditioned()) {
        worst_ok = worst_ok.max(s.relative());
    }
    Some(format!(
        "Conditioning (docs/SPEC.md §5): the controllers of Tables 3, 7 and 8 ran again {} times with tiny \
         changes ({}). Ill-conditioned (spread over {FRACTION:e} of the value): {}. Every other \
         metric of those runs spreads by at most {} of its value.",
        2 * ENSEMBLE,
        ensemble_words(),
        if ill.is_empty() {
            "none".to_string()
        } else {
            ill.join("; ")
        },
        relative_cell(worst_ok)
    ))
}

#[cfg(test)]
mod tests;
