//! Fixed-capacity lists of numbers for configuration: no allocation, robot size known at run time.
//!
//! [`PerCoordinate`] holds one value per coordinate (or one value broadcast to all of them);
//! [`CentreLevels`] holds the 1-D centre grid of the estimator networks; [`BoundedList`] holds up
//! to a fixed number of items of any kind (the open-loop torque signals and their harmonics).

use crate::error::{ConfigError, ConfigPath, ConfigRule, ConfigValue};
use core::fmt;

/// The most coordinates a [`PerCoordinate`] list can name individually (a broadcast single value
/// works for any robot size).
pub const MAX_COORDINATES: usize = 16;

/// The most centre levels per network input (5 levels on 3 inputs: 125 nodes).
pub const MAX_LEVELS: usize = 5;

macro_rules! fixed_list {
    ($(#[$doc:meta])* $name:ident, $cap:expr) => {
        $(#[$doc])*
        #[derive(Clone, Copy)]
        pub struct $name {
            len: u8,
            values: [f64; $cap],
        }

        impl $name {
            /// Capacity: the most values the list holds.
            pub const CAPACITY: usize = $cap;

            /// A list holding the single value `v`.
            pub const fn splat(v: f64) -> Self {
                let mut values = [0.0; $cap];
                values[0] = v;
                Self { len: 1, values }
            }

            /// A list holding `values`; `None` if there are none or more than the capacity.
            pub const fn from_slice(values: &[f64]) -> Option<Self> {
                if values.is_empty() || values.len() > $cap {
                    return None;
                }
                let mut out = [0.0; $cap];
                let mut i = 0;
                while i < values.len() {
                    out[i] = values[i];
                    i += 1;
                }
                Some(Self {
                    len: values.len() as u8,
                    values: out,
                })
            }

            /// The values held.
            pub fn as_slice(&self) -> &[f64] {
                &self.values[..self.len as usize]
            }

            /// How many values the list holds (at least 1).
            pub fn len(&self) -> usize {
                self.len as usize
            }

            /// Always `false`: a list holds at least one value.
            pub fn is_empty(&self) -> bool {
                false
            }

            /// Checks that every value is finite, naming `section.field[i]` otherwise.
            pub(crate) fn check_finite(
                &self,
                section: &'static str,
                field: &'static str,
            ) -> Result<(), ConfigError> {
                for (i, &v) in self.as_slice().iter().enumerate() {
                    if !v.is_finite() {
                        return Err(
                            ConfigError::number(section, field, v, ConfigRule::Finite).at(i)
                        );
                    }
                }
                Ok(())
            }

            /// Checks every value is positive (or non-negative when `positive` is false).
            #[allow(dead_code)] // not every list type needs it
            pub(crate) fn check_each(
                &self,
                section: &'static str,
                field: &'static str,
                positive: bool,
            ) -> Result<(), ConfigError> {
                self.check_finite(section, field)?;
                for (i, &v) in self.as_slice().iter().enumerate() {
                    let ok = if positive { v > 0.0 } else { v >= 0.0 };
                    if !ok {
                        let rule = if positive {
                            ConfigRule::Positive
                        } else {
                            ConfigRule::NonNegative
                        };
                        return Err(ConfigError::number(section, field, v, rule).at(i));
                    }
                }
                Ok(())
            }
        }

        impl PartialEq for $name {
            fn eq(&self, other: &Self) -> bool {
                self.as_slice() == other.as_slice()
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.debug_list().entries(self.as_slice()).finish()
            }
        }

        impl From<f64> for $name {
            fn from(v: f64) -> Self {
                Self::splat(v)
            }
        }

        #[cfg(feature = "serde")]
        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serde_impl::serialize(self.as_slice(), serializer)
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                let (len, values) = serde_impl::deserialize::<D, $cap>(deserializer)?;
                Ok(Self { len, values })
            }
        }
    };
}

fixed_list!(
    /// Up to [`MAX_COORDINATES`] numbers, one per coordinate, or a single number broadcast to
    /// every coordinate. Never allocates.
    ///
    /// In a scenario file it is either a number (`kp = 25`) or a list (`kp = [25, 30, 30]`), and
    /// serializes back the same way. [`PerCoordinate::resolve`] turns it into `[f64; N]` once the
    /// robot size is known.
    PerCoordinate,
    MAX_COORDINATES
);

fixed_list!(
    /// The 1-D centre levels of a product network (rad, rad/s or the surface's unit, as the
    /// network input), at most [`MAX_LEVELS`], strictly increasing; the node centres are every
    /// combination of one level per input. In a scenario file: `centres = [-1, 0, 1]`.
    CentreLevels,
    MAX_LEVELS
);

