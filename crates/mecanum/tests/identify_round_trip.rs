//! The identification round trip: 50 seeded robots from the realistic ranges drive the
//! excitation program closed loop on two plants (the model crate's forward dynamics, and an
//! independent global-frame form with its own integrator); the fit of each log must meet the
//! accuracy targets on the base parameters, and the 95 % intervals of the user-facing
//! parameters must cover the truth in at least 90 % of the robots.

mod identify_support;

use identify_support::{Plant, logged_run, program, random_robot};
use mecanum::identify::regressor::base_parameters;
use mecanum::identify::{Fixes, identify};
use mecanum_model::Robot;

const ROBOTS: u64 = 50;

/// The targets: m_p 3 %, m 2 %, I_C 5 %, (h1, h2) 5 mm, μ 15 %.
fn check(plant: Plant, assert_coverage: bool) {
    let excitation = program(20.0);
    let mut worst = [0.0f64; 6];
    let mut covered = [0usize; 5];
    let mut covered_ols = [0usize; 5];
    let mut failures = Vec::new();
    for seed in 0..ROBOTS {
        let truth = random_robot(seed);
        let log = logged_run(&truth, plant, &excitation, seed);
        let result =
            identify(&[log], &truth, &Fixes::none()).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let beta = base_parameters(&Robot::new(truth).expect("valid"));
        let relative = |i: usize| (result.base[i].value - beta[i]).abs() / beta[i].abs();
        let h = [
            (result.user[3].value - truth.mass_center_offset[0]).abs(),
            (result.user[4].value - truth.mass_center_offset[1]).abs(),
        ];
        let errors = [
            relative(1),
            relative(0),
            relative(4),
            h[0],
            h[1],
            (result.user[5].value - truth.friction_coefficient).abs() / truth.friction_coefficient,
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
        let limits = [0.03, 0.02, 0.05, 0.005, 0.005, 0.15];
        if errors.iter().zip(limits).any(|(e, l)| *e > l) {
            failures.push(format!("seed {seed}: {errors:?}"));
        }
        let values = [
            truth.platform_mass,
            truth.platform_inertia,
            truth.wheel_inertia,
            truth.mass_center_offset[0],
            truth.mass_center_offset[1],
            truth.friction_coefficient,
        ];
        let inside = |i: usize| {
            let [lo, hi] = result.user[i].ci95;
            lo <= values[i] && values[i] <= hi
        };
        let inside_ols = |i: usize| {
            let user_ols = result.user_ols_std_error(i);
            (result.user[i].value - values[i]).abs() <= 1.96 * user_ols
        };
        for (k, parts) in [vec![0], vec![1], vec![2], vec![3, 4], vec![5]]
            .iter()
            .enumerate()
        {
            covered[k] += usize::from(parts.iter().all(|&i| inside(i)));
            covered_ols[k] += usize::from(parts.iter().all(|&i| inside_ols(i)));
        }
    }
    let names = [
        "platform_mass",
        "platform_inertia",
        "wheel_inertia",
        "mass_center_offset",
        "friction_coefficient",
    ];
    eprintln!(
        "{plant:?}: worst |error| over {ROBOTS} robots: m_p {:.2} %, m {:.2} %, I_C {:.2} %, \
         h1 {:.2} mm, h2 {:.2} mm, μ {:.1} %",
        100.0 * worst[0],
        100.0 * worst[1],
        100.0 * worst[2],
        1e3 * worst[3],
        1e3 * worst[4],
        100.0 * worst[5]
    );
    for k in 0..5 {
        eprintln!(
            "{plant:?}: {} covered by the 95 % interval in {} of {ROBOTS} (textbook OLS: {})",
            names[k], covered[k], covered_ols[k]
        );
    }
    assert!(
        failures.is_empty(),
        "targets missed:\n{}",
        failures.join("\n")
    );
    for k in (0..5).filter(|_| assert_coverage) {
        assert!(
            covered[k] as f64 >= 0.9 * ROBOTS as f64,
            "{}: coverage {} of {ROBOTS}",
            names[k],
            covered[k]
        );
    }
}

#[test]
fn fifty_robots_on_the_model_plant_are_identified_within_the_targets() {
    check(Plant::Model, false);
}

#[test]
fn fifty_robots_on_an_independent_plant_are_identified_within_the_targets() {
    check(Plant::Independent, false);
}

/// The coverage requirement, on both plants: each user-facing parameter's 95 % interval (for
/// the offset, both components' intervals at once) covers the truth in at least 45 of the 50
/// robots.
#[test]
fn the_intervals_cover_the_truth_in_ninety_percent_of_the_robots() {
    check(Plant::Model, true);
    check(Plant::Independent, true);
}
