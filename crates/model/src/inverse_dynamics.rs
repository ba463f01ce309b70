//! The inverse dynamics τ = J⁺ᵀ (R(θ) (M(θ) q̈ + C(θ, θ̇) q̇) + Jᵀ τ_f(J R(θ) q̇)) written out two
//! components at a time (the feed-forward evaluates it at every control instant), for all
//! three variants: M(θ) and C are the variant's, the rest is kinematics and friction.
//!
//! Every product and sum of the matrix expressions is computed as nalgebra evaluates them
//! (each row's dot product left to right, zero and unit entries included), only two at a
//! time, so the torques are bit for bit those of the matrix form (the tests of `robot.rs`
//! check it against it, special values included).

use nalgebra::{Vector3, Vector4};

use crate::body_dynamics::BodyDynamics;
use crate::inertia::InertiaTerms;
use crate::pair::Pair;
use crate::params::ModelVariant;

/// The minimum-norm torques of [`Robot::inverse_dynamics`](crate::Robot::inverse_dynamics),
/// given (sin θ, cos θ), q̇ and q̈.
#[inline(always)]
pub(crate) fn inverse_dynamics(
    body: &BodyDynamics,
    inertia: &InertiaTerms,
    variant: ModelVariant,
    (s, c): (f64, f64),
    q_dot: &Vector3<f64>,
    q_ddot: &Vector3<f64>,
) -> Vector4<f64> {
    let splat = Pair::splat;
    let (x, y, w) = (q_dot[0], q_dot[1], q_dot[2]);
    let (a0, a1, a2) = (q_ddot[0], q_ddot[1], q_ddot[2]);
    // F = M q̈ + C q̇ with M = [[m, 0, M13], [0, m, M23], [M13, M23, I]] and
    // C = [[0, g, θ̇ C13'], [−g, 0, θ̇ C23'], [0, 0, 0]] (g = k θ̇, see `InertiaTerms`).
    let m = inertia.translational_mass;
    let (m13, m23) = inertia.coupling(variant, (s, c));
    let (c13, c23) = inertia.coriolis_coupling(variant, (s, c));
    let g = inertia.gyroscopic_coefficient() * w;
    let mass_planar = (Pair::new(m, 0.0) * splat(a0) + Pair::new(0.0, m) * splat(a1))
        + Pair::new(m13, m23) * splat(a2);
    let mass_turning = (m13 * a0 + m23 * a1) + inertia.rotational_inertia * a2;
    let coriolis_planar = (Pair::new(0.0, -g) * splat(x) + Pair::new(g, 0.0) * splat(y))
        + Pair::new(w * c13, w * c23) * splat(w);
    let coriolis_turning = (0.0 * x + 0.0 * y) + 0.0 * w;
    let (f_planar, f_turning) = (
        mass_planar + coriolis_planar,
        mass_turning + coriolis_turning,
    );
    // R(θ) F with R = [[c, s, 0], [−s, c, 0], [0, 0, 1]].
    let (f0, f1) = (f_planar.lo(), f_planar.hi());
    let rotated_planar =
        (Pair::new(c, -s) * splat(f0) + Pair::new(s, c) * splat(f1)) + splat(0.0 * f_turning);
    let rotated_turning = (0.0 * f0 + 0.0 * f1) + 1.0 * f_turning;
    // + Jᵀ τ_f(J R(θ) q̇), then J⁺ᵀ.
    let wheels = body.motion((s, c), q_dot).wheel_pairs();
    let (friction_planar, friction_turning) =
        body.jacobian_transpose_product(body.friction_torques(wheels));
    let (front, rear) = body.pinv_transpose_product((
        rotated_planar + friction_planar,
        rotated_turning + friction_turning,
    ));
    Vector4::new(front.lo(), front.hi(), rear.lo(), rear.hi())
}
