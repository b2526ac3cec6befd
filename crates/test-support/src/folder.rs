//! A folder as a map of relative path to bytes, and how two folders differ.

use std::collections::BTreeMap;
use std::path::Path;

/// Every file under `dir`, by its path relative to `dir` (`/`-separated), with its bytes.
/// Panics on a folder that cannot be read.
pub fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    walk(dir, false)
}

/// [`snapshot`] with the folders too (as `path/`, with no bytes) and each symbolic link as the
/// text of its target (not followed): everything a command left behind.
pub fn snapshot_all(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    walk(dir, true)
}

fn walk(dir: &Path, everything: bool) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
        for entry in entries {
            let entry = entry.unwrap();
            let path = entry.path();
            let rel = path.strip_prefix(dir).unwrap();
            let rel = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy())
                .collect::<Vec<_>>()
                .join("/");
            let kind = entry.file_type().unwrap();
            if kind.is_dir() {
                if everything {
                    out.insert(format!("{rel}/"), Vec::new());
                }
                stack.push(path);
            } else if kind.is_symlink() && everything {
                let target = std::fs::read_link(&path).unwrap();
                out.insert(rel, target.to_string_lossy().as_bytes().to_vec());
            } else {
                let bytes =
                    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                out.insert(rel, bytes);
            }
        }
    }
    out
}

/// The relative paths whose files differ between two snapshots (missing on one side, or other
/// bytes), in order; empty when the two are the same.
pub fn differences(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>) -> Vec<String> {
    let mut out: Vec<String> = a
        .iter()
        .filter(|(path, bytes)| b.get(*path) != Some(*bytes))
        .map(|(path, _)| path.clone())
        .chain(b.keys().filter(|path| !a.contains_key(*path)).cloned())
        .collect();
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_snapshot_holds_every_file_by_relative_path_and_differences_name_what_changed() {
        let root =
            std::env::temp_dir().join(format!("spacearm-test-support-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("a/b")).unwrap();
        std::fs::create_dir_all(root.join("empty")).unwrap();
        std::fs::write(root.join("top.txt"), b"1").unwrap();
        std::fs::write(root.join("a/b/inner.csv"), b"x,y\n").unwrap();
        let files = snapshot(&root);
        assert_eq!(
            files.keys().collect::<Vec<_>>(),
            ["a/b/inner.csv", "top.txt"]
        );
        assert_eq!(files["a/b/inner.csv"], b"x,y\n");
        let all = snapshot_all(&root);
        assert_eq!(
            all.keys().collect::<Vec<_>>(),
            ["a/", "a/b/", "a/b/inner.csv", "empty/", "top.txt"]
        );
        assert!(differences(&files, &files).is_empty());
        let mut other = files.clone();
        other.insert("top.txt".into(), b"2".to_vec());
        other.insert("new".into(), Vec::new());
        other.remove("a/b/inner.csv");
        assert_eq!(
            differences(&files, &other),
            ["a/b/inner.csv", "new", "top.txt"]
        );
        std::fs::remove_dir_all(&root).unwrap();
    }
}
