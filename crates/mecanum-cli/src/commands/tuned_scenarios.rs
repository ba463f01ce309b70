//! `mecanum tune --write-scenarios DIR`: the tuned scenario files, `DIR/<name>.toml`, written
//! through an output set: the `--out` set when DIR is `--out`, otherwise a set of their own
//! (command `tune-scenarios`), begun before the search and committed after `--out`'s.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mecanum::scenario::Scenario;
use mecanum::tuning::tuned_scenario::{TunedWeights, tuned_scenario_text};
use mecanum_output::{OutputSet, RESERVED_PREFIX, SetOptions};

use crate::CliError;

/// The tuned scenarios' output: their own set, or `None` when they go into `--out`'s.
#[derive(Debug)]
pub struct ScenarioFiles {
    own: Option<OutputSet>,
}

impl ScenarioFiles {
    /// Checks that every scenario's name makes a file name and that no two are the same, and
    /// begins DIR's set unless DIR is `out` (whose set is already begun, so `out` exists).
    ///
    /// # Errors
    /// [`CliError::Input`] naming the scenario file for a name that cannot be a file name or
    /// is another scenario's; an unusable or busy DIR as for `--out`.
    pub fn begin(
        dir: &Path,
        out: &Path,
        scenarios: &[Scenario],
        options: &SetOptions,
    ) -> Result<Self, CliError> {
        let mut names: BTreeMap<&str, &str> = BTreeMap::new();
        for scenario in scenarios {
            check_file_name(scenario)?;
            if let Some(first) = names.insert(scenario.name(), scenario.source()) {
                return Err(CliError::input(format!(
                    "--write-scenarios: {first} and {} are both named \"{}\": expected \
                     scenarios with different names (the key `name`), one file each",
                    scenario.source(),
                    scenario.name()
                )));
            }
        }
        let own = if same_directory(dir, out) {
            None
        } else {
            Some(OutputSet::begin(dir, "tune-scenarios", options)?)
        };
        Ok(Self { own })
    }

    /// Writes `<name>.toml` for each scenario: its text with `weights` filled in. Returns the
    /// paths the files get at the commit.
    ///
    /// # Errors
    /// [`CliError::Runtime`] when a tuned text cannot be made or a file cannot be staged.
    pub fn write(
        &mut self,
        out_files: &mut OutputSet,
        scenarios: &[Scenario],
        texts: &[String],
        weights: &TunedWeights,
    ) -> Result<Vec<PathBuf>, CliError> {
        let set = self.own.as_mut().unwrap_or(out_files);
        let mut paths = Vec::with_capacity(scenarios.len());
        for (scenario, text) in scenarios.iter().zip(texts) {
            let tuned = tuned_scenario_text(text, scenario.source(), scenario, weights)
                .map_err(|e| CliError::runtime(e.to_string()))?;
            let name = format!("{}.toml", scenario.name());
            paths.push(set.path(&name));
            set.write(&name, tuned.as_bytes())?;
        }
        Ok(paths)
    }

    /// Commits DIR's own set (nothing to do when the files went into `--out`'s).
    ///
    /// # Errors
    /// As [`OutputSet::commit`].
    pub fn commit(self) -> Result<(), CliError> {
        if let Some(set) = self.own {
            set.commit()?;
        }
        Ok(())
    }
}

/// A scenario name becomes `<name>.toml`: a plain name, not hidden, not the output machinery's.
fn check_file_name(scenario: &Scenario) -> Result<(), CliError> {
    let name = scenario.name();
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && !name.starts_with(RESERVED_PREFIX)
        && !name
            .chars()
            .any(|c| c == '/' || c == '\\' || c.is_control());
    if plain {
        return Ok(());
    }
    Err(CliError::input(format!(
        "--write-scenarios: {}: key `name` = {name:?}: expected a name that makes a file name \
         (no '/', '\\' or control characters, not starting with '.')",
        scenario.source()
    )))
}

/// Whether `dir` is the directory `out` (which exists): compared as canonical paths.
fn same_directory(dir: &Path, out: &Path) -> bool {
    match (dir.canonicalize(), out.canonicalize()) {
        (Ok(dir), Ok(out)) => dir == out,
        _ => false,
    }
}
