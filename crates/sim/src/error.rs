//! The crate's error type.

/// Everything that can go wrong when designing a controller or running a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A setting (simulation, controller or initial state) is out of its domain.
    #[error("invalid setting `{name}` = {value}: expected {expected}")]
    InvalidSetting {
        /// Name of the setting, as in the Rust field (and the scenario key).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What was expected, in words.
        expected: &'static str,
    },
    /// The LQR design (Riccati equation, steady-state gain, discretization) failed.
    #[cfg(feature = "design")]
    #[error("LQR design failed: {0}")]
    Design(#[from] mecanum_lqr::LqrError),
    /// The robot model rejected its parameters.
    #[error("robot model: {0}")]
    Model(#[from] mecanum_model::ModelError),
    /// The run produced a non-finite value or left the documented bounds
    /// (see [`crate::divergence`]); the run stops at the first such value.
    #[error("simulation diverged at t = {time} s (step {step}): {quantity} = {value}")]
    Diverged {
        /// Simulated time of the offending value, s.
        time: f64,
        /// Index of the log row (integration step count) at which it appeared.
        step: usize,
        /// Name of the quantity, e.g. `x_dot`, `tau_3`, `e_x`, `x_d`.
        quantity: &'static str,
        /// The offending value (may be NaN or infinite).
        value: f64,
    },
    /// The adaptive integrator ([`crate::Integrator::DormandPrince`]) had to reduce its step
    /// below the smallest one it can take at `time` (16 ε |t|, as in `ode45`): the tolerances
    /// cannot be met there (a singularity, or tolerances too tight for f64).
    #[error(
        "step size too small at t = {time} s: {step} s (the integration tolerances cannot be met)"
    )]
    StepSizeTooSmall {
        /// Time at which the step failed, s.
        time: f64,
        /// The step that was too small, s.
        step: f64,
    },
    /// The adaptive integrator attempted `steps` steps (accepted plus rejected), its
    /// `max_steps`, before reaching the end of the run.
    #[error("too many steps: {steps} attempted before t = {time} s (limit `max_steps`)")]
    TooManySteps {
        /// Time reached, s.
        time: f64,
        /// Number of attempted steps.
        steps: usize,
    },
}
