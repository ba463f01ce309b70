//! Simulation settings and their validation.

use crate::actuator::ActuatorLimits;
use crate::error::SimError;

/// Largest number of integration steps a run may take: far beyond any scenario (10⁹ steps take
/// several minutes), small enough that step counts and times stay exact in `usize` and `f64`.
pub const MAX_STEPS: f64 = 1e9;

/// Relative tolerance for "a whole multiple": a control period p is accepted when p / h is within
/// 1e-9 (relative) of an integer, which absorbs decimal round-off such as 0.003 / 0.001 =
/// 2.9999999999999996 while rejecting any period that is genuinely not a multiple.
pub const MULTIPLE_TOLERANCE: f64 = 1e-9;

/// Default [`DormandPrinceSettings::max_steps`]: one million attempted steps (accepted plus
/// rejected), some 10⁴ times what the paper's circle lap needs at tight tolerances.
pub const DEFAULT_MAX_DP_STEPS: usize = 1_000_000;

/// How the plant is integrated, and with it how the controller is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Integrator {
    /// Fixed-step classical Runge–Kutta ([`crate::rk4_step`]) at `step`, the controller sampled
    /// every `control_period` with a zero-order hold. The default.
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince RK5(4) with FSAL (MATLAB's `ode45`, Simulink's default solver),
    /// see [`crate::dopri5_step`]. The controller is continuous-time: it is evaluated at every
    /// stage of every step (rejected ones included), there is no zero-order hold, so
    /// `control_period` must be `None`; saturation applies to every evaluation. `step` is not
    /// used (the first step is chosen by Hairer–Nørsett–Wanner's algorithm) but must still be
    /// valid. The log and the metrics have one row per accepted step.
    DormandPrince(DormandPrinceSettings),
}

/// Tolerances and limits of the Dormand–Prince integrator.
///
/// A step is accepted when the scaled RMS of the embedded error estimate,
/// √(1/n Σᵢ (errᵢ / (abs_tol + rel_tol·max(|yᵢ|, |y_newᵢ|)))²) (Hairer–Nørsett–Wanner, II.4),
/// is at most 1. The state is y = (x, y, θ, ẋ, ẏ, θ̇) in m, rad, m/s, rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrinceSettings {
    /// Relative tolerance (100 ε ≤ rel_tol ≤ 1). `ode45`'s default is 1e-3.
    pub rel_tol: f64,
    /// Absolute tolerance, in the units of each state component (finite, > 0). `ode45`'s
    /// default is 1e-6.
    pub abs_tol: f64,
    /// Largest step, s (finite, > 0); `None` takes `ode45`'s default, duration / 10.
    pub max_step: Option<f64>,
    /// Largest number of attempted steps (accepted plus rejected, 1 ≤ max_steps ≤ 1e9); a run
    /// that needs more stops with [`SimError::TooManySteps`].
    pub max_steps: usize,
}

impl DormandPrinceSettings {
    /// MATLAB `ode45`'s defaults: rel_tol 1e-3, abs_tol 1e-6, max_step = duration / 10, and at
    /// most [`DEFAULT_MAX_DP_STEPS`] attempted steps. These are also the defaults of the scenario
    /// keys.
    pub const fn ode45() -> Self {
        Self {
            rel_tol: 1e-3,
            abs_tol: 1e-6,
            max_step: None,
            max_steps: DEFAULT_MAX_DP_STEPS,
        }
    }

    /// Tight tolerances for reference solutions: rel_tol 1e-10, abs_tol 1e-12, max_step =
    /// duration / 10, at most [`DEFAULT_MAX_DP_STEPS`] attempted steps.
    pub const fn tight() -> Self {
        Self {
            rel_tol: 1e-10,
            abs_tol: 1e-12,
            ..Self::ode45()
        }
    }

    /// The largest step for a run of `duration` s: `max_step`, or duration / 10.
    pub fn max_step_for(&self, duration: f64) -> f64 {
        self.max_step.unwrap_or(duration / 10.0)
    }

    /// Checks every field against its documented domain.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] naming `rel_tol`, `abs_tol`, `max_step` or `max_steps`.
    pub fn validate(&self) -> Result<(), SimError> {
        let invalid = |name, value, expected| SimError::InvalidSetting {
            name,
            value,
            expected,
        };
        if !(self.rel_tol.is_finite()
            && self.rel_tol >= 100.0 * f64::EPSILON
            && self.rel_tol <= 1.0)
        {
            return Err(invalid(
                "rel_tol",
                self.rel_tol,
                "a relative tolerance in [100 eps = 2.2e-14, 1]",
            ));
        }
        if !(self.abs_tol.is_finite() && self.abs_tol > 0.0) {
            return Err(invalid(
                "abs_tol",
                self.abs_tol,
                "a finite absolute tolerance > 0",
            ));
        }
        if let Some(max_step) = self.max_step
            && !(max_step.is_finite() && max_step > 0.0)
        {
            return Err(invalid("max_step", max_step, "a finite largest step > 0 s"));
        }
        if !(1..=MAX_STEPS as usize).contains(&self.max_steps) {
            return Err(invalid(
                "max_steps",
                self.max_steps as f64,
                "a number of steps in [1, 1e9]",
            ));
        }
        Ok(())
    }
}

