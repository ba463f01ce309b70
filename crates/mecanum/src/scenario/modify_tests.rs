//! Tests of a validated scenario's modifiers and of running a design on another plant: each
//! modifier refuses what a file could not say, naming the file and the key, and accepts the
//! rest; `run_on` the scenario's own robot is `run`, bit for bit.

use std::path::Path;

use mecanum_model::{ModelVariant, RobotParams};
use mecanum_sim::{
    DormandPrinceSettings, HybridLqrSettings, Integrator, LqrDesign, PlantState, Recording,
    SimulationSettings,
};

use super::*;

/// A 0.5 s circle at 1 ms steps, settled after 0.25 s.
fn short() -> Scenario {
    Scenario::from_toml_str(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.5\nsettling_time = 0.25\n",
        "short.toml",
        Path::new("."),
    )
    .expect("valid")
}

#[test]
fn run_on_the_own_robot_is_run_and_another_plant_changes_the_run() {
    let s = short();
    let own = s.run(Recording::FullLog).expect("runs");
    let same = s.run_on(s.robot(), Recording::FullLog).expect("runs");
    assert_eq!(own.metrics, same.metrics);
    assert_eq!(own.log, same.log);
    // The paper's substituted Lagrangian as the plant of a design on the nonholonomic model:
    // a mismatch, so the errors differ (they differ in every digit; any difference will do).
    let plant = RobotParams {
        variant: ModelVariant::PaperLagrangian,
        ..*s.robot()
    };
    let mismatched = s.run_on(&plant, Recording::MetricsOnly).expect("runs");
    assert_ne!(mismatched.metrics.objective, own.metrics.objective);
    let bad_plant = RobotParams {
        platform_mass: -1.0,
        ..*s.robot()
    };
    let error = s
        .run_on(&bad_plant, Recording::MetricsOnly)
        .expect_err("refused plant");
    assert!(error.to_string().starts_with("short.toml: "), "{error}");
}

#[test]
fn simulation_modifiers_validate_like_a_file() {
    let s = short();
    let longer = s.with_duration(1.0, 0.5).expect("valid");
    assert_eq!(longer.simulation().duration, 1.0);
    assert_eq!(longer.simulation().settling_time, 0.5);
    assert_eq!(longer.simulation().step, s.simulation().step);
    let error = s.with_duration(0.5, 0.5).expect_err("settling at the end");
    assert_eq!(
        error.to_string(),
        "short.toml: key `simulation.settling_time` = 0.5: expected a time in \
         [0, simulation.duration = 0.5) s"
    );
    let error = s
        .with_simulation(SimulationSettings {
            step: -0.001,
            ..*s.simulation()
        })
        .expect_err("negative step");
    assert!(
        error
            .to_string()
            .starts_with("short.toml: key `simulation.step` = -0.001: expected"),
        "{error}"
    );
    let error = s
        .with_simulation(SimulationSettings {
            control_period: Some(0.0025),
            ..*s.simulation()
        })
        .expect_err("not a multiple of the step");
    assert!(
        error
            .to_string()
            .starts_with("short.toml: key `simulation.control_period` = 0.0025"),
        "{error}"
    );
}

#[test]
fn a_discrete_design_follows_the_sample_period_and_refuses_dormand_prince() {
    let s = short();
    let discrete = HybridLqrSettings {
        design: LqrDesign::Discrete { period: 0.001 },
        ..*s.hybrid_lqr().expect("hybrid")
    };
    let d = s
        .with_hybrid_lqr(discrete)
        .expect("the step is the sample period");
    let sampled = d
        .with_simulation(SimulationSettings {
            control_period: Some(0.01),
            ..*d.simulation()
        })
        .expect("a multiple of the step");
    assert_eq!(
        sampled.hybrid_lqr().map(|h| h.design),
        Some(LqrDesign::Discrete { period: 0.01 })
    );
    // A discrete design for another period than the one the controller is sampled at.
    let error = s
        .with_hybrid_lqr(HybridLqrSettings {
            design: LqrDesign::Discrete { period: 0.01 },
            ..discrete
        })
        .expect_err("period mismatch");
    assert!(
        error.to_string().contains("key `controller.design`"),
        "{error}"
    );
    let error = d
        .with_simulation(SimulationSettings {
            integrator: Integrator::DormandPrince(DormandPrinceSettings::ode45()),
            ..*d.simulation()
        })
        .expect_err("discrete with Dormand–Prince");
    assert!(
        error
            .to_string()
            .starts_with("short.toml: key `controller.design` = \"discrete\""),
        "{error}"
    );
    let error = s
        .with_hybrid_lqr(HybridLqrSettings {
            kinematic_gain: [f64::NAN; 3],
            ..discrete
        })
        .expect_err("NaN K_p");
    assert!(
        error.to_string().contains("key `controller.kinematic_gain"),
        "{error}"
    );
}

#[test]
fn state_trajectory_and_robot_modifiers_validate_like_a_file() {
    let s = short();
    let far = PlantState::new(
        nalgebra::Vector3::new(1e9, 0.0, 0.0),
        nalgebra::Vector3::zeros(),
    );
    let error = s.with_initial(far).expect_err("far from the reference");
    assert!(
        error
            .to_string()
            .starts_with("short.toml: key `initial.pose` = [1000000000.0, 0.0, 0.0]"),
        "{error}"
    );
    let nan = PlantState {
        q_dot: nalgebra::Vector3::new(f64::NAN, 0.0, 0.0),
        ..*s.initial()
    };
    let error = s.with_initial(nan).expect_err("NaN speed");
    assert!(
        error.to_string().contains("key `initial.velocity` = [nan"),
        "{error}"
    );
    let origin = PlantState::new(nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros());
    assert_eq!(s.with_initial(origin).expect("1 m off").initial(), &origin);
    let error = s
        .with_robot(RobotParams {
            wheel_radius: 0.0,
            ..*s.robot()
        })
        .expect_err("no wheels");
    assert!(
        error
            .to_string()
            .starts_with("short.toml: key `robot.wheel_radius` = 0.0: expected"),
        "{error}"
    );
    let open = Scenario::from_toml_str(
        "[robot]\npreset = \"paper\"\n[trajectory]\n\
         [controller]\nkind = \"open-loop\"\ntorque = [0, 0, 0, 0]\n\
         [simulation]\nduration = 0.5\nsettling_time = 0.25\n",
        "open.toml",
        Path::new("."),
    )
    .expect("valid");
    let error = open
        .with_weights([1.0; 4], [1.0; 4])
        .expect_err("no weights");
    assert_eq!(
        error.to_string(),
        "open.toml: key `controller.kind` = \"open-loop\": expected \"hybrid-lqr\" (only its \
         Q and R can be changed)"
    );
}
