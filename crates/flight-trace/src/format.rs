//! The trace and torque files.
//!
//! Both start with the same 64-byte [`Header`] and continue with `samples` fixed-size records of
//! little-endian IEEE 754 `f64` values, so that a file is read in chunks of whole records with no
//! parsing and two torque files of the same run are equal byte for byte exactly when every torque
//! is equal bit for bit.
//!
//! | bytes | field |
//! |---|---|
//! | 0..8 | magic `b"spacearm"` |
//! | 8..12 | layout version, [`VERSION`] (`u32`) |
//! | 12..16 | [`FileKind`]: 1 trace, 2 torques (`u32`) |
//! | 16..20 | coordinates `n` (`u32`) |
//! | 20..24 | samples (`u32`) |
//! | 24..32 | control period `Tc` (s, `f64`) |
//! | 32..64 | the traced controller's name ([`crate::Traced::name`]), ASCII, NUL-padded |
//!
//! A trace record ([`sample_bytes`]) is the controller's input, `t, q, qdot, q_d, qdot_d,
//! qddot_d` (s, rad, rad/s, rad, rad/s, rad/s²); a torque record ([`torque_bytes`]) is `tau`
//! (N·m). All integers are little-endian.

use core::fmt;

use spacearm_control::ControlInput;
use spacearm_model::Vector;

/// The first eight bytes of every file.
pub const MAGIC: [u8; 8] = *b"spacearm";
/// The layout version; any change to the layout gets a new one.
pub const VERSION: u32 = 1;
/// Header size (bytes).
pub const HEADER_BYTES: usize = 64;
/// Longest controller name the header holds (bytes).
pub const NAME_BYTES: usize = 32;

/// Bytes of one trace record for `n` coordinates: `1 + 5 n` values.
pub const fn sample_bytes(n: usize) -> usize {
    8 * (1 + 5 * n)
}

/// Bytes of one torque record for `n` coordinates.
pub const fn torque_bytes(n: usize) -> usize {
    8 * n
}

/// What a file holds after its header.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// Controller inputs, one [`sample_bytes`] record per sample.
    Trace,
    /// Controller outputs, one [`torque_bytes`] record per sample.
    Torques,
}

impl FileKind {
    fn code(self) -> u32 {
        match self {
            FileKind::Trace => 1,
            FileKind::Torques => 2,
        }
    }
}

/// Why a header could not be read.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FormatError {
    /// The file does not start with [`MAGIC`].
    NotAFile,
    /// A layout version this build does not read.
    Version {
        /// The file's version.
        found: u32,
    },
    /// An unknown [`FileKind`] code.
    Kind {
        /// The code found.
        found: u32,
    },
    /// A name that is not NUL-padded ASCII of at most [`NAME_BYTES`] bytes.
    Name,
    /// A control period that is not a positive finite number (s).
    Period {
        /// The value found.
        found: f64,
    },
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FormatError::NotAFile => write!(f, "not a spacearm trace or torque file (bad magic)"),
            FormatError::Version { found } => {
                write!(f, "layout version {found}: expected {VERSION}")
            }
            FormatError::Kind { found } => {
                write!(f, "file kind {found}: expected 1 (trace) or 2 (torques)")
            }
            FormatError::Name => write!(
                f,
                "controller name: expected NUL-padded ASCII of at most {NAME_BYTES} bytes"
            ),
            FormatError::Period { found } => {
                write!(
                    f,
                    "control period {found}: expected a positive finite number (s)"
                )
            }
        }
    }
}

impl core::error::Error for FormatError {}

/// The header of a trace or torque file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Header {
    /// What follows the header.
    pub kind: FileKind,
    /// Number of coordinates `n`.
    pub n: u32,
    /// Number of records.
    pub samples: u32,
    /// Control period `Tc` (s).
    pub period: f64,
    name: [u8; NAME_BYTES],
}

impl Header {
    /// A header; `None` if `name` is not ASCII of at most [`NAME_BYTES`] bytes without NUL.
    pub fn new(kind: FileKind, name: &str, n: u32, samples: u32, period: f64) -> Option<Self> {
        let bytes = name.as_bytes();
        if bytes.len() > NAME_BYTES || !bytes.iter().all(|b| b.is_ascii() && *b != 0) {
            return None;
        }
        let mut padded = [0; NAME_BYTES];
        padded[..bytes.len()].copy_from_slice(bytes);
        Some(Self {
            kind,
            n,
            samples,
            period,
            name: padded,
        })
    }

