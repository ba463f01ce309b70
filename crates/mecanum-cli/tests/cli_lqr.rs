//! `mecanum lqr` run as a process: good input, and malformed input that must exit with status 2
//! and a message naming the file and the key at fault.

use std::io::Write;
use std::process::{Command, Output};

fn run_with(json: &str) -> Output {
    let mut file = tempfile::Builder::new()
        .suffix(".json")
        .tempfile()
        .expect("temporary file");
    file.write_all(json.as_bytes()).expect("write input");
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("lqr")
        .arg(file.path())
        .output()
        .expect("run mecanum")
}

fn stdout_json(output: &Output) -> serde_json::Value {
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("stdout is one JSON object")
}

/// Asserts exit status 2 and that standard error starts with `error:` and contains every
/// fragment.
fn assert_bad_input(output: &Output, fragments: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "stderr: {stderr}");
    assert!(stderr.starts_with("error:"), "{stderr}");
    for fragment in fragments {
        assert!(
            stderr.contains(fragment),
            "missing {fragment:?} in {stderr}"
        );
    }
    assert!(output.stdout.is_empty(), "nothing on stdout for bad input");
}

fn entry(v: &serde_json::Value, i: usize, j: usize) -> f64 {
    v[i][j].as_f64().expect("number")
}

const DOUBLE_INTEGRATOR: &str =
    r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#;

#[test]
fn double_integrator() {
    let out = stdout_json(&run_with(DOUBLE_INTEGRATOR));
    let s3 = 3.0_f64.sqrt();
    // The solver is accurate to a few ε on this problem (see the crate's closed-form tests).
    let p = &out["p"];
    assert!((entry(p, 0, 0) - s3).abs() < 1e-13 && (entry(p, 0, 1) - 1.0).abs() < 1e-13);
    assert!((entry(p, 1, 0) - 1.0).abs() < 1e-13 && (entry(p, 1, 1) - s3).abs() < 1e-13);
    assert!((entry(&out["k"], 0, 1) - s3).abs() < 1e-13);
    let ev = out["closed_loop_eigenvalues"].as_array().expect("list");
    assert_eq!(ev.len(), 2);
    assert!((entry(&out["closed_loop_eigenvalues"], 0, 0) + s3 / 2.0).abs() < 1e-13);
    assert!((entry(&out["closed_loop_eigenvalues"], 1, 1) - 0.5).abs() < 1e-13);
    assert!(out["residual"].as_f64().expect("number") < 1e-15);
    assert!(out.get("v").is_none());
}

#[test]
fn output_gain_and_discrete_equation() {
    let out = stdout_json(&run_with(
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]],
            "c": [[1, 0]]}"#,
    ));
    // V = −(C(A − BK)⁻¹B)⁻¹ = K₁ = 1 for the position output.
    assert!((entry(&out["v"], 0, 0) - 1.0).abs() < 1e-13);
    // x⁺ = x + u, Q = R = 1: P is the golden ratio.
    let out = stdout_json(&run_with(
        r#"{"a": [[1]], "b": [[1]], "q": [[1]], "r": [[1]], "discrete": true}"#,
    ));
    let golden = (1.0 + 5.0_f64.sqrt()) / 2.0;
    assert!((entry(&out["p"], 0, 0) - golden).abs() < 1e-14);
    assert_eq!(out["discrete"], serde_json::Value::Bool(true));
}

#[test]
fn numbers_round_trip() {
    let output = run_with(DOUBLE_INTEGRATOR);
    let text = String::from_utf8(output.stdout).expect("utf-8");
    let value: serde_json::Value = serde_json::from_str(&text).expect("json");
    // Every number is printed in its shortest form (as ryu/serde_json write it), and that text
    // parses back to the very same f64 (√3 is not a short decimal, so this is not vacuous).
    let mut numbers = Vec::new();
    for key in ["p", "k", "closed_loop_eigenvalues"] {
        for row in value[key].as_array().expect("rows") {
            for x in row.as_array().expect("row") {
                numbers.push(x.as_f64().expect("number"));
            }
        }
    }
    numbers.push(value["residual"].as_f64().expect("number"));
    for x in numbers {
        let shortest = serde_json::to_string(&x).expect("encode");
        assert!(text.contains(&shortest), "{shortest} not in {text}");
        assert_eq!(shortest.parse::<f64>().expect("parse"), x);
    }
}

#[test]
fn ragged_rows_name_key_and_row() {
    let out = run_with(
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1, 2]], "r": [[1]]}"#,
    );
    assert_bad_input(&out, &["key `q`", "row 2 has 3 entries, expected 2"]);
}

#[test]
fn unknown_key() {
    let out = run_with(
        r#"{"a": [[0]], "b": [[1]], "q": [[1]], "r": [[1]], "discrete": false, "qq": [[1]]}"#,
    );
    assert_bad_input(&out, &["unknown key `qq`"]);
}

