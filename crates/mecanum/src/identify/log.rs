//! The identification log: a CSV file with a header row, columns in any order.
//!
//! Required columns: `t` (s, strictly increasing; uneven sampling is allowed), `phi_1` …
//! `phi_4` (wheel angles, rad, FL, FR, RL, RR, positive driving forward) and `tau_1` … `tau_4`
//! (wheel torques, N m, as the robot knows them). Optional: `gyro_z` (rad/s). Any other column
//! is ignored and named in [`IdentificationLog::ignored_columns`]. Blank lines and lines whose
//! first non-blank character is `#` are skipped. `mecanum simulate`'s `log.csv` is such a log.

use std::io::Read;
use std::path::Path;

use super::error::LogError;

/// The largest log accepted, bytes (checked while reading, so it holds for pipes too).
pub const MAX_LOG_BYTES: u64 = 64 * 1024 * 1024;

/// The fewest rows a log must have.
pub const MIN_SAMPLES: usize = 200;

/// The required columns, in the order of [`IdentificationLog`]'s fields.
pub const REQUIRED_COLUMNS: [&str; 9] = [
    "t", "phi_1", "phi_2", "phi_3", "phi_4", "tau_1", "tau_2", "tau_3", "tau_4",
];

/// The optional gyro column.
pub const GYRO_COLUMN: &str = "gyro_z";

/// One log, read and checked: every number finite, times strictly increasing, at least
/// [`MIN_SAMPLES`] rows.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentificationLog {
    source: String,
    t: Vec<f64>,
    phi: [Vec<f64>; 4],
    tau: [Vec<f64>; 4],
    gyro_z: Option<Vec<f64>>,
    ignored_columns: Vec<String>,
}

impl IdentificationLog {
    /// Reads the log at `path` (at most [`MAX_LOG_BYTES`]).
    ///
    /// # Errors
    /// [`LogError::Read`], [`LogError::TooLarge`], or as [`from_csv_str`](Self::from_csv_str).
    pub fn from_csv_path(path: &Path) -> Result<Self, LogError> {
        let file = path.display().to_string();
        let read_error = |e: std::io::Error| LogError::Read {
            file: file.clone(),
            message: e.to_string(),
        };
        let handle = std::fs::File::open(path).map_err(read_error)?;
        let mut bytes = Vec::new();
        handle
            .take(MAX_LOG_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(read_error)?;
        if bytes.len() as u64 > MAX_LOG_BYTES {
            return Err(LogError::TooLarge {
                file,
                limit: MAX_LOG_BYTES,
            });
        }
        let text = String::from_utf8(bytes).map_err(|_| LogError::Read {
            file: file.clone(),
            message: "the file is not UTF-8 text".to_owned(),
        })?;
        Self::from_csv_str(&text, &file)
    }

    /// Parses log text; `source` names it in messages.
    ///
    /// # Errors
    /// A [`LogError`] naming `source`, the line and the column: no header, a missing or
    /// repeated column, a row with the wrong number of fields, a field that is not a finite
    /// number, a time not greater than the previous one, fewer than [`MIN_SAMPLES`] rows.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, LogError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, line)| (i + 1, line.trim()))
            .filter(|(_, line)| !line.is_empty() && !line.starts_with('#'));
        let Some((header_line, header)) = lines.next() else {
            return Err(LogError::NoHeader {
                file: source.to_owned(),
            });
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        for (i, name) in names.iter().enumerate() {
            if names[..i].contains(name) {
                return Err(LogError::DuplicateColumn {
                    file: source.to_owned(),
                    line: header_line,
                    column: (*name).to_owned(),
                });
            }
        }
        let mut required = [0usize; 9];
        for (slot, column) in required.iter_mut().zip(REQUIRED_COLUMNS) {
            *slot =
                names
                    .iter()
                    .position(|n| *n == column)
                    .ok_or_else(|| LogError::MissingColumn {
                        file: source.to_owned(),
                        line: header_line,
                        column: column.to_owned(),
                        found: names.join(","),
                    })?;
        }
        let gyro = names.iter().position(|n| *n == GYRO_COLUMN);
        let ignored_columns = names
            .iter()
            .filter(|n| !REQUIRED_COLUMNS.contains(n) && **n != GYRO_COLUMN)
            .map(|n| (*n).to_owned())
            .collect();

        let mut log = IdentificationLog {
            source: source.to_owned(),
            t: Vec::new(),
            phi: Default::default(),
            tau: Default::default(),
            gyro_z: gyro.map(|_| Vec::new()),
            ignored_columns,
        };
        let mut fields: Vec<&str> = Vec::with_capacity(names.len());
        for (line, row) in lines {
            fields.clear();
            fields.extend(row.split(',').map(str::trim));
            if fields.len() != names.len() {
                return Err(LogError::FieldCount {
                    file: source.to_owned(),
                    line,
                    found: fields.len(),
                    expected: names.len(),
                });
            }
            let number = |index: usize| -> Result<f64, LogError> {
                let text = fields[index];
                text.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| LogError::NotFinite {
                        file: source.to_owned(),
                        line,
                        column: names[index].to_owned(),
                        text: text.to_owned(),
                    })
            };
            let t = number(required[0])?;
            if let Some(&previous) = log.t.last()
                && t <= previous
            {
                return Err(LogError::TimeNotIncreasing {
                    file: source.to_owned(),
                    line,
                    t,
                    previous,
                });
            }
            log.t.push(t);
            for wheel in 0..4 {
                log.phi[wheel].push(number(required[1 + wheel])?);
                log.tau[wheel].push(number(required[5 + wheel])?);
            }
            if let (Some(index), Some(values)) = (gyro, log.gyro_z.as_mut()) {
                values.push(number(index)?);
            }
        }
        if log.t.len() < MIN_SAMPLES {
            return Err(LogError::TooFewSamples {
                file: source.to_owned(),
                found: log.t.len(),
                needed: MIN_SAMPLES,
                min_duration: super::savgol::MIN_LOG_WINDOWS * super::savgol::WINDOW,
                window: super::savgol::WINDOW,
            });
        }
        let duration = log.t[log.t.len() - 1] - log.t[0];
        let min_duration = super::savgol::MIN_LOG_WINDOWS * super::savgol::WINDOW;
        if duration < min_duration {
            return Err(LogError::TooShort {
                file: source.to_owned(),
                duration,
                min_duration,
                window: super::savgol::WINDOW,
            });
        }
        Ok(log)
    }

