//! `mecanum identify` and `mecanum excite` as processes: bad input exits 2 naming the file,
//! line and column or the key; weak data exit 1 naming the parameter; a simulated excitation
//! run identifies its robot and writes the four files.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn mecanum(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

const ROBOT: &str = "[robot]\nwheel_radius = 0.06\nhalf_length = 0.2\nhalf_width = 0.18\n\
                     wheel_mass = 0.3\n";

const HEADER: &str = "t,phi_1,phi_2,phi_3,phi_4,tau_1,tau_2,tau_3,tau_4\n";

/// A log of `rows` rows at 1 kHz with wheel angles of a robot accelerating forward.
fn log(rows: usize) -> String {
    let mut text = String::from(HEADER);
    for i in 0..rows {
        let t = i as f64 * 1e-3;
        let phi = 5.0 * t * t;
        text.push_str(&format!("{t},{phi},{phi},{phi},{phi},0.1,0.1,0.1,0.1\n"));
    }
    text
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn identify(dir: &Path, log_text: &str, extra: &[&str]) -> Output {
    fs::write(dir.join("robot.toml"), ROBOT).expect("write");
    fs::write(dir.join("log.csv"), log_text).expect("write");
    let mut args = vec![
        "identify",
        "log.csv",
        "--robot",
        "robot.toml",
        "--out",
        "out",
    ];
    args.extend_from_slice(extra);
    mecanum(&args, dir)
}

#[test]
fn bad_logs_and_fixes_exit_2_naming_the_fault() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let good = log(2000);
    // A time that does not increase, on line 501 (the header is line 1).
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    lines[500] = lines[499].clone();
    let repeated = lines.join("\n");
    let cases: Vec<(String, Vec<&str>, Vec<&str>)> = vec![
        (
            repeated,
            vec![],
            vec!["log.csv: line 501, column `t`", "strictly increasing"],
        ),
        (
            good.replace("tau_4", "torque_4"),
            vec![],
            vec!["log.csv: line 1: the header has no column `tau_4`"],
        ),
        (
            good.replacen("0.1,0.1,0.1,0.1\n0.001", "0.1,NaN,0.1,0.1\n0.001", 1),
            vec![],
            vec!["log.csv: line 2, column `tau_2`: \"NaN\" is not a finite number"],
        ),
        (
            log(50),
            vec![],
            vec!["log.csv: 50 samples, expected at least 200"],
        ),
        (
            good.clone(),
            vec!["--fix", "mass=3"],
            vec!["--fix \"mass=3\": unknown key `mass`"],
        ),
    ];
    for (text, extra, wanted) in cases {
        let output = identify(dir.path(), &text, &extra);
        assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
        for w in wanted {
            assert!(
                stderr(&output).contains(w),
                "wanted {w:?} in {}",
                stderr(&output)
            );
        }
        assert!(!dir.path().join("out/identify.json").exists());
    }
    // The paper's models are refused with the reason.
    fs::write(
        dir.path().join("paper.toml"),
        format!("{ROBOT}model = \"paper-lagrangian\"\n"),
    )
    .expect("write");
    let output = mecanum(
        &[
            "identify",
            "log.csv",
            "--robot",
            "paper.toml",
            "--out",
            "out",
        ],
        dir.path(),
    );
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains("m_p = m"), "{}", stderr(&output));
}

#[test]
fn a_robot_at_rest_exits_1_naming_what_to_excite() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let mut text = String::from(HEADER);
    for i in 0..3000 {
        text.push_str(&format!("{},0,0,0,0,0,0,0,0\n", i as f64 * 1e-3));
    }
    let output = identify(dir.path(), &text, &[]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(
        message.contains("cannot separate") && message.contains("m = m_p + 4 I_w / r²"),
        "{message}"
    );
    assert!(message.contains("at rest"), "{message}");
}

/// The robot `mecanum excite` plans for: the owner's guess (measured geometry, guessed
/// dynamics), with actuator limits.
const NOMINAL: &str = "[robot]\nplatform_mass = 9.0\nwheel_mass = 0.35\nplatform_inertia = 0.25\n\
                       wheel_inertia = 0.001\nwheel_radius = 0.07\nhalf_length = 0.22\n\
                       half_width = 0.2\nfriction_coefficient = 0.01\n\
                       mass_center_offset = [0.0, 0.0]\n\n[actuator]\nmax_torque = 4.0\n\
                       max_wheel_speed = 30.0\n";

