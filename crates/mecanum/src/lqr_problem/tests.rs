//! Each fault of a problem file gives its one message, naming the file and the key; a valid
//! file gives its matrices as written.

use super::*;

fn error(text: &str) -> String {
    LqrProblem::from_json_str(text, "p.json")
        .expect_err(text)
        .to_string()
}

#[test]
fn a_valid_problem_keeps_its_matrices_and_flags() {
    let problem = LqrProblem::from_json_str(
        r#"{"a": [[0, 1], [-2, -3]], "b": [[0], [1]], "q": [[1, 0], [0, 2]], "r": [[0.5]],
            "c": [[1, 0]], "discrete": true}"#,
        "p.json",
    )
    .expect("valid");
    assert_eq!(problem.a[(1, 0)], -2.0);
    assert_eq!(problem.a[(1, 1)], -3.0);
    assert_eq!(problem.q[(1, 1)], 2.0);
    assert_eq!(problem.r[(0, 0)], 0.5);
    assert_eq!(
        problem.c.as_ref().map(|c| (c.nrows(), c.ncols())),
        Some((1, 2))
    );
    assert!(problem.discrete);
}

#[test]
fn every_fault_names_the_file_the_key_and_what_was_expected() {
    let base = r#""a": [[0]], "b": [[1]], "q": [[1]]"#;
    let cases = [
        ("{", "p.json: not valid JSON: EOF while parsing an object"),
        (
            "[1, 2]",
            "p.json: expected a JSON object with keys a, b, q, r (and optionally c, discrete), found a list of 2 items",
        ),
        (
            r#"{"a": [[0]], "a": [[1]]}"#,
            "p.json: not valid JSON: key `a` appears twice",
        ),
        (
            &format!(r#"{{{base}, "r": [[1]], "qq": 1}}"#),
            "p.json: unknown key `qq` (expected a, b, q, r, c, discrete)",
        ),
        (
            &format!("{{{base}}}"),
            "p.json: missing key `r` (a matrix, as a list of rows)",
        ),
        (
            &format!(r#"{{{base}, "r": []}}"#),
            "p.json: key `r`: the matrix is empty",
        ),
        (
            &format!(r#"{{{base}, "r": [[1], [1, 2]]}}"#),
            "p.json: key `r`: row 2 has 2 entries, expected 1",
        ),
        (
            &format!(r#"{{{base}, "r": [["x"]]}}"#),
            "p.json: key `r`: row 1, entry 1: expected a number, found the string \"x\"",
        ),
        (
            &format!(r#"{{{base}, "r": [[1]], "discrete": 1}}"#),
            "p.json: key `discrete`: expected true or false, found the number 1",
        ),
    ];
    for (text, start) in cases {
        let message = error(text);
        assert!(message.starts_with(start), "{text}\n{message}");
    }
}

#[test]
fn the_keys_are_the_serde_structs_fields() {
    // deny_unknown_fields and KEYS must agree: every key of KEYS is accepted.
    let text = r#"{"a": [[0]], "b": [[1]], "q": [[1]], "r": [[1]], "c": [[1]], "discrete": false}"#;
    let value: serde_json::Value = serde_json::from_str(text).expect("json");
    let object = value.as_object().expect("object");
    assert_eq!(object.len(), KEYS.len());
    assert!(KEYS.iter().all(|k| object.contains_key(*k)));
    assert!(LqrProblem::from_json_str(text, "p.json").is_ok());
}
