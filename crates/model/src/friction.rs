//! The regularized Coulomb friction of the wheels (equations 11 and 19).

#[cfg(not(feature = "std"))]
use nalgebra::ComplexField;
use nalgebra::Vector4;

use crate::pair::Pair;

/// sgn(x) regularized as tanh(x / width): smooth, odd, with slope 1/width at 0 and within 1 % of
/// sgn(x) for |x| ≥ 2.65 width.
#[inline]
pub(crate) fn regularized_sign(x: f64, width: f64) -> f64 {
    tanh(x / width)
}

/// [`regularized_sign`] of four wheel speeds, given as the pairs (φ̇₁, φ̇₂) and (φ̇₃, φ̇₄) with
/// the width in both lanes. When all four are saturated (the common case for a moving robot)
/// the answer is four sign copies, with no call at all; otherwise the out-of-line [`tanh4`], so
/// that the register spills its library calls need stay off the hot path. Bit for bit
/// `regularized_sign` of each.
#[inline(always)]
pub(crate) fn regularized_signs(front: Pair, rear: Pair, width: Pair) -> (Pair, Pair) {
    let (x_front, x_rear) = (front / width, rear / width);
    let saturated = |x: Pair| (x.lo().abs() >= TANH_SATURATION) & (x.hi().abs() >= TANH_SATURATION);
    if saturated(x_front) & saturated(x_rear) {
        let sign = |x: f64| 1.0_f64.copysign(x);
        (x_front.map(sign), x_rear.map(sign))
    } else {
        let [a, b, c, d] = tanh4([x_front.lo(), x_front.hi(), x_rear.lo(), x_rear.hi()]);
        (Pair::new(a, b), Pair::new(c, d))
    }
}

/// [`tanh`] of four values, out of line (see [`regularized_signs`]).
#[cold]
#[inline(never)]
fn tanh4(x: [f64; 4]) -> [f64; 4] {
    x.map(tanh)
}

/// |x| from which tanh(x) is ±1 exactly: fdlibm's tanh (glibc's, musl's) returns ±(1 − tiny),
/// i.e. ±1, for |x| ≥ 22, and so does any correctly rounded one (1 − tanh|x| < 2⁻⁵⁴ already
/// beyond 19.06).
const TANH_SATURATION: f64 = 22.0;

/// `x.tanh()`, bit for bit (a test checks it around the threshold, at ±∞, NaN and ±0), with
/// the saturated range |x| ≥ 22 answered inline instead of by a library call. Wheel speeds of a
/// moving robot are hundreds of ε, so nearly every friction evaluation is saturated, and the
/// dynamics' hot path calls tanh four times per evaluation.
#[inline(always)]
fn tanh(x: f64) -> f64 {
    if x.abs() >= TANH_SATURATION {
        1.0_f64.copysign(x)
    } else {
        x.tanh()
    }
}

/// The friction torque each wheel loses, τ_f,i = amplitude · tanh(φ̇_i / width), N m, where
/// amplitude = r μ N_i (the same for the four wheels under the even load split).
pub(crate) fn friction_torques(
    wheel_speeds: &Vector4<f64>,
    amplitude: f64,
    width: f64,
) -> Vector4<f64> {
    wheel_speeds.map(|phi_dot| amplitude * regularized_sign(phi_dot, width))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_saturation_is_the_library_tanh_bit_for_bit() {
        let mut values = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e300,
            19.0,
            19.06,
            19.1,
            21.999_999_999_999_996,
            22.0,
            22.000_000_000_000_004,
        ];
        // A fine grid through the threshold and a coarse one beyond.
        values.extend((0..20_000).map(|i| 18.0 + i as f64 * 3e-4));
        values.extend((0..2_000).map(|i| 1.1f64.powi(i - 1_000)));
        for pair in values.windows(2) {
            let w = [pair[0], -pair[1], pair[1], -pair[0]];
            let (front, rear) = regularized_signs(
                Pair::new(w[0], w[1]),
                Pair::new(w[2], w[3]),
                Pair::splat(0.01),
            );
            let signs = [front.lo(), front.hi(), rear.lo(), rear.hi()];
            for (wheel, sign) in w.iter().zip(signs) {
                let library = (wheel / 0.01).tanh();
                assert!(sign.to_bits() == library.to_bits() || (sign.is_nan() && library.is_nan()));
            }
        }
        for x in values {
            for x in [x, -x] {
                let (fast, library) = (tanh(x), x.tanh());
                assert!(
                    fast.to_bits() == library.to_bits() || (fast.is_nan() && library.is_nan()),
                    "tanh({x:e}): {fast:e} vs {library:e}"
                );
            }
        }
    }
}
