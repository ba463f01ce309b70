//! # mecanum
//!
//! The application layer of the mecanum toolkit: scenario files (TOML), the command-line
//! subcommands of the `mecanum` binary, and the glue that turns a scenario into a robot model,
//! a trajectory, a controller and a simulation. The numerical work lives in the crates below:
//! `mecanum-model`, `mecanum-lqr`, `mecanum-trajectories`, `mecanum-sim` and `mecanum-aco`.
//!
//! Every SVG figure (a run's with `simulate --plot`: [`run_plots`]; the studies'; the
//! reproduction's) is drawn with the shared pieces of [`figure`].
//!
//! The command-line and file contract is documented in `docs/interfaces.md`.

pub mod cli_error;
pub mod commands;
pub mod comparison;
pub mod design;
pub mod figure;
pub mod output;
pub mod robustness;
pub mod run_plots;
pub mod scenario;
pub mod tuning;

pub use cli_error::CliError;

/// The README's Rust examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

/// docs/embedding.md's Rust examples, compiled and run as doc tests too.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/embedding.md")]
pub struct EmbeddingDoctests;
