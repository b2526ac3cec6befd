//! Sweep files: which scenario keys to vary, over a grid or by seeded Monte Carlo sampling.
//!
//! ```toml
//! scenario = "case3"        # a preset name, or a scenario file relative to this file
//! mode = "monte_carlo"      # or "grid" (the default)
//! runs = 20                 # Monte Carlo only
//! seed = 7                  # Monte Carlo only
//!
//! [set]                     # fixed overrides applied to every run
//! "sim.duration" = 5
//!
//! [[parameters]]
//! key = "nominal.kappa"
//! distribution = { kind = "uniform", low = 0.6, high = 1.0 }
//!
//! [[parameters]]
//! key = "controllers.*.reaching.eps"
//! values = [0.1, 0.5, 1.0]  # or range = { start = 0.1, stop = 1.0, steps = 4, scale = "log" }
//! ```
//!
//! A grid runs the Cartesian product of every parameter's values (lists and ranges only). A Monte
//! Carlo sweep draws every parameter independently for each run: distributions are sampled, lists
//! and ranges are drawn from uniformly. Run `k` uses its own random stream (`seed`, stream `k`),
//! so the table is the same whatever the thread count.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use toml::{Table, Value};

use crate::error::InputError;
use crate::overrides::{Override, parse_value};

type Result<T> = std::result::Result<T, InputError>;

/// `return Err(InputError)` with a formatted message.
macro_rules! reject {
    ($($fmt:tt)*) => {
        return Err(InputError::new(format!($($fmt)*)))
    };
}

/// An [`InputError`] with a formatted message.
macro_rules! input_error {
    ($($fmt:tt)*) => {
        InputError::new(format!($($fmt)*))
    };
}

/// How the runs of a sweep are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepMode {
    /// Every combination of the parameters' values.
    #[default]
    Grid,
    /// `runs` independent seeded draws.
    MonteCarlo,
}

/// Spacing of a range's points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Evenly spaced.
    #[default]
    Linear,
    /// Evenly spaced in log10 (start and stop must be positive).
    Log,
}

/// `steps` points from `start` to `stop` inclusive.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of points (at least 2, or 1 for just `start`).
    pub steps: usize,
    /// Linear or logarithmic spacing.
    #[serde(default)]
    pub scale: Scale,
}

/// A distribution to draw from in a Monte Carlo sweep.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on `[low, high)`.
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Uniform in log10 on `[low, high)`, both positive.
    LogUniform {
        /// Lower bound (> 0).
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Gaussian with `mean` and standard deviation `std`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (>= 0).
        std: f64,
    },
    /// Uniform over whole numbers `low..=high` (seeds, counts).
    Integer {
        /// Smallest value.
        low: i64,
        /// Largest value.
        high: i64,
    },
}

/// One swept key and where its values come from (exactly one of the three).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Scenario key path, as with `--set`.
    pub key: String,
    /// Explicit values (any TOML values).
    pub values: Option<Vec<Value>>,
    /// An evenly spaced range.
    pub range: Option<Range>,
    /// A distribution (Monte Carlo only).
    pub distribution: Option<Distribution>,
}

/// A sweep file as written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Preset name or scenario file path.
    pub scenario: String,
    /// Grid or Monte Carlo.
    #[serde(default)]
    pub mode: SweepMode,
    /// Number of Monte Carlo runs.
    pub runs: Option<usize>,
    /// Monte Carlo seed.
    #[serde(default)]
    pub seed: u64,
    /// Fixed overrides applied to every run before the swept ones.
    #[serde(default)]
    pub set: Table,
    /// The swept parameters.
    #[serde(default)]
    pub parameters: Vec<Parameter>,
}

/// One planned run: its index and the overrides that define it.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPlan {
    /// Run number, from 0.
    pub index: usize,
    /// The swept values, in parameter order, as (key, value).
    pub swept: Vec<Override>,
}

/// Upper limit on the number of runs a sweep may plan (a typo guard).
pub const MAX_RUNS: usize = 1_000_000;

