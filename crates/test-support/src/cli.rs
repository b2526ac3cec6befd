//! Running a binary as a user does and reading what it printed. The binary's path comes from
//! the test (`env!("CARGO_BIN_EXE_spacearm")` exists only in the tests of the crate that builds
//! it).

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, Output};

/// `bin` with `args`, run from `dir` (the test's own working folder when `None`) with `env`
/// added to its environment, to completion: its status, stdout and stderr. Panics only when the
/// binary cannot be started.
pub fn run<S: AsRef<OsStr>>(
    bin: &str, args: &[S], dir: Option<&Path>, env: &[(&str, &str)],
) -> Output {
    let mut command = Command::new(bin);
    command.args(args).envs(env.iter().copied());
    if let Some(dir) = dir {
        command.current_dir(dir);
    }
    command
        .output()
        .unwrap_or_else(|e| panic!("{bin} did not start: {e}"))
}

/// Stdout as text.
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Stderr as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}
