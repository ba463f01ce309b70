//! [`Robot`]: validated parameters with the constant matrices precomputed, and every kinematic
//! and dynamic quantity of section 2 as a method.

#[cfg(not(feature = "std"))]
use nalgebra::ComplexField;
use nalgebra::{Cholesky, Matrix3, Matrix3x4, Matrix4, Matrix4x3, Vector3, Vector4};

use crate::body_dynamics::{BodyDynamics, BodyDynamicsConstants, BodyMotion};
use crate::error::ModelError;
use crate::friction;
use crate::inertia::InertiaTerms;
use crate::inverse_dynamics;
use crate::kinematics::{self, null_direction, rotation, rotation_from_sin_cos};
use crate::pair::Pair;
use crate::params::{ModelVariant, RobotParams};

/// The smallest accepted ratio of the worst-case Schur complement of M(θ) to I. Below it M(θ)
/// is so close to singular (condition number beyond ~1e10) that accelerations would be mostly
/// round-off; the nonholonomic and paper-lagrangian models with sane parameters are many orders of
/// magnitude above it.
const MIN_RELATIVE_SCHUR_COMPLEMENT: f64 = 1e-10;

/// A four-mecanum-wheeled robot: validated [`RobotParams`] plus the constant matrices of the
/// model (J, J⁺, M_b, ...), precomputed once.
///
/// Conventions (see `docs/model.md`): q = (x, y, θ) is the position of the wheel-rectangle
/// centre C in the global frame and the heading, θ counter-clockwise; q̇ is global; the body
/// frame has x forward and y left; ν = (v_x, v_y, ω) = R(θ) q̇ is the body velocity of C;
/// wheels are ordered FL, FR, RL, RR (the rows of J, equation 1); wheel speeds φ̇ in rad/s,
/// wheel torques τ in N m, positive in the same sense.
///
/// No method allocates: everything is a fixed-size `nalgebra` value on the stack.
#[derive(Debug, Clone)]
pub struct Robot {
    params: RobotParams,
    jacobian: Matrix4x3<f64>,
    jacobian_pinv: Matrix3x4<f64>,
    inertia: InertiaTerms,
    body_mass_matrix: Matrix3<f64>,
    /// The constants of the body-frame forward dynamics (J, M_b⁻¹ precomputed so that it needs
    /// no factorization per call, c(ν), friction) in the layout of its written-out evaluation.
    body: BodyDynamics,
    normal_load: f64,
    friction_amplitude: f64,
}

impl Robot {
    /// Validates `params` ([`RobotParams::validate`]), checks that the mass matrix of the chosen
    /// variant is positive definite for every heading, and precomputes the constant matrices.
    ///
    /// # Errors
    /// [`ModelError::InvalidParameter`] for a parameter out of its domain;
    /// [`ModelError::MassMatrixNotPositiveDefinite`] when M(θ) is not positive definite for some
    /// θ (possible for [`ModelVariant::AsPrinted`] when m · I ≤ m_r² (|h1| + |h2|)²).
    ///
    /// # Example
    /// ```
    /// use mecanum_model::{ModelError, ModelVariant, Robot, RobotParams};
    ///
    /// let printed = Robot::new(RobotParams {
    ///     variant: ModelVariant::AsPrinted,
    ///     ..RobotParams::paper()
    /// })?;
    /// assert_eq!(printed.variant(), ModelVariant::AsPrinted);
    ///
    /// let no_wheels = RobotParams { wheel_radius: 0.0, ..RobotParams::paper() };
    /// assert!(matches!(
    ///     Robot::new(no_wheels),
    ///     Err(ModelError::InvalidParameter { name: "wheel_radius", .. })
    /// ));
    /// # Ok::<(), ModelError>(())
    /// ```
    pub fn new(params: RobotParams) -> Result<Self, ModelError> {
        params.validate()?;
        let inertia = InertiaTerms::new(&params);
        let threshold = MIN_RELATIVE_SCHUR_COMPLEMENT * inertia.rotational_inertia;
        let schur_complement = inertia.worst_schur_complement(params.variant);
        // Written so that NaN (from overflowing parameters) fails the test too.
        let finite = inertia.translational_mass.is_finite() && threshold.is_finite();
        if !(finite && schur_complement > threshold) {
            return Err(ModelError::MassMatrixNotPositiveDefinite {
                variant: params.variant,
                schur_complement,
                threshold,
            });
        }
        Ok(Robot::assemble(params, inertia))
    }

