//! Unit tests of the scenario layer: defaults, and one test per kind of malformed input, each
//! checking that the message names the file, the key path and the expectation.

use std::f64::consts::FRAC_PI_2;
use std::path::Path;

use mecanum_model::RobotParams;
use mecanum_sim::{HybridLqrSettings, LqrDesign, Recording};

use super::*;

/// `text` as a scenario, with the paper's robot and circle where it names none (see
/// [`test_support`]); [`parse_exactly`] for the text as it is.
fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    parse_exactly(&test_support::naming_the_paper_robot(text))
}

/// The smallest valid scenario: the paper's robot on the paper's circle.
const PAPER_ROBOT_AND_CIRCLE: &str = "[robot]\npreset = \"paper\"\n[trajectory]\n";

fn parse_exactly(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(text, "x.toml", Path::new("."))
}

fn message(text: &str) -> String {
    parse(text)
        .expect_err("the scenario must be rejected")
        .to_string()
}

#[test]
fn the_paper_robot_on_an_empty_trajectory_table_is_the_papers_circle() {
    let scenario = parse("").expect("defaults are valid");
    assert_eq!(scenario.name, "x");
    assert_eq!(scenario.robot, RobotParams::paper());
    assert!(matches!(
        &scenario.trajectory,
        TrajectorySpec::Circle(c) if *c == mecanum_trajectories::Circle::paper()
    ));
    // The paper's initial pose q = (1, 0, π/2)ᵀ is the desired pose at t = 0 of its circle
    // with a tangent heading; cos/sin of 0 are exact, the heading within one rounding.
    assert_eq!(scenario.initial.q[0], 1.0);
    assert_eq!(scenario.initial.q[1], 0.0);
    assert!((scenario.initial.q[2] - FRAC_PI_2).abs() < 1e-15);
    assert_eq!(scenario.initial.q_dot, nalgebra::Vector3::zeros());
    assert_eq!(
        scenario.controller,
        ControllerSpec::HybridLqr(HybridLqrSettings::paper())
    );
    assert_eq!(scenario.simulation.duration, 15.707963267948966);
    assert_eq!(scenario.simulation.step, 0.001);
    assert_eq!(scenario.simulation.control_period, None);
    assert_eq!(scenario.simulation.actuator, None);
    assert_eq!(scenario.simulation.settling_time, DEFAULT_SETTLING_TIME);
}

#[test]
fn explicit_keys_override_defaults_and_integers_are_numbers() {
    let scenario = parse(
        r#"
        name = "custom"
        [robot]
        model = "as-printed"
        platform_mass = 10
        mass_center_offset = [0.0, 0.0]
        [trajectory]
        kind = "circle"
        radius = 2
        angular_rate = -0.5
        phase = 1
        heading = 0.25
        [initial]
        velocity = [0.1, 0.0, 0.0]
        [controller]
        q = [1, 2, 3, 4]
        r = [5, 6, 7, 8]
        kinematic_gain = [1.0, 2.0, 3.0]
        feedforward = false
        design = "discrete"
        [actuator]
        max_torque = 1.5
        [simulation]
        duration = 2
        step = 0.002
        control_period = 0.006
        settling_time = 1
        "#,
    )
    .expect("valid");
    assert_eq!(scenario.name, "custom");
    assert_eq!(scenario.robot.platform_mass, 10.0);
    assert_eq!(
        scenario.robot.variant,
        mecanum_model::ModelVariant::AsPrinted
    );
    let TrajectorySpec::Circle(circle) = &scenario.trajectory else {
        panic!("a circle")
    };
    assert_eq!(
        (circle.radius, circle.angular_rate, circle.phase),
        (2.0, -0.5, 1.0)
    );
    assert_eq!(circle.heading, mecanum_trajectories::Heading::Fixed(0.25));
    // Only the velocity is given: the pose defaults to the desired one at t = 0.
    assert_eq!(scenario.initial.q[2], 0.25);
    assert_eq!(scenario.initial.q_dot[0], 0.1);
    let ControllerSpec::HybridLqr(settings) = scenario.controller else {
        panic!("hybrid LQR")
    };
    assert_eq!(settings.q, [1.0, 2.0, 3.0, 4.0]);
    assert_eq!(settings.r, [5.0, 6.0, 7.0, 8.0]);
    assert_eq!(settings.kinematic_gain, [1.0, 2.0, 3.0]);
    assert!(!settings.feedforward);
    // A discrete design uses the controller's sample period.
    assert_eq!(settings.design, LqrDesign::Discrete { period: 0.006 });
    assert_eq!(
        scenario.simulation.actuator,
        Some(mecanum_sim::ActuatorLimits::clamp(1.5))
    );
    assert_eq!(scenario.simulation.control_period, Some(0.006));
}

#[test]
fn name_defaults_to_the_file_stem() {
    let scenario = Scenario::from_toml_str(
        PAPER_ROBOT_AND_CIRCLE,
        "dir/sub/paper-circle.toml",
        Path::new("dir"),
    )
    .expect("valid");
    assert_eq!(scenario.name, "paper-circle");
    assert!(message("name = \" \"").contains("key `name`"));
}

#[test]
fn toml_syntax_errors_carry_line_and_column() {
    let text = format!("{PAPER_ROBOT_AND_CIRCLE}[controller]\nq = [1.0, 2.0\n");
    let error = parse_exactly(&text).expect_err("unclosed array");
    let ScenarioError::Syntax { line, column, .. } = &error else {
        panic!("a syntax error, got {error:?}")
    };
    assert_eq!((*line, *column), (5, 14));
    let text = error.to_string();
    assert!(
        text.starts_with("x.toml: line 5, column 14: invalid TOML: "),
        "{text}"
    );
    assert!(text.contains("expected `]`"), "{text}");
}

#[test]
fn unknown_keys_name_the_key_and_its_table() {
    let text = parse_exactly(
        "[robot]\npreset = \"paper\"\nplatform_mass = 8.0\nplatfrom_inertia = 0.2\n[trajectory]\n",
    )
    .expect_err("a typo")
    .to_string();
    assert!(text.contains("key `robot.platfrom_inertia`"), "{text}");
    assert!(text.contains("unknown field `platfrom_inertia`"), "{text}");
    assert!(text.contains("line 4, column 1"), "{text}");
    // The list of accepted keys comes with it.
    assert!(text.contains("platform_inertia"), "{text}");

    let text = message("bogus = 1\n");
    assert!(text.contains("key `bogus`: unknown field"), "{text}");
    let text = message("[simulation]\ndt = 0.001\n");
    assert!(text.contains("key `simulation.dt`"), "{text}");
    let text = message("[controllr]\n");
    assert!(text.contains("key `controllr`"), "{text}");
}

