//! The gains file (`gains.json`) that `mecanum design` writes and a robot's control loop reads.
//! Its reader and writer live in `mecanum-sim` (feature `gains-file`), beside [`Gains`], so
//! that a controller reads the file without this crate; this module is them, under the name
//! the command line and the reproduction use. See `docs/embedding.md` and `docs/interfaces.md`.
//!
//! ```
//! use mecanum::design::{GainsFile, read_gains_str};
//! use mecanum_model::Robot;
//! use mecanum_sim::{Gains, HybridLqrSettings};
//!
//! let gains = Gains::design(&Robot::paper(), &HybridLqrSettings::paper())?;
//! let file = GainsFile::new(gains, "paper-circle.toml", "paper-circle");
//! let text = file.to_json()?;
//! assert_eq!(read_gains_str(&text, "gains.json")?, gains);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`Gains`]: mecanum_sim::Gains

pub use mecanum_sim::gains_file::{
    CONTROL_LAW, GAINS_FORMAT, GAINS_KEYS, GainsFile, GainsFileError, PAPER_WHEEL_ORDER,
    ROS2_WHEEL_ORDER_NAMES, Source, Units, read_gains_file, read_gains_str,
};

#[cfg(test)]
mod tests;