    /// The robot of the paper: `Robot::new(RobotParams::paper())`, which cannot fail.
    pub fn paper() -> Self {
        // Robot::new fails only on invalid parameters, and the paper's are valid (a unit test
        // checks that Robot::new accepts them); assembling directly leaves no panic path.
        let params = RobotParams::paper();
        Robot::assemble(params, InertiaTerms::new(&params))
    }

    /// Precomputes the constant matrices; `params` must be valid.
    fn assemble(params: RobotParams, inertia: InertiaTerms) -> Self {
        let half_sum = params.half_length + params.half_width;
        let normal_load = (params.platform_mass + 4.0 * params.wheel_mass) * params.gravity / 4.0;
        let jacobian = kinematics::jacobian(params.wheel_radius, half_sum);
        let jacobian_pinv = kinematics::jacobian_pinv(params.wheel_radius, half_sum);
        let body_mass_inverse = body_mass_inverse(&inertia);
        let friction_amplitude = params.wheel_radius * params.friction_coefficient * normal_load;
        Robot {
            params,
            jacobian,
            jacobian_pinv,
            inertia,
            body_mass_matrix: inertia.body_mass_matrix(),
            body: BodyDynamics::new(
                &jacobian,
                &jacobian_pinv,
                &inertia,
                &body_mass_inverse,
                friction_amplitude,
                params.friction_smoothing,
            ),
            normal_load,
            friction_amplitude,
        }
    }

    /// The validated parameters.
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// J of equation 1 (4×3, 1/m and rad/rad): φ̇ = J ν. Rows FL, FR, RL, RR:
    /// J = (1/r) [[1, −1, −L], [1, 1, L], [1, 1, −L], [1, −1, L]] with L = a + b.
    pub fn jacobian(&self) -> Matrix4x3<f64> {
        self.jacobian
    }

    /// J⁺ = (Jᵀ J)⁻¹ Jᵀ of equation 5 (3×4), in closed form:
    /// J⁺ = (r/4) [[1, 1, 1, 1], [−1, 1, 1, −1], [−1/L, 1/L, −1/L, 1/L]].
    /// J⁺ J = I₃, and J J⁺ = I₄ − n nᵀ is the orthogonal projector onto the range of J.
    pub fn jacobian_pinv(&self) -> Matrix3x4<f64> {
        self.jacobian_pinv
    }

    /// Inverse kinematics in the body frame (equation 2): φ̇ = J ν, rad/s, from
    /// ν = (v_x, v_y, ω) in (m/s, m/s, rad/s).
    pub fn wheel_speeds_from_body(&self, body_velocity: &Vector3<f64>) -> Vector4<f64> {
        self.jacobian * body_velocity
    }

    /// Inverse kinematics in the global frame (equation 3): φ̇ = J R(θ) q̇, rad/s, from
    /// q̇ = (ẋ, ẏ, θ̇) in (m/s, m/s, rad/s) and the heading θ, rad.
    pub fn wheel_speeds_from_global(
        &self,
        theta: f64,
        global_velocity: &Vector3<f64>,
    ) -> Vector4<f64> {
        self.wheel_speeds_from_global_with_heading(theta.sin_cos(), global_velocity)
    }

    /// [`wheel_speeds_from_global`](Self::wheel_speeds_from_global) given
    /// `heading = θ.sin_cos()` instead of θ, for callers that already have sin θ and cos θ
    /// (the simulator evaluates them once per state). Bit for bit the same result.
    #[inline]
    pub fn wheel_speeds_from_global_with_heading(
        &self,
        heading: (f64, f64),
        global_velocity: &Vector3<f64>,
    ) -> Vector4<f64> {
        self.body_motion(heading, global_velocity).wheel_speeds()
    }

    /// The body velocity ν = R(θ) q̇ and wheel speeds φ̇ = J ν of the state with heading
    /// `heading = θ.sin_cos()` and global velocity q̇, for a caller that needs the wheel speeds
    /// ([`BodyMotion::wheel_speeds`]) and then the forward dynamics at the same state
    /// ([`forward_dynamics_of_motion`](Self::forward_dynamics_of_motion)): they are computed
    /// once for both.
    #[inline(always)]
    pub fn body_motion(&self, heading: (f64, f64), global_velocity: &Vector3<f64>) -> BodyMotion {
        self.body.motion(heading, global_velocity)
    }

