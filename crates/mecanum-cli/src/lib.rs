//! # mecanum-cli
//!
//! The `mecanum` command line over the `mecanum` library: one module per subcommand
//! ([`commands`]), the error every command returns ([`CliError`]), the one place where the
//! library's typed errors become exit statuses and messages ([`exit`]), and the one progress
//! bar the long commands draw ([`progress`]).
//!
//! The command-line contract (arguments, outputs, exit statuses) is `docs/interfaces.md`.

pub mod cli_error;
pub mod commands;
pub mod exit;
pub mod progress;

pub use cli_error::CliError;
