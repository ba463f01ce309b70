//! The hybrid controller's control step as plain arithmetic on fixed-size values: what a robot
//! runs every sample period once the gains are known. It needs neither the standard library,
//! nor a Riccati solver, nor a trajectory type, so it builds `no_std` (`cargo build -p
//! mecanum-sim --no-default-features`); [`HybridLqr`](crate::HybridLqr) and
//! [`FixedGainLqr`](crate::FixedGainLqr) both call it, so their torques are the same bits.
//!
//! Its feedback part, [`FeedbackStep`] (both loops and the wheel-speed limit between them), is
//! generic over the float type: `f64` (what the simulator and the design use) or `f32`, for a
//! microcontroller whose FPU has single precision only ([`ControlStep::to_f32`] converts the
//! gains and the limit once). The feed-forward needs the design model's inverse dynamics, which
//! are `f64`, so it stays in [`ControlStep`]: `to_f32` refuses a step with the feed-forward on
//! ([`FeedforwardNeedsF64`]) rather than drop it.

use core::fmt;

use mecanum_model::Robot;
use nalgebra::{Matrix4, RealField, Vector3, Vector4};

use crate::angle::pose_error;
use crate::desaturate::WheelSpeedLimit;

/// The feedback part of the hybrid control step (equation 28 inside the kinematic outer loop)
/// in the float type `T` (`f64` by default, or `f32`): J (wheel speeds from body velocity, by
/// its two distinct entries 1/r and (a + b)/r), K, V, K_p and the wheel-speed limit of the
/// outer loop's command, if any. In `f64` it is the feedback of [`ControlStep`] bit for bit;
/// in `f32` it is the whole step of gains without feed-forward ([`ControlStep::to_f32`]).
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::ControlStep;
/// use nalgebra::{Matrix4, Vector3, Vector4};
///
/// let step = ControlStep::new(Robot::paper(), Matrix4::identity(), Matrix4::identity(), Vector3::repeat(5.0), false);
/// let single = step.to_f32().expect("no feed-forward");
/// let q = Vector3::new(1.0_f32, 0.0, 1.0);
/// let (pose_d, velocity_d) = (Vector3::new(1.01_f32, 0.0, 1.0), Vector3::zeros());
/// let tau = single.torques(&q, q.z.sin_cos(), &Vector4::zeros(), (&pose_d, &velocity_d));
/// assert!(tau.norm() > 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FeedbackStep<T: RealField + Copy = f64> {
    /// (J₀₀, J₁₂) = (1/r, (a + b)/r).
    wheel_factors: (T, T),
    kinematic_gain: Vector3<T>,
    k: Matrix4<T>,
    v: Matrix4<T>,
    wheel_speed_limit: Option<WheelSpeedLimit<T>>,
}

impl FeedbackStep {
    /// The same feedback in `f32`, each gain (and the limit) rounded once to the nearest `f32`.
    fn to_f32(&self) -> FeedbackStep<f32> {
        let single = |x: f64| x as f32;
        FeedbackStep {
            wheel_factors: (single(self.wheel_factors.0), single(self.wheel_factors.1)),
            kinematic_gain: self.kinematic_gain.map(single),
            k: self.k.map(single),
            v: self.v.map(single),
            wheel_speed_limit: self.wheel_speed_limit.map(|limit| limit.to_f32()),
        }
    }
}

/// Why a [`ControlStep`] has no `f32` form: its gains have the dynamic-model feed-forward on,
/// which is the design model's inverse dynamics in `f64`. Run the `f64` step (most
/// single-precision FPUs emulate `f64` in software, slower but exact), or design the gains
/// without the feed-forward (`feedforward = false`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FeedforwardNeedsF64;

impl fmt::Display for FeedforwardNeedsF64 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "the gains have the feed-forward on, and the feed-forward (the design model's \
             inverse dynamics) runs in f64 only: run the f64 control step, or design the gains \
             with feedforward = false",
        )
    }
}

impl core::error::Error for FeedforwardNeedsF64 {}

impl<T: RealField + Copy> FeedbackStep<T> {
    /// Four wheel torques (N m, wheel order FL, FR, RL, RR) from the measured pose `q`,
    /// (sin θ, cos θ) of the measured heading, the measured wheel speeds (rad/s) and the
    /// reference pose and velocity: e = q_d − q (θ wrapped), q̇_cmd = q̇_d + K_p e,
    /// φ̇_ref = J R(θ) q̇_cmd (desaturated by the wheel-speed limit, if one is set),
    /// τ = V φ̇_ref − K φ̇. No allocation.
    #[inline]
    pub fn torques(
        &self,
        q: &Vector3<T>,
        heading: (T, T),
        wheel_speeds: &Vector4<T>,
        reference: (&Vector3<T>, &Vector3<T>),
    ) -> Vector4<T> {
        let wheel_speed_ref = self.limited_wheel_speed_reference(q, heading, reference);
        self.inner_loop(&wheel_speed_ref, wheel_speeds)
    }

