//! [`SensedController`]: the sensors and the estimator between the plant and a controller.

use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use mecanum_model::Robot;
use mecanum_sim::{
    Controller, PlantState, PoseEstimator, RunContext, WheelSpeedEstimator, wrap_angle,
};
use mecanum_trajectories::Reference;
use nalgebra::{Matrix3, Vector3, Vector4};
use rand_chacha::ChaCha8Rng;

use super::config::{MAX_LATENCY, SensorConfig};
use super::metrics::{EstimationAccumulator, EstimationMetrics};
use super::models::{Reading, SensorModels};

/// What the sensors took at one control sample, waiting out the latency.
#[derive(Debug, Clone, Copy)]
struct Packet {
    t: f64,
    reference: Reference,
    truth: PlantState,
    true_speeds: Vector4<f64>,
    /// The sensors' readings (`None` with ideal sensing: the truth is the measurement).
    reading: Option<Reading>,
}

/// A pose fix in flight.
#[derive(Debug, Clone, Copy)]
struct InFlight {
    arrival: u64,
    sample: u64,
    pose: Vector3<f64>,
}

/// The estimate the controller used at the latest control sample, readable while the run
/// holds the controller (a log writer reads it at each row). Lock-free, fixed-size.
#[derive(Debug, Default)]
pub struct EstimateTap {
    pose: [AtomicU64; 3],
    valid: AtomicBool,
}

impl EstimateTap {
    fn publish(&self, pose: &Vector3<f64>) {
        for (slot, value) in self.pose.iter().zip(pose.iter()) {
            slot.store(value.to_bits(), Ordering::Relaxed);
        }
        self.valid.store(true, Ordering::Relaxed);
    }

    /// The estimate (x̂, ŷ, θ̂) the controller read at the latest control sample (before its
    /// first measurement arrives: the initial pose); `None` before the run started.
    pub fn pose(&self) -> Option<Vector3<f64>> {
        self.valid
            .load(Ordering::Relaxed)
            .then(|| Vector3::from_fn(|i, _| f64::from_bits(self.pose[i].load(Ordering::Relaxed))))
    }
}

/// Wraps a controller with sensors, latency and a pose estimator.
///
/// At control sample n (the wrapper counts its calls; each is one control period `period`):
/// 1. the sensors read the true state: encoder counts from the wheel angles (scale error,
///    slip, quantization), the gyro's integrated rate, and a pose fix when one is due;
/// 2. the readings wait `latency` = k samples; a fix waits k samples plus its own latency;
/// 3. the readings of sample n − k reach the estimator (odometry, gyro), then every fix that
///    has arrived (applied at its own sample, the odometry since replayed);
/// 4. the inner controller is called with the estimate of sample n − k, the estimated wheel
///    speeds, at time t − k·period against the reference of t − k·period: the measurement is
///    used against the reference of its own timestamp, as a latency-compensating firmware
///    does with timestamped measurements, and its torques are applied at once. Before the
///    first measurement arrives (n < k) the torques are zero.
///
/// With ideal sensing ([`SensorConfig::estimated`] false) step 3 is skipped: the controller
/// reads the true state and wheel speeds of sample n − k, which makes the wrapper the
/// robustness study's `PerturbedController` with `delay = k` and no noise, bit for bit.
///
/// [`Controller::torques`] does not allocate (the latency line, the fixes in flight and the
/// estimator's history are allocated once, in [`SensedController::new`]).
/// [`Controller::reset`] restores the sensor stream to its seed, clears the estimator and
/// resets the inner controller.
#[derive(Debug)]
pub struct SensedController<C> {
    inner: C,
    robot: Robot,
    config: SensorConfig,
    period: f64,
    fix_delay: u64,
    fix_every: Option<f64>,
    initial_pose: Vector3<f64>,
    models: SensorModels,
    estimator: Box<PoseEstimator>,
    speeds: WheelSpeedEstimator,
    line: [Option<Packet>; MAX_LATENCY + 1],
    fixes: VecDeque<InFlight>,
    /// The most fixes in flight at once (`fixes` holds that many without growing).
    in_flight: usize,
    next_fix_time: f64,
    sample: u64,
    tap: Arc<EstimateTap>,
    errors: EstimationAccumulator,
}

