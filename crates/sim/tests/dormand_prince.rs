//! The Dormand–Prince integrator: order of the fixed-step method and of its error estimate,
//! the adaptive driver (tolerance scaling, rejected steps, limits), and the closed loop with
//! continuous-time control against RK4 with a short zero-order hold.

mod common;

use mecanum_model::Robot;
use mecanum_sim::{
    Controller, DormandPrinceSettings, HybridLqr, HybridLqrSettings, Integrator, LqrDesign,
    OpenLoop, PlantState, Recording, SimError, SimulationOutput, SimulationSettings,
    dopri5_integrate, dopri5_step,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::{Vector2, Vector4};

/// Global error at t_end of `n` fixed Dormand–Prince steps (FSAL carried along).
fn fixed_step_error(
    f: impl Fn(f64, &f64) -> f64 + Copy,
    y0: f64,
    t_end: f64,
    n: usize,
    exact: f64,
) -> f64 {
    let h = t_end / n as f64;
    let (mut t, mut y) = (0.0, y0);
    let mut f0 = f(t, &y);
    for i in 0..n {
        let step = dopri5_step(f, t, &y, &f0, h);
        y = step.y;
        f0 = step.f_new;
        t = (i + 1) as f64 * h;
    }
    (y - exact).abs()
}

fn assert_ratios(errors: &[f64], expected: f64, range: std::ops::Range<f64>) {
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        println!(
            "error {:.3e} -> {:.3e}: ratio {ratio:.3} (expected ≈ {expected})",
            pair[0], pair[1]
        );
        assert!(
            range.contains(&ratio),
            "ratio {ratio} (errors {errors:?}) is not ≈ {expected}"
        );
    }
}

#[test]
fn fixed_step_dopri5_is_fifth_order() {
    // ẏ = -y over [0, 2]: halving h divides the global error by 2⁵ = 32 (measured 34.8, 33.4,
    // 32.7; the h⁶ term still shows at 10 steps: 37.6).
    let errors: Vec<f64> = [20, 40, 80, 160]
        .iter()
        .map(|&n| fixed_step_error(|_t, y| -y, 1.0, 2.0, n, (-2.0f64).exp()))
        .collect();
    assert_ratios(&errors, 32.0, 29.0..36.0);
    // ẏ = -2ty (time-dependent: exercises the stage nodes), exact exp(-t²) over [0, 1.5].
    let errors: Vec<f64> = [40, 80, 160]
        .iter()
        .map(|&n| fixed_step_error(|t, y| -2.0 * t * y, 1.0, 1.5, n, (-2.25f64).exp()))
        .collect();
    assert_ratios(&errors, 32.0, 29.0..38.0);
}

#[test]
fn the_error_estimate_is_of_order_h5() {
    // The embedded estimate (5th minus 4th order) of one step scales as h⁵.
    let f = |t: f64, y: &f64| -2.0 * t * y;
    let errors: Vec<f64> = [0.08, 0.04, 0.02, 0.01]
        .iter()
        .map(|&h| dopri5_step(f, 0.3, &1.0, &f(0.3, &1.0), h).error.abs())
        .collect();
    assert_ratios(&errors, 32.0, 30.0..35.0);
}

#[test]
fn adaptive_error_follows_the_tolerance() {
    // Harmonic oscillator over [0, 10]: the global error shrinks with the tolerance, stays
    // within 100·tol, and the number of steps grows as tol^(−1/5) (×2.5 per factor 100).
    let exact = Vector2::new(10.0f64.cos(), -(10.0f64.sin()));
    let mut last: Option<(f64, usize)> = None;
    for tol in [1e-5, 1e-7, 1e-9, 1e-11] {
        let settings = DormandPrinceSettings {
            rel_tol: tol,
            abs_tol: tol,
            ..DormandPrinceSettings::ode45()
        };
        let (y, stats) = dopri5_integrate(
            |_t, y: &Vector2<f64>| Vector2::new(y.y, -y.x),
            0.0,
            Vector2::new(1.0, 0.0),
            10.0,
            &settings,
        )
        .expect("integrates");
        let error = (y - exact).norm();
        println!("tol {tol:e}: error {error:.3e}, {stats:?}");
        assert!(error < 100.0 * tol, "tol {tol}: error {error}");
        assert_eq!(
            stats.evaluations,
            2 + 6 * (stats.accepted_steps + stats.rejected_steps)
        );
        if let Some((previous_error, previous_steps)) = last {
            assert!(error < 0.1 * previous_error, "{error} vs {previous_error}");
            let growth = stats.accepted_steps as f64 / previous_steps as f64;
            assert!((1.8..3.3).contains(&growth), "step count grew by {growth}");
        }
        last = Some((error, stats.accepted_steps));
    }
}

