//! The reproduction of the paper's results behind `cargo xtask reproduce`: every number the
//! paper reports (section 4, abstract and conclusion), the tuning of Q and R with the paper's
//! ACO and two reference tuners, the ablations, the sensitivity study, the robustness study
//! and the sampled-data comparison, written as `report.md`, `results.json` and SVG figures,
//! and the golden comparison of `--check`.
//!
//! The `xtask` binary is only its command-line front: it parses the arguments and calls
//! [`reproduce`]. See `docs/reproduction.md` for what runs and every choice the paper leaves
//! open.

mod analysis;
mod figures;
mod golden;
mod markdown;
mod paper;
mod readme;
mod report;
mod results;
mod robustness;
mod robustness_report;
mod runs;
mod sensed;
mod sensed_report;
mod settled_levels;
#[cfg(test)]
mod test_support;
mod timings;
mod tracks;
mod tuning;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};

use crate::timings::{Timings, process_cpu_seconds};

/// What a reproduction does with its numbers besides writing them under the output directory.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Mode {
    /// Refresh the README block and the committed figure (`cargo xtask reproduce`).
    #[default]
    Write,
    /// Compare the numbers with `fixtures/golden/` and the README block and committed figure
    /// with this run's; nothing under version control is written (`--check`).
    Check,
    /// Rewrite `fixtures/golden/` with this run's numbers, then as [`Mode::Write`] (`--bless`).
    Bless,
}

/// What `cargo xtask reproduce` was asked to do.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Options {
    /// What is done with the numbers.
    pub mode: Mode,
    /// Output directory (default: `target/reproduce` under the workspace root).
    pub out: Option<PathBuf>,
}

/// Why a reproduction could not be completed.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// The output directory cannot be used: bad input (the command line's `--out`), found
    /// before anything runs.
    #[error(transparent)]
    UnusableOutput(#[from] UnusableOutput),
    /// A run, a study or a file of the reproduction failed.
    #[error(transparent)]
    Run(#[from] anyhow::Error),
}

/// The output directory cannot be created or written: bad input (the command line's `--out`),
/// not a failure of the run. Returned (inside the `anyhow::Error`) before anything runs, so that
/// the front can tell it apart and exit with status 2.
#[derive(Debug)]
pub struct UnusableOutput {
    /// The directory asked for.
    pub path: PathBuf,
    /// Why it cannot be used.
    pub source: std::io::Error,
}

impl std::fmt::Display for UnusableOutput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "--out {}: cannot be used as the output directory ({}); expected a directory that can be created and written",
            self.path.display(),
            self.source
        )
    }
}

impl std::error::Error for UnusableOutput {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// Creates `out` and checks that a file can be written in it (a probe file, removed again), so
/// that an unusable directory is reported before minutes of work rather than after.
fn prepare_output(out: &Path) -> Result<(), UnusableOutput> {
    let unusable = |source| UnusableOutput {
        path: out.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(out).map_err(unusable)?;
    let probe = out.join(".reproduce-write-probe");
    std::fs::write(&probe, b"").map_err(unusable)?;
    std::fs::remove_file(&probe).map_err(unusable)
}

/// Runs the reproduction of the workspace at `root`; `Ok(false)` when [`Mode::Check`] found
/// differences.
///
/// # Errors
/// [`ReproduceError::UnusableOutput`] for an output directory that cannot be used (before
/// anything runs), [`ReproduceError::Run`] for a run or a file that failed.
pub fn reproduce(root: &Path, args: &Options) -> Result<bool, ReproduceError> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("target").join("reproduce"));
    prepare_output(&out)?;
    Ok(run_and_compare(root, &out, args.mode)?)
}

/// [`reproduce`] once its output directory is known to be usable.
fn run_and_compare(root: &Path, out: &Path, mode: Mode) -> Result<bool> {
    let total = Instant::now();
    let out = out.to_path_buf();
    println!(
        "cargo xtask reproduce: {} rayon threads",
        rayon::current_num_threads()
    );
    let mut timings = Timings::default();

    let base = timings.time("load the scenarios", || tracks::Scenarios::load(root))?;
    timings.time("one closed-loop run (circle, 15.7 s, metrics only)", || {
        base.time_one_run()
    })?;
    let fixed = timings.time(
        "paper Q/R, ablations and sensitivity (closed-loop runs)",
        || Ok(runs::run_fixed(&base)),
    )?;
    let tuned = tuning::run_all(&base, &mut timings)?;
    let tuned_runs = timings.time("tuned Q/R on the full trajectories", || {
        Ok(runs::run_tuned(&base, &tuned))
    })?;
    let robustness_run = robustness::run(&base.circle, &mut timings)?;
    let robustness_files = robustness::write_files(&out, &robustness_run)?;
    let robustness = robustness::RobustnessRecord::new(&robustness_run, robustness_files);
    let mut results = results::Results::assemble(&base, &fixed, &tuned, &tuned_runs, robustness)?;
    results.sensed = timings.time("the paper's runs with realistic sensors", || {
        sensed::run(&base)
    })?;

    let figure_files = timings.time("figures (SVG)", || {
        figures::write_all(&out, &fixed, &tuned_runs, &tuned)
    })?;
    let json = results.to_json()?;
    mecanum_output::write_atomically(&out.join("results.json"), json.as_bytes())
        .context("writing results.json")?;

    let golden_path = root
        .join("fixtures")
        .join("golden")
        .join("reproduction.json");
    let now = golden::Golden::from_results(&results);
    let mut ok = true;
    let readme_block = readme::block(&results);
    let committed_figure = root.join("docs").join("figures").join(readme::FIGURE_NAME);
    let generated_figure = out.join(readme::FIGURE_NAME);
    if mode == Mode::Check {
        let golden = golden::Golden::read(&golden_path)?;
        let differences = golden.compare(&now);
        if differences.is_empty() {
            println!(
                "golden: {} numbers agree with {}",
                now.len(),
                golden_path.display()
            );
        } else {
            ok = false;
            eprintln!("{}", golden::format_differences(&differences, &golden_path));
        }
        for problem in readme::check(
            &root.join("README.md"),
            &readme_block,
            &committed_figure,
            &generated_figure,
        )? {
            ok = false;
            eprintln!("stale: {problem}");
        }
    } else {
        if mode == Mode::Bless {
            now.write(&golden_path)?;
            println!("blessed {} ({} numbers)", golden_path.display(), now.len());
        }
        readme::update(
            &root.join("README.md"),
            &readme_block,
            &committed_figure,
            &generated_figure,
        )?;
    }
    timings.record("total (wall clock)", total.elapsed().as_secs_f64());
    if let Some(cpu) = process_cpu_seconds() {
        timings.record("total CPU time, all threads (user + system)", cpu);
    }
    let report = report::render(&results, &timings, &figure_files);
    mecanum_output::write_atomically(&out.join("report.md"), report.as_bytes())
        .context("writing report.md")?;
    println!("report: {}", out.join("report.md").display());
    println!("output: {}", out.display());
    if mode == Mode::Check && !ok {
        eprintln!(
            "cargo xtask reproduce --check: FAILED (see the differences above; `cargo xtask reproduce --bless` rewrites the golden file)"
        );
    } else if mode == Mode::Check {
        println!("cargo xtask reproduce --check: OK");
    }
    Ok(ok)
}
