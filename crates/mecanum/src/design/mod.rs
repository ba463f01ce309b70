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

use mecanum_model::Robot;
use mecanum_sim::Gains;

use crate::scenario::{ControllerSpec, Scenario, ScenarioRunError};

/// Why a scenario's gains could not be designed.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The scenario's controller has no gains (it is not the hybrid LQR).
    #[error(
        "{file}: key `controller.kind` = {kind:?}: expected \"hybrid-lqr\" (only the hybrid LQR \
         controller has gains to design)"
    )]
    NotHybridLqr {
        /// The scenario file.
        file: String,
        /// Its controller kind.
        kind: &'static str,
    },
    /// The robot or the design refused the scenario's values.
    #[error(transparent)]
    Failed(#[from] ScenarioRunError),
}

/// The gains of `scenario`'s hybrid LQR controller, designed on the scenario's robot: what
/// `mecanum design` writes to gains.json.
///
/// # Errors
/// [`DesignError::NotHybridLqr`] for another controller; [`DesignError::Failed`] naming the
/// file when the robot or the design refuses its values.
pub fn design_gains(scenario: &Scenario) -> Result<Gains, DesignError> {
    let ControllerSpec::HybridLqr(settings) = &scenario.controller() else {
        return Err(DesignError::NotHybridLqr {
            file: scenario.source().to_owned(),
            kind: scenario.controller().kind(),
        });
    };
    let failed = |error| ScenarioRunError {
        file: scenario.source().to_owned(),
        error,
    };
    let robot = Robot::new(*scenario.robot()).map_err(|e| failed(e.into()))?;
    Ok(Gains::design(&robot, settings).map_err(failed)?)
}

#[cfg(test)]
mod tests;
