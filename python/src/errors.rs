//! Rust errors as Python exceptions, in one place.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use spacearm_sim::InputError;

pyo3::create_exception!(
    spacearm,
    ScenarioError,
    PyValueError,
    "Bad input: an unreadable or invalid scenario or sweep, or an override that cannot apply.\n\n\
     The message is the one the `spacearm` command prints (exit status 2): it names the file or \
     preset, the key path, the value and the rule."
);

/// A [`ScenarioError`] with this message.
pub fn scenario_error(message: impl Into<String>) -> PyErr {
    ScenarioError::new_err(message.into())
}

/// Bad input as [`ScenarioError`].
pub fn input_error(e: InputError) -> PyErr {
    scenario_error(e.to_string())
}

/// An error chain from the command's library: [`ScenarioError`] if any cause is bad input (the
/// command's exit status 2), else `RuntimeError`; the message is the chain as the command
/// prints it.
pub fn anyhow_error(e: anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    if e.chain().any(|c| c.is::<InputError>()) {
        scenario_error(message)
    } else if e.chain().any(|c| c.is::<std::io::Error>()) {
        PyOSError::new_err(message)
    } else {
        PyRuntimeError::new_err(message)
    }
}

/// A result file that could not be written.
pub fn write_error(e: impl std::fmt::Display) -> PyErr {
    PyOSError::new_err(e.to_string())
}