#[test]
fn rejected_steps_are_retried_smaller() {
    // A right-hand side that switches on at t = 1 (y → 2 with rate 100): the steps that cross
    // the switch fail the error test and are retried; the result is still accurate.
    let settings = DormandPrinceSettings {
        rel_tol: 1e-8,
        abs_tol: 1e-10,
        ..DormandPrinceSettings::ode45()
    };
    let f = |t: f64, y: &f64| if t < 1.0 { 0.0 } else { -100.0 * (y - 2.0) };
    let (y, stats) = dopri5_integrate(f, 0.0, 1.0, 1.5, &settings).expect("integrates");
    let exact = 2.0 - (-50.0f64).exp();
    println!("{stats:?}, error {:.3e}", (y - exact).abs());
    assert!(stats.rejected_steps > 0, "{stats:?}");
    assert!((y - exact).abs() < 1e-6, "{y}");
    // A stiff decay at ode45's tolerances: the step is limited by stability, many rejections,
    // and yet it converges.
    let (y, stats) = dopri5_integrate(
        |_t, y: &f64| -1000.0 * (y - 1.0),
        0.0,
        0.0,
        1.0,
        &DormandPrinceSettings::ode45(),
    )
    .expect("integrates");
    assert!(stats.rejected_steps > 0, "{stats:?}");
    assert!((y - 1.0).abs() < 1e-3, "{y}");
}

#[test]
fn the_step_count_limit_and_the_smallest_step_are_errors() {
    let few = DormandPrinceSettings {
        max_steps: 10,
        ..DormandPrinceSettings::tight()
    };
    match dopri5_integrate(|_t, y: &f64| -y, 0.0, 1.0, 100.0, &few) {
        Err(SimError::TooManySteps { time, steps }) => {
            assert_eq!(steps, 10);
            assert!(time > 0.0 && time < 100.0, "{time}");
        }
        other => panic!("expected TooManySteps, got {other:?}"),
    }
    // ẏ = y² from y(0) = 1 blows up at t = 1: the step shrinks to 16 ε t there.
    match dopri5_integrate(
        |_t, y: &f64| y * y,
        0.0,
        1.0,
        2.0,
        &DormandPrinceSettings::ode45(),
    ) {
        Err(SimError::StepSizeTooSmall { time, step }) => {
            assert!((0.99..=1.0).contains(&time), "{time}");
            assert!(step <= 16.0 * f64::EPSILON * time, "{step}");
        }
        other => panic!("expected StepSizeTooSmall, got {other:?}"),
    }
    // The closed loop reports the limit as well, without a panic.
    let settings = dp_settings(DormandPrinceSettings {
        max_steps: 20,
        ..DormandPrinceSettings::tight()
    });
    let robot = Robot::paper();
    let circle = Circle::paper();
    let mut controller = paper_controller(&robot);
    let result = mecanum_sim::simulate(
        &robot,
        &mut controller,
        &circle,
        from_rest(&circle),
        &settings,
        Recording::MetricsOnly,
    );
    assert!(
        matches!(result, Err(SimError::TooManySteps { steps: 20, .. })),
        "{result:?}"
    );
}

fn paper_controller(robot: &Robot) -> HybridLqr {
    HybridLqr::design(robot, &HybridLqrSettings::paper()).expect("the paper's design")
}

fn from_rest(circle: &Circle) -> PlantState {
    PlantState::at_rest(circle.reference(0.0).pose)
}

fn dp_settings(dp: DormandPrinceSettings) -> SimulationSettings {
    SimulationSettings {
        integrator: Integrator::DormandPrince(dp),
        ..SimulationSettings::paper_circle()
    }
}

fn run(settings: &SimulationSettings, recording: Recording) -> SimulationOutput {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let mut controller = paper_controller(&robot);
    mecanum_sim::simulate(
        &robot,
        &mut controller,
        &circle,
        from_rest(&circle),
        settings,
        recording,
    )
    .expect("runs")
}

