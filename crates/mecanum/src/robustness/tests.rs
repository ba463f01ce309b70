//! Study-level tests: determinism across thread counts, the nominal configuration against
//! `Scenario::run`, the sampled-data comparison, and study-file errors.

use std::path::Path;

use mecanum_sim::Recording;
use nalgebra::Matrix4;

use super::*;
use crate::scenario::Scenario;

/// The paper's circle from rest, shortened to 1.5 s (errors settle within about a second).
fn short_scenario(extra: &str) -> Scenario {
    let text = crate::scenario::test_support::naming_the_paper_robot(&format!(
        "[simulation]\nduration = 1.5\nsettling_time = 1.0\n{extra}"
    ));
    Scenario::from_toml_str(&text, "short.toml", Path::new(".")).expect("valid scenario")
}

fn study(text: &str) -> Study {
    Study::from_toml_str(text, "study.toml").expect("valid study")
}

const MIXED_STUDY: &str = r#"
    seed = 42
    runs = 6
    [simulation]
    control_period = 0.01
    [[configuration]]
    name = "parameters"
    parameters = 0.2
    [[configuration]]
    name = "noisy-delayed"
    pose_noise = [0.001, 0.001, 0.01]
    wheel_speed_noise = 0.05
    delay = 1
    [[configuration]]
    name = "saturated"
    parameters = { wheel_radius = 0.1 }
    torque_limit = 1.5
"#;

fn run_with_threads(scenario: &Scenario, study: &Study, threads: usize) -> StudyResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| run_study(scenario, study, &|| {}))
        .expect("study runs")
}

#[test]
fn same_seed_gives_identical_results_on_one_and_two_threads() {
    let scenario = short_scenario("");
    let study = study(MIXED_STUDY);
    let one = run_with_threads(&scenario, &study, 1);
    let two = run_with_threads(&scenario, &study, 2);
    assert_eq!(one.configurations, two.configurations);
    assert_eq!(
        study_json(&one).expect("json"),
        study_json(&two).expect("json")
    );
    assert_eq!(envelope_csv(&one), envelope_csv(&two));
}

#[test]
fn different_seeds_give_different_results() {
    let scenario = short_scenario("");
    let a = study(MIXED_STUDY);
    let b = Study {
        seed: 43,
        ..a.clone()
    };
    let ra = run_with_threads(&scenario, &a, 2);
    let rb = run_with_threads(&scenario, &b, 2);
    for (x, y) in ra.configurations.iter().zip(&rb.configurations) {
        assert_ne!(x.objective, y.objective, "{}", x.configuration.name);
    }
}

#[test]
fn unperturbed_configuration_reproduces_the_scenario_run_exactly() {
    // No simulation overrides, zero spreads, no noise, no delay: every run is the scenario's
    // own run, bit for bit (the wrappers pass through, the factors are exactly 1).
    let scenario = short_scenario("");
    let study = study("runs = 3\n[[configuration]]\nname = \"nominal\"\n");
    let direct = scenario.run(Recording::MetricsOnly).expect("runs").metrics;
    let result = run_study(&scenario, &study, &|| {}).expect("study runs");
    let r = &result.configurations[0];
    let objective = r.objective.expect("completed");
    assert_eq!(objective.worst.to_bits(), direct.objective.to_bits());
    assert_eq!(objective.p5.to_bits(), direct.objective.to_bits());
    let peak = direct.torque_max.abs().max(direct.torque_min.abs());
    assert_eq!(r.peak_torque.expect("completed").median, peak);
    assert_eq!(
        r.settled_max_abs_error[1].expect("completed").worst,
        direct.settled_max_abs_error[1]
    );
    assert_eq!((r.diverged, r.exceeded), (0, 0));
}

#[test]
fn saturation_caps_the_peak_torque_and_perturbations_spread_the_results() {
    let scenario = short_scenario("");
    let result = run_with_threads(&scenario, &study(MIXED_STUDY), 2);
    let saturated = &result.configurations[2];
    // The start from rest needs ~29 N m: saturated, every run hits the limit exactly.
    let peak = saturated.peak_torque.expect("completed");
    assert_eq!((peak.p5, peak.worst), (1.5, 1.5));
    // A ±20 % plant gives a spread of objectives.
    let spread = result.configurations[0].objective.expect("completed");
    assert!(spread.worst > spread.p5, "{spread:?}");
    // The envelope starts at the initial error, which is 0 on the circle's start point.
    assert_eq!(result.envelope_times.len(), 31);
    assert_eq!(result.configurations[1].envelope.median[0], 0.0);
    assert!((result.envelope_times[30] - 1.5).abs() < 1e-12);
}