#[test]
fn wrong_types_name_the_key_path_down_to_the_array_entry() {
    let text = message("[controller]\nq = [1.0, 2.0, \"z\", 4.0]\n");
    assert!(text.contains("key `controller.q[2]`"), "{text}");
    assert!(
        text.contains("invalid type: string \"z\", expected f64"),
        "{text}"
    );

    let text = message("[controller]\nfeedforward = 1\n");
    assert!(text.contains("key `controller.feedforward`"), "{text}");
    assert!(text.contains("expected a boolean"), "{text}");

    let text = parse_exactly("robot = 3\n[trajectory]\n")
        .expect_err("not a table")
        .to_string();
    assert!(text.contains("key `robot`"), "{text}");
    assert!(text.contains("expected a table"), "{text}");

    let text = message("[simulation]\nduration = \"long\"\n");
    assert!(text.contains("key `simulation.duration`"), "{text}");
}

#[test]
fn wrong_lengths_name_the_key_and_both_counts() {
    assert_eq!(
        message("[controller]\nq = [1.0, 2.0, 3.0]\n"),
        "x.toml: key `controller.q` has 3 entries, expected 4"
    );
    assert_eq!(
        message("[initial]\npose = [1.0, 0.0]\n"),
        "x.toml: key `initial.pose` has 2 entries, expected 3"
    );
    assert_eq!(
        message("[robot]\nmass_center_offset = [0.1, 0.2, 0.3]\n"),
        "x.toml: key `robot.mass_center_offset` has 3 entries, expected 2"
    );
    assert_eq!(
        message("[controller]\nkind = \"open-loop\"\ntorque = []\n"),
        "x.toml: key `controller.torque` has 0 entries, expected 4"
    );
}

#[test]
fn out_of_range_and_non_finite_values_name_key_value_and_range() {
    assert_eq!(
        message("[simulation]\nstep = -0.001\n"),
        "x.toml: key `simulation.step` = -0.001: expected a finite number > 0"
    );
    assert_eq!(
        message("[simulation]\nduration = nan\n"),
        "x.toml: key `simulation.duration` = nan: expected a finite number > 0"
    );
    assert_eq!(
        message("[controller]\nr = [4.36, 5.88, 0.0, 7.28]\n"),
        "x.toml: key `controller.r[2]` = 0.0: expected a finite number > 0"
    );
    assert_eq!(
        message("[controller]\nq = [12.59, -1.0, 18.22, 14.87]\n"),
        "x.toml: key `controller.q[1]` = -1.0: expected a finite number >= 0"
    );
    assert_eq!(
        message("[controller]\nkinematic_gain = [5.0, inf, 5.0]\n"),
        "x.toml: key `controller.kinematic_gain[1]` = inf: expected a finite number >= 0"
    );
    assert_eq!(
        message("[actuator]\nmax_torque = 0\n"),
        "x.toml: key `actuator.max_torque` = 0.0: expected a finite number > 0"
    );
    assert_eq!(
        message("[initial]\nvelocity = [0.0, -inf, 0.0]\n"),
        "x.toml: key `initial.velocity[1]` = -inf: expected a finite number"
    );
    assert_eq!(
        message("[trajectory]\nradius = -1.0\n"),
        "x.toml: key `trajectory.radius` = -1.0: expected a finite number > 0"
    );
    assert!(
        message("[trajectory]\nangular_rate = 0\n").contains("key `trajectory.angular_rate` = 0.0")
    );
}

#[test]
fn robot_parameters_are_checked_by_the_model_and_named_as_keys() {
    assert_eq!(
        message("[robot]\nwheel_radius = 0.0\n"),
        "x.toml: key `robot.wheel_radius` = 0.0: expected a finite number > 0"
    );
    assert_eq!(
        message("[robot]\nwheel_mass = -0.5\n"),
        "x.toml: key `robot.wheel_mass` = -0.5: expected a finite number >= 0"
    );
    assert!(
        message("[robot]\nhalf_length = 0.0\nhalf_width = 0.0\n")
            .contains("key `robot.half_length`")
    );
    assert!(
        message("[robot]\nfriction_smoothing = 0.0\n").contains("key `robot.friction_smoothing`")
    );
    assert_eq!(
        message("[robot]\nmodel = \"printed\"\n"),
        "x.toml: key `robot.model` = \"printed\": expected one of \"nonholonomic\", \"paper-lagrangian\", \"as-printed\""
    );
    // The retired default is refused, with a pointer to its new name.
    let retired = message("[robot]\nmodel = \"derived\"\n");
    assert!(
        retired.starts_with(
            "x.toml: key `robot.model` = \"derived\": expected one of \"nonholonomic\""
        ),
        "{retired}"
    );
    assert!(
        retired.contains("renamed \"paper-lagrangian\""),
        "{retired}"
    );
}

#[test]
fn a_short_run_that_sets_no_settling_time_settles_over_its_second_half() {
    // min(3 s, duration / 2): a 2 s run is valid and its settled window is [1, 2] s ...
    let short = parse("[simulation]\nduration = 2.0\n").expect("a 2 s run is valid");
    assert_eq!(short.simulation.settling_time, 1.0);
    // ... and from 6 s on the paper's 3 s is kept (the golden runs are 15.7 s and longer).
    let six = parse("[simulation]\nduration = 6.0\n").expect("valid");
    assert_eq!(six.simulation.settling_time, DEFAULT_SETTLING_TIME);
    assert_eq!(default_settling_time(20.0), DEFAULT_SETTLING_TIME);
}

