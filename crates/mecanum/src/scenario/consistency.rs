//! The rules that tie keys of different tables together (the trajectory and the initial state,
//! the integrator and the controller design, the design period and the sample period), checked
//! both when a file is read and when a [`super::Scenario`] is modified.

use mecanum_sim::{HybridLqrSettings, Integrator, LqrDesign, PlantState, SimulationSettings};
use mecanum_trajectories::Reference;
use nalgebra::Vector3;

use super::check::{self, Checker};
use super::{ControllerSpec, ScenarioError, TrajectorySpec};

/// The desired state at t = 0, refused when it is not finite: extreme but finite parameters (a
/// rate of 1e300, say) can overflow the closed form, and that is bad input, to be refused here,
/// not a run that "diverges" at step 0.
pub(crate) fn check_reference(
    check: Checker<'_>,
    trajectory: &TrajectorySpec,
) -> Result<Reference, ScenarioError> {
    let desired = trajectory.trajectory().reference(0.0);
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if finite(&desired.pose) && finite(&desired.velocity) && finite(&desired.acceleration) {
        Ok(desired)
    } else {
        Err(check.invalid(
            "trajectory",
            format!("kind = {:?}", trajectory.kind()),
            "parameters whose desired pose, velocity and acceleration are finite \
             (they overflow at t = 0)",
        ))
    }
}

/// The initial state must be one the simulator can start from: a pose error or a speed beyond
/// the divergence bounds (`mecanum_sim::divergence`) would be reported as a divergence at step
/// 0, but it is the file's value that is out of range.
pub(crate) fn check_initial_state(
    check: Checker<'_>,
    initial: &PlantState,
    desired_pose: &Vector3<f64>,
) -> Result<(), ScenarioError> {
    use mecanum_sim::divergence::{MAX_POSITION_ERROR, MAX_SPEED};
    let error = (desired_pose.xy() - initial.q.xy()).amax();
    // A start near the origin and a path far from it: the path's parameters are at fault
    // (`trajectory.center = 1e308`), not the start.
    let far_desired = desired_pose.xy().amax();
    if (error.is_nan() || error > MAX_POSITION_ERROR)
        && initial.q.xy().amax() <= MAX_POSITION_ERROR
        && (far_desired.is_nan() || far_desired > MAX_POSITION_ERROR)
    {
        return Err(check.invalid(
            "trajectory",
            format!(
                "a desired position at t = 0 of ({}, {})",
                check::toml_number(desired_pose[0]),
                check::toml_number(desired_pose[1])
            ),
            format!(
                "a path that starts within {MAX_POSITION_ERROR:e} m of initial.pose ({}, {}) \
                 (the simulator stops a run whose position error exceeds that)",
                check::toml_number(initial.q[0]),
                check::toml_number(initial.q[1])
            ),
        ));
    }
    if !(initial.q.iter().all(|v| v.is_finite()) && error <= MAX_POSITION_ERROR) {
        return Err(check.invalid(
            "initial.pose",
            check::toml_array(&<[f64; 3]>::from(initial.q)),
            format!(
                "a start within {MAX_POSITION_ERROR:e} m of the desired position at t = 0 \
                 ({}, {}) (the simulator stops a run whose position error exceeds that)",
                check::toml_number(desired_pose[0]),
                check::toml_number(desired_pose[1])
            ),
        ));
    }
    if !(initial.q_dot.iter().all(|v| v.is_finite()) && initial.q_dot.amax() <= MAX_SPEED) {
        return Err(check.invalid(
            "initial.velocity",
            check::toml_array(&<[f64; 3]>::from(initial.q_dot)),
            format!(
                "speeds of at most {MAX_SPEED:e} m/s and rad/s (the simulator stops a run \
                 beyond that)"
            ),
        ));
    }
    Ok(())
}

/// A discrete design assumes the zero-order hold that the continuous-time control of the
/// Dormand–Prince integrator does not have.
pub(crate) fn check_integrator_design(
    check: Checker<'_>,
    simulation: &SimulationSettings,
    controller: &ControllerSpec,
) -> Result<(), ScenarioError> {
    if let (
        Integrator::DormandPrince(_),
        ControllerSpec::HybridLqr(HybridLqrSettings {
            design: LqrDesign::Discrete { .. },
            ..
        }),
    ) = (simulation.integrator, controller)
    {
        return Err(check.invalid(
            "controller.design",
            "\"discrete\"",
            "\"continuous\" with simulation.integrator = \"dormand-prince\" (its controller \
             is evaluated in continuous time, without the zero-order hold a discrete design \
             assumes)",
        ));
    }
    Ok(())
}

/// A discrete design is made for the controller's sample period (the control period, or the
/// step): a file cannot say otherwise, so neither can a modified scenario.
pub(crate) fn check_design_period(
    check: Checker<'_>,
    simulation: &SimulationSettings,
    controller: &ControllerSpec,
) -> Result<(), ScenarioError> {
    let sample_period = simulation.control_period.unwrap_or(simulation.step);
    match controller {
        ControllerSpec::HybridLqr(HybridLqrSettings {
            design: LqrDesign::Discrete { period },
            ..
        }) if *period != sample_period => Err(check.invalid(
            "controller.design",
            format!("\"discrete\" (period {} s)", check::toml_number(*period)),
            format!(
                "a discrete design for the controller's sample period {} s \
                 (simulation.control_period, or simulation.step)",
                check::toml_number(sample_period)
            ),
        )),
        _ => Ok(()),
    }
}
