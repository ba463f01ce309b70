//! A rest-to-rest motion along one coordinate under a rate and an acceleration limit: the
//! time-optimal trapezoidal profile (triangular when the distance is too short to reach the
//! rate limit).
//!
//! With rate limit v and acceleration limit a over a distance L:
//! - L ≥ v²/a (trapezoid): accelerate at a for v/a, cruise at v for (L − v²/a)/v, decelerate
//!   at −a for v/a;
//! - L < v²/a (triangle): accelerate for √(L/a) up to the peak √(aL), then decelerate.
//!
//! The position is C¹ (rate continuous, zero at both ends) and its second derivative is
//! piecewise constant (a, 0, −a): finite everywhere, with jumps at the phase boundaries.

/// One rest-to-rest profile s(τ), τ ∈ [0, duration], from s = 0 to s = distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RestToRest {
    distance: f64,
    acceleration: f64,
    /// The highest rate reached: the limit, or √(aL) for a triangle.
    peak_rate: f64,
    /// Duration of each of the ramps (up and down), s.
    ramp: f64,
    /// Duration of the cruise at `peak_rate` (0 for a triangle), s.
    cruise: f64,
}

impl RestToRest {
    /// The profile over `distance` ≥ 0 with limits `max_rate` > 0 and `max_acceleration` > 0
    /// (validated by the caller; a zero distance gives a zero duration).
    pub(crate) fn new(distance: f64, max_rate: f64, max_acceleration: f64) -> Self {
        let (peak_rate, cruise) = if distance * max_acceleration >= max_rate * max_rate {
            (
                max_rate,
                (distance - max_rate * max_rate / max_acceleration) / max_rate,
            )
        } else {
            ((distance * max_acceleration).sqrt(), 0.0)
        };
        Self {
            distance,
            acceleration: max_acceleration,
            peak_rate,
            ramp: peak_rate / max_acceleration,
            cruise,
        }
    }

    /// Total duration, s.
    pub(crate) fn duration(&self) -> f64 {
        2.0 * self.ramp + self.cruise
    }

    /// The distance covered.
    pub(crate) fn distance(&self) -> f64 {
        self.distance
    }

    /// (s, ṡ, s̈) at local time τ, clamped to [0, duration]. The deceleration ramp is written
    /// from the end (s = L − a r²/2 with r the time left), so that s = L and ṡ = 0 exactly at
    /// the end, whatever the rounding of the ramps' durations.
    pub(crate) fn eval(&self, tau: f64) -> [f64; 3] {
        let a = self.acceleration;
        let tau = tau.clamp(0.0, self.duration());
        if tau < self.ramp {
            [0.5 * a * tau * tau, a * tau, a]
        } else if tau < self.ramp + self.cruise {
            [
                0.5 * a * self.ramp * self.ramp + self.peak_rate * (tau - self.ramp),
                self.peak_rate,
                0.0,
            ]
        } else {
            let left = (self.duration() - tau).max(0.0);
            [self.distance - 0.5 * a * left * left, a * left, -a]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RestToRest;

    #[test]
    fn trapezoid_reaches_the_rate_limit_and_covers_the_distance() {
        // 1 m at 0.5 m/s and 0.5 m/s²: 1 s up (0.25 m), 1 s cruise (0.5 m), 1 s down.
        let p = RestToRest::new(1.0, 0.5, 0.5);
        assert!((p.duration() - 3.0).abs() < 1e-15);
        assert_eq!(p.eval(0.0), [0.0, 0.0, 0.5]);
        let [s, v, a] = p.eval(1.5);
        assert!((s - 0.5).abs() < 1e-15 && v == 0.5 && a == 0.0);
        assert_eq!(p.eval(3.0), [1.0, 0.0, -0.5]);
        assert_eq!(p.eval(7.0), [1.0, 0.0, -0.5]);
    }

    #[test]
    fn short_distance_gives_a_triangle_below_the_rate_limit() {
        // 0.1 m at 0.5 m/s² cannot reach 0.5 m/s: peak √(0.05) at √(0.2) s.
        let p = RestToRest::new(0.1, 0.5, 0.5);
        let half = 0.2_f64.sqrt();
        assert!((p.duration() - 2.0 * half).abs() < 1e-15);
        let [s, v, _] = p.eval(half);
        // Either side of the ramp's end (rounding decides which branch): a few ulps of 0.1.
        assert!((s - 0.05).abs() < 1e-15 && (v - 0.05_f64.sqrt()).abs() < 1e-15);
        assert!(v < 0.5);
    }

    #[test]
    fn zero_distance_takes_no_time() {
        let p = RestToRest::new(0.0, 1.0, 1.0);
        assert_eq!(p.duration(), 0.0);
        assert_eq!(p.eval(0.0)[..2], [0.0, 0.0]);
    }
}
