//! The test harness of the identification tests: seeded robots from realistic ranges, a
//! closed-loop excitation run on two plants (the model crate's forward dynamics, and an
//! independent global-frame form with its own integrator), and the logs a robot would write
//! (angles quantized at 4096 counts per revolution, torques with white noise).

#![allow(dead_code)]

use mecanum::excite::{Excitation, ExcitationSettings};
use mecanum::identify::IdentificationLog;
use mecanum_model::{ModelVariant, Robot, RobotParams};
use nalgebra::{Matrix3, Vector3, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Encoder counts per wheel revolution (after quadrature decoding).
pub(crate) const COUNTS_PER_REVOLUTION: f64 = 4096.0;

/// Sample period of the logs, s.
pub(crate) const STEP: f64 = 1e-3;

/// A robot from the ranges of the identification tests: 6–20 kg, r 0.05–0.08 m,
/// I_w 3e-4–3e-3 kg m² (log-uniform), offsets within ±5 cm, μ 0.005–0.03.
pub(crate) fn random_robot(seed: u64) -> RobotParams {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = RobotParams::paper();
    let total = rng.random_range(6.0..20.0);
    p.wheel_mass = rng.random_range(0.1..0.5);
    p.platform_mass = total - 4.0 * p.wheel_mass;
    p.wheel_radius = rng.random_range(0.05..0.08);
    p.wheel_inertia = (rng.random_range((3e-4f64).ln()..(3e-3f64).ln())).exp();
    p.mass_center_offset = [rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05)];
    p.friction_coefficient = rng.random_range(0.005..0.03);
    p.half_length = rng.random_range(0.15..0.3);
    p.half_width = rng.random_range(0.15..0.3);
    p.platform_inertia = p.platform_mass * (p.half_length.powi(2) + p.half_width.powi(2)) / 3.0
        * rng.random_range(0.6..1.2);
    p.variant = ModelVariant::Nonholonomic;
    p
}

/// The excitation the tests drive: 20 s inside a 3 m × 3 m floor.
pub(crate) fn program(duration: f64) -> Excitation {
    Excitation::plan(&ExcitationSettings {
        duration,
        reach: 1.2,
        max_speed: 1.0,
        max_rate: 3.0,
        max_acceleration: 3.0,
        max_angular_acceleration: 10.0,
    })
}

/// Which plant integrates the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Plant {
    /// `Robot::forward_dynamics` with a classical RK4 step, φ integrated alongside.
    Model,
    /// The global-frame equations written out here, solved by LU, integrated by Kutta's 3/8
    /// rule at half the step.
    Independent,
}

/// The state (q, q̇, φ).
#[derive(Debug, Clone, Copy)]
struct State {
    q: Vector3<f64>,
    q_dot: Vector3<f64>,
    phi: Vector4<f64>,
}

impl State {
    fn add(&self, d: &State, h: f64) -> State {
        State {
            q: self.q + h * d.q,
            q_dot: self.q_dot + h * d.q_dot,
            phi: self.phi + h * d.phi,
        }
    }
}

fn jacobian(p: &RobotParams) -> nalgebra::Matrix4x3<f64> {
    let l = p.half_length + p.half_width;
    let r = p.wheel_radius;
    nalgebra::Matrix4x3::new(1.0, -1.0, -l, 1.0, 1.0, l, 1.0, 1.0, -l, 1.0, -1.0, l) / r
}

