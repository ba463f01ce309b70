//! The fixture of the C test (`tests/c/replay.c`) and of `tests/fixture.rs`, written by the Rust
//! step: the paper's circle's first second (the paper's robot and gains, from its initial point
//! (1, 0, π/2) at rest, RK4 at 1 ms), every 10 ms. Its layout is in `tests/fixtures/README.md`:
//!
//! * `paper-circle-gains.json`, `paper-circle-ff-gains.json`: the gains files of the paper's
//!   design, without and with the feed-forward, as `mecanum design` writes them;
//! * `paper-circle-gains-arrays.txt`: the first one's gains as the arrays of
//!   `mecanum_controller_from_arrays`;
//! * `paper-circle-replay.txt`: one row per sample: what the controller saw (state, wheel
//!   speeds, reference) and what the Rust step answered (torques in f64 with and without the
//!   feed-forward and with a wheel-speed limit, in f32 without and with the limit), the wheel
//!   angles and the Rust odometry's pose from them (without and with a gyro, and in f32).
//!
//! Every float is written as its bits in hex, so that C reads back exactly what Rust wrote.

#![allow(dead_code, clippy::unwrap_used)]

use std::fmt::Write;
use std::path::PathBuf;

use mecanum_model::{Odometry, Robot, RobotParams};
use mecanum_sim::gains_file::GainsFile;
use mecanum_sim::{
    Controller, Desaturate, FixedGainLqr, Gains, HybridLqr, HybridLqrSettings, PlantState,
    Recording, SimulationSettings, WheelSpeedLimit, simulate,
};
use mecanum_trajectories::Circle;
use nalgebra::Vector3;

/// The folder of the fixture files.
pub(crate) fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// The wheel-speed limit of the limited columns: 6 rad/s, scaled. The reference needs about
/// 8 rad/s on the paper's circle (0.4 m/s at r = 0.05 m), so it is active through the run.
pub(crate) const LIMIT: WheelSpeedLimit = WheelSpeedLimit {
    max_speed: 6.0,
    desaturate: Desaturate::Scale,
};

/// Samples of the run between two rows (RK4 steps of 1 ms: a row every 10 ms).
pub(crate) const ROW_EVERY: usize = 10;

/// The rows of the replay file: the first second, both ends included.
pub(crate) const ROWS: usize = 101;

/// The columns of a replay row: name and number of values. The f64 columns come first, then
/// the f32 ones (`F32_COLUMNS`).
pub(crate) const F64_COLUMNS: [(&str, usize); 14] = [
    ("t", 1),
    ("q", 3),
    ("q_dot", 3),
    ("wheel_speeds", 4),
    ("pose_d", 3),
    ("velocity_d", 3),
    ("acceleration_d", 3),
    ("tau", 4),
    ("tau_ff", 4),
    ("tau_limited", 4),
    ("phi", 4),
    ("odometry", 3),
    ("odometry_gyro", 3),
    ("gyro", 1),
];

/// The f32 columns of a replay row, after the f64 ones.
pub(crate) const F32_COLUMNS: [(&str, usize); 3] =
    [("tau_f32", 4), ("tau_f32_limited", 4), ("odometry_f32", 3)];

/// The number of f64 values in a row.
pub(crate) const F64_WORDS: usize = 43;

/// The number of f32 values in a row.
pub(crate) const F32_WORDS: usize = 11;

/// The offset of the f64 column `name` in a row.
pub(crate) fn offset(name: &str) -> usize {
    let mut at = 0;
    for (column, len) in F64_COLUMNS {
        if column == name {
            return at;
        }
        at += len;
    }
    panic!("no f64 column {name}")
}

