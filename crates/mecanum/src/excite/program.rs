//! The excitation program: a sequence of body-twist pulses that an identification run drives
//! closed loop.
//!
//! Every pulse is a raised cosine, ν(t) = ν_peak sin²(π (t − t₀) / T) for t₀ ≤ t ≤ t₀ + T, so
//! the commanded speed and acceleration are continuous and each pulse starts and ends at rest.
//! The pulses, in this order:
//!
//! 1. v_x at three speeds (⅓, ⅔ and all of the top speed), each forward then back;
//! 2. v_y the same;
//! 3. ω at three rates, each counter-clockwise then clockwise;
//! 4. combined translation and rotation at two speeds: (v, 0, ω) and (0, v, ω) with all four
//!    sign pairs, each followed by its exact reverse. With a common envelope the ratio v / ω is
//!    fixed, so the robot drives along one circle of radius ρ = v / ω and comes back along it.
//!
//! A pulse's travel is v_peak T / 2, so a translation pulse and its return stay within
//! [`Excitation::reach`] of the start; the circles have diameter 2ρ ≤ reach. The program
//! therefore stays inside the floor area without any position feedback beyond the controller's.
//! The combined pulses are what separate the translational inertia m from the mass m_p that
//! carries momentum: the gyroscopic term multiplies ω × v.

use mecanum_trajectories::TwistSample;

/// The speed levels of the single-axis pulses, as fractions of the top speed.
pub const LEVELS: [f64; 3] = [1.0 / 3.0, 2.0 / 3.0, 1.0];

/// The speed levels of the combined pulses.
pub const COMBINED_LEVELS: [f64; 2] = [0.5, 1.0];

/// The inputs of a program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExcitationSettings {
    /// Total duration, s.
    pub duration: f64,
    /// Distance the robot may move from its start in any direction, m.
    pub reach: f64,
    /// The top translational speed, m/s.
    pub max_speed: f64,
    /// The top rotation rate, rad/s.
    pub max_rate: f64,
    /// The top translational acceleration, m/s².
    pub max_acceleration: f64,
    /// The top angular acceleration, rad/s².
    pub max_angular_acceleration: f64,
}

/// One pulse of the program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Start, s.
    pub start: f64,
    /// Length T, s.
    pub length: f64,
    /// Peak twist (v_x, v_y, ω).
    pub peak: [f64; 3],
}

/// A planned excitation.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    pulses: Vec<Pulse>,
    duration: f64,
    reach: f64,
}

/// How many pulses a program has.
pub const PULSE_COUNT: usize = 2 * 3 * LEVELS.len() + 2 * 2 * 2 * COMBINED_LEVELS.len();

impl Excitation {
    /// Plans the program of `settings` (`duration` > 0, the others > 0).
    pub fn plan(settings: &ExcitationSettings) -> Excitation {
        let length = settings.duration / PULSE_COUNT as f64;
        // A raised cosine of peak V and length T travels V T / 2 and accelerates at most
        // π V / T.
        let top_speed = settings
            .max_speed
            .min(settings.reach * 2.0 / length * 0.9)
            .min(settings.max_acceleration * length / std::f64::consts::PI);
        let top_rate = settings
            .max_rate
            .min(settings.max_angular_acceleration * length / std::f64::consts::PI);
        let mut peaks: Vec<[f64; 3]> = Vec::with_capacity(PULSE_COUNT);
        for axis in 0..3 {
            for level in LEVELS {
                let top = if axis == 2 { top_rate } else { top_speed };
                let mut peak = [0.0; 3];
                peak[axis] = level * top;
                peaks.push(peak);
                peaks.push(peak.map(|v| -v));
            }
        }
        // Combined: the circle of radius ρ = v / ω, diameter 2ρ within the reach and the arc
        // v T / 2 at most one lap.
        for axis in 0..2 {
            for level in COMBINED_LEVELS {
                let radius = (settings.reach / 2.0).max(1e-3);
                let mut v = level * top_speed;
                let mut w = v / radius;
                if w > top_rate {
                    w = top_rate;
                    v = w * radius;
                }
                let arc = v * length / 2.0;
                let lap = 2.0 * std::f64::consts::PI * radius;
                if arc > lap {
                    v *= lap / arc;
                    w *= lap / arc;
                }
                for sign in [1.0, -1.0] {
                    let mut peak = [0.0; 3];
                    peak[axis] = v;
                    peak[2] = sign * w;
                    // Out along the circle and back along it: (v, ω) then (−v, −ω).
                    peaks.push(peak);
                    peaks.push(peak.map(|x| -x));
                }
            }
        }
        let pulses = peaks
            .into_iter()
            .enumerate()
            .map(|(i, peak)| Pulse {
                start: i as f64 * length,
                length,
                peak,
            })
            .collect();
        Excitation {
            pulses,
            duration: settings.duration,
            reach: settings.reach,
        }
    }

