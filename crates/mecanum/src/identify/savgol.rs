//! The zero-lag differentiator: one smooth kernel for both sides of the equation of motion,
//! on possibly uneven sampling.
//!
//! **Why one kernel.** The fit compares the smoothed torques with the smoothed dynamics. If the
//! torques went through one filter and the accelerations came from another (a Savitzky–Golay
//! value output against its second-derivative output), the two would differ on the
//! excitation's content by the filters' mismatch, and that mismatch, correlated with the
//! accelerations, biases m − m_p, hence I_w and I_r, by several standard errors. So every
//! signal is smoothed by one kernel g centred on the evaluation time t_i (no lag):
//! g(u) = (1 − (u/H)²)⁴ on |u| ≤ H = [`HALF_WINDOW`], normalized by its integral:
//!
//! - the torques: ∫ g τ, each torque held from its row's time to the next row's (zero-order
//!   hold, as a controller applies it: g at the middle of the interval times its length);
//! - the accelerations: ∫ g″ φ, which equals ∫ g φ̈ exactly because g and g′ vanish at ±H
//!   (two integrations by parts): the smoothed acceleration is the smoothed torque's exact
//!   counterpart, whatever the kernel's gain. It is computed as the local cubic's (below)
//!   curvature plus ∫ g″ of the angles' remainder after the cubic (trapezoid rule on the
//!   sample times): exact for a cubic on any sampling;
//! - the nonlinear columns, the friction sign tanh(φ̇/ε) and the wheel-speed products φ̇_i φ̇_j
//!   that make ω v_x, ω v_y and ω²: ∫ g tanh(φ̇/ε) and ∫ g φ̇_i φ̇_j, the speeds at each sample
//!   taken from a cubic fitted by least squares to the window's angles (Savitzky–Golay on the
//!   actual sample times, exact for any cubic). Taking tanh of the smoothed speed instead
//!   would keep the friction a sharp step at each wheel reversal while the torques carry it
//!   smoothed, a difference concentrated where the wheel reverses and accelerates: it biased μ
//!   low and m − m_p high.
//!
//! The wheel speeds themselves ([`Smoothed::phi_dot`], for the validation and the figure) are
//! the local cubic's slope at t_i.
//!
//! **Window and bandwidth.** The window is [`WINDOW`] = 0.075 s wide (75 samples at 1 kHz).
//! The kernel's gain is 0.96 at 4 Hz, 0.71 (−3 dB) at 11.5 Hz, 0.16 at 25 Hz and 0.05 at 30 Hz
//! (the response of (1 − s²)⁴ over ±37.5 ms, tested): the base's motion under the excitation
//! (a few hertz) passes, and the encoders' quantization noise (white, up to the Nyquist rate)
//! is cut. In the round-trip test, 0.05 s let the friction sign through best but left I_w
//! intervals covering in 38 of 50 robots (noise in the accelerations); 0.1 s covered I_w and
//! I_r but approximated the friction sign near reversals too coarsely (μ in 26 of 50); 0.075 s
//! meets all five (see `docs/identification.md`).
//!
//! The filter is evaluated every [`EVALUATION_SPACING`] only (the smoothed signals carry no
//! information above the kernel's band, so denser rows would only repeat it), and only where a
//! whole window fits inside the log.

use nalgebra::{Matrix4, Vector4};

use super::error::LogError;
use super::log::IdentificationLog;

/// Full width of the differentiator's window, s.
pub const WINDOW: f64 = 0.075;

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
    /// Wheel accelerations smoothed by the kernel (∫ g″ φ = ∫ g φ̈), rad/s².
    pub phi_ddot: Vec<[f64; 4]>,
    /// Wheel torques smoothed by the kernel (held between rows), N m.
    pub tau: Vec<[f64; 4]>,
    /// The friction sign tanh(φ̇/ε) at the window's samples (speeds from the local cubic),
    /// smoothed by the kernel.
    pub friction_sign: Vec<[f64; 4]>,
    /// The products φ̇_i φ̇_j at the window's samples (speeds from the local cubics), smoothed
    /// by the kernel: the velocity products ω v and ω² of the regressor are bilinear in them.
    pub speed_products: Vec<[[f64; 4]; 4]>,
}

