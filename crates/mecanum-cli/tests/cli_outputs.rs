//! The output contract of every command (docs/interfaces.md, "Outputs"): a command's files
//! are one set, put in place together under a lock; `--out` is checked before the work; a
//! failure or a signal leaves the previous set and no temporary behind; planted symbolic links
//! are never written through; count options too large for memory exit 2 naming the option.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use mecanum_output::{LOCK_FILE, RESERVED_PREFIX};

fn scenario(dir: &Path, name: &str, duration: f64) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    let text = format!(
        "name = \"{name}\"\n[robot]\npreset = \"paper\"\n[trajectory]\n\
         [simulation]\nduration = {duration}\nsettling_time = {}\n",
        duration / 2.0
    );
    fs::write(&path, text).expect("write scenario");
    path
}

fn mecanum(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("the binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The entries of `dir` whose names start with `.mecanum` other than the manifests and the
/// lock file (which stays): staging and previous-set directories, which may not outlive a run.
fn leftovers(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(RESERVED_PREFIX) && !n.ends_with(".files") && n != LOCK_FILE)
        .collect()
}

fn sorted_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every file of `dir` with its bytes, but the lock file (its content names the last holder).
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    sorted_names(dir)
        .into_iter()
        .filter(|n| n != LOCK_FILE)
        .map(|n| {
            let bytes = fs::read(dir.join(&n)).expect("read");
            (n, bytes)
        })
        .collect()
}

/// log.csv and summary.json come from one run: one row per step plus t = 0.
fn assert_consistent_simulate_set(out: &Path) {
    let log = fs::read_to_string(out.join("log.csv")).expect("log.csv");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    let steps = summary["steps"].as_u64().expect("steps") as usize;
    assert_eq!(
        log.lines().count(),
        steps + 2,
        "a mixed set in {}",
        out.display()
    );
}

#[test]
fn concurrent_simulate_runs_never_leave_a_mixed_set() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let long = scenario(dir.path(), "long", 0.8);
    let short = scenario(dir.path(), "short", 0.3);
    let out = dir.path().join("out");
    let mut refused = 0;
    for _ in 0..12 {
        let children: Vec<_> = [&long, &short]
            .iter()
            .map(|s| {
                Command::new(env!("CARGO_BIN_EXE_mecanum"))
                    .arg("simulate")
                    .arg(s)
                    .arg("--out")
                    .arg(&out)
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .expect("spawn")
            })
            .collect();
        for child in children {
            let output = child.wait_with_output().expect("wait");
            if !output.status.success() {
                // The only way to fail: the other run holds the lock.
                let message = stderr(&output);
                assert_eq!(output.status.code(), Some(1), "{message}");
                assert!(
                    message.contains(LOCK_FILE) && message.contains("another run"),
                    "{message}"
                );
                refused += 1;
            }
        }
        assert_consistent_simulate_set(&out);
        assert!(leftovers(&out).is_empty(), "{:?}", leftovers(&out));
    }
    eprintln!("{refused} of 24 runs found the directory locked");
}

