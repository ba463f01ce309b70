//! A pose reference integrated from timed body twists, as a `cmd_vel` stream carries them.
//!
//! Each sample (t_i, v_x, v_y, ω) is a body-frame velocity (m/s, m/s, rad/s; x forward, y left)
//! held from t_i until the next sample (zero-order hold); the last one is held from its time
//! on (end the file with a zero row to stop). Before the first time the reference rests at
//! the start pose. Between samples the pose follows the exact SE(2) exponential of the held
//! twist — an arc of radius |v| / |ω| (a straight line for ω = 0) — so the reference is exact
//! whatever the spacing of the samples:
//!
//! q_d(t) = q_d(t_i) ∘ exp(ν_i (t − t_i)),  q̇_d = R(θ_d)ᵀ ν_i,  q̈_d = ω_i (−ẏ_d, ẋ_d, 0).
//!
//! The velocity jumps at the sample times where the twist does (the hold is what a robot
//! receiving the commands does).
//!
//! CSV format: a header line `t,v_x,v_y,omega` (exactly these names, in this order; spaces
//! around them are allowed), then one row per sample (s, m/s, m/s, rad/s), at least one row,
//! finite numbers, strictly increasing times. Blank lines and lines whose first non-blank
//! character is `#` are ignored.

use std::path::Path;

use nalgebra::Vector3;

use crate::error::TrajectoryError;
use crate::reference::{Reference, Trajectory};

const COLUMNS: [&str; 4] = ["t", "v_x", "v_y", "omega"];

/// Below this |Δθ| (rad) the exponential's coefficients come from their Taylor series.
const SMALL_ANGLE: f64 = 1e-3;

/// One timed body twist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistSample {
    /// Time from which the twist is held, s.
    pub t: f64,
    /// Body-frame velocity (v_x, v_y, ω): m/s, m/s, rad/s.
    pub twist: [f64; 3],
}

/// The pose reference of a zero-order-held twist stream (see the module documentation).
///
/// ```
/// use mecanum_trajectories::{Trajectory, TwistSample, TwistTrajectory};
/// // 0.2 m/s forward while turning at 0.5 rad/s: a circle of radius 0.4 m.
/// let twist = TwistTrajectory::new(
///     &[TwistSample { t: 0.0, twist: [0.2, 0.0, 0.5] }],
///     [0.0, 0.0, 0.0],
/// )?;
/// let half_turn = twist.reference(std::f64::consts::PI / 0.5);
/// assert!((half_turn.pose.y - 0.8).abs() < 1e-12 && half_turn.pose.x.abs() < 1e-12);
/// # Ok::<(), mecanum_trajectories::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TwistTrajectory {
    start: Vector3<f64>,
    times: Vec<f64>,
    twists: Vec<Vector3<f64>>,
    /// The pose at each sample time.
    poses: Vec<Vector3<f64>>,
}

