//! Turns toml's errors (a byte span and a message) into [`ScenarioError`]s that name the key
//! path and the line and column, so that a user sees `controller.q[2]` rather than a bare
//! "invalid type".

use toml::de::{DeTable, DeValue};

use super::ScenarioError;

/// Maps a toml deserialization error of `text` (read from `file`) to a scenario error.
///
/// Syntax errors keep toml's message with its line and column; schema errors (unknown key,
/// wrong type) also get the key path of the entry the error points at. Used by every TOML
/// reader (scenarios and robustness study files).
pub(crate) fn toml_error(file: &str, text: &str, error: &toml::de::Error) -> ScenarioError {
    let offset = error.span().map_or(0, |span| span.start);
    let (line, column) = line_column(text, offset);
    let message = tidy_message(error.message());
    match DeTable::parse(text) {
        Err(_) => ScenarioError::Syntax {
            file: file.to_owned(),
            line,
            column,
            message,
        },
        Ok(document) => {
            let key = error
                .span()
                .and_then(|span| key_path_in_table(document.get_ref(), span.start))
                .unwrap_or_else(|| "<document>".to_owned());
            if message.starts_with("unknown field") {
                ScenarioError::UnknownKey {
                    file: file.to_owned(),
                    key,
                    line,
                    column,
                    message,
                }
            } else {
                ScenarioError::Schema {
                    file: file.to_owned(),
                    key,
                    line,
                    column,
                    message,
                }
            }
        }
    }
}

/// 1-based line and column (in characters) of the byte `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// serde names our private structs ("expected struct RawRobot"); a user wrote a TOML table.
fn tidy_message(message: &str) -> String {
    let message = message.trim_end();
    match message.find("expected struct ") {
        Some(at) => format!("{}expected a table", &message[..at]),
        None => message.to_owned(),
    }
}

/// The deepest key path whose key or value span contains `offset`, searching the whole tree
/// (a `[header]` table's own span covers only its header, not its entries).
fn key_path_in_table(table: &DeTable<'_>, offset: usize) -> Option<String> {
    for (key, value) in table {
        let name = key.get_ref().as_ref();
        if let Some(inner) = key_path_in_value(value.get_ref(), offset) {
            return Some(format!("{name}{inner}"));
        }
        if key.span().contains(&offset) || value.span().contains(&offset) {
            return Some(name.to_owned());
        }
    }
    None
}

/// The path suffix (`.key` or `[i]`, recursively) of the entry below `value` that contains
/// `offset`, if any.
fn key_path_in_value(value: &DeValue<'_>, offset: usize) -> Option<String> {
    match value {
        DeValue::Table(table) => key_path_in_table(table, offset).map(|path| format!(".{path}")),
        DeValue::Array(items) => items.iter().enumerate().find_map(|(i, item)| {
            let inner = key_path_in_value(item.get_ref(), offset);
            match inner {
                Some(inner) => Some(format!("[{i}]{inner}")),
                None if item.span().contains(&offset) => Some(format!("[{i}]")),
                None => None,
            }
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based_and_count_characters() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 6), (2, 1));
        // 'é' is two bytes but one column.
        assert_eq!(line_column(text, 9), (2, 3));
        assert_eq!(line_column(text, 1000), (3, 1));
    }

    #[test]
    fn key_path_reaches_array_elements_and_inline_tables() {
        let text = "[controller]\nq = [1.0, 2.0, \"z\", 4]\nt = { a = [0, { b = 1 }] }\n";
        let document = DeTable::parse(text).expect("valid TOML");
        let z = text.find("\"z\"").expect("z");
        assert_eq!(
            key_path_in_table(document.get_ref(), z).as_deref(),
            Some("controller.q[2]")
        );
        let b = text.find("b =").expect("b");
        assert_eq!(
            key_path_in_table(document.get_ref(), b).as_deref(),
            Some("controller.t.a[1].b")
        );
    }

    #[test]
    fn struct_names_become_tables() {
        assert_eq!(
            tidy_message("invalid type: integer `3`, expected struct RawRobot"),
            "invalid type: integer `3`, expected a table"
        );
    }
}
