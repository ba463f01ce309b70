//! The estimator against closed forms: the odometry's mean, the covariance of slip,
//! quantization and gyro noise on a straight line, the Kalman update, and the replay of a
//! late fix.

use mecanum_model::{Odometry, Robot};
use nalgebra::{Matrix3, Vector3, Vector4};

use super::*;

fn robot() -> Robot {
    Robot::paper()
}

/// r and a + b of the paper's robot.
fn r_and_l() -> (f64, f64) {
    let p = *robot().params();
    (p.wheel_radius, p.half_length + p.half_width)
}

/// Wheel angles of driving straight ahead at `d` m per sample, after `k` samples.
fn straight(k: usize, d: f64) -> Vector4<f64> {
    Vector4::repeat(k as f64 * d / r_and_l().0)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_mean_is_the_wheel_odometry_bit_for_bit() {
    let robot = robot();
    let noise = SensorNoise {
        encoder_resolution: 1e-3,
        wheel_slip_std: 0.02,
        gyro: None,
    };
    let start = Vector3::new(0.3, -0.2, 1.0);
    let mut estimator = PoseEstimator::<16>::new(&robot, noise, start, Matrix3::zeros());
    let mut odometry = Odometry::new(&robot, start);
    let twist = robot.wheel_speeds_from_body(&Vector3::new(0.4, -0.1, 0.7));
    for k in 0..500 {
        let angles = twist * (0.002 * k as f64) + Vector4::new(1.0, 2.0, 3.0, 4.0);
        assert_eq!(
            estimator.update(&angles, None, 0.002),
            odometry.update_angles(&angles)
        );
    }
}

/// Slip alone on a straight line along x (θ = 0): with σ_s the relative slip and δ the wheel
/// increment, each body increment errs with covariance σ_s² δ² J⁺J⁺ᵀ = σ_s² δ² r²/4 ·
/// diag(1, 1, 1/L²) (the rows of the paper's J⁺ are orthogonal). After n samples of d m each
/// the linearized errors are var x = n σ_x², var θ = n σ_θ², and y collects the heading
/// errors: δyₙ = Σ vₖ + d Σᵢ (n − i + ½) wᵢ, so var y = n σ_y² + d² σ_θ² (n³/3 − n/12) and
/// cov(y, θ) = d σ_θ² n²/2.
#[test]
fn slip_covariance_on_a_straight_line_is_the_closed_form() {
    let (r, l) = r_and_l();
    let slip = 0.01;
    let d = 0.001;
    let delta = d / r;
    let noise = SensorNoise {
        wheel_slip_std: slip,
        ..SensorNoise::default()
    };
    let mut estimator =
        PoseEstimator::<4>::new(&robot(), noise, Vector3::zeros(), Matrix3::zeros());
    let n = 2000;
    for k in 0..=n {
        estimator.update(&straight(k, d), None, 0.001);
    }
    let per_sample = slip * slip * delta * delta * r * r / 4.0;
    let (var_xy, var_theta) = (per_sample, per_sample / (l * l));
    let nf = n as f64;
    let p = estimator.covariance();
    assert!(relative(p[(0, 0)], nf * var_xy) < 1e-9, "{}", p[(0, 0)]);
    assert!(relative(p[(2, 2)], nf * var_theta) < 1e-9);
    let var_y = nf * var_xy + d * d * var_theta * (nf.powi(3) / 3.0 - nf / 12.0);
    assert!(
        relative(p[(1, 1)], var_y) < 1e-9,
        "{} vs {var_y}",
        p[(1, 1)]
    );
    assert!(relative(p[(1, 2)], d * var_theta * nf * nf / 2.0) < 1e-9);
    assert!(p[(0, 1)].abs() < 1e-15 && p[(0, 2)].abs() < 1e-15);
}

/// Quantization alone: the error of a sum of increments is J⁺ (eₙ − e₀), two readings'
/// errors, so on a straight line var x = (r/4)² · 4 · 2q = r² q / 2 whatever n; a white
/// increment noise of the same variance would give n times as much.
#[test]
fn quantization_covariance_does_not_grow() {
    let (r, _) = r_and_l();
    let resolution = core::f64::consts::TAU / 4096.0;
    let noise = SensorNoise {
        encoder_resolution: resolution,
        ..SensorNoise::default()
    };
    let q = noise.quantization_variance();
    let mut estimator =
        PoseEstimator::<4>::new(&robot(), noise, Vector3::zeros(), Matrix3::zeros());
    for k in 0..=5000 {
        estimator.update(&straight(k, 0.001), None, 0.001);
        if k >= 1 {
            let p = estimator.covariance();
            assert!(
                relative(p[(0, 0)], r * r * q / 2.0) < 1e-9,
                "{k}: {}",
                p[(0, 0)]
            );
        }
    }
}

/// A gyro's heading: after n samples of T s, the error is Σ (−T ε_b,ₖ₋₁ + nₖ) with the bias
/// error of variance σ_b² plus k − 1 walks of σ_w² T each, so var θ = T² n² σ_b² +
/// T³ σ_w² (n − 1) n (2n − 1)/6 + n T σ_g² (the continuous σ_b² t² + σ_w² t³/3 + σ_g² t);
/// the bias's own variance is σ_b² + n σ_w² T.
#[test]
fn gyro_heading_variance_is_the_closed_form() {
    let gyro = GyroNoise {
        noise_density: 0.002,
        bias_std: 0.01,
        bias_walk: 0.0005,
    };
    let noise = SensorNoise {
        gyro: Some(gyro),
        wheel_slip_std: 0.05,
        ..SensorNoise::default()
    };
    let period = 0.001;
    let mut estimator =
        PoseEstimator::<4>::new(&robot(), noise, Vector3::zeros(), Matrix3::zeros());
    let n = 3000;
    for k in 0..=n {
        estimator.update(&straight(k, 0.0005), Some(0.0), period);
    }
    let nf = n as f64;
    let expected = period * period * nf * nf * gyro.bias_std.powi(2)
        + period.powi(3) * gyro.bias_walk.powi(2) * (nf - 1.0) * nf * (2.0 * nf - 1.0) / 6.0
        + nf * period * gyro.noise_density.powi(2);
    let p = estimator.state_covariance();
    assert!(
        relative(p[(2, 2)], expected) < 1e-9,
        "{} vs {expected}",
        p[(2, 2)]
    );
    let bias = gyro.bias_std.powi(2) + nf * gyro.bias_walk.powi(2) * period;
    assert!(relative(p[(3, 3)], bias) < 1e-9);
}

/// A fix on a pose known to σ₀ along each axis, with a fix of σ_f: the Kalman update of a
/// scalar, x⁺ = x + σ₀²/(σ₀² + σ_f²) (z − x), σ⁺² = σ₀² σ_f²/(σ₀² + σ_f²); the heading's
/// innovation is taken the short way round.
#[test]
fn a_fix_is_the_scalar_kalman_update_per_axis() {
    let prior = Vector3::new(0.04, 0.09, 0.01);
    let mut estimator = PoseEstimator::<8>::new(
        &robot(),
        SensorNoise::default(),
        Vector3::new(1.0, 2.0, 3.1),
        Matrix3::from_diagonal(&prior),
    );
    estimator.update(&Vector4::zeros(), None, 0.01);
    let fix_std = Vector3::new(0.2, 0.3, 0.1);
    let fix = Vector3::new(1.5, 1.0, -3.1);
    let nis = estimator.fuse_pose_fix(0, &fix, &fix_std).expect("fused");
    let sf = fix_std.component_mul(&fix_std);
    let innovation = Vector3::new(0.5, -1.0, 2.0 * core::f64::consts::PI - 6.2);
    let pose = estimator.pose();
    let p = estimator.covariance();
    for axis in 0..3 {
        let gain = prior[axis] / (prior[axis] + sf[axis]);
        let start = [1.0, 2.0, 3.1][axis];
        assert!((pose[axis] - (start + gain * innovation[axis])).abs() < 1e-12);
        assert!(
            relative(
                p[(axis, axis)],
                prior[axis] * sf[axis] / (prior[axis] + sf[axis])
            ) < 1e-12
        );
    }
    let expected_nis: f64 = (0..3)
        .map(|i| innovation[i] * innovation[i] / (prior[i] + sf[i]))
        .sum();
    assert!(relative(nis, expected_nis) < 1e-12);
}

fn noisy() -> SensorNoise {
    SensorNoise {
        encoder_resolution: 1e-3,
        wheel_slip_std: 0.02,
        gyro: Some(GyroNoise {
            noise_density: 0.001,
            bias_std: 0.005,
            bias_walk: 1e-4,
        }),
    }
}

fn arc_angles(k: usize) -> Vector4<f64> {
    robot().wheel_speeds_from_body(&Vector3::new(0.3, 0.1, 0.5)) * (0.001 * k as f64)
}

/// A fix that arrives late is applied at its sample and the samples since replayed: the
/// same bits as fusing it when its sample was the newest, also with a second fix between.
#[test]
fn a_late_fix_is_the_fix_in_time_replayed() {
    let start = Vector3::new(0.0, 0.0, 0.2);
    let initial = Matrix3::identity() * 1e-4;
    let fixes = [
        (
            40_u64,
            Vector3::new(0.012, 0.004, 0.221),
            Vector3::new(0.01, 0.01, 0.02),
        ),
        (
            70_u64,
            Vector3::new(0.02, 0.008, 0.24),
            Vector3::new(0.005, 0.02, 0.01),
        ),
    ];
    let gyro = |k: usize| Some(0.0005 + 0.00001 * k as f64);
    // In time: each fix fused right after its sample.
    let mut in_time = PoseEstimator::<64>::new(&robot(), noisy(), start, initial);
    for k in 0..=100 {
        in_time.update(&arc_angles(k), gyro(k), 0.001);
        for (sample, fix, std) in &fixes {
            if *sample == k as u64 {
                in_time.fuse_pose_fix(*sample, fix, std).expect("in time");
            }
        }
    }
    // Late, and out of order: the second fix at sample 80, the first at sample 100.
    let mut late = PoseEstimator::<64>::new(&robot(), noisy(), start, initial);
    for k in 0..=100 {
        late.update(&arc_angles(k), gyro(k), 0.001);
        if k == 80 {
            late.fuse_pose_fix(fixes[1].0, &fixes[1].1, &fixes[1].2)
                .expect("late");
        }
    }
    late.fuse_pose_fix(fixes[0].0, &fixes[0].1, &fixes[0].2)
        .expect("late");
    assert_eq!(late.pose(), in_time.pose());
    assert_eq!(late.state_covariance(), in_time.state_covariance());
    assert_eq!(late.gyro_bias(), in_time.gyro_bias());
    assert!(late.gyro_bias() != 0.0);
}

#[test]
fn fixes_outside_the_history_are_refused_unchanged() {
    let mut estimator =
        PoseEstimator::<8>::new(&robot(), noisy(), Vector3::zeros(), Matrix3::zeros());
    let fix = Vector3::zeros();
    let std = Vector3::repeat(0.1);
    assert_eq!(
        estimator.fuse_pose_fix(0, &fix, &std),
        Err(FixError::NoOdometry)
    );
    for k in 0..20 {
        estimator.update(&arc_angles(k), Some(0.0), 0.001);
    }
    let before = (estimator.pose(), estimator.state_covariance());
    assert_eq!(
        estimator.fuse_pose_fix(20, &fix, &std),
        Err(FixError::Future {
            sample: 20,
            newest: 19
        })
    );
    assert_eq!(
        estimator.fuse_pose_fix(11, &fix, &std),
        Err(FixError::TooOld {
            sample: 11,
            oldest: 12
        })
    );
    assert_eq!((estimator.pose(), estimator.state_covariance()), before);
    assert!(estimator.fuse_pose_fix(12, &fix, &std).is_ok());
}

/// The filtered speed of a wheel that starts turning at v: yₙ = v (1 − e^(−2π f_c n T)), the
/// sampled step response of the first-order filter.
#[test]
fn filtered_wheel_speed_is_the_first_order_step_response() {
    let (v, cutoff, period) = (3.0, 5.0, 0.002);
    let mut estimator = WheelSpeedEstimator::new(WheelSpeedMethod::Filtered { cutoff });
    estimator.update(&Vector4::zeros(), period);
    for n in 1..200 {
        let speeds = estimator.update(&Vector4::repeat(v * period * n as f64), period);
        let expected = v * (1.0 - (-core::f64::consts::TAU * cutoff * period * n as f64).exp());
        assert!((speeds.x - expected).abs() < 1e-12, "{n}");
    }
}
