//! Recording: every k-th sample into preallocated column vectors, or streamed as CSV rows.
//!
//! Columns, in order: [`TIME_COLUMN`], then one group per [`Signal`] with one column per
//! coordinate (`q0`, `q1`, …): the [`Signal::ALWAYS`] groups, then those of
//! [`Signal::OPTIONAL`] that the controller has. `s{i}` is always present (NaN for a controller
//! without a sliding variable, such as open loop). The column set is fixed by the first sample.
//! [`Signal`] is the one list of column names: the recorder writes it and figures read it.

use crate::numbers::write_number_io;
use crate::simulation::{Monitor, MonitorError, Sample};
use spacearm_control::{Signals, Vector};
use std::io::Write;

/// Name of the time column (s).
pub const TIME_COLUMN: &str = "t";

/// A recorded signal: one column per coordinate, named `{prefix}{i}` (`i` from 0, the base).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// Coordinates `q` (rad): the plant's true state ([`Sample::q`]).
    Q,
    /// Rates `qdot` (rad/s): the plant's true state.
    Qdot,
    /// Reference `q_d` (rad).
    QDesired,
    /// Reference rate `qdot_d` (rad/s).
    QdotDesired,
    /// Tracking error `e = q - q_d` (rad).
    Error,
    /// Error rate `edot` (rad/s).
    ErrorRate,
    /// Sliding variable `s` (NaN without one).
    Sliding,
    /// Applied torque `tau` (N·m).
    Torque,
    /// Uncertainty bound `rho_hat` (or fixed `rho`) (rad/s²).
    RhoHat,
    /// Compensation gain `N_hat` (or fixed `N`) (1/s²).
    NHat,
    /// Monitor estimate `Gamma_hat` of the lumped uncertainty (rad/s²).
    GammaHat,
    /// Euclidean norm of each coordinate's network weights (rad/s²).
    WeightNorm,
    /// Reaching-law state, the super-twisting integral `z` (rad/s²).
    ReachingState,
}

impl Signal {
    /// The groups every recording has, in column order.
    pub const ALWAYS: [Signal; 8] = [
        Signal::Q,
        Signal::Qdot,
        Signal::QDesired,
        Signal::QdotDesired,
        Signal::Error,
        Signal::ErrorRate,
        Signal::Sliding,
        Signal::Torque,
    ];

    /// The controller's estimator signals, recorded when it has them, in column order.
    pub const OPTIONAL: [Signal; 5] = [
        Signal::RhoHat,
        Signal::NHat,
        Signal::GammaHat,
        Signal::WeightNorm,
        Signal::ReachingState,
    ];

    /// Column-name prefix, e.g. `"qdot"`.
    pub const fn prefix(self) -> &'static str {
        match self {
            Signal::Q => "q",
            Signal::Qdot => "qdot",
            Signal::QDesired => "qd",
            Signal::QdotDesired => "qdot_d",
            Signal::Error => "e",
            Signal::ErrorRate => "edot",
            Signal::Sliding => "s",
            Signal::Torque => "tau",
            Signal::RhoHat => "rho_hat",
            Signal::NHat => "N_hat",
            Signal::GammaHat => "Gamma_hat",
            Signal::WeightNorm => "w_norm",
            Signal::ReachingState => "z",
        }
    }

    /// The column name of coordinate `i`, e.g. `q0`.
    pub fn column(self, i: usize) -> String {
        format!("{}{i}", self.prefix())
    }

    /// An optional signal's value in `signals` (`None` for the groups every recording has).
    fn of<const N: usize>(self, signals: &Signals<N>) -> Option<&Option<Vector<N>>> {
        match self {
            Signal::RhoHat => Some(&signals.rho_hat),
            Signal::NHat => Some(&signals.n_hat),
            Signal::GammaHat => Some(&signals.disturbance_estimate),
            Signal::WeightNorm => Some(&signals.weight_norm),
            Signal::ReachingState => Some(&signals.reaching_state),
            _ => None,
        }
    }
}

