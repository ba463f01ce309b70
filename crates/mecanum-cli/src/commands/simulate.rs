//! `mecanum simulate SCENARIO.toml --out DIR [--plot] [--log-every N]`: runs a scenario and
//! writes `DIR/log.csv` and `DIR/summary.json` (with `--plot` also `path.svg`, `errors.svg`
//! and `wheels.svg`; see `docs/interfaces.md`), then prints a short table.
//!
//! A malformed scenario exits with status 2, a diverging simulation with status 1; in both
//! cases nothing is written. With `--max-error` / `--max-torque` a run beyond its bound exits
//! with status 1 after its outputs are written ([`Gates`]). `--out` is checked and locked
//! before the run; all files are
//! written into a staging directory and put in place together ([`OutputSet`]).

use std::path::PathBuf;

use mecanum_sim::{Integrator, Metrics};

use super::gates::Gates;
use super::output_options::set_options;
use super::tune::parse_non_negative;
use crate::CliError;
use mecanum::run_plots::{FigureRows, run_figures_with_estimates};
use mecanum::scenario::Scenario;
use mecanum::scenario::report::{LogCsvWriter, summary_json_with_estimation};
use mecanum::sensors::EstimationMetrics;
use mecanum_output::OutputSet;

/// Most integration steps `mecanum simulate` logs: 5·10⁶ rows (5000 s at 1 ms) hold about
/// 1 GB in memory and write a 2 GB CSV (streamed from the log, not built as text). Longer runs are refused before they start, as bad input,
/// instead of running out of memory.
pub const MAX_LOGGED_STEPS: f64 = 5e6;

/// Arguments of `mecanum simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scenario file (TOML; keys and defaults in docs/interfaces.md); `-` reads it from
    /// standard input.
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: PathBuf,
    /// Directory for log.csv and summary.json (created if missing; existing files replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace or remove files in --out that this command did not write there, or that
    /// changed since it did (without it such a file is refused, exit 2).
    #[arg(long)]
    pub force: bool,
    /// Fail (exit status 1, after writing the outputs) when the settled tracking error
    /// max(|e_x|, |e_y|) over [settling_time, duration] exceeds X m.
    #[arg(long, value_name = "X", value_parser = parse_non_negative)]
    pub max_error: Option<f64>,
    /// Fail (exit status 1, after writing the outputs) when the peak applied wheel torque
    /// exceeds Y N m.
    #[arg(long, value_name = "Y", value_parser = parse_non_negative)]
    pub max_torque: Option<f64>,
    /// Also write path.svg, errors.svg and wheels.svg (drawn from the full run).
    #[arg(long)]
    pub plot: bool,
    /// Write every N-th integration step to log.csv (and always the first and the last); the
    /// summary's metrics are computed on every step all the same.
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub log_every: u64,
}

/// Runs `mecanum simulate`.
///
/// # Errors
/// [`CliError::Input`] for a scenario that cannot be read or validated (or whose controller
/// cannot be designed), [`CliError::Runtime`] for a diverging simulation or an unwritable
/// output directory, or a run beyond `--max-error` / `--max-torque` (after the outputs are
/// written and the table printed).
pub fn run(args: &Args) -> Result<(), CliError> {
    let scenario = Scenario::from_toml_path(&args.scenario)?;
    check_log_size(&scenario)?;
    // Refuse an unusable or busy output directory before the run, not after.
    let options = set_options(args.force, &[(&args.scenario, &scenario)], &[]);
    let mut files = OutputSet::begin(&args.out, "simulate", &options)?;
    // The log is written row by row as the run makes it: memory does not grow with the run.
    // A run that fails leaves a partial staged log.csv, which the dropped set removes.
    let every = usize::try_from(args.log_every).unwrap_or(usize::MAX);
    let mut figure_rows = args.plot.then(|| FigureRows::new(scenario.simulation()));
    let mut run = None;
    files.write_with("log.csv", |file| {
        let mut writer = if scenario.sensors().is_some() {
            LogCsvWriter::with_estimates(file, every)?
        } else {
            LogCsvWriter::new(file, every)?
        };
        let result = scenario.run_streaming_sensed(&mut |row, estimate| {
            if let Some(figure_rows) = &mut figure_rows {
                figure_rows.push_with_estimate(row, estimate);
            }
            writer.push_with_estimate(row, estimate)
        })?;
        if result.is_ok() {
            writer.finish()?;
        }
        run = Some(result);
        Ok(())
    })?;
    let sensed = run.ok_or_else(|| CliError::runtime("log.csv: the run did not start"))??;
    let output = sensed.output;
    let summary =
        summary_json_with_estimation(&scenario, &output.metrics, sensed.estimation.as_ref())
            .map_err(|e| CliError::runtime(format!("cannot encode summary.json: {e}")))?;
    let mut written = vec![files.path("log.csv"), files.path("summary.json")];
    if let Some(figure_rows) = figure_rows {
        let (rows, estimates) = figure_rows.finish_with_estimates();
        let figures = run_figures_with_estimates(&scenario, &rows, estimates.as_deref())
            .map_err(CliError::runtime)?;
        for (name, svg) in figures {
            files.write(name, svg.as_bytes())?;
            written.push(files.path(name));
        }
    }
    files.write("summary.json", summary.as_bytes())?;
    files.commit()?;
    for warning in saturation_warnings(&scenario, &output.metrics) {
        eprintln!("{warning}");
    }
    crate::out!("{}", table(&scenario, &output.metrics))?;
    if let Some(estimation) = &sensed.estimation {
        crate::out!(
            "{}",
            estimation_table(scenario.sensors().map_or(0, |s| s.latency), estimation)
        )?;
    }
    crate::outln!("wrote {}", enumerate(&written))?;
    Gates {
        max_error: args.max_error,
        max_torque: args.max_torque,
    }
    .check(&scenario, &output.metrics)
}

