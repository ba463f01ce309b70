//! What a run writes: the per-step log as CSV and the metrics as JSON (the `log.csv` and
//! `summary.json` of `mecanum simulate`, see `docs/interfaces.md`).

use std::fmt::Write as _;

use mecanum_sim::{LogRow, LqrDesign, Metrics, WheelSpeedMethod};
use nalgebra::Vector3;
use serde::Serialize;

use super::{ControllerSpec, Scenario};
use crate::sensors::{EstimationMetrics, SensorConfig};

/// The header row of `log.csv` (the column order of every row).
pub const LOG_HEADER: &str = "t,x,y,theta,x_dot,y_dot,theta_dot,x_d,y_d,theta_d,e_x,e_y,e_theta,\
phi_dot_1,phi_dot_2,phi_dot_3,phi_dot_4,tau_1,tau_2,tau_3,tau_4,phi_1,phi_2,phi_3,phi_4";

/// The columns `log.csv` gains with `[sensors]`, after [`LOG_HEADER`]'s: the pose estimate
/// the controller used at the row's latest control sample.
pub const LOG_ESTIMATE_COLUMNS: &str = "x_hat,y_hat,theta_hat";

/// Characters reserved per row: 25 numbers of at most ~24 characters each, with separators.
/// Over-reserving a little avoids regrowing a multi-megabyte string.
const ROW_CAPACITY: usize = 25 * 24;

/// The log as CSV text: [`LOG_HEADER`], then one row per [`LogRow`] (t = 0 first), each number
/// in Rust's shortest round-trip form (`{:?}`: `0.001`, `1.0`, `3.2e-17`), so that parsing
/// the text gives back the simulated values bit for bit.
pub fn log_csv(log: &[LogRow]) -> String {
    let mut csv = String::with_capacity(LOG_HEADER.len() + 1 + log.len() * ROW_CAPACITY);
    csv.push_str(LOG_HEADER);
    csv.push('\n');
    for row in log {
        push_row(&mut csv, row);
    }
    csv
}

/// [`log_csv`], streamed into `out` row by row instead of built in memory (the same bytes).
///
/// # Errors
/// Whatever writing to `out` returns.
pub fn write_log_csv(log: &[LogRow], out: &mut impl std::io::Write) -> std::io::Result<()> {
    write_thinned_log_csv(log, 1, out)
}

/// The rows of `log` kept when logging every `every`-th integration step
/// (`mecanum simulate --log-every`): rows 0, `every`, 2·`every`, … and always the last row,
/// so that the thinned log still spans the whole run. `every` = 0 is taken as 1.
pub fn thinned_log(log: &[LogRow], every: usize) -> impl Iterator<Item = &LogRow> {
    let every = every.max(1);
    let last = log.len().saturating_sub(1);
    log.iter()
        .enumerate()
        .filter(move |(i, _)| i % every == 0 || *i == last)
        .map(|(_, row)| row)
}

/// [`write_log_csv`] of the rows [`thinned_log`] keeps: the header, then every `every`-th row
/// and the last (`every` = 1: the whole log, the same bytes as [`log_csv`]).
///
/// # Errors
/// Whatever writing to `out` returns.
pub fn write_thinned_log_csv(
    log: &[LogRow],
    every: usize,
    out: &mut impl std::io::Write,
) -> std::io::Result<()> {
    let mut writer = LogCsvWriter::new(out, every)?;
    for row in log {
        writer.push(row)?;
    }
    writer.finish()
}

/// `log.csv` written row by row as a run makes them ([`mecanum_sim::simulate_streaming`]),
/// keeping the rows [`thinned_log`] keeps: rows 0, `every`, 2·`every`, … and the last, which
/// is known only at [`LogCsvWriter::finish`]. The bytes are those of
/// [`write_thinned_log_csv`] on the whole log.
#[derive(Debug)]
pub struct LogCsvWriter<'w, W: std::io::Write> {
    out: &'w mut W,
    every: usize,
    /// Rows pushed so far.
    rows: usize,
    /// The last row pushed, when it was not written (it is written at the end).
    held: Option<(LogRow, Option<Vector3<f64>>)>,
    line: String,
    /// Whether the rows carry [`LOG_ESTIMATE_COLUMNS`].
    estimates: bool,
}

