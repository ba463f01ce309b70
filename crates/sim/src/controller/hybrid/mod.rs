//! The paper's hybrid controller (figure 2): a kinematic outer loop that turns the pose error
//! into wheel-speed references, an LQR inner loop on the four wheel speeds
//! (U = −KX + VY_d, equations 22, 26, 28), and an optional dynamic-model feed-forward.

mod design;
mod settings;

pub use design::wheel_space_design_model;
pub use settings::{HybridLqrSettings, LqrDesign};

use mecanum_model::Robot;
use mecanum_trajectories::Reference;
use nalgebra::{Matrix4, Vector4};

use crate::control_step::ControlStep;
use crate::controller::{Controller, FixedGainLqr, Gains, RunContext};
use crate::error::SimError;
use crate::state::PlantState;

/// The hybrid kinematic/LQR controller.
///
/// At each sample, from the measured state (q, q̇), the measured wheel speeds φ̇ and the
/// reference (q_d, q̇_d, q̈_d):
/// 1. outer loop: e = q_d − q (θ wrapped, equation 34), q̇_cmd = q̇_d + K_p e, and the wheel-speed
///    reference φ̇_ref = J R(θ) q̇_cmd (equation 3);
/// 2. inner loop: τ = −K φ̇ + V φ̇_ref (equation 28 with X = φ̇, Y_d = φ̇_ref, C = I);
/// 3. feed-forward (if enabled): τ += τ_ff, the model's minimum-norm inverse dynamics for
///    q̈_cmd = q̈_d + K_p (q̇_d − q̇) (the derivative of q̇_cmd), friction included.
///
/// K and V are designed once ([`HybridLqr::design`]) on the wheel-space model
/// ([`wheel_space_design_model`]); [`Controller::torques`] uses only fixed-size arithmetic and
/// does not allocate.
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::{Controller, HybridLqr, HybridLqrSettings, PlantState};
/// use mecanum_trajectories::{Circle, Trajectory};
///
/// let robot = Robot::paper();
/// let settings = HybridLqrSettings { feedforward: true, ..HybridLqrSettings::paper() };
/// let mut controller = HybridLqr::design(&robot, &settings)?;
/// // On the reference, at the reference speed, only the feed-forward acts.
/// let reference = Circle::paper().reference(0.0);
/// let state = PlantState::new(reference.pose, reference.velocity);
/// let wheel_speeds = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
/// let tau = controller.torques(0.0, &state, &wheel_speeds, &reference);
/// let ff = robot.inverse_dynamics(&state.q, &state.q_dot, &reference.acceleration);
/// assert!((tau - ff).norm() < 1e-9);
/// # Ok::<(), mecanum_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct HybridLqr {
    /// The control step (the design model, used by the outer loop and the feed-forward, K, V,
    /// K_p, the feed-forward flag) and the design's sample period.
    fixed: FixedGainLqr,
    settings: HybridLqrSettings,
    p: Matrix4<f64>,
    riccati_residual: f64,
    slowest_closed_loop_rate: f64,
}

impl HybridLqr {
    /// Designs the controller on `design_model`, which may differ from the simulated plant
    /// (to study model mismatch): K from the Riccati equation of the wheel-space model, V from
    /// equation 28 (both through `mecanum_lqr`), and the feed-forward on the same model.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] for invalid `settings`; [`SimError::Design`] if the Riccati
    /// solve or the steady-state gain fails (for example Q with a zero entry: with A = 0 the
    /// undamped wheel speed it leaves unweighted is not detectable).
    pub fn design(design_model: &Robot, settings: &HybridLqrSettings) -> Result<Self, SimError> {
        settings.validate()?;
        let gains = design::design_gains(design_model, settings)?;
        let sample_period = match settings.design {
            LqrDesign::Continuous => None,
            LqrDesign::Discrete { period } => Some(period),
        };
        Ok(Self {
            fixed: FixedGainLqr::from_step(
                ControlStep::new(
                    design_model.clone(),
                    gains.k,
                    gains.v,
                    settings.kinematic_gain.into(),
                    settings.feedforward,
                ),
                sample_period,
            ),
            settings: *settings,
            p: gains.p,
            riccati_residual: gains.residual,
            slowest_closed_loop_rate: gains.slowest_closed_loop_rate,
        })
    }

