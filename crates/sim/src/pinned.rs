//! Robot files pinned for the life of a sweep or a tune: read once, and every later read of the
//! same path in the process (each run's robot, the copy its result folder keeps, the identity's
//! hash) gets those bytes. A sweep's identity then covers exactly the robot its runs use, even if
//! the file is edited while the sweep runs, and the file is not read and parsed again for every
//! run.
//!
//! A [`Pin`] holds the bytes; the registry is keyed by the path made absolute (without touching
//! the file system). Two holders of one path share the first reading while either lives; the
//! entry goes when the last pin is dropped, so a later sweep reads the file as it is then.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard, OnceLock};

struct Entry {
    bytes: Arc<[u8]>,
    holders: usize,
}

fn registry() -> MutexGuard<'static, HashMap<PathBuf, Entry>> {
    static REGISTRY: OnceLock<Mutex<HashMap<PathBuf, Entry>>> = OnceLock::new();
    REGISTRY
        .get_or_init(Mutex::default)
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn key(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// A pinned file; the pin is released when the last clone is dropped.
#[derive(Debug)]
pub struct Pin {
    key: PathBuf,
}

impl Pin {
    /// Pins `path` with the bytes it holds now (or, if it is pinned already, the pinned ones).
    /// `None` if it cannot be read whole within `max_bytes`: then nothing is pinned and the
    /// readers report the file's problem as they always do.
    pub fn new(path: &Path, max_bytes: u64) -> Option<Self> {
        let key = key(path);
        let mut map = registry();
        if let Some(entry) = map.get_mut(&key) {
            entry.holders += 1;
            return Some(Self { key });
        }
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(max_bytes.saturating_add(1)).read_to_end(&mut bytes))
            .ok()?;
        if bytes.len() as u64 > max_bytes {
            return None;
        }
        map.insert(
            key.clone(),
            Entry {
                bytes: bytes.into(),
                holders: 1,
            },
        );
        Some(Self { key })
    }
}

impl Clone for Pin {
    fn clone(&self) -> Self {
        if let Some(entry) = registry().get_mut(&self.key) {
            entry.holders += 1;
        }
        Self {
            key: self.key.clone(),
        }
    }
}

impl Drop for Pin {
    fn drop(&mut self) {
        let mut map = registry();
        if let Some(entry) = map.get_mut(&self.key) {
            entry.holders -= 1;
            if entry.holders == 0 {
                map.remove(&self.key);
            }
        }
    }
}

/// The pinned bytes of `path`, if a [`Pin`] of it lives.
pub fn pinned(path: &Path) -> Option<Arc<[u8]>> {
    registry().get(&key(path)).map(|e| Arc::clone(&e.bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pinned_file_reads_as_it_was_until_the_last_pin_goes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("robot.urdf");
        std::fs::write(&path, "first").unwrap();
        let pin = Pin::new(&path, 100).unwrap();
        std::fs::write(&path, "second").unwrap();
        assert_eq!(&*pinned(&path).unwrap(), b"first");
        // A second holder shares the first reading.
        let other = Pin::new(&path, 100).unwrap();
        let copy = pin.clone();
        drop(pin);
        drop(other);
        assert_eq!(&*pinned(&path).unwrap(), b"first", "one holder is left");
        drop(copy);
        assert!(pinned(&path).is_none(), "released with the last holder");
        let again = Pin::new(&path, 100).unwrap();
        assert_eq!(&*pinned(&path).unwrap(), b"second");
        drop(again);
    }

    #[test]
    fn two_files_pinned_at_once_keep_their_own_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.urdf"), dir.path().join("b.urdf"));
        std::fs::write(&a, "robot a").unwrap();
        std::fs::write(&b, "robot b").unwrap();
        let pins = (Pin::new(&a, 100).unwrap(), Pin::new(&b, 100).unwrap());
        assert_eq!(&*pinned(&a).unwrap(), b"robot a");
        assert_eq!(&*pinned(&b).unwrap(), b"robot b");
        drop(pins.0);
        assert!(pinned(&a).is_none());
        assert_eq!(&*pinned(&b).unwrap(), b"robot b", "b's pin still holds");
        drop(pins.1);
    }

    #[test]
    fn a_file_over_the_limit_or_missing_is_not_pinned() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.urdf");
        std::fs::write(&path, "0123456789").unwrap();
        assert!(Pin::new(&path, 9).is_none());
        assert!(pinned(&path).is_none());
        let fits = Pin::new(&path, 10);
        assert_eq!(pinned(&path).as_deref(), Some(&b"0123456789"[..]));
        drop(fits);
        assert!(Pin::new(&dir.path().join("missing.urdf"), 10).is_none());
    }
}
