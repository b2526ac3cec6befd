//! The rules that keep result writing from touching a user's files, case by case (the module
//! docs of `spacearm_sim::output`), and the folder names labels become.

use spacearm_sim::OutputError;
use spacearm_sim::output::{MANIFEST, check_target, folder_name, write_dir_atomically};
use std::fs;
use std::path::Path;

/// The refusal's action and reason, or a panic naming what came instead.
fn refusal(result: Result<(), OutputError>) -> (&'static str, String) {
    match result {
        Err(OutputError::Unsafe { action, reason, .. }) => (action, reason),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn labels_become_safe_folder_names() {
    for (label, folder) in [
        ("NFTSMC-WNN", "NFTSMC-WNN"),
        ("kappa=0.5+b_2.x", "kappa=0.5+b_2.x"),
        ("a b/c\\d:e", "a_b_c_d_e"),
        ("rho é", "rho__"),
        (".hidden", "_hidden"),
        ("..", "_."),
        ("", "run"),
    ] {
        assert_eq!(folder_name(label), folder, "{label:?}");
    }
    let long = "x".repeat(70);
    assert_eq!(folder_name(&long), "x".repeat(64));
}

#[test]
fn an_empty_path_the_working_directory_and_its_parents_are_refused() {
    let (action, reason) = refusal(check_target(Path::new(""), &[]));
    assert_eq!((action, reason.as_str()), ("create", "the path is empty"));
    let cwd = std::env::current_dir().unwrap();
    let (action, reason) = refusal(check_target(&cwd, &[]));
    assert_eq!(action, "replace");
    assert!(
        reason.starts_with("it is the current directory;"),
        "{reason}"
    );
    let (_, reason) = refusal(check_target(cwd.parent().unwrap(), &[]));
    assert!(
        reason.starts_with("it is the current directory or one of its parents;"),
        "{reason}"
    );
    // The same folder spelled with `.` and `..`.
    let spelled = cwd.join("src").join("..").join(".");
    let (_, reason) = refusal(check_target(&spelled, &[]));
    assert!(
        reason.starts_with("it is the current directory;"),
        "{reason}"
    );
}

#[test]
fn a_folder_holding_an_input_is_refused_however_the_input_is_spelled() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let input = out.join("sub").join("..").join(".").join("scenario.toml");
    let (action, reason) = refusal(check_target(&out, &[Path::new("elsewhere.toml"), &input]));
    assert_eq!(action, "create");
    assert!(reason.starts_with("it contains "), "{reason}");
    assert!(reason.contains("which this command reads"), "{reason}");
    // An input next to the folder is fine.
    check_target(&out, &[&tmp.path().join("scenario.toml")]).unwrap();
    // The folder spelled through a folder that does not exist: `missing/..` is `tmp` itself.
    let spelled = tmp.path().join("missing").join("..").join("out");
    let (_, reason) = refusal(check_target(&spelled, &[&out.join("scenario.toml")]));
    assert!(reason.starts_with("it contains "), "{reason}");
}

#[test]
fn files_links_and_paths_under_a_file_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("notes.txt");
    fs::write(&file, "mine").unwrap();
    let (action, reason) = refusal(check_target(&file, &[]));
    assert_eq!(
        (action, reason.as_str()),
        ("replace", "it is a file, not a folder")
    );
    let (action, reason) = refusal(check_target(&file.join("out").join("deeper"), &[]));
    assert_eq!(action, "create");
    assert_eq!(
        reason,
        format!("{} is a file, not a folder", file.display())
    );
    let folder = tmp.path().join("real");
    fs::create_dir(&folder).unwrap();
    let link = tmp.path().join("link");
    std::os::unix::fs::symlink(&folder, &link).unwrap();
    let (_, reason) = refusal(check_target(&link, &[]));
    assert_eq!(reason, "it is a symbolic link; give the folder itself");
    assert_eq!(fs::read_to_string(&file).unwrap(), "mine");
}

#[test]
fn a_new_folder_or_an_empty_one_is_accepted_and_the_check_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    check_target(&tmp.path().join("a").join("b").join("c"), &[]).unwrap();
    let empty = tmp.path().join("empty");
    fs::create_dir(&empty).unwrap();
    check_target(&empty, &[]).unwrap();
    let names: Vec<_> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["empty"], "no probe folder left behind");
}

#[test]
fn a_folder_with_files_spacearm_did_not_list_is_refused_naming_them() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("results");
    fs::create_dir_all(dir.join("sub")).unwrap();
    for f in ["a.txt", "b.txt", "sub/c.txt", "sub/d.txt", "e.txt"] {
        fs::write(dir.join(f), "x").unwrap();
    }
    let (action, reason) = refusal(check_target(&dir, &[]));
    assert_eq!(action, "replace");
    assert_eq!(
        reason,
        format!(
            "it is not a spacearm result folder (no {MANIFEST}); it holds a.txt, b.txt, e.txt and \
             2 more file(s); move or delete it yourself, or give another folder"
        )
    );
    // A result of an older spacearm: its marker, no manifest.
    fs::write(dir.join("summary.csv"), "label\n").unwrap();
    let (_, reason) = refusal(check_target(&dir, &[]));
    assert!(
        reason.starts_with(&format!(
            "it holds summary.csv but no {MANIFEST} (written by an older spacearm?)"
        )),
        "{reason}"
    );
    // A manifest listing all but one: that one is named, alone.
    let listed = "# comment\nsummary.csv\na.txt\nb.txt\nsub/c.txt\n\ne.txt\n";
    fs::write(dir.join(MANIFEST), listed).unwrap();
    let (_, reason) = refusal(check_target(&dir, &[]));
    assert_eq!(
        reason,
        format!(
            "it holds sub/d.txt that spacearm did not write (not in its {MANIFEST}); replacing \
             the folder would delete it; move it elsewhere, or give another folder"
        )
    );
    // Two unlisted: "them".
    fs::write(dir.join("f.txt"), "x").unwrap();
    let (_, reason) = refusal(check_target(&dir, &[]));
    assert!(reason.contains("f.txt, sub/d.txt that"), "{reason}");
    assert!(
        reason.contains("would delete them; move them elsewhere"),
        "{reason}"
    );
    // Everything listed: it may be replaced.
    fs::write(dir.join(MANIFEST), format!("{listed}sub/d.txt\nf.txt\n")).unwrap();
    check_target(&dir, &[]).unwrap();
    // A comment line lists no file, not even one of the same name.
    fs::write(dir.join("# comment"), "x").unwrap();
    let (_, reason) = refusal(check_target(&dir, &[]));
    assert!(
        reason.starts_with("it holds # comment that spacearm did not write"),
        "{reason}"
    );
}

