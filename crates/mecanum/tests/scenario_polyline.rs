//! Authored paths on the realistic platform of `fixtures/scenarios/platform-*.toml`: the square
//! polyline is driven rest to rest and followed without saturating its motors; the waypoint
//! path starts and stops at rest and turns as its `theta` column says. And the errors of the
//! new keys name the key.

use std::path::{Path, PathBuf};

use mecanum::scenario::{Scenario, TrajectorySpec};
use mecanum_sim::{Metrics, Recording};
use mecanum_trajectories::Trajectory;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios")
        .join(name)
}

fn run(scenario: &Scenario) -> Metrics {
    scenario
        .run(Recording::MetricsOnly)
        .expect("the run succeeds")
        .metrics
}

/// Tracking bound over the whole run, m and rad. The platform's runs start on the reference at
/// rest, the design model is the plant and the feed-forward knows the reference's
/// accelerations, so what is left is the hold of the torques over a 1 ms step across the
/// profile's acceleration jumps (1 m/s², 4 rad/s²): measured 3.3e-6 m and 4.2e-6 rad on the
/// square. 1e-4 (0.1 mm, 0.1 mrad) leaves a factor 30 for other platforms' rounding and is
/// three orders below the 17 cm corner overshoot of a spline drawn through the same square.
const TRACKING_BOUND: f64 = 1e-4;

#[test]
fn platform_square_stops_at_each_corner_and_is_followed_without_saturation() {
    let scenario = Scenario::from_toml_path(&fixture("platform-square.toml")).expect("valid");
    let TrajectorySpec::Polyline(path) = &scenario.trajectory() else {
        panic!("expected a polyline, got {}", scenario.trajectory().kind());
    };
    let corners = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
    assert_eq!(path.arrival_times().len(), corners.len());
    assert_eq!(path.reference(0.0).velocity.norm(), 0.0, "at rest at t = 0");
    for (&t, corner) in path.arrival_times().iter().zip(corners) {
        let r = path.reference(t);
        // Exactly zero: the profile's deceleration ramp is written from its end.
        assert_eq!(r.velocity.norm(), 0.0, "at the corner {corner:?}, t = {t}");
        assert!((r.pose.x - corner[0]).abs() < 1e-12 && (r.pose.y - corner[1]).abs() < 1e-12);
    }
    assert!(path.duration() < scenario.simulation().duration);

    let metrics = run(&scenario);
    for (axis, error) in ["x", "y", "theta"].iter().zip(metrics.max_abs_error) {
        assert!(error < TRACKING_BOUND, "max |e_{axis}| = {error:e}");
    }
    assert_eq!(metrics.saturated_steps, [0; 4], "{metrics:?}");
    assert_eq!(metrics.saturated_time, [0.0; 4]);
    // The side's cruise reaches the 16 rad/s the fixture's comment states (0.8 m/s / 0.05 m),
    // so the no-saturation result is at the platform's speed, not below it.
    assert!((metrics.wheel_speed_max - 16.0).abs() < 0.1, "{metrics:?}");
}

#[test]
fn the_same_square_near_the_motors_free_speed_saturates() {
    // The counter-check that the saturation counts above are live: at 1.45 m/s (reached on a
    // 1 m side with 4 m/s²) the wheels turn at 29 rad/s, where the motors give only
    // 2 (1 − 29/30) = 0.067 N m, less than the 0.5 N m per wheel that 4 m/s² needs.
    let path = fixture("platform-square.toml");
    let text = std::fs::read_to_string(&path)
        .expect("fixture")
        .replace("max_speed = 0.8 ", "max_speed = 1.45 ")
        .replace("max_acceleration = 1.0 ", "max_acceleration = 4.0 ");
    let fast = Scenario::from_toml_str(&text, "fast-square.toml", path.parent().expect("dir"))
        .expect("valid");
    let metrics = run(&fast);
    assert!(
        metrics.saturated_steps.iter().any(|&n| n > 0),
        "{metrics:?}"
    );
}

