//! The journal of a running sweep: a rows file ([`super::rows`]) appended one record at a
//! time, so that a killed sweep can be resumed.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::rows::{RecordError, RowsHeader, encode_row, header_line, io, parse};
use super::{RunPlan, RunRow};

type Result<T> = std::result::Result<T, RecordError>;

/// The journal of a running sweep: its finished runs, appended one record at a time so that a
/// killed sweep can be resumed. It lives beside the output folder ([`Journal::path_for`]) until
/// the final output is in place.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    identity: String,
    file: Mutex<File>,
}

impl Journal {
    /// The journal of output folder `out`: `out` with `.journal` added to its name, beside it
    /// (`results/sweep` → `results/sweep.journal`). `None` if `out` names no folder (`.`, `..`, `/`).
    pub fn path_for(out: &Path) -> Option<PathBuf> {
        let name = out.file_name()?;
        let mut file = name.to_os_string();
        file.push(".journal");
        Some(out.with_file_name(file))
    }

    /// Starts a new journal at `path` with `header`; fails if a file is already there.
    pub fn create(path: &Path, header: &RowsHeader) -> Result<Self> {
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(io("creating", parent))?;
        }
        let mut file = OpenOptions::new()
            .append(true)
            .create_new(true)
            .open(path)
            .map_err(io("creating", path))?;
        let mut line = header_line(header);
        line.push('\n');
        file.write_all(line.as_bytes())
            .map_err(io("writing", path))?;
        file.sync_all().map_err(io("syncing", path))?;
        sync_parent(path);
        Ok(Self {
            path: path.to_path_buf(),
            identity: header.identity.clone(),
            file: Mutex::new(file),
        })
    }

    /// Reopens the journal at `path` to go on with it: checks that it is for the sweep and shard
    /// of `header` (naming a robot file that changed since), that every record is whole and has
    /// the swept values `plans` give its run, drops a torn last record, and returns the runs it
    /// holds. A journal cut off before its header was complete holds no run: it is started anew.
    pub fn resume(
        path: &Path, header: &RowsHeader, plans: &[RunPlan],
    ) -> Result<(Self, Vec<RunRow>)> {
        let read = std::fs::read(path)
            .map_err(io("reading", path))
            .and_then(|bytes| parse(&bytes, path, Some((&header.identity, plans))));
        let read = match read {
            Err(RecordError::NoHeader { .. }) => {
                std::fs::remove_file(path).map_err(io("removing", path))?;
                return Ok((Self::create(path, header)?, Vec::new()));
            }
            other => other?,
        };
        if read.header.identity != header.identity {
            if let Some((file, found, expected)) = read.header.changed_robot_file(header) {
                return Err(RecordError::RobotFileChanged {
                    path: path.to_path_buf(),
                    file: file.to_string(),
                    found: found.to_string(),
                    expected: expected.to_string(),
                });
            }
            return Err(RecordError::OtherSweep {
                path: path.to_path_buf(),
                found: read.header.identity,
                expected: header.identity.clone(),
            });
        }
        if read.header.shard != header.shard {
            return Err(RecordError::OtherShard {
                path: path.to_path_buf(),
                found: read.header.shard,
                expected: header.shard,
            });
        }
        if read.header != *header {
            return Err(RecordError::Damaged {
                path: path.to_path_buf(),
                line: 1,
                message: "the header has this sweep's identity but not its keys, metric columns or run count".into(),
            });
        }
        if let Some(shard) = header.shard
            && let Some(row) = read.rows.iter().find(|r| !shard.contains(r.run))
        {
            return Err(RecordError::Damaged {
                path: path.to_path_buf(),
                line: 0,
                message: format!("run {} is not in shard {shard}", row.run),
            });
        }
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(io("opening", path))?;
        if read.torn {
            file.set_len(read.complete_len)
                .map_err(io("cutting the torn last record off", path))?;
            file.sync_all().map_err(io("syncing", path))?;
        }
        Ok((
            Self {
                path: path.to_path_buf(),
                identity: header.identity.clone(),
                file: Mutex::new(file),
            },
            read.rows,
        ))
    }

    /// Appends one finished run and syncs it to disk.
    pub fn append(&self, row: &RunRow) -> Result<()> {
        let mut line = encode_row(row, &self.identity);
        line.push('\n');
        let mut file = self.file.lock().unwrap_or_else(|e| e.into_inner());
        file.write_all(line.as_bytes())
            .map_err(io("writing", &self.path))?;
        file.sync_data().map_err(io("syncing", &self.path))
    }

    /// Where the journal is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Deletes the journal (once the final output is in place).
    pub fn remove(self) -> Result<()> {
        drop(self.file);
        std::fs::remove_file(&self.path).map_err(io("removing", &self.path))?;
        sync_parent(&self.path);
        Ok(())
    }
}