    /// The constants of the body-frame forward dynamics, for an evaluator that repeats
    /// [`forward_dynamics_of_motion`](Self::forward_dynamics_of_motion)'s operations on
    /// another data layout; `None` for the as-printed model, which has no body-frame form.
    pub fn body_dynamics_constants(&self) -> Option<BodyDynamicsConstants> {
        match self.params.variant {
            ModelVariant::Nonholonomic | ModelVariant::PaperLagrangian => {
                Some(self.body.constants())
            }
            ModelVariant::AsPrinted => None,
        }
    }

    /// Forward kinematics in the body frame (equation 5): ν = J⁺ φ̇, the least-squares body
    /// velocity (exact when φ̇ is in the range of J, i.e. nᵀ φ̇ = 0).
    pub fn body_velocity_from_wheels(&self, wheel_speeds: &Vector4<f64>) -> Vector3<f64> {
        self.jacobian_pinv * wheel_speeds
    }

    /// Forward kinematics in the global frame: q̇ = R(θ)ᵀ J⁺ φ̇.
    ///
    /// Equation 6 prints R_L^G J⁺ φ̇, but R_L^G maps global to body velocities (equations 3
    /// and 7), so the body-to-global map is its transpose R(θ)ᵀ = R(−θ); this is what makes
    /// this function the inverse of [`wheel_speeds_from_global`](Self::wheel_speeds_from_global).
    pub fn global_velocity_from_wheels(
        &self,
        theta: f64,
        wheel_speeds: &Vector4<f64>,
    ) -> Vector3<f64> {
        rotation(theta).transpose() * (self.jacobian_pinv * wheel_speeds)
    }

    /// M_b, kg / kg m / kg m²: the body-frame mass matrix, T = ½ νᵀ M_b ν:
    /// M_b = [[m, 0, −m_r h2], [0, m, m_r h1], [−m_r h2, m_r h1, I]] with
    /// m = m_r + 4 m_w + 4 I_w / r² and
    /// * nonholonomic: I = I_r + m_r (h1² + h2²) + 4 m_w (a² + b²) + 4 I_w L² / r², i.e.
    ///   M_b = M_p + G with M_p the rigid platform's (hubs at (±a, ±b)) and G = Jᵀ I_w J the
    ///   wheels' spin inertia;
    /// * paper-lagrangian: I = I_r + m_r (h1² + h2²) + 4 (m_w + I_w/r²) L² (equation 9).
    ///
    /// The as-printed M(θ) is not R(θ)ᵀ X R(θ) for any constant X, so it has no body-frame
    /// matrix; for it this returns the paper-lagrangian M_b, whose scalars its M(θ) shares.
    /// Controller design models built from M_b (see
    /// [`wheel_space_inertia`](Self::wheel_space_inertia)) follow the variant.
    pub fn body_mass_matrix(&self) -> Matrix3<f64> {
        self.body_mass_matrix
    }

    /// k = 4 I_w / r², kg, for the nonholonomic model (0 for the others): the coefficient of
    /// its gyroscopic velocity term k θ̇ (ẏ, −ẋ, 0) in the global frame. With the paper's
    /// I_w = 0.1 kg m² and r = 0.05 m it is 160 kg, twenty times the platform's mass.
    pub fn gyroscopic_coefficient(&self) -> f64 {
        self.inertia.gyroscopic_coefficient()
    }

    /// c(ν), N / N / N m: the body-frame velocity terms of M_b ν̇ + c(ν) = Jᵀ (τ − τ_f), for the
    /// nonholonomic and paper-lagrangian models (the rate of change of the body-frame momentum
    /// due to the frame's rotation):
    /// c = (−m_p ω v_y − m_r h1 ω², m_p ω v_x − m_r h2 ω², m_r ω (h1 v_x + h2 v_y)), where m_p is
    /// m_r + 4 m_w (nonholonomic: the spinning wheels carry no linear momentum) or
    /// m_r + 4 (m_w + I_w / r²) (paper-lagrangian).
    ///
    /// The as-printed model has no body-frame form; for it this is the paper-lagrangian c.
    pub fn body_velocity_terms(&self, body_velocity: &Vector3<f64>) -> Vector3<f64> {
        self.inertia.body_velocity_terms(body_velocity)
    }

