//! The measurement and actuation side of a perturbed run: a [`Controller`] wrapper that adds
//! seeded Gaussian noise to what the inner controller measures and delays what it commands.

use mecanum_model::Robot;
use mecanum_sim::{Controller, PlantState, RunContext};
use mecanum_trajectories::Reference;
use nalgebra::{Vector3, Vector4};
use rand_chacha::ChaCha8Rng;

use super::random::StandardNormal;
use super::study::MAX_DELAY;

/// Wraps a controller with measurement noise and a control delay.
///
/// At each sample, before the inner controller is called:
/// - the measured pose is q + (σ_x z₁, σ_y z₂, σ_θ z₃);
/// - the measured wheel speeds are φ̇ + σ_φ (z₄, …, z₇);
/// - the measured velocity is q̇ + `design_model.global_velocity_from_wheels(θ̃, δφ̇)` with
///   δφ̇ = σ_φ (z₄, …, z₇) and θ̃ the measured heading: the error a wheel-odometry velocity
///   estimate inherits from noisy encoders (equation 3 inverted),
///
/// with z independent N(0, 1) draws from the wrapper's own seeded stream (Box–Muller). The
/// inner controller's torques are then delayed by `delay` sample periods: the torques computed
/// at sample k are returned at sample k + delay, and zero torque is returned for the first
/// `delay` samples (the actuators start at rest).
///
/// With every σ = 0 no draw is made and the measurement is passed through unchanged; with
/// `delay` = 0 the torques are returned at once, so the wrapper is then the identity.
/// [`Controller::torques`] does not allocate: the delay line is a fixed-size ring buffer of
/// [`MAX_DELAY`] entries. [`Controller::reset`] restores the noise stream to its seed state,
/// empties the delay line and resets the inner controller, so repeated runs are identical.
#[derive(Debug, Clone)]
pub struct PerturbedController<C> {
    inner: C,
    design_model: Robot,
    pose_noise: Vector3<f64>,
    wheel_speed_noise: f64,
    noise: StandardNormal<ChaCha8Rng>,
    seed_state: StandardNormal<ChaCha8Rng>,
    delay: usize,
    delay_line: [Vector4<f64>; MAX_DELAY],
    next: usize,
}

/// A delay longer than [`MAX_DELAY`] sample periods was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("control delay of {delay} sample periods: expected at most {MAX_DELAY}")]
pub struct DelayTooLong {
    /// The delay asked for, in sample periods.
    pub delay: usize,
}

impl<C: Controller> PerturbedController<C> {
    /// Wraps `inner`. `design_model` is the controller's own robot model (its kinematics map
    /// wheel-speed noise to velocity noise); `pose_noise` = (σ_x m, σ_y m, σ_θ rad),
    /// `wheel_speed_noise` = σ_φ rad/s (all ≥ 0), `delay` in sample periods, `noise_stream` the
    /// run's random stream.
    ///
    /// # Errors
    /// [`DelayTooLong`] when `delay` > [`MAX_DELAY`].
    pub fn new(
        inner: C,
        design_model: &Robot,
        pose_noise: [f64; 3],
        wheel_speed_noise: f64,
        delay: usize,
        noise_stream: ChaCha8Rng,
    ) -> Result<Self, DelayTooLong> {
        if delay > MAX_DELAY {
            return Err(DelayTooLong { delay });
        }
        let noise = StandardNormal::new(noise_stream);
        Ok(Self {
            inner,
            design_model: design_model.clone(),
            pose_noise: Vector3::from(pose_noise),
            wheel_speed_noise,
            seed_state: noise.clone(),
            noise,
            delay,
            delay_line: [Vector4::zeros(); MAX_DELAY],
            next: 0,
        })
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The noisy measurement of (state, wheel speeds).
    fn measure(
        &mut self,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
    ) -> (PlantState, Vector4<f64>) {
        let mut measured = *state;
        let mut speeds = *wheel_speeds;
        if self.pose_noise != Vector3::zeros() {
            for axis in 0..3 {
                measured.q[axis] += self.pose_noise[axis] * self.noise.sample();
            }
        }
        if self.wheel_speed_noise > 0.0 {
            let delta = Vector4::from_fn(|_, _| self.wheel_speed_noise * self.noise.sample());
            speeds += delta;
            measured.q_dot += self
                .design_model
                .global_velocity_from_wheels(measured.q.z, &delta);
        }
        (measured, speeds)
    }
}

impl<C: Controller> Controller for PerturbedController<C> {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        let (measured, speeds) = self.measure(state, wheel_speeds);
        let commanded = self.inner.torques(t, &measured, &speeds, reference);
        if self.delay == 0 {
            return commanded;
        }
        // The slot about to be overwritten holds the command of `delay` samples ago.
        let applied = std::mem::replace(&mut self.delay_line[self.next], commanded);
        self.next = (self.next + 1) % self.delay;
        applied
    }

    /// The inner controller's design period (the perturbations change no design).
    fn design_sample_period(&self) -> Option<f64> {
        self.inner.design_sample_period()
    }

