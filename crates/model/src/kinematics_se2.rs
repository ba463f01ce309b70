//! Rigid motions of the plane (SE(2)): the exponential (a constant body twist followed for unit
//! time), its inverse the logarithm, and the twist correction of a control loop's period
//! ([`discretize`]). Generic over the float type (`f64`, or `f32` for a single-precision FPU).
//!
//! With Δ = (Δx, Δy, Δθ) a body-frame displacement, the pose reached from the origin is
//!
//! ```text
//! exp(Δ) = ( V(Δθ) (Δx, Δy)ᵀ, Δθ ),   V(Δθ) = [ [ s, −c ], [ c, s ] ],
//! s = sin Δθ / Δθ,  c = (1 − cos Δθ) / Δθ = 2 sin²(Δθ/2) / Δθ,
//! ```
//!
//! and the logarithm inverts it: V⁻¹ = [ [ A, B ], [ −B, A ] ] with A = (Δθ/2) cot(Δθ/2),
//! B = Δθ/2 (V⁻¹ V = I because s² + c² = 2 (1 − cos Δθ)/Δθ²). Both are written without
//! cancellation (the half-angle forms), and from their Taylor series below [`SMALL_ANGLE`] rad,
//! where the closed forms divide zero by zero.

use nalgebra::{RealField, Vector3};

/// Below this |Δθ| (rad) the coefficients of the exponential and the logarithm are taken from
/// their Taylor series, whose truncation errors there are below Δθ⁶/5040 ≈ 2e-22 (relative),
/// far below the rounding of `f64` and of `f32`.
const SMALL_ANGLE: f64 = 1e-3;

fn constant<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// (s, c) = (sin Δθ / Δθ, (1 − cos Δθ) / Δθ) of V(Δθ), without cancellation.
fn exp_coefficients<T: RealField + Copy>(dw: T) -> (T, T) {
    let one = T::one();
    if dw.abs() < constant(SMALL_ANGLE) {
        let w2 = dw * dw;
        (
            one - w2 / constant(6.0) * (one - w2 / constant(20.0)),
            dw / constant(2.0) * (one - w2 / constant(12.0) * (one - w2 / constant(30.0))),
        )
    } else {
        let half = (dw / constant(2.0)).sin();
        (dw.sin() / dw, constant::<T>(2.0) * half * half / dw)
    }
}

/// The pose `pose` = (x, y, θ) (global frame) composed with the exponential of the body-frame
/// displacement `body` = (Δx, Δy, Δθ): the pose reached by moving at the constant body twist
/// `body` for unit time.
///
/// ```text
/// (x, y)ᵀ += R(θ)ᵀ V(Δθ) (Δx, Δy)ᵀ,  θ += Δθ
/// ```
///
/// θ is not wrapped (it stays continuous, like the simulator's).
///
/// ```
/// use mecanum_model::se2_exp;
/// use nalgebra::Vector3;
/// // Half a turn on a circle of radius 1: forward π m while turning π rad.
/// let end = se2_exp(&Vector3::zeros(), &Vector3::new(std::f64::consts::PI, 0.0, std::f64::consts::PI));
/// assert!((end - Vector3::new(0.0, 2.0, std::f64::consts::PI)).norm() < 1e-12);
/// ```
pub fn se2_exp<T: RealField + Copy>(pose: &Vector3<T>, body: &Vector3<T>) -> Vector3<T> {
    let (dx, dy, dw) = (body[0], body[1], body[2]);
    let (s, c) = exp_coefficients(dw);
    let local_x = s * dx - c * dy;
    let local_y = c * dx + s * dy;
    let (sin_t, cos_t) = pose[2].sin_cos();
    Vector3::new(
        pose[0] + cos_t * local_x - sin_t * local_y,
        pose[1] + sin_t * local_x + cos_t * local_y,
        pose[2] + dw,
    )
}

