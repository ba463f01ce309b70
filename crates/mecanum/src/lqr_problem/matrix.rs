//! A matrix in a problem file: a nonempty rectangular list of rows of numbers.

use faer::Mat;
use serde_json::Value;

/// Parses a nonempty rectangular list of rows of numbers; rows and entries are numbered from 1
/// in messages.
pub(super) fn parse_matrix(value: &Value) -> Result<Mat<f64>, String> {
    let Value::Array(rows) = value else {
        return Err(format!(
            "expected a matrix (a list of rows), found {}",
            describe(value)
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
                describe(row)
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
                        describe(entry)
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
pub(super) fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(a) => format!("a list of {} items", a.len()),
        Value::Object(_) => "an object".to_string(),
    }
}
