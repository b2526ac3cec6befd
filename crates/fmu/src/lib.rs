//! # spacearm-fmu
//!
//! FMI 2.0 co-simulation FMUs of a scenario's controllers and of its plant, from one shared
//! library (`libspacearm_fmu.so`), and their export (`spacearm export fmu`). docs/fmi.md shows
//! them used from FMPy, Simulink and OpenModelica; docs/SPEC.md §4 defines the sampling they
//! reproduce.
//!
//! - [`description`]: which unit an FMU holds, its variables and its `modelDescription.xml`;
//! - [`export`]: the `.fmu` archive (the description, the library, the scenario as resources);
//! - [`instance`]: one instance and the FMI 2.0 state machine, in safe Rust;
//! - [`fmi2`]: the exported C functions (`fmi2Instantiate`, `fmi2DoStep`, …).
//!
//! The protocol: a controller FMU computes `tau` when it is read at communication point `t_k`,
//! from the `q`, `qdot` set at `t_k` (direct feedthrough); `fmi2DoStep(t_k, Tc)` commits the
//! controller's state for that sample. A plant FMU holds the `tau` set at `t_k` over the step and
//! integrates the scenario's plant at `sim.dt`. A master that reads the plant, sets the
//! controller's inputs, reads `tau`, sets the plant's input and steps both reproduces
//! `spacearm run` sample by sample.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod description;
pub mod export;
// The C functions an FMI importer calls take raw pointers: this module is the one place of the
// crate with `unsafe` (the workspace denies it), each block with its safety contract.
#[allow(unsafe_code)]
pub mod fmi2;
pub mod instance;
mod units;

pub use description::{Layout, Unit};
pub use export::{export_fmu, find_library, write_resources};
pub use instance::{Failure, Instance, Mode, Status};

#[cfg(test)]
pub(crate) mod testing {
    use super::*;
    use std::path::Path;

    /// An instance of the Case 3 NFTSMC-WNN controller FMU with its resources in `dir`.
    pub fn instance(dir: &Path) -> Instance {
        let scenario = spacearm_sim::presets::case3().validate().unwrap();
        let unit = Unit::Controller("NFTSMC-WNN".into());
        let guid = write_resources(dir, &scenario, &unit).unwrap();
        Instance::new(dir, &guid).unwrap()
    }
}
