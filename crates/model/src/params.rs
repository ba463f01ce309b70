//! Robot parameters (section 4 of the paper) and their validation.

use core::fmt;

use crate::error::ModelError;

/// Which form of the dynamic model (equations 7–19) to use.
///
/// The three variants share the kinematics (equations 1–6), the input matrix B (equation 18) and
/// the friction model (equation 19); they differ in M(q) and in the velocity terms. See
/// `docs/model.md`, section "Three models".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum ModelVariant {
    /// The physically correct dynamics of the nonholonomic rolling constraint
    /// (Lagrange–d'Alembert: the constraint φ̇ = J R(θ) q̇ is imposed after differentiation).
    /// In the body frame (M_p + G) ν̇ + c_p(ν) = Jᵀ (τ − τ_f), with the wheels' hub masses at
    /// (±a, ±b), G = Jᵀ I_w J the wheels' spin inertia and c_p the rigid platform's
    /// velocity-product term; in the global frame this is the paper-lagrangian model plus the
    /// workless gyroscopic term k θ̇ (ẏ, −ẋ, 0), k = 4 I_w / r². The default.
    #[default]
    Nonholonomic,
    /// The paper's method with its sign typos fixed: the rolling constraint substituted into
    /// the kinetic energy of equation 9 (with ½ on every term, the hub moving at the rim speed
    /// r φ̇), then the Euler–Lagrange equations in q. M(θ) = R(θ)ᵀ M_b R(θ) and C from the
    /// Christoffel symbols of M: energy-consistent, but substitution is not valid for a
    /// nonholonomic constraint, so it lacks the gyroscopic term of
    /// [`Nonholonomic`](Self::Nonholonomic) and puts the wheel mass at the rim.
    PaperLagrangian,
    /// Equations 13–17 as printed, with "M11 = M12" of equation 13 read as M11 = M22 (and
    /// M12 = 0). Its signs in M13, M23 (equations 14–15) and C13, C23 (equation 17) differ from
    /// the derivation, so it is not energy-consistent; it exists to measure what the printed
    /// model does.
    AsPrinted,
}

impl ModelVariant {
    /// Every variant, in the order the documentation and error messages list them.
    pub const ALL: [ModelVariant; 3] = [
        ModelVariant::Nonholonomic,
        ModelVariant::PaperLagrangian,
        ModelVariant::AsPrinted,
    ];

    /// The name used in scenario files: `"nonholonomic"`, `"paper-lagrangian"` or
    /// `"as-printed"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            ModelVariant::Nonholonomic => "nonholonomic",
            ModelVariant::PaperLagrangian => "paper-lagrangian",
            ModelVariant::AsPrinted => "as-printed",
        }
    }

    /// The variant of a scenario-file name ([`as_str`](Self::as_str)), or `None` for any other
    /// string (including the retired name `"derived"`, now `"paper-lagrangian"`).
    ///
    /// ```
    /// use mecanum_model::ModelVariant;
    /// assert_eq!(ModelVariant::from_name("nonholonomic"), Some(ModelVariant::Nonholonomic));
    /// assert_eq!(ModelVariant::from_name("derived"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.as_str() == name)
    }
}