    /// The traced controller's name.
    pub fn name(&self) -> &str {
        let len = self.name.iter().position(|&b| b == 0).unwrap_or(NAME_BYTES);
        // Checked ASCII on construction and on decoding.
        core::str::from_utf8(&self.name[..len]).unwrap_or("")
    }

    /// The same header for another kind of file (the torques of a trace).
    pub fn with_kind(mut self, kind: FileKind) -> Self {
        self.kind = kind;
        self
    }

    /// Bytes of one record of this file.
    pub fn record_bytes(&self) -> usize {
        match self.kind {
            FileKind::Trace => sample_bytes(self.n as usize),
            FileKind::Torques => torque_bytes(self.n as usize),
        }
    }

    /// The header's bytes.
    pub fn encode(&self) -> [u8; HEADER_BYTES] {
        let mut out = [0; HEADER_BYTES];
        out[..8].copy_from_slice(&MAGIC);
        out[8..12].copy_from_slice(&VERSION.to_le_bytes());
        out[12..16].copy_from_slice(&self.kind.code().to_le_bytes());
        out[16..20].copy_from_slice(&self.n.to_le_bytes());
        out[20..24].copy_from_slice(&self.samples.to_le_bytes());
        out[24..32].copy_from_slice(&self.period.to_le_bytes());
        out[32..].copy_from_slice(&self.name);
        out
    }

    /// Reads a header.
    pub fn decode(bytes: &[u8; HEADER_BYTES]) -> Result<Self, FormatError> {
        let word = |at: usize| {
            u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        };
        if bytes[..8] != MAGIC {
            return Err(FormatError::NotAFile);
        }
        if word(8) != VERSION {
            return Err(FormatError::Version { found: word(8) });
        }
        let kind = match word(12) {
            1 => FileKind::Trace,
            2 => FileKind::Torques,
            found => return Err(FormatError::Kind { found }),
        };
        let period = read_f64(&bytes[24..32]);
        if !(period.is_finite() && period > 0.0) {
            return Err(FormatError::Period { found: period });
        }
        let mut name = [0; NAME_BYTES];
        name.copy_from_slice(&bytes[32..]);
        let len = name.iter().position(|&b| b == 0).unwrap_or(NAME_BYTES);
        if !name[..len].is_ascii() || name[len..].iter().any(|&b| b != 0) {
            return Err(FormatError::Name);
        }
        Ok(Self {
            kind,
            n: word(16),
            samples: word(20),
            period,
            name,
        })
    }
}

fn read_f64(bytes: &[u8]) -> f64 {
    let mut word = [0; 8];
    word.copy_from_slice(&bytes[..8]);
    f64::from_le_bytes(word)
}

fn read_vector<const N: usize>(bytes: &[u8]) -> Vector<N> {
    Vector::<N>::from_fn(|i, _| read_f64(&bytes[8 * i..]))
}

fn write_vector<const N: usize>(v: &Vector<N>, out: &mut [u8]) {
    for (i, x) in v.iter().enumerate() {
        out[8 * i..8 * i + 8].copy_from_slice(&x.to_le_bytes());
    }
}

/// Reads one trace record (`bytes` holds at least [`sample_bytes`]`(N)` bytes).
pub fn decode_sample<const N: usize>(bytes: &[u8]) -> ControlInput<N> {
    let at = |k: usize| 8 + 8 * N * k;
    ControlInput {
        t: read_f64(bytes),
        q: read_vector(&bytes[at(0)..]),
        qdot: read_vector(&bytes[at(1)..]),
        q_d: read_vector(&bytes[at(2)..]),
        qdot_d: read_vector(&bytes[at(3)..]),
        qddot_d: read_vector(&bytes[at(4)..]),
    }
}