    /// The limit of the wheel-speed command, if any.
    pub fn wheel_speed_limit(&self) -> Option<WheelSpeedLimit<T>> {
        self.wheel_speed_limit
    }

    /// Limits the outer loop's wheel-speed command to the motors' largest speed (`None`:
    /// unlimited); see [`ControlStep::set_wheel_speed_limit`].
    pub fn set_wheel_speed_limit(&mut self, limit: Option<WheelSpeedLimit<T>>) {
        self.wheel_speed_limit = limit;
    }

    /// [`wheel_speed_reference`](Self::wheel_speed_reference) within the wheel-speed limit,
    /// if one is set: the command the inner loop tracks.
    #[inline]
    pub fn limited_wheel_speed_reference(
        &self,
        q: &Vector3<T>,
        heading: (T, T),
        reference: (&Vector3<T>, &Vector3<T>),
    ) -> Vector4<T> {
        let wheel_speed_ref = self.wheel_speed_reference(q, heading, reference);
        match &self.wheel_speed_limit {
            // The motors cannot follow a faster command: track the one they can.
            Some(limit) => limit.apply(&wheel_speed_ref),
            None => wheel_speed_ref,
        }
    }

    /// Whether the outer loop's wheel-speed command ([`Self::wheel_speed_reference`]) is
    /// beyond the wheel-speed limit, so that [`Self::limited_wheel_speed_reference`] changes
    /// it: some |φ̇_ref,i| > `max_speed` (the condition under which both [`crate::Desaturate`]
    /// rules act). Always false without a limit.
    pub fn wheel_speed_command_beyond_limit(
        &self,
        q: &Vector3<T>,
        heading: (T, T),
        reference: (&Vector3<T>, &Vector3<T>),
    ) -> bool {
        match &self.wheel_speed_limit {
            None => false,
            Some(limit) => self
                .wheel_speed_reference(q, heading, reference)
                .iter()
                .any(|speed| speed.abs() > limit.max_speed),
        }
    }

    /// The outer (kinematic) loop alone: the wheel-speed command φ̇_ref = J R(θ) (q̇_d + K_p e),
    /// rad/s, from the measured pose, (sin θ, cos θ) and the reference pose and velocity.
    #[inline]
    pub fn wheel_speed_reference(
        &self,
        q: &Vector3<T>,
        (s, c): (T, T),
        (pose_d, velocity_d): (&Vector3<T>, &Vector3<T>),
    ) -> Vector4<T> {
        // Outer loop: e (equation 34, θ wrapped), q̇_cmd = q̇_d + K_p e, φ̇_ref = J R(θ) q̇_cmd (eq. 3).
        let e = pose_error(pose_d, q);
        let q_dot_cmd = velocity_d + self.kinematic_gain.component_mul(&e);
        // ν = R(θ) q̇_cmd and φ̇_ref = J ν written out, J = [[k, −k, −kl], [k, k, kl],
        // [k, k, −kl], [k, −k, kl]]: every product and sum of the matrix expressions, in
        // nalgebra's order (the zero entries of R(θ) included), so the result is bit for bit
        // `Robot::wheel_speeds_from_global_with_heading`, at a third of the arithmetic.
        let zero = T::zero();
        let [x, y, w] = [q_dot_cmd.x, q_dot_cmd.y, q_dot_cmd.z];
        let body = [
            (c * x + s * y) + zero * w,
            (c * y - s * x) + zero * w,
            (zero * x + zero * y) + w,
        ];
        let (k, kl) = self.wheel_factors;
        let (kx, ky, kw) = (k * body[0], k * body[1], kl * body[2]);
        let (difference, sum) = (kx - ky, kx + ky);
        Vector4::new(difference - kw, sum + kw, sum - kw, difference + kw)
    }

