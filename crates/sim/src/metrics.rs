//! Per-run metrics, accumulated on the fly (no log needed).

use nalgebra::{Vector3, Vector4};

/// Summary of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// The paper's objective (section 3.2): √(1/N Σ (e_x² + e_y² + e_θ²)) over all N logged rows
    /// (t = 0 included), with e from equation 34 and e_θ wrapped to (−π, π]. Mixed units (m and
    /// rad), exactly as in the paper.
    ///
    /// With the fixed-step integrator (RK4) every row has the same weight, as above. With the
    /// adaptive one (Dormand–Prince, [`MetricsAccumulator::time_weighted`]) the rows are not
    /// equally spaced, and the mean is weighted by time: row k by the length t_{k+1} − t_k of
    /// the step that follows it, the last row by the length of the last step,
    /// √(Σ w_k ‖e_k‖² / Σ w_k). On an equally spaced grid both are the same mean.
    pub objective: f64,
    /// max |e| per axis (x m, y m, θ rad) over the whole run.
    pub max_abs_error: [f64; 3],
    /// |e| per axis at the last row (t = duration).
    pub final_abs_error: [f64; 3],
    /// max |e| per axis over the rows with t ≥ settling_time.
    pub settled_max_abs_error: [f64; 3],
    /// Smallest applied wheel torque (after saturation) over all wheels and rows, N m.
    pub torque_min: f64,
    /// Largest applied wheel torque (after saturation) over all wheels and rows, N m.
    pub torque_max: f64,
    /// Smallest wheel speed φ̇_i over all wheels and rows, rad/s.
    pub wheel_speed_min: f64,
    /// Largest wheel speed φ̇_i over all wheels and rows, rad/s.
    pub wheel_speed_max: f64,
    /// Number of integration steps (the log has `steps + 1` rows).
    pub steps: usize,
    /// Control effort ∫₀ᵀ ‖τ‖² dt over the run, N² m² s, with τ the applied torques (after
    /// saturation): the left-rectangle rule over the rows, Σ_{k<N} (t_{k+1} − t_k) ‖τ_k‖² (the
    /// same per-row step weights as the time-weighted objective; the last row's torques are
    /// applied over no interval). With RK4 the torques are held constant over each step, so
    /// this is the exact integral of the applied torques; with Dormand–Prince (continuous-time
    /// control) it is a first-order quadrature on the accepted steps. Zero with fewer than two
    /// rows.
    pub effort: f64,
    /// Per wheel, the number of integration steps whose held (RK4) or row (Dormand–Prince)
    /// command was saturated, |τ_commanded,i| > bound_i (see
    /// [`crate::ActuatorLimits`]); the last row is applied over no interval and not counted.
    /// All zero without actuator limits.
    pub saturated_steps: [usize; 4],
    /// Per wheel, the time the command was saturated, s: Σ_{k<N} (t_{k+1} − t_k) over the
    /// saturated rows (the same left-rectangle weights as `effort`).
    pub saturated_time: [f64; 4],
    /// The number of integration steps whose held (RK4) or row (Dormand–Prince) wheel-speed
    /// command of the outer loop was beyond the wheel-speed limit, so that the control step
    /// desaturated it (`actuator.max_wheel_speed`; see [`crate::WheelSpeedLimit`]); the last
    /// row is not counted. 0 without a limit. `None` when the simulator cannot see the
    /// controller's outer loop (a controller that is not its control step,
    /// [`crate::Controller::as_control_step`]), and from [`MetricsAccumulator::finish`] alone.
    pub wheel_speed_desaturated_steps: Option<usize>,
}

impl Metrics {
    /// Per wheel, `saturated_steps` / `steps` (0 for a run of no step).
    pub fn saturated_fraction_of_steps(&self) -> [f64; 4] {
        core::array::from_fn(|i| {
            if self.steps == 0 {
                0.0
            } else {
                self.saturated_steps[i] as f64 / self.steps as f64
            }
        })
    }

    /// `wheel_speed_desaturated_steps` / `steps` (0 for a run of no step); `None` when not
    /// observed.
    pub fn wheel_speed_desaturated_fraction(&self) -> Option<f64> {
        self.wheel_speed_desaturated_steps.map(|n| {
            if self.steps == 0 {
                0.0
            } else {
                n as f64 / self.steps as f64
            }
        })
    }

