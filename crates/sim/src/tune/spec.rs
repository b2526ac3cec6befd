//! Tune files: the scenario and controller, the keys to tune with their bounds and scales, the
//! objective, the draws it is evaluated on, the optimiser and its budget (docs/tuning.md).
//!
//! ```toml
//! scenario = "case3"                 # a preset, or a scenario file relative to this file
//! controller = "NFTSMC-WNN"          # the controller label whose gains are tuned
//! optimiser = "cmaes"                # or "nelder_mead"
//! budget = 400                       # evaluations, the starting gains' included
//! seed = 1
//! statistic = "mean"                 # over the draws: "mean", "worst" or a percentile "p90"
//! draws = 16
//! sweep = "sweep-kappa.toml"         # the draws' distributions (or inline [[parameters]])
//! validation_draws = 32
//! objective = [
//!   { metric = "rmse", reduce = "sum", weight = 1.0 },
//!   { metric = "energy", reduce = "sum", weight = 1e-3 },
//! ]
//! [set]
//! "sim.duration" = 5
//! [[keys]]
//! key = "controllers.NFTSMC-WNN.surface.b1"
//! low = 0.1
//! high = 10.0
//! scale = "log"
//! ```

use serde::Deserialize;
use toml::Table;

use crate::error::InputError;
use crate::metrics::Metric;
use crate::sweep::{Parameter, Scale};

type Result<T> = std::result::Result<T, InputError>;

/// An [`InputError`] with a formatted message.
macro_rules! input_error {
    ($($fmt:tt)*) => {
        InputError::new(format!($($fmt)*))
    };
}

/// Upper limit on a tune's budget and draw counts (a typo guard).
pub const MAX_EVALUATIONS: usize = 1_000_000;

/// The optimisers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimiserKind {
    /// CMA-ES (Hansen's `purecma`), the default.
    #[default]
    Cmaes,
    /// Nelder–Mead's simplex, for comparison.
    NelderMead,
}

impl OptimiserKind {
    /// The name in tune files and tables.
    pub fn name(self) -> &'static str {
        match self {
            OptimiserKind::Cmaes => "cmaes",
            OptimiserKind::NelderMead => "nelder_mead",
        }
    }
}

/// How a metric's per-coordinate values become one number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reduce {
    /// The sum over the coordinates.
    #[default]
    Sum,
    /// The largest coordinate's value.
    Max,
}

/// One term of the objective as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermSpec {
    /// A metric name of docs/SPEC.md §5 (`rmse`, `energy`, ...).
    pub metric: String,
    /// Sum or max over the coordinates.
    #[serde(default)]
    pub reduce: Reduce,
    /// The term's weight.
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

/// One key to tune as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeySpec {
    /// A scenario key path, as with `--set`.
    pub key: String,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
    /// Linear, or logarithmic (both bounds positive).
    #[serde(default)]
    pub scale: Scale,
    /// The starting value (default: the scenario's value at the key).
    pub start: Option<f64>,
}

/// A tune file as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneSpec {
    /// Preset name or scenario file (relative to the tune file); default: the sweep file's.
    pub scenario: Option<String>,
    /// The label of the controller whose gains are tuned (the others are left out).
    pub controller: String,
    /// The optimiser.
    #[serde(default)]
    pub optimiser: OptimiserKind,
    /// The number of evaluations, the starting gains' included.
    pub budget: usize,
    /// The optimiser's seed.
    #[serde(default)]
    pub seed: u64,
    /// CMA-ES's population (default `4 + floor(3 ln d)` for `d` keys).
    pub population: Option<usize>,
    /// CMA-ES's initial step size, in the unit cube (default 0.25).
    pub sigma: Option<f64>,
    /// The statistic over the draws: `mean`, `worst`, or `pNN` (a percentile, `p90`).
    #[serde(default = "mean")]
    pub statistic: String,
    /// The number of draws each evaluation runs (0: the scenario itself, once).
    #[serde(default)]
    pub draws: usize,
    /// A sweep file (relative to the tune file) whose `[[parameters]]` and `[set]` the draws
    /// use, and whose seed they are drawn with.
    pub sweep: Option<String>,
    /// The draws' distributions, inline (instead of `sweep`).
    #[serde(default)]
    pub parameters: Vec<Parameter>,
    /// The seed of the draws (default: the sweep file's, else 0).
    pub draw_seed: Option<u64>,
    /// Fresh draws the starting and tuned gains are compared on (0: none).
    #[serde(default)]
    pub validation_draws: usize,
    /// Their seed (default: the draws' seed + 1; must differ from it).
    pub validation_seed: Option<u64>,
    /// A draw whose peak torque on any coordinate exceeds this (N·m) fails.
    pub torque_rating: Option<f64>,
    /// The objective: a weighted sum of metrics.
    pub objective: Vec<TermSpec>,
    /// Fixed overrides applied to the scenario (after the sweep file's `[set]`).
    #[serde(default)]
    pub set: Table,
    /// The keys to tune.
    pub keys: Vec<KeySpec>,
}

fn mean() -> String {
    "mean".into()
}

