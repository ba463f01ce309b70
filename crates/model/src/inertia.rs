//! The constant inertia scalars of the three model variants, and from them the body-frame mass
//! matrix M_b, the global mass matrix M(θ) (equations 12–16), the Coriolis matrix C(θ, θ̇)
//! (equation 17) and the body-frame velocity terms c(ν).

use nalgebra::{Matrix3, Vector3};

use crate::params::{ModelVariant, RobotParams};

/// The constant scalars that M, C and c are built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InertiaTerms {
    /// M11 = M22 of the mass matrix, kg (equation 13). All variants:
    /// m_r + 4 m_w + 4 I_w / r² (the wheels' spin inertia seen through the rolling constraint).
    pub(crate) translational_mass: f64,
    /// M33, kg m² (equation 16). Nonholonomic: I_r + m_r (h1² + h2²) + 4 m_w (a² + b²) +
    /// 4 I_w L² / r² (hubs at (±a, ±b)); paper-lagrangian and as-printed:
    /// I_r + m_r (h1² + h2²) + 4 (m_w + I_w / r²) L² (equation 9's hub at the rim speed).
    pub(crate) rotational_inertia: f64,
    /// The mass whose linear momentum turns with the body frame, kg: the translational mass
    /// less the wheels' spin inertia 4 I_w / r² in the nonholonomic model (spinning wheels
    /// resist changes of wheel speed but carry no linear momentum), all of it in the
    /// paper-lagrangian one. Unused by the as-printed model, which has no body-frame form.
    pub(crate) momentum_mass: f64,
    /// m_r h1, kg m.
    pub(crate) mr_h1: f64,
    /// m_r h2, kg m.
    pub(crate) mr_h2: f64,
}

impl InertiaTerms {
    pub(crate) fn new(params: &RobotParams) -> Self {
        let r = params.wheel_radius;
        let (a, b) = (params.half_length, params.half_width);
        let l = a + b;
        let [h1, h2] = params.mass_center_offset;
        let m_r = params.platform_mass;
        let m_w = params.wheel_mass;
        // G = Jᵀ I_w J = (I_w / r²) diag(4, 4, 4L²) because r² JᵀJ = diag(4, 4, 4L²).
        let spin_mass = 4.0 * params.wheel_inertia / (r * r);
        let platform_rotation = params.platform_inertia + m_r * (h1 * h1 + h2 * h2);
        let hub_mass = m_r + 4.0 * m_w;
        let (rotational_inertia, momentum_mass) = match params.variant {
            ModelVariant::Nonholonomic => (
                platform_rotation + 4.0 * m_w * (a * a + b * b) + spin_mass * l * l,
                hub_mass,
            ),
            // Equation 9 (with ½): each wheel contributes ½ (m_w + I_w/r²) (r φ̇_i)², and
            // Σ (r φ̇_i)² = 4 v_x² + 4 v_y² + 4 L² ω².
            ModelVariant::PaperLagrangian | ModelVariant::AsPrinted => (
                platform_rotation + (4.0 * m_w + spin_mass) * l * l,
                hub_mass + spin_mass,
            ),
        };
        InertiaTerms {
            translational_mass: hub_mass + spin_mass,
            rotational_inertia,
            momentum_mass,
            mr_h1: m_r * h1,
            mr_h2: m_r * h2,
        }
    }

    /// k = translational mass − momentum mass, kg: the coefficient of the gyroscopic term
    /// k θ̇ (ẏ, −ẋ, 0); 4 I_w / r² for the nonholonomic model, 0 for the others.
    pub(crate) fn gyroscopic_coefficient(&self) -> f64 {
        self.translational_mass - self.momentum_mass
    }

    /// M_b, the body-frame mass matrix: T = ½ νᵀ M_b ν with ν = R(θ) q̇.
    /// M_b = [[m, 0, −m_r h2], [0, m, m_r h1], [−m_r h2, m_r h1, I]].
    pub(crate) fn body_mass_matrix(&self) -> Matrix3<f64> {
        let m = self.translational_mass;
        Matrix3::new(
            m,
            0.0,
            -self.mr_h2,
            0.0,
            m,
            self.mr_h1,
            -self.mr_h2,
            self.mr_h1,
            self.rotational_inertia,
        )
    }

    /// c(ν), the body-frame velocity terms of M_b ν̇ + c(ν) = Jᵀ (τ − τ_f) (N, N, N m).
    ///
    /// With the linear momentum p = (m_p v_x − m_r h2 ω, m_p v_y + m_r h1 ω) of the mass m_p
    /// that carries it ([`momentum_mass`](Self::momentum_mass)), the rate of change of momentum
    /// in the rotating body frame gives c = (−ω p_y, ω p_x, v_x p_y − v_y p_x), that is
    /// c = (−m_p ω v_y − m_r h1 ω², m_p ω v_x − m_r h2 ω², m_r ω (h1 v_x + h2 v_y)).
    pub(crate) fn body_velocity_terms(&self, nu: &Vector3<f64>) -> Vector3<f64> {
        let (v_x, v_y, omega) = (nu[0], nu[1], nu[2]);
        let p_x = self.momentum_mass * v_x - self.mr_h2 * omega;
        let p_y = self.momentum_mass * v_y + self.mr_h1 * omega;
        Vector3::new(-omega * p_y, omega * p_x, v_x * p_y - v_y * p_x)
    }

