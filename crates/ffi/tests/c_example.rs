//! The C example (examples/c/replay.c), built with the system's `cc` against the shared library
//! and run on a result folder as `spacearm run` writes it (`write_results`, every sample
//! recorded): its torques are the run's, bit for bit.
#![allow(missing_docs)]

use spacearm_sim::{presets, run_scenario, write_results};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder of `libspacearm_ffi.so` that cargo built for these tests.
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let name = format!(
        "{}spacearm_ffi{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    [deps, deps.parent().unwrap()]
        .into_iter()
        .find(|d| d.join(&name).is_file())
        .unwrap_or_else(|| panic!("{name} not found beside {}", exe.display()))
        .to_path_buf()
}

#[test]
fn the_c_example_gives_the_runs_torques_bit_for_bit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().unwrap();
    let lib = library_dir();
    let exe = dir.path().join("replay");
    let built = Command::new("cc")
        .args(["-O2", "-Wall", "-Wextra", "-Werror", "-std=c11", "-I"])
        .arg(root.join("crates/ffi/include"))
        .arg(root.join("examples/c/replay.c"))
        .arg("-L")
        .arg(&lib)
        .arg("-lspacearm_ffi")
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("the system's C compiler `cc` runs");
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    for (mut scenario, label, samples) in [
        (
            presets::case3(),
            "NFTSMC-WNN",
            "10000 samples of 3 coordinates",
        ),
        (
            presets::spatial_case3(),
            "NFTSMC",
            "1000 samples of 7 coordinates",
        ),
    ] {
        scenario.sim.duration = 1.0;
        scenario.metrics.window = Some([0.0, 1.0]);
        scenario.record.every = 1;
        let checked = scenario.validate().unwrap();
        let out = dir.path().join(checked.name());
        write_results(&run_scenario(&checked), &out).unwrap();
        let run = Command::new(&exe)
            .arg(out.join("scenario.toml"))
            .arg(label)
            .arg(out.join(label).join("timeseries.csv"))
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert!(
            run.status.success(),
            "{stdout}{}",
            String::from_utf8_lossy(&run.stderr)
        );
        assert!(
            stdout.contains(&format!("{samples}: 0 torques differ")),
            "{stdout}"
        );
    }
}
