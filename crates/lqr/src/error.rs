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
    /// A matrix that must be positive definite (the input weight R of the continuous equation)
    /// is not, relative to its diagonal.
    #[error(
        "matrix `{matrix}` is not positive definite: the smallest eigenvalue of `{matrix}` scaled \
         to a unit diagonal (D⁻¹{matrix}D⁻¹, D² = its diagonal) is {min_eigenvalue:e}, not above \
         the tolerance {tolerance:e}"
    )]
    NotPositiveDefinite {
        /// Name of the matrix.
        matrix: &'static str,
        /// The smallest eigenvalue of D⁻¹MD⁻¹, D = diag(√|m_ii|) (1 where m_ii = 0): its sign
        /// is that of M's smallest eigenvalue (Sylvester's law of inertia), its size does not
        /// depend on the units. Accurate to a few m·ε.
        min_eigenvalue: f64,
        /// The smallest accepted pivot of D⁻¹MD⁻¹ ([`crate::tolerance::PD_FACTOR`]·m·ε);
        /// a refused matrix has an eigenvalue at most this.
        tolerance: f64,
    },
    /// The Hamiltonian has eigenvalues on or too close to the imaginary axis: no stabilizing
    /// solution exists (typically (Q, A) has an unobservable mode on the axis), or it cannot be
    /// computed reliably.
    #[error(
        "no stabilizing solution can be computed reliably: the Hamiltonian has an eigenvalue at \
         relative distance {distance:e} from the imaginary axis, below the tolerance {tolerance:e}"
    )]
    EigenvaluesNearImaginaryAxis {
        /// min |Re λ(H)| / ‖H‖_F.
        distance: f64,
        /// Smallest accepted distance.
        tolerance: f64,
    },
    /// The symplectic pencil of the discrete equation has eigenvalues on or too close to the
    /// unit circle. The distance is that of an eigenvalue computed by a backward-stable method
    /// (the QZ iteration of the extended pencil when the refusal comes from it), so it is true
    /// up to the eigenvalue's own sensitivity to perturbations of order ε in the pencil.
    #[error(
        "no stabilizing solution can be computed reliably: the symplectic pencil has an \
         eigenvalue at distance {distance:e} from the unit circle, below the tolerance \
         {tolerance:e}"
    )]
    EigenvaluesNearUnitCircle {
        /// min ||λ| − 1|.
        distance: f64,
        /// Smallest accepted distance.
        tolerance: f64,
    },
    /// (A, B) is not stabilizable: a mode of A with Re λ ≥ 0 (continuous) or |λ| ≥ 1
    /// (discrete) cannot be moved by the input (Popov–Belevitch–Hautus test on the data in
    /// balanced coordinates, with the columns of B scaled to unit norm: neither the units of
    /// the state nor those of the inputs decide it).
    #[error(
        "no stabilizing solution: (A, B) is not stabilizable: the mode λ = {re} {im:+}i of A has \
         σ_min([A − λI, B]) = {sigma:e} relative to ‖[A, B]‖_F (B's columns scaled to unit \
         norm), below the tolerance {tolerance:e}"
    )]
    NotStabilizable {
        /// Real part of the uncontrollable mode λ.
        re: f64,
        /// Imaginary part of λ.
        im: f64,
        /// σ_min([A − λI, B]) / ‖[A, B]‖_F, B with unit columns (A balanced).
        sigma: f64,
        /// [`crate::tolerance::STABILIZABILITY`].
        tolerance: f64,
    },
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
    /// The QZ iteration of the discrete equation's extended pencil returned a generalized
    /// Schur form that does not reproduce the pencil to round-off (faer reports no convergence
    /// flag, so the form is checked).
    #[error(
        "the QZ iteration of the extended pencil is inaccurate: relative backward error \
         {backward_error:e} above {tolerance:e}"
    )]
    GeneralizedSchurInaccurate {
        /// max(‖QSZᴴ − M‖_F/‖M‖_F, ‖QTZᴴ − N‖_F/‖N‖_F), or the largest entry below the
        /// diagonal of S or T relative to its matrix.
        backward_error: f64,
        /// The largest accepted, 1000·(2n)·ε.
        tolerance: f64,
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
