//! The body-frame forward dynamics of the nonholonomic and paper-lagrangian models, the
//! simulator's hot path (four evaluations per RK4 step), written two components at a time.
//!
//! [`BodyDynamics`] holds the constants of J, M_b⁻¹, c(ν) and the friction, laid out in the
//! [`Pair`]s the computation consumes, so that an evaluation is mostly packed multiplies and
//! adds. Every product and sum of the matrix expressions R(θ) q̇, J ν,
//! M_b⁻¹ (Jᵀ (τ − τ_f) − c(ν)) and R(θ)ᵀ ν̇ + θ̇ (−ẏ, ẋ, 0) is computed as nalgebra evaluates
//! them (a matrix-vector product column by column, i.e. each row's dot product left to right,
//! zero entries of R included), only two at a time: the results are bit for bit those of the
//! matrix expressions (the tests of `robot.rs` check it against them, special values included).

use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, Vector3, Vector4};

use crate::friction::PairedFriction;
use crate::inertia::InertiaTerms;
use crate::pair::Pair;

/// One state's body velocity ν = R(θ) q̇ and wheel speeds φ̇ = J ν, computed once for a caller
/// that needs both the wheel speeds and the forward dynamics at that state (the simulator
/// measures the wheel speeds of every row and evaluates the first RK4 stage there):
/// [`Robot::body_motion`](crate::Robot::body_motion), then
/// [`Robot::forward_dynamics_of_motion`](crate::Robot::forward_dynamics_of_motion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// ((v_x, v_y), ω).
    nu: (Pair, f64),
    /// ((φ̇₁, φ̇₂), (φ̇₃, φ̇₄)).
    wheels: (Pair, Pair),
}

impl BodyMotion {
    /// The wheel speeds as ((φ̇₁, φ̇₂), (φ̇₃, φ̇₄)).
    #[inline(always)]
    pub(crate) fn wheel_pairs(&self) -> (Pair, Pair) {
        self.wheels
    }

    /// The wheel speeds φ̇ = J R(θ) q̇, rad/s: bit for bit
    /// [`Robot::wheel_speeds_from_global_with_heading`](crate::Robot::wheel_speeds_from_global_with_heading).
    pub fn wheel_speeds(&self) -> Vector4<f64> {
        let (front, rear) = self.wheels;
        Vector4::new(front.lo(), front.hi(), rear.lo(), rear.hi())
    }
}

/// The constants of the body-frame forward dynamics as plain numbers, for an evaluator outside
/// this crate that repeats [`Robot::forward_dynamics_of_motion`](crate::Robot::forward_dynamics_of_motion)'s
/// operations in the same order on other data layouts (the simulator's batched engine runs
/// four robots at once on SIMD lanes): [`Robot::body_dynamics_constants`](crate::Robot::body_dynamics_constants).
///
/// The evaluation they feed, written out per component (a − b is a + (−b) in IEEE arithmetic):
/// ν = ((c ẋ + s ẏ) + 0 θ̇, (c ẏ + (−s) ẋ) + 0 θ̇, (0 ẋ + 0 ẏ) + θ̇); φ̇ = J ν with J's rows
/// (k, −k, −kl), (k, k, kl), (k, k, −kl), (k, −k, kl); the friction r μ N tanh(φ̇ᵢ/ε) (±r μ N
/// from |φ̇ᵢ| ≥ `friction_saturation_speed` on); ν̇ = M_b⁻¹ (Jᵀ (τ − τ_f) − c(ν)) and
/// q̈ = R(θ)ᵀ ν̇ + θ̇ (−ẏ, ẋ, 0), each row's dot product left to right.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyDynamicsConstants {
    /// k = J₀₀ = 1/r, 1/m.
    pub wheel_factor: f64,
    /// kl = J₁₂ = (a + b)/r.
    pub turn_factor: f64,
    /// The friction amplitude r μ N, N m.
    pub friction_amplitude: f64,
    /// The friction width ε, rad/s.
    pub friction_width: f64,
    /// The smallest |φ̇| with |φ̇ / ε| ≥ 22, where tanh is ±1 exactly (+∞ if none).
    pub friction_saturation_speed: f64,
    /// m_p, the mass whose momentum turns with the body frame, kg.
    pub momentum_mass: f64,
    /// (−m_r h2, m_r h1), kg m: p = m_p (v_x, v_y) + ω (−m_r h2, m_r h1).
    pub momentum_offset: [f64; 2],
    /// M_b⁻¹ by rows.
    pub mass_inverse: [[f64; 3]; 3],
}

