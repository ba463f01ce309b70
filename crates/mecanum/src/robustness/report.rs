//! The study's output files: `robustness.json` (every statistic), `robustness.md` (a table)
//! and `envelope.csv` (the error envelopes). None contains a timing, so the files are
//! byte-identical for a seed whatever the thread count.

use serde_json::{Value, json};

use super::monte_carlo::StudyResult;
use super::quantile::Percentiles;
use super::statistics::ConfigurationResult;
use super::study::Configuration;

/// The quantile definition, stated in every output.
pub(crate) const QUANTILE_DEFINITION: &str =
    "nearest rank: the p-th percentile of n sorted values is the k-th with k = ceil(p n / 100)";

/// `robustness.json`: the study's settings and every statistic of every configuration.
/// Infinite envelope values do not occur here (they are in `envelope.csv`); a statistic with no
/// completed run is `null`.
///
/// # Errors
/// When serde_json fails to encode (it does not for these values).
pub fn study_json(result: &StudyResult) -> Result<String, serde_json::Error> {
    let study = &result.study;
    let sim = &result.simulation;
    let configurations: Vec<Value> = result
        .configurations
        .iter()
        .map(configuration_json)
        .collect();
    let document = json!({
        "scenario": result.scenario,
        "study": study.source,
        "seed": study.seed,
        "runs_per_configuration": study.runs,
        "total_runs": study.total_runs(),
        "distribution": study.distribution.name(),
        "error_bound": study.error_bound,
        "envelope_interval": study.envelope_interval,
        "quantiles": QUANTILE_DEFINITION,
        "simulation": {
            "duration": sim.duration,
            "step": sim.step,
            "control_period": sim.control_period,
            "torque_limit": sim.actuator.and_then(|a| a.max_torque),
            "settling_time": sim.settling_time,
        },
        "configurations": configurations,
        "envelope_file": "envelope.csv",
    });
    let mut text = serde_json::to_string_pretty(&document)?;
    text.push('\n');
    Ok(text)
}

fn configuration_json(result: &ConfigurationResult) -> Value {
    let c = &result.configuration;
    let axes = |s: &[Option<Percentiles>; 3]| json!({ "x": s[0], "y": s[1], "theta": s[2] });
    let spreads: serde_json::Map<String, Value> = c
        .parameters
        .entries()
        .iter()
        .map(|(k, v)| ((*k).to_owned(), json!(v)))
        .collect();
    json!({
        "name": c.name,
        "perturbation": describe(c),
        "parameters": spreads,
        "pose_noise": c.pose_noise,
        "wheel_speed_noise": c.wheel_speed_noise,
        "delay": c.delay,
        "torque_limit": c.torque_limit,
        "runs": result.runs,
        "diverged": result.diverged,
        "diverged_share": result.diverged_share(),
        "exceeded": result.exceeded,
        "exceeded_share": result.exceeded_share(),
        "first_divergence": result.first_divergence.map(|(run, d)| json!({
            "run": run, "time": d.time, "quantity": d.quantity,
        })),
        "objective": result.objective,
        "max_abs_error": axes(&result.max_abs_error),
        "settled_max_abs_error": axes(&result.settled_max_abs_error),
        "settled_max_position_error": result.settled_max_position_error,
        "peak_torque": result.peak_torque,
    })
}

/// A short description of a configuration's perturbations ("nominal" when none).
pub fn describe(c: &Configuration) -> String {
    let mut parts = Vec::new();
    let spreads = c.parameters.entries();
    let max = c.parameters.max();
    if max > 0.0 {
        if spreads.iter().all(|(_, s)| *s == max) {
            parts.push(format!("parameters ±{}", percent(max)));
        } else {
            let each: Vec<String> = spreads
                .iter()
                .filter(|(_, s)| *s > 0.0)
                .map(|(k, s)| format!("{k} ±{}", percent(*s)))
                .collect();
            parts.push(each.join(", "));
        }
    }
    if c.pose_noise.iter().any(|s| *s > 0.0) {
        parts.push(format!(
            "pose noise σ = ({} m, {} m, {} rad)",
            significant(c.pose_noise[0]),
            significant(c.pose_noise[1]),
            significant(c.pose_noise[2])
        ));
    }
    if c.wheel_speed_noise > 0.0 {
        parts.push(format!(
            "wheel-speed noise σ = {} rad/s",
            significant(c.wheel_speed_noise)
        ));
    }
    if c.delay > 0 {
        let unit = if c.delay == 1 { "period" } else { "periods" };
        parts.push(format!("delay {} sample {unit}", c.delay));
    }
    if let Some(limit) = c.torque_limit {
        parts.push(format!("|τ| ≤ {limit} N m"));
    }
    if parts.is_empty() {
        "none".to_owned()
    } else {
        parts.join("; ")
    }
}

