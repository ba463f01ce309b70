//! Parameter validation: the paper's values are accepted, every out-of-domain value is an error
//! naming the scenario key.

use mecanum_model::{ModelError, ModelVariant, Robot, RobotParams};

#[test]
fn paper_parameters_are_valid_and_robot_paper_is_robot_new() {
    let params = RobotParams::paper();
    assert_eq!(params.validate(), Ok(()));
    let robot = Robot::new(params).unwrap();
    let paper = Robot::paper();
    assert_eq!(robot.params(), paper.params());
    assert_eq!(robot.jacobian(), paper.jacobian());
    assert_eq!(robot.jacobian_pinv(), paper.jacobian_pinv());
    assert_eq!(robot.body_mass_matrix(), paper.body_mass_matrix());
    assert_eq!(robot.wheel_space_inertia(), paper.wheel_space_inertia());
    assert_eq!(
        robot.friction_torques(&nalgebra::Vector4::repeat(1.0)),
        paper.friction_torques(&nalgebra::Vector4::repeat(1.0))
    );
    assert_eq!(params.variant, ModelVariant::Nonholonomic);
    assert_eq!(ModelVariant::default(), ModelVariant::Nonholonomic);
}

fn error_name(params: RobotParams) -> Option<&'static str> {
    match Robot::new(params) {
        Err(ModelError::InvalidParameter { name, .. }) => Some(name),
        _ => None,
    }
}

