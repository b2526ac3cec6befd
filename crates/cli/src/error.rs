//! Errors the command reports, and the exit codes they map to.

/// Exit status for bad input: unreadable or invalid scenario, sweep or arguments.
pub const EXIT_INPUT: u8 = 2;
/// Exit status when a run stopped early (diverged, left its bounds) or a file could not be written.
pub const EXIT_FAILURE: u8 = 1;

pub use spacearm_sim::InputError;

/// The exit status for an error chain: [`EXIT_INPUT`] if it is bad input, else [`EXIT_FAILURE`].
pub fn exit_code(error: &anyhow::Error) -> u8 {
    if error.chain().any(|e| e.is::<InputError>()) {
        EXIT_INPUT
    } else {
        EXIT_FAILURE
    }
}
