//! `spacearm export fmu`: an FMI 2.0 co-simulation FMU (a zip archive) of one controller or the
//! plant of a checked scenario.
//!
//! ```text
//! modelDescription.xml
//! binaries/linux64/spacearm_fmu.so     the built libspacearm_fmu.so (one library, both units)
//! resources/fmu.toml                   which unit: unit = "controller", label = "…" or "plant"
//! resources/scenario.toml              the scenario after --set
//! resources/robot/<file>               the URDF file it names, if any
//! ```

use crate::description::{Layout, MODEL_IDENTIFIER, Unit, guid, model_description};
use crate::units::build;
use spacearm_sim::CheckedScenario;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The variable that names the shared library when it is not beside the executable.
pub const LIBRARY_VARIABLE: &str = "SPACEARM_FMU_LIBRARY";

/// The built library's file name on this platform (`libspacearm_fmu.so` on Linux).
pub fn library_file_name() -> String {
    format!(
        "{}{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// The FMI platform folder of this build (`linux64`, `darwin64`, `win64`).
pub fn platform() -> Result<&'static str, String> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok("linux64"),
        ("macos", "x86_64" | "aarch64") => Ok("darwin64"),
        ("windows", "x86_64") => Ok("win64"),
        (os, arch) => Err(format!("FMI 2.0 has no platform folder for {arch}-{os}")),
    }
}

/// The shared library to put in the FMU: `$SPACEARM_FMU_LIBRARY` if set, else the library
/// beside the running executable (`target/release/` after
/// `cargo build --release -p spacearm-fmu -p spacearm-cli`). A missing library is an error
/// saying how to build it.
pub fn find_library(variable: Option<PathBuf>, executable: &Path) -> Result<PathBuf, String> {
    let (path, from) = match variable {
        Some(path) => (path, format!("${LIBRARY_VARIABLE}")),
        None => (
            executable
                .parent()
                .unwrap_or(Path::new("."))
                .join(library_file_name()),
            "beside the spacearm executable".to_string(),
        ),
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "the FMU library {} ({from}) does not exist: build it with \
             `cargo build --release -p spacearm-fmu -p spacearm-cli` (it lands beside \
             target/release/spacearm), or set {LIBRARY_VARIABLE} to its path",
            path.display()
        ))
    }
}

/// Files by their path under `resources/`.
pub type Files = Vec<(String, Vec<u8>)>;

/// The files under `resources/` for `unit` of `scenario`, and the FMU's GUID.
pub fn resources(scenario: &CheckedScenario, unit: &Unit) -> Result<(Files, String), String> {
    // The layout names the labels when one is unknown; building the unit checks what only it
    // can (a task's reference layer).
    Layout::new(scenario, unit)?;
    build(scenario, unit)?;
    let unit_toml = unit.to_toml();
    let scenario_toml = scenario.file().to_string();
    let robot: Vec<_> = scenario.robot_file().into_iter().collect();
    let bytes: Vec<&[u8]> = robot.iter().map(|f| &f.bytes[..]).collect();
    let id = guid(&unit_toml, &scenario_toml, &bytes);
    let mut files = vec![
        ("fmu.toml".to_string(), unit_toml.into_bytes()),
        ("scenario.toml".to_string(), scenario_toml.into_bytes()),
    ];
    files.extend(robot.iter().map(|f| (f.copy.clone(), f.bytes.to_vec())));
    Ok((files, id))
}

/// Writes the resources of `unit` into folder `dir` (created), returning the GUID: what the
/// library reads at `fmi2Instantiate` (an unpacked FMU's `resources/`).
pub fn write_resources(
    dir: &Path, scenario: &CheckedScenario, unit: &Unit,
) -> Result<String, String> {
    let (files, id) = resources(scenario, unit)?;
    for (name, bytes) in files {
        let path = dir.join(&name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| format!("could not create {}: {e}", parent.display()))?;
        }
        std::fs::write(&path, bytes)
            .map_err(|e| format!("could not write {}: {e}", path.display()))?;
    }
    Ok(id)
}

/// Why an FMU was not written.
#[derive(Clone, Debug, PartialEq)]
pub enum ExportError {
    /// The scenario or the unit cannot make an FMU (bad input).
    Input(String),
    /// The FMU library could not be read or the FMU could not be written (an I/O failure).
    Io(String),
}

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExportError::Input(m) | ExportError::Io(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ExportError {}

/// Writes the FMU of `unit` of `scenario` to `out` (through a temporary file beside it, renamed
/// into place), with `library` as its binary.
pub fn export_fmu(
    scenario: &CheckedScenario, unit: &Unit, library: &Path, out: &Path,
) -> Result<(), ExportError> {
    let (files, id) = resources(scenario, unit).map_err(ExportError::Input)?;
    let layout = Layout::new(scenario, unit).map_err(ExportError::Input)?;
    let description = model_description(scenario, unit, &layout, &id);
    let binary_name = format!(
        "binaries/{}/{MODEL_IDENTIFIER}{}",
        platform().map_err(ExportError::Input)?,
        std::env::consts::DLL_SUFFIX
    );
    let binary = std::fs::read(library).map_err(|e| {
        ExportError::Io(format!(
            "could not read the FMU library {}: {e}",
            library.display()
        ))
    })?;
    let staging = out.with_extension("fmu.partial");
    let write = || -> Result<(), Box<dyn std::error::Error>> {
        let file = std::fs::File::create(&staging)?;
        let mut zip = zip::ZipWriter::new(file);
        let stored = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        let mut entries: Vec<(String, &[u8], u32)> = vec![
            ("modelDescription.xml".into(), description.as_bytes(), 0o644),
            (binary_name.clone(), &binary, 0o755),
        ];
        entries.extend(
            files
                .iter()
                .map(|(name, bytes)| (format!("resources/{name}"), &bytes[..], 0o644)),
        );
        for (name, bytes, mode) in entries {
            zip.start_file(name, stored.unix_permissions(mode))?;
            zip.write_all(bytes)?;
        }
        zip.finish()?.sync_all()?;
        std::fs::rename(&staging, out)?;
        Ok(())
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&staging);
        ExportError::Io(format!("could not write {}: {e}", out.display()))
    })
}