#[test]
fn step_longer_than_duration_and_settling_after_the_end_are_rejected() {
    assert_eq!(
        message("[simulation]\nduration = 0.5\nstep = 1.0\nsettling_time = 0.1\n"),
        "x.toml: key `simulation.step` = 1.0: expected a step no longer than simulation.duration = 0.5"
    );
    // An explicit settling time at or after the end is refused, naming the key.
    let text = message("[simulation]\nduration = 2.0\nsettling_time = 2.0\n");
    assert!(
        text.starts_with("x.toml: key `simulation.settling_time` = 2.0: expected a time in [0, simulation.duration = 2.0)"),
        "{text}"
    );
    let text = message("[simulation]\nstep = 0.001\ncontrol_period = 0.0025\n");
    assert_eq!(
        text,
        "x.toml: key `simulation.control_period` = 0.0025: expected a whole multiple (1, 2, 3, ...) of simulation.step = 0.001"
    );
    assert!(
        message("[simulation]\ncontrol_period = 0.0005\n").contains("simulation.control_period")
    );
    // Decimal round-off (0.003 / 0.001 = 2.9999999999999996) is not a fault.
    assert!(parse("[simulation]\ncontrol_period = 0.003\n").is_ok());
}

#[test]
fn unknown_kinds_list_the_accepted_ones() {
    assert_eq!(
        message("[trajectory]\nkind = \"square\"\n"),
        "x.toml: key `trajectory.kind` = \"square\": expected one of \"circle\", \"infinity\", \"lissajous\", \"line\", \"waypoints\", \"twist\", \"polyline\""
    );
    assert_eq!(
        message("[controller]\nkind = \"pid\"\n"),
        "x.toml: key `controller.kind` = \"pid\": expected one of \"hybrid-lqr\", \"open-loop\""
    );
    assert_eq!(
        message("[controller]\ndesign = \"zoh\"\n"),
        "x.toml: key `controller.design` = \"zoh\": expected one of \"continuous\", \"discrete\""
    );
}

#[test]
fn keys_of_another_kind_name_the_key_and_the_kind() {
    assert_eq!(
        message("[trajectory]\nkind = \"line\"\nvelocity = [0.1, 0.0]\nradius = 1.0\n"),
        "x.toml: key `trajectory.radius` is not accepted for trajectory kind \"line\" (its keys: kind, heading, start, velocity)"
    );
    assert_eq!(
        message("[controller]\nkind = \"open-loop\"\ntorque = [0, 0, 0, 0]\nq = [1, 1, 1, 1]\n"),
        "x.toml: key `controller.q` is not accepted for controller kind \"open-loop\" (its keys: kind, torque)"
    );
    assert!(
        message("[controller]\ntorque = [0, 0, 0, 0]\n")
            .contains("key `controller.torque` is not accepted for controller kind \"hybrid-lqr\"")
    );
}

#[test]
fn required_keys_of_a_kind_are_reported_missing() {
    assert_eq!(
        message("[controller]\nkind = \"open-loop\"\n"),
        "x.toml: key `controller.torque` is missing: expected an array of 4 constant wheel torques, N m"
    );
    assert!(
        message("[trajectory]\nkind = \"line\"\n").contains("key `trajectory.velocity` is missing")
    );
    assert!(
        message("[trajectory]\nkind = \"lissajous\"\nrate = [1, 2]\n")
            .contains("key `trajectory.amplitude` is missing")
    );
    assert!(
        message("[trajectory]\nkind = \"waypoints\"\n")
            .contains("key `trajectory.file` is missing")
    );
}

#[test]
fn heading_must_be_tangent_or_an_angle() {
    assert_eq!(
        message("[trajectory]\nheading = \"forward\"\n"),
        "x.toml: key `trajectory.heading` = \"forward\": expected \"tangent\" or a fixed angle in rad (a finite number)"
    );
    assert!(message("[trajectory]\nheading = nan\n").contains("key `trajectory.heading` = nan"));
    assert!(message("[trajectory]\nheading = [1.0]\n").contains("key `trajectory.heading`"));
}

#[test]
fn open_loop_scenarios_keep_their_torques() {
    let scenario = parse(
        "[controller]\nkind = \"open-loop\"\ntorque = [0.1, -0.1, 0.1, -0.1]\n[actuator]\nmax_torque = 2\n",
    )
    .expect("valid");
    assert_eq!(
        scenario.controller,
        ControllerSpec::OpenLoop([0.1, -0.1, 0.1, -0.1])
    );
    assert_eq!(
        scenario.simulation.actuator,
        Some(mecanum_sim::ActuatorLimits::clamp(2.0))
    );
    let text = scenario
        .with_weights([1.0; 4], [1.0; 4])
        .expect_err("open loop has no weights")
        .to_string();
    assert!(
        text.contains("key `controller.kind` = \"open-loop\""),
        "{text}"
    );
}

#[test]
fn with_weights_replaces_only_q_and_r_and_checks_them() {
    let scenario = parse("[controller]\nkinematic_gain = [2.0, 3.0, 4.0]\n").expect("valid");
    let tuned = scenario
        .with_weights([1.0, 2.0, 3.0, 0.0], [0.5, 0.6, 0.7, 0.8])
        .expect("valid weights");
    let ControllerSpec::HybridLqr(settings) = tuned.controller else {
        panic!("hybrid LQR")
    };
    assert_eq!(settings.q, [1.0, 2.0, 3.0, 0.0]);
    assert_eq!(settings.r, [0.5, 0.6, 0.7, 0.8]);
    assert_eq!(settings.kinematic_gain, [2.0, 3.0, 4.0]);
    assert_eq!(tuned.simulation, scenario.simulation);
    assert_eq!(
        scenario
            .with_weights([1.0; 4], [1.0, 1.0, f64::NAN, 1.0])
            .expect_err("NaN weight")
            .to_string(),
        "x.toml: key `controller.r[2]` = nan: expected a finite number > 0"
    );
}

#[test]
fn missing_files_are_read_errors_naming_the_file() {
    let error = Scenario::from_toml_path(Path::new("no/such/scenario.toml")).expect_err("missing");
    assert!(matches!(
        error,
        ScenarioError::Read {
            kind: std::io::ErrorKind::NotFound,
            ..
        }
    ));
    assert!(
        error
            .to_string()
            .starts_with("no/such/scenario.toml: cannot read"),
        "{error}"
    );
}

fn fixtures_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios")
}