/// What a ruler and a scale give of the same robot.
const MEASURED: &str =
    "[robot]\nwheel_radius = 0.07\nhalf_length = 0.22\nhalf_width = 0.2\nwheel_mass = 0.35\n";

/// The true robot: the same geometry, other dynamics (the guess is 10–40 % off).
const TRUE_DYNAMICS: [(&str, f64); 5] = [
    ("platform_mass", 11.5),
    ("platform_inertia", 0.34),
    ("wheel_inertia", 0.0016),
    ("friction_coefficient", 0.018),
    ("mass_center_offset", 0.0),
];
const TRUE_OFFSET: [f64; 2] = [0.025, -0.018];

/// The base parameters (m, m_p, m_r h1, m_r h2, I_C, μ m_p) of the true robot, written out.
fn true_base() -> [f64; 6] {
    let (m_r, i_r, i_w, mu) = (11.5, 0.34, 0.0016, 0.018);
    let (m_w, r, a, b) = (0.35, 0.07, 0.22, 0.2);
    let [h1, h2] = TRUE_OFFSET;
    let m_p = m_r + 4.0 * m_w;
    let k = 4.0 * i_w / (r * r);
    let i_c = i_r + m_r * (h1 * h1 + h2 * h2) + 4.0 * m_w * (a * a + b * b) + k * (a + b) * (a + b);
    [m_p + k, m_p, m_r * h1, m_r * h2, i_c, mu * m_p]
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn succeed(args: &[&str], dir: &Path) -> Output {
    let output = mecanum(args, dir);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{args:?}: {}{}",
        stdout(&output),
        stderr(&output)
    );
    output
}

/// `excitation.toml` with its `[robot]` table replaced by the true robot.
fn on_the_true_robot(scenario: &str) -> String {
    let start = scenario.find("[robot]\n").expect("a [robot] table");
    let end = start
        + scenario[start..]
            .find("\n[")
            .expect("a table after [robot]");
    let mut robot = String::from("[robot]\n");
    for (key, value) in TRUE_DYNAMICS {
        if key != "mass_center_offset" {
            robot.push_str(&format!("{key} = {value:?}\n"));
        }
    }
    robot.push_str(&format!(
        "mass_center_offset = [{:?}, {:?}]\nwheel_mass = 0.35\nwheel_radius = 0.07\n\
         half_length = 0.22\nhalf_width = 0.2\n",
        TRUE_OFFSET[0], TRUE_OFFSET[1]
    ));
    format!("{}{robot}{}", &scenario[..start], &scenario[end..])
}

/// A small deterministic generator of standard normal draws (SplitMix64, Box–Muller): the
/// test needs no random-number crate.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn draw(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// `mecanum simulate`'s log.csv as a robot would log it: the wheel angles quantized at 4096
/// counts per revolution, the torques the robot knows off the applied ones by white noise of
/// σ = 1 % of the run's largest |τ|. The other columns are kept (and ignored by identify).
fn as_a_robot_logs_it(log: &str) -> String {
    let mut lines = log.lines();
    let header = lines.next().expect("a header");
    let columns: Vec<&str> = header.split(',').collect();
    let index = |name: &str| columns.iter().position(|c| *c == name).expect(name);
    let phi: Vec<usize> = (1..=4).map(|i| index(&format!("phi_{i}"))).collect();
    let tau: Vec<usize> = (1..=4).map(|i| index(&format!("tau_{i}"))).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    let largest = rows
        .iter()
        .flat_map(|row| tau.iter().map(|&j| row[j].abs()))
        .fold(0.0, f64::max);
    let count = 2.0 * std::f64::consts::PI / 4096.0;
    let mut noise = Normal(23);
    let mut out = format!("{header}\n");
    for mut row in rows {
        for &j in &phi {
            row[j] = (row[j] / count).round() * count;
        }
        for &j in &tau {
            row[j] += 0.01 * largest * noise.draw();
        }
        let fields: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).expect("read")).expect("JSON")
}