fn header() -> String {
    let columns = |set: &[(&str, usize)]| {
        set.iter()
            .map(|(name, n)| {
                if *n == 1 {
                    (*name).to_owned()
                } else {
                    format!("{name}[{n}]")
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!(
        "# mecanum-ffi replay fixture (tests/fixtures/README.md): {ROWS} rows, each {F64_WORDS} \
         f64 as 16 hex digits of their bits, then {F32_WORDS} f32 as 8: {} | {}\n",
        columns(&F64_COLUMNS),
        columns(&F32_COLUMNS)
    )
}

/// The paper's gains, without and with the feed-forward.
pub(crate) fn paper_gains() -> (Gains, Gains) {
    let robot = Robot::paper();
    let paper = HybridLqrSettings::paper();
    let with_ff = HybridLqrSettings {
        feedforward: true,
        ..paper
    };
    (
        Gains::design(&robot, &paper).unwrap(),
        Gains::design(&robot, &with_ff).unwrap(),
    )
}

/// The files of the fixture: name and text.
pub(crate) fn fixture_files() -> Vec<(&'static str, String)> {
    let (gains, gains_ff) = paper_gains();
    let json = |g: Gains| {
        GainsFile::new(
            g,
            "mecanum-ffi tests/common: Robot::paper(), HybridLqrSettings::paper()",
            "paper-circle",
        )
        .to_json()
        .unwrap()
    };
    vec![
        ("paper-circle-gains.json", json(gains)),
        ("paper-circle-ff-gains.json", json(gains_ff)),
        ("paper-circle-gains-arrays.txt", arrays(&gains)),
        ("paper-circle-replay.txt", replay_rows(&gains, &gains_ff)),
    ]
}

fn hex64(values: impl IntoIterator<Item = f64>) -> String {
    values
        .into_iter()
        .map(|x| format!("{:016x}", x.to_bits()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The design model's parameters in `MecanumRobotParams`' field order (the model variant
/// apart).
pub(crate) fn params_values(p: &RobotParams) -> [f64; 12] {
    [
        p.platform_mass,
        p.wheel_mass,
        p.platform_inertia,
        p.wheel_inertia,
        p.wheel_radius,
        p.half_length,
        p.half_width,
        p.mass_center_offset[0],
        p.mass_center_offset[1],
        p.friction_coefficient,
        p.gravity,
        p.friction_smoothing,
    ]
}

fn arrays(gains: &Gains) -> String {
    let p = &gains.design_model;
    let variant = match p.variant {
        mecanum_model::ModelVariant::Nonholonomic => 0,
        mecanum_model::ModelVariant::PaperLagrangian => 1,
        mecanum_model::ModelVariant::AsPrinted => 2,
    };
    format!(
        "# mecanum-ffi fixture (tests/fixtures/README.md): paper-circle-gains.json as the \
         arrays of mecanum_controller_from_arrays, each f64 as 16 hex digits of its bits\n\
         k {}\nv {}\nkinematic_gain {}\nfeedforward {}\nsample_period {}\ndesign_model {}\n\
         model {variant}\n",
        hex64(gains.k.iter().flatten().copied()),
        hex64(gains.v.iter().flatten().copied()),
        hex64(gains.kinematic_gain),
        u8::from(gains.feedforward),
        hex64([gains.sample_period.unwrap_or(0.0)]),
        hex64(params_values(p)),
    )
}

fn replay_rows(gains: &Gains, gains_ff: &Gains) -> String {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let mut controller = HybridLqr::design(&robot, &HybridLqrSettings::paper()).unwrap();
    let initial = PlantState::new(
        Vector3::new(1.0, 0.0, std::f64::consts::FRAC_PI_2),
        Vector3::zeros(),
    );
    let settings = SimulationSettings {
        duration: 1.0,
        settling_time: 0.5,
        ..SimulationSettings::paper_circle()
    };
    let out = simulate(
        &robot,
        &mut controller,
        &circle,
        initial,
        &settings,
        Recording::FullLog,
    )
    .unwrap();
    assert_eq!(out.log.len(), (ROWS - 1) * ROW_EVERY + 1);
    let mut plain = FixedGainLqr::from_gains(gains).unwrap();
    let mut ff = FixedGainLqr::from_gains(gains_ff).unwrap();
    let mut limited = FixedGainLqr::from_gains(gains)
        .unwrap()
        .control_step()
        .clone();
    limited.set_wheel_speed_limit(Some(LIMIT));
    let single = plain.control_step().to_f32().unwrap();
    let single_limited = limited.to_f32().unwrap();
    let mut odometry = Odometry::new(&robot, initial.q);
    let mut odometry_gyro = Odometry::new(&robot, initial.q);
    let mut odometry_f32 = Odometry::<f32>::new(&robot, initial.q.map(|x| x as f32));
    let mut text = header();
    for row in out.log.iter().step_by(ROW_EVERY) {
        let (state, reference, phi_dot) = (&row.state, &row.reference, &row.wheel_speeds);
        let tau = plain.torques(row.t, state, phi_dot, reference);
        // The fixture's torques are the run's: the simulated controller is this step.
        assert_eq!(tau, row.torques, "t = {}", row.t);
        let tau_ff = ff.torques(row.t, state, phi_dot, reference);
        let tau_limited = limited.torques(
            &state.q,
            &state.q_dot,
            state.q.z.sin_cos(),
            phi_dot,
            (
                &reference.pose,
                &reference.velocity,
                &reference.acceleration,
            ),
        );
        let to32 = |v: &Vector3<f64>| v.map(|x| x as f32);
        let q32 = to32(&state.q);
        let inputs32 = (
            q32.z.sin_cos(),
            phi_dot.map(|x| x as f32),
            to32(&reference.pose),
            to32(&reference.velocity),
        );
        let f32_step = |step: &mecanum_sim::FeedbackStep<f32>| {
            step.torques(&q32, inputs32.0, &inputs32.1, (&inputs32.2, &inputs32.3))
        };
        let (tau32, tau32_limited) = (f32_step(&single), f32_step(&single_limited));
        // A gyro that reads the true heading, wrapped to (−π, π] as an IMU reports it.
        let gyro = state.q.z.sin().atan2(state.q.z.cos());
        let pose = odometry.update_angles(&state.phi);
        let pose_gyro = odometry_gyro.update_with_gyro(gyro, &state.phi);
        let pose_f32 = odometry_f32.update_angles(&state.phi.map(|x| x as f32));
        let values: Vec<f64> = std::iter::once(row.t)
            .chain(state.q.iter().copied())
            .chain(state.q_dot.iter().copied())
            .chain(phi_dot.iter().copied())
            .chain(reference.pose.iter().copied())
            .chain(reference.velocity.iter().copied())
            .chain(reference.acceleration.iter().copied())
            .chain(tau.iter().copied())
            .chain(tau_ff.iter().copied())
            .chain(tau_limited.iter().copied())
            .chain(state.phi.iter().copied())
            .chain(pose.iter().copied())
            .chain(pose_gyro.iter().copied())
            .chain([gyro])
            .collect();
        assert_eq!(values.len(), F64_WORDS);
        let singles: Vec<String> = tau32
            .iter()
            .chain(tau32_limited.iter())
            .chain(pose_f32.iter())
            .map(|x| format!("{:08x}", x.to_bits()))
            .collect();
        writeln!(text, "{} {}", hex64(values), singles.join(" ")).unwrap();
    }
    text
}

/// One row of the replay file, parsed.
pub(crate) struct Row {
    /// The f64 columns ([`F64_COLUMNS`]).
    pub(crate) f64s: [f64; F64_WORDS],
    /// The f32 columns ([`F32_COLUMNS`]).
    pub(crate) f32s: [f32; F32_WORDS],
}

impl Row {
    /// The `N` values of the f64 column `name`.
    pub(crate) fn get<const N: usize>(&self, name: &str) -> [f64; N] {
        let at = offset(name);
        std::array::from_fn(|i| self.f64s[at + i])
    }

    /// A pointer to the f64 column `name`.
    pub(crate) fn ptr(&self, name: &str) -> *const f64 {
        self.f64s[offset(name)..].as_ptr()
    }

    /// The f64 column `name` (N values) rounded to f32, as C's `(float)` casts do.
    pub(crate) fn get32<const N: usize>(&self, name: &str) -> [f32; N] {
        self.get::<N>(name).map(|x| x as f32)
    }
}

/// Parses the replay file's text.
pub(crate) fn parse_rows(text: &str) -> Vec<Row> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(|line| {
            let words: Vec<&str> = line.split(' ').collect();
            assert_eq!(words.len(), F64_WORDS + F32_WORDS, "{line}");
            let f = |i: usize| f64::from_bits(u64::from_str_radix(words[i], 16).unwrap());
            let g = |i: usize| f32::from_bits(u32::from_str_radix(words[i], 16).unwrap());
            Row {
                f64s: std::array::from_fn(f),
                f32s: std::array::from_fn(|i| g(F64_WORDS + i)),
            }
        })
        .collect()
}

/// The fixture file `name`'s text.
pub(crate) fn read_fixture(name: &str) -> String {
    let path = fixture_dir().join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (MECANUM_BLESS_FIXTURE=1 cargo test --workspace --test fixture writes it)",
            path.display()
        )
    })
}
