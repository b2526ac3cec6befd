//! Recording: every k-th sample into preallocated column vectors, or streamed as CSV rows.
//!
//! Columns, in order (`i` the coordinate, base 0): `t`, `q{i}`, `qdot{i}`, `qd{i}`,
//! `qdot_d{i}`, `e{i}`, `edot{i}`, `s{i}`, `tau{i}`, then the controller's estimator signals
//! when it has them: `rho_hat{i}`, `N_hat{i}`, `Gamma_hat{i}` (disturbance estimate),
//! `w_norm{i}` (network weight norm), `z{i}` (reaching-law state, the super-twisting integral). `s{i}` is always present (NaN for a controller without a
//! sliding variable, such as open loop). The column set is fixed by the first sample.

use crate::runner::{Observer, ObserverError, Sample};
use spacearm_control::Signals;
use std::io::Write;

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

    /// The column names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|c| c.name.as_str())
    }
}

/// Which optional signal groups a recording carries, fixed at the first sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Layout {
    n: usize,
    rho_hat: bool,
    n_hat: bool,
    gamma_hat: bool,
    w_norm: bool,
    z: bool,
}

#[inline]
fn nan_or<const N: usize>(v: &Option<spacearm_model::Vector<N>>, i: usize) -> f64 {
    v.as_ref().map_or(f64::NAN, |v| v[i])
}

/// Writes `v` in its shortest round-trip form: plain decimals for `1e-5 <= |v| < 1e16` (and 0),
/// exponent notation otherwise; `NaN`, `inf`, `-inf` as Rust prints them. Never allocates.
pub fn write_number(out: &mut impl std::fmt::Write, v: f64) -> std::fmt::Result {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    }
}

/// [`write_number`] into a new string.
pub fn format_number(v: f64) -> String {
    let mut s = String::new();
    // Writing into a String cannot fail.
    let _ = write_number(&mut s, v);
    s
}

/// [`write_number`] for byte writers.
pub fn write_number_io(out: &mut impl Write, v: f64) -> std::io::Result<()> {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    }
}

impl Layout {
    /// The layout for a controller whose signals look like `signals`.
    pub fn for_signals<const N: usize>(signals: &Signals<N>) -> Self {
        Self {
            n: N,
            rho_hat: signals.rho_hat.is_some(),
            n_hat: signals.n_hat.is_some(),
            gamma_hat: signals.disturbance_estimate.is_some(),
            w_norm: signals.weight_norm.is_some(),
            z: signals.reaching_state.is_some(),
        }
    }

    /// Column names in order.
    pub fn names(&self) -> Vec<String> {
        let mut names = vec!["t".to_string()];
        let mut group = |prefix: &str| {
            for i in 0..self.n {
                names.push(format!("{prefix}{i}"));
            }
        };
        for prefix in ["q", "qdot", "qd", "qdot_d", "e", "edot", "s", "tau"] {
            group(prefix);
        }
        if self.rho_hat {
            group("rho_hat");
        }
        if self.n_hat {
            group("N_hat");
        }
        if self.gamma_hat {
            group("Gamma_hat");
        }
        if self.w_norm {
            group("w_norm");
        }
        if self.z {
            group("z");
        }
        names
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        1 + self.n
            * (8 + self.rho_hat as usize
                + self.n_hat as usize
                + self.gamma_hat as usize
                + self.w_norm as usize
                + self.z as usize)
    }

    /// Calls `put` with every value of the row for `sample`, in column order.
    #[inline]
    pub fn row<const N: usize>(&self, sample: &Sample<N>, mut put: impl FnMut(f64)) {
        put(sample.t);
        for v in [
            &sample.q,
            &sample.qdot,
            &sample.q_d,
            &sample.qdot_d,
            &sample.e,
            &sample.edot,
        ] {
            v.iter().for_each(|&x| put(x));
        }
        (0..N).for_each(|i| put(nan_or(&sample.signals.s, i)));
        sample.tau.iter().for_each(|&x| put(x));
        let sig = &sample.signals;
        for (on, v) in [
            (self.rho_hat, &sig.rho_hat),
            (self.n_hat, &sig.n_hat),
            (self.gamma_hat, &sig.disturbance_estimate),
            (self.w_norm, &sig.weight_norm),
            (self.z, &sig.reaching_state),
        ] {
            if on {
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

impl<const N: usize> Observer<N> for Recorder {
    fn needs_signals(&self, index: u64, is_final: bool) -> bool {
        index % self.every == 0 || is_final
    }

    fn observe(&mut self, sample: &Sample<N>) -> Result<(), ObserverError> {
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

impl<const N: usize, W: Write> Observer<N> for CsvStream<W> {
    fn needs_signals(&self, index: u64, is_final: bool) -> bool {
        index % self.every == 0 || is_final
    }

    fn observe(&mut self, sample: &Sample<N>) -> Result<(), ObserverError> {
        if !is_recorded(sample, self.every) {
            return Ok(());
        }
        let io = |e: std::io::Error| ObserverError(format!("CSV stream: {e}"));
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
