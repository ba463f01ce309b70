//! `mecanum design SCENARIO.toml --out gains.json`: designs the scenario's hybrid LQR
//! controller and writes everything its control step needs (K, V, K_p, the feed-forward flag,
//! the design model, the sample period, wheel order and units) as one JSON file, for
//! [`mecanum_sim::FixedGainLqr::from_gains`] on the robot (see `docs/embedding.md`).
//!
//! A scenario that cannot be read, is not a `hybrid-lqr` scenario or cannot be designed exits
//! with status 2, and so does an unusable `--out` (a directory, or under a file); an output
//! that cannot be written exits with status 1. The file is one output set ([`OutputSet`]):
//! its directory is locked before the design, the file is written into a staging directory
//! and put in place by a rename, with a manifest of its own.

use std::path::PathBuf;

use super::output_options::set_options;
use crate::CliError;
use mecanum::design::{GainsFile, design_gains};
use mecanum::scenario::robot_file::read_scenario_or_robot;
use mecanum_output::OutputSet;

/// Arguments of `mecanum design`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scenario file (TOML; its controller must be `hybrid-lqr`); `-` reads it from
    /// standard input.
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: PathBuf,
    /// The gains file to write (JSON; replaced if it exists).
    #[arg(long, value_name = "GAINS.json")]
    pub out: PathBuf,
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
}

/// Runs `mecanum design`.
///
/// # Errors
/// Those of [`design_gains`] (bad input, or a failure at run time for what the design
/// reports as one); [`CliError::Input`] for an unusable `--out`; [`CliError::Runtime`]
/// when another run holds the lock of its directory or the file cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    // A robot-only file (no `[trajectory]`, e.g. `mecanum identify`'s robot.toml) is designed
    // as well: the design needs no motion.
    let scenario = read_scenario_or_robot(&args.scenario)?;
    // Refuse an unusable or busy output location before the design, not after.
    let options = set_options(args.force, &[(&args.scenario, &scenario)], &[]);
    let (mut files, name) = OutputSet::begin_file(&args.out, "design", &options)?;
    let gains = design_gains(&scenario)?;
    let text = GainsFile::new(gains, scenario.source(), scenario.name())
        .to_json()
        .map_err(|e| CliError::runtime(format!("cannot encode the gains: {e}")))?;
    files.write(&name, text.as_bytes())?;
    files.commit()?;
    let diagonal: Vec<String> = (0..4).map(|i| format!("{:.6}", gains.k[i][i])).collect();
    crate::outln!(
        "scenario {} ({}): K diagonal [{}] N m s/rad, feed-forward {}, {} design",
        scenario.name(),
        scenario.source(),
        diagonal.join(", "),
        if gains.feedforward { "on" } else { "off" },
        match gains.sample_period {
            None => "continuous".to_owned(),
            Some(t) => format!("discrete (T = {t} s)"),
        }
    )?;
    crate::outln!("wrote {}", args.out.display())?;
    Ok(())
}
