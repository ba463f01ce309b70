//! Which closed-loop runs the reproduction makes: the paper's Q and R on both trajectories,
//! the ablations, the sensitivity grid and the tuned weights. Variants are built by the loaded
//! scenario's validated modifiers (`Scenario::with_*`), never by editing TOML text; a model
//! mismatch designs on the scenario's robot and simulates another (`Scenario::run_on`).

use anyhow::Result;
use mecanum::scenario::{ControllerSpec, Scenario, ScenarioError, TrajectorySpec};
use mecanum_model::{ModelVariant, RobotParams};
use mecanum_sim::{
    DormandPrinceSettings, HybridLqrSettings, Integrator, LogRow, LqrDesign, PlantState, Recording,
    SimulationOutput, SimulationSettings,
};
use mecanum_trajectories::{Heading, Lissajous, Trajectory};
use rayon::prelude::*;

use crate::analysis::{PAPER_TORQUE_BOUND, RunSummary};
use crate::tracks::{Scenarios, Track};
use crate::tuning::TunedSet;

/// Which part of the report an ablation belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum AblationGroup {
    /// The paper's method, literally.
    PaperMethod,
    /// Another plant model (the controller has no feed-forward, so its design sees the plant
    /// only through the wheel-space inertia, which the three models share when m_w = 0).
    PlantModel,
    /// A choice the paper leaves open.
    OpenChoice,
    /// Something the paper does not describe: ours.
    Extension,
}

/// One ablation: a named change of the baseline scenario (the paper's method).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Ablation {
    /// The scenario files as they are: the paper's method literally. The paper's Q and R,
    /// U = −KX + V Y_d (equation 28) without feed-forward, the nonholonomic plant, start at
    /// rest at the paper's initial pose.
    Baseline,
    /// Plant and design model: the paper's Lagrangian with the constraint substituted
    /// (`paper-lagrangian`).
    PaperLagrangianPlant,
    /// Plant and design model with equations 13–17 as printed.
    AsPrintedPlant,
    /// Start at the desired velocity instead of at rest.
    StartOnSpeed,
    /// Start at the desired velocity, with the RK4 step (and controller sample period)
    /// halved to 0.5 ms: shows which errors are discretization errors.
    StartOnSpeedHalfStep,
    /// Controller sampled every 10 ms (zero-order hold) with the discrete LQR design at that
    /// period, instead of every 1 ms step (Simulink's sample time is not given).
    Sampled10ms,
    /// Outer-loop gain K_p = 2 /s instead of 5 /s (the paper gives none).
    KinematicGainLow,
    /// Outer-loop gain K_p = 10 /s.
    KinematicGainHigh,
    /// Figure-eight only: the desired heading fixed at its initial value instead of tangent.
    HeadingFixed,
    /// Figure-eight only: start at rest at the origin with heading 0 instead of on the
    /// reference's initial pose (the paper gives no initial pose for it).
    StartAtOriginHeadingZero,
    /// Per-wheel torque saturation at the paper's ±1.5 N m.
    Saturated,
    /// Simulink's default solver as a stand-in for the paper's simulation: adaptive
    /// Dormand–Prince (ode45) at its default tolerances (rel 1e-3, abs 1e-6) and Simulink's
    /// automatic largest step (duration / 50), the controller evaluated in continuous time.
    DormandPrinceDefault,
    /// The same integrator at tight tolerances (rel 1e-10, abs 1e-12): the continuous-time
    /// limit of the paper's method, free of integration error.
    DormandPrinceTight,
    /// Ours: the dynamic-model feed-forward added to the paper's law.
    WithFeedforward,
    /// Ours, with a model mismatch: the feed-forward and design from the nonholonomic model,
    /// the plant following the printed equations 13–17.
    FeedforwardAsPrintedPlant,
    /// Ours, with the paper's model: the feed-forward and design from the paper-lagrangian
    /// model, the plant nonholonomic (the paper's controller on a physically correct robot).
    FeedforwardPaperLagrangianDesign,
}

