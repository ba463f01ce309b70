//! M, C and B at one state of the paper's robot, against values computed by hand.
//!
//! State: θ = π/6 (cos θ = √3/2 = 0.866025..., sin θ = 1/2), θ̇ = 2 rad/s.
//! Paper parameters: m_r = 8, I_r = 0.2, I_w = 0.1, r = 0.05, (h1, h2) = (0.35, 0.25), and the
//! defaults m_w = 0, a + b = 0.35.
//!
//! m = m_r + 4 (m_w + I_w/r²) = 8 + 4 · 0.1/0.0025 = 8 + 160 = 168 kg
//! I = I_r + m_r (h1² + h2²) + 4 (m_w + I_w/r²) L² = 0.2 + 8 · 0.185 + 160 · 0.1225 = 21.28 kg m²
//! (with m_w = 0 the nonholonomic and the paper-lagrangian M agree; their C do not: the
//! nonholonomic C12 = −C21 = k θ̇ with k = 4 I_w / r² = 160 kg)
//! h1 sin θ + h2 cos θ = 0.175 + 0.216506... = 0.391506...
//! h1 cos θ − h2 sin θ = 0.303109... − 0.125 = 0.178109...
//! h1 cos θ + h2 sin θ = 0.303109... + 0.125 = 0.428109...

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

use mecanum_model::{ModelVariant, Robot, RobotParams};
use nalgebra::{Matrix3, Matrix4x3, Vector4};

const THETA: f64 = std::f64::consts::FRAC_PI_6;
const THETA_DOT: f64 = 2.0;
// The hand values are rounded to 12 significant digits.
const TOL: f64 = 1e-10;

fn assert_close<const R: usize, const C: usize>(
    what: &str,
    actual: &nalgebra::SMatrix<f64, R, C>,
    expected: &nalgebra::SMatrix<f64, R, C>,
) {
    let err = (actual - expected).abs().max();
    assert!(err < TOL, "{what}: got {actual}, expected {expected}");
}

fn paper_robot(variant: ModelVariant) -> Robot {
    Robot::new(RobotParams {
        variant,
        ..RobotParams::paper()
    })
    .unwrap()
}

#[test]
fn paper_lagrangian_model_at_pi_over_6() {
    let robot = paper_robot(ModelVariant::PaperLagrangian);
    // M13 = −8 · 0.391506 = −3.13205, M23 = 8 · 0.178109 = 1.42487.
    let m13 = -3.132050807569;
    let m23 = 1.424871130596;
    let m = Matrix3::new(168.0, 0.0, m13, 0.0, 168.0, m23, m13, m23, 21.28);
    assert_close("M", &robot.mass_matrix(THETA), &m);
    // C13 = −8 · 2 · 0.178109 = −2.84974, C23 = −8 · 2 · 0.391506 = −6.26410.
    let mut c = Matrix3::zeros();
    c[(0, 2)] = -2.849742261193;
    c[(1, 2)] = -6.264101615138;
    assert_close("C", &robot.coriolis_matrix(THETA, THETA_DOT), &c);
    // M_b = M(0): couplings −m_r h2 = −2, m_r h1 = 2.8.
    let m_b = Matrix3::new(168.0, 0.0, -2.0, 0.0, 168.0, 2.8, -2.0, 2.8, 21.28);
    assert_close("M_b", &robot.body_mass_matrix(), &m_b);
}

#[test]
fn nonholonomic_model_at_pi_over_6() {
    let robot = Robot::paper();
    assert_eq!(robot.variant(), ModelVariant::Nonholonomic);
    let m13 = -3.132050807569;
    let m23 = 1.424871130596;
    let m = Matrix3::new(168.0, 0.0, m13, 0.0, 168.0, m23, m13, m23, 21.28);
    assert_close("M", &robot.mass_matrix(THETA), &m);
    // The paper-lagrangian C plus C12 = 160 · 2 = 320, C21 = −320.
    let c = Matrix3::new(
        0.0,
        320.0,
        -2.849742261193,
        -320.0,
        0.0,
        -6.264101615138,
        0.0,
        0.0,
        0.0,
    );
    assert_close("C", &robot.coriolis_matrix(THETA, THETA_DOT), &c);
    assert!((robot.gyroscopic_coefficient() - 160.0).abs() < TOL);
}