#[test]
fn continuous_control_is_the_limit_of_rk4_with_a_vanishing_hold() {
    // The paper's circle from rest, through the transient (0.5 s). RK4 with the controller
    // sampled every step (ZOH over h) differs from continuous-time control by O(h): measured
    // 2.2e-5, 1.1e-5, 5.6e-6 m in q for h = 4e-4, 2e-4, 1e-4 against DP at rel_tol 1e-10.
    let short = |s: SimulationSettings| SimulationSettings {
        duration: 0.5,
        settling_time: 0.0,
        ..s
    };
    let dp = run(
        &short(dp_settings(DormandPrinceSettings::tight())),
        Recording::FullLog,
    );
    let dp_end = dp.log.last().expect("rows").state;
    let mut differences = Vec::new();
    for h in [4e-4, 2e-4, 1e-4] {
        let rk4 = run(
            &short(SimulationSettings {
                step: h,
                ..SimulationSettings::paper_circle()
            }),
            Recording::FullLog,
        );
        let end = rk4.log.last().expect("rows").state;
        let dq = (end.q - dp_end.q).norm();
        println!(
            "h = {h:e}: |Δq| = {dq:.3e}, |Δq̇| = {:.3e}",
            (end.q_dot - dp_end.q_dot).norm()
        );
        differences.push(dq);
    }
    assert_ratios(&differences, 2.0, 1.9..2.1);
    assert!(differences[2] < 1e-5, "{differences:?}");
}

#[test]
fn tight_dormand_prince_agrees_with_fine_rk4_over_the_lap() {
    // One lap from rest: DP at rel_tol 1e-10 against RK4 at h = 1e-4, control every step.
    // Measured at the end of the lap: |Δq| = 2.8e-12 m, |Δq̇| = 1.1e-11 (the transient's O(h)
    // difference has decayed); the peak errors differ by ≤ 1.1e-5 (the hold delays the
    // control by h/2 in the transient; DP samples the peak only at its accepted steps).
    let dp = run(
        &dp_settings(DormandPrinceSettings::tight()),
        Recording::FullLog,
    );
    let rk4 = run(
        &SimulationSettings {
            step: 1e-4,
            ..SimulationSettings::paper_circle()
        },
        Recording::FullLog,
    );
    let (a, b) = (dp.log.last().expect("rows"), rk4.log.last().expect("rows"));
    assert_eq!(a.t, b.t);
    println!(
        "DP {:?}; |Δq| = {:.3e}, |Δq̇| = {:.3e}",
        dp.stats,
        (a.state.q - b.state.q).norm(),
        (a.state.q_dot - b.state.q_dot).norm()
    );
    assert!((a.state.q - b.state.q).norm() < 1e-10);
    assert!((a.state.q_dot - b.state.q_dot).norm() < 1e-9);
    for axis in 0..3 {
        let (x, y) = (
            dp.metrics.max_abs_error[axis],
            rk4.metrics.max_abs_error[axis],
        );
        assert!(
            (x - y).abs() < 2e-5 && (x - y).abs() < 2e-3 * y,
            "axis {axis}: {x} vs {y}"
        );
        let (x, y) = (
            dp.metrics.settled_max_abs_error[axis],
            rk4.metrics.settled_max_abs_error[axis],
        );
        assert!((x - y).abs() < 2e-10, "settled axis {axis}: {x} vs {y}");
    }
    // Same peak torque (at t = 0, where both evaluate the controller on the same state).
    assert_eq!(dp.metrics.torque_max, rk4.metrics.torque_max);
    // The time-weighted objective and the effort are quadratures on DP's ≥ 0.6 ms steps: they
    // are within 1 % (objective) and 5 % (effort: the fast initial decay of τ) of RK4's.
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    println!(
        "objective {} vs {}, effort {} vs {}",
        dp.metrics.objective, rk4.metrics.objective, dp.metrics.effort, rk4.metrics.effort
    );
    assert!(rel(dp.metrics.objective, rk4.metrics.objective) < 0.01);
    assert!(rel(dp.metrics.effort, rk4.metrics.effort) < 0.05);
}