impl TwistTrajectory {
    /// The reference of `samples` (at least one, finite, strictly increasing times) from the
    /// pose `start` = (x, y, θ) (m, m, rad), held until the first sample's time.
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidParameter`] for a non-finite start,
    /// [`TrajectoryError::TooFewWaypoints`] for no sample, [`TrajectoryError::NonFiniteWaypoint`]
    /// and [`TrajectoryError::TimesNotIncreasing`] for bad samples.
    pub fn new(samples: &[TwistSample], start: [f64; 3]) -> Result<Self, TrajectoryError> {
        for (name, value) in ["start.x", "start.y", "start.theta"].into_iter().zip(start) {
            crate::error::finite(name, value)?;
        }
        if samples.is_empty() {
            return Err(TrajectoryError::TooFewWaypoints {
                found: 0,
                needed: 1,
            });
        }
        for (index, sample) in samples.iter().enumerate() {
            let fields = [
                ("t", sample.t),
                ("v_x", sample.twist[0]),
                ("v_y", sample.twist[1]),
                ("omega", sample.twist[2]),
            ];
            if let Some(&(field, value)) = fields.iter().find(|(_, v)| !v.is_finite()) {
                return Err(TrajectoryError::NonFiniteWaypoint {
                    index,
                    field,
                    value,
                });
            }
            if index > 0 && sample.t <= samples[index - 1].t {
                return Err(TrajectoryError::TimesNotIncreasing {
                    index,
                    previous: samples[index - 1].t,
                    time: sample.t,
                });
            }
        }
        let start = Vector3::from(start);
        let times: Vec<f64> = samples.iter().map(|s| s.t).collect();
        let twists: Vec<Vector3<f64>> = samples.iter().map(|s| Vector3::from(s.twist)).collect();
        let mut poses = Vec::with_capacity(samples.len());
        poses.push(start);
        for i in 1..samples.len() {
            let held = twists[i - 1] * (times[i] - times[i - 1]);
            poses.push(se2_exp(&poses[i - 1], &held));
        }
        Ok(Self {
            start,
            times,
            twists,
            poses,
        })
    }

    /// Parses twist CSV text (module documentation); errors name the line.
    ///
    /// # Errors
    /// [`TrajectoryError::Csv`] for malformed text, otherwise as [`TwistTrajectory::new`].
    pub fn from_csv_str(text: &str, start: [f64; 3]) -> Result<Self, TrajectoryError> {
        Self::new(&parse(text, None)?, start)
    }

    /// Reads a twist CSV file.
    ///
    /// # Errors
    /// [`TrajectoryError::Io`] when the file cannot be read, otherwise as
    /// [`TwistTrajectory::from_csv_str`] (with the path in the message).
    pub fn from_csv_path(path: &Path, start: [f64; 3]) -> Result<Self, TrajectoryError> {
        let text = crate::read::read_bounded(path)?;
        Self::new(&parse(&text, Some(path))?, start)
    }

    /// The start pose.
    pub fn start(&self) -> Vector3<f64> {
        self.start
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Never true: a twist trajectory has at least one sample.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
}

impl Trajectory for TwistTrajectory {
    fn reference(&self, t: f64) -> Reference {
        if t.is_nan() || t < self.times[0] {
            return Reference {
                pose: if t.is_nan() {
                    Vector3::repeat(f64::NAN)
                } else {
                    self.start
                },
                velocity: Vector3::zeros(),
                acceleration: Vector3::zeros(),
            };
        }
        // The last sample at or before t.
        let i = self.times.partition_point(|&ti| ti <= t) - 1;
        let twist = self.twists[i];
        let pose = se2_exp(&self.poses[i], &(twist * (t - self.times[i])));
        let (s, c) = pose.z.sin_cos();
        let velocity = Vector3::new(
            c * twist.x - s * twist.y,
            s * twist.x + c * twist.y,
            twist.z,
        );
        let acceleration = Vector3::new(-twist.z * velocity.y, twist.z * velocity.x, 0.0);
        Reference {
            pose,
            velocity,
            acceleration,
        }
    }
}

/// `pose` ∘ exp(`body`): the pose reached from `pose` moving at the constant body twist `body`
/// for unit time (the same map as `mecanum_model::se2_exp`; this crate does not depend on the
/// model).
fn se2_exp(pose: &Vector3<f64>, body: &Vector3<f64>) -> Vector3<f64> {
    let (dx, dy, dw) = (body.x, body.y, body.z);
    let (s, c) = if dw.abs() < SMALL_ANGLE {
        let w2 = dw * dw;
        (
            1.0 - w2 / 6.0 * (1.0 - w2 / 20.0),
            dw / 2.0 * (1.0 - w2 / 12.0 * (1.0 - w2 / 30.0)),
        )
    } else {
        let (sin, cos) = dw.sin_cos();
        (sin / dw, (1.0 - cos) / dw)
    };
    let (lx, ly) = (s * dx - c * dy, c * dx + s * dy);
    let (st, ct) = pose.z.sin_cos();
    Vector3::new(
        pose.x + ct * lx - st * ly,
        pose.y + st * lx + ct * ly,
        pose.z + dw,
    )
}

/// Parses twist CSV `text`; `path` only labels the errors.
fn parse(text: &str, path: Option<&Path>) -> Result<Vec<TwistSample>, TrajectoryError> {
    let table = crate::table::parse(text, path, COLUMNS)?;
    if table.rows.is_empty() {
        return Err(TrajectoryError::Csv {
            path: path.map(Path::to_path_buf),
            line: table.last_line,
            message: "found no twist row, at least 1 is needed".to_owned(),
        });
    }
    Ok(table
        .rows
        .iter()
        .map(|&(_, [t, vx, vy, omega])| TwistSample {
            t,
            twist: [vx, vy, omega],
        })
        .collect())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    /// A constant twist (0.2, 0, 0.5) draws a circle of radius 0.4 m about (0, 0.4): every
    /// pose within 1 mm of it (in fact to round-off), the heading tangent, over two laps of
    /// 100 ms samples.
    #[test]
    fn constant_twist_draws_a_circle() {
        let text = "t,v_x,v_y,omega\n".to_owned()
            + &(0..300)
                .map(|i| format!("{},0.2,0,0.5\n", f64::from(i) * 0.1))
                .collect::<String>();
        let twist = TwistTrajectory::from_csv_str(&text, [0.0, 0.0, 0.0]).unwrap();
        let mut worst = 0.0_f64;
        for k in 0..=2513 {
            let t = f64::from(k) * 0.01; // two laps: 4π / 0.5 = 25.13 s
            let r = twist.reference(t);
            let radius = (r.pose.x.powi(2) + (r.pose.y - 0.4).powi(2)).sqrt();
            worst = worst.max((radius - 0.4).abs());
            assert!((r.pose.z - 0.5 * t).abs() < 1e-12, "heading at {t}");
            // The closed form of the circle.
            assert!((r.pose.x - 0.4 * (0.5 * t).sin()).abs() < 1e-12);
            assert!((r.pose.y - 0.4 * (1.0 - (0.5 * t).cos())).abs() < 1e-12);
            // Velocity 0.2 m/s along the heading; centripetal acceleration 0.1 m/s² inwards.
            assert!((r.velocity.x - 0.2 * r.pose.z.cos()).abs() < 1e-12);
            assert!((r.velocity.y - 0.2 * r.pose.z.sin()).abs() < 1e-12);
            assert!((r.acceleration.xy().norm() - 0.1).abs() < 1e-12);
        }
        assert!(worst < 1e-3, "{worst}");
        assert!(worst < 1e-12, "{worst}");
    }

    /// Zero-order hold: the pose is continuous, the velocity jumps at the sample times; before
    /// the first sample the reference rests at the start, after the last it keeps the last
    /// twist.
    #[test]
    fn hold_between_samples_and_outside() {
        let samples = [
            TwistSample {
                t: 1.0,
                twist: [0.5, 0.0, 0.0],
            },
            TwistSample {
                t: 3.0,
                twist: [0.0, 0.25, 0.0],
            },
            TwistSample {
                t: 5.0,
                twist: [0.0, 0.0, 0.0],
            },
        ];
        let twist =
            TwistTrajectory::new(&samples, [1.0, 2.0, std::f64::consts::FRAC_PI_2]).unwrap();
        let before = twist.reference(0.5);
        assert_eq!(
            before.pose,
            Vector3::new(1.0, 2.0, std::f64::consts::FRAC_PI_2)
        );
        assert_eq!(before.velocity, Vector3::zeros());
        // Heading π/2: body x is global +y, body y is global −x.
        let at = |t: f64| twist.reference(t).pose;
        assert!((at(3.0) - Vector3::new(1.0, 3.0, std::f64::consts::FRAC_PI_2)).norm() < 1e-12);
        assert!((at(5.0) - Vector3::new(0.5, 3.0, std::f64::consts::FRAC_PI_2)).norm() < 1e-12);
        assert!((at(9.0) - at(5.0)).norm() < 1e-15);
        assert!((twist.reference(2.0).velocity - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-12);
        assert!((twist.reference(4.0).velocity - Vector3::new(-0.25, 0.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn bad_csv_names_the_line() {
        let message = |text: &str| {
            TwistTrajectory::from_csv_str(text, [0.0; 3])
                .unwrap_err()
                .to_string()
        };
        assert!(
            message("t,x,y\n0,0,0\n").contains("line 1: expected the header `t,v_x,v_y,omega`")
        );
        assert!(message("t,v_x,v_y,omega\n").contains("at least 1"));
        assert!(message("t,v_x,v_y,omega\n0,1,2\n").contains("line 2: expected 4 columns"));
        assert!(message("# c\nt,v_x,v_y,omega\n0,1,2,3\n0,1,2,3\n").contains("line 4: column `t`"));
        assert!(
            message("t,v_x,v_y,omega\n0,1,x,3\n").contains("column `v_y`: `x` is not a number")
        );
        assert!(message("t,v_x,v_y,omega\n0,1,inf,3\n").contains("not a finite number"));
    }
}
