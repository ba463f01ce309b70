//! `-` as standard input: the same answer as from the file, relative paths from the current
//! directory, and a clear refusal (exit status 2) of an empty standard input.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const MECANUM: &str = env!("CARGO_BIN_EXE_mecanum");

fn repository_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|dir| dir.join("fixtures").is_dir() && dir.join("docs").is_dir())
        .expect("a repository root above the crate")
        .to_path_buf()
}

/// Runs mecanum in `dir` with `input` on standard input.
fn run_with_input(dir: &Path, args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(MECANUM)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start mecanum");
    let mut stdin = child.stdin.take().expect("stdin");
    stdin.write_all(input).expect("write stdin");
    drop(stdin);
    child.wait_with_output().expect("wait for mecanum")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn lqr_from_standard_input_prints_what_the_file_gives() {
    let root = repository_root();
    for problem in ["fixtures/lqr/continuous.json", "fixtures/lqr/discrete.json"] {
        let text = std::fs::read(root.join(problem)).expect("the fixture");
        let from_file = run_with_input(&root, &["lqr", problem], b"");
        let from_stdin = run_with_input(&root, &["lqr", "-"], &text);
        assert!(from_file.status.success(), "{}", stderr(&from_file));
        assert!(from_stdin.status.success(), "{}", stderr(&from_stdin));
        assert_eq!(from_stdin.stdout, from_file.stdout, "{problem}");
    }
}

#[test]
fn empty_standard_input_is_bad_input_for_every_reader() {
    let root = repository_root();
    let out = tempfile::tempdir().expect("temporary directory");
    let out_dir = out.path().join("o");
    let out_dir = out_dir.to_str().expect("a UTF-8 path");
    let cases: [(&[&str], &str); 3] = [
        (&["lqr", "-"], "a JSON object"),
        (&["simulate", "-", "--out", out_dir], "a TOML scenario"),
        (
            &[
                "robustness",
                "fixtures/scenarios/paper-circle.toml",
                "--study",
                "-",
                "--out",
                out_dir,
            ],
            "a TOML study",
        ),
    ];
    for (args, expected) in cases {
        for input in [&b""[..], b"  \n\t\n"] {
            let output = run_with_input(&root, args, input);
            let message = stderr(&output);
            assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
            assert!(
                message.starts_with("error: <stdin>: ")
                    && message.contains("standard input is empty")
                    && message.contains(expected),
                "{args:?}: {message}"
            );
        }
    }
    assert!(!Path::new(out_dir).exists(), "nothing is written");
}

#[test]
fn a_scenario_on_standard_input_finds_its_waypoints_from_the_current_directory() {
    let root = repository_root();
    let scenarios = root.join("fixtures/scenarios");
    // waypoints.toml names `waypoints.csv`: found from the current directory, which is here
    // the file's own, and not found from the repository root.
    let text = std::fs::read(scenarios.join("waypoints.toml")).expect("the fixture");
    let out = tempfile::tempdir().expect("temporary directory");
    let run_dir = out.path().join("run");
    let run_dir = run_dir.to_str().expect("a UTF-8 path");
    let ok = run_with_input(&scenarios, &["simulate", "-", "--out", run_dir], &text);
    assert!(ok.status.success(), "{}", stderr(&ok));
    let summary =
        std::fs::read_to_string(Path::new(run_dir).join("summary.json")).expect("summary");
    let summary: serde_json::Value = serde_json::from_str(&summary).expect("JSON");
    assert_eq!(summary["source"], "<stdin>");
    assert_eq!(
        summary["scenario"], "waypoints",
        "the file's own name key is kept"
    );

    let missing = run_with_input(&root, &["simulate", "-", "--out", run_dir], &text);
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        stderr(&missing).contains("<stdin>: key `trajectory.file` = \"waypoints.csv\""),
        "{}",
        stderr(&missing)
    );
}

#[test]
fn a_scenario_on_standard_input_without_a_name_is_named_stdin() {
    let root = repository_root();
    let text = "[robot]\npreset = \"paper\"\nplatform_mass = 8.0\n[trajectory]\n\
                [simulation]\nduration = 0.5\nsettling_time = 0.25\n";
    let out = tempfile::tempdir().expect("temporary directory");
    let gains = out.path().join("gains.json");
    let output = run_with_input(
        &root,
        &[
            "design",
            "-",
            "--out",
            gains.to_str().expect("a UTF-8 path"),
        ],
        text.as_bytes(),
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let gains: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gains).expect("gains")).expect("JSON");
    assert_eq!(gains["scenario"]["name"], "stdin");
    assert_eq!(gains["scenario"]["file"], "<stdin>");
}
