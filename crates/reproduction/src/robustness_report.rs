//! The "Robustness" and "Sampled-data control" sections of `report.md`, from the record in
//! `results.json` (the library's own tables are in `robustness/robustness.md` and
//! `robustness/sampled_data.md`; these are the report's summary of them).

use std::fmt::Write as _;

use mecanum::robustness::{DesignOutcome, Percentiles};

use crate::markdown::{cell, sci};
use crate::robustness::{DIRECTORY, RobustnessRecord};

/// "median / p95 / worst" of a summary, or "—" when no run completed.
fn spread(summary: Option<&Percentiles>) -> String {
    summary.map_or_else(
        || "—".to_owned(),
        |s| format!("{} / {} / {}", sci(s.median), sci(s.p95), sci(s.worst)),
    )
}

fn percent(share: f64) -> String {
    format!("{:.1} %", 100.0 * share)
}

/// Both sections.
pub(crate) fn sections(s: &mut String, record: &RobustnessRecord) {
    robustness_section(s, record);
    sampled_data_section(s, record);
}

fn link(name: &str) -> String {
    format!("[`{DIRECTORY}/{name}`]({DIRECTORY}/{name})")
}

fn robustness_section(s: &mut String, r: &RobustnessRecord) {
    let _ = writeln!(s, "## Robustness\n");
    let _ = writeln!(
        s,
        "The built-in Monte Carlo study of `mecanum robustness` (`fixtures/robustness/default.toml`) on the {} scenario with the paper's Q/R: every run is a full closed-loop simulation of a perturbed plant under the controller designed on the nominal robot, sampled every {} with a zero-order hold; {} runs per configuration, seed {}, each run drawing from its own random stream (the results do not depend on the thread count). Settled: over [{} s, T]. Each cell is median / 95th percentile / worst over the completed runs (nearest rank: every value is a run that happened); \"over bound\": settled max |e_x| or |e_y| above {} m, diverged runs included.\n",
        r.scenario,
        r.control_period
            .map_or_else(|| "step".to_owned(), |t| format!("{} ms", sci(t * 1e3))),
        r.runs_per_configuration,
        r.seed,
        sci(r.settling_time),
        sci(r.error_bound)
    );
    let _ = writeln!(
        s,
        "| configuration | perturbation | objective | settled max position error (m) | settled max \\|e_θ\\| (rad) | peak \\|τ\\| (N m) | diverged | over bound |\n|---|---|---|---|---|---|---|---|"
    );
    for c in &r.configurations {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} ({}) | {} |",
            c.name,
            cell(&c.description),
            spread(c.objective.as_ref()),
            spread(c.settled_max_position_error.as_ref()),
            spread(c.settled_max_heading_error.as_ref()),
            spread(c.peak_torque.as_ref()),
            percent(c.diverged_share),
            c.diverged,
            percent(c.exceeded_share)
        );
    }
    if let (Some(nominal), Some(worst)) = (
        r.configurations.first().and_then(|c| c.objective),
        r.configurations
            .iter()
            .filter_map(|c| c.objective.map(|o| (c, o)))
            .max_by(|a, b| a.1.worst.total_cmp(&b.1.worst)),
    ) {
        let diverged: usize = r.configurations.iter().map(|c| c.diverged).sum();
        let total: usize = r.configurations.iter().map(|c| c.runs).sum();
        let _ = writeln!(
            s,
            "\n{} of the {total} runs diverged. The worst objective of any configuration is {}'s, {} ({:.1}× the nominal median {}).",
            if diverged == 0 {
                "None".to_owned()
            } else {
                diverged.to_string()
            },
            worst.0.name,
            sci(worst.1.worst),
            worst.1.worst / nominal.median,
            sci(nominal.median)
        );
    }
    let _ = writeln!(
        s,
        "\nFigures: error envelopes (5th–95th percentile and median of |(e_x, e_y)| over time) {}; box plots {}. Full tables: {}, {} (every statistic), {}.\n",
        r.files
            .iter()
            .filter(|f| f.starts_with("envelope-"))
            .map(|f| link(f))
            .collect::<Vec<_>>()
            .join(", "),
        r.files
            .iter()
            .filter(|f| f.starts_with("boxplot-"))
            .map(|f| link(f))
            .collect::<Vec<_>>()
            .join(", "),
        link("robustness.md"),
        link("robustness.json"),
        link("envelope.csv")
    );
}

/// ρ, objective, settled position error and peak torque of one design, as four cells.
fn design_cells(o: &DesignOutcome) -> String {
    let diverged = o.diverged_at.map(|t| format!("diverged at {} s", sci(t)));
    let or_diverged =
        |v: Option<f64>| v.map_or_else(|| diverged.clone().unwrap_or_else(|| "—".to_owned()), sci);
    format!(
        "{:.4} | {} | {} | {}",
        o.spectral_radius,
        or_diverged(o.objective),
        or_diverged(o.settled_max_position_error),
        or_diverged(o.peak_torque)
    )
}

