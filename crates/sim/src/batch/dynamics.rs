//! The plant of four robots on [`F4`] lanes: the body-frame forward dynamics of
//! `mecanum-model` (its `BodyDynamics`, through [`BodyDynamicsConstants`]) and the plant's RK4
//! step (`crate::plant`), each product and sum in the same order as the scalar code, so that
//! each lane is bit for bit the scalar plant of its robot (`tests/batch_bits.rs` checks whole
//! runs).

use mecanum_model::BodyDynamicsConstants;

use super::lanes::{F4, each3, each4};

/// The sign bit of an `f64`.
const SIGN_BIT: u64 = 1 << 63;

/// The constants of four robots' dynamics, one per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneRobots {
    k: F4,
    kl: F4,
    friction_amplitude: F4,
    friction_width: F4,
    friction_saturation_speed: F4,
    momentum_mass: F4,
    momentum_offset: [F4; 2],
    /// M_b⁻¹ by rows.
    mass_inverse: [[F4; 3]; 3],
}

impl LaneRobots {
    /// The lanes of four robots' constants.
    pub(crate) fn new(robots: &[BodyDynamicsConstants; 4]) -> Self {
        let lanes = |f: &dyn Fn(&BodyDynamicsConstants) -> f64| F4::gather(|i| f(&robots[i]));
        LaneRobots {
            k: lanes(&|c| c.wheel_factor),
            kl: lanes(&|c| c.turn_factor),
            friction_amplitude: lanes(&|c| c.friction_amplitude),
            friction_width: lanes(&|c| c.friction_width),
            friction_saturation_speed: lanes(&|c| c.friction_saturation_speed),
            momentum_mass: lanes(&|c| c.momentum_mass),
            momentum_offset: core::array::from_fn(|j| lanes(&|c| c.momentum_offset[j])),
            mass_inverse: core::array::from_fn(|row| {
                core::array::from_fn(|column| lanes(&|c| c.mass_inverse[row][column]))
            }),
        }
    }

    /// ν = R(θ) q̇ and φ̇ = J ν (`BodyDynamics::motion`).
    #[inline(always)]
    pub(crate) fn motion(&self, (s, c): (F4, F4), q_dot: &[F4; 3]) -> LaneMotion {
        let [x, y, w] = *q_dot;
        let zero = F4::splat(0.0);
        let vx = (c * x + s * y) + zero * w;
        let vy = (c * y + (-s) * x) + zero * w;
        let omega = (zero * x + zero * y) + w;
        // J's sign pattern: (kx − ky) − kw, (kx + ky) + kw, (kx + ky) − kw, (kx − ky) + kw,
        // with a − b as a + (−b) as `jacobian_shaped_product` computes it.
        let (kx, ky, kw) = (self.k * vx, self.k * vy, self.kl * omega);
        let (difference, sum) = (kx + (-ky), kx + ky);
        LaneMotion {
            nu: [vx, vy, omega],
            wheels: [difference + (-kw), sum + kw, sum + (-kw), difference + kw],
        }
    }

    /// r μ N tanh(φ̇ᵢ/ε) per wheel (`PairedFriction::torques`): ±r μ N by the sign bit when
    /// every wheel of every lane is saturated; otherwise per value, where a saturated wheel's
    /// tanh is ±1 and amplitude · (±1) is the amplitude with φ̇'s sign, the bits of either
    /// scalar branch.
    #[inline(always)]
    fn friction(&self, wheels: &[F4; 4]) -> [F4; 4] {
        let limit = self.friction_saturation_speed;
        // Without an iterator adaptor: the test stays inline, branch-free up to the one `if`.
        let at_limit = |w: F4| w.abs().all_at_least(limit);
        let saturated =
            at_limit(wheels[0]) & at_limit(wheels[1]) & at_limit(wheels[2]) & at_limit(wheels[3]);
        let amplitude = self.friction_amplitude;
        let signed = |a: f64, w: f64| f64::from_bits(a.to_bits() ^ (w.to_bits() & SIGN_BIT));
        if saturated {
            each4(*wheels, |w| F4::gather(|i| signed(amplitude.0[i], w.0[i])))
        } else {
            let width = self.friction_width;
            each4(*wheels, |w| {
                F4::gather(|i| {
                    let (a, speed) = (amplitude.0[i], w.0[i]);
                    if speed.abs() >= limit.0[i] {
                        signed(a, speed)
                    } else {
                        a * (speed / width.0[i]).tanh()
                    }
                })
            })
        }
    }

