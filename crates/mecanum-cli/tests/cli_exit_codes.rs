//! The one exit-code policy (`docs/interfaces.md`, "The binary"), command by command: bad
//! input and an unusable `--out` exit 2, a failure at run time exits 1, always with a message
//! on standard error that starts with `error:` and names what is at fault, never a panic
//! (status 101), and no output written.

use std::fs;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use mecanum_output::{LOCK_FILE, OutputSet, SetOptions};

/// Bad input, an unusable `--out` included.
const BAD_INPUT: i32 = 2;
/// A failure at run time.
const RUNTIME_FAILURE: i32 = 1;

/// A directory with the files the faults need.
struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    fn new() -> Self {
        let sandbox = Self {
            dir: tempfile::tempdir().expect("temporary directory"),
        };
        // Invalid TOML and invalid JSON: the readers' first refusal.
        sandbox.file("bad.toml", "controller = { q = [1.0, 2.0 ");
        sandbox.file("bad.json", "{\"a\": [[0.0]], ");
        // A regular file where --out wants a directory.
        sandbox.file("a-file", "not a directory");
        // A valid scenario, short so that every command is quick on it.
        sandbox.file(
            "short.toml",
            "[robot]\npreset = \"paper\"\n[trajectory]\n\
             [simulation]\nduration = 0.05\nsettling_time = 0.0\n",
        );
        // A reference that runs away at 1e5 m/s: every run diverges at t ≈ 0.1 s whatever the
        // weights (the simulator's 1e4 m position-error bound), so a search has no candidate.
        sandbox.file(
            "runaway.toml",
            "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"line\"\nvelocity = [1e5, 0.0]\n\
             [simulation]\nduration = 0.2\nstep = 0.002\nsettling_time = 0.1\n",
        );
        // Torques so large that the state overflows in the first step.
        sandbox.file(
            "overflow.toml",
            "[robot]\npreset = \"paper\"\n[trajectory]\n\
             [controller]\nkind = \"open-loop\"\ntorque = [1e300, 1e300, 1e300, 1e300]\n\
             [simulation]\nduration = 0.01\nsettling_time = 0\n",
        );
        sandbox.file(
            "problem.json",
            "{\"a\": [[0.0]], \"b\": [[1.0]], \"q\": [[1.0]], \"r\": [[1.0]]}",
        );
        sandbox
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn file(&self, name: &str, text: &str) {
        fs::write(self.path(name), text).expect("write a test file");
    }

    /// A directory whose lock another run (this test's set, until dropped) holds.
    fn locked_dir(&self, name: &str) -> (PathBuf, OutputSet) {
        let dir = self.path(name);
        let _ = fs::create_dir(&dir);
        let held = OutputSet::begin(&dir, "simulate", &SetOptions::default()).expect("lock");
        (dir, held)
    }

    /// Runs `mecanum` with `args` (`@name` is the sandbox's file `name`), standard output to
    /// `stdout` (a null device unless given), and checks the status and the message.
    fn expect(
        &self,
        args: &[impl AsRef<str>],
        stdout: Option<fs::File>,
        status: i32,
        needle: &str,
    ) {
        let args: Vec<String> = args
            .iter()
            .map(|arg| match arg.as_ref().strip_prefix('@') {
                Some(name) => self.path(name).display().to_string(),
                None => arg.as_ref().to_owned(),
            })
            .collect();
        let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
            .args(&args)
            .stdout(stdout.map_or_else(Stdio::null, Stdio::from))
            .output()
            .expect("run mecanum");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(
            output.status.code(),
            Some(status),
            "mecanum {}: {stderr}",
            args.join(" ")
        );
        assert!(stderr.starts_with("error: "), "{stderr}");
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }

    /// Whether `name` is absent or an empty directory (nothing was written there).
    fn nothing_written(&self, name: &str) -> bool {
        let path = self.path(name);
        !path.exists()
            || fs::read_dir(&path)
                .expect("list")
                .filter_map(Result::ok)
                .all(|e| e.file_name() == LOCK_FILE)
    }
}

/// Standard output that cannot be written: `/dev/full` fails every write with ENOSPC.
#[cfg(target_os = "linux")]
fn full_stdout() -> Option<fs::File> {
    Some(
        fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full"),
    )
}