#[cfg(unix)]
#[test]
fn planted_links_are_never_written_through() {
    use std::os::unix::fs::symlink;
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = scenario(dir.path(), "circle", 0.3);
    let out = dir.path().join("out");
    fs::create_dir(&out).expect("mkdir");
    let victim = dir.path().join("victim.txt");
    fs::write(&victim, "precious").expect("victim");
    // At the final names, at the old temporary names (for a spread of process ids), and at
    // the names mecanum reserves.
    symlink(&victim, out.join("log.csv")).expect("plant");
    symlink(&victim, out.join("summary.json")).expect("plant");
    symlink(&victim, out.join(".mecanum-simulate.files")).expect("plant");
    let pid = std::process::id();
    for p in pid..pid + 200 {
        symlink(&victim, out.join(format!(".log.csv.tmp{p}"))).expect("plant");
        symlink(&victim, out.join(format!(".summary.json.tmp{p}"))).expect("plant");
    }
    // Links the command did not write are the user's: refused without --force.
    let output = mecanum(&[
        "simulate".as_ref(),
        circle.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains("--force"), "{}", stderr(&output));
    let output = mecanum(&[
        "simulate".as_ref(),
        circle.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--force".as_ref(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(fs::read_to_string(&victim).expect("victim"), "precious");
    for name in ["log.csv", "summary.json", ".mecanum-simulate.files"] {
        let meta = fs::symlink_metadata(out.join(name)).expect(name);
        assert!(meta.is_file(), "{name} is not a regular file");
    }
    assert_consistent_simulate_set(&out);

    // Links at the exact temporary names of the run: `sh` plants them with its own process
    // id, then `exec`s mecanum, which keeps that id. The old `.<file>.tmp<pid>` names, the
    // staging and previous-set directories (links to a directory of the victim's).
    let victim_dir = dir.path().join("victim-dir");
    fs::create_dir(&victim_dir).expect("victim dir");
    let script = "for f in .log.csv.tmp$$ .summary.json.tmp$$; do ln -s \"$1\" \"$3/$f\"; done; \
         for n in 0 1 2; do ln -s \"$2\" \"$3/.mecanum-staging-$$-$n\"; \
         ln -s \"$2\" \"$3/.mecanum-previous-$$-$n\"; done; \
         exec \"$4\" simulate \"$5\" --out \"$3\"";
    let output = Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg("sh")
        .arg(&victim)
        .arg(&victim_dir)
        .arg(&out)
        .arg(env!("CARGO_BIN_EXE_mecanum"))
        .arg(&circle)
        .output()
        .expect("sh runs");
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(fs::read_to_string(&victim).expect("victim"), "precious");
    assert!(
        sorted_names(&victim_dir).is_empty(),
        "{:?}",
        sorted_names(&victim_dir)
    );
    assert_consistent_simulate_set(&out);

    // A link planted at the lock: refused, exit 1, nothing followed or replaced.
    let before = fs::read(out.join("log.csv")).expect("log");
    fs::remove_file(out.join(LOCK_FILE)).expect("the lock file");
    symlink(&victim, out.join(LOCK_FILE)).expect("plant");
    let short = scenario(dir.path(), "short", 0.2);
    let output = mecanum(&[
        "simulate".as_ref(),
        short.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(stderr(&output).contains(LOCK_FILE), "{}", stderr(&output));
    assert_eq!(fs::read_to_string(&victim).expect("victim"), "precious");
    assert_eq!(fs::read(out.join("log.csv")).expect("log"), before);
}

const STUDY_TWO: &str = "\
seed = 5
runs = 2
envelope_interval = 0.1
[simulation]
control_period = 0.01
[sampled_data]
periods = [0.01]
[[configuration]]
name = \"nominal\"
[[configuration]]
name = \"heavy\"
parameters = 0.1
";

const STUDY_ONE: &str = "\
seed = 6
runs = 2
envelope_interval = 0.1
[simulation]
control_period = 0.01
[[configuration]]
name = \"nominal\"
";

fn robustness(scenario: &Path, study: &Path, out: &Path, sampled: bool) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "robustness".as_ref(),
        scenario.as_os_str(),
        "--study".as_ref(),
        study.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    if sampled {
        args.push("--sampled-data".as_ref());
    }
    mecanum(&args)
}

#[test]
fn a_reused_robustness_directory_keeps_no_stale_files() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = scenario(dir.path(), "circle", 0.4);
    let two = dir.path().join("two.toml");
    fs::write(&two, STUDY_TWO).expect("study");
    let one = dir.path().join("one.toml");
    fs::write(&one, STUDY_ONE).expect("study");
    let out = dir.path().join("out");
    let output = robustness(&circle, &two, &out, true);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(out.join("envelope-heavy.svg").exists());
    assert!(out.join("sampled_data.json").exists());
    fs::write(out.join("notes.txt"), "the user's").expect("a file of the user");

    let output = robustness(&circle, &one, &out, false);
    assert!(output.status.success(), "{}", stderr(&output));
    let names = sorted_names(&out);
    for stale in ["envelope-heavy.svg", "sampled_data.json", "sampled_data.md"] {
        assert!(
            !names.iter().any(|n| n == stale),
            "stale {stale} in {names:?}"
        );
    }
    assert!(
        names.iter().any(|n| n == "envelope-nominal.svg"),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n == "notes.txt"),
        "the user's file went: {names:?}"
    );
    assert!(leftovers(&out).is_empty(), "{:?}", leftovers(&out));
    let json: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("robustness.json")).expect("json"))
            .expect("valid");
    assert_eq!(json["seed"].as_u64(), Some(6));
}

