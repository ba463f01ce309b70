//! A C² cubic spline through timed waypoints, so that users can track their own paths.

mod csv;
mod cubic;
mod tangent;

use std::path::Path;

pub use csv::WaypointRows;
pub use cubic::SplineEnds;

use crate::heading::{self, Heading, PlanarMotion, nearest_representative};
use crate::{Reference, Trajectory, TrajectoryError};
use cubic::Cubic;
use tangent::Unwrapped;

/// A timed waypoint: the path passes through (x, y), m, at time t, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Time, s.
    pub t: f64,
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
}

/// A C² cubic spline (x_d(t), y_d(t)) through timed waypoints.
///
/// - Between the first and last waypoint time, x_d and y_d are cubic polynomials on each
///   interval, passing through every waypoint with continuous velocity and acceleration.
/// - End conditions: [`SplineEnds::Natural`] (zero acceleration at both ends, the default of
///   [`Spline::from_waypoints`]; with two waypoints this is the straight line between them at
///   constant speed) or [`SplineEnds::Clamped`] (given end velocities).
/// - Before the first waypoint time the reference holds the first waypoint at rest, and after
///   the last it holds the last one at rest (zero velocity and acceleration, heading frozen at
///   its value at the end). With natural ends the velocity therefore jumps at those two
///   instants (from the spline's end velocity to zero); clamp both end velocities to zero
///   ([`SplineEnds::rest`]) for a motion that is continuous in velocity.
/// - [`Heading::Tangent`] is unwrapped at construction (see the crate docs); where the spline
///   starts or ends at rest the heading there is the one-sided limit of the direction of
///   motion. A spline that stops in between is rejected with
///   [`TrajectoryError::TangentUndefined`].
/// - Waypoint headings ([`Spline::with_headings`], a CSV `theta` column) replace the heading
///   rule: θ_d is a C² cubic spline through the unwrapped headings at the waypoint times, with
///   natural ends for [`SplineEnds::Natural`] and zero turn rate at both ends for
///   [`SplineEnds::Clamped`], held outside the waypoint times like the position.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    /// Waypoint times t₀ < … < tₙ, s.
    times: Vec<f64>,
    /// The cubic pieces (x, y) on [tᵢ, tᵢ₊₁].
    segments: Vec<[Cubic; 2]>,
    heading: SplineHeading,
    ends: SplineEnds,
}

/// Where θ_d comes from.
#[derive(Debug, Clone, PartialEq)]
enum SplineHeading {
    /// A constant, rad.
    Fixed(f64),
    /// The direction of motion, unwrapped once.
    Tangent(Unwrapped),
    /// The cubic pieces of the spline through the waypoints' headings, on [tᵢ, tᵢ₊₁].
    Waypoints(Vec<Cubic>),
}

/// Where a time falls relative to the waypoint times.
enum Span {
    /// Before t₀: the first waypoint is held.
    Before,
    /// In segment `i`, at local time τ = t − tᵢ.
    Inside(usize, f64),
    /// After tₙ: the last waypoint is held (at local time hₙ₋₁ of the last segment).
    After(f64),
}

impl SplineEnds {
    /// Clamped ends at rest: zero velocity at the first and the last waypoint, so that the
    /// motion is continuous in velocity with the holds before and after.
    pub const fn rest() -> Self {
        SplineEnds::Clamped {
            start_velocity: [0.0, 0.0],
            end_velocity: [0.0, 0.0],
        }
    }
}

impl Spline {
    /// A natural spline through `points` (at least 2, strictly increasing finite times,
    /// finite coordinates).
    pub fn from_waypoints(points: &[Waypoint], heading: Heading) -> Result<Self, TrajectoryError> {
        Self::with_ends(points, heading, SplineEnds::Natural)
    }

