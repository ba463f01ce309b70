//! Adaptive Dormand–Prince RK5(4) integration with FSAL (`ode45`), generic over the state.
//!
//! * [`dopri5_step`]: one step of the Dormand–Prince pair (Hairer, Nørsett & Wanner, *Solving
//!   Ordinary Differential Equations I*, table II.5.2): the fifth-order solution, the derivative
//!   at its end point (first stage of the next step, "first same as last") and the embedded
//!   error estimate (fifth- minus fourth-order solution).
//! * [`dopri5_integrate`]: the adaptive driver on [t0, t_end]: HNW's scaled RMS error norm,
//!   HNW's initial step selection, and the step-size controller
//!   h_new = h · clamp(0.9 · err^(−1/5), 0.2, 10) (not above 1 right after a rejection), steps
//!   capped at `max_step` and clipped to end exactly at t_end; a step below 16 ε |t| is
//!   [`SimError::StepSizeTooSmall`], more than `max_steps` attempts [`SimError::TooManySteps`].
//!
//! The simulator drives the same machinery ([`Adaptive`]) with a fallible right-hand side (the
//! closed loop, whose stage evaluations check for divergence).

use std::convert::Infallible;

use nalgebra::SVector;

use crate::error::SimError;
use crate::rk4::OdeState;
use crate::settings::DormandPrinceSettings;
use crate::state::PlantState;

/// A state whose components can be read: what the error norm of the adaptive integrator needs
/// on top of [`OdeState`].
pub trait OdeVector: OdeState {
    /// Number of components n.
    const DIM: usize;
    /// Component i (0 ≤ i < n).
    fn component(&self, i: usize) -> f64;
}

impl OdeVector for f64 {
    const DIM: usize = 1;
    #[inline]
    fn component(&self, _i: usize) -> f64 {
        *self
    }
}

impl<const D: usize> OdeVector for SVector<f64, D> {
    const DIM: usize = D;
    #[inline]
    fn component(&self, i: usize) -> f64 {
        self[i]
    }
}

/// The error norm sees the six components (q, q̇) of the dynamics only: the wheel angles are a
/// quadrature of the wheel speeds (nothing depends on them), so the step sizes are those of
/// the dynamics and q, q̇ are the same with or without them.
impl OdeVector for PlantState {
    const DIM: usize = 6;
    #[inline]
    fn component(&self, i: usize) -> f64 {
        if i < 3 { self.q[i] } else { self.q_dot[i - 3] }
    }
}

// The Dormand–Prince tableau (HNW I, table II.5.2). Stage nodes c₂..c₇.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights b (= the seventh stage's row, b₂ = b₇ = 0).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights e = b − b̂ (b̂ the fourth-order weights 5179/57600, 0, 7571/16695, 393/640,
// −92097/339200, 187/2100, 1/40).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Safety factor of the step-size controller.
const SAFETY: f64 = 0.9;
/// Smallest step-size factor per step.
const MIN_FACTOR: f64 = 0.2;
/// Largest step-size factor per step.
const MAX_FACTOR: f64 = 10.0;
/// Right-hand-side evaluations per step (FSAL: the first stage is the previous step's last).
const EVALUATIONS_PER_STEP: usize = 6;

/// The result of one Dormand–Prince step of length h from (t, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Step<S> {
    /// The fifth-order solution y(t + h).
    pub y: S,
    /// f(t + h, y): the derivative at the new point, the first stage of the next step (FSAL).
    pub f_new: S,
    /// The error estimate h Σ (bᵢ − b̂ᵢ) kᵢ: fifth- minus fourth-order solution.
    pub error: S,
}

/// One Dormand–Prince RK5(4) step of length `h` from `(t, y)` for `ẏ = f(t, y)`, given
/// `f0 = f(t, y)` (FSAL: the previous step's [`Dopri5Step::f_new`]). Six evaluations of `f`.
///
/// The local error of `y` is O(h⁶), the global error over a fixed interval at a fixed step
/// O(h⁵) (checked by the tests), and [`Dopri5Step::error`] is O(h⁵).
///
/// ```
/// use mecanum_sim::dopri5_step;
/// // ẏ = -y from y(0) = 1: one step of h = 0.1 matches e^{-0.1} to about 1e-9.
/// let f = |_t: f64, y: &f64| -y;
/// let step = dopri5_step(f, 0.0, &1.0, &-1.0, 0.1);
/// assert!((step.y - (-0.1f64).exp()).abs() < 1e-9);
/// assert_eq!(step.f_new, -step.y);
/// assert!(step.error.abs() < 1e-6);
/// ```
pub fn dopri5_step<S: OdeState>(
    mut f: impl FnMut(f64, &S) -> S,
    t: f64,
    y: &S,
    f0: &S,
    h: f64,
) -> Dopri5Step<S> {
    let mut infallible = |t: f64, y: &S| Ok::<S, Infallible>(f(t, y));
    match try_dopri5_step(&mut infallible, t, y, f0, h) {
        Ok(step) => step,
        Err(never) => match never {},
    }
}

