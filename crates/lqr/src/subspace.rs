//! The core of the Schur method shared by both equations: from a 2n×2n matrix whose stable
//! invariant subspace is spanned by `[I; P]`, compute that subspace with a reordered real Schur
//! form and return P = U₂₁U₁₁⁻¹ (Laub 1979).

use crate::LqrError;
use crate::dense::{Dense, Lu};
use crate::reorder::reorder_schur;
use crate::schur::{real_schur, schur_eigenvalues};
use crate::square::{Fixed, Square};
use crate::tolerance::{MIN_RECIPROCAL_CONDITION, boundary_tolerance};

/// Which side of which boundary counts as stable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stability {
    /// Re λ < 0 (continuous time, Hamiltonian matrix).
    LeftHalfPlane,
    /// |λ| < 1 (discrete time, symplectic matrix).
    UnitDisc,
    /// Re μ < 0 for the Cayley transform μ = (λ + 1)/(λ − 1) of a symplectic pencil's
    /// eigenvalues λ: the same selection as |λ| < 1, with the distance reported for λ.
    CayleyOfUnitDisc,
}

impl Stability {
    /// Whether λ = re + i·im is stable.
    #[inline]
    pub(crate) fn is_stable(self, re: f64, im: f64) -> bool {
        match self {
            Self::LeftHalfPlane | Self::CayleyOfUnitDisc => re < 0.0,
            Self::UnitDisc => re * re + im * im < 1.0,
        }
    }
}

/// What the subspace computation produced besides P.
#[derive(Clone, Debug)]
pub(crate) struct Subspace {
    /// P of the (possibly scaled) 2n×2n matrix, symmetrized.
    pub(crate) p: Dense,
    /// Reciprocal 1-norm condition number of U₁₁.
    pub(crate) u11_reciprocal_condition: f64,
    /// QR sweeps of the Schur iteration.
    pub(crate) sweeps: usize,
    /// Distance of the spectrum from the boundary (relative to ‖H‖_F for the imaginary axis,
    /// absolute for the unit circle).
    pub(crate) boundary_distance: f64,
    /// Relative asymmetry of U₂₁U₁₁⁻¹ before it was symmetrized.
    pub(crate) asymmetry: f64,
}

/// A refusal of the subspace step, before it is turned into an [`LqrError`] (the caller first
/// checks stabilizability, which explains most of them).
pub(crate) type SubspaceResult = Result<Subspace, LqrError>;

/// Storage reused by [`stable_subspace_with`]: U, the Schur scratch, the eigenvalues, U₁₁ᵀ,
/// Pᵀ, the LU factors and inverse of U₁₁, and the buffer P is built in.
#[derive(Debug)]
pub(crate) struct SubspaceScratch {
    u: Dense,
    schur: Vec<f64>,
    eigenvalues: Vec<(f64, f64)>,
    u11t: Dense,
    pt: Dense,
    lu: Lu,
    inverse: Dense,
    solve: Vec<f64>,
    /// The buffer [`Subspace::p`] is built in; give it back with [`SubspaceScratch::recycle`].
    p: Dense,
}

impl SubspaceScratch {
    pub(crate) fn new() -> Self {
        Self {
            u: Dense::zeros(0, 0),
            schur: Vec::new(),
            eigenvalues: Vec::new(),
            u11t: Dense::zeros(0, 0),
            pt: Dense::zeros(0, 0),
            lu: Lu::empty(),
            inverse: Dense::zeros(0, 0),
            solve: Vec::new(),
            p: Dense::zeros(0, 0),
        }
    }

    /// The eigenvalues (re, im) of the last Schur form, in its diagonal order before the
    /// reordering.
    pub(crate) fn eigenvalues(&self) -> &[(f64, f64)] {
        &self.eigenvalues
    }

    /// Returns the storage of a [`Subspace::p`] for the next solve.
    pub(crate) fn recycle(&mut self, p: Dense) {
        self.p = p;
    }
}

/// Computes the stable invariant subspace of `h` (2n×2n, used as workspace: its contents
/// afterwards are unspecified) and P = U₂₁U₁₁⁻¹.
pub(crate) fn stable_subspace(h: &mut Dense, n: usize, stability: Stability) -> SubspaceResult {
    stable_subspace_with(h, n, stability, &mut SubspaceScratch::new())
}

