//! The atomic result folder: a staging folder filled next to the target and renamed into place
//! when complete, the manifest of the files spacearm wrote, the checks that keep a folder holding
//! anyone else's files from being replaced, and the removal of staging folders on a signal (see
//! the [module docs](super)).

use super::{OutputError, io};
use std::fs;
use std::path::{Component, Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// The file, at the top of every folder spacearm writes, that lists the files it wrote there
/// (one relative path a line, `/`-separated, sorted, after a `#` comment line).
pub const MANIFEST: &str = "spacearm-manifest.txt";

/// Fills a fresh staging directory next to `dir` with `fill`, writes its [`MANIFEST`], then
/// renames it to `dir`.
///
/// `dir` must pass [`check_target`] (with no inputs): an existing `dir` is replaced only if it is
/// empty or every file in it is listed in its manifest. `marker` names the file that marks an
/// earlier result of this kind (`summary.csv`, `runs.csv`, …); it is used only to explain a
/// refusal of a folder written by a spacearm that wrote no manifest. On any error, or on a signal
/// handled with [`remove_staging`], the staging directory is removed and `dir` is left as it was.
///
/// `dir` is first spelt as its folder ([`target_path`]: `out/.` and `out/` are `out`). What was
/// computed is never lost to a failing write: if the checks or the move into place fail once
/// `fill` has run (a folder made read-only, a file put in the way, a user's file added to
/// `dir`), the finished folder is kept beside `dir` as `<name>.kept-*`, and if it cannot be made
/// or filled there (the parent folder became read-only, the disk is full), it is filled again in
/// the system's temporary folder; the error is then [`OutputError::Kept`], which names the
/// folder. An interrupt ([`remove_staging`]) keeps nothing.
pub fn write_dir_atomically(
    dir: &Path, marker: &str,
    mut fill: impl FnMut(&Path) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<(), OutputError> {
    let dir = &target_path(dir)?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = dir
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "results".into());
    let mut fill_in = |folder: &Path| -> Result<(), OutputError> {
        fill(folder).map_err(|e| match e.downcast::<OutputError>() {
            Ok(e) => *e,
            Err(e) => OutputError::Extra(e.to_string()),
        })?;
        write_manifest(folder)
    };
    // Checked before anything is written (a refusal here keeps nothing: the caller checked the
    // same before computing, so the target changed meanwhile; the results are still kept).
    let checked = check_target_with(dir, &[], marker);
    let staged = match checked.and_then(|()| StagingFolder::create(&parent, &base)) {
        Ok(staged) => staged,
        Err(e) => return keep_elsewhere(dir, &base, e, &mut fill_in),
    };
    if let Err(e) = fill_in(staged.path()) {
        drop(staged);
        return keep_elsewhere(dir, &base, e, &mut fill_in);
    }
    staged.move_to(dir, &parent, &base)
}

/// After `error` kept the results from `dir`: fills a fresh folder in the system's temporary
/// folder with `fill_in` and returns [`OutputError::Kept`] naming it (or `error` itself if that
/// fails too, or if the process is being interrupted).
fn keep_elsewhere(
    dir: &Path, base: &str, error: OutputError,
    fill_in: &mut dyn FnMut(&Path) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    if staging().closed || matches!(error, OutputError::NotAScenario { .. }) {
        return Err(error);
    }
    // The folder's name, cut short: the name itself may be what could not be made.
    let short: String = base.chars().take(40).collect();
    let Ok(folder) = tempfile::Builder::new()
        .prefix(&format!("spacearm-{short}.kept-"))
        .tempdir_in(std::env::temp_dir())
    else {
        return Err(error);
    };
    match fill_in(folder.path()) {
        Ok(()) => Err(OutputError::Kept {
            dir: dir.to_path_buf(),
            kept: folder.keep(),
            error: Box::new(error),
        }),
        Err(_) => Err(error),
    }
}

/// `dir` spelt as the folder it names, for a result folder: trailing `.` components (and a
/// trailing `/`) dropped, so that `out/.` and `out/` are `out`; a path ending in `..` is the
/// folder it names, resolved as [`resolve`] does (links in its existing part followed), so
/// `out/sub/..` is `out` made absolute. A path that names no folder of its own (empty, `.`, `/`)
/// is refused ([`OutputError::Unsafe`]) before anything is computed, and so is a path the file
/// system would refuse once results are written (too long a name or path: [`NAME_MAX`], [`PATH_MAX`]).
pub fn target_path(dir: &Path) -> Result<PathBuf, OutputError> {
    let mut components: Vec<Component> = dir.components().collect();
    while components.last() == Some(&Component::CurDir) && components.len() > 1 {
        components.pop();
    }
    let resolved = resolve(dir);
    if components.last() == Some(&Component::ParentDir) {
        if resolved.file_name().is_some() {
            return Ok(resolved);
        }
        components = resolved.components().collect();
    }
    match components.last() {
        Some(Component::Normal(_)) => {
            let folder: PathBuf = components.iter().collect();
            check_length(&folder, dir)?;
            Ok(folder)
        }
        last => Err(OutputError::Unsafe {
            action: if fs::symlink_metadata(dir).is_ok() {
                "replace"
            } else {
                "create"
            },
            dir: dir.to_path_buf(),
            reason: match last {
                Some(Component::CurDir) => "it is the current directory; results replace their \
                    folder as a whole, so give a new folder, e.g. --out results"
                    .into(),
                None => "the path is empty".into(),
                _ => "it is the root of the file system, not a folder of its own".into(),
            },
        }),
    }
}

/// The longest name (one path component) a file system takes, in bytes (`NAME_MAX`).
pub const NAME_MAX: usize = 255;
/// The longest path the system takes, in bytes (`PATH_MAX`: 4096 on Linux, 1024 on macOS).
pub const PATH_MAX: usize = if cfg!(target_os = "macos") {
    1024
} else {
    4096
};
/// The bytes a staging folder's name adds to the result folder's (`.NAME.partial-XXXXXX`).
const STAGING_EXTRA: usize = 16;
/// The bytes of a result folder's path kept for the paths inside it (a controller's folder and
/// its files).
const INSIDE: usize = 256;

/// Refuses a result folder whose path the file system would refuse once results are written:
/// a component of `folder` over [`NAME_MAX`] bytes, its own name over `NAME_MAX` less the 16
/// bytes its staging folder's name adds, or the path made absolute over [`PATH_MAX`] less 256
/// bytes kept for the files inside. `dir` is the path as given, for the message.
fn check_length(folder: &Path, dir: &Path) -> Result<(), OutputError> {
    check_path_length(folder).map_err(|e| match e {
        OutputError::Unsafe { action, reason, .. } => OutputError::Unsafe {
            action,
            dir: dir.to_path_buf(),
            reason,
        },
        other => other,
    })
}

/// Refuses an output path (a result folder, or a file written through a staging file beside it
/// such as an FMU) that the file system would refuse once it is written: a component over
/// [`NAME_MAX`] bytes, its own name over `NAME_MAX` less 16 (room for its staging name), or the
/// path made absolute over [`PATH_MAX`] less 256 (room for the files inside a folder).
pub fn check_path_length(dir: &Path) -> Result<(), OutputError> {
    let folder = dir;
    let refuse = |reason: String| OutputError::Unsafe {
        action: if fs::symlink_metadata(dir).is_ok() {
            "replace"
        } else {
            "create"
        },
        dir: dir.to_path_buf(),
        reason,
    };
    let absolute = std::path::absolute(folder).unwrap_or_else(|_| folder.to_path_buf());
    let last = absolute.file_name().map_or(0, |n| n.len());
    if last > NAME_MAX - STAGING_EXTRA {
        return Err(refuse(format!(
            "its name is {last} bytes, over the {} a result folder's name may have (the file \
             system's limit of {NAME_MAX} less {STAGING_EXTRA} for the staging folder written \
             beside it)",
            NAME_MAX - STAGING_EXTRA
        )));
    }
    if let Some(long) = absolute
        .components()
        .map(|c| c.as_os_str().len())
        .find(|&n| n > NAME_MAX)
    {
        return Err(refuse(format!(
            "one of its folders has a name of {long} bytes, over the file system's limit of \
             {NAME_MAX}"
        )));
    }
    let length = absolute.as_os_str().len();
    if length > PATH_MAX - INSIDE {
        return Err(refuse(format!(
            "the path is {length} bytes made absolute, over the {} a result folder's path may \
             have (the system's limit of {PATH_MAX} less {INSIDE} for the files inside it)",
            PATH_MAX - INSIDE
        )));
    }
    Ok(())
}

/// Creates folder `path` and its missing parents, like [`fs::create_dir_all`], for a writer
/// filling a staging folder (see [`write_dir_atomically`]): once [`remove_staging`] has run it
/// fails instead, so a removed staging folder is never made again by a writer still running.
pub fn create_folder(path: &Path) -> Result<(), OutputError> {
    let staging = staging();
    staging.refuse_if_closed(path)?;
    fs::create_dir_all(path).map_err(io("creating", path))
}

/// Checks, before anything is computed, that results can go to `dir`: it is not a file, not the
/// current directory or one of its parents, does not contain any of `inputs` (a scenario or
/// sweep file that a run reads), and either does not exist (then its nearest existing parent must
/// be a writable folder) or is a folder that may be replaced (empty, or every file in it listed
/// in its [`MANIFEST`]). Writes nothing.
pub fn check_target(dir: &Path, inputs: &[&Path]) -> Result<(), OutputError> {
    check_target_with(dir, inputs, "summary.csv")
}

fn check_target_with(dir: &Path, inputs: &[&Path], marker: &str) -> Result<(), OutputError> {
    let dir = &target_path(dir)?;
    let action = if fs::symlink_metadata(dir).is_ok() {
        "replace"
    } else {
        "create"
    };
    let refuse = |reason: String| OutputError::Unsafe {
        action,
        dir: dir.to_path_buf(),
        reason,
    };
    if dir.as_os_str().is_empty() {
        return Err(refuse("the path is empty".into()));
    }
    let resolved = resolve(dir);
    if let Ok(cwd) = std::env::current_dir().map(|c| resolve(&c)) {
        if cwd.starts_with(&resolved) {
            return Err(refuse(format!(
                "it is the current directory{}; results replace their folder as a whole, so give \
                 a new folder, e.g. --out results",
                if cwd == resolved {
                    ""
                } else {
                    " or one of its parents"
                }
            )));
        }
    }
    for input in inputs {
        if resolve(input).starts_with(&resolved) {
            return Err(refuse(format!(
                "it contains {}, which this command reads; results replace their folder as a \
                 whole, so give a folder that holds none of your files",
                input.display()
            )));
        }
    }
    match fs::symlink_metadata(dir) {
        Ok(meta) if meta.is_dir() => replaceable(dir, marker).map_err(refuse),
        Ok(meta) if meta.file_type().is_symlink() => Err(refuse(
            "it is a symbolic link; give the folder itself".into(),
        )),
        Ok(_) => Err(refuse("it is a file, not a folder".into())),
        Err(e)
            if matches!(
                e.kind(),
                std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
            ) =>
        {
            let mut ancestor = dir.parent();
            while let Some(a) = ancestor {
                let a = if a.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    a
                };
                match fs::metadata(a) {
                    Ok(m) if m.is_dir() => {
                        // Made and removed under the staging lock: a signal handler's
                        // remove_staging runs before or after, never with the probe left.
                        let _staging = staging();
                        return tempfile::Builder::new()
                            .prefix(".spacearm-probe-")
                            .tempdir_in(a)
                            .map(drop)
                            .map_err(|e| {
                                refuse(format!("cannot create it in {}: {e}", a.display()))
                            });
                    }
                    Ok(_) => {
                        return Err(refuse(format!("{} is a file, not a folder", a.display())));
                    }
                    Err(_) => ancestor = a.parent(),
                }
            }
            Ok(())
        }
        Err(e) => Err(refuse(format!("cannot read it: {e}"))),
    }
}

