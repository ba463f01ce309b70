//! The simulation loop: log layout, determinism, zero-order hold, saturation, divergence and
//! settings errors.

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use common::{LAP, robot, settings, standstill, start};
use mecanum_model::{ModelVariant, Robot};
use mecanum_sim::{
    Controller, HybridLqr, HybridLqrSettings, MetricsAccumulator, OpenLoop, PlantState, Recording,
    SimError, SimulationSettings, simulate,
};
use mecanum_trajectories::{Circle, Reference, Trajectory};
use nalgebra::{Vector3, Vector4};

fn paper_run(settings: &SimulationSettings, recording: Recording) -> mecanum_sim::SimulationOutput {
    let plant = Robot::paper();
    let circle = Circle::paper();
    let mut controller = HybridLqr::design(&plant, &HybridLqrSettings::paper()).unwrap();
    simulate(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        settings,
        recording,
    )
    .unwrap()
}

#[test]
fn log_has_one_row_per_step_with_t0_and_the_end() {
    let s = SimulationSettings::paper_circle();
    let out = paper_run(&s, Recording::FullLog);
    // 2π/0.4 s is not a whole number of 1 ms steps: 15 708 steps, the last one shortened.
    assert_eq!(out.metrics.steps, 15_708);
    assert_eq!(out.log.len(), 15_709);
    assert_eq!(out.log[0].t, 0.0);
    assert_eq!(out.log[0].state, start(&Circle::paper(), false));
    assert_eq!(out.log.last().unwrap().t, LAP);
    assert_eq!(out.log[1234].t, 1.234);
    // Rows hold the reference and error at their time, the wheel speeds of their state.
    let plant = Robot::paper();
    for row in out.log.iter().step_by(997) {
        assert_eq!(row.reference, Circle::paper().reference(row.t));
        assert_eq!(
            row.error,
            mecanum_sim::pose_error(&row.reference.pose, &row.state.q)
        );
        assert_eq!(
            row.wheel_speeds,
            plant.wheel_speeds_from_global(row.state.q.z, &row.state.q_dot)
        );
    }
}

#[test]
fn metrics_only_gives_the_same_metrics_without_a_log() {
    let s = SimulationSettings::paper_circle();
    let full = paper_run(&s, Recording::FullLog);
    let lean = paper_run(&s, Recording::MetricsOnly);
    assert!(lean.log.is_empty());
    assert_eq!(lean.metrics, full.metrics);
    // The metrics are those of the logged rows.
    let mut acc = MetricsAccumulator::new(s.settling_time);
    for row in &full.log {
        acc.push(row.t, &row.error, &row.torques, &row.wheel_speeds);
    }
    // The accumulator does not see the controller: the simulator adds the outer loop's count
    // (zero: the paper's run has no wheel-speed limit).
    let mut recomputed = acc.finish();
    assert_eq!(recomputed.wheel_speed_desaturated_steps, None);
    recomputed.wheel_speed_desaturated_steps = Some(0);
    assert_eq!(recomputed, full.metrics);
    let sum: f64 = full.log.iter().map(|r| r.error.norm_squared()).sum();
    let objective = (sum / full.log.len() as f64).sqrt();
    assert!((full.metrics.objective - objective).abs() <= 1e-15 * objective);
}

#[test]
fn two_runs_are_identical() {
    let s = SimulationSettings {
        control_period: Some(0.005),
        actuator: Some(mecanum_sim::ActuatorLimits::clamp(5.0)),
        ..SimulationSettings::paper_circle()
    };
    let first = paper_run(&s, Recording::FullLog);
    let second = paper_run(&s, Recording::FullLog);
    // Bit for bit (f64 ==; the log has no NaN).
    assert_eq!(first.log, second.log);
    assert_eq!(first.metrics, second.metrics);

    // The same controller object reused for a second run gives the same log too.
    let plant = Robot::paper();
    let circle = Circle::paper();
    let mut controller = HybridLqr::design(&plant, &HybridLqrSettings::paper()).unwrap();
    let a = simulate(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        &s,
        Recording::FullLog,
    )
    .unwrap();
    let b = simulate(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        &s,
        Recording::FullLog,
    )
    .unwrap();
    assert_eq!(a.log, b.log);
    assert_eq!(a.log, first.log);
}