impl fmt::Display for ModelVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Default width of the friction sign regularization, rad/s (see
/// [`RobotParams::friction_smoothing`]).
pub const DEFAULT_FRICTION_SMOOTHING: f64 = 0.01;

/// Physical parameters of the four-mecanum-wheeled robot, in SI units.
///
/// A plain struct with public fields: build one with [`RobotParams::paper`] and change what you
/// need, then hand it to [`Robot::new`](crate::Robot::new), which calls [`validate`](Self::validate).
/// Field names are the keys of the scenario file's `[robot]` table.
///
/// The paper (section 4) gives m_r, I_r, I_w, r, h1, h2 and μ. It does not give a, b, m_w, g or
/// how the weight is shared between the wheels; the defaults chosen for those are documented on
/// each field and in `docs/model.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct RobotParams {
    /// m_r, kg: mass of the platform (equation 9). The paper's "M = 8 kg" (section 4).
    /// Must be finite and > 0.
    pub platform_mass: f64,
    /// m_w, kg: mass of one wheel, m_wi of equation 9 (all four equal). Not given by the paper;
    /// default 0. In the nonholonomic model it is a point mass at the wheel's hub (±a, ±b),
    /// moving with the platform; the paper-lagrangian and as-printed models follow equation 9,
    /// where it enters the kinetic energy as ½ m_w (r φ̇_i)² (the hub at the rim speed). May be
    /// 0; must be finite and ≥ 0.
    pub wheel_mass: f64,
    /// I_r, kg m²: moment of inertia of the platform about its mass centre D (equation 9). The
    /// paper's "I_b = 0.2 kg m²". Must be finite and > 0.
    pub platform_inertia: f64,
    /// I_w, kg m²: moment of inertia of one wheel about its axle, I_wi of equation 9. The
    /// paper's 0.1 kg m². Must be finite and > 0.
    pub wheel_inertia: f64,
    /// r, m: wheel radius, r_wi of equation 1. The paper's 0.05 m. Must be finite and > 0.
    pub wheel_radius: f64,
    /// a, m: half the wheelbase (distance from C to the front and the rear axle, along the body
    /// x axis), equation 1. Not given by the paper; default 0.2 m. The kinematics see only
    /// L = a + b; the nonholonomic model's hub masses see a and b separately (4 m_w (a² + b²)).
    /// Must be finite and ≥ 0, with a + b > 0.
    pub half_length: f64,
    /// b, m: half the track (distance from C to the left and the right wheels, along the body
    /// y axis), equation 1. Not given by the paper; default 0.15 m. Must be finite and ≥ 0,
    /// with a + b > 0.
    pub half_width: f64,
    /// (h1, h2), m: position of the platform's mass centre D relative to C in the body frame
    /// (x forward, y left), equations 8 and 14–17. The paper's (0.35, 0.25). Must be finite.
    pub mass_center_offset: [f64; 2],
    /// μ, dimensionless: Coulomb friction coefficient of the wheels (equation 19, section 4's
    /// μ = 0.01). Each wheel loses the torque r μ N_i sgn(φ̇_i). Must be finite and ≥ 0.
    pub friction_coefficient: f64,
    /// g, m/s²: gravitational acceleration, used only for the normal loads N_i of the friction
    /// model. Not given by the paper; default 9.81. Must be finite and ≥ 0.
    pub gravity: f64,
    /// ε, rad/s: width of the regularized sign function of the friction model,
    /// sgn(φ̇) ≈ tanh(φ̇ / ε). Must be finite and > 0.
    ///
    /// The exact sgn makes the right-hand side discontinuous at φ̇_i = 0, which a fixed-step RK4
    /// integrator (1 ms in the paper's setting) turns into chattering. The tanh is smooth, but
    /// its slope r μ N_i / ε at φ̇_i = 0 acts like a viscous damper; too small an ε makes the
    /// system stiff. The default [`DEFAULT_FRICTION_SMOOTHING`] = 0.01 rad/s balances the two:
    ///
    /// * accuracy: tanh(φ̇/ε) is within 1 % of sgn(φ̇) for |φ̇| ≥ 2.65 ε = 0.027 rad/s, which is
    ///   0.3 % of the ≈ 8 rad/s wheel speeds of the paper's 0.4 m/s circle;
    /// * stiffness: with the paper's parameters the fastest friction rate at rest,
    ///   [`Robot::friction_linearization_rate`](crate::Robot::friction_linearization_rate),
    ///   is ≈ 9.8 s⁻¹, so h·λ ≈ 0.01 at h = 1 ms, far inside RK4's real-axis stability limit
    ///   of 2.78 (the step could be about 280 times longer, or ε 280 times smaller). Robots
    ///   with much lighter wheels (small I_w / r²) are stiffer: check with that method.
    pub friction_smoothing: f64,
    /// Which dynamic model to use (key `model`, in scenario and gains files alike; serde also
    /// reads `variant`, the key of earlier gains files): [`ModelVariant::Nonholonomic`] by
    /// default.
    #[cfg_attr(feature = "serde", serde(rename = "model", alias = "variant"))]
    pub variant: ModelVariant,
}

impl RobotParams {
    /// The paper's parameters (section 4), with the documented defaults for what it leaves out:
    /// m_r = 8 kg, I_r = 0.2 kg m², I_w = 0.1 kg m², r = 0.05 m, (h1, h2) = (0.35, 0.25) m,
    /// μ = 0.01 from the paper; m_w = 0, a = 0.2 m, b = 0.15 m, g = 9.81 m/s²,
    /// ε = 0.01 rad/s and the nonholonomic model as defaults.
    pub fn paper() -> Self {
        RobotParams {
            platform_mass: 8.0,
            wheel_mass: 0.0,
            platform_inertia: 0.2,
            wheel_inertia: 0.1,
            wheel_radius: 0.05,
            half_length: 0.2,
            half_width: 0.15,
            mass_center_offset: [0.35, 0.25],
            friction_coefficient: 0.01,
            gravity: 9.81,
            friction_smoothing: DEFAULT_FRICTION_SMOOTHING,
            variant: ModelVariant::Nonholonomic,
        }
    }

    /// Checks every parameter against its domain (see the field docs) and returns the first
    /// violation, in field order.
    ///
    /// This checks each parameter on its own (and a + b > 0). Whether the mass matrix of the
    /// chosen variant is positive definite is checked by [`Robot::new`](crate::Robot::new).
    ///
    /// ```
    /// use mecanum_model::{ModelError, RobotParams};
    /// let params = RobotParams { wheel_radius: -1.0, ..RobotParams::paper() };
    /// let err = params.validate().unwrap_err();
    /// assert_eq!(
    ///     err.to_string(),
    ///     "robot parameter `wheel_radius` = -1 is invalid: expected a finite value > 0"
    /// );
    /// assert!(matches!(err, ModelError::InvalidParameter { name: "wheel_radius", .. }));
    /// ```
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("platform_mass", self.platform_mass)?;
        non_negative("wheel_mass", self.wheel_mass)?;
        positive("platform_inertia", self.platform_inertia)?;
        positive("wheel_inertia", self.wheel_inertia)?;
        positive("wheel_radius", self.wheel_radius)?;
        non_negative("half_length", self.half_length)?;
        non_negative("half_width", self.half_width)?;
        positive(
            "half_length + half_width",
            self.half_length + self.half_width,
        )?;
        finite("mass_center_offset[0]", self.mass_center_offset[0])?;
        finite("mass_center_offset[1]", self.mass_center_offset[1])?;
        non_negative("friction_coefficient", self.friction_coefficient)?;
        non_negative("gravity", self.gravity)?;
        positive("friction_smoothing", self.friction_smoothing)?;
        Ok(())
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "a finite value > 0"))
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "a finite value >= 0"))
    }
}

fn finite(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, value, "a finite value"))
    }
}

fn invalid(name: &'static str, value: f64, expected: &'static str) -> ModelError {
    ModelError::InvalidParameter {
        name,
        value,
        expected,
    }
}
