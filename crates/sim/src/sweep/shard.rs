//! Shards of a sweep and merging their rows back into one result.
//!
//! Shard `I/N` (I from 1 to N, as a Slurm array task id) holds the runs `k` with
//! `k % N == I - 1` (round robin: shards differ by at most one run, and a sweep of cheap and dear
//! runs in a pattern is spread evenly). Each run draws from its own seeded stream, so its result
//! does not depend on the shard it ran in, and merged shards give the same tables, byte for byte,
//! as the unsharded sweep.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::rows::{RecordError, RowsFile, RowsHeader};
use super::{RunRow, SweepResult};
use crate::error::InputError;

/// Shard `index` of `count` (`1 <= index <= count`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "ShardFields")]
pub struct Shard {
    index: usize,
    count: usize,
}

#[derive(Deserialize)]
struct ShardFields {
    index: usize,
    count: usize,
}

impl TryFrom<ShardFields> for Shard {
    type Error = InputError;
    fn try_from(f: ShardFields) -> Result<Self, InputError> {
        Shard::new(f.index, f.count)
    }
}

impl Shard {
    /// Shard `index` of `count`; refuses `index` outside `1..=count`.
    pub fn new(index: usize, count: usize) -> Result<Self, InputError> {
        if count == 0 || index == 0 || index > count {
            return Err(InputError::new(format!(
                "shard {index}/{count}: expected I/N with 1 <= I <= N, e.g. 1/4"
            )));
        }
        Ok(Self { index, count })
    }

    /// `I`, from 1.
    pub fn index(self) -> usize {
        self.index
    }

    /// `N`.
    pub fn count(self) -> usize {
        self.count
    }

    /// Whether run `run` belongs to this shard (`run % N == I - 1`).
    pub fn contains(self, run: usize) -> bool {
        run % self.count == self.index - 1
    }

