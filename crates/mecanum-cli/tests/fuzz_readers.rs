//! A bounded fuzz campaign over every input reader: scenario TOML, robustness study TOML,
//! waypoint CSV and the `mecanum lqr` JSON problem. Inputs are arbitrary bytes and mutations
//! of the shipped fixtures (bytes inserted, deleted or replaced by ones that matter to the
//! parsers: quotes, brackets, signs, exponents, multi-byte characters). Every outcome must be a
//! value or an error that names the input; never a panic, an abort or a hang.
//!
//! The number of cases per reader is proptest's (256 by default here; `PROPTEST_CASES=N`
//! raises it for a longer campaign). CI runs the default, a few seconds in all.

use std::path::{Path, PathBuf};
use std::process::Command;

use mecanum::robustness::Study;
use mecanum::scenario::Scenario;
use mecanum_trajectories::{Heading, Spline};
use proptest::prelude::*;

fn fixture(relative: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Bytes that the readers treat specially, to make mutations reach deep parser states.
const INTERESTING: &[u8] = b"[]{}\"'=,.-+eE0123456789\n\r\t #nanifNAINF\\";

/// A mutation: at `position` (a fraction of the text), delete `delete` bytes and insert
/// `insert`.
fn mutated(text: &str, position: f64, delete: usize, insert: &[u8]) -> String {
    let bytes = text.as_bytes();
    let at = ((bytes.len() as f64) * position) as usize;
    let at = at.min(bytes.len());
    let end = (at + delete).min(bytes.len());
    let mut out = bytes[..at].to_vec();
    out.extend_from_slice(insert);
    out.extend_from_slice(&bytes[end..]);
    String::from_utf8_lossy(&out).into_owned()
}

fn insertion() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        prop::collection::vec(prop::sample::select(INTERESTING), 0..8),
        prop::collection::vec(any::<u8>(), 0..8),
        Just("1e309".as_bytes().to_vec()),
        Just("-0.0".as_bytes().to_vec()),
        Just("π–".as_bytes().to_vec()),
        Just("18446744073709551616".as_bytes().to_vec()),
    ]
}

/// An input derived from `base`: arbitrary bytes, or one to three mutations of it.
fn input_from(base: String) -> impl Strategy<Value = String> {
    let arbitrary = prop::collection::vec(any::<u8>(), 0..400)
        .prop_map(|b| String::from_utf8_lossy(&b).into_owned());
    let mutations = prop::collection::vec((0.0..=1.0f64, 0..6usize, insertion()), 1..4).prop_map(
        move |edits| {
            edits
                .iter()
                .fold(base.clone(), |text, (p, d, i)| mutated(&text, *p, *d, i))
        },
    );
    prop_oneof![1 => arbitrary, 4 => mutations]
}

proptest! {
    #![proptest_config(ProptestConfig::default())]

    #[test]
    fn scenario_reader_never_panics(text in input_from(fixture("scenarios/paper-infinity.toml"))) {
        if let Err(e) = Scenario::from_toml_str(&text, "fuzz.toml", Path::new("")) {
            prop_assert!(e.to_string().starts_with("fuzz.toml: "), "{e}");
        }
    }

    #[test]
    fn study_reader_never_panics(text in input_from(fixture("robustness/parameter-groups.toml"))) {
        if let Err(e) = Study::from_toml_str(&text, "fuzz.toml") {
            prop_assert!(e.to_string().starts_with("fuzz.toml"), "{e}");
        }
    }

    #[test]
    fn waypoint_reader_never_panics(text in input_from(fixture("scenarios/waypoints.csv"))) {
        // The CSV reader's errors carry the line (the scenario layer adds the file name).
        let _ = Spline::from_csv_str(&text, Heading::Fixed(0.0));
        let _ = Spline::from_csv_str(&text, Heading::Tangent);
    }
}

/// The lqr reader runs in the binary (it reads a file); each case is one process, so fewer
/// cases. Exit 0 or 2, a message naming the file, never a crash (101, 134).
#[test]
fn lqr_reader_never_crashes() {
    let base = r#"{"a": [[0, 1], [0, 0]], "b": [[0], [1]], "q": [[1, 0], [0, 1]], "r": [[1]], "c": [[1, 0]], "discrete": false}"#;
    let dir = tempfile::tempdir().expect("temporary directory");
    let path: PathBuf = dir.path().join("fuzz.json");
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 48,
        ..ProptestConfig::default()
    });
    runner
        .run(&input_from(base.to_owned()), |text| {
            std::fs::write(&path, &text).expect("write the case");
            let out = Command::new(env!("CARGO_BIN_EXE_mecanum"))
                .arg("lqr")
                .arg(&path)
                .output()
                .expect("run mecanum");
            let code = out.status.code();
            prop_assert!(matches!(code, Some(0 | 2)), "exit {code:?} for {text:?}");
            if code == Some(2) {
                let message = String::from_utf8_lossy(&out.stderr);
                prop_assert!(message.contains("fuzz.json"), "{message}");
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}
