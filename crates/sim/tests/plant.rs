//! The plant alone (equation 11 integrated by RK4): energy conservation without torque and
//! friction, and the power balance with torques and friction.

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use common::{robot, settings, standstill};
use mecanum_model::{ModelVariant, Robot};
use mecanum_sim::{OdeState, OpenLoop, PlantState, Recording, rk4_step, simulate};
use nalgebra::{Vector3, Vector4};

/// A spinning, moving initial state: 0.58 m/s and 2 rad/s, so that every term of M(θ) and
/// C(θ, θ̇) is exercised (θ sweeps about 20 rad, three turns, in 10 s).
fn spinning() -> PlantState {
    PlantState::new(Vector3::new(0.0, 0.0, 0.3), Vector3::new(0.5, -0.3, 2.0))
}

/// max over the run of |T(t) − T(0)| / T(0) with zero torque.
fn max_relative_energy_drift(plant: &Robot, duration: f64, step: f64) -> f64 {
    let out = simulate(
        plant,
        &mut OpenLoop::zero(),
        &standstill(),
        spinning(),
        &settings(duration, step),
        Recording::FullLog,
    )
    .unwrap();
    let initial = plant.kinetic_energy(&spinning().q, &spinning().q_dot);
    out.log
        .iter()
        .map(|row| {
            ((plant.kinetic_energy(&row.state.q, &row.state.q_dot) - initial) / initial).abs()
        })
        .fold(0.0, f64::max)
}

/// The nonholonomic model conserves T = ½ q̇ᵀ M q̇ exactly when τ = 0 and μ = 0 (Ṁ − 2C is
/// skew-symmetric and the gyroscopic term is workless), so any drift is the integrator's.
/// Measured: 3.8e-10 at h = 10 ms and 1.6e-14 at 1 ms over 10 s (accumulated round-off over
/// 10 000 steps). The bound 1e-11 is a required 1e-9 tightened, far above the measurement.
#[test]
fn nonholonomic_model_conserves_energy() {
    let plant = robot(ModelVariant::Nonholonomic, 0.0);
    let drift = max_relative_energy_drift(&plant, 10.0, 1e-3);
    println!("nonholonomic: relative energy drift over 10 s at 1 ms: {drift:e}");
    assert!(drift < 1e-11, "{drift}");
}

/// The drift that remains at large steps is RK4's truncation error, which falls at least as
/// fast as h⁴. On the nonholonomic plant (whose gyroscopic term couples the translation to the
/// spin) the measured ratios per halving are 28.6 (40 → 20 ms), 26.4, 23.7, 20.7 (5 → 2.5 ms):
/// a fifth-order term still dominates at these steps and the ratio falls towards RK4's 16 as h
/// shrinks, until round-off (≈ 1e-14) takes over below ~1 ms. Accepted: every ratio between
/// 14 (fourth order, as for the integrator's own convergence tests) and 34 (fifth order plus
/// margin), and falling.
#[test]
fn energy_error_is_at_least_fourth_order() {
    let plant = robot(ModelVariant::Nonholonomic, 0.0);
    let drifts: Vec<f64> = [0.04, 0.02, 0.01, 0.005]
        .iter()
        .map(|&h| max_relative_energy_drift(&plant, 10.0, h))
        .collect();
    let ratios: Vec<f64> = drifts.windows(2).map(|w| w[0] / w[1]).collect();
    println!("nonholonomic: drifts {drifts:?}, ratios {ratios:?}");
    for pair in ratios.windows(2) {
        assert!(pair[1] < pair[0], "ratios {ratios:?} do not fall");
    }
    for ratio in &ratios {
        assert!((14.0..34.0).contains(ratio), "ratios {ratios:?}");
    }
}

