//! [`F4`]: four `f64` lanes with lane-wise IEEE arithmetic, the value type of the batched
//! engine. Every operator is the scalar operation on each lane (no fused multiply-add, no
//! reassociation), so a computation written on `F4`s gives, lane by lane, the bits of the same
//! computation written on `f64`s. Compiled inside the engine's run-time dispatch (AVX2 when the
//! processor has it), each operation is one packed instruction; elsewhere, four scalar ones.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// Four `f64` lanes, one robot (or candidate) each, aligned for a packed 256-bit load.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(align(32))]
pub(crate) struct F4(pub(crate) [f64; 4]);

impl F4 {
    /// (x, x, x, x).
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        F4([x; 4])
    }

    /// Lane `i` of `values` for each lane.
    #[inline(always)]
    pub(crate) fn gather(values: impl Fn(usize) -> f64) -> Self {
        F4([values(0), values(1), values(2), values(3)])
    }

    /// Each lane through `f` (the transcendental functions: std's scalar ones, per lane).
    #[inline(always)]
    pub(crate) fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F4([f(self.0[0]), f(self.0[1]), f(self.0[2]), f(self.0[3])])
    }

    /// |x| per lane (the sign bit cleared, as `f64::abs`).
    #[inline(always)]
    pub(crate) fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// (sin, cos) per lane, by std's `f64::sin_cos` (the scalar simulator's function).
    #[inline(always)]
    pub(crate) fn sin_cos(self) -> (Self, Self) {
        let [a, b, c, d] = each4(self.0, f64::sin_cos);
        (F4([a.0, b.0, c.0, d.0]), F4([a.1, b.1, c.1, d.1]))
    }

    /// Whether every lane is ≥ the lane of `bound` (false for a NaN lane).
    #[inline(always)]
    pub(crate) fn all_at_least(self, bound: Self) -> bool {
        (self.0[0] >= bound.0[0])
            & (self.0[1] >= bound.0[1])
            & (self.0[2] >= bound.0[2])
            & (self.0[3] >= bound.0[3])
    }
}

/// `f` of each of four values. Written out rather than `[T; 4]::map` or `array::from_fn`,
/// whose closures the compiler leaves out of line inside the dispatched kernel (one call per
/// element, measured by callgrind).
#[inline(always)]
pub(crate) fn each4<T: Copy, U>(values: [T; 4], f: impl Fn(T) -> U) -> [U; 4] {
    [f(values[0]), f(values[1]), f(values[2]), f(values[3])]
}

/// `f` of each of three values (see [`each4`]).
#[inline(always)]
pub(crate) fn each3<T: Copy, U>(values: [T; 3], f: impl Fn(T) -> U) -> [U; 3] {
    [f(values[0]), f(values[1]), f(values[2])]
}

/// Lane-wise binary operators.
macro_rules! lane_wise {
    ($($trait:ident $method:ident $op:tt),*) => {$(
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, rhs: F4) -> F4 {
                F4([
                    self.0[0] $op rhs.0[0],
                    self.0[1] $op rhs.0[1],
                    self.0[2] $op rhs.0[2],
                    self.0[3] $op rhs.0[3],
                ])
            }
        }
    )*};
}
lane_wise!(Add add +, Sub sub -, Mul mul *, Div div /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4([-self.0[0], -self.0[1], -self.0[2], -self.0[3]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_are_the_scalar_ones_lane_by_lane() {
        let a = F4([1.5, -0.25, 3.0, f64::INFINITY]);
        let b = F4([-3.0, 0.125, 0.1, 2.0]);
        let each = |f: fn(f64, f64) -> f64| F4::gather(|i| f(a.0[i], b.0[i]));
        assert_eq!(a + b, each(|x, y| x + y));
        assert_eq!(a - b, each(|x, y| x - y));
        assert_eq!(a * b, each(|x, y| x * y));
        assert_eq!(a / b, each(|x, y| x / y));
        assert_eq!(-a, F4::gather(|i| -a.0[i]));
        assert_eq!(a.abs(), F4([1.5, 0.25, 3.0, f64::INFINITY]));
        let (s, c) = b.sin_cos();
        for i in 0..4 {
            assert_eq!((s.0[i], c.0[i]), b.0[i].sin_cos());
        }
        assert!(a.abs().all_at_least(F4::splat(0.25)));
        assert!(!a.all_at_least(F4::splat(0.0)));
        assert!(!F4::splat(f64::NAN).all_at_least(F4::splat(0.0)));
    }
}
