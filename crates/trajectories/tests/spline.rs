//! The waypoint spline: interpolation, C² continuity, exactness for lines, end behaviour.

use mecanum_trajectories::{Heading, Spline, SplineEnds, Trajectory, TrajectoryError, Waypoint};
use nalgebra::Vector2;
use proptest::prelude::*;

fn waypoints() -> impl Strategy<Value = Vec<Waypoint>> {
    prop::collection::vec((0.2..4.0f64, -5.0..5.0f64, -5.0..5.0f64), 2..12).prop_map(|rows| {
        let mut t = 0.5;
        rows.into_iter()
            .map(|(dt, x, y)| {
                t += dt;
                Waypoint { t, x, y }
            })
            .collect()
    })
}

proptest! {
    #[test]
    fn interpolates_its_waypoints_and_is_c2_at_knots(points in waypoints()) {
        let spline = Spline::from_waypoints(&points, Heading::Fixed(0.0)).unwrap();
        for (i, p) in points.iter().enumerate() {
            let r = spline.reference(p.t);
            // Horner evaluation of a cubic with |coefficients·τᵏ| ≲ 1e3: rounding ≲ 1e-12.
            prop_assert!((r.pose.xy() - Vector2::new(p.x, p.y)).norm() < 1e-11, "waypoint {i}: {r:?}");
            if i == 0 || i + 1 == points.len() {
                continue;
            }
            // Both sides of an interior knot, δ = 1e-9 s apart. If the pieces join C², the
            // velocity differs by about |a|·2δ and the acceleration by about |jerk|·2δ (the
            // jerk is constant on each piece, so the slope of the acceleration over h = 1 ms,
            // less than the shortest piece, measures it), plus rounding. A broken join is off
            // by O(1). (Fixed bounds failed for fast pieces: 9.5 m in 0.2 s has |a| ≈ 10³.)
            let delta = 1e-9;
            let h = 1e-3;
            let (left, right) = (spline.reference(p.t - delta), spline.reference(p.t + delta));
            let acceleration = left.acceleration.norm().max(right.acceleration.norm());
            let jerk = ((spline.reference(p.t + h).acceleration - right.acceleration).norm() / h)
                .max((left.acceleration - spline.reference(p.t - h).acceleration).norm() / h);
            let velocity_bound = 2.0 * (2.0 * delta) * acceleration + 1e-12 * (1.0 + left.velocity.norm());
            let acceleration_bound = 2.0 * (2.0 * delta) * jerk + 1e-9 * (1.0 + acceleration);
            prop_assert!((left.velocity - right.velocity).norm() <= velocity_bound, "velocity jumps at knot {i}");
            prop_assert!((left.acceleration - right.acceleration).norm() <= acceleration_bound, "acceleration jumps at knot {i}");
        }
    }

    #[test]
    fn natural_ends_have_zero_acceleration(points in waypoints()) {
        let spline = Spline::from_waypoints(&points, Heading::Fixed(0.0)).unwrap();
        for t in [spline.start_time(), spline.end_time()] {
            prop_assert!(spline.reference(t).acceleration.norm() < 1e-9);
        }
    }

    #[test]
    fn reproduces_constant_velocity_motion(x0 in -5.0..5.0f64, y0 in -5.0..5.0f64, vx in -2.0..2.0f64,
                                           vy in -2.0..2.0f64, dt in 0.1..3.0f64, n in 2usize..12) {
        prop_assume!(vx.hypot(vy) > 1e-2);
        let points: Vec<Waypoint> = (0..n)
            .map(|k| { let t = dt * k as f64; Waypoint { t, x: x0 + vx * t, y: y0 + vy * t } })
            .collect();
        let spline = Spline::from_waypoints(&points, Heading::Tangent).unwrap();
        for k in 0..=100 {
            // (Rounding must not push t past the last waypoint, where the path is held at rest.)
            let t = (spline.end_time() * f64::from(k) / 100.0).min(spline.end_time());
            let r = spline.reference(t);
            // Second derivatives solve to M = 0 up to rounding of the data (ε·|x|/dt²).
            prop_assert!((r.pose.xy() - Vector2::new(x0 + vx * t, y0 + vy * t)).norm() < 1e-11);
            prop_assert!((r.velocity.xy() - Vector2::new(vx, vy)).norm() < 1e-10);
            prop_assert!(r.acceleration.xy().norm() < 1e-9);
            prop_assert!((r.pose.z - vy.atan2(vx)).abs() < 1e-9);
        }
    }
}

#[test]
fn two_waypoints_give_a_straight_line() {
    let points = [
        Waypoint {
            t: 1.0,
            x: 0.0,
            y: 0.0,
        },
        Waypoint {
            t: 3.0,
            x: 2.0,
            y: -1.0,
        },
    ];
    let spline = Spline::from_waypoints(&points, Heading::Tangent).unwrap();
    let r = spline.reference(2.0);
    assert!((r.pose.xy() - Vector2::new(1.0, -0.5)).norm() < 1e-15);
    assert!((r.velocity.xy() - Vector2::new(1.0, -0.5)).norm() < 1e-15);
    assert!((r.pose.z - (-0.5_f64).atan2(1.0)).abs() < 1e-15);
}