/// Makes a created or removed directory entry durable (best effort).
fn sync_parent(path: &Path) {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if let Ok(dir) = File::open(parent) {
        let _ = dir.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::super::rows::tests::header;
    use super::super::rows::{encode_row, read_rows};
    use super::super::shard::Shard;
    use super::*;
    use toml::Value;

    #[test]
    fn a_torn_last_line_is_ignored_and_cut_off_on_resume() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.journal");
        let h = header(1, 1);
        let row = |run| RunRow {
            run,
            status: "ok",
            error: String::new(),
            swept: vec![Value::Float(0.1 * run as f64)],
            metrics: vec![Some(run as f64)],
        };
        let j = Journal::create(&path, &h).unwrap();
        j.append(&row(0)).unwrap();
        j.append(&row(2)).unwrap();
        drop(j);
        let whole = std::fs::read(&path).unwrap();
        let mut torn = whole.clone();
        torn.extend_from_slice(&encode_row(&row(5), &h.identity).as_bytes()[..17]);
        std::fs::write(&path, &torn).unwrap();
        let read = read_rows(&path).unwrap();
        assert!(read.torn);
        assert_eq!(read.rows, vec![row(0), row(2)]);
        let (j, rows) = Journal::resume(&path, &h, &[]).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(
            std::fs::read(&path).unwrap(),
            whole,
            "the torn tail is cut off"
        );
        j.append(&row(5)).unwrap();
        let read = read_rows(&path).unwrap();
        assert!(!read.torn);
        assert_eq!(read.rows, vec![row(0), row(2), row(5)]);
        // Another sweep's journal is refused, naming both identities.
        let other = RowsHeader {
            identity: "def".into(),
            ..h.clone()
        };
        let e = Journal::resume(&path, &other, &[]).unwrap_err().to_string();
        assert!(
            e.contains("another sweep") && e.contains("abc") && e.contains("def"),
            "{e}"
        );
        // A damaged middle line is an error naming the line: its checksum no longer matches.
        let mut bad = std::fs::read_to_string(&path).unwrap();
        bad = bad.replacen("\"status\":\"ok\"", "\"status\":\"fine\"", 1);
        std::fs::write(&path, bad).unwrap();
        let e = read_rows(&path).unwrap_err().to_string();
        assert!(e.contains("line 2: run 0") && e.contains("checksum"), "{e}");
        j.remove().unwrap();
        assert!(!path.exists());
    }

    #[test]
    fn a_journal_cut_off_in_its_header_starts_anew() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.journal");
        std::fs::write(&path, "{\"format\":\"spacearm-sw").unwrap();
        let (_j, rows) = Journal::resume(&path, &header(0, 0), &[]).unwrap();
        assert!(rows.is_empty());
        assert_eq!(read_rows(&path).unwrap().header, header(0, 0));
    }

    #[test]
    fn journal_paths_sit_beside_the_output() {
        assert_eq!(
            Journal::path_for(Path::new("a/b/sweep")),
            Some(PathBuf::from("a/b/sweep.journal"))
        );
        assert_eq!(
            Journal::path_for(Path::new("sweep/")),
            Some(PathBuf::from("sweep.journal"))
        );
        assert_eq!(Journal::path_for(Path::new("..")), None);
    }

    /// A one-key, one-metric row whose values are its run number.
    fn numbered_row(run: usize) -> RunRow {
        RunRow {
            run,
            status: "ok",
            error: String::new(),
            swept: vec![Value::Integer(run as i64)],
            metrics: vec![Some(run as f64)],
        }
    }

    #[test]
    fn a_sharded_journal_makes_its_folders_and_resumes_only_with_its_own_runs() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results/deep/sweep.journal");
        let h = RowsHeader {
            runs: 8,
            shard: Some(Shard::new(1, 2).unwrap()),
            ..header(1, 1)
        };
        // The folders it is in are made; a journal already there is not overwritten.
        let j = Journal::create(&path, &h).unwrap();
        assert_eq!(j.path(), path);
        assert!(Journal::create(&path, &h).is_err());
        j.append(&numbered_row(0)).unwrap();
        j.append(&numbered_row(4)).unwrap();
        drop(j);
        let (j, rows) = Journal::resume(&path, &h, &[]).unwrap();
        assert_eq!(rows, [0, 4].map(numbered_row));
        // A run of another shard in it is damage, named.
        j.append(&numbered_row(3)).unwrap();
        drop(j);
        let e = Journal::resume(&path, &h, &[]).unwrap_err().to_string();
        assert!(e.contains("run 3 is not in shard 1/2"), "{e}");
    }

    #[test]
    fn a_resumed_row_must_have_its_runs_planned_values() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sweep.journal");
        let h = RowsHeader {
            runs: 3,
            ..header(1, 1)
        };
        let plan = |run: usize, value: i64| RunPlan {
            index: run,
            swept: vec![crate::overrides::Override {
                key: "k0".into(),
                value: Value::Integer(value),
            }],
        };
        let j = Journal::create(&path, &h).unwrap();
        for run in [0, 1] {
            j.append(&numbered_row(run)).unwrap();
        }
        drop(j);
        // The plan the rows were made from: they resume.
        let planned = [plan(0, 0), plan(1, 1), plan(2, 2)];
        let (j, rows) = Journal::resume(&path, &h, &planned).unwrap();
        assert_eq!(rows, [0, 1].map(numbered_row));
        drop(j);
        // A plan that gives run 1 another value (a row whose checksum holds, but not for this
        // plan): refused at the row's line, with both values.
        let other = [plan(0, 0), plan(1, 7), plan(2, 2)];
        let e = Journal::resume(&path, &h, &other).unwrap_err().to_string();
        assert!(
            e.ends_with(
                "sweep.journal: line 3: run 1: swept values [1], but the sweep plans [7] for it"
            ),
            "{e}"
        );
    }
}

