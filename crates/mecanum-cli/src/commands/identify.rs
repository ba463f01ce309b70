//! `mecanum identify LOG.csv [LOG.csv ...] --robot ROBOT.toml --out DIR [--fix KEY=VALUE ...]`:
//! fits the robot's dynamic parameters to logged runs (`mecanum::identify`) and writes
//! `DIR/robot.toml`, `DIR/identify.json`, `DIR/study.toml` and `DIR/fit.svg` as one output set.
//!
//! Bad input exits 2: an unreadable or malformed log (naming the file, the line and the
//! column), a robot file without the measured parameters, an unknown `--fix` key, a model that
//! cannot be identified. Data that cannot separate a parameter exit 1, naming the parameter and
//! the excitation that would separate it.

use std::path::PathBuf;

use mecanum::identify::report::{identify_json, robot_toml, study_toml};
use mecanum::identify::{Fixes, IdentificationLog, figure::fit_svg, identify};
use mecanum::scenario::robot_file::{RobotKeys, read_robot};
use mecanum::source_text::is_stdin;
use mecanum_output::{OutputSet, SetOptions};

use crate::CliError;

/// Arguments of `mecanum identify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The logs (CSV with a header: t, phi_1..phi_4, tau_1..tau_4, optional gyro_z; any
    /// column order; `mecanum simulate`'s log.csv is one).
    #[arg(value_name = "LOG.csv", required = true)]
    pub logs: Vec<PathBuf>,
    /// The robot file: a scenario file whose [robot] gives wheel_radius, half_length,
    /// half_width and wheel_mass (the dynamic parameters may be left out).
    #[arg(long, value_name = "ROBOT.toml")]
    pub robot: PathBuf,
    /// Directory for robot.toml, identify.json, study.toml and fit.svg.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Hold a known parameter: platform_mass, platform_inertia, wheel_inertia,
    /// friction_coefficient (one number) or mass_center_offset (H1,H2). Repeatable.
    #[arg(long = "fix", value_name = "KEY=VALUE")]
    pub fix: Vec<String>,
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
}

/// Runs `mecanum identify`.
///
/// # Errors
/// [`CliError::Input`] for bad logs, robot files, `--fix` arguments or an unusable `--out`;
/// [`CliError::Runtime`] when the data are too weak or the outputs cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    let fixes = Fixes::parse(&args.fix)?;
    let (given, robot_source) = read_robot(&args.robot, RobotKeys::Measurable)?;
    let logs = args
        .logs
        .iter()
        .map(|path| IdentificationLog::from_csv_path(path))
        .collect::<Result<Vec<_>, _>>()?;
    // No output may replace an input: the logs and the robot file.
    let inputs = args
        .logs
        .iter()
        .chain(std::iter::once(&args.robot))
        .filter(|path| !is_stdin(path))
        .cloned()
        .collect();
    let options = SetOptions {
        force: args.force,
        inputs,
    };
    let mut files = OutputSet::begin(&args.out, "identify", &options)?;
    let started = std::time::Instant::now();
    let result = identify(&logs, &given, &fixes)?;
    let elapsed = started.elapsed();
    let sources: Vec<String> = logs.iter().map(|l| l.source().to_owned()).collect();
    files.write("robot.toml", robot_toml(&result, &sources).as_bytes())?;
    let json = identify_json(&result).map_err(CliError::runtime)?;
    files.write("identify.json", json.as_bytes())?;
    files.write("study.toml", study_toml(&result).as_bytes())?;
    let svg = fit_svg(&result).map_err(|e| CliError::runtime(format!("fit.svg: {e}")))?;
    files.write("fit.svg", svg.as_bytes())?;
    let written = files.commit()?;
    crate::outln!(
        "identify: {} log(s), {} smoothed samples, robot {robot_source}; condition number {:.1}, R² {:.5}",
        logs.len(),
        result.fit.rows / 3,
        result.fit.condition_number,
        result.fit.r_squared
    )?;
    let u = &result.user;
    for (name, index, unit) in [
        ("platform_mass", 0, "kg"),
        ("platform_inertia", 1, "kg m²"),
        ("wheel_inertia", 2, "kg m²"),
        ("mass_center_offset[0]", 3, "m"),
        ("mass_center_offset[1]", 4, "m"),
        ("friction_coefficient", 5, ""),
    ] {
        crate::outln!(
            "  {name:<22} {:>12.5e} {unit:<6} 95 % [{:.5e}, {:.5e}]",
            u[index].value,
            u[index].ci95[0],
            u[index].ci95[1]
        )?;
    }
    for slip in result.slip.iter().filter(|s| s.slipped()) {
        crate::outln!(
            "  warning: {}: wheel slip (null-space ranges {:?} s; gyro ranges {:?} s)",
            slip.source,
            slip.null_space,
            slip.gyro.as_deref().unwrap_or(&[])
        )?;
    }
    eprintln!("identify: fitted in {:.1} ms", elapsed.as_secs_f64() * 1e3);
    crate::outln!("wrote {} files in {}", written.len(), args.out.display())?;
    Ok(())
}