/// The weights that give the value, the first and the second derivative at the window's centre
/// from the window's samples.
struct Weights {
    value: Vec<f64>,
    slope: Vec<f64>,
    curvature: Vec<f64>,
    /// The weights of the cubic coefficient d of p(u) = p0 + v u + (a/2) u² + d u³, 1/s³.
    cubic: Vec<f64>,
    /// The samples' offsets u_k = t_k − centre, s.
    offset: Vec<f64>,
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
        cubic: Vec::with_capacity(times.len()),
        offset: Vec::with_capacity(times.len()),
    };
    for &s in &scaled {
        let basis = Vector4::new(1.0, s, s * s, s * s * s);
        let c = inverse * basis;
        w.value.push(c[0]);
        w.slope.push(c[1] / HALF_WINDOW);
        w.curvature.push(2.0 * c[2] / (HALF_WINDOW * HALF_WINDOW));
        w.cubic
            .push(c[3] / (HALF_WINDOW * HALF_WINDOW * HALF_WINDOW));
        w.offset.push(s * HALF_WINDOW);
    }
    Some(w)
}

/// The smooth kernel g(s) = (1 − s²)⁴ on |s| ≤ 1 (s = u / [`HALF_WINDOW`]), normalized by
/// its integral: g, g′ vanish at the window's edges, so that the smoothed acceleration
/// ∫ g″ φ equals the smoothed second derivative ∫ g φ̈ exactly (two integrations by parts), and
/// both sides of the equation of motion see the one kernel g.
fn bump(s: f64) -> f64 {
    let c = 1.0 - s * s;
    if c <= 0.0 { 0.0 } else { c * c * c * c }
}

/// d²g/ds² of [`bump`]: (1 − s²)² (56 s² − 8).
fn bump_second(s: f64) -> f64 {
    let c = 1.0 - s * s;
    if c <= 0.0 {
        0.0
    } else {
        c * c * (56.0 * s * s - 8.0)
    }
}

/// ∫ (1 − s²)⁴ ds over [−1, 1].
const BUMP_INTEGRAL: f64 = 256.0 / 315.0;

/// The kernel's weights on the samples of one window: g for the signals taken at the sample
/// times (the friction sign, the speed products), g at the middle of each torque's hold
/// interval times its length (the torque of a row is applied until the next row: zero-order
/// hold, as a controller applies it), and g″ with the trapezoid rule for the accelerations.
struct Kernel {
    value: Vec<f64>,
    torque: Vec<f64>,
    second: Vec<f64>,
}

impl Kernel {
    fn new(t: &[f64], samples: std::ops::Range<usize>, centre: f64) -> Kernel {
        let h = HALF_WINDOW;
        let norm = h * BUMP_INTEGRAL;
        let last = t.len() - 1;
        // The trapezoid rule's weight of sample k: half the span to its neighbours (one-sided
        // at the log's ends).
        let spacing = |k: usize| {
            let (before, after) = (k.saturating_sub(1), (k + 1).min(last));
            (t[after] - t[before]) / (after - before).max(1) as f64
        };
        let mut kernel = Kernel {
            value: Vec::with_capacity(samples.len()),
            torque: Vec::with_capacity(samples.len()),
            second: Vec::with_capacity(samples.len()),
        };
        for k in samples {
            let dt = spacing(k);
            let s = (t[k] - centre) / h;
            kernel.value.push(bump(s) * dt / norm);
            kernel.second.push(bump_second(s) * dt / (norm * h * h));
            let (start, end) = if k < last {
                (t[k], t[k + 1])
            } else {
                (t[k], t[k] + dt)
            };
            kernel
                .torque
                .push(bump((0.5 * (start + end) - centre) / h) * (end - start) / norm);
        }
        kernel
    }
}

/// Beyond this many ε of speed, tanh(φ̇/ε) is ±1 in `f64` (tanh(19.1) rounds to 1).
const SATURATED: f64 = 20.0;

/// tanh(x), ±1 where it rounds to it.
fn sign_of(x: f64) -> f64 {
    if x.abs() >= SATURATED {
        x.signum()
    } else {
        x.tanh()
    }
}

