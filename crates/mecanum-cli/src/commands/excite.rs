//! `mecanum excite ROBOT.toml --out DIR [--duration S] [--space X,Y]`: plans a closed-loop
//! excitation run for identification (`mecanum::excite`) and writes `DIR/excitation.csv` (a
//! `kind = "twist"` trajectory) and `DIR/excitation.toml` (a scenario that follows it).
//!
//! The robot file must give a whole robot (a preset or every parameter: the nominal values,
//! guesses where unknown) for the closed-loop check; its `[actuator]` limits bound the program.
//! Bad input exits 2; a check run that cannot be brought inside the limits exits 1.

use std::path::PathBuf;

use mecanum::excite::plan::{DEFAULT_DURATION, ExciteError, plan};
use mecanum::scenario::robot_file::read_robot_and_actuator;
use mecanum::source_text::is_stdin;
use mecanum_output::{OutputSet, SetOptions};

use crate::CliError;

/// Arguments of `mecanum excite`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot file (a scenario file; its [robot] must be complete, its [actuator] is used).
    #[arg(value_name = "ROBOT.toml")]
    pub robot: PathBuf,
    /// Directory for excitation.csv and excitation.toml.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Length of the program, s (5 to 3600).
    #[arg(long, value_name = "S", default_value_t = DEFAULT_DURATION)]
    pub duration: f64,
    /// The floor area, m × m; the robot starts at its centre.
    #[arg(long, value_name = "X,Y", default_value = "3,3", value_parser = parse_space)]
    pub space: [f64; 2],
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
}

fn parse_space(text: &str) -> Result<[f64; 2], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("{text:?}: expected two numbers X,Y (m)"))?;
    match values[..] {
        [x, y] if x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0 => Ok([x, y]),
        _ => Err(format!("{text:?}: expected two lengths X,Y > 0 (m)")),
    }
}

/// Runs `mecanum excite`.
///
/// # Errors
/// [`CliError::Input`] for a bad robot file, options or `--out`; [`CliError::Runtime`] when
/// the check run fails or the files cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (robot, actuator, source) = read_robot_and_actuator(&args.robot)?;
    let options = SetOptions {
        force: args.force,
        inputs: if is_stdin(&args.robot) {
            Vec::new()
        } else {
            vec![args.robot.clone()]
        },
    };
    let mut files = OutputSet::begin(&args.out, "excite", &options)?;
    let planned =
        plan(&robot, actuator.as_ref(), args.space, args.duration).map_err(|e| match e {
            ExciteError::CheckRun(_) => CliError::runtime(e.to_string()),
            _ => CliError::input(e.to_string()),
        })?;
    files.write("excitation.csv", planned.csv.as_bytes())?;
    files.write("excitation.toml", planned.toml.as_bytes())?;
    let written = files.commit()?;
    crate::outln!(
        "excite: robot {source}: {} pulses over {} s inside {} m × {} m (reach {:.2} m); check \
         run on the nominal robot: peak |τ| {:.3} N m, peak |φ̇| {:.2} rad/s, farthest {:.2} m \
         from the start (amplitude {:.3})",
        planned.excitation.pulses().len(),
        args.duration,
        args.space[0],
        args.space[1],
        planned.reach,
        planned.peak_torque,
        planned.peak_wheel_speed,
        planned.farthest,
        planned.amplitude
    )?;
    crate::outln!("wrote {} files in {}", written.len(), args.out.display())?;
    Ok(())
}