impl Range {
    fn points(&self, key: &str) -> Result<Vec<f64>> {
        let bad = |what: &str| input_error!("parameters `{key}`: range {what}");
        if !self.start.is_finite() || !self.stop.is_finite() {
            return Err(bad("start and stop must be finite numbers"));
        }
        if self.steps == 0 {
            return Err(bad("steps = 0: expected at least 1"));
        }
        if self.steps > MAX_RUNS {
            return Err(bad(&format!(
                "steps = {}: expected at most {MAX_RUNS} (no sweep runs more)",
                self.steps
            )));
        }
        if self.scale == Scale::Log && (self.start <= 0.0 || self.stop <= 0.0) {
            return Err(bad("with scale = \"log\" needs positive start and stop"));
        }
        if self.steps == 1 {
            return Ok(vec![self.start]);
        }
        let n = (self.steps - 1) as f64;
        Ok((0..self.steps)
            .map(|i| {
                let f = i as f64 / n;
                match self.scale {
                    Scale::Linear => self.start + f * (self.stop - self.start),
                    Scale::Log => 10f64
                        .powf(self.start.log10() + f * (self.stop.log10() - self.start.log10())),
                }
            })
            .collect())
    }
}

impl Distribution {
    fn check(&self, key: &str) -> Result<()> {
        let ok = match *self {
            Distribution::Uniform { low, high } => {
                low.is_finite() && high.is_finite() && low < high
            }
            Distribution::LogUniform { low, high } => {
                low.is_finite() && high.is_finite() && 0.0 < low && low < high
            }
            Distribution::Normal { mean, std } => mean.is_finite() && std.is_finite() && std >= 0.0,
            Distribution::Integer { low, high } => low <= high,
        };
        if ok {
            Ok(())
        } else {
            reject!(
                "parameters `{key}`: distribution {self:?} is invalid: expected finite bounds with \
                 low < high (low > 0 for log_uniform) or std >= 0"
            )
        }
    }

    fn sample(&self, rng: &mut ChaCha8Rng) -> Value {
        match *self {
            Distribution::Uniform { low, high } => {
                Value::Float(low + rng.random::<f64>() * (high - low))
            }
            Distribution::LogUniform { low, high } => {
                let (a, b) = (low.log10(), high.log10());
                Value::Float(10f64.powf(a + rng.random::<f64>() * (b - a)))
            }
            Distribution::Normal { mean, std } => {
                // Box–Muller; 1 - u keeps the logarithm's argument in (0, 1].
                let u1 = 1.0 - rng.random::<f64>();
                let u2 = rng.random::<f64>();
                let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
                Value::Float(mean + std * z)
            }
            Distribution::Integer { low, high } => Value::Integer(rng.random_range(low..=high)),
        }
    }
}

impl Parameter {
    fn choices(&self) -> Result<Option<Vec<Value>>> {
        match (&self.values, &self.range) {
            (Some(v), None) if !v.is_empty() => Ok(Some(v.clone())),
            (Some(_), None) => reject!("parameters `{}`: values is empty", self.key),
            (None, Some(r)) => Ok(Some(
                r.points(&self.key)?.into_iter().map(Value::Float).collect(),
            )),
            (None, None) => Ok(None),
            (Some(_), Some(_)) => unreachable!("checked by validate"),
        }
    }
}

impl SweepSpec {
    /// Reads and checks a sweep file's text.
    pub fn from_toml(text: &str) -> Result<Self> {
        let spec: SweepSpec = toml::from_str(text)
            .map_err(|e| InputError::new(format!("reading the sweep file: {e}")))?;
        spec.validate()?;
        Ok(spec)
    }

    fn validate(&self) -> Result<()> {
        if self.parameters.is_empty() && self.mode == SweepMode::Grid {
            reject!("parameters: a grid sweep needs at least one [[parameters]] entry");
        }
        for p in &self.parameters {
            crate::overrides::parse_override(&format!("{}=0", p.key))
                .map_err(|e| input_error!("parameters: key `{}`: {e}", p.key))?;
            let sources = [
                p.values.is_some(),
                p.range.is_some(),
                p.distribution.is_some(),
            ];
            if sources.iter().filter(|&&s| s).count() != 1 {
                reject!(
                    "parameters `{}`: give exactly one of values, range or distribution",
                    p.key
                );
            }
            if let Some(d) = &p.distribution {
                d.check(&p.key)?;
                if self.mode == SweepMode::Grid {
                    reject!(
                        "parameters `{}`: a distribution needs mode = \"monte_carlo\"",
                        p.key
                    );
                }
            }
            p.choices()?;
        }
        match (self.mode, self.runs) {
            (SweepMode::MonteCarlo, None) => reject!("runs: a Monte Carlo sweep needs runs = N"),
            (SweepMode::MonteCarlo, Some(0)) => reject!("runs = 0: expected at least 1"),
            (SweepMode::MonteCarlo, Some(n)) if n > MAX_RUNS => {
                reject!("runs = {n}: expected at most {MAX_RUNS}")
            }
            (SweepMode::Grid, Some(_)) => reject!("runs: only a Monte Carlo sweep takes runs"),
            _ => {}
        }
        Ok(())
    }