/// The `--out` faults of a command writing a directory: a regular file there is bad input, a
/// directory another run holds is a failure at run time; nothing is written in either case.
fn expect_out_faults(sandbox: &Sandbox, command: &[&str]) {
    let with_out = |out: &str| -> Vec<String> {
        [command, &["--out", out]]
            .concat()
            .into_iter()
            .map(str::to_owned)
            .collect()
    };
    sandbox.expect(
        &with_out("@a-file"),
        None,
        BAD_INPUT,
        "exists and is not a directory",
    );
    assert_eq!(
        fs::read_to_string(sandbox.path("a-file")).expect("a-file"),
        "not a directory"
    );
    let (locked, held) = sandbox.locked_dir("locked");
    sandbox.expect(
        &with_out(&locked.display().to_string()),
        None,
        RUNTIME_FAILURE,
        "another run is writing there",
    );
    drop(held);
    assert!(sandbox.nothing_written("locked"));
}

#[test]
fn lqr_exit_codes() {
    let sandbox = Sandbox::new();
    sandbox.expect(&["lqr", "@bad.json"], None, BAD_INPUT, "bad.json");
    sandbox.expect(&["lqr", "@missing.json"], None, BAD_INPUT, "missing.json");
    #[cfg(target_os = "linux")]
    sandbox.expect(
        &["lqr", "@problem.json"],
        full_stdout(),
        RUNTIME_FAILURE,
        "cannot write to standard output",
    );
}

#[test]
fn simulate_exit_codes() {
    let sandbox = Sandbox::new();
    sandbox.expect(
        &["simulate", "@bad.toml", "--out", "@out"],
        None,
        BAD_INPUT,
        "bad.toml",
    );
    expect_out_faults(&sandbox, &["simulate", "@short.toml"]);
    sandbox.expect(
        &["simulate", "@overflow.toml", "--out", "@out"],
        None,
        RUNTIME_FAILURE,
        "simulation diverged",
    );
    assert!(sandbox.nothing_written("out"));
    #[cfg(target_os = "linux")]
    sandbox.expect(
        &["simulate", "@short.toml", "--out", "@printed"],
        full_stdout(),
        RUNTIME_FAILURE,
        "cannot write to standard output",
    );
}

#[test]
fn tune_exit_codes() {
    let sandbox = Sandbox::new();
    fn tune(scenario: &str) -> Vec<&str> {
        vec!["tune", scenario, "--ants", "2", "--iterations", "1"]
    }
    sandbox.expect(
        &[&tune("@bad.toml")[..], &["--out", "@out"]].concat(),
        None,
        BAD_INPUT,
        "bad.toml",
    );
    expect_out_faults(&sandbox, &tune("@short.toml"));
    sandbox.expect(
        &[&tune("@runaway.toml")[..], &["--out", "@out"]].concat(),
        None,
        RUNTIME_FAILURE,
        "candidate (Q, R) failed",
    );
    assert!(sandbox.nothing_written("out"));
}

#[test]
fn robustness_exit_codes() {
    let sandbox = Sandbox::new();
    sandbox.expect(
        &["robustness", "@bad.toml", "--out", "@out"],
        None,
        BAD_INPUT,
        "bad.toml",
    );
    sandbox.expect(
        &[
            "robustness",
            "@short.toml",
            "--study",
            "@bad.toml",
            "--out",
            "@out",
        ],
        None,
        BAD_INPUT,
        "bad.toml",
    );
    assert!(sandbox.nothing_written("out"));
    // The busy --out is the failure at run time the command can be made to meet from outside
    // (a perturbed plant the model rejects cannot be provoked through a valid study file).
    expect_out_faults(&sandbox, &["robustness", "@short.toml", "--runs", "1"]);
}