    /// The peak applied wheel torque magnitude max |τᵢ| over all wheels and rows, N m:
    /// max(−`torque_min`, `torque_max`).
    pub fn peak_abs_torque(&self) -> f64 {
        (-self.torque_min).max(self.torque_max)
    }
}

/// Accumulates [`Metrics`] one row at a time, in row order (deterministic summation order).
///
/// ```
/// use mecanum_sim::MetricsAccumulator;
/// use nalgebra::{Vector3, Vector4};
/// let mut acc = MetricsAccumulator::new(0.5);
/// acc.push(0.0, &Vector3::new(0.3, 0.0, 0.4), &Vector4::repeat(1.0), &Vector4::zeros());
/// acc.push(1.0, &Vector3::zeros(), &Vector4::repeat(-1.0), &Vector4::repeat(2.0));
/// let m = acc.finish();
/// assert!((m.objective - (0.25f64 / 2.0).sqrt()).abs() < 1e-15);
/// assert_eq!(m.settled_max_abs_error, [0.0; 3]);
/// assert_eq!((m.torque_min, m.torque_max), (-1.0, 1.0));
/// assert_eq!(m.steps, 1);
/// // Effort: the first row's torques (‖τ‖² = 4) held for the 1 s until the second row.
/// assert_eq!(m.effort, 4.0);
/// assert_eq!(m.peak_abs_torque(), 1.0);
/// ```
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    settling_time: f64,
    time_weighted: bool,
    rows: usize,
    sum_squared_error: f64,
    /// Σ (t_{k+1} − t_k) ‖e_k‖² over the rows before the last (time-weighted objective).
    weighted_squared_error: f64,
    /// Σ (t_{k+1} − t_k) over the rows before the last (time-weighted objective).
    weight: f64,
    /// Length of the last step, t_N − t_{N−1}.
    last_step: f64,
    /// Σ (t_{k+1} − t_k) ‖τ_k‖².
    effort: f64,
    /// t, ‖e‖² and ‖τ‖² of the last row pushed.
    last_t: f64,
    last_squared_error: f64,
    last_squared_torque: f64,
    max_abs_error: [f64; 3],
    final_abs_error: [f64; 3],
    settled_max_abs_error: [f64; 3],
    torque_min: f64,
    torque_max: f64,
    wheel_speed_min: f64,
    wheel_speed_max: f64,
    /// Saturation flags of the last row pushed.
    last_saturated: [bool; 4],
    saturated_steps: [usize; 4],
    saturated_time: [f64; 4],
}

impl MetricsAccumulator {
    /// An empty accumulator whose "settled" window starts at `settling_time` (s); the objective
    /// weighs every row the same (fixed-step integration, the paper's formula).
    pub fn new(settling_time: f64) -> Self {
        Self {
            settling_time,
            time_weighted: false,
            rows: 0,
            sum_squared_error: 0.0,
            weighted_squared_error: 0.0,
            weight: 0.0,
            last_step: 0.0,
            effort: 0.0,
            last_t: 0.0,
            last_squared_error: 0.0,
            last_squared_torque: 0.0,
            max_abs_error: [0.0; 3],
            final_abs_error: [0.0; 3],
            settled_max_abs_error: [0.0; 3],
            torque_min: f64::INFINITY,
            torque_max: f64::NEG_INFINITY,
            wheel_speed_min: f64::INFINITY,
            wheel_speed_max: f64::NEG_INFINITY,
            last_saturated: [false; 4],
            saturated_steps: [0; 4],
            saturated_time: [0.0; 4],
        }
    }

