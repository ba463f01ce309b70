//! What a robustness study runs: the perturbation configurations, the run count, the seed and
//! the figures of merit's settings. Read from a TOML study file ([`Study::from_toml_path`], in
//! `study_file.rs`; format in `docs/robustness.md` and `fixtures/robustness/default.toml`).

/// Largest control delay, in whole sample periods, a configuration may ask for (the delay line
/// is a fixed-size ring buffer, so that the controller never allocates).
pub const MAX_DELAY: usize = 16;

/// Largest number of runs per configuration (2³² streams exist; a million runs already take
/// hours).
pub const MAX_RUNS: usize = 1_000_000;

/// How the relative perturbation u of a plant parameter is drawn: the perturbed value is
/// nominal · (1 + spread · u).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distribution {
    /// u uniform in [−1, 1): `spread` is the half-width (±spread), and spreads must be < 1 so
    /// that every perturbed parameter keeps its sign.
    Uniform,
    /// u standard normal truncated to |u| ≤ 3 (by redrawing): `spread` is the relative standard
    /// deviation, and spreads must be < 1/3 so that every perturbed parameter keeps its sign.
    Normal,
}

impl Distribution {
    /// The value of `distribution` in a study file.
    pub fn name(self) -> &'static str {
        match self {
            Distribution::Uniform => "uniform",
            Distribution::Normal => "normal",
        }
    }

    /// The largest |u| this distribution draws, so a spread must stay below 1 / this.
    pub fn bound(self) -> f64 {
        match self {
            Distribution::Uniform => 1.0,
            Distribution::Normal => 3.0,
        }
    }
}

/// Relative spreads of the plant's parameter groups (dimensionless, ≥ 0, below
/// 1 / [`Distribution::bound`]). The controller is always designed on the nominal robot; only
/// the simulated plant is perturbed. Each group gets its own draw; the mass-centre offset's two
/// components (h1, h2) get one draw each.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ParameterSpreads {
    /// m_r, platform mass.
    pub platform_mass: f64,
    /// I_r, platform inertia about its mass centre.
    pub platform_inertia: f64,
    /// I_w, wheel axle inertia (all four wheels alike).
    pub wheel_inertia: f64,
    /// m_w, wheel mass (no effect when the nominal wheel mass is 0).
    pub wheel_mass: f64,
    /// (h1, h2), the mass centre's offset from C (each component drawn separately).
    pub mass_center_offset: f64,
    /// r, wheel radius (the plant's kinematics change too: the controller's J no longer
    /// matches).
    pub wheel_radius: f64,
    /// μ, the Coulomb friction coefficient.
    pub friction_coefficient: f64,
}

impl ParameterSpreads {
    /// The same spread for every group.
    pub fn uniform(spread: f64) -> Self {
        Self {
            platform_mass: spread,
            platform_inertia: spread,
            wheel_inertia: spread,
            wheel_mass: spread,
            mass_center_offset: spread,
            wheel_radius: spread,
            friction_coefficient: spread,
        }
    }

    /// (key, spread) for every group, in the fixed order of the study file.
    pub fn entries(&self) -> [(&'static str, f64); 7] {
        [
            ("platform_mass", self.platform_mass),
            ("platform_inertia", self.platform_inertia),
            ("wheel_inertia", self.wheel_inertia),
            ("wheel_mass", self.wheel_mass),
            ("mass_center_offset", self.mass_center_offset),
            ("wheel_radius", self.wheel_radius),
            ("friction_coefficient", self.friction_coefficient),
        ]
    }

    /// The largest spread of any group.
    pub fn max(&self) -> f64 {
        self.entries().iter().map(|(_, s)| *s).fold(0.0, f64::max)
    }
}

/// One perturbation configuration of the study: every run of it draws a plant, a noise
/// sequence and applies the same delay and saturation.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// Unique name (letters, digits, `-`, `_`), used in tables and file names.
    pub name: String,
    /// Relative spreads of the plant parameters.
    pub parameters: ParameterSpreads,
    /// Standard deviations of the additive Gaussian noise on the measured pose (x m, y m, θ rad).
    pub pose_noise: [f64; 3],
    /// Standard deviation of the additive Gaussian noise on each measured wheel speed, rad/s.
    pub wheel_speed_noise: f64,
    /// Control delay in whole sample periods (0 ..= [`MAX_DELAY`]): the torques computed at
    /// sample k are applied at sample k + delay (zero torque before the first one arrives).
    pub delay: usize,
    /// Per-wheel torque saturation, N m; `None` keeps the scenario's (if any).
    pub torque_limit: Option<f64>,
    /// The configuration's sensors (`[configuration.sensors]`), replacing the scenario's
    /// `[sensors]`; `None` keeps the scenario's (or the true state, without them).
    pub sensors: Option<ConfigurationSensors>,
}

/// A configuration's `sensors` table as written. Its keys are the scenario's `[sensors]`
/// keys but `seed` (each run's sensor stream derives from the study's seed); the scenario's
/// checker validates them against the study's simulation settings when the study meets its
/// scenario, before any run, and names `configuration[i].sensors.<key>` in its errors.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigurationSensors {
    pub(crate) raw: crate::scenario::raw::RawSensors,
}

impl Configuration {
    /// A configuration without any perturbation.
    pub fn nominal(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            parameters: ParameterSpreads::default(),
            pose_noise: [0.0; 3],
            wheel_speed_noise: 0.0,
            delay: 0,
            torque_limit: None,
            sensors: None,
        }
    }
}

/// Overrides of the scenario's `[simulation]` table for every run of the study (a shorter
/// horizon keeps a study of a thousand runs fast; a longer control period makes the delay
/// configurations meaningful).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimulationOverrides {
    /// Simulated duration, s.
    pub duration: Option<f64>,
    /// Start of the settled-metrics window, s.
    pub settling_time: Option<f64>,
    /// Controller sample period, s (a whole multiple of the scenario's step).
    pub control_period: Option<f64>,
}

/// A validated study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The file the study was read from, used in messages.
    pub source: String,
    /// Seed of every random stream (`seed`).
    pub seed: u64,
    /// Runs per configuration (`runs`, 1 ..= [`MAX_RUNS`]).
    pub runs: usize,
    /// How parameter perturbations are drawn (`distribution`).
    pub distribution: Distribution,
    /// A run "exceeds the error bound" when its settled max |e_x| or |e_y| is above this, m
    /// (`error_bound`, > 0); diverged runs count as exceeding.
    pub error_bound: f64,
    /// Spacing of the error-envelope time grid, s (`envelope_interval`, > 0, a whole multiple
    /// of the controller's sample period).
    pub envelope_interval: f64,
    /// `[simulation]` overrides.
    pub simulation: SimulationOverrides,
    /// `[sampled_data] periods`: the sample periods of the sampled-data comparison, s.
    pub sampled_data_periods: Vec<f64>,
    /// `[[configuration]]`, in file order (at least one, unique names).
    pub configurations: Vec<Configuration>,
}

/// The default periods of the sampled-data comparison: 1, 2, 5, 10, 20, 30, 40 and 50 ms.
pub const DEFAULT_SAMPLED_DATA_PERIODS: [f64; 8] =
    [0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05];

impl Study {
    /// Total number of closed-loop runs: configurations × runs.
    pub fn total_runs(&self) -> usize {
        self.configurations.len() * self.runs
    }
}

/// The built-in default study, the text of `fixtures/robustness/default.toml` (used when no
/// `--study` is given; every key is documented there and in `docs/robustness.md`).
pub const DEFAULT_STUDY_TOML: &str = include_str!("../../../../fixtures/robustness/default.toml");
