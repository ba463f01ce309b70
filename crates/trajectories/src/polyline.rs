//! A path authored as straight segments between points, driven rest to rest: each segment
//! with the time-optimal trapezoidal speed profile under a speed and an acceleration limit,
//! stopping at every corner.
//!
//! The motion is a sequence of phases starting at t = 0: segment 1, (a turn at corner 1),
//! segment 2, … Each phase starts and ends at rest, so the reference is continuous in pose
//! and velocity (zero at t = 0, at every corner and at the end); its acceleration is
//! piecewise constant (±`max_acceleration` on the ramps, 0 when cruising), finite everywhere
//! and jumping at the phase boundaries. Before t = 0 the first point is held, after the last
//! phase the last point is held (at rest, heading frozen).
//!
//! Heading:
//! - [`PolylineHeading::Fixed`]: θ_d constant; the corners are instantaneous stops (no turn
//!   phases).
//! - [`PolylineHeading::Tangent`]: θ_d is the direction of the segment being driven
//!   (constant along it, θ̇_d = 0). At each corner the point stays put while θ_d turns from
//!   one segment's direction to the next, the shorter way (an exact reversal turns by π, its
//!   sign decided by rounding), with the same rest-to-rest profile under the turn-rate and
//!   turn-acceleration limits. θ_d is unwrapped: continuous over any number of turns.

use crate::error::{TrajectoryError, positive};
use crate::heading::{self, Heading, PlanarMotion};
use crate::profile::RestToRest;
use crate::{Reference, Trajectory};
use nalgebra::Vector3;

/// The translation limits of a [`Polyline`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolylineLimits {
    /// Largest speed along a segment, m/s.
    pub max_speed: f64,
    /// Largest acceleration (and deceleration) along a segment, m/s².
    pub max_acceleration: f64,
}

/// How θ_d follows a [`Polyline`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolylineHeading {
    /// θ_d = θ₀ (rad) throughout.
    Fixed(f64),
    /// θ_d along each segment, turning at the corners while stopped (module documentation).
    Tangent {
        /// Largest turn rate at a corner, rad/s.
        max_rate: f64,
        /// Largest angular acceleration at a corner, rad/s².
        max_acceleration: f64,
    },
}

/// What happens during one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    /// Driving from `from` to `to` at heading `heading`.
    Drive {
        from: [f64; 2],
        to: [f64; 2],
        heading: f64,
    },
    /// Turning in place at `at` from heading `from` to `to`.
    Turn { at: [f64; 2], from: f64, to: f64 },
}

/// One phase of the motion: it starts at `start` (s) and follows `profile`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Phase {
    start: f64,
    profile: RestToRest,
    motion: Motion,
}

/// Straight segments between points, driven rest to rest (module documentation).
///
/// ```
/// use mecanum_trajectories::{Polyline, PolylineHeading, PolylineLimits, Trajectory};
/// // A 1 m square at 0.5 m/s and 0.5 m/s²: 3 s per side (1 s up, 1 s cruise, 1 s down).
/// let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
/// let limits = PolylineLimits { max_speed: 0.5, max_acceleration: 0.5 };
/// let path = Polyline::new(&square, limits, PolylineHeading::Fixed(0.0))?;
/// assert!((path.duration() - 12.0).abs() < 1e-12);
/// let corner = path.reference(3.0);
/// assert!((corner.pose.x - 1.0).abs() < 1e-12 && corner.velocity.norm() < 1e-12);
/// # Ok::<(), mecanum_trajectories::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    phases: Vec<Phase>,
    /// Time at which each point after the first is reached, s.
    arrivals: Vec<f64>,
}

impl Polyline {
    /// The motion through `points` (at least 2, finite, no point equal to the previous one).
    ///
    /// # Errors
    /// [`TrajectoryError::TooFewPoints`], [`TrajectoryError::InvalidPoint`], or
    /// [`TrajectoryError::InvalidParameter`] for a limit that is not a finite number > 0 or a
    /// fixed heading that is not finite.
    pub fn new(
        points: &[[f64; 2]],
        limits: PolylineLimits,
        heading: PolylineHeading,
    ) -> Result<Self, TrajectoryError> {
        validate_points(points)?;
        let speed = positive("max_speed", limits.max_speed)?;
        let acceleration = positive("max_acceleration", limits.max_acceleration)?;
        let turn_limits = match heading {
            PolylineHeading::Fixed(theta) => {
                heading::validate(Heading::Fixed(theta))?;
                None
            }
            PolylineHeading::Tangent {
                max_rate,
                max_acceleration,
            } => Some((
                positive("max_turn_rate", max_rate)?,
                positive("max_turn_acceleration", max_acceleration)?,
            )),
        };
        let mut phases = Vec::with_capacity(2 * points.len());
        let mut arrivals = Vec::with_capacity(points.len() - 1);
        let mut clock = 0.0;
        // Time spent driving and turning, s, to name the limit that makes the motion endless.
        let (mut driving, mut turning) = (0.0, 0.0);
        let mut previous_heading: Option<f64> = None;
        for pair in points.windows(2) {
            let (from, to) = (pair[0], pair[1]);
            let direction = (to[1] - from[1]).atan2(to[0] - from[0]);
            let theta = match (heading, previous_heading) {
                (PolylineHeading::Fixed(theta), _) => theta,
                (PolylineHeading::Tangent { .. }, None) => direction,
                (PolylineHeading::Tangent { .. }, Some(last)) => {
                    last + shorter_turn(last, direction)
                }
            };
            if let (Some(last), Some((rate, accel))) = (previous_heading, turn_limits) {
                let profile = RestToRest::new((theta - last).abs(), rate, accel);
                if profile.duration() > 0.0 {
                    phases.push(Phase {
                        start: clock,
                        profile,
                        motion: Motion::Turn {
                            at: from,
                            from: last,
                            to: theta,
                        },
                    });
                    clock += profile.duration();
                    turning += profile.duration();
                }
            }
            let length = (to[0] - from[0]).hypot(to[1] - from[1]);
            let profile = RestToRest::new(length, speed, acceleration);
            phases.push(Phase {
                start: clock,
                profile,
                motion: Motion::Drive {
                    from,
                    to,
                    heading: theta,
                },
            });
            clock += profile.duration();
            driving += profile.duration();
            arrivals.push(clock);
            previous_heading = Some(theta);
        }
        // Tiny limits (a subnormal speed, say) would make a phase last forever.
        let endless = |name, value| TrajectoryError::InvalidParameter {
            name,
            value,
            expected: "a limit under which the path takes a finite time",
        };
        if !f64::is_finite(driving) {
            return Err(endless("max_speed", speed));
        }
        if let (false, PolylineHeading::Tangent { max_rate, .. }) = (turning.is_finite(), heading) {
            return Err(endless("max_turn_rate", max_rate));
        }
        Ok(Self { phases, arrivals })
    }