/// Counts its calls, to check the sample instants.
struct Counting {
    inner: HybridLqr,
    times: Vec<f64>,
}

impl Controller for Counting {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        w: &Vector4<f64>,
        r: &Reference,
    ) -> Vector4<f64> {
        self.times.push(t);
        self.inner.torques(t, state, w, r)
    }
    fn reset(&mut self, run: &mecanum_sim::RunContext) {
        self.inner.reset(run);
    }

    fn design_sample_period(&self) -> Option<f64> {
        self.inner.design_sample_period()
    }
}

#[test]
fn zero_order_hold_holds_torques_over_the_control_period() {
    let plant = Robot::paper();
    let circle = Circle::paper();
    let s = SimulationSettings {
        duration: 1.0,
        settling_time: 0.5,
        control_period: Some(0.004),
        ..SimulationSettings::paper_circle()
    };
    let mut controller = Counting {
        inner: HybridLqr::design(&plant, &HybridLqrSettings::paper()).unwrap(),
        times: Vec::new(),
    };
    let out = simulate(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        &s,
        Recording::FullLog,
    )
    .unwrap();
    assert_eq!(out.log.len(), 1001);
    // Sampled at rows 0, 4, 8, ..., 1000: 251 calls.
    assert_eq!(controller.times.len(), 251);
    assert!(
        controller
            .times
            .iter()
            .enumerate()
            .all(|(i, t)| *t == out.log[4 * i].t)
    );
    for (k, row) in out.log.iter().enumerate() {
        let sample = &out.log[k - k % 4];
        assert_eq!(row.torques, sample.torques, "row {k}");
    }
    // And the torques do change from one sample to the next (the hold is not vacuous).
    assert_ne!(out.log[0].torques, out.log[4].torques);
}

#[test]
fn torque_saturation_is_respected() {
    let limit = 1.5;
    let s = SimulationSettings {
        actuator: Some(mecanum_sim::ActuatorLimits::clamp(limit)),
        ..SimulationSettings::paper_circle()
    };
    let out = paper_run(&s, Recording::FullLog);
    let peak = out.log.iter().map(|r| r.torques.amax()).fold(0.0, f64::max);
    // From rest the unsaturated controller asks for 29 N m: the limit is active, and held.
    assert_eq!(peak, limit);
    assert!(out.metrics.torque_max <= limit && out.metrics.torque_min >= -limit);
    // Saturated at start, the robot still converges (slower) to the steady state of the
    // unsaturated run: the paper's method's steady error (6e-5 m, 2.4e-4 rad), to 1 %.
    let free = paper_run(&SimulationSettings::paper_circle(), Recording::MetricsOnly);
    println!(
        "saturated at 1.5 N m: settled {:?}, final {:?}; unsaturated final {:?}",
        out.metrics.settled_max_abs_error,
        out.metrics.final_abs_error,
        free.metrics.final_abs_error
    );
    for axis in 0..3 {
        let (saturated, unsaturated) = (
            out.metrics.final_abs_error[axis],
            free.metrics.final_abs_error[axis],
        );
        assert!(
            (saturated - unsaturated).abs() <= 0.01 * unsaturated,
            "axis {axis}: {saturated} vs {unsaturated}"
        );
    }
}

