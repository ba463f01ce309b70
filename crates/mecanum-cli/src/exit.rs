//! The exit-code policy of every `mecanum` command, in one place (`docs/interfaces.md`,
//! "The binary"): bad input, an unusable `--out` included, exits [`BAD_INPUT`] (2); a failure
//! at run time exits [`RUNTIME_FAILURE`] (1). The library's typed errors become a
//! [`CliError`] of the right kind here and nowhere else, so that a command only writes `?`.
//!
//! What counts as a failure at run time: a simulation that diverges, a study or search in
//! which every candidate failed (or the best one fails again), a perturbed plant the model
//! rejects, another run holding the lock of `--out`, an output file that cannot be written or
//! put in place, standard output that cannot be written. Everything else the library refuses
//! is caused by the arguments or the input files, and is bad input.

use std::io::Write as _;
use std::process::ExitCode;

use mecanum::comparison::ComparisonError;
use mecanum::design::{DesignError, GainsFileError};
use mecanum::identify::{IdentifyError, LogError};
use mecanum::lqr_problem::LqrProblemError;
use mecanum::robustness::{RenderError, RobustnessError, StudyError};
use mecanum::scenario::{ScenarioError, ScenarioRunError};
use mecanum::tuning::TuningError;
use mecanum_output::OutputError;

use crate::CliError;

/// Exit status of bad input: arguments, files, values, an unusable `--out`.
pub const BAD_INPUT: u8 = 2;
/// Exit status of a failure at run time.
pub const RUNTIME_FAILURE: u8 = 1;

impl CliError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) => BAD_INPUT,
            Self::Runtime(_) => RUNTIME_FAILURE,
        }
    }
}

/// Ends a command: nothing on success; on an error its message after `error: ` on standard
/// error, and its exit status.
pub fn finish(result: Result<(), CliError>) -> ExitCode {
    // What is still buffered must reach standard output too: a failure there is the command's.
    let result = result.and_then(|()| std::io::stdout().flush().map_err(|e| stdout_error(&e)));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Not `eprintln!`, which panics when standard error cannot be written: the status
            // still tells what happened.
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Ends a command line clap could not parse: help and version go to standard output with
/// success; a usage error is bad input.
pub fn usage(error: &clap::Error) -> ExitCode {
    let code = if error.use_stderr() { BAD_INPUT } else { 0 };
    // Nothing better can be done if even this message cannot be printed.
    let _ = error.print();
    ExitCode::from(code)
}

/// The error of a failed write to standard output (a closed pipe, a full disk): run time.
pub fn stdout_error(error: &std::io::Error) -> CliError {
    CliError::runtime(format!("cannot write to standard output: {error}"))
}

/// Standard output, locked, once it is known to be open: a closed standard output
/// (`mecanum ... >&-`) loses the output, so it is a failure at run time like any other.
///
/// Two ways it shows, both checked: the descriptor is closed (duplicating it fails), or the
/// standard library's start-up code found it closed and put `/dev/null` there, opened for
/// reading and writing ([`closed_before_start_up`]); Rust's standard library would otherwise
/// drop every write to it without an error.
///
/// # Errors
/// [`CliError::Runtime`] when standard output is closed.
pub fn stdout() -> Result<std::io::StdoutLock<'static>, CliError> {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd as _;
        let descriptor = std::io::stdout()
            .as_fd()
            .try_clone_to_owned()
            .map_err(|e| stdout_error(&e))?;
        // What start-up left on descriptor 1 does not change: asked once per process.
        static CLOSED_BEFORE_START_UP: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        if *CLOSED_BEFORE_START_UP.get_or_init(|| closed_before_start_up(descriptor)) {
            return Err(stdout_error(&std::io::Error::from_raw_os_error(
                rustix::io::Errno::BADF.raw_os_error(),
            )));
        }
    }
    Ok(std::io::stdout().lock())
}

/// Whether `descriptor` (a duplicate of standard output) is the `/dev/null` that Rust's
/// start-up code opens, read-write, on a standard descriptor that was closed when the
/// program started. A shell's `> /dev/null` opens it write-only, so the two are told apart
/// by the access mode; only `1<> /dev/null`, which nobody writes to keep a result, is taken
/// for a closed output too.
#[cfg(unix)]
fn closed_before_start_up(descriptor: std::os::fd::OwnedFd) -> bool {
    use std::os::unix::fs::{FileTypeExt as _, MetadataExt as _};
    let read_write = rustix::fs::fcntl_getfl(&descriptor)
        .is_ok_and(|flags| flags & rustix::fs::OFlags::RWMODE == rustix::fs::OFlags::RDWR);
    let Ok(metadata) = std::fs::File::from(descriptor).metadata() else {
        return false;
    };
    let null = std::fs::metadata("/dev/null")
        .is_ok_and(|null| null.file_type().is_char_device() && null.rdev() == metadata.rdev());
    read_write && metadata.file_type().is_char_device() && null
}

