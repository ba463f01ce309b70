//! The loop the identification closes: log → identify → design → track. A robot whose
//! dynamics are far from the paper's preset values (the same geometry, a lighter wheel, another
//! mass, inertia, mass-centre offset and friction) is excited by `mecanum excite`'s program
//! under a controller designed on the preset, logged as a robot logs (angles quantized at 4096
//! counts per revolution, torques with 1 % white noise), and identified. On the paper's circle
//! with the feed-forward on, the controller designed from the identified robot must leave a
//! settled error at least 10× smaller than the one designed from the preset, both on the true
//! robot: the feed-forward is only as good as its model.

use mecanum::excite::plan;
use mecanum::identify::{Fixes, IdentificationLog, identify};
use mecanum::scenario::Scenario;
use mecanum_model::RobotParams;
use mecanum_sim::Recording;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod identify_support;

/// The true robot: the paper's geometry (r, a, b), other dynamics.
fn true_robot() -> RobotParams {
    RobotParams {
        platform_mass: 10.5,
        wheel_mass: 0.25,
        platform_inertia: 0.32,
        wheel_inertia: 1.5e-3,
        mass_center_offset: [0.03, -0.02],
        friction_coefficient: 0.02,
        ..RobotParams::paper()
    }
}

/// The settled tracking error max(|e_x|, |e_y|) over [settling_time, T] of the paper's circle
/// with the feed-forward, the controller designed on `design`, run on `plant`.
fn settled_error(design: &RobotParams, plant: &RobotParams) -> f64 {
    let circle = Scenario::from_toml_str(
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"circle\"\n\
         [controller]\nfeedforward = true\n",
        "circle.toml",
        std::path::Path::new(""),
    )
    .expect("the paper's circle")
    .with_robot(*design)
    .expect("a valid design robot");
    let output = circle
        .run_on(plant, Recording::MetricsOnly)
        .expect("the run converges");
    let [x, y, _] = output.metrics.settled_max_abs_error;
    x.max(y)
}

#[test]
fn a_controller_designed_from_the_identified_robot_tracks_ten_times_better() {
    let preset = RobotParams::paper();
    let truth = true_robot();
    // The excitation is planned on what the owner knows before identifying: the preset.
    let planned = plan(&preset, None, [3.0, 3.0], 20.0).expect("a plan");
    let dir = tempfile::tempdir().expect("temporary directory");
    std::fs::write(dir.path().join("excitation.csv"), &planned.csv).expect("write");
    std::fs::write(dir.path().join("excitation.toml"), &planned.toml).expect("write");
    let excitation =
        Scenario::from_toml_path(&dir.path().join("excitation.toml")).expect("excitation.toml");
    let run = excitation
        .run_on(&truth, Recording::FullLog)
        .expect("the excitation run on the true robot");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let largest = run
        .log
        .iter()
        .map(|row| row.torques.amax())
        .fold(0.0, f64::max);
    let count = 2.0 * std::f64::consts::PI / identify_support::COUNTS_PER_REVOLUTION;
    let t: Vec<f64> = run.log.iter().map(|row| row.t).collect();
    let phi: Vec<[f64; 4]> = run
        .log
        .iter()
        .map(|row| std::array::from_fn(|i| (row.state.phi[i] / count).round() * count))
        .collect();
    let tau: Vec<[f64; 4]> = run
        .log
        .iter()
        .map(|row| {
            std::array::from_fn(|i| {
                row.torques[i] + 0.01 * largest * identify_support::normal(&mut rng)
            })
        })
        .collect();
    let log =
        IdentificationLog::from_samples("excitation", &t, &phi, &tau, None).expect("a valid log");
    // identify reads only r, a, b, m_w, g, ε and the model of the robot it is given.
    let measured = RobotParams {
        wheel_mass: truth.wheel_mass,
        ..preset
    };
    let identified = identify(&[log], &measured, &Fixes::none())
        .expect("an identification")
        .robot;
    let from_preset = settled_error(&preset, &truth);
    let from_identified = settled_error(&identified, &truth);
    let from_truth = settled_error(&truth, &truth);
    eprintln!(
        "settled error on the true robot: designed from the preset {from_preset:.3e} m, from \
         the identified robot {from_identified:.3e} m, from the truth {from_truth:.3e} m"
    );
    assert!(
        10.0 * from_identified <= from_preset,
        "identified {from_identified:.3e} m against preset {from_preset:.3e} m"
    );
}