#[test]
fn dormand_prince_log_and_metrics_are_consistent_and_deterministic() {
    let settings = SimulationSettings {
        actuator: Some(mecanum_sim::ActuatorLimits::clamp(2.0)),
        ..dp_settings(DormandPrinceSettings::ode45())
    };
    let full = run(&settings, Recording::FullLog);
    let again = run(&settings, Recording::FullLog);
    let lean = run(&settings, Recording::MetricsOnly);
    assert_eq!(full.log, again.log);
    assert_eq!(full.metrics, again.metrics);
    assert_eq!(full.stats, again.stats);
    assert_eq!(lean.metrics, full.metrics);
    assert!(lean.log.is_empty());
    // One row per accepted step, ending exactly at the duration, times increasing.
    assert_eq!(full.log.len(), full.stats.accepted_steps + 1);
    assert_eq!(full.metrics.steps, full.stats.accepted_steps);
    assert_eq!(full.log[0].t, 0.0);
    assert_eq!(full.log.last().map(|r| r.t), Some(settings.duration));
    assert!(full.log.windows(2).all(|w| w[1].t > w[0].t));
    assert_eq!(
        full.stats.evaluations,
        2 + 6 * (full.stats.accepted_steps + full.stats.rejected_steps)
    );
    // Saturation holds at every logged evaluation (and the run starts saturated).
    assert!(full.log.iter().all(|r| r.torques.amax() <= 2.0));
    assert_eq!(full.metrics.peak_abs_torque(), 2.0);
    // The metrics are the time-weighted ones of the rows.
    let mut weighted = 0.0;
    let mut weight = 0.0;
    let mut effort = 0.0;
    for pair in full.log.windows(2) {
        let dt = pair[1].t - pair[0].t;
        weighted += dt * pair[0].error.norm_squared();
        weight += dt;
        effort += dt * pair[0].torques.norm_squared();
    }
    let n = full.log.len();
    let last_dt = full.log[n - 1].t - full.log[n - 2].t;
    weighted += last_dt * full.log[n - 1].error.norm_squared();
    weight += last_dt;
    let objective = (weighted / weight).sqrt();
    assert!((full.metrics.objective - objective).abs() <= 1e-14 * objective);
    assert!((full.metrics.effort - effort).abs() <= 1e-13 * effort);
    // The rows themselves: errors and wheel speeds of the logged states.
    let robot = Robot::paper();
    for row in &full.log {
        assert_eq!(
            row.error,
            mecanum_sim::pose_error(&row.reference.pose, &row.state.q)
        );
        assert_eq!(
            row.wheel_speeds,
            robot.wheel_speeds_from_global(row.state.q.z, &row.state.q_dot)
        );
    }
}

#[test]
fn rk4_effort_is_the_exact_integral_of_the_held_torques() {
    // Constant torques over a lap whose last step is shortened: ∫‖τ‖² dt = T ‖τ‖².
    let robot = Robot::paper();
    let tau = Vector4::new(0.1, -0.2, 0.05, 0.3);
    let mut controller = OpenLoop { torques: tau };
    let circle = Circle::paper();
    let settings = SimulationSettings {
        duration: 1.2345,
        step: 1e-3,
        settling_time: 0.0,
        ..SimulationSettings::paper_circle()
    };
    let out = mecanum_sim::simulate(
        &robot,
        &mut controller,
        &circle,
        from_rest(&circle),
        &settings,
        Recording::FullLog,
    )
    .expect("runs");
    let exact = settings.duration * tau.norm_squared();
    assert!(
        (out.metrics.effort - exact).abs() < 1e-12 * exact,
        "{} vs {exact}",
        out.metrics.effort
    );
    assert_eq!(out.metrics.peak_abs_torque(), 0.3);
    // Sampled every 5 steps under the paper's controller: the effort is Σ h_k ‖τ_k‖² of the log.
    let held = SimulationSettings {
        control_period: Some(0.005),
        actuator: Some(mecanum_sim::ActuatorLimits::clamp(3.0)),
        ..SimulationSettings::paper_circle()
    };
    let out = run(&held, Recording::FullLog);
    let effort: f64 = out
        .log
        .windows(2)
        .map(|w| (w[1].t - w[0].t) * w[0].torques.norm_squared())
        .sum();
    assert!((out.metrics.effort - effort).abs() <= 1e-12 * effort);
    assert!(out.metrics.effort > 0.0);
    assert_eq!(
        out.stats,
        mecanum_sim::IntegrationStats {
            accepted_steps: out.metrics.steps,
            rejected_steps: 0,
            evaluations: 4 * out.metrics.steps
        }
    );
}