#[test]
fn default_study_file_is_valid_and_large_enough() {
    let study = Study::from_toml_str(DEFAULT_STUDY_TOML, "default.toml").expect("valid");
    assert_eq!(study.configurations.len(), 8);
    assert!(study.total_runs() >= 1000, "{}", study.total_runs());
    let names: Vec<&str> = study
        .configurations
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "nominal",
            "parameters-10",
            "parameters-20",
            "noise",
            "delay-1",
            "delay-2",
            "saturation",
            "combined"
        ]
    );
    assert_eq!(
        study.configurations[2].parameters,
        ParameterSpreads::uniform(0.2)
    );
    assert_eq!(study.simulation.control_period, Some(0.01));
    assert_eq!(study.sampled_data_periods, DEFAULT_SAMPLED_DATA_PERIODS);
}

#[test]
fn study_file_errors_name_the_key() {
    let cases = [
        (
            "runs = 0\n[[configuration]]\nname = \"a\"",
            "key `runs` = 0",
        ),
        (
            "[[configuration]]\nname = \"a\"\ndealy = 1",
            "unknown key `configuration[0].dealy`",
        ),
        (
            "bogus = 1\n[[configuration]]\nname = \"a\"",
            "unknown key `bogus`",
        ),
        (
            "[[configuration]]\nname = \"a\"\nparameters = { wheel_radius = 1.0 }",
            "key `configuration[0].parameters.wheel_radius` = 1.0",
        ),
        (
            "[[configuration]]\nname = \"a\"\nparameters = { radius = 0.1 }",
            "unknown key `configuration[0].parameters.radius`",
        ),
        (
            "distribution = \"normal\"\n[[configuration]]\nname = \"a\"\nparameters = 0.4",
            "key `configuration[0].parameters` = 0.4",
        ),
        (
            "[[configuration]]\nname = \"a\"\ndelay = 17",
            "key `configuration[0].delay` = 17",
        ),
        (
            "[[configuration]]\nname = \"a\"\ndelay = 1.5",
            "key `configuration[0].delay` = 1.5",
        ),
        (
            "[[configuration]]\nname = \"a\"\n[[configuration]]\nname = \"a\"",
            "key `configuration[1].name` = \"a\"",
        ),
        (
            "[[configuration]]\nname = \"a b\"",
            "key `configuration[0].name`",
        ),
        (
            "[[configuration]]\ndelay = 1",
            "key `configuration[0].name` is missing",
        ),
        ("seed = 1", "key `configuration` is missing"),
        (
            "[[configuration]]\nname = \"a\"\npose_noise = [0.1, 0.1]",
            "key `configuration[0].pose_noise`",
        ),
        (
            "[[configuration]]\nname = \"a\"\npose_noise = [0.1, -0.1, 0.0]",
            "key `configuration[0].pose_noise[1]` = -0.1",
        ),
        (
            "[[configuration]]\nname = \"a\"\ntorque_limit = 0",
            "key `configuration[0].torque_limit` = 0.0",
        ),
        (
            "[simulation]\nduration = -1.0\n[[configuration]]\nname = \"a\"",
            "key `simulation.duration` = -1.0",
        ),
        (
            "[sampled_data]\nperiods = [0.01, 0.0]\n[[configuration]]\nname = \"a\"",
            "key `sampled_data.periods[1]` = 0.0",
        ),
        (
            "error_bound = \"big\"\n[[configuration]]\nname = \"a\"",
            "key `error_bound`",
        ),
        ("runs = [", "study.toml: invalid TOML"),
    ];
    for (text, expected) in cases {
        let message = Study::from_toml_str(text, "study.toml")
            .expect_err(text)
            .to_string();
        assert!(message.starts_with("study.toml: "), "{message}");
        assert!(message.contains(expected), "{text:?}: {message}");
    }
}

#[test]
fn study_and_scenario_mismatches_are_input_errors_naming_the_key() {
    let scenario = short_scenario("");
    let not_a_multiple = study(
        "envelope_interval = 0.015\n[simulation]\ncontrol_period = 0.01\n\
         [[configuration]]\nname = \"a\"",
    );
    let message = run_study(&scenario, &not_a_multiple, &|| {})
        .expect_err("0.015 is not a multiple of 0.01")
        .to_string();
    assert!(
        message.contains("key `envelope_interval` = 0.015"),
        "{message}"
    );
    let period = study("[simulation]\ncontrol_period = 0.0015\n[[configuration]]\nname = \"a\"");
    let message = run_study(&scenario, &period, &|| {})
        .expect_err("not a multiple of the step")
        .to_string();
    assert!(
        message.contains("key `simulation.control_period`"),
        "{message}"
    );
    let short = study("[simulation]\nduration = 0.5\n[[configuration]]\nname = \"a\"");
    let message = run_study(&scenario, &short, &|| {})
        .expect_err("settling time after the end")
        .to_string();
    assert!(
        message.contains("key `simulation.settling_time`"),
        "{message}"
    );
    let open_loop = short_scenario("[controller]\nkind = \"open-loop\"\ntorque = [0, 0, 0, 0]\n");
    let message = run_study(
        &open_loop,
        &study("[[configuration]]\nname = \"a\""),
        &|| {},
    )
    .expect_err("open loop")
    .to_string();
    assert!(message.contains("controller.kind"), "{message}");
}

