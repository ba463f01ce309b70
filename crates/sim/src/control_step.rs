//! The hybrid controller's control step as plain arithmetic on fixed-size values: what a robot
//! runs every sample period once the gains are known. It needs neither the standard library,
//! nor a Riccati solver, nor a trajectory type, so it builds `no_std` (`cargo build -p
//! mecanum-sim --no-default-features`); [`HybridLqr`](crate::HybridLqr) and
//! [`FixedGainLqr`](crate::FixedGainLqr) both call it, so their torques are the same bits.

use mecanum_model::Robot;
use nalgebra::{Matrix4, Vector3, Vector4};

use crate::angle::pose_error;
use crate::desaturate::WheelSpeedLimit;

/// The data of the hybrid control step (equation 28 inside the kinematic outer loop): the
/// design model (its kinematics map pose-rate commands to wheel speeds, its inverse dynamics
/// give the optional feed-forward), K, V, K_p and the feed-forward flag.
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::ControlStep;
/// use nalgebra::{Matrix4, Vector3, Vector4};
///
/// let step = ControlStep::new(Robot::paper(), Matrix4::identity(), Matrix4::identity(), Vector3::repeat(5.0), false);
/// // On the reference, at its speed, with the wheels at the matching speeds: no torque.
/// let (q, q_dot) = (Vector3::new(1.0, 0.0, 1.0), Vector3::new(0.1, 0.0, 0.0));
/// let phi_dot = step.model().wheel_speeds_from_global(q.z, &q_dot);
/// let tau = step.torques(&q, &q_dot, q.z.sin_cos(), &phi_dot, (&q, &q_dot, &Vector3::zeros()));
/// assert!(tau.norm() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct ControlStep {
    model: Robot,
    kinematic_gain: Vector3<f64>,
    k: Matrix4<f64>,
    v: Matrix4<f64>,
    feedforward: bool,
    wheel_speed_limit: Option<WheelSpeedLimit>,
}

impl ControlStep {
    /// The step with gains K and V (N m s/rad), K_p (1/s per axis x, y, θ) and the
    /// feed-forward on or off, on the design model `model`.
    pub fn new(
        model: Robot,
        k: Matrix4<f64>,
        v: Matrix4<f64>,
        kinematic_gain: Vector3<f64>,
        feedforward: bool,
    ) -> Self {
        Self {
            model,
            kinematic_gain,
            k,
            v,
            feedforward,
            wheel_speed_limit: None,
        }
    }

    /// Limits the kinematic loop's wheel-speed command φ̇_ref to the motors' largest speed
    /// (`None`, the default, leaves it unlimited). The limit is the actuators', not a design
    /// choice: it is not part of the stored gains. The feed-forward, when on, still follows
    /// the unlimited reference; the actuators' speed wall keeps it from driving a wheel on.
    pub fn set_wheel_speed_limit(&mut self, limit: Option<WheelSpeedLimit>) {
        self.wheel_speed_limit = limit;
    }

    /// The limit of the wheel-speed command, if any.
    pub fn wheel_speed_limit(&self) -> Option<WheelSpeedLimit> {
        self.wheel_speed_limit
    }

    /// The design model.
    pub fn model(&self) -> &Robot {
        &self.model
    }

    /// K, N m s/rad.
    pub fn gain(&self) -> &Matrix4<f64> {
        &self.k
    }

    /// V, N m s/rad.
    pub fn steady_state_gain(&self) -> &Matrix4<f64> {
        &self.v
    }

    /// K_p, 1/s.
    pub fn kinematic_gain(&self) -> &Vector3<f64> {
        &self.kinematic_gain
    }

    /// Whether the dynamic-model feed-forward is added.
    pub fn feedforward(&self) -> bool {
        self.feedforward
    }

    /// Four wheel torques (N m, wheel order FL, FR, RL, RR) from the measured pose `q` and
    /// global velocity `q_dot`, (sin θ, cos θ) of the measured heading, the measured wheel
    /// speeds (rad/s) and the reference (pose, velocity, acceleration):
    /// e = q_d − q (θ wrapped), q̇_cmd = q̇_d + K_p e, φ̇_ref = J R(θ) q̇_cmd (desaturated by
    /// the wheel-speed limit, if one is set), τ = V φ̇_ref − K φ̇, plus, with the feed-forward, the design model's inverse dynamics
    /// for q̈_cmd = q̈_d + K_p (q̇_d − q̇). No allocation.
    #[inline]
    pub fn torques(
        &self,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        heading: (f64, f64),
        wheel_speeds: &Vector4<f64>,
        (pose_d, velocity_d, acceleration_d): (&Vector3<f64>, &Vector3<f64>, &Vector3<f64>),
    ) -> Vector4<f64> {
        // Outer loop: e (equation 34, θ wrapped), q̇_cmd = q̇_d + K_p e, φ̇_ref = J R(θ) q̇_cmd (eq. 3).
        let e = pose_error(pose_d, q);
        let q_dot_cmd = velocity_d + self.kinematic_gain.component_mul(&e);
        let mut wheel_speed_ref = self
            .model
            .wheel_speeds_from_global_with_heading(heading, &q_dot_cmd);
        if let Some(limit) = &self.wheel_speed_limit {
            // The motors cannot follow a faster command: track the one they can.
            wheel_speed_ref = limit.apply(&wheel_speed_ref);
        }
        // Inner loop: U = −K X + V Y_d (equation 28).
        let mut tau = self.v * wheel_speed_ref - self.k * wheel_speeds;
        if self.feedforward {
            let q_ddot_cmd =
                acceleration_d + self.kinematic_gain.component_mul(&(velocity_d - q_dot));
            tau += self
                .model
                .inverse_dynamics_with_heading(heading, q_dot, &q_ddot_cmd);
        }
        tau
    }
}
