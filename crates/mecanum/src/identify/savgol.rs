//! The zero-lag differentiator: a Savitzky–Golay filter on possibly uneven sampling.
//!
//! At each evaluation time t_i a cubic is fitted by least squares to the samples within
//! ±[`HALF_WINDOW`] of t_i (equal weights, the window centred on t_i, so no lag), and its value,
//! slope and curvature at t_i are the smoothed signal, its first and its second derivative.
//! On even sampling this is the classical Savitzky–Golay filter; on uneven sampling the fit is
//! made on the actual sample times, so the estimates stay unbiased for any cubic signal.
//!
//! **Window and bandwidth.** The window is [`WINDOW`] = 0.05 s wide (51 samples at 1 kHz).
//! A cubic Savitzky–Golay smoother of half-width M samples passes frequencies up to its −3 dB
//! cutoff f_c ≈ (N + 1) / (3.2 M − 4.6) · f_s / 2 (N = 3, M ≥ 25; Schafer's rule for these
//! filters), i.e. f_c ≈ (N + 1) / (6.4 · HALF_WINDOW) ≈ 25 Hz for rates of 1 kHz and more;
//! measured at 1 kHz, the gain is 0.53 at 25 Hz, so the −3 dB point lies a little below
//! (about 20 Hz). The window is this short because the Savitzky–Golay value and
//! second-derivative outputs are different filters: on the excitation's few-hertz content
//! their gains differ by (f / f_c)⁴-small amounts, which bias m (a 0.1 s window biased m by up
//! to 1.8 % in the round-trip test), while the quantization noise it lets through stays
//! small against the accelerations. Motion of the robot's base is far slower, while the quantization
//! noise of the encoders (white, up to the Nyquist rate) is cut.
//!
//! The wheel torques go through the same smoother (its value output), so both sides of the
//! equation of motion see the same low-pass filter and the filter's own effect cancels to the
//! fourth order in the window: a cubic is passed exactly.
//!
//! The filter is evaluated every [`EVALUATION_SPACING`] only (the smoothed signals carry no
//! information above f_c, so denser rows would only repeat it), and only where a whole window
//! fits inside the log.

use nalgebra::{Matrix4, Vector4};

use super::error::LogError;
use super::log::IdentificationLog;

/// Full width of the differentiator's window, s.
pub const WINDOW: f64 = 0.05;

/// Half the window, s.
pub const HALF_WINDOW: f64 = WINDOW / 2.0;

/// Degree of the local polynomial.
pub const DEGREE: usize = 3;

/// The fewest samples in one window (a cubic needs 4; 9 keeps the fit well posed).
pub const MIN_WINDOW_SAMPLES: usize = 9;

/// Time between two evaluations of the filter (regressor rows), s.
pub const EVALUATION_SPACING: f64 = 0.005;

/// The shortest log, in windows.
pub const MIN_LOG_WINDOWS: f64 = 10.0;

/// The smoothed signals at the evaluation times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Smoothed {
    /// Evaluation times, s.
    pub t: Vec<f64>,
    /// The sample index of each evaluation time in the log.
    pub index: Vec<usize>,
    /// Smoothed wheel angles, rad.
    pub phi: Vec<[f64; 4]>,
    /// Wheel speeds, rad/s.
    pub phi_dot: Vec<[f64; 4]>,
    /// Wheel accelerations, rad/s².
    pub phi_ddot: Vec<[f64; 4]>,
    /// Smoothed wheel torques, N m.
    pub tau: Vec<[f64; 4]>,
}

/// The weights that give the value, the first and the second derivative at the window's centre
/// from the window's samples.
struct Weights {
    value: Vec<f64>,
    slope: Vec<f64>,
    curvature: Vec<f64>,
}

/// The local cubic's weights for the samples `times` around `centre`, or `None` when they do
/// not determine a cubic.
fn weights(times: &[f64], centre: f64) -> Option<Weights> {
    let mut moments = [0.0; 2 * DEGREE + 1];
    let scaled: Vec<f64> = times.iter().map(|t| (t - centre) / HALF_WINDOW).collect();
    for &s in &scaled {
        let mut power = 1.0;
        for m in &mut moments {
            *m += power;
            power *= s;
        }
    }
    let gram = Matrix4::from_fn(|a, b| moments[a + b]);
    let inverse = gram.cholesky()?.inverse();
    let mut w = Weights {
        value: Vec::with_capacity(times.len()),
        slope: Vec::with_capacity(times.len()),
        curvature: Vec::with_capacity(times.len()),
    };
    for &s in &scaled {
        let basis = Vector4::new(1.0, s, s * s, s * s * s);
        let c = inverse * basis;
        w.value.push(c[0]);
        w.slope.push(c[1] / HALF_WINDOW);
        w.curvature.push(2.0 * c[2] / (HALF_WINDOW * HALF_WINDOW));
    }
    Some(w)
}