    fn reset(&mut self, run: &RunContext) {
        self.inner.reset(run);
        self.noise = self.seed_state.clone();
        self.delay_line = [Vector4::zeros(); MAX_DELAY];
        self.next = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robustness::random::run_stream;

    /// One measurement a controller saw: (state, wheel speeds).
    type Seen = (PlantState, Vector4<f64>);

    /// Returns (sample index, 0, t, x) and records every measurement it sees.
    #[derive(Debug)]
    struct Recorder {
        calls: usize,
        seen: Vec<Seen>,
    }

    impl Controller for Recorder {
        fn torques(
            &mut self,
            t: f64,
            state: &PlantState,
            wheel_speeds: &Vector4<f64>,
            _reference: &Reference,
        ) -> Vector4<f64> {
            self.calls += 1;
            self.seen.push((*state, *wheel_speeds));
            Vector4::new(self.calls as f64, 0.0, t, state.q.x)
        }

        fn reset(&mut self, _run: &RunContext) {
            self.calls = 0;
            self.seen.clear();
        }

        fn design_sample_period(&self) -> Option<f64> {
            None
        }
    }

    fn recorder() -> Recorder {
        Recorder {
            calls: 0,
            seen: Vec::new(),
        }
    }

    fn sample_state(k: usize) -> (PlantState, Vector4<f64>, Reference) {
        let state = PlantState::new(
            Vector3::new(0.1 * k as f64, -0.2, 0.3 + 0.01 * k as f64),
            Vector3::new(0.5, -0.1, 0.05 * k as f64),
        );
        let speeds = Vector4::new(1.0, -2.0, 3.0, 0.25 * k as f64);
        let reference = Reference {
            pose: Vector3::new(1.0, 0.0, 0.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        (state, speeds, reference)
    }

    #[test]
    fn delay_shifts_the_torques_by_exactly_d_samples() {
        let robot = Robot::paper();
        for delay in [0, 1, 2, 5, MAX_DELAY] {
            let mut wrapped = PerturbedController::new(
                recorder(),
                &robot,
                [0.0; 3],
                0.0,
                delay,
                run_stream(0, 0, 0),
            )
            .expect("delay within bounds");
            let mut direct = recorder();
            let outputs: Vec<_> = (0..40)
                .map(|k| {
                    let (s, w, r) = sample_state(k);
                    (
                        wrapped.torques(k as f64, &s, &w, &r),
                        direct.torques(k as f64, &s, &w, &r),
                    )
                })
                .collect();
            for (k, (delayed, _)) in outputs.iter().enumerate() {
                if k < delay {
                    assert_eq!(*delayed, Vector4::zeros(), "delay {delay}, sample {k}");
                } else {
                    assert_eq!(*delayed, outputs[k - delay].1, "delay {delay}, sample {k}");
                }
            }
            // After a reset the delay line starts empty again.
            wrapped.reset(&RunContext::default());
            let (s, w, r) = sample_state(0);
            let first = wrapped.torques(0.0, &s, &w, &r);
            assert_eq!(first == Vector4::zeros(), delay > 0);
        }
    }

    #[test]
    fn too_long_a_delay_is_rejected() {
        let error = PerturbedController::new(
            recorder(),
            &Robot::paper(),
            [0.0; 3],
            0.0,
            MAX_DELAY + 1,
            run_stream(0, 0, 0),
        )
        .expect_err("too long");
        assert_eq!(error.delay, MAX_DELAY + 1);
    }

    #[test]
    fn zero_noise_is_the_identity() {
        let mut wrapped = PerturbedController::new(
            recorder(),
            &Robot::paper(),
            [0.0; 3],
            0.0,
            0,
            run_stream(9, 1, 2),
        )
        .expect("valid");
        for k in 0..10 {
            let (s, w, r) = sample_state(k);
            wrapped.torques(0.0, &s, &w, &r);
            assert_eq!(wrapped.inner().seen[k], (s, w));
        }
    }

    #[test]
    fn noise_has_the_requested_scale_and_repeats_after_reset() {
        let robot = Robot::paper();
        let sigma_pose = [1e-3, 2e-3, 0.01];
        let sigma_speed = 0.05;
        let mut wrapped = PerturbedController::new(
            recorder(),
            &robot,
            sigma_pose,
            sigma_speed,
            0,
            run_stream(4, 0, 0),
        )
        .expect("valid");
        let n = 20_000;
        let (s, w, r) = sample_state(3);
        for _ in 0..n {
            wrapped.torques(0.0, &s, &w, &r);
        }
        let seen = wrapped.inner().seen.clone();
        // Sample standard deviations within 5 % of σ: for n = 20 000 the relative standard
        // error of a standard deviation is 1/√(2n) = 0.5 %, so 5 % is ten standard errors.
        let std = |f: &dyn Fn(&Seen) -> f64| {
            let mean = seen.iter().map(f).sum::<f64>() / n as f64;
            (seen.iter().map(|x| (f(x) - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        assert!((std(&|x| x.0.q.x - s.q.x) / sigma_pose[0] - 1.0).abs() < 0.05);
        assert!((std(&|x| x.0.q.z - s.q.z) / sigma_pose[2] - 1.0).abs() < 0.05);
        assert!((std(&|x| x.1[3] - w[3]) / sigma_speed - 1.0).abs() < 0.05);
        // The velocity noise is the odometry image of the wheel-speed noise.
        for (measured, speeds) in seen.iter().take(50) {
            let delta = speeds - w;
            let expected = s.q_dot + robot.global_velocity_from_wheels(measured.q.z, &delta);
            assert!((measured.q_dot - expected).norm() < 1e-12);
        }
        // Same stream after reset.
        wrapped.reset(&RunContext::default());
        wrapped.torques(0.0, &s, &w, &r);
        assert_eq!(wrapped.inner().seen[0], seen[0]);
    }
}
