//! [`Pair`]: two `f64` lanes with lane-wise arithmetic, so that the body-frame dynamics can be
//! written two components at a time and the compiler emits one packed SSE2/NEON instruction
//! per operation instead of two scalar ones and the shuffles between them.
//!
//! Every operation is the IEEE operation on each lane, so a computation written with pairs
//! gives the bits of the same computation written with scalars. The identities the callers
//! rely on to pair up unlike terms are exact in IEEE arithmetic: a − b = a + (−b),
//! (−a)·b = −(a·b), a + b = b + a (up to the sign and payload of a NaN, which no caller
//! compares).

use core::ops::{Add, Div, Mul, Sub};

/// Two `f64` lanes (lo, hi), aligned to 16 bytes so that a stored pair (a constant of
/// [`crate::body_dynamics::BodyDynamics`]) can be an operand of a packed SSE2 instruction
/// straight from memory, without a separate unaligned load.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(align(16))]
pub(crate) struct Pair(pub(crate) [f64; 2]);

impl Pair {
    /// (lo, hi).
    #[inline(always)]
    pub(crate) fn new(lo: f64, hi: f64) -> Self {
        Pair([lo, hi])
    }

    /// (x, x).
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        Pair([x, x])
    }

    /// (hi, lo).
    #[inline(always)]
    pub(crate) fn swap(self) -> Self {
        Pair([self.0[1], self.0[0]])
    }

    /// The first lane.
    #[inline(always)]
    pub(crate) fn lo(self) -> f64 {
        self.0[0]
    }

    /// The second lane.
    #[inline(always)]
    pub(crate) fn hi(self) -> f64 {
        self.0[1]
    }

    /// Each lane through `f`.
    #[inline(always)]
    pub(crate) fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Pair([f(self.0[0]), f(self.0[1])])
    }
}

/// Lane-wise binary operators.
macro_rules! lane_wise {
    ($($trait:ident $method:ident $op:tt),*) => {$(
        impl $trait for Pair {
            type Output = Pair;
            #[inline(always)]
            fn $method(self, rhs: Pair) -> Pair {
                Pair([self.0[0] $op rhs.0[0], self.0[1] $op rhs.0[1]])
            }
        }
    )*};
}
lane_wise!(Add add +, Sub sub -, Mul mul *, Div div /);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_are_the_scalar_ones_lane_by_lane() {
        let (a, b) = (Pair::new(1.5, -0.25), Pair::new(-3.0, 0.125));
        assert_eq!(a + b, Pair::new(1.5 + -3.0, -0.25 + 0.125));
        assert_eq!(a - b, Pair::new(1.5 - -3.0, -0.25 - 0.125));
        assert_eq!(a * b, Pair::new(1.5 * -3.0, -0.25 * 0.125));
        assert_eq!(a / b, Pair::new(1.5 / -3.0, -0.25 / 0.125));
        assert_eq!(a.swap(), Pair::new(-0.25, 1.5));
        assert_eq!((a.lo(), a.hi()), (1.5, -0.25));
        assert_eq!(Pair::splat(2.0), Pair::new(2.0, 2.0));
        assert_eq!(a.map(f64::abs), Pair::new(1.5, 0.25));
    }
}
