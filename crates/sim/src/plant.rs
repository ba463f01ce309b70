//! A plant you can step: the robot's forward dynamics (equation 11) advanced one RK4 step per
//! call, with the actuator limits applied, and the wheel angles integrated beside it.
//!
//! [`crate::simulate`]'s RK4 path runs on this type, so a user's own loop that calls
//! [`Plant::step`] drives the same plant, bit for bit, as `simulate` does.

use mecanum_model::{BodyMotion, Robot};
use nalgebra::{Vector3, Vector4};

use crate::actuator::ActuatorLimits;
use crate::divergence::{At, check_state};
use crate::error::SimError;
use crate::state::PlantState;

/// Wheel torques as the actuators apply them: the command after [`ActuatorLimits`], at the wheel
/// speeds of the moment it was applied. Only a [`Plant`] makes them, so a step cannot bypass
/// its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedTorques {
    torques: Vector4<f64>,
    saturated: [bool; 4],
}

impl AppliedTorques {
    /// The applied torques, N m, wheel order FL, FR, RL, RR.
    pub fn torques(&self) -> &Vector4<f64> {
        &self.torques
    }

    /// For each wheel, whether its command was saturated (see
    /// [`ActuatorLimits::apply_with_saturation`]); all false without limits.
    pub fn saturated(&self) -> [bool; 4] {
        self.saturated
    }
}

/// The simulated robot as a value you step: its state, its actuator limits and the time it has
/// been stepped for.
///
/// [`Plant::step`] applies the limits to the commanded torques at the present wheel speeds (as a
/// motor driver does when it receives a command) and makes one RK4 step of length `dt` under
/// them. A zero-order hold over several integration steps is [`Plant::apply_limits`] once, then
/// [`Plant::step_held`] for each step: this is what [`crate::simulate`] does between control
/// instants.
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::{ActuatorLimits, Plant, PlantState};
/// use nalgebra::{Vector3, Vector4};
///
/// let mut plant = Plant::new(Robot::paper(), PlantState::at_rest(Vector3::zeros()))?
///     .with_actuator_limits(ActuatorLimits::clamp(1.5))?;
/// // 0.1 s of equal forward torque on every wheel: the robot drives straight ahead.
/// for _ in 0..100 {
///     let applied = plant.step(&Vector4::repeat(2.0), 1e-3)?;
///     assert_eq!(applied.torques(), &Vector4::repeat(1.5)); // clamped to ±1.5 N m
/// }
/// assert!(plant.state().q_dot.x > 0.0);
/// // The wheels turned forward; what the encoders would count.
/// assert!(plant.wheel_angles().iter().all(|angle| *angle > 0.0));
/// assert_eq!(plant.steps(), 100);
/// # Ok::<(), mecanum_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Plant {
    robot: Robot,
    limits: Option<ActuatorLimits>,
    state: PlantState,
    /// sin θ and cos θ of `state`, and its body motion (ν and φ̇): evaluated once per state, for
    /// the measurement, the limits and the first RK4 stage.
    heading: (f64, f64),
    motion: BodyMotion,
    steps: usize,
    time: f64,
}

impl Plant {
    /// The plant of `robot` at `initial`, without actuator limits, at time 0.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] naming the first non-finite component of `initial`
    /// (`initial.x`, …, `initial.phi_4`).
    pub fn new(robot: Robot, initial: PlantState) -> Result<Self, SimError> {
        validate_initial(&initial)?;
        let heading = initial.q.z.sin_cos();
        let motion = robot.body_motion(heading, &initial.q_dot);
        Ok(Self {
            robot,
            limits: None,
            state: initial,
            heading,
            motion,
            steps: 0,
            time: 0.0,
        })
    }

    /// The same plant with actuator limits.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] from [`ActuatorLimits::validate`].
    pub fn with_actuator_limits(mut self, limits: ActuatorLimits) -> Result<Self, SimError> {
        limits.validate()?;
        self.limits = Some(limits);
        Ok(self)
    }

    /// The same plant with `limits` that the caller has validated (the simulation settings'
    /// own validation covers them).
    pub(crate) fn with_validated_limits(mut self, limits: Option<ActuatorLimits>) -> Self {
        self.limits = limits;
        self
    }

    /// The robot whose dynamics this plant integrates.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The actuator limits, if any.
    pub fn actuator_limits(&self) -> Option<&ActuatorLimits> {
        self.limits.as_ref()
    }

