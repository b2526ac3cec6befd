//! Building a controller in place: the constant [`Blank`] value a slot starts from, and how a
//! piece is written into its slot ([`Place`]).
//!
//! A network controller holds its weights inline (`2 × N × 125` of them, 9.5 KB for three
//! coordinates), so a program whose stack is small keeps it in a static and builds it there:
//! the static starts as the type's [`Blank::BLANK`] (a constant, all zero: no code runs and no
//! stack is used to make it), then [`crate::BuildController::build_into`] writes the
//! configuration into it, the large arrays element by element. Building by value
//! ([`crate::BuildController::build`]) is the same build into a blank.

use crate::estimator::{FixedGain, StateBound};
use crate::reaching::{
    BoundaryKind, BoundaryLayer, ConstantPlusProportional, ConstantRate, RateLaw,
};
use crate::surface::{FastTsm, Nftsm, Ntsm};
use spacearm_model::Vector;

/// A constant placeholder of a controller or one of its pieces, for a slot that a configuration
/// is then built into ([`crate::BuildController::build_into`]). Every value is zero (or the
/// first variant), so a static holding it is placed in `.bss`.
///
/// A blank is not a controller: build a configuration into it before its first update (what
/// an update of a blank returns is unspecified, and never a meaningful torque).
pub trait Blank: Sized {
    /// The placeholder.
    const BLANK: Self;
}

/// How a piece is written into its slot of a controller being built in place: a small piece is
/// moved in; a network is described by its checked setup and writes its arrays element by
/// element (no temporary of its size).
pub(crate) trait Place<T> {
    /// Writes the piece into `slot`, overwriting all of it.
    fn place(self, slot: &mut T);
}

impl<T> Place<T> for T {
    #[inline]
    fn place(self, slot: &mut T) {
        *slot = self;
    }
}

/// The zero vector, as a constant.
pub(crate) const fn zero_vector<const N: usize>() -> Vector<N> {
    Vector::<N>::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1]))
}

/// Blanks of pieces whose fields are all `f64`.
macro_rules! zero_blank {
    ($($ty:ident { $($field:ident),+ }),+ $(,)?) => {$(
        impl Blank for $ty {
            const BLANK: Self = Self { $($field: 0.0),+ };
        }
    )+};
}

zero_blank! {
    Nftsm { b1, b2, g1, g2 },
    FastTsm { alpha, beta, exponent, singularity_threshold },
    Ntsm { beta, exponent },
    StateBound { a0, a1, a2 },
}

impl Blank for BoundaryLayer {
    const BLANK: Self = Self {
        kind: BoundaryKind::Sign,
        phi: 0.0,
    };
}

impl Blank for ConstantPlusProportional {
    const BLANK: Self = Self {
        eps: 0.0,
        boundary: BoundaryLayer::BLANK,
    };
}

impl Blank for RateLaw {
    const BLANK: Self = RateLaw::Constant(ConstantRate {
        eps: 0.0,
        boundary: BoundaryLayer::BLANK,
    });
}

impl<const N: usize> Blank for FixedGain<N> {
    const BLANK: Self = FixedGain([0.0; N]);
}