/// A positive number with three significant digits, trailing zeros dropped
/// (0.008726646 → "0.00873", 0.001 → "0.001").
fn significant(value: f64) -> String {
    if !(value.is_finite() && value > 0.0) {
        return format!("{value}");
    }
    // At most 2 − ⌊log₁₀ v⌋ decimals: three significant digits.
    let decimals = (2.0 - value.log10().floor()).clamp(0.0, 17.0) as usize;
    trim_decimal(format!("{value:.decimals$}"))
}

/// Drops trailing zeros (and a trailing point) of a decimal string.
fn trim_decimal(text: String) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// A relative spread as a percentage ("10 %").
fn percent(spread: f64) -> String {
    let p = spread * 100.0;
    if (p - p.round()).abs() < 1e-9 {
        format!("{} %", p.round())
    } else {
        format!("{p:.2} %")
    }
}

/// Text for a Markdown table cell: `|` escaped so that it does not end the cell.
fn markdown_cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// Three significant digits in scientific notation, or "—" without a value.
fn sci(value: Option<f64>) -> String {
    value.map_or_else(|| "—".to_owned(), |v| format!("{v:.2e}"))
}

/// "median / p95 / worst" of a summary, each with `format`.
fn triple(summary: Option<Percentiles>, format: fn(Option<f64>) -> String) -> String {
    match summary {
        None => "—".to_owned(),
        Some(s) => format!(
            "{} / {} / {}",
            format(Some(s.median)),
            format(Some(s.p95)),
            format(Some(s.worst))
        ),
    }
}

fn fixed2(value: Option<f64>) -> String {
    value.map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"))
}

/// `robustness.md`: the study's settings and one table row per configuration.
pub fn study_markdown(result: &StudyResult) -> String {
    let study = &result.study;
    let sim = &result.simulation;
    let mut text = format!(
        "# Robustness study: scenario `{}`, study `{}`\n\n\
         {} configurations × {} runs = {} closed-loop runs; seed {}; parameter draws {}; \
         {} s simulated per run (RK4 step {} s, controller every {} s, settled metrics after {} s).\n\n\
         Each cell is median / 95th percentile / worst over the completed runs ({}). \
         \"> bound\": runs whose settled max |e_x| or |e_y| exceeds {} m, diverged runs included.\n\n",
        result.scenario,
        study.source,
        study.configurations.len(),
        study.runs,
        study.total_runs(),
        study.seed,
        study.distribution.name(),
        trim_decimal(format!("{:.3}", sim.duration)),
        sim.step,
        sim.control_period.unwrap_or(sim.step),
        sim.settling_time,
        QUANTILE_DEFINITION,
        study.error_bound,
    );
    text.push_str(
        "| configuration | perturbation | objective | settled max position error (m) | \
         max heading error, whole run (rad) | peak torque (N m) | diverged | > bound |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in &result.configurations {
        text.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |\n",
            r.configuration.name,
            markdown_cell(&describe(&r.configuration)),
            triple(r.objective, sci),
            triple(r.settled_max_position_error, sci),
            triple(r.max_abs_error[2], sci),
            triple(r.peak_torque, fixed2),
            r.diverged,
            r.runs,
            r.exceeded,
            r.runs,
        ));
    }
    text
}

/// `envelope.csv`: the time grid, then for each configuration its 5th percentile, median and
/// 95th percentile of |(e_x, e_y)| (m) over all runs; `inf` where diverged runs reach the
/// percentile.
pub fn envelope_csv(result: &StudyResult) -> String {
    let mut text = String::from("t");
    for r in &result.configurations {
        let name = &r.configuration.name;
        text.push_str(&format!(",{name}_p5,{name}_median,{name}_p95"));
    }
    text.push('\n');
    for (j, t) in result.envelope_times.iter().enumerate() {
        // The grid times j·Δ to the nanosecond, without binary round-off noise (0.15, not
        // 0.15000000000000002).
        text.push_str(&trim_decimal(format!("{t:.9}")));
        for r in &result.configurations {
            let e = &r.envelope;
            for v in [e.p5[j], e.median[j], e.p95[j]] {
                if v.is_infinite() {
                    text.push_str(",inf");
                } else {
                    text.push_str(&format!(",{v:e}"));
                }
            }
        }
        text.push('\n');
    }
    text
}
