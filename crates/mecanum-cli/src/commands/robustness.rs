//! `mecanum robustness SCENARIO.toml [--study STUDY.toml] [--runs N] [--seed S]
//! [--sampled-data] --out DIR`: the Monte Carlo robustness study of a scenario's controller
//! (see `docs/robustness.md`), and optionally the sampled-data comparison of the continuous and
//! the discrete LQR design.
//!
//! Writes `DIR/robustness.json`, `DIR/robustness.md`, `DIR/envelope.csv`,
//! `DIR/envelope-<configuration>.svg` and `DIR/boxplot-<metric>.svg` (with `--sampled-data`
//! also `DIR/sampled_data.json` and `DIR/sampled_data.md`); prints a summary line and the
//! table on stdout and the run count and elapsed time on stderr, with a progress bar when
//! stderr is a terminal. The files depend only on the inputs and the seed, never on the thread
//! count or the timing.
//!
//! What the study changes relative to the scenario: its `[simulation]` overrides (`duration`,
//! `settling_time`, `control_period`; the built-in study sets `control_period = 0.01`, a 10 ms
//! loop, where the paper's scenarios sample every 1 ms step), and per configuration the
//! plant, noise, delay and torque limit. Every run, the `nominal` configuration included, uses
//! the overridden settings, so its objective differs from `mecanum simulate`'s on the same file
//! whenever the study overrides something; the summary line names each overridden setting with
//! the scenario's value and the study's (`simulation.control_period every step (0.001 s) →
//! 0.01 s`), or says that none changed.
//!
//! A malformed scenario or study exits with status 2; nothing is written before every run has
//! finished, and then the files replace the previous run's set together ([`OutputSet`]).

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::output_options::set_options;
use crate::CliError;
use crate::progress::progress_bar;
use mecanum::robustness::{
    Study, StudyError, run_study, sampled_data_comparison, sampled_data_files, study_files,
};
use mecanum::scenario::Scenario;
use mecanum_output::{MAX_FILE_NAME_BYTES, OutputSet};

/// Arguments of `mecanum robustness`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scenario file whose controller is studied (TOML; its controller must be hybrid-lqr);
    /// `-` reads it from standard input.
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: PathBuf,
    /// The study file (TOML, see docs/robustness.md); default: the built-in study,
    /// fixtures/robustness/default.toml; `-` reads it from standard input.
    #[arg(long, value_name = "STUDY.toml")]
    pub study: Option<PathBuf>,
    /// Runs per configuration, replacing the study's `runs`.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub runs: Option<u64>,
    /// Seed of the random streams, replacing the study's `seed`.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Also compare the continuous and the discrete LQR design at the study's sample periods
    /// (writes sampled_data.json and sampled_data.md).
    #[arg(long)]
    pub sampled_data: bool,
    /// Directory for the output files (created if missing; existing files replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
}

/// Runs `mecanum robustness`.
///
/// # Errors
/// [`CliError::Input`] for a scenario or study that cannot be read or validated, or that do
/// not fit together; [`CliError::Runtime`] for an unwritable output directory or a figure that
/// cannot be drawn.
pub fn run(args: &Args) -> Result<(), CliError> {
    let scenario = Scenario::from_toml_path(&args.scenario)?;
    let mut study = match &args.study {
        Some(path) => Study::from_toml_path(path)?,
        None => Study::builtin()?,
    };
    if let Some(runs) = args.runs {
        // clap restricts it to 1 ..= 1e6.
        study.runs = usize::try_from(runs).map_err(|_| CliError::input("--runs is too large"))?;
    }
    if let Some(seed) = args.seed {
        study.seed = seed;
    }

    check_file_names(&study, args)?;
    check_total_runs(&study)?;
    if args.sampled_data {
        check_sampled_data_periods(&scenario, &study)?;
    }
    // Refuse an unusable or busy output directory before the study, not after.
    let study_file: Vec<&Path> = args.study.iter().map(PathBuf::as_path).collect();
    let options = set_options(args.force, &[(&args.scenario, &scenario)], &study_file);
    let mut out = OutputSet::begin(&args.out, "robustness", &options)?;

    let total = study.total_runs() as u64;
    let bar = progress_bar(total, "runs", None);
    let started = Instant::now();
    let result = run_study(&scenario, &study, &|| bar.inc(1))?;
    let elapsed = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let threads = rayon::current_num_threads();
    eprintln!(
        "robustness: {total} closed-loop runs ({} configurations × {}) in {elapsed:.2} s on {threads} thread{}",
        study.configurations.len(),
        study.runs,
        if threads == 1 { "" } else { "s" }
    );

    let sampled = if args.sampled_data {
        let started = Instant::now();
        let comparison = sampled_data_comparison(&scenario, &study.sampled_data_periods)?;
        eprintln!(
            "sampled data: {} closed-loop runs ({} periods × 2 designs) in {:.2} s",
            2 * comparison.rows.len(),
            comparison.rows.len(),
            started.elapsed().as_secs_f64()
        );
        Some(comparison)
    } else {
        None
    };

    // Everything is computed (and every figure drawn) before the first file is written.
    let mut files = study_files(&result)?;
    if let Some(comparison) = &sampled {
        files.extend(sampled_data_files(comparison)?);
    }
    // One set: the previous run's files (stale envelope-*.svg, sampled_data.* included) are
    // replaced as a whole.
    for file in &files {
        out.write(&file.name, file.contents.as_bytes())?;
    }
    out.commit()?;
    crate::outln!("{}", summary_line(&scenario, &study, args.study.is_none()))?;
    for name in ["robustness.md", "sampled_data.md"] {
        if let Some(file) = files.iter().find(|f| f.name == name) {
            crate::outln!("{}", file.contents)?;
        }
    }
    crate::outln!("wrote {} files to {}", files.len(), args.out.display())?;
    Ok(())
}