#[test]
fn platform_waypoints_start_and_stop_at_rest_and_turn_as_the_theta_column_says() {
    let scenario = Scenario::from_toml_path(&fixture("platform-waypoints.toml")).expect("valid");
    let TrajectorySpec::Waypoints { spline, .. } = &scenario.trajectory() else {
        panic!("expected waypoints, got {}", scenario.trajectory().kind());
    };
    // The rows of platform-waypoints.csv: (t, theta).
    let theta = [
        (0.0, 0.0),
        (2.0, 0.0),
        (4.0, 0.6),
        (6.0, 0.9),
        (8.0, 0.3),
        (10.0, 0.0),
    ];
    for (t, expected) in theta {
        let r = spline.reference(t);
        // A 6×6 tridiagonal solve on values below 1: rounding only.
        assert!(
            (r.pose.z - expected).abs() < 1e-12,
            "theta({t}) = {}",
            r.pose.z
        );
    }
    for end in [0.0, 10.0] {
        // Rest ends: pose rate zero at the end and continuous across it (within a microsecond
        // of rest the rate is at most |acceleration|·1e-6 ≈ 1e-6).
        assert!(spline.reference(end).velocity.norm() < 1e-15, "t = {end}");
        for side in [-1e-6, 1e-6] {
            let v = spline.reference(end + side).velocity;
            assert!(v.norm() < 1e-5, "t = {end} {side:+e}: {v}");
        }
    }
    let metrics = run(&scenario);
    for (axis, error) in ["x", "y", "theta"].iter().zip(metrics.max_abs_error) {
        assert!(error < TRACKING_BOUND, "max |e_{axis}| = {error:e}");
    }
    assert_eq!(metrics.saturated_steps, [0; 4], "{metrics:?}");
}

/// CSV files written beside a scenario: (name, text).
type Files<'a> = &'a [(&'a str, &'a str)];

/// The message for the `[trajectory]` table `table` (in a scenario of 1 s), with
/// `files` written beside it.
fn error_for(table: &str, files: Files<'_>) -> String {
    let dir = tempfile::tempdir().expect("temporary directory");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write csv");
    }
    let text = format!(
        "[robot]\npreset = \"paper\"\n[trajectory]\n{table}\n[simulation]\nduration = 1.0\nsettling_time = 0.5\n"
    );
    Scenario::from_toml_str(&text, "x.toml", dir.path())
        .expect_err(table)
        .to_string()
}

#[test]
fn polyline_and_waypoint_errors_name_the_key_and_what_was_expected() {
    let polyline = "kind = \"polyline\"\nheading = 0.0\nmax_speed = 1.0\nmax_acceleration = 1.0";
    let theta_csv = [("h.csv", "t,x,y,theta\n0,0,0,0\n1,1,0,abc\n")];
    let cases: Vec<(String, Files<'_>, &str)> = vec![
        (
            polyline.to_owned(),
            &[],
            "x.toml: key `trajectory.points` is missing: expected an array of at least 2 points",
        ),
        (
            format!("{polyline}\npoints = [[0.0, 0.0]]"),
            &[],
            "x.toml: key `trajectory.points` = [[0.0, 0.0]]: expected at least 2 points [x, y], m",
        ),
        (
            format!("{polyline}\npoints = [[0.0, 0.0], [1.0]]"),
            &[],
            "x.toml: key `trajectory.points[1]` has 1 entries, expected 2",
        ),
        (
            format!("{polyline}\npoints = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]]"),
            &[],
            "x.toml: key `trajectory.points[2]` = [1.0, 0.0]: expected a point different from \
             the previous one",
        ),
        (
            format!("{polyline}\npoints = [[0.0, 0.0], [1.0, nan]]"),
            &[],
            "x.toml: key `trajectory.points[1][1]` = nan: expected a finite number",
        ),
        (
            "kind = \"polyline\"\nheading = 0.0\npoints = [[0, 0], [1, 0]]\nmax_speed = 1.0"
                .to_owned(),
            &[],
            "x.toml: key `trajectory.max_acceleration` is missing: expected a finite number > 0, \
             m/s^2",
        ),
        (
            "kind = \"polyline\"\nheading = 0.0\npoints = [[0, 0], [1, 0]]\nmax_speed = -1.0\n\
             max_acceleration = 1.0"
                .to_owned(),
            &[],
            "x.toml: key `trajectory.max_speed` = -1.0: expected a finite number > 0",
        ),
        (
            "kind = \"polyline\"\npoints = [[0, 0], [1, 0]]\nmax_speed = 1.0\n\
             max_acceleration = 1.0"
                .to_owned(),
            &[],
            "x.toml: key `trajectory.max_turn_rate` is missing: expected a finite number > 0, \
             rad/s: with heading = \"tangent\" (the default)",
        ),
        (
            format!("{polyline}\npoints = [[0, 0], [1, 0]]\nmax_turn_rate = 1.0"),
            &[],
            "x.toml: key `trajectory.max_turn_rate` = 1.0: expected no turn limit with a fixed \
             heading",
        ),
        (
            format!("{polyline}\npoints = [[0, 0], [1, 0]]\nfile = \"p.csv\""),
            &[],
            "x.toml: key `trajectory.file` is not accepted for trajectory kind \"polyline\" (its \
             keys: kind, heading, points, max_speed, max_acceleration, max_turn_rate, \
             max_turn_acceleration)",
        ),
        (
            "kind = \"waypoints\"\nfile = \"h.csv\"\nends = \"clamped\"".to_owned(),
            &theta_csv,
            "x.toml: key `trajectory.ends` = \"clamped\": expected one of \"natural\", \"rest\"",
        ),
        (
            "kind = \"waypoints\"\nfile = \"h.csv\"".to_owned(),
            &theta_csv,
            "h.csv\": line 3: column `theta`: `abc` is not a number",
        ),
        (
            "kind = \"waypoints\"\nfile = \"ok.csv\"\nheading = 0.5".to_owned(),
            &[("ok.csv", "t,x,y,theta\n0,0,0,0\n1,1,0,1\n")],
            "x.toml: key `trajectory.heading` = 0.5: expected no heading: the waypoint file",
        ),
        (
            "kind = \"line\"\nvelocity = [1.0, 0.0]\nends = \"rest\"".to_owned(),
            &[],
            "x.toml: key `trajectory.ends` is not accepted for trajectory kind \"line\"",
        ),
    ];
    for (table, files, fragment) in cases {
        let message = error_for(&table, files);
        assert!(
            message.contains(fragment),
            "for\n{table}\nexpected {fragment:?}\nin {message:?}"
        );
    }
}