#[test]
fn huge_open_loop_torques_diverge_with_time_and_quantity() {
    let plant = Robot::paper();
    let mut controller = OpenLoop {
        torques: Vector4::new(1e6, 1e6, 1e6, 1e6),
    };
    let err = simulate(
        &plant,
        &mut controller,
        &standstill(),
        PlantState::at_rest(Vector3::zeros()),
        &settings(10.0, 1e-3),
        Recording::FullLog,
    )
    .unwrap_err();
    let SimError::Diverged {
        time,
        step,
        quantity,
        value,
    } = err
    else {
        panic!("expected Diverged, got {err:?}");
    };
    // 4e6 N m / r = 8e7 N on m = 168 kg: |ẋ| passes 1e3 m/s after about 2 ms.
    assert_eq!(quantity, "x_dot");
    assert!(time.is_finite() && time > 0.0 && time < 0.01, "{time}");
    assert_eq!(time, step as f64 * 1e-3);
    assert!(value.abs() > mecanum_sim::divergence::MAX_SPEED);
    let message = SimError::Diverged {
        time,
        step,
        quantity,
        value,
    }
    .to_string();
    assert!(
        message.starts_with(&format!(
            "simulation diverged at t = {time} s (step {step}): x_dot = "
        )),
        "{message}"
    );
}

/// The continuous design sampled far too slowly: the inner loop's discrete multiplier
/// 1 − T λ(W⁻¹K) is about 1 − 0.25 · 20 = −4, so the wheel-speed error grows fourfold per
/// sample and the run must end as Diverged (never with NaN in an output).
#[test]
fn too_long_a_sample_period_diverges() {
    let plant = Robot::paper();
    let circle = Circle::paper();
    let mut controller = HybridLqr::design(&plant, &HybridLqrSettings::paper()).unwrap();
    let s = SimulationSettings {
        control_period: Some(0.25),
        ..SimulationSettings::paper_circle()
    };
    match simulate(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        &s,
        Recording::MetricsOnly,
    ) {
        Err(SimError::Diverged {
            time,
            step,
            quantity,
            value,
        }) => {
            println!(
                "sampled at 0.25 s: diverged at t = {time} s (step {step}): {quantity} = {value}"
            );
            assert!(time.is_finite() && time > 0.0 && time < LAP);
            assert_eq!(time, step as f64 * 1e-3);
            assert!(quantity.ends_with("_dot"), "{quantity}");
            assert!(value.abs() > mecanum_sim::divergence::MAX_SPEED);
        }
        Err(other) => panic!("expected Diverged, got {other}"),
        Ok(out) => panic!("expected Diverged, got metrics {:?}", out.metrics),
    }
}

/// A controller that returns NaN.
struct Broken;

impl Controller for Broken {
    fn torques(&mut self, t: f64, _: &PlantState, _: &Vector4<f64>, _: &Reference) -> Vector4<f64> {
        if t >= 0.5 {
            Vector4::new(0.0, 0.0, f64::NAN, 0.0)
        } else {
            Vector4::zeros()
        }
    }
    fn reset(&mut self, _run: &mecanum_sim::RunContext) {}

    fn design_sample_period(&self) -> Option<f64> {
        None
    }
}

#[test]
fn non_finite_torques_are_reported_at_their_sample() {
    let err = simulate(
        &Robot::paper(),
        &mut Broken,
        &standstill(),
        PlantState::at_rest(Vector3::zeros()),
        &settings(1.0, 1e-3),
        Recording::FullLog,
    )
    .unwrap_err();
    assert!(
        matches!(err, SimError::Diverged { quantity: "tau_3", step: 500, time, .. } if time == 0.5),
        "{err:?}"
    );
}

/// A trajectory that fails after a while (user trajectories are outside our control).
#[derive(Debug)]
struct Failing;