/// The first line on standard output: which study ran on which scenario, and every
/// `[simulation]` setting the study changed relative to the scenario. A study's runs (its
/// nominal configuration included) then differ from `mecanum simulate` on the same file, and the
/// line says why before the table shows it.
fn summary_line(scenario: &Scenario, study: &Study, builtin: bool) -> String {
    let sim = &scenario.simulation();
    let overrides = &study.simulation;
    let period = |p: Option<f64>| match p {
        Some(p) => format!("{p} s"),
        None => format!("every step ({} s)", sim.step),
    };
    let mut changes = Vec::new();
    if let Some(duration) = overrides.duration.filter(|&d| d != sim.duration) {
        changes.push(format!(
            "simulation.duration {} s → {duration} s",
            sim.duration
        ));
    }
    if let Some(settling) = overrides.settling_time.filter(|&t| t != sim.settling_time) {
        changes.push(format!(
            "simulation.settling_time {} s → {settling} s",
            sim.settling_time
        ));
    }
    if let Some(control) = overrides
        .control_period
        .filter(|&p| Some(p) != sim.control_period)
    {
        changes.push(format!(
            "simulation.control_period {} → {control} s",
            period(sim.control_period)
        ));
    }
    let changed = if changes.is_empty() {
        "the scenario's simulation settings unchanged".to_owned()
    } else {
        format!("changed from the scenario: {}", changes.join(", "))
    };
    let built_in = if builtin { " (built in)" } else { "" };
    format!(
        "robustness: study {}{built_in}: {} configurations × {} runs, seed {}, on {}; {changed}",
        study.source,
        study.configurations.len(),
        study.runs,
        study.seed,
        scenario.source()
    )
}

/// Each configuration names a file `envelope-<name>.svg`: refuse, before any run, a name too
/// long for a file name (bad input naming the key).
fn check_file_names(study: &Study, args: &Args) -> Result<(), CliError> {
    let room = MAX_FILE_NAME_BYTES - "envelope-.svg".len();
    for (i, configuration) in study.configurations.iter().enumerate() {
        let name = &configuration.name;
        if name.len() > room {
            let file = args.study.as_ref().map_or_else(
                || "the built-in study".to_owned(),
                |p| p.display().to_string(),
            );
            return Err(CliError::input(format!(
                "{file}: key `configuration[{i}].name` ({} characters): expected at most {room} \
                 characters (it names the file envelope-<name>.svg, and a file name has at most \
                 {MAX_FILE_NAME_BYTES} bytes)",
                name.len()
            )));
        }
    }
    Ok(())
}

/// Most closed-loop runs of one study, configurations × runs (each run's metrics are kept).
pub const MAX_TOTAL_RUNS: usize = 10_000_000;

/// Refuses a study of more than [`MAX_TOTAL_RUNS`] runs before any is started.
fn check_total_runs(study: &Study) -> Result<(), CliError> {
    let configurations = study.configurations.len();
    match configurations.checked_mul(study.runs) {
        Some(total) if total <= MAX_TOTAL_RUNS => Ok(()),
        _ => Err(CliError::input(format!(
            "--runs {} (or the study's `runs`) × {configurations} configurations: expected at \
             most {MAX_TOTAL_RUNS:e} closed-loop runs in all",
            study.runs
        ))),
    }
}

/// Refuses, before the Monte Carlo runs, a `sampled_data.periods` entry the scenario cannot be
/// sampled at (not a whole multiple of its step), naming the study file's key.
fn check_sampled_data_periods(scenario: &Scenario, study: &Study) -> Result<(), CliError> {
    for (i, &period) in study.sampled_data_periods.iter().enumerate() {
        let settings = mecanum_sim::SimulationSettings {
            control_period: Some(period),
            ..*scenario.simulation()
        };
        if let Err(e) = scenario.with_simulation(settings) {
            return Err(StudyError::InvalidValue {
                file: study.source.clone(),
                key: format!("sampled_data.periods[{i}]"),
                value: format!("{period:?}"),
                expected: format!(
                    "a sample period {} accepts (a whole multiple of its step {} s): {e}",
                    scenario.source(),
                    scenario.simulation().step
                ),
            }
            .into());
        }
    }
    Ok(())
}
