//! The `mecanum` command: `lqr`, `simulate`, `tune`, `robustness`, `compare-tuners`, `design`, `kinematics`, `identify` and `excite` (see `docs/interfaces.md`).

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use mecanum_cli::{commands, exit};

/// Modelling, LQR control and ant-colony tuning of four-mecanum-wheeled robots.
#[derive(Debug, Parser)]
#[command(name = "mecanum", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve a Riccati equation (continuous or discrete) from a JSON file of matrices.
    Lqr(commands::lqr::Args),
    /// Simulate a scenario file and write its log and summary.
    Simulate(commands::simulate::Args),
    /// Tune the diagonal Q and R of a scenario's controller by ant colony optimization.
    Tune(commands::tune::Args),
    /// Monte Carlo robustness study of a scenario's controller under perturbed plants.
    Robustness(commands::robustness::Args),
    /// Compare tuners (ACO, ACO_R, random search, and an established method) over many seeds.
    CompareTuners(commands::compare_tuners::Args),
    /// Design a scenario's controller and write its gains (for FixedGainLqr on the robot).
    Design(commands::design::Args),
    /// Wheel speeds of a body twist (both wheel orders), or the twist of four wheel speeds.
    Kinematics(commands::kinematics::Args),
    /// Fit a robot's dynamic parameters to logged runs (wheel angles and torques).
    Identify(commands::identify::Args),
    /// Plan a closed-loop excitation run for identification (a twist program and its scenario).
    Excite(commands::excite::Args),
}

fn main() -> ExitCode {
    // Removes an interrupted command's unfinished output on SIGINT, SIGTERM or SIGHUP (the
    // library never installs a handler of its own).
    mecanum_output::install_signal_handler();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return exit::usage(&e),
    };
    exit::finish(match &cli.command {
        Command::Lqr(args) => commands::lqr::run(args),
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Tune(args) => commands::tune::run(args),
        Command::Robustness(args) => commands::robustness::run(args),
        Command::CompareTuners(args) => commands::compare_tuners::run(args),
        Command::Design(args) => commands::design::run(args),
        Command::Kinematics(args) => commands::kinematics::run(args),
        Command::Identify(args) => commands::identify::run(args),
        Command::Excite(args) => commands::excite::run(args),
    })
}