/// The SE(2) logarithm of the displacement `delta` = (x, y, θ), a pose relative to the start
/// (x, y in the start's body frame): the constant body twist (Δx, Δy, Δθ) that, followed for
/// unit time, reaches it, `se2_exp(0, se2_log(delta)) = delta`. Δθ = θ; |θ| must be below 2π
/// (at ±2π a displacement with a full turn is not reachable by a constant twist, and A
/// diverges).
///
/// ```
/// use mecanum_model::{se2_exp, se2_log};
/// use nalgebra::Vector3;
/// let delta = Vector3::new(0.3, -0.1, 0.8);
/// let back = se2_exp(&Vector3::zeros(), &se2_log(&delta));
/// assert!((back - delta).amax() < 1e-15);
/// ```
pub fn se2_log<T: RealField + Copy>(delta: &Vector3<T>) -> Vector3<T> {
    let (x, y, theta) = (delta[0], delta[1], delta[2]);
    let half = theta / constant(2.0);
    // A = h cot h, h = θ/2: 1 − h²/3 − h⁴/45 − … near 0.
    let a = if theta.abs() < constant(SMALL_ANGLE) {
        let h2 = half * half;
        T::one() - h2 / constant(3.0) * (T::one() + h2 / constant(15.0))
    } else {
        let (sin, cos) = half.sin_cos();
        half * cos / sin
    };
    Vector3::new(a * x + half * y, a * y - half * x, theta)
}

