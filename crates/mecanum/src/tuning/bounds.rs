//! The search box of the tuner: the eight diagonal entries of Q and R, and optionally the
//! kinematic gain K_p as a ninth.

use mecanum_aco::Bounds;

/// Names of the eight decision variables, in the order of the parameter vector
/// x = (Q₁, Q₂, Q₃, Q₄, R₁, R₂, R₃, R₄): the diagonals of Q (equation 24, tuned values in
/// equation 35) and R (equation 25, tuned values in equation 36).
pub const PARAMETER_NAMES: [&str; 8] = ["q1", "q2", "q3", "q4", "r1", "r2", "r3", "r4"];

/// Upper bound of every entry of Q and R: the paper searches each in [0, 30] (section 4).
pub const WEIGHT_UPPER_BOUND: f64 = 30.0;

/// Lower bound of the Q entries: Q only has to be positive semi-definite, so 0 is allowed
/// (the paper's range).
pub const Q_LOWER_BOUND: f64 = 0.0;

/// Lower bound of the R entries, 0.01.
///
/// R must be positive definite for the LQR to exist (R⁻¹ appears in K = R⁻¹BᵀP, equation 27),
/// so the paper's lower end 0 cannot be used. 0.01 is the smallest positive value at the
/// resolution of the paper's grid (its tuned weights, equations 35–36, have two decimals, and
/// the graph ACO discretizes at 0.01): it excludes exactly one level, R = 0, and nothing else.
pub const R_LOWER_BOUND: f64 = 0.01;

/// The paper's search box: Q_i ∈ [0, 30] and R_i ∈ [0.01, 30] (see [`R_LOWER_BOUND`] for why
/// R does not start at 0), in the order of [`PARAMETER_NAMES`].
pub fn paper_bounds() -> Bounds {
    let lower = [[Q_LOWER_BOUND; 4], [R_LOWER_BOUND; 4]].concat();
    let upper = vec![WEIGHT_UPPER_BOUND; 8];
    match Bounds::new(lower, upper) {
        Ok(bounds) => bounds,
        // The constants above satisfy Bounds' rules (finite, lower < upper); a test checks it.
        Err(e) => unreachable!("the paper's bounds are valid: {e}"),
    }
}

/// The parameter vector x = (Q₁..Q₄, R₁..R₄) of the given diagonals.
pub fn join_parameters(q: [f64; 4], r: [f64; 4]) -> [f64; 8] {
    [q[0], q[1], q[2], q[3], r[0], r[1], r[2], r[3]]
}

/// The diagonals (Q, R) of a parameter vector of eight entries, `None` for another length.
pub fn split_parameters(x: &[f64]) -> Option<([f64; 4], [f64; 4])> {
    let x: &[f64; 8] = x.try_into().ok()?;
    Some(([x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]]))
}

/// Name of the optional ninth decision variable, the kinematic gain K_p (`--tune-kinematic-gain`).
pub const KINEMATIC_GAIN_NAME: &str = "kp";

/// Names of the nine decision variables when K_p is tuned: [`PARAMETER_NAMES`], then
/// [`KINEMATIC_GAIN_NAME`].
pub const PARAMETER_NAMES_WITH_KINEMATIC_GAIN: [&str; 9] = [
    "q1",
    "q2",
    "q3",
    "q4",
    "r1",
    "r2",
    "r3",
    "r4",
    KINEMATIC_GAIN_NAME,
];

/// Lower bound of the tuned kinematic gain K_p, 1/s: a 2 s time constant of the outer
/// (kinematic) loop, as slow as the start-up transient the paper reports settled "after two
/// seconds"; slower gains only track worse.
pub const KINEMATIC_GAIN_LOWER_BOUND: f64 = 0.5;

/// Upper bound of the tuned kinematic gain K_p, 1/s: a 50 ms time constant of the outer loop,
/// still 50 integration steps of the paper's 1 ms step, and 4 times the default 5 1/s (the
/// paper's value and every fixture's).
pub const KINEMATIC_GAIN_UPPER_BOUND: f64 = 20.0;

/// The search box with or without K_p: [`paper_bounds`] (eight entries) when
/// `tune_kinematic_gain` is false, otherwise the same eight entries followed by
/// K_p ∈ [[`KINEMATIC_GAIN_LOWER_BOUND`], [`KINEMATIC_GAIN_UPPER_BOUND`]].
pub fn search_bounds(tune_kinematic_gain: bool) -> Bounds {
    if !tune_kinematic_gain {
        return paper_bounds();
    }
    let lower = [
        [Q_LOWER_BOUND; 4].as_slice(),
        &[R_LOWER_BOUND; 4],
        &[KINEMATIC_GAIN_LOWER_BOUND],
    ]
    .concat();
    let upper = [
        [WEIGHT_UPPER_BOUND; 8].as_slice(),
        &[KINEMATIC_GAIN_UPPER_BOUND],
    ]
    .concat();
    match Bounds::new(lower, upper) {
        Ok(bounds) => bounds,
        // As for paper_bounds: valid constants, checked by a test.
        Err(e) => unreachable!("the bounds with K_p are valid: {e}"),
    }
}

/// The names of the decision variables of [`search_bounds`], in order.
pub fn parameter_names(tune_kinematic_gain: bool) -> &'static [&'static str] {
    if tune_kinematic_gain {
        &PARAMETER_NAMES_WITH_KINEMATIC_GAIN
    } else {
        &PARAMETER_NAMES
    }
}

/// A candidate of the search: the diagonals of Q and R and, when it is tuned, the kinematic
/// gain K_p (the same for the three axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The diagonal of Q.
    pub q: [f64; 4],
    /// The diagonal of R.
    pub r: [f64; 4],
    /// K_p, 1/s, for x, y and θ; `None` keeps each scenario's own `controller.kinematic_gain`.
    pub kinematic_gain: Option<f64>,
}

impl Candidate {
    /// The candidate of a parameter vector: eight entries (Q, R) when `tune_kinematic_gain` is
    /// false, nine (Q, R, K_p) when it is true; `None` for another length.
    pub fn from_parameters(x: &[f64], tune_kinematic_gain: bool) -> Option<Self> {
        let (weights, kinematic_gain) = if tune_kinematic_gain {
            let (kp, weights) = x.split_last()?;
            (weights, Some(*kp))
        } else {
            (x, None)
        };
        let (q, r) = split_parameters(weights)?;
        Some(Self {
            q,
            r,
            kinematic_gain,
        })
    }

    /// The parameter vector of the candidate, in the order of [`parameter_names`].
    pub fn parameters(&self) -> Vec<f64> {
        let mut x = join_parameters(self.q, self.r).to_vec();
        x.extend(self.kinematic_gain);
        x
    }
}
