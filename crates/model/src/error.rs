//! Error types of the model crate: small, `no_std`, with the data needed for a clear message.

use core::fmt;

/// The rule a physical parameter broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParamRule {
    /// The value must be a finite number (not NaN or ±inf).
    Finite,
    /// The value must be strictly positive.
    Positive,
    /// A centre-of-mass offset must satisfy `0 <= Lc_i <= L_i`.
    WithinLink,
    /// The base's centre-of-mass offset entry must be exactly zero (the base CoM is the reference).
    Zero,
}

impl ParamRule {
    /// What the rule expects, in words, for error messages.
    pub fn expected(self) -> &'static str {
        match self {
            ParamRule::Finite => "a finite number",
            ParamRule::Positive => "a positive number",
            ParamRule::WithinLink => "a value in [0, L_i] (the CoM lies on its link)",
            ParamRule::Zero => "0 (the base CoM is the reference point)",
        }
    }
}

/// A physical parameter that failed validation: which one, its value, and the rule it broke.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Field name, e.g. `"masses"`, `"com_offsets"`.
    pub field: &'static str,
    /// Body index within the field (0 is the base).
    pub index: usize,
    /// The offending value.
    pub value: f64,
    /// The rule it broke.
    pub rule: ParamRule,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}[{}] = {}: expected {}",
            self.field,
            self.index,
            self.value,
            self.rule.expected()
        )
    }
}

impl core::error::Error for ParamError {}

/// A failure while evaluating the model at a state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ModelError {
    /// An input (state, torque) held a NaN or infinite entry at this coordinate.
    NonFiniteInput {
        /// Coordinate index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The inertia matrix was not numerically positive definite (a pivot of its `LDLᵀ`
    /// factorisation was not positive).
    NotPositiveDefinite,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NonFiniteInput { index, value } => {
                write!(f, "non-finite input at coordinate {index}: {value}")
            }
            ModelError::NotPositiveDefinite => {
                write!(f, "inertia matrix is not positive definite")
            }
        }
    }
}

impl core::error::Error for ModelError {}
