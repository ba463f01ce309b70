//! Every SVG the project writes, parsed as XML: `mecanum simulate --plot` (path, errors,
//! wheels), and the library's renderers through their commands (`robustness`: envelopes and
//! box plots; `compare-tuners`: convergence). Each must have the nominal `width`/`height`, a
//! `viewBox` of 4× that (the drawing resolution of `mecanum::figure`), non-empty lines whose
//! coordinates lie in the view box, and the same bytes on a second run.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mecanum::figure::SCALE;
use mecanum::run_plots::FIGURE_FILES;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios")
        .join(name)
}

fn mecanum(args: &[&std::ffi::OsStr]) -> Output {
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert!(
        output.status.success(),
        "mecanum {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// What [`check_svg`] found in a figure.
struct SvgFacts {
    /// Coordinates of all polylines, polygons and paths' points.
    coordinates: Vec<f64>,
    /// All text content, in document order.
    texts: Vec<String>,
}

/// Parses `bytes` as an SVG figure of `mecanum::figure` and checks its frame and lines.
fn check_svg(name: &str, bytes: &[u8]) -> SvgFacts {
    let text = std::str::from_utf8(bytes).unwrap_or_else(|e| panic!("{name}: not UTF-8: {e}"));
    let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("{name}: {e}"));
    let svg = doc.root_element();
    assert_eq!(svg.tag_name().name(), "svg", "{name}");
    let number = |key: &str| -> f64 {
        svg.attribute(key)
            .unwrap_or_else(|| panic!("{name}: no {key}"))
            .parse()
            .unwrap_or_else(|e| panic!("{name}: {key}: {e}"))
    };
    let (width, height) = (number("width"), number("height"));
    assert!(
        width >= 400.0 && height >= 300.0,
        "{name}: {width} × {height}"
    );
    let view_box: Vec<f64> = svg
        .attribute("viewBox")
        .unwrap_or_else(|| panic!("{name}: no viewBox"))
        .split_whitespace()
        .map(|v| v.parse().expect("a viewBox number"))
        .collect();
    let scale = f64::from(SCALE);
    assert_eq!(
        view_box,
        [0.0, 0.0, scale * width, scale * height],
        "{name}: the viewBox is the drawing resolution"
    );
    let mut coordinates = Vec::new();
    let mut lines = 0;
    for node in doc.descendants().filter(|n| n.is_element()) {
        let points = match node.tag_name().name() {
            "polyline" | "polygon" => node.attribute("points"),
            "path" => node.attribute("d"),
            _ => None,
        };
        let Some(points) = points else { continue };
        let values: Vec<f64> = points
            .split(|c: char| c == ',' || c.is_whitespace() || c.is_ascii_alphabetic())
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap_or_else(|e| panic!("{name}: {s:?}: {e}")))
            .collect();
        if values.len() >= 4 {
            lines += 1;
        }
        for pair in values.chunks(2) {
            // Inside the view box, to the width of the thickest line (lines at the frame).
            assert!(
                pair.iter().all(|v| v.is_finite())
                    && (-8.0..=view_box[2] + 8.0).contains(&pair[0])
                    && (pair.len() < 2 || (-8.0..=view_box[3] + 8.0).contains(&pair[1])),
                "{name}: point {pair:?} outside the view box {view_box:?}"
            );
        }
        coordinates.extend(values);
    }
    assert!(lines >= 2, "{name}: {lines} lines with two or more points");
    let texts = doc
        .descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(str::to_owned)
        .collect();
    SvgFacts { coordinates, texts }
}

/// The share of coordinates that are not whole nominal pixels: a figure drawn at the nominal
/// size (no staircases of sub-pixel steps) has none.
fn sub_pixel_share(coordinates: &[f64]) -> f64 {
    let scale = f64::from(SCALE);
    let off_grid = coordinates.iter().filter(|v| *v % scale != 0.0).count();
    off_grid as f64 / coordinates.len().max(1) as f64
}

fn simulate(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "simulate".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    mecanum(&args)
}