    /// A log from samples in memory (a test harness, a robot's own buffer); `source` names it.
    ///
    /// # Errors
    /// As [`from_csv_str`](Self::from_csv_str) for the same numbers (lines counted as if the
    /// samples were rows 2, 3, … of a file).
    pub fn from_samples(
        source: &str,
        t: &[f64],
        phi: &[[f64; 4]],
        tau: &[[f64; 4]],
        gyro_z: Option<&[f64]>,
    ) -> Result<Self, LogError> {
        let mut text = String::from(if gyro_z.is_some() {
            "t,phi_1,phi_2,phi_3,phi_4,tau_1,tau_2,tau_3,tau_4,gyro_z\n"
        } else {
            "t,phi_1,phi_2,phi_3,phi_4,tau_1,tau_2,tau_3,tau_4\n"
        });
        use std::fmt::Write;
        for (i, &time) in t.iter().enumerate() {
            let p = phi.get(i).copied().unwrap_or([f64::NAN; 4]);
            let q = tau.get(i).copied().unwrap_or([f64::NAN; 4]);
            let _ = write!(
                text,
                "{time:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
                p[0], p[1], p[2], p[3], q[0], q[1], q[2], q[3]
            );
            if let Some(g) = gyro_z {
                let _ = write!(text, ",{:?}", g.get(i).copied().unwrap_or(f64::NAN));
            }
            text.push('\n');
        }
        Self::from_csv_str(&text, source)
    }

    /// The log's name as given.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The sample times, s.
    pub fn t(&self) -> &[f64] {
        &self.t
    }

    /// The wheel angles of wheel `i` (0 = FL … 3 = RR), rad.
    pub fn phi(&self, wheel: usize) -> &[f64] {
        &self.phi[wheel]
    }

    /// The wheel torques of wheel `i`, N m.
    pub fn tau(&self, wheel: usize) -> &[f64] {
        &self.tau[wheel]
    }

    /// The gyro's yaw rate, rad/s, if the log has it.
    pub fn gyro_z(&self) -> Option<&[f64]> {
        self.gyro_z.as_deref()
    }

    /// The header's columns that the fit does not use, in header order.
    pub fn ignored_columns(&self) -> &[String] {
        &self.ignored_columns
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the log has no samples (never, once read).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}