impl PerCoordinate {
    /// The value for each of `N` coordinates: the single value repeated, or the list itself.
    ///
    /// Fails, naming `section.field`, when the list has neither 1 nor `N` values.
    pub fn resolve<const N: usize>(
        &self, section: &'static str, field: &'static str,
    ) -> Result<[f64; N], ConfigError> {
        let values = self.as_slice();
        if values.len() == 1 {
            Ok([values[0]; N])
        } else if values.len() == N {
            let mut out = [0.0; N];
            out.copy_from_slice(values);
            Ok(out)
        } else {
            Err(ConfigError {
                path: ConfigPath::new(section, field),
                value: ConfigValue::Count(values.len()),
                rule: ConfigRule::PerCoordinateLength { coordinates: N },
            })
        }
    }
}

impl CentreLevels {
    /// The paper's grid `{-1, 0, 1}` (docs/SPEC.md §3).
    pub const PAPER: Self = Self {
        len: 3,
        values: [-1.0, 0.0, 1.0, 0.0, 0.0],
    };

    /// No levels, for a blank network ([`crate::Blank`]) that is built into before use.
    pub(crate) const EMPTY: Self = Self {
        len: 0,
        values: [0.0; MAX_LEVELS],
    };

    /// Checks the levels are finite and strictly increasing.
    pub(crate) fn validate(&self, section: &'static str) -> Result<(), ConfigError> {
        self.check_finite(section, "centres")?;
        let v = self.as_slice();
        for i in 1..v.len() {
            if v[i] <= v[i - 1] {
                return Err(ConfigError::number(
                    section,
                    "centres",
                    v[i],
                    ConfigRule::StrictlyIncreasing,
                )
                .at(i));
            }
        }
        Ok(())
    }
}

impl Default for CentreLevels {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Up to `CAP` items of a configuration list, in place (no allocation).
///
/// A longer list (from a file, or [`BoundedList::from_slice`]) keeps its first `CAP` items and
/// remembers its real length, so that validation rejects it naming the key
/// ([`BoundedList::check_capacity`]) instead of failing while the file is read. In a scenario
/// file it is an array.
#[derive(Clone, Copy)]
pub struct BoundedList<T, const CAP: usize> {
    items: [T; CAP],
    len: usize,
}

impl<T: Copy + Default, const CAP: usize> BoundedList<T, CAP> {
    /// The most items the list holds.
    pub const CAPACITY: usize = CAP;

    /// A list of `items` (only the first `CAP` are kept; see the type's docs).
    pub fn from_slice(items: &[T]) -> Self {
        let mut out = Self::default();
        for item in items {
            out.push(*item);
        }
        out
    }

    /// Appends `item` (counted but not kept beyond the capacity).
    fn push(&mut self, item: T) {
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = item;
        }
        self.len += 1;
    }
}

impl<T: Copy, const CAP: usize> BoundedList<T, CAP> {
    /// The empty list, its unused items `fill`: a constant.
    pub(crate) const fn empty(fill: T) -> Self {
        Self {
            items: [fill; CAP],
            len: 0,
        }
    }
}

impl<T, const CAP: usize> BoundedList<T, CAP> {
    /// The items held (at most `CAP`).
    pub fn as_slice(&self) -> &[T] {
        &self.items[..self.len.min(CAP)]
    }

    /// How many items were given (more than `CAP` when too many were).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the list is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Checks that no more than `CAP` items were given, naming `path` otherwise.
    pub(crate) fn check_capacity(&self, path: ConfigPath) -> Result<(), ConfigError> {
        if self.len <= CAP {
            Ok(())
        } else {
            Err(ConfigError {
                path,
                value: ConfigValue::Count(self.len),
                rule: ConfigRule::Length { min: 0, max: CAP },
            })
        }
    }
}

impl<T: Copy + Default, const CAP: usize> Default for BoundedList<T, CAP> {
    /// The empty list.
    fn default() -> Self {
        Self {
            items: [T::default(); CAP],
            len: 0,
        }
    }
}

impl<T: PartialEq, const CAP: usize> PartialEq for BoundedList<T, CAP> {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.as_slice() == other.as_slice()
    }
}

impl<T: fmt::Debug, const CAP: usize> fmt::Debug for BoundedList<T, CAP> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

#[cfg(feature = "serde")]
impl<T: serde::Serialize, const CAP: usize> serde::Serialize for BoundedList<T, CAP> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.as_slice())
    }
}