/// `print!` that returns a [`CliError`] (a failure at run time) instead of panicking when
/// standard output cannot be written (`mecanum ... > /dev/full`, a closed pipe, `>&-`).
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        $crate::exit::stdout().and_then(|mut stdout| {
            ::std::write!(stdout, $($arg)*).map_err(|e| $crate::exit::stdout_error(&e))
        })
    }};
}

/// `println!` that returns a [`CliError`] instead of panicking, like [`out!`].
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        $crate::exit::stdout().and_then(|mut stdout| {
            ::std::writeln!(stdout, $($arg)*).map_err(|e| $crate::exit::stdout_error(&e))
        })
    }};
}

impl From<LogError> for CliError {
    /// Every fault of an identification log is bad input.
    fn from(error: LogError) -> Self {
        Self::input(error.to_string())
    }
}

impl From<IdentifyError> for CliError {
    /// A bad `--fix`, an unidentifiable model or a log too sparse are bad input; data too weak
    /// to separate a parameter, or a fit that fails, are failures at run time.
    fn from(error: IdentifyError) -> Self {
        match error {
            IdentifyError::BadFix { .. }
            | IdentifyError::UnidentifiableModel { .. }
            | IdentifyError::Log(_) => Self::input(error.to_string()),
            IdentifyError::WeakData { .. }
            | IdentifyError::OutOfDomain { .. }
            | IdentifyError::Numerical(_) => Self::runtime(error.to_string()),
        }
    }
}

impl From<ScenarioError> for CliError {
    /// Every fault of a scenario file is bad input.
    fn from(error: ScenarioError) -> Self {
        Self::input(error.to_string())
    }
}

impl From<ScenarioRunError> for CliError {
    /// Divergence is a failure at run time; a rejected setting or a failed LQR design is caused
    /// by the scenario's values, hence bad input.
    fn from(error: ScenarioRunError) -> Self {
        if error.is_divergence() {
            Self::runtime(error.to_string())
        } else {
            Self::input(error.to_string())
        }
    }
}

impl From<DesignError> for CliError {
    /// A scenario without gains is bad input; a refused design is as [`ScenarioRunError`].
    fn from(error: DesignError) -> Self {
        match error {
            DesignError::NotHybridLqr { .. } => Self::input(error.to_string()),
            DesignError::Failed(error) => Self::from(error),
        }
    }
}

impl From<TuningError> for CliError {
    /// A search in which every candidate failed (or the best one fails again) is a failure at
    /// run time; every other refusal comes from the arguments or the scenario files.
    fn from(error: TuningError) -> Self {
        match error {
            TuningError::AllCandidatesFailed { .. } | TuningError::NotReproducible { .. } => {
                Self::runtime(error.to_string())
            }
            _ => Self::input(error.to_string()),
        }
    }
}

impl From<LqrProblemError> for CliError {
    /// Every fault of an lqr problem file is bad input.
    fn from(error: LqrProblemError) -> Self {
        Self::input(error.to_string())
    }
}

impl From<StudyError> for CliError {
    /// Every fault of a study file is bad input.
    fn from(error: StudyError) -> Self {
        Self::input(error.to_string())
    }
}

impl From<RobustnessError> for CliError {
    /// Every failure before the runs start is caused by the scenario or the study file; a
    /// perturbed plant the model rejects is a failure at run time.
    fn from(error: RobustnessError) -> Self {
        match error {
            RobustnessError::Plant { .. } => Self::runtime(error.to_string()),
            _ => Self::input(error.to_string()),
        }
    }
}

impl From<RenderError> for CliError {
    /// A study's document or figure that cannot be rendered, after the runs: run time.
    fn from(error: RenderError) -> Self {
        Self::runtime(error.to_string())
    }
}

impl From<ComparisonError> for CliError {
    /// A run without any successful candidate is a failure at run time; everything else comes
    /// from the arguments or the scenario files (a tuning error as for `tune`).
    fn from(error: ComparisonError) -> Self {
        match error {
            ComparisonError::AllCandidatesFailed { .. } => Self::runtime(error.to_string()),
            ComparisonError::Tuning(e) => e.into(),
            _ => Self::input(error.to_string()),
        }
    }
}

impl From<GainsFileError> for CliError {
    /// A gains file that cannot be read or is malformed is bad input.
    fn from(error: GainsFileError) -> Self {
        Self::input(error.to_string())
    }
}

impl From<OutputError> for CliError {
    /// An unusable `--out`, a file there that the set must not replace (the user's, changed
    /// or never written by the command, without `--force`) and one of the command's inputs at
    /// an output's name are bad input; a busy `--out` (another run's lock: contention between
    /// runs) and a file that cannot be written or put in place are failures at run time.
    fn from(error: OutputError) -> Self {
        match error {
            OutputError::Unusable(message)
            | OutputError::Changed(message)
            | OutputError::Input(message) => Self::Input(message),
            OutputError::Busy(message) | OutputError::Write(message) => Self::Runtime(message),
        }
    }
}

#[cfg(test)]
mod tests;
