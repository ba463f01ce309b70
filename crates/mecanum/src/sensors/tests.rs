//! The sensor models and the estimator against independent closed forms, on synthetic
//! motions fed through the wrapper (the inner controller records what it reads).
//!
//! The closed forms use the paper's J⁺ written out here, r/4 · [1 1 1 1; −1 1 1 −1;
//! −1 1 −1 1 / (a + b)], not the model's.

use mecanum_model::Robot;
use mecanum_sim::{Controller, PlantState, RunContext, WheelSpeedMethod};
use mecanum_trajectories::Reference;
use nalgebra::{Vector3, Vector4};

use super::*;
use crate::robustness::run_stream;

/// Records the pose it reads; returns zero torques.
#[derive(Debug, Clone, Default)]
struct Recorder {
    seen: Vec<(f64, PlantState)>,
}

impl Controller for Recorder {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        _wheel_speeds: &Vector4<f64>,
        _reference: &Reference,
    ) -> Vector4<f64> {
        self.seen.push((t, *state));
        Vector4::zeros()
    }

    fn reset(&mut self, _run: &RunContext) {
        self.seen.clear();
    }

    fn design_sample_period(&self) -> Option<f64> {
        None
    }
}

const PERIOD: f64 = 0.001;

/// `config`'s sensors around a [`Recorder`], sampled every [`PERIOD`], starting at the origin
/// with its metrics settled from t = 0, reset for a run without a wheel-speed limit.
fn recording(
    robot: &Robot,
    config: SensorConfig,
    stream: rand_chacha::ChaCha8Rng,
) -> SensedController<Recorder> {
    let mut wrapped = SensedController::new(
        Recorder::default(),
        robot,
        config,
        PERIOD,
        Vector3::zeros(),
        0.0,
        stream,
    );
    wrapped.reset(&RunContext::unlimited(Some(PERIOD)));
    wrapped
}

fn robot() -> Robot {
    Robot::paper()
}

/// (r, L = a + b).
fn r_and_l() -> (f64, f64) {
    let p = *robot().params();
    (p.wheel_radius, p.half_length + p.half_width)
}

/// The paper's J⁺, written out.
fn paper_pinv(increments: &Vector4<f64>) -> Vector3<f64> {
    let (r, l) = r_and_l();
    let [a, b, c, d] = [increments[0], increments[1], increments[2], increments[3]];
    Vector3::new(
        r / 4.0 * (a + b + c + d),
        r / 4.0 * (-a + b + c - d),
        r / (4.0 * l) * (-a + b - c + d),
    )
}

fn sensors(config: SensorConfig) -> SensorConfig {
    SensorConfig {
        estimated: true,
        ..config
    }
}

fn plain() -> SensorConfig {
    sensors(SensorConfig::latency_only(0))
}

/// Drives the wrapper along the constant body twist `twist` from the origin for `samples`
/// control periods (the truth: the closed-form arc; the wheel angles J ν t) and returns the
/// errors estimate − truth at every sample.
fn drive(
    config: SensorConfig,
    twist: Vector3<f64>,
    samples: usize,
    seed: u64,
) -> Vec<Vector3<f64>> {
    let robot = robot();
    let mut wrapped = recording(&robot, config, run_stream(seed, 7, 0));
    let wheel_rates = robot.wheel_speeds_from_body(&twist);
    let reference = Reference {
        pose: Vector3::zeros(),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
    };
    let mut errors = Vec::with_capacity(samples + 1);
    for k in 0..=samples {
        let t = k as f64 * PERIOD;
        let truth = arc(twist, t);
        let state = PlantState {
            q: truth,
            q_dot: Vector3::zeros(),
            phi: wheel_rates * t,
        };
        wrapped.torques(t, &state, &(wheel_rates), &reference);
        let (_, seen) = wrapped.inner().seen.last().copied().expect("read");
        errors.push(seen.q - truth);
    }
    errors
}

