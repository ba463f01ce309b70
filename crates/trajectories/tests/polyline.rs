//! The polyline's rest-to-rest motion: stops at every corner, stays within its limits, is
//! continuous in pose, turns at the corners with a tangent heading, and refuses bad input.

use std::f64::consts::{FRAC_PI_2, PI};

use mecanum_trajectories::{
    Polyline, PolylineHeading, PolylineLimits, Reference, Trajectory, TrajectoryError,
};

const SQUARE: [[f64; 2]; 5] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
const LIMITS: PolylineLimits = PolylineLimits {
    max_speed: 0.5,
    max_acceleration: 0.5,
};
const TANGENT: PolylineHeading = PolylineHeading::Tangent {
    max_rate: 1.0,
    max_acceleration: 2.0,
};

fn square(heading: PolylineHeading) -> Polyline {
    Polyline::new(&SQUARE, LIMITS, heading).expect("a valid square")
}

/// The same rest-to-rest profile a turn of `angle` takes under the turn limits of `TANGENT`
/// (1 rad/s, 2 rad/s²): a trapezoid when angle ≥ 1²/2.
fn turn_duration(angle: f64) -> f64 {
    0.5 + 0.5 + (angle - 0.5) / 1.0
}

#[test]
fn square_with_fixed_heading_takes_three_seconds_per_side_and_stops_at_each_corner() {
    let path = square(PolylineHeading::Fixed(0.3));
    // 1 m at 0.5 m/s, 0.5 m/s²: 1 s up (0.25 m), 1 s cruising (0.5 m), 1 s down (0.25 m).
    let expected = [3.0, 6.0, 9.0, 12.0];
    for (arrival, expected) in path.arrival_times().iter().zip(expected) {
        assert!(
            (arrival - expected).abs() < 1e-12,
            "{arrival} vs {expected}"
        );
    }
    assert!((path.duration() - 12.0).abs() < 1e-12);
    for (k, &t) in std::iter::once(&0.0)
        .chain(path.arrival_times())
        .enumerate()
    {
        let r = path.reference(t);
        // Exactly zero by construction: the ramps are written from their ends.
        assert_eq!(r.velocity, nalgebra::Vector3::zeros(), "at corner {k}");
        let corner = SQUARE[k];
        assert!(
            (r.pose.x - corner[0]).abs() < 1e-12 && (r.pose.y - corner[1]).abs() < 1e-12,
            "corner {k}: {r:?}"
        );
        assert_eq!(r.pose.z, 0.3);
    }
    // Mid-side: cruising at the speed limit along +x.
    let r = path.reference(1.5);
    assert!((r.velocity.x - 0.5).abs() < 1e-15 && r.velocity.y == 0.0);
    assert_eq!(r.acceleration, nalgebra::Vector3::zeros());
}

#[test]
fn the_ends_are_held_at_rest_before_the_start_and_after_the_end() {
    let path = square(TANGENT);
    for t in [-5.0, -1e-9, path.duration() + 1e-9, path.duration() + 50.0] {
        let r = path.reference(t);
        assert_eq!(r.velocity, nalgebra::Vector3::zeros(), "t = {t}");
        assert_eq!(r.acceleration, nalgebra::Vector3::zeros(), "t = {t}");
        assert!(r.pose.x.abs() < 1e-12 && r.pose.y.abs() < 1e-12, "t = {t}");
    }
    // Before the start the heading is the first segment's (+x), after the end the last
    // segment's (−y, reached by three left turns: 3π/2 unwrapped).
    assert_eq!(path.reference(-1.0).pose.z, 0.0);
    assert!((path.reference(path.duration() + 1.0).pose.z - 3.0 * FRAC_PI_2).abs() < 1e-12);
}

/// Walks `path` in steps of `dt` over [−1, duration + 1] and checks that no quantity exceeds
/// its limit and that the pose moves no faster than the limits allow (continuity: a jump
/// would move it by more than max_rate·dt in one step).
fn assert_within_limits(path: &Polyline, max_speed: f64, max_acceleration: f64, turn: [f64; 2]) {
    let dt = 1e-3;
    let steps = ((path.duration() + 2.0) / dt) as usize;
    let mut previous: Option<Reference> = None;
    for k in 0..=steps {
        let t = -1.0 + dt * k as f64;
        let r = path.reference(t);
        let speed = r.velocity.x.hypot(r.velocity.y);
        let accel = r.acceleration.x.hypot(r.acceleration.y);
        // Relative 1e-12: the limits are reached exactly, up to the rounding of the unit
        // direction vector.
        assert!(speed <= max_speed * (1.0 + 1e-12), "speed {speed} at {t}");
        assert!(
            accel <= max_acceleration * (1.0 + 1e-12),
            "accel {accel} at {t}"
        );
        assert!(r.velocity.z.abs() <= turn[0] * (1.0 + 1e-12), "rate at {t}");
        assert!(
            r.acceleration.z.abs() <= turn[1] * (1.0 + 1e-12),
            "turn accel at {t}"
        );
        if let Some(p) = previous {
            let moved = (r.pose.x - p.pose.x).hypot(r.pose.y - p.pose.y);
            assert!(
                moved <= max_speed * dt * (1.0 + 1e-9),
                "jump {moved} at {t}"
            );
            let turned = (r.pose.z - p.pose.z).abs();
            assert!(
                turned <= turn[0] * dt * (1.0 + 1e-9),
                "heading jump {turned} at {t}"
            );
        }
        previous = Some(r);
    }
}

