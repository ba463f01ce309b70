//! The hybrid controller's control step from stored gains: no Riccati solve, no scenario.
//!
//! [`Gains`] is everything [`HybridLqr`](crate::HybridLqr)'s [`Controller::torques`] uses — K, V, the kinematic
//! gain K_p, the feed-forward flag, the design model's [`RobotParams`] (the outer loop needs
//! its r and L = a + b, the feed-forward all of it) and the design's sample period — as a plain
//! struct of arrays. [`FixedGainLqr::from_gains`] turns it back into a controller whose torques
//! equal [`HybridLqr`](crate::HybridLqr)'s bit for bit: the same operations on the same numbers in the same order.
//!
//! With the `serde` feature `Gains` is `Serialize + Deserialize`; `mecanum design` writes it
//! (with metadata) as `gains.json`, see `docs/embedding.md`.

use mecanum_model::{Robot, RobotParams};
use mecanum_trajectories::Reference;
use nalgebra::{Matrix4, Vector4};

use crate::control_step::ControlStep;
use crate::controller::{Controller, RunContext};
use crate::error::SimError;
use crate::state::PlantState;

/// The data of the hybrid controller's control step, as designed by [`HybridLqr::design`](crate::HybridLqr::design).
///
/// Matrices are lists of rows; wheel-indexed entries are in the paper's order (FL, FR, RL, RR).
/// Units: `k` and `v` N m s/rad, `kinematic_gain` 1/s, `sample_period` s, `design_model` SI.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Gains {
    /// K, the inner loop's state-feedback gain (rows: torques, columns: wheel speeds).
    pub k: [[f64; 4]; 4],
    /// V, the steady-state gain of equation 28 (rows: torques, columns: wheel-speed references).
    pub v: [[f64; 4]; 4],
    /// K_p of the outer loop, per axis (x, y, θ), 1/s.
    pub kinematic_gain: [f64; 3],
    /// Whether the dynamic-model feed-forward is added.
    pub feedforward: bool,
    /// The design model's parameters: the outer loop uses its wheel radius and a + b, the
    /// feed-forward its whole inverse dynamics.
    pub design_model: RobotParams,
    /// The period of a discrete design (s), `None` for a continuous one.
    pub sample_period: Option<f64>,
}

/// Names of the entries of K and V, for [`SimError::InvalidSetting`].
const K_NAMES: [[&str; 4]; 4] = [
    ["k[0][0]", "k[0][1]", "k[0][2]", "k[0][3]"],
    ["k[1][0]", "k[1][1]", "k[1][2]", "k[1][3]"],
    ["k[2][0]", "k[2][1]", "k[2][2]", "k[2][3]"],
    ["k[3][0]", "k[3][1]", "k[3][2]", "k[3][3]"],
];
const V_NAMES: [[&str; 4]; 4] = [
    ["v[0][0]", "v[0][1]", "v[0][2]", "v[0][3]"],
    ["v[1][0]", "v[1][1]", "v[1][2]", "v[1][3]"],
    ["v[2][0]", "v[2][1]", "v[2][2]", "v[2][3]"],
    ["v[3][0]", "v[3][1]", "v[3][2]", "v[3][3]"],
];
const KP_NAMES: [&str; 3] = [
    "kinematic_gain[0]",
    "kinematic_gain[1]",
    "kinematic_gain[2]",
];

impl Gains {
    /// Checks that every entry is finite, K_p ≥ 0, the sample period (if any) > 0; the design
    /// model is checked by [`Robot::new`] in [`FixedGainLqr::from_gains`].
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] naming the first offending entry (`k[1][2]`, `v[0][0]`,
    /// `kinematic_gain[2]`, `sample_period`).
    pub fn validate(&self) -> Result<(), SimError> {
        for (matrix, names) in [(&self.k, &K_NAMES), (&self.v, &V_NAMES)] {
            for (row, row_names) in matrix.iter().zip(names) {
                for (&value, &name) in row.iter().zip(row_names) {
                    if !value.is_finite() {
                        return Err(SimError::InvalidSetting {
                            name,
                            value,
                            expected: "a finite gain, N m s/rad",
                        });
                    }
                }
            }
        }
        for (&value, &name) in self.kinematic_gain.iter().zip(&KP_NAMES) {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SimError::InvalidSetting {
                    name,
                    value,
                    expected: "a finite kinematic gain >= 0 1/s",
                });
            }
        }
        if let Some(period) = self.sample_period
            && !(period.is_finite() && period > 0.0)
        {
            return Err(SimError::InvalidSetting {
                name: "sample_period",
                value: period,
                expected: "a finite sample period > 0 s (or none, for a continuous design)",
            });
        }
        Ok(())
    }
}