    /// Forward dynamics in the body frame: ν̇ = M_b⁻¹ (Jᵀ (τ − τ_f(J ν)) − c(ν)), in
    /// (m/s², m/s², rad/s²), from the body velocity ν = (v_x, v_y, ω) and the wheel torques τ.
    /// M_b⁻¹ is precomputed, so this is a handful of fixed-size products: the model's hot path.
    ///
    /// ν̇ is the derivative of the body-frame velocity components, ν̇ = R(θ) q̈ + ω (v_y, −v_x, 0).
    /// For the as-printed model, which has no body-frame form, use
    /// [`forward_dynamics`](Self::forward_dynamics); this returns the paper-lagrangian ν̇.
    pub fn body_forward_dynamics(
        &self,
        body_velocity: &Vector3<f64>,
        wheel_torques: &Vector4<f64>,
    ) -> Vector3<f64> {
        let motion = self.body.motion_of_body_velocity((
            Pair::new(body_velocity[0], body_velocity[1]),
            body_velocity[2],
        ));
        let (linear, angular) = self.body.body_accelerations(&motion, wheel_torques);
        Vector3::new(linear.lo(), linear.hi(), angular)
    }

    /// M(q) of equations 12–16 for the chosen variant (it depends on θ only):
    /// M11 = M22 = m, M12 = 0, M33 = I (see [`body_mass_matrix`](Self::body_mass_matrix)), and
    /// * nonholonomic and paper-lagrangian: M(θ) = R(θ)ᵀ M_b R(θ), i.e.
    ///   M13 = −m_r (h1 sin θ + h2 cos θ),
    ///   M23 = m_r (h1 cos θ − h2 sin θ);
    /// * as printed: M13 = m_r (h1 sin θ + h2 cos θ) (equation 14),
    ///   M23 = m_r (h1 cos θ + h2 sin θ) (equation 15).
    ///
    /// Symmetric positive definite for every θ (checked by [`Robot::new`]).
    pub fn mass_matrix(&self, theta: f64) -> Matrix3<f64> {
        self.inertia
            .mass_matrix(self.params.variant, theta.sin_cos())
    }

    /// C(q, q̇) of equation 17 for the chosen variant, such that C q̇ holds the velocity terms
    /// of M(θ) q̈ + C q̇ = R(θ)ᵀ Jᵀ (τ − τ_f):
    /// * paper-lagrangian (from the Christoffel symbols of M, so that Ṁ − 2C is
    ///   skew-symmetric): only C13 = −m_r θ̇ (h1 cos θ − h2 sin θ) and
    ///   C23 = −m_r θ̇ (h1 sin θ + h2 cos θ) are non-zero;
    /// * nonholonomic: the same plus the gyroscopic C12 = k θ̇, C21 = −k θ̇ with
    ///   k = [`gyroscopic_coefficient`](Self::gyroscopic_coefficient) = 4 I_w / r²; it is
    ///   skew-symmetric, so Ṁ − 2C stays skew-symmetric and the term does no work;
    /// * as printed: only C13 = m_r θ̇ (h1 cos θ + h2 sin θ), C23 = m_r θ̇ (h1 sin θ + h2 cos θ).
    pub fn coriolis_matrix(&self, theta: f64, theta_dot: f64) -> Matrix3<f64> {
        self.inertia
            .coriolis_matrix(self.params.variant, theta.sin_cos(), theta_dot)
    }

    /// B of equation 18 (4×3, dimensionless / m): B = r J R(θ), which is the printed matrix
    /// row by row, e.g. its first row is (cos θ + sin θ, sin θ − cos θ, −(a + b)).
    pub fn input_matrix(&self, theta: f64) -> Matrix4x3<f64> {
        (self.jacobian * rotation(theta)) * self.params.wheel_radius
    }

    /// The normal load N_i on each wheel, N, in wheel order: the even split
    /// N_i = (m_r + 4 m_w) g / 4. (The paper gives no load model; the offset mass centre would
    /// shift load between the wheels, which this default ignores.)
    pub fn normal_loads(&self) -> Vector4<f64> {
        Vector4::repeat(self.normal_load)
    }

    /// The friction torque each wheel loses, N m: τ_f,i = r μ N_i tanh(φ̇_i / ε), the term
    /// r S f of equations 11 and 19 in torque units (S = diag(sgn φ̇_i), f_i = μ N_i).
    ///
    /// sgn is regularized as tanh(φ̇_i / ε) with ε = [`RobotParams::friction_smoothing`]
    /// (default 0.01 rad/s; see that field for why). The friction power τ_fᵀ φ̇ is ≥ 0: it
    /// only ever removes energy.
    pub fn friction_torques(&self, wheel_speeds: &Vector4<f64>) -> Vector4<f64> {
        friction::friction_torques(
            wheel_speeds,
            self.friction_amplitude,
            self.params.friction_smoothing,
        )
    }