    /// An empty accumulator like [`MetricsAccumulator::new`] whose objective weighs each row by
    /// time (the step that follows it; the last row by the last step), for rows that are not
    /// equally spaced (adaptive integration). See [`Metrics::objective`].
    ///
    /// ```
    /// use mecanum_sim::MetricsAccumulator;
    /// use nalgebra::{Vector3, Vector4};
    /// let mut acc = MetricsAccumulator::time_weighted(0.0);
    /// let tau = Vector4::zeros();
    /// let w = Vector4::zeros();
    /// acc.push(0.0, &Vector3::new(1.0, 0.0, 0.0), &tau, &w); // weight 3 (step to t = 3)
    /// acc.push(3.0, &Vector3::zeros(), &tau, &w); // weight 1 (step to t = 4)
    /// acc.push(4.0, &Vector3::zeros(), &tau, &w); // weight 1 (the last step)
    /// assert!((acc.finish().objective - (3.0f64 / 5.0).sqrt()).abs() < 1e-15);
    /// ```
    pub fn time_weighted(settling_time: f64) -> Self {
        Self {
            time_weighted: true,
            ..Self::new(settling_time)
        }
    }

    /// Adds one log row: time t (s, not before the previous row's), pose error e (eq. 34,
    /// θ wrapped), applied torques (N m) and wheel speeds (rad/s). The previous row's torques
    /// count in the effort over [t_prev, t].
    #[inline]
    pub fn push(
        &mut self,
        t: f64,
        error: &Vector3<f64>,
        torques: &Vector4<f64>,
        wheel_speeds: &Vector4<f64>,
    ) {
        self.push_with_saturation(t, error, torques, wheel_speeds, [false; 4]);
    }

    /// [`MetricsAccumulator::push`] for a row whose command was saturated on the wheels flagged
    /// in `saturated`: they count in [`Metrics::saturated_steps`] and
    /// [`Metrics::saturated_time`] over [t, t_next].
    #[inline(always)]
    pub fn push_with_saturation(
        &mut self,
        t: f64,
        error: &Vector3<f64>,
        torques: &Vector4<f64>,
        wheel_speeds: &Vector4<f64>,
        saturated: [bool; 4],
    ) {
        let squared_error = error.norm_squared();
        if self.rows > 0 {
            let dt = t - self.last_t;
            self.effort += dt * self.last_squared_torque;
            // One test of the four flags (none is set without actuator limits) before the loop.
            if self.last_saturated != [false; 4] {
                for wheel in 0..4 {
                    if self.last_saturated[wheel] {
                        self.saturated_steps[wheel] += 1;
                        self.saturated_time[wheel] += dt;
                    }
                }
            }
            if self.time_weighted {
                self.weighted_squared_error += dt * self.last_squared_error;
                self.weight += dt;
                self.last_step = dt;
            }
        }
        self.last_t = t;
        self.last_squared_error = squared_error;
        self.last_squared_torque = torques.norm_squared();
        self.last_saturated = saturated;
        self.rows += 1;
        self.sum_squared_error += squared_error;
        let settled = t >= self.settling_time;
        for axis in 0..3 {
            let e = error[axis].abs();
            self.max_abs_error[axis] = running_max(self.max_abs_error[axis], e);
            self.final_abs_error[axis] = e;
            if settled {
                self.settled_max_abs_error[axis] = running_max(self.settled_max_abs_error[axis], e);
            }
        }
        for wheel in 0..4 {
            self.torque_min = running_min(self.torque_min, torques[wheel]);
            self.torque_max = running_max(self.torque_max, torques[wheel]);
            self.wheel_speed_min = running_min(self.wheel_speed_min, wheel_speeds[wheel]);
            self.wheel_speed_max = running_max(self.wheel_speed_max, wheel_speeds[wheel]);
        }
    }

    /// The metrics of the rows pushed so far; `steps` is the number of rows minus one.
    /// With no row at all, every figure is zero.
    pub fn finish(&self) -> Metrics {
        if self.rows == 0 {
            return Metrics {
                objective: 0.0,
                max_abs_error: [0.0; 3],
                final_abs_error: [0.0; 3],
                settled_max_abs_error: [0.0; 3],
                torque_min: 0.0,
                torque_max: 0.0,
                wheel_speed_min: 0.0,
                wheel_speed_max: 0.0,
                steps: 0,
                effort: 0.0,
                saturated_steps: [0; 4],
                saturated_time: [0.0; 4],
                wheel_speed_desaturated_steps: None,
            };
        }
        let total_weight = self.weight + self.last_step;
        let objective = if self.time_weighted && total_weight > 0.0 {
            ((self.weighted_squared_error + self.last_step * self.last_squared_error)
                / total_weight)
                .sqrt()
        } else {
            (self.sum_squared_error / self.rows as f64).sqrt()
        };
        Metrics {
            objective,
            max_abs_error: self.max_abs_error,
            final_abs_error: self.final_abs_error,
            settled_max_abs_error: self.settled_max_abs_error,
            torque_min: self.torque_min,
            torque_max: self.torque_max,
            wheel_speed_min: self.wheel_speed_min,
            wheel_speed_max: self.wheel_speed_max,
            steps: self.rows - 1,
            effort: self.effort,
            saturated_steps: self.saturated_steps,
            saturated_time: self.saturated_time,
            wheel_speed_desaturated_steps: None,
        }
    }
}

