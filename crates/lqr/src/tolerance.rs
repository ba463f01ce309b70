//! The tolerances behind every refusal, in one place, each with the reason for its value.
//! ε is `f64::EPSILON` (2.2·10⁻¹⁶).

const EPS: f64 = f64::EPSILON;

/// Largest accepted |m_ij − m_ji| for Q and R, relative to the largest |entry|: 100 ε.
/// Exactly symmetric input passes; a product CᵀC formed in floating point differs from its
/// transpose by a few ε at most. The matrix is then replaced by its symmetric part.
pub const INPUT_SYMMETRY: f64 = 100.0 * EPS;

/// Where R⁻¹ is needed (the continuous equation, the discrete one's symplectic-matrix routes),
/// R must be numerically positive definite relative to its diagonal: each Cholesky pivot d_j
/// must exceed `PD_FACTOR · m · ε · r_jj`, i.e. the matrix scaled to a unit diagonal,
/// D⁻¹RD⁻¹, must be positive definite by that margin. Scaling by the diagonal makes the test
/// independent of the units of the inputs (R = diag(1, 10¹⁶) passes); below the margin R⁻¹
/// amplifies round-off without bound. The discrete equation accepts any symmetric R through its
/// extended pencil.
pub const PD_FACTOR: f64 = 10.0;

/// Smallest accepted min |Re λ(H)| / ‖H‖_F (continuous) and min ||λ| − 1| (discrete), as a
/// multiple of 2n·ε: eigenvalues that close to the boundary cannot be classified as stable or
/// unstable from a backward-stable eigenvalue computation.
pub const BOUNDARY_FACTOR: f64 = 100.0;

/// Smallest accepted reciprocal condition number of U₁₁, of M − N in the Cayley route of the
/// discrete solver, and of the matrices inverted for the steady-state gain V:
/// P = U₂₁U₁₁⁻¹ loses about log₁₀(1/rcond) digits, so 10⁻¹² still leaves about four.
pub const MIN_RECIPROCAL_CONDITION: f64 = 1e-12;

/// Former fixed bound on the relative asymmetry of P = U₂₁U₁₁⁻¹ before symmetrization.
/// A fixed bound refused well-posed problems whose U₁₁ is merely moderately conditioned
/// (asymmetry 1.01·10⁻⁴ with cond(P) = 79), so the solvers no longer use it: the asymmetry
/// is compared with [`solution_symmetry_tolerance`], and only after Newton refinement has
/// failed to bring the residual within [`residual_bound`].
#[deprecated(note = "the asymmetry tolerance now follows the conditioning of U₁₁: \
                     see `solution_symmetry_tolerance`")]
pub const SOLUTION_SYMMETRY: f64 = 1e-4;

/// Multiple of n·ε/rcond(U₁₁) for the asymmetry that the conditioning of U₁₁ explains.
/// P = U₂₁U₁₁⁻¹ is computed from a basis U accurate to a few n·ε (backward-stable Schur form
/// and reordering); solving with U₁₁ amplifies that by up to 1/rcond(U₁₁), and exact symmetry
/// is lost by as much. The factor 1000 covers the growth constants of the LU solve and, in the
/// discrete solver, the condition of A (whose inverse the symplectic matrix contains).
pub const SYMMETRY_FACTOR: f64 = 1e3;

/// The relative asymmetry max|p_ij − p_ji| / max|p_ij| of P = U₂₁U₁₁⁻¹ (before it is
/// symmetrized) that round-off explains: `SYMMETRY_FACTOR · n · ε / rcond(U₁₁)`.
///
/// Not a refusal threshold on its own: P is symmetrized and refined by Newton steps whatever
/// its asymmetry, and a symmetric P with a small residual and a stable A − BK is the
/// stabilizing solution. Only when the refined residual is still above [`residual_bound`] does
/// the asymmetry decide the reason given: above this tolerance the refusal is
/// [`crate::LqrError::SolutionNotSymmetric`] (the computed subspace was not Lagrangian, so the
/// eigenvalue selection itself is in doubt), below it [`crate::LqrError::ResidualTooLarge`].
pub fn solution_symmetry_tolerance(n: usize, u11_reciprocal_condition: f64) -> f64 {
    SYMMETRY_FACTOR * (n.max(1) as f64) * EPS / u11_reciprocal_condition
}

/// Acceptance bound of the scale-free relative residual (see [`crate::care_residual`]), as a
/// multiple of n·ε. The residual relative to the terms of the equation is a backward error:
/// an answer at the bound solves an equation whose terms are perturbed by that relative
/// amount. The Schur method is backward stable and the Newton refinement that follows it
/// brings the residual of any well-posed problem it can handle to a few n·ε, whatever the
/// size of the weights or the units of the state; five orders of magnitude above that level
/// is refused. The bound deliberately does not grow with the measured conditioning
/// (rcond(U₁₁), reported with the answer): conditioning turns a small backward error into a
/// larger forward error, but it never makes a large backward error acceptable.
pub const RESIDUAL_FACTOR: f64 = 1e5;

/// The relative residual bound for state dimension n, for a problem whose residual is not
/// amplified by the rounding of P (see [`residual_bound_measured`]).
pub fn residual_bound(n: usize) -> f64 {
    RESIDUAL_FACTOR * (n.max(1) as f64) * EPS
}

/// Largest accepted amplification in [`residual_bound_measured`]: the bound never exceeds
/// 10³ · [`residual_bound`] (about 2·10⁻⁸·n), so that a loose bound cannot pass a wrong answer.
pub const MAX_AMPLIFICATION: f64 = 1e3;

/// The residual bound actually applied: [`residual_bound`]`(n)` times the measured rounding
/// amplification γ of the computed P (capped at [`MAX_AMPLIFICATION`], at least 1).
///
/// γ = ‖|A_cl|ᵀ|P| + |P||A_cl|‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖Q‖_F + ‖PGP‖_F) for the continuous
/// equation (‖|A_cl|ᵀ|P||A_cl| + |P|‖_F over the discrete terms for the discrete one) is the
/// factor by which merely storing the exact P in floating point (|δP| ≤ ε|P|) can raise the
/// scale-free residual above ε. It is about 1 on well-conditioned problems and large when P
/// has a large component the terms do not see (a nearly unstabilizable mode): there even the
/// exact solution rounded to double has a residual of γ·ε, and refusing it would be a false
/// refusal. This is the conditioning measured on the answer itself, not a fixed constant.
pub fn residual_bound_measured(n: usize, amplification: f64) -> f64 {
    let gamma = if amplification.is_nan() {
        1.0
    } else {
        amplification.clamp(1.0, MAX_AMPLIFICATION)
    };
    residual_bound(n) * gamma
}

/// The boundary (imaginary axis / unit circle) tolerance for state dimension n.
pub fn boundary_tolerance(n: usize) -> f64 {
    BOUNDARY_FACTOR * (2 * n.max(1)) as f64 * EPS
}

/// Relative PBH rank tolerance: a mode λ is uncontrollable when σ_min(`[A − λI, B]`) is below
/// this times ‖`[A, B]`‖_F. Used only to explain a failure, never to accept an answer.
pub const STABILIZABILITY: f64 = 1e-10;