#[test]
fn the_paper_circle_fixture_spells_out_the_defaults() {
    let fixture = Scenario::from_toml_path(&fixtures_dir().join("paper-circle.toml"))
        .expect("fixture is valid");
    let defaults = parse("name = \"paper-circle\"").expect("defaults");
    assert_eq!(fixture.name, "paper-circle");
    assert_eq!(fixture.robot, defaults.robot);
    assert_eq!(fixture.controller, defaults.controller);
    assert_eq!(fixture.simulation, defaults.simulation);
    // The fixture writes the paper's π/2 as a decimal; the default is computed by the tangent
    // heading, equal to within one rounding of π/2.
    assert_eq!(fixture.initial.q[0], defaults.initial.q[0]);
    assert!((fixture.initial.q[2] - defaults.initial.q[2]).abs() < 1e-15);
    assert!(matches!(
        (&fixture.trajectory, &defaults.trajectory),
        (TrajectorySpec::Circle(a), TrajectorySpec::Circle(b)) if a == b
    ));
}

#[test]
fn the_infinity_fixture_is_the_papers_figure_eight_from_its_start() {
    let scenario = Scenario::from_toml_path(&fixtures_dir().join("paper-infinity.toml"))
        .expect("fixture is valid");
    let TrajectorySpec::Infinity(curve) = &scenario.trajectory else {
        panic!("an infinity trajectory")
    };
    assert_eq!(*curve, mecanum_trajectories::Lissajous::paper_infinity());
    // x_d = sin 0.2t, y_d = sin 0.4t start at the origin, moving along (0.2, 0.4).
    assert_eq!(scenario.initial.q[0], 0.0);
    assert_eq!(scenario.initial.q[1], 0.0);
    assert!((scenario.initial.q[2] - 0.4f64.atan2(0.2)).abs() < 1e-15);
    assert_eq!(scenario.simulation.duration, 31.41592653589793);
    // `kind = "infinity"` alone gives the same curve.
    let bare = parse("[trajectory]\nkind = \"infinity\"\n").expect("valid");
    assert!(matches!(&bare.trajectory, TrajectorySpec::Infinity(c) if c == curve));
}

#[test]
fn the_other_fixtures_are_valid() {
    let open = Scenario::from_toml_path(&fixtures_dir().join("open-loop.toml")).expect("valid");
    assert_eq!(open.controller, ControllerSpec::OpenLoop([0.05; 4]));
    let waypoints =
        Scenario::from_toml_path(&fixtures_dir().join("waypoints.toml")).expect("valid");
    let TrajectorySpec::Waypoints { file, .. } = &waypoints.trajectory else {
        panic!("a waypoint trajectory")
    };
    // Resolved against the scenario's directory, not the working directory.
    assert!(
        file.ends_with("fixtures/scenarios/waypoints.csv"),
        "{}",
        file.display()
    );
    assert_eq!(waypoints.simulation.control_period, Some(0.002));
    assert_eq!(
        waypoints.simulation.actuator,
        Some(mecanum_sim::ActuatorLimits::clamp(1.5))
    );
}

#[test]
fn waypoint_file_errors_name_the_csv_and_its_line() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"waypoints\"\nfile = \"path.csv\"\nheading = 0.0\n";

    let missing = Scenario::from_toml_str(scenario, "w.toml", dir.path()).expect_err("no file");
    let text = missing.to_string();
    assert!(matches!(missing, ScenarioError::Waypoints { .. }));
    assert!(
        text.starts_with("w.toml: key `trajectory.file` = \""),
        "{text}"
    );
    assert!(
        text.contains("path.csv\": cannot read the waypoint file"),
        "{text}"
    );

    std::fs::write(
        dir.path().join("path.csv"),
        "t,x,y\n0,0,0\n# note\n1,abc,0\n",
    )
    .expect("write csv");
    let text = Scenario::from_toml_str(scenario, "w.toml", dir.path())
        .expect_err("bad number")
        .to_string();
    assert!(
        text.ends_with("path.csv\": line 4: column `x`: `abc` is not a number"),
        "{text}"
    );

    std::fs::write(dir.path().join("path.csv"), "t,x\n0,0\n").expect("write csv");
    let text = Scenario::from_toml_str(scenario, "w.toml", dir.path())
        .expect_err("bad header")
        .to_string();
    assert!(
        text.contains("line 1: expected the header `t,x,y`"),
        "{text}"
    );

    std::fs::write(dir.path().join("path.csv"), "t,x,y\n0,0,0\n1,1,0\n").expect("write csv");
    let ok = Scenario::from_toml_str(scenario, "w.toml", dir.path()).expect("valid CSV");
    assert_eq!(ok.trajectory.kind(), "waypoints");
}

#[test]
fn paths_that_stop_need_a_fixed_heading() {
    let text = message("[trajectory]\nkind = \"line\"\nvelocity = [0.0, 0.0]\n");
    assert!(
        text.starts_with("x.toml: key `trajectory.heading` = \"tangent\": expected a fixed angle"),
        "{text}"
    );
    assert!(parse("[trajectory]\nkind = \"line\"\nvelocity = [0.0, 0.0]\nheading = 0.0\n").is_ok());
    // A Lissajous curve with equal rates and equal phases retraces a segment and stops at its
    // ends (x and y are the same sine).
    let text = message("[trajectory]\nkind = \"lissajous\"\namplitude = [1, 1]\nrate = [1, 1]\n");
    assert!(text.contains("key `trajectory.heading`"), "{text}");
}

#[test]
fn a_trajectory_that_overflows_at_the_start_is_bad_input() {
    // Every parameter is finite and positive, but ω² A overflows the acceleration.
    let text = message(
        "[trajectory]\nkind = \"lissajous\"\namplitude = [1, 1]\nrate = [1e300, 1e300]\nphase = [0, 1]\n",
    );
    assert!(
        text.starts_with("x.toml: key `trajectory`")
            && text.contains("finite")
            && text.contains("lissajous"),
        "{text}"
    );
}