    /// The generalized force of wheel torques τ (N m) on q = (x, y, θ): (1/r) Bᵀ τ = R(θ)ᵀ Jᵀ τ,
    /// in (N, N, N m).
    pub fn generalized_force(&self, theta: f64, wheel_torques: &Vector4<f64>) -> Vector3<f64> {
        rotation(theta).transpose() * (self.jacobian.transpose() * wheel_torques)
    }

    /// Forward dynamics: q̈ from equation 11,
    /// M(θ) q̈ + C(θ, θ̇) q̇ = R(θ)ᵀ Jᵀ (τ − τ_f(φ̇)) with φ̇ = J R(θ) q̇,
    /// in (m/s², m/s², rad/s²). Only θ = `q[2]` of the pose enters.
    ///
    /// The nonholonomic and paper-lagrangian models are evaluated in the body frame,
    /// ν = R(θ) q̇, ν̇ from [`body_forward_dynamics`](Self::body_forward_dynamics) (M_b⁻¹ is
    /// precomputed, no factorization per call: this is the simulator's hot path), and
    /// q̈ = R(θ)ᵀ ν̇ + θ̇ (−ẏ, ẋ, 0). The as-printed M(θ) has no such factorization; it is solved
    /// with a fixed-size Cholesky factorization, which exists because [`Robot::new`] checked
    /// that M(θ) is positive definite for every θ.
    pub fn forward_dynamics(
        &self,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        wheel_torques: &Vector4<f64>,
    ) -> Vector3<f64> {
        self.forward_dynamics_with_heading(q[2].sin_cos(), q_dot, wheel_torques)
    }

    /// [`forward_dynamics`](Self::forward_dynamics) given `heading = θ.sin_cos()` instead of
    /// the pose, for callers that already have sin θ and cos θ (the simulator shares them
    /// between the wheel-speed measurement and the first RK4 stage). Bit for bit the same
    /// result.
    ///
    /// The body-frame models are written out product by product in the order of the matrix
    /// expressions R(θ) q̇, M_b⁻¹ (Jᵀ (τ − τ_f) − c) and R(θ)ᵀ ν̇ + θ̇ (−ẏ, ẋ, 0) as nalgebra
    /// evaluates them (zero entries of R included), so that the hot path is a few dozen
    /// scalar operations and the numbers do not move.
    #[inline(always)]
    pub fn forward_dynamics_with_heading(
        &self,
        heading: (f64, f64),
        q_dot: &Vector3<f64>,
        wheel_torques: &Vector4<f64>,
    ) -> Vector3<f64> {
        self.forward_dynamics_of_motion(
            heading,
            q_dot,
            &self.body_motion(heading, q_dot),
            wheel_torques,
        )
    }

    /// [`forward_dynamics_with_heading`](Self::forward_dynamics_with_heading) given also the
    /// state's [`body_motion`](Self::body_motion) (which must be `self.body_motion(heading,
    /// q_dot)`), for a caller that has already computed it for the wheel speeds: bit for bit
    /// the same result, without computing ν and φ̇ again. The as-printed model does not use it.
    #[inline(always)]
    pub fn forward_dynamics_of_motion(
        &self,
        heading: (f64, f64),
        q_dot: &Vector3<f64>,
        motion: &BodyMotion,
        wheel_torques: &Vector4<f64>,
    ) -> Vector3<f64> {
        match self.params.variant {
            ModelVariant::Nonholonomic | ModelVariant::PaperLagrangian => self
                .body
                .global_accelerations(heading, q_dot, motion, wheel_torques),
            ModelVariant::AsPrinted => {
                self.as_printed_forward_dynamics(heading, q_dot, wheel_torques)
            }
        }
    }

