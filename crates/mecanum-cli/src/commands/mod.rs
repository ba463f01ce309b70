//! One module per subcommand of the `mecanum` binary; each exposes its clap arguments and a
//! `run` function that returns a [`crate::CliError`] instead of exiting (its exit status is
//! decided in [`crate::exit`]).

pub mod compare_tuners;
pub mod design;
pub mod excite;
pub mod gates;
pub mod identify;
pub mod kinematics;
pub mod lqr;
pub mod output_options;
pub mod robustness;
pub mod simulate;
pub mod tune;
pub mod tuned_scenarios;
