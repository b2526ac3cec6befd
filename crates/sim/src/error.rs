//! Bad input as one error type: what the command-line tool reports with exit status 2 and the
//! Python package raises as `ScenarioError`.

/// Bad input: an unreadable or invalid scenario or sweep, or an override that cannot apply. The
/// message names the file or preset, the key path, the value and what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct InputError {
    /// The whole message.
    pub message: String,
}

impl InputError {
    /// Wraps a message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }

    /// The same error with `context: ` in front of its message.
    pub fn context(self, context: impl std::fmt::Display) -> Self {
        Self::new(format!("{context}: {}", self.message))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn context_goes_in_front_of_the_message() {
        let err = InputError::new("sim.dt = 0: expected a positive number").context("case3.toml");
        assert_eq!(
            err.message,
            "case3.toml: sim.dt = 0: expected a positive number"
        );
        assert_eq!(err.to_string(), err.message);
    }
}