    /// The time at which the last point is reached and the motion ends, s.
    pub fn duration(&self) -> f64 {
        self.arrivals[self.arrivals.len() - 1]
    }

    /// The time at which each point after the first is reached, s (the velocity is zero
    /// there; with a tangent heading the point then stays during the turn).
    pub fn arrival_times(&self) -> &[f64] {
        &self.arrivals
    }
}

impl Trajectory for Polyline {
    fn reference(&self, t: f64) -> Reference {
        // The phase with the latest start ≤ t (the first one before t = 0; its profile clamps
        // the local time, so before 0 and after the end the ends are held at rest).
        let index = self.phases.partition_point(|p| p.start <= t).max(1) - 1;
        let phase = &self.phases[index];
        let tau = t - phase.start;
        let [s, rate, accel] = phase.profile.eval(tau);
        // Holding after the end (or before the start) has no acceleration.
        let accel = if tau < 0.0 || tau > phase.profile.duration() {
            0.0
        } else {
            accel
        };
        let fraction = s / phase.profile.distance();
        match phase.motion {
            Motion::Drive { from, to, heading } => {
                let length = phase.profile.distance();
                let unit = [(to[0] - from[0]) / length, (to[1] - from[1]) / length];
                // from·(1 − f) + to·f is exactly `from` at f = 0 and `to` at f = 1.
                let position = [0, 1].map(|k| from[k] * (1.0 - fraction) + to[k] * fraction);
                PlanarMotion {
                    position,
                    velocity: unit.map(|u| u * rate),
                    acceleration: unit.map(|u| u * accel),
                    jerk: [0.0; 2],
                }
                .reference(Heading::Fixed(heading), || heading)
            }
            Motion::Turn { at, from, to } => {
                let sign = (to - from).signum();
                Reference {
                    pose: Vector3::new(at[0], at[1], from * (1.0 - fraction) + to * fraction),
                    velocity: Vector3::new(0.0, 0.0, sign * rate),
                    acceleration: Vector3::new(0.0, 0.0, sign * accel),
                }
            }
        }
    }
}

/// The turn from heading `from` to direction `to` (rad), the shorter way: in (−π, π].
fn shorter_turn(from: f64, to: f64) -> f64 {
    let turn = (to - from).rem_euclid(std::f64::consts::TAU);
    if turn > std::f64::consts::PI {
        turn - std::f64::consts::TAU
    } else {
        turn
    }
}

/// At least two points, finite, none equal to the one before it.
fn validate_points(points: &[[f64; 2]]) -> Result<(), TrajectoryError> {
    if points.len() < 2 {
        return Err(TrajectoryError::TooFewPoints {
            found: points.len(),
        });
    }
    for (index, &[x, y]) in points.iter().enumerate() {
        let invalid = |expected| TrajectoryError::InvalidPoint {
            index,
            x,
            y,
            expected,
        };
        if !(x.is_finite() && y.is_finite()) {
            return Err(invalid("finite coordinates"));
        }
        if index > 0 {
            let [px, py] = points[index - 1];
            let length = (x - px).hypot(y - py);
            if length == 0.0 {
                return Err(invalid(
                    "a point different from the previous one (a segment of zero length has no \
                     direction)",
                ));
            }
            if !length.is_finite() {
                return Err(invalid("a point within 1e308 m of the previous one"));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::shorter_turn;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn turns_take_the_shorter_way() {
        assert!((shorter_turn(0.0, FRAC_PI_2) - FRAC_PI_2).abs() < 1e-15);
        assert!((shorter_turn(0.0, -FRAC_PI_2) + FRAC_PI_2).abs() < 1e-15);
        // From 3 laps and a bit to just below −π: a small positive turn.
        assert!((shorter_turn(6.0 * PI + 3.0, -3.0) - (2.0 * PI - 6.0)).abs() < 1e-12);
        assert!((shorter_turn(0.0, PI) - PI).abs() < 1e-15);
    }
}