    /// A spline through `points` with the given end conditions.
    pub fn with_ends(
        points: &[Waypoint],
        heading: Heading,
        ends: SplineEnds,
    ) -> Result<Self, TrajectoryError> {
        let (times, segments) = position_pieces(points, ends)?;
        let heading = match heading::validate(heading)? {
            Heading::Tangent => SplineHeading::Tangent(tangent::unwrap_heading(&times, &segments)?),
            Heading::Fixed(theta) => SplineHeading::Fixed(theta),
        };
        Ok(Self {
            times,
            segments,
            heading,
            ends,
        })
    }

    /// A spline through `points` whose heading follows `theta` (rad, one per waypoint):
    /// consecutive headings are unwrapped to differ by at most π (the shorter turn; write
    /// intermediate rows for a larger one), then interpolated by a C² cubic spline (natural
    /// for [`SplineEnds::Natural`], with zero turn rate at both ends for
    /// [`SplineEnds::Clamped`]).
    ///
    /// # Errors
    /// As [`Spline::with_ends`], and [`TrajectoryError::HeadingCount`] or
    /// [`TrajectoryError::NonFiniteWaypoint`] (field `theta`) for bad headings.
    pub fn with_headings(
        points: &[Waypoint],
        theta: &[f64],
        ends: SplineEnds,
    ) -> Result<Self, TrajectoryError> {
        let (times, segments) = position_pieces(points, ends)?;
        if theta.len() != points.len() {
            return Err(TrajectoryError::HeadingCount {
                found: theta.len(),
                waypoints: points.len(),
            });
        }
        let mut unwrapped: Vec<f64> = Vec::with_capacity(theta.len());
        for (index, &value) in theta.iter().enumerate() {
            if !value.is_finite() {
                return Err(TrajectoryError::NonFiniteWaypoint {
                    index,
                    field: "theta",
                    value,
                });
            }
            unwrapped.push(match unwrapped.last() {
                Some(&previous) => nearest_representative(value, previous),
                None => value,
            });
        }
        let clamp = match ends {
            SplineEnds::Natural => None,
            SplineEnds::Clamped { .. } => Some((0.0, 0.0)),
        };
        Ok(Self {
            heading: SplineHeading::Waypoints(cubic::pieces(&times, &unwrapped, clamp)),
            times,
            segments,
            ends,
        })
    }

    /// A spline through the rows of a waypoint CSV: with its `theta` column when it has one
    /// (then `heading` is not used), otherwise with `heading`.
    pub fn from_rows(
        rows: &WaypointRows,
        heading: Heading,
        ends: SplineEnds,
    ) -> Result<Self, TrajectoryError> {
        match &rows.theta {
            Some(theta) => Self::with_headings(&rows.points, theta, ends),
            None => Self::with_ends(&rows.points, heading, ends),
        }
    }

    /// A natural spline through the waypoints of CSV `text` (format in the crate docs); a
    /// `theta` column, when present, gives the heading instead of `heading`.
    pub fn from_csv_str(text: &str, heading: Heading) -> Result<Self, TrajectoryError> {
        Self::from_rows(&csv::parse(text, None)?, heading, SplineEnds::Natural)
    }

    /// As [`Spline::from_csv_str`], from the CSV file at `path`; errors name the file.
    pub fn from_csv_path(path: &Path, heading: Heading) -> Result<Self, TrajectoryError> {
        let text = crate::read::read_bounded(path)?;
        Self::from_rows(
            &csv::parse(&text, Some(path))?,
            heading,
            SplineEnds::Natural,
        )
    }

    /// Parses waypoint CSV text without building a spline (for example to use other ends,
    /// with [`Spline::from_rows`]).
    pub fn parse_csv(text: &str) -> Result<WaypointRows, TrajectoryError> {
        csv::parse(text, None)
    }

    /// Time of the first waypoint, s.
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// Time of the last waypoint, s.
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// The end conditions used.
    pub fn ends(&self) -> SplineEnds {
        self.ends
    }

