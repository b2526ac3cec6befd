//! Numbers as text, in one place: what the result files write and what messages echo.
//!
//! Two notations, each for its readers:
//! - [`format_number`] (and [`write_number`], [`NumberBuffer`]): the result files (time series,
//!   summaries, sweep tables and rows). The shortest text that reads back as the same `f64`, in
//!   Rust's notation: plain decimals for `1e-5 <= |v| < 1e16` (and 0), exponent notation
//!   otherwise, and `NaN`, `inf`, `-inf` (what pandas, polars and numpy read);
//! - [`echo_number`] and [`echo_list`]: a value echoed in a message about a scenario file, as
//!   the file would write it (`nan`, `inf`, `-inf` are TOML's spellings), lists shortened past
//!   [`MAX_ECHO`](crate::values::MAX_ECHO) characters;
//! - [`format_count`] and [`format_bytes`]: sizes in messages (`1e9` steps, `2 GiB`).
//!
//! The report writes its own tables with fixed precision; where it needs a number in full it
//! calls [`format_number`].

use std::io::Write;

use crate::values::MAX_ECHO;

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

/// An optional number as the result tables write it: [`format_number`], or empty for `None`.
pub fn format_optional(v: Option<f64>) -> String {
    v.map(format_number).unwrap_or_default()
}

/// A number as a scenario file writes it, for messages: `nan`, `inf`, `-inf`, else Rust's
/// `Display` (`0.25`, `-3`, `100000000000000000000`).
pub fn echo_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v}")
    }
}

/// A list of numbers as a scenario file writes it, for messages (shortened past [`MAX_ECHO`]
/// characters, with `… (N values)]`).
pub fn echo_list(v: &[f64]) -> String {
    let mut out = String::from("[");
    for (i, &x) in v.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        // Room for the `… (N values)]` suffix within MAX_ECHO characters.
        if out.len() > MAX_ECHO - 24 {
            out.push_str(&format!("… ({} values)", v.len()));
            break;
        }
        out.push_str(&echo_number(x));
    }
    out.push(']');
    out
}

/// A size in bytes for a message: `2 GiB`, `19.6 GiB`, `512 B`.
pub fn format_bytes(bytes: f64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < UNITS.len() {
        v /= 1024.0;
        unit += 1;
    }
    if unit == 0 || v.fract() == 0.0 {
        format!("{v:.0} {}", UNITS[unit])
    } else {
        format!("{v:.1} {}", UNITS[unit])
    }
}

/// A count for a message: `1000000000` as `1e9`, small counts as they are.
pub fn format_count(n: f64) -> String {
    if n < 1e6 {
        format!("{n:.0}")
    } else {
        let s = format!("{n:.3e}");
        // 1.000e9 -> 1e9, 2.500e13 -> 2.5e13
        match s.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => s,
        }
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
            assert_eq!(format_optional(Some(v)), reference(v));
        }
        assert_eq!(format_optional(None), "");
    }

    #[test]
    fn numbers_are_echoed_as_a_scenario_file_writes_them() {
        assert_eq!(echo_number(f64::NAN), "nan");
        assert_eq!(echo_number(f64::INFINITY), "inf");
        assert_eq!(echo_number(f64::NEG_INFINITY), "-inf");
        assert_eq!(echo_number(0.25), "0.25");
        assert_eq!(echo_number(-3.0), "-3");
        let many: Vec<f64> = (0..40).map(f64::from).collect();
        let listed = echo_list(&many);
        assert!(listed.starts_with("[0, 1, 2, "), "{listed}");
        assert!(listed.ends_with("… (40 values)]"), "{listed}");
        assert!(listed.chars().count() <= MAX_ECHO, "{listed}");
        assert_eq!(echo_list(&[0.5, f64::NAN]), "[0.5, nan]");
        assert_eq!(echo_list(&[]), "[]");
    }
}
