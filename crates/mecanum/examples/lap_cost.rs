//! Runs a scenario's closed loop `laps` times (metrics only) and prints the RK4 steps per
//! run: a fixed workload for instruction counting, where wall-clock benchmarks are noisy.
//!
//! Run: `cargo run --release --example lap_cost -- fixtures/scenarios/paper-circle-sensors.toml 3`.
//! Under `valgrind --tool=callgrind`, the difference between the instruction counts of two
//! lap counts, divided by the extra steps, is the cost of one step without the setup.

use std::process::ExitCode;

use mecanum::scenario::Scenario;
use mecanum_model::Robot;
use mecanum_sim::Recording;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(path), Some(laps)) = (args.first(), args.get(1)) else {
        eprintln!("usage: lap_cost <scenario.toml> <laps>");
        return ExitCode::from(2);
    };
    let Ok(laps) = laps.parse::<u32>() else {
        eprintln!("lap_cost: laps must be a whole number, got {laps:?}");
        return ExitCode::from(2);
    };
    let scenario = match Scenario::from_toml_path(std::path::Path::new(path)) {
        Ok(scenario) => scenario,
        Err(error) => {
            eprintln!("lap_cost: {error}");
            return ExitCode::from(2);
        }
    };
    let plant = match Robot::new(*scenario.robot()) {
        Ok(plant) => plant,
        Err(error) => {
            eprintln!("lap_cost: {path}: {error}");
            return ExitCode::from(2);
        }
    };
    let mut controller = match scenario.controller_for_run() {
        Ok(controller) => controller,
        Err(error) => {
            eprintln!("lap_cost: {path}: {error}");
            return ExitCode::from(2);
        }
    };
    let mut steps = 0;
    let mut objective = 0.0;
    for _ in 0..laps {
        match scenario.simulate(&plant, controller.as_controller(), Recording::MetricsOnly) {
            Ok(run) => {
                steps = run.metrics.steps;
                objective = run.metrics.objective;
            }
            Err(error) => {
                eprintln!("lap_cost: {path}: {error}");
                return ExitCode::from(1);
            }
        }
    }
    println!("steps per lap {steps}, objective {objective:e}");
    ExitCode::SUCCESS
}