/// [`dopri5_step`] with a fallible right-hand side: the first error stops the step.
#[inline]
pub(crate) fn try_dopri5_step<S: OdeState, E>(
    f: &mut impl FnMut(f64, &S) -> Result<S, E>,
    t: f64,
    y: &S,
    k1: &S,
    h: f64,
) -> Result<Dopri5Step<S>, E> {
    let k2 = f(t + C2 * h, &y.add_scaled(k1, h * A21))?;
    let k3 = f(
        t + C3 * h,
        &y.add_scaled(k1, h * A31).add_scaled(&k2, h * A32),
    )?;
    let k4 = f(
        t + C4 * h,
        &y.add_scaled(k1, h * A41)
            .add_scaled(&k2, h * A42)
            .add_scaled(&k3, h * A43),
    )?;
    let k5 = f(
        t + C5 * h,
        &y.add_scaled(k1, h * A51)
            .add_scaled(&k2, h * A52)
            .add_scaled(&k3, h * A53)
            .add_scaled(&k4, h * A54),
    )?;
    let k6 = f(
        t + h,
        &y.add_scaled(k1, h * A61)
            .add_scaled(&k2, h * A62)
            .add_scaled(&k3, h * A63)
            .add_scaled(&k4, h * A64)
            .add_scaled(&k5, h * A65),
    )?;
    let y_new = y
        .add_scaled(k1, h * B1)
        .add_scaled(&k3, h * B3)
        .add_scaled(&k4, h * B4)
        .add_scaled(&k5, h * B5)
        .add_scaled(&k6, h * B6);
    let k7 = f(t + h, &y_new)?;
    // The error vector, accumulated from a zero state (0·k₁ is zero for finite k₁; a non-finite
    // k₁ makes the estimate non-finite, which is what the driver needs to see).
    let zero = k1.add_scaled(k1, -1.0);
    let error = zero
        .add_scaled(k1, h * E1)
        .add_scaled(&k3, h * E3)
        .add_scaled(&k4, h * E4)
        .add_scaled(&k5, h * E5)
        .add_scaled(&k6, h * E6)
        .add_scaled(&k7, h * E7);
    Ok(Dopri5Step {
        y: y_new,
        f_new: k7,
        error,
    })
}

/// Work done by an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegrationStats {
    /// Accepted steps (the log has `accepted_steps + 1` rows).
    pub accepted_steps: usize,
    /// Rejected steps (error estimate above the tolerance, or not finite).
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side (with the simulator's closed loop: of the
    /// controller and the forward dynamics).
    pub evaluations: usize,
}

/// HNW's scaled RMS norm of `error`: √(1/n Σ (errᵢ / scᵢ)²), scᵢ = atol + rtol · max(|yᵢ|, |ŷᵢ|).
#[inline]
fn error_norm<S: OdeVector>(error: &S, y: &S, y_new: &S, abs_tol: f64, rel_tol: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..S::DIM {
        let scale = abs_tol + rel_tol * y.component(i).abs().max(y_new.component(i).abs());
        let r = error.component(i) / scale;
        sum += r * r;
    }
    (sum / S::DIM as f64).sqrt()
}

/// Scaled RMS norm of `v` with scᵢ = atol + rtol · |yᵢ| (initial step selection).
fn initial_norm<S: OdeVector>(v: &S, y: &S, abs_tol: f64, rel_tol: f64) -> f64 {
    error_norm(v, y, y, abs_tol, rel_tol)
}

/// The adaptive Dormand–Prince driver: the current point, the derivative there (FSAL), the
/// next step to try and the work done so far.
#[derive(Debug, Clone)]
pub(crate) struct Adaptive<S> {
    t: f64,
    y: S,
    f: S,
    h: f64,
    t_end: f64,
    settings: DormandPrinceSettings,
    max_step: f64,
    last_rejected: bool,
    stats: IntegrationStats,
}