/// Writes one trace record into the first [`sample_bytes`]`(N)` bytes of `out`.
pub fn encode_sample<const N: usize>(input: &ControlInput<N>, out: &mut [u8]) {
    out[..8].copy_from_slice(&input.t.to_le_bytes());
    let at = |k: usize| 8 + 8 * N * k;
    write_vector(&input.q, &mut out[at(0)..]);
    write_vector(&input.qdot, &mut out[at(1)..]);
    write_vector(&input.q_d, &mut out[at(2)..]);
    write_vector(&input.qdot_d, &mut out[at(3)..]);
    write_vector(&input.qddot_d, &mut out[at(4)..]);
}

/// Reads one torque record.
pub fn decode_torque<const N: usize>(bytes: &[u8]) -> Vector<N> {
    read_vector(bytes)
}

/// Writes one torque record into the first [`torque_bytes`]`(N)` bytes of `out`.
pub fn encode_torque<const N: usize>(tau: &Vector<N>, out: &mut [u8]) {
    write_vector(tau, out);
}

#[cfg(test)]
mod tests {
    extern crate std;

    use super::*;
    use std::string::String;

    #[test]
    fn header_round_trips_and_rejects_damage() {
        let header = Header::new(FileKind::Trace, "case3-nftsmc", 3, 30_000, 1e-4).unwrap();
        let bytes = header.encode();
        let back = Header::decode(&bytes).unwrap();
        assert_eq!(back, header);
        assert_eq!(back.name(), "case3-nftsmc");
        assert_eq!(back.record_bytes(), 8 * 16);
        assert_eq!(back.with_kind(FileKind::Torques).record_bytes(), 24);

        let mut bad = bytes;
        bad[0] = b'S';
        assert_eq!(Header::decode(&bad), Err(FormatError::NotAFile));
        let mut bad = bytes;
        bad[8] = 2;
        assert_eq!(Header::decode(&bad), Err(FormatError::Version { found: 2 }));
        let mut bad = bytes;
        bad[12] = 7;
        assert_eq!(Header::decode(&bad), Err(FormatError::Kind { found: 7 }));
        let mut bad = bytes;
        bad[24..32].copy_from_slice(&(-1.0f64).to_le_bytes());
        assert_eq!(
            Header::decode(&bad),
            Err(FormatError::Period { found: -1.0 })
        );
        let mut bad = bytes;
        bad[63] = b'x'; // text after the NUL padding began
        assert_eq!(Header::decode(&bad), Err(FormatError::Name));

        assert!(Header::new(FileKind::Trace, &String::from("x").repeat(33), 3, 1, 1e-4).is_none());
        assert!(Header::new(FileKind::Trace, "a\0b", 3, 1, 1e-4).is_none());
        assert!(Header::new(FileKind::Trace, &String::from("x").repeat(32), 3, 1, 1e-4).is_some());
    }

    #[test]
    fn records_round_trip_bit_for_bit() {
        let v = |a: f64| Vector::<3>::new(a, -a, a * 1e-300);
        let input = ControlInput {
            t: 0.1 + 0.2,
            q: v(1.0 / 3.0),
            qdot: v(-0.0),
            q_d: v(f64::MIN_POSITIVE / 4.0),
            qdot_d: v(1e300),
            qddot_d: v(core::f64::consts::PI),
        };
        let mut bytes = [0u8; sample_bytes(3)];
        encode_sample(&input, &mut bytes);
        let back = decode_sample::<3>(&bytes);
        let bits = |x: &ControlInput<3>| {
            let mut all = [0u64; 16];
            all[0] = x.t.to_bits();
            for (k, w) in [x.q, x.qdot, x.q_d, x.qdot_d, x.qddot_d].iter().enumerate() {
                for i in 0..3 {
                    all[1 + 3 * k + i] = w[i].to_bits();
                }
            }
            all
        };
        assert_eq!(bits(&back), bits(&input));
        // The layout: t first, then q's three values.
        assert_eq!(&bytes[8..16], &(1.0f64 / 3.0).to_le_bytes());

        let tau = Vector::<3>::new(-0.0, 2.5, -7e-310);
        let mut bytes = [0u8; torque_bytes(3)];
        encode_torque(&tau, &mut bytes);
        let back = decode_torque::<3>(&bytes);
        assert!(
            back.iter()
                .zip(tau.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }
}
