//! Bringing four per-wheel values within their bounds, either wheel by wheel or by one common
//! factor that keeps their ratio; and the wheel-speed limit of the kinematic loop that uses it.
//! Plain arithmetic on fixed-size values, generic over the float type (`f64`, or `f32` for the
//! single-precision control step), so it builds `no_std` with the control step.

use nalgebra::{RealField, Vector4};

/// How per-wheel values (wheel-speed commands, torques) beyond their bounds are desaturated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Desaturate {
    /// Each wheel is clipped to [−bound_i, bound_i] independently (the ratio of the four
    /// values, hence the direction of the body motion or force they make, may change). The
    /// default.
    #[default]
    Clamp,
    /// All four values are multiplied by one factor s = min(1, min_i bound_i / |v_i|) (over
    /// the wheels with v_i ≠ 0), so that their ratio, hence the direction of the body motion
    /// J⁺φ̇ or of the body force Jᵀτ, is kept (as WPILib's `MecanumDriveWheelSpeeds.desaturate`
    /// does for speeds).
    Scale,
}

impl Desaturate {
    /// The scenario spelling: "clamp" or "scale".
    pub fn as_str(self) -> &'static str {
        match self {
            Desaturate::Clamp => "clamp",
            Desaturate::Scale => "scale",
        }
    }

    /// `values` brought within [−bounds_i, bounds_i] as this mode says (with `Scale`, then
    /// clipped, which only absorbs the rounding of the product); values within every bound are
    /// returned unchanged. Bounds must be ≥ 0. In any float type `T` (`f64` or `f32`), the
    /// same operations.
    #[inline]
    pub fn apply<T: RealField + Copy>(
        self,
        values: &Vector4<T>,
        bounds: &Vector4<T>,
    ) -> Vector4<T> {
        // `f64::clamp`'s order of comparisons (a NaN stays NaN), for any `T`.
        let clamp = |v: T, bound: T| {
            if v < -bound {
                -bound
            } else if v > bound {
                bound
            } else {
                v
            }
        };
        let clip = |v: Vector4<T>| Vector4::from_fn(|i, _| clamp(v[i], bounds[i]));
        match self {
            Desaturate::Clamp => clip(*values),
            Desaturate::Scale => {
                let mut s = T::one();
                for i in 0..4 {
                    let magnitude = values[i].abs();
                    if magnitude > bounds[i] {
                        s = s.min(bounds[i] / magnitude);
                    }
                }
                if s == T::one() {
                    *values
                } else {
                    clip(*values * s)
                }
            }
        }
    }
}

/// The largest wheel speed the motors reach, as the kinematic outer loop sees it: its
/// wheel-speed command φ̇_ref = J R(θ) q̇_cmd is brought within ±`max_speed` before the inner
/// loop tracks it (with [`Desaturate::Scale`] all four by one factor, so the commanded
/// direction of travel is kept; with [`Desaturate::Clamp`] each wheel clipped, which bends it).
/// In the float type `T`: `f64` by default, `f32` for the single-precision control step
/// ([`WheelSpeedLimit::to_f32`]).
///
/// ```
/// use mecanum_sim::{Desaturate, WheelSpeedLimit};
/// use nalgebra::Vector4;
/// let command = Vector4::new(20.0, 60.0, 60.0, 20.0);
/// let scale = WheelSpeedLimit { max_speed: 26.0, desaturate: Desaturate::Scale };
/// assert_eq!(scale.apply(&command), command * (26.0 / 60.0));
/// let clamp = WheelSpeedLimit { desaturate: Desaturate::Clamp, ..scale };
/// assert_eq!(clamp.apply(&command), Vector4::new(20.0, 26.0, 26.0, 20.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSpeedLimit<T: RealField + Copy = f64> {
    /// Largest wheel speed magnitude, rad/s (finite, > 0).
    pub max_speed: T,
    /// How a command beyond it is brought within it.
    pub desaturate: Desaturate,
}

impl<T: RealField + Copy> WheelSpeedLimit<T> {
    /// The wheel-speed command `speeds` (rad/s) within ±`max_speed`.
    #[inline]
    pub fn apply(&self, speeds: &Vector4<T>) -> Vector4<T> {
        self.desaturate
            .apply(speeds, &Vector4::repeat(self.max_speed))
    }
}

impl WheelSpeedLimit {
    /// The same limit in `f32` (the speed rounded to the nearest `f32`), for the
    /// single-precision control step.
    pub fn to_f32(&self) -> WheelSpeedLimit<f32> {
        WheelSpeedLimit {
            max_speed: self.max_speed as f32,
            desaturate: self.desaturate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_keeps_the_ratio_and_clamp_clips_each_wheel() {
        let bounds = Vector4::new(1.0, 1.0, 2.0, 0.5);
        let values = Vector4::new(3.0, -1.0, 1.0, -0.25);
        // The binding wheel is the first (1 / 3); the rest follow by the same factor.
        assert_eq!(Desaturate::Scale.apply(&values, &bounds), values / 3.0);
        assert_eq!(
            Desaturate::Clamp.apply(&values, &bounds),
            Vector4::new(1.0, -1.0, 1.0, -0.25)
        );
        // Within every bound: unchanged, bit for bit, in both modes.
        let inside = Vector4::new(0.5, -1.0, 2.0, 0.0);
        assert_eq!(Desaturate::Scale.apply(&inside, &bounds), inside);
        assert_eq!(Desaturate::Clamp.apply(&inside, &bounds), inside);
        // A zero bound on a non-zero value stops all four under Scale.
        let stop = Desaturate::Scale.apply(&values, &Vector4::new(1.0, 1.0, 1.0, 0.0));
        assert_eq!(stop, Vector4::zeros());
    }

    /// In f32 the same operations: on values whose products are exact in both types (powers
    /// of two), the same numbers; the f32 limit of an f64 limit is its rounding.
    #[test]
    fn f32_limit_is_the_same_arithmetic() {
        let command = Vector4::new(20.0, 64.0, -64.0, 16.0);
        for desaturate in [Desaturate::Scale, Desaturate::Clamp] {
            let limit = WheelSpeedLimit {
                max_speed: 32.0,
                desaturate,
            };
            let double = limit.apply(&command);
            let single = limit.to_f32().apply(&command.map(|x| x as f32));
            assert_eq!(single.map(f64::from), double);
        }
        let limit = WheelSpeedLimit {
            max_speed: 0.1,
            desaturate: Desaturate::Scale,
        };
        assert_eq!(limit.to_f32().max_speed, 0.1_f32);
    }
}