/// [`stable_subspace`] with the caller's storage (no allocation once `scratch` has grown to
/// the size of the problem).
///
/// For n ≤ 4 (the paper's size and below) the Schur form and U live in stack arrays of
/// compile-time order ([`Fixed`]); the arithmetic is the same generic code, so the answer is
/// the same bit for bit, but the short loops lose their bounds checks and unroll.
pub(crate) fn stable_subspace_with(
    h: &mut Dense,
    n: usize,
    stability: Stability,
    scratch: &mut SubspaceScratch,
) -> SubspaceResult {
    debug_assert_eq!(h.rows(), 2 * n);
    let problem = Problem {
        n,
        h_norm: h.norm_fro(),
        stability,
    };
    match 2 * n {
        2 => on_fixed::<2>(h, problem, scratch),
        4 => on_fixed::<4>(h, problem, scratch),
        6 => on_fixed::<6>(h, problem, scratch),
        8 => on_fixed::<8>(h, problem, scratch),
        _ => on_dense(h, problem, scratch),
    }
}

/// [`stable_subspace_with`] on `h` itself, with U in `scratch`.
fn on_dense(h: &mut Dense, problem: Problem, scratch: &mut SubspaceScratch) -> SubspaceResult {
    let mut u = std::mem::replace(&mut scratch.u, Dense::zeros(0, 0));
    u.set_identity(2 * problem.n);
    let result = stable_subspace_of(h, &mut u, problem, scratch);
    scratch.u = u;
    result
}

/// [`stable_subspace_with`] on a copy of `h` in a [`Fixed`] of order N = 2n.
fn on_fixed<const N: usize>(
    h: &Dense,
    problem: Problem,
    scratch: &mut SubspaceScratch,
) -> SubspaceResult {
    let mut t = Fixed::<N>::from_dense(h);
    let mut u = Fixed::<N>::identity();
    stable_subspace_of(&mut t, &mut u, problem, scratch)
}

/// What [`stable_subspace_of`] needs besides the matrices: n, ‖H‖_F of the matrix as given
/// and the stable region.
#[derive(Clone, Copy)]
struct Problem {
    n: usize,
    h_norm: f64,
    stability: Stability,
}

/// The body of [`stable_subspace_with`] on either storage: `h` becomes its reordered Schur
/// form and `u` (the identity on entry) its Schur vectors.
fn stable_subspace_of<M: Square>(
    h: &mut M,
    u: &mut M,
    Problem {
        n,
        h_norm,
        stability,
    }: Problem,
    scratch: &mut SubspaceScratch,
) -> SubspaceResult {
    let sweeps = real_schur(h, Some(&mut *u), &mut scratch.schur).map_err(|e| {
        LqrError::SchurDidNotConverge {
            iterations: e.iterations,
        }
    })?;

    let eigenvalues = &mut scratch.eigenvalues;
    schur_eigenvalues(h, eigenvalues);
    let tolerance = boundary_tolerance(n);
    let boundary_distance = match stability {
        Stability::LeftHalfPlane => {
            let scale = if h_norm > 0.0 { h_norm } else { 1.0 };
            eigenvalues
                .iter()
                .map(|&(re, _)| re.abs() / scale)
                .fold(f64::INFINITY, f64::min)
        }
        Stability::CayleyOfUnitDisc => eigenvalues
            .iter()
            .map(|&(re, im)| {
                // λ = (μ + 1)/(μ − 1), |λ| = |μ + 1| / |μ − 1|.
                let modulus = (re + 1.0).hypot(im) / (re - 1.0).hypot(im);
                (modulus - 1.0).abs()
            })
            .fold(f64::INFINITY, f64::min),
        Stability::UnitDisc => eigenvalues
            .iter()
            .map(|&(re, im)| ((re * re + im * im).sqrt() - 1.0).abs())
            .fold(f64::INFINITY, f64::min),
    };
    if !(boundary_distance >= tolerance) {
        return Err(match stability {
            Stability::LeftHalfPlane => LqrError::EigenvaluesNearImaginaryAxis {
                distance: boundary_distance,
                tolerance,
            },
            Stability::UnitDisc | Stability::CayleyOfUnitDisc => {
                LqrError::EigenvaluesNearUnitCircle {
                    distance: boundary_distance,
                    tolerance,
                }
            }
        });
    }

    let stable = reorder_schur(h, u, |re, im| stability.is_stable(re, im)).map_err(|e| {
        LqrError::ReorderingFailed {
            position: e.position,
        }
    })?;
    if stable != n {
        return Err(LqrError::WrongStableCount {
            stable,
            expected: n,
        });
    }

    // P U₁₁ = U₂₁  ⇔  U₁₁ᵀ Pᵀ = U₂₁ᵀ.
    let (u11t, pt) = (&mut scratch.u11t, &mut scratch.pt);
    u11t.reset_zeros(n, n);
    pt.reset_zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            u11t.set(j, i, u.get(i, j));
            pt.set(j, i, u.get(n + i, j));
        }
    }
    // An ill-conditioned U₁₁ (rcond below MIN_RECIPROCAL_CONDITION) is not refused here:
    // its condition depends on the state coordinates as much as on the problem, and Newton
    // refinement recovers the lost digits when the problem itself is well posed. The caller
    // refuses with `IllConditioned` only if the refined answer then fails its checks. An
    // exactly singular (or non-finite) U₁₁ is refused at once.
    let lu = &mut scratch.lu;
    let u11_reciprocal_condition = if lu.factor(u11t) {
        let rcond =
            lu.reciprocal_condition_with(u11t.norm_one(), &mut scratch.inverse, &mut scratch.solve);
        lu.solve_in_place_with(pt, &mut scratch.solve);
        rcond
    } else {
        0.0
    };
    if !(u11_reciprocal_condition > 0.0) {
        return Err(LqrError::IllConditioned {
            matrix: "u11",
            reciprocal_condition: u11_reciprocal_condition,
            tolerance: MIN_RECIPROCAL_CONDITION,
        });
    }
    let mut p = std::mem::replace(&mut scratch.p, Dense::zeros(0, 0));
    pt.transpose_into(&mut p);
    // Judged only after refinement (see `tolerance::solution_symmetry_tolerance`).
    let asymmetry = p.relative_asymmetry();
    p.symmetrize();
    Ok(Subspace {
        p,
        u11_reciprocal_condition,
        sweeps,
        boundary_distance,
        asymmetry,
    })
}

