//! The fixture of the C test (`tests/c/replay.c`), written by the Rust step: the paper's
//! circle's first second, every 10 ms, from the paper's initial point (at rest at
//! (1, 0, π/2), so the controller works to catch the reference). Each row holds the state and
//! the reference the controller sees and the torques of the Rust step for two gains files (the
//! paper's controller, and the same with the feed-forward) and of its f32 step, as the bits of
//! the floats in hex, so that C reads them back exactly.

#![allow(dead_code)]

use std::fmt::Write;
use std::path::PathBuf;

use mecanum_model::Robot;
use mecanum_sim::gains_file::GainsFile;
use mecanum_sim::{
    Controller, FixedGainLqr, Gains, HybridLqr, HybridLqrSettings, PlantState, Recording,
    SimulationSettings, simulate,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::{Vector3, Vector4};

/// The folder of the fixture files.
pub fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// The files of the fixture: name and text.
pub fn fixture_files() -> Vec<(&'static str, String)> {
    let robot = Robot::paper();
    let paper = HybridLqrSettings::paper();
    let with_ff = HybridLqrSettings {
        feedforward: true,
        ..paper
    };
    let gains = Gains::design(&robot, &paper).expect("the paper's design");
    let gains_ff = Gains::design(&robot, &with_ff).expect("the paper's design");
    let json = |g: Gains| {
        GainsFile::new(g, "HybridLqrSettings::paper()", "paper-circle")
            .to_json()
            .expect("encodes")
    };
    vec![
        ("paper-circle-gains.json", json(gains)),
        ("paper-circle-ff-gains.json", json(gains_ff)),
        (
            "paper-circle-replay.txt",
            replay_rows(&robot, &gains, &gains_ff),
        ),
    ]
}

/// The header line of the replay file: the columns, each a float's bits in hex (f64: 16
/// digits, f32: 8).
pub const COLUMNS: &str = "# t q[3] q_dot[3] wheel_speeds[4] pose_d[3] velocity_d[3] \
     acceleration_d[3] tau[4] tau_ff[4] tau_f32[4]  (f64 bits as 16 hex digits; tau_f32: f32 bits as 8)";

fn replay_rows(robot: &Robot, gains: &Gains, gains_ff: &Gains) -> String {
    let circle = Circle::paper();
    let mut controller = HybridLqr::design(robot, &HybridLqrSettings::paper()).expect("design");
    let initial = PlantState {
        q: Vector3::new(1.0, 0.0, std::f64::consts::FRAC_PI_2),
        q_dot: Vector3::zeros(),
    };
    let settings = SimulationSettings {
        duration: 1.0,
        settling_time: 0.5,
        ..SimulationSettings::paper_circle()
    };
    let out = simulate(
        robot,
        &mut controller,
        &circle,
        initial,
        &settings,
        Recording::FullLog,
    )
    .expect("the run");
    let mut plain = FixedGainLqr::from_gains(gains).expect("valid");
    let mut ff = FixedGainLqr::from_gains(gains_ff).expect("valid");
    let single = plain.control_step().to_f32().expect("no feed-forward");
    let mut text = String::from(COLUMNS);
    text.push('\n');
    for row in out.log.iter().step_by(10) {
        let state = row.state;
        let phi_dot = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
        let reference = circle.reference(row.t);
        let tau = plain.torques(row.t, &state, &phi_dot, &reference);
        let tau_ff = ff.torques(row.t, &state, &phi_dot, &reference);
        let to32 = |v: &Vector3<f64>| v.map(|x| x as f32);
        let q32 = to32(&state.q);
        let tau32 = single.torques(
            &q32,
            q32.z.sin_cos(),
            &phi_dot.map(|x| x as f32),
            (&to32(&reference.pose), &to32(&reference.velocity)),
        );
        let mut words: Vec<String> = vec![format!("{:016x}", row.t.to_bits())];
        let mut push = |values: &[f64]| {
            words.extend(values.iter().map(|x| format!("{:016x}", x.to_bits())));
        };
        push(state.q.as_slice());
        push(state.q_dot.as_slice());
        push(phi_dot.as_slice());
        push(reference.pose.as_slice());
        push(reference.velocity.as_slice());
        push(reference.acceleration.as_slice());
        push(tau.as_slice());
        push(tau_ff.as_slice());
        words.extend(tau32.iter().map(|x| format!("{:08x}", x.to_bits())));
        writeln!(text, "{}", words.join(" ")).expect("a String");
    }
    text
}

/// One row of the replay file, parsed.
pub struct Row {
    /// t, q, q̇, φ̇, pose_d, velocity_d, acceleration_d (23 doubles).
    pub inputs: [f64; 23],
    /// τ of the paper's gains.
    pub tau: Vector4<f64>,
    /// τ of the gains with the feed-forward.
    pub tau_ff: Vector4<f64>,
    /// τ of the f32 step.
    pub tau_f32: Vector4<f32>,
}

/// Parses the replay file's text.
pub fn parse_rows(text: &str) -> Vec<Row> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(|line| {
            let words: Vec<&str> = line.split(' ').collect();
            assert_eq!(words.len(), 35, "{line}");
            let f = |i: usize| f64::from_bits(u64::from_str_radix(words[i], 16).expect("hex"));
            let g = |i: usize| f32::from_bits(u32::from_str_radix(words[i], 16).expect("hex"));
            Row {
                inputs: std::array::from_fn(f),
                tau: Vector4::from_fn(|i, _| f(23 + i)),
                tau_ff: Vector4::from_fn(|i, _| f(27 + i)),
                tau_f32: Vector4::from_fn(|i, _| g(31 + i)),
            }
        })
        .collect()
}