fn rotation(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The nonholonomic dynamics in the global frame, written out from `docs/model.md` without
/// the model crate: M(θ) q̈ + C(θ, θ̇) q̇ + k θ̇ (ẏ, −ẋ, 0) = Rᵀ Jᵀ (τ − τ_f).
fn independent_acceleration(p: &RobotParams, s: &State, tau: &Vector4<f64>) -> Vector3<f64> {
    let [h1, h2] = p.mass_center_offset;
    let (m_r, m_w) = (p.platform_mass, p.wheel_mass);
    let (a, b) = (p.half_length, p.half_width);
    let l = a + b;
    let k = 4.0 * p.wheel_inertia / p.wheel_radius.powi(2);
    let m = m_r + 4.0 * m_w + k;
    let inertia =
        p.platform_inertia + m_r * (h1 * h1 + h2 * h2) + 4.0 * m_w * (a * a + b * b) + k * l * l;
    let theta = s.q[2];
    let (sin, cos) = theta.sin_cos();
    let m13 = -m_r * (h1 * sin + h2 * cos);
    let m23 = m_r * (h1 * cos - h2 * sin);
    let mass = Matrix3::new(m, 0.0, m13, 0.0, m, m23, m13, m23, inertia);
    let w = s.q_dot[2];
    let (xd, yd) = (s.q_dot[0], s.q_dot[1]);
    let velocity_terms = Vector3::new(
        -m_r * w * w * (h1 * cos - h2 * sin) + k * w * yd,
        -m_r * w * w * (h1 * sin + h2 * cos) - k * w * xd,
        0.0,
    );
    let j = jacobian(p);
    let r_t = rotation(theta).transpose();
    let phi_dot = j * rotation(theta) * s.q_dot;
    let load = (m_r + 4.0 * m_w) * p.gravity / 4.0;
    let friction = phi_dot.map(|v| {
        p.wheel_radius * p.friction_coefficient * load * (v / p.friction_smoothing).tanh()
    });
    let force = r_t * j.transpose() * (tau - friction) - velocity_terms;
    mass.lu().solve(&force).unwrap_or_else(Vector3::zeros)
}

fn derivative(plant: Plant, robot: &Robot, s: &State, tau: &Vector4<f64>) -> State {
    let p = robot.params();
    let q_ddot = match plant {
        Plant::Model => robot.forward_dynamics(&s.q, &s.q_dot, tau),
        Plant::Independent => independent_acceleration(p, s, tau),
    };
    State {
        q: s.q_dot,
        q_dot: q_ddot,
        phi: jacobian(p) * rotation(s.q[2]) * s.q_dot,
    }
}

fn step(plant: Plant, robot: &Robot, s: &State, tau: &Vector4<f64>, h: f64) -> State {
    match plant {
        Plant::Model => {
            let k1 = derivative(plant, robot, s, tau);
            let k2 = derivative(plant, robot, &s.add(&k1, h / 2.0), tau);
            let k3 = derivative(plant, robot, &s.add(&k2, h / 2.0), tau);
            let k4 = derivative(plant, robot, &s.add(&k3, h), tau);
            State {
                q: s.q + h / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q),
                q_dot: s.q_dot + h / 6.0 * (k1.q_dot + 2.0 * k2.q_dot + 2.0 * k3.q_dot + k4.q_dot),
                phi: s.phi + h / 6.0 * (k1.phi + 2.0 * k2.phi + 2.0 * k3.phi + k4.phi),
            }
        }
        Plant::Independent => {
            // Kutta's 3/8 rule, two half steps.
            let mut x = *s;
            let g = h / 2.0;
            for _ in 0..2 {
                let k1 = derivative(plant, robot, &x, tau);
                let k2 = derivative(plant, robot, &x.add(&k1, g / 3.0), tau);
                let x3 = State {
                    q: x.q + g * (-k1.q / 3.0 + k2.q),
                    q_dot: x.q_dot + g * (-k1.q_dot / 3.0 + k2.q_dot),
                    phi: x.phi + g * (-k1.phi / 3.0 + k2.phi),
                };
                let k3 = derivative(plant, robot, &x3, tau);
                let x4 = State {
                    q: x.q + g * (k1.q - k2.q + k3.q),
                    q_dot: x.q_dot + g * (k1.q_dot - k2.q_dot + k3.q_dot),
                    phi: x.phi + g * (k1.phi - k2.phi + k3.phi),
                };
                let k4 = derivative(plant, robot, &x4, tau);
                x = State {
                    q: x.q + g / 8.0 * (k1.q + 3.0 * k2.q + 3.0 * k3.q + k4.q),
                    q_dot: x.q_dot
                        + g / 8.0 * (k1.q_dot + 3.0 * k2.q_dot + 3.0 * k3.q_dot + k4.q_dot),
                    phi: x.phi + g / 8.0 * (k1.phi + 3.0 * k2.phi + 3.0 * k3.phi + k4.phi),
                };
            }
            x
        }
    }
}

/// One normal draw (Box–Muller).
pub(crate) fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// A logged run: the robot drives `excitation` under a wheel-speed P controller at 1 kHz
/// (zero-order hold); the log has the angles quantized at 4096 counts per revolution and
/// torques with white noise of σ = 1 % of the run's largest |τ|, and the gyro's yaw rate.
pub(crate) fn logged_run(
    params: &RobotParams,
    plant: Plant,
    excitation: &Excitation,
    seed: u64,
) -> IdentificationLog {
    let robot = Robot::new(*params).expect("a valid robot");
    let j = jacobian(params);
    // A wheel-speed loop of about 40 rad/s on a rough guess of the wheel-space inertia (the
    // controller does not know the robot it excites).
    let gain = 40.0 * (10.0 * params.wheel_radius.powi(2) / 4.0 + 1e-3);
    let steps = (excitation.duration() / STEP).round() as usize + 500;
    let mut state = State {
        q: Vector3::zeros(),
        q_dot: Vector3::zeros(),
        phi: Vector4::zeros(),
    };
    let (mut t, mut phi, mut tau, mut gyro) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for k in 0..=steps {
        let time = k as f64 * STEP;
        let reference = j * Vector3::from(excitation.twist(time));
        let speeds = j * rotation(state.q[2]) * state.q_dot;
        let torque = gain * (reference - speeds);
        t.push(time);
        phi.push(state.phi.map(|v| {
            let count = 2.0 * std::f64::consts::PI / COUNTS_PER_REVOLUTION;
            (v / count).round() * count
        }));
        tau.push(torque);
        gyro.push(state.q_dot[2]);
        state = step(plant, &robot, &state, &torque, STEP);
    }
    let largest = tau.iter().map(|v| v.amax()).fold(0.0, f64::max);
    let sigma = 0.01 * largest;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let tau: Vec<[f64; 4]> = tau
        .iter()
        .map(|v| std::array::from_fn(|w| v[w] + sigma * normal(&mut rng)))
        .collect();
    let phi: Vec<[f64; 4]> = phi.iter().map(|v| (*v).into()).collect();
    IdentificationLog::from_samples("run", &t, &phi, &tau, Some(&gyro)).expect("a valid log")
}