#[test]
fn simulator_settings_errors_map_to_scenario_keys() {
    let check = Checker { file: "x.toml" };
    let error = |name, value| mecanum_sim::SimError::InvalidSetting {
        name,
        value,
        expected: "something",
    };
    let key = |e: ScenarioError| match e {
        ScenarioError::InvalidValue { key, .. } => key,
        other => panic!("not an invalid value: {other:?}"),
    };
    assert_eq!(
        key(simulation::sim_setting_error(check, error("q[2]", -1.0))),
        "controller.q[2]"
    );
    assert_eq!(
        key(simulation::sim_setting_error(check, error("r[0]", 0.0))),
        "controller.r[0]"
    );
    assert_eq!(
        key(simulation::sim_setting_error(
            check,
            error("design.period", 0.0)
        )),
        "controller.design"
    );
    assert_eq!(
        key(simulation::sim_setting_error(
            check,
            error("max_torque", 0.0)
        )),
        "actuator.max_torque"
    );
    assert_eq!(
        key(simulation::sim_setting_error(check, error("step", 0.0))),
        "simulation.step"
    );
}

#[test]
fn run_errors_say_whether_they_are_bad_input_or_divergence() {
    // Q = 0 with A = 0 (no damping in the wheel-space model) leaves the wheel speeds
    // undetectable: the Riccati equation has no stabilizing solution. The file is refused when
    // it is read (the design is tried once then), naming the weights ...
    let text = "[controller]\nq = [0, 0, 0, 0]\n[simulation]\nduration = 0.01\nsettling_time = 0\n";
    let refused = message(text);
    assert!(
        refused.starts_with("x.toml: key `controller.q` = [0.0, 0.0, 0.0, 0.0]: expected weights"),
        "{refused}"
    );
    assert!(refused.contains("LQR design failed"), "{refused}");
    // ... and the same weights set later (as the tuner does) fail the run as bad input.
    let zero_q = parse("[simulation]\nduration = 0.01\nsettling_time = 0\n")
        .expect("valid")
        .with_weights([0.0; 4], [1.0; 4])
        .expect("Q >= 0 is accepted by the file check");
    let error = zero_q
        .run(Recording::MetricsOnly)
        .expect_err("no stabilizing LQR");
    assert!(!error.is_divergence());
    assert!(
        error
            .to_string()
            .starts_with("x.toml: keys `controller.q`, `controller.r`: LQR design failed"),
        "{error}"
    );

    let huge = parse(
        "[controller]\nkind = \"open-loop\"\ntorque = [1e300, 1e300, 1e300, 1e300]\n\
         [simulation]\nduration = 0.01\nsettling_time = 0\n",
    )
    .expect("finite torques are accepted");
    let error = huge.run(Recording::FullLog).expect_err("overflows");
    assert!(error.is_divergence());
    assert!(
        error.to_string().contains("simulation diverged at t = "),
        "{error}"
    );
}

#[test]
fn running_a_scenario_logs_every_step_from_its_initial_state() {
    let scenario = parse("[simulation]\nduration = 0.05\nsettling_time = 0.01\n").expect("valid");
    let output = scenario.run(Recording::FullLog).expect("runs");
    assert_eq!(output.metrics.steps, 50);
    assert_eq!(output.log.len(), 51);
    assert_eq!(output.log[0].state, scenario.initial);
    let csv = report::log_csv(&output.log);
    assert_eq!(csv.lines().count(), 52);
    assert_eq!(csv.lines().next(), Some(report::LOG_HEADER));
    // Every field parses back to the logged value exactly (shortest round-trip formatting).
    let last: Vec<f64> = csv
        .lines()
        .last()
        .expect("rows")
        .split(',')
        .map(|v| v.parse().expect("number"))
        .collect();
    let row = output.log[50];
    assert_eq!(last[0], row.t);
    assert_eq!(&last[1..4], row.state.q.as_slice());
    assert_eq!(&last[13..17], row.wheel_speeds.as_slice());
    assert_eq!(&last[17..21], row.torques.as_slice());
}

/// The text of a markdown cell written as a double-backtick code span (`` text ``).
fn code_span(cell: &str) -> Option<&str> {
    cell.trim().strip_prefix("`` ")?.strip_suffix(" ``")
}

#[test]
fn docs_error_table_is_what_the_code_says() {
    let docs = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/interfaces.md"),
    )
    .expect("docs/interfaces.md");
    let section = docs
        .split("### Errors in scenario files")
        .nth(1)
        .and_then(|rest| rest.split("\n## ").next())
        .expect("the error section");
    // An empty base directory keeps `missing.csv` relative, as the docs show it (the tests'
    // working directory, the crate's, has no such file).
    let mut checked = 0;
    for row in section.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = row.trim_matches('|').split(" | ").collect();
        let [fault, input, expected] = cells[..] else {
            panic!("a row of three cells: {row}")
        };
        let (Some(input), Some(expected)) = (code_span(input), code_span(expected)) else {
            continue; // the header, and rows that need a file
        };
        // Every scenario names its robot and path: the rows about other keys get the paper's
        // robot and circle on lines after theirs.
        let mut whole = input.to_owned();
        if !input.contains("robot =") {
            whole.push_str("\nrobot = { preset = \"paper\" }");
        }
        if !input.contains("trajectory =") {
            whole.push_str("\ntrajectory = {}");
        }
        let got = match Scenario::from_toml_str(&whole, "x.toml", Path::new("")) {
            Err(error) => error.to_string(),
            Ok(scenario) => panic!("{fault}: `{input}` was accepted: {scenario:?}"),
        };
        assert_eq!(got, expected, "row `{fault}`");
        checked += 1;
    }
    assert!(checked >= 14, "only {checked} rows checked");
}

/// Malformed input must give an error value, never a panic. Every prefix of the commented
/// paper fixture (it has multi-byte characters such as `–` and `π`, which exercises the
/// line/column arithmetic) and every numeric value replaced by a hostile one is parsed; each
/// outcome must be `Ok` or an error that names the file.
#[test]
fn truncated_and_mutated_fixtures_never_panic() {
    let text = std::fs::read_to_string(fixtures_dir().join("paper-circle.toml")).expect("fixture");
    let outcome_is_sound =
        |input: &str| match Scenario::from_toml_str(input, "x.toml", Path::new("")) {
            Ok(_) => true,
            Err(error) => error.to_string().starts_with("x.toml: "),
        };
    let mut prefixes = 0;
    for (at, _) in text.char_indices() {
        assert!(outcome_is_sound(&text[..at]), "prefix of {at} bytes");
        prefixes += 1;
    }
    assert!(prefixes > 1000);

    let hostile = [
        "nan",
        "-inf",
        "-1",
        "0",
        "1e308",
        "\"x\"",
        "[]",
        "[1, 2, 3, 4, 5]",
        "{ a = 1 }",
        "true",
    ];
    let mut mutations = 0;
    for (index, line) in text.lines().enumerate() {
        let Some((key, _)) = line.split_once(" = ") else {
            continue;
        };
        for value in hostile {
            let mutated: String = text
                .lines()
                .enumerate()
                .map(|(i, l)| {
                    if i == index {
                        format!("{key} = {value}\n")
                    } else {
                        format!("{l}\n")
                    }
                })
                .collect();
            assert!(
                outcome_is_sound(&mutated),
                "line {}: {key} = {value}",
                index + 1
            );
            mutations += 1;
        }
    }
    assert!(mutations > 200);
}