impl Ablation {
    /// Every ablation, in table order: the paper's method, the open choices, the other plant
    /// models, our extensions.
    pub(crate) const ALL: [Ablation; 16] = [
        Ablation::Baseline,
        Ablation::StartOnSpeed,
        Ablation::StartOnSpeedHalfStep,
        Ablation::Sampled10ms,
        Ablation::KinematicGainLow,
        Ablation::KinematicGainHigh,
        Ablation::HeadingFixed,
        Ablation::StartAtOriginHeadingZero,
        Ablation::Saturated,
        Ablation::DormandPrinceDefault,
        Ablation::DormandPrinceTight,
        Ablation::PaperLagrangianPlant,
        Ablation::AsPrintedPlant,
        Ablation::WithFeedforward,
        Ablation::FeedforwardAsPrintedPlant,
        Ablation::FeedforwardPaperLagrangianDesign,
    ];

    /// Key used in results.json and the golden file.
    pub(crate) fn key(self) -> &'static str {
        match self {
            Ablation::Baseline => "baseline",
            Ablation::PaperLagrangianPlant => "paper-lagrangian",
            Ablation::AsPrintedPlant => "as-printed",
            Ablation::StartOnSpeed => "start-on-speed",
            Ablation::StartOnSpeedHalfStep => "start-on-speed-half-step",
            Ablation::Sampled10ms => "sampled-10ms",
            Ablation::KinematicGainLow => "kp-2",
            Ablation::KinematicGainHigh => "kp-10",
            Ablation::HeadingFixed => "heading-fixed",
            Ablation::StartAtOriginHeadingZero => "start-at-origin",
            Ablation::Saturated => "saturated",
            Ablation::DormandPrinceDefault => "ode45-default",
            Ablation::DormandPrinceTight => "ode45-tight",
            Ablation::WithFeedforward => "feedforward",
            Ablation::FeedforwardAsPrintedPlant => "feedforward-as-printed-plant",
            Ablation::FeedforwardPaperLagrangianDesign => "feedforward-paper-lagrangian-design",
        }
    }

    /// A short label for table headers.
    pub(crate) fn label(self) -> &'static str {
        match self {
            Ablation::Baseline => "paper's method",
            Ablation::PaperLagrangianPlant => "paper-lagrangian plant",
            Ablation::AsPrintedPlant => "as-printed plant",
            Ablation::StartOnSpeed => "on speed",
            Ablation::StartOnSpeedHalfStep => "on speed, h/2",
            Ablation::Sampled10ms => "10 ms sampling",
            Ablation::KinematicGainLow => "K_p = 2",
            Ablation::KinematicGainHigh => "K_p = 10",
            Ablation::HeadingFixed => "fixed heading",
            Ablation::StartAtOriginHeadingZero => "start (0, 0, 0)",
            Ablation::Saturated => "±1.5 N m",
            Ablation::DormandPrinceDefault => "ode45, default tol.",
            Ablation::DormandPrinceTight => "ode45, tight tol.",
            Ablation::WithFeedforward => "+ feed-forward (ours)",
            Ablation::FeedforwardAsPrintedPlant => "+ FF, as-printed plant",
            Ablation::FeedforwardPaperLagrangianDesign => "+ FF from paper-lagrangian",
        }
    }

    /// Which part of the report it belongs to.
    pub(crate) fn group(self) -> AblationGroup {
        match self {
            Ablation::Baseline => AblationGroup::PaperMethod,
            Ablation::PaperLagrangianPlant | Ablation::AsPrintedPlant => AblationGroup::PlantModel,
            Ablation::WithFeedforward
            | Ablation::FeedforwardAsPrintedPlant
            | Ablation::FeedforwardPaperLagrangianDesign => AblationGroup::Extension,
            _ => AblationGroup::OpenChoice,
        }
    }

    /// What the row means, for the report.
    pub(crate) fn description(self) -> &'static str {
        match self {
            Ablation::Baseline => {
                "the paper's method: paper's Q/R, U = −KX + V Y_d (no feed-forward), nonholonomic plant, start at rest"
            }
            Ablation::PaperLagrangianPlant => {
                "`paper-lagrangian` model (constraint substituted, eq. 9) as plant and design model"
            }
            Ablation::AsPrintedPlant => {
                "`as-printed` model (eqs. 13–17 verbatim) as plant and design model"
            }
            Ablation::StartOnSpeed => "start at the desired velocity instead of at rest",
            Ablation::StartOnSpeedHalfStep => {
                "start at the desired velocity, RK4 step and control period 0.5 ms"
            }
            Ablation::Sampled10ms => {
                "controller sampled every 10 ms (zero-order hold, discrete LQR design)"
            }
            Ablation::KinematicGainLow => "outer-loop gain K_p = 2 /s (instead of 5 /s)",
            Ablation::KinematicGainHigh => "outer-loop gain K_p = 10 /s (instead of 5 /s)",
            Ablation::HeadingFixed => {
                "figure-eight: desired heading fixed at its initial value instead of tangent"
            }
            Ablation::StartAtOriginHeadingZero => {
                "figure-eight: start at rest at (0, 0, 0) instead of the reference's initial pose"
            }
            Ablation::Saturated => "torque saturation at ±1.5 N m",
            Ablation::DormandPrinceDefault => {
                "Simulink's default solver: Dormand–Prince (ode45), rel 1e-3, abs 1e-6, max step T/50, continuous-time control"
            }
            Ablation::DormandPrinceTight => {
                "Dormand–Prince at rel 1e-10, abs 1e-12, continuous-time control (the continuous limit)"
            }
            Ablation::WithFeedforward => "ours: dynamic-model feed-forward added",
            Ablation::FeedforwardAsPrintedPlant => {
                "ours, mismatched: feed-forward and design from the nonholonomic model, `as-printed` plant"
            }
            Ablation::FeedforwardPaperLagrangianDesign => {
                "ours, mismatched: feed-forward and design from the `paper-lagrangian` model, nonholonomic plant"
            }
        }
    }

    /// Whether the ablation changes anything on `track` (the figure-eight's heading and
    /// initial pose are open; the circle's are the paper's).
    pub(crate) fn applies_to(self, track: Track) -> bool {
        !matches!(
            (self, track),
            (
                Ablation::HeadingFixed | Ablation::StartAtOriginHeadingZero,
                Track::Circle
            )
        )
    }

    /// Puts the initial state on the reference at t = 0, at the reference velocity.
    fn start_on_speed(s: &Scenario) -> Result<Scenario, ScenarioError> {
        let start = s.trajectory().trajectory().reference(0.0);
        s.with_initial(PlantState::new(start.pose, start.velocity))
    }

    /// Edits the hybrid controller's settings (the paper's scenarios all use it).
    fn hybrid(
        s: &Scenario,
        edit: impl FnOnce(&mut HybridLqrSettings),
    ) -> Result<Scenario, ScenarioError> {
        let mut settings = s
            .hybrid_lqr()
            .copied()
            .unwrap_or_else(HybridLqrSettings::paper);
        edit(&mut settings);
        s.with_hybrid_lqr(settings)
    }

    /// The baseline scenario with another dynamic model (design model and plant).
    fn model(s: &Scenario, variant: ModelVariant) -> Result<Scenario, ScenarioError> {
        s.with_robot(RobotParams {
            variant,
            ..*s.robot()
        })
    }

    /// The baseline scenario changed by this ablation: the controller is designed on its
    /// robot, which is also the plant unless [`Ablation::plant_model`] names another.
    ///
    /// # Errors
    /// The scenario's refusal of the change (none of the ablations is refused for the
    /// paper's scenarios; a test runs them all).
    pub(crate) fn apply(self, base: &Scenario) -> Result<Scenario, ScenarioError> {
        let sim = *base.simulation();
        match self {
            Ablation::Baseline => Ok(base.clone()),
            Ablation::PaperLagrangianPlant => Ablation::model(base, ModelVariant::PaperLagrangian),
            Ablation::AsPrintedPlant => Ablation::model(base, ModelVariant::AsPrinted),
            Ablation::StartOnSpeed => Ablation::start_on_speed(base),
            Ablation::StartOnSpeedHalfStep => {
                Ablation::start_on_speed(base)?.with_simulation(SimulationSettings {
                    step: sim.step / 2.0,
                    ..sim
                })
            }
            // The discrete design moves to the new sample period with the control period.
            Ablation::Sampled10ms => Ablation::hybrid(base, |h| {
                h.design = LqrDesign::Discrete { period: sim.step };
            })?
            .with_simulation(SimulationSettings {
                control_period: Some(SAMPLED_PERIOD),
                ..sim
            }),
            Ablation::KinematicGainLow => Ablation::hybrid(base, |h| h.kinematic_gain = [2.0; 3]),
            Ablation::KinematicGainHigh => Ablation::hybrid(base, |h| h.kinematic_gain = [10.0; 3]),
            Ablation::HeadingFixed => match base.trajectory() {
                TrajectorySpec::Infinity(curve) => {
                    let initial = curve.reference(0.0).pose[2];
                    base.with_trajectory(TrajectorySpec::Infinity(Lissajous {
                        heading: Heading::Fixed(initial),
                        ..*curve
                    }))
                }
                _ => Ok(base.clone()),
            },
            Ablation::StartAtOriginHeadingZero => base.with_initial(PlantState::new(
                nalgebra::Vector3::zeros(),
                nalgebra::Vector3::zeros(),
            )),
            Ablation::Saturated => base.with_simulation(SimulationSettings {
                actuator: Some(mecanum_sim::ActuatorLimits::clamp(PAPER_TORQUE_BOUND)),
                ..sim
            }),
            Ablation::DormandPrinceDefault => base.with_simulation(SimulationSettings {
                control_period: None,
                integrator: Integrator::DormandPrince(DormandPrinceSettings {
                    max_step: Some(sim.duration / SIMULINK_MAX_STEP_DIVISOR),
                    ..DormandPrinceSettings::ode45()
                }),
                ..sim
            }),
            Ablation::DormandPrinceTight => base.with_simulation(SimulationSettings {
                control_period: None,
                integrator: Integrator::DormandPrince(DormandPrinceSettings::tight()),
                ..sim
            }),
            Ablation::WithFeedforward | Ablation::FeedforwardAsPrintedPlant => {
                Ablation::hybrid(base, |h| h.feedforward = true)
            }
            Ablation::FeedforwardPaperLagrangianDesign => Ablation::model(
                &Ablation::hybrid(base, |h| h.feedforward = true)?,
                ModelVariant::PaperLagrangian,
            ),
        }
    }

    /// The plant when it is not the design model (`None`: the scenario's robot is both).
    pub(crate) fn plant_model(self, base: &Scenario) -> Option<RobotParams> {
        match self {
            Ablation::FeedforwardAsPrintedPlant => Some(RobotParams {
                variant: ModelVariant::AsPrinted,
                ..*base.robot()
            }),
            Ablation::FeedforwardPaperLagrangianDesign => Some(*base.robot()),
            _ => None,
        }
    }
}