#[test]
fn a_failed_robustness_run_leaves_the_previous_set_and_no_temporary() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = scenario(dir.path(), "circle", 0.4);
    let one = dir.path().join("one.toml");
    fs::write(&one, STUDY_ONE).expect("study");
    let out = dir.path().join("out");
    let output = robustness(&circle, &one, &out, false);
    assert!(output.status.success(), "{}", stderr(&output));
    let before = snapshot(&out);

    // A configuration name too long for a file name: bad input, before any run.
    let long = dir.path().join("long.toml");
    let name = "n".repeat(300);
    fs::write(
        &long,
        STUDY_ONE.replace("\"nominal\"", &format!("\"{name}\"")),
    )
    .expect("study");
    let output = robustness(&circle, &long, &out, false);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("configuration[0].name"),
        "{}",
        stderr(&output)
    );
    assert_eq!(snapshot(&out), before);

    // A failure while the new set is put in place (one of its names is taken by a
    // directory): exit 1 after the work, and the previous set is back, byte for byte.
    let blocked = dir.path().join("blocked.toml");
    fs::write(&blocked, STUDY_TWO).expect("study");
    fs::create_dir(out.join("envelope-heavy.svg")).expect("mkdir");
    let output = robustness(&circle, &blocked, &out, true);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("envelope-heavy.svg"),
        "{}",
        stderr(&output)
    );
    fs::remove_dir(out.join("envelope-heavy.svg")).expect("rmdir");
    assert_eq!(snapshot(&out), before);
    assert!(leftovers(&out).is_empty(), "{:?}", leftovers(&out));
}

#[test]
fn count_options_too_large_for_memory_exit_2_naming_them() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = scenario(dir.path(), "circle", 0.3);
    let c = circle.to_str().expect("utf-8");
    let cases: [(&[&str], &str); 8] = [
        (
            &["compare-tuners", c, "--budget", "18446744073709551615"],
            "--budget",
        ),
        (
            &["compare-tuners", c, "--budget", "1000000000000"],
            "--budget",
        ),
        (&["compare-tuners", c, "--seeds", "5000000000"], "--seeds"),
        (&["compare-tuners", c, "--colony", "1000000000"], "--colony"),
        (
            &[
                "compare-tuners",
                c,
                "--seeds",
                "10000",
                "--budget",
                "1000000",
            ],
            "--seeds",
        ),
        (
            &["tune", c, "--ants", "4294967297", "--iterations", "1"],
            "--ants",
        ),
        (&["tune", c, "--ants", "1000000000"], "--ants"),
        (
            &["tune", c, "--ants", "100000", "--iterations", "100000"],
            "--iterations",
        ),
    ];
    for (args, option) in cases {
        let out = dir.path().join("out");
        let mut all: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_ref()).collect();
        all.extend(["--out".as_ref(), out.as_os_str()]);
        let started = Instant::now();
        let output = mecanum(&all);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert!(message.starts_with("error:"), "{args:?}: {message}");
        assert!(
            message.contains(option),
            "{args:?}: `{option}` not in {message}"
        );
        assert!(!out.exists(), "{args:?} created --out");
        // Not a test of speed: a refusal before allocating takes no time at all.
        assert!(started.elapsed() < Duration::from_secs(30), "{args:?}");
    }
    let output = mecanum(&[
        "tune".as_ref(),
        circle.as_os_str(),
        "--ants".as_ref(),
        "100000000".as_ref(),
        "--out".as_ref(),
        dir.path().join("out").as_os_str(),
    ]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
}

