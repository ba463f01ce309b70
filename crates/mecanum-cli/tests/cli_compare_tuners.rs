//! `mecanum compare-tuners` end to end: the four files, their agreement with each other,
//! byte-identical outputs for 1 and 2 threads, and exit status 2 naming the bad argument
//! (with nothing written).
//!
//! Runs use the paper's fixtures cut to their first 0.2 s (`--horizon`), 2 seeds and a budget
//! of 60 evaluations, to keep the opt-level-1 test build fast; the code path is the same.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mecanum::comparison::report::CONVERGENCE_HEADER;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios")
        .join(name)
}

fn compare(args: &[&str], out: &Path, threads: usize) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("compare-tuners")
        .args(args)
        .arg("--out")
        .arg(out)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("the binary runs")
}

const FILES: [&str; 4] = [
    "comparison.json",
    "comparison.md",
    "convergence.csv",
    "convergence.svg",
];

fn small_study() -> Vec<String> {
    [
        fixture("paper-circle.toml").display().to_string(),
        fixture("paper-infinity.toml").display().to_string(),
        "--seeds".into(),
        "2".into(),
        "--budget".into(),
        "60".into(),
        "--horizon".into(),
        "0.2".into(),
    ]
    .to_vec()
}

fn read_all(dir: &Path) -> Vec<Vec<u8>> {
    FILES
        .iter()
        .map(|f| fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}")))
        .collect()
}

#[test]
fn small_study_writes_consistent_files_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let args = small_study();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    for (out, threads) in [(&one, 1), (&two, 2)] {
        let output = compare(&args, out, threads);
        assert!(
            output.status.success(),
            "exit {:?}: {}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
        // Not a terminal: no progress bar on stderr.
        assert!(
            output.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    assert_eq!(
        read_all(&one),
        read_all(&two),
        "outputs depend on the thread count"
    );

    let json: serde_json::Value =
        serde_json::from_slice(&fs::read(one.join("comparison.json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(json["budget"], 60);
    assert_eq!(json["seeds"], serde_json::json!([0, 1]));
    let methods = json["methods"].as_array().expect("methods");
    let names: Vec<&str> = methods
        .iter()
        .filter_map(|m| m["method"].as_str())
        .collect();
    assert_eq!(names, ["graph", "acor", "random", "pso"]);
    assert_eq!(json["scenarios"][0]["duration"], 0.2);
    for method in methods {
        for run in method["runs"].as_array().expect("runs") {
            assert_eq!(run["evaluations"], 60);
        }
    }

    // The CSV's last point of each method is the JSON's final statistics.
    let csv = fs::read_to_string(one.join("convergence.csv")).expect("csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(CONVERGENCE_HEADER));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // Grid 30, 60 per method.
    assert_eq!(rows.len(), 8);
    for method in methods {
        let name = method["method"].as_str().expect("name");
        let last = rows
            .iter()
            .rfind(|r| r[0] == name)
            .expect("a row per method");
        assert_eq!(last[1], "60");
        let mean: f64 = last[2].parse().expect("mean");
        assert_eq!(Some(mean), method["final_objective"]["mean"].as_f64());
    }

    let md = fs::read_to_string(one.join("comparison.md")).expect("md");
    let statement = json["verdict"]["statement"].as_str().expect("statement");
    assert!(md.contains(statement));
    let svg = fs::read_to_string(one.join("convergence.svg")).expect("svg");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("PSO (argmin)") && svg.contains("graph ACO (paper)"));
}

#[test]
fn bad_arguments_exit_2_naming_them_and_write_nothing() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = fixture("paper-circle.toml").display().to_string();
    let open_loop = fixture("open-loop.toml").display().to_string();
    let cases: [(Vec<&str>, &str); 7] = [
        (vec![&circle, "--seeds", "1"], "--seeds 1"),
        (vec![&circle, "--budget", "10"], "--budget 10"),
        (vec![&circle, "--methods", "graph,cmaes"], "cmaes"),
        (vec![&circle, "--methods", "graph"], "--methods graph"),
        (vec![&circle, "--horizon", "-1"], "--horizon -1"),
        (vec!["no-such-file.toml"], "no-such-file.toml"),
        (vec![&open_loop, "--budget", "60"], "controller.kind"),
    ];
    for (args, expected) in cases {
        let out = dir.path().join("out");
        let output = compare(&args, &out, 1);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(expected),
            "{args:?}: `{expected}` not in {stderr}"
        );
        // Runs never remove a directory (a concurrent run may be using it), so a refused run
        // may leave `out` behind with its lock file (never unlinked), but no output in it.
        let files = fs::read_dir(&out).map_or(0, |entries| {
            entries
                .filter(|e| {
                    e.as_ref()
                        .map_or(true, |e| e.file_name() != ".mecanum.lock")
                })
                .count()
        });
        assert_eq!(files, 0, "{args:?} wrote into {}", out.display());
    }
    // No scenario at all, and a budget that is not a number: clap's usage errors.
    for args in [vec![], vec![circle.as_str(), "--budget", "many"]] {
        let output = compare(&args, &dir.path().join("out"), 1);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
    }
}