#[test]
fn wrong_types() {
    let out = run_with(r#"{"a": [[0]], "b": "one", "q": [[1]], "r": [[1]]}"#);
    assert_bad_input(&out, &["key `b`", "expected a matrix", "string"]);
    let out = run_with(r#"{"a": [[0]], "b": [[1]], "q": [[1]], "r": [[true]]}"#);
    assert_bad_input(&out, &["key `r`", "row 1, entry 1: expected a number"]);
    let out = run_with(r#"{"a": [[0]], "b": [[1]], "q": [[1]], "r": [[1]], "discrete": 1}"#);
    assert_bad_input(&out, &["key `discrete`", "true or false"]);
    let out = run_with(r#"[1, 2]"#);
    assert_bad_input(&out, &["expected a JSON object"]);
}

#[test]
fn empty_and_missing_matrices() {
    let out = run_with(r#"{"a": [], "b": [[1]], "q": [[1]], "r": [[1]]}"#);
    assert_bad_input(&out, &["key `a`", "empty"]);
    let out = run_with(r#"{"a": [[]], "b": [[1]], "q": [[1]], "r": [[1]]}"#);
    assert_bad_input(&out, &["key `a`", "row 1 is empty"]);
    let out = run_with(r#"{"a": [[0]], "b": [[1]], "r": [[1]]}"#);
    assert_bad_input(&out, &["missing key `q`"]);
}

#[test]
fn invalid_json_and_missing_file() {
    let out = run_with(r#"{"a": [[0]], "b": [[1]],"#);
    assert_bad_input(&out, &["not valid JSON"]);
    let out = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["lqr", "/nonexistent/input.json"])
        .output()
        .expect("run mecanum");
    assert_bad_input(&out, &["/nonexistent/input.json", "cannot read"]);
}

#[test]
fn solver_refusals_are_bad_input() {
    // The unstable mode x₁ is unreachable.
    let out =
        run_with(r#"{"a": [[1, 0], [0, -1]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]]}"#);
    assert_bad_input(&out, &["not stabilizable"]);
    // The continuous equation needs R⁻¹.
    let out =
        run_with(r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[0]]}"#);
    assert_bad_input(&out, &["`r`", "not positive definite"]);
    let out = run_with(
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1, 0]]}"#,
    );
    assert_bad_input(&out, &["`r`", "expected 1×1"]);
    // Velocity output: V does not exist.
    let out = run_with(
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]],
            "c": [[0, 1]]}"#,
    );
    assert_bad_input(&out, &["key `c`", "steady-state gain"]);
    // Two outputs for one input: C has the wrong shape.
    let out = run_with(
        r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]],
            "c": [[1, 0], [0, 1]]}"#,
    );
    assert_bad_input(&out, &["key `c`", "matrix `c` is 2×2, expected 1×2"]);
}

/// A repeated key is refused (serde_json would keep the last one silently), and the CARE of
/// the issue's tiny-weight example is solved to its closed form instead of returning P = 0.
#[test]
fn duplicate_keys_are_refused_and_tiny_weights_are_solved() {
    let out = run_with(r#"{"a": [[-1]], "b": [[1]], "q": [[1]], "q": [[2]], "r": [[1]]}"#);
    assert_bad_input(&out, &["not valid JSON", "key `q` appears twice"]);
    // a = −1, b = r = 1, q = 1e-40: p² + 2p − q = 0, p = √(1 + q) − 1 ≈ q/2 = 5e-41.
    let out = run_with(r#"{"a": [[-1]], "b": [[1]], "q": [[1e-40]], "r": [[1]]}"#);
    let p = entry(&stdout_json(&out)["p"], 0, 0);
    assert!((p / 5e-41 - 1.0).abs() < 1e-14, "p = {p:e}");
}

/// An indefinite Q is solved when a stabilizing solution exists (as MATLAB's `icare` does):
/// the double integrator with Q = [[1, 2], [2, 1]] has P = [[√3 − 2, 1], [1, √3]] (indefinite)
/// with A − BK stable; and a discrete problem with R = 0 (DAREX 3 of Benner, Laub and
/// Mehrmann's collection) is solved through the extended pencil.
#[test]
fn an_indefinite_q_and_a_singular_discrete_r_are_solved() {
    let out =
        run_with(r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 2], [2, 1]], "r": [[1]]}"#);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = stdout_json(&out);
    let s3 = 3.0_f64.sqrt();
    for (i, j, exact) in [(0, 0, s3 - 2.0), (0, 1, 1.0), (1, 1, s3)] {
        let p = entry(&json["p"], i, j);
        assert!((p - exact).abs() < 1e-13, "p[{i}][{j}] = {p}");
    }
    // DAREX 3: A = [[2, −1], [1, 0]], B = e₁, Q = e₂e₂ᵀ, R = 0.
    let out = run_with(
        r#"{"a": [[2, -1], [1, 0]], "b": [[1], [0]], "q": [[0, 0], [0, 1]], "r": [[0]],
            "discrete": true}"#,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = stdout_json(&out);
    assert!(
        json["residual"].as_f64().is_some_and(|r| r < 1e-14),
        "{json}"
    );
}