/// The constants of the body-frame dynamics, in the lanes they are used in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BodyDynamics {
    /// (k, k) with k = J₀₀ = 1/r.
    k: Pair,
    /// J₁₂ = (a + b)/r.
    kl: f64,
    /// The friction torques r μ N tanh(φ̇/ε).
    friction: PairedFriction,
    /// ((k', k'), w) of J⁺ = (r/4) [[1, 1, 1, 1], [−1, 1, 1, −1], [−1/L, 1/L, −1/L, 1/L]]:
    /// k' = J⁺₀₀ = r/4, w = J⁺₂₁ = k'/L.
    pinv: (Pair, f64),
    /// (m_p, m_p), the mass whose momentum turns with the body frame.
    momentum_mass: Pair,
    /// (−m_r h2, m_r h1): p = m_p (v_x, v_y) + ω (−m_r h2, m_r h1).
    momentum_offset: Pair,
    /// Rows 0 and 1 of M_b⁻¹ by columns: (m₀ⱼ, m₁ⱼ) for j = 0, 1, 2.
    inverse_top: [Pair; 3],
    /// Row 2 of M_b⁻¹.
    inverse_bottom: [f64; 3],
}

impl BodyDynamics {
    /// The constants as plain numbers.
    pub(crate) fn constants(&self) -> BodyDynamicsConstants {
        let [c0, c1, c2] = self.inverse_top;
        BodyDynamicsConstants {
            wheel_factor: self.k.lo(),
            turn_factor: self.kl,
            friction_amplitude: self.friction.amplitude(),
            friction_width: self.friction.width(),
            friction_saturation_speed: self.friction.saturation_speed(),
            momentum_mass: self.momentum_mass.lo(),
            momentum_offset: [self.momentum_offset.lo(), self.momentum_offset.hi()],
            mass_inverse: [
                [c0.lo(), c1.lo(), c2.lo()],
                [c0.hi(), c1.hi(), c2.hi()],
                self.inverse_bottom,
            ],
        }
    }