impl<S: OdeVector> Adaptive<S> {
    /// Starts at `(t0, y0)` with `f0 = f(t0, y0)`, choosing the first step by HNW's algorithm
    /// (II.4; one more evaluation of `f`). `settings` must be valid and t_end > t0.
    pub(crate) fn start(
        f: &mut impl FnMut(f64, &S) -> Result<S, SimError>,
        t0: f64,
        y0: S,
        f0: S,
        t_end: f64,
        settings: &DormandPrinceSettings,
    ) -> Result<Self, SimError> {
        let (atol, rtol) = (settings.abs_tol, settings.rel_tol);
        let max_step = settings.max_step_for(t_end - t0);
        // d0 = ‖y0‖, d1 = ‖f0‖; h0 = 0.01 d0 / d1 (or 1e-6 when either is tiny).
        let d0 = initial_norm(&y0, &y0, atol, rtol);
        let d1 = initial_norm(&f0, &y0, atol, rtol);
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(max_step).min(t_end - t0);
        if !(h0.is_finite() && h0 > 0.0) {
            h0 = 1e-6f64.min(max_step).min(t_end - t0);
        }
        // One explicit Euler step; d2 = ‖f1 − f0‖ / h0 estimates the second derivative.
        let f1 = f(t0 + h0, &y0.add_scaled(&f0, h0))?;
        let d2 = initial_norm(&f1.add_scaled(&f0, -1.0), &y0, atol, rtol) / h0;
        let d12 = d1.max(d2);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(1.0 / 5.0)
        };
        let mut h = (100.0 * h0).min(h1).min(max_step);
        if !(h.is_finite() && h > 0.0) {
            h = h0;
        }
        Ok(Self {
            t: t0,
            y: y0,
            f: f0,
            h,
            t_end,
            settings: *settings,
            max_step,
            last_rejected: false,
            stats: IntegrationStats {
                accepted_steps: 0,
                rejected_steps: 0,
                evaluations: 2,
            },
        })
    }

    /// The current time (the end of the last accepted step).
    #[inline]
    pub(crate) fn t(&self) -> f64 {
        self.t
    }

    /// The current state.
    #[inline]
    pub(crate) fn y(&self) -> &S {
        &self.y
    }

    /// Whether the run has reached t_end.
    #[inline]
    pub(crate) fn finished(&self) -> bool {
        self.t >= self.t_end
    }

    /// The work done so far.
    #[inline]
    pub(crate) fn stats(&self) -> IntegrationStats {
        self.stats
    }

    /// Takes steps until one is accepted (the last one ends exactly at t_end); the last
    /// evaluation of `f` is then f(t, y) at the new point (FSAL).
    ///
    /// # Errors
    /// Whatever `f` returns; [`SimError::TooManySteps`] when `max_steps` attempts have been
    /// made; [`SimError::StepSizeTooSmall`] when the step falls below 16 ε |t|.
    pub(crate) fn advance(
        &mut self,
        f: &mut impl FnMut(f64, &S) -> Result<S, SimError>,
    ) -> Result<(), SimError> {
        let (atol, rtol) = (self.settings.abs_tol, self.settings.rel_tol);
        loop {
            let attempts = self.stats.accepted_steps + self.stats.rejected_steps;
            if attempts >= self.settings.max_steps {
                return Err(SimError::TooManySteps {
                    time: self.t,
                    steps: attempts,
                });
            }
            let remaining = self.t_end - self.t;
            let mut h = self.h.min(self.max_step);
            // Stretch the step to the end rather than leave a sliver of < 1 % of it (HNW).
            let last = 1.01 * h >= remaining;
            if last {
                h = remaining;
            }
            let h_min = 16.0 * f64::EPSILON * self.t.abs();
            if !(h > h_min && h > 0.0) {
                return Err(SimError::StepSizeTooSmall {
                    time: self.t,
                    step: h,
                });
            }
            let step = try_dopri5_step(f, self.t, &self.y, &self.f, h)?;
            self.stats.evaluations += EVALUATIONS_PER_STEP;
            let err = error_norm(&step.error, &self.y, &step.y, atol, rtol);
            if err <= 1.0 {
                let mut factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    (SAFETY * err.powf(-0.2)).clamp(MIN_FACTOR, MAX_FACTOR)
                };
                if self.last_rejected {
                    factor = factor.min(1.0);
                }
                self.t = if last { self.t_end } else { self.t + h };
                self.y = step.y;
                self.f = step.f_new;
                self.h = h * factor;
                self.last_rejected = false;
                self.stats.accepted_steps += 1;
                return Ok(());
            }
            // Rejected (err > 1, or NaN: a stage left the domain of f). Shrink and retry.
            let factor = if err.is_finite() {
                (SAFETY * err.powf(-0.2)).clamp(MIN_FACTOR, 1.0)
            } else {
                MIN_FACTOR
            };
            self.h = h * factor;
            self.last_rejected = true;
            self.stats.rejected_steps += 1;
        }
    }
}

