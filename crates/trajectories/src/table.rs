//! The CSV tables the trajectory kinds read (waypoints, twists): a header of fixed column
//! names, then rows of finite numbers whose first column, a time, increases strictly. Blank
//! lines and lines whose first non-blank character is `#` are ignored anywhere; a UTF-8
//! byte-order mark (as some spreadsheet programs write) is not part of the header.

use std::path::Path;

use crate::TrajectoryError;

/// The rows of a table, each with its line number (1-based), and the number of the last line
/// (for errors about the table as a whole).
pub(crate) struct Table<const N: usize> {
    pub(crate) rows: Vec<(usize, [f64; N])>,
    pub(crate) last_line: usize,
}

/// The lines of `text` that carry content, numbered from 1 and trimmed: blank lines and `#`
/// comments are skipped, and a leading byte-order mark is dropped.
pub(crate) fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.strip_prefix('\u{feff}')
        .unwrap_or(text)
        .lines()
        .enumerate()
        .map(|(index, line)| (index + 1, line.trim()))
        .filter(|(_, line)| !line.is_empty() && !line.starts_with('#'))
}

/// The column names of `header` (a header line), trimmed.
pub(crate) fn column_names(header: &str) -> Vec<&str> {
    header.split(',').map(str::trim).collect()
}

/// Parses `text` with the header `columns` (exactly these names, in this order; spaces around
/// them are allowed); `path` only labels the errors, which name the line and the column.
pub(crate) fn parse<const N: usize>(
    text: &str,
    path: Option<&Path>,
    columns: [&str; N],
) -> Result<Table<N>, TrajectoryError> {
    let error = |line: usize, message: String| TrajectoryError::Csv {
        path: path.map(Path::to_path_buf),
        line,
        message,
    };
    let mut lines = content_lines(text);
    let last_line = text.lines().count().max(1);
    let header = columns.join(",");
    match lines.next() {
        None => {
            return Err(error(
                last_line,
                format!("expected the header `{header}`, found no data"),
            ));
        }
        Some((line, found)) => {
            if column_names(found) != columns {
                return Err(error(
                    line,
                    format!("expected the header `{header}`, found `{found}`"),
                ));
            }
        }
    }
    let mut rows: Vec<(usize, [f64; N])> = Vec::new();
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != N {
            return Err(error(
                line,
                format!(
                    "expected {N} columns `{header}`, found {} in `{row}`",
                    fields.len()
                ),
            ));
        }
        let mut values = [0.0; N];
        for ((value, field), name) in values.iter_mut().zip(&fields).zip(columns) {
            *value = match field.parse::<f64>() {
                Ok(number) if number.is_finite() => number,
                Ok(_) => {
                    return Err(error(
                        line,
                        format!("column `{name}`: `{field}` is not a finite number"),
                    ));
                }
                Err(_) => {
                    return Err(error(
                        line,
                        format!("column `{name}`: `{field}` is not a number"),
                    ));
                }
            };
        }
        if let Some((previous_line, last)) = rows.last()
            && values[0] <= last[0]
        {
            return Err(error(
                line,
                format!(
                    "column `{}`: {} is not greater than {} on line {previous_line} \
                     (times must increase strictly)",
                    columns[0], values[0], last[0]
                ),
            ));
        }
        rows.push((line, values));
    }
    Ok(Table { rows, last_line })
}