fn rejected_field(settings: &SimulationSettings) -> &'static str {
    match settings.validate() {
        Err(SimError::InvalidSetting { name, .. }) => name,
        other => panic!("expected InvalidSetting, got {other:?}"),
    }
}

#[test]
fn each_bad_dormand_prince_setting_is_named() {
    let ok = DormandPrinceSettings::ode45();
    assert!(dp_settings(ok).validate().is_ok());
    assert!(
        dp_settings(DormandPrinceSettings::tight())
            .validate()
            .is_ok()
    );
    let with = |dp| dp_settings(dp);
    let cases: [(SimulationSettings, &str); 12] = [
        (
            SimulationSettings {
                control_period: Some(0.001),
                ..with(ok)
            },
            "control_period",
        ),
        (
            // Not a multiple of the step either: the integrator's rule is named first.
            SimulationSettings {
                control_period: Some(0.0015),
                ..with(ok)
            },
            "control_period",
        ),
        (
            with(DormandPrinceSettings { rel_tol: 0.0, ..ok }),
            "rel_tol",
        ),
        (
            with(DormandPrinceSettings {
                rel_tol: 1e-15,
                ..ok
            }),
            "rel_tol",
        ),
        (
            with(DormandPrinceSettings { rel_tol: 2.0, ..ok }),
            "rel_tol",
        ),
        (
            with(DormandPrinceSettings {
                rel_tol: f64::NAN,
                ..ok
            }),
            "rel_tol",
        ),
        (
            with(DormandPrinceSettings { abs_tol: 0.0, ..ok }),
            "abs_tol",
        ),
        (
            with(DormandPrinceSettings {
                abs_tol: f64::INFINITY,
                ..ok
            }),
            "abs_tol",
        ),
        (
            with(DormandPrinceSettings {
                max_step: Some(0.0),
                ..ok
            }),
            "max_step",
        ),
        (
            with(DormandPrinceSettings {
                max_step: Some(f64::NAN),
                ..ok
            }),
            "max_step",
        ),
        (
            with(DormandPrinceSettings { max_steps: 0, ..ok }),
            "max_steps",
        ),
        (
            with(DormandPrinceSettings {
                max_steps: 2_000_000_000,
                ..ok
            }),
            "max_steps",
        ),
    ];
    for (settings, field) in cases {
        assert_eq!(rejected_field(&settings), field, "{settings:?}");
    }
    // The RK4 rules still apply to the (unused) step.
    assert_eq!(
        rejected_field(&SimulationSettings {
            step: 0.0,
            ..with(ok)
        }),
        "step"
    );
    // RK4 ignores the tolerances' domain: they are not part of its settings at all, and a
    // control period stays valid there.
    assert!(
        SimulationSettings {
            control_period: Some(0.001),
            ..SimulationSettings::paper_circle()
        }
        .validate()
        .is_ok()
    );
    // The generic driver names a bad end time.
    assert!(matches!(
        dopri5_integrate(|_t, y: &f64| -y, 1.0, 1.0, 1.0, &ok),
        Err(SimError::InvalidSetting { name: "t_end", .. })
    ));
}

#[test]
fn a_discrete_design_is_refused_under_continuous_control() {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let settings = HybridLqrSettings {
        design: LqrDesign::Discrete { period: 0.002 },
        ..HybridLqrSettings::paper()
    };
    let mut discrete = HybridLqr::design(&robot, &settings).expect("designs");
    assert_eq!(discrete.design_sample_period(), Some(0.002));
    assert_eq!(paper_controller(&robot).design_sample_period(), None);
    let result = mecanum_sim::simulate(
        &robot,
        &mut discrete,
        &circle,
        from_rest(&circle),
        &dp_settings(DormandPrinceSettings::ode45()),
        Recording::MetricsOnly,
    );
    match result {
        Err(SimError::InvalidSetting { name, value, .. }) => {
            assert_eq!((name, value), ("design.period", 0.002));
        }
        other => panic!("expected InvalidSetting, got {other:?}"),
    }
    // The same controller runs under RK4 with its sample period.
    let rk4 = SimulationSettings {
        control_period: Some(0.002),
        duration: 1.0,
        settling_time: 0.5,
        ..SimulationSettings::paper_circle()
    };
    assert!(
        mecanum_sim::simulate(
            &robot,
            &mut discrete,
            &circle,
            from_rest(&circle),
            &rk4,
            Recording::MetricsOnly
        )
        .is_ok()
    );
    let _ = common::LAP;
}