/// One named column of a recorded time series.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Column {
    /// Column name, e.g. `q0`, `tau2`, `rho_hat1`.
    pub name: String,
    /// One value per recorded row.
    pub values: Vec<f64>,
}

/// A recorded run as plain column vectors of equal length; `t` first.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TimeSeries {
    /// The columns, `t` first.
    pub columns: Vec<Column>,
}

impl TimeSeries {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column with this name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }

    /// The time column (s), if anything was recorded.
    pub fn time(&self) -> Option<&[f64]> {
        self.column(TIME_COLUMN)
    }

    /// The column of `signal` for coordinate `i`, if it was recorded.
    pub fn signal(&self, signal: Signal, i: usize) -> Option<&[f64]> {
        self.column(&signal.column(i))
    }

    /// The column names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|c| c.name.as_str())
    }

    /// Rows `0, k, 2k, …` and the last row (as a [`Recorder`] keeps the final sample): the same
    /// run recorded `k` times less often. `k = 1` (or 0) keeps every row.
    pub fn every_nth_row(&self, k: usize) -> TimeSeries {
        let last = self.len().saturating_sub(1);
        let keep = |r: usize| k <= 1 || r % k == 0 || r == last;
        TimeSeries {
            columns: self
                .columns
                .iter()
                .map(|c| Column {
                    name: c.name.clone(),
                    values: c
                        .values
                        .iter()
                        .enumerate()
                        .filter(|&(r, _)| keep(r))
                        .map(|(_, &v)| v)
                        .collect(),
                })
                .collect(),
        }
    }
}

/// Which optional signal groups a recording carries (in [`Signal::OPTIONAL`] order), fixed at
/// the first sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Layout {
    n: usize,
    optional: [bool; Signal::OPTIONAL.len()],
}

#[inline]
fn nan_or<const N: usize>(v: &Option<Vector<N>>, i: usize) -> f64 {
    v.as_ref().map_or(f64::NAN, |v| v[i])
}

impl Layout {
    /// The layout for a controller whose signals look like `signals`.
    pub fn for_signals<const N: usize>(signals: &Signals<N>) -> Self {
        Self {
            n: N,
            optional: Signal::OPTIONAL.map(|g| g.of(signals).is_some_and(Option::is_some)),
        }
    }

    /// The recorded signal groups, in column order.
    pub fn groups(&self) -> impl Iterator<Item = Signal> + '_ {
        let optional = Signal::OPTIONAL
            .into_iter()
            .zip(self.optional)
            .filter_map(|(g, on)| on.then_some(g));
        Signal::ALWAYS.into_iter().chain(optional)
    }

    /// Column names in order.
    pub fn names(&self) -> Vec<String> {
        let mut names = vec![TIME_COLUMN.to_string()];
        for group in self.groups() {
            names.extend((0..self.n).map(|i| group.column(i)));
        }
        names
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        1 + self.n * self.groups().count()
    }

    /// Calls `put` with every value of the row for `sample`, in column order.
    #[inline]
    pub fn row<const N: usize>(&self, sample: &Sample<N>, mut put: impl FnMut(f64)) {
        put(sample.t);
        for group in Signal::ALWAYS {
            let values = match group {
                Signal::Q => &sample.q,
                Signal::Qdot => &sample.qdot,
                Signal::QDesired => &sample.q_d,
                Signal::QdotDesired => &sample.qdot_d,
                Signal::Error => &sample.e,
                Signal::ErrorRate => &sample.edot,
                Signal::Torque => &sample.tau,
                _ => {
                    // The sliding variable, NaN for a controller without one.
                    (0..N).for_each(|i| put(nan_or(&sample.signals.s, i)));
                    continue;
                }
            };
            values.iter().for_each(|&x| put(x));
        }
        for (group, on) in Signal::OPTIONAL.into_iter().zip(self.optional) {
            if let (true, Some(v)) = (on, group.of(&sample.signals)) {
                (0..N).for_each(|i| put(nan_or(v, i)));
            }
        }
    }
}

