//! Row records: finished runs of a sweep kept outside memory, one JSON line per run, in the
//! journal of a running sweep and in a shard's `shard.jsonl`.
//!
//! A rows file is UTF-8 JSON lines. The first line is a [`RowsHeader`]:
//!
//! ```json
//! {"format":"spacearm-sweep-rows/2","identity":"<32 hex digits>","scenario":"case3","runs":20,
//!  "keys":["nominal.kappa"],"metric_columns":["NFTSMC.rmse0", "..."],"shard":{"index":1,"count":3},
//!  "robot_files":[{"path":"robots/arm.urdf","xxh3":"<32 hex digits>"}]}
//! ```
//!
//! (`shard` is `null` for an unsharded sweep; `robot_files` lists the content hash of every
//! robot file the sweep's runs read, which the identity covers too.) Every further line is one
//! finished run:
//!
//! ```json
//! {"run":3,"status":"ok","error":"","swept":["0.7312096854018232"],"metrics":["0.0123",null,"NaN"],"check":"<32 hex digits>"}
//! ```
//!
//! - `swept` holds each swept value as TOML value text (`0.5`, `1`, `"rk4"`, `[1, 2]`), so a
//!   value keeps its TOML type, and a float its exact bits (shortest round-trip digits);
//! - `metrics` holds each metric column as a decimal string in shortest round-trip form (`NaN`,
//!   `inf` and `-inf` included, which JSON numbers cannot hold), or `null` where the run has none.
//!
//! - `check` is an XXH3-128 hash of the sweep's identity and the record without `check`: a row
//!   edited by hand, damaged on disk or copied from another sweep is refused with its line.
//!
//! Reading ignores a last line without its newline (a record torn by a kill). A record is
//! written with one `write` call and synced to disk before the next run is reported.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::Value;

use super::shard::Shard;
use super::{RunPlan, RunRow};
use crate::numbers::format_number;

/// The `format` of every rows file this version writes and reads.
pub const FORMAT: &str = "spacearm-sweep-rows/2";

/// The file a shard's output folder holds.
pub const SHARD_FILE: &str = "shard.jsonl";

/// Run statuses, as [`RunRow::status`] holds them.
pub const STATUSES: [&str; 3] = ["ok", "stopped", "invalid"];

/// Why row records could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// A file-system operation failed.
    #[error("{action} {}: {source}", path.display())]
    Io {
        /// What was being done.
        action: &'static str,
        /// On which path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The file holds no complete header line (it was cut off while being created).
    #[error("{}: no complete header line: this is not a spacearm rows file, or it was cut off while being created", path.display())]
    NoHeader {
        /// The file.
        path: PathBuf,
    },
    /// A complete line could not be read.
    #[error("{}: line {line}: {message}", path.display())]
    Damaged {
        /// The file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file was written for another sweep (its plan, scenario or `[set]` differ).
    #[error("{} belongs to another sweep: its identity is {found}, this sweep's is {expected} (the sweep file, its scenario or the program changed since it was written)", path.display())]
    OtherSweep {
        /// The file.
        path: PathBuf,
        /// Its identity.
        found: String,
        /// The identity it should have.
        expected: String,
    },
    /// The file was written for the same sweep, but a robot file its runs read has changed since.
    #[error("{} was written before {file} changed (its content hash was {found}, it is {expected} now): its runs are of another robot", path.display())]
    RobotFileChanged {
        /// The rows file.
        path: PathBuf,
        /// The robot file that changed.
        file: String,
        /// Its content hash when the rows were written.
        found: String,
        /// Its content hash now.
        expected: String,
    },
    /// The file was written for another shard of the same sweep.
    #[error("{} was written for {}, not for {}", path.display(), shard_name(*found), shard_name(*expected))]
    OtherShard {
        /// The file.
        path: PathBuf,
        /// Its shard.
        found: Option<Shard>,
        /// The shard it should be for.
        expected: Option<Shard>,
    },
}

fn shard_name(shard: Option<Shard>) -> String {
    shard.map_or("the whole sweep".into(), |s| format!("shard {s}"))
}

type Result<T> = std::result::Result<T, RecordError>;

pub(super) fn io<'a>(
    action: &'static str, path: &'a Path,
) -> impl FnOnce(std::io::Error) -> RecordError + 'a {
    move |source| RecordError::Io {
        action,
        path: path.to_path_buf(),
        source,
    }
}

