//! `cargo xtask`: project automation. Its main job is `cargo xtask reproduce`, which
//! reproduces every number the paper reports (section 4, abstract and conclusion), tunes Q and
//! R with the paper's ACO and two reference tuners, runs the ablations, the sensitivity
//! study, the robustness study and the sampled-data comparison, and writes `report.md`,
//! `results.json` and SVG figures under `target/reproduce/`.
//!
//! - `cargo xtask reproduce`: run everything, write the outputs, refresh the README block
//!   and the committed figure in `docs/figures/`.
//! - `cargo xtask reproduce --check`: run everything, compare with `fixtures/golden/` (and the
//!   README block and committed figure) and fail with a readable difference.
//! - `cargo xtask reproduce --bless`: run everything and rewrite the golden file.
//! - `cargo xtask render [DIR]...`: the SVG figures of `docs/figures/` (and of each `DIR`) as
//!   PNG under `target/render/`, for a quick look.
//!
//! See `docs/reproduction.md` for what runs and every choice the paper leaves open.

mod analysis;
mod figures;
mod golden;
mod paper;
mod readme;
mod render;
mod report;
mod results;
mod robustness;
mod robustness_report;
mod runs;
mod tuning;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

/// Project automation for the mecanum workspace.
#[derive(Debug, Parser)]
#[command(name = "xtask")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Reproduce the paper's results: report.md, results.json and figures under target/reproduce/.
    #[command(name = "reproduce")]
    Reproduce(ReproduceArgs),
    /// Render the SVG figures (docs/figures and the given directories) to PNG under target/render.
    #[command(name = "render")]
    Render(render::RenderArgs),
}

#[derive(Debug, clap::Args)]
struct ReproduceArgs {
    /// Compare the numbers with fixtures/golden/ and the README block and committed figure with
    /// this run's; exit with status 1 on any difference (nothing under version control is written).
    #[arg(long, conflicts_with = "bless")]
    check: bool,
    /// Rewrite fixtures/golden/ with this run's numbers (say why in the commit message).
    #[arg(long)]
    bless: bool,
    /// Output directory (default: target/reproduce under the workspace root).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Wall-clock time of each part of the reproduction, in the order they ran.
#[derive(Debug, Default)]
pub(crate) struct Timings {
    /// (part, seconds).
    pub(crate) parts: Vec<(String, f64)>,
}

impl Timings {
    /// Runs `f`, records its wall-clock time under `name` and prints it.
    fn time<T>(&mut self, name: &str, f: impl FnOnce() -> Result<T>) -> Result<T> {
        let start = Instant::now();
        let value = f()?;
        let seconds = start.elapsed().as_secs_f64();
        println!("  {name:<58} {seconds:>7.2} s");
        self.parts.push((name.to_owned(), seconds));
        Ok(value)
    }

    /// Records a time measured elsewhere.
    fn record(&mut self, name: &str, seconds: f64) {
        println!("  {name:<58} {seconds:>7.2} s");
        self.parts.push((name.to_owned(), seconds));
    }
}

/// CPU time of this process so far (user + system, all threads), s, from `/proc/self/stat`
/// (Linux; `None` elsewhere). It shows what the run costs on an idle machine when other jobs
/// share the cores: CPU time / 2 is the wall time on two idle cores.
fn process_cpu_seconds() -> Option<f64> {
    // Clock ticks per second of /proc's utime and stime: USER_HZ, 100 on every Linux ABI.
    const USER_HZ: f64 = 100.0;
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may contain spaces, hence the last ')'):
    // state is field 3, utime field 14, stime field 15.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / USER_HZ)
}

/// The workspace root: the parent of this crate's manifest directory.
fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Reproduce(args) => reproduce(&args),
        Command::Render(args) => render::render(&args, &workspace_root()).map(|()| true),
    };
    match outcome {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// Runs the reproduction; `Ok(false)` when `--check` found differences.
fn reproduce(args: &ReproduceArgs) -> Result<bool> {
    let total = Instant::now();
    let root = workspace_root();
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| root.join("target").join("reproduce"));
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    println!(
        "cargo xtask reproduce: {} rayon threads",
        rayon::current_num_threads()
    );
    let mut timings = Timings::default();

    let base = timings.time("load the scenarios", || runs::Scenarios::load(&root))?;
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
    let results = results::Results::assemble(&base, &fixed, &tuned, &tuned_runs, robustness)?;

    let figure_files = timings.time("figures (SVG)", || {
        figures::write_all(&out, &fixed, &tuned_runs, &tuned)
    })?;
    let json = results.to_json()?;
    mecanum::output::write_atomically(&out.join("results.json"), json.as_bytes())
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
    if args.check {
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
        if args.bless {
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
    mecanum::output::write_atomically(&out.join("report.md"), report.as_bytes())
        .context("writing report.md")?;
    println!("report: {}", out.join("report.md").display());
    println!("output: {}", out.display());
    if args.check && !ok {
        eprintln!(
            "cargo xtask reproduce --check: FAILED (see the differences above; `cargo xtask reproduce --bless` rewrites the golden file)"
        );
    } else if args.check {
        println!("cargo xtask reproduce --check: OK");
    }
    Ok(ok)
}