/// excite → simulate (on a true robot other than the planned one) → identify, through the
/// binary: the fit of the quantized, noisy log meets the targets on the base parameters
/// (m_p 3 %, m 2 %, I_C 5 %, (h1, h2) 5 mm, μ 15 %), and the written files serve the other
/// commands: study.toml `mecanum robustness`, robot.toml `mecanum design` and `kinematics`.
#[test]
fn excite_simulate_identify_round_trip_meets_the_targets() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let d = dir.path();
    fs::write(d.join("nominal.toml"), NOMINAL).expect("write");
    fs::write(d.join("measured.toml"), MEASURED).expect("write");
    let planned = succeed(&["excite", "nominal.toml", "--out", "excite"], d);
    assert!(
        stdout(&planned).contains("34 pulses over 30 s"),
        "{}",
        stdout(&planned)
    );
    let csv = fs::read_to_string(d.join("excite/excitation.csv")).expect("excitation.csv");
    assert!(csv.contains("t,v_x,v_y,omega\n"));
    assert!(csv.trim_end().ends_with(",0.0,0.0,0.0"), "ends at rest");
    let scenario = fs::read_to_string(d.join("excite/excitation.toml")).expect("excitation.toml");
    assert!(scenario.contains("kind = \"twist\"") && scenario.contains("max_torque = 4.0"));
    fs::write(d.join("excite/true.toml"), on_the_true_robot(&scenario)).expect("write");
    succeed(&["simulate", "excite/true.toml", "--out", "run"], d);
    let log = fs::read_to_string(d.join("run/log.csv")).expect("log.csv");
    fs::write(d.join("robot-log.csv"), as_a_robot_logs_it(&log)).expect("write");
    let output = succeed(
        &[
            "identify",
            "robot-log.csv",
            "--robot",
            "measured.toml",
            "--out",
            "id",
        ],
        d,
    );
    assert!(
        stdout(&output).contains("wrote 4 files"),
        "{}",
        stdout(&output)
    );
    let report = json(&d.join("id/identify.json"));
    let base = &report["base_parameters"];
    let value = |key: &str| base[key]["value"].as_f64().expect(key);
    let pair = |key: &str, i: usize| base[key]["value"][i].as_f64().expect(key);
    let truth = true_base();
    let relative = |fitted: f64, true_value: f64| (fitted - true_value).abs() / true_value.abs();
    let m_r = report["parameters"]["platform_mass"]["value"]
        .as_f64()
        .expect("m_r");
    let h = |i: usize| {
        report["parameters"]["mass_center_offset"]["value"][i]
            .as_f64()
            .expect("h")
    };
    let errors = [
        ("m_p", relative(value("momentum_mass"), truth[1]), 0.03),
        ("m", relative(value("translational_mass"), truth[0]), 0.02),
        ("I_C", relative(value("yaw_inertia"), truth[4]), 0.05),
        ("h1", (h(0) - TRUE_OFFSET[0]).abs(), 0.005),
        ("h2", (h(1) - TRUE_OFFSET[1]).abs(), 0.005),
        ("μ m_p", relative(value("friction_mass"), truth[5]), 0.15),
    ];
    for (name, error, limit) in errors {
        eprintln!("{name}: error {error:.3e} (target {limit})");
        assert!(
            error <= limit,
            "{name}: error {error:.3e} > {limit}: {base}"
        );
    }
    // The first moments are m_r h: the pair and the offset agree.
    assert!((pair("first_moment", 0) - m_r * h(0)).abs() < 1e-9 * m_r);
    // The keys of identify.json, in the documented order (the file's, not serde_json's).
    let text = fs::read_to_string(d.join("id/identify.json")).expect("identify.json");
    let keys = [
        "parameters",
        "base_parameters",
        "covariance",
        "fit",
        "validation",
        "ignored_columns",
        "slip",
    ];
    let at: Vec<usize> = keys
        .iter()
        .map(|k| {
            text.find(&format!("\n  \"{k}\": "))
                .unwrap_or_else(|| panic!("{k}"))
        })
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{keys:?} at {at:?}");
    assert_eq!(
        report.as_object().map(serde_json::Map::len),
        Some(keys.len())
    );
    assert_eq!(
        report["covariance"]["keys"].as_array().map(Vec::len),
        Some(6)
    );
    let ignored: Vec<&str> = report["ignored_columns"]
        .as_array()
        .expect("ignored_columns")
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    assert!(
        ignored.contains(&"x") && ignored.contains(&"phi_dot_1"),
        "{ignored:?}"
    );
    assert!(
        !ignored
            .iter()
            .any(|c| c.starts_with("tau_") || c.starts_with("phi_") && !c.starts_with("phi_dot"))
    );
    let all = report["validation"]["rms_wheel_speed_error_all"]
        .as_f64()
        .expect("validation");
    assert!(all.is_finite() && all >= 0.0);
    assert!(report["fit"]["condition_number"].as_f64().expect("κ") < 1e3);
    // Every fitted value of robot.toml has its 95 % interval as a comment.
    let robot = fs::read_to_string(d.join("id/robot.toml")).expect("robot.toml");
    for key in [
        "platform_mass",
        "platform_inertia",
        "wheel_inertia",
        "friction_coefficient",
    ] {
        let line = robot
            .lines()
            .find(|l| l.starts_with(&format!("{key} =")))
            .unwrap_or_else(|| panic!("{key} in {robot}"));
        assert!(
            line.contains("# ") && line.contains("95 % interval ["),
            "{line}"
        );
    }
    assert!(
        fs::read_to_string(d.join("id/fit.svg"))
            .expect("fit.svg")
            .starts_with("<svg")
    );
    // robot.toml is a robot-only file that design and kinematics take as it is.
    let designed = succeed(&["design", "id/robot.toml", "--out", "gains.json"], d);
    assert!(
        stdout(&designed).contains("K diagonal"),
        "{}",
        stdout(&designed)
    );
    let kinematics = succeed(&["kinematics", "--twist", "0.1,0,0", "id/robot.toml"], d);
    assert!(
        stdout(&kinematics).contains("r = 0.07 m"),
        "{}",
        stdout(&kinematics)
    );
    // study.toml is a robustness study: the identified robot on a short circle.
    fs::write(
        d.join("circle.toml"),
        format!("{robot}\n[trajectory]\nkind = \"circle\"\n\n[simulation]\nduration = 2.0\n"),
    )
    .expect("write");
    let study = succeed(
        &[
            "robustness",
            "circle.toml",
            "--study",
            "id/study.toml",
            "--out",
            "robust",
        ],
        d,
    );
    assert!(stdout(&study).contains("identified"), "{}", stdout(&study));
}