    /// The true state: pose, global velocity and wheel angles.
    #[inline]
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// The wheel angles φ (rad, FL, FR, RL, RR, positive driving forward): what the encoders
    /// count.
    pub fn wheel_angles(&self) -> &Vector4<f64> {
        &self.state.phi
    }

    /// The wheel speeds φ̇ = J R(θ) q̇ of the present state, rad/s.
    #[inline]
    pub fn wheel_speeds(&self) -> Vector4<f64> {
        self.motion.wheel_speeds()
    }

    /// sin θ and cos θ of the present heading.
    #[inline]
    pub(crate) fn heading_sin_cos(&self) -> (f64, f64) {
        self.heading
    }

    /// The number of steps taken since [`Plant::new`] or the last [`Plant::set_state`].
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The sum of the step lengths since [`Plant::new`] or the last [`Plant::set_state`], s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Puts the plant in `state`, with its step count and time back at 0.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] as [`Plant::new`].
    pub fn set_state(&mut self, state: PlantState) -> Result<(), SimError> {
        validate_initial(&state)?;
        self.enter(state);
        self.steps = 0;
        self.time = 0.0;
        Ok(())
    }

    /// The torques the actuators apply for the commanded `torques` (N m) at the present wheel
    /// speeds: [`ActuatorLimits::apply_with_saturation`], or the command itself without limits.
    #[inline]
    pub fn apply_limits(&self, torques: &Vector4<f64>) -> AppliedTorques {
        let (torques, saturated) = match &self.limits {
            Some(limits) => limits.apply_with_saturation(torques, &self.motion.wheel_speeds()),
            None => (*torques, [false; 4]),
        };
        AppliedTorques { torques, saturated }
    }

    /// One RK4 step of length `dt` (s) under the commanded `torques` (N m), after the actuator
    /// limits; returns the torques applied.
    ///
    /// # Errors
    /// - [`SimError::InvalidSetting`] named `dt` unless 0 < `dt` < ∞, and named `torques`
    ///   for a non-finite command (the state is then unchanged);
    /// - [`SimError::Diverged`] when the new state is not finite or a speed exceeds
    ///   [`crate::divergence::MAX_SPEED`] (reported at [`Plant::time`] + `dt` and step
    ///   [`Plant::steps`] + 1; the plant then keeps that state).
    pub fn step(&mut self, torques: &Vector4<f64>, dt: f64) -> Result<AppliedTorques, SimError> {
        if let Some(value) = torques.iter().copied().find(|tau| !tau.is_finite()) {
            return Err(SimError::InvalidSetting {
                name: "torques",
                value,
                expected: "finite wheel torques",
            });
        }
        let applied = self.apply_limits(torques);
        self.step_held(&applied, dt)?;
        Ok(applied)
    }

    /// One RK4 step of length `dt` (s) under torques already applied (held from an earlier
    /// [`Plant::apply_limits`]).
    ///
    /// # Errors
    /// As [`Plant::step`].
    pub fn step_held(&mut self, applied: &AppliedTorques, dt: f64) -> Result<(), SimError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SimError::InvalidSetting {
                name: "dt",
                value: dt,
                expected: "a step length 0 < dt < inf, in seconds",
            });
        }
        let (steps, time) = (self.steps + 1, self.time + dt);
        self.steps = steps;
        self.time = time;
        self.advance(applied, dt, || At { time, step: steps })
    }

    /// The step itself, for a validated `dt`, without the step count and time (`simulate` keeps
    /// its own time grid); `at` names the new state's time and row in a divergence report.
    #[inline(always)]
    pub(crate) fn advance(
        &mut self,
        applied: &AppliedTorques,
        dt: f64,
        at: impl FnOnce() -> At,
    ) -> Result<(), SimError> {
        let next = rk4_step(
            &self.robot,
            &self.state,
            (self.heading, &self.motion),
            &applied.torques,
            dt,
        );
        self.enter(next);
        check_state(&self.state, at)
    }

    /// Makes `state` the present state, with its heading and body motion.
    #[inline(always)]
    fn enter(&mut self, state: PlantState) {
        self.state = state;
        self.heading = state.q.z.sin_cos();
        self.motion = self.robot.body_motion(self.heading, &state.q_dot);
    }
}