/// The four commands with fast arguments and `--out out`.
fn every_command(dir: &Path, out: &Path) -> Vec<Vec<std::ffi::OsString>> {
    let circle = scenario(dir, "circle", 0.3);
    let study = dir.join("study.toml");
    fs::write(&study, STUDY_ONE).expect("study");
    let c = circle.as_os_str().to_owned();
    let o = out.as_os_str().to_owned();
    let words = |w: &[&str]| -> Vec<std::ffi::OsString> { w.iter().map(Into::into).collect() };
    let mut commands = vec![
        [words(&["simulate"]), vec![c.clone()]].concat(),
        [
            words(&["tune"]),
            vec![c.clone()],
            words(&["--ants", "2", "--iterations", "1"]),
        ]
        .concat(),
        [
            words(&["robustness"]),
            vec![c.clone()],
            words(&["--study"]),
            vec![study.into()],
        ]
        .concat(),
        [
            words(&["compare-tuners"]),
            vec![c],
            words(&[
                "--methods",
                "random,pso",
                "--seeds",
                "2",
                "--budget",
                "4",
                "--colony",
                "2",
            ]),
        ]
        .concat(),
    ];
    for command in &mut commands {
        command.extend(["--out".into(), o.clone()]);
    }
    commands
}

/// A run refused before its work: exit 2, a message about --out, and nothing computed (the
/// commands print their results and run counts only after the work).
fn assert_refused_before_work(args: &[std::ffi::OsString], needle: &str) {
    let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
    let output = mecanum(&refs);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
    assert!(message.starts_with("error: --out "), "{args:?}: {message}");
    assert!(
        message.contains(needle),
        "{args:?}: `{needle}` not in {message}"
    );
    assert_eq!(
        message.lines().count(),
        1,
        "{args:?}: more than the error: {message}"
    );
    assert!(output.stdout.is_empty(), "{args:?} computed something");
}

#[test]
fn an_unusable_out_is_refused_before_the_work_with_exit_2_by_every_command() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let file = dir.path().join("a-file");
    fs::write(&file, "x").expect("file");
    for args in every_command(dir.path(), &file) {
        assert_refused_before_work(&args, "not a directory");
    }
    for args in every_command(dir.path(), &file.join("sub")) {
        assert_refused_before_work(&args, "expected a directory");
    }
    #[cfg(unix)]
    {
        let dangling = dir.path().join("dangling");
        std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).expect("link");
        for args in every_command(dir.path(), &dangling) {
            assert_refused_before_work(&args, "dangling symbolic link");
        }
        assert!(!dir.path().join("nowhere").exists());
    }
    if let Some(read_only) = unwritable_directory(dir.path()) {
        for args in every_command(dir.path(), &read_only) {
            assert_refused_before_work(&args, "cannot write in it");
        }
        for args in every_command(dir.path(), &read_only.join("new")) {
            assert_refused_before_work(&args, "cannot create");
        }
    } else {
        eprintln!("no unwritable directory found: that case was skipped");
    }
}