#[test]
fn simulate_plot_writes_three_valid_svgs_identical_across_runs() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = fixture("paper-circle.toml");
    let runs = [dir.path().join("a"), dir.path().join("b")];
    for out in &runs {
        let output = simulate(&circle, out, &["--plot", "--log-every", "10"]);
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(stdout.contains("wheels.svg"), "{stdout}");
    }
    for file in FIGURE_FILES {
        let first = fs::read(runs[0].join(file)).expect(file);
        let second = fs::read(runs[1].join(file)).expect(file);
        assert!(first == second, "{file} differs between two runs");
        let facts = check_svg(file, &first);
        // Curves at 4× resolution land off the nominal pixel grid about 3 times in 4; a
        // third is far above the 0 of a figure drawn at nominal size.
        if file != "wheels.svg" {
            let share = sub_pixel_share(&facts.coordinates);
            assert!(
                share > 0.33,
                "{file}: only {share:.2} of coordinates off-grid"
            );
        }
    }
    // The path figure names the robot's outline with its size from the scenario (2a × 2b).
    let path = check_svg(
        "path.svg",
        &fs::read(runs[0].join("path.svg")).expect("path"),
    );
    assert!(
        path.texts.iter().any(|t| t.contains("0.4 m × 0.3 m")),
        "{:?}",
        path.texts
    );
    // The logarithmic panel labels decades only (no 9·10⁻⁴ under 10⁻³).
    let errors = check_svg(
        "errors.svg",
        &fs::read(runs[0].join("errors.svg")).expect("errors"),
    );
    let decades = errors
        .texts
        .iter()
        .filter(|t| {
            t.strip_prefix("10").is_some_and(|exponent| {
                !exponent.is_empty() && exponent.chars().all(|c| "⁻⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c))
            })
        })
        .count();
    assert!(decades >= 3, "{:?}", errors.texts);
    assert!(
        !errors.texts.iter().any(|t| t.contains("·10")),
        "{:?}",
        errors.texts
    );
    // The figures belong to the output set: a run without --plot into the same directory
    // removes them with the rest of the previous set.
    simulate(&circle, &runs[0], &[]);
    for file in FIGURE_FILES {
        assert!(
            !runs[0].join(file).exists(),
            "{file} left from the previous run"
        );
    }
}

#[test]
fn log_every_keeps_every_nth_row_and_the_last_without_changing_the_summary() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = fixture("paper-circle.toml");
    let (full, thin) = (dir.path().join("full"), dir.path().join("thin"));
    simulate(&circle, &full, &[]);
    simulate(&circle, &thin, &["--log-every", "10"]);
    let rows = |dir: &Path| -> Vec<String> {
        fs::read_to_string(dir.join("log.csv"))
            .expect("log.csv")
            .lines()
            .skip(1)
            .map(str::to_owned)
            .collect()
    };
    let (all, kept) = (rows(&full), rows(&thin));
    // One lap: duration 2π/0.4 = 15.70796 s at h = 1 ms is ⌈15707.96⌉ = 15,708 steps (the last
    // one shortened), so 15,709 rows with t = 0; every 10th is rows 0, 10, …, 15,700
    // (1,571 rows) plus the last: 1,572.
    assert_eq!(all.len(), 15_709);
    assert_eq!(kept.len(), 1_572);
    let expected: Vec<&String> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 10 == 0 || *i == all.len() - 1)
        .map(|(_, row)| row)
        .collect();
    assert!(
        kept.iter().eq(expected),
        "the kept rows are not rows 0, 10, … and the last"
    );
    // The metrics are of the full run: summary.json is the same bytes.
    assert_eq!(
        fs::read(full.join("summary.json")).expect("summary"),
        fs::read(thin.join("summary.json")).expect("summary")
    );
    // Without --plot no figure is written.
    for file in FIGURE_FILES {
        assert!(!thin.join(file).exists(), "{file} written without --plot");
    }
}

#[test]
fn log_every_zero_is_refused_as_bad_input() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(fixture("paper-circle.toml"))
        .arg("--out")
        .arg(&out)
        .args(["--log-every", "0"])
        .output()
        .expect("the binary runs");
    assert_eq!(output.status.code(), Some(2));
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(err.contains("--log-every"), "{err}");
    assert!(!out.join("log.csv").exists());
}

