//! The error type of the crate: every refusal names the matrix and the quantity at fault.

/// Why a Riccati solve (or a related computation) was refused.
///
/// The solvers never return a matrix they have not checked: each variant below is either a
/// defect of the input or a failed a-posteriori check of the answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// A matrix has the wrong number of rows or columns.
    #[error("matrix `{matrix}` is {}×{}, expected {}×{}", found.0, found.1, expected.0, expected.1)]
    ShapeMismatch {
        /// Name of the matrix (`a`, `b`, `q`, `r`, `c`, `k`).
        matrix: &'static str,
        /// Expected (rows, columns).
        expected: (usize, usize),
        /// Actual (rows, columns).
        found: (usize, usize),
    },
    /// A matrix has no rows or no columns (the state dimension n and the input dimension m must
    /// be at least 1).
    #[error("matrix `{matrix}` is empty ({}×{})", found.0, found.1)]
    Empty {
        /// Name of the matrix.
        matrix: &'static str,
        /// Actual (rows, columns).
        found: (usize, usize),
    },
    /// A matrix entry is NaN or infinite.
    #[error("matrix `{matrix}` has a non-finite entry {value} at row {row}, column {col}")]
    NonFinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// Row index (0-based).
        row: usize,
        /// Column index (0-based).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// A matrix that must be symmetric is not, beyond a relative tolerance.
    #[error(
        "matrix `{matrix}` is not symmetric: entries ({row}, {col}) and ({col}, {row}) differ by \
         {difference:e}, more than the tolerance {tolerance:e} (relative to its largest entry)"
    )]
    NotSymmetric {
        /// Name of the matrix.
        matrix: &'static str,
        /// Row of the worst pair.
        row: usize,
        /// Column of the worst pair.
        col: usize,
        /// |m_ij − m_ji|.
        difference: f64,
        /// Largest accepted difference (a multiple of ε times the largest |entry|).
        tolerance: f64,
    },
    /// A matrix that must be positive semidefinite (the state weight Q) has a negative
    /// eigenvalue beyond round-off.
    #[error(
        "matrix `{matrix}` is not positive semidefinite: smallest eigenvalue {min_eigenvalue:e}"
    )]
    NotPositiveSemidefinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A matrix that must be positive definite (the input weight R, or R + BᵀPB) is not.
    #[error("matrix `{matrix}` is not positive definite: smallest eigenvalue {min_eigenvalue:e}")]
    NotPositiveDefinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The Hamiltonian has eigenvalues on or too close to the imaginary axis: no stabilizing
    /// solution exists (typically (Q, A) has an unobservable mode on the axis), or it cannot be
    /// computed reliably.
    #[error(
        "no stabilizing solution: the Hamiltonian has an eigenvalue at relative distance \
         {distance:e} from the imaginary axis (tolerance {tolerance:e})"
    )]
    EigenvaluesNearImaginaryAxis {
        /// min |Re λ(H)| / ‖H‖_F.
        distance: f64,
        /// Smallest accepted distance.
        tolerance: f64,
    },
    /// The symplectic matrix of the discrete equation has eigenvalues on or too close to the
    /// unit circle.
    #[error(
        "no stabilizing solution: the symplectic matrix has an eigenvalue at distance \
         {distance:e} from the unit circle (tolerance {tolerance:e})"
    )]
    EigenvaluesNearUnitCircle {
        /// min ||λ| − 1|.
        distance: f64,
        /// Smallest accepted distance.
        tolerance: f64,
    },
    /// (A, B) is not stabilizable: a mode of A with Re λ ≥ 0 (continuous) or |λ| ≥ 1
    /// (discrete) cannot be moved by the input (Popov–Belevitch–Hautus test).
    #[error("no stabilizing solution: (A, B) is not stabilizable")]
    NotStabilizable,
    /// A matrix that must be inverted is singular or too ill-conditioned for the answer to be
    /// trusted (U₁₁ of the Schur method, A for the discrete equation, C(A − BK)⁻¹B for V).
    #[error(
        "matrix `{matrix}` is ill-conditioned: reciprocal condition number {reciprocal_condition:e} \
         below {tolerance:e}"
    )]
    IllConditioned {
        /// Name of the matrix.
        matrix: &'static str,
        /// 1 / (‖M‖₁‖M⁻¹‖₁), 0 for an exactly singular matrix.
        reciprocal_condition: f64,
        /// Smallest accepted reciprocal condition number.
        tolerance: f64,
    },
    /// The QR iteration did not converge within its sweep cap.
    #[error("the Schur iteration did not converge after {iterations} QR sweeps")]
    SchurDidNotConverge {
        /// Sweeps spent.
        iterations: usize,
    },
    /// Reordering the Schur form failed: a stable and an unstable eigenvalue are too close to be
    /// separated.
    #[error(
        "reordering the Schur form failed at row {position}: eigenvalues too close to separate"
    )]
    ReorderingFailed {
        /// Row of the rejected block swap.
        position: usize,
    },
    /// The Hamiltonian (or symplectic) spectrum does not split into n stable and n unstable
    /// eigenvalues.
    #[error("no stabilizing solution: {stable} stable eigenvalues found, expected {expected}")]
    WrongStableCount {
        /// Number of stable eigenvalues found.
        stable: usize,
        /// The state dimension n.
        expected: usize,
    },
    /// The computed closed loop A − BK is not stable.
    #[error(
        "the computed closed loop A − BK is not stable (largest real part / modulus {worst:e})"
    )]
    ClosedLoopUnstable {
        /// Largest real part (continuous) or largest modulus (discrete) of λ(A − BK).
        worst: f64,
    },
    /// The computed P = U₂₁U₁₁⁻¹ was more asymmetric, before symmetrization, than the
    /// conditioning of U₁₁ explains, and Newton refinement of its symmetric part could not
    /// bring the residual within the acceptance bound (an asymmetry alone is never refused).
    #[error(
        "the computed P is not symmetric: relative asymmetry {asymmetry:e} above {tolerance:e}, \
         and refinement did not bring its residual within the bound"
    )]
    SolutionNotSymmetric {
        /// max |p_ij − p_ji| / max |p_ij|.
        asymmetry: f64,
        /// The asymmetry explained by round-off,
        /// [`crate::tolerance::solution_symmetry_tolerance`].
        tolerance: f64,
    },
    /// The relative residual of the computed P is above the acceptance bound.
    #[error("the relative residual {residual:e} of the computed P is above the bound {bound:e}")]
    ResidualTooLarge {
        /// Relative residual (see [`crate::care_residual`] / [`crate::dare_residual`]).
        residual: f64,
        /// Acceptance bound.
        bound: f64,
    },
    /// A sample period that is not a positive finite number.
    #[error("sample period {dt} must be positive and finite")]
    InvalidSamplePeriod {
        /// The given period, s.
        dt: f64,
    },
}