impl<'w, W: std::io::Write> LogCsvWriter<'w, W> {
    /// Writes the header; `every` = 0 is taken as 1.
    ///
    /// # Errors
    /// Whatever writing to `out` returns.
    pub fn new(out: &'w mut W, every: usize) -> std::io::Result<Self> {
        Self::with_columns(out, every, false)
    }

    /// [`LogCsvWriter::new`] for a run with `[sensors]`: the header and every row end with
    /// [`LOG_ESTIMATE_COLUMNS`] ([`LogCsvWriter::push_with_estimate`]).
    ///
    /// # Errors
    /// Whatever writing to `out` returns.
    pub fn with_estimates(out: &'w mut W, every: usize) -> std::io::Result<Self> {
        Self::with_columns(out, every, true)
    }

    fn with_columns(out: &'w mut W, every: usize, estimates: bool) -> std::io::Result<Self> {
        out.write_all(LOG_HEADER.as_bytes())?;
        if estimates {
            out.write_all(b",")?;
            out.write_all(LOG_ESTIMATE_COLUMNS.as_bytes())?;
        }
        out.write_all(b"\n")?;
        Ok(Self {
            out,
            every: every.max(1),
            rows: 0,
            held: None,
            line: String::with_capacity(ROW_CAPACITY),
            estimates,
        })
    }

    /// The next row of the run.
    ///
    /// # Errors
    /// Whatever writing to `out` returns.
    pub fn push(&mut self, row: &LogRow) -> std::io::Result<()> {
        self.push_with_estimate(row, None)
    }

    /// The next row of the run with the controller's pose estimate (written only by a
    /// writer made [`with_estimates`](LogCsvWriter::with_estimates); a missing estimate
    /// leaves the three fields empty).
    ///
    /// # Errors
    /// Whatever writing to `out` returns.
    pub fn push_with_estimate(
        &mut self,
        row: &LogRow,
        estimate: Option<Vector3<f64>>,
    ) -> std::io::Result<()> {
        let index = self.rows;
        self.rows += 1;
        if index.is_multiple_of(self.every) {
            self.held = None;
            self.write(row, estimate)
        } else {
            self.held = Some((*row, estimate));
            Ok(())
        }
    }

    /// Writes the last row if the thinning skipped it.
    ///
    /// # Errors
    /// Whatever writing to `out` returns.
    pub fn finish(mut self) -> std::io::Result<()> {
        match self.held.take() {
            Some((last, estimate)) => self.write(&last, estimate),
            None => Ok(()),
        }
    }

    fn write(&mut self, row: &LogRow, estimate: Option<Vector3<f64>>) -> std::io::Result<()> {
        self.line.clear();
        push_row(&mut self.line, row);
        if self.estimates {
            self.line.pop();
            match estimate {
                Some(pose) => {
                    for value in &pose {
                        // Writing into a String cannot fail.
                        let _ = write!(self.line, ",{value:?}");
                    }
                }
                None => self.line.push_str(",,,"),
            }
            self.line.push('\n');
        }
        self.out.write_all(self.line.as_bytes())
    }
}

/// One row of the log, with its newline.
fn push_row(csv: &mut String, row: &LogRow) {
    let columns = [row.t]
        .into_iter()
        .chain(row.state.q.iter().copied())
        .chain(row.state.q_dot.iter().copied())
        .chain(row.reference.pose.iter().copied())
        .chain(row.error.iter().copied())
        .chain(row.wheel_speeds.iter().copied())
        .chain(row.torques.iter().copied())
        .chain(row.state.phi.iter().copied());
    for (i, value) in columns.enumerate() {
        if i > 0 {
            csv.push(',');
        }
        // Writing into a String cannot fail.
        let _ = write!(csv, "{value:?}");
    }
    csv.push('\n');
}

/// x, y, θ components of an error measure.
#[derive(Debug, Serialize)]
struct Components {
    x: f64,
    y: f64,
    theta: f64,
}

impl From<[f64; 3]> for Components {
    fn from([x, y, theta]: [f64; 3]) -> Self {
        Components { x, y, theta }
    }
}

