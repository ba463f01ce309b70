//! `mecanum tune SCENARIO.toml [MORE.toml ...] --out DIR`: tunes the diagonals of Q and R of
//! the scenarios' hybrid LQR controller by ant colony optimization (or ACO_R, or random
//! search) and writes `DIR/best.json` and `DIR/history.csv` (see `docs/interfaces.md`).
//!
//! With several scenarios the cost of a candidate is the mean of their objectives: the paper's,
//! or with `--objective effort|torque-bound` one that also charges the torques.
//! `--tune-kinematic-gain` adds K_p to the search, `--horizon S` simulates only the first S
//! seconds of each scenario. A progress
//! bar is drawn on standard error only when it is a terminal; otherwise the command prints
//! nothing but a one-line result on standard output. The output files depend only on the
//! scenarios and the options, never on the number of threads (`RAYON_NUM_THREADS`).
//!
//! `--robust STUDY.toml` tunes for a family of robots (one configuration of a robustness study,
//! its robots drawn once from the study's seed) by the mean, CVaR90 or worst case over them,
//! and checks the result against a nominal tuning on 256 fresh robots (`best.json`'s `robust`
//! and `holdout`, and the printed line).
//!
//! Exit status 2 for bad arguments or scenario files (nothing is run), 1 when every candidate
//! fails or an output file cannot be written. `--out` is checked and locked before the search;
//! both files are put in place together ([`OutputSet`]) only after it succeeded.

use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;
use mecanum_aco::{IterationRecord, Method};

use super::output_options::set_options_for_scenarios;
use super::tuned_scenarios::ScenarioFiles;
use crate::CliError;
use crate::progress::progress_bar;
use mecanum::robustness::Study;
use mecanum::scenario::Scenario;
use mecanum::tuning::report::{best_json, history_csv};
use mecanum::tuning::tuned_scenario::TunedWeights;
use mecanum::tuning::{
    DEFAULT_EFFORT_WEIGHT, DEFAULT_SEED, OBJECTIVE_NAMES, Objective, ROBUST_STATISTIC_NAMES,
    RobustSettings, RobustStatistic, TuningError, TuningResult, TuningSettings, tune, tune_robust,
};
use mecanum_output::OutputSet;

/// Arguments of `mecanum tune`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files (TOML, hybrid-lqr controller); the cost is the mean of their objectives.
    /// `-` reads one from standard input.
    #[arg(value_name = "SCENARIO.toml", required = true, num_args = 1..)]
    pub scenarios: Vec<PathBuf>,
    /// Directory for best.json and history.csv (created if missing; existing files replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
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
    /// What is minimized, per scenario (then averaged): paper (J, the tracking RMS alone),
    /// effort (J + W·√(∫‖τ‖²dt / T), see --effort-weight) or torque-bound
    /// (J·max(1, peak|τ| / B), see --torque-bound).
    #[arg(long, value_name = "OBJECTIVE", default_value = "paper", value_parser = OBJECTIVE_NAMES)]
    pub objective: String,
    /// W of --objective effort, m/(N m), >= 0 [default: 0.002, the ratio of the two terms for
    /// the paper's weights on the paper's circle]: 1 N m of RMS torque costs as much as W m of
    /// RMS tracking error.
    #[arg(long, value_name = "W", value_parser = parse_non_negative)]
    pub effort_weight: Option<f64>,
    /// B of --objective torque-bound, N m, > 0: the peak wheel torque above which the cost grows.
    #[arg(long, value_name = "B", value_parser = parse_positive)]
    pub torque_bound: Option<f64>,
    /// Also tune the kinematic gain K_p (one value for x, y and θ) in [0.5, 20] 1/s, a ninth
    /// parameter; without it each scenario keeps its controller.kinematic_gain.
    #[arg(long)]
    pub tune_kinematic_gain: bool,
    /// Simulate only the first SECONDS of each scenario (> 0, at most each one's
    /// simulation.duration), for the search and the reported runs.
    #[arg(long, value_name = "SECONDS", value_parser = parse_positive)]
    pub horizon: Option<f64>,
    /// Tune for a family of robots instead of each scenario's own robot: one
    /// [[configuration]] of this robustness study file (its parameters spreads, torque_limit,
    /// noise and delay, with the study's [simulation] overrides). `-` reads it from standard
    /// input.
    #[arg(long, value_name = "STUDY.toml")]
    pub robust: Option<PathBuf>,
    /// The configuration of --robust, by name (required when the study has several).
    #[arg(long, value_name = "NAME", requires = "robust")]
    pub robust_configuration: Option<String>,
    /// Robots N drawn from the study's seed, shared by every candidate [default: the study's
    /// runs].
    #[arg(long, value_name = "N", requires = "robust")]
    pub robust_samples: Option<usize>,
    /// The statistic over the robots' objectives: mean, cvar90 (the mean of the worst
    /// ceil(0.1 N)) or worst.
    #[arg(long, value_name = "STATISTIC", default_value = "cvar90", requires = "robust",
          value_parser = ROBUST_STATISTIC_NAMES)]
    pub robust_statistic: String,
    /// Also write each scenario, with the tuned q, r (and kinematic_gain with
    /// --tune-kinematic-gain) filled in and its comments kept, to DIR/<name>.toml (DIR may
    /// be --out).
    #[arg(long, value_name = "DIR")]
    pub write_scenarios: Option<PathBuf>,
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

