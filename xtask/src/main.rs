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
//! Exit status: 0 on success, 1 when the run fails or `--check` finds a difference, 2 on bad
//! arguments or an output directory that cannot be used.
//!
//! Everything it runs is the library `mecanum-reproduction`; this binary only parses the
//! arguments. See `docs/reproduction.md` for what runs and every choice the paper leaves open.

mod render;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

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

/// The workspace root: the parent of this crate's manifest directory.
fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).to_path_buf()
}

fn main() -> ExitCode {
    // The output writer's cleanup on SIGINT, SIGTERM or SIGHUP (the libraries install no
    // handler of their own).
    mecanum_output::install_signal_handler();
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Reproduce(args) => reproduce(&args).map_err(Failure::Reproduce),
        Command::Render(args) => render::render(&args, &workspace_root())
            .map(|()| true)
            .map_err(Failure::Render),
    };
    match outcome {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(error) => {
            eprintln!("error: {error:#}");
            // Bad input (like clap's own argument errors) is 2; a failure of the run is 1.
            match error {
                Failure::Reproduce(mecanum_reproduction::ReproduceError::UnusableOutput(_)) => {
                    ExitCode::from(2)
                }
                Failure::Reproduce(mecanum_reproduction::ReproduceError::Run(_))
                | Failure::Render(_) => ExitCode::FAILURE,
            }
        }
    }
}

/// Why a subcommand failed: the reproduction's typed error, or the renderer's.
#[derive(Debug, thiserror::Error)]
enum Failure {
    #[error(transparent)]
    Reproduce(mecanum_reproduction::ReproduceError),
    #[error(transparent)]
    Render(anyhow::Error),
}

/// Runs the reproduction; `Ok(false)` when `--check` found differences.
fn reproduce(args: &ReproduceArgs) -> Result<bool, mecanum_reproduction::ReproduceError> {
    let mode = match (args.check, args.bless) {
        (true, _) => mecanum_reproduction::Mode::Check,
        (false, true) => mecanum_reproduction::Mode::Bless,
        (false, false) => mecanum_reproduction::Mode::Write,
    };
    let options = mecanum_reproduction::Options {
        mode,
        out: args.out.clone(),
    };
    mecanum_reproduction::reproduce(&workspace_root(), &options)
}