/// A closed range.
#[derive(Debug, Serialize)]
struct Span {
    min: f64,
    max: f64,
}

/// The controller as run.
#[derive(Debug, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
enum ControllerSummary {
    HybridLqr {
        q: [f64; 4],
        r: [f64; 4],
        kinematic_gain: [f64; 3],
        feedforward: bool,
        design: &'static str,
        design_period: Option<f64>,
    },
    OpenLoop {
        torque: [f64; 4],
    },
}

/// The settings the run used.
#[derive(Debug, Serialize)]
struct SettingsSummary {
    duration: f64,
    step: f64,
    control_period: Option<f64>,
    actuator: Option<ActuatorSummary>,
    settling_time: f64,
    model: &'static str,
    trajectory: &'static str,
    initial: InitialSummary,
    controller: ControllerSummary,
    #[serde(skip_serializing_if = "Option::is_none")]
    sensors: Option<SensorsSummary>,
}

/// `[sensors]` as the run used it (only with the table).
#[derive(Debug, Serialize)]
struct SensorsSummary {
    estimated: bool,
    encoder_counts: Option<u32>,
    encoder_scale_error: [f64; 4],
    wheel_slip_std: f64,
    wheel_speed_estimate: &'static str,
    wheel_speed_cutoff: Option<f64>,
    gyro_noise_density: Option<f64>,
    gyro_bias: Option<f64>,
    gyro_bias_walk: Option<f64>,
    latency: usize,
    pose_fix_period: Option<f64>,
    pose_fix_std: Option<[f64; 3]>,
    pose_fix_latency: Option<f64>,
    seed: u64,
}

impl From<&SensorConfig> for SensorsSummary {
    fn from(c: &SensorConfig) -> Self {
        let (wheel_speed_estimate, wheel_speed_cutoff) = match c.wheel_speed_estimate {
            WheelSpeedMethod::Difference => ("difference", None),
            WheelSpeedMethod::Filtered { cutoff } => ("filtered", Some(cutoff)),
        };
        SensorsSummary {
            estimated: c.estimated,
            encoder_counts: c.encoder_counts,
            encoder_scale_error: c.encoder_scale_error,
            wheel_slip_std: c.wheel_slip_std,
            wheel_speed_estimate,
            wheel_speed_cutoff,
            gyro_noise_density: c.gyro.map(|g| g.noise_density),
            gyro_bias: c.gyro.map(|g| g.bias),
            gyro_bias_walk: c.gyro.map(|g| g.bias_walk),
            latency: c.latency,
            pose_fix_period: c.pose_fix.map(|f| f.period),
            pose_fix_std: c.pose_fix.map(|f| f.std),
            pose_fix_latency: c.pose_fix.map(|f| f.latency),
            seed: c.seed,
        }
    }
}

/// The estimation error of a run with `[sensors]`.
#[derive(Debug, Serialize)]
struct EstimationSummary {
    samples: usize,
    max_abs_error: Components,
    settled_max_abs_error: Components,
    rms_error: Components,
    final_abs_error: Components,
    mean_nees: Option<f64>,
}

impl From<&EstimationMetrics> for EstimationSummary {
    fn from(m: &EstimationMetrics) -> Self {
        EstimationSummary {
            samples: m.samples,
            max_abs_error: m.max_abs_error.into(),
            settled_max_abs_error: m.settled_max_abs_error.into(),
            rms_error: m.rms_error.into(),
            final_abs_error: m.final_abs_error.into(),
            mean_nees: m.mean_nees,
        }
    }
}

/// `[actuator]` as the run used it.
#[derive(Debug, Serialize)]
struct ActuatorSummary {
    max_torque: Option<f64>,
    stall_torque: Option<f64>,
    free_speed: Option<f64>,
    desaturate: &'static str,
    max_wheel_speed: Option<f64>,
}

/// Per wheel, how much of the run the command was saturated; and in which fraction of the
/// steps the outer loop's wheel-speed command was desaturated (`null` when not observed).
#[derive(Debug, Serialize)]
struct SaturationSummary {
    fraction_of_steps: [f64; 4],
    time: [f64; 4],
    wheel_speed: Option<f64>,
}