    /// The constants of a robot with Jacobian `jacobian` and its pseudo-inverse, inertia
    /// scalars `inertia`, M_b⁻¹ `mass_inverse` and friction amplitude and width.
    pub(crate) fn new(
        jacobian: &Matrix4x3<f64>,
        jacobian_pinv: &Matrix3x4<f64>,
        inertia: &InertiaTerms,
        mass_inverse: &Matrix3<f64>,
        friction_amplitude: f64,
        friction_width: f64,
    ) -> Self {
        let m = mass_inverse;
        BodyDynamics {
            k: Pair::splat(jacobian[(0, 0)]),
            kl: jacobian[(1, 2)],
            friction: PairedFriction::new(friction_amplitude, friction_width),
            pinv: (Pair::splat(jacobian_pinv[(0, 0)]), jacobian_pinv[(2, 1)]),
            momentum_mass: Pair::splat(inertia.momentum_mass),
            momentum_offset: Pair::new(-inertia.mr_h2, inertia.mr_h1),
            inverse_top: core::array::from_fn(|j| Pair::new(m[(0, j)], m[(1, j)])),
            inverse_bottom: [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        }
    }

    /// ν = R(θ) q̇ from (sin θ, cos θ) and q̇, as ((v_x, v_y), ω), with
    /// R = [[c, s, 0], [−s, c, 0], [0, 0, 1]]: v_x = (c ẋ + s ẏ) + 0 θ̇,
    /// v_y = (c ẏ + (−s) ẋ) + 0 θ̇ (= (c ẏ − s ẋ) + 0 θ̇ exactly), ω = (0 ẋ + 0 ẏ) + θ̇; the
    /// zero entries are kept so that even non-finite input gives the matrix product's bits.
    #[inline(always)]
    pub(crate) fn body_velocity((s, c): (f64, f64), q_dot: &Vector3<f64>) -> (Pair, f64) {
        let v = Pair::new(q_dot[0], q_dot[1]);
        let w = q_dot[2];
        let linear = (Pair::splat(c) * v + Pair::new(s, -s) * v.swap()) + Pair::splat(0.0 * w);
        let omega = (0.0 * v.lo() + 0.0 * v.hi()) + w;
        (linear, omega)
    }

    /// φ̇ = J ν as ((φ̇₁, φ̇₂), (φ̇₃, φ̇₄)), J's rows (k, −k, −kl), (k, k, kl), (k, k, −kl),
    /// (k, −k, kl): with (kx, ky) = k (v_x, v_y) and kw = kl ω, the rows' sums left to right
    /// are (kx − ky) − kw, (kx + ky) + kw, (kx + ky) − kw, (kx − ky) + kw (a − b as a + (−b)).
    #[inline(always)]
    pub(crate) fn wheel_speeds(&self, nu: (Pair, f64)) -> (Pair, Pair) {
        jacobian_shaped_product((self.k, self.kl), nu)
    }

    /// τ = J⁺ᵀ b as ((τ₁, τ₂), (τ₃, τ₄)) for b = ((b_x, b_y), b_w): the rows of J⁺ᵀ are
    /// (k', −k', −w), (k', k', w), (k', k', −w), (k', −k', w) with k' = r/4 and w = k'/L (see
    /// `kinematics::jacobian_pinv`), the pattern of J's rows, so the same written-out product.
    #[inline(always)]
    pub(crate) fn pinv_transpose_product(&self, b: (Pair, f64)) -> (Pair, Pair) {
        jacobian_shaped_product(self.pinv, b)
    }

    /// The friction torques r μ N tanh(φ̇ᵢ/ε) of the wheel speeds ((φ̇₁, φ̇₂), (φ̇₃, φ̇₄)).
    #[inline(always)]
    pub(crate) fn friction_torques(&self, (front, rear): (Pair, Pair)) -> (Pair, Pair) {
        self.friction.torques(front, rear)
    }

    /// Jᵀ n as ((f_x, f_y), f_w) for the wheel values n = ((n₁, n₂), (n₃, n₄)): the columns of
    /// J dotted with n left to right, f_x = ((k n₁ + k n₂) + k n₃) + k n₄,
    /// f_y = ((k n₂ − k n₁) + k n₃) − k n₄ in one pair, f_w = ((kl n₂ − kl n₁) − kl n₃) + kl n₄.
    #[inline(always)]
    pub(crate) fn jacobian_transpose_product(&self, (front, rear): (Pair, Pair)) -> (Pair, f64) {
        let (kn_front, kn_rear) = (self.k * front, self.k * rear);
        let (k0, k1, k2, k3) = (kn_front.lo(), kn_front.hi(), kn_rear.lo(), kn_rear.hi());
        let force =
            ((Pair::new(k0, k1) + Pair::new(k1, -k0)) + Pair::splat(k2)) + Pair::new(k3, -k3);
        let kl = Pair::splat(self.kl);
        let (kln_front, kln_rear) = (kl * front, kl * rear);
        let torque = ((kln_front.hi() - kln_front.lo()) - kln_rear.lo()) + kln_rear.hi();
        (force, torque)
    }

    /// ν and φ̇ = J ν of the state with heading (sin θ, cos θ) and velocity q̇.
    #[inline(always)]
    pub(crate) fn motion(&self, heading: (f64, f64), q_dot: &Vector3<f64>) -> BodyMotion {
        self.motion_of_body_velocity(Self::body_velocity(heading, q_dot))
    }

    /// The motion of the body velocity ν = ((v_x, v_y), ω).
    #[inline(always)]
    pub(crate) fn motion_of_body_velocity(&self, nu: (Pair, f64)) -> BodyMotion {
        BodyMotion {
            nu,
            wheels: self.wheel_speeds(nu),
        }
    }

    /// ν̇ = M_b⁻¹ (Jᵀ (τ − τ_f(J ν)) − c(ν)) as ((v̇_x, v̇_y), ω̇).
    #[inline(always)]
    pub(crate) fn body_accelerations(
        &self,
        motion: &BodyMotion,
        wheel_torques: &Vector4<f64>,
    ) -> (Pair, f64) {
        let (linear, omega) = motion.nu;
        let (front, rear) = motion.wheels;
        let (front_friction, rear_friction) = self.friction.torques(front, rear);
        let tau = |i: usize| Pair::new(wheel_torques[i], wheel_torques[i + 1]);
        // n = τ − τ_f
        let n_front = tau(0) - front_friction;
        let n_rear = tau(2) - rear_friction;
        let (force, torque) = self.jacobian_transpose_product((n_front, n_rear));
        // c(ν) subtracted, with p = (p_x, p_y) the momentum (see
        // `InertiaTerms::body_velocity_terms`): F − (−ω p_y, ω p_x) = F + ω (p_y, −p_x), and
        // τ_w − (v_x p_y − v_y p_x).
        let p = self.momentum_mass * linear + self.momentum_offset * Pair::splat(omega);
        let d = force + Pair::splat(omega) * Pair::new(p.hi(), -p.lo());
        let cross = linear * p.swap();
        let d_w = torque - (cross.lo() - cross.hi());
        // M_b⁻¹ d, each row left to right.
        let [c0, c1, c2] = self.inverse_top;
        let top = (c0 * Pair::splat(d.lo()) + c1 * Pair::splat(d.hi())) + c2 * Pair::splat(d_w);
        let [m0, m1, m2] = self.inverse_bottom;
        let bottom = (m0 * d.lo() + m1 * d.hi()) + m2 * d_w;
        (top, bottom)
    }

    /// q̈ = R(θ)ᵀ ν̇ + θ̇ (−ẏ, ẋ, 0) from (sin θ, cos θ), q̇, its [`motion`](Self::motion) and
    /// τ: Rᵀ = [[c, −s, 0], [s, c, 0], [0, 0, 1]], rows left to right, zero entries included:
    /// ẍ = ((c v̇_x + (−s) v̇_y) + 0 ω̇) + θ̇ (−ẏ), ÿ = ((c v̇_y + s v̇_x) + 0 ω̇) + θ̇ ẋ
    /// (s v̇_x + c v̇_y in the matrix product: a sum of two is the same either way round),
    /// θ̈ = ((0 v̇_x + 0 v̇_y) + ω̇) + 0.
    #[inline(always)]
    pub(crate) fn global_accelerations(
        &self,
        (s, c): (f64, f64),
        q_dot: &Vector3<f64>,
        motion: &BodyMotion,
        wheel_torques: &Vector4<f64>,
    ) -> Vector3<f64> {
        let (linear, angular) = self.body_accelerations(motion, wheel_torques);
        let theta_dot = q_dot[2];
        let planar = ((Pair::splat(c) * linear + Pair::new(-s, s) * linear.swap())
            + Pair::splat(0.0 * angular))
            + Pair::splat(theta_dot) * Pair::new(-q_dot[1], q_dot[0]);
        let turning = ((0.0 * linear.lo() + 0.0 * linear.hi()) + angular) + 0.0;
        Vector3::new(planar.lo(), planar.hi(), turning)
    }
}

/// The product of a matrix with J's sign pattern, rows (a, −a, −b), (a, a, b), (a, a, −b),
/// (a, −a, b), and ((x, y), z), as ((r₁, r₂), (r₃, r₄)): with (ax, ay) = a (x, y) and bz = b z,
/// the rows' sums left to right are (ax − ay) − bz, (ax + ay) + bz, (ax + ay) − bz,
/// (ax − ay) + bz (a − b as a + (−b)).
#[inline(always)]
fn jacobian_shaped_product((a, b): (Pair, f64), (xy, z): (Pair, f64)) -> (Pair, Pair) {
    let axy = a * xy;
    let bz = b * z;
    // (ax − ay, ax + ay)
    let difference_sum = Pair::splat(axy.lo()) + Pair::new(-axy.hi(), axy.hi());
    let turn = Pair::new(-bz, bz);
    (difference_sum + turn, difference_sum.swap() + turn)
}