/// How a command (or the Python package) spells its journal options in messages.
#[derive(Clone, Copy, Debug)]
pub struct JournalOptions {
    /// `sweep` or `tune`.
    pub what: &'static str,
    /// Finish an interrupted run from its journal.
    pub resume: bool,
    /// Discard a journal and start over.
    pub fresh: bool,
    /// The output option as the caller spells it (`--out`, `out =`).
    pub out_spelled: &'static str,
    /// How to ask for `resume` (`rerun with --resume`, `pass resume=True`).
    pub resume_spelled: &'static str,
    /// How to ask for `fresh` (`with --fresh`, `fresh=True`).
    pub fresh_spelled: &'static str,
}

/// The journal beside an output folder, as [`Journal::open_beside`] found it.
#[derive(Debug)]
pub enum JournalOpened {
    /// There was none (or `fresh` discarded it): a new one.
    New(Journal),
    /// There is one and `resume` asks to finish it: the caller resumes it, checking it against
    /// its plan ([`Journal::resume`]).
    Resume(PathBuf),
}

/// Why the journal beside an output folder was not opened.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    /// The output path or an existing journal without `resume` or `fresh` (bad input).
    #[error(transparent)]
    Refused(#[from] crate::error::InputError),
    /// A file-system operation failed.
    #[error(transparent)]
    Record(#[from] RecordError),
}

impl Journal {
    /// Opens the journal beside `out` for a run with `header`: a new one if there is none
    /// (`fresh` first discards one), else, with `resume`, the existing one for the caller to
    /// resume; an existing journal without either is refused, saying what it holds.
    pub fn open_beside(
        out: &Path, header: &RowsHeader, how: &JournalOptions,
    ) -> std::result::Result<JournalOpened, OpenError> {
        let refused = |m: String| OpenError::Refused(crate::error::InputError::new(m));
        let what = how.what;
        let path = Self::path_for(out).ok_or_else(|| {
            refused(format!(
                "{} {}: expected a folder name (the journal goes beside it)",
                how.out_spelled,
                out.display()
            ))
        })?;
        if how.fresh && path.exists() {
            std::fs::remove_file(&path).map_err(io("removing", &path))?;
        }
        if !path.exists() {
            return Ok(JournalOpened::New(Self::create(&path, header)?));
        }
        if !how.resume {
            let held = super::rows::read_rows(&path).map_or_else(
                |e| format!("is left from a {what} into it (unreadable: {e})"),
                |r| {
                    format!(
                        "holds {} finished run(s) of an interrupted {what}",
                        r.rows.len()
                    )
                },
            );
            return Err(refused(format!(
                "{}: the journal beside {} {held}: {} to finish that {what}, or {} to discard \
                 the journal and start over",
                path.display(),
                out.display(),
                how.resume_spelled,
                how.fresh_spelled
            )));
        }
        Ok(JournalOpened::Resume(path))
    }
}
