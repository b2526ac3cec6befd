//! Recording: every k-th sample into preallocated column vectors, or streamed as CSV rows.
//!
//! Columns, in order: [`TIME_COLUMN`], then one group per [`Signal`] with one column per
//! coordinate (`q0`, `q1`, …): the [`Signal::ALWAYS`] groups, then those of
//! [`Signal::OPTIONAL`] that the controller has. `s{i}` is always present (NaN for a controller
//! without a sliding variable, such as open loop). The column set is fixed by the first sample.
//! [`Signal`] is the one list of column names: the recorder writes it and figures read it.

use crate::runner::{Observer, ObserverError, Sample};
use spacearm_control::{Signals, Vector};
use std::io::Write;

/// Name of the time column (s).
pub const TIME_COLUMN: &str = "t";

/// A recorded signal: one column per coordinate, named `{prefix}{i}` (`i` from 0, the base).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Signal {
    /// Measured coordinates `q` (rad).
    Q,
    /// Measured rates `qdot` (rad/s).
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
    /// Observer estimate `Gamma_hat` of the lumped uncertainty (rad/s²).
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

/// Writes `v` in its shortest round-trip form: plain decimals for `1e-5 <= |v| < 1e16` (and 0),
/// exponent notation otherwise; `NaN`, `inf`, `-inf` as Rust prints them. Never allocates.
pub fn write_number(out: &mut impl std::fmt::Write, v: f64) -> std::fmt::Result {
    out.write_str(NumberBuffer::new().format(v))
}

/// [`write_number`] into a new string.
pub fn format_number(v: f64) -> String {
    NumberBuffer::new().format(v).to_owned()
}

/// [`write_number`] for byte writers.
pub fn write_number_io(out: &mut impl Write, v: f64) -> std::io::Result<()> {
    out.write_all(NumberBuffer::new().format(v).as_bytes())
}

/// Whether Rust writes finite `v` in plain notation (`0.00001` up to `1e16`, exclusive).
fn is_plain(v: f64) -> bool {
    v == 0.0 || (1e-5..1e16).contains(&v.abs())
}

/// Where zmij's exponent starts: its `e` is 3 to 5 bytes from the end (`e-7`, `e+16`, `e-300`).
fn exponent_at(digits: &[u8]) -> Option<usize> {
    let n = digits.len();
    (3..=5)
        .filter(|&k| n > k)
        .map(|k| n - k)
        .find(|&i| digits[i] == b'e')
}

/// Formats numbers as [`write_number`] does, on the stack: the shortest round-trip digits come
/// from `zmij` (several times faster than `core::fmt`), rewritten into Rust's notation (`20`, not
/// `20.0`; `1.5e-7`, not `1.5e-07`). The text is `format!("{v}")` (or `"{v:e}"` outside the plain
/// range) except, rarely, in the last digit when two shortest forms are equally near `v`
/// (`2127524128142182.2` for `core::fmt`'s `…182.3`); both read back as `v` (tested against
/// `core::fmt` on random bit patterns).
pub struct NumberBuffer {
    digits: zmij::Buffer,
    text: [u8; 32],
}

impl Default for NumberBuffer {
    fn default() -> Self {
        Self::new()
    }
}

impl NumberBuffer {
    /// An empty buffer.
    pub fn new() -> Self {
        Self {
            digits: zmij::Buffer::new(),
            text: [0; 32],
        }
    }

    /// The text of `v` (see [`write_number`]).
    pub fn format(&mut self, v: f64) -> &str {
        // Only ASCII is ever written.
        core::str::from_utf8(self.bytes(v)).unwrap_or("NaN")
    }