#[test]
fn a_path_the_system_cannot_look_up_is_refused_with_its_reason() {
    let tmp = tempfile::tempdir().unwrap();
    // A name longer than a file name may be (255 bytes on Linux file systems), in a folder that
    // could hold it: the check refuses it up front, with the limit, instead of failing after
    // the run.
    let long = tmp.path().join("x".repeat(300));
    let (action, reason) = refusal(check_target(&long, &[]));
    assert_eq!(action, "create");
    assert!(
        reason.starts_with("its name is 300 bytes, over the 239"),
        "{reason}"
    );
    // A loop of symbolic links on the way.
    std::os::unix::fs::symlink(tmp.path().join("b"), tmp.path().join("a")).unwrap();
    std::os::unix::fs::symlink(tmp.path().join("a"), tmp.path().join("b")).unwrap();
    let (_, reason) = refusal(check_target(&tmp.path().join("a").join("out"), &[]));
    assert!(reason.starts_with("cannot read it: "), "{reason}");
}

#[test]
fn a_folder_written_atomically_lists_its_files_and_replaces_its_predecessor() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let fill = |files: &'static [&'static str]| {
        move |staged: &Path| -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
            for f in files {
                let path = staged.join(f);
                fs::create_dir_all(path.parent().unwrap())?;
                fs::write(path, f)?;
            }
            Ok(())
        }
    };
    write_dir_atomically(&dir, "runs.csv", fill(&["runs.csv", "b/z.csv", "a.csv"])).unwrap();
    let manifest = fs::read_to_string(dir.join(MANIFEST)).unwrap();
    let lines: Vec<&str> = manifest.lines().collect();
    assert!(lines[0].starts_with("# Written by spacearm"), "{manifest}");
    assert_eq!(lines[1..], ["a.csv", "b/z.csv", "runs.csv"]);
    // The second write replaces every listed file, the nested ones too.
    write_dir_atomically(&dir, "runs.csv", fill(&["runs.csv"])).unwrap();
    assert!(!dir.join("a.csv").exists() && !dir.join("b").exists());
    assert_eq!(
        fs::read_to_string(dir.join("runs.csv")).unwrap(),
        "runs.csv"
    );
    let names: Vec<_> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["out"], "no staging folder left");
}

#[test]
fn a_failing_fill_leaves_the_previous_folder_and_no_staging() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    write_dir_atomically(&dir, "runs.csv", |staged| {
        fs::write(staged.join("runs.csv"), "first")?;
        Ok(())
    })
    .unwrap();
    let err = write_dir_atomically(&dir, "runs.csv", |staged| {
        fs::write(staged.join("runs.csv"), "second")?;
        Err("the plot could not be drawn".into())
    })
    .unwrap_err();
    assert!(
        matches!(&err, OutputError::Extra(m) if m == "the plot could not be drawn"),
        "{err:?}"
    );
    // An error of this module's own kind comes back as it was.
    let err = write_dir_atomically(&dir, "runs.csv", |_| {
        Err(Box::new(OutputError::Extra("inner".into())))
    })
    .unwrap_err();
    assert!(
        matches!(&err, OutputError::Extra(m) if m == "inner"),
        "{err:?}"
    );
    assert_eq!(fs::read_to_string(dir.join("runs.csv")).unwrap(), "first");
    let names: Vec<_> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["out"]);
    // A refused target is not touched at all; what was computed is kept elsewhere, and the
    // error says where and why.
    let mine = tmp.path().join("mine");
    fs::create_dir(&mine).unwrap();
    fs::write(mine.join("thesis.tex"), "precious").unwrap();
    let err = write_dir_atomically(&mine, "runs.csv", |staged| {
        fs::write(staged.join("runs.csv"), "computed")?;
        Ok(())
    })
    .unwrap_err();
    let OutputError::Kept { kept, error, .. } = &err else {
        panic!("{err:?}")
    };
    assert!(
        matches!(
            **error,
            OutputError::Unsafe {
                action: "replace",
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        fs::read_to_string(kept.join("runs.csv")).unwrap(),
        "computed"
    );
    fs::remove_dir_all(kept).unwrap();
    assert_eq!(
        fs::read_to_string(mine.join("thesis.tex")).unwrap(),
        "precious"
    );
    assert_eq!(fs::read_dir(&mine).unwrap().count(), 1);
}