    /// The heading rule, or `None` when θ_d follows waypoint headings.
    pub fn heading(&self) -> Option<Heading> {
        match self.heading {
            SplineHeading::Fixed(theta) => Some(Heading::Fixed(theta)),
            SplineHeading::Tangent(_) => Some(Heading::Tangent),
            SplineHeading::Waypoints(_) => None,
        }
    }

    /// Where `t` falls (the last segment also owns t = tₙ).
    fn span(&self, t: f64) -> Span {
        let last = self.segments.len() - 1;
        if t < self.start_time() {
            Span::Before
        } else if t > self.end_time() {
            Span::After(self.end_time() - self.times[last])
        } else {
            // Segment i with tᵢ ≤ t.
            let i = (self.times.partition_point(|&knot| knot <= t) - 1).min(last);
            Span::Inside(i, t - self.times[i])
        }
    }

    /// Position, velocity, acceleration and jerk at t, holding the ends at rest.
    fn motion(&self, span: &Span) -> PlanarMotion {
        let last = self.segments.len() - 1;
        match *span {
            Span::Before => {
                let [x, y] = &self.segments[0];
                PlanarMotion::at_rest([x.a, y.a])
            }
            Span::After(h) => {
                let [x, y] = &self.segments[last];
                PlanarMotion::at_rest([x.eval(h)[0], y.eval(h)[0]])
            }
            Span::Inside(i, tau) => {
                let [x, y] = [self.segments[i][0].eval(tau), self.segments[i][1].eval(tau)];
                PlanarMotion {
                    position: [x[0], y[0]],
                    velocity: [x[1], y[1]],
                    acceleration: [x[2], y[2]],
                    jerk: [x[3], y[3]],
                }
            }
        }
    }

    /// The tangent heading at t: `Fixed(θ)` with θ the one-sided limit where the spline is at
    /// rest (before t₀, after tₙ, or where the speed is within rounding of zero at t₀ or tₙ),
    /// or `Tangent` with the unwrapped atan2 otherwise.
    fn tangent_at(&self, tangent: &Unwrapped, t: f64, motion: &PlanarMotion) -> (Heading, f64) {
        let anchors = &tangent.anchors;
        let [vx, vy] = motion.velocity;
        if vx.hypot(vy) <= tangent.rest_speed {
            // At rest only at (or beyond) an end: take that end's limit heading.
            let at_start = t - self.start_time() < self.end_time() - t;
            let end = if at_start {
                anchors[0]
            } else {
                anchors[anchors.len() - 1]
            };
            return (Heading::Fixed(end.heading), 0.0);
        }
        let index = anchors.partition_point(|a| a.time <= t).max(1) - 1;
        (
            Heading::Tangent,
            nearest_representative(vy.atan2(vx), anchors[index].heading),
        )
    }
}

/// (θ, θ̇, θ̈) of the waypoint-heading spline `pieces` in `span`.
fn heading_of(pieces: &[Cubic], span: &Span) -> [f64; 3] {
    let [theta, rate, accel, _] = match *span {
        Span::Before => [pieces[0].a, 0.0, 0.0, 0.0],
        Span::After(h) => [pieces[pieces.len() - 1].eval(h)[0], 0.0, 0.0, 0.0],
        Span::Inside(i, tau) => pieces[i].eval(tau),
    };
    [theta, rate, accel]
}

impl Trajectory for Spline {
    fn reference(&self, t: f64) -> Reference {
        let span = self.span(t);
        let motion = self.motion(&span);
        match &self.heading {
            SplineHeading::Fixed(theta) => motion.reference(Heading::Fixed(*theta), || *theta),
            SplineHeading::Tangent(tangent) => {
                let (heading, angle) = self.tangent_at(tangent, t, &motion);
                motion.reference(heading, || angle)
            }
            SplineHeading::Waypoints(pieces) => {
                let [theta, rate, accel] = heading_of(pieces, &span);
                let mut reference = motion.reference(Heading::Fixed(theta), || theta);
                reference.velocity.z = rate;
                reference.acceleration.z = accel;
                reference
            }
        }
    }
}

