//! Validation on held-out data: the last fifth of each log is left out of the fit, then
//! simulated open loop with the identified robot from its first smoothed sample, driven by the
//! logged torques (held between samples), and the simulated wheel speeds are compared with the
//! smoothed measured ones.
//!
//! Open loop, errors grow with time (a wrong mass integrates into a wrong speed), so this
//! checks the model as a predictor over the held-out seconds, which the equation error of the
//! fit cannot.

use mecanum_model::Robot;
use nalgebra::{Vector3, Vector4};

use super::log::IdentificationLog;
use super::regressor::Geometry;
use super::savgol::Smoothed;

/// The share of each log held out of the fit.
pub const HELD_OUT_FRACTION: f64 = 0.2;

/// The open-loop comparison on one log's held-out part.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// The log's name.
    pub source: String,
    /// Start and end of the held-out part, s.
    pub span: [f64; 2],
    /// RMS wheel-speed error per wheel, rad/s.
    pub rms_wheel_speed_error: [f64; 4],
    /// RMS over all four wheels, rad/s.
    pub rms_wheel_speed_error_all: f64,
    /// RMS of the measured wheel speeds over the part, rad/s (the scale of the errors).
    pub rms_wheel_speed: f64,
    /// Times, measured and simulated wheel speeds at the smoothed samples (for the figure).
    pub series: Vec<(f64, [f64; 4], [f64; 4])>,
}

fn rk4_step(robot: &Robot, nu: &Vector3<f64>, tau: &Vector4<f64>, h: f64) -> Vector3<f64> {
    let f = |x: &Vector3<f64>| robot.body_forward_dynamics(x, tau);
    let k1 = f(nu);
    let k2 = f(&(nu + 0.5 * h * k1));
    let k3 = f(&(nu + 0.5 * h * k2));
    let k4 = f(&(nu + h * k3));
    nu + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// Simulates `robot` over the held-out part whose smoothed samples are `held_out`.
pub fn validate(
    robot: &Robot,
    log: &IdentificationLog,
    held_out: &Smoothed,
    geometry: &Geometry,
) -> Option<Validation> {
    let first = *held_out.index.first()?;
    let last = *held_out.index.last()?;
    let j = robot.jacobian();
    let mut nu = geometry.body(&held_out.phi_dot[0]);
    let t = log.t();
    let mut next = 0usize;
    let mut series = Vec::with_capacity(held_out.t.len());
    for i in first..=last {
        while next < held_out.index.len() && held_out.index[next] == i {
            let predicted: [f64; 4] = (j * nu).into();
            series.push((t[i], held_out.phi_dot[next], predicted));
            next += 1;
        }
        if i < last {
            let tau = Vector4::from_fn(|w, _| log.tau(w)[i]);
            nu = rk4_step(robot, &nu, &tau, t[i + 1] - t[i]);
            if !nu.iter().all(|v| v.is_finite()) {
                break;
            }
        }
    }
    let count = series.len().max(1) as f64;
    let mut per_wheel = [0.0; 4];
    let mut scale = 0.0;
    for (_, measured, predicted) in &series {
        for w in 0..4 {
            per_wheel[w] += (measured[w] - predicted[w]).powi(2);
            scale += measured[w] * measured[w];
        }
    }
    let all = (per_wheel.iter().sum::<f64>() / (4.0 * count)).sqrt();
    Some(Validation {
        source: log.source().to_owned(),
        span: [t[first], t[last]],
        rms_wheel_speed_error: per_wheel.map(|s| (s / count).sqrt()),
        rms_wheel_speed_error_all: all,
        rms_wheel_speed: (scale / (4.0 * count)).sqrt(),
        series,
    })
}
