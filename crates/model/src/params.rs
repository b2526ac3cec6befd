//! Physical parameters of a planar free-floating chain (docs/SPEC.md §1).

use crate::error::{ParamError, ParamRule};

/// Physical parameters of a base plus `N - 1` links, validated on construction.
///
/// Index 0 is the base, index `i >= 1` is link `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "RawChainParams<N>", deny_unknown_fields)
)]
pub struct ChainParams<const N: usize> {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    masses: [f64; N],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    inertias: [f64; N],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    lengths: [f64; N],
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    com_offsets: [f64; N],
}

/// Unvalidated parameters as read from a file; turned into [`ChainParams`] by validation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChainParams<const N: usize> {
    #[serde(with = "crate::serde_array")]
    masses: [f64; N],
    #[serde(with = "crate::serde_array")]
    inertias: [f64; N],
    #[serde(with = "crate::serde_array")]
    lengths: [f64; N],
    #[serde(with = "crate::serde_array")]
    com_offsets: [f64; N],
}

#[cfg(feature = "serde")]
impl<const N: usize> TryFrom<RawChainParams<N>> for ChainParams<N> {
    type Error = ParamError;
    fn try_from(raw: RawChainParams<N>) -> Result<Self, ParamError> {
        Self::new(raw.masses, raw.inertias, raw.lengths, raw.com_offsets)
    }
}

impl<const N: usize> ChainParams<N> {
    /// Builds and validates the parameters.
    ///
    /// - `masses[i]` (kg) and `inertias[i]` (kg·m², about body i's CoM) must be positive and finite;
    /// - `lengths[0]` is `L0` (m), the distance from the base CoM to joint 1 along the base x axis;
    ///   `lengths[i]` is link i's length `Li`; all positive;
    /// - `com_offsets[0]` must be 0; `com_offsets[i]` is `Lci` (m), the distance from joint i to
    ///   link i's CoM, with `0 <= Lci <= Li`.
    ///
    /// The error names the field, the index, the value and the rule it broke.
    pub fn new(
        masses: [f64; N], inertias: [f64; N], lengths: [f64; N], com_offsets: [f64; N],
    ) -> Result<Self, ParamError> {
        const {
            assert!(
                N >= 2,
                "a chain needs a base and at least one link (N >= 2)"
            )
        };
        check_chain_values(&masses, &inertias, &lengths, &com_offsets)?;
        Ok(Self {
            masses,
            inertias,
            lengths,
            com_offsets,
        })
    }

    /// Body masses `m_i` (kg); index 0 is the base.
    pub fn masses(&self) -> &[f64; N] {
        &self.masses
    }

    /// Body inertias `I_i` about each body's CoM (kg·m²).
    pub fn inertias(&self) -> &[f64; N] {
        &self.inertias
    }

    /// `lengths[0] = L0` (base CoM to joint 1), `lengths[i] = Li` (m).
    pub fn lengths(&self) -> &[f64; N] {
        &self.lengths
    }

    /// `com_offsets[0] = 0`, `com_offsets[i] = Lci` (joint i to link i's CoM, m).
    pub fn com_offsets(&self) -> &[f64; N] {
        &self.com_offsets
    }

    /// Total mass `M = sum m_i` (kg).
    pub fn total_mass(&self) -> f64 {
        self.masses.iter().sum()
    }

    /// The same chain with masses and inertias scaled per body by `(1 + mass_error[i])` and
    /// `(1 + inertia_error[i])`: a nominal model built from perturbed physical parameters.
    pub fn perturbed(
        &self, mass_error: [f64; N], inertia_error: [f64; N],
    ) -> Result<Self, ParamError> {
        let mut masses = self.masses;
        let mut inertias = self.inertias;
        for i in 0..N {
            masses[i] *= 1.0 + mass_error[i];
            inertias[i] *= 1.0 + inertia_error[i];
        }
        Self::new(masses, inertias, self.lengths, self.com_offsets)
    }
}

impl ChainParams<3> {
    /// The paper's robot (Table 1): `L0 = L1 = L2 = 1 m`, `Lc1 = Lc2 = 0.5 m`,
    /// `m = [40, 4, 3] kg`, `I = [16.67, 1.5, 1.5] kg·m²`.
    pub fn paper() -> Self {
        Self::new(
            [40.0, 4.0, 3.0],
            [16.67, 1.5, 1.5],
            [1.0, 1.0, 1.0],
            [0.0, 0.5, 0.5],
        )
        .expect("the paper's parameters are valid")
    }
}

/// Checks chain parameters given as slices of one length (the rules of [`ChainParams::new`]), for
/// callers whose robot size is known only at run time.
pub fn check_chain_values(
    masses: &[f64], inertias: &[f64], lengths: &[f64], com_offsets: &[f64],
) -> Result<(), ParamError> {
    let fail = |field, index, value, rule| ParamError {
        field,
        index,
        value,
        rule,
    };
    for (field, values) in [
        ("masses", masses),
        ("inertias", inertias),
        ("lengths", lengths),
        ("com_offsets", com_offsets),
    ] {
        for (i, &v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(fail(field, i, v, ParamRule::Finite));
            }
        }
    }
    for (field, values) in [
        ("masses", masses),
        ("inertias", inertias),
        ("lengths", lengths),
    ] {
        for (i, &v) in values.iter().enumerate() {
            if v <= 0.0 {
                return Err(fail(field, i, v, ParamRule::Positive));
            }
        }
    }
    if com_offsets[0] != 0.0 {
        return Err(fail("com_offsets", 0, com_offsets[0], ParamRule::Zero));
    }
    for i in 1..masses.len() {
        if !(0.0..=lengths[i]).contains(&com_offsets[i]) {
            return Err(fail(
                "com_offsets",
                i,
                com_offsets[i],
                ParamRule::WithinLink,
            ));
        }
    }
    Ok(())
}
