//! Replacing a result folder is atomic (the output module's contract: everything is written
//! into a staging folder next to the target and renamed into place when complete, so the
//! target "either holds a whole result or is untouched").
//!
//! Checking only the final contents cannot tell that from writing the files in place. These
//! tests can: while the new files are being written, the old result must still be whole and
//! none of the new bytes visible; a reader holding the old file open keeps reading the old
//! bytes after the swap (a rename swaps the directory entry; writing in place would rewrite
//! the very file it has open); and a write that fails half way leaves the old folder exactly as
//! it was, with nothing staged left behind.

use spacearm_sim::output::write_dir_atomically;
use spacearm_test_support::folder::snapshot;
use std::fs;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

type FillError = Box<dyn std::error::Error + Send + Sync>;

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Writes the first result: `summary.csv` = "old result" and `a/data.csv` = "old data".
fn first(dir: &Path) {
    write_dir_atomically(dir, "summary.csv", |staged| {
        fs::write(staged.join("summary.csv"), "old result")?;
        fs::create_dir(staged.join("a"))?;
        fs::write(staged.join("a").join("data.csv"), "old data")?;
        Ok(())
    })
    .unwrap();
}

#[test]
fn the_old_result_stays_whole_while_the_new_one_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    first(&dir);
    let old = snapshot(&dir);
    assert_eq!(old["summary.csv"], b"old result");
    // A reader that has the old summary open.
    let mut reader = fs::File::open(dir.join("summary.csv")).unwrap();

    let mut calls = 0;
    write_dir_atomically(&dir, "summary.csv", |staged| {
        calls += 1;
        // Not the target itself, and next to it (a rename never crosses file systems).
        assert_ne!(staged, dir.as_path());
        assert_eq!(staged.parent(), dir.parent());
        fs::write(staged.join("summary.csv"), "new resu")?;
        // Half the new summary is written: the target still holds the whole old result.
        assert_eq!(
            snapshot(&dir),
            old,
            "the target changed before the new result was complete"
        );
        fs::write(staged.join("summary.csv"), "new result")?;
        fs::create_dir(staged.join("b"))?;
        fs::write(staged.join("b").join("data.csv"), "new data")?;
        assert_eq!(
            snapshot(&dir),
            old,
            "the target changed before the new result was complete"
        );
        Ok(())
    })
    .unwrap();
    assert_eq!(calls, 1);

    let new = snapshot(&dir);
    assert_eq!(new["summary.csv"], b"new result");
    assert_eq!(new["b/data.csv"], b"new data");
    assert!(
        !new.contains_key("a/data.csv"),
        "the old folder's files are gone"
    );
    // The open handle still reads the old bytes: the old file was moved away, not rewritten.
    let mut seen = String::new();
    reader.seek(SeekFrom::Start(0)).unwrap();
    reader.read_to_string(&mut seen).unwrap();
    assert_eq!(seen, "old result");
    // Nothing staged is left next to the target.
    assert_eq!(names(tmp.path()), ["out"]);
}

#[test]
fn a_write_that_fails_half_way_leaves_the_old_result_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    first(&dir);
    let old = snapshot(&dir);
    let result = write_dir_atomically(&dir, "summary.csv", |staged| {
        fs::write(staged.join("summary.csv"), "half of a new res")?;
        Err::<(), FillError>("the disk filled up".into())
    });
    let err = result.unwrap_err();
    assert!(err.to_string().contains("the disk filled up"), "{err}");
    assert_eq!(snapshot(&dir), old, "a failed write changed the old result");
    assert_eq!(
        names(tmp.path()),
        ["out"],
        "a staging folder was left behind"
    );

    // The same for a first write: no target appears at all.
    let fresh = tmp.path().join("fresh");
    let result = write_dir_atomically(&fresh, "summary.csv", |staged| {
        fs::write(staged.join("summary.csv"), "half")?;
        Err::<(), FillError>("interrupted".into())
    });
    assert!(result.is_err());
    assert!(!fresh.exists(), "a failed first write left a target");
    assert_eq!(names(tmp.path()), ["out"]);
}
