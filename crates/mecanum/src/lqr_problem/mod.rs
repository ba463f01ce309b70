//! The input file of `mecanum lqr`: a JSON object with the matrices of a Riccati problem,
//! `{"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}` (lists of rows), an optional output
//! matrix `"c"` (for the steady-state gain V of equation 28) and `"discrete": true` for the
//! discrete equation. `-` reads it from standard input ([`crate::source_text`]).
//!
//! The file goes through the same two steps as a scenario: a closed serde struct
//! (`deny_unknown_fields`, each key at most once: [`raw`]), then a check of every value that
//! names the file, the key and what was expected ([`LqrProblemError`]). The values themselves
//! (sizes, symmetry, definiteness, stabilizability) are the solver's to check.
//!
//! ```
//! use mecanum::lqr_problem::LqrProblem;
//!
//! let problem = LqrProblem::from_json_str(
//!     r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#,
//!     "double-integrator.json",
//! )
//! .expect("a valid problem");
//! assert_eq!((problem.a.nrows(), problem.b.ncols()), (2, 1));
//! assert!(!problem.discrete && problem.c.is_none());
//!
//! let error = LqrProblem::from_json_str(r#"{"a": [[0]], "b": [[1]], "q": [[1]]}"#, "p.json")
//!     .expect_err("no r");
//! assert_eq!(error.to_string(), "p.json: missing key `r` (a matrix, as a list of rows)");
//! ```

mod error;
mod matrix;
mod raw;
#[cfg(test)]
mod tests;

use std::path::Path;

use faer::Mat;

pub use error::{LqrProblemError, LqrProblemErrorKind};

use matrix::{describe, parse_matrix};
use raw::RawProblem;

/// The keys an lqr problem file may hold, in the order messages list them.
pub const KEYS: [&str; 6] = ["a", "b", "q", "r", "c", "discrete"];

/// A Riccati problem as read from its file: A, B, Q, R (R ≻ 0 and the rest checked by the
/// solver), the optional output matrix C and which equation to solve.
#[derive(Debug, Clone)]
pub struct LqrProblem {
    /// State matrix A (n × n).
    pub a: Mat<f64>,
    /// Input matrix B (n × m).
    pub b: Mat<f64>,
    /// State weight Q (n × n).
    pub q: Mat<f64>,
    /// Input weight R (m × m).
    pub r: Mat<f64>,
    /// Output matrix C (p × n), when the steady-state gain V is wanted.
    pub c: Option<Mat<f64>>,
    /// The discrete-time equation (DARE) instead of the continuous one (CARE).
    pub discrete: bool,
}

impl LqrProblem {
    /// Reads and checks a problem file; `-` reads standard input (`<stdin>` in messages).
    ///
    /// # Errors
    /// [`LqrProblemErrorKind::Read`] when the input cannot be read (or standard input is empty
    /// or a terminal), otherwise as [`LqrProblem::from_json_str`].
    pub fn from_json_path(path: &Path) -> Result<LqrProblem, LqrProblemError> {
        let source = crate::source_text::source_name(path);
        let text =
            crate::source_text::read(path, "a JSON object with keys a, b, q, r").map_err(|e| {
                LqrProblemError::new(
                    &source,
                    None,
                    LqrProblemErrorKind::Read {
                        kind: e.kind(),
                        message: e.to_string(),
                    },
                )
            })?;
        LqrProblem::from_json_str(&text, &source)
    }

    /// Parses and checks problem text; `source` names the file in messages.
    ///
    /// # Errors
    /// An [`LqrProblemError`] naming `source` and the key: invalid JSON, a key given twice,
    /// not an object, an unknown or missing key, a matrix that is not a nonempty rectangular
    /// list of rows of numbers, a `discrete` that is not a boolean.
    pub fn from_json_str(text: &str, source: &str) -> Result<LqrProblem, LqrProblemError> {
        let raw =
            RawProblem::parse(text).map_err(|kind| LqrProblemError::new(source, None, kind))?;
        let at = |key: &str, kind| LqrProblemError::new(source, Some(key), kind);
        let matrix = |key: &str, value: &Option<serde_json::Value>| {
            value
                .as_ref()
                .map(|v| parse_matrix(v).map_err(|why| at(key, LqrProblemErrorKind::Matrix(why))))
                .transpose()
        };
        let required = |key: &str, value: &Option<serde_json::Value>| {
            matrix(key, value)?.ok_or_else(|| at(key, LqrProblemErrorKind::Missing))
        };
        let problem = LqrProblem {
            a: required("a", &raw.a)?,
            b: required("b", &raw.b)?,
            q: required("q", &raw.q)?,
            r: required("r", &raw.r)?,
            c: matrix("c", &raw.c)?,
            discrete: match &raw.discrete {
                None => false,
                Some(serde_json::Value::Bool(flag)) => *flag,
                Some(other) => {
                    return Err(at(
                        "discrete",
                        LqrProblemErrorKind::NotBoolean(describe(other)),
                    ));
                }
            },
        };
        Ok(problem)
    }
}