/// Simulink's automatic largest step is (stop time − start time) / 50.
const SIMULINK_MAX_STEP_DIVISOR: f64 = 50.0;

/// Controller sample period of the [`Ablation::Sampled10ms`] run, s.
pub(crate) const SAMPLED_PERIOD: f64 = 0.01;

/// a (half wheelbase) values of the sensitivity grid, m (the scenarios' default is 0.2).
pub(crate) const HALF_LENGTHS: [f64; 3] = [0.15, 0.2, 0.25];
/// b (half track) values of the sensitivity grid, m (the scenarios' default is 0.15).
pub(crate) const HALF_WIDTHS: [f64; 3] = [0.1, 0.15, 0.2];
/// Wheel masses of the sensitivity grid, kg (the scenarios' default is 0).
pub(crate) const WHEEL_MASSES: [f64; 2] = [0.0, 0.5];

/// One point of the sensitivity grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SensitivityPoint {
    /// a, m.
    pub(crate) half_length: f64,
    /// b, m.
    pub(crate) half_width: f64,
    /// m_w, kg.
    pub(crate) wheel_mass: f64,
}

impl SensitivityPoint {
    /// Every grid point, a outer, b middle, m_w inner. a and b vary separately: the
    /// nonholonomic model's hub masses enter as 4 m_w (a² + b²), the kinematics as a + b.
    pub(crate) fn grid() -> Vec<SensitivityPoint> {
        let mut points = Vec::new();
        for &half_length in &HALF_LENGTHS {
            for &half_width in &HALF_WIDTHS {
                for &wheel_mass in &WHEEL_MASSES {
                    points.push(SensitivityPoint {
                        half_length,
                        half_width,
                        wheel_mass,
                    });
                }
            }
        }
        points
    }