#[test]
fn each_invalid_parameter_is_reported_by_its_scenario_key() {
    type Setter = fn(&mut RobotParams, f64);
    // (key, setter, values that must be rejected)
    let positive: &[f64] = &[0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let non_negative: &[f64] = &[-1e-9, -1.0, f64::NAN, f64::INFINITY];
    let finite: &[f64] = &[f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let cases: &[(&str, Setter, &[f64])] = &[
        ("platform_mass", |p, v| p.platform_mass = v, positive),
        ("wheel_mass", |p, v| p.wheel_mass = v, non_negative),
        ("platform_inertia", |p, v| p.platform_inertia = v, positive),
        ("wheel_inertia", |p, v| p.wheel_inertia = v, positive),
        ("wheel_radius", |p, v| p.wheel_radius = v, positive),
        ("half_length", |p, v| p.half_length = v, non_negative),
        ("half_width", |p, v| p.half_width = v, non_negative),
        (
            "mass_center_offset[0]",
            |p, v| p.mass_center_offset[0] = v,
            finite,
        ),
        (
            "mass_center_offset[1]",
            |p, v| p.mass_center_offset[1] = v,
            finite,
        ),
        (
            "friction_coefficient",
            |p, v| p.friction_coefficient = v,
            non_negative,
        ),
        ("gravity", |p, v| p.gravity = v, non_negative),
        (
            "friction_smoothing",
            |p, v| p.friction_smoothing = v,
            positive,
        ),
    ];
    for (key, set, values) in cases {
        for &value in *values {
            let mut params = RobotParams::paper();
            set(&mut params, value);
            assert_eq!(error_name(params), Some(*key), "{key} = {value} accepted");
            assert!(params.validate().is_err());
        }
    }
}

#[test]
fn boundary_values_that_are_allowed() {
    let zero_ok = [
        RobotParams {
            wheel_mass: 0.0,
            ..RobotParams::paper()
        },
        RobotParams {
            friction_coefficient: 0.0,
            ..RobotParams::paper()
        },
        RobotParams {
            gravity: 0.0,
            ..RobotParams::paper()
        },
        RobotParams {
            half_length: 0.0,
            ..RobotParams::paper()
        },
        RobotParams {
            mass_center_offset: [0.0, 0.0],
            ..RobotParams::paper()
        },
    ];
    for params in zero_ok {
        assert!(Robot::new(params).is_ok(), "{params:?} rejected");
    }
}

#[test]
fn a_plus_b_must_be_positive() {
    let params = RobotParams {
        half_length: 0.0,
        half_width: 0.0,
        ..RobotParams::paper()
    };
    assert_eq!(error_name(params), Some("half_length + half_width"));
}

#[test]
fn error_message_names_key_value_and_expectation() {
    let params = RobotParams {
        wheel_radius: -1.0,
        ..RobotParams::paper()
    };
    let err = Robot::new(params).unwrap_err();
    assert_eq!(
        err.to_string(),
        "robot parameter `wheel_radius` = -1 is invalid: expected a finite value > 0"
    );
    let params = RobotParams {
        gravity: -9.81,
        ..RobotParams::paper()
    };
    assert_eq!(
        Robot::new(params).unwrap_err().to_string(),
        "robot parameter `gravity` = -9.81 is invalid: expected a finite value >= 0"
    );
}

/// A heavy platform with its mass centre far out and almost massless wheels: the nonholonomic M is
/// positive definite (it always is), the as-printed one is not near θ = π/4, and `Robot::new`
/// says so instead of letting forward dynamics divide by a non-positive pivot.
#[test]
fn as_printed_mass_matrix_that_is_indefinite_is_rejected() {
    let params = RobotParams {
        platform_mass: 50.0,
        platform_inertia: 0.01,
        wheel_inertia: 1e-4,
        wheel_radius: 0.2,
        mass_center_offset: [0.5, 0.5],
        ..RobotParams::paper()
    };
    // m = 50 + 4 · 1e-4 / 0.04 = 50.01; I = 0.01 + 50 · 0.5 + 0.01 · 0.1225 = 25.0112...
    // As printed at θ = π/4: M13 = M23 = 50 · 0.5 · √2 = 35.36, and m I = 1250.8 < 2500 =
    // M13² + M23², so M is indefinite. Nonholonomic: M13² + M23² = 1250 < m I, still definite.
    assert!(Robot::new(params).is_ok());
    let printed = RobotParams {
        variant: ModelVariant::AsPrinted,
        ..params
    };
    match Robot::new(printed) {
        Err(ModelError::MassMatrixNotPositiveDefinite {
            variant,
            schur_complement,
            ..
        }) => {
            assert_eq!(variant, ModelVariant::AsPrinted);
            // I − 2500/m = 25.0112 − 49.99 = −24.98.
            assert!((schur_complement - (25.011225 - 2500.0 / 50.01)).abs() < 1e-9);
        }
        other => panic!("expected MassMatrixNotPositiveDefinite, got {other:?}"),
    }
    // The check is tight: the printed M at θ = π/4 has a negative eigenvalue.
    let (m, i, k) = (50.01, 25.011225, 25.0 * std::f64::consts::SQRT_2);
    let at_pi_4 = nalgebra::Matrix3::new(m, 0.0, k, 0.0, m, k, k, k, i);
    assert!(at_pi_4.symmetric_eigenvalues().min() < 0.0);
}

#[test]
fn overflowing_parameters_are_rejected_not_propagated() {
    // I_w / r² overflows to infinity: every input is finite, the model is not.
    let params = RobotParams {
        wheel_inertia: 1e300,
        wheel_radius: 1e-10,
        ..RobotParams::paper()
    };
    assert!(matches!(
        Robot::new(params),
        Err(ModelError::MassMatrixNotPositiveDefinite { .. })
    ));
}

#[test]
fn variant_names_are_the_scenario_values() {
    assert_eq!(ModelVariant::Nonholonomic.to_string(), "nonholonomic");
    assert_eq!(ModelVariant::PaperLagrangian.as_str(), "paper-lagrangian");
    assert_eq!(ModelVariant::AsPrinted.as_str(), "as-printed");
    for variant in ModelVariant::ALL {
        assert_eq!(ModelVariant::from_name(variant.as_str()), Some(variant));
    }
    // The retired name of the paper-lagrangian model is not silently accepted.
    assert_eq!(ModelVariant::from_name("derived"), None);
    assert_eq!(ModelVariant::from_name("Nonholonomic"), None);
}
