//! Relative drift of the kinetic energy of the plant alone, with no torque and no friction
//! (τ = 0, μ = 0), for both model variants, integrated by RK4 at 1 ms and 10 ms over 20 s from a
//! spinning, moving state. Prints the rows of the table in `docs/model.md` ("Energy drift").
//!
//! ```sh
//! cargo run --release -p mecanum-sim --example energy_drift
//! cargo run --release -p mecanum-sim --example energy_drift -- --check docs/model.md
//! ```
//!
//! With `--check FILE` it verifies instead that FILE contains every row as printed (exit
//! status 1 if not), so that the table in the docs stays the output of this program.

use std::error::Error;

use mecanum_model::{ModelVariant, Robot, RobotParams};
use mecanum_sim::{OpenLoop, PlantState, Recording, SimulationSettings, simulate};
use mecanum_trajectories::{Heading, Line};
use nalgebra::Vector3;

const DURATION: f64 = 20.0;
const STEPS: [f64; 2] = [1e-3, 1e-2];

/// 0.58 m/s and 2 rad/s: every term of M(θ) and C(θ, θ̇) is exercised.
fn initial() -> PlantState {
    PlantState::new(Vector3::new(0.0, 0.0, 0.3), Vector3::new(0.5, -0.3, 2.0))
}

/// (max over the run, value at the end) of |T(t) − T(0)| / T(0).
fn drift(variant: ModelVariant, step: f64) -> Result<(f64, f64), Box<dyn Error>> {
    let plant = Robot::new(RobotParams {
        variant,
        friction_coefficient: 0.0,
        ..RobotParams::paper()
    })?;
    // The reference only feeds the error metrics, which this program ignores.
    let reference = Line::new([0.0, 0.0], [0.0, 0.0], Heading::Fixed(0.0))?;
    let settings = SimulationSettings {
        duration: DURATION,
        step,
        control_period: None,
        actuator: None,
        settling_time: 0.0,
        integrator: mecanum_sim::Integrator::Rk4,
    };
    let start = initial();
    let out = simulate(
        &plant,
        &mut OpenLoop::zero(),
        &reference,
        start,
        &settings,
        Recording::FullLog,
    )?;
    let t0 = plant.kinetic_energy(&start.q, &start.q_dot);
    let relative = |s: &PlantState| ((plant.kinetic_energy(&s.q, &s.q_dot) - t0) / t0).abs();
    let max = out
        .log
        .iter()
        .map(|r| relative(&r.state))
        .fold(0.0, f64::max);
    let last = out.log.last().map_or(0.0, |r| relative(&r.state));
    Ok((max, last))
}

fn rows() -> Result<Vec<String>, Box<dyn Error>> {
    let mut rows = Vec::new();
    for variant in [ModelVariant::Nonholonomic, ModelVariant::AsPrinted] {
        for step in STEPS {
            let (max, last) = drift(variant, step)?;
            rows.push(format!(
                "| {variant} | {} ms | {DURATION} s | q = (0, 0, 0.3), q̇ = (0.5, −0.3, 2.0) | {max:.2e} (at the end: {last:.2e}) |",
                step * 1e3
            ));
        }
    }
    Ok(rows)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rows = rows()?;
    match args.as_slice() {
        [] => {
            println!(
                "| variant | step | duration | initial state | relative drift (max over the run) |"
            );
            println!("| --- | --- | --- | --- | --- |");
            for row in &rows {
                println!("{row}");
            }
            Ok(())
        }
        [flag, path] if flag == "--check" => {
            let text = std::fs::read_to_string(path)?;
            let missing: Vec<&String> =
                rows.iter().filter(|r| !text.contains(r.as_str())).collect();
            if missing.is_empty() {
                println!("{path}: all {} energy-drift rows match", rows.len());
                Ok(())
            } else {
                for row in &missing {
                    eprintln!("{path}: missing or outdated row: {row}");
                }
                std::process::exit(1);
            }
        }
        _ => Err("usage: energy_drift [--check FILE]".into()),
    }
}
