//! The errors of reading an identification log and of fitting it.

use thiserror::Error;

/// A log that cannot be read: every variant names the file, and where it applies the line
/// (1-based, the header is line 1) and the column.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LogError {
    /// The file cannot be read (missing, unreadable, not UTF-8).
    #[error("{file}: cannot read the log: {message}")]
    Read {
        /// The log's name as given.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// The file is larger than [`MAX_LOG_BYTES`](super::log::MAX_LOG_BYTES).
    #[error("{file}: the log is larger than {limit} bytes (64 MiB); split it into several logs")]
    TooLarge {
        /// The log's name.
        file: String,
        /// The bound, bytes.
        limit: u64,
    },
    /// No header row (an empty file, or only blank and `#` lines).
    #[error(
        "{file}: no header row: expected a CSV header naming the columns t, phi_1 .. phi_4, tau_1 .. tau_4 (any order; gyro_z optional)"
    )]
    NoHeader {
        /// The log's name.
        file: String,
    },
    /// A required column is not in the header.
    #[error(
        "{file}: line {line}: the header has no column `{column}` (required: t, phi_1, phi_2, phi_3, phi_4, tau_1, tau_2, tau_3, tau_4; found: {found})"
    )]
    MissingColumn {
        /// The log's name.
        file: String,
        /// The header's line.
        line: usize,
        /// The missing column.
        column: String,
        /// The header's columns, comma-separated.
        found: String,
    },
    /// A column name appears twice in the header.
    #[error("{file}: line {line}: the header names column `{column}` twice")]
    DuplicateColumn {
        /// The log's name.
        file: String,
        /// The header's line.
        line: usize,
        /// The repeated name.
        column: String,
    },
    /// A row has a different number of fields than the header.
    #[error("{file}: line {line}: {found} fields, expected {expected} (one per header column)")]
    FieldCount {
        /// The log's name.
        file: String,
        /// The row's line.
        line: usize,
        /// Fields in the row.
        found: usize,
        /// Columns in the header.
        expected: usize,
    },
    /// A field of a used column is not a finite number (text, NaN or infinite).
    #[error("{file}: line {line}, column `{column}`: {text:?} is not a finite number")]
    NotFinite {
        /// The log's name.
        file: String,
        /// The row's line.
        line: usize,
        /// The column's name.
        column: String,
        /// The field as written.
        text: String,
    },
    /// A time that is not greater than the previous row's.
    #[error(
        "{file}: line {line}, column `t`: t = {t} is not greater than the previous row's t = {previous}: times must be strictly increasing"
    )]
    TimeNotIncreasing {
        /// The log's name.
        file: String,
        /// The row's line.
        line: usize,
        /// Its time.
        t: f64,
        /// The previous row's time.
        previous: f64,
    },
    /// Fewer rows than a fit needs.
    #[error(
        "{file}: {found} samples, expected at least {needed} (and at least {min_duration} s of log: the differentiator's window is {window} s)"
    )]
    TooFewSamples {
        /// The log's name.
        file: String,
        /// Rows found.
        found: usize,
        /// Rows needed.
        needed: usize,
        /// The shortest usable log, s.
        min_duration: f64,
        /// The differentiator's window, s.
        window: f64,
    },
    /// Too few samples inside one differentiator window somewhere in the log.
    #[error(
        "{file}: line {line}: only {found} samples within ±{half_window} s of t = {t}, expected at least {needed}: sample at {min_rate} Hz or faster"
    )]
    TooSparse {
        /// The log's name.
        file: String,
        /// The line of the sample at the window's centre.
        line: usize,
        /// Its time, s.
        t: f64,
        /// Samples found in the window.
        found: usize,
        /// Samples needed.
        needed: usize,
        /// Half the window, s.
        half_window: f64,
        /// The slowest even sampling rate that fills a window, Hz.
        min_rate: f64,
    },
    /// The log is shorter in time than the fit needs.
    #[error(
        "{file}: the log spans {duration} s, expected at least {min_duration} s (the differentiator's window is {window} s)"
    )]
    TooShort {
        /// The log's name.
        file: String,
        /// Its span, s.
        duration: f64,
        /// The shortest usable log, s.
        min_duration: f64,
        /// The differentiator's window, s.
        window: f64,
    },
}

/// Why a fit was not made, or was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IdentifyError {
    /// The robot's model cannot be identified (`paper-lagrangian`, `as-printed`).
    #[error("robot.model = {model:?} cannot be identified: {reason}")]
    UnidentifiableModel {
        /// The model's name.
        model: String,
        /// Why.
        reason: String,
    },
    /// An unknown `--fix` key or a bad value.
    #[error("--fix {given:?}: {reason}")]
    BadFix {
        /// The argument as given.
        given: String,
        /// What was expected.
        reason: String,
    },
    /// The data cannot separate a parameter: names it and the excitation that would.
    #[error("the log cannot separate {parameters}: {reason}. {advice}")]
    WeakData {
        /// The parameters, in words.
        parameters: String,
        /// Rank or condition number found and the bound.
        reason: String,
        /// What motion would separate them.
        advice: String,
    },
    /// The fitted values give no valid robot (a mass or inertia ≤ 0).
    #[error(
        "the fit gives {parameter} = {value:.6e} ± {std_error:.2e}, expected a value > 0: {advice}"
    )]
    OutOfDomain {
        /// The scenario parameter.
        parameter: &'static str,
        /// Its fitted value.
        value: f64,
        /// Its standard error.
        std_error: f64,
        /// What would help.
        advice: String,
    },
    /// A log unusable for the fit (too sparse for the differentiator).
    #[error(transparent)]
    Log(#[from] LogError),
    /// The linear algebra failed (an SVD that did not converge, non-finite numbers).
    #[error("numerical failure in the fit: {0}")]
    Numerical(String),
}
