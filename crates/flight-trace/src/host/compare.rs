//! Comparing two torque files bit for bit.

use anyhow::{Result, ensure};

use crate::format::{FileKind, HEADER_BYTES};
use crate::host::record::read_header;

/// The first torque that differs between two files.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mismatch {
    /// Sample index.
    pub sample: usize,
    /// Coordinate.
    pub coordinate: usize,
    /// The expected (host) torque (N·m).
    pub expected: f64,
    /// The torque found (N·m).
    pub found: f64,
}

/// The outcome of comparing two torque files of the same trace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// Samples compared.
    pub samples: usize,
    /// Samples with at least one torque that differs in any bit.
    pub differing_samples: usize,
    /// The first difference.
    pub first: Option<Mismatch>,
}

impl Comparison {
    /// Whether every torque is equal bit for bit.
    pub fn identical(&self) -> bool {
        self.differing_samples == 0
    }
}

/// Compares the torques `found` with `expected` bit for bit; the headers (controller, size,
/// samples, period) must agree.
pub fn compare(expected: &[u8], found: &[u8]) -> Result<Comparison> {
    let a = read_header(expected, FileKind::Torques)?;
    let b = read_header(found, FileKind::Torques)?;
    ensure!(
        a == b,
        "the torque files are of different runs: {a:?} and {b:?}"
    );
    let record = a.record_bytes();
    let mut comparison = Comparison {
        samples: a.samples as usize,
        differing_samples: 0,
        first: None,
    };
    let value = |bytes: &[u8], i: usize| {
        f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().expect("8 bytes"))
    };
    let pairs = expected[HEADER_BYTES..]
        .chunks_exact(record)
        .zip(found[HEADER_BYTES..].chunks_exact(record));
    for (sample, (x, y)) in pairs.enumerate() {
        if x == y {
            continue;
        }
        comparison.differing_samples += 1;
        if comparison.first.is_none() {
            let coordinate = (0..a.n as usize)
                .find(|&i| x[8 * i..8 * i + 8] != y[8 * i..8 * i + 8])
                .expect("a differing value");
            comparison.first = Some(Mismatch {
                sample,
                coordinate,
                expected: value(x, coordinate),
                found: value(y, coordinate),
            });
        }
    }
    Ok(comparison)
}