    /// The baseline scenario with these parameters (plant and design model alike).
    ///
    /// # Errors
    /// The model's refusal of the parameters (none for the grid's values; a test runs them).
    pub(crate) fn apply(self, base: &Scenario) -> Result<Scenario, ScenarioError> {
        base.with_robot(RobotParams {
            half_length: self.half_length,
            half_width: self.half_width,
            wheel_mass: self.wheel_mass,
            ..*base.robot()
        })
    }

    /// Key used in results.json and the golden file, e.g. `a0.2-b0.15-mw0.5`.
    pub(crate) fn key(self) -> String {
        format!(
            "a{}-b{}-mw{}",
            self.half_length, self.half_width, self.wheel_mass
        )
    }
}

/// Factors s of the loop-gain sweep: the paper's Q with R / s. Only Q R⁻¹ enters the gain,
/// so this walks the paper's weights along the one direction that matters for the objective.
pub(crate) const GAIN_FACTORS: [f64; 7] = [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 10000.0];

/// The baseline scenario with R divided by `factor`.
fn with_gain_factor(base: &Scenario, factor: f64) -> Option<Scenario> {
    let ControllerSpec::HybridLqr(h) = &base.controller() else {
        return None;
    };
    base.with_weights(h.q, h.r.map(|r| r / factor)).ok()
}

