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
use crate::values::{shorten, shorten_lines};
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

    /// The error for a robot whose coordinate 0 is `first` (`None`: the base, as the messages
    /// say): "base first" and "0 is the base" in it say what coordinate 0 is instead.
    pub fn numbered_from(mut self, first: Option<&str>) -> Self {
        let Some(first) = first else {
            return self;
        };
        let renumber = |text: &mut String| {
            *text = text
                .replace("0 is the base", &format!("0 is {first}"))
                .replace("base first", &format!("coordinate 0 is {first}"));
        };
        match &mut self.problem {
            Problem::Rule { expected, .. } => renumber(expected),
            Problem::Message(message) => renumber(message),
        }
        self
    }

    /// Text that is not a valid file of its kind (TOML syntax, an unknown key, a wrong type); the
    /// message shows the line when the text had one, cut to a window around the error's column
    /// when it is long ([`shorten_lines`]).
    pub fn syntax(e: &toml::de::Error) -> Self {
        let text = e.to_string();
        // The TOML reader refuses a dotted key of 80 or more parts with these words alone.
        if e.span().is_none() && text.trim() == "recursion limit" {
            return Self::new(
                "TOML parse error: a key or value nested 80 or more levels deep (the limit of \
                 the TOML reader)",
            );
        }
        Self::new(shorten_lines(&text))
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
    fn a_syntax_error_in_a_long_line_quotes_a_window_of_it() {
        // An unclosed inline table 50,000 levels deep on one line, and a long string value.
        let deep = format!("x = {}1", "{ a = ".repeat(50_000));
        let long = format!("name = 1\ny = \"{}", "z".repeat(1_000_000));
        for text in [deep.as_str(), long.as_str()] {
            let e = toml::from_str::<toml::Table>(text).unwrap_err();
            let message = InputError::syntax(&e).to_string();
            assert!(message.len() < 1000, "{} bytes: {message}", message.len());
            assert!(
                message.starts_with("TOML parse error at line "),
                "{message}"
            );
            assert!(message.contains(" characters)"), "{message}");
            // The caret still points into the window: at a character of the quoted line.
            let lines: Vec<&str> = message.lines().collect();
            let at = lines.iter().position(|l| l.contains('^')).unwrap();
            let caret = lines[at].find('^').unwrap();
            assert!(lines[at - 1].len() > caret, "{message}");
        }
        // A dotted key too deep for the TOML reader, which says only "recursion limit".
        let e =
            toml::from_str::<toml::Table>(&format!("{} = 1", vec!["d"; 81].join("."))).unwrap_err();
        assert_eq!(
            InputError::syntax(&e).to_string(),
            "TOML parse error: a key or value nested 80 or more levels deep (the limit of the \
             TOML reader)"
        );
        // A short line is left as the parser wrote it.
        let e = toml::from_str::<toml::Table>("x = [1").unwrap_err();
        assert_eq!(InputError::syntax(&e).to_string(), e.to_string());
    }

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