/// The first line of a rows file: which sweep (and shard) its rows belong to and their shape.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RowsHeader {
    /// [`FORMAT`].
    pub format: String,
    /// The sweep's identity ([`super::Sweep::identity`]).
    pub identity: String,
    /// The sweep's scenario as the sweep file names it (for messages only).
    pub scenario: String,
    /// The number of runs of the whole sweep.
    pub runs: usize,
    /// Swept keys, in order.
    pub keys: Vec<String>,
    /// Metric column names, in order.
    pub metric_columns: Vec<String>,
    /// The shard these rows are for, or `None` for the whole sweep.
    pub shard: Option<Shard>,
    /// Every robot file the sweep's runs read, with the hash of its content.
    pub robot_files: Vec<FileDigest>,
}

/// A file a sweep reads, by path (as the scenario resolves it) and content hash.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDigest {
    /// The path.
    pub path: String,
    /// 32 hex digits of an XXH3-128 hash of the file's bytes, or `unreadable: <why>`.
    pub xxh3: String,
}

impl FileDigest {
    /// Hashes the file at `path` (read in pieces: any size is hashed in bounded memory).
    /// A file pinned by a sweep or a tune ([`crate::pinned`]) is hashed as it was pinned.
    pub fn of(path: &str) -> Self {
        use std::io::Read;
        if let Some(bytes) = crate::pinned::pinned(Path::new(path)) {
            return Self {
                path: path.to_string(),
                xxh3: format!("{:032x}", twox_hash::XxHash3_128::oneshot(&bytes)),
            };
        }
        let hashed = File::open(path).and_then(|mut file| {
            let mut h = twox_hash::XxHash3_128::new();
            let mut buffer = vec![0u8; 1 << 16];
            loop {
                let n = file.read(&mut buffer)?;
                if n == 0 {
                    return Ok(format!("{:032x}", h.finish_128()));
                }
                h.write(&buffer[..n]);
            }
        });
        Self {
            path: path.to_string(),
            xxh3: hashed.unwrap_or_else(|e| format!("unreadable: {e}")),
        }
    }
}

impl RowsHeader {
    /// The first robot file whose content differs between `self` (the rows as written) and
    /// `now` (the sweep as planned now): (path, hash then, hash now).
    pub fn changed_robot_file<'a>(
        &'a self, now: &'a RowsHeader,
    ) -> Option<(&'a str, &'a str, &'a str)> {
        self.robot_files.iter().find_map(|was| {
            now.robot_files
                .iter()
                .find(|f| f.path == was.path && f.xxh3 != was.xxh3)
                .map(|f| (was.path.as_str(), was.xxh3.as_str(), f.xxh3.as_str()))
        })
    }
}