/// The initial state.
#[derive(Debug, Serialize)]
struct InitialSummary {
    pose: [f64; 3],
    velocity: [f64; 3],
}

/// `summary.json`.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    source: &'a str,
    objective: f64,
    max_abs_error: Components,
    final_abs_error: Components,
    settled_max_abs_error: Components,
    torque: Span,
    wheel_speed: Span,
    steps: usize,
    saturation: SaturationSummary,
    #[serde(skip_serializing_if = "Option::is_none")]
    estimation: Option<EstimationSummary>,
    settings: SettingsSummary,
}

/// `summary.json` as pretty-printed JSON with a final newline: the metrics (`objective`,
/// `max_abs_error`, `final_abs_error`, `settled_max_abs_error`, `torque`, `wheel_speed`,
/// `steps`, `saturation`), the scenario's name and source, and the settings it ran with. Numbers are written
/// so that they round-trip; fields appear in a fixed order.
///
/// # Errors
/// Only if serde_json fails, which it does not for these plain fields (non-finite numbers
/// become `null`); the error is returned rather than assumed away.
pub fn summary_json(scenario: &Scenario, metrics: &Metrics) -> Result<String, serde_json::Error> {
    summary_json_with_estimation(scenario, metrics, None)
}

/// [`summary_json`] of a run with `[sensors]`: `settings.sensors` (the table as run) and,
/// given, `estimation` (the estimation error: estimate against truth); the error keys above
/// it stay the true tracking error (truth against reference). Without `[sensors]` the same
/// bytes as [`summary_json`].
///
/// # Errors
/// As [`summary_json`].
pub fn summary_json_with_estimation(
    scenario: &Scenario,
    metrics: &Metrics,
    estimation: Option<&EstimationMetrics>,
) -> Result<String, serde_json::Error> {
    let controller = match scenario.controller {
        ControllerSpec::HybridLqr(s) => {
            let (design, design_period) = match s.design {
                LqrDesign::Continuous => ("continuous", None),
                LqrDesign::Discrete { period } => ("discrete", Some(period)),
            };
            ControllerSummary::HybridLqr {
                q: s.q,
                r: s.r,
                kinematic_gain: s.kinematic_gain,
                feedforward: s.feedforward,
                design,
                design_period,
            }
        }
        ControllerSpec::OpenLoop(torque) => ControllerSummary::OpenLoop { torque },
    };
    let sim = &scenario.simulation;
    let summary = Summary {
        scenario: &scenario.name,
        source: &scenario.source,
        objective: metrics.objective,
        max_abs_error: metrics.max_abs_error.into(),
        final_abs_error: metrics.final_abs_error.into(),
        settled_max_abs_error: metrics.settled_max_abs_error.into(),
        torque: Span {
            min: metrics.torque_min,
            max: metrics.torque_max,
        },
        wheel_speed: Span {
            min: metrics.wheel_speed_min,
            max: metrics.wheel_speed_max,
        },
        steps: metrics.steps,
        saturation: SaturationSummary {
            fraction_of_steps: metrics.saturated_fraction_of_steps(),
            time: metrics.saturated_time,
            wheel_speed: metrics.wheel_speed_desaturated_fraction(),
        },
        estimation: estimation.map(EstimationSummary::from),
        settings: SettingsSummary {
            duration: sim.duration,
            step: sim.step,
            control_period: sim.control_period,
            actuator: sim.actuator.map(|a| ActuatorSummary {
                max_torque: a.max_torque,
                stall_torque: a.torque_speed.map(|l| l.stall_torque),
                free_speed: a.torque_speed.map(|l| l.free_speed),
                desaturate: a.desaturate.as_str(),
                max_wheel_speed: a.max_wheel_speed,
            }),
            settling_time: sim.settling_time,
            model: scenario.robot.variant.as_str(),
            trajectory: scenario.trajectory.kind(),
            initial: InitialSummary {
                pose: scenario.initial.q.into(),
                velocity: scenario.initial.q_dot.into(),
            },
            controller,
            sensors: scenario.sensors.as_ref().map(SensorsSummary::from),
        },
    };
    let mut json = serde_json::to_string_pretty(&summary)?;
    json.push('\n');
    Ok(json)
}