impl Default for DormandPrinceSettings {
    /// [`DormandPrinceSettings::ode45`].
    fn default() -> Self {
        Self::ode45()
    }
}

/// How a simulation is run: duration, integrator and its step, controller sampling, saturation
/// and the window of the "settled" metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSettings {
    /// Simulated duration T, s (> 0). If T is not a whole multiple of `step`, the last step is
    /// shortened so that the run ends exactly at T.
    pub duration: f64,
    /// RK4 integration step h, s (0 < h ≤ T). Not used by [`Integrator::DormandPrince`], but
    /// validated all the same.
    pub step: f64,
    /// Controller sample period, s: a whole multiple of `step`; the torques are held constant
    /// between samples (zero-order hold). `None` samples at every integration step. Must be
    /// `None` with [`Integrator::DormandPrince`] (continuous-time control).
    pub control_period: Option<f64>,
    /// Per-wheel actuator limits: every commanded torque vector is desaturated by
    /// [`ActuatorLimits::apply`] (at the wheel speeds measured with it) before it is held and
    /// applied. `None` applies torques unlimited.
    pub actuator: Option<ActuatorLimits>,
    /// Start of the window [settling_time, duration] over which the "settled" metrics are taken,
    /// s (0 ≤ settling_time ≤ duration).
    pub settling_time: f64,
    /// The integrator: [`Integrator::Rk4`] (the default) or [`Integrator::DormandPrince`].
    pub integrator: Integrator,
}

impl SimulationSettings {
    /// The paper's circle run (section 4): one lap of x_d = cos 0.4t, y_d = sin 0.4t, i.e.
    /// T = 2π/0.4 s ≈ 15.708 s, RK4 at h = 1 ms (the paper gives no step), controller sampled every
    /// step, no saturation, settled metrics after 3 s (the paper reports errors "after two
    /// seconds"; one more second of margin).
    pub fn paper_circle() -> Self {
        Self {
            duration: std::f64::consts::TAU / 0.4,
            step: 1e-3,
            control_period: None,
            actuator: None,
            settling_time: 3.0,
            integrator: Integrator::Rk4,
        }
    }

    /// Checks every field against its documented domain.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] naming the first field that is out of its domain; with
    /// [`Integrator::DormandPrince`], a `control_period` is refused (named `control_period`) and
    /// the tolerances are checked ([`DormandPrinceSettings::validate`]).
    pub fn validate(&self) -> Result<(), SimError> {
        let invalid = |name, value, expected| SimError::InvalidSetting {
            name,
            value,
            expected,
        };
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(invalid(
                "duration",
                self.duration,
                "a finite duration > 0 s",
            ));
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(invalid("step", self.step, "a finite step > 0 s"));
        }
        if self.step > self.duration {
            return Err(invalid(
                "step",
                self.step,
                "a step no longer than the duration",
            ));
        }
        if self.duration / self.step > MAX_STEPS {
            return Err(invalid(
                "step",
                self.step,
                "a step of at least duration / 1e9 (at most 1e9 steps)",
            ));
        }
        if let (Integrator::DormandPrince(_), Some(period)) = (self.integrator, self.control_period)
        {
            return Err(invalid(
                "control_period",
                period,
                "no control period with the Dormand-Prince integrator (its controller is \
                 continuous-time, evaluated at every stage without a zero-order hold)",
            ));
        }
        if let Some(period) = self.control_period {
            if !(period.is_finite() && period > 0.0) {
                return Err(invalid(
                    "control_period",
                    period,
                    "a finite control period > 0 s",
                ));
            }
            if control_ratio(period, self.step).is_none() {
                return Err(invalid(
                    "control_period",
                    period,
                    "a whole multiple (1, 2, 3, ...) of the integration step",
                ));
            }
        }
        if let Some(actuator) = &self.actuator {
            actuator.validate()?;
        }
        if !(self.settling_time.is_finite()
            && self.settling_time >= 0.0
            && self.settling_time <= self.duration)
        {
            return Err(invalid(
                "settling_time",
                self.settling_time,
                "a settling time in [0, duration] s",
            ));
        }
        if let Integrator::DormandPrince(dp) = self.integrator {
            dp.validate()?;
        }
        Ok(())
    }

    /// What a run under these settings tells its controller ([`crate::Controller::reset`]):
    /// the actuators' wheel-speed limit, and the control period (the zero-order hold's:
    /// `control_period`, or `step` when the controller is sampled at every step; `None` under
    /// [`Integrator::DormandPrince`], whose control is continuous-time).
    pub fn run_context(&self) -> crate::RunContext {
        crate::RunContext {
            wheel_speed_limit: self.actuator.and_then(|a| a.wheel_speed_limit()),
            control_period: match self.integrator {
                Integrator::Rk4 => Some(self.control_period.unwrap_or(self.step)),
                Integrator::DormandPrince(_) => None,
            },
        }
    }

    /// Number of integration steps per controller sample (1 when `control_period` is `None`).
    /// Only meaningful on validated settings.
    pub(crate) fn steps_per_sample(&self) -> usize {
        self.control_period
            .and_then(|p| control_ratio(p, self.step))
            .unwrap_or(1)
    }
}