/// The as-printed M and C (equations 13–17) are not an energy-consistent pair: with no torque
/// and no friction the "kinetic energy" ½ q̇ᵀ M q̇ changes by several per cent (measured 7.8 %
/// over 10 s), the same at 1 ms and 10 ms — a property of the equations, not of the step.
#[test]
fn as_printed_model_does_not_conserve_energy() {
    let plant = robot(ModelVariant::AsPrinted, 0.0);
    let fine = max_relative_energy_drift(&plant, 10.0, 1e-3);
    let coarse = max_relative_energy_drift(&plant, 10.0, 1e-2);
    println!("as printed: drift over 10 s: {fine:e} at 1 ms, {coarse:e} at 10 ms");
    assert!(fine > 1e-3, "{fine}");
    assert!(((fine - coarse) / fine).abs() < 1e-6, "{fine} {coarse}");
    let consistent = max_relative_energy_drift(&robot(ModelVariant::Nonholonomic, 0.0), 10.0, 1e-3);
    assert!(fine > 1e6 * consistent);
}

/// The plant state augmented with the work done on it, W = ∫ (τ − τ_f(φ̇))ᵀ φ̇ dt (the power of
/// the wheel torques minus the friction power), integrated by the same RK4 steps: the generic
/// integrator at work on a 7-dimensional state.
#[derive(Debug, Clone, Copy)]
struct WithWork {
    plant: PlantState,
    work: f64,
}

impl OdeState for WithWork {
    fn add_scaled(&self, rate: &Self, h: f64) -> Self {
        Self {
            plant: self.plant.add_scaled(&rate.plant, h),
            work: self.work + h * rate.work,
        }
    }
}

/// Power balance: with constant torques and friction, T(t) − T(0) = W(t) for the nonholonomic model
/// (the generalized force R Jᵀ τ does power q̇ᵀ Rᵀ Jᵀ τ = φ̇ᵀ τ). Both sides come from the same
/// RK4 trajectory, so they differ by the integrator's error only: measured worst mismatch
/// 2.4e-11 J over 5 s for energies up to 67 J (3.6e-13 relative); bound 1e-10 relative.
#[test]
fn power_balance_with_constant_torques_and_friction() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let tau = Vector4::new(0.3, -0.1, 0.2, 0.05);
    let rate = |_t: f64, y: &WithWork| {
        let wheel_speeds = plant.wheel_speeds_from_global(y.plant.q.z, &y.plant.q_dot);
        let power = (tau - plant.friction_torques(&wheel_speeds)).dot(&wheel_speeds);
        WithWork {
            plant: PlantState::new(
                y.plant.q_dot,
                plant.forward_dynamics(&y.plant.q, &y.plant.q_dot, &tau),
            ),
            work: power,
        }
    };
    let mut y = WithWork {
        plant: spinning(),
        work: 0.0,
    };
    let t0 = plant.kinetic_energy(&y.plant.q, &y.plant.q_dot);
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    let mut energy_scale = t0;
    for k in 0..5000 {
        y = rk4_step(rate, k as f64 * h, &y, h);
        let t = plant.kinetic_energy(&y.plant.q, &y.plant.q_dot);
        energy_scale = energy_scale.max(t);
        worst = worst.max((t - t0 - y.work).abs());
    }
    println!(
        "power balance: worst |ΔT − W| = {worst:e} J, energy scale {energy_scale:e} J, work {:e} J",
        y.work
    );
    // The torques do change the energy (so the test is not vacuous).
    assert!(y.work.abs() > 1e-2 * t0, "{}", y.work);
    assert!(worst < 1e-10 * energy_scale, "{worst}");

    // And simulate() integrates exactly these plant steps: same final state.
    let out = simulate(
        &plant,
        &mut OpenLoop { torques: tau },
        &standstill(),
        spinning(),
        &settings(5.0, h),
        Recording::FullLog,
    )
    .unwrap();
    let last = out.log.last().unwrap().state;
    assert!((last.q - y.plant.q).norm() < 1e-12 && (last.q_dot - y.plant.q_dot).norm() < 1e-12);
}