/// A closed-loop run, finished: its summary (or why it failed) and, if kept, its log.
#[derive(Debug, Clone)]
pub(crate) struct ClosedLoopRun {
    /// Unique key, e.g. `baseline.circle`.
    pub(crate) key: String,
    /// The trajectory.
    pub(crate) track: Track,
    /// The summary, or the simulator's error message (a run may diverge or fail to design).
    pub(crate) summary: Result<RunSummary, String>,
    /// The full log, for the runs that are plotted.
    pub(crate) log: Option<Vec<LogRow>>,
}

/// A run to make.
struct RunSpec {
    key: String,
    track: Track,
    /// The scenario, or why the variant could not be made.
    scenario: Result<Scenario, String>,
    /// The plant, when it is not the scenario's robot (the controller's design model).
    plant: Option<RobotParams>,
    keep_log: bool,
}

impl RunSpec {
    /// Runs the scenario, on its own robot or on the separate plant.
    fn run(&self) -> Result<SimulationOutput, String> {
        let scenario = self
            .scenario
            .as_ref()
            .map_err(|e| format!("{}: {e}", self.key))?;
        let plant = self.plant.as_ref().unwrap_or(scenario.robot());
        scenario
            .run_on(plant, Recording::FullLog)
            .map_err(|e| e.to_string())
    }
}

/// Runs every spec in parallel; the outcomes come back in the specs' order (rayon's indexed
/// collect), so nothing depends on the number of threads.
fn run_all(specs: Vec<RunSpec>) -> Vec<ClosedLoopRun> {
    specs
        .into_par_iter()
        .map(|spec| {
            let (summary, log) = match spec.run() {
                Ok(output) => {
                    let summary = RunSummary::new(&output.metrics, &output.log);
                    (Ok(summary), spec.keep_log.then_some(output.log))
                }
                Err(e) => (Err(e), None),
            };
            ClosedLoopRun {
                key: spec.key,
                track: spec.track,
                summary,
                log,
            }
        })
        .collect()
}

/// The runs with fixed weights: ablations (baseline first), the sensitivity grid and the
/// loop-gain sweep.
#[derive(Debug, Clone)]
pub(crate) struct FixedRuns {
    /// `ablation.track` for every ablation and the tracks it applies to.
    pub(crate) ablations: Vec<(Ablation, ClosedLoopRun)>,
    /// Grid point and outcome for every sensitivity point and track.
    pub(crate) sensitivity: Vec<(SensitivityPoint, ClosedLoopRun)>,
    /// Gain factor and outcome for every factor of [`GAIN_FACTORS`] and track.
    pub(crate) gain_sweep: Vec<(f64, ClosedLoopRun)>,
}

