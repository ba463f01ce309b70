//! `mecanum lqr INPUT.json`: solves the continuous (equation 27) or discrete algebraic Riccati
//! equation for the matrices in a JSON file and prints P, K, the closed-loop eigenvalues and
//! the relative residual as one JSON object (see `docs/interfaces.md`).
//!
//! Input: `{"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}` (lists of rows), optional
//! `"c"` (output matrix: the steady-state gain V of equation 28 is added as `"v"`) and
//! `"discrete": true`. `-` reads the file from standard input (refused when it is empty).
//! Unknown keys, ragged rows, wrong types, empty matrices and every refusal
//! of the solver are bad input (exit status 2), reported with the file and the key at fault.

use std::io::Write;
use std::path::PathBuf;

use faer::Mat;
use mecanum_lqr::{
    RiccatiSolution, solve_care, solve_dare, steady_state_gain, steady_state_gain_discrete,
};
use serde::Serialize;

use crate::CliError;
use mecanum::lqr_problem::LqrProblem;
use mecanum::source_text;

/// Arguments of `mecanum lqr`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The JSON file of matrices: keys a, b, q, r (lists of rows), optional c and discrete;
    /// `-` reads it from standard input.
    #[arg(value_name = "INPUT.json")]
    pub input: PathBuf,
}

/// The printed result; field order is the output order.
#[derive(Serialize)]
struct Output {
    p: Vec<Vec<f64>>,
    k: Vec<Vec<f64>>,
    closed_loop_eigenvalues: Vec<[f64; 2]>,
    residual: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    v: Option<Vec<Vec<f64>>>,
    discrete: bool,
    imaginary_axis_distance: f64,
    u11_reciprocal_condition: f64,
}

/// Runs `mecanum lqr`.
///
/// # Errors
/// [`CliError::Input`] for an unreadable or malformed file and for every refusal of the
/// solver (no stabilizing solution, invalid weights, ...); [`CliError::Runtime`] when standard
/// output cannot be written.
pub fn run(args: &Args) -> Result<(), CliError> {
    let path = args.input.as_path();
    let name = source_text::source_name(path);
    let input = LqrProblem::from_json_path(path)?;
    let solver_error = |e: mecanum_lqr::LqrError| CliError::input(format!("{name}: {e}"));
    let solution = if input.discrete {
        solve_dare(
            input.a.as_ref(),
            input.b.as_ref(),
            input.q.as_ref(),
            input.r.as_ref(),
        )
    } else {
        solve_care(
            input.a.as_ref(),
            input.b.as_ref(),
            input.q.as_ref(),
            input.r.as_ref(),
        )
    }
    .map_err(solver_error)?;
    let v = match &input.c {
        None => None,
        Some(c) => {
            let gain = if input.discrete {
                steady_state_gain_discrete
            } else {
                steady_state_gain
            };
            let v = gain(
                input.a.as_ref(),
                input.b.as_ref(),
                c.as_ref(),
                solution.k.as_ref(),
            )
            .map_err(|e| {
                let why = match e {
                    mecanum_lqr::LqrError::IllConditioned { .. } => {
                        format!("the steady-state gain V does not exist: {e}")
                    }
                    _ => e.to_string(),
                };
                CliError::input(format!("{name}: key `c`: {why}"))
            })?;
            Some(rows_of(&v))
        }
    };
    let text = render(&solution, v, input.discrete)?;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{text}")
        .and_then(|()| stdout.flush())
        .map_err(|e| CliError::runtime(format!("cannot write to standard output: {e}")))
}

/// Serializes the result (floats in their shortest round-trip form).
fn render(
    solution: &RiccatiSolution,
    v: Option<Vec<Vec<f64>>>,
    discrete: bool,
) -> Result<String, CliError> {
    let output = Output {
        p: rows_of(&solution.p),
        k: rows_of(&solution.k),
        closed_loop_eigenvalues: solution
            .closed_loop_eigenvalues
            .iter()
            .map(|l| [l.re, l.im])
            .collect(),
        residual: solution.residual,
        v,
        discrete,
        imaginary_axis_distance: solution.imaginary_axis_distance,
        u11_reciprocal_condition: solution.u11_reciprocal_condition,
    };
    serde_json::to_string(&output)
        .map_err(|e| CliError::runtime(format!("cannot encode the result: {e}")))
}

/// A matrix as a list of rows.
fn rows_of(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}