/// The hybrid controller's control step with fixed, stored gains: [`HybridLqr`](crate::HybridLqr) without the
/// design. Its [`Controller::torques`] is the same computation as [`HybridLqr`](crate::HybridLqr)'s, so that for
/// the same [`Gains`] the two return identical torques (bit for bit).
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::{Controller, FixedGainLqr, Gains, HybridLqr, HybridLqrSettings, PlantState};
/// use mecanum_trajectories::{Circle, Trajectory};
/// use nalgebra::{Vector3, Vector4};
///
/// let robot = Robot::paper();
/// let settings = HybridLqrSettings { feedforward: true, ..HybridLqrSettings::paper() };
/// let mut designed = HybridLqr::design(&robot, &settings)?;
/// let mut fixed = FixedGainLqr::from_gains(&Gains::of(&robot, &designed))?;
/// let reference = Circle::paper().reference(0.3);
/// let state = PlantState::new(Vector3::new(1.0, 0.1, 1.6), Vector3::new(0.0, 0.3, 0.4));
/// let phi_dot = Vector4::new(1.0, 2.0, 3.0, 4.0);
/// assert_eq!(
///     fixed.torques(0.3, &state, &phi_dot, &reference),
///     designed.torques(0.3, &state, &phi_dot, &reference),
/// );
/// # Ok::<(), mecanum_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct FixedGainLqr {
    step: ControlStep,
    sample_period: Option<f64>,
}

impl FixedGainLqr {
    /// The controller of `gains` ([`Gains::validate`], then the design model through
    /// [`Robot::new`]).
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] for a non-finite gain or a bad period,
    /// [`SimError::Model`] for invalid design-model parameters.
    pub fn from_gains(gains: &Gains) -> Result<Self, SimError> {
        gains.validate()?;
        let model = Robot::new(gains.design_model)?;
        let matrix = |rows: &[[f64; 4]; 4]| Matrix4::from_fn(|i, j| rows[i][j]);
        Ok(Self {
            step: ControlStep::new(
                model,
                matrix(&gains.k),
                matrix(&gains.v),
                gains.kinematic_gain.into(),
                gains.feedforward,
            ),
            sample_period: gains.sample_period,
        })
    }

    /// The controller of an already built step (how [`HybridLqr`](crate::HybridLqr) holds its design).
    pub(crate) fn from_step(step: ControlStep, sample_period: Option<f64>) -> Self {
        Self {
            step,
            sample_period,
        }
    }

    /// The design model (its kinematics map pose-rate commands to wheel speeds).
    pub fn model(&self) -> &Robot {
        self.step.model()
    }

    /// K, N m s/rad.
    pub fn gain(&self) -> &Matrix4<f64> {
        self.step.gain()
    }

    /// V, N m s/rad.
    pub fn steady_state_gain(&self) -> &Matrix4<f64> {
        self.step.steady_state_gain()
    }

    /// The control step itself (`no_std`-capable).
    pub fn control_step(&self) -> &ControlStep {
        &self.step
    }
}