    /// (M13, M23) of the given variant at heading θ, given (sin θ, cos θ).
    ///
    /// Nonholonomic and paper-lagrangian (R(θ)ᵀ M_b R(θ)): M13 = −m_r (h1 sin θ + h2 cos θ),
    /// M23 = m_r (h1 cos θ − h2 sin θ). As printed (equations 14–15):
    /// M13 = m_r (h1 sin θ + h2 cos θ), M23 = m_r (h1 cos θ + h2 sin θ).
    pub(crate) fn coupling(&self, variant: ModelVariant, (s, c): (f64, f64)) -> (f64, f64) {
        let (a, b) = (self.mr_h1, self.mr_h2);
        match variant {
            ModelVariant::Nonholonomic | ModelVariant::PaperLagrangian => {
                (-(a * s + b * c), a * c - b * s)
            }
            ModelVariant::AsPrinted => (a * s + b * c, a * c + b * s),
        }
    }

    /// M(θ) of equations 12–16, with M11 = M22 = m, M12 = 0, M33 = I and the variant's coupling,
    /// given (sin θ, cos θ).
    pub(crate) fn mass_matrix(&self, variant: ModelVariant, sin_cos: (f64, f64)) -> Matrix3<f64> {
        let m = self.translational_mass;
        let (m13, m23) = self.coupling(variant, sin_cos);
        Matrix3::new(m, 0.0, m13, 0.0, m, m23, m13, m23, self.rotational_inertia)
    }

    /// C(θ, θ̇) of equation 17, given (sin θ, cos θ), such that C q̇ is the vector of velocity
    /// terms in the global frame.
    ///
    /// Paper-lagrangian (Christoffel symbols of M; C13 = θ̇ dM13/dθ, C23 = θ̇ dM23/dθ):
    /// C13 = −m_r θ̇ (h1 cos θ − h2 sin θ), C23 = −m_r θ̇ (h1 sin θ + h2 cos θ).
    /// Nonholonomic: the same plus the gyroscopic C12 = k θ̇, C21 = −k θ̇ (k = 4 I_w / r²), so
    /// C q̇ gains k θ̇ (ẏ, −ẋ, 0), which is orthogonal to q̇ and so does no work.
    /// As printed: C13 = m_r θ̇ (h1 cos θ + h2 sin θ), C23 = m_r θ̇ (h1 sin θ + h2 cos θ).
    pub(crate) fn coriolis_matrix(
        &self,
        variant: ModelVariant,
        (s, c): (f64, f64),
        theta_dot: f64,
    ) -> Matrix3<f64> {
        let (c13, c23) = self.coriolis_coupling(variant, (s, c));
        let gyroscopic = self.gyroscopic_coefficient() * theta_dot;
        let mut coriolis = Matrix3::zeros();
        coriolis[(0, 1)] = gyroscopic;
        coriolis[(1, 0)] = -gyroscopic;
        coriolis[(0, 2)] = theta_dot * c13;
        coriolis[(1, 2)] = theta_dot * c23;
        coriolis
    }

    /// C13 / θ̇ and C23 / θ̇ of the given variant (see
    /// [`coriolis_matrix`](Self::coriolis_matrix)), given (sin θ, cos θ).
    pub(crate) fn coriolis_coupling(
        &self,
        variant: ModelVariant,
        (s, c): (f64, f64),
    ) -> (f64, f64) {
        let (a, b) = (self.mr_h1, self.mr_h2);
        match variant {
            ModelVariant::Nonholonomic | ModelVariant::PaperLagrangian => {
                (-(a * c - b * s), -(a * s + b * c))
            }
            ModelVariant::AsPrinted => (a * c + b * s, a * s + b * c),
        }
    }

    /// The largest value over θ of M13(θ)² + M23(θ)², kg² m².
    ///
    /// Nonholonomic and paper-lagrangian: m_r² (h1² + h2²) for every θ. As printed:
    /// m_r² (h1² + h2² + 2 h1 h2 sin 2θ), largest at sin 2θ = sgn(h1 h2): m_r² (|h1| + |h2|)².
    pub(crate) fn max_coupling_squared(&self, variant: ModelVariant) -> f64 {
        let (a, b) = (self.mr_h1.abs(), self.mr_h2.abs());
        match variant {
            ModelVariant::Nonholonomic | ModelVariant::PaperLagrangian => a * a + b * b,
            ModelVariant::AsPrinted => (a + b) * (a + b),
        }
    }

    /// min over θ of the Schur complement I − (M13² + M23²)/m, kg m². M(θ) = [[m, 0, p],
    /// [0, m, q], [p, q, I]] is positive definite for every θ exactly when m > 0 and this is > 0.
    pub(crate) fn worst_schur_complement(&self, variant: ModelVariant) -> f64 {
        self.rotational_inertia - self.max_coupling_squared(variant) / self.translational_mass
    }
}