#[test]
fn compare_tuners_exit_codes() {
    let sandbox = Sandbox::new();
    fn compare(scenario: &str) -> Vec<&str> {
        let small = [
            "--methods",
            "graph,random",
            "--seeds",
            "2",
            "--budget",
            "4",
            "--colony",
            "2",
        ];
        [&["compare-tuners", scenario][..], &small].concat()
    }
    sandbox.expect(
        &[&compare("@bad.toml")[..], &["--out", "@out"]].concat(),
        None,
        BAD_INPUT,
        "bad.toml",
    );
    expect_out_faults(&sandbox, &compare("@short.toml"));
    sandbox.expect(
        &[&compare("@runaway.toml")[..], &["--out", "@out"]].concat(),
        None,
        RUNTIME_FAILURE,
        "candidates failed",
    );
    assert!(sandbox.nothing_written("out"));
}

#[test]
fn design_exit_codes() {
    let sandbox = Sandbox::new();
    sandbox.expect(
        &["design", "@bad.toml", "--out", "@gains.json"],
        None,
        BAD_INPUT,
        "bad.toml",
    );
    // design's --out names a file: a directory there, or a file as its directory, is bad input.
    fs::create_dir(sandbox.path("a-dir")).expect("mkdir");
    sandbox.expect(
        &["design", "@short.toml", "--out", "@a-dir"],
        None,
        BAD_INPUT,
        "is a directory",
    );
    sandbox.expect(
        &["design", "@short.toml", "--out", "@a-file/gains.json"],
        None,
        BAD_INPUT,
        "exists and is not a directory",
    );
    let (locked, held) = sandbox.locked_dir("locked");
    sandbox.expect(
        &[
            "design",
            "@short.toml",
            "--out",
            &locked.join("gains.json").display().to_string(),
        ],
        None,
        RUNTIME_FAILURE,
        "another run is writing there",
    );
    drop(held);
    assert!(sandbox.nothing_written("locked"));
    assert!(!sandbox.path("gains.json").exists());
    #[cfg(target_os = "linux")]
    sandbox.expect(
        &["design", "@short.toml", "--out", "@printed.json"],
        full_stdout(),
        RUNTIME_FAILURE,
        "cannot write to standard output",
    );
}

#[test]
fn kinematics_exit_codes() {
    let sandbox = Sandbox::new();
    sandbox.expect(
        &["kinematics", "--twist", "0.1,0,0", "@bad.toml"],
        None,
        BAD_INPUT,
        "bad.toml",
    );
    sandbox.expect(
        &["kinematics", "--twist", "0.1,0"],
        None,
        BAD_INPUT,
        "--twist",
    );
    #[cfg(target_os = "linux")]
    sandbox.expect(
        &["kinematics", "--twist", "0.1,0,0"],
        full_stdout(),
        RUNTIME_FAILURE,
        "cannot write to standard output",
    );
}

/// Runs `mecanum` with `args` in `dir`, standard output discarded; (status, standard error).
fn run_in(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .output()
        .expect("run mecanum");
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn kinematics_that_overflow_are_bad_input() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let (status, stderr) = run_in(dir.path(), &["kinematics", "--twist", "1e308,1e308,1e308"]);
    assert_eq!(status, Some(BAD_INPUT), "{stderr}");
    assert!(
        stderr.contains("--twist") && stderr.contains("overflow"),
        "{stderr}"
    );
    // Wheel speeds near f64::MAX whose twist, rigid speeds and null-space share are all
    // finite are good input: the report has no inf or NaN.
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["kinematics", "--wheels", "1e308,1e308,-1e308,1e308"])
        .output()
        .expect("run mecanum");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{stdout}");
    assert!(
        !stdout.contains("inf") && !stdout.contains("NaN"),
        "{stdout}"
    );
}

