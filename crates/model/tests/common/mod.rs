//! Shared proptest strategies: random robot parameters and states.
#![allow(dead_code, unreachable_pub)]

use mecanum_model::{ModelVariant, Robot, RobotParams};
use nalgebra::{Vector3, Vector4};
use proptest::prelude::*;

/// Parameters spanning small toy robots to heavy platforms, with the wheel mass sometimes 0 (the
/// paper's default) and the mass centre anywhere within ±0.5 m of C.
pub fn params(variant: ModelVariant) -> impl Strategy<Value = RobotParams> {
    (
        (
            0.5..50.0f64,
            prop_oneof![Just(0.0), 0.0..5.0f64],
            0.01..5.0f64,
            1e-4..0.5f64,
        ),
        (
            0.02..0.2f64,
            0.0..0.6f64,
            0.02..0.6f64,
            -0.5..0.5f64,
            -0.5..0.5f64,
        ),
        (0.0..0.1f64, 0.0..20.0f64, 1e-3..1.0f64),
    )
        .prop_map(move |(masses, geometry, friction)| {
            let (platform_mass, wheel_mass, platform_inertia, wheel_inertia) = masses;
            let (wheel_radius, half_length, half_width, h1, h2) = geometry;
            let (friction_coefficient, gravity, friction_smoothing) = friction;
            RobotParams {
                platform_mass,
                wheel_mass,
                platform_inertia,
                wheel_inertia,
                wheel_radius,
                half_length,
                half_width,
                mass_center_offset: [h1, h2],
                friction_coefficient,
                gravity,
                friction_smoothing,
                variant,
            }
        })
}

/// Robots of the given variant that `Robot::new` accepts (for `AsPrinted`, those whose printed
/// M(θ) is positive definite; the others are filtered out).
pub fn robot(variant: ModelVariant) -> impl Strategy<Value = Robot> {
    params(variant).prop_filter_map("M(θ) not positive definite", |p| Robot::new(p).ok())
}

/// Any of the three variants.
pub fn any_robot() -> impl Strategy<Value = Robot> {
    prop_oneof![
        robot(ModelVariant::Nonholonomic),
        robot(ModelVariant::PaperLagrangian),
        robot(ModelVariant::AsPrinted)
    ]
}

/// The two variants with a body-frame form, M(θ) = R(θ)ᵀ M_b R(θ): nonholonomic and
/// paper-lagrangian.
pub fn body_frame_robot() -> impl Strategy<Value = Robot> {
    prop_oneof![
        robot(ModelVariant::Nonholonomic),
        robot(ModelVariant::PaperLagrangian)
    ]
}

pub fn vector3(bound: f64) -> impl Strategy<Value = Vector3<f64>> {
    [-bound..bound, -bound..bound, -bound..bound].prop_map(Vector3::from)
}

pub fn vector4(bound: f64) -> impl Strategy<Value = Vector4<f64>> {
    [-bound..bound, -bound..bound, -bound..bound, -bound..bound].prop_map(Vector4::from)
}

/// A pose (x, y within ±10 m, θ within ±10 rad, i.e. not only the principal branch).
pub fn pose() -> impl Strategy<Value = Vector3<f64>> {
    vector3(10.0)
}

/// A global velocity: up to 3 m/s and 3 rad/s.
pub fn velocity() -> impl Strategy<Value = Vector3<f64>> {
    vector3(3.0)
}

/// Wheel torques up to 5 N m.
pub fn torques() -> impl Strategy<Value = Vector4<f64>> {
    vector4(5.0)
}

/// Largest absolute entry.
pub fn max_abs<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> f64 {
    m.iter().fold(0.0, |acc, x| acc.max(x.abs()))
}
