//! # mecanum
//!
//! The application layer of the mecanum toolkit, as a library: scenario files (TOML) and the
//! glue that turns a scenario into a robot model, a trajectory, a controller and a simulation;
//! the tuning, robustness and tuner-comparison studies; the gains file. Each study returns its
//! files in memory (`mecanum_output::OutputFile`); writing them is `mecanum-output`'s. The
//! numerical work lives in the crates below: `mecanum-model`,
//! `mecanum-lqr`, `mecanum-trajectories`, `mecanum-sim` and `mecanum-aco`.
//!
//! The command line is another crate, `mecanum-cli` (the `mecanum` binary): this one knows
//! nothing of arguments or progress bars, and its errors carry no exit status. Each module
//! returns its own typed error (`scenario::ScenarioError`, `tuning::TuningError`,
//! `robustness::RenderError`, ...), and the command line decides what is bad input and what is
//! a failure at run time. Nothing in here installs a signal handler or ends the process.
//!
//! Every SVG figure (a run's with `simulate --plot`: [`run_plots`]; the studies'; the
//! reproduction's) is drawn with the shared pieces of [`figure`].
//!
//! The file contract is documented in `docs/interfaces.md`.

pub mod comparison;
pub mod design;
pub mod excite;
pub mod figure;
pub mod identify;
pub mod lqr_problem;
pub mod robustness;
pub mod run_plots;
pub mod scenario;
pub mod sensors;
pub mod source_text;
pub mod tuning;

/// The README's Rust examples, compiled and run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

/// docs/embedding.md's Rust examples, compiled and run as doc tests too.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/embedding.md")]
pub struct EmbeddingDoctests;
