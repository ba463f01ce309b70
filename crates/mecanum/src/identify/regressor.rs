//! The regressor of the six base parameters of the `nonholonomic` model.
//!
//! In the body frame the model is (`docs/model.md`)
//!
//! (M_p + G) ν̇ + c_p(ν) = Jᵀ (τ − τ_f),   ν = J⁺ φ̇,  ν̇ = J⁺ φ̈ (J is constant),
//!
//! with τ_f,i = r μ N_i tanh(φ̇_i / ε) and N_i = m_p g / 4. Written out, with
//! s_i = tanh(φ̇_i / ε), it is linear in the base parameters
//! β = (m, m_p, m_r h1, m_r h2, I_C, μ m_p):
//!
//! ```text
//! (1/r) Σ τ_i              = m v̇_x − m_p ω v_y − m_r h1 ω² − m_r h2 ω̇ + μ m_p (g/4) Σ s_i
//! (1/r)(−τ1+τ2+τ3−τ4)      = m v̇_y + m_p ω v_x + m_r h1 ω̇ − m_r h2 ω² + μ m_p (g/4)(−s1+s2+s3−s4)
//! (1/r)(−τ1+τ2−τ3+τ4)      = m_r h1 (v̇_y + ω v_x) + m_r h2 (ω v_y − v̇_x) + (I_C / L) ω̇
//!                            + μ m_p (g/4)(−s1+s2−s3+s4)
//! ```
//!
//! (the third is the yaw equation divided by L, so that white torque noise has the same
//! variance in all three rows: equal weights are then the efficient ones). m = m_p + 4 I_w / r²
//! multiplies the accelerations, m_p alone the velocity products ω × v: only rotation while
//! translating separates them. I_C = I_r + m_r (h1² + h2²) + 4 m_w (a² + b²) + 4 I_w L² / r².

use mecanum_model::Robot;
use nalgebra::{Vector3, Vector4};

/// The number of base parameters.
pub const BASE_COUNT: usize = 6;

/// The base parameters' keys in files, in the order of β.
pub const BASE_KEYS: [&str; BASE_COUNT] = [
    "translational_mass",
    "platform_mass_total",
    "first_moment_x",
    "first_moment_y",
    "yaw_inertia",
    "friction_force",
];

/// The base parameters in words, for messages.
pub const BASE_DESCRIPTIONS: [&str; BASE_COUNT] = [
    "m = m_p + 4 I_w / r² (the translational inertia)",
    "m_p = m_r + 4 m_w (the mass that carries momentum)",
    "m_r h1 (the platform's first moment along x)",
    "m_r h2 (the platform's first moment along y)",
    "I_C (the yaw inertia about C)",
    "μ m_p (the friction)",
];

/// What motion separates each base parameter, for the weak-data message.
pub const BASE_EXCITATION: [&str; BASE_COUNT] = [
    "accelerate and brake along x and y (v_x and v_y ramps in both directions)",
    "translate while rotating (combined v_x or v_y with ω segments, both signs)",
    "accelerate the rotation and spin fast (ω ramps and steady ω, both directions)",
    "accelerate the rotation and spin fast (ω ramps and steady ω, both directions)",
    "accelerate and brake the rotation (ω ramps in both directions)",
    "drive at steady speeds in both directions (the friction shows when the inertia does not)",
];

/// The geometry and the given constants the regressor needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// r, m.
    pub wheel_radius: f64,
    /// L = a + b, m.
    pub half_sum: f64,
    /// g, m/s².
    pub gravity: f64,
    /// ε, rad/s.
    pub friction_smoothing: f64,
}

impl Geometry {
    /// The given constants of `robot`.
    pub fn of(robot: &Robot) -> Self {
        let p = robot.params();
        Geometry {
            wheel_radius: p.wheel_radius,
            half_sum: p.half_length + p.half_width,
            gravity: p.gravity,
            friction_smoothing: p.friction_smoothing,
        }
    }

    /// ν = J⁺ φ̇ for wheel-space `x` (speeds or accelerations).
    pub fn body(&self, x: &[f64; 4]) -> Vector3<f64> {
        let r = self.wheel_radius;
        Vector3::new(
            r / 4.0 * (x[0] + x[1] + x[2] + x[3]),
            r / 4.0 * (-x[0] + x[1] + x[2] - x[3]),
            r / (4.0 * self.half_sum) * (-x[0] + x[1] - x[2] + x[3]),
        )
    }