/// An existing directory this process cannot create files in: a mode-0555 directory, or as
/// root (who ignores modes) a sysfs directory.
fn unwritable_directory(scratch: &Path) -> Option<PathBuf> {
    let writable = |dir: &Path| {
        let probe = dir.join(".probe");
        let ok = fs::write(&probe, "x").is_ok();
        let _ = fs::remove_file(&probe);
        ok
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch.join("read-only");
        fs::create_dir(&dir).expect("mkdir");
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o555)).expect("chmod");
        if !writable(&dir) {
            return Some(dir);
        }
    }
    let _ = scratch;
    let sys = PathBuf::from("/sys/kernel");
    (sys.is_dir() && !writable(&sys)).then_some(sys)
}

#[cfg(unix)]
#[test]
fn sigterm_during_a_run_removes_its_temporaries_and_keeps_the_directory_it_created() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // About 2·10⁶ steps: seconds of work, then a large log.
    let long = scenario(dir.path(), "long", 2000.0);
    let out = dir.path().join("new").join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(&long)
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // The staging directory exists from the start of the work to the end of the run.
    let deadline = Instant::now() + Duration::from_secs(60);
    wait_for_staging(&out, deadline);
    let status = Command::new("kill")
        .arg("-TERM")
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    assert!(status.success());
    let output = child.wait_with_output().expect("wait");
    assert_eq!(output.status.code(), Some(128 + 15), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("interrupted"),
        "{}",
        stderr(&output)
    );
    // A concurrent run may be using the directories it created: they stay, empty but for
    // the lock file.
    assert_eq!(
        sorted_names(&out),
        [LOCK_FILE],
        "left {:?}",
        sorted_names(&out)
    );

    // Into an existing set: it stays, and nothing hidden is left beside it.
    let short = scenario(dir.path(), "short", 0.2);
    let out = dir.path().join("kept");
    let output = mecanum(&[
        "simulate".as_ref(),
        short.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let before = snapshot(&out);
    let child = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(&long)
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    wait_for_staging(&out, deadline);
    Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    let output = child.wait_with_output().expect("wait");
    assert_eq!(output.status.code(), Some(128 + 2), "{}", stderr(&output));
    assert_eq!(snapshot(&out), before);
}

/// Waits until a run has begun its set in `out` (its staging directory exists).
fn wait_for_staging(out: &Path, deadline: Instant) {
    loop {
        let started = fs::read_dir(out).is_ok_and(|entries| {
            entries.filter_map(Result::ok).any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with(".mecanum-staging-")
            })
        });
        if started {
            return;
        }
        assert!(Instant::now() < deadline, "the run never began its set");
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn simulate(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "simulate".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(|a| std::ffi::OsStr::new(*a)));
    mecanum(&args)
}

