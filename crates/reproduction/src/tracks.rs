//! The paper's two trajectories and their scenario files, loaded once: what every run of the
//! reproduction starts from, and the key and title each table and figure names them by.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use mecanum::scenario::Scenario;
use mecanum_sim::Recording;

/// The paper's two trajectories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Track {
    /// x_d = cos 0.4t, y_d = sin 0.4t (equations 37–38).
    Circle,
    /// x_d = sin 0.2t, y_d = sin 0.4t (equations 39–40).
    Infinity,
}

impl Track {
    /// Both, in report order.
    pub(crate) const BOTH: [Track; 2] = [Track::Circle, Track::Infinity];

    /// Short name used in keys and file names.
    pub(crate) fn key(self) -> &'static str {
        match self {
            Track::Circle => "circle",
            Track::Infinity => "infinity",
        }
    }

    /// Name for people.
    pub(crate) fn title(self) -> &'static str {
        match self {
            Track::Circle => "circle",
            Track::Infinity => "figure-eight",
        }
    }
}

/// The two scenario files of the paper, loaded once.
#[derive(Debug, Clone)]
pub(crate) struct Scenarios {
    /// `fixtures/scenarios/paper-circle.toml`.
    pub(crate) circle: Scenario,
    /// `fixtures/scenarios/paper-infinity.toml`.
    pub(crate) infinity: Scenario,
}

impl Scenarios {
    /// Reads both files under `root`.
    pub(crate) fn load(root: &Path) -> Result<Self> {
        let read = |name: &str| {
            let path = root.join("fixtures").join("scenarios").join(name);
            Scenario::from_toml_path(&path).with_context(|| format!("loading {}", path.display()))
        };
        Ok(Self {
            circle: read("paper-circle.toml")?,
            infinity: read("paper-infinity.toml")?,
        })
    }

    /// The scenario of `track`.
    pub(crate) fn get(&self, track: Track) -> &Scenario {
        match track {
            Track::Circle => &self.circle,
            Track::Infinity => &self.infinity,
        }
    }

    /// Wall-clock time of one metrics-only run of the circle, s (what one tuner evaluation
    /// costs per trajectory; printed so that the choice of the tuning horizon can be checked).
    pub(crate) fn time_one_run(&self) -> Result<f64> {
        let start = Instant::now();
        self.circle.run(Recording::MetricsOnly)?;
        Ok(start.elapsed().as_secs_f64())
    }
}