    /// The inner (LQR) loop alone: U = −K X + V Y_d (equation 28), τ = V φ̇_ref − K φ̇, N m.
    #[inline]
    pub fn inner_loop(
        &self,
        wheel_speed_ref: &Vector4<T>,
        wheel_speeds: &Vector4<T>,
    ) -> Vector4<T> {
        self.v * wheel_speed_ref - self.k * wheel_speeds
    }
}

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
    feedback: FeedbackStep,
    feedforward: bool,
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
        let jacobian = model.jacobian();
        let feedback = FeedbackStep {
            wheel_factors: (jacobian[(0, 0)], jacobian[(1, 2)]),
            kinematic_gain,
            k,
            v,
            wheel_speed_limit: None,
        };
        Self {
            model,
            feedback,
            feedforward,
        }
    }

    /// The feedback part (everything but the feed-forward).
    pub fn feedback(&self) -> &FeedbackStep {
        &self.feedback
    }

    /// The whole step in `f32`, for an FPU with single precision only: each gain, the
    /// kinematic factors and the wheel-speed limit rounded once to the nearest `f32`.
    ///
    /// # Errors
    /// [`FeedforwardNeedsF64`] when the feed-forward is on: it is the design model's inverse
    /// dynamics, in `f64` only, and leaving it out would change the controller (a run that
    /// relies on it tracks worse), so it is refused rather than dropped.
    ///
    /// ```
    /// use mecanum_model::Robot;
    /// use mecanum_sim::{ControlStep, FeedforwardNeedsF64};
    /// use nalgebra::{Matrix4, Vector3};
    /// let with_ff = ControlStep::new(Robot::paper(), Matrix4::identity(), Matrix4::identity(), Vector3::repeat(5.0), true);
    /// assert_eq!(with_ff.to_f32().unwrap_err(), FeedforwardNeedsF64);
    /// ```
    pub fn to_f32(&self) -> Result<FeedbackStep<f32>, FeedforwardNeedsF64> {
        if self.feedforward {
            Err(FeedforwardNeedsF64)
        } else {
            Ok(self.feedback.to_f32())
        }
    }

    /// Limits the kinematic loop's wheel-speed command φ̇_ref to the motors' largest speed
    /// (`None`, the default, leaves it unlimited). The limit is the actuators', not a design
    /// choice: it is not part of the stored gains. The feed-forward, when on, still follows
    /// the unlimited reference; the actuators' speed wall keeps it from driving a wheel on.
    pub fn set_wheel_speed_limit(&mut self, limit: Option<WheelSpeedLimit>) {
        self.feedback.set_wheel_speed_limit(limit);
    }

    /// The limit of the wheel-speed command, if any.
    pub fn wheel_speed_limit(&self) -> Option<WheelSpeedLimit> {
        self.feedback.wheel_speed_limit()
    }

    /// The design model.
    pub fn model(&self) -> &Robot {
        &self.model
    }

    /// K, N m s/rad.
    pub fn gain(&self) -> &Matrix4<f64> {
        &self.feedback.k
    }

    /// V, N m s/rad.
    pub fn steady_state_gain(&self) -> &Matrix4<f64> {
        &self.feedback.v
    }

    /// K_p, 1/s.
    pub fn kinematic_gain(&self) -> &Vector3<f64> {
        &self.feedback.kinematic_gain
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
    #[inline(always)]
    pub fn torques(
        &self,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        heading: (f64, f64),
        wheel_speeds: &Vector4<f64>,
        (pose_d, velocity_d, acceleration_d): (&Vector3<f64>, &Vector3<f64>, &Vector3<f64>),
    ) -> Vector4<f64> {
        let wheel_speed_ref =
            self.feedback
                .limited_wheel_speed_reference(q, heading, (pose_d, velocity_d));
        let mut tau = self.feedback.inner_loop(&wheel_speed_ref, wheel_speeds);
        if self.feedforward {
            let q_ddot_cmd = acceleration_d
                + self
                    .feedback
                    .kinematic_gain
                    .component_mul(&(velocity_d - q_dot));
            tau += self
                .model
                .inverse_dynamics_with_heading(heading, q_dot, &q_ddot_cmd);
        }
        tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    /// A deterministic sequence in [−1, 1) (a 64-bit LCG): the test needs no random crate, and
    /// builds `no_std`.
    struct Draw(u64);

    impl Draw {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
        fn vector3(&mut self, scale: f64) -> Vector3<f64> {
            Vector3::from_fn(|_, _| scale * self.next())
        }
        fn vector4(&mut self, scale: f64) -> Vector4<f64> {
            Vector4::from_fn(|_, _| scale * self.next())
        }
        fn matrix4(&mut self, scale: f64) -> Matrix4<f64> {
            Matrix4::from_fn(|_, _| scale * self.next())
        }
    }

    /// Random states near a reference: poses within 10 m (heading within ±10 rad), errors
    /// small enough that the wrapped heading error stays away from ±π (where f32 and f64 may
    /// wrap to different sides, both correctly), gains of the paper's size.
    fn cases() -> impl Iterator<Item = (ControlStep, [Vector3<f64>; 4], Vector4<f64>)> {
        let mut draw = Draw(16);
        (0..2000).map(move |_| {
            let gains = (draw.matrix4(20.0), draw.matrix4(20.0));
            let kp = draw.vector3(5.0).abs();
            let step = ControlStep::new(Robot::paper(), gains.0, gains.1, kp, false);
            let q = Vector3::new(10.0 * draw.next(), 10.0 * draw.next(), 10.0 * draw.next());
            let pose_d = q + draw.vector3(0.5);
            let velocity_d = draw.vector3(1.0);
            let q_dot = draw.vector3(1.0);
            (step, [q, q_dot, pose_d, velocity_d], draw.vector4(30.0))
        })
    }

    /// In f64 the generic feedback is the former expression of the control step bit for bit:
    /// V·(`Robot::wheel_speeds_from_global_with_heading` of q̇_d + K_p e) − K·φ̇.
    #[test]
    fn f64_feedback_is_the_former_expression_bit_for_bit() {
        for (step, [q, _, pose_d, velocity_d], phi_dot) in cases() {
            let heading = q.z.sin_cos();
            let q_dot_cmd = velocity_d
                + step
                    .kinematic_gain()
                    .component_mul(&pose_error(&pose_d, &q));
            let former = step.steady_state_gain()
                * step
                    .model()
                    .wheel_speeds_from_global_with_heading(heading, &q_dot_cmd)
                - step.gain() * phi_dot;
            let now = step
                .feedback()
                .torques(&q, heading, &phi_dot, (&pose_d, &velocity_d));
            assert_eq!(now.map(f64::to_bits), former.map(f64::to_bits));
        }
    }

    /// The f32 step agrees with the f64 step entrywise within 32·ε_f32 of the sizes the
    /// entries are made of: τ_abs = |V||J||R|(|q̇_d| + |K_p|(|q_d| + |q|)) + |K||φ̇| (the same
    /// expression on absolute values). Rounding the inputs and gains to f32 and each of the
    /// ≤ 12 products and sums on the longest path (e, q̇_cmd, R q̇, J·, V·, − K φ̇) errs by at
    /// most ε_f32 relative to the terms involved, so the forward error is below about
    /// 16·ε_f32·τ_abs (the usual γ_k bound of a dot-product chain); 32 leaves a factor two.
    /// The pose error e = q_d − q cancels (q up to 10 m, e up to 0.5 m), which is why |q_d| + |q|
    /// and not |e| enters the bound: f32 loses those digits, and the test shows by how much.
    #[test]
    fn f32_step_agrees_with_f64_within_rounding() {
        let eps = f64::from(f32::EPSILON);
        let mut worst = 0.0_f64;
        for (step, [q, _, pose_d, velocity_d], phi_dot) in cases() {
            let heading = q.z.sin_cos();
            let double = step
                .feedback()
                .torques(&q, heading, &phi_dot, (&pose_d, &velocity_d));
            let single = step.to_f32().expect("no feed-forward");
            let to32 = |v: &Vector3<f64>| v.map(|x| x as f32);
            let q32 = to32(&q);
            let tau32 = single.torques(
                &q32,
                q32.z.sin_cos(),
                &phi_dot.map(|x| x as f32),
                (&to32(&pose_d), &to32(&velocity_d)),
            );
            let abs_rotation = Matrix3::new(
                heading.1.abs(),
                heading.0.abs(),
                0.0,
                heading.0.abs(),
                heading.1.abs(),
                0.0,
                0.0,
                0.0,
                1.0,
            );
            let cmd_abs = velocity_d.abs()
                + step
                    .kinematic_gain()
                    .component_mul(&(pose_d.abs() + q.abs()));
            let tau_abs = step.steady_state_gain().abs()
                * (step.model().jacobian().abs() * (abs_rotation * cmd_abs))
                + step.gain().abs() * phi_dot.abs();
            for i in 0..4 {
                let error = (f64::from(tau32[i]) - double[i]).abs();
                let relative = error / (eps * tau_abs[i]);
                worst = worst.max(relative);
                assert!(
                    relative <= 32.0,
                    "wheel {i}: f32 {} vs f64 {} (error {error:e} = {relative:.1} ε·τ_abs)",
                    tau32[i],
                    double[i]
                );
            }
        }
        // The bound is not vacuous: f32 does differ from f64 by a few ε·τ_abs.
        assert!(worst > 0.1, "worst {worst}");
    }
}