    /// q̈ of the state with heading (sin θ, cos θ), velocity q̇, its motion and held torques
    /// τ (`BodyDynamics::global_accelerations`).
    #[inline(always)]
    pub(crate) fn accelerations(
        &self,
        (s, c): (F4, F4),
        q_dot: &[F4; 3],
        motion: &LaneMotion,
        torques: &[F4; 4],
    ) -> [F4; 3] {
        let [vx, vy, omega] = motion.nu;
        let friction = self.friction(&motion.wheels);
        let n = [
            torques[0] - friction[0],
            torques[1] - friction[1],
            torques[2] - friction[2],
            torques[3] - friction[3],
        ];
        // Jᵀ n: f_x = ((k n₁ + k n₂) + k n₃) + k n₄, f_y = ((k n₂ − k n₁) + k n₃) − k n₄,
        // f_w = ((kl n₂ − kl n₁) − kl n₃) + kl n₄.
        let kn = each4(n, |n| self.k * n);
        let fx = ((kn[0] + kn[1]) + kn[2]) + kn[3];
        let fy = ((kn[1] + (-kn[0])) + kn[2]) + (-kn[3]);
        let kln = each4(n, |n| self.kl * n);
        let torque = ((kln[1] - kln[0]) - kln[2]) + kln[3];
        // p = m_p (v_x, v_y) + ω (−m_r h2, m_r h1); d = F + ω (p_y, −p_x);
        // d_w = τ_w − (v_x p_y − v_y p_x).
        let px = self.momentum_mass * vx + self.momentum_offset[0] * omega;
        let py = self.momentum_mass * vy + self.momentum_offset[1] * omega;
        let dx = fx + omega * py;
        let dy = fy + omega * (-px);
        let dw = torque - (vx * py - vy * px);
        // M_b⁻¹ d, each row left to right.
        let row = |m: &[F4; 3]| (m[0] * dx + m[1] * dy) + m[2] * dw;
        let [ax, ay, aw] = each3(self.mass_inverse, |m| row(&m));
        // q̈ = R(θ)ᵀ ν̇ + θ̇ (−ẏ, ẋ, 0), zero entries included.
        let zero = F4::splat(0.0);
        let theta_dot = q_dot[2];
        let x_ddot = ((c * ax + (-s) * ay) + zero * aw) + theta_dot * (-q_dot[1]);
        let y_ddot = ((c * ay + s * ax) + zero * aw) + theta_dot * q_dot[0];
        let theta_ddot = ((zero * ax + zero * ay) + aw) + zero;
        [x_ddot, y_ddot, theta_ddot]
    }
}

/// Four states' body velocity ν and wheel speeds φ̇.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneMotion {
    nu: [F4; 3],
    pub(crate) wheels: [F4; 4],
}

/// Four plant states: pose, global velocity, wheel angles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneState {
    pub(crate) q: [F4; 3],
    pub(crate) q_dot: [F4; 3],
    pub(crate) phi: [F4; 4],
}

/// `a + b·h` per component.
#[inline(always)]
fn axpy(a: &[F4; 3], b: &[F4; 3], h: F4) -> [F4; 3] {
    [a[0] + b[0] * h, a[1] + b[1] * h, a[2] + b[2] * h]
}

/// The RK4 step of the plant (`crate::plant::rk4_step`, with its stage order), from a state
/// whose heading and motion are given, under held torques, with step length `h`.
#[inline(always)]
pub(crate) fn rk4_step(
    robots: &LaneRobots,
    y: &LaneState,
    (heading, motion): ((F4, F4), &LaneMotion),
    torques: &[F4; 4],
    h: f64,
) -> LaneState {
    let f = |heading: (F4, F4), q_dot: &[F4; 3]| {
        let motion = robots.motion(heading, q_dot);
        (
            robots.accelerations(heading, q_dot, &motion, torques),
            motion.wheels,
        )
    };
    let h4 = F4::splat(h);
    let half = F4::splat(0.5 * h);
    let k1_q = y.q_dot;
    let k1_phi = motion.wheels;
    let y2_q = axpy(&y.q, &k1_q, half);
    let heading2 = y2_q[2].sin_cos();
    let k1_q_dot = robots.accelerations(heading, &y.q_dot, motion, torques);
    let k2_q = axpy(&y.q_dot, &k1_q_dot, half);
    let y3_q = axpy(&y.q, &k2_q, half);
    let heading3 = y3_q[2].sin_cos();
    let (k2_q_dot, k2_phi) = f(heading2, &k2_q);
    let k3_q = axpy(&y.q_dot, &k2_q_dot, half);
    let y4_q = axpy(&y.q, &k3_q, h4);
    let heading4 = y4_q[2].sin_cos();
    let (k3_q_dot, k3_phi) = f(heading3, &k3_q);
    let k4_q = axpy(&y.q_dot, &k3_q_dot, h4);
    let (k4_q_dot, k4_phi) = f(heading4, &k4_q);
    let sixth = F4::splat(h / 6.0);
    let third = F4::splat(h / 3.0);
    let combine = |y: F4, k: [F4; 4]| y + k[0] * sixth + k[1] * third + k[2] * third + k[3] * sixth;
    let q = |i: usize| combine(y.q[i], [k1_q[i], k2_q[i], k3_q[i], k4_q[i]]);
    let q_dot = |i: usize| {
        combine(
            y.q_dot[i],
            [k1_q_dot[i], k2_q_dot[i], k3_q_dot[i], k4_q_dot[i]],
        )
    };
    let phi = |i: usize| combine(y.phi[i], [k1_phi[i], k2_phi[i], k3_phi[i], k4_phi[i]]);
    LaneState {
        q: [q(0), q(1), q(2)],
        q_dot: [q_dot(0), q_dot(1), q_dot(2)],
        phi: [phi(0), phi(1), phi(2), phi(3)],
    }
}