#[test]
fn discrete_design_is_stable_at_every_period_and_the_continuous_one_breaks_down_at_t_star() {
    // With the feed-forward, whose K_p (q̇_d − q̇) term makes an unstable sampled loop blow up
    // within the short run; without it the growth beyond T* (ρ = 1.065 per 100 ms sample) is
    // too slow to show in 1.5 s.
    let scenario = short_scenario("[controller]\nfeedforward = true\n");
    let rows = sampled_data_study(&scenario, &DEFAULT_SAMPLED_DATA_PERIODS).expect("runs");
    assert_eq!(rows.len(), DEFAULT_SAMPLED_DATA_PERIODS.len());
    for row in &rows {
        assert!(row.discrete.spectral_radius < 1.0, "{row:?}");
        assert!(row.discrete.diverged_at.is_none(), "{row:?}");
        // Measured: the continuous design is still stable at 50 ms (T* ≈ 97 ms).
        assert!(row.continuous.spectral_radius < 1.0, "{row:?}");
    }
    // The closed form for A = 0: A_d = I, B_d = T B, so ρ(T) = max |1 − T μᵢ| over the
    // eigenvalues μᵢ of B K = (B R⁻¹ B) P, a product of two symmetric positive definite
    // matrices (B = W⁻¹ is symmetric), hence real and positive: T* = 2 / max μᵢ. The bisection
    // stops at a relative width of 1e-12 and the eigenvalues are accurate to ~1e-14 relative,
    // so 1e-9 is a generous tolerance.
    let breakdown = continuous_breakdown_period(&scenario)
        .expect("design")
        .expect("breaks down below the search limit");
    let robot = mecanum_model::Robot::new(*scenario.robot()).expect("robot");
    let controller =
        mecanum_sim::HybridLqr::design(&robot, &mecanum_sim::HybridLqrSettings::paper())
            .expect("design");
    let (a, b) = mecanum_sim::wheel_space_design_model(&robot).expect("model");
    assert_eq!(a, Matrix4::zeros());
    let mu_max = (b * controller.gain())
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(0.0, f64::max);
    assert!(
        (breakdown - 2.0 / mu_max).abs() < 1e-9 * breakdown,
        "{breakdown} vs {}",
        2.0 / mu_max
    );
    let k = controller.gain();
    assert!(inner_loop_spectral_radius(&a, &b, k, 0.99 * breakdown).expect("zoh") < 1.0);
    assert!(inner_loop_spectral_radius(&a, &b, k, 1.01 * breakdown).expect("zoh") > 1.0);
    // Beyond T* the sampled continuous design blows up (metres of error within 1.5 s, or a
    // divergence) while the discrete one keeps sub-millimetre errors.
    let beyond = sampled_data_study(&scenario, &[0.1]).expect("runs");
    let (continuous, discrete) = (&beyond[0].continuous, &beyond[0].discrete);
    assert!(continuous.spectral_radius > 1.0);
    assert!(
        continuous.diverged_at.is_some()
            || continuous
                .settled_max_position_error
                .is_some_and(|e| e > 1.0),
        "{beyond:?}"
    );
    assert!(
        discrete
            .settled_max_position_error
            .is_some_and(|e| e < 1e-3),
        "{beyond:?}"
    );
}

#[test]
fn every_fixture_study_file_is_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robustness");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("fixtures/robustness exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 3, "{names:?}");
    for path in names {
        let study = Study::from_toml_path(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!study.configurations.is_empty());
    }
}