#[test]
fn square_with_tangent_heading_turns_at_the_corners_while_stopped() {
    let path = square(TANGENT);
    let turn = turn_duration(FRAC_PI_2);
    let expected = [3.0, 6.0 + turn, 9.0 + 2.0 * turn, 12.0 + 3.0 * turn];
    for (arrival, expected) in path.arrival_times().iter().zip(expected) {
        assert!(
            (arrival - expected).abs() < 1e-12,
            "{arrival} vs {expected}"
        );
    }
    for (k, &arrival) in path.arrival_times()[..3].iter().enumerate() {
        // During the turn the point stays at the corner while θ goes from kπ/2 to (k+1)π/2.
        let heading_before = FRAC_PI_2 * k as f64;
        for fraction in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let r = path.reference(arrival + fraction * turn);
            let corner = SQUARE[k + 1];
            assert!((r.pose.x - corner[0]).abs() < 1e-12 && (r.pose.y - corner[1]).abs() < 1e-12);
            assert!(r.velocity.x == 0.0 && r.velocity.y == 0.0);
            assert!(
                r.pose.z >= heading_before - 1e-12
                    && r.pose.z <= heading_before + FRAC_PI_2 + 1e-12
            );
        }
        // Driving the next side, the heading points along the motion.
        let r = path.reference(arrival + turn + 1.5);
        let (s, c) = r.pose.z.sin_cos();
        assert!((r.velocity.x * s - r.velocity.y * c).abs() < 1e-12, "{r:?}");
        assert!(r.velocity.x * c + r.velocity.y * s > 0.49, "{r:?}");
    }
    assert_within_limits(&path, 0.5, 0.5, [1.0, 2.0]);
}

#[test]
fn short_segments_use_a_triangular_profile_below_the_speed_limit() {
    // 0.1 m at 0.5 m/s² cannot reach 0.5 m/s: peak √(0.1·0.5) ≈ 0.224 m/s after √0.2 s.
    let path = Polyline::new(
        &[[0.0, 0.0], [0.0, 0.1]],
        LIMITS,
        PolylineHeading::Fixed(0.0),
    )
    .expect("valid");
    let half = 0.2_f64.sqrt();
    assert!((path.duration() - 2.0 * half).abs() < 1e-12);
    let peak = path.reference(half).velocity.y;
    assert!((peak - 0.05_f64.sqrt()).abs() < 1e-12, "{peak}");
    assert_within_limits(&path, 0.5, 0.5, [0.0, 0.0]);
}

#[test]
fn an_irregular_path_with_a_reversal_stays_within_its_limits() {
    // Sharp turns, and an exact reversal at the end (direction π, then 0).
    let points = [
        [0.0, 0.0],
        [2.0, 0.5],
        [0.5, 0.5],
        [0.6, -1.0],
        [-1.0, -1.0],
        [0.6, -1.0],
    ];
    let limits = PolylineLimits {
        max_speed: 0.8,
        max_acceleration: 1.5,
    };
    let heading = PolylineHeading::Tangent {
        max_rate: 2.0,
        max_acceleration: 3.0,
    };
    let path = Polyline::new(&points, limits, heading).expect("valid");
    assert_within_limits(&path, 0.8, 1.5, [2.0, 3.0]);
    for &t in path.arrival_times() {
        assert_eq!(path.reference(t).velocity.xy(), nalgebra::Vector2::zeros());
    }
    // The reversal turns by π exactly (one way or the other) and ends along +x.
    let before = path.reference(path.arrival_times()[3]).pose.z;
    let end = path.reference(path.duration() + 1.0).pose.z;
    assert!(
        ((end - before).abs() - PI).abs() < 1e-12,
        "{before} → {end}"
    );
    assert!(end.cos() > 1.0 - 1e-12);
}

#[test]
fn bad_input_is_refused_with_the_point_or_limit_named() {
    let fixed = PolylineHeading::Fixed(0.0);
    let message = |r: Result<Polyline, TrajectoryError>| r.expect_err("refused").to_string();
    assert_eq!(
        message(Polyline::new(&[[0.0, 0.0]], LIMITS, fixed)),
        "found 1 point(s), a polyline needs at least 2"
    );
    assert!(
        message(Polyline::new(
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]],
            LIMITS,
            fixed
        ))
        .starts_with("point 2 = [1, 0]: expected a point different from the previous one")
    );
    assert_eq!(
        message(Polyline::new(&[[0.0, 0.0], [f64::NAN, 0.0]], LIMITS, fixed)),
        "point 1 = [NaN, 0]: expected finite coordinates"
    );
    assert!(
        message(Polyline::new(&[[-1e308, 0.0], [1e308, 0.0]], LIMITS, fixed))
            .starts_with("point 1 = ")
    );
    let slow = PolylineLimits {
        max_speed: 0.0,
        max_acceleration: 1.0,
    };
    assert_eq!(
        message(Polyline::new(&SQUARE, slow, fixed)),
        "invalid parameter `max_speed` = 0: expected a finite number > 0"
    );
    let crawl = PolylineLimits {
        max_speed: 1e-320,
        max_acceleration: 1.0,
    };
    let endless = message(Polyline::new(&SQUARE, crawl, fixed));
    assert!(
        endless.starts_with("invalid parameter `max_speed` = 0.0000")
            && endless.ends_with("expected a limit under which the path takes a finite time"),
        "{endless}"
    );
    let no_turn = PolylineHeading::Tangent {
        max_rate: 1.0,
        max_acceleration: -1.0,
    };
    assert_eq!(
        message(Polyline::new(&SQUARE, LIMITS, no_turn)),
        "invalid parameter `max_turn_acceleration` = -1: expected a finite number > 0"
    );
    assert!(
        message(Polyline::new(
            &SQUARE,
            LIMITS,
            PolylineHeading::Fixed(f64::INFINITY)
        ))
        .contains("heading")
    );
}