#[cfg(feature = "serde")]
impl<'de, T, const CAP: usize> serde::Deserialize<'de> for BoundedList<T, CAP>
where
    T: serde::Deserialize<'de> + Copy + Default,
{
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Items<T, const CAP: usize>(core::marker::PhantomData<T>);

        impl<'de, T, const CAP: usize> serde::de::Visitor<'de> for Items<T, CAP>
        where
            T: serde::Deserialize<'de> + Copy + Default,
        {
            type Value = BoundedList<T, CAP>;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a list of at most {CAP} items")
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self, mut seq: A,
            ) -> Result<Self::Value, A::Error> {
                let mut out = BoundedList::default();
                while let Some(item) = seq.next_element()? {
                    out.push(item);
                }
                Ok(out)
            }
        }

        deserializer.deserialize_seq(Items::<T, CAP>(core::marker::PhantomData))
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    use core::fmt;
    use serde::de::{self, SeqAccess, Visitor};
    use serde::ser::SerializeSeq;
    use serde::{Deserializer, Serializer};

    pub(super) fn serialize<S: Serializer>(
        values: &[f64], serializer: S,
    ) -> Result<S::Ok, S::Error> {
        if values.len() == 1 {
            serializer.serialize_f64(values[0])
        } else {
            let mut seq = serializer.serialize_seq(Some(values.len()))?;
            for v in values {
                seq.serialize_element(v)?;
            }
            seq.end()
        }
    }

    struct ListVisitor<const CAP: usize>;

    impl<'de, const CAP: usize> Visitor<'de> for ListVisitor<CAP> {
        type Value = (u8, [f64; CAP]);

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a number or a list of 1 to {CAP} numbers")
        }

        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            let mut values = [0.0; CAP];
            values[0] = v;
            Ok((1, values))
        }

        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            self.visit_f64(v as f64)
        }

        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            self.visit_f64(v as f64)
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut values = [0.0; CAP];
            let mut len = 0;
            while let Some(v) = seq.next_element::<f64>()? {
                if len == CAP {
                    return Err(de::Error::invalid_length(len + 1, &self));
                }
                values[len] = v;
                len += 1;
            }
            if len == 0 {
                return Err(de::Error::invalid_length(0, &self));
            }
            Ok((len as u8, values))
        }
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>, const CAP: usize>(
        deserializer: D,
    ) -> Result<(u8, [f64; CAP]), D::Error> {
        deserializer.deserialize_any(ListVisitor::<CAP>)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolve_broadcasts_or_checks_length() {
        let one = PerCoordinate::splat(2.0);
        assert_eq!(one.resolve::<3>("", "kp").unwrap(), [2.0; 3]);
        let three = PerCoordinate::from_slice(&[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(three.resolve::<3>("", "kp").unwrap(), [1.0, 2.0, 3.0]);
        let err = three.resolve::<2>("gains", "kp").unwrap_err();
        assert_eq!(
            err.to_string(),
            "`gains.kp` = 3 values: expected 1 value or 2 values (one per coordinate)"
        );
        assert!(PerCoordinate::from_slice(&[]).is_none());
        assert!(PerCoordinate::from_slice(&[0.0; MAX_COORDINATES]).is_some());
        assert!(PerCoordinate::from_slice(&[0.0; MAX_COORDINATES + 1]).is_none());
        assert_eq!(
            PerCoordinate::splat(1.0),
            PerCoordinate::from_slice(&[1.0]).unwrap()
        );
    }

    #[test]
    fn bounded_lists_remember_an_excess_for_validation() {
        let list = BoundedList::<f64, 2>::from_slice(&[1.0, 2.0, 3.0]);
        assert_eq!((list.as_slice(), list.len()), (&[1.0, 2.0][..], 3));
        assert_eq!(
            list.check_capacity(ConfigPath::new("", "terms"))
                .unwrap_err()
                .to_string(),
            "`terms` = 3 values: expected 0 to 2 values"
        );
        assert!(
            BoundedList::<f64, 2>::from_slice(&[1.0])
                .check_capacity(ConfigPath::new("", "x"))
                .is_ok()
        );
    }

    #[test]
    fn bounded_lists_compare_their_items_and_their_length() {
        let empty = BoundedList::<f64, 2>::default();
        assert!(empty.is_empty());
        assert!(!BoundedList::<f64, 2>::from_slice(&[0.0]).is_empty());
        let one = BoundedList::<f64, 2>::from_slice(&[1.0]);
        assert_eq!(one, BoundedList::from_slice(&[1.0]));
        assert_ne!(one, BoundedList::from_slice(&[2.0]));
        assert_ne!(one, empty);
        // Same items kept, different lengths given: not equal (one list is too long).
        let two = BoundedList::<f64, 2>::from_slice(&[1.0, 2.0]);
        assert_ne!(two, BoundedList::from_slice(&[1.0, 2.0, 3.0]));
    }

    #[cfg(feature = "serde")]
    #[test]
    fn a_per_coordinate_list_longer_than_its_capacity_names_its_length() {
        let text = format!("{:?}", [1.0; MAX_COORDINATES + 1]);
        let err = serde_json::from_str::<PerCoordinate>(&text)
            .unwrap_err()
            .to_string();
        let expected = format!("invalid length {}", MAX_COORDINATES + 1);
        assert!(err.starts_with(&expected), "{err}");
        let err = serde_json::from_str::<PerCoordinate>("[]")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("invalid length 0"), "{err}");
        let full = serde_json::from_str::<PerCoordinate>(&format!("{:?}", [1.0; MAX_COORDINATES]));
        assert_eq!(full.unwrap().len(), MAX_COORDINATES);
    }

    #[test]
    fn centre_levels_must_increase() {
        assert!(CentreLevels::PAPER.validate("wnn").is_ok());
        let bad = CentreLevels::from_slice(&[0.0, 0.0]).unwrap();
        assert_eq!(
            bad.validate("wnn").unwrap_err().to_string(),
            "`wnn.centres[1]` = 0: expected strictly increasing values"
        );
    }
}