/// The pose after t s of the constant body twist (vx, vy, ω) from the origin.
fn arc(twist: Vector3<f64>, t: f64) -> Vector3<f64> {
    let (vx, vy, w) = (twist.x, twist.y, twist.z);
    if w == 0.0 {
        return Vector3::new(vx * t, vy * t, 0.0);
    }
    let (s, c) = (w * t).sin_cos();
    Vector3::new(
        (vx * s - vy * (1.0 - c)) / w,
        (vx * (1.0 - c) + vy * s) / w,
        w * t,
    )
}

/// The two-sided 99 % range of a χ² variable with `dof` degrees of freedom, by the
/// Wilson–Hilferty approximation (within 1 % of the tables for dof ≥ 10).
fn chi2_99(dof: f64) -> (f64, f64) {
    let z = 2.5758;
    let at = |z: f64| dof * (1.0 - 2.0 / (9.0 * dof) + z * (2.0 / (9.0 * dof)).sqrt()).powi(3);
    (at(-z), at(z))
}

/// Sample variance about zero (the errors have mean zero under the hypothesis).
fn mean_square(values: &[f64]) -> f64 {
    values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64
}

/// Scale errors alone on a straight line: each sample the encoders report J⁻¹-free angles
/// Δφᵢ/(1 + sᵢ), so odometry integrates the constant body twist J⁺ diag(1/(1 + sᵢ)) φ̇:
/// an arc, in closed form, instead of the line.
#[test]
fn scale_errors_follow_the_predicted_systematic_drift() {
    let scale = [0.01, -0.01, 0.005, 0.0];
    let config = sensors(SensorConfig {
        encoder_scale_error: scale,
        ..plain()
    });
    let twist = Vector3::new(0.5, 0.0, 0.0);
    let samples = 10_000;
    let errors = drive(config, twist, samples, 0);
    let (r, _) = r_and_l();
    let measured_rates = Vector4::from_fn(|i, _| twist.x / r / (1.0 + scale[i]));
    let believed = paper_pinv(&measured_rates);
    let t = samples as f64 * PERIOD;
    let expected = arc(believed, t) - arc(twist, t);
    let error = errors[samples];
    assert!((error - expected).amax() < 1e-9, "{error} vs {expected}");
    // The drift is real: centimetres and a heading error.
    assert!(
        expected.xy().norm() > 0.01 && expected.z.abs() > 0.01,
        "{expected}"
    );
}

/// Slip alone on a straight line along x: each increment δ = v T / r of each wheel errs by
/// σ δ z, so after n samples var x = n σ² δ² r²/4 and var θ = n σ² δ² r²/(4 L²) (J⁺'s rows
/// are orthogonal, their squared norms r²/4 and r²/(4L²)). Over 200 seeds the mean squared
/// error, times 200 over the predicted variance, lies in the 99 % χ²(200) range.
#[test]
fn slip_drift_grows_as_its_analytic_variance() {
    let slip = 0.02;
    let config = sensors(SensorConfig {
        wheel_slip_std: slip,
        ..plain()
    });
    let (r, l) = r_and_l();
    let v = 0.5;
    let delta = v * PERIOD / r;
    let runs = 200;
    for samples in [500, 2000] {
        let finals: Vec<Vector3<f64>> = (0..runs)
            .map(|seed| drive(config, Vector3::new(v, 0.0, 0.0), samples, seed)[samples])
            .collect();
        let n = samples as f64;
        let var_x = n * slip * slip * delta * delta * r * r / 4.0;
        let var_theta = var_x / (l * l);
        let (low, high) = chi2_99(runs as f64);
        for (axis, variance) in [(0, var_x), (2, var_theta)] {
            let values: Vec<f64> = finals.iter().map(|e| e[axis]).collect();
            let statistic = runs as f64 * mean_square(&values) / variance;
            assert!(
                (low..high).contains(&statistic),
                "axis {axis}, {samples} samples: {statistic} not in [{low}, {high}]"
            );
        }
    }
}

