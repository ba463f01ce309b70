//! Actuator limits: a per-wheel torque bound (a constant one, optionally lowered by a DC motor's
//! torque–speed line), how a command that exceeds it is brought back within it, and an
//! optional largest wheel speed.
//!
//! The wheel-speed limit acts in two places, as on a robot whose motor drivers cap the speed
//! setpoint: the kinematic loop's wheel-speed command is desaturated to it
//! ([`WheelSpeedLimit`], which the simulator hands to the controller in the run's
//! [`crate::RunContext`], [`crate::Controller::reset`]), and the motor gives no torque that would
//! drive its wheel further past it (a speed wall, wheel by wheel: a motor's driver knows only
//! its own wheel). The wall cannot hold a wheel exactly at the limit: torque is held over a
//! sample period, and the other wheels' torques still accelerate it through the platform.

use nalgebra::Vector4;

use crate::desaturate::{Desaturate, WheelSpeedLimit};
use crate::error::SimError;

/// A DC motor's torque–speed line: τ_max(φ̇) = τ_stall (1 − |φ̇| / ω_free), clamped to
/// [0, τ_stall].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueSpeedLine {
    /// Stall torque τ_stall, N m (finite, > 0).
    pub stall_torque: f64,
    /// Free (no-load) speed ω_free, rad/s (finite, > 0).
    pub free_speed: f64,
}

impl TorqueSpeedLine {
    /// The largest torque magnitude at wheel speed `speed` (rad/s), in [0, τ_stall].
    pub fn bound(&self, speed: f64) -> f64 {
        (self.stall_torque * (1.0 - speed.abs() / self.free_speed)).clamp(0.0, self.stall_torque)
    }
}

/// Per-wheel limits of the actuators.
///
/// The bound of wheel i is `max_torque`, or min(`max_torque`, τ_max(φ̇_i)) with a
/// [`TorqueSpeedLine`] (without `max_torque`: τ_max(φ̇_i) alone, or no bound at all, when only
/// `max_wheel_speed` limits the motors); a command is *saturated* on wheel i when |τ_i| > bound_i, or when
/// the speed wall of `max_wheel_speed` removes its torque.
///
/// ```
/// use mecanum_sim::{ActuatorLimits, Desaturate};
/// use nalgebra::Vector4;
/// let clamp = ActuatorLimits::clamp(1.0);
/// let tau = Vector4::new(2.0, 0.5, -3.0, 0.0);
/// assert_eq!(clamp.apply(&tau, &Vector4::zeros()), Vector4::new(1.0, 0.5, -1.0, 0.0));
/// let scale = ActuatorLimits { desaturate: Desaturate::Scale, ..clamp };
/// assert_eq!(scale.apply(&tau, &Vector4::zeros()), tau / 3.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimits {
    /// Largest torque magnitude per wheel, N m (finite, > 0); `None`: no torque limit of its
    /// own (the torque–speed line's, or none).
    pub max_torque: Option<f64>,
    /// Optional DC-motor torque–speed line lowering the bound with the wheel's speed.
    pub torque_speed: Option<TorqueSpeedLine>,
    /// What happens to a command beyond its bound (torques, and the wheel-speed command of
    /// `max_wheel_speed`).
    pub desaturate: Desaturate,
    /// Optional largest wheel speed, rad/s (finite, > 0): the kinematic loop's wheel-speed
    /// command is desaturated to it, and at |φ̇_i| ≥ `max_wheel_speed` wheel i gets no torque
    /// in the direction of its motion.
    pub max_wheel_speed: Option<f64>,
}

impl ActuatorLimits {
    /// A plain per-wheel clamp to [−limit, limit] N m (no torque–speed line).
    pub const fn clamp(limit: f64) -> Self {
        Self {
            max_torque: Some(limit),
            torque_speed: None,
            desaturate: Desaturate::Clamp,
            max_wheel_speed: None,
        }
    }

    /// The limit of the kinematic loop's wheel-speed command, when `max_wheel_speed` is set.
    pub fn wheel_speed_limit(&self) -> Option<WheelSpeedLimit> {
        self.max_wheel_speed.map(|max_speed| WheelSpeedLimit {
            max_speed,
            desaturate: self.desaturate,
        })
    }

