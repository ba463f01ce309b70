#![allow(clippy::unwrap_used)]

use mecanum_model::{ModelVariant, Robot, RobotParams};
use mecanum_sim::{
    Controller, FixedGainLqr, Gains, HybridLqr, HybridLqrSettings, LqrDesign, PlantState,
};
use mecanum_trajectories::Reference;
use nalgebra::{Vector3, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;

fn text_of(gains: Gains) -> String {
    GainsFile::new(gains, "dir/s.toml", "s").to_json().unwrap()
}

fn error_of(text: &str) -> String {
    match read_gains_str(text, "gains.json") {
        Err(GainsFileError(message)) => message,
        other => panic!("expected an input error, got {other:?}"),
    }
}

/// The file with `key` replaced by `value` (or removed, for `None`).
fn edited(gains: Gains, key: &str, value: Option<Value>) -> String {
    let mut object: Map<String, Value> = serde_json::from_str(&text_of(gains)).unwrap();
    match value {
        Some(v) => object.insert(key.to_owned(), v),
        None => object.remove(key),
    };
    serde_json::to_string(&object).unwrap()
}

fn vector3(rng: &mut ChaCha8Rng, scale: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| scale * rng.random_range(-1.0..1.0))
}

/// Design, write, read back, build the controller from the file alone: the torques equal
/// `HybridLqr::torques` bit for bit on 1,000 random states, with and without feed-forward.
fn round_trip_bit_for_bit(robot: &Robot, settings: &HybridLqrSettings, seed: u64) {
    let mut designed = HybridLqr::design(robot, settings).unwrap();
    let gains = Gains::of(robot, &designed);
    let text = text_of(gains);
    let back = read_gains_str(&text, "gains.json").unwrap();
    assert_eq!(back, gains);
    let mut fixed = FixedGainLqr::from_gains(&back).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in 0..1000 {
        let state = PlantState::new(vector3(&mut rng, 5.0), vector3(&mut rng, 1.0));
        let reference = Reference {
            pose: vector3(&mut rng, 5.0),
            velocity: vector3(&mut rng, 1.0),
            acceleration: vector3(&mut rng, 2.0),
        };
        let phi_dot = Vector4::from_fn(|_, _| rng.random_range(-30.0..30.0));
        let a = fixed.torques(0.0, &state, &phi_dot, &reference);
        let b = designed.torques(0.0, &state, &phi_dot, &reference);
        let bits = |v: Vector4<f64>| v.map(f64::to_bits);
        assert_eq!(bits(a), bits(b), "state {i}: {state:?}");
    }
}

#[test]
fn gains_file_round_trips_and_controller_matches_bit_for_bit() {
    let robot = Robot::paper();
    let paper = HybridLqrSettings::paper();
    round_trip_bit_for_bit(&robot, &paper, 1);
    let with_ff = HybridLqrSettings {
        feedforward: true,
        q: [3.1, 0.7, 11.0, 2.0],
        ..paper
    };
    round_trip_bit_for_bit(&robot, &with_ff, 2);
    let discrete = HybridLqrSettings {
        design: LqrDesign::Discrete { period: 0.005 },
        ..with_ff
    };
    round_trip_bit_for_bit(&robot, &discrete, 3);
    let printed = Robot::new(RobotParams {
        variant: ModelVariant::AsPrinted,
        mass_center_offset: [0.01, -0.02],
        ..RobotParams::paper()
    })
    .unwrap();
    round_trip_bit_for_bit(&printed, &with_ff, 4);
}

#[test]
fn file_has_the_metadata() {
    let gains = Gains::design(&Robot::paper(), &HybridLqrSettings::paper()).unwrap();
    let value: Value = serde_json::from_str(&text_of(gains)).unwrap();
    let keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut expected = GAINS_KEYS.to_vec();
    expected.sort_unstable();
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, expected);
    assert_eq!(value["format"], "mecanum-gains/1");
    assert_eq!(value["scenario"]["file"], "dir/s.toml");
    assert_eq!(
        value["wheel_order"],
        serde_json::json!(["FL", "FR", "RL", "RR"])
    );
    assert_eq!(
        value["ros2_wheel_order"],
        serde_json::json!(["FL", "FR", "RR", "RL"])
    );
    assert_eq!(value["sample_period"], Value::Null);
    assert_eq!(value["design_model"]["variant"], "nonholonomic");
    assert_eq!(value["units"]["k"], "N m s/rad");
    assert!(
        value["generator"]
            .as_str()
            .unwrap()
            .starts_with("mecanum 0.")
    );
    // M_b's translational mass m = m_r + 4 I_w / r² = 8 + 4 · 0.1 / 0.05² = 168 kg.
    assert!((value["body_mass_matrix"][0][0].as_f64().unwrap() - 168.0).abs() < 1e-12);
}

#[test]
fn bad_files_name_the_file_and_the_key() {
    let gains = Gains::design(&Robot::paper(), &HybridLqrSettings::paper()).unwrap();
    let cases: Vec<(String, &[&str])> = vec![
        ("{".to_owned(), &["gains.json", "not valid JSON"]),
        ("[1]".to_owned(), &["gains.json", "expected a JSON object"]),
        (edited(gains, "k", None), &["gains.json", "missing key `k`"]),
        (
            edited(gains, "k", Some(serde_json::json!([[1.0, 2.0]]))),
            &["gains.json", "key `k`", "4 x 4"],
        ),
        (
            edited(gains, "v", Some(serde_json::json!("x"))),
            &["key `v`", "\"x\""],
        ),
        (
            edited(gains, "feedforward", Some(serde_json::json!(1))),
            &["key `feedforward`", "true or false"],
        ),
        (
            edited(gains, "sample_period", Some(serde_json::json!(-0.001))),
            &["key `sample_period` = -0.001"],
        ),
        (
            edited(
                gains,
                "kinematic_gain",
                Some(serde_json::json!([1.0, -2.0, 3.0])),
            ),
            &["key `kinematic_gain[1]` = -2"],
        ),
        (
            edited(gains, "kinematic_gain", Some(serde_json::json!([1.0, 2.0]))),
            &["key `kinematic_gain`", "3 numbers"],
        ),
        (
            edited(gains, "extra", Some(serde_json::json!(1))),
            &["unknown key `extra`"],
        ),
        (
            edited(gains, "format", Some(serde_json::json!("mecanum-gains/0"))),
            &["key `format`"],
        ),
        (
            edited(
                gains,
                "wheel_order",
                Some(serde_json::json!(["FL", "FR", "RR", "RL"])),
            ),
            &["key `wheel_order`", "paper's order"],
        ),
    ];
    for (text, fragments) in cases {
        let message = error_of(&text);
        for fragment in fragments {
            assert!(message.contains(fragment), "{fragment:?} not in {message}");
        }
    }
    // Errors inside the design model name its key path.
    let mut object: Map<String, Value> = serde_json::from_str(&text_of(gains)).unwrap();
    object["design_model"]["wheel_radius"] = serde_json::json!(-0.05);
    let message = error_of(&serde_json::to_string(&object).unwrap());
    assert!(
        message.contains("key `design_model.wheel_radius` = -0.05"),
        "{message}"
    );
    object["design_model"]
        .as_object_mut()
        .unwrap()
        .remove("gravity");
    let message = error_of(&serde_json::to_string(&object).unwrap());
    assert!(
        message.contains("key `design_model`") && message.contains("gravity"),
        "{message}"
    );
}
