//! The levels of a sweep of one or two keys, for its line plots and heatmaps.

use spacearm_sim::sweep::{SweepResult, percentile, value_text};
use toml::Value;

use super::{Cell, MAX_HEATMAP_LEVELS, MAX_LINE_LEVELS};

/// The levels of a sweep of one or two keys: each key's distinct values (ascending when all
/// numeric, else in order of appearance) and each run's level per key. `None` when the sweep
/// has another number of keys, too many levels, or (two keys) a combination without a run.
pub(super) struct Grid {
    /// Each key's distinct values.
    pub(super) levels: Vec<Vec<Value>>,
    /// Each run's level per key.
    at: Vec<Vec<usize>>,
}

pub(super) fn numeric(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl Grid {
    /// The levels of `result`, or `None` (see [`Grid`]).
    pub(super) fn of(result: &SweepResult) -> Option<Self> {
        let keys = result.keys.len();
        let limit = match keys {
            1 => MAX_LINE_LEVELS,
            2 => MAX_HEATMAP_LEVELS,
            _ => return None,
        };
        if result.rows.is_empty() {
            return None;
        }
        let mut levels = Vec::new();
        for k in 0..keys {
            let mut distinct: Vec<Value> = Vec::new();
            for row in &result.rows {
                let v = row.swept.get(k)?;
                if !distinct.iter().any(|d| value_text(d) == value_text(v)) {
                    distinct.push(v.clone());
                }
            }
            if distinct.len() > limit {
                return None;
            }
            if distinct.iter().all(|v| numeric(v).is_some()) {
                distinct.sort_by(|a, b| {
                    numeric(a)
                        .unwrap_or_default()
                        .total_cmp(&numeric(b).unwrap_or_default())
                });
            }
            levels.push(distinct);
        }
        let at: Vec<Vec<usize>> = result
            .rows
            .iter()
            .map(|row| {
                (0..keys)
                    .map(|k| {
                        let text = value_text(&row.swept[k]);
                        levels[k]
                            .iter()
                            .position(|d| value_text(d) == text)
                            .unwrap_or_default()
                    })
                    .collect()
            })
            .collect();
        if keys == 2 {
            let mut seen = vec![false; levels[0].len() * levels[1].len()];
            for a in &at {
                seen[a[0] * levels[1].len() + a[1]] = true;
            }
            if seen.contains(&false) {
                return None;
            }
        }
        Some(Self { levels, at })
    }

    /// The median of `cell`'s values at the level combination `want` (a prefix of the keys).
    pub(super) fn median(&self, cell: &Cell, want: &[usize]) -> (Option<f64>, usize) {
        let mut v: Vec<f64> = cell
            .values
            .iter()
            .filter(|(r, _)| self.at[*r][..want.len()] == *want)
            .map(|&(_, x)| x)
            .collect();
        v.sort_by(f64::total_cmp);
        (percentile(&v, 0.5), v.len())
    }
}