/// A clone starts with its own estimate tap (a tap follows one controller) and keeps the
/// room for its fixes in flight.
impl<C: Clone> Clone for SensedController<C> {
    fn clone(&self) -> Self {
        let mut fixes = VecDeque::with_capacity(self.in_flight);
        fixes.extend(self.fixes.iter().copied());
        let tap = EstimateTap::default();
        if let Some(pose) = self.tap.pose() {
            tap.publish(&pose);
        }
        Self {
            inner: self.inner.clone(),
            robot: self.robot.clone(),
            config: self.config,
            period: self.period,
            fix_delay: self.fix_delay,
            fix_every: self.fix_every,
            initial_pose: self.initial_pose,
            models: self.models.clone(),
            estimator: self.estimator.clone(),
            speeds: self.speeds.clone(),
            line: self.line,
            fixes,
            in_flight: self.in_flight,
            next_fix_time: self.next_fix_time,
            sample: self.sample,
            tap: Arc::new(tap),
            errors: self.errors.clone(),
        }
    }
}

impl<C: Controller> SensedController<C> {
    /// Wraps `inner`. `robot` is the controller's model (its J⁺ is the odometry's),
    /// `period` the control period (s), `initial_pose` where the robot starts (the
    /// estimator's start, known exactly), `settling_time` the start of the settled window of
    /// the estimation metrics, `stream` the run's random stream.
    ///
    /// A `config.latency` above [`MAX_LATENCY`] (which a scenario refuses) is taken as
    /// [`MAX_LATENCY`].
    pub fn new(
        inner: C,
        robot: &Robot,
        config: SensorConfig,
        period: f64,
        initial_pose: Vector3<f64>,
        settling_time: f64,
        stream: ChaCha8Rng,
    ) -> Self {
        let config = SensorConfig {
            latency: config.latency.min(MAX_LATENCY),
            ..config
        };
        let fix_delay = config.pose_fix.map_or(0, |fix| {
            config.latency as u64 + samples_at_least(fix.latency, period)
        });
        let in_flight = config.pose_fix.map_or(0, |fix| {
            (fix_delay as f64 * period / fix.period.max(period)).ceil() as usize + 2
        });
        Self {
            inner,
            robot: robot.clone(),
            fix_delay,
            fix_every: config.pose_fix.map(|fix| fix.period),
            period,
            initial_pose,
            models: SensorModels::new(config, period, stream),
            estimator: Box::new(PoseEstimator::new(
                robot,
                config.estimator_noise(),
                initial_pose,
                Matrix3::zeros(),
            )),
            speeds: WheelSpeedEstimator::new(config.wheel_speed_estimate),
            line: [None; MAX_LATENCY + 1],
            fixes: VecDeque::with_capacity(in_flight),
            in_flight,
            next_fix_time: config.pose_fix.map_or(f64::INFINITY, |fix| fix.period),
            sample: 0,
            tap: Arc::new(EstimateTap::default()),
            errors: EstimationAccumulator::new(settling_time),
            config,
        }
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The estimator (its state and covariance after the latest sample).
    pub fn estimator(&self) -> &PoseEstimator {
        &self.estimator
    }

    /// The sensors.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// The gyro's true bias now, rad/s (what the estimator's bias should approach).
    pub fn true_gyro_bias(&self) -> f64 {
        self.models.gyro_bias()
    }

    /// A handle on the estimate the controller uses, for reading while the run holds the
    /// controller.
    pub fn tap(&self) -> Arc<EstimateTap> {
        Arc::clone(&self.tap)
    }

    /// The estimation error of the run so far.
    pub fn estimation_metrics(&self) -> EstimationMetrics {
        self.errors.finish()
    }

    /// Takes this sample's readings and a due pose fix.
    fn sense(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Packet {
        let sample = self.sample;
        let reading = self.config.estimated.then(|| self.models.read(state));
        if self.config.estimated && t >= self.next_fix_time - 1e-9 * self.period {
            let pose = self.models.pose_fix(&state.q);
            if let Some(every) = self.fix_every {
                while self.next_fix_time <= t + 1e-9 * self.period {
                    self.next_fix_time += every;
                }
            }
            if self.fixes.len() < self.in_flight {
                self.fixes.push_back(InFlight {
                    arrival: sample + self.fix_delay,
                    sample,
                    pose,
                });
            }
        }
        Packet {
            t,
            reference: *reference,
            truth: *state,
            true_speeds: *wheel_speeds,
            reading,
        }
    }

    /// The measurement the controller reads for `packet`: the truth (ideal sensing) or the
    /// estimate, after the fixes that have arrived by sample `now`.
    fn measure(&mut self, packet: &Packet, now: u64) -> (PlantState, Vector4<f64>) {
        let Some(reading) = packet.reading else {
            self.tap.publish(&packet.truth.q);
            self.errors.push(packet.t, &Vector3::zeros(), None);
            return (packet.truth, packet.true_speeds);
        };
        self.estimator
            .update(&reading.angles, reading.gyro_increment, self.period);
        let std = self.config.pose_fix.map_or([0.0; 3], |fix| fix.std);
        while let Some(fix) = self.fixes.front().copied() {
            if fix.arrival > now {
                break;
            }
            self.fixes.pop_front();
            // A fix the estimator cannot place (older than its history) is dropped, as a
            // robot drops a stale localizer message; the scenario check keeps fixes inside it.
            let _ = self
                .estimator
                .fuse_pose_fix(fix.sample, &fix.pose, &Vector3::from(std));
        }
        let speeds = self.speeds.update(&reading.angles, self.period);
        let pose = self.estimator.pose();
        let measured = PlantState {
            q: pose,
            q_dot: self.robot.global_velocity_from_wheels(pose.z, &speeds),
            phi: reading.angles,
        };
        let mut error = pose - packet.truth.q;
        error.z = wrap_angle(error.z);
        self.tap.publish(&pose);
        self.errors
            .push(packet.t, &error, Some(&self.estimator.covariance()));
        (measured, speeds)
    }
}

/// The whole number of samples of length `period` that covers `duration` (a duration within
/// 10⁻⁹ of a period of a whole number is that number).
fn samples_at_least(duration: f64, period: f64) -> u64 {
    let ratio = duration / period;
    let nearest = ratio.round();
    if (ratio - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest as u64
    } else {
        ratio.ceil() as u64
    }
}

impl<C: Controller> Controller for SensedController<C> {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        let now = self.sample;
        let packet = self.sense(t, state, wheel_speeds, reference);
        self.sample += 1;
        let slots = self.config.latency + 1;
        let slot = (now % slots as u64) as usize;
        self.line[slot] = Some(packet);
        let oldest = ((now + 1) % slots as u64) as usize;
        let arrived = if now >= self.config.latency as u64 {
            self.line[oldest]
        } else {
            None
        };
        let Some(arrived) = arrived else {
            return Vector4::zeros();
        };
        let (measured, speeds) = self.measure(&arrived, now);
        self.inner
            .torques(arrived.t, &measured, &speeds, &arrived.reference)
    }

    /// The inner controller's design period (the sensors change no design).
    fn design_sample_period(&self) -> Option<f64> {
        self.inner.design_sample_period()
    }

    fn reset(&mut self, run: &RunContext) {
        self.inner.reset(run);
        self.models.reset();
        self.estimator.reset(self.initial_pose, Matrix3::zeros());
        self.speeds.reset();
        self.line = [None; MAX_LATENCY + 1];
        self.fixes.clear();
        self.next_fix_time = self.config.pose_fix.map_or(f64::INFINITY, |fix| fix.period);
        self.sample = 0;
        // Before the first measurement arrives the controller's estimate is where the robot
        // starts.
        self.tap.publish(&self.initial_pose);
        self.errors.clear();
    }
}
