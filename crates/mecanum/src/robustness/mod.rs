//! Robustness of the paper's controller: a Monte Carlo study over seeded perturbations and a
//! sampled-data comparison of the continuous and the discrete LQR design.
//!
//! **Monte Carlo** ([`run_study`]): every run is a full closed-loop simulation of a *perturbed
//! plant* under the controller designed on the *nominal* robot. A [`Study`] lists
//! [`Configuration`]s, each combining
//! - relative spreads of the plant parameters ([`ParameterSpreads`]: masses, inertias, mass-
//!   centre offset, wheel radius, friction), drawn per run ([`perturbed_params`]);
//! - Gaussian measurement noise on the pose and the wheel speeds, and a control delay of whole
//!   sample periods ([`PerturbedController`]);
//! - per-wheel torque saturation (the simulator's `torque_limit`).
//!
//! Run r of configuration c draws from its own ChaCha8 stream keyed by (seed, c, r)
//! ([`run_stream`]); runs are evaluated in parallel and collected in run order, so the results
//! are bit-identical for any thread count. Per configuration, [`ConfigurationResult`] gives
//! the nearest-rank median, 95th percentile and worst case ([`Percentiles`]) of the paper's
//! objective, the maximum errors and the peak torque, the shares of diverged runs and of runs
//! beyond an error bound, and the error envelope over time ([`Envelope`]).
//!
//! **Sampled data** ([`sampled_data_study`]): the controller sampled every T (1–50 ms) with a
//! zero-order hold, its inner loop designed from the continuous Riccati equation (equation 27)
//! or from the discrete one on the exactly discretized model; for both, the closed-loop run and
//! the spectral radius of the sampled inner loop.
//!
//! `docs/robustness.md` describes the study file, the defaults and the measured results.
//!
//! ```
//! use std::path::Path;
//! use mecanum::robustness::{Study, run_study};
//! use mecanum::scenario::Scenario;
//!
//! let scenario = Scenario::from_toml_str(
//!     "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.2\n",
//!     "short.toml", Path::new("."))?;
//! let study = Study::from_toml_str(r#"
//!     seed = 7
//!     runs = 4
//!     [[configuration]]
//!     name = "mass"
//!     parameters = { platform_mass = 0.2 }
//!     [[configuration]]
//!     name = "delayed"
//!     delay = 2
//! "#, "study.toml")?;
//! let result = run_study(&scenario, &study, &|| {})?;
//! assert_eq!(result.configurations.len(), 2);
//! assert_eq!(result.configurations[0].runs, 4);
//! assert_eq!(result.configurations[1].diverged, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod controller;
mod error;
mod figures;
mod monte_carlo;
mod outcome;
mod outputs;
mod perturb;
mod probe;
mod quantile;
mod random;
mod report;
mod sampled;
mod sampled_report;
mod sensing;
mod setup;
mod statistics;
mod study;
mod study_file;
mod study_raw;

pub use controller::{DelayTooLong, PerturbedController};
pub use error::{RobustnessError, StudyError};
pub use figures::{BoxPlotMetric, FigureError, box_plot_svg, envelope_svg};
pub(crate) use monte_carlo::configuration_scenario;
pub use monte_carlo::{StudyResult, run_study};
pub use outcome::{Divergence, MonteCarloRun, RunMetrics};
pub use outputs::{
    RenderError, SampledDataComparison, sampled_data_comparison, sampled_data_files, study_files,
};
pub use perturb::perturbed_params;
pub use probe::EnvelopeProbe;
pub use quantile::{Percentiles, nearest_rank};
pub use random::{StandardNormal, run_stream, sensor_seed};
pub use report::{describe, envelope_csv, study_json, study_markdown};
pub use sampled::{
    BREAKDOWN_SEARCH_LIMIT, DesignOutcome, SampledDataRow, continuous_breakdown_period,
    inner_loop_spectral_radius, sampled_data_study,
};
pub use sampled_report::{sampled_data_json, sampled_data_markdown};
pub use setup::StudySetup;
pub use statistics::{ConfigurationResult, Envelope, MAX_ENVELOPE_RUNS};
pub use study::{
    Configuration, ConfigurationSensors, DEFAULT_SAMPLED_DATA_PERIODS, DEFAULT_STUDY_TOML,
    Distribution, MAX_DELAY, MAX_RUNS, ParameterSpreads, SimulationOverrides, Study,
};

#[cfg(test)]
mod tests;

#[cfg(test)]
mod sensing_tests;