/// The statistic of an evaluation's per-draw objectives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Statistic {
    /// Their mean.
    Mean,
    /// The largest.
    Worst,
    /// A linear-interpolation percentile, in [0, 1].
    Percentile(f64),
}

impl Statistic {
    /// Reads `mean`, `worst` or `pNN` (NN from 0 to 100).
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "mean" => Some(Self::Mean),
            "worst" => Some(Self::Worst),
            _ => {
                let p: f64 = text.strip_prefix('p')?.parse().ok()?;
                (0.0..=100.0)
                    .contains(&p)
                    .then_some(Self::Percentile(p / 100.0))
            }
        }
    }

    /// The statistic of finite `values` (`None` if there are none).
    pub fn of(self, values: &[f64]) -> Option<f64> {
        if values.is_empty() {
            return None;
        }
        match self {
            Self::Mean => Some(values.iter().sum::<f64>() / values.len() as f64),
            Self::Worst => values.iter().copied().reduce(f64::max),
            Self::Percentile(p) => {
                let mut sorted = values.to_vec();
                sorted.sort_by(f64::total_cmp);
                crate::sweep::percentile(&sorted, p)
            }
        }
    }
}

/// One checked objective term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// The metric.
    pub metric: Metric,
    /// Over the coordinates.
    pub reduce: Reduce,
    /// Weight.
    pub weight: f64,
}

impl Term {
    /// The term's column name: `rmse.sum`.
    pub fn name(&self) -> String {
        let reduce = match self.reduce {
            Reduce::Sum => "sum",
            Reduce::Max => "max",
        };
        format!("{}.{reduce}", self.metric.name())
    }
}

fn finite(what: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(input_error!("{what} = {v}: expected a finite number"))
    }
}

impl TuneSpec {
    /// Reads and checks a tune file's text (the checks that need no scenario).
    pub fn from_toml(text: &str) -> Result<Self> {
        let spec: TuneSpec = toml::from_str(text).map_err(|e| InputError::syntax(&e))?;
        spec.validate()?;
        Ok(spec)
    }

    /// The checked statistic.
    pub fn statistic(&self) -> Statistic {
        Statistic::parse(&self.statistic).unwrap_or(Statistic::Mean)
    }

    /// The checked objective terms.
    pub fn terms(&self) -> Vec<Term> {
        self.objective
            .iter()
            .filter_map(|t| {
                Some(Term {
                    metric: Metric::from_name(&t.metric)?,
                    reduce: t.reduce,
                    weight: t.weight,
                })
            })
            .collect()
    }

    fn validate(&self) -> Result<()> {
        if self.controller.trim().is_empty() {
            return Err(input_error!(
                "controller = \"\": expected a controller label"
            ));
        }
        if self.budget == 0 || self.budget > MAX_EVALUATIONS {
            return Err(input_error!(
                "budget = {}: expected a number of evaluations from 1 to {MAX_EVALUATIONS}",
                self.budget
            ));
        }
        if let Some(p) = self.population
            && !(2..=10_000).contains(&p)
        {
            return Err(input_error!(
                "population = {p}: expected from 2 to 10000 candidates per generation"
            ));
        }
        if let Some(s) = self.sigma
            && !(s.is_finite() && s > 0.0 && s <= 1.0)
        {
            return Err(input_error!(
                "sigma = {s}: expected a step size in (0, 1] (in the unit cube)"
            ));
        }
        if Statistic::parse(&self.statistic).is_none() {
            return Err(input_error!(
                "statistic = \"{}\": expected \"mean\", \"worst\" or a percentile \"p0\" to \"p100\"",
                self.statistic
            ));
        }
        for (what, n) in [
            ("draws", self.draws),
            ("validation_draws", self.validation_draws),
        ] {
            if n > MAX_EVALUATIONS {
                return Err(input_error!(
                    "{what} = {n}: expected at most {MAX_EVALUATIONS}"
                ));
            }
        }
        if self.sweep.is_some() && !self.parameters.is_empty() {
            return Err(input_error!(
                "parameters: give the draws' distributions either as `sweep = FILE` or inline as \
                 [[parameters]], not both"
            ));
        }
        let drawn = self.sweep.is_some() || !self.parameters.is_empty();
        if (self.draws > 0 || self.validation_draws > 0) && !drawn {
            return Err(input_error!(
                "draws: draws need distributions: name a sweep file (`sweep = FILE`) or give \
                 [[parameters]]"
            ));
        }
        if drawn && self.draws == 0 {
            return Err(input_error!(
                "draws = 0: with distributions to draw from, expected the number of draws each \
                 evaluation runs (1 or more)"
            ));
        }
        if let Some(v) = self.validation_seed
            && self.validation_draws > 0
            && Some(v) == self.draw_seed
        {
            return Err(input_error!(
                "validation_seed = {v}: expected a seed other than draw_seed (validation draws \
                 are fresh)"
            ));
        }
        if let Some(r) = self.torque_rating
            && !(r.is_finite() && r > 0.0)
        {
            return Err(input_error!(
                "torque_rating = {r}: expected a positive torque (N·m)"
            ));
        }
        if self.objective.is_empty() {
            return Err(input_error!(
                "objective: expected at least one term, e.g. objective = [{{ metric = \"rmse\" }}]"
            ));
        }
        for (i, t) in self.objective.iter().enumerate() {
            if Metric::from_name(&t.metric).is_none() {
                let names: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
                return Err(input_error!(
                    "objective[{i}].metric = \"{}\": expected one of {}",
                    t.metric,
                    names.join(", ")
                ));
            }
            finite(&format!("objective[{i}].weight"), t.weight)?;
        }
        if self.keys.is_empty() {
            return Err(input_error!(
                "keys: expected at least one [[keys]] entry to tune"
            ));
        }
        for (i, k) in self.keys.iter().enumerate() {
            let at = format!("keys[{i}] `{}`", k.key);
            crate::overrides::parse_override(&format!("{}=0", k.key))
                .map_err(|e| input_error!("keys[{i}].key: {e}"))?;
            if self.keys[..i].iter().any(|o| o.key == k.key) {
                return Err(input_error!("{at}: the key is listed twice"));
            }
            finite(&format!("{at}: low"), k.low)?;
            finite(&format!("{at}: high"), k.high)?;
            if k.low >= k.high {
                return Err(input_error!(
                    "{at}: low = {} and high = {}: expected low < high (an empty or inverted range \
                     leaves nothing to tune)",
                    k.low,
                    k.high
                ));
            }
            if k.scale == Scale::Log && k.low <= 0.0 {
                return Err(input_error!(
                    "{at}: scale = \"log\" with low = {}: expected positive bounds (a log scale \
                     cannot reach zero or cross it)",
                    k.low
                ));
            }
            if let Some(s) = k.start {
                finite(&format!("{at}: start"), s)?;
                if !(k.low..=k.high).contains(&s) {
                    return Err(input_error!(
                        "{at}: start = {s}: expected a value within [low, high] = [{}, {}]",
                        k.low,
                        k.high
                    ));
                }
            }
        }
        Ok(())
    }
}