    /// The bound of each wheel at `wheel_speeds` (rad/s), N m, each in [0, `max_torque`].
    pub fn bounds(&self, wheel_speeds: &Vector4<f64>) -> Vector4<f64> {
        match self.torque_speed {
            None => Vector4::repeat(self.max_torque.unwrap_or(f64::INFINITY)),
            Some(line) => wheel_speeds.map(|w| match self.max_torque {
                Some(max) => max.min(line.bound(w)),
                None => line.bound(w),
            }),
        }
    }

    /// The torques applied for the commanded `torques` (N m) at `wheel_speeds` (rad/s): with
    /// [`Desaturate::Clamp`] each wheel clipped to [−bound_i, bound_i]; with
    /// [`Desaturate::Scale`] all four multiplied by s = min(1, min_i bound_i / |τ_i|) (and then
    /// clipped, which only absorbs the rounding of the product). Then, with `max_wheel_speed`,
    /// a wheel at or beyond it whose torque would drive it further gets none. |applied_i| ≤
    /// bound_i always; a command within every bound (and no wheel at the wall) is returned
    /// unchanged.
    pub fn apply(&self, torques: &Vector4<f64>, wheel_speeds: &Vector4<f64>) -> Vector4<f64> {
        self.apply_with_saturation(torques, wheel_speeds).0
    }

    /// [`ActuatorLimits::apply`], and for each wheel whether its command was saturated
    /// (|τ_i| > bound_i, or its torque removed by the speed wall).
    #[inline]
    pub fn apply_with_saturation(
        &self,
        torques: &Vector4<f64>,
        wheel_speeds: &Vector4<f64>,
    ) -> (Vector4<f64>, [bool; 4]) {
        if let (Some(l), None, Desaturate::Clamp, None) = (
            self.max_torque,
            self.torque_speed,
            self.desaturate,
            self.max_wheel_speed,
        ) {
            // The plain clamp, the paper's saturation, on its own path.
            let flags = core::array::from_fn(|i| torques[i].abs() > l);
            return (torques.map(|tau| tau.clamp(-l, l)), flags);
        }
        let bounds = self.bounds(wheel_speeds);
        let mut flags: [bool; 4] = core::array::from_fn(|i| torques[i].abs() > bounds[i]);
        let mut applied = self.desaturate.apply(torques, &bounds);
        if let Some(max_speed) = self.max_wheel_speed {
            for i in 0..4 {
                let speed = wheel_speeds[i];
                // Only torque along the motion is removed: braking is always allowed.
                if speed.abs() >= max_speed && applied[i] * speed > 0.0 {
                    applied[i] = 0.0;
                    flags[i] = true;
                }
            }
        }
        (applied, flags)
    }