/// Quantization alone does not random-walk: a sum of increments is the last reading minus
/// the first, so driving straight ahead (all wheels alike) the error stays below r Δ (J⁺'s
/// first row has four entries r/4, each reading errs by less than Δ), and turning in place
/// the heading error stays below r Δ / L, over 50 000 samples; a white increment noise of the
/// same variance 2Δ²/12 would have a standard deviation √n times larger (here over 30 times
/// the bound).
#[test]
fn quantization_alone_does_not_random_walk() {
    let counts = 4096;
    let config = sensors(SensorConfig {
        encoder_counts: Some(counts),
        ..plain()
    });
    let (r, l) = r_and_l();
    let delta = std::f64::consts::TAU / f64::from(counts);
    let samples = 50_000;
    let straight = drive(config, Vector3::new(0.4, 0.0, 0.0), samples, 0);
    let worst = straight.iter().map(|e| e.amax()).fold(0.0, f64::max);
    assert!(worst <= r * delta, "{worst} > {}", r * delta);
    let turning = drive(config, Vector3::new(0.0, 0.0, 0.8), samples, 0);
    let worst_heading = turning.iter().map(|e| e.z.abs()).fold(0.0, f64::max);
    assert!(worst_heading <= r * delta / l, "{worst_heading}");
    let random_walk_std = (samples as f64 * 2.0 * delta * delta / 12.0).sqrt() * r / 2.0;
    assert!(random_walk_std > 30.0 * r * delta, "{random_walk_std}");
    // It is not zero either: the counts are really quantized.
    assert!(worst > 0.1 * r * delta);
}

/// A gyro bounds the heading error as predicted: with slip on the wheels and a gyro, the
/// heading error after t s has variance σ_b² t² + σ_g² t + σ_w² t³/3 (turn-on bias, angle
/// random walk, bias walk: the gyro's closed form, the wheels no longer enter), checked
/// against χ² over 200 seeds. With heavy slip while turning (20 %) the wheels alone err
/// several times more (their heading variance Σ σ² δᵢ² r²/(16 L²) per sample).
#[test]
fn a_gyro_bounds_the_heading_error_as_predicted() {
    let gyro = GyroConfig {
        noise_density: 0.001,
        bias: 0.0005,
        bias_walk: 0.0001,
    };
    let slip = 0.2;
    let with_gyro = sensors(SensorConfig {
        wheel_slip_std: slip,
        gyro: Some(gyro),
        ..plain()
    });
    let wheels_only = sensors(SensorConfig {
        wheel_slip_std: slip,
        ..plain()
    });
    let twist = Vector3::new(0.3, 0.0, 1.0);
    let samples = 3000;
    let runs = 200;
    let t = samples as f64 * PERIOD;
    let predicted = gyro.bias.powi(2) * t * t
        + gyro.noise_density.powi(2) * t
        + gyro.bias_walk.powi(2) * t.powi(3) / 3.0;
    let headings: Vec<f64> = (0..runs)
        .map(|seed| drive(with_gyro, twist, samples, seed)[samples].z)
        .collect();
    let statistic = runs as f64 * mean_square(&headings) / predicted;
    let (low, high) = chi2_99(runs as f64);
    assert!(
        (low..high).contains(&statistic),
        "{statistic} not in [{low}, {high}]"
    );
    let bound = 4.0 * predicted.sqrt();
    assert!(headings.iter().all(|h| h.abs() < bound));
    let wheel_headings: Vec<f64> = (0..50)
        .map(|seed| drive(wheels_only, twist, samples, seed)[samples].z)
        .collect();
    assert!(mean_square(&wheel_headings) > 4.0 * predicted);
}