#[test]
fn excite_refuses_bad_options_and_incomplete_robots_with_status_2() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let d = dir.path();
    fs::write(d.join("nominal.toml"), NOMINAL).expect("write");
    fs::write(d.join("measured.toml"), MEASURED).expect("write");
    for (args, wanted) in [
        (
            vec!["excite", "nominal.toml", "--out", "o", "--duration", "1"],
            "--duration = 1: expected a duration in [5, 3600] s",
        ),
        (
            vec!["excite", "nominal.toml", "--out", "o", "--space", "3"],
            "expected two lengths X,Y > 0 (m)",
        ),
        (
            vec!["excite", "nominal.toml", "--out", "o", "--space", "0.5,0.5"],
            "leaves no room to move",
        ),
        (
            vec!["excite", "measured.toml", "--out", "o"],
            "robot.platform_mass",
        ),
    ] {
        let output = mecanum(&args, d);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(
            stderr(&output).contains(wanted),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(!d.join("o/excitation.csv").exists());
    }
}

/// `mecanum excite -` reads the robot from standard input once (it needs both `[robot]` and
/// `[actuator]` of it) and plans what it plans from the file.
#[test]
fn excite_reads_the_robot_from_standard_input() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/guide/my-robot.toml");
    let from_file = mecanum(
        &["excite", robot.to_str().expect("UTF-8"), "--out", "file"],
        dir.path(),
    );
    assert!(from_file.status.success(), "{}", stderr(&from_file));
    let piped = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["excite", "-", "--out", "stdin"])
        .current_dir(dir.path())
        .stdin(fs::File::open(&robot).expect("robot file"))
        .output()
        .expect("the binary runs");
    assert!(piped.status.success(), "{}", stderr(&piped));
    let read = |sub: &str| fs::read(dir.path().join(sub).join("excitation.csv")).expect("csv");
    assert_eq!(read("stdin"), read("file"));
}