fn sampled_data_section(s: &mut String, r: &RobustnessRecord) {
    let _ = writeln!(s, "## Sampled-data control\n");
    let _ = writeln!(
        s,
        "The nominal {} run with the controller sampled every T (zero-order hold), its inner LQR designed from the continuous Riccati equation (equation 27, the paper's design, then simply sampled) or from the discrete one on the exactly discretized wheel-space model at T. ρ: spectral radius of the sampled inner loop A_d − B_d K (stable when ρ < 1). The periods are the study's defaults plus the two step multiples that bracket the continuous design's breakdown period.\n",
        r.scenario
    );
    let _ = writeln!(
        s,
        "| T (ms) | continuous ρ | objective | settled max position error (m) | peak \\|τ\\| (N m) | discrete ρ | objective | settled max position error (m) | peak \\|τ\\| (N m) |\n|---|---|---|---|---|---|---|---|---|"
    );
    for row in &r.sampled_data {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            sci(row.period * 1e3),
            design_cells(&row.continuous),
            design_cells(&row.discrete)
        );
    }
    let unstable: Vec<String> = r
        .sampled_data
        .iter()
        .filter(|row| row.discrete.spectral_radius >= 1.0)
        .map(|row| format!("{} ms", sci(row.period * 1e3)))
        .collect();
    let discrete = if unstable.is_empty() {
        "the discrete design's inner loop is stable at every period".to_owned()
    } else {
        format!(
            "the discrete design's inner loop is unstable at {}",
            unstable.join(", ")
        )
    };
    let stable_but_diverged: Vec<String> = r
        .sampled_data
        .iter()
        .filter(|row| row.continuous.spectral_radius < 1.0 && row.continuous.diverged_at.is_some())
        .map(|row| format!("{} ms", sci(row.period * 1e3)))
        .collect();
    let outer = if stable_but_diverged.is_empty() {
        String::new()
    } else {
        format!(
            " At {} the continuous design's inner loop alone is still stable (ρ < 1) but the run diverges: ρ < 1 of the inner loop does not make the whole sampled loop stable (the kinematic outer loop is sampled too, and the plant is nonlinear).",
            stable_but_diverged.join(", ")
        )
    };
    let nominal = r.configurations.first().and_then(|c| c.objective);
    let same_period = r.sampled_data.iter().find(|row| {
        r.control_period
            .is_some_and(|t| (row.period - t).abs() <= 1e-12 * t)
    });
    let cross_check = match (
        nominal,
        same_period.and_then(|row| row.continuous.objective),
    ) {
        (Some(n), Some(c)) if (n.median - c).abs() <= 1e-9 * c.abs() => format!(
            " The continuous design's run at {} ms is the robustness study's nominal configuration, and both give the objective {}.",
            sci(same_period.map_or(0.0, |row| row.period) * 1e3),
            sci(c)
        ),
        _ => String::new(),
    };
    let _ = writeln!(
        s,
        "\n{}; {discrete}.{outer}{cross_check} Files: {}, {}.\n",
        match r.continuous_breakdown_period {
            Some(t) => format!(
                "The continuous design's sampled inner loop becomes unstable (ρ = 1) at T* = {} ms",
                sci(t * 1e3)
            ),
            None =>
                "The continuous design's sampled inner loop stays stable up to the search limit"
                    .to_owned(),
        },
        link("sampled_data.md"),
        link("sampled_data.json")
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robustness::sample_record;

    #[test]
    fn sections_show_statistics_divergence_breakdown_and_links() {
        let record = sample_record();
        let mut s = String::new();
        robustness_section(&mut s, &record);
        sampled_data_section(&mut s, &record);
        // Median / p95 / worst of the nominal objective; the all-diverged configuration has no
        // statistics but its share.
        assert!(s.contains("| nominal | none | 2.000e-3 / 2.000e-3 / 2.000e-3 |"));
        assert!(s.contains("| wild | none | — | — | — | — | 100.0 % (10) | 100.0 % |"));
        assert!(s.contains("10 of the 20 runs diverged"));
        assert!(s.contains("(robustness/envelope-nominal.svg)"));
        assert!(s.contains("(robustness/boxplot-objective.svg)"));
        assert!(s.contains("| 97.00 | 1.0030 | diverged at 2.261 s |"));
        assert!(s.contains("T* = 96.80 ms"));
        assert!(s.contains("stable at every period"));
        // The study's nominal run at its 10 ms period is the continuous design's 10 ms row.
        assert!(s.contains("both give the objective 2.000e-3"));
    }
}