/// `--method`: one of the names of [`mecanum::tuning::TUNING_METHODS`].
fn parse_method(name: &str) -> Result<Method, String> {
    Method::parse_among(name, &mecanum::tuning::TUNING_METHODS).map_err(|e| e.to_string())
}

/// A finite number > 0.
fn parse_positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && value > 0.0 => Ok(value),
        _ => Err("expected a finite number > 0".to_owned()),
    }
}

/// A finite number >= 0.
pub(crate) fn parse_non_negative(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && value >= 0.0 => Ok(value),
        _ => Err("expected a finite number >= 0".to_owned()),
    }
}

/// The objective of `--objective` with its parameter, refusing a parameter of another
/// objective.
fn objective(args: &Args) -> Result<Objective, CliError> {
    let unused = |option: &str, value: f64, wanted: &str| {
        CliError::input(format!(
            "{option} {value}: only used with --objective {wanted} (given: --objective {})",
            args.objective
        ))
    };
    if let Some(weight) = args.effort_weight
        && args.objective != "effort"
    {
        return Err(unused("--effort-weight", weight, "effort"));
    }
    if let Some(bound) = args.torque_bound
        && args.objective != "torque-bound"
    {
        return Err(unused("--torque-bound", bound, "torque-bound"));
    }
    match args.objective.as_str() {
        "effort" => Ok(Objective::Effort {
            weight: args.effort_weight.unwrap_or(DEFAULT_EFFORT_WEIGHT),
        }),
        "torque-bound" => match args.torque_bound {
            Some(bound) => Ok(Objective::TorqueBound { bound }),
            None => Err(CliError::input(
                "--objective torque-bound: requires --torque-bound B, the peak wheel torque in \
                 N m above which the cost grows",
            )),
        },
        _ => Ok(Objective::Paper),
    }
}

/// A tuning setting is reported under its command-line option (`--horizon 6: expected …`).
fn option_error(error: TuningError) -> CliError {
    match error {
        TuningError::InvalidSetting {
            name,
            value,
            expected,
        } => CliError::input(format!("--{name} {value}: expected {expected}")),
        other => other.into(),
    }
}

/// The robust family of `--robust` and its options, the study file read and checked
/// (`None` without `--robust`).
fn robust_settings(args: &Args) -> Result<Option<RobustSettings>, CliError> {
    let Some(path) = &args.robust else {
        return Ok(None);
    };
    if args.robust_samples == Some(0) {
        return Err(CliError::input(
            "--robust-samples 0: expected a number of robots >= 1",
        ));
    }
    let study = Study::from_toml_path(path)?;
    // The value parser admits only the names of ROBUST_STATISTIC_NAMES.
    let statistic = RobustStatistic::parse(&args.robust_statistic).ok_or_else(|| {
        CliError::input(format!(
            "--robust-statistic {}: expected one of {}",
            args.robust_statistic,
            ROBUST_STATISTIC_NAMES.join(", ")
        ))
    })?;
    Ok(Some(RobustSettings {
        study,
        configuration: args.robust_configuration.clone(),
        samples: args.robust_samples,
        statistic,
    }))
}