/// One RK4 step of the plant under held `torques`: [`crate::rk4_step`] on
/// ẏ = (q̇, forward_dynamics(q, q̇, τ), φ̇), written out so that sin and cos of each stage's
/// heading are evaluated one stage ahead, with `heading = y.q.z.sin_cos()` and
/// `motion = robot.body_motion(heading, &y.q_dot)` for the first stage (the plant holds them).
///
/// The heading of stage s + 1 depends only on the velocity of stage s (θ₂ = θ + h/2 θ̇,
/// θ₃ = θ + h/2 θ̇₂, θ₄ = θ + h θ̇₃ with θ̇_s the stage's own velocity, known before its
/// dynamics), so issuing its sin_cos before the dynamics of stage s takes the libm call off the
/// chain of dependent stages: the processor evaluates both at once. Every value is computed
/// by the same operations as `rk4_step` (`y + h·k` componentwise, the same combination), so
/// the result is bit for bit the generic step's (tests/hot_path_bits.rs checks a lap).
#[inline(always)]
fn rk4_step(
    robot: &Robot,
    y: &PlantState,
    (heading, motion): ((f64, f64), &BodyMotion),
    torques: &Vector4<f64>,
    h: f64,
) -> PlantState {
    // Each stage's ν and φ̇ = J ν, then its dynamics: `forward_dynamics_with_heading` is
    // exactly these two calls, and φ̇ is the wheel angles' rate.
    let f = |heading, q_dot: &Vector3<f64>| {
        let motion = robot.body_motion(heading, q_dot);
        (
            robot.forward_dynamics_of_motion(heading, q_dot, &motion, torques),
            motion.wheel_speeds(),
        )
    };
    let half = 0.5 * h;
    // k₁ = (q̇, a₁, φ̇₁); y₂ = y + h/2 k₁, so θ₂ = θ + h/2 θ̇.
    let k1_q = y.q_dot;
    let k1_phi = motion.wheel_speeds();
    let y2_q = y.q + k1_q * half;
    let heading2 = y2_q.z.sin_cos();
    let k1_q_dot = robot.forward_dynamics_of_motion(heading, &y.q_dot, motion, torques);
    // k₂ = (q̇₂, a₂, φ̇₂) with q̇₂ = q̇ + h/2 a₁; y₃ = y + h/2 k₂.
    let k2_q = y.q_dot + k1_q_dot * half;
    let y3_q = y.q + k2_q * half;
    let heading3 = y3_q.z.sin_cos();
    let (k2_q_dot, k2_phi) = f(heading2, &k2_q);
    // k₃ = (q̇₃, a₃, φ̇₃) with q̇₃ = q̇ + h/2 a₂; y₄ = y + h k₃.
    let k3_q = y.q_dot + k2_q_dot * half;
    let y4_q = y.q + k3_q * h;
    let heading4 = y4_q.z.sin_cos();
    let (k3_q_dot, k3_phi) = f(heading3, &k3_q);
    // k₄ = (q̇₄, a₄, φ̇₄) with q̇₄ = q̇ + h a₃.
    let k4_q = y.q_dot + k3_q_dot * h;
    let (k4_q_dot, k4_phi) = f(heading4, &k4_q);
    let sixth = h / 6.0;
    let third = h / 3.0;
    PlantState {
        q: y.q + k1_q * sixth + k2_q * third + k3_q * third + k4_q * sixth,
        q_dot: y.q_dot + k1_q_dot * sixth + k2_q_dot * third + k3_q_dot * third + k4_q_dot * sixth,
        phi: y.phi + k1_phi * sixth + k2_phi * third + k3_phi * third + k4_phi * sixth,
    }
}

/// The initial state must be finite (a setting, not a divergence).
pub(crate) fn validate_initial(initial: &PlantState) -> Result<(), SimError> {
    const NAMES: [&str; 10] = [
        "initial.x",
        "initial.y",
        "initial.theta",
        "initial.x_dot",
        "initial.y_dot",
        "initial.theta_dot",
        "initial.phi_1",
        "initial.phi_2",
        "initial.phi_3",
        "initial.phi_4",
    ];
    let values = initial
        .q
        .iter()
        .chain(initial.q_dot.iter())
        .chain(initial.phi.iter());
    match NAMES.iter().zip(values).find(|(_, v)| !v.is_finite()) {
        Some((name, value)) => Err(SimError::InvalidSetting {
            name,
            value: *value,
            expected: "a finite initial state",
        }),
        None => Ok(()),
    }
}