/// The validated waypoint times and the cubic pieces (x, y) of the spline through `points`.
fn position_pieces(
    points: &[Waypoint],
    ends: SplineEnds,
) -> Result<(Vec<f64>, Vec<[Cubic; 2]>), TrajectoryError> {
    validate(points)?;
    let (clamp_x, clamp_y) = match ends {
        SplineEnds::Natural => (None, None),
        SplineEnds::Clamped {
            start_velocity,
            end_velocity,
        } => {
            for (name, value) in [
                ("start_velocity.x", start_velocity[0]),
                ("start_velocity.y", start_velocity[1]),
                ("end_velocity.x", end_velocity[0]),
                ("end_velocity.y", end_velocity[1]),
            ] {
                crate::error::finite(name, value)?;
            }
            (
                Some((start_velocity[0], end_velocity[0])),
                Some((start_velocity[1], end_velocity[1])),
            )
        }
    };
    let times: Vec<f64> = points.iter().map(|p| p.t).collect();
    let xs: Vec<f64> = points.iter().map(|p| p.x).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.y).collect();
    let segments: Vec<[Cubic; 2]> = cubic::pieces(&times, &xs, clamp_x)
        .into_iter()
        .zip(cubic::pieces(&times, &ys, clamp_y))
        .map(|(x, y)| [x, y])
        .collect();
    Ok((times, segments))
}

/// At least two waypoints, finite values, strictly increasing times.
fn validate(points: &[Waypoint]) -> Result<(), TrajectoryError> {
    if points.len() < 2 {
        return Err(TrajectoryError::TooFewWaypoints {
            found: points.len(),
            needed: 2,
        });
    }
    for (index, point) in points.iter().enumerate() {
        for (field, value) in [("t", point.t), ("x", point.x), ("y", point.y)] {
            if !value.is_finite() {
                return Err(TrajectoryError::NonFiniteWaypoint {
                    index,
                    field,
                    value,
                });
            }
        }
        if index > 0 && point.t <= points[index - 1].t {
            return Err(TrajectoryError::TimesNotIncreasing {
                index,
                previous: points[index - 1].t,
                time: point.t,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_pieces_agree_to_second_order_at_every_knot() {
        let points: Vec<Waypoint> = [
            (0.0, 0.0, 0.0),
            (0.7, 1.0, 2.0),
            (2.0, -1.0, 0.5),
            (2.4, 3.0, 3.0),
            (5.0, 0.0, 1.0),
        ]
        .iter()
        .map(|&(t, x, y)| Waypoint { t, x, y })
        .collect();
        for ends in [
            SplineEnds::Natural,
            SplineEnds::Clamped {
                start_velocity: [1.0, -2.0],
                end_velocity: [0.0, 0.0],
            },
        ] {
            let spline = Spline::with_ends(&points, Heading::Fixed(0.0), ends).unwrap();
            for i in 1..spline.segments.len() {
                let h = spline.times[i] - spline.times[i - 1];
                for axis in 0..2 {
                    let left = spline.segments[i - 1][axis].eval(h);
                    let right = spline.segments[i][axis].eval(0.0);
                    // Value, slope and curvature: equal up to rounding of O(10) quantities.
                    for order in 0..3 {
                        assert!(
                            (left[order] - right[order]).abs() < 1e-12,
                            "knot {i}, axis {axis}, derivative {order}: {left:?} vs {right:?}"
                        );
                    }
                }
            }
            if let SplineEnds::Clamped {
                start_velocity,
                end_velocity,
            } = ends
            {
                let first = spline.reference(spline.start_time()).velocity;
                let last = spline.reference(spline.end_time()).velocity;
                assert!(
                    (first.x - start_velocity[0]).abs() < 1e-12
                        && (first.y - start_velocity[1]).abs() < 1e-12
                );
                assert!(
                    (last.x - end_velocity[0]).abs() < 1e-12
                        && (last.y - end_velocity[1]).abs() < 1e-12
                );
            }
        }
    }
}
