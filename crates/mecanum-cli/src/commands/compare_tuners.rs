//! `mecanum compare-tuners SCENARIO.toml [MORE.toml ...] --out DIR [--seeds N] [--budget N]
//! [--horizon S] [--methods LIST] [--colony N]`: runs every tuner (graph ACO, ACO_R, random
//! search, PSO) with seeds 0..N at the same evaluation budget on the mean objective of the
//! scenarios, and writes
//! - `DIR/comparison.json`: every number (runs, statistics, curves, tests, verdict);
//! - `DIR/comparison.md`: the table of final objectives and the plain statement;
//! - `DIR/convergence.csv`: method, evaluations, mean, std, min, max (and median, runs) of the
//!   best objective so far;
//! - `DIR/convergence.svg`: the mean curve and min–max band per method.
//!
//! The files are byte-identical for any number of threads (`RAYON_NUM_THREADS`). Invalid
//! arguments exit with status 2 naming them; nothing is written unless the whole study ran.
//! A progress bar is drawn on stderr only when stderr is a terminal.

use std::path::PathBuf;
use std::time::Instant;

use super::output_options::set_options_for_scenarios;
use crate::CliError;
use crate::progress::progress_bar;
use mecanum::comparison::{
    self, ComparisonError, DEFAULT_BUDGET, DEFAULT_COLONY, DEFAULT_SEEDS, StudySettings, TunerRun,
    figure, report,
};
use mecanum::scenario::Scenario;
use mecanum_output::OutputSet;

/// Arguments of `mecanum compare-tuners`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files (TOML, hybrid-lqr controller); the cost is the mean of their objectives.
    /// `-` reads one from standard input.
    #[arg(value_name = "SCENARIO.toml", required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Directory for comparison.json, comparison.md, convergence.csv and convergence.svg.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
    /// Number of seeds per method (seeds 0, 1, …, N − 1), at least 2.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SEEDS)]
    pub seeds: usize,
    /// Cost evaluations per run, the same for every method.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_BUDGET)]
    pub budget: usize,
    /// Simulate only the first S seconds of each scenario (default: each file's duration).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub horizon: Option<f64>,
    /// Methods to compare, comma-separated, at least two of graph, acor, random, pso.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        default_value = "graph,acor,random,pso"
    )]
    pub methods: Vec<String>,
    /// Candidates every method evaluates per iteration.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_COLONY)]
    pub colony: usize,
}

/// Runs `mecanum compare-tuners`.
///
/// # Errors
/// [`CliError::Input`] for invalid arguments or scenario files, [`CliError::Runtime`] when a
/// run finds no stable candidate or the files cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    let settings = settings(args)?;
    let scenarios = scenarios(args)?;
    // Refuse an unusable or busy output directory before the study, not after.
    let options = set_options_for_scenarios(args.force, &args.scenarios, &scenarios);
    let mut out = OutputSet::begin(&args.out, "compare-tuners", &options)?;
    let started = Instant::now();
    let runs = settings.methods.len() * settings.seeds.len();
    let bar = progress_bar(runs as u64, "runs", None);
    let tick = |_: &TunerRun| bar.inc(1);
    let result = comparison::compare_scenarios(&scenarios, &settings, Some(&tick));
    bar.finish_and_clear();
    let comparison = result.map_err(option_error)?;
    let wall_time = started.elapsed();

    let json = report::comparison_json(&comparison)
        .map_err(|e| CliError::runtime(format!("cannot encode comparison.json: {e}")))?;
    let markdown = report::comparison_markdown(&comparison);
    let csv = report::convergence_csv(&comparison);
    let svg = figure::convergence_svg(&comparison).map_err(CliError::runtime)?;
    let files = [
        ("comparison.json", json.as_bytes()),
        ("comparison.md", markdown.as_bytes()),
        ("convergence.csv", csv.as_bytes()),
        ("convergence.svg", svg.as_bytes()),
    ];
    for (name, contents) in files {
        out.write(name, contents)?;
    }
    out.commit()?;
    crate::outln!(
        "{} methods × {} seeds × {} evaluations on {} scenario(s) in {:.1} s",
        settings.methods.len(),
        settings.seeds.len(),
        settings.budget,
        scenarios.len(),
        wall_time.as_secs_f64()
    )?;
    crate::outln!("{}", comparison.verdict.statement)?;
    crate::outln!(
        "wrote comparison.json, comparison.md, convergence.csv and convergence.svg in {}",
        args.out.display()
    )?;
    Ok(())
}

