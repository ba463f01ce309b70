//! `mecanum tune SCENARIO.toml [MORE.toml ...] --out DIR`: tunes the diagonals of Q and R of
//! the scenarios' hybrid LQR controller by ant colony optimization (or ACO_R, or random
//! search) and writes `DIR/best.json` and `DIR/history.csv` (see `docs/interfaces.md`).
//!
//! With several scenarios the cost of a candidate is the mean of their objectives. A progress
//! bar is drawn on standard error only when it is a terminal; otherwise the command prints
//! nothing but a one-line result on standard output. The output files depend only on the
//! scenarios and the options, never on the number of threads (`RAYON_NUM_THREADS`).
//!
//! Exit status 2 for bad arguments or scenario files (nothing is run), 1 when every candidate
//! fails or an output file cannot be written. `--out` is checked and locked before the search;
//! both files are put in place together ([`OutputSet`]) only after it succeeded.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;
use indicatif::{ProgressBar, ProgressStyle};
use mecanum_aco::{IterationRecord, Method};

use crate::CliError;
use crate::output::OutputSet;
use crate::scenario::Scenario;
use crate::tuning::report::{best_json, history_csv};
use crate::tuning::{DEFAULT_SEED, TuningResult, TuningSettings, tune};

/// Arguments of `mecanum tune`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files (TOML, hybrid-lqr controller); the cost is the mean of their objectives.
    #[arg(value_name = "SCENARIO.toml", required = true, num_args = 1..)]
    pub scenarios: Vec<PathBuf>,
    /// Directory for best.json and history.csv (created if missing; existing files replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Optimizer: graph (the paper's ACO on a 0.01 grid), acor (continuous ACO_R) or random.
    #[arg(long, value_name = "METHOD", default_value = "graph", value_parser = parse_method)]
    pub method: Method,
    /// Candidates evaluated (in parallel) per iteration; the paper's colony has 30 ants.
    #[arg(long, value_name = "N", default_value_t = 30,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..=MAX_ANTS as u64))]
    pub ants: usize,
    /// Iterations; the paper runs 100. The budget is ants × iterations cost evaluations.
    #[arg(long, value_name = "N", default_value_t = 100,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..=MAX_ITERATIONS as u64))]
    pub iterations: usize,
    /// Seed of every random draw: the same seed gives byte-identical files.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_SEED)]
    pub seed: u64,
}

/// Most `--ants`: an iteration's candidates are held (and evaluated) together, about 100
/// bytes each.
pub const MAX_ANTS: usize = 100_000;
/// Most `--iterations`: the history keeps one record (and one CSV row) per iteration.
pub const MAX_ITERATIONS: usize = 1_000_000;
/// Most cost evaluations, `--ants` × `--iterations` (each is a closed-loop run per scenario).
pub const MAX_EVALUATIONS: usize = 100_000_000;

/// Refuses an evaluation budget above [`MAX_EVALUATIONS`], before anything is allocated.
fn check_budget(args: &Args) -> Result<(), CliError> {
    match args.ants.checked_mul(args.iterations) {
        Some(budget) if budget <= MAX_EVALUATIONS => Ok(()),
        _ => Err(CliError::input(format!(
            "--ants {} × --iterations {}: expected at most {MAX_EVALUATIONS:e} cost evaluations \
             in all",
            args.ants, args.iterations
        ))),
    }
}

/// `--method`: one of the names of [`Method`].
fn parse_method(name: &str) -> Result<Method, String> {
    name.parse::<Method>().map_err(|e| e.to_string())
}

/// Runs `mecanum tune`.
///
/// # Errors
/// [`CliError::Input`] for a scenario file that cannot be read or validated, a scenario
/// whose controller is not the hybrid LQR, or settings the method rejects (for example an
/// ACO_R budget smaller than its archive); [`CliError::Runtime`] when every candidate fails or
/// an output file cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    check_budget(args)?;
    let scenarios = args
        .scenarios
        .iter()
        .map(|path| Scenario::from_toml_path(path))
        .collect::<Result<Vec<_>, _>>()?;
    let settings = TuningSettings {
        method: args.method,
        ants: args.ants,
        iterations: args.iterations,
        seed: args.seed,
    };
    let budget = settings.evaluation_budget()?;
    // Refuse an unusable or busy output directory before a search that may take minutes.
    let mut files = OutputSet::begin(&args.out, "tune")?;
    let result = if std::io::stderr().is_terminal() {
        let bar = progress_bar(budget);
        let mut update = |record: &IterationRecord| {
            bar.set_position(record.evaluations as u64);
            bar.set_message(format!("{:.4e}", record.best_cost));
        };
        let result = tune(&scenarios, &settings, Some(&mut update));
        bar.finish_and_clear();
        result?
    } else {
        tune(&scenarios, &settings, None)?
    };
    let best_path = files.path("best.json");
    let history_path = files.path("history.csv");
    let best = best_json(&result)
        .map_err(|e| CliError::runtime(format!("cannot encode best.json: {e}")))?;
    let history = history_csv(&result.optimization.history);
    files.write("best.json", best.as_bytes())?;
    files.write("history.csv", history.as_bytes())?;
    files.commit()?;
    println!(
        "{}; wrote {} and {}",
        summary(&result),
        best_path.display(),
        history_path.display()
    );
    Ok(())
}

/// A progress bar over the evaluation budget, on standard error (kept under 80 columns for
/// the paper's budget, so that it does not wrap on a default terminal).
fn progress_bar(budget: usize) -> ProgressBar {
    let bar = ProgressBar::new(budget as u64);
    // The template is a constant; should indicatif reject it, keep its default style.
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:20}] {pos}/{len} runs, ETA {eta}, best {msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// The one-line result printed on standard output.
fn summary(result: &TuningResult) -> String {
    let baseline = result
        .baseline_objective
        .map_or_else(|| "failed".to_owned(), |b| format!("{b:.6e}"));
    format!(
        "{} tuning: Q = {:?}, R = {:?}, objective {:.6e} (the files' weights: {baseline}) \
         after {} evaluations ({} failed)",
        result.settings.method,
        result.q,
        result.r,
        result.objective,
        result.evaluations,
        result.failed_evaluations
    )
}
