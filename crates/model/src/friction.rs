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

/// The friction torques of four wheels, amplitude · tanh(φ̇ᵢ / ε), evaluated two wheels at a
/// time for the body-frame dynamics: bit for bit [`friction_torques`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PairedFriction {
    /// r μ N in both lanes.
    amplitude: Pair,
    /// ε in both lanes.
    width: Pair,
    /// [`saturation_speed`] of ε in both lanes.
    saturation_speed: Pair,
}

impl PairedFriction {
    /// The friction of amplitude r μ N and width ε (> 0, finite).
    pub(crate) fn new(amplitude: f64, width: f64) -> Self {
        PairedFriction {
            amplitude: Pair::splat(amplitude),
            width: Pair::splat(width),
            saturation_speed: Pair::splat(saturation_speed(width)),
        }
    }

    /// r μ N.
    pub(crate) fn amplitude(&self) -> f64 {
        self.amplitude.lo()
    }

    /// ε.
    pub(crate) fn width(&self) -> f64 {
        self.width.lo()
    }

    /// The speed from which the friction is saturated (see [`saturation_speed`]).
    pub(crate) fn saturation_speed(&self) -> f64 {
        self.saturation_speed.lo()
    }

    /// The torques of the wheel speeds (φ̇₁, φ̇₂) and (φ̇₃, φ̇₄). When all four are saturated
    /// (|φ̇ᵢ / ε| ≥ 22, the common case for a moving robot: tanh is ±1 there) each torque is the
    /// amplitude with the sign of φ̇ᵢ, with neither a division nor a library call; otherwise
    /// the out-of-line [`tanh4`], so that the register spills its library calls need stay off
    /// the hot path.
    #[inline(always)]
    pub(crate) fn torques(&self, front: Pair, rear: Pair) -> (Pair, Pair) {
        let limit = self.saturation_speed;
        let saturated = |w: Pair| (w.lo().abs() >= limit.lo()) & (w.hi().abs() >= limit.hi());
        if saturated(front) & saturated(rear) {
            // amplitude · (±1) is the amplitude with its sign flipped for a negative φ̇ (the sign
            // of φ̇ / ε is φ̇'s, ε > 0): one sign-bit operation instead of tanh and a product.
            let amplitude = self.amplitude.lo();
            let signed = |w: f64| f64::from_bits(amplitude.to_bits() ^ (w.to_bits() & SIGN_BIT));
            (front.map(signed), rear.map(signed))
        } else {
            let (x_front, x_rear) = (front / self.width, rear / self.width);
            let [a, b, c, d] = tanh4([x_front.lo(), x_front.hi(), x_rear.lo(), x_rear.hi()]);
            (
                self.amplitude * Pair::new(a, b),
                self.amplitude * Pair::new(c, d),
            )
        }
    }
}

/// The sign bit of an `f64`.
const SIGN_BIT: u64 = 1 << 63;

/// The smallest φ̇ ≥ 0 with φ̇ / ε ≥ [`TANH_SATURATION`] (+∞ when no finite φ̇ has it), for
/// ε > 0 finite: a correctly rounded division is monotone in φ̇, so |φ̇| ≥ this exactly when
/// |φ̇ / ε| ≥ 22, and the hot path tests saturation without dividing. 22 ε rounded is within an
/// ulp or two of it; the loops step to it.
fn saturation_speed(width: f64) -> f64 {
    let saturates = |speed: f64| speed / width >= TANH_SATURATION;
    let mut speed = (TANH_SATURATION * width).min(f64::MAX);
    while !saturates(speed) {
        if speed == f64::MAX {
            return f64::INFINITY;
        }
        speed = speed.next_up();
    }
    while speed > 0.0 && saturates(speed.next_down()) {
        speed = speed.next_down();
    }
    speed
}

/// [`tanh`] of four values, out of line (see [`PairedFriction::torques`]).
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
    fn saturation_speed_is_the_exact_threshold_of_the_division() {
        let widths = [
            0.01,
            1.0,
            3e-7,
            0.1 + 0.2,
            1e-300,
            1e-310,
            5e-324,
            1e300,
            f64::MAX / 22.0,
            f64::MAX / 21.0,
            f64::MAX,
        ];
        for width in widths {
            let speed = saturation_speed(width);
            let saturates = |speed: f64| speed / width >= TANH_SATURATION;
            if speed.is_finite() {
                assert!(saturates(speed), "ε {width:e}: {speed:e} does not saturate");
                assert!(
                    !saturates(speed.next_down()),
                    "ε {width:e}: below {speed:e} saturates"
                );
            } else {
                assert!(
                    !saturates(f64::MAX),
                    "ε {width:e}: a finite speed saturates"
                );
            }
        }
    }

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
        // The paired torques against the library's, through the saturation threshold too.
        for width in [0.01, 0.37, 1e-300] {
            for amplitude in [0.0, -0.0, 1.0, 3.7, f64::INFINITY] {
                let friction = PairedFriction::new(amplitude, width);
                for pair in values.windows(2) {
                    let w = [pair[0], -pair[1], pair[1], -pair[0]].map(|v| v * width);
                    let (front, rear) =
                        friction.torques(Pair::new(w[0], w[1]), Pair::new(w[2], w[3]));
                    let torques = [front.lo(), front.hi(), rear.lo(), rear.hi()];
                    for (wheel, torque) in w.iter().zip(torques) {
                        let library = amplitude * (wheel / width).tanh();
                        assert!(
                            torque.to_bits() == library.to_bits()
                                || (torque.is_nan() && library.is_nan()),
                            "ε {width:e}, amplitude {amplitude}, φ̇ {wheel:e}: {torque:e} vs {library:e}"
                        );
                    }
                }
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
