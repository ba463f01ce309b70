//! Velocity and acceleration are the time derivatives of pose and velocity (property tests
//! against central finite differences), for every kind and both heading modes.

mod common;

use std::f64::consts::PI;

use common::{assert_derivatives_consistent, assert_heading_along_velocity, min_speed_near};
use mecanum_trajectories::{
    Circle, Heading, Line, Lissajous, Polyline, PolylineHeading, PolylineLimits, Spline,
    SplineEnds, Trajectory, Waypoint,
};
use proptest::prelude::*;

fn heading() -> impl Strategy<Value = Heading> {
    prop_oneof![
        Just(Heading::Tangent),
        (-10.0..10.0f64).prop_map(Heading::Fixed)
    ]
}

fn signed_rate() -> impl Strategy<Value = f64> {
    (0.05..3.0f64, any::<bool>()).prop_map(|(w, negative)| if negative { -w } else { w })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn circle(cx in -5.0..5.0f64, cy in -5.0..5.0f64, radius in 0.1..5.0f64, rate in signed_rate(),
              phase in -PI..PI, heading in heading(), t in -50.0..50.0f64) {
        let circle = Circle::new([cx, cy], radius, rate, phase, heading).unwrap();
        assert_derivatives_consistent(&circle, t);
        if heading == Heading::Tangent {
            assert_heading_along_velocity(&circle, t);
        }
    }

    #[test]
    fn lissajous(ax in 0.2..3.0f64, ay in 0.2..3.0f64, wx in 0.05..2.0f64, wy in 0.05..2.0f64,
                 px in -PI..PI, py in -PI..PI, heading in heading(), t in -50.0..50.0f64) {
        let Ok(curve) = Lissajous::new([0.5, -1.0], [ax, ay], [wx, wy], [px, py], heading) else {
            // Only a retracing (stopping) curve is rejected; proptest will not hit one.
            return Err(TestCaseError::reject("stopping curve"));
        };
        // Away from near-stops, where the heading turns on a time scale ≥ 0.1/ω ≫ h.
        prop_assume!(min_speed_near(&curve, t) > 0.1 * (ax * wx).max(ay * wy));
        assert_derivatives_consistent(&curve, t);
        if heading == Heading::Tangent {
            assert_heading_along_velocity(&curve, t);
        }
    }

    #[test]
    fn line(x in -5.0..5.0f64, y in -5.0..5.0f64, vx in -2.0..2.0f64, vy in -2.0..2.0f64,
            heading in heading(), t in -50.0..50.0f64) {
        prop_assume!(vx.hypot(vy) > 1e-3);
        let line = Line::new([x, y], [vx, vy], heading).unwrap();
        assert_derivatives_consistent(&line, t);
        if heading == Heading::Tangent {
            assert_heading_along_velocity(&line, t);
        }
    }

    #[test]
    fn spline(steps in prop::collection::vec((0.3..3.0f64, -3.0..3.0f64, -3.0..3.0f64), 2..9),
              heading in heading(), fraction in 0.0..1.0f64) {
        let mut t = -1.0;
        let points: Vec<Waypoint> = steps.iter().map(|&(dt, x, y)| { t += dt; Waypoint { t, x, y } }).collect();
        let Ok(spline) = Spline::from_waypoints(&points, heading) else {
            return Err(TestCaseError::reject("spline that stops on its way"));
        };
        // Inside the waypoint span, away from the ends where the held rest starts.
        let margin = 3.0 * common::STEP;
        let t = spline.start_time() + margin + fraction * (spline.end_time() - spline.start_time() - 2.0 * margin);
        let chord = points.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y) / (w[1].t - w[0].t)).fold(0.0, f64::max);
        prop_assume!(min_speed_near(&spline, t) > 0.1 * chord);
        // A cubic spline's jerk jumps at the knots, and θ̈ of a tangent heading contains the
        // jerk, so θ̈ itself jumps there: a central difference straddling a knot averages the
        // two sides and matches neither (an O(1) error, not the O(h) the tolerance covers).
        // Away from the knots every component is smooth.
        prop_assume!(points.iter().all(|p| (p.t - t).abs() > 3.0 * common::STEP));
        assert_derivatives_consistent(&spline, t);
        if heading == Heading::Tangent {
            assert_heading_along_velocity(&spline, t);
        }
    }

    #[test]
    fn spline_with_waypoint_headings(steps in prop::collection::vec((0.3..3.0f64, -3.0..3.0f64, -3.0..3.0f64, -4.0..4.0f64), 2..9),
                                     rest in any::<bool>(), fraction in 0.0..1.0f64) {
        let mut t = -1.0;
        let points: Vec<Waypoint> = steps.iter().map(|&(dt, x, y, _)| { t += dt; Waypoint { t, x, y } }).collect();
        let theta: Vec<f64> = steps.iter().map(|&(.., theta)| theta).collect();
        let ends = if rest { SplineEnds::rest() } else { SplineEnds::Natural };
        let spline = Spline::with_headings(&points, &theta, ends).unwrap();
        // Inside the span and away from the knots, as for the position spline: θ is a cubic
        // per segment, its θ̈ is continuous but its jerk jumps at the knots.
        let margin = 3.0 * common::STEP;
        let t = spline.start_time() + margin + fraction * (spline.end_time() - spline.start_time() - 2.0 * margin);
        prop_assume!(points.iter().all(|p| (p.t - t).abs() > 3.0 * common::STEP));
        assert_derivatives_consistent(&spline, t);
    }

    #[test]
    fn polyline(points in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 2..7),
                speed in 0.1..2.0f64, accel in 0.1..3.0f64, tangent in any::<bool>(),
                turn_rate in 0.2..3.0f64, turn_accel in 0.2..5.0f64, fraction in -0.1..1.1f64) {
        let points: Vec<[f64; 2]> = points.iter().map(|&(x, y)| [x, y]).collect();
        prop_assume!(points.windows(2).all(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) > 0.05));
        let heading = if tangent {
            PolylineHeading::Tangent { max_rate: turn_rate, max_acceleration: turn_accel }
        } else {
            PolylineHeading::Fixed(0.4)
        };
        let limits = PolylineLimits { max_speed: speed, max_acceleration: accel };
        let path = Polyline::new(&points, limits, heading).unwrap();
        let t = fraction * path.duration();
        // The acceleration is piecewise constant: it jumps where a ramp starts or ends, and a
        // central difference of the velocity across a jump is off by O(1). Away from jumps
        // (the same acceleration over the whole stencil, sampled every h/2) pose and velocity
        // are polynomials of degree ≤ 2, which the central difference matches exactly.
        let accel_at = |s: f64| path.reference(s).acceleration;
        prop_assume!((-4..=4).all(|k| accel_at(t + f64::from(k) * 0.5 * common::STEP) == accel_at(t)));
        assert_derivatives_consistent(&path, t);
    }
}

#[test]
fn paper_trajectories_at_many_times() {
    let paper: [&dyn Trajectory; 2] = [&Circle::paper(), &Lissajous::paper_infinity()];
    for trajectory in paper {
        for k in 0..400 {
            let t = 0.25 * f64::from(k);
            assert_derivatives_consistent(trajectory, t);
            assert_heading_along_velocity(trajectory, t);
        }
    }
}