    /// The three left-hand sides (1/r) (Σ τ, −τ1+τ2+τ3−τ4, −τ1+τ2−τ3+τ4).
    pub fn torque_rows(&self, tau: &[f64; 4]) -> [f64; 3] {
        let r = self.wheel_radius;
        [
            (tau[0] + tau[1] + tau[2] + tau[3]) / r,
            (-tau[0] + tau[1] + tau[2] - tau[3]) / r,
            (-tau[0] + tau[1] - tau[2] + tau[3]) / r,
        ]
    }

    /// The three regressor rows at wheel speeds `phi_dot` and accelerations `phi_ddot`, the
    /// friction sign tanh(φ̇_i/ε) taken at `phi_dot`.
    pub fn rows(&self, phi_dot: &[f64; 4], phi_ddot: &[f64; 4]) -> [[f64; BASE_COUNT]; 3] {
        let sign = phi_dot.map(|v| (v / self.friction_smoothing).tanh());
        self.rows_with_sign(phi_dot, phi_ddot, &sign)
    }

    /// The three regressor rows at wheel speeds `phi_dot` and accelerations `phi_ddot`, with
    /// the friction sign `sign` given.
    pub fn rows_with_sign(
        &self,
        phi_dot: &[f64; 4],
        phi_ddot: &[f64; 4],
        sign: &[f64; 4],
    ) -> [[f64; BASE_COUNT]; 3] {
        let products = std::array::from_fn(|i| std::array::from_fn(|j| phi_dot[i] * phi_dot[j]));
        self.smoothed_rows(phi_ddot, sign, &products)
    }

    /// The three regressor rows of one smoothed sample: the wheel accelerations `phi_ddot`,
    /// the friction sign `sign` and the wheel-speed products `products` (φ̇_i φ̇_j), each
    /// smoothed as the torques are ([`super::savgol::Smoothed`]).
    pub fn smoothed_rows(
        &self,
        phi_ddot: &[f64; 4],
        sign: &[f64; 4],
        products: &[[f64; 4]; 4],
    ) -> [[f64; BASE_COUNT]; 3] {
        let r = self.wheel_radius;
        let l = self.half_sum;
        // ν = J⁺ φ̇ row by row: v_x = e_x · φ̇, v_y = e_y · φ̇, ω = e_ω · φ̇.
        let e_x = [r / 4.0; 4];
        let e_y = [-r / 4.0, r / 4.0, r / 4.0, -r / 4.0];
        let e_w = [-r / (4.0 * l), r / (4.0 * l), -r / (4.0 * l), r / (4.0 * l)];
        let bilinear = |a: &[f64; 4], b: &[f64; 4]| -> f64 {
            (0..4)
                .map(|i| (0..4).map(|j| a[i] * products[i][j] * b[j]).sum::<f64>())
                .sum()
        };
        let (w_vx, w_vy, w_w) = (
            bilinear(&e_w, &e_x),
            bilinear(&e_w, &e_y),
            bilinear(&e_w, &e_w),
        );
        let nu_dot = self.body(phi_ddot);
        let (ax, ay, aw) = (nu_dot[0], nu_dot[1], nu_dot[2]);
        let s = Vector4::from(*sign);
        let g4 = self.gravity / 4.0;
        [
            [ax, -w_vy, -w_w, -aw, 0.0, g4 * (s[0] + s[1] + s[2] + s[3])],
            [ay, w_vx, aw, -w_w, 0.0, g4 * (-s[0] + s[1] + s[2] - s[3])],
            [
                0.0,
                0.0,
                (ay + w_vx) / l,
                (w_vy - ax) / l,
                aw / l,
                g4 * (-s[0] + s[1] - s[2] + s[3]),
            ],
        ]
    }
}