/// `>&-` must be a failure at run time. The standard library's start-up code puts
/// `/dev/null`, read-write, on a closed descriptor 1; the command tells it from the shell's
/// `> /dev/null` (write-only), which stays a success.
#[cfg(unix)]
#[test]
fn a_closed_standard_output_is_a_runtime_failure() {
    // `>&-`: descriptor 1 closed.
    let output = Command::new("sh")
        .arg("-c")
        .arg("exec \"$0\" kinematics --twist 1,0,0 >&-")
        .arg(env!("CARGO_BIN_EXE_mecanum"))
        .output()
        .expect("sh runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(RUNTIME_FAILURE), "{stderr}");
    assert!(
        stderr.contains("cannot write to standard output"),
        "{stderr}"
    );
    // `> /dev/null` is where a user sends what they do not want: a success.
    let output = Command::new("sh")
        .arg("-c")
        .arg("exec \"$0\" kinematics --twist 1,0,0 > /dev/null")
        .arg(env!("CARGO_BIN_EXE_mecanum"))
        .output()
        .expect("sh runs");
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// EPIPE: a pipe whose reader is gone (SIGPIPE is ignored by Rust programs) must be a
/// failure at run time too.
#[cfg(unix)]
#[test]
fn a_broken_standard_output_pipe_is_a_runtime_failure() {
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["kinematics", "--twist", "1,0,0"])
        .stdout(writer)
        .output()
        .expect("run mecanum");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(RUNTIME_FAILURE), "{stderr}");
}

#[test]
fn a_dormand_prince_run_longer_than_the_rk4_log_limit_runs() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // At rest under zero torques: few adaptive steps over 6000 s (the RK4 limit is 5000 s at
    // the default 1 ms step, which this integrator does not use).
    fs::write(
        dir.path().join("long.toml"),
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"line\"\nvelocity = [0.0, 0.0]\nheading = 0.0\n\
         [controller]\nkind = \"open-loop\"\ntorque = [0.0, 0.0, 0.0, 0.0]\n\
         [simulation]\nintegrator = \"dormand-prince\"\nduration = 6000.0\nsettling_time = 1.0\n",
    )
    .expect("scenario");
    let (status, stderr) = run_in(dir.path(), &["simulate", "long.toml", "--out", "out"]);
    assert_eq!(status, Some(0), "{stderr}");
}

#[test]
fn a_bad_sampled_data_period_is_refused_before_the_runs_naming_the_study_key() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::write(
        dir.path().join("short.toml"),
        "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.2\nsettling_time = 0.1\n",
    )
    .expect("scenario");
    fs::write(
        dir.path().join("study.toml"),
        "seed = 1\nruns = 100000\nenvelope_interval = 0.01\n[simulation]\ncontrol_period = 0.01\n\
         [sampled_data]\nperiods = [0.0015]\n[[configuration]]\nname = \"nominal\"\n",
    )
    .expect("study");
    let started = std::time::Instant::now();
    let (status, stderr) = run_in(
        dir.path(),
        &[
            "robustness",
            "short.toml",
            "--study",
            "study.toml",
            "--sampled-data",
            "--out",
            "out",
        ],
    );
    assert_eq!(status, Some(BAD_INPUT), "{stderr}");
    assert!(
        stderr.contains("study.toml") && stderr.contains("sampled_data.periods[0]"),
        "{stderr}"
    );
    // 10⁵ runs would take minutes: refused before them.
    assert!(started.elapsed().as_secs() < 30, "{:?}", started.elapsed());
}

#[test]
fn a_path_far_from_the_start_blames_the_trajectory() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::write(
        dir.path().join("far.toml"),
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"circle\"\ncenter = [1e308, 0.0]\n\
         [initial]\npose = [1.0, 0.0, 1.5707963267948966]\n\
         [simulation]\nduration = 0.1\nsettling_time = 0.0\n",
    )
    .expect("scenario");
    let (status, stderr) = run_in(dir.path(), &["simulate", "far.toml", "--out", "out"]);
    assert_eq!(status, Some(BAD_INPUT), "{stderr}");
    assert!(stderr.contains("key `trajectory`"), "{stderr}");
}

#[test]
fn figures_of_a_range_they_cannot_draw_are_refused_without_hanging() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::write(
        dir.path().join("far.toml"),
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"infinity\"\ncenter = [1e308, 0.0]\n\
         [simulation]\nduration = 0.1\nsettling_time = 0.0\n",
    )
    .expect("scenario");
    let mut child = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["simulate", "far.toml", "--plot", "--out", "out"])
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("simulate --plot hangs on a path at 1e308 m");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().expect("stderr"), &mut stderr)
        .expect("stderr");
    assert_eq!(status.code(), Some(RUNTIME_FAILURE), "{stderr}");
    assert!(stderr.contains("cannot draw"), "{stderr}");
}