/// `path` made absolute with its longest existing prefix resolved (symbolic links, `..`) and
/// the rest normalised lexically: comparable with other resolved paths.
fn resolve(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let components: Vec<Component> = absolute.components().collect();
    // The longest prefix that exists, resolved; `..` in the rest (which does not exist, so holds
    // no links) is taken lexically.
    let (mut out, rest) = (0..=components.len())
        .rev()
        .find_map(|split| {
            let prefix: PathBuf = components[..split].iter().collect();
            prefix
                .canonicalize()
                .ok()
                .map(|c| (c, &components[split..]))
        })
        .unwrap_or((PathBuf::new(), &components[..]));
    for c in rest {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// Whether an existing folder may be replaced: `Ok` if it is empty or every file in it is listed
/// in its manifest, else why not.
fn replaceable(dir: &Path, marker: &str) -> Result<(), String> {
    let files = list_files(dir).map_err(|e| format!("cannot read it: {e}"))?;
    if files.is_empty() {
        return Ok(());
    }
    let manifest = match fs::read_to_string(dir.join(MANIFEST)) {
        Ok(text) => text,
        Err(_) => {
            let why = if dir.join(marker).is_file() {
                format!(
                    "it holds {marker} but no {MANIFEST} (written by an older spacearm?), so \
                     spacearm cannot tell its files from yours"
                )
            } else {
                format!("it is not a spacearm result folder (no {MANIFEST})")
            };
            return Err(format!(
                "{why}; it holds {}; move or delete it yourself, or give another folder",
                sample(&files)
            ));
        }
    };
    let listed: std::collections::HashSet<&str> = manifest
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .collect();
    let foreign: Vec<String> = files
        .into_iter()
        .filter(|f| f != MANIFEST && !listed.contains(f.as_str()))
        .collect();
    if foreign.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "it holds {} that spacearm did not write (not in its {MANIFEST}); replacing the \
             folder would delete {}; move {} elsewhere, or give another folder",
            sample(&foreign),
            if foreign.len() == 1 { "it" } else { "them" },
            if foreign.len() == 1 { "it" } else { "them" },
        ))
    }
}