/// Most `--seeds`.
pub const MAX_SEEDS: usize = 10_000;
/// Most `--budget` (cost evaluations per run).
pub const MAX_BUDGET: usize = 10_000_000;
/// Most `--colony` (candidates held and evaluated together).
pub const MAX_COLONY: usize = 100_000;
/// Most cost evaluations of one method over all seeds, `--seeds` × `--budget`.
pub const MAX_EVALUATIONS_PER_METHOD: usize = 1_000_000_000;
/// Most memory for the runs' convergence records, bytes.
pub const MAX_RECORD_BYTES: usize = 1 << 30;
/// Bytes per point of a run's convergence curve (its best-so-far in memory and its text in
/// comparison.json), a generous estimate.
const BYTES_PER_CURVE_POINT: usize = 64;

/// Refuses counts that would not fit in memory or time, before anything is allocated.
fn check_sizes(args: &Args, methods: usize) -> Result<(), CliError> {
    for (name, value, max) in [
        ("seeds", args.seeds, MAX_SEEDS),
        ("budget", args.budget, MAX_BUDGET),
        ("colony", args.colony, MAX_COLONY),
    ] {
        if value > max {
            return Err(CliError::input(format!(
                "--{name} {value}: expected at most {max}"
            )));
        }
    }
    // Within the bounds above none of these products overflows a u64.
    let evaluations = args.seeds as u64 * args.budget as u64;
    if evaluations > MAX_EVALUATIONS_PER_METHOD as u64 {
        return Err(CliError::input(format!(
            "--seeds {} × --budget {}: expected at most {MAX_EVALUATIONS_PER_METHOD:e} cost \
             evaluations per method",
            args.seeds, args.budget
        )));
    }
    let points = args.budget as u64 / args.colony.max(1) as u64 + 1;
    let bytes = methods as u64 * args.seeds as u64 * points * BYTES_PER_CURVE_POINT as u64;
    if bytes > MAX_RECORD_BYTES as u64 {
        return Err(CliError::input(format!(
            "--seeds {} × --budget {} / --colony {}: the convergence records of {methods} \
             methods would take about {:.1} GB; expected at most {:.1} GB (fewer seeds, a \
             smaller budget or a larger colony)",
            args.seeds,
            args.budget,
            args.colony,
            bytes as f64 / 1e9,
            MAX_RECORD_BYTES as f64 / 1e9
        )));
    }
    Ok(())
}

/// The study the arguments describe, validated.
fn settings(args: &Args) -> Result<StudySettings, CliError> {
    let methods = args
        .methods
        .iter()
        .map(|name| comparison::parse_method(name.trim()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::input(format!("--methods {}: {e}", args.methods.join(","))))?;
    if args.seeds < 2 {
        return Err(CliError::input(format!(
            "--seeds {}: expected at least 2 (the spread over seeds needs two runs)",
            args.seeds
        )));
    }
    check_sizes(args, methods.len())?;
    let settings = StudySettings {
        colony: args.colony,
        ..StudySettings::new(
            &methods,
            &StudySettings::first_seeds(args.seeds),
            args.budget,
        )
    };
    settings.validate().map_err(option_error)?;
    Ok(settings)
}

/// The scenario files, read, validated and shortened to `--horizon`.
fn scenarios(args: &Args) -> Result<Vec<Scenario>, CliError> {
    args.scenarios
        .iter()
        .map(|path| {
            let scenario = Scenario::from_toml_path(path)?;
            match args.horizon {
                Some(horizon) => comparison::with_horizon(&scenario, horizon).map_err(option_error),
                None => Ok(scenario),
            }
        })
        .collect()
}

/// A study setting is reported under its command-line option (`--budget 10: expected …`).
fn option_error(error: ComparisonError) -> CliError {
    match error {
        ComparisonError::InvalidSetting {
            name,
            value,
            expected,
        } => CliError::input(format!("--{name} {value}: expected {expected}")),
        other => other.into(),
    }
}