    /// Checks every field against its documented domain.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] naming `max_torque`, `stall_torque` or `free_speed`.
    pub fn validate(&self) -> Result<(), SimError> {
        let positive = |name, value: f64, expected| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(SimError::InvalidSetting {
                    name,
                    value,
                    expected,
                })
            }
        };
        if let Some(max_torque) = self.max_torque {
            positive("max_torque", max_torque, "a finite torque limit > 0 N m")?;
        }
        if let Some(max_speed) = self.max_wheel_speed {
            positive(
                "max_wheel_speed",
                max_speed,
                "a finite wheel speed limit > 0 rad/s",
            )?;
        }
        if let Some(line) = self.torque_speed {
            positive(
                "stall_torque",
                line.stall_torque,
                "a finite stall torque > 0 N m",
            )?;
            positive(
                "free_speed",
                line.free_speed,
                "a finite free speed > 0 rad/s",
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_clamp_is_the_old_clamp() {
        let limits = ActuatorLimits::clamp(1.5);
        let tau = Vector4::new(2.0, -1.5, -7.25, 0.3);
        let (applied, flags) = limits.apply_with_saturation(&tau, &Vector4::zeros());
        assert_eq!(applied, tau.map(|t| t.clamp(-1.5, 1.5)));
        assert_eq!(flags, [true, false, true, false]);
    }

    #[test]
    fn the_line_falls_linearly_to_zero_at_free_speed() {
        let limits = ActuatorLimits {
            max_torque: Some(10.0),
            torque_speed: Some(TorqueSpeedLine {
                stall_torque: 2.0,
                free_speed: 40.0,
            }),
            desaturate: Desaturate::Clamp,
            max_wheel_speed: None,
        };
        let speeds = Vector4::new(0.0, 10.0, -20.0, 40.0);
        assert_eq!(limits.bounds(&speeds), Vector4::new(2.0, 1.5, 1.0, 0.0));
        // Beyond the free speed the bound stays at zero; max_torque caps it at low speed.
        assert_eq!(limits.bounds(&Vector4::repeat(80.0)), Vector4::zeros());
        let capped = ActuatorLimits {
            max_torque: Some(1.2),
            ..limits
        };
        assert_eq!(capped.bounds(&speeds), Vector4::new(1.2, 1.2, 1.0, 0.0));
        let applied = limits.apply(&Vector4::repeat(-5.0), &speeds);
        assert_eq!(applied, Vector4::new(-2.0, -1.5, -1.0, 0.0));
    }

    #[test]
    fn scale_keeps_the_ratio_and_every_bound() {
        let limits = ActuatorLimits {
            max_torque: Some(1.0),
            torque_speed: None,
            desaturate: Desaturate::Scale,
            max_wheel_speed: None,
        };
        let tau = Vector4::new(3.0, -1.0, 0.5, -4.0);
        let applied = limits.apply(&tau, &Vector4::zeros());
        assert!(applied.iter().all(|t| t.abs() <= 1.0));
        assert_eq!(applied, tau * 0.25);
        // Within every bound: unchanged.
        let small = Vector4::new(0.5, -0.9, 1.0, 0.0);
        assert_eq!(limits.apply(&small, &Vector4::zeros()), small);
    }

    #[test]
    fn invalid_fields_are_named() {
        let name = |l: ActuatorLimits| match l.validate() {
            Err(SimError::InvalidSetting { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(name(ActuatorLimits::clamp(0.0)), "max_torque");
        assert_eq!(name(ActuatorLimits::clamp(f64::INFINITY)), "max_torque");
        let line = |stall_torque, free_speed| ActuatorLimits {
            torque_speed: Some(TorqueSpeedLine {
                stall_torque,
                free_speed,
            }),
            ..ActuatorLimits::clamp(1.0)
        };
        assert_eq!(name(line(-1.0, 1.0)), "stall_torque");
        assert_eq!(name(line(1.0, 0.0)), "free_speed");
        assert!(line(1.0, 1.0).validate().is_ok());
        let speed = |max| ActuatorLimits {
            max_wheel_speed: Some(max),
            ..ActuatorLimits::clamp(1.0)
        };
        assert_eq!(name(speed(0.0)), "max_wheel_speed");
        assert_eq!(name(speed(f64::NAN)), "max_wheel_speed");
        assert!(speed(26.0).validate().is_ok());
    }

    #[test]
    fn the_speed_wall_removes_only_torque_along_the_motion() {
        let limits = ActuatorLimits {
            max_wheel_speed: Some(26.0),
            ..ActuatorLimits::clamp(2.0)
        };
        // Wheel 1 at the limit driven on, wheel 2 beyond it braking, wheel 3 below it, wheel 4
        // beyond it backwards and driven on backwards.
        let speeds = Vector4::new(26.0, 27.0, 25.9, -30.0);
        let tau = Vector4::new(1.0, -1.0, 3.0, -0.5);
        let (applied, flags) = limits.apply_with_saturation(&tau, &speeds);
        assert_eq!(applied, Vector4::new(0.0, -1.0, 2.0, 0.0));
        assert_eq!(flags, [true, false, true, true]);
        // Its command limit desaturates as the torques do.
        let command = limits.wheel_speed_limit().map(|l| l.desaturate);
        assert_eq!(command, Some(Desaturate::Clamp));
        assert_eq!(ActuatorLimits::clamp(2.0).wheel_speed_limit(), None);
    }
}