/// One tuned key, checked: its bounds and scale map it to and from the unit interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Dimension {
    /// The key path.
    pub key: String,
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
    /// Linear or log.
    pub scale: Scale,
}

impl Dimension {
    /// The key's value at `u` in [0, 1]: linear, or linear in log10.
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match self.scale {
            Scale::Linear => self.low + u * (self.high - self.low),
            Scale::Log => {
                let (a, b) = (self.low.log10(), self.high.log10());
                10f64.powf(a + u * (b - a)).clamp(self.low, self.high)
            }
        }
    }

    /// Where `value` lies in [0, 1] (the inverse of [`Dimension::value`]).
    pub fn unit(&self, value: f64) -> f64 {
        let u = match self.scale {
            Scale::Linear => (value - self.low) / (self.high - self.low),
            Scale::Log => {
                (value.log10() - self.low.log10()) / (self.high.log10() - self.low.log10())
            }
        };
        u.clamp(0.0, 1.0)
    }
}

impl From<&KeySpec> for Dimension {
    fn from(k: &KeySpec) -> Self {
        Self {
            key: k.key.clone(),
            low: k.low,
            high: k.high,
            scale: k.scale,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unit_interval_maps_to_the_bounds_and_back() {
        let lin = Dimension {
            key: "a".into(),
            low: -2.0,
            high: 6.0,
            scale: Scale::Linear,
        };
        assert_eq!(lin.value(0.0), -2.0);
        assert_eq!(lin.value(1.0), 6.0);
        assert_eq!(lin.value(0.25), 0.0);
        assert_eq!(lin.unit(2.0), 0.5);
        let log = Dimension {
            scale: Scale::Log,
            low: 0.01,
            high: 100.0,
            ..lin.clone()
        };
        // Evenly spaced in log10: the midpoint of [1e-2, 1e2] is 1.
        assert!((log.value(0.5) - 1.0).abs() < 1e-12);
        assert!((log.value(0.75) - 10.0).abs() < 1e-12);
        for u in [0.0, 0.1, 0.37, 0.9, 1.0] {
            assert!((log.unit(log.value(u)) - u).abs() < 1e-12, "{u}");
            assert!((lin.unit(lin.value(u)) - u).abs() < 1e-12, "{u}");
        }
        assert_eq!(log.value(1.0), 100.0);
        assert_eq!(log.value(0.0), 0.01);
    }

    #[test]
    fn statistics_of_the_draws() {
        let v = [3.0, 1.0, 2.0, 10.0];
        assert_eq!(Statistic::parse("mean").unwrap().of(&v), Some(4.0));
        assert_eq!(Statistic::parse("worst").unwrap().of(&v), Some(10.0));
        assert_eq!(Statistic::parse("p50").unwrap().of(&v), Some(2.5));
        assert_eq!(Statistic::parse("p100").unwrap().of(&v), Some(10.0));
        assert_eq!(Statistic::parse("mean").unwrap().of(&[]), None);
        for bad in ["p101", "p", "median", "px", "p-1"] {
            assert_eq!(Statistic::parse(bad), None, "{bad}");
        }
    }
}