#[test]
fn holds_the_end_points_at_rest_outside_the_waypoint_times() {
    let points = [
        Waypoint {
            t: 0.0,
            x: 0.0,
            y: 0.0,
        },
        Waypoint {
            t: 1.0,
            x: 1.0,
            y: 1.0,
        },
        Waypoint {
            t: 2.0,
            x: 2.0,
            y: 0.0,
        },
    ];
    let spline = Spline::from_waypoints(&points, Heading::Tangent).unwrap();
    let (first, last) = (spline.reference(0.0), spline.reference(2.0));
    for (t, end) in [
        (-5.0, first),
        (-1e-12, first),
        (2.0 + 1e-12, last),
        (100.0, last),
    ] {
        let r = spline.reference(t);
        assert_eq!(r.pose, end.pose, "t = {t}");
        assert_eq!(r.velocity.norm(), 0.0);
        assert_eq!(r.acceleration.norm(), 0.0);
    }
    // The held heading is the tangent at the ends: the path leaves up-right, arrives down-right.
    assert!(first.pose.z > 0.0 && last.pose.z < 0.0);
}

#[test]
fn clamped_rest_to_rest_spline_starts_and_ends_at_rest() {
    let points = [
        Waypoint {
            t: 0.0,
            x: 0.0,
            y: 0.0,
        },
        Waypoint {
            t: 2.0,
            x: 1.0,
            y: 1.0,
        },
        Waypoint {
            t: 4.0,
            x: 2.0,
            y: 0.0,
        },
    ];
    let ends = SplineEnds::Clamped {
        start_velocity: [0.0; 2],
        end_velocity: [0.0; 2],
    };
    let spline = Spline::with_ends(&points, Heading::Tangent, ends).unwrap();
    for t in [0.0, 4.0] {
        let r = spline.reference(t);
        assert!(r.velocity.xy().norm() < 1e-15);
        assert!(
            r.pose
                .iter()
                .chain(r.velocity.iter())
                .chain(r.acceleration.iter())
                .all(|v| v.is_finite())
        );
    }
    // Heading at a rest start is the limit of the direction of motion: along the acceleration.
    let start = spline.reference(0.0);
    let just_after = spline.reference(1e-6);
    assert!((start.pose.z - start.acceleration.y.atan2(start.acceleration.x)).abs() < 1e-12);
    assert!((start.pose.z - just_after.pose.z).abs() < 1e-5);
    // And at a rest end the limit from before: the velocity arrives along −acceleration.
    let end = spline.reference(4.0);
    let just_before = spline.reference(4.0 - 1e-6);
    assert!((end.pose.z - just_before.pose.z).abs() < 1e-5);
}

#[test]
fn a_spline_that_stops_on_its_way_has_no_tangent_heading() {
    // x goes 0 → 1 → 0 with y fixed: the robot stops and reverses at x ≈ 1.
    let points = [
        Waypoint {
            t: 0.0,
            x: 0.0,
            y: 0.0,
        },
        Waypoint {
            t: 1.0,
            x: 1.0,
            y: 0.0,
        },
        Waypoint {
            t: 2.0,
            x: 0.0,
            y: 0.0,
        },
    ];
    match Spline::from_waypoints(&points, Heading::Tangent) {
        Err(TrajectoryError::TangentUndefined { time, .. }) => assert!((time - 1.0).abs() < 1e-12),
        other => panic!("expected TangentUndefined, got {other:?}"),
    }
    assert!(Spline::from_waypoints(&points, Heading::Fixed(0.0)).is_ok());
    // A path that never moves.
    let still = [
        Waypoint {
            t: 0.0,
            x: 1.0,
            y: 1.0,
        },
        Waypoint {
            t: 1.0,
            x: 1.0,
            y: 1.0,
        },
    ];
    assert!(matches!(
        Spline::from_waypoints(&still, Heading::Tangent),
        Err(TrajectoryError::TangentUndefined { .. })
    ));
}

#[test]
fn waypoint_validation() {
    let p = |t, x, y| Waypoint { t, x, y };
    let fixed = Heading::Fixed(0.0);
    assert!(matches!(
        Spline::from_waypoints(&[p(0.0, 0.0, 0.0)], fixed),
        Err(TrajectoryError::TooFewWaypoints {
            found: 1,
            needed: 2
        })
    ));
    assert!(matches!(
        Spline::from_waypoints(
            &[p(0.0, 0.0, 0.0), p(1.0, 1.0, 0.0), p(1.0, 2.0, 0.0)],
            fixed
        ),
        Err(TrajectoryError::TimesNotIncreasing { index: 2, .. })
    ));
    assert!(matches!(
        Spline::from_waypoints(&[p(0.0, 0.0, 0.0), p(-1.0, 1.0, 0.0)], fixed),
        Err(TrajectoryError::TimesNotIncreasing { index: 1, .. })
    ));
    assert!(matches!(
        Spline::from_waypoints(&[p(0.0, 0.0, 0.0), p(1.0, f64::NAN, 0.0)], fixed),
        Err(TrajectoryError::NonFiniteWaypoint {
            index: 1,
            field: "x",
            ..
        })
    ));
    let ends = SplineEnds::Clamped {
        start_velocity: [0.0, f64::INFINITY],
        end_velocity: [0.0; 2],
    };
    assert!(matches!(
        Spline::with_ends(&[p(0.0, 0.0, 0.0), p(1.0, 1.0, 0.0)], fixed, ends),
        Err(TrajectoryError::InvalidParameter {
            name: "start_velocity.y",
            ..
        })
    ));
}

