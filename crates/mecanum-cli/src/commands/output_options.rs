//! What the commands that write an output set tell it ([`SetOptions`]): `--force`, and their
//! input files, which no set may replace or remove (`docs/interfaces.md`, "Outputs").

use std::path::{Path, PathBuf};

use mecanum::scenario::{Scenario, TrajectorySpec};
use mecanum::source_text::is_stdin;
use mecanum_output::SetOptions;

/// The set options of a command: `force`, the scenario files named on the command line with
/// the trajectory files they read, and `others` (a study file). Standard input is no file.
pub fn set_options(force: bool, scenarios: &[(&Path, &Scenario)], others: &[&Path]) -> SetOptions {
    let mut inputs: Vec<PathBuf> = Vec::new();
    for (path, scenario) in scenarios {
        if !is_stdin(path) {
            inputs.push(path.to_path_buf());
        }
        match scenario.trajectory() {
            TrajectorySpec::Waypoints { file, .. } | TrajectorySpec::Twist { file, .. } => {
                inputs.push(file.clone());
            }
            _ => {}
        }
    }
    inputs.extend(
        others
            .iter()
            .filter(|path| !is_stdin(path))
            .map(|path| path.to_path_buf()),
    );
    SetOptions { force, inputs }
}

/// [`set_options`] of a command given several scenario files (`paths`, in the order they were
/// read into `scenarios`) and no other input.
pub fn set_options_for_scenarios(
    force: bool,
    paths: &[PathBuf],
    scenarios: &[Scenario],
) -> SetOptions {
    let inputs: Vec<(&Path, &Scenario)> =
        paths.iter().map(PathBuf::as_path).zip(scenarios).collect();
    set_options(force, &inputs, &[])
}