/// A few paths for a message: up to three, then how many more.
fn sample(files: &[String]) -> String {
    let shown: Vec<&str> = files.iter().take(3).map(String::as_str).collect();
    let more = files.len().saturating_sub(shown.len());
    let mut s = shown.join(", ");
    if more > 0 {
        s.push_str(&format!(" and {more} more file(s)"));
    }
    s
}

/// Every file (anything that is not a folder: links too) under `dir`, as sorted `/`-separated
/// relative paths.
fn list_files(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d)? {
            let entry = entry?;
            let path = entry.path();
            if entry.file_type()?.is_dir() {
                stack.push(path);
            } else {
                let rel = path.strip_prefix(dir).unwrap_or(&path);
                let parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                out.push(parts.join("/"));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Writes the manifest of a filled staging folder: every file in it.
fn write_manifest(dir: &Path) -> Result<(), OutputError> {
    let files = list_files(dir).map_err(io("reading", dir))?;
    let mut text = String::from(
        "# Written by spacearm: the files below are its own, and the next run into this folder \
         replaces them. A folder holding any other file is never replaced.\n",
    );
    for f in files.iter().filter(|f| *f != MANIFEST) {
        text.push_str(f);
        text.push('\n');
    }
    let path = dir.join(MANIFEST);
    fs::write(&path, text).map_err(io("writing", &path))
}

/// The staging folders being filled, for [`remove_staging`], and whether it has run.
struct Staging {
    folders: Vec<PathBuf>,
    closed: bool,
}

/// Making a staging folder (and registering it), making a folder inside one
/// ([`create_folder`]), removing one and moving a finished one into place all hold this lock.
/// So [`remove_staging`] sees each staging folder either not yet made or registered, never a
/// swap half done, and nothing is made or moved once it has run.
static STAGING: Mutex<Staging> = Mutex::new(Staging {
    folders: Vec::new(),
    closed: false,
});

fn staging() -> MutexGuard<'static, Staging> {
    STAGING.lock().unwrap_or_else(|e| e.into_inner())
}

impl Staging {
    /// Fails once [`remove_staging`] has run: the process is on its way out.
    fn refuse_if_closed(&self, path: &Path) -> Result<(), OutputError> {
        if self.closed {
            let why = "interrupted: the staging folders were removed";
            return Err(io("creating", path)(std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                why,
            )));
        }
        Ok(())
    }
}