/// An endless file (a device) is refused at the size bound instead of filling memory.
#[cfg(target_os = "linux")]
#[test]
fn endless_csv_file_is_refused_at_the_size_bound() {
    let error = mecanum_trajectories::Spline::from_csv_path(
        std::path::Path::new("/dev/zero"),
        mecanum_trajectories::Heading::Fixed(0.0),
    )
    .expect_err("refused");
    assert!(
        matches!(error, mecanum_trajectories::TrajectoryError::TooLarge { limit, .. } if limit == mecanum_trajectories::MAX_CSV_BYTES),
        "{error}"
    );
    assert!(
        error.to_string().contains("/dev/zero is larger than"),
        "{error}"
    );
}

/// Three waypoints of an S-curve, 2 s apart.
fn s_curve() -> Vec<Waypoint> {
    [(0.0, 0.0, 0.0), (2.0, 1.0, 0.5), (4.0, 2.0, 0.0)]
        .iter()
        .map(|&(t, x, y)| Waypoint { t, x, y })
        .collect()
}

#[test]
fn waypoint_headings_are_interpolated_through_their_unwrapped_values() {
    // 3.0 → −3.0 is a turn of 2π − 6 ≈ 0.28 rad counterclockwise, not −6 rad.
    let theta = [0.0, 3.0, -3.0];
    let spline = Spline::with_headings(&s_curve(), &theta, SplineEnds::Natural).unwrap();
    assert_eq!(spline.heading(), None);
    let unwrapped = [0.0, 3.0, 2.0 * std::f64::consts::PI - 3.0];
    for (k, expected) in unwrapped.into_iter().enumerate() {
        let r = spline.reference(2.0 * k as f64);
        // A 3×3 tridiagonal solve on values of order 3: rounding only.
        assert!(
            (r.pose.z - expected).abs() < 1e-12,
            "knot {k}: {}",
            r.pose.z
        );
    }
    // The position spline is the one without headings.
    let plain = Spline::from_waypoints(&s_curve(), Heading::Fixed(0.0)).unwrap();
    for t in [0.3, 1.7, 3.9] {
        assert_eq!(spline.reference(t).pose.xy(), plain.reference(t).pose.xy());
    }
    // Held outside the span, at rest.
    let after = spline.reference(10.0);
    assert!((after.pose.z - unwrapped[2]).abs() < 1e-12 && after.velocity.z == 0.0);
    assert!(matches!(
        Spline::with_headings(&s_curve(), &[0.0, 1.0], SplineEnds::Natural),
        Err(TrajectoryError::HeadingCount {
            found: 2,
            waypoints: 3
        })
    ));
    assert!(matches!(
        Spline::with_headings(&s_curve(), &[0.0, f64::NAN, 1.0], SplineEnds::Natural),
        Err(TrajectoryError::NonFiniteWaypoint {
            index: 1,
            field: "theta",
            ..
        })
    ));
}

#[test]
fn rest_ends_make_pose_rate_continuous_and_zero_at_both_ends() {
    for theta in [None, Some([0.5, 1.0, 0.2])] {
        let rows = mecanum_trajectories::WaypointRows {
            points: s_curve(),
            theta: theta.map(|t| t.to_vec()),
        };
        let natural = Spline::from_rows(&rows, Heading::Tangent, SplineEnds::Natural).unwrap();
        let rest = Spline::from_rows(&rows, Heading::Tangent, SplineEnds::rest()).unwrap();
        for end in [0.0, 4.0] {
            // One-sided values a nanosecond away: the jump, if any, is the end velocity.
            let before = rest.reference(end - 1e-9).velocity;
            let after = rest.reference(end + 1e-9).velocity;
            // With waypoint headings the turn rate is clamped to zero too; a tangent heading's
            // rate is not (near a rest end it tends to the path's curvature times the ratio
            // of jerk to acceleration, a finite value): only (ẋ, ẏ) is checked then.
            let moving = |v: nalgebra::Vector3<f64>| {
                if theta.is_some() {
                    v.norm()
                } else {
                    v.xy().norm()
                }
            };
            // Within a nanosecond of rest the velocity is at most |acceleration|·1e-9 ≈ 1e-9.
            assert!(
                moving(before) < 1e-8 && moving(after) < 1e-8,
                "{before} {after}"
            );
            assert!(moving(rest.reference(end).velocity) < 1e-15);
            // The natural spline's velocity steps there (what `ends = "rest"` fixes).
            let step =
                natural.reference(end - 1e-9).velocity - natural.reference(end + 1e-9).velocity;
            assert!(step.xy().norm() > 0.1, "{step}");
        }
    }
}