    /// The as-printed model's forward dynamics (no body-frame form: a Cholesky solve with
    /// M(θ)), out of line so that the body-frame hot path stays small enough to inline.
    #[inline(never)]
    fn as_printed_forward_dynamics(
        &self,
        sin_cos: (f64, f64),
        q_dot: &Vector3<f64>,
        wheel_torques: &Vector4<f64>,
    ) -> Vector3<f64> {
        let variant = self.params.variant;
        let r = rotation_from_sin_cos(sin_cos);
        let nu = r * q_dot;
        let net_torques = wheel_torques - self.friction_torques(&(self.jacobian * nu));
        let force = r.transpose() * (self.jacobian.transpose() * net_torques);
        let coriolis = self.inertia.coriolis_matrix(variant, sin_cos, q_dot[2]) * q_dot;
        Cholesky::new_unchecked(self.inertia.mass_matrix(variant, sin_cos))
            .solve(&(force - coriolis))
    }

    /// Inverse dynamics: the minimum-norm wheel torques τ, N m, for which
    /// [`forward_dynamics`](Self::forward_dynamics) returns `q_ddot`.
    ///
    /// The torques must satisfy R(θ)ᵀ Jᵀ (τ − τ_f) = F with F = M(θ) q̈ + C(θ, θ̇) q̇, i.e.
    /// Jᵀ τ = R(θ) F + Jᵀ τ_f. Of all such τ the one of least Euclidean norm is
    /// τ = J⁺ᵀ (R(θ) F + Jᵀ τ_f) = J⁺ᵀ R(θ) F + (I − n nᵀ) τ_f: it compensates the friction's
    /// effect on the motion, but not the component of τ_f along the null direction n, which
    /// produces no generalized force in this rigid model (adding it back changes nothing but
    /// ‖τ‖).
    pub fn inverse_dynamics(
        &self,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        q_ddot: &Vector3<f64>,
    ) -> Vector4<f64> {
        self.inverse_dynamics_with_heading(q[2].sin_cos(), q_dot, q_ddot)
    }

    /// [`inverse_dynamics`](Self::inverse_dynamics) given `heading = θ.sin_cos()` instead of
    /// the pose, for callers that already have sin θ and cos θ. Bit for bit the same result.
    pub fn inverse_dynamics_with_heading(
        &self,
        heading: (f64, f64),
        q_dot: &Vector3<f64>,
        q_ddot: &Vector3<f64>,
    ) -> Vector4<f64> {
        inverse_dynamics::inverse_dynamics(
            &self.body,
            &self.inertia,
            self.params.variant,
            heading,
            q_dot,
            q_ddot,
        )
    }

    /// Kinetic energy T = ½ q̇ᵀ M(θ) q̇, J: the platform's, the hubs' and the wheels' spin
    /// energy ½ I_w ‖φ̇‖² (nonholonomic); equation 9 with ½ on every term (paper-lagrangian);
    /// with the printed M (as-printed).
    pub fn kinetic_energy(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>) -> f64 {
        0.5 * q_dot.dot(&(self.mass_matrix(q[2]) * q_dot))
    }

    /// The wheel-space inertia J⁺ᵀ M_b J⁺ + I_w n nᵀ, kg m² (4×4, symmetric positive
    /// definite), for a controller design model in wheel coordinates.
    ///
    /// For wheel speeds in the range of J, ½ φ̇ᵀ (J⁺ᵀ M_b J⁺) φ̇ is the kinetic energy, so this
    /// is the inertia the wheel torques see; it is singular along the null direction n, where
    /// the rigid model has no motion. Adding I_w n nᵀ (the wheels' own axle inertia along n)
    /// makes it invertible, so that A = 0, B = its inverse is a controllable linear model of
    /// φ̈ = B τ at rest. Uses the variant's M_b (see
    /// [`body_mass_matrix`](Self::body_mass_matrix)). For the nonholonomic model
    /// J⁺ᵀ G J⁺ = I_w J J⁺ = I_w (I − n nᵀ), so this is J⁺ᵀ M_p J⁺ + I_w I: the platform seen
    /// through the wheels plus each wheel's own spin inertia, invertible without any
    /// regularization argument.
    pub fn wheel_space_inertia(&self) -> Matrix4<f64> {
        let n = null_direction();
        self.jacobian_pinv.transpose() * self.body_mass_matrix * self.jacobian_pinv
            + (n * n.transpose()) * self.params.wheel_inertia
    }

