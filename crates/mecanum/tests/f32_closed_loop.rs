//! The single-precision control step (`ControlStep::to_f32`) in closed loop against the `f64`
//! one, on the paper's circle and on the platform square (the scenario files), the latter
//! also with a wheel-speed limit that binds, and the refusal of gains with the feed-forward.

#![allow(clippy::unwrap_used)]

use std::path::Path;

use mecanum::scenario::Scenario;
use mecanum_model::Robot;
use mecanum_sim::{
    ActuatorLimits, Controller, FeedbackStep, FeedforwardNeedsF64, HybridLqrSettings, PlantState,
    Recording, RunContext, SimulationOutput, WheelSpeedLimit,
};
use mecanum_trajectories::Reference;
use nalgebra::Vector4;

/// The f32 step as a robot with a single-precision FPU runs it: the measurements and the
/// reference rounded to f32, sin/cos of the heading in f32, the torques widened back.
struct SinglePrecision(FeedbackStep<f32>);

impl Controller for SinglePrecision {
    fn torques(
        &mut self,
        _t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        let single = |v: &nalgebra::Vector3<f64>| v.map(|x| x as f32);
        let q = single(&state.q);
        self.0
            .torques(
                &q,
                q.z.sin_cos(),
                &wheel_speeds.map(|x| x as f32),
                (&single(&reference.pose), &single(&reference.velocity)),
            )
            .map(f64::from)
    }

    /// The run's wheel-speed limit, in f32; the step has no other state.
    fn reset(&mut self, run: &RunContext) {
        self.0
            .set_wheel_speed_limit(run.wheel_speed_limit.map(|l: WheelSpeedLimit| l.to_f32()));
    }

    /// The scenarios here design in continuous time.
    fn design_sample_period(&self) -> Option<f64> {
        None
    }
}

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios")
        .join(name);
    Scenario::from_toml_path(&path).unwrap()
}

/// Both runs of `scenario` with its settings but the feed-forward off; returns the two
/// outputs.
fn both(scenario: &Scenario) -> (SimulationOutput, SimulationOutput) {
    let settings = HybridLqrSettings {
        feedforward: false,
        ..*scenario.hybrid_lqr().unwrap()
    };
    let mut double = scenario.design(&settings).unwrap();
    let mut single = SinglePrecision(double.control_step().to_f32().unwrap());
    let plant = Robot::new(*scenario.robot()).unwrap();
    let a = scenario
        .simulate(&plant, &mut double, Recording::FullLog)
        .unwrap();
    let b = scenario
        .simulate(&plant, &mut single, Recording::FullLog)
        .unwrap();
    (a, b)
}

/// The largest pose difference between the two runs over the whole log, and the largest |q|.
fn pose_difference(a: &SimulationOutput, b: &SimulationOutput) -> (f64, f64) {
    assert_eq!(a.log.len(), b.log.len());
    let mut worst = 0.0_f64;
    let mut size = 0.0_f64;
    for (x, y) in a.log.iter().zip(&b.log) {
        worst = worst.max((x.state.q - y.state.q).amax());
        size = size.max(x.state.q.amax());
    }
    (worst, size)
}

/// The tolerance. f32 rounds the measured pose, the reference and the gains to 24 bits: the
/// controller sees the pose error e = q_d − q with an error of up to ε_f32 (|q_d| + |q|)
/// (ε_f32 = 1.19e-7; the subtraction cancels, the inputs' rounding does not), and the rest of
/// the step adds a few ε_f32 relative to the terms (the bound of the unit test of
/// `control_step`). The closed loop turns that input error into a pose difference of the same
/// order, since the loop's gain from a pose-measurement error to the pose is about one at the
/// frequencies of the reference (the outer loop makes q follow q_d + measurement error); the
/// errors are not constant, so they do not add up over the run. 100 ε_f32 |q|_max is a factor
/// 50 above that estimate; and the runs must differ (f32 is not silently f64).
fn assert_close(name: &str, a: &SimulationOutput, b: &SimulationOutput) {
    let (worst, size) = pose_difference(a, b);
    let bound = 100.0 * f64::from(f32::EPSILON) * size;
    println!(
        "{name}: largest pose difference f32 vs f64 {worst:e} (bound {bound:e}, |q| <= {size})"
    );
    assert!(worst <= bound, "{name}: {worst:e} > {bound:e}");
    assert!(worst > 0.0, "{name}: the f32 run is the f64 run");
    // The tracking itself: the settled errors agree to the same bound.
    for i in 0..3 {
        let (x, y) = (a.metrics.max_abs_error[i], b.metrics.max_abs_error[i]);
        assert!(
            (x - y).abs() <= bound,
            "{name}: max error {i}: {x:e} vs {y:e}"
        );
    }
}

#[test]
fn paper_circle_in_f32_tracks_as_in_f64() {
    let scenario = scenario("paper-circle.toml");
    let (a, b) = both(&scenario);
    assert_close("paper circle", &a, &b);
}

#[test]
fn platform_square_in_f32_tracks_as_in_f64() {
    let scenario = scenario("platform-square.toml");
    let (a, b) = both(&scenario);
    assert_close("platform square", &a, &b);
}

/// The square at 0.8 m/s needs 16 rad/s on every wheel; a 12 rad/s limit binds on every side,
/// and the f32 step desaturates as the f64 one does (the runs stay within the bound). The
/// limited run is slower than the reference, so it tracks worse than the free one.
#[test]
fn platform_square_with_a_binding_wheel_speed_limit() {
    let base = scenario("platform-square.toml");
    let mut simulation = *base.simulation();
    let actuator = simulation.actuator.unwrap();
    simulation.actuator = Some(ActuatorLimits {
        max_wheel_speed: Some(12.0),
        ..actuator
    });
    let limited = base.with_simulation(simulation).unwrap();
    let (a, b) = both(&limited);
    assert_close("platform square, 12 rad/s", &a, &b);
    let (free, _) = both(&base);
    assert!(a.metrics.max_abs_error[0] > free.metrics.max_abs_error[0]);
}

/// The platform square's own gains have the feed-forward on: no f32 step, an error that says
/// why.
#[test]
fn gains_with_the_feedforward_have_no_f32_step() {
    let scenario = scenario("platform-square.toml");
    let designed = scenario.design(scenario.hybrid_lqr().unwrap()).unwrap();
    let error = designed.control_step().to_f32().unwrap_err();
    assert_eq!(error, FeedforwardNeedsF64);
    assert!(error.to_string().contains("feed-forward"), "{error}");
}