    /// The fixed overrides of `[set]`, in key order.
    pub fn fixed_overrides(&self) -> Vec<Override> {
        self.set
            .iter()
            .map(|(k, v)| Override {
                key: k.clone(),
                value: v.clone(),
            })
            .collect()
    }

    /// Every run of the sweep, in order.
    pub fn plan(&self) -> Result<Vec<RunPlan>> {
        match self.mode {
            SweepMode::Grid => {
                let axes: Vec<Vec<Value>> = self
                    .parameters
                    .iter()
                    .map(|p| p.choices().map(|c| c.unwrap_or_default()))
                    .collect::<Result<_>>()?;
                let total = axes
                    .iter()
                    .try_fold(1usize, |acc, a| acc.checked_mul(a.len()))
                    .filter(|&n| n <= MAX_RUNS)
                    .ok_or_else(|| input_error!("the grid has more than {MAX_RUNS} runs"))?;
                Ok((0..total)
                    .map(|index| {
                        let mut rest = index;
                        let mut swept = Vec::with_capacity(axes.len());
                        // The last parameter varies fastest.
                        let mut picks = vec![0; axes.len()];
                        for (a, axis) in axes.iter().enumerate().rev() {
                            picks[a] = rest % axis.len();
                            rest /= axis.len();
                        }
                        for (p, (axis, &pick)) in
                            self.parameters.iter().zip(axes.iter().zip(&picks))
                        {
                            swept.push(Override {
                                key: p.key.clone(),
                                value: axis[pick].clone(),
                            });
                        }
                        RunPlan { index, swept }
                    })
                    .collect())
            }
            SweepMode::MonteCarlo => {
                let runs = self.runs.unwrap_or(0);
                let choices: Vec<Option<Vec<Value>>> = self
                    .parameters
                    .iter()
                    .map(Parameter::choices)
                    .collect::<Result<_>>()?;
                Ok((0..runs)
                    .map(|index| {
                        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
                        rng.set_stream(index as u64);
                        let swept = self
                            .parameters
                            .iter()
                            .zip(&choices)
                            .map(|(p, c)| {
                                let value = match (&p.distribution, c) {
                                    (Some(d), _) => d.sample(&mut rng),
                                    (None, Some(c)) => c[rng.random_range(0..c.len())].clone(),
                                    (None, None) => parse_value("0"),
                                };
                                Override {
                                    key: p.key.clone(),
                                    value,
                                }
                            })
                            .collect();
                        RunPlan { index, swept }
                    })
                    .collect())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_the_cartesian_product_last_fastest() {
        let spec = SweepSpec::from_toml(
            r#"
            scenario = "case3"
            [[parameters]]
            key = "a"
            values = [1, 2]
            [[parameters]]
            key = "b"
            range = { start = 0.1, stop = 10.0, steps = 3, scale = "log" }
            "#,
        )
        .unwrap();
        let plan = spec.plan().unwrap();
        assert_eq!(plan.len(), 6);
        assert_eq!(plan[1].swept[0].value.as_integer(), Some(1));
        let b = plan[1].swept[1].value.as_float().unwrap();
        assert!((b - 1.0).abs() < 1e-12, "{b}");
        assert_eq!(plan[3].swept[0].value.as_integer(), Some(2));
    }

    #[test]
    fn a_range_of_more_steps_than_any_sweep_runs_is_refused_not_allocated() {
        let text = "scenario = \"case3\"\n[[parameters]]\nkey = \"nominal.kappa\"\nrange = { start = 0.5, stop = 1.0, steps = 18446744073709551615 }";
        let e = SweepSpec::from_toml(text)
            .and_then(|spec| spec.plan())
            .expect_err("refused");
        assert!(
            e.to_string()
                .contains("steps = 18446744073709551615: expected at most 1000000"),
            "{e}"
        );
    }

    #[test]
    fn monte_carlo_is_seeded_per_run() {
        let text = r#"
            scenario = "case3"
            mode = "monte_carlo"
            runs = 50
            seed = 3
            [[parameters]]
            key = "nominal.kappa"
            distribution = { kind = "uniform", low = 0.6, high = 1.0 }
            [[parameters]]
            key = "x"
            distribution = { kind = "normal", mean = 1.0, std = 0.0 }
            "#;
        let a = SweepSpec::from_toml(text).unwrap().plan().unwrap();
        let b = SweepSpec::from_toml(text).unwrap().plan().unwrap();
        assert_eq!(a, b);
        let kappas: Vec<f64> = a
            .iter()
            .map(|r| r.swept[0].value.as_float().unwrap())
            .collect();
        assert!(kappas.iter().all(|k| (0.6..1.0).contains(k)));
        let mean = kappas.iter().sum::<f64>() / 50.0;
        assert!((mean - 0.8).abs() < 0.05, "mean {mean}");
        assert!(a.iter().all(|r| r.swept[1].value.as_float() == Some(1.0)));
        let other = SweepSpec::from_toml(&text.replace("seed = 3", "seed = 4"))
            .unwrap()
            .plan()
            .unwrap();
        assert_ne!(a, other);
    }

    #[test]
    fn rejects_malformed_sweeps() {
        for (text, needle) in [
            ("scenario = \"x\"", "at least one"),
            (
                "scenario = \"x\"\n[[parameters]]\nkey = \"a\"",
                "exactly one",
            ),
            (
                "scenario = \"x\"\n[[parameters]]\nkey = \"a\"\nvalues = []",
                "empty",
            ),
            (
                "scenario = \"x\"\n[[parameters]]\nkey = \"a\"\ndistribution = { kind = \"uniform\", low = 1, high = 2 }",
                "monte_carlo",
            ),
            (
                "scenario = \"x\"\nmode = \"monte_carlo\"\n[[parameters]]\nkey = \"a\"\nvalues = [1]",
                "runs",
            ),
            (
                "scenario = \"x\"\n[[parameters]]\nkey = \"a\"\nrange = { start = 0, stop = 1, steps = 0 }",
                "steps = 0",
            ),
            ("scenario = \"x\"\nbogus = 1", "bogus"),
        ] {
            let e = SweepSpec::from_toml(text).unwrap_err().to_string();
            assert!(
                e.contains(needle),
                "`{text}` gave `{e}`, expected `{needle}`"
            );
        }
    }

    fn floats(plan: &[RunPlan], parameter: usize) -> Vec<f64> {
        plan.iter()
            .map(|r| r.swept[parameter].value.as_float().unwrap())
            .collect()
    }

    fn grid(parameter: &str) -> String {
        format!("scenario = \"case3\"\n[[parameters]]\nkey = \"k\"\n{parameter}")
    }

    #[test]
    fn ranges_are_evenly_spaced_from_start_to_stop() {
        let plan = |range: &str| {
            SweepSpec::from_toml(&grid(&format!("range = {range}")))
                .unwrap()
                .plan()
                .unwrap()
        };
        assert_eq!(
            floats(&plan("{ start = 1.0, stop = 2.0, steps = 5 }"), 0),
            [1.0, 1.25, 1.5, 1.75, 2.0]
        );
        assert_eq!(
            floats(&plan("{ start = 3.0, stop = -1.0, steps = 3 }"), 0),
            [3.0, 1.0, -1.0]
        );
        assert_eq!(
            floats(&plan("{ start = 0.7, stop = 9.0, steps = 1 }"), 0),
            [0.7]
        );
        let log = floats(
            &plan("{ start = 1e-3, stop = 10.0, steps = 5, scale = \"log\" }"),
            0,
        );
        for (got, expected) in log.iter().zip([1e-3, 1e-2, 1e-1, 1.0, 10.0]) {
            assert!((got / expected - 1.0).abs() < 1e-12, "{log:?}");
        }
        for (range, needle) in [
            ("{ start = 0.0, stop = inf, steps = 2 }", "finite"),
            ("{ start = nan, stop = 1.0, steps = 2 }", "finite"),
            (
                "{ start = 0.0, stop = 1.0, steps = 2, scale = \"log\" }",
                "positive start",
            ),
            (
                "{ start = 1.0, stop = -1.0, steps = 2, scale = \"log\" }",
                "positive start",
            ),
            (
                "{ start = 0.0, stop = 1.0, steps = 1000001 }",
                "at most 1000000",
            ),
        ] {
            let err = SweepSpec::from_toml(&grid(&format!("range = {range}"))).unwrap_err();
            assert!(err.to_string().contains(needle), "{range}: {err}");
        }
        SweepSpec::from_toml(&grid(
            "range = { start = 0.0, stop = 1.0, steps = 1000000 }",
        ))
        .unwrap();
    }

    #[test]
    fn distributions_check_their_bounds() {
        let monte_carlo = |d: &str| {
            SweepSpec::from_toml(&format!(
                "scenario = \"case3\"\nmode = \"monte_carlo\"\nruns = 2000\nseed = 9\n\
                 [[parameters]]\nkey = \"k\"\ndistribution = {d}"
            ))
        };
        for bad in [
            "{ kind = \"uniform\", low = 1.0, high = 1.0 }",
            "{ kind = \"uniform\", low = 0.0, high = inf }",
            "{ kind = \"log_uniform\", low = 0.0, high = 1.0 }",
            "{ kind = \"log_uniform\", low = 2.0, high = 1.0 }",
            "{ kind = \"log_uniform\", low = nan, high = 1.0 }",
            "{ kind = \"normal\", mean = 0.0, std = -0.1 }",
            "{ kind = \"normal\", mean = inf, std = 0.1 }",
            "{ kind = \"integer\", low = 3, high = 2 }",
        ] {
            let err = monte_carlo(bad).unwrap_err();
            assert!(err.to_string().contains("is invalid"), "{bad}: {err}");
        }
        // Log-uniform: within the bounds, uniform in the logarithm (mean of log10 = 0 on
        // [0.1, 10]).
        let plan = monte_carlo("{ kind = \"log_uniform\", low = 0.1, high = 10.0 }")
            .unwrap()
            .plan()
            .unwrap();
        let values = floats(&plan, 0);
        assert!(values.iter().all(|v| (0.1..10.0).contains(v)));
        let mean_log = values.iter().map(|v| v.log10()).sum::<f64>() / values.len() as f64;
        assert!(mean_log.abs() < 0.05, "mean log10 {mean_log}");
        assert!(values.iter().any(|&v| v < 0.2) && values.iter().any(|&v| v > 5.0));
        // Normal: its mean and standard deviation.
        let plan = monte_carlo("{ kind = \"normal\", mean = 2.0, std = 0.5 }")
            .unwrap()
            .plan()
            .unwrap();
        let values = floats(&plan, 0);
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let std =
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64).sqrt();
        assert!(
            (mean - 2.0).abs() < 0.05 && (std - 0.5).abs() < 0.05,
            "{mean} {std}"
        );
        // Integer: both ends of low..=high, nothing outside.
        let plan = monte_carlo("{ kind = \"integer\", low = -1, high = 1 }")
            .unwrap()
            .plan()
            .unwrap();
        let mut seen: Vec<i64> = plan
            .iter()
            .map(|r| r.swept[0].value.as_integer().unwrap())
            .collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen, [-1, 0, 1]);
        monte_carlo("{ kind = \"integer\", low = 4, high = 4 }").unwrap();
        monte_carlo("{ kind = \"normal\", mean = 0.0, std = 0.0 }").unwrap();
    }

    #[test]
    fn monte_carlo_draws_listed_values_and_range_points_and_counts_its_runs() {
        let text = r#"
            scenario = "case3"
            mode = "monte_carlo"
            runs = 400
            [[parameters]]
            key = "a"
            values = ["x", "y"]
            [[parameters]]
            key = "b"
            range = { start = 0.0, stop = 1.0, steps = 3 }
            "#;
        let plan = SweepSpec::from_toml(text).unwrap().plan().unwrap();
        assert_eq!(plan.len(), 400);
        assert!(plan.iter().enumerate().all(|(i, r)| r.index == i));
        let mut a: Vec<&str> = plan
            .iter()
            .map(|r| r.swept[0].value.as_str().unwrap())
            .collect();
        a.sort();
        a.dedup();
        assert_eq!(a, ["x", "y"]);
        let mut b = floats(&plan, 1);
        b.sort_by(f64::total_cmp);
        b.dedup();
        assert_eq!(b, [0.0, 0.5, 1.0]);
        for (runs, needle) in [
            ("runs = 0", "runs = 0"),
            ("runs = 1000001", "at most 1000000"),
        ] {
            let err = SweepSpec::from_toml(&text.replace("runs = 400", runs)).unwrap_err();
            assert!(err.to_string().contains(needle), "{runs}: {err}");
        }
        SweepSpec::from_toml(&text.replace("runs = 400", "runs = 1000000")).unwrap();
    }

    #[test]
    fn a_grid_counts_its_runs_and_a_bad_key_is_named() {
        let err = SweepSpec::from_toml(
            "scenario = \"case3\"\nruns = 3\n[[parameters]]\nkey = \"k\"\nvalues = [1]",
        )
        .unwrap_err();
        assert!(
            err.to_string()
                .contains("only a Monte Carlo sweep takes runs"),
            "{err}"
        );
        let huge = "scenario = \"case3\"\n[[parameters]]\nkey = \"a\"\nrange = { start = 0.0, stop = 1.0, steps = 1000 }\n\
                    [[parameters]]\nkey = \"b\"\nrange = { start = 0.0, stop = 1.0, steps = 1001 }";
        let err = SweepSpec::from_toml(huge).unwrap().plan().unwrap_err();
        assert!(err.to_string().contains("more than 1000000 runs"), "{err}");
        let exact = huge.replace("steps = 1001", "steps = 1000");
        assert_eq!(
            SweepSpec::from_toml(&exact).unwrap().plan().unwrap().len(),
            1_000_000
        );
        let err =
            SweepSpec::from_toml(&grid("values = [1]").replace("key = \"k\"", "key = \"a..b\""))
                .unwrap_err();
        assert!(
            err.to_string().starts_with("parameters: key `a..b`:"),
            "{err}"
        );
        let spec = SweepSpec::from_toml(&format!(
            "{}\n[set]\n\"sim.duration\" = 2.0\n\"nominal.kappa\" = 0.5",
            grid("values = [1]")
        ))
        .unwrap();
        let fixed: Vec<(String, f64)> = spec
            .fixed_overrides()
            .into_iter()
            .map(|o| (o.key, o.value.as_float().unwrap()))
            .collect();
        assert_eq!(
            fixed,
            [
                ("nominal.kappa".to_string(), 0.5),
                ("sim.duration".to_string(), 2.0)
            ]
        );
    }

    #[test]
    fn a_normal_draw_is_the_box_muller_value_of_its_runs_stream() {
        // Run 0 of seed 9 draws from ChaCha8 seeded with 9, stream 0: z = sqrt(-2 ln u1)
        // cos(2 pi u2) (Box and Muller, 1958), u1 taken in (0, 1]; the value is mean + std z.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        rng.set_stream(0);
        let u1 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
        assert!(z.abs() > 1e-3, "too small a draw to tell + from -: {z}");
        let plan = SweepSpec::from_toml(
            "scenario = \"case3\"\nmode = \"monte_carlo\"\nruns = 1\nseed = 9\n[[parameters]]\n\
             key = \"k\"\ndistribution = { kind = \"normal\", mean = 2.0, std = 0.5 }",
        )
        .unwrap()
        .plan()
        .unwrap();
        let expected = 2.0 + 0.5 * z;
        assert!(
            (floats(&plan, 0)[0] - expected).abs() < 1e-15,
            "{plan:?} vs {expected}"
        );
        // A log-uniform range must be a range: equal bounds are refused, as for uniform.
        let equal = SweepSpec::from_toml(
            "scenario = \"case3\"\nmode = \"monte_carlo\"\nruns = 1\n[[parameters]]\n\
             key = \"k\"\ndistribution = { kind = \"log_uniform\", low = 1.0, high = 1.0 }",
        );
        assert!(equal.unwrap_err().to_string().contains("is invalid"));
    }
}