#[test]
fn a_figure_the_user_replaced_is_refused_before_the_run_and_force_removes_it() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let short = scenario(dir.path(), "short", 0.2);
    let out = dir.path().join("d");
    assert!(simulate(&short, &out, &["--plot"]).status.success());
    fs::write(out.join("path.svg"), "<svg>the user's own figure</svg>").expect("user");
    let before = snapshot(&out);
    // Without --plot the set would remove path.svg: refused, exit 2, naming it, nothing run.
    let output = simulate(&short, &out, &[]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains(&out.join("path.svg").display().to_string()),
        "{}",
        stderr(&output)
    );
    assert!(output.stdout.is_empty(), "refused before the run");
    assert_eq!(snapshot(&out), before);
    let output = simulate(&short, &out, &["--force"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(!out.join("path.svg").exists());
    assert_consistent_simulate_set(&out);
}

#[test]
fn a_gains_file_written_over_a_figure_is_never_deleted_by_the_next_simulate() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let short = scenario(dir.path(), "short", 0.2);
    let out = dir.path().join("d");
    assert!(simulate(&short, &out, &["--plot"]).status.success());
    let gains = out.join("wheels.svg");
    let design = |extra: &[&str]| {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "design".as_ref(),
            short.as_os_str(),
            "--out".as_ref(),
            gains.as_os_str(),
        ];
        args.extend(extra.iter().map(|a| std::ffi::OsStr::new(*a)));
        mecanum(&args)
    };
    // simulate's figure is not design's to replace.
    let output = design(&[]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    let output = design(&["--force"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let written = fs::read(&gains).expect("gains");
    // simulate's manifest still lists wheels.svg, whose content is now design's.
    let output = simulate(&short, &out, &[]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("wheels.svg"),
        "{}",
        stderr(&output)
    );
    assert_eq!(fs::read(&gains).expect("gains"), written);
}

#[test]
fn an_output_that_is_an_input_is_refused_before_the_work() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let victim = scenario(dir.path(), "victim", 0.2);
    let before = fs::read(&victim).expect("victim");
    let output = mecanum(&[
        "design".as_ref(),
        victim.as_os_str(),
        "--out".as_ref(),
        victim.as_os_str(),
        "--force".as_ref(),
    ]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("is an input"),
        "{}",
        stderr(&output)
    );
    assert_eq!(fs::read(&victim).expect("victim"), before);
    // A waypoint file inside --out that the set would replace: the scenario reads log.csv.
    let out = dir.path().join("d");
    let short = scenario(dir.path(), "short", 0.2);
    assert!(simulate(&short, &out, &[]).status.success());
    let csv = out.join("log.csv");
    fs::write(&csv, "t,x,y\n0,0,0\n1,1,0\n2,2,0\n").expect("waypoints");
    let reader = dir.path().join("reader.toml");
    fs::write(
        &reader,
        format!(
            "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"waypoints\"\nfile = {:?}\n\
             [simulation]\nduration = 0.2\nsettling_time = 0.1\n",
            csv.display().to_string()
        ),
    )
    .expect("scenario");
    let output = simulate(&reader, &out, &["--force"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("is an input"),
        "{}",
        stderr(&output)
    );
    assert_eq!(
        fs::read_to_string(&csv).expect("csv"),
        "t,x,y\n0,0,0\n1,1,0\n2,2,0\n"
    );
}

#[cfg(unix)]
#[test]
fn a_run_killed_by_sigkill_blocks_no_later_run() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let long = scenario(dir.path(), "long", 2000.0);
    let short = scenario(dir.path(), "short", 0.2);
    let out = dir.path().join("d");
    let mut child = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(&long)
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    wait_for_staging(&out, Instant::now() + Duration::from_secs(60));
    child.kill().expect("SIGKILL");
    let status = child.wait().expect("wait");
    assert_eq!(
        std::os::unix::process::ExitStatusExt::signal(&status),
        Some(9)
    );
    assert!(
        !leftovers(&out).is_empty(),
        "the killed run left its staging directory"
    );
    let output = simulate(&short, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_consistent_simulate_set(&out);
    assert!(leftovers(&out).is_empty(), "{:?}", leftovers(&out));
}

#[test]
fn concurrent_runs_into_a_new_directory_never_fail_as_bad_input() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let short = scenario(dir.path(), "short", 0.05);
    let bad = dir.path().join("bad.toml");
    fs::write(&bad, "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.05\nsettling_time = 0\n[controller]\nkind = \"open-loop\"\ntorque = [1e300, 1e300, 1e300, 1e300]\n").expect("bad");
    for round in 0..4 {
        let out = dir.path().join(format!("r{round}")).join("a").join("b");
        // Runs that succeed, and runs that fail at run time (they diverge) after creating
        // the directories: none may take a directory from under another.
        let children: Vec<_> = (0..8)
            .map(|i| {
                Command::new(env!("CARGO_BIN_EXE_mecanum"))
                    .arg("simulate")
                    .arg(if i % 2 == 0 { &short } else { &bad })
                    .arg("--out")
                    .arg(&out)
                    .env("RAYON_NUM_THREADS", "1")
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .expect("spawn")
            })
            .collect();
        for child in children {
            let output = child.wait_with_output().expect("wait");
            assert_ne!(output.status.code(), Some(2), "{}", stderr(&output));
        }
    }
}