impl RowsHeader {
    /// Checks that a row of run `run` with `swept` values and `metrics` metric cells belongs to
    /// this sweep.
    pub fn check_row(
        &self, run: usize, swept: usize, metrics: usize,
    ) -> std::result::Result<(), String> {
        if run >= self.runs {
            return Err(format!(
                "run {run} is not in the sweep ({} runs)",
                self.runs
            ));
        }
        if swept != self.keys.len() || metrics != self.metric_columns.len() {
            return Err(format!(
                "run {run}: {swept} swept values and {metrics} metrics, expected {} and {}",
                self.keys.len(),
                self.metric_columns.len()
            ));
        }
        Ok(())
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RowRecord {
    run: usize,
    status: String,
    error: String,
    swept: Vec<String>,
    metrics: Vec<Option<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    check: Option<String>,
}

impl RowRecord {
    /// The record's checksum for the sweep `identity`: a hash of the identity and the record's
    /// JSON without `check`.
    fn checksum(&self, identity: &str) -> String {
        let unchecked = RowRecord {
            check: None,
            run: self.run,
            status: self.status.clone(),
            error: self.error.clone(),
            swept: self.swept.clone(),
            metrics: self.metrics.clone(),
        };
        let json = serde_json::to_string(&unchecked).unwrap_or_default();
        let mut h = twox_hash::XxHash3_128::new();
        for part in [
            b"spacearm-sweep-row/1".as_slice(),
            identity.as_bytes(),
            json.as_bytes(),
        ] {
            h.write(&(part.len() as u64).to_le_bytes());
            h.write(part);
        }
        format!("{:032x}", h.finish_128())
    }
}

/// A swept value as TOML value text: its type and, for a float, its exact value survive.
pub fn value_to_text(value: &Value) -> String {
    value.to_string()
}

/// Reads [`value_to_text`]'s output back.
pub fn value_from_text(text: &str) -> std::result::Result<Value, String> {
    text.parse::<Value>()
        .map_err(|e| format!("`{text}` is not a TOML value: {e}"))
}

/// One run of the sweep `identity` as a JSON line (without the newline), with its checksum.
pub fn encode_row(row: &RunRow, identity: &str) -> String {
    let mut record = RowRecord {
        run: row.run,
        status: row.status.to_string(),
        error: row.error.clone(),
        swept: row.swept.iter().map(value_to_text).collect(),
        metrics: row.metrics.iter().map(|m| m.map(format_number)).collect(),
        check: None,
    };
    record.check = Some(record.checksum(identity));
    // A struct of strings and numbers always serialises.
    serde_json::to_string(&record).unwrap_or_default()
}

/// Reads one [`encode_row`] line, checking its checksum (against `header`'s identity) and its
/// widths against `header`.
pub fn decode_row(line: &str, header: &RowsHeader) -> std::result::Result<RunRow, String> {
    let r: RowRecord = serde_json::from_str(line).map_err(|e| format!("not a run record: {e}"))?;
    match &r.check {
        None => {
            return Err(format!(
                "run {}: the record has no checksum (`check`)",
                r.run
            ));
        }
        Some(check) if *check != r.checksum(&header.identity) => {
            return Err(format!(
                "run {}: the record does not match its checksum: it was edited or damaged after \
                 it was written, or comes from another sweep",
                r.run
            ));
        }
        Some(_) => {}
    }
    let status = STATUSES
        .into_iter()
        .find(|s| *s == r.status)
        .ok_or_else(|| {
            format!(
                "run {}: status `{}` is none of {}",
                r.run,
                r.status,
                STATUSES.join(", ")
            )
        })?;
    header.check_row(r.run, r.swept.len(), r.metrics.len())?;
    let swept = r
        .swept
        .iter()
        .map(|t| value_from_text(t))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(|e| format!("run {}: swept value {e}", r.run))?;
    let metrics = r
        .metrics
        .iter()
        .map(|m| {
            m.as_deref()
                .map(|t| {
                    t.parse::<f64>()
                        .map_err(|_| format!("run {}: metric `{t}` is not a number", r.run))
                })
                .transpose()
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    Ok(RunRow {
        run: r.run,
        status,
        error: r.error,
        swept,
        metrics,
    })
}

pub(super) fn header_line(header: &RowsHeader) -> String {
    serde_json::to_string(header).unwrap_or_default()
}

/// A rows file as read: its header and its runs, in file order without duplicates.
#[derive(Clone, Debug, PartialEq)]
pub struct RowsFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// Its header.
    pub header: RowsHeader,
    /// Its runs.
    pub rows: Vec<RunRow>,
    /// Whether a last line without its newline (a torn record) was ignored.
    pub torn: bool,
    /// Length in bytes of the complete lines.
    pub(super) complete_len: u64,
}

/// Reads a rows file (a journal or a `shard.jsonl`), ignoring a torn last line. A run recorded
/// twice with the same result is kept once; with different results it is an error.
pub fn read_rows(path: &Path) -> Result<RowsFile> {
    let bytes = std::fs::read(path).map_err(io("reading", path))?;
    parse_rows(&bytes, path)
}

/// Reads a rows file's bytes, as [`read_rows`] reads the file; `path` names it in errors (a
/// rows text that never was a file, say one sent back by a cluster worker, may name its source).
pub fn parse_rows(bytes: &[u8], path: &Path) -> Result<RowsFile> {
    parse(bytes, path, None)
}

/// [`parse_rows`], checking each row's swept values against its run's plan if `plans` gives
/// the plans of the sweep with that identity. The rows of a file of another sweep are not
/// checked against them: the caller refuses its header.
pub(super) fn parse(
    bytes: &[u8], path: &Path, plans: Option<(&str, &[RunPlan])>,
) -> Result<RowsFile> {
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let damaged = |line: usize, message: String| RecordError::Damaged {
        path: path.to_path_buf(),
        line,
        message,
    };
    let text = std::str::from_utf8(&bytes[..complete])
        .map_err(|e| damaged(0, format!("not UTF-8 text: {e}")))?;
    let mut lines = text.lines();
    let first = lines.next().ok_or_else(|| RecordError::NoHeader {
        path: path.to_path_buf(),
    })?;
    let header: RowsHeader = serde_json::from_str(first)
        .map_err(|e| damaged(1, format!("not a rows-file header: {e}")))?;
    if header.format != FORMAT {
        return Err(damaged(
            1,
            format!(
                "format `{}`, expected `{FORMAT}` (written by another version of spacearm)",
                header.format
            ),
        ));
    }
    let plans = plans.and_then(|(identity, plans)| (identity == header.identity).then_some(plans));
    let mut rows: Vec<RunRow> = Vec::new();
    let mut seen: std::collections::HashMap<usize, usize> = Default::default();
    for (i, line) in lines.enumerate() {
        let row = decode_row(line, &header).map_err(|m| damaged(i + 2, m))?;
        if let Some(plan) = plans.and_then(|p| p.get(row.run)) {
            let planned: Vec<String> = plan.swept.iter().map(|o| value_to_text(&o.value)).collect();
            let recorded: Vec<String> = row.swept.iter().map(value_to_text).collect();
            if planned != recorded {
                return Err(damaged(
                    i + 2,
                    format!(
                        "run {}: swept values [{}], but the sweep plans [{}] for it",
                        row.run,
                        recorded.join(", "),
                        planned.join(", ")
                    ),
                ));
            }
        }
        match seen.get(&row.run) {
            Some(&at) if rows[at] == row => {}
            Some(_) => {
                return Err(damaged(
                    i + 2,
                    format!("run {} is recorded twice with different results", row.run),
                ));
            }
            None => {
                seen.insert(row.run, rows.len());
                rows.push(row);
            }
        }
    }
    Ok(RowsFile {
        path: path.to_path_buf(),
        header,
        rows,
        torn: complete < bytes.len(),
        complete_len: complete as u64,
    })
}

/// Writes a rows file's whole text: the header, then the rows sorted by run.
pub fn rows_text(header: &RowsHeader, rows: &[RunRow]) -> String {
    let mut sorted: Vec<&RunRow> = rows.iter().collect();
    sorted.sort_by_key(|r| r.run);
    let mut text = header_line(header);
    text.push('\n');
    for row in sorted {
        text.push_str(&encode_row(row, &header.identity));
        text.push('\n');
    }
    text
}

/// Writes a shard's output folder atomically: `out/shard.jsonl` with `header` and `rows`.
pub fn write_shard(
    out: &Path, header: &RowsHeader, rows: &[RunRow],
) -> std::result::Result<(), crate::output::OutputError> {
    let text = rows_text(header, rows);
    crate::output::write_dir_atomically(out, SHARD_FILE, |dir| {
        let path = dir.join(SHARD_FILE);
        let mut file = File::create(&path)?;
        file.write_all(text.as_bytes())?;
        file.sync_all()?;
        Ok(())
    })
}

/// Reads a shard: a shard output folder (its `shard.jsonl`) or a rows file itself. The file
/// must be whole (no torn line) and be for a shard.
pub fn read_shard(path: &Path) -> Result<RowsFile> {
    let file = if path.is_dir() {
        path.join(SHARD_FILE)
    } else if path.exists() {
        path.to_path_buf()
    } else {
        return Err(RecordError::Io {
            action: "reading the shard",
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
        });
    };
    let rows = read_rows(&file)?;
    if rows.torn {
        return Err(RecordError::Damaged {
            path: file,
            line: rows.rows.len() + 2,
            message:
                "the last line is cut off: a shard file is written whole, so this one is damaged"
                    .into(),
        });
    }
    if rows.header.shard.is_none() {
        return Err(RecordError::Damaged {
            path: file,
            line: 1,
            message: "this is the journal of an unsharded sweep, not a shard (`\"shard\": null`)"
                .into(),
        });
    }
    Ok(rows)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    pub(crate) fn header(keys: usize, metrics: usize) -> RowsHeader {
        RowsHeader {
            format: FORMAT.into(),
            identity: "abc".into(),
            scenario: "case3".into(),
            runs: 1_000_000,
            keys: (0..keys).map(|k| format!("k{k}")).collect(),
            metric_columns: (0..metrics).map(|m| format!("m{m}")).collect(),
            shard: None,
            robot_files: Vec::new(),
        }
    }

    fn random_f64(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
        match rng.random_range(0..6) {
            0 => f64::from_bits(rng.random()),
            1 => rng.random::<f64>(),
            2 => rng.random::<f64>() * 1e-300,
            3 => f64::from_bits(rng.random_range(0..1u64 << 52)), // subnormal
            4 => [
                0.0,
                -0.0,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::MAX,
                f64::MIN_POSITIVE,
            ][rng.random_range(0..6)],
            _ => (rng.random::<f64>() - 0.5) * 1e20,
        }
    }

    #[test]
    fn rows_round_trip_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let h = header(5, 6);
        for run in 0..2000 {
            let f = random_f64(&mut rng);
            let swept = vec![
                Value::Float(f),
                Value::Integer(rng.random()),
                Value::String("rk4 \"quoted\"\n\tline".into()),
                Value::Array(vec![
                    Value::Float(random_f64(&mut rng)),
                    Value::Boolean(true),
                ]),
                Value::Float(random_f64(&mut rng)),
            ];
            let mut metrics: Vec<Option<f64>> = (0..6)
                .map(|_| rng.random_bool(0.8).then(|| random_f64(&mut rng)))
                .collect();
            metrics[5] = Some(f64::NAN);
            let row = RunRow {
                run,
                status: STATUSES[run % 3],
                error: "x: \"stopped\" at t = 0.1\n".into(),
                swept,
                metrics,
            };
            let back = decode_row(&encode_row(&row, &h.identity), &h).unwrap();
            assert_eq!(back.run, row.run);
            assert_eq!(back.status, row.status);
            assert_eq!(back.error, row.error);
            let bits = |v: &Value| match v {
                Value::Float(f) => Some(f.to_bits()),
                _ => None,
            };
            for (a, b) in row.swept.iter().zip(&back.swept) {
                assert_eq!(a.type_str(), b.type_str(), "{a} vs {b}");
                match (a, b) {
                    (Value::Array(a), Value::Array(b)) => {
                        assert_eq!(bits(&a[0]), bits(&b[0]), "{a:?} vs {b:?}")
                    }
                    (Value::Float(x), Value::Float(y)) => {
                        assert_eq!(x.to_bits(), y.to_bits(), "{x:e} vs {y:e}")
                    }
                    _ => assert_eq!(a, b),
                }
            }
            for (a, b) in row.metrics.iter().zip(&back.metrics) {
                match (a, b) {
                    (Some(x), Some(y)) if x.is_nan() => assert!(y.is_nan()),
                    (Some(x), Some(y)) => assert_eq!(x.to_bits(), y.to_bits(), "{x:e} vs {y:e}"),
                    (None, None) => {}
                    _ => panic!("{a:?} vs {b:?}"),
                }
            }
        }
    }

    #[test]
    fn a_row_must_have_the_headers_shape_and_a_repeated_run_its_first_result() {
        let h = RowsHeader {
            runs: 3,
            ..header(1, 2)
        };
        assert_eq!(h.check_row(2, 1, 2), Ok(()));
        let refused = |run, swept, metrics| h.check_row(run, swept, metrics).unwrap_err();
        assert_eq!(refused(3, 1, 2), "run 3 is not in the sweep (3 runs)");
        for (swept, metrics) in [(2, 2), (1, 1)] {
            assert_eq!(
                refused(1, swept, metrics),
                format!("run 1: {swept} swept values and {metrics} metrics, expected 1 and 2")
            );
        }
        // A run written twice (a resumed journal) is one row if both agree, an error if not.
        let row = |m: f64| RunRow {
            run: 1,
            status: "ok",
            error: String::new(),
            swept: vec![Value::Integer(7)],
            metrics: vec![Some(m), None],
        };
        // rows_text sorts by run with a stable sort: the two lines keep their order.
        let path = Path::new("rows.jsonl");
        let once = parse_rows(rows_text(&h, &[row(0.5), row(0.5)]).as_bytes(), path).unwrap();
        assert_eq!(once.rows, vec![row(0.5)]);
        let e = parse_rows(rows_text(&h, &[row(0.5), row(0.25)]).as_bytes(), path).unwrap_err();
        // The second line of run 1 is the file's line 3 (after the header and the first).
        assert!(
            e.to_string()
                .ends_with(": line 3: run 1 is recorded twice with different results"),
            "{e}"
        );
        // Which shard a file was written for, in words.
        let e = RecordError::OtherShard {
            path: path.into(),
            found: Some(Shard::new(2, 4).unwrap()),
            expected: None,
        };
        assert_eq!(
            e.to_string(),
            "rows.jsonl was written for shard 2/4, not for the whole sweep"
        );
    }
}
