//! Settings of the paper's hybrid controller.

use crate::error::SimError;

/// How the inner-loop LQR gain is designed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case", tag = "kind")
)]
pub enum LqrDesign {
    /// Continuous-time design: K from the algebraic Riccati equation 27, K = R⁻¹ Bᵀ P (eq. 26).
    /// The paper's design; appropriate when the controller is sampled much faster than the
    /// closed-loop dynamics (the default sampling is every 1 ms RK4 step).
    Continuous,
    /// Discrete-time design for a controller sampled every `period` seconds with a zero-order
    /// hold: (A, B) discretized exactly (A_d = e^{A T}, B_d = ∫₀ᵀ e^{A s} ds B), K from the
    /// discrete Riccati equation. `period` should equal the simulation's `control_period`.
    Discrete {
        /// Sample period T, s (finite, > 0).
        period: f64,
    },
}

/// Settings of the paper's hybrid controller: kinematic outer loop, LQR inner loop on the four
/// wheel speeds, optional dynamic-model feed-forward (see `docs/controller.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct HybridLqrSettings {
    /// Diagonal of Q (equation 24): weights of the four wheel speeds φ̇_i (rad/s) in the cost of
    /// equation 23. Finite and ≥ 0 (Q positive semi-definite; with A = 0 a zero entry makes the
    /// design fail, see `docs/controller.md`). The paper's values are equation 35. Only the
    /// ratios Q_i / R_i matter for K: K_ii ≈ √(Q_i / R_i) N m s/rad.
    pub q: [f64; 4],
    /// Diagonal of R (equation 25): weights of the four wheel torques τ_i (N m). Finite and > 0
    /// (R positive definite). The paper's values are equation 36.
    pub r: [f64; 4],
    /// K_p of the outer loop, 1/s, per axis (x, y, θ): q̇_cmd = q̇_d + K_p e. Finite and ≥ 0.
    /// The paper gives no value; the default 5 /s makes pose errors decay with a time constant
    /// of 0.2 s, consistent with the paper's errors settling "after two seconds".
    pub kinematic_gain: [f64; 3],
    /// Whether the dynamic-model feed-forward τ_ff = inverse dynamics(q, q̇, q̈_cmd) is added to
    /// the LQR torques.
    pub feedforward: bool,
    /// Continuous (the paper's) or discrete LQR design.
    pub design: LqrDesign,
}

const Q_NAMES: [&str; 4] = ["q[0]", "q[1]", "q[2]", "q[3]"];
const R_NAMES: [&str; 4] = ["r[0]", "r[1]", "r[2]", "r[3]"];
const KP_NAMES: [&str; 3] = [
    "kinematic_gain[0]",
    "kinematic_gain[1]",
    "kinematic_gain[2]",
];

impl HybridLqrSettings {
    /// The paper's method: its Q and R (equations 35–36), its law U = −KX + V Y_d (equation 28)
    /// without a feed-forward (the paper describes none; ours is an extension, switch it on
    /// with `feedforward: true`), K_p = 5 /s on every axis (the paper gives no value),
    /// continuous design.
    pub fn paper() -> Self {
        Self {
            q: [12.59, 27.35, 18.22, 14.87],
            r: [4.36, 5.88, 7.21, 7.28],
            kinematic_gain: [5.0; 3],
            feedforward: false,
            design: LqrDesign::Continuous,
        }
    }

    /// Checks every field against its documented domain.
    ///
    /// # Errors
    /// [`SimError::InvalidSetting`] naming the first offending entry (`q[2]`, `r[0]`,
    /// `kinematic_gain[1]`, `design.period`).
    pub fn validate(&self) -> Result<(), SimError> {
        for (name, &value) in Q_NAMES.iter().zip(self.q.iter()) {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SimError::InvalidSetting {
                    name,
                    value,
                    expected: "a finite Q entry >= 0 (Q positive semi-definite)",
                });
            }
        }
        for (name, &value) in R_NAMES.iter().zip(self.r.iter()) {
            if !(value.is_finite() && value > 0.0) {
                return Err(SimError::InvalidSetting {
                    name,
                    value,
                    expected: "a finite R entry > 0 (R positive definite)",
                });
            }
        }
        for (name, &value) in KP_NAMES.iter().zip(self.kinematic_gain.iter()) {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SimError::InvalidSetting {
                    name,
                    value,
                    expected: "a finite kinematic gain >= 0 1/s",
                });
            }
        }
        if let LqrDesign::Discrete { period } = self.design
            && !(period.is_finite() && period > 0.0)
        {
            return Err(SimError::InvalidSetting {
                name: "design.period",
                value: period,
                expected: "a finite sample period > 0 s",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected(settings: HybridLqrSettings) -> &'static str {
        match settings.validate() {
            Err(SimError::InvalidSetting { name, .. }) => name,
            other => panic!("expected InvalidSetting, got {other:?}"),
        }
    }

    #[test]
    fn paper_is_valid() {
        assert!(HybridLqrSettings::paper().validate().is_ok());
    }

    #[test]
    fn bad_entries_are_named() {
        let ok = HybridLqrSettings::paper();
        let mut s = ok;
        s.q[2] = -1.0;
        assert_eq!(rejected(s), "q[2]");
        let mut s = ok;
        s.r[0] = 0.0;
        assert_eq!(rejected(s), "r[0]");
        let mut s = ok;
        s.r[3] = f64::NAN;
        assert_eq!(rejected(s), "r[3]");
        let mut s = ok;
        s.kinematic_gain[1] = f64::INFINITY;
        assert_eq!(rejected(s), "kinematic_gain[1]");
        let s = HybridLqrSettings {
            design: LqrDesign::Discrete { period: 0.0 },
            ..ok
        };
        assert_eq!(rejected(s), "design.period");
        // Validation accepts a semi-definite Q (the paper's domain, equation 23); whether a
        // stabilizing design exists for it is decided by the Riccati solver at design time.
        let s = HybridLqrSettings { q: [0.0; 4], ..ok };
        assert!(s.validate().is_ok());
    }
}