#[test]
fn full_loop_with_feedforward_breaks_down_before_the_inner_loop_does() {
    // Measured (docs/robustness.md): on the full lap of the paper's circle, the sampled
    // continuous design diverges at 90 ms although its inner loop's ρ is still 0.86 — the
    // feed-forward's K_p (q̇_d − q̇) term adds a second velocity feedback (estimate: breakdown
    // at 2 / (max μ + K_p) ≈ 78 ms); at 70 ms it still tracks to round-off.
    let fixture = Scenario::from_toml_path(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios/paper-circle.toml"),
    )
    .expect("fixture");
    // The fixture is the paper's method; this test is about our feed-forward.
    let scenario = fixture
        .with_hybrid_lqr(mecanum_sim::HybridLqrSettings {
            feedforward: true,
            ..*fixture.hybrid_lqr().expect("hybrid")
        })
        .expect("feed-forward on");
    let rows = sampled_data_study(&scenario, &[0.07, 0.09]).expect("runs");
    let (at_70, at_90) = (&rows[0].continuous, &rows[1].continuous);
    assert!(
        at_90.spectral_radius < 1.0 && at_90.diverged_at.is_some(),
        "{at_90:?}"
    );
    assert!(
        at_70.settled_max_position_error.is_some_and(|e| e < 1e-6),
        "{at_70:?}"
    );
    assert!(rows[1].discrete.diverged_at.is_none());
}

/// Records the [`mecanum_sim::RunContext`] that reached it and applies zero torques.
#[derive(Debug, Default)]
struct ContextSpy {
    seen: Vec<mecanum_sim::RunContext>,
}

impl mecanum_sim::Controller for ContextSpy {
    fn torques(
        &mut self,
        _t: f64,
        _state: &mecanum_sim::PlantState,
        _wheel_speeds: &nalgebra::Vector4<f64>,
        _reference: &mecanum_trajectories::Reference,
    ) -> nalgebra::Vector4<f64> {
        nalgebra::Vector4::zeros()
    }

    fn reset(&mut self, run: &mecanum_sim::RunContext) {
        self.seen.push(*run);
    }

    fn design_sample_period(&self) -> Option<f64> {
        Some(0.01)
    }
}

/// Every wrapper the studies put around a controller (noise and delay, the envelope probe, and
/// both stacked as a Monte Carlo run stacks them) hands the simulator's run context, the
/// actuators' wheel-speed limit and the control period, to the controller inside, and reports
/// the inner design period: the limits that `mecanum simulate` applies reach the controller of
/// a robustness run too.
#[test]
fn every_wrapper_passes_the_run_context_and_design_period_on() {
    use mecanum_sim::{ActuatorLimits, Controller, Desaturate, PlantState, SimulationSettings};
    let robot = mecanum_model::Robot::paper();
    let settings = SimulationSettings {
        duration: 0.05,
        control_period: Some(0.01),
        actuator: Some(ActuatorLimits {
            max_torque: Some(2.0),
            torque_speed: None,
            desaturate: Desaturate::Scale,
            max_wheel_speed: Some(12.5),
        }),
        settling_time: 0.0,
        ..SimulationSettings::paper_circle()
    };
    let expected = settings.run_context();
    assert_eq!(
        expected.wheel_speed_limit.map(|l| l.max_speed),
        Some(12.5),
        "the test's limit is set"
    );
    assert_eq!(expected.control_period, Some(0.01));
    let trajectory = mecanum_trajectories::Circle::paper();
    let initial =
        PlantState::at_rest(mecanum_trajectories::Trajectory::reference(&trajectory, 0.0).pose);
    let perturbed = |inner| {
        PerturbedController::new(inner, &robot, [0.0; 3], 0.0, 1, run_stream(7, 0, 0))
            .expect("delay within bounds")
    };
    let run = |controller: &mut dyn Controller| {
        mecanum_sim::simulate(
            &robot,
            controller,
            &trajectory,
            initial,
            &settings,
            Recording::MetricsOnly,
        )
        .expect("a short run");
    };

    let mut noisy = perturbed(ContextSpy::default());
    assert_eq!(noisy.design_sample_period(), Some(0.01));
    run(&mut noisy);
    assert_eq!(noisy.inner().seen, [expected]);

    let mut probe = EnvelopeProbe::new(ContextSpy::default(), 1, 8);
    assert_eq!(probe.design_sample_period(), Some(0.01));
    run(&mut probe);
    let mut stacked = EnvelopeProbe::new(perturbed(ContextSpy::default()), 1, 8);
    assert_eq!(stacked.design_sample_period(), Some(0.01));
    run(&mut stacked);
    for spy in [probe.inner(), stacked.inner().inner()] {
        assert_eq!(spy.seen, [expected]);
    }

    // The scenario's sensors (mecanum::sensors) wrap a controller the same way.
    let config = crate::sensors::SensorConfig {
        encoder_counts: Some(1024),
        estimated: true,
        ..crate::sensors::SensorConfig::latency_only(2)
    };
    let mut sensed = crate::sensors::SensedController::new(
        ContextSpy::default(),
        &robot,
        config,
        0.01,
        initial.q,
        0.0,
        run_stream(7, 0, 0),
    );
    assert_eq!(sensed.design_sample_period(), Some(0.01));
    run(&mut sensed);
    assert_eq!(sensed.inner().seen, [expected]);
}