/// Estimator consistency: over 100 seeds of encoders (4096 counts, 1 % slip), a gyro and
/// pose fixes every 50 ms arriving 20 ms late, the normalized estimation error squared at
/// the end, summed over the runs, lies in the 99 % range of χ²(3 · 100).
#[test]
fn nees_is_within_its_chi_square_bounds() {
    let config = sensors(SensorConfig {
        encoder_counts: Some(4096),
        wheel_slip_std: 0.01,
        gyro: Some(GyroConfig {
            noise_density: 0.002,
            bias: 0.003,
            bias_walk: 0.0002,
        }),
        pose_fix: Some(PoseFixConfig {
            period: 0.05,
            std: [0.01, 0.01, 0.02],
            latency: 0.02,
        }),
        ..plain()
    });
    let robot = robot();
    let twist = Vector3::new(0.4, 0.2, 0.6);
    let wheel_rates = robot.wheel_speeds_from_body(&twist);
    let runs = 100;
    let samples = 2017;
    let mut total = 0.0;
    for seed in 0..runs {
        let mut wrapped = recording(&robot, config, run_stream(seed, 3, 0));
        let reference = Reference {
            pose: Vector3::zeros(),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        let mut truth = Vector3::zeros();
        for k in 0..=samples {
            let t = k as f64 * PERIOD;
            truth = arc(twist, t);
            let state = PlantState {
                q: truth,
                q_dot: Vector3::zeros(),
                phi: wheel_rates * t,
            };
            wrapped.torques(t, &state, &wheel_rates, &reference);
        }
        let estimator = wrapped.estimator();
        let error = estimator.pose() - truth;
        let inverse = estimator.covariance().try_inverse().expect("regular");
        total += error.dot(&(inverse * error));
    }
    let (low, high) = chi2_99(3.0 * runs as f64);
    assert!(
        (low..high).contains(&total),
        "{total} not in [{low}, {high}]"
    );
}

/// Latency k delays what the controller reads by k samples, its time and reference with it;
/// zero torque (and no call) before the first measurement.
#[test]
fn latency_delays_the_measurement_and_its_timestamp() {
    let robot = robot();
    for latency in [0, 1, 3, MAX_LATENCY] {
        let mut wrapped = recording(
            &robot,
            SensorConfig::latency_only(latency),
            run_stream(0, 0, 0),
        );
        let reference = Reference {
            pose: Vector3::zeros(),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        for k in 0..40_usize {
            let state = PlantState::new(Vector3::new(k as f64, 0.0, 0.0), Vector3::zeros());
            wrapped.torques(k as f64 * PERIOD, &state, &Vector4::zeros(), &reference);
            let seen = &wrapped.inner().seen;
            assert_eq!(seen.len(), (k + 1).saturating_sub(latency));
            if k >= latency {
                let (t, state) = seen[k - latency];
                assert_eq!(
                    (t, state.q.x),
                    ((k - latency) as f64 * PERIOD, (k - latency) as f64)
                );
            }
        }
    }
}

/// The filtered wheel-speed estimate reaches the controller.
#[test]
fn the_controller_reads_the_estimated_wheel_speeds() {
    let config = sensors(SensorConfig {
        encoder_counts: Some(1024),
        wheel_speed_estimate: WheelSpeedMethod::Filtered { cutoff: 20.0 },
        ..plain()
    });
    let robot = robot();
    let twist = Vector3::new(0.5, 0.0, 0.0);
    let rates = robot.wheel_speeds_from_body(&twist);
    let mut wrapped = recording(&robot, config, run_stream(0, 0, 0));
    let reference = Reference {
        pose: Vector3::zeros(),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
    };
    for k in 0..=500 {
        let t = k as f64 * PERIOD;
        let state = PlantState {
            q: arc(twist, t),
            q_dot: twist,
            phi: rates * t,
        };
        wrapped.torques(t, &state, &rates, &reference);
    }
    // After 10 time constants the filter has settled within one count per 1/(2π f_c) s.
    let (_, seen) = *wrapped.inner().seen.last().expect("read");
    let resolution = std::f64::consts::TAU / 1024.0;
    assert!((seen.q_dot - twist).amax() < resolution * 20.0 * std::f64::consts::TAU * 0.05);
}