/// A staging folder, registered for [`remove_staging`] while it lives and removed when dropped
/// unless it was moved into place.
struct StagingFolder {
    path: PathBuf,
    /// Removes the folder when dropped; taken when it is moved into place.
    tmp: Option<tempfile::TempDir>,
}

impl StagingFolder {
    /// Makes `parent` (if need be) and a fresh `.<base>.partial-*` folder in it, and registers
    /// the folder, all under the registry's lock.
    fn create(parent: &Path, base: &str) -> Result<Self, OutputError> {
        let mut staging = staging();
        staging.refuse_if_closed(parent)?;
        fs::create_dir_all(parent).map_err(io("creating", parent))?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{base}.partial-"))
            .tempdir_in(parent)
            .map_err(io("creating a temporary directory in", parent))?;
        staging.folders.push(tmp.path().to_path_buf());
        Ok(Self {
            path: tmp.path().to_path_buf(),
            tmp: Some(tmp),
        })
    }

    fn path(&self) -> &Path {
        &self.path
    }

    /// Moves the finished folder to `dir` (see [`replace_dir`]) under the registry's lock, so a
    /// signal handler waits for the swap and then sees the finished `dir`; removes it if the move
    /// fails, and touches nothing if [`remove_staging`] has already run.
    fn move_to(mut self, dir: &Path, parent: &Path, base: &str) -> Result<(), OutputError> {
        let mut staging = staging();
        staging.refuse_if_closed(dir)?;
        if let Some(tmp) = self.tmp.take() {
            // From here the folder is moved (or removed) below, not when `tmp` is dropped.
            let _ = tmp.keep();
        }
        let result = replace_dir(&self.path, dir, parent, base);
        staging.folders.retain(|s| *s != self.path);
        result.map_err(|error| {
            // The finished folder stays: beside `dir` under a name of its own, or where it is.
            let kept = tempfile::Builder::new()
                .prefix(&format!("{base}.kept-"))
                .tempdir_in(parent)
                .map(tempfile::TempDir::keep)
                .and_then(|k| fs::rename(&self.path, &k).map(|()| k))
                .unwrap_or_else(|_| self.path.clone());
            OutputError::Kept {
                dir: dir.to_path_buf(),
                kept,
                error: Box::new(error),
            }
        })
    }
}