    /// The pulses, in order.
    pub fn pulses(&self) -> &[Pulse] {
        &self.pulses
    }

    /// The duration, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The reach the program was planned for, m.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The commanded twist at `t` (zero outside the program).
    pub fn twist(&self, t: f64) -> [f64; 3] {
        let Some(first) = self.pulses.first() else {
            return [0.0; 3];
        };
        let index = ((t - first.start) / first.length).floor();
        if index.is_nan() || index < 0.0 {
            return [0.0; 3];
        }
        let Some(pulse) = self.pulses.get(index as usize) else {
            return [0.0; 3];
        };
        let phase = ((t - pulse.start) / pulse.length).clamp(0.0, 1.0);
        let envelope = (std::f64::consts::PI * phase).sin().powi(2);
        pulse.peak.map(|v| v * envelope)
    }

    /// The program scaled in amplitude by `factor` (speeds × factor, accelerations × factor,
    /// travel × factor).
    pub fn scaled(&self, factor: f64) -> Excitation {
        Excitation {
            pulses: self
                .pulses
                .iter()
                .map(|p| Pulse {
                    peak: p.peak.map(|v| v * factor),
                    ..*p
                })
                .collect(),
            duration: self.duration,
            reach: self.reach,
        }
    }

    /// The twist samples every `spacing` seconds from t = 0 to the end, ending with a zero row
    /// (a `kind = "twist"` trajectory holds each sample until the next).
    pub fn samples(&self, spacing: f64) -> Vec<TwistSample> {
        let count = (self.duration / spacing).ceil() as usize;
        let mut out: Vec<TwistSample> = (0..count)
            .map(|i| {
                let t = i as f64 * spacing;
                // The twist held over [t, t + spacing) is the pulse's value at the middle of
                // the hold, so the held steps straddle the smooth program.
                TwistSample {
                    t,
                    twist: self.twist(t + spacing / 2.0),
                }
            })
            .collect();
        out.push(TwistSample {
            t: count as f64 * spacing,
            twist: [0.0; 3],
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mecanum_trajectories::{Trajectory, TwistTrajectory};

    fn settings() -> ExcitationSettings {
        ExcitationSettings {
            duration: 40.0,
            reach: 1.2,
            max_speed: 1.0,
            max_rate: 3.0,
            max_acceleration: 3.0,
            max_angular_acceleration: 10.0,
        }
    }

    #[test]
    fn the_program_covers_both_directions_and_combined_motion() {
        let program = Excitation::plan(&settings());
        assert_eq!(program.pulses().len(), PULSE_COUNT);
        for axis in 0..3 {
            let values: Vec<f64> = program.pulses().iter().map(|p| p.peak[axis]).collect();
            let positive: Vec<f64> = values.iter().copied().filter(|v| *v > 0.0).collect();
            assert!(values.iter().any(|v| *v < 0.0) && !positive.is_empty());
            // Several speeds in each direction.
            let mut distinct = positive.clone();
            distinct.sort_by(f64::total_cmp);
            distinct.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
            assert!(distinct.len() >= 3, "axis {axis}: {distinct:?}");
        }
        let combined = program
            .pulses()
            .iter()
            .filter(|p| p.peak[2] != 0.0 && (p.peak[0] != 0.0 || p.peak[1] != 0.0))
            .count();
        assert!(combined >= 8);
    }

    #[test]
    fn the_reference_stays_within_the_reach_and_the_limits() {
        let s = settings();
        let program = Excitation::plan(&s);
        let twist = TwistTrajectory::new(&program.samples(0.01), [0.0; 3]).expect("valid");
        let mut farthest: f64 = 0.0;
        let mut t = 0.0;
        while t <= s.duration + 0.5 {
            let p = twist.reference(t).pose;
            farthest = farthest.max(p.x.hypot(p.y));
            t += 0.005;
        }
        assert!(
            farthest <= s.reach,
            "{farthest} m from the start, reach {}",
            s.reach
        );
        let end = twist.reference(s.duration + 1.0).pose;
        assert!(end.x.hypot(end.y) < 0.05, "ends near the start: {end:?}");
        for p in program.pulses() {
            let speed = p.peak[0].hypot(p.peak[1]);
            assert!(speed <= s.max_speed + 1e-12 && p.peak[2].abs() <= s.max_rate + 1e-12);
            assert!(std::f64::consts::PI * speed / p.length <= s.max_acceleration + 1e-9);
        }
    }
}
