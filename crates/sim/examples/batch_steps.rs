//! The closed loop of the `batch` bench once, for an instruction count: `batch_steps scalar N`
//! or `batch_steps batched N` simulates the 32 robots of the bench N times over 5 s; `N = 0`
//! measures the setup alone, so that (count(N) − count(0)) / (N · 32 · 5 000) is the cost of a
//! robot-step.
//!
//! `valgrind --tool=callgrind target/release/examples/batch_steps batched 1`

use mecanum_model::{Robot, RobotParams};
use mecanum_sim::{
    BatchLane, HybridLqr, HybridLqrSettings, PlantState, Recording, SimulationSettings, simulate,
    simulate_batch,
};
use mecanum_trajectories::{Circle, Trajectory};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let batched = args.get(1).is_some_and(|mode| mode == "batched");
    let repeats: usize = args.get(2).map_or(Ok(1), |n| n.parse())?;
    let robots = (0..32)
        .map(|i| {
            let scale = 0.8 + 0.4 * f64::from(i) / 31.0;
            Robot::new(RobotParams {
                platform_mass: RobotParams::paper().platform_mass * scale,
                ..RobotParams::paper()
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let circle = Circle::paper();
    let settings = SimulationSettings {
        duration: 5.0,
        ..SimulationSettings::paper_circle()
    };
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    let design = HybridLqr::design(&Robot::paper(), &HybridLqrSettings::paper())?;
    let mut controllers = vec![design; robots.len()];
    let mut sum = 0.0;
    for _ in 0..repeats {
        if batched {
            let mut lanes: Vec<BatchLane<'_>> = robots
                .iter()
                .zip(&mut controllers)
                .map(|(plant, controller)| BatchLane {
                    plant,
                    controller,
                    initial: start,
                })
                .collect();
            for result in simulate_batch(&mut lanes, &circle, &settings) {
                sum += result?.metrics.objective;
            }
        } else {
            for (robot, controller) in robots.iter().zip(&mut controllers) {
                let out = simulate(
                    robot,
                    controller,
                    &circle,
                    start,
                    &settings,
                    Recording::MetricsOnly,
                )?;
                sum += out.metrics.objective;
            }
        }
    }
    println!("{sum:e}");
    Ok(())
}