impl Trajectory for Failing {
    fn reference(&self, t: f64) -> Reference {
        let y = if t > 0.25 { f64::INFINITY } else { 0.0 };
        Reference {
            pose: Vector3::new(0.0, y, 0.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }
}

#[test]
fn non_finite_references_are_reported() {
    let err = simulate(
        &Robot::paper(),
        &mut OpenLoop::zero(),
        &Failing,
        PlantState::at_rest(Vector3::zeros()),
        &settings(1.0, 1e-3),
        Recording::MetricsOnly,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            SimError::Diverged {
                quantity: "y_d",
                step: 251,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn bad_settings_and_initial_states_are_rejected_before_running() {
    let plant = Robot::paper();
    let circle = Circle::paper();
    let ok = SimulationSettings::paper_circle();
    let cases = [
        (SimulationSettings { step: 0.0, ..ok }, "step"),
        (SimulationSettings { step: -1e-3, ..ok }, "step"),
        (SimulationSettings { step: 100.0, ..ok }, "step"),
        (
            SimulationSettings {
                duration: f64::NAN,
                ..ok
            },
            "duration",
        ),
        (
            SimulationSettings {
                control_period: Some(0.0025),
                ..ok
            },
            "control_period",
        ),
        (
            SimulationSettings {
                actuator: Some(mecanum_sim::ActuatorLimits::clamp(-1.0)),
                ..ok
            },
            "max_torque",
        ),
        (
            SimulationSettings {
                settling_time: f64::INFINITY,
                ..ok
            },
            "settling_time",
        ),
    ];
    for (s, field) in cases {
        let err = simulate(
            &plant,
            &mut OpenLoop::zero(),
            &circle,
            start(&circle, false),
            &s,
            Recording::MetricsOnly,
        )
        .unwrap_err();
        assert!(
            matches!(err, SimError::InvalidSetting { name, .. } if name == field),
            "{err:?}"
        );
    }
    let mut bad = start(&circle, false);
    bad.q_dot.y = f64::NAN;
    let err = simulate(
        &plant,
        &mut OpenLoop::zero(),
        &circle,
        bad,
        &ok,
        Recording::MetricsOnly,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            SimError::InvalidSetting {
                name: "initial.y_dot",
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        SimError::InvalidSetting {
            name: "step",
            value: 0.0,
            expected: "a finite step > 0 s"
        }
        .to_string(),
        "invalid setting `step` = 0: expected a finite step > 0 s"
    );
}

#[test]
fn open_loop_zero_torque_keeps_a_resting_robot_at_rest() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let out = simulate(
        &plant,
        &mut OpenLoop::zero(),
        &standstill(),
        PlantState::at_rest(Vector3::new(0.5, -0.2, 1.0)),
        &settings(2.0, 1e-3),
        Recording::FullLog,
    )
    .unwrap();
    let last = out.log.last().unwrap();
    assert_eq!(
        last.state,
        PlantState::at_rest(Vector3::new(0.5, -0.2, 1.0))
    );
    assert_eq!((out.metrics.torque_min, out.metrics.torque_max), (0.0, 0.0));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Whatever the torques (up to 1e7 N m) and the initial speed, a run either finishes with
    /// finite metrics or stops with Diverged at a finite time within the run: never NaN.
    #[test]
    fn runs_end_finite_or_diverged(
        tau in proptest::array::uniform4(-1e7f64..1e7),
        v in proptest::array::uniform3(-50.0f64..50.0),
        step in 1e-4f64..5e-2,
    ) {
        let plant = Robot::paper();
        let initial = PlantState::new(Vector3::zeros(), Vector3::from(v));
        let s = settings(0.5, step);
        let out = simulate(&plant, &mut OpenLoop { torques: Vector4::from(tau) }, &standstill(), initial, &s, Recording::MetricsOnly);
        match out {
            Ok(out) => {
                let m = out.metrics;
                let values = [m.objective, m.torque_min, m.torque_max, m.wheel_speed_min, m.wheel_speed_max];
                proptest::prop_assert!(values.iter().chain(m.max_abs_error.iter()).all(|x| x.is_finite()));
            }
            Err(SimError::Diverged { time, step: k, .. }) => {
                proptest::prop_assert!(time.is_finite() && time > 0.0 && time <= 0.5);
                proptest::prop_assert!(k >= 1);
            }
            Err(other) => proptest::prop_assert!(false, "unexpected error {}", other),
        }
    }
}

/// The wheel angles of free motions with a closed form. Without friction or torques a pure
/// translation keeps its velocity whatever the mass-centre offset (every velocity-dependent
/// term of the body-frame dynamics carries θ̇ = 0), and a spin about the mass centre keeps its
/// rate, so φ̇ = J R(θ) q̇ is constant and φ(t) = φ̇ t: RK4 integrates a constant exactly, up
/// to the rounding of t/h additions.
#[test]
fn wheel_angles_of_free_motions_are_the_wheel_speeds_times_t() {
    for variant in [ModelVariant::Nonholonomic, ModelVariant::PaperLagrangian] {
        let translating = robot(variant, 0.0);
        let spinning = Robot::new(mecanum_model::RobotParams {
            variant,
            friction_coefficient: 0.0,
            mass_center_offset: [0.0, 0.0],
            ..mecanum_model::RobotParams::paper()
        })
        .unwrap();
        for (plant, q_dot) in [
            (&translating, Vector3::new(0.3, -0.2, 0.0)),
            (&spinning, Vector3::new(0.0, 0.0, 1.3)),
        ] {
            let initial = PlantState::new(Vector3::new(0.1, -0.4, 0.7), q_dot);
            let out = simulate(
                plant,
                &mut OpenLoop::zero(),
                &standstill(),
                initial,
                &settings(2.0, 1e-3),
                Recording::FullLog,
            )
            .unwrap();
            let phi_dot = plant.wheel_speeds_from_global(0.7, &q_dot);
            assert!(phi_dot.amax() > 1.0, "the wheels turn: {phi_dot:?}");
            for (k, row) in out.log.iter().enumerate() {
                let expected = phi_dot * row.t;
                // k additions of h·φ̇ (and t = k·h), each rounded: k ulps of |φ| at most.
                let tolerance = 4.0 * (k as f64 + 1.0) * f64::EPSILON * expected.amax().max(1.0);
                assert!(
                    (row.state.phi - expected).amax() <= tolerance,
                    "{variant:?} at t = {}: {:?} against {:?}",
                    row.t,
                    row.state.phi,
                    expected
                );
            }
        }
    }
}

/// `simulate_streaming` hands over exactly the rows `simulate` keeps with a full log, in order,
/// under RK4 with a zero-order hold and under Dormand–Prince, and the same metrics.
#[test]
fn streamed_rows_are_the_full_log_bit_for_bit() {
    use mecanum_sim::{
        DormandPrinceSettings, HybridLqr, HybridLqrSettings, Integrator, simulate_streaming,
    };
    let plant = Robot::paper();
    let circle = Circle::paper();
    let rk4 = SimulationSettings {
        duration: 3.0,
        control_period: Some(0.005),
        settling_time: 1.0,
        ..SimulationSettings::paper_circle()
    };
    let dp = SimulationSettings {
        integrator: Integrator::DormandPrince(DormandPrinceSettings::ode45()),
        control_period: None,
        ..rk4
    };
    for settings in [rk4, dp] {
        let design = HybridLqrSettings::paper();
        let mut controller = HybridLqr::design(&plant, &design).unwrap();
        let kept = simulate(
            &plant,
            &mut controller,
            &circle,
            start(&circle, false),
            &settings,
            Recording::FullLog,
        )
        .unwrap();
        let mut streamed = Vec::new();
        let out = simulate_streaming(
            &plant,
            &mut controller,
            &circle,
            start(&circle, false),
            &settings,
            &mut |row| {
                streamed.push(*row);
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        assert!(kept.log.len() > 10, "{} rows", kept.log.len());
        assert_eq!(streamed, kept.log);
        assert!(out.log.is_empty());
        assert_eq!(out.metrics, kept.metrics);
        assert_eq!(out.stats, kept.stats);
    }
}

/// A sink that fails stops the run at the row it refused, and its error comes back as such.
#[test]
fn a_failing_row_sink_stops_the_run_with_its_error() {
    use mecanum_sim::{StreamError, simulate_streaming};
    let plant = Robot::paper();
    let circle = Circle::paper();
    let mut controller = mecanum_sim::OpenLoop::zero();
    let mut calls = 0;
    let result = simulate_streaming(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        &settings(1.0, 1e-3),
        &mut |_row| {
            calls += 1;
            if calls == 251 { Err(calls) } else { Ok(()) }
        },
    );
    match result {
        Err(StreamError::Rows(at)) => assert_eq!(at, 251),
        other => panic!("expected the sink's error, got {other:?}"),
    }
    assert_eq!(calls, 251);
}