/// p / h as a whole number ≥ 1, if it is one (within [`MULTIPLE_TOLERANCE`]).
fn control_ratio(period: f64, step: f64) -> Option<usize> {
    let ratio = period / step;
    let whole = ratio.round();
    if (1.0..=MAX_STEPS).contains(&whole) && (ratio - whole).abs() <= MULTIPLE_TOLERANCE * whole {
        Some(whole as usize)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected_field(settings: SimulationSettings) -> &'static str {
        match settings.validate() {
            Err(SimError::InvalidSetting { name, .. }) => name,
            other => panic!("expected InvalidSetting, got {other:?}"),
        }
    }

    #[test]
    fn paper_settings_are_valid() {
        assert!(SimulationSettings::paper_circle().validate().is_ok());
    }

    #[test]
    fn each_bad_value_is_named() {
        let ok = SimulationSettings::paper_circle();
        let cases: [(SimulationSettings, &str); 13] = [
            (
                SimulationSettings {
                    duration: 0.0,
                    ..ok
                },
                "duration",
            ),
            (
                SimulationSettings {
                    duration: -1.0,
                    ..ok
                },
                "duration",
            ),
            (
                SimulationSettings {
                    duration: f64::NAN,
                    ..ok
                },
                "duration",
            ),
            (
                SimulationSettings {
                    duration: f64::INFINITY,
                    ..ok
                },
                "duration",
            ),
            (SimulationSettings { step: 0.0, ..ok }, "step"),
            (SimulationSettings { step: -1e-3, ..ok }, "step"),
            (
                SimulationSettings {
                    step: f64::NAN,
                    ..ok
                },
                "step",
            ),
            (SimulationSettings { step: 20.0, ..ok }, "step"),
            (SimulationSettings { step: 1e-12, ..ok }, "step"),
            (
                SimulationSettings {
                    control_period: Some(0.0015),
                    ..ok
                },
                "control_period",
            ),
            (
                SimulationSettings {
                    control_period: Some(0.0005),
                    ..ok
                },
                "control_period",
            ),
            (
                SimulationSettings {
                    actuator: Some(ActuatorLimits::clamp(0.0)),
                    ..ok
                },
                "max_torque",
            ),
            (
                SimulationSettings {
                    settling_time: 100.0,
                    ..ok
                },
                "settling_time",
            ),
        ];
        for (settings, field) in cases {
            assert_eq!(rejected_field(settings), field, "{settings:?}");
        }
        assert_eq!(
            rejected_field(SimulationSettings {
                control_period: Some(f64::NAN),
                ..ok
            }),
            "control_period"
        );
        assert_eq!(
            rejected_field(SimulationSettings {
                actuator: Some(ActuatorLimits::clamp(f64::INFINITY)),
                ..ok
            }),
            "max_torque"
        );
        assert_eq!(
            rejected_field(SimulationSettings {
                settling_time: -0.1,
                ..ok
            }),
            "settling_time"
        );
    }

    #[test]
    fn decimal_multiples_are_accepted() {
        // 0.003 / 0.001 = 2.9999999999999996 in binary floating point.
        let settings = SimulationSettings {
            control_period: Some(0.003),
            ..SimulationSettings::paper_circle()
        };
        assert!(settings.validate().is_ok());
        assert_eq!(settings.steps_per_sample(), 3);
        let every_step = SimulationSettings {
            control_period: Some(0.001),
            ..SimulationSettings::paper_circle()
        };
        assert_eq!(every_step.steps_per_sample(), 1);
        assert_eq!(SimulationSettings::paper_circle().steps_per_sample(), 1);
    }
}