impl FixedRuns {
    /// The outcome of `ablation` on `track`.
    pub(crate) fn ablation(&self, ablation: Ablation, track: Track) -> Option<&ClosedLoopRun> {
        self.ablations
            .iter()
            .find(|(a, o)| *a == ablation && o.track == track)
            .map(|(_, o)| o)
    }
}

/// Which table a fixed run belongs to.
enum Tag {
    Ablation(Ablation),
    Sensitivity(SensitivityPoint),
    Gain(f64),
}

/// Runs the ablations, the sensitivity grid and the gain sweep, all in one parallel batch.
pub(crate) fn run_fixed(base: &Scenarios) -> FixedRuns {
    let mut specs = Vec::new();
    let mut tags = Vec::new();
    for ablation in Ablation::ALL {
        for track in Track::BOTH {
            if !ablation.applies_to(track) {
                continue;
            }
            specs.push(RunSpec {
                key: format!("{}.{}", ablation.key(), track.key()),
                track,
                scenario: ablation.apply(base.get(track)).map_err(|e| e.to_string()),
                plant: ablation.plant_model(base.get(track)),
                keep_log: matches!(ablation, Ablation::Baseline | Ablation::WithFeedforward),
            });
            tags.push(Tag::Ablation(ablation));
        }
    }
    for point in SensitivityPoint::grid() {
        for track in Track::BOTH {
            specs.push(RunSpec {
                key: format!("sensitivity.{}.{}", point.key(), track.key()),
                track,
                scenario: point.apply(base.get(track)).map_err(|e| e.to_string()),
                plant: None,
                keep_log: false,
            });
            tags.push(Tag::Sensitivity(point));
        }
    }
    for factor in GAIN_FACTORS {
        for track in Track::BOTH {
            let key = format!("gain.x{factor}.{}", track.key());
            match with_gain_factor(base.get(track), factor) {
                Some(scenario) => {
                    specs.push(RunSpec {
                        key,
                        track,
                        scenario: Ok(scenario),
                        plant: None,
                        keep_log: false,
                    });
                    tags.push(Tag::Gain(factor));
                }
                // R / factor stays finite and positive for these factors, so this cannot
                // happen; reported, not hidden, should it anyway.
                None => eprintln!("warning: {key}: the scenario's weights cannot be scaled"),
            }
        }
    }
    let mut runs = FixedRuns {
        ablations: Vec::new(),
        sensitivity: Vec::new(),
        gain_sweep: Vec::new(),
    };
    for (tag, outcome) in tags.into_iter().zip(run_all(specs)) {
        match tag {
            Tag::Ablation(a) => runs.ablations.push((a, outcome)),
            Tag::Sensitivity(p) => runs.sensitivity.push((p, outcome)),
            Tag::Gain(f) => runs.gain_sweep.push((f, outcome)),
        }
    }
    runs
}