/// "a and b", "a, b and c": the written files as the summary line names them.
fn enumerate(paths: &[PathBuf]) -> String {
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    match names.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// Wheel names in the order of the torques (equation 1).
const WHEELS: [&str; 4] = ["front-left", "front-right", "rear-left", "rear-right"];

/// One warning per wheel whose command was saturated for more than half of the run's time,
/// and one when the outer loop's wheel-speed command was desaturated in more than half of the
/// steps.
fn saturation_warnings(scenario: &Scenario, metrics: &Metrics) -> Vec<String> {
    let duration = scenario.simulation().duration;
    let wheel_speed = match (
        metrics.wheel_speed_desaturated_fraction(),
        scenario
            .simulation()
            .actuator
            .and_then(|a| a.max_wheel_speed),
    ) {
        (Some(fraction), Some(max_speed)) if fraction > 0.5 => Some(format!(
            "warning: {}: the wheel-speed command is beyond actuator.max_wheel_speed = {} \
             rad/s in {:.1} % of the steps, and desaturated to it: the motors, not the \
             controller, decide the speed; see `saturation.wheel_speed` in summary.json",
            scenario.source(),
            max_speed,
            100.0 * fraction
        )),
        _ => None,
    };
    (0..4)
        .filter(|&i| metrics.saturated_time[i] > 0.5 * duration)
        .map(|i| {
            format!(
                "warning: {}: wheel {} ({}) is saturated for {:.1} % of the run ({:.3} s of \
                 {:.3} s): the actuator limits, not the controller, decide the motion; see \
                 `saturation` in summary.json",
                scenario.source(),
                i + 1,
                WHEELS[i],
                100.0 * metrics.saturated_time[i] / duration,
                metrics.saturated_time[i],
                duration
            )
        })
        .chain(wheel_speed)
        .collect()
}

/// Refuses RK4 runs whose log would exceed [`MAX_LOGGED_STEPS`] rows. A Dormand–Prince run
/// logs one row per accepted step, at most its `max_steps` (10⁶), whatever its duration: the
/// RK4 `step` it does not use sets no limit on it.
fn check_log_size(scenario: &Scenario) -> Result<(), CliError> {
    let sim = &scenario.simulation();
    if !matches!(sim.integrator, Integrator::Rk4) {
        return Ok(());
    }
    // The simulator shortens the last step to end exactly at the duration.
    let steps = (sim.duration / sim.step).ceil();
    if steps > MAX_LOGGED_STEPS {
        return Err(CliError::input(format!(
            "{}: keys `simulation.duration` = {:?}, `simulation.step` = {:?}: expected at most \
             {MAX_LOGGED_STEPS:e} logged steps (duration / step), found {steps:e}; use a \
             longer step or a shorter duration",
            scenario.source(),
            sim.duration,
            sim.step
        )));
    }
    Ok(())
}

/// The human-readable summary printed after a run.
fn table(scenario: &Scenario, metrics: &Metrics) -> String {
    let sim = &scenario.simulation();
    let row = |label: &str, [x, y, theta]: [f64; 3]| {
        format!("{label:<24}{x:>12.4e}{y:>12.4e}{theta:>12.4e}\n")
    };
    let mut text = format!(
        "scenario {} ({}): {} steps of {} s, {} trajectory, {} controller\n",
        scenario.name(),
        scenario.source(),
        metrics.steps,
        sim.step,
        scenario.trajectory().kind(),
        scenario.controller().kind()
    );
    text.push_str(&format!(
        "{:<24}{:>12}{:>12}{:>12}\n",
        "|error|", "x (m)", "y (m)", "theta (rad)"
    ));
    text.push_str(&row("max", metrics.max_abs_error));
    text.push_str(&row(
        &format!("max after {} s", sim.settling_time),
        metrics.settled_max_abs_error,
    ));
    text.push_str(&row("final", metrics.final_abs_error));
    text.push_str(&format!(
        "{:<24}{:>12.4e}\n",
        "objective (RMS)", metrics.objective
    ));
    text.push_str(&format!(
        "{:<24}{:>12.4}{:>12.4}\n",
        "torque (N m)", metrics.torque_min, metrics.torque_max
    ));
    text.push_str(&format!(
        "{:<24}{:>12.4}{:>12.4}\n",
        "wheel speed (rad/s)", metrics.wheel_speed_min, metrics.wheel_speed_max
    ));
    text
}

/// The estimation error printed after a run with `[sensors]`.
fn estimation_table(latency: usize, estimation: &EstimationMetrics) -> String {
    let row = |label: &str, [x, y, theta]: [f64; 3]| {
        format!("{label:<24}{x:>12.4e}{y:>12.4e}{theta:>12.4e}\n")
    };
    let mut text = format!(
        "{:<24}{:>12}{:>12}{:>12}\n",
        "|estimate - truth|", "x (m)", "y (m)", "theta (rad)"
    );
    text.push_str(&row("max", estimation.max_abs_error));
    text.push_str(&row("max settled", estimation.settled_max_abs_error));
    text.push_str(&row("rms", estimation.rms_error));
    if let Some(nees) = estimation.mean_nees {
        text.push_str(&format!("{:<24}{:>12.4}\n", "mean NEES (3 dof)", nees));
    }
    if latency > 0 {
        text.push_str(&format!(
            "(the estimate of {latency} control period(s) ago against the truth of then)\n"
        ));
    }
    text
}
