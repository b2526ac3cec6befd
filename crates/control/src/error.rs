//! Configuration errors: which key, what value, what rule (no_std, no allocation).
//!
//! Paths are relative to one controller's table in a scenario file (`"wnn.dilation"`,
//! `"surface.g2"`, `"torque_limit[2]"`); a caller that nests the table prefixes its own path with
//! [`ConfigError::with_prefix`].

use core::fmt;

/// The most keys a [`ConfigPath`] holds (`torque[1].terms[0].omega` has three).
pub const MAX_PATH_KEYS: usize = 3;

/// Where a configuration value lives, relative to the controller's table: up to
/// [`MAX_PATH_KEYS`] keys, each optionally followed by a list index, e.g. `surface.g2`,
/// `torque_limit[2]` or `torque[1].terms[0].omega`. No allocation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigPath {
    keys: [&'static str; MAX_PATH_KEYS],
    indices: [Option<u16>; MAX_PATH_KEYS],
    len: u8,
}

impl ConfigPath {
    const EMPTY: Self = Self {
        keys: [""; MAX_PATH_KEYS],
        indices: [None; MAX_PATH_KEYS],
        len: 0,
    };

    /// A path `section.field` (or just `field` when `section` is empty). `section` may itself be
    /// dotted, e.g. `"reaching.boundary"`.
    pub const fn new(section: &'static str, field: &'static str) -> Self {
        let path = if section.is_empty() {
            Self::EMPTY
        } else {
            Self::EMPTY.key(section)
        };
        path.key(field)
    }

    /// The path with one more key, e.g. `torque[1]` then `offset`. Keys beyond
    /// [`MAX_PATH_KEYS`] are dropped.
    pub const fn key(mut self, key: &'static str) -> Self {
        if (self.len as usize) < MAX_PATH_KEYS {
            self.keys[self.len as usize] = key;
            self.len += 1;
        }
        self
    }

    /// The same path pointing at element `index` of the list its last key holds.
    pub const fn at(mut self, index: usize) -> Self {
        if self.len > 0 {
            let index = if index > u16::MAX as usize {
                u16::MAX
            } else {
                index as u16
            };
            self.indices[self.len as usize - 1] = Some(index);
        }
        self
    }
}

impl fmt::Display for ConfigPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let len = self.len as usize;
        for (k, (key, index)) in self.keys[..len].iter().zip(&self.indices).enumerate() {
            if k > 0 {
                f.write_str(".")?;
            }
            f.write_str(key)?;
            if let Some(i) = index {
                write!(f, "[{i}]")?;
            }
        }
        Ok(())
    }
}

/// The offending value of a [`ConfigError`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ConfigValue {
    /// A number.
    Number(f64),
    /// A count, e.g. the length of a list.
    Count(usize),
    /// A short text, e.g. `"missing"`.
    Text(&'static str),
}

impl fmt::Display for ConfigValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigValue::Number(v) => write!(f, "{v}"),
            ConfigValue::Count(n) => write!(f, "{n} values"),
            ConfigValue::Text(t) => f.write_str(t),
        }
    }
}

/// The rule a configuration value broke, printed after "expected".
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ConfigRule {
    /// A finite number (not NaN or ±inf).
    Finite,
    /// Strictly positive and finite.
    Positive,
    /// Zero or positive, finite.
    NonNegative,
    /// In the open interval `(lo, hi)`.
    Open {
        /// Lower end (excluded).
        lo: f64,
        /// Upper end (excluded).
        hi: f64,
    },
    /// In the half-open interval `(lo, hi]`.
    OpenClosed {
        /// Lower end (excluded).
        lo: f64,
        /// Upper end (included).
        hi: f64,
    },
    /// Strictly greater than another key's value.
    Greater {
        /// The other key, e.g. `"g2"`.
        other: &'static str,
        /// Its value.
        bound: f64,
    },
    /// Greater than or equal to another key's value.
    AtLeast {
        /// The other key, e.g. `"weight_min"`.
        other: &'static str,
        /// Its value.
        bound: f64,
    },
    /// At most another key's value.
    AtMost {
        /// The other key, e.g. `"weight_max"`.
        other: &'static str,
        /// Its value.
        bound: f64,
    },
    /// A per-coordinate list: one value (broadcast) or exactly one per coordinate.
    PerCoordinateLength {
        /// The number of coordinates of the robot.
        coordinates: usize,
    },
    /// A list of between `min` and `max` values.
    Length {
        /// Fewest values allowed.
        min: usize,
        /// Most values allowed (the fixed capacity).
        max: usize,
    },
    /// A list whose values strictly increase.
    StrictlyIncreasing,
    /// A list with exactly one entry per coordinate (no broadcast).
    OnePerCoordinate {
        /// The number of coordinates of the robot.
        coordinates: usize,
    },
}