impl Drop for StagingFolder {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            let mut staging = staging();
            drop(tmp);
            staging.folders.retain(|s| *s != self.path);
        }
    }
}

/// Removes every staging folder still being written, for a signal handler before the process
/// exits; a result being moved into place is finished first. Returns how many folders it
/// removed. Afterwards no staging folder, or folder inside one, is made and none is moved into
/// place (those writes fail); call it only on the way out.
pub fn remove_staging() -> usize {
    let mut staging = staging();
    staging.closed = true;
    let n = staging.folders.len();
    for path in staging.folders.drain(..) {
        remove_retrying(&path, |p| fs::remove_dir_all(p));
    }
    n
}

/// Whether [`remove_staging`] has run: the process is being interrupted, and a write that failed
/// meanwhile failed because its staging folder was removed.
pub fn interrupted() -> bool {
    staging().closed
}

/// Calls `remove` on `path` until the path is gone, at most five times 20 ms apart: another
/// thread may still be adding files to it.
fn remove_retrying(path: &Path, mut remove: impl FnMut(&Path) -> std::io::Result<()>) {
    for _ in 0..5 {
        if remove(path).is_ok() || !path.exists() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Renames `staged` to `dir`. An existing `dir` is first moved into a temporary folder in
/// `parent` (and put back if the second rename fails), which is then removed.
fn replace_dir(staged: &Path, dir: &Path, parent: &Path, base: &str) -> Result<(), OutputError> {
    if dir.exists() {
        let old = tempfile::Builder::new()
            .prefix(&format!(".{base}.old-"))
            .tempdir_in(parent)
            .map_err(io("creating a temporary directory in", parent))?
            .keep();
        let old_target = old.join("previous");
        let result = fs::rename(dir, &old_target)
            .map_err(io("moving the previous results away from", dir))
            .and_then(|()| {
                fs::rename(staged, dir).map_err(|source| {
                    let _ = fs::rename(&old_target, dir);
                    OutputError::Io {
                        action: "moving the new results to",
                        path: dir.to_path_buf(),
                        error: source,
                    }
                })
            });
        let _ = fs::remove_dir_all(&old);
        result
    } else {
        fs::rename(staged, dir).map_err(io("moving the new results to", dir))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The only test in the library's unit-test harness that touches the staging registry,
    /// which `remove_staging` drains and closes for the whole process. Tests that write results
    /// belong in tests/integration, a process of its own.
    #[test]
    fn a_signal_removes_only_unfinished_staging_folders_and_then_nothing_is_written() {
        let root = tempfile::tempdir().unwrap();
        let staging_left = || {
            fs::read_dir(root.path())
                .unwrap()
                .filter(|e| {
                    e.as_ref()
                        .unwrap()
                        .file_name()
                        .to_string_lossy()
                        .contains(".partial-")
                })
                .count()
        };
        // A write that fails on its own unregisters and removes its staging folder.
        let c = root.path().join("c");
        write_dir_atomically(&c, "x.csv", |_| Err("failed".into())).unwrap_err();
        assert_eq!(staging().folders.len(), 0);
        assert!(!c.exists() && staging_left() == 0);
        // An earlier result in `a`, which the interrupted write below must leave as it was.
        let (a, b) = (root.path().join("a"), root.path().join("b"));
        write_dir_atomically(&a, "x.csv", |staged| {
            fs::write(staged.join("x.csv"), "old")?;
            Ok(())
        })
        .unwrap();
        let mut staged_a = None;
        let e = write_dir_atomically(&a, "x.csv", |staged| {
            staged_a = Some(staged.to_path_buf());
            create_folder(&staged.join("sub"))?;
            write_dir_atomically(&b, "x.csv", |staged| {
                fs::write(staged.join("x.csv"), "b")?;
                Ok(())
            })?;
            // b is in place and a is still being written: a signal now must remove a's
            // staging folder, and only that.
            assert!(b.join("x.csv").is_file());
            assert_eq!(remove_staging(), 1);
            assert!(!staged.exists());
            // The writer runs on until the process exits: it cannot make the folder again
            // (files cannot be written into a removed folder; folders go through
            // create_folder), nor start another staging folder.
            let again = create_folder(&staged.join("sub")).unwrap_err();
            assert!(again.to_string().contains("interrupted"), "{again}");
            assert!(!staged.exists());
            let nested = root.path().join("d");
            let e =
                write_dir_atomically(&nested, "x.csv", |_| panic!("must not fill")).unwrap_err();
            assert!(e.to_string().contains("interrupted"), "{e}");
            assert!(!nested.exists());
            Ok(())
        })
        .unwrap_err();
        // The write of `a` fails (its manifest cannot be written into the removed folder), and
        // `a` holds the earlier result.
        assert!(e.to_string().contains("partial-"), "{e}");
        assert!(!staged_a.unwrap().exists());
        assert_eq!(fs::read_to_string(a.join("x.csv")).unwrap(), "old");
        assert!(b.join("x.csv").is_file());
        assert_eq!(staging_left(), 0);
        // A staging folder finished just as the signal came is not moved into place either.
        let finished = root.path().join(".a.partial-finished");
        fs::create_dir(&finished).unwrap();
        fs::write(finished.join("x.csv"), "new").unwrap();
        let folder = StagingFolder {
            path: finished.clone(),
            tmp: None,
        };
        let e = folder.move_to(&a, root.path(), "a").unwrap_err();
        assert!(e.to_string().contains("interrupted"), "{e}");
        assert_eq!(fs::read_to_string(a.join("x.csv")).unwrap(), "old");
        assert_eq!(fs::read_to_string(finished.join("x.csv")).unwrap(), "new");
        assert_eq!(remove_staging(), 0);
    }

    #[test]
    fn removal_is_retried_while_the_folder_is_still_there_and_only_then() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("partial");
        fs::create_dir(&dir).unwrap();
        // Fails twice (a worker still adding files), then succeeds.
        let mut calls = 0;
        remove_retrying(&dir, |p| {
            calls += 1;
            if calls < 3 {
                Err(std::io::ErrorKind::DirectoryNotEmpty.into())
            } else {
                fs::remove_dir_all(p)
            }
        });
        assert_eq!(calls, 3);
        assert!(!dir.exists());
        // A failure with the folder gone (removed by someone else) is not retried.
        let mut calls = 0;
        remove_retrying(&dir, |_| {
            calls += 1;
            Err(std::io::ErrorKind::NotFound.into())
        });
        assert_eq!(calls, 1);
        // A folder that cannot be removed is given up on after five tries.
        fs::create_dir(&dir).unwrap();
        let mut calls = 0;
        remove_retrying(&dir, |_| {
            calls += 1;
            Err(std::io::ErrorKind::PermissionDenied.into())
        });
        assert_eq!(calls, 5);
        assert!(dir.exists());
    }
}