    /// The fastest decay rate, 1/s, of the friction's linearization at heading θ: the largest
    /// eigenvalue of M(θ)⁻¹ Rᵀ Jᵀ D J R with D = diag(r μ N_i / ε), the slope of the friction
    /// torques at φ̇ = 0 (their steepest point). 0 when μ = 0 or g = 0.
    ///
    /// An explicit integrator with step h needs h times this to stay inside its stability region
    /// on the negative real axis (2.78 for RK4) for the friction not to make the step unstable;
    /// it grows as ε shrinks.
    pub fn friction_linearization_rate(&self, theta: f64) -> f64 {
        let slope = self.friction_amplitude / self.params.friction_smoothing;
        // Rᵀ JᵀJ R = JᵀJ = (1/r²) diag(4, 4, 4L²) = S², and the eigenvalues of M⁻¹ S² are those of
        // the symmetric S M⁻¹ S.
        let r = self.params.wheel_radius;
        let l = self.params.half_length + self.params.half_width;
        let s = Matrix3::from_diagonal(&Vector3::new(2.0 / r, 2.0 / r, 2.0 * l / r));
        let m_inv = Cholesky::new_unchecked(self.mass_matrix(theta)).inverse();
        let eigenvalues = (s * m_inv * s).symmetric_eigenvalues();
        slope * eigenvalues.max()
    }

    /// The model variant in use (shorthand for `self.params().variant`).
    pub fn variant(&self) -> ModelVariant {
        self.params.variant
    }
}

/// M_b⁻¹. M_b is M(0) of the nonholonomic or paper-lagrangian model, positive definite for
/// every valid parameter set (m I > m_r² (h1² + h2²) since I > m_r (h1² + h2²) and m > m_r),
/// so the inverse exists; the identity fallback is unreachable.
fn body_mass_inverse(inertia: &InertiaTerms) -> Matrix3<f64> {
    inertia
        .body_mass_matrix()
        .cholesky()
        .map_or_else(Matrix3::identity, |c| c.inverse())
}

#[cfg(test)]
mod tests {
    //! The written-out hot path against the matrix expressions it replaces, bit for bit.
    use super::*;

    /// The matrix form of `body_forward_dynamics` (the code it replaced).
    fn body_forward_dynamics_matrix(
        robot: &Robot,
        nu: &Vector3<f64>,
        tau: &Vector4<f64>,
    ) -> Vector3<f64> {
        let wheel_speeds = robot.jacobian * nu;
        let net_torques = tau - robot.friction_torques(&wheel_speeds);
        let body_force = robot.jacobian.transpose() * net_torques;
        body_mass_inverse(&robot.inertia) * (body_force - robot.inertia.body_velocity_terms(nu))
    }

    /// The matrix form of `forward_dynamics` for the body-frame models (the code it replaced).
    fn forward_dynamics_matrix(
        robot: &Robot,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        tau: &Vector4<f64>,
    ) -> Vector3<f64> {
        let r = rotation_from_sin_cos(q[2].sin_cos());
        let nu = r * q_dot;
        let nu_dot = body_forward_dynamics_matrix(robot, &nu, tau);
        let omega = q_dot[2];
        r.transpose() * nu_dot + Vector3::new(-omega * q_dot[1], omega * q_dot[0], 0.0)
    }

    /// The matrix form of `inverse_dynamics` (the code it replaced).
    fn inverse_dynamics_matrix(
        robot: &Robot,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        q_ddot: &Vector3<f64>,
    ) -> Vector4<f64> {
        let variant = robot.params.variant;
        let sin_cos = q[2].sin_cos();
        let r = rotation_from_sin_cos(sin_cos);
        let wanted_force = robot.inertia.mass_matrix(variant, sin_cos) * q_ddot
            + robot.inertia.coriolis_matrix(variant, sin_cos, q_dot[2]) * q_dot;
        let friction = robot.friction_torques(&(robot.jacobian * (r * q_dot)));
        let body_force = r * wanted_force + robot.jacobian.transpose() * friction;
        robot.jacobian_pinv.transpose() * body_force
    }

    fn same_bits<const D: usize>(
        a: &nalgebra::SVector<f64, D>,
        b: &nalgebra::SVector<f64, D>,
    ) -> bool {
        a.iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
    }

    fn robot(variant: ModelVariant, scale: f64, offset: [f64; 2]) -> Robot {
        let params = RobotParams {
            variant,
            mass_center_offset: offset,
            ..RobotParams::paper()
        };
        let params = RobotParams {
            wheel_radius: params.wheel_radius * scale,
            half_width: params.half_width * scale.sqrt(),
            ..params
        };
        match Robot::new(params) {
            Ok(robot) => robot,
            Err(e) => panic!("{e}"),
        }
    }

