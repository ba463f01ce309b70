//! The keys `docs/interfaces.md` documents for an output are exactly the keys the command
//! writes: a key added to the code without its documentation, or documented but gone, fails.
//!
//! Each checked output has a table under a heading of `docs/interfaces.md` ("### `lqr` output
//! keys", "### `summary.json` keys", "### `best.json` keys", "### `robustness.json` keys", and
//! the first table of the `mecanum design` section for the gains file) whose first column lists
//! key paths in backticks, several per cell allowed (`max_abs_error.x`, `max_abs_error.y`: key
//! `x` of the object `max_abs_error`; `configurations[].name`: key `name` of each element of
//! the list `configurations`). The written JSON is flattened to the same depth: an object is
//! descended into exactly when the documentation lists a key below it, so the table chooses how
//! deep it goes, and every key at that depth must be listed.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const MECANUM: &str = env!("CARGO_BIN_EXE_mecanum");

fn repository_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|dir| dir.join("fixtures").is_dir() && dir.join("docs").is_dir())
        .expect("a repository root above the crate")
        .to_path_buf()
}

/// The key paths of the first table after `heading` in docs/interfaces.md.
fn documented_keys(heading: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(repository_root().join("docs/interfaces.md"))
        .expect("docs/interfaces.md");
    let mut lines = text.lines().skip_while(|l| l.trim() != heading);
    assert!(
        lines.next().is_some(),
        "docs/interfaces.md has no heading `{heading}`"
    );
    let keys: BTreeSet<String> = lines
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2) // the header and the |---| rule
        .flat_map(|row| {
            let cell = row.split('|').nth(1).unwrap_or("").to_owned();
            cell.split(',')
                .map(|k| k.trim().trim_matches('`').to_owned())
                .collect::<Vec<_>>()
        })
        .collect();
    assert!(!keys.is_empty(), "no key table under `{heading}`");
    keys
}