/// The power-of-two β that balances the off-diagonal blocks of a 2n×2n matrix
/// `[[·, −β X], [−Y/β, ·]]` (Hamiltonian or symplectic): β ≈ √(‖Y‖_F / ‖X‖_F), so both blocks
/// get about the same norm; 1 when either block is zero (nothing to balance).
pub(crate) fn off_diagonal_balance(x_norm: f64, y_norm: f64) -> f64 {
    if x_norm > 0.0 && y_norm > 0.0 {
        nearest_power_of_two((y_norm / x_norm).sqrt())
    } else {
        1.0
    }
}

/// The power of two nearest to `x` (> 0): scaling by it is exact in binary floating point.
pub(crate) fn nearest_power_of_two(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    2.0_f64.powi(x.log2().round().clamp(-1000.0, 1000.0) as i32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random Hamiltonian `[[A, −G], [−Q, −Aᵀ]]` with G = BBᵀ and Q = CᵀC + I/10: its
    /// stable subspace exists (almost surely).
    fn hamiltonian(n: usize, rng: &mut ChaCha8Rng) -> Dense {
        let mut draw = |r: usize, c: usize| {
            let mut m = Dense::zeros(r, c);
            for j in 0..c {
                for i in 0..r {
                    m.set(i, j, rng.random_range(-1.0..1.0));
                }
            }
            m
        };
        let (a, b, c) = (draw(n, n), draw(n, n), draw(n, n));
        let g = b.mul(&b.transpose());
        let q = c.tr_mul(&c).add_scaled(0.1, &Dense::identity(n));
        let mut h = Dense::zeros(2 * n, 2 * n);
        for j in 0..n {
            for i in 0..n {
                h.set(i, j, a.get(i, j));
                h.set(i, n + j, -g.get(i, j));
                h.set(n + i, j, -q.get(i, j));
                h.set(n + i, n + j, -a.get(j, i));
            }
        }
        h
    }

    /// The stack path for 2n ≤ 8 gives the bits of the heap path: P, the conditioning, the
    /// sweep count, the boundary distance and the asymmetry (or the same error).
    #[test]
    fn fixed_path_gives_the_bits_of_the_dense_path() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut scratch = SubspaceScratch::new();
        let bits = |m: &Dense| -> Vec<u64> {
            (0..m.cols())
                .flat_map(|j| m.col(j).iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                .collect()
        };
        let mut solved = 0;
        for n in 1..=4 {
            for _ in 0..50 {
                let h = hamiltonian(n, &mut rng);
                let problem = Problem {
                    n,
                    h_norm: h.norm_fro(),
                    stability: Stability::LeftHalfPlane,
                };
                let fixed =
                    stable_subspace_with(&mut h.clone(), n, problem.stability, &mut scratch);
                let dense = on_dense(&mut h.clone(), problem, &mut scratch);
                match (fixed, dense) {
                    (Ok(x), Ok(y)) => {
                        assert_eq!(bits(&x.p), bits(&y.p), "n = {n}");
                        solved += 1;
                        let scalars = |s: &Subspace| {
                            [s.u11_reciprocal_condition, s.boundary_distance, s.asymmetry]
                                .map(f64::to_bits)
                        };
                        assert_eq!(scalars(&x), scalars(&y), "n = {n}");
                        assert_eq!(x.sweeps, y.sweeps, "n = {n}");
                    }
                    (x, y) => assert_eq!(format!("{x:?}"), format!("{y:?}"), "n = {n}"),
                }
            }
        }
        assert!(solved > 190, "{solved} of 200 solved");
    }
}
