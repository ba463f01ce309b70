//! `trajectory.kind = "twist"`: a scenario that tracks a pose integrated from body twists.

use std::fs;

use mecanum::scenario::{Scenario, TrajectorySpec};
use mecanum_sim::Recording;

fn scenario_in(dir: &std::path::Path, trajectory: &str) -> Result<Scenario, String> {
    let path = dir.join("twist.toml");
    fs::write(
        &path,
        format!(
            "[robot]\npreset = \"paper\"\n[trajectory]\n{trajectory}\n\
             [simulation]\nduration = 2.0\nsettling_time = 1.0\n"
        ),
    )
    .expect("write scenario");
    Scenario::from_toml_path(&path).map_err(|e| e.to_string())
}

#[test]
fn twist_scenario_reads_integrates_and_runs() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::write(
        dir.path().join("cmd_vel.csv"),
        "# a constant twist: a circle of radius 0.4 m\nt, v_x, v_y, omega\n0, 0.2, 0, 0.5\n",
    )
    .expect("write csv");
    let scenario = scenario_in(
        dir.path(),
        "kind = \"twist\"\nfile = \"cmd_vel.csv\"\nstart = [1.0, 0.0]\nheading = 1.5707963267948966",
    )
    .expect("valid");
    assert_eq!(scenario.trajectory().kind(), "twist");
    assert!(matches!(
        scenario.trajectory(),
        TrajectorySpec::Twist { .. }
    ));
    // Heading π/2 at (1, 0): the circle's centre is 0.4 m to the left, at (0.6, 0).
    let r = scenario.trajectory().trajectory().reference(3.0);
    let radius = ((r.pose.x - 0.6).powi(2) + r.pose.y.powi(2)).sqrt();
    assert!((radius - 0.4).abs() < 1e-12, "{radius}");
    // The initial state defaults to the reference's start; the robot tracks it.
    assert_eq!(
        scenario.initial().q,
        nalgebra::Vector3::new(1.0, 0.0, std::f64::consts::FRAC_PI_2)
    );
    let output = scenario.run(Recording::MetricsOnly).expect("runs");
    assert!(
        output
            .metrics
            .settled_max_abs_error
            .iter()
            .all(|e| *e < 1e-3),
        "{:?}",
        output.metrics
    );
}

#[test]
fn twist_scenario_errors_name_the_key() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::write(dir.path().join("bad.csv"), "t,v_x,v_y\n0,0,0\n").expect("write csv");
    fs::write(dir.path().join("ok.csv"), "t,v_x,v_y,omega\n0,0,0,0\n").expect("write csv");
    let cases = [
        ("kind = \"twist\"", "key `trajectory.file`"),
        (
            "kind = \"twist\"\nfile = \"bad.csv\"",
            "line 1: expected the header `t,v_x,v_y,omega`",
        ),
        (
            "kind = \"twist\"\nfile = \"missing.csv\"",
            "cannot read the twist file",
        ),
        (
            "kind = \"twist\"\nfile = \"ok.csv\"\nheading = \"tangent\"",
            "key `trajectory.heading`",
        ),
        (
            "kind = \"twist\"\nfile = \"ok.csv\"\nradius = 1.0",
            "trajectory.radius",
        ),
    ];
    for (table, fragment) in cases {
        let message = scenario_in(dir.path(), table).expect_err(table);
        assert!(message.contains("twist.toml"), "{message}");
        assert!(message.contains(fragment), "{fragment:?} not in {message}");
    }
}
