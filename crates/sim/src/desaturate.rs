//! Bringing four per-wheel values within their bounds, either wheel by wheel or by one common
//! factor that keeps their ratio; and the wheel-speed limit of the kinematic loop that uses it.
//! Plain arithmetic on fixed-size values, so it builds `no_std` with the control step.

use nalgebra::Vector4;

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
    /// returned unchanged. Bounds must be ≥ 0.
    #[inline]
    pub fn apply(self, values: &Vector4<f64>, bounds: &Vector4<f64>) -> Vector4<f64> {
        let clip = |v: Vector4<f64>| Vector4::from_fn(|i, _| v[i].clamp(-bounds[i], bounds[i]));
        match self {
            Desaturate::Clamp => clip(*values),
            Desaturate::Scale => {
                let mut s = 1.0f64;
                for i in 0..4 {
                    let magnitude = values[i].abs();
                    if magnitude > bounds[i] {
                        s = s.min(bounds[i] / magnitude);
                    }
                }
                if s == 1.0 { *values } else { clip(*values * s) }
            }
        }
    }
}

/// The largest wheel speed the motors reach, as the kinematic outer loop sees it: its
/// wheel-speed command φ̇_ref = J R(θ) q̇_cmd is brought within ±`max_speed` before the inner
/// loop tracks it (with [`Desaturate::Scale`] all four by one factor, so the commanded
/// direction of travel is kept; with [`Desaturate::Clamp`] each wheel clipped, which bends it).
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
pub struct WheelSpeedLimit {
    /// Largest wheel speed magnitude, rad/s (finite, > 0).
    pub max_speed: f64,
    /// How a command beyond it is brought within it.
    pub desaturate: Desaturate,
}

impl WheelSpeedLimit {
    /// The wheel-speed command `speeds` (rad/s) within ±`max_speed`.
    #[inline]
    pub fn apply(&self, speeds: &Vector4<f64>) -> Vector4<f64> {
        self.desaturate
            .apply(speeds, &Vector4::repeat(self.max_speed))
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
}
