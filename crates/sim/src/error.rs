//! Bad input as one error type: what the command-line tool reports with exit status 2 and the
//! Python package raises as `ScenarioError`.
//!
//! Every std part of spacearm that reads input (scenario and sweep files, presets, `--set`
//! overrides, the checks of [`Scenario::validate`](crate::Scenario::validate), the runner's
//! timing) reports an [`InputError`]: the key path, the value and the rule where a value broke
//! one, and in front the context it was read in (the file or preset, `--set`, `run 3`). The
//! no_std crates keep their own small error enums; [`InputError::from_config`] and
//! [`InputError::from_param`] are the one seam where those become key paths of a scenario.

use crate::numbers::echo_number;
use crate::values::shorten;
use spacearm_control::ConfigError;
use spacearm_model::ParamError;
use std::fmt;

/// Bad input: an unreadable or invalid scenario or sweep, or an override that cannot apply. The
/// message names the file or preset, the key path, the value and what was expected.
///
/// ```
/// use spacearm_sim::InputError;
///
/// let e = InputError::invalid("sim.dt", "0", "a positive finite number (s)").context("case3.toml");
/// assert_eq!(e.path, "sim.dt");
/// assert_eq!(e.value(), Some("0"));
/// assert_eq!(e.to_string(), "case3.toml: sim.dt = 0: expected a positive finite number (s)");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct InputError {
    /// Where the input came from and what was being read, outermost first (`case3.toml`,
    /// `--set`, `run 3`, `invalid scenario`); each is printed before the message, followed by
    /// `: `.
    pub context: Vec<String>,
    /// The key path the error is about, from the top of the scenario or sweep file
    /// (`sim.control_period`, `robot.masses[2]`, `controllers[1].wnn.dilation`); empty when the
    /// error is about the input as a whole (a file that cannot be read, a TOML syntax error).
    pub path: String,
    /// What is wrong.
    pub problem: Problem,
}

/// What is wrong with an input, in an [`InputError`].
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Problem {
    /// A value broke a rule; displays as `path = value: expected rule`.
    Rule {
        /// The offending value, as the file writes it (shortened past
        /// [`MAX_ECHO`](crate::values::MAX_ECHO) characters).
        value: String,
        /// The rule it broke, in words.
        expected: String,
    },
    /// Anything else, in words (which name the key path where there is one).
    Message(String),
}

impl InputError {
    /// An error described by `message` alone (it names the key path itself, if any).
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            context: Vec::new(),
            path: String::new(),
            problem: Problem::Message(message.into()),
        }
    }

    /// An error about the key `path`, described by `message` (which names the key itself).
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            ..Self::new(message)
        }
    }

    /// A value at `path` that broke a rule. A value longer than
    /// [`MAX_ECHO`](crate::values::MAX_ECHO) characters is shortened (see [`shorten`]): a
    /// message never echoes a whole long list.
    pub fn invalid(
        path: impl Into<String>, value: impl Into<String>, expected: impl Into<String>,
    ) -> Self {
        Self {
            context: Vec::new(),
            path: path.into(),
            problem: Problem::Rule {
                value: shorten(&value.into()),
                expected: expected.into(),
            },
        }
    }

    /// The same error with `context: ` in front of its message.
    pub fn context(mut self, context: impl fmt::Display) -> Self {
        self.context.insert(0, context.to_string());
        self
    }

    /// The offending value, for an error about a value that broke a rule.
    pub fn value(&self) -> Option<&str> {
        match &self.problem {
            Problem::Rule { value, .. } => Some(value),
            Problem::Message(_) => None,
        }
    }

    /// The rule a value broke, in words.
    pub fn expected(&self) -> Option<&str> {
        match &self.problem {
            Problem::Rule { expected, .. } => Some(expected),
            Problem::Message(_) => None,
        }
    }

    /// A controller configuration's error (paths relative to the controller's table) as an error
    /// about the entry at `entry`, e.g. `controllers[2]`.
    pub fn from_config(entry: &str, e: ConfigError) -> Self {
        Self::invalid(
            format!("{entry}.{}", e.path),
            e.value.to_string(),
            e.rule.to_string(),
        )
    }

    /// A robot parameter's error as an error about the robot at `prefix` (`robot`, `nominal`).
    pub fn from_param(prefix: &str, e: ParamError) -> Self {
        Self::invalid(
            format!("{prefix}.{}[{}]", e.field, e.index),
            echo_number(e.value),
            e.rule.expected(),
        )
    }

    /// Text that is not a valid file of its kind (TOML syntax, an unknown key, a wrong type); the
    /// message shows the line when the text had one.
    pub fn syntax(e: &toml::de::Error) -> Self {
        Self::new(e.to_string())
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for context in &self.context {
            write!(f, "{context}: ")?;
        }
        match &self.problem {
            Problem::Rule { value, expected } => {
                write!(f, "{} = {value}: expected {expected}", self.path)
            }
            Problem::Message(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for InputError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn context_goes_in_front_of_the_message() {
        let err = InputError::invalid("sim.dt", "0", "a positive number")
            .context("invalid scenario")
            .context("case3.toml");
        assert_eq!(
            err.to_string(),
            "case3.toml: invalid scenario: sim.dt = 0: expected a positive number"
        );
        assert_eq!(
            (err.path.as_str(), err.value(), err.expected()),
            ("sim.dt", Some("0"), Some("a positive number"))
        );
        let err = InputError::at("sim.x", "key `sim.x`: no such key").context("--set");
        assert_eq!(err.to_string(), "--set: key `sim.x`: no such key");
        assert_eq!((err.path.as_str(), err.value()), ("sim.x", None));
        assert_eq!(InputError::new("no file").to_string(), "no file");
    }

    #[test]
    fn a_long_value_is_shortened() {
        let long = "y".repeat(200);
        let err = InputError::invalid("k", long, "x");
        let value = err.value().unwrap();
        assert!(value.ends_with("… (200 characters)"), "{value}");
        assert!(value.chars().count() <= crate::values::MAX_ECHO, "{value}");
    }
}
