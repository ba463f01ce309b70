//! The plant state y = (q, q̇, φ) and its RK4 vector-space operations.

use nalgebra::{Vector3, Vector4};

use crate::rk4::OdeState;

/// Plant state: the pose q = (x, y, θ) of point C in the global frame (m, m, rad; θ unwrapped,
/// counter-clockwise) and its global-frame rate q̇ = (ẋ, ẏ, θ̇) (m/s, m/s, rad/s), the
/// generalized coordinates of equation 11, and the four wheel angles φ.
///
/// The wheel angles are what a robot's encoders count: φ̇ = J R(θ) q̇ (equation 3), integrated
/// by the simulator beside the dynamics. Nothing in the dynamics depends on φ (the friction
/// depends on φ̇), so q and q̇ evolve exactly as without it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// Pose q = (x_o, y_o, θ): m, m, rad.
    pub q: Vector3<f64>,
    /// Global-frame velocity q̇ = (ẋ_o, ẏ_o, θ̇): m/s, m/s, rad/s.
    pub q_dot: Vector3<f64>,
    /// Wheel angles φ = (φ₁, φ₂, φ₃, φ₄), rad, wheel order of equation 1 (front-left,
    /// front-right, rear-left, rear-right), positive when the wheel drives the robot forward;
    /// unwrapped, counted from the run's start (zero unless the initial state says otherwise).
    pub phi: Vector4<f64>,
}

impl PlantState {
    /// The state at pose `q` with velocity `q_dot`, wheel angles zero.
    pub fn new(q: Vector3<f64>, q_dot: Vector3<f64>) -> Self {
        Self {
            q,
            q_dot,
            phi: Vector4::zeros(),
        }
    }

    /// The state at pose `q`, at rest, wheel angles zero.
    pub fn at_rest(q: Vector3<f64>) -> Self {
        Self::new(q, Vector3::zeros())
    }

    /// The first of the ten components (x, y, θ, ẋ, ẏ, θ̇, φ₁, …, φ₄) that is not finite, with
    /// its name.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        STATE_NAMES
            .iter()
            .zip(
                self.q
                    .iter()
                    .chain(self.q_dot.iter())
                    .chain(self.phi.iter()),
            )
            .find(|(_, v)| !v.is_finite())
            .map(|(name, v)| (*name, *v))
    }
}

/// Names of the ten state components, in the order (q, q̇, φ), as used in error messages and
/// logs.
pub(crate) const STATE_NAMES: [&str; 10] = [
    "x",
    "y",
    "theta",
    "x_dot",
    "y_dot",
    "theta_dot",
    "phi_1",
    "phi_2",
    "phi_3",
    "phi_4",
];

impl OdeState for PlantState {
    #[inline]
    fn add_scaled(&self, rate: &Self, h: f64) -> Self {
        Self {
            q: self.q + rate.q * h,
            q_dot: self.q_dot + rate.q_dot * h,
            phi: self.phi + rate.phi * h,
        }
    }
}