#[test]
fn wheels_figure_draws_the_actuator_limit_when_the_scenario_has_one() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // The limited circle, cut to 1 s: the limit's line and legend do not depend on the length.
    let text = fs::read_to_string(fixture("paper-circle-limited.toml")).expect("fixture");
    let short = text
        .replace("duration = 15.707963267948966", "duration = 1.0")
        .replace("settling_time = 3.0", "settling_time = 0.5");
    assert_ne!(short, text, "the fixture's duration line moved");
    let scenario = dir.path().join("limited.toml");
    fs::write(&scenario, &short).expect("write scenario");
    let out = dir.path().join("out");
    simulate(&scenario, &out, &["--plot"]);
    let wheels = check_svg(
        "wheels.svg",
        &fs::read(out.join("wheels.svg")).expect("wheels"),
    );
    assert!(
        wheels.texts.iter().any(|t| t == "±max_torque = 1.5 N m"),
        "{:?}",
        wheels.texts
    );
    assert!(
        !wheels
            .texts
            .iter()
            .any(|t| t.starts_with('±') && t.contains("rad/s")),
        "no speed bound in the fixture, none drawn: {:?}",
        wheels.texts
    );

    // With a wheel-speed cap tighter than the motor's free speed, the cap is the bound drawn.
    let capped = short.replace(
        "max_torque = 1.5 ",
        "max_torque = 1.5\nmax_wheel_speed = 20.0\nstall_torque = 2.0\nfree_speed = 30.0\n",
    );
    assert_ne!(capped, short, "the fixture's max_torque line moved");
    fs::write(&scenario, capped).expect("write scenario");
    simulate(&scenario, &out, &["--plot"]);
    let wheels = check_svg(
        "wheels.svg",
        &fs::read(out.join("wheels.svg")).expect("wheels"),
    );
    assert!(
        wheels
            .texts
            .iter()
            .any(|t| t == "±max_wheel_speed = 20 rad/s"),
        "{:?}",
        wheels.texts
    );
}

/// The reproduction's committed figures (docs/figures, written by `cargo xtask reproduce`)
/// pass the same checks as the command line's.
#[test]
fn committed_figures_are_valid_svgs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/figures");
    let mut count = 0;
    for entry in fs::read_dir(&dir).expect("docs/figures") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "svg") {
            let name = path.display().to_string();
            check_svg(&name, &fs::read(&path).expect("figure"));
            count += 1;
        }
    }
    assert!(count > 0, "no SVG under {}", dir.display());
}

#[test]
fn robustness_and_comparison_figures_are_valid_svgs_identical_across_runs() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // The paper's circle cut to 0.6 s, three runs per configuration: small, same code path.
    let text = fs::read_to_string(fixture("paper-circle.toml")).expect("fixture");
    let short = text
        .replace("duration = 15.707963267948966", "duration = 0.6")
        .replace("settling_time = 3.0", "settling_time = 0.3");
    let scenario = dir.path().join("short.toml");
    fs::write(&scenario, short).expect("write scenario");
    let study = dir.path().join("study.toml");
    fs::write(
        &study,
        "seed = 5\nruns = 3\nenvelope_interval = 0.1\n[[configuration]]\nname = \"nominal\"\n\
         [[configuration]]\nname = \"perturbed\"\nparameters = 0.1\n\
         pose_noise = [0.001, 0.001, 0.01]\n",
    )
    .expect("write study");
    let circle = fixture("paper-circle.toml");
    let mut outputs = Vec::new();
    for run in ["a", "b"] {
        let robust = dir.path().join(format!("robust-{run}"));
        mecanum(&[
            "robustness".as_ref(),
            scenario.as_os_str(),
            "--study".as_ref(),
            study.as_os_str(),
            "--out".as_ref(),
            robust.as_os_str(),
        ]);
        let tuners = dir.path().join(format!("tuners-{run}"));
        mecanum(&[
            "compare-tuners".as_ref(),
            circle.as_os_str(),
            "--seeds".as_ref(),
            "2".as_ref(),
            "--budget".as_ref(),
            "60".as_ref(),
            "--horizon".as_ref(),
            "0.2".as_ref(),
            "--out".as_ref(),
            tuners.as_os_str(),
        ]);
        outputs.push((robust, tuners));
    }
    let files = [
        "envelope-nominal.svg",
        "envelope-perturbed.svg",
        "boxplot-objective.svg",
        "boxplot-settled-position-error.svg",
        "boxplot-peak-torque.svg",
    ]
    .map(|f| (true, f))
    .into_iter()
    .chain([(false, "convergence.svg")]);
    for (robustness, file) in files {
        let read = |(r, t): &(PathBuf, PathBuf)| {
            fs::read(if robustness { r } else { t }.join(file)).expect(file)
        };
        let (first, second) = (read(&outputs[0]), read(&outputs[1]));
        assert!(first == second, "{file} differs between two runs");
        let facts = check_svg(file, &first);
        // Log axes are labelled with powers of ten or round mantissas (10⁻³, 2·10⁻³), never
        // in plotters' own `1.0e-3` form.
        assert!(
            !facts.texts.iter().any(|t| t.contains("e-")),
            "{file}: {:?}",
            facts.texts
        );
    }
}
