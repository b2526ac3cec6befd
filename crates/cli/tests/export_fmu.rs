//! `spacearm export fmu`: the archive's layout, a write that fails (exit 1, an I/O failure), and
//! refusals (a missing library, an unknown label) with exit status 2 and a message saying what to
//! do. FMPy checks the FMUs themselves
//! (python/tests/test_fmu.py) and crates/fmu/tests the FMI functions.

mod common;

use common::SPACEARM;
use spacearm_test_support::cli::{run, stderr, stdout};

#[test]
fn an_fmu_holds_its_description_library_and_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let library = dir.path().join("libstand-in.so");
    std::fs::write(&library, b"stand-in library").unwrap();
    let out = dir.path().join("wnn.fmu");
    let lib = library.to_str().unwrap();
    let r = run(
        SPACEARM,
        &[
            "export",
            "fmu",
            "case3",
            "--controller",
            "NFTSMC-WNN",
            "--set",
            "sim.duration=2",
            "--out",
            out.to_str().unwrap(),
        ],
        None,
        &[("SPACEARM_FMU_LIBRARY", lib)],
    );
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    assert!(
        stdout(&r).contains("controller NFTSMC-WNN of case3"),
        "{}",
        stdout(&r)
    );
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[..4], b"PK\x03\x04", "a zip archive");
    // Stored entries: every name and the library's bytes appear as they are.
    let text = String::from_utf8_lossy(&bytes);
    for needle in [
        "modelDescription.xml",
        "binaries/linux64/spacearm_fmu.so",
        "resources/fmu.toml",
        "resources/scenario.toml",
        "stand-in library",
        r#"stepSize="0.0001""#,
        r#"stopTime="2.0""#,
        r#"name="controllers.NFTSMC-WNN.reaching.eps""#,
    ] {
        assert!(text.contains(needle), "{needle} missing");
    }
    assert!(!dir.path().join("wnn.fmu.partial").exists());
}

#[test]
fn a_missing_library_or_label_is_refused_with_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.fmu");
    let missing = dir.path().join("nothing.so");
    let r = run(
        SPACEARM,
        &[
            "export",
            "fmu",
            "case3",
            "--plant",
            "--out",
            out.to_str().unwrap(),
        ],
        None,
        &[("SPACEARM_FMU_LIBRARY", missing.to_str().unwrap())],
    );
    assert_eq!(r.status.code(), Some(2));
    let e = stderr(&r);
    assert!(
        e.contains("cargo build --release -p spacearm-fmu -p spacearm-cli"),
        "{e}"
    );
    assert!(e.contains("nothing.so"), "{e}");
    let library = dir.path().join("lib.so");
    std::fs::write(&library, b"x").unwrap();
    let r = run(
        SPACEARM,
        &[
            "export",
            "fmu",
            "case3",
            "--controller",
            "PID",
            "--out",
            out.to_str().unwrap(),
        ],
        None,
        &[("SPACEARM_FMU_LIBRARY", library.to_str().unwrap())],
    );
    assert_eq!(r.status.code(), Some(2));
    let e = stderr(&r);
    assert!(
        e.contains(
            r#"--controller "PID": the scenario's controllers are ["NFTSMC", "NFTSMC-WNN"]"#
        ),
        "{e}"
    );
    let r = run(
        SPACEARM,
        &["export", "fmu", "case3", "--out", "x.fmu"],
        None,
        &[],
    );
    assert_eq!(r.status.code(), Some(2), "neither --controller nor --plant");
    assert!(!out.exists());
}

#[test]
fn an_fmu_that_cannot_be_written_is_an_io_failure_not_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let library = dir.path().join("lib.so");
    std::fs::write(&library, b"x").unwrap();
    // Below a file: the staging file cannot be created. Into a folder: the rename fails.
    std::fs::write(dir.path().join("file"), b"").unwrap();
    std::fs::create_dir(dir.path().join("folder.fmu")).unwrap();
    std::fs::write(dir.path().join("folder.fmu/keep"), b"").unwrap();
    for out in ["file/x.fmu", "folder.fmu"] {
        let path = dir.path().join(out);
        let r = run(
            SPACEARM,
            &[
                "export",
                "fmu",
                "case3",
                "--plant",
                "--out",
                path.to_str().unwrap(),
            ],
            None,
            &[("SPACEARM_FMU_LIBRARY", library.to_str().unwrap())],
        );
        let e = stderr(&r);
        assert_eq!(r.status.code(), Some(1), "{out}: {e}");
        assert!(
            e.contains("could not write") && e.contains(out),
            "{out}: {e}"
        );
    }
    assert!(dir.path().join("folder.fmu/keep").exists());
    let mut left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(
        left,
        ["file", "folder.fmu", "lib.so"],
        "no staging file left"
    );
}