    /// [`NumberBuffer::format`] as bytes, without the UTF-8 check (the result files' hot path).
    pub fn bytes(&mut self, v: f64) -> &[u8] {
        if v.is_nan() {
            return b"NaN";
        }
        if v.is_infinite() {
            return if v > 0.0 { b"inf" } else { b"-inf" };
        }
        let plain = is_plain(v);
        let digits = self.digits.format_finite(v).as_bytes();
        match (exponent_at(digits), plain) {
            // zmij writes integers in its plain range as `20.0`; Rust as `20`.
            (None, true) => digits.strip_suffix(b".0").unwrap_or(digits),
            // zmij writes exponents as `e+16`; Rust as `e16` (and `e-7` alike).
            (Some(i), false) => {
                let mantissa = &digits[..i];
                let (negative, mut magnitude) = match &digits[i + 1..] {
                    [b'-', rest @ ..] => (true, rest),
                    [b'+', rest @ ..] => (false, rest),
                    rest => (false, rest),
                };
                while let [b'0', rest @ ..] = magnitude {
                    magnitude = rest;
                }
                let mut len = mantissa.len();
                self.text[..len].copy_from_slice(mantissa);
                self.text[len] = b'e';
                len += 1;
                if negative {
                    self.text[len] = b'-';
                    len += 1;
                }
                self.text[len..len + magnitude.len()].copy_from_slice(magnitude);
                &self.text[..len + magnitude.len()]
            }
            // The two notations' ranges disagree (never seen, and tested): zmij's own text,
            // which reads back as `v` all the same.
            _ => digits,
        }
    }

    /// Whether zmij's digits of finite `v` are rewritten into Rust's notation (always, tested).
    #[cfg(test)]
    fn is_rewritten(&mut self, v: f64) -> bool {
        let digits = self.digits.format_finite(v).as_bytes();
        exponent_at(digits).is_some() != is_plain(v)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The notation `write_number` documents, written with `core::fmt` (the reference).
    fn reference(v: f64) -> String {
        if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&v.abs()) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    #[test]
    fn numbers_are_written_as_core_fmt_writes_them() {
        let mut edges = vec![
            0.0,
            -0.0,
            1.0,
            -20.0,
            0.1,
            1e-5,
            1e-5_f64.next_down(),
            9.999_999_999_999_998e15,
            1e16,
            1e16_f64.next_down(),
            1e15,
            123_456_789.0,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            1.5e-7,
            2.5e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        // Every power of ten and its neighbours, where the notation switches.
        for k in -320..=308 {
            let p: f64 = format!("1e{k}").parse().unwrap();
            edges.extend([p, p.next_up(), p.next_down(), -p]);
        }
        // Random bit patterns (xorshift64*), and random values of a typical magnitude.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            state.wrapping_mul(0x2545_f491_4f6c_dd1d)
        };
        for _ in 0..200_000 {
            edges.push(f64::from_bits(next()));
            let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
            edges.push((u - 0.5) * 10f64.powi((next() % 24) as i32 - 12));
        }
        let mut buffer = NumberBuffer::new();
        let mut ties = 0;
        for v in edges {
            // zmij's notation is rewritten for every finite value, never left as zmij wrote it
            // (which reads back too, but is not Rust's notation).
            assert!(
                !v.is_finite() || buffer.is_rewritten(v),
                "{v:e} is left in zmij's notation"
            );
            let (ours, theirs) = (buffer.format(v), reference(v));
            if ours == theirs {
                continue;
            }
            // A tie between two shortest forms: same length and notation, last digit apart,
            // and both read back as `v`.
            let digit_at = ours.find('e').unwrap_or(ours.len()) - 1;
            let same_but_last = ours.len() == theirs.len()
                && ours[..digit_at] == theirs[..digit_at]
                && ours[digit_at + 1..] == theirs[digit_at + 1..];
            let read_back = |text: &str| text.parse::<f64>().map(f64::to_bits);
            assert!(
                same_but_last
                    && read_back(ours) == Ok(v.to_bits())
                    && read_back(&theirs) == Ok(v.to_bits()),
                "bits {:#x}: {ours} against core::fmt's {theirs}",
                v.to_bits()
            );
            ties += 1;
        }
        // Ties are rare (64 of these 600 000 values when written): only doubles whose exact
        // decimal expansion ends right between two 17-digit forms.
        assert!(ties < 600, "{ties} ties");
    }

    #[test]
    fn every_writer_writes_the_same_text() {
        for v in [0.25, -3e-9, 7e20, f64::NAN] {
            let mut s = String::new();
            write_number(&mut s, v).unwrap();
            let mut bytes = Vec::new();
            write_number_io(&mut bytes, v).unwrap();
            assert_eq!(s, reference(v));
            assert_eq!(format_number(v), reference(v));
            assert_eq!(String::from_utf8(bytes).unwrap(), reference(v));
        }
    }
}