/// Integrates `ẏ = f(t, y)` from `(t0, y0)` to `t_end` (> t0) with the adaptive Dormand–Prince
/// method (see the module documentation), returning the state at t_end and the work done.
/// `settings.max_step = None` means (t_end − t0) / 10.
///
/// # Errors
/// [`SimError::InvalidSetting`] for invalid `settings` or t_end ≤ t0 (named `t_end`);
/// [`SimError::TooManySteps`]; [`SimError::StepSizeTooSmall`].
///
/// ```
/// use mecanum_sim::{DormandPrinceSettings, dopri5_integrate};
/// // ẏ = -y over [0, 2] at rel_tol 1e-8: close to e^{-2}, in a few dozen steps.
/// let settings = DormandPrinceSettings { rel_tol: 1e-8, abs_tol: 1e-10, ..DormandPrinceSettings::ode45() };
/// let (y, stats) = dopri5_integrate(|_t, y: &f64| -y, 0.0, 1.0, 2.0, &settings)?;
/// assert!((y - (-2.0f64).exp()).abs() < 1e-8);
/// assert!(stats.accepted_steps < 100);
/// # Ok::<(), mecanum_sim::SimError>(())
/// ```
pub fn dopri5_integrate<S: OdeVector>(
    mut f: impl FnMut(f64, &S) -> S,
    t0: f64,
    y0: S,
    t_end: f64,
    settings: &DormandPrinceSettings,
) -> Result<(S, IntegrationStats), SimError> {
    settings.validate()?;
    if !(t_end.is_finite() && t0.is_finite() && t_end > t0) {
        return Err(SimError::InvalidSetting {
            name: "t_end",
            value: t_end,
            expected: "a finite end time after t0",
        });
    }
    let mut rhs = |t: f64, y: &S| Ok::<S, SimError>(f(t, y));
    let f0 = rhs(t0, &y0)?;
    let mut driver = Adaptive::start(&mut rhs, t0, y0, f0, t_end, settings)?;
    while !driver.finished() {
        driver.advance(&mut rhs)?;
    }
    Ok((*driver.y(), driver.stats()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_is_consistent() {
        // Row sums equal the nodes; b and b̂ sum to one (e sums to zero).
        let close = |a: f64, b: f64| (a - b).abs() < 1e-15;
        assert!(close(A21, C2));
        assert!(close(A31 + A32, C3));
        assert!(close(A41 + A42 + A43, C4));
        assert!(close(A51 + A52 + A53 + A54, C5));
        assert!(close(A61 + A62 + A63 + A64 + A65, 1.0));
        assert!(close(B1 + B3 + B4 + B5 + B6, 1.0));
        assert!(close(E1 + E3 + E4 + E5 + E6 + E7, 0.0));
        // Fourth-order weights b̂ = b − e.
        let b_hat = [B1 - E1, -0.0, B3 - E3, B4 - E4, B5 - E5, B6 - E6, -E7];
        let expected = [
            5179.0 / 57600.0,
            0.0,
            7571.0 / 16695.0,
            393.0 / 640.0,
            -92097.0 / 339200.0,
            187.0 / 2100.0,
            1.0 / 40.0,
        ];
        for (a, b) in b_hat.iter().zip(expected) {
            assert!(close(*a, b), "{a} vs {b}");
        }
    }

    #[test]
    fn error_norm_is_scaled_rms() {
        let y = nalgebra::Vector2::new(1.0, -3.0);
        let y_new = nalgebra::Vector2::new(2.0, 0.0);
        let err = nalgebra::Vector2::new(0.1, 0.2);
        // sc = (1e-3 + 0.1·2, 1e-3 + 0.1·3)
        let expected = ((0.1f64 / 0.201).powi(2) / 2.0 + (0.2f64 / 0.301).powi(2) / 2.0).sqrt();
        assert!((error_norm(&err, &y, &y_new, 1e-3, 0.1) - expected).abs() < 1e-15);
    }
}