#[test]
fn a_robot_too_light_for_the_design_model_is_blamed_on_its_key() {
    // I_w = 1e-308 passes the model's checks (> 0) but makes the wheel-space inertia of the
    // LQR design model numerically indefinite: refused when the file is read, naming the key.
    let text = message(
        "[robot]\nwheel_inertia = 1e-308\n[simulation]\nduration = 0.01\nsettling_time = 0\n",
    );
    assert!(
        text.starts_with("x.toml: key `robot.wheel_inertia` = 1e-308: expected a value the controller design can work with"),
        "{text}"
    );
}

/// Extreme but finite robot values name the key the file gave, not a quantity derived from it
/// (`wheel_space_inertia`), an untouched key (`robot.mass_center_offset`) or the weights.
#[test]
fn overflowing_robot_values_name_the_key_that_was_written() {
    let cases = [
        ("wheel_radius = 1e300", "robot.wheel_radius"),
        ("platform_mass = 1e19", "robot.platform_mass"),
        ("wheel_radius = 1e-300", "robot.wheel_radius"),
        ("half_length = 1e300", "robot.half_length"),
        ("wheel_inertia = 1e300", "robot.wheel_inertia"),
        ("platform_inertia = 1e300", "robot.platform_inertia"),
        ("wheel_mass = 1e300", "robot.wheel_mass"),
    ];
    for (line, key) in cases {
        // Another robot key set to a harmless value must not be blamed.
        let text = message(&format!(
            "[robot]\nfriction_coefficient = 0.02\n{line}\n[simulation]\nduration = 0.01\nsettling_time = 0\n"
        ));
        assert!(
            text.starts_with(&format!("x.toml: key `{key}` = ")),
            "{line}: {text}"
        );
    }
}

/// A start so far from the reference, or so fast, that the simulator would stop at step 0 is
/// bad input naming the `[initial]` key, not a divergence.
#[test]
fn an_impossible_initial_state_is_bad_input() {
    let far = message("[initial]\npose = [1e5, 0, 0]\n");
    assert!(
        far.starts_with(
            "x.toml: key `initial.pose` = [100000.0, 0.0, 0.0]: expected a start within 1e4 m"
        ),
        "{far}"
    );
    let fast = message("[initial]\nvelocity = [0, 2e3, 0]\n");
    assert!(
        fast.starts_with(
            "x.toml: key `initial.velocity` = [0.0, 2000.0, 0.0]: expected speeds of at most 1e3"
        ),
        "{fast}"
    );
    // At the bounds themselves the file is accepted.
    assert!(parse("[initial]\nvelocity = [0, 1e3, 0]\n").is_ok());
}

#[test]
fn the_integrator_defaults_to_rk4_and_dormand_prince_takes_ode45_tolerances() {
    assert_eq!(
        parse("").expect("valid").simulation.integrator,
        mecanum_sim::Integrator::Rk4
    );
    assert_eq!(
        parse("[simulation]\nintegrator = \"rk4\"\nstep = 0.002\n")
            .expect("valid")
            .simulation,
        mecanum_sim::SimulationSettings {
            step: 0.002,
            ..parse("").expect("valid").simulation
        }
    );
    let dp = parse("[simulation]\nintegrator = \"dormand-prince\"\n").expect("valid");
    assert_eq!(
        dp.simulation.integrator,
        mecanum_sim::Integrator::DormandPrince(mecanum_sim::DormandPrinceSettings::ode45())
    );
    assert_eq!(dp.simulation.control_period, None);
    let tight = parse(
        "[simulation]\nintegrator = \"dormand-prince\"\nrel_tol = 1e-8\nabs_tol = 1e-10\nmax_step = 0.05\n",
    )
    .expect("valid");
    assert_eq!(
        tight.simulation.integrator,
        mecanum_sim::Integrator::DormandPrince(mecanum_sim::DormandPrinceSettings {
            rel_tol: 1e-8,
            abs_tol: 1e-10,
            max_step: Some(0.05),
            ..mecanum_sim::DormandPrinceSettings::ode45()
        })
    );
    // And it runs: a second of the paper's circle from rest.
    let short = parse(
        "[simulation]\nintegrator = \"dormand-prince\"\nduration = 1.0\nsettling_time = 0.5\n",
    )
    .expect("valid");
    let out = short.run(Recording::FullLog).expect("runs");
    assert_eq!(out.log.len(), out.metrics.steps + 1);
    assert_eq!(out.log.last().map(|r| r.t), Some(1.0));
}

