//! `mecanum design` as a process: the gains file it writes (as an output set of one file)
//! reads back into a controller, and a scenario without gains to design exits with status 2
//! naming the file and the key.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios")
        .join(name)
}

fn design(scenario: &Path, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("design")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .output()
        .expect("the binary runs")
}

#[test]
fn writes_a_gains_file_that_reads_back() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("sub/gains.json");
    let output = design(&fixture("paper-circle.toml"), &out);
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("wrote"), "{stdout}");
    let gains = mecanum::design::read_gains_file(&out).expect("the file reads back");
    let controller = mecanum_sim::FixedGainLqr::from_gains(&gains).expect("a controller");
    // The paper's Q and R: K is diagonal-dominant and positive on the diagonal.
    assert!((0..4).all(|i| controller.gain()[(i, i)] > 0.5));
    let text = fs::read_to_string(&out).expect("read");
    assert!(text.contains("paper-circle.toml"), "{text}");
    // Written as an output set of one file: its manifest beside it, the directory's lock file
    // (never removed), no staging left.
    let mut names: Vec<String> = fs::read_dir(dir.path().join("sub"))
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".mecanum-design-gains.json.files",
            ".mecanum.lock",
            "gains.json"
        ]
    );
    // A second design into the same directory under another name leaves the first in place.
    let other = dir.path().join("sub/other.json");
    assert!(
        design(&fixture("paper-infinity.toml"), &other)
            .status
            .success()
    );
    assert_eq!(fs::read_to_string(&out).expect("read again"), text);
    assert!(other.exists());
}

#[test]
fn open_loop_scenario_is_bad_input() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = dir.path().join("open.toml");
    fs::write(
        &scenario,
        "[robot]\npreset = \"paper\"\n[trajectory]\n\
         [controller]\nkind = \"open-loop\"\ntorque = [0.1, 0.1, 0.1, 0.1]\n",
    )
    .expect("write");
    let out = dir.path().join("gains.json");
    let output = design(&scenario, &out);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("open.toml") && stderr.contains("controller.kind"),
        "{stderr}"
    );
    assert!(!out.exists());
}

/// The gains file the downstream example reads is what `mecanum design` writes for its
/// scenario today, byte for byte (run from the repository's root, as the file's regeneration
/// command says, so that `scenario.file` is the same relative path).
#[test]
fn the_shipped_gains_fixture_is_what_design_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("gains.json");
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .current_dir(&root)
        .args([
            "design",
            "fixtures/gains/paper-circle-feedforward.toml",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("the binary runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let written = fs::read_to_string(&out).expect("written");
    let shipped = fs::read_to_string(root.join("fixtures/gains/paper-circle-feedforward.json"))
        .expect("shipped");
    assert_eq!(
        written, shipped,
        "regenerate fixtures/gains/paper-circle-feedforward.json (see its .toml)"
    );
}