/// Each tuner's best weights on the full trajectories, `tuned-<method>.<track>`, in the
/// order of the tuned set; the logs of the first method (the paper's ACO) and of the
/// torque-limited tuning are kept (they are plotted).
pub(crate) fn run_tuned(base: &Scenarios, tuned: &TunedSet) -> Vec<(String, ClosedLoopRun)> {
    let mut specs = Vec::new();
    let mut methods = Vec::new();
    for (index, method) in tuned.methods.iter().enumerate() {
        for track in Track::BOTH {
            let key = format!("tuned-{}.{}", method.name, track.key());
            let scenario = base
                .get(track)
                .with_weights(method.q, method.r)
                .and_then(|s| {
                    s.with_simulation(SimulationSettings {
                        actuator: method.torque_limit.map(mecanum_sim::ActuatorLimits::clamp),
                        ..*s.simulation()
                    })
                });
            match scenario {
                Ok(scenario) => {
                    specs.push(RunSpec {
                        key,
                        track,
                        scenario: Ok(scenario),
                        plant: None,
                        keep_log: index == 0 || method.torque_limit.is_some(),
                    });
                    methods.push(method.name.to_owned());
                }
                // The tuner's bounds keep Q ≥ 0 and R > 0, so this cannot happen; reported,
                // not hidden, should it anyway.
                Err(e) => eprintln!("warning: {key}: {e}"),
            }
        }
    }
    methods.into_iter().zip(run_all(specs)).collect()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn short_circle() -> Scenario {
        let text = "[robot]\npreset = \"paper\"\n[trajectory]\n\
                    [initial]\npose = [1.0, 0.0, 1.5707963267948966]\n\
                    [simulation]\nduration = 1.0\nsettling_time = 0.5\n";
        Scenario::from_toml_str(text, "short.toml", Path::new(".")).unwrap()
    }

    fn spec(scenario: Scenario, plant: Option<RobotParams>) -> RunSpec {
        RunSpec {
            key: "test".to_owned(),
            track: Track::Circle,
            scenario: Ok(scenario),
            plant,
            keep_log: false,
        }
    }

    /// A separate plant equal to the design model is the scenario's own run, bit for bit; a
    /// different one (the mismatch ablations) changes the run.
    #[test]
    fn separate_plant_is_the_own_run_when_equal() {
        let base = short_circle();
        let own = base.run(Recording::FullLog).unwrap();
        let same = spec(base.clone(), Some(*base.robot())).run().unwrap();
        assert_eq!(own.metrics, same.metrics);
        assert_eq!(own.log, same.log);

        let with_ff = Ablation::WithFeedforward
            .apply(&base)
            .unwrap()
            .run(Recording::MetricsOnly)
            .unwrap();
        for mismatch in [
            Ablation::FeedforwardAsPrintedPlant,
            Ablation::FeedforwardPaperLagrangianDesign,
        ] {
            let run = spec(mismatch.apply(&base).unwrap(), mismatch.plant_model(&base))
                .run()
                .unwrap();
            assert_ne!(run.metrics.objective, with_ff.metrics.objective);
        }
    }

    /// Every ablation changes exactly what it says on the scenario.
    #[test]
    fn ablations_edit_the_scenario() {
        let base = short_circle();
        let hybrid = |s: &Scenario| match s.controller() {
            ControllerSpec::HybridLqr(h) => *h,
            ControllerSpec::OpenLoop(_) => panic!("not hybrid"),
        };
        // The paper's method: no feed-forward in the scenario files' defaults here either.
        assert!(!hybrid(&base).feedforward);
        assert!(hybrid(&Ablation::WithFeedforward.apply(&base).unwrap()).feedforward);
        assert_eq!(
            Ablation::PaperLagrangianPlant
                .apply(&base)
                .unwrap()
                .robot()
                .variant,
            ModelVariant::PaperLagrangian
        );
        assert_eq!(
            Ablation::AsPrintedPlant
                .apply(&base)
                .unwrap()
                .robot()
                .variant,
            ModelVariant::AsPrinted
        );
        let on_speed = Ablation::StartOnSpeed.apply(&base).unwrap();
        assert_eq!(
            on_speed.initial().q_dot,
            base.trajectory().trajectory().reference(0.0).velocity
        );
        assert_eq!(
            Ablation::StartOnSpeedHalfStep
                .apply(&base)
                .unwrap()
                .simulation()
                .step,
            base.simulation().step / 2.0
        );
        let sampled = Ablation::Sampled10ms.apply(&base).unwrap();
        assert_eq!(sampled.simulation().control_period, Some(SAMPLED_PERIOD));
        assert_eq!(
            hybrid(&sampled).design,
            LqrDesign::Discrete {
                period: SAMPLED_PERIOD
            }
        );
        assert_eq!(
            hybrid(&Ablation::KinematicGainLow.apply(&base).unwrap()).kinematic_gain,
            [2.0; 3]
        );
        assert_eq!(
            hybrid(&Ablation::KinematicGainHigh.apply(&base).unwrap()).kinematic_gain,
            [10.0; 3]
        );
        assert_eq!(
            Ablation::Saturated
                .apply(&base)
                .unwrap()
                .simulation()
                .actuator,
            Some(mecanum_sim::ActuatorLimits::clamp(PAPER_TORQUE_BOUND))
        );
        let Integrator::DormandPrince(ode45) = Ablation::DormandPrinceDefault
            .apply(&base)
            .unwrap()
            .simulation()
            .integrator
        else {
            panic!("not Dormand–Prince");
        };
        assert_eq!(ode45.rel_tol, 1e-3);
        assert_eq!(ode45.max_step, Some(base.simulation().duration / 50.0));
        assert!(matches!(
            Ablation::DormandPrinceTight
                .apply(&base)
                .unwrap()
                .simulation()
                .integrator,
            Integrator::DormandPrince(DormandPrinceSettings { rel_tol: 1e-10, .. })
        ));
        // The design-model mismatch designs on the paper's Lagrangian and simulates ours; the
        // plant mismatch designs on ours and simulates the printed equations.
        let mismatch = Ablation::FeedforwardPaperLagrangianDesign;
        assert_eq!(
            mismatch.apply(&base).unwrap().robot().variant,
            ModelVariant::PaperLagrangian
        );
        assert_eq!(mismatch.plant_model(&base), Some(*base.robot()));
        let printed = Ablation::FeedforwardAsPrintedPlant;
        assert_eq!(printed.apply(&base).unwrap().robot(), base.robot());
        assert_eq!(
            printed.plant_model(&base).map(|p| p.variant),
            Some(ModelVariant::AsPrinted)
        );
        assert_eq!(
            Ablation::Baseline.apply(&base).unwrap().robot(),
            base.robot()
        );
        assert!(Ablation::Baseline.plant_model(&base).is_none());
        // Every ablation is accepted by the scenario (a refused one would be a failed run).
        for ablation in Ablation::ALL {
            assert!(ablation.apply(&base).is_ok(), "{ablation:?}");
        }
        assert!(!Ablation::HeadingFixed.applies_to(Track::Circle));
        assert!(Ablation::HeadingFixed.applies_to(Track::Infinity));
    }

    /// The figure-eight's open choices edit its trajectory and initial state.
    #[test]
    fn figure_eight_choices_edit_heading_and_start() {
        let text = "[robot]\npreset = \"paper\"\n\
                    [trajectory]\nkind = \"infinity\"\n[controller]\nfeedforward = false\n\
                    [simulation]\nduration = 1.0\nsettling_time = 0.5\n";
        let base = Scenario::from_toml_str(text, "eight.toml", Path::new(".")).unwrap();
        let fixed = Ablation::HeadingFixed.apply(&base).unwrap();
        let start = base.trajectory().trajectory().reference(0.0).pose[2];
        for t in [0.0, 1.0, 7.0] {
            assert_eq!(fixed.trajectory().trajectory().reference(t).pose[2], start);
        }
        let origin = Ablation::StartAtOriginHeadingZero.apply(&base).unwrap();
        assert_eq!(origin.initial().q, nalgebra::Vector3::zeros());
    }

    /// The sensitivity points set a, b and m_w exactly, independently.
    #[test]
    fn sensitivity_points_set_a_and_b_separately() {
        let base = short_circle();
        let grid = SensitivityPoint::grid();
        assert_eq!(grid.len(), 18);
        for point in &grid {
            let s = point.apply(&base).unwrap();
            assert_eq!(s.robot().half_length, point.half_length);
            assert_eq!(s.robot().half_width, point.half_width);
            assert_eq!(s.robot().wheel_mass, point.wheel_mass);
        }
        // Two points with the same a + b but different a: only the hub masses tell them apart.
        let same_sum: Vec<_> = grid
            .iter()
            .filter(|p| (p.half_length + p.half_width - 0.35).abs() < 1e-12 && p.wheel_mass > 0.0)
            .collect();
        assert!(same_sum.len() >= 2);
    }

    /// The gain sweep divides R only.
    #[test]
    fn gain_factor_divides_r() {
        let base = short_circle();
        let scaled = with_gain_factor(&base, 10.0).unwrap();
        let (ControllerSpec::HybridLqr(a), ControllerSpec::HybridLqr(b)) =
            (base.controller(), scaled.controller())
        else {
            panic!("not hybrid");
        };
        assert_eq!(a.q, b.q);
        for i in 0..4 {
            assert_eq!(b.r[i], a.r[i] / 10.0);
        }
    }
}