/// `max.max(x)` for a running maximum that is never NaN (it starts at 0 or −∞ and only ever
/// takes non-NaN values): a NaN `x` leaves it alone, as `f64::max` does, and so does an `x`
/// equal to it (x86's `maxsd` order, which is what `f64::max` compiles to here), but without
/// the NaN fix-up of the general `f64::max` (one compare-and-select instead of five
/// instructions: the metrics are accumulated at every step).
#[inline(always)]
fn running_max(max: f64, x: f64) -> f64 {
    if x > max { x } else { max }
}

/// `min.min(x)` for a running minimum that is never NaN (see [`running_max`]).
#[inline(always)]
fn running_min(min: f64, x: f64) -> f64 {
    if x < min { x } else { min }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_accumulator_is_all_zero() {
        let m = MetricsAccumulator::new(1.0).finish();
        assert_eq!(m.objective, 0.0);
        assert_eq!(m.steps, 0);
    }

    #[test]
    fn running_extrema_agree_with_f64_max_and_min() {
        let values = [
            0.0,
            -0.0,
            1.5,
            -2.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-300,
        ];
        for &m in values.iter().filter(|m| !m.is_nan()) {
            for &x in &values {
                assert_eq!(running_max(m, x), m.max(x), "{m} {x}");
                assert_eq!(running_min(m, x), m.min(x), "{m} {x}");
            }
        }
        // NaN rows leave the extrema alone.
        let mut acc = MetricsAccumulator::new(0.0);
        acc.push(
            0.0,
            &Vector3::new(f64::NAN, 1.0, 0.0),
            &Vector4::new(f64::NAN, 1.0, -1.0, 0.0),
            &Vector4::repeat(f64::NAN),
        );
        let m = acc.finish();
        assert_eq!(m.max_abs_error[1], 1.0);
        assert_eq!(m.max_abs_error[0], 0.0);
        assert_eq!((m.torque_min, m.torque_max), (-1.0, 1.0));
        assert_eq!(
            (m.wheel_speed_min, m.wheel_speed_max),
            (f64::INFINITY, f64::NEG_INFINITY)
        );
    }

    #[test]
    fn maxima_finals_and_window() {
        let mut acc = MetricsAccumulator::new(2.0);
        let rows = [
            (0.0, Vector3::new(-3.0, 1.0, 0.5)),
            (1.0, Vector3::new(0.5, -2.0, 0.1)),
            (2.0, Vector3::new(0.2, 0.1, -0.3)),
            (3.0, Vector3::new(-0.1, 0.05, 0.0)),
        ];
        for (i, (t, e)) in rows.iter().enumerate() {
            let torque = Vector4::new(i as f64, -(i as f64), 0.5, 0.0);
            let speeds = Vector4::new(10.0 * i as f64, 0.0, -1.0, 2.0);
            acc.push(*t, e, &torque, &speeds);
        }
        let m = acc.finish();
        assert_eq!(m.max_abs_error, [3.0, 2.0, 0.5]);
        assert_eq!(m.final_abs_error, [0.1, 0.05, 0.0]);
        assert_eq!(m.settled_max_abs_error, [0.2, 0.1, 0.3]);
        assert_eq!((m.torque_min, m.torque_max), (-3.0, 3.0));
        assert_eq!((m.wheel_speed_min, m.wheel_speed_max), (-1.0, 30.0));
        let sum: f64 = rows.iter().map(|(_, e)| e.norm_squared()).sum();
        assert!((m.objective - (sum / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(m.steps, 3);
    }
}