/// The key paths of `value`, descending into an object only where `documented` lists a key
/// below it.
fn written_keys(value: &Value, documented: &BTreeSet<String>) -> BTreeSet<String> {
    fn walk(
        value: &Value,
        prefix: &str,
        documented: &BTreeSet<String>,
        out: &mut BTreeSet<String>,
    ) {
        let Value::Object(object) = value else { return };
        for (key, child) in object {
            let path = format!("{prefix}{key}");
            let below = format!("{path}.");
            let items = format!("{path}[].");
            if child.is_object() && documented.iter().any(|d| d.starts_with(&below)) {
                walk(child, &below, documented, out);
            } else if let (Value::Array(list), true) =
                (child, documented.iter().any(|d| d.starts_with(&items)))
            {
                // Every element's keys: an element with a key of its own shows too.
                for item in list {
                    walk(item, &items, documented, out);
                }
            } else {
                out.insert(path);
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(value, "", documented, &mut out);
    out
}

fn assert_same_keys(what: &str, heading: &str, value: &Value) {
    assert_same_keys_of_tables(what, &[heading], value);
}

/// As [`assert_same_keys`], with the keys of several documented tables together (the keys an
/// option adds come on top of the table of every run).
fn assert_same_keys_of_tables(what: &str, headings: &[&str], value: &Value) {
    let documented: BTreeSet<String> = headings.iter().flat_map(|h| documented_keys(h)).collect();
    let written = written_keys(value, &documented);
    let undocumented: Vec<_> = written.difference(&documented).collect();
    let missing: Vec<_> = documented.difference(&written).collect();
    assert!(
        undocumented.is_empty() && missing.is_empty(),
        "{what}: written but not documented under {headings:?}: {undocumented:?}; documented \
         but not written: {missing:?}"
    );
}

/// The JSON file `name` a command wrote in `dir`.
fn json_file(dir: &Path, name: &str) -> Value {
    let text = std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name} is not JSON: {e}"))
}

fn run(args: &[&str]) -> std::process::Output {
    let output = Command::new(MECANUM)
        .args(args)
        .current_dir(repository_root())
        .output()
        .expect("run mecanum");
    assert!(
        output.status.success(),
        "mecanum {args:?} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

#[test]
fn lqr_output_keys_are_the_documented_ones() {
    // With "c", so that the optional "v" is written too.
    let output = run(&["lqr", "fixtures/lqr/continuous.json"]);
    let value: Value = serde_json::from_slice(&output.stdout).expect("one JSON object");
    assert_same_keys("mecanum lqr", "### `lqr` output keys", &value);
}

#[test]
fn summary_json_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let dir = out.path().join("run");
    // The waypoint scenario: 10 s, with an [actuator] table and a control period, so that no
    // documented object is null.
    run(&[
        "simulate",
        "fixtures/scenarios/waypoints.toml",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    let value = json_file(&dir, "summary.json");
    assert_same_keys("summary.json", "### `summary.json` keys", &value);
}

#[test]
fn robustness_json_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let dir = out.path().join("run");
    // Two runs per configuration of the built-in study: the keys do not depend on the count.
    run(&[
        "robustness",
        "fixtures/scenarios/paper-circle.toml",
        "--runs",
        "2",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    let value = json_file(&dir, "robustness.json");
    assert_same_keys("robustness.json", "### `robustness.json` keys", &value);
}

#[test]
fn best_json_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let dir = out.path().join("run");
    // A tiny budget over 2 s: the keys do not depend on it.
    run(&[
        "tune",
        "fixtures/scenarios/paper-circle.toml",
        "--ants",
        "2",
        "--iterations",
        "1",
        "--horizon",
        "2",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    let value = json_file(&dir, "best.json");
    assert_same_keys("best.json", "### `best.json` keys", &value);
}

#[test]
fn robust_best_json_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let dir = out.path().join("run");
    run(&[
        "tune",
        "fixtures/scenarios/paper-circle.toml",
        "--ants",
        "2",
        "--iterations",
        "1",
        "--horizon",
        "0.5",
        "--robust",
        "fixtures/robustness/robust-tuning.toml",
        "--robust-samples",
        "4",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    let value = json_file(&dir, "best.json");
    // The robust keys come on top of the nominal ones.
    assert_same_keys_of_tables(
        "best.json with --robust",
        &[
            "### `best.json` keys",
            "### `best.json` keys with `--robust`",
        ],
        &value,
    );
}

#[test]
fn gains_file_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let gains = out.path().join("gains.json");
    run(&[
        "design",
        "fixtures/scenarios/paper-circle.toml",
        "--out",
        gains.to_str().expect("a UTF-8 path"),
    ]);
    let text = std::fs::read_to_string(&gains).expect("gains.json");
    let value: Value = serde_json::from_str(&text).expect("gains.json is JSON");
    // The design section's table lists the file's keys (its first table).
    assert_same_keys(
        "gains.json",
        "## `mecanum design SCENARIO.toml --out GAINS.json`",
        &value,
    );
}

#[test]
fn comparison_json_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let dir = out.path().join("run");
    // Two seeds of a 60-evaluation budget over 0.2 s: the keys do not depend on the sizes.
    run(&[
        "compare-tuners",
        "fixtures/scenarios/paper-circle.toml",
        "--seeds",
        "2",
        "--budget",
        "60",
        "--horizon",
        "0.2",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    let value = json_file(&dir, "comparison.json");
    assert_same_keys("comparison.json", "### `comparison.json` keys", &value);
}

#[test]
fn identify_json_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let path = |name: &str| out.path().join(name).to_str().expect("UTF-8").to_owned();
    // The guide's robot: excite, simulate the excitation, identify from its log.
    run(&[
        "excite",
        "fixtures/guide/my-robot.toml",
        "--out",
        &path("excite"),
    ]);
    run(&[
        "simulate",
        &format!("{}/excitation.toml", path("excite")),
        "--out",
        &path("run"),
    ]);
    run(&[
        "identify",
        &format!("{}/log.csv", path("run")),
        "--robot",
        "fixtures/guide/my-robot.toml",
        "--out",
        &path("identified"),
    ]);
    let text = std::fs::read_to_string(out.path().join("identified/identify.json"))
        .expect("identify.json");
    let value: Value = serde_json::from_str(&text).expect("identify.json is JSON");
    assert_same_keys("identify.json", "### `identify.json` keys", &value);
}

#[test]
fn a_key_missing_from_the_documentation_is_found() {
    // The check itself: an extra written key and a documented key not written both show.
    let documented: BTreeSet<String> = ["a", "b.x", "l[].n"].map(String::from).into();
    let value: Value = serde_json::json!({
        "a": 1, "b": {"x": 1, "y": 2}, "c": {"z": 3}, "l": [{"n": 1}, {"n": 2, "m": 3}]
    });
    let written = written_keys(&value, &documented);
    assert_eq!(
        written,
        ["a", "b.x", "b.y", "c", "l[].m", "l[].n"]
            .map(String::from)
            .into()
    );
    assert_eq!(written.difference(&documented).count(), 3);
}

#[test]
fn summary_json_sensor_keys_are_the_documented_ones() {
    let out = tempfile::tempdir().expect("temporary directory");
    let dir = out.path().join("run");
    // Every [sensors] key given, so that no documented value is null.
    run(&[
        "simulate",
        "fixtures/scenarios/paper-circle-sensors.toml",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    let value = json_file(&dir, "summary.json");
    assert_same_keys_of_tables(
        "summary.json with [sensors]",
        &[
            "### `summary.json` keys",
            "### `summary.json` keys with `[sensors]`",
        ],
        &value,
    );
}
