//! The map from the base parameters to the scenario's `[robot]` parameters, with its
//! Jacobian for the covariance.
//!
//! With m_w, r, a, b (L = a + b) given and β = (m, m_p, m_r h1, m_r h2, I_C, μ m_p):
//!
//! ```text
//! m_r = m_p − 4 m_w                  I_w = (m − m_p) r² / 4
//! h1  = (m_r h1) / m_r               h2  = (m_r h2) / m_r
//! I_r = I_C − ((m_r h1)² + (m_r h2)²) / m_r − 4 m_w (a² + b²) − (m − m_p) L²
//! μ   = (μ m_p) / m_p
//! ```

use mecanum_model::RobotParams;

use super::regressor::BASE_COUNT;

/// The number of user-facing parameters.
pub const USER_COUNT: usize = 6;

/// The user-facing parameters' keys (the scenario's `[robot]` keys; the offset's two
/// components as `mass_center_offset[0]`, `[1]`), the order of [`user_parameters`].
pub const USER_KEYS: [&str; USER_COUNT] = [
    "platform_mass",
    "platform_inertia",
    "wheel_inertia",
    "mass_center_offset[0]",
    "mass_center_offset[1]",
    "friction_coefficient",
];

/// The given values the map needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Known {
    /// m_w, kg.
    pub wheel_mass: f64,
    /// r, m.
    pub wheel_radius: f64,
    /// a, m.
    pub half_length: f64,
    /// b, m.
    pub half_width: f64,
}

impl Known {
    /// The given values of `params`.
    pub fn of(params: &RobotParams) -> Self {
        Known {
            wheel_mass: params.wheel_mass,
            wheel_radius: params.wheel_radius,
            half_length: params.half_length,
            half_width: params.half_width,
        }
    }

    fn hub_inertia(&self) -> f64 {
        4.0 * self.wheel_mass * (self.half_length.powi(2) + self.half_width.powi(2))
    }

    fn l2(&self) -> f64 {
        (self.half_length + self.half_width).powi(2)
    }

    /// The user-facing parameters of β, in [`USER_KEYS`] order.
    pub fn user_parameters(&self, beta: &[f64; BASE_COUNT]) -> [f64; USER_COUNT] {
        let [m, m_p, mh1, mh2, i_c, mu_mp] = *beta;
        let m_r = m_p - 4.0 * self.wheel_mass;
        let r2 = self.wheel_radius.powi(2);
        [
            m_r,
            i_c - (mh1 * mh1 + mh2 * mh2) / m_r - self.hub_inertia() - (m - m_p) * self.l2(),
            (m - m_p) * r2 / 4.0,
            mh1 / m_r,
            mh2 / m_r,
            mu_mp / m_p,
        ]
    }

    /// ∂(user parameters)/∂β at β.
    pub fn jacobian(&self, beta: &[f64; BASE_COUNT]) -> [[f64; BASE_COUNT]; USER_COUNT] {
        let [_, m_p, mh1, mh2, _, mu_mp] = *beta;
        let m_r = m_p - 4.0 * self.wheel_mass;
        let r2 = self.wheel_radius.powi(2);
        let l2 = self.l2();
        [
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [
                -l2,
                (mh1 * mh1 + mh2 * mh2) / (m_r * m_r) + l2,
                -2.0 * mh1 / m_r,
                -2.0 * mh2 / m_r,
                1.0,
                0.0,
            ],
            [r2 / 4.0, -r2 / 4.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, -mh1 / (m_r * m_r), 1.0 / m_r, 0.0, 0.0, 0.0],
            [0.0, -mh2 / (m_r * m_r), 0.0, 1.0 / m_r, 0.0, 0.0],
            [0.0, -mu_mp / (m_p * m_p), 0.0, 0.0, 0.0, 1.0 / m_p],
        ]
    }

    /// Σ_user = G Σ_β Gᵀ, G the [`jacobian`](Self::jacobian) at β.
    pub fn user_covariance(
        &self,
        beta: &[f64; BASE_COUNT],
        covariance: &[[f64; BASE_COUNT]; BASE_COUNT],
    ) -> [[f64; USER_COUNT]; USER_COUNT] {
        let g = self.jacobian(beta);
        let mut out = [[0.0; USER_COUNT]; USER_COUNT];
        for i in 0..USER_COUNT {
            for j in 0..USER_COUNT {
                let mut s = 0.0;
                for a in 0..BASE_COUNT {
                    for b in 0..BASE_COUNT {
                        s += g[i][a] * covariance[a][b] * g[j][b];
                    }
                }
                out[i][j] = s;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::regressor::base_parameters;
    use super::*;
    use mecanum_model::Robot;

    fn params() -> RobotParams {
        let mut p = RobotParams::paper();
        p.platform_mass = 11.0;
        p.wheel_mass = 0.6;
        p.platform_inertia = 0.35;
        p.wheel_inertia = 1.2e-3;
        p.wheel_radius = 0.06;
        p.half_length = 0.22;
        p.half_width = 0.18;
        p.mass_center_offset = [0.02, -0.035];
        p.friction_coefficient = 0.017;
        p
    }

    #[test]
    fn the_map_inverts_the_base_parameters() {
        let p = params();
        let robot = Robot::new(p).expect("valid");
        let known = Known::of(&p);
        let user = known.user_parameters(&base_parameters(&robot));
        let want = [
            p.platform_mass,
            p.platform_inertia,
            p.wheel_inertia,
            p.mass_center_offset[0],
            p.mass_center_offset[1],
            p.friction_coefficient,
        ];
        for (g, w) in user.iter().zip(want) {
            assert!((g - w).abs() < 1e-12 * (1.0 + w.abs()), "{g} vs {w}");
        }
    }

    #[test]
    fn the_jacobian_is_the_maps_derivative() {
        let p = params();
        let known = Known::of(&p);
        let beta = base_parameters(&Robot::new(p).expect("valid"));
        let g = known.jacobian(&beta);
        for b in 0..BASE_COUNT {
            let h = 1e-6 * beta[b].abs().max(1e-3);
            let (mut up, mut down) = (beta, beta);
            up[b] += h;
            down[b] -= h;
            let (fu, fd) = (known.user_parameters(&up), known.user_parameters(&down));
            for u in 0..USER_COUNT {
                let numeric = (fu[u] - fd[u]) / (2.0 * h);
                assert!(
                    (numeric - g[u][b]).abs() < 1e-6 * (1.0 + g[u][b].abs()),
                    "d{}/d{b}: {numeric} vs {}",
                    USER_KEYS[u],
                    g[u][b]
                );
            }
        }
    }
}