    /// K (4×4, N m s/rad): the state-feedback gain of equation 26 (continuous design) or of the
    /// discrete Riccati equation.
    pub fn gain(&self) -> &Matrix4<f64> {
        self.fixed.gain()
    }

    /// V (4×4, N m s/rad): the steady-state gain of equation 28. With A = 0 it equals K (see
    /// `docs/controller.md`); it is computed by `mecanum_lqr` all the same.
    pub fn steady_state_gain(&self) -> &Matrix4<f64> {
        self.fixed.steady_state_gain()
    }

    /// The control step (what [`FixedGainLqr`](crate::FixedGainLqr) rebuilds from stored
    /// gains, and what a `no_std` build runs).
    pub fn control_step(&self) -> &ControlStep {
        self.fixed.control_step()
    }

    /// P, the stabilizing solution of the Riccati equation (27, or its discrete counterpart).
    pub fn riccati_solution(&self) -> &Matrix4<f64> {
        &self.p
    }

    /// The relative residual of P reported by `mecanum_lqr`.
    pub fn riccati_residual(&self) -> f64 {
        self.riccati_residual
    }

    /// The slowest decay rate of the inner loop's design closed loop A − BK, 1/s: min −Re λ
    /// (continuous) or min −ln|λ| / T (discrete).
    pub fn slowest_closed_loop_rate(&self) -> f64 {
        self.slowest_closed_loop_rate
    }

    /// The settings the controller was designed with.
    pub fn settings(&self) -> &HybridLqrSettings {
        &self.settings
    }
}

/// The gains of a design (the hybrid controller's side of [`Gains`]: the stored form lives with
/// [`FixedGainLqr`], which does not depend on the design).
impl Gains {
    /// Designs the hybrid controller on `design_model` ([`HybridLqr::design`]) and keeps its
    /// gains.
    ///
    /// # Errors
    /// As [`HybridLqr::design`].
    pub fn design(design_model: &Robot, settings: &HybridLqrSettings) -> Result<Self, SimError> {
        let controller = HybridLqr::design(design_model, settings)?;
        Ok(Self::of(design_model, &controller))
    }

    /// The gains of `controller`, which must have been designed on `design_model`.
    pub fn of(design_model: &Robot, controller: &HybridLqr) -> Self {
        let settings = controller.settings();
        let rows = |m: &Matrix4<f64>| -> [[f64; 4]; 4] {
            core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
        };
        Self {
            k: rows(controller.gain()),
            v: rows(controller.steady_state_gain()),
            kinematic_gain: settings.kinematic_gain,
            feedforward: settings.feedforward,
            design_model: *design_model.params(),
            sample_period: match settings.design {
                LqrDesign::Continuous => None,
                LqrDesign::Discrete { period } => Some(period),
            },
        }
    }
}

/// The designed controller's control step is the [`FixedGainLqr`] of its gains: one
/// implementation of the trait for both.
impl Controller for HybridLqr {
    #[inline]
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        self.fixed.torques(t, state, wheel_speeds, reference)
    }

    #[inline]
    fn torques_with_heading(
        &mut self,
        t: f64,
        state: &PlantState,
        heading: (f64, f64),
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        self.fixed
            .torques_with_heading(t, state, heading, wheel_speeds, reference)
    }

    /// The period of a [`LqrDesign::Discrete`] design, `None` for the continuous one.
    fn design_sample_period(&self) -> Option<f64> {
        self.fixed.design_sample_period()
    }

    /// Its torques are its [`FixedGainLqr`]'s, i.e. the step's.
    fn as_control_step(&self) -> Option<&ControlStep> {
        self.fixed.as_control_step()
    }

    fn reset(&mut self, run: &RunContext) {
        self.fixed.reset(run);
    }
}