#[test]
fn a_fixed_heading_polyline_reads_and_holds_its_heading() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let text = "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"polyline\"\nheading = 0.25\n\
                points = [[0, 0], [0.5, 0], [0.5, 0.5]]\nmax_speed = 0.5\nmax_acceleration = 1\n\
                [simulation]\nduration = 2.0\nsettling_time = 1.0\n";
    let scenario = Scenario::from_toml_str(text, "x.toml", dir.path()).expect("valid");
    let TrajectorySpec::Polyline(path) = &scenario.trajectory() else {
        panic!("expected a polyline");
    };
    // Two sides of 0.5 m at 0.5 m/s and 1 m/s²: 0.5 s up, 0.5 s cruising, 0.5 s down each.
    assert!((path.duration() - 3.0).abs() < 1e-12);
    for t in [0.0, 0.7, 1.5, 2.2, 10.0] {
        assert_eq!(path.reference(t).pose.z, 0.25, "t = {t}");
    }
    assert_eq!(scenario.initial().q, nalgebra::Vector3::new(0.0, 0.0, 0.25));
}

#[test]
fn hostile_values_of_the_platform_fixtures_trajectory_keys_never_panic() {
    // Each `[trajectory]` value of both fixtures replaced by hostile ones: the result is a
    // scenario or an error naming the file, never a panic.
    // The path-specific values first (points out of range or repeated, subnormal limits),
    // then the generic ones.
    let hostile = [
        "[[1e308, 0]]",
        "[[0, 0], [0, 0]]",
        "[[0, 0], [1e308, 0], [-1e308, 0]]",
        "1e-320",
        "nan",
        "-inf",
        "0",
        "1e308",
        "\"x\"",
        "[]",
        "[1, 2]",
        "true",
    ];
    let mut mutations = 0;
    for name in ["platform-square.toml", "platform-waypoints.toml"] {
        let path = fixture(name);
        let text = std::fs::read_to_string(&path).expect("fixture");
        let start = text.find("[trajectory]").expect("a trajectory table");
        let end = start + text[start..].find("\n[").expect("a table after it");
        for line in text[start..end].lines() {
            let Some((key, _)) = line.split_once(" = ").filter(|_| !line.starts_with('#')) else {
                continue;
            };
            for value in hostile {
                let mutated = text.replacen(line, &format!("{key} = {value}"), 1);
                match Scenario::from_toml_str(&mutated, "x.toml", path.parent().expect("dir")) {
                    Ok(_) => {}
                    Err(error) => assert!(error.to_string().starts_with("x.toml: "), "{error}"),
                }
                mutations += 1;
            }
        }
    }
    // 7 keys in the square's table, 3 in the waypoints' (kind, file, ends), 12 values each.
    assert_eq!(mutations, 10 * 12);
}
