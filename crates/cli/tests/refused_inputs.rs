//! The corpus of refused inputs: one small file per class of input `spacearm` refuses (a
//! scenario or sweep file, with the robot files some of them name in `refused/robots/`), found by
//! the fuzzers and the adversarial tests or reported by users, each run as the user would and
//! required to exit 2 with a short message (`spacearm: …`, or the argument parser's `error: …`)
//! that names what its header expects.
//!
//! A corpus file's header lines say what it is and what it must give:
//! `# class: WORDS` (what is refused), `# run: ARGS` (the command's arguments, `{file}` the
//! corpus file and `{out}` a folder that must not be made), `# env: NAME=VALUE` (optional),
//! `# expect: TEXT` (one or more fragments of the message) and `# max-bytes: N` (the longest the
//! message may be; 4000 by default). Add a file for every new class of refusal.

mod common;

use common::SPACEARM;
use spacearm_test_support::cli::{run, stderr};
use std::path::{Path, PathBuf};

/// One corpus file's header.
#[derive(Debug, Default)]
struct Entry {
    class: String,
    args: Vec<String>,
    env: Vec<(String, String)>,
    expect: Vec<String>,
    max_bytes: usize,
}

fn entry(path: &Path, out: &Path) -> Entry {
    let text = std::fs::read_to_string(path).unwrap();
    let mut e = Entry {
        max_bytes: 4000,
        ..Entry::default()
    };
    for line in text.lines().take_while(|l| l.starts_with('#')) {
        let Some((field, value)) = line[1..].trim().split_once(": ") else {
            continue;
        };
        match field {
            "class" => e.class = value.to_string(),
            "run" => {
                e.args = value
                    .split_whitespace()
                    .map(|a| {
                        a.replace("{file}", path.to_str().unwrap())
                            .replace("{out}", out.to_str().unwrap())
                    })
                    .collect();
            }
            "env" => {
                let (k, v) = value.split_once('=').unwrap();
                e.env.push((k.to_string(), v.to_string()));
            }
            "expect" => e.expect.push(value.to_string()),
            "max-bytes" => e.max_bytes = value.parse().unwrap(),
            other => panic!("{}: unknown header field {other:?}", path.display()),
        }
    }
    assert!(
        !e.class.is_empty() && !e.args.is_empty() && !e.expect.is_empty(),
        "{}: a corpus file needs class, run and expect lines",
        path.display()
    );
    e
}

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refused");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_refused_class_exits_2_naming_what_it_expects() {
    let files = corpus();
    assert!(files.len() >= 20, "{} corpus files", files.len());
    let root = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (k, path) in files.iter().enumerate() {
        let out = root.path().join(format!("out{k}"));
        let e = entry(path, &out);
        let env: Vec<(&str, &str)> = e
            .env
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        let r = run(SPACEARM, &e.args, Some(root.path()), &env);
        let message = stderr(&r);
        let name = path.file_name().unwrap().to_string_lossy();
        let missing: Vec<&String> = e
            .expect
            .iter()
            .filter(|x| !message.contains(x.as_str()))
            .collect();
        if r.status.code() != Some(2)
            || !missing.is_empty()
            || message.len() > e.max_bytes
            || !(message.starts_with("spacearm: ") || message.starts_with("error: "))
            || out.exists()
        {
            failures.push(format!(
                "{name} ({}): exit {:?}, {} bytes, missing {missing:?}, --out made: {}\n{}",
                e.class,
                r.status.code(),
                message.len(),
                out.exists(),
                message.chars().take(1500).collect::<String>()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // Nothing at all was written where the commands ran.
    assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 0);
}

#[test]
fn a_corpus_file_without_its_header_is_a_mistake_the_harness_reports() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.toml");
    std::fs::write(&path, "# class: something\n[sim]\n").unwrap();
    let result = std::panic::catch_unwind(|| entry(&path, dir.path()));
    assert!(result.is_err());
}