/// Runs `mecanum tune`.
///
/// # Errors
/// [`CliError::Input`] for a scenario file that cannot be read or validated, a scenario
/// whose controller is not the hybrid LQR, settings the method rejects (for example an
/// ACO_R budget smaller than its archive), an objective parameter given for another objective
/// or missing, or a `--horizon` that does not fit a scenario (the message names the option); [`CliError::Runtime`] when every candidate fails or
/// an output file cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    check_budget(args)?;
    let (scenarios, texts): (Vec<_>, Vec<_>) = args
        .scenarios
        .iter()
        .map(|path| Scenario::from_toml_path_with_text(path))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    let settings = TuningSettings {
        method: args.method,
        ants: args.ants,
        iterations: args.iterations,
        seed: args.seed,
        objective: objective(args)?,
        tune_kinematic_gain: args.tune_kinematic_gain,
        horizon: args.horizon,
    };
    settings.validate().map_err(option_error)?;
    let budget = settings.evaluation_budget()?;
    // Refuse a horizon that does not fit a scenario before the search, naming --horizon.
    if let Some(horizon) = settings.horizon {
        for scenario in &scenarios {
            mecanum::tuning::with_horizon(scenario, horizon).map_err(option_error)?;
        }
    }
    let robust = robust_settings(args)?;
    // Refuse an unusable or busy output directory before a search that may take minutes.
    let options = set_options_for_scenarios(args.force, &args.scenarios, &scenarios);
    let mut files = OutputSet::begin(&args.out, "tune", &options)?;
    let mut scenario_files = match &args.write_scenarios {
        Some(dir) => Some(ScenarioFiles::begin(dir, &args.out, &scenarios, &options)?),
        None => None,
    };
    let bar = progress_bar(budget as u64, "runs", Some("best"));
    let mut update = |record: &IterationRecord| {
        bar.set_position(record.evaluations as u64);
        bar.set_message(format!("{:.4e}", record.best_cost));
    };
    let result = match &robust {
        Some(robust) => tune_robust(&scenarios, &settings, robust, Some(&mut update)),
        None => tune(&scenarios, &settings, Some(&mut update)),
    };
    bar.finish_and_clear();
    let result = result.map_err(option_error)?;
    let best_path = files.path("best.json");
    let history_path = files.path("history.csv");
    let best = best_json(&result)
        .map_err(|e| CliError::runtime(format!("cannot encode best.json: {e}")))?;
    let history = history_csv(&result.optimization.history);
    files.write("best.json", best.as_bytes())?;
    files.write("history.csv", history.as_bytes())?;
    let weights = TunedWeights {
        q: result.q,
        r: result.r,
        kinematic_gain: result.kinematic_gain,
    };
    let mut written = String::new();
    if let Some(scenario_files) = &mut scenario_files {
        let paths = scenario_files.write(&mut files, &scenarios, &texts, &weights)?;
        let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
        written = format!(", and the tuned scenarios {}", names.join(", "));
    }
    files.commit()?;
    if let Some(scenario_files) = scenario_files {
        scenario_files.commit()?;
    }
    crate::outln!(
        "{}; wrote {} and {}{written}",
        summary(&result),
        best_path.display(),
        history_path.display()
    )?;
    Ok(())
}

/// The one-line result printed on standard output.
fn summary(result: &TuningResult) -> String {
    let baseline = result
        .baseline_objective
        .map_or_else(|| "failed".to_owned(), |b| format!("{b:.6e}"));
    let kinematic_gain = result
        .kinematic_gain
        .map_or_else(String::new, |kp| format!(", K_p = {kp:?}"));
    let objective = match result.settings.objective {
        Objective::Paper => String::new(),
        other => format!(" ({})", other.name()),
    };
    let line = format!(
        "{} tuning: Q = {:?}, R = {:?}{kinematic_gain}, objective{objective} {:.6e} (the \
         files' weights: {baseline}) after {} evaluations ({} failed)",
        result.settings.method,
        result.q,
        result.r,
        result.objective,
        result.evaluations,
        result.failed_evaluations
    );
    match &result.robust {
        None => line,
        Some(robust) => {
            let h = &robust.holdout;
            format!(
                "{line}; robust over configuration `{}` ({} robots, {}); hold-out on {} fresh \
                 robots, {}: robust weights {:.6e}, nominal weights (Q = {:?}, R = {:?}) \
                 {:.6e}",
                robust.configuration,
                robust.samples,
                robust.statistic,
                h.robots,
                robust.statistic,
                h.robust.statistic,
                h.nominal_q,
                h.nominal_r,
                h.nominal.statistic
            )
        }
    }
}