impl Controller for FixedGainLqr {
    /// The hybrid control step of [`HybridLqr`](crate::HybridLqr): the same [`ControlStep`].
    #[inline]
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        self.torques_with_heading(t, state, state.q.z.sin_cos(), wheel_speeds, reference)
    }

    #[inline]
    fn torques_with_heading(
        &mut self,
        _t: f64,
        state: &PlantState,
        heading: (f64, f64),
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        self.step.torques(
            &state.q,
            &state.q_dot,
            heading,
            wheel_speeds,
            (
                &reference.pose,
                &reference.velocity,
                &reference.acceleration,
            ),
        )
    }

    fn design_sample_period(&self) -> Option<f64> {
        self.sample_period
    }

    /// Its torques are the step's.
    fn as_control_step(&self) -> Option<&ControlStep> {
        Some(&self.step)
    }

    /// No internal state to clear; sets the control step's wheel-speed limit
    /// ([`ControlStep::set_wheel_speed_limit`]) to the run's.
    fn reset(&mut self, run: &RunContext) {
        self.step.set_wheel_speed_limit(run.wheel_speed_limit);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use mecanum_model::ModelVariant;
    use nalgebra::Vector3;

    use crate::controller::{HybridLqr, HybridLqrSettings, LqrDesign};

    /// A small deterministic generator (splitmix64), uniform in [−1, 1).
    struct Uniform(u64);
    impl Uniform {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
        fn vector3(&mut self, scale: f64) -> Vector3<f64> {
            Vector3::from_fn(|_, _| scale * self.next())
        }
    }

    fn check_bit_for_bit(robot: &Robot, settings: &HybridLqrSettings) {
        let mut designed = HybridLqr::design(robot, settings).unwrap();
        let gains = Gains::of(robot, &designed);
        let mut fixed = FixedGainLqr::from_gains(&gains).unwrap();
        assert_eq!(
            fixed.design_sample_period(),
            designed.design_sample_period()
        );
        let mut rng = Uniform(7);
        for i in 0..1000 {
            let state = PlantState::new(rng.vector3(3.0), rng.vector3(1.0));
            let reference = Reference {
                pose: rng.vector3(3.0),
                velocity: rng.vector3(1.0),
                acceleration: rng.vector3(1.0),
            };
            let phi_dot = Vector4::from_fn(|_, _| 20.0 * rng.next());
            let t = f64::from(i) * 1e-3;
            let a = fixed.torques(t, &state, &phi_dot, &reference);
            let b = designed.torques(t, &state, &phi_dot, &reference);
            for w in 0..4 {
                assert_eq!(a[w].to_bits(), b[w].to_bits(), "sample {i}, wheel {w}");
            }
        }
    }

    #[test]
    fn torques_equal_hybrid_lqr_bit_for_bit() {
        let paper = HybridLqrSettings::paper();
        let with_ff = HybridLqrSettings {
            feedforward: true,
            ..paper
        };
        let discrete = HybridLqrSettings {
            design: LqrDesign::Discrete { period: 0.01 },
            ..with_ff
        };
        let robot = Robot::paper();
        check_bit_for_bit(&robot, &paper);
        check_bit_for_bit(&robot, &with_ff);
        check_bit_for_bit(&robot, &discrete);
        let other = Robot::new(RobotParams {
            wheel_mass: 0.3,
            variant: ModelVariant::PaperLagrangian,
            ..RobotParams::paper()
        })
        .unwrap();
        check_bit_for_bit(&other, &with_ff);
    }

    /// The feed-forward flag and the design model matter: a test that could not fail would
    /// pass with them ignored.
    #[test]
    fn feedforward_and_model_change_the_torques() {
        let robot = Robot::paper();
        let with_ff = Gains::design(
            &robot,
            &HybridLqrSettings {
                feedforward: true,
                ..HybridLqrSettings::paper()
            },
        )
        .unwrap();
        let without = Gains {
            feedforward: false,
            ..with_ff
        };
        let state = PlantState::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.3, 0.1, 0.2));
        let reference = Reference {
            pose: Vector3::zeros(),
            velocity: Vector3::new(0.2, 0.0, 0.1),
            acceleration: Vector3::new(0.1, 0.0, 0.0),
        };
        let phi = Vector4::new(1.0, 0.0, -1.0, 0.5);
        let tau = |g: &Gains| {
            FixedGainLqr::from_gains(g)
                .unwrap()
                .torques(0.0, &state, &phi, &reference)
        };
        assert_ne!(tau(&with_ff), tau(&without));
        let heavier = Gains {
            design_model: RobotParams {
                platform_mass: 9.0,
                ..with_ff.design_model
            },
            ..with_ff
        };
        assert_ne!(tau(&with_ff), tau(&heavier));
    }

    #[test]
    fn bad_gains_are_named() {
        let good = Gains::design(&Robot::paper(), &HybridLqrSettings::paper()).unwrap();
        let name = |g: Gains| match FixedGainLqr::from_gains(&g) {
            Err(SimError::InvalidSetting { name, .. }) => name.to_owned(),
            Err(SimError::Model(e)) => e.to_string(),
            other => panic!("expected an error, got {other:?}"),
        };
        let mut g = good;
        g.k[1][2] = f64::NAN;
        assert_eq!(name(g), "k[1][2]");
        let mut g = good;
        g.v[3][0] = f64::INFINITY;
        assert_eq!(name(g), "v[3][0]");
        let mut g = good;
        g.kinematic_gain[2] = -1.0;
        assert_eq!(name(g), "kinematic_gain[2]");
        let g = Gains {
            sample_period: Some(0.0),
            ..good
        };
        assert_eq!(name(g), "sample_period");
        let mut g = good;
        g.design_model.wheel_radius = 0.0;
        assert!(name(g).contains("wheel_radius"));
    }
}