/// Smooths the samples `range` of `log` (the fit's part of it).
///
/// # Errors
/// [`LogError::TooSparse`] when a window holds fewer than [`MIN_WINDOW_SAMPLES`] samples.
pub fn smooth(
    log: &IdentificationLog,
    range: std::ops::Range<usize>,
) -> Result<Smoothed, LogError> {
    let t = &log.t()[range.clone()];
    let offset = range.start;
    let mut out = Smoothed::default();
    let (Some(&first), Some(&last)) = (t.first(), t.last()) else {
        return Ok(out);
    };
    let mut lo = 0usize;
    let mut hi = 0usize;
    let mut next_time = first + HALF_WINDOW;
    for (i, &ti) in t.iter().enumerate() {
        if ti < next_time || ti > last - HALF_WINDOW {
            continue;
        }
        next_time = ti + EVALUATION_SPACING;
        while t[lo] < ti - HALF_WINDOW {
            lo += 1;
        }
        while hi < t.len() && t[hi] <= ti + HALF_WINDOW {
            hi += 1;
        }
        let found = hi - lo;
        let w = (found >= MIN_WINDOW_SAMPLES)
            .then(|| weights(&t[lo..hi], ti))
            .flatten()
            .ok_or_else(|| LogError::TooSparse {
                file: log.source().to_owned(),
                line: offset + i + 2,
                t: ti,
                found,
                needed: MIN_WINDOW_SAMPLES,
                half_window: HALF_WINDOW,
                min_rate: MIN_WINDOW_SAMPLES as f64 / WINDOW,
            })?;
        let mut phi = [0.0; 4];
        let mut phi_dot = [0.0; 4];
        let mut phi_ddot = [0.0; 4];
        let mut tau = [0.0; 4];
        for wheel in 0..4 {
            let angles = &log.phi(wheel)[offset + lo..offset + hi];
            let torques = &log.tau(wheel)[offset + lo..offset + hi];
            // Angles relative to the centre sample keep the sums small (a wheel that has
            // turned a thousand radians still resolves its encoder counts).
            let reference = log.phi(wheel)[offset + i];
            let (mut p, mut v, mut a, mut q) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..found {
                let relative = angles[k] - reference;
                p += w.value[k] * relative;
                v += w.slope[k] * relative;
                a += w.curvature[k] * relative;
                q += w.value[k] * torques[k];
            }
            phi[wheel] = reference + p;
            phi_dot[wheel] = v;
            phi_ddot[wheel] = a;
            tau[wheel] = q;
        }
        out.t.push(ti);
        out.index.push(offset + i);
        out.phi.push(phi);
        out.phi_dot.push(phi_dot);
        out.phi_ddot.push(phi_ddot);
        out.tau.push(tau);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_of(t: &[f64], f: impl Fn(f64) -> f64) -> IdentificationLog {
        let phi: Vec<[f64; 4]> = t.iter().map(|&s| [f(s), 2.0 * f(s), -f(s), 0.0]).collect();
        let tau: Vec<[f64; 4]> = t.iter().map(|&s| [f(s); 4]).collect();
        IdentificationLog::from_samples("test", t, &phi, &tau, None).expect("valid log")
    }

    #[test]
    fn a_cubic_is_differentiated_exactly_on_uneven_sampling() {
        // Jittered 1 kHz times: a cubic's derivatives come back to round-off.
        let t: Vec<f64> = (0..3000)
            .map(|i| i as f64 * 1e-3 + 3e-4 * ((i as f64 * 1.7).sin()))
            .collect();
        let f = |s: f64| 0.3 + 1.5 * s - 0.8 * s * s + 0.25 * s * s * s;
        let smoothed = smooth(&log_of(&t, f), 0..t.len()).expect("dense enough");
        assert!(smoothed.t.len() > 500);
        for (k, &s) in smoothed.t.iter().enumerate() {
            let v = 1.5 - 1.6 * s + 0.75 * s * s;
            let a = -1.6 + 1.5 * s;
            assert!((smoothed.phi_dot[k][0] - v).abs() < 1e-8, "slope at {s}");
            assert!(
                (smoothed.phi_ddot[k][0] - a).abs() < 1e-6,
                "curvature at {s}"
            );
            assert!((smoothed.phi_dot[k][1] - 2.0 * v).abs() < 2e-8);
            assert!((smoothed.tau[k][0] - f(s)).abs() < 1e-10);
            // Whole windows only: the first evaluation is half a window in.
            assert!(s - t[0] >= HALF_WINDOW && t[t.len() - 1] - s >= HALF_WINDOW);
        }
    }

    #[test]
    fn the_cutoff_is_near_the_documented_frequency() {
        // Gain of the value output: 1 at 4 Hz, 0.53 at 25 Hz (measured; the −3 dB point is a
        // little below), small at 100 Hz: the documented bandwidth.
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 1e-3).collect();
        let gain = |hz: f64| {
            let w = 2.0 * std::f64::consts::PI * hz;
            let s = smooth(&log_of(&t, |s| (w * s).sin()), 0..t.len()).expect("dense");
            s.tau.iter().map(|q| q[0].abs()).fold(0.0, f64::max)
        };
        assert!((gain(4.0) - 1.0).abs() < 0.01, "4 Hz: {}", gain(4.0));
        let at_cutoff = gain(25.0);
        assert!((at_cutoff - 0.53).abs() < 0.05, "25 Hz: {at_cutoff}");
        assert!(gain(100.0) < 0.35, "100 Hz: {}", gain(100.0));
    }

    #[test]
    fn sparse_sampling_is_refused_naming_the_line() {
        let t: Vec<f64> = (0..300).map(|i| i as f64 * 0.02).collect();
        let err = smooth(&log_of(&t, |s| s), 0..t.len()).expect_err("too sparse");
        assert!(matches!(err, LogError::TooSparse { found: 3, .. }), "{err}");
    }
}