    proptest::proptest! {
        #[test]
        fn written_out_dynamics_match_the_matrix_form_bit_for_bit(
            theta in -20.0f64..20.0,
            x_dot in -3.0f64..3.0, y_dot in -3.0f64..3.0, theta_dot in -5.0f64..5.0,
            t1 in -5.0f64..5.0, t2 in -5.0f64..5.0, t3 in -5.0f64..5.0, t4 in -5.0f64..5.0,
            scale in 0.5f64..2.0, h1 in -0.05f64..0.05, h2 in -0.05f64..0.05,
            lagrangian in proptest::bool::ANY,
        ) {
            let variant = if lagrangian { ModelVariant::PaperLagrangian } else { ModelVariant::Nonholonomic };
            let robot = robot(variant, scale, [h1, h2]);
            let q = Vector3::new(0.3, -0.2, theta);
            let q_dot = Vector3::new(x_dot, y_dot, theta_dot);
            let tau = Vector4::new(t1, t2, t3, t4);
            let nu = rotation(theta) * q_dot;
            proptest::prop_assert!(same_bits(&robot.body_forward_dynamics(&nu, &tau), &body_forward_dynamics_matrix(&robot, &nu, &tau)));
            proptest::prop_assert!(same_bits(&robot.forward_dynamics(&q, &q_dot, &tau), &forward_dynamics_matrix(&robot, &q, &q_dot, &tau)));
            proptest::prop_assert!(same_bits(
                &robot.forward_dynamics_with_heading(theta.sin_cos(), &q_dot, &tau),
                &robot.forward_dynamics(&q, &q_dot, &tau)));
            proptest::prop_assert!(same_bits(
                &robot.wheel_speeds_from_global(theta, &q_dot),
                &(robot.jacobian * (rotation(theta) * q_dot))));
            // The motion computed once gives the same wheel speeds and dynamics, the
            // as-printed model (which ignores it) included; the written-out inverse dynamics
            // (tau reused as the accelerations) is the matrix form for every variant.
            for variant in [variant, ModelVariant::AsPrinted] {
                let robot = Robot::new(RobotParams { variant, ..*robot.params() }).unwrap();
                let q_ddot = Vector3::new(t1, t2, t3 * t4);
                proptest::prop_assert!(same_bits(
                    &robot.inverse_dynamics(&q, &q_dot, &q_ddot),
                    &inverse_dynamics_matrix(&robot, &q, &q_dot, &q_ddot)));
                let heading = theta.sin_cos();
                let motion = robot.body_motion(heading, &q_dot);
                proptest::prop_assert!(same_bits(
                    &motion.wheel_speeds(),
                    &robot.wheel_speeds_from_global(theta, &q_dot)));
                proptest::prop_assert!(same_bits(
                    &robot.forward_dynamics_of_motion(heading, &q_dot, &motion, &tau),
                    &robot.forward_dynamics(&q, &q_dot, &tau)));
            }
        }
    }

    #[test]
    fn written_out_dynamics_match_on_special_values() {
        let robot = Robot::paper();
        let specials = [
            0.0,
            -0.0,
            1e-300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            0.4,
        ];
        for &a in &specials {
            for &b in &specials {
                let q = Vector3::new(0.0, 0.0, 0.7);
                let q_dot = Vector3::new(a, b, -0.0);
                let tau = Vector4::new(b, 0.0, -0.0, a);
                assert!(
                    same_bits(
                        &robot.forward_dynamics(&q, &q_dot, &tau),
                        &forward_dynamics_matrix(&robot, &q, &q_dot, &tau)
                    ),
                    "{a} {b}"
                );
                let q_dot = Vector3::new(b, 0.0, a);
                assert!(
                    same_bits(
                        &robot.forward_dynamics(&q, &q_dot, &tau),
                        &forward_dynamics_matrix(&robot, &q, &q_dot, &tau)
                    ),
                    "{a} {b}"
                );
                for q_ddot in [Vector3::new(a, -0.0, b), Vector3::new(0.0, b, a)] {
                    assert!(
                        same_bits(
                            &robot.inverse_dynamics(&q, &q_dot, &q_ddot),
                            &inverse_dynamics_matrix(&robot, &q, &q_dot, &q_ddot)
                        ),
                        "inverse dynamics {a} {b}"
                    );
                }
            }
        }
    }
}