/// Hub masses: with m_w = 1 kg, a = 0.2, b = 0.15 the nonholonomic M33 gains
/// 4 m_w (a² + b²) = 4 · 0.0625 = 0.25 kg m², the paper-lagrangian one 4 m_w L² = 0.49 kg m²;
/// both gain 4 m_w = 4 kg in M11 (168 → 172).
#[test]
fn hub_masses_enter_at_the_hubs() {
    let with_wheel_mass = |variant| {
        Robot::new(RobotParams {
            wheel_mass: 1.0,
            variant,
            ..RobotParams::paper()
        })
        .unwrap()
        .body_mass_matrix()
    };
    let hubs = with_wheel_mass(ModelVariant::Nonholonomic);
    let rim = with_wheel_mass(ModelVariant::PaperLagrangian);
    assert!((hubs[(0, 0)] - 172.0).abs() < TOL && (rim[(0, 0)] - 172.0).abs() < TOL);
    assert!((hubs[(2, 2)] - 21.53).abs() < TOL, "{}", hubs[(2, 2)]);
    assert!((rim[(2, 2)] - 21.77).abs() < TOL, "{}", rim[(2, 2)]);
}

#[test]
fn as_printed_model_at_pi_over_6() {
    let params = RobotParams {
        variant: ModelVariant::AsPrinted,
        ..RobotParams::paper()
    };
    let robot = Robot::new(params).unwrap();
    // Equation 14: M13 = 8 · 0.391506 = 3.13205; equation 15: M23 = 8 · 0.428109 = 3.42487.
    let m13 = 3.132050807569;
    let m23 = 3.424871130596;
    let m = Matrix3::new(168.0, 0.0, m13, 0.0, 168.0, m23, m13, m23, 21.28);
    assert_close("M", &robot.mass_matrix(THETA), &m);
    // Equation 17: C13 = 8 · 2 · 0.428109 = 6.84974, C23 = 8 · 2 · 0.391506 = 6.26410.
    let mut c = Matrix3::zeros();
    c[(0, 2)] = 6.849742261193;
    c[(1, 2)] = 6.264101615138;
    assert_close("C", &robot.coriolis_matrix(THETA, THETA_DOT), &c);
}

#[test]
fn input_matrix_is_equation_18_at_pi_over_6() {
    // cos θ + sin θ = 1.366025, sin θ − cos θ = −0.366025, a + b = 0.35.
    let (p, n, l) = (1.366025403784, 0.366025403784, 0.35);
    let b = Matrix4x3::new(
        p, -n, -l, // (cos + sin, sin − cos, −(a + b))
        n, p, l, //  (cos − sin, sin + cos, a + b)
        n, p, -l, // (cos − sin, sin + cos, −(a + b))
        p, -n, l, // (cos + sin, sin − cos, a + b)
    );
    for variant in ModelVariant::ALL {
        assert_close("B", &paper_robot(variant).input_matrix(THETA), &b);
    }
}

#[test]
fn loads_and_friction_of_the_paper() {
    let robot = Robot::paper();
    // N_i = 8 · 9.81 / 4 = 19.62 N; r μ N_i = 0.05 · 0.01 · 19.62 = 0.00981 N m.
    assert_close("N", &robot.normal_loads(), &Vector4::repeat(19.62));
    // Far above ε = 0.01 rad/s the regularized sign is ±1 to 1e-15.
    let friction = robot.friction_torques(&Vector4::new(8.0, -8.0, 1.0, 0.0));
    assert_close(
        "τ_f",
        &friction,
        &Vector4::new(0.00981, -0.00981, 0.00981, 0.0),
    );
    // At φ̇ = ε it is tanh(1) = 0.761594155956 of the full torque.
    let at_width = robot.friction_torques(&Vector4::repeat(0.01));
    assert_close(
        "τ_f(ε)",
        &at_width,
        &Vector4::repeat(0.00981 * 0.761594155956),
    );
}

#[test]
fn wheel_space_inertia_of_the_paper() {
    let robot = Robot::paper();
    // J⁺ᵀ M_b J⁺ + I_w n nᵀ. For pure forward motion φ̇ = (1, 1, 1, 1) (v_x = r = 0.05 m/s):
    // ½ φ̇ᵀ W φ̇ = ½ m v_x² = ½ · 168 · 0.0025 = 0.21 J.
    let w = robot.wheel_space_inertia();
    let forward = Vector4::repeat(1.0);
    assert!((0.5 * forward.dot(&(w * forward)) - 0.21).abs() < 1e-12);
}