    /// This shard's runs of a sweep of `total` runs, in order.
    pub fn runs(self, total: usize) -> impl Iterator<Item = usize> {
        (self.index - 1..total).step_by(self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = InputError;
    /// Reads `I/N`, e.g. `2/8`.
    fn from_str(s: &str) -> Result<Self, InputError> {
        let bad = || {
            InputError::new(format!(
                "shard `{s}`: expected I/N with 1 <= I <= N, e.g. 1/4"
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n).map_err(|_| bad())
    }
}

/// Why rows could not be merged into one sweep result. Nothing is written when this happens.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// A shard could not be read.
    #[error(transparent)]
    Read(#[from] RecordError),
    /// No shard was given.
    #[error("nothing to merge: no shard was given")]
    Empty,
    /// Some shards are from another sweep than the rest.
    #[error("{}", other_sweep_message(expected, reference, others))]
    OtherSweep {
        /// The identity most shards have.
        expected: String,
        /// The shards that have it.
        reference: Vec<String>,
        /// The others: (shard, its identity, its scenario).
        others: Vec<(String, String, String)>,
    },
    /// The shards are of one sweep but a robot file changed between them.
    #[error("the shards are not all of the same robot: {file} changed between them ({} read content {was}; {} read content {now}): run the shards again from one version of the file", reference.join(", "), others.join(", "))]
    RobotFileChanged {
        /// The robot file.
        file: String,
        /// Its content hash in most shards.
        was: String,
        /// The shards with that content.
        reference: Vec<String>,
        /// Its other content hash.
        now: String,
        /// The shards with that one.
        others: Vec<String>,
    },
    /// A part's rows do not have the sweep's shape.
    #[error("{source_name}: {message}")]
    Inconsistent {
        /// The part (shard file) at fault.
        source_name: String,
        /// What is wrong.
        message: String,
    },
    /// The parts do not hold every run exactly once.
    #[error(
        "{}",
        coverage_message(runs, missing, duplicated, missing_shards, repeated_shards)
    )]
    Coverage {
        /// The sweep's number of runs.
        runs: usize,
        /// Runs no part holds.
        missing: Vec<usize>,
        /// Runs more than one part holds, with those parts.
        duplicated: Vec<(usize, Vec<String>)>,
        /// When every part is a shard of the same `N`: the shards not given.
        missing_shards: Vec<Shard>,
        /// Shards given more than once, with where they came from.
        repeated_shards: Vec<(Shard, Vec<String>)>,
    },
}

fn other_sweep_message(
    expected: &str, reference: &[String], others: &[(String, String, String)],
) -> String {
    let mut m = format!(
        "the shards are not all from the same sweep: {} {} identity {expected}",
        reference.join(", "),
        if reference.len() == 1 { "has" } else { "have" },
    );
    for (source, identity, scenario) in others {
        m.push_str(&format!(
            "; {source} is from another sweep (identity {identity}, scenario `{scenario}`)"
        ));
    }
    m
}

/// `a, b, c, … and 7 more`.
fn list<T: fmt::Display>(items: impl ExactSizeIterator<Item = T>, show: usize) -> String {
    let n = items.len();
    let mut shown: Vec<String> = items.take(show).map(|i| i.to_string()).collect();
    if n > show {
        shown.push(format!("… and {} more", n - show));
    }
    shown.join(", ")
}

fn coverage_message(
    runs: &usize, missing: &[usize], duplicated: &[(usize, Vec<String>)], missing_shards: &[Shard],
    repeated_shards: &[(Shard, Vec<String>)],
) -> String {
    let mut parts = Vec::new();
    if !missing.is_empty() {
        let mut m = format!(
            "{} run(s) missing: {}",
            missing.len(),
            list(missing.iter(), 12)
        );
        if !missing_shards.is_empty() {
            m.push_str(&format!(
                " (shard {} not given)",
                list(missing_shards.iter(), 12)
            ));
        }
        parts.push(m);
    }
    if !duplicated.is_empty() {
        let mut m = format!(
            "{} run(s) in more than one shard: {}",
            duplicated.len(),
            list(duplicated.iter().map(|d| d.0), 12)
        );
        if repeated_shards.is_empty() {
            m.push_str(&format!(
                " ({})",
                list(
                    duplicated
                        .iter()
                        .map(|(run, sources)| format!("run {run} in {}", sources.join(" and "))),
                    3
                )
            ));
        }
        for (shard, sources) in repeated_shards {
            m.push_str(&format!(
                "; shard {shard} given {} times: {}",
                sources.len(),
                sources.join(", ")
            ));
        }
        parts.push(m);
    }
    format!(
        "the shards do not hold each of the sweep's {runs} runs exactly once: {}",
        parts.join("; ")
    )
}

/// Checks that `parts` (each a name for messages and its rows) hold every run of the sweep
/// described by `header` exactly once, in its shape, and builds the sweep's result from them:
/// the same result, row for row, as running the sweep in one go.
pub fn merge_rows(
    header: &RowsHeader, parts: &[(&str, &[RunRow])],
) -> Result<SweepResult, MergeError> {
    merge_parts(
        header,
        &parts
            .iter()
            .map(|&(name, rows)| (name, None, rows))
            .collect::<Vec<_>>(),
    )
}

fn merge_parts(
    header: &RowsHeader, parts: &[(&str, Option<Shard>, &[RunRow])],
) -> Result<SweepResult, MergeError> {
    let mut holders: Vec<Vec<usize>> = vec![Vec::new(); header.runs];
    for (p, &(name, _, rows)) in parts.iter().enumerate() {
        for row in rows {
            header
                .check_row(row.run, row.swept.len(), row.metrics.len())
                .map_err(|message| MergeError::Inconsistent {
                    source_name: name.to_string(),
                    message,
                })?;
            holders[row.run].push(p);
        }
    }
    let missing: Vec<usize> = (0..header.runs)
        .filter(|&k| holders[k].is_empty())
        .collect();
    let duplicated: Vec<(usize, Vec<String>)> = (0..header.runs)
        .filter(|&k| holders[k].len() > 1)
        .map(|k| {
            (
                k,
                holders[k].iter().map(|&p| parts[p].0.to_string()).collect(),
            )
        })
        .collect();
    if !missing.is_empty() || !duplicated.is_empty() {
        let shards: Vec<Option<Shard>> = parts.iter().map(|p| p.1).collect();
        let mut given: BTreeMap<Shard, Vec<String>> = BTreeMap::new();
        for (p, shard) in shards.iter().enumerate() {
            if let Some(s) = shard {
                given.entry(*s).or_default().push(parts[p].0.to_string());
            }
        }
        let counts: Vec<usize> = shards.iter().flatten().map(|s| s.count()).collect();
        let missing_shards = match counts.first() {
            Some(&n) if counts.len() == shards.len() && counts.iter().all(|&c| c == n) => (1..=n)
                .filter_map(|i| Shard::new(i, n).ok())
                .filter(|s| !given.contains_key(s))
                .collect(),
            _ => Vec::new(),
        };
        let repeated_shards = given.into_iter().filter(|(_, v)| v.len() > 1).collect();
        return Err(MergeError::Coverage {
            runs: header.runs,
            missing,
            duplicated,
            missing_shards,
            repeated_shards,
        });
    }
    let mut rows: Vec<RunRow> = parts
        .iter()
        .flat_map(|&(_, _, rows)| rows.iter().cloned())
        .collect();
    rows.sort_by_key(|r| r.run);
    Ok(SweepResult::from_rows(
        header.keys.clone(),
        header.metric_columns.clone(),
        rows,
    ))
}

/// Merges shard files ([`super::rows::read_shard`]): checks that they are all from the same
/// sweep (the identity most of them share; the others are named) and hold every run exactly
/// once (missing and duplicated runs, and which shards, are named), then builds the result.
pub fn merge_shards(shards: &[RowsFile]) -> Result<SweepResult, MergeError> {
    let first = shards.first().ok_or(MergeError::Empty)?;
    let name = |f: &RowsFile| f.path.display().to_string();
    // The identity most shards share (the first given among equals) is the sweep's.
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for f in shards {
        match counts.iter_mut().find(|(id, _)| *id == f.header.identity) {
            Some((_, n)) => *n += 1,
            None => counts.push((&f.header.identity, 1)),
        }
    }
    let best = counts.iter().map(|c| c.1).max().unwrap_or(0);
    let expected = counts
        .iter()
        .find(|c| c.1 == best)
        .map_or(first.header.identity.as_str(), |c| c.0);
    if counts.len() > 1 {
        let reference = shards
            .iter()
            .find(|f| f.header.identity == expected)
            .unwrap_or(first);
        for other in shards.iter().filter(|f| f.header.identity != expected) {
            if let Some((file, was, now)) = reference.header.changed_robot_file(&other.header) {
                let with = |hash: &str| -> Vec<String> {
                    shards
                        .iter()
                        .filter(|f| {
                            f.header
                                .robot_files
                                .iter()
                                .any(|d| d.path == file && d.xxh3 == hash)
                        })
                        .map(name)
                        .collect()
                };
                return Err(MergeError::RobotFileChanged {
                    file: file.to_string(),
                    was: was.to_string(),
                    reference: with(was),
                    now: now.to_string(),
                    others: with(now),
                });
            }
        }
        return Err(MergeError::OtherSweep {
            expected: expected.to_string(),
            reference: shards
                .iter()
                .filter(|f| f.header.identity == expected)
                .map(name)
                .collect(),
            others: shards
                .iter()
                .filter(|f| f.header.identity != expected)
                .map(|f| {
                    (
                        name(f),
                        f.header.identity.clone(),
                        f.header.scenario.clone(),
                    )
                })
                .collect(),
        });
    }
    let header = &first.header;
    for f in shards {
        let same_shape = f.header.runs == header.runs
            && f.header.keys == header.keys
            && f.header.metric_columns == header.metric_columns;
        if !same_shape {
            return Err(MergeError::Inconsistent {
                source_name: name(f),
                message: format!(
                    "same identity as {} but another run count, keys or metric columns",
                    name(first)
                ),
            });
        }
    }
    let names: Vec<String> = shards.iter().map(name).collect();
    let parts: Vec<(&str, Option<Shard>, &[RunRow])> = shards
        .iter()
        .zip(&names)
        .map(|(f, n)| (n.as_str(), f.header.shard, f.rows.as_slice()))
        .collect();
    merge_parts(header, &parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_round_robin() {
        let s: Shard = "2/3".parse().unwrap();
        assert_eq!(s.runs(10).collect::<Vec<_>>(), vec![1, 4, 7]);
        assert!(s.contains(4) && !s.contains(5));
        assert_eq!(s.to_string(), "2/3");
        assert_eq!(
            Shard::new(5, 7).unwrap().runs(3).count(),
            0,
            "more shards than runs"
        );
    }

    #[test]
    fn bad_shards_are_refused() {
        for text in ["0/3", "4/3", "1/0", "3", "a/b", "1/3/4", ""] {
            let e = text.parse::<Shard>();
            assert!(e.is_err(), "{text}");
            assert!(e.unwrap_err().to_string().contains("I/N"));
        }
        assert!(serde_json::from_str::<Shard>(r#"{"index":4,"count":3}"#).is_err());
        assert_eq!(
            serde_json::from_str::<Shard>(r#"{"index":3,"count":3}"#).unwrap(),
            Shard::new(3, 3).unwrap()
        );
    }

    fn header(runs: usize) -> RowsHeader {
        RowsHeader {
            format: super::super::rows::FORMAT.into(),
            identity: "id".into(),
            scenario: "case3".into(),
            runs,
            keys: vec!["k".into()],
            metric_columns: vec!["m".into()],
            shard: None,
            robot_files: Vec::new(),
        }
    }

    fn row(run: usize) -> RunRow {
        RunRow {
            run,
            status: "ok",
            error: String::new(),
            swept: vec![toml::Value::Integer(run as i64)],
            metrics: vec![Some(run as f64)],
        }
    }

    #[test]
    fn merging_checks_coverage() {
        let h = header(7);
        let parts: Vec<Vec<RunRow>> = (1..=3)
            .map(|i| {
                Shard::new(i, 3)
                    .unwrap()
                    .runs(7)
                    .map(row)
                    .collect::<Vec<_>>()
            })
            .collect();
        let ok = merge_rows(&h, &[("c", &parts[2]), ("a", &parts[0]), ("b", &parts[1])]).unwrap();
        assert_eq!(ok.rows, (0..7).map(row).collect::<Vec<_>>());
        let e = merge_rows(&h, &[("a", &parts[0]), ("b", &parts[1])])
            .unwrap_err()
            .to_string();
        assert!(e.contains("2 run(s) missing: 2, 5"), "{e}");
        let e = merge_rows(
            &h,
            &[
                ("a", &parts[0]),
                ("a2", &parts[0]),
                ("b", &parts[1]),
                ("c", &parts[2]),
            ],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("3 run(s) in more than one shard: 0, 3, 6 (run 0 in a and a2"),
            "{e}"
        );
    }

    #[test]
    fn coverage_messages_name_the_shards_not_given_and_given_twice() {
        let s = Shard::new(2, 5).unwrap();
        assert_eq!((s.index(), s.count()), (2, 5));
        let of = |runs: usize, i: usize, n: usize| -> Vec<RunRow> {
            Shard::new(i, n).unwrap().runs(runs).map(row).collect()
        };
        fn part<'a>(
            name: &'a str, i: usize, n: usize, rows: &'a [RunRow],
        ) -> (&'a str, Option<Shard>, &'a [RunRow]) {
            (name, Some(Shard::new(i, n).unwrap()), rows)
        }
        // 20 runs in 4 shards: shard 2 (runs 1, 5, ...) not given, shard 3 (2, 6, ...) twice.
        let (r1, r3, r4) = (of(20, 1, 4), of(20, 3, 4), of(20, 4, 4));
        let e = merge_parts(
            &header(20),
            &[
                part("s1", 1, 4, &r1),
                part("s3", 3, 4, &r3),
                part("s3b", 3, 4, &r3),
                part("s4", 4, 4, &r4),
            ],
        )
        .unwrap_err()
        .to_string();
        assert_eq!(
            e,
            "the shards do not hold each of the sweep's 20 runs exactly once: 5 run(s) missing: \
             1, 5, 9, 13, 17 (shard 2/4 not given); 5 run(s) in more than one shard: 2, 6, 10, 14, \
             18; shard 3/4 given 2 times: s3, s3b"
        );
        // Lists are cut after 12 entries: 12 are all shown, 13 end in "and 1 more".
        let odd: Vec<String> = (0..12).map(|k| (2 * k + 1).to_string()).collect();
        for (runs, tail) in [(24, ""), (26, ", … and 1 more")] {
            let rows = of(runs, 1, 2);
            let e = merge_parts(&header(runs), &[part("s1", 1, 2, &rows)])
                .unwrap_err()
                .to_string();
            let expected = format!(
                "the shards do not hold each of the sweep's {runs} runs exactly once: {} run(s) \
                 missing: {}{tail} (shard 2/2 not given)",
                runs / 2,
                odd.join(", ")
            );
            assert_eq!(e, expected);
        }
        // A part that is not a shard file: which shards are missing is not known.
        let (r1, r3) = (of(8, 1, 4), of(8, 3, 4));
        let e = merge_parts(
            &header(8),
            &[part("s1", 1, 4, &r1), ("rows", None, r3.as_slice())],
        )
        .unwrap_err()
        .to_string();
        assert!(e.ends_with("4 run(s) missing: 1, 3, 5, 7"), "{e}");
    }

    #[test]
    fn another_sweeps_shards_are_named_with_their_identity_and_scenario() {
        let error = |reference: &[&str]| {
            MergeError::OtherSweep {
                expected: "abc".into(),
                reference: reference.iter().map(|r| r.to_string()).collect(),
                others: vec![
                    ("c.jsonl".into(), "def".into(), "case4".into()),
                    ("d.jsonl".into(), "ghi".into(), "case1".into()),
                ],
            }
            .to_string()
        };
        let others = "; c.jsonl is from another sweep (identity def, scenario `case4`); d.jsonl \
                      is from another sweep (identity ghi, scenario `case1`)";
        assert_eq!(
            error(&["a.jsonl"]),
            format!("the shards are not all from the same sweep: a.jsonl has identity abc{others}")
        );
        assert_eq!(
            error(&["a.jsonl", "b.jsonl"]),
            format!(
                "the shards are not all from the same sweep: a.jsonl, b.jsonl have identity \
                 abc{others}"
            )
        );
    }

    /// A shard file of `runs` runs as `merge_shards` reads it, named `name`.
    fn shard_file(name: &str, identity: &str, runs: usize, (i, n): (usize, usize)) -> RowsFile {
        let shard = Shard::new(i, n).unwrap();
        let header = RowsHeader {
            identity: identity.into(),
            shard: Some(shard),
            ..header(runs)
        };
        let rows: Vec<RunRow> = shard.runs(runs).map(row).collect();
        let text = super::super::rows::rows_text(&header, &rows);
        super::super::rows::parse_rows(text.as_bytes(), std::path::Path::new(name)).unwrap()
    }

    #[test]
    fn merging_shard_files_checks_they_are_one_sweeps_in_its_shape() {
        let file = |name, identity, shard| shard_file(name, identity, 7, shard);
        let merged = merge_shards(&[file("b", "x", (2, 2)), file("a", "x", (1, 2))]).unwrap();
        assert_eq!(merged.rows, (0..7).map(row).collect::<Vec<_>>());
        // The identity most files have is the sweep's, whatever the order; the rest are named.
        let e = merge_shards(&[
            file("a", "x", (1, 3)),
            file("b", "y", (2, 3)),
            file("c", "y", (3, 3)),
        ])
        .unwrap_err()
        .to_string();
        assert_eq!(
            e,
            "the shards are not all from the same sweep: b, c have identity y; a is from another \
             sweep (identity x, scenario `case3`)"
        );
        // Among equals, the first given.
        let e = merge_shards(&[file("a", "y", (1, 2)), file("b", "x", (2, 2))])
            .unwrap_err()
            .to_string();
        assert!(e.contains(": a has identity y; b is from another"), "{e}");
        // The same identity in another shape: each of run count, keys and metric columns.
        for change in 0..3 {
            let mut other = file("b", "x", (2, 2));
            match change {
                0 => other.header.runs = 8,
                1 => other.header.keys = vec!["k2".into()],
                _ => other.header.metric_columns = vec!["m2".into()],
            }
            let e = merge_shards(&[file("a", "x", (1, 2)), other])
                .unwrap_err()
                .to_string();
            assert_eq!(
                e, "b: same identity as a but another run count, keys or metric columns",
                "change {change}"
            );
        }
        // Shards of different counts: which shards are missing is not known.
        let e = merge_shards(&[
            shard_file("a", "x", 8, (1, 2)),
            shard_file("b", "x", 8, (2, 4)),
        ])
        .unwrap_err()
        .to_string();
        assert!(e.ends_with("2 run(s) missing: 3, 7"), "{e}");
    }
}