/// Smooths the samples `range` of `log` (the fit's part of it); `friction_smoothing` is the
/// model's ε of the friction sign tanh(φ̇/ε), rad/s.
///
/// # Errors
/// [`LogError::TooSparse`] when a window holds fewer than [`MIN_WINDOW_SAMPLES`] samples.
pub fn smooth(
    log: &IdentificationLog,
    range: std::ops::Range<usize>,
    friction_smoothing: f64,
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
        let kernel = Kernel::new(log.t(), offset + lo..offset + hi, ti);
        let mut phi = [0.0; 4];
        let mut phi_dot = [0.0; 4];
        let mut phi_ddot = [0.0; 4];
        let mut tau = [0.0; 4];
        let mut friction_sign = [0.0; 4];
        let mut cubics = [[0.0; 3]; 4];
        for wheel in 0..4 {
            let angles = &log.phi(wheel)[offset + lo..offset + hi];
            let torques = &log.tau(wheel)[offset + lo..offset + hi];
            // Angles relative to the centre sample keep the sums small (a wheel that has
            // turned a thousand radians still resolves its encoder counts).
            let reference = log.phi(wheel)[offset + i];
            let (mut p, mut v, mut a, mut d, mut q) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for k in 0..found {
                let relative = angles[k] - reference;
                p += w.value[k] * relative;
                v += w.slope[k] * relative;
                a += w.curvature[k] * relative;
                d += w.cubic[k] * relative;
                q += kernel.torque[k] * torques[k];
            }
            // ∫ g″ φ = ∫ g″ c + ∫ g″ (φ − c) for the local cubic c: the first is ∫ g c″ = a
            // exactly (g is even), the second, on the small remainder, by the trapezoid rule.
            // Exact for any cubic on any sampling; the quadrature never sees the large
            // cancelling terms of φ itself.
            let remainder: f64 = (0..found)
                .map(|k| {
                    let u = w.offset[k];
                    let cubic = p + u * (v + u * (0.5 * a + d * u));
                    kernel.second[k] * (angles[k] - reference - cubic)
                })
                .sum();
            let a_kernel = a + remainder;
            cubics[wheel] = [v, a, d];
            phi[wheel] = reference + p;
            phi_dot[wheel] = v;
            phi_ddot[wheel] = a_kernel;
            tau[wheel] = q;
        }
        // The local cubics' speeds v + a u + 3 d u² at each sample: the friction sign and the
        // speeds' products there, smoothed by the kernel.
        let mut products = [[0.0; 4]; 4];
        for k in 0..found {
            let u = w.offset[k];
            let speed: [f64; 4] = cubics.map(|[v, a, d]| v + u * (a + 3.0 * d * u));
            for wheel in 0..4 {
                friction_sign[wheel] +=
                    kernel.value[k] * sign_of(speed[wheel] / friction_smoothing);
                for other in wheel..4 {
                    products[wheel][other] += kernel.value[k] * speed[wheel] * speed[other];
                }
            }
        }
        for wheel in 0..4 {
            for other in 0..wheel {
                products[wheel][other] = products[other][wheel];
            }
        }
        out.t.push(ti);
        out.index.push(offset + i);
        out.phi.push(phi);
        out.phi_dot.push(phi_dot);
        out.phi_ddot.push(phi_ddot);
        out.tau.push(tau);
        out.friction_sign.push(friction_sign);
        out.speed_products.push(products);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_of(t: &[f64], f: impl Fn(f64) -> f64, torque: impl Fn(f64) -> f64) -> IdentificationLog {
        let phi: Vec<[f64; 4]> = t.iter().map(|&s| [f(s), 2.0 * f(s), -f(s), 0.0]).collect();
        let tau: Vec<[f64; 4]> = t.iter().map(|&s| [torque(s); 4]).collect();
        IdentificationLog::from_samples("test", t, &phi, &tau, None).expect("valid log")
    }

    #[test]
    fn a_cubic_is_differentiated_exactly_on_uneven_sampling() {
        // Jittered 1 kHz times: a cubic's speed and acceleration come back to round-off (the
        // local cubic; g * a linear φ″ is its centre value), a constant torque to the midpoint
        // rule's error on the held intervals.
        let t: Vec<f64> = (0..3000)
            .map(|i| i as f64 * 1e-3 + 3e-4 * ((i as f64 * 1.7).sin()))
            .collect();
        let f = |s: f64| 0.3 + 1.5 * s - 0.8 * s * s + 0.25 * s * s * s;
        let smoothed = smooth(&log_of(&t, f, |_| 2.5), 0..t.len(), 0.01).expect("dense enough");
        assert!(smoothed.t.len() > 500);
        for (k, &s) in smoothed.t.iter().enumerate() {
            let v = 1.5 - 1.6 * s + 0.75 * s * s;
            let a = -1.6 + 1.5 * s;
            assert!((smoothed.phi_dot[k][0] - v).abs() < 1e-8, "slope at {s}");
            assert!(
                (smoothed.phi_ddot[k][0] - a).abs() < 1e-6,
                "acceleration at {s}: {} against {a}",
                smoothed.phi_ddot[k][0]
            );
            assert!((smoothed.phi_dot[k][1] - 2.0 * v).abs() < 2e-8);
            assert!(
                (smoothed.tau[k][0] - 2.5).abs() < 1e-3,
                "{}",
                smoothed.tau[k][0]
            );
            // Whole windows only: the first evaluation is half a window in.
            assert!(s - t[0] >= HALF_WINDOW && t[t.len() - 1] - s >= HALF_WINDOW);
        }
    }

    #[test]
    fn held_torques_and_accelerations_see_the_same_kernel() {
        // A unit mass driven by torques held between the samples (zero-order hold): the
        // angle is integrated exactly, piecewise quadratic. The smoothed acceleration must equal
        // the smoothed torque, whatever the kernel does to either.
        let h = 1e-3;
        let torque = |s: f64| 40.0 * (2.0 * std::f64::consts::PI * 3.0 * s).sin() + 5.0;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * h).collect();
        let (mut angle, mut speed) = (0.0, 0.0);
        let mut phi = Vec::new();
        for &s in &t {
            phi.push(angle);
            let a = torque(s);
            angle += speed * h + 0.5 * a * h * h;
            speed += a * h;
        }
        let phi4: Vec<[f64; 4]> = phi.iter().map(|&p| [p; 4]).collect();
        let tau: Vec<[f64; 4]> = t.iter().map(|&s| [torque(s); 4]).collect();
        let log = IdentificationLog::from_samples("zoh", &t, &phi4, &tau, None).expect("valid");
        let smoothed = smooth(&log, 0..t.len(), 0.01).expect("dense");
        let worst = smoothed
            .tau
            .iter()
            .zip(&smoothed.phi_ddot)
            .map(|(q, a)| (q[0] - a[0]).abs())
            .fold(0.0, f64::max);
        // 40 N m swings: agreement to 1e-4 of them.
        assert!(worst < 4e-3, "worst difference {worst}");
    }

    #[test]
    fn the_bandwidth_is_the_documented_one() {
        // Gain of the kernel on sampled sines (value output, 1 kHz): 0.96 at 4 Hz, 0.71 at
        // 11.5 Hz (the −3 dB point), 0.16 at 25 Hz: the response of (1 − s²)⁴ over ±37.5 ms.
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 1e-3).collect();
        let gain = |hz: f64| {
            let w = 2.0 * std::f64::consts::PI * hz;
            let s = smooth(&log_of(&t, |s| s, |s| (w * s).sin()), 0..t.len(), 0.01).expect("dense");
            s.tau.iter().map(|q| q[0].abs()).fold(0.0, f64::max)
        };
        assert!((gain(4.0) - 0.960).abs() < 0.01, "4 Hz: {}", gain(4.0));
        assert!((gain(11.5) - 0.707).abs() < 0.02, "11.5 Hz: {}", gain(11.5));
        assert!((gain(25.0) - 0.156).abs() < 0.02, "25 Hz: {}", gain(25.0));
    }

    #[test]
    fn sparse_sampling_is_refused_naming_the_line() {
        let t: Vec<f64> = (0..300).map(|i| i as f64 * 0.02).collect();
        let err = smooth(&log_of(&t, |s| s, |s| s), 0..t.len(), 0.01).expect_err("too sparse");
        assert!(matches!(err, LogError::TooSparse { found: 3, .. }), "{err}");
    }
}