/// The base parameters of a robot (the truth of a test, the start of a constrained fit).
pub fn base_parameters(robot: &Robot) -> [f64; BASE_COUNT] {
    let p = robot.params();
    let l = p.half_length + p.half_width;
    let r2 = p.wheel_radius * p.wheel_radius;
    let m_p = p.platform_mass + 4.0 * p.wheel_mass;
    let k = 4.0 * p.wheel_inertia / r2;
    let [h1, h2] = p.mass_center_offset;
    let i_c = p.platform_inertia
        + p.platform_mass * (h1 * h1 + h2 * h2)
        + 4.0 * p.wheel_mass * (p.half_length.powi(2) + p.half_width.powi(2))
        + k * l * l;
    [
        m_p + k,
        m_p,
        p.platform_mass * h1,
        p.platform_mass * h2,
        i_c,
        p.friction_coefficient * m_p,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use mecanum_model::{ModelVariant, RobotParams};

    fn robots() -> Vec<Robot> {
        let mut out = Vec::new();
        for (i, (m_w, offset, mu)) in [
            (0.0, [0.0, 0.0], 0.01),
            (0.4, [0.03, -0.045], 0.02),
            (1.1, [-0.05, 0.02], 0.005),
        ]
        .into_iter()
        .enumerate()
        {
            let mut p = RobotParams::paper();
            p.platform_mass = 6.0 + 5.0 * i as f64;
            p.platform_inertia = 0.1 + 0.2 * i as f64;
            p.wheel_inertia = 3e-4 + 1e-3 * i as f64;
            p.wheel_radius = 0.05 + 0.01 * i as f64;
            p.half_length = 0.2 + 0.05 * i as f64;
            p.half_width = 0.15 + 0.02 * i as f64;
            p.wheel_mass = m_w;
            p.mass_center_offset = offset;
            p.friction_coefficient = mu;
            p.friction_smoothing = 0.05;
            p.variant = ModelVariant::Nonholonomic;
            out.push(Robot::new(p).expect("valid robot"));
        }
        out
    }

    /// The regressor times the base parameters is Jᵀ τ along the model's own forward dynamics
    /// (any state, any torques), and inverse dynamics' torques satisfy it too.
    #[test]
    fn the_regressor_reproduces_the_models_dynamics() {
        for robot in robots() {
            let geometry = Geometry::of(&robot);
            let beta = base_parameters(&robot);
            for (k, (q_dot, tau)) in [
                (
                    Vector3::new(0.4, -0.2, 1.3),
                    Vector4::new(0.3, -0.5, 0.8, 0.1),
                ),
                (
                    Vector3::new(-0.7, 0.5, -2.1),
                    Vector4::new(-1.0, 0.2, 0.0, 0.6),
                ),
                (
                    Vector3::new(0.01, 0.0, 0.002),
                    Vector4::new(0.05, 0.05, -0.02, 0.0),
                ),
            ]
            .into_iter()
            .enumerate()
            {
                let q = Vector3::new(0.3, -0.1, 0.7 * k as f64);
                let q_ddot = robot.forward_dynamics(&q, &q_dot, &tau);
                // Wheel speeds and accelerations: φ̇ = J ν, φ̈ = J ν̇ with
                // ν̇ = R q̈ + ω (v_y, −v_x, 0).
                let r = mecanum_model::rotation(q[2]);
                let nu = r * q_dot;
                let nu_dot = r * q_ddot + q_dot[2] * Vector3::new(nu[1], -nu[0], 0.0);
                let j = robot.jacobian();
                let phi_dot: [f64; 4] = (j * nu).into();
                let phi_ddot: [f64; 4] = (j * nu_dot).into();
                let rows = geometry.rows(&phi_dot, &phi_ddot);
                let lhs = geometry.torque_rows(&tau.into());
                for (row, want) in rows.iter().zip(lhs) {
                    let got: f64 = row.iter().zip(beta).map(|(x, b)| x * b).sum();
                    assert!(
                        (got - want).abs() < 1e-10 * (1.0 + want.abs()),
                        "{got} vs {want}"
                    );
                }
                let wanted = Vector3::new(0.2, -0.4, 0.9);
                let tau_id = robot.inverse_dynamics(&q, &q_dot, &wanted);
                let nu_dot = r * wanted + q_dot[2] * Vector3::new(nu[1], -nu[0], 0.0);
                let rows = geometry.rows(&phi_dot, &(j * nu_dot).into());
                for (row, want) in rows.iter().zip(geometry.torque_rows(&tau_id.into())) {
                    let got: f64 = row.iter().zip(beta).map(|(x, b)| x * b).sum();
                    assert!((got - want).abs() < 1e-10 * (1.0 + want.abs()));
                }
            }
        }
    }

    #[test]
    fn geometry_body_is_the_models_pseudo_inverse() {
        for robot in robots() {
            let x = Vector4::new(1.0, -2.0, 0.5, 3.0);
            let want = robot.jacobian_pinv() * x;
            let got = Geometry::of(&robot).body(&x.into());
            assert!((got - want).norm() < 1e-14);
        }
    }
}