impl fmt::Display for ConfigRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigRule::Finite => f.write_str("a finite number"),
            ConfigRule::Positive => f.write_str("positive"),
            ConfigRule::NonNegative => f.write_str("non-negative"),
            ConfigRule::Open { lo, hi } => write!(f, "in ({lo}, {hi})"),
            ConfigRule::OpenClosed { lo, hi } => write!(f, "in ({lo}, {hi}]"),
            ConfigRule::Greater { other, bound } => write!(f, "> {other} (= {bound})"),
            ConfigRule::AtLeast { other, bound } => write!(f, ">= {other} (= {bound})"),
            ConfigRule::AtMost { other, bound } => write!(f, "<= {other} (= {bound})"),
            ConfigRule::PerCoordinateLength { coordinates } => {
                write!(f, "1 value or {coordinates} values (one per coordinate)")
            }
            ConfigRule::Length { min, max } => write!(f, "{min} to {max} values"),
            ConfigRule::StrictlyIncreasing => f.write_str("strictly increasing values"),
            ConfigRule::OnePerCoordinate { coordinates } => {
                write!(f, "{coordinates} values (one per coordinate, base first)")
            }
        }
    }
}

/// A controller configuration value that failed validation.
///
/// Displays as `` `<path>` = <value>: expected <rule> ``, e.g.
/// `` `surface.g2` = 2.5: expected in (1, 2) ``.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConfigError {
    /// Where the value lives, relative to the controller's table.
    pub path: ConfigPath,
    /// The offending value.
    pub value: ConfigValue,
    /// What was expected.
    pub rule: ConfigRule,
}

impl ConfigError {
    /// A new error for a number at `path`.
    pub const fn number_at(path: ConfigPath, value: f64, rule: ConfigRule) -> Self {
        Self {
            path,
            value: ConfigValue::Number(value),
            rule,
        }
    }

    /// A new error for a number at `section.field`.
    pub const fn number(
        section: &'static str, field: &'static str, value: f64, rule: ConfigRule,
    ) -> Self {
        Self::number_at(ConfigPath::new(section, field), value, rule)
    }

    /// The same error with element `index` of a list-valued key.
    pub const fn at(self, index: usize) -> Self {
        Self {
            path: self.path.at(index),
            ..self
        }
    }

    /// Displays the error with `prefix` before the path, e.g. `"controllers[2]."`.
    pub fn with_prefix<'a>(&'a self, prefix: &'a str) -> impl fmt::Display + 'a {
        Prefixed {
            error: self,
            prefix,
        }
    }
}

struct Prefixed<'a> {
    error: &'a ConfigError,
    prefix: &'a str,
}

impl fmt::Display for Prefixed<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = self.error;
        write!(
            f,
            "`{}{}` = {}: expected {}",
            self.prefix, e.path, e.value, e.rule
        )
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.with_prefix("").fmt(f)
    }
}

impl core::error::Error for ConfigError {}