#[test]
fn integrator_keys_are_checked_and_named() {
    assert_eq!(
        message("[simulation]\nintegrator = \"ode45\"\n"),
        "x.toml: key `simulation.integrator` = \"ode45\": expected one of \"rk4\", \"dormand-prince\""
    );
    // Tolerances only with dormand-prince (rk4 is the default).
    for key in ["rel_tol", "abs_tol", "max_step"] {
        let text = message(&format!("[simulation]\n{key} = 0.001\n"));
        assert!(
            text.starts_with(&format!("x.toml: key `simulation.{key}` = 0.001: expected no value with simulation.integrator = \"rk4\"")),
            "{text}"
        );
    }
    assert!(
        message("[simulation]\nintegrator = \"rk4\"\nrel_tol = 1e-6\n")
            .contains("key `simulation.rel_tol`")
    );
    // The RK4 step and the sample period are not accepted with dormand-prince.
    for (key, value) in [("step", "0.001"), ("control_period", "0.002")] {
        let text = message(&format!(
            "[simulation]\nintegrator = \"dormand-prince\"\n{key} = {value}\n"
        ));
        assert!(
            text.starts_with(&format!("x.toml: key `simulation.{key}` = {value}: expected no value with simulation.integrator = \"dormand-prince\"")),
            "{text}"
        );
    }
    // Ranges: the scenario's own check, then the simulator's (named as the key).
    let dp = "[simulation]\nintegrator = \"dormand-prince\"\n";
    assert_eq!(
        message(&format!("{dp}abs_tol = -1e-6\n")),
        "x.toml: key `simulation.abs_tol` = -1e-6: expected a finite number > 0"
    );
    assert_eq!(
        message(&format!("{dp}max_step = 0.0\n")),
        "x.toml: key `simulation.max_step` = 0.0: expected a finite number > 0"
    );
    assert_eq!(
        message(&format!("{dp}rel_tol = nan\n")),
        "x.toml: key `simulation.rel_tol` = nan: expected a finite number > 0"
    );
    let text = message(&format!("{dp}rel_tol = 1e-20\n"));
    assert!(
        text.starts_with(
            "x.toml: key `simulation.rel_tol` = 1e-20: expected a relative tolerance in [100 eps"
        ),
        "{text}"
    );
    // A discrete LQR design needs the zero-order hold that continuous-time control lacks.
    let text = message(&format!("{dp}[controller]\ndesign = \"discrete\"\n"));
    assert!(
        text.starts_with("x.toml: key `controller.design` = \"discrete\": expected \"continuous\" with simulation.integrator = \"dormand-prince\""),
        "{text}"
    );
    assert!(parse(&format!("{dp}[controller]\ndesign = \"continuous\"\n")).is_ok());
}

#[test]
fn the_old_torque_limit_key_names_its_replacement() {
    for kind in ["", "kind = \"open-loop\"\ntorque = [0, 0, 0, 0]\n"] {
        let text = message(&format!("[controller]\n{kind}torque_limit = 1.5\n"));
        assert_eq!(
            text,
            "x.toml: key `controller.torque_limit` is no longer accepted: use \
             `actuator.max_torque` instead (an [actuator] table with max_torque = 1.5, optional \
             stall_torque and free_speed, desaturate = \"clamp\" (the old behaviour) or \
             \"scale\")"
        );
    }
}

#[test]
fn actuator_tables_are_read_and_checked() {
    use mecanum_sim::{ActuatorLimits, Desaturate, TorqueSpeedLine};
    let scenario = parse(
        "[actuator]\nmax_torque = 2\nstall_torque = 3\nfree_speed = 40\ndesaturate = \"scale\"\n",
    )
    .expect("valid");
    assert_eq!(
        scenario.simulation.actuator,
        Some(ActuatorLimits {
            max_torque: Some(2.0),
            torque_speed: Some(TorqueSpeedLine {
                stall_torque: 3.0,
                free_speed: 40.0
            }),
            desaturate: Desaturate::Scale,
            max_wheel_speed: None,
        })
    );
    let speed = parse("[actuator]\nmax_torque = 2\nmax_wheel_speed = 26\n").expect("valid");
    let limits = speed.simulation.actuator.expect("limits");
    assert_eq!(limits.max_wheel_speed, Some(26.0));
    assert_eq!(
        message("[actuator]\nmax_torque = 2\nmax_wheel_speed = -1\n"),
        "x.toml: key `actuator.max_wheel_speed` = -1.0: expected a finite number > 0"
    );
    assert_eq!(
        message("[actuator]\ndesaturate = \"scale\"\n"),
        "x.toml: key `actuator.max_torque` is missing: expected the largest torque per wheel, N m \
         (> 0), or a torque-speed line (stall_torque and free_speed) or max_wheel_speed: an \
         [actuator] table limits something"
    );
    // A speed limit alone, or a torque-speed line alone, is a complete table.
    let speed_alone = parse("[actuator]\nmax_wheel_speed = 26\n").expect("valid");
    let limits = speed_alone.simulation.actuator.expect("limits");
    assert_eq!(
        (limits.max_torque, limits.max_wheel_speed),
        (None, Some(26.0))
    );
    let line_alone = parse("[actuator]\nstall_torque = 3\nfree_speed = 40\n").expect("valid");
    let limits = line_alone.simulation.actuator.expect("limits");
    assert_eq!(limits.max_torque, None);
    assert_eq!(
        limits.bounds(&nalgebra::Vector4::new(0.0, 20.0, -40.0, 80.0)),
        nalgebra::Vector4::new(3.0, 1.5, 0.0, 0.0)
    );
    assert!(
        message("[actuator]\nmax_torque = 1\nstall_torque = 3\n")
            .starts_with("x.toml: key `actuator.free_speed` is missing")
    );
    assert!(
        message("[actuator]\nmax_torque = 1\nfree_speed = 3\n")
            .starts_with("x.toml: key `actuator.stall_torque` is missing")
    );
    assert_eq!(
        message("[actuator]\nmax_torque = 1\nstall_torque = 3\nfree_speed = -1\n"),
        "x.toml: key `actuator.free_speed` = -1.0: expected a finite number > 0"
    );
    assert_eq!(
        message("[actuator]\nmax_torque = 1\ndesaturate = \"cut\"\n"),
        "x.toml: key `actuator.desaturate` = \"cut\": expected one of \"clamp\", \"scale\""
    );
}