/// The body twist to command for one loop period `dt` (s) so that the robot, following it for
/// `dt`, reaches the pose (v_x dt, v_y dt, ω dt) that the twist `twist` = (v_x, v_y, ω)
/// (m/s, m/s, rad/s) would reach by moving straight and turning separately: the SE(2)
/// logarithm of that pose divided by `dt`, as WPILib's `ChassisSpeeds.discretize` does.
///
/// Commanding a twist with both translation and rotation for a whole period makes the robot
/// drift sideways of the intended path (the translation turns with the body during the
/// period); the discretized twist compensates. ω is kept, and so is the speed's magnitude only
/// to first order: |(v_x, v_y)| grows by the factor √(A² + B²) = (ω dt/2) / sin(ω dt/2).
/// WPILib wraps ω dt to (−π, π] (its `Rotation2d`); this does the same, so a heading change
/// beyond half a turn per period is reached the short way. `dt` must be > 0; a non-positive or
/// non-finite `dt` returns the twist unchanged.
///
/// ```
/// use mecanum_model::{discretize, se2_exp};
/// use nalgebra::Vector3;
/// let (twist, dt) = (Vector3::new(1.0, 0.0, 0.5), 0.02);
/// let corrected = discretize(&twist, dt);
/// let reached = se2_exp(&Vector3::zeros(), &(corrected * dt));
/// assert!((reached - twist * dt).amax() < 1e-16);
/// ```
pub fn discretize<T: RealField + Copy>(twist: &Vector3<T>, dt: T) -> Vector3<T> {
    if !(dt > T::zero() && dt.is_finite()) {
        return *twist;
    }
    let mut theta = twist[2] * dt;
    if theta.abs() > T::pi() {
        // To (−π, π], as a rotation's angle.
        theta = theta.sin().atan2(theta.cos());
    }
    se2_log(&Vector3::new(twist[0] * dt, twist[1] * dt, theta)) / dt
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) {
        assert!((a - b).amax() <= tol, "{a} vs {b}");
    }

    /// Tiny turning angles use the series: continuous across the threshold and exact for a
    /// straight line.
    #[test]
    fn small_angle_series_matches_the_closed_form() {
        let pose = Vector3::new(0.1, -0.2, 0.3);
        for dw in [
            SMALL_ANGLE * (1.0 - 1e-9),
            SMALL_ANGLE * (1.0 + 1e-9),
            1e-7,
            0.0,
        ] {
            let body = Vector3::new(0.05, 0.02, dw);
            let series = se2_exp(&pose, &body);
            // The closed form without cancellation: 1 − cos Δθ = 2 sin²(Δθ/2).
            let (s, c) = if dw == 0.0 {
                (1.0, 0.0)
            } else {
                (dw.sin() / dw, 2.0 * (dw / 2.0).sin().powi(2) / dw)
            };
            let (lx, ly) = (s * 0.05 - c * 0.02, c * 0.05 + s * 0.02);
            let (st, ct) = 0.3_f64.sin_cos();
            let expected =
                Vector3::new(0.1 + ct * lx - st * ly, -0.2 + st * lx + ct * ly, 0.3 + dw);
            close(&series, &expected, 1e-14);
            // The logarithm's series and closed form meet there too.
            let log = se2_log(&(body * 3.0));
            let (h, a) = (
                1.5 * dw,
                if dw == 0.0 {
                    1.0
                } else {
                    1.5 * dw / (1.5 * dw).tan()
                },
            );
            close(
                &log,
                &Vector3::new(a * 0.15 + h * 0.06, a * 0.06 - h * 0.15, 3.0 * dw),
                1e-15,
            );
        }
    }

    /// exp ∘ log and log ∘ exp are the identity, from tiny angles to nearly a full turn, in f64
    /// to a few ulps of the entries and in f32 to a few f32 ulps.
    #[test]
    fn exponential_and_logarithm_are_inverse() {
        for theta in [0.0, 1e-9, 3e-4, 0.01, 0.5, 2.0, 3.1, -3.1, 5.0, -6.0] {
            let delta = Vector3::new(0.7, -0.4, theta);
            let back = se2_exp(&Vector3::zeros(), &se2_log(&delta));
            close(&back, &delta, 1e-14);
            let twist = se2_log(&se2_exp(&Vector3::zeros(), &delta));
            close(&twist, &delta, 1e-13);
            let single = delta.map(|x| x as f32);
            let back32 = se2_exp(&Vector3::zeros(), &se2_log(&single));
            assert!(
                (back32 - single).amax() < 8.0 * f32::EPSILON,
                "{back32} vs {single}"
            );
        }
    }

    /// WPILib's ChassisSpeedsTest: (1, 0, 0.5) discretized for 1 s and followed in 100 steps of
    /// 10 ms reaches (1, 0, 0.5) within 1e-9; the undiscretized twist does not (it draws an
    /// arc and ends 0.24 m to the left).
    #[test]
    fn discretized_twist_reaches_the_pose_wpilib_vector() {
        let target = Vector3::new(1.0, 0.0, 0.5);
        let speeds = discretize(&target, 1.0);
        let mut pose = Vector3::zeros();
        for _ in 0..100 {
            pose = se2_exp(&pose, &(speeds * 0.01));
        }
        close(&pose, &target, 1e-9);
        let arc = se2_exp(&Vector3::zeros(), &target);
        assert!((arc.y - 0.2448).abs() < 1e-4, "{arc}");
    }

    /// The definition: exp(discretize(ν, dt) dt) = (v_x dt, v_y dt, ω dt) for periods and twists
    /// of every size, ω kept; a half-turn or more per period is wrapped as a rotation is.
    #[test]
    fn discretize_follows_its_definition() {
        for twist in [
            Vector3::new(0.4, 0.0, 0.4),
            Vector3::new(-0.3, 0.2, -1.5),
            Vector3::new(0.0, 0.5, 0.0),
            Vector3::new(2.0, 1.0, 1e-7),
        ] {
            for dt in [1e-3, 0.01, 0.1, 1.0] {
                let corrected = discretize(&twist, dt);
                assert_eq!(corrected.z, twist.z * dt / dt);
                let reached = se2_exp(&Vector3::zeros(), &(corrected * dt));
                close(&reached, &(twist * dt), 1e-15);
            }
        }
        // Closed form for a pure forward twist with rotation: ν' = (A v, −B v, ω)/…
        let (v, w, dt) = (1.0_f64, 2.0_f64, 0.5_f64);
        let h = w * dt / 2.0;
        let expected = Vector3::new(v * h / h.tan(), -v * h, w);
        close(&discretize(&Vector3::new(v, 0.0, w), dt), &expected, 1e-15);
        // Three-quarter turn per period: reached the short way (−π/2), as WPILib does.
        let wrapped = discretize(&Vector3::new(0.0, 0.0, 1.5 * core::f64::consts::PI), 1.0);
        close(
            &wrapped,
            &Vector3::new(0.0, 0.0, -0.5 * core::f64::consts::PI),
            1e-15,
        );
        // A bad period leaves the twist unchanged.
        assert_eq!(
            discretize(&Vector3::new(1.0, 2.0, 3.0), 0.0),
            Vector3::new(1.0, 2.0, 3.0)
        );
    }
}
