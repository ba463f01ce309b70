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
use std::path::{Path, PathBuf};

use faer::Mat;
use mecanum_lqr::{
    RiccatiSolution, solve_care, solve_dare, steady_state_gain, steady_state_gain_discrete,
};
use serde::Serialize;
use serde_json::Value;

use crate::CliError;
use mecanum::source_text;

/// The keys `mecanum lqr` accepts, in the order they are documented.
const KEYS: [&str; 6] = ["a", "b", "q", "r", "c", "discrete"];

/// A JSON value whose top-level object may not repeat a key: serde_json keeps the last of
/// duplicate keys silently, and a problem file with two `"q"` would be solved for the one the
/// user may not have meant. (The matrices below the top level are arrays, without keys.)
struct UniqueKeys(Value);

impl<'de> serde::Deserialize<'de> for UniqueKeys {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = UniqueKeys;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a JSON value")
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(
                self,
                mut map: M,
            ) -> Result<UniqueKeys, M::Error> {
                let mut object = serde_json::Map::new();
                while let Some((key, value)) = map.next_entry::<String, Value>()? {
                    if object.contains_key(&key) {
                        return Err(serde::de::Error::custom(format!(
                            "key `{key}` appears twice (expected each of a, b, q, r, c, discrete at most once)"
                        )));
                    }
                    object.insert(key, value);
                }
                Ok(UniqueKeys(Value::Object(object)))
            }
            // Anything else is not an object: kept as it is, refused below with its kind.
            fn visit_bool<E>(self, v: bool) -> Result<UniqueKeys, E> {
                Ok(UniqueKeys(Value::Bool(v)))
            }
            fn visit_i64<E>(self, v: i64) -> Result<UniqueKeys, E> {
                Ok(UniqueKeys(Value::from(v)))
            }
            fn visit_u64<E>(self, v: u64) -> Result<UniqueKeys, E> {
                Ok(UniqueKeys(Value::from(v)))
            }
            fn visit_f64<E>(self, v: f64) -> Result<UniqueKeys, E> {
                Ok(UniqueKeys(Value::from(v)))
            }
            fn visit_str<E>(self, v: &str) -> Result<UniqueKeys, E> {
                Ok(UniqueKeys(Value::from(v)))
            }
            fn visit_unit<E>(self) -> Result<UniqueKeys, E> {
                Ok(UniqueKeys(Value::Null))
            }
            fn visit_seq<S: serde::de::SeqAccess<'de>>(
                self,
                mut seq: S,
            ) -> Result<UniqueKeys, S::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<Value>()? {
                    items.push(item);
                }
                Ok(UniqueKeys(Value::Array(items)))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

/// Arguments of `mecanum lqr`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The JSON file of matrices: keys a, b, q, r (lists of rows), optional c and discrete;
    /// `-` reads it from standard input.
    #[arg(value_name = "INPUT.json")]
    pub input: PathBuf,
}

/// The parsed input file.
struct Input {
    a: Mat<f64>,
    b: Mat<f64>,
    q: Mat<f64>,
    r: Mat<f64>,
    c: Option<Mat<f64>>,
    discrete: bool,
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
    let input = read_input(path, &name)?;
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

/// Reads and validates the structure of the input file, `name` in messages (the solver
/// validates the values).
fn read_input(path: &Path, name: &str) -> Result<Input, CliError> {
    let text = source_text::read(path, "a JSON object with keys a, b, q, r")
        .map_err(|e| CliError::input(format!("{name}: cannot read the file: {e}")))?;
    let value: Value = serde_json::from_str::<UniqueKeys>(&text)
        .map_err(|e| CliError::input(format!("{name}: not valid JSON: {e}")))?
        .0;
    let Value::Object(object) = value else {
        return Err(CliError::input(format!(
            "{name}: expected a JSON object with keys a, b, q, r (and optionally c, discrete), \
             found {}",
            kind(&value)
        )));
    };
    // Unknown keys are an error, reported in file order for a deterministic message.
    if let Some(key) = object.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(CliError::input(format!(
            "{name}: unknown key `{key}` (expected a, b, q, r, c, discrete)"
        )));
    }
    let matrix = |key: &str| -> Result<Option<Mat<f64>>, CliError> {
        object
            .get(key)
            .map(|v| {
                parse_matrix(v).map_err(|e| CliError::input(format!("{name}: key `{key}`: {e}")))
            })
            .transpose()
    };
    let required = |key: &str| -> Result<Mat<f64>, CliError> {
        matrix(key)?.ok_or_else(|| {
            CliError::input(format!(
                "{name}: missing key `{key}` (a matrix, as a list of rows)"
            ))
        })
    };
    let a = required("a")?;
    let b = required("b")?;
    let q = required("q")?;
    let r = required("r")?;
    let c = matrix("c")?;
    let discrete = match object.get("discrete") {
        None => false,
        Some(Value::Bool(flag)) => *flag,
        Some(other) => {
            return Err(CliError::input(format!(
                "{name}: key `discrete`: expected true or false, found {}",
                kind(other)
            )));
        }
    };
    Ok(Input {
        a,
        b,
        q,
        r,
        c,
        discrete,
    })
}

/// Parses a nonempty rectangular list of rows of numbers; rows and entries are numbered from 1
/// in messages.
fn parse_matrix(value: &Value) -> Result<Mat<f64>, String> {
    let Value::Array(rows) = value else {
        return Err(format!(
            "expected a matrix (a list of rows), found {}",
            kind(value)
        ));
    };
    if rows.is_empty() {
        return Err("the matrix is empty (it needs at least one row)".to_string());
    }
    let mut parsed: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let Value::Array(entries) = row else {
            return Err(format!(
                "row {} is not a list of numbers (found {})",
                i + 1,
                kind(row)
            ));
        };
        if entries.is_empty() {
            return Err(format!("row {} is empty", i + 1));
        }
        if let Some(first) = parsed.first()
            && entries.len() != first.len()
        {
            return Err(format!(
                "row {} has {} entries, expected {}",
                i + 1,
                entries.len(),
                first.len()
            ));
        }
        let mut numbers = Vec::with_capacity(entries.len());
        for (j, entry) in entries.iter().enumerate() {
            match entry.as_f64() {
                Some(x) if entry.is_number() => numbers.push(x),
                _ => {
                    return Err(format!(
                        "row {}, entry {}: expected a number, found {}",
                        i + 1,
                        j + 1,
                        kind(entry)
                    ));
                }
            }
        }
        parsed.push(numbers);
    }
    let cols = parsed[0].len();
    Ok(Mat::from_fn(parsed.len(), cols, |i, j| parsed[i][j]))
}

/// A short description of a JSON value's type, for messages.
fn kind(value: &Value) -> String {
    match value {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(a) => format!("a list of {} items", a.len()),
        Value::Object(_) => "an object".to_string(),
    }
}