#[test]
fn a_scenario_must_name_its_robot_and_its_path() {
    let missing = |text: &str| parse_exactly(text).expect_err("refused").to_string();
    // An empty file names neither: one message for both, saying how to write them.
    let empty = missing("");
    assert!(
        empty.starts_with("x.toml: tables `[robot]` and `[trajectory]` are missing: "),
        "{empty}"
    );
    assert!(empty.contains("preset = \"paper\""), "{empty}");
    assert!(empty.contains("kind = \"circle\""), "{empty}");
    let no_robot = missing("[trajectory]\nkind = \"circle\"\n");
    assert!(
        no_robot.starts_with("x.toml: table `[robot]` is missing: ")
            && no_robot.contains("preset = \"paper\""),
        "{no_robot}"
    );
    // The parameters to give are the [robot] keys less the defaulted ones, listed once.
    assert!(
        no_robot.ends_with(
            "or give its parameters platform_mass, wheel_mass, platform_inertia, \
             wheel_inertia, wheel_radius, half_length, half_width, mass_center_offset and \
             friction_coefficient (model, gravity and friction_smoothing have defaults)"
        ),
        "{no_robot}"
    );
    let no_path = missing("[robot]\npreset = \"paper\"\n");
    assert!(
        no_path.starts_with("x.toml: table `[trajectory]` is missing: "),
        "{no_path}"
    );
    // Without a preset every parameter is required, and the message lists what is missing.
    let partial = missing("[robot]\nplatform_mass = 10.0\n[trajectory]\n");
    assert!(
        partial.starts_with("x.toml: key `robot.wheel_mass` is missing: "),
        "{partial}"
    );
    assert!(
        partial.contains("missing: wheel_mass, platform_inertia, wheel_inertia")
            && partial.contains("friction_coefficient)")
            && !partial.contains("gravity,")
            && partial.contains("preset = \"paper\""),
        "{partial}"
    );
    assert_eq!(
        missing("[robot]\npreset = \"mine\"\n[trajectory]\n"),
        "x.toml: key `robot.preset` = \"mine\": expected one of \"paper\""
    );
}

#[test]
fn a_preset_is_overridden_key_by_key_and_a_full_robot_needs_none() {
    let preset = parse_exactly("[robot]\npreset = \"paper\"\nplatform_mass = 10\n[trajectory]\n")
        .expect("valid");
    assert_eq!(
        preset.robot,
        RobotParams {
            platform_mass: 10.0,
            ..RobotParams::paper()
        }
    );
    // Every parameter given: no preset needed; model, gravity and friction_smoothing default.
    let full = "[robot]\nplatform_mass = 10.0\nwheel_mass = 0.3\nplatform_inertia = 0.15\n\
                wheel_inertia = 2e-4\nwheel_radius = 0.05\nhalf_length = 0.15\nhalf_width = 0.12\n\
                mass_center_offset = [0.0, 0.0]\nfriction_coefficient = 0.01\n[trajectory]\n";
    let robot = parse_exactly(full).expect("valid").robot;
    assert_eq!(robot.wheel_inertia, 2e-4);
    assert_eq!(robot.gravity, RobotParams::paper().gravity);
    assert_eq!(robot.variant, RobotParams::paper().variant);
}

/// The streaming CSV writer keeps the rows `thinned_log` keeps (the last one included, known
/// only at the end), with the bytes `log_csv` gives for them.
#[test]
fn streamed_log_csv_is_the_thinned_log_csv() {
    use super::report::{LogCsvWriter, log_csv, thinned_log};
    let scenario = parse("[simulation]\nduration = 0.05\nstep = 0.001\nsettling_time = 0.01\n")
        .expect("valid");
    let log = scenario
        .run(mecanum_sim::Recording::FullLog)
        .expect("runs")
        .log;
    assert_eq!(log.len(), 51);
    for every in [1, 2, 7, 50, 51, 1000] {
        let mut bytes = Vec::new();
        let mut writer = LogCsvWriter::new(&mut bytes, every).expect("header");
        for row in &log {
            writer.push(row).expect("row");
        }
        writer.finish().expect("last row");
        let kept: Vec<_> = thinned_log(&log, every).copied().collect();
        assert_eq!(
            String::from_utf8(bytes).expect("UTF-8"),
            log_csv(&kept),
            "every {every}"
        );
    }
}

/// A zero Q entry on a robot the paper's weights design on (the guide's robot: the design
/// fails, its wheel state not detectable) is blamed on `controller.q`, not on a `[robot]`
/// key that happens to rescue the design at its paper value (it named `robot.platform_mass`).
#[test]
fn a_design_that_fails_by_its_weights_blames_the_weights() {
    let robot = include_str!("../../../../fixtures/guide/my-robot.toml");
    for (q, r, key) in [
        (
            "[12.59, 27.35, 0.0, 14.87]",
            "[4.36, 5.88, 7.21, 7.28]",
            "controller.q",
        ),
        (
            "[12.59, 1e-300, 18.22, 14.87]",
            "[4.36, 5.88, 7.21, 7.28]",
            "controller.q",
        ),
    ] {
        let text = robot
            .replace("q = [12.59, 27.35, 18.22, 14.87]", &format!("q = {q}"))
            .replace("r = [4.36, 5.88, 7.21, 7.28]", &format!("r = {r}"));
        let error = parse_exactly(&text)
            .expect_err("the design fails")
            .to_string();
        assert!(
            error.starts_with(&format!("x.toml: key `{key}` = ")),
            "{q} {r}: {error}"
        );
        assert!(
            error.contains("it does with the paper's weights"),
            "{error}"
        );
    }
}

/// Too many steps name the key the file gave: the duration when it gave one, the step when
/// only the step was given (the check named `simulation.step` for a duration of 1e308).
#[test]
fn too_many_steps_blame_the_key_the_file_gave() {
    let base = "[simulation]\n";
    let error = message(&format!("{base}duration = 1e308\n"));
    assert!(
        error.starts_with("x.toml: key `simulation.duration` = 1e308: expected at most 1e9 steps"),
        "{error}"
    );
    let error = message(&format!("{base}step = 1e-12\n"));
    assert!(
        error.starts_with("x.toml: key `simulation.step` = 1e-12: expected at most 1e9 steps"),
        "{error}"
    );
}

/// A phase whose sine keeps no digits (1e308 rad) is refused naming `trajectory.phase`, for
/// both curves; it was blamed on `trajectory.heading`, claiming the path stops at t = inf.
#[test]
fn a_phase_beyond_a_million_radians_names_the_phase() {
    for trajectory in [
        "[trajectory]\nkind = \"circle\"\nphase = 1e308\n",
        "[trajectory]\nkind = \"infinity\"\nphase = [0.0, -1e308]\n",
    ] {
        let error = parse_exactly(&format!("[robot]\npreset = \"paper\"\n{trajectory}"))
            .expect_err("refused")
            .to_string();
        assert!(
            error.starts_with("x.toml: key `trajectory.phase")
                && error.contains("an angle in rad within [-1e6, 1e6]"),
            "{error}"
        );
    }
    // A million radians is still a phase.
    parse_exactly("[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"circle\"\nphase = 1e6\n")
        .expect("a phase of 1e6 rad is accepted");
}