/// Whether sample `index` is recorded with `every`: every k-th sample from 0, and the final one.
#[inline]
pub fn is_recorded<const N: usize>(sample: &Sample<N>, every: u64) -> bool {
    sample.index % every == 0 || sample.is_final
}

/// Records every `every`-th sample (and the final one) into column vectors preallocated for
/// the whole run: pushing a row never reallocates.
#[derive(Clone, Debug)]
pub struct Recorder {
    every: u64,
    capacity: usize,
    layout: Option<Layout>,
    series: TimeSeries,
}

impl Recorder {
    /// A recorder keeping every `every`-th sample (`every >= 1`; 0 is treated as 1) of a run
    /// with `periods` control periods (`T / Tc`).
    pub fn new(every: u64, periods: u64) -> Self {
        let every = every.max(1);
        let capacity = (periods / every) as usize + 2;
        Self {
            every,
            capacity,
            layout: None,
            series: TimeSeries::default(),
        }
    }

    /// The recording so far.
    pub fn series(&self) -> &TimeSeries {
        &self.series
    }

    /// The recording.
    pub fn into_series(self) -> TimeSeries {
        self.series
    }
}

impl<const N: usize> Monitor<N> for Recorder {
    fn needs_signals(&self, index: u64, is_final: bool) -> bool {
        index % self.every == 0 || is_final
    }

    fn watch(&mut self, sample: &Sample<N>) -> Result<(), MonitorError> {
        if !is_recorded(sample, self.every) {
            return Ok(());
        }
        let layout = match self.layout {
            Some(layout) => layout,
            None => {
                // First recorded sample: fix the columns and allocate them, once.
                let layout = Layout::for_signals(&sample.signals);
                self.series.columns = layout
                    .names()
                    .into_iter()
                    .map(|name| Column {
                        name,
                        values: Vec::with_capacity(self.capacity),
                    })
                    .collect();
                self.layout = Some(layout);
                layout
            }
        };
        let mut columns = self.series.columns.iter_mut();
        layout.row(sample, |v| {
            if let Some(c) = columns.next() {
                c.values.push(v);
            }
        });
        Ok(())
    }
}

/// Streams every `every`-th sample (and the final one) as CSV rows to a writer, header first.
/// Numbers are written in Rust's shortest round-trip form; formatting never allocates.
pub struct CsvStream<W: Write> {
    every: u64,
    layout: Option<Layout>,
    out: W,
}

impl<W: Write> CsvStream<W> {
    /// A stream writing to `out` (wrap files in a `BufWriter`).
    pub fn new(out: W, every: u64) -> Self {
        Self {
            every: every.max(1),
            layout: None,
            out,
        }
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<const N: usize, W: Write> Monitor<N> for CsvStream<W> {
    fn needs_signals(&self, index: u64, is_final: bool) -> bool {
        index % self.every == 0 || is_final
    }

    fn watch(&mut self, sample: &Sample<N>) -> Result<(), MonitorError> {
        if !is_recorded(sample, self.every) {
            return Ok(());
        }
        let io = |e: std::io::Error| MonitorError(format!("CSV stream: {e}"));
        let layout = match self.layout {
            Some(l) => l,
            None => {
                let l = Layout::for_signals(&sample.signals);
                writeln!(self.out, "{}", l.names().join(",")).map_err(io)?;
                self.layout = Some(l);
                l
            }
        };
        let mut first = true;
        let mut result = Ok(());
        let out = &mut self.out;
        layout.row(sample, |v| {
            if result.is_ok() {
                if !first {
                    result = out.write_all(b",");
                }
                first = false;
                if result.is_ok() {
                    result = write_number_io(out, v);
                }
            }
        });
        result.map_err(io)?;
        writeln!(self.out).map_err(io)
    }
}