/// Validation helpers for one sub-table: each returns an error naming `section.field`.
#[derive(Clone, Copy)]
pub(crate) struct Check(pub(crate) &'static str);

impl Check {
    /// `Ok` when `v` is finite and `holds`, else the error naming `rule`.
    fn require(
        self, field: &'static str, v: f64, holds: bool, rule: ConfigRule,
    ) -> Result<(), ConfigError> {
        self.finite(field, v)?;
        if holds {
            Ok(())
        } else {
            Err(ConfigError::number(self.0, field, v, rule))
        }
    }

    pub(crate) fn finite(self, field: &'static str, v: f64) -> Result<(), ConfigError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(ConfigError::number(self.0, field, v, ConfigRule::Finite))
        }
    }

    pub(crate) fn positive(self, field: &'static str, v: f64) -> Result<(), ConfigError> {
        self.require(field, v, v > 0.0, ConfigRule::Positive)
    }

    pub(crate) fn non_negative(self, field: &'static str, v: f64) -> Result<(), ConfigError> {
        self.require(field, v, v >= 0.0, ConfigRule::NonNegative)
    }

    pub(crate) fn open(
        self, field: &'static str, v: f64, lo: f64, hi: f64,
    ) -> Result<(), ConfigError> {
        self.require(field, v, v > lo && v < hi, ConfigRule::Open { lo, hi })
    }

    pub(crate) fn open_closed(
        self, field: &'static str, v: f64, lo: f64, hi: f64,
    ) -> Result<(), ConfigError> {
        self.require(
            field,
            v,
            v > lo && v <= hi,
            ConfigRule::OpenClosed { lo, hi },
        )
    }

    pub(crate) fn greater(
        self, field: &'static str, v: f64, other: &'static str, bound: f64,
    ) -> Result<(), ConfigError> {
        self.require(field, v, v > bound, ConfigRule::Greater { other, bound })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_path_value_and_rule() {
        let e = ConfigError::number("surface", "g2", 2.5, ConfigRule::Open { lo: 1.0, hi: 2.0 });
        assert_eq!(e.to_string(), "`surface.g2` = 2.5: expected in (1, 2)");
        let e = ConfigError::number("", "torque_limit", -1.0, ConfigRule::Positive).at(2);
        assert_eq!(e.to_string(), "`torque_limit[2]` = -1: expected positive");
        assert_eq!(
            e.with_prefix("controllers[0].").to_string(),
            "`controllers[0].torque_limit[2]` = -1: expected positive"
        );
        let path = ConfigPath::new("", "torque")
            .at(1)
            .key("terms")
            .at(0)
            .key("omega");
        let e = ConfigError::number_at(path, f64::NAN, ConfigRule::Finite);
        assert_eq!(
            e.to_string(),
            "`torque[1].terms[0].omega` = NaN: expected a finite number"
        );
        let e = Check("surface").greater("g1", 1.5, "g2", 5.0 / 3.0);
        assert_eq!(
            e.unwrap_err().to_string(),
            "`surface.g1` = 1.5: expected > g2 (= 1.6666666666666667)"
        );
    }

    #[test]
    fn list_indices_saturate_and_need_a_key() {
        // An index beyond u16 is shown as the largest one rather than wrapping (70000 would wrap
        // to 4464).
        let wide = ConfigPath::new("", "torque_limit").at(70_000);
        assert_eq!(wide.to_string(), "torque_limit[65535]");
        assert_eq!(ConfigPath::new("", "q").at(65_535).to_string(), "q[65535]");
        // A path with no key has nothing to index: unchanged, no panic.
        assert_eq!(ConfigPath::EMPTY.at(3), ConfigPath::EMPTY);
        assert_eq!(ConfigPath::EMPTY.to_string(), "");
    }

    #[test]
    fn bounds_are_strict_where_the_rule_says_so_and_infinities_are_not_numbers() {
        let c = Check("surface");
        let rule = |r: Result<(), ConfigError>| r.map_err(|e| e.rule);
        // (1, 2): both ends refused, the inside accepted.
        let open = ConfigRule::Open { lo: 1.0, hi: 2.0 };
        assert_eq!(rule(c.open("g2", 1.0, 1.0, 2.0)), Err(open));
        assert_eq!(rule(c.open("g2", 2.0, 1.0, 2.0)), Err(open));
        assert_eq!(rule(c.open("g2", 1.5, 1.0, 2.0)), Ok(()));
        // (0, 1]: the upper end accepted, the lower refused.
        let half = ConfigRule::OpenClosed { lo: 0.0, hi: 1.0 };
        assert_eq!(rule(c.open_closed("b", 1.0, 0.0, 1.0)), Ok(()));
        assert_eq!(rule(c.open_closed("b", 0.0, 0.0, 1.0)), Err(half));
        // Strictly greater: equal refused.
        let greater = ConfigRule::Greater {
            other: "g2",
            bound: 1.5,
        };
        assert_eq!(rule(c.greater("g1", 1.5, "g2", 1.5)), Err(greater));
        assert_eq!(rule(c.greater("g1", 1.6, "g2", 1.5)), Ok(()));
        // +inf would satisfy `> 0` and `>= 0`; it is refused as not finite, as NaN is.
        for v in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            assert_eq!(rule(c.positive("eta", v)), Err(ConfigRule::Finite), "{v}");
            assert_eq!(
                rule(c.non_negative("eta", v)),
                Err(ConfigRule::Finite),
                "{v}"
            );
            assert_eq!(rule(c.finite("eta", v)), Err(ConfigRule::Finite), "{v}");
        }
        assert_eq!(rule(c.non_negative("eta", 0.0)), Ok(()));
        assert_eq!(rule(c.positive("eta", 0.0)), Err(ConfigRule::Positive));
    }
}
