//! The checked answer of a Riccati solve, and the residuals used to check it.

use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::dense::{Cholesky, Dense, Lu};

/// A stabilizing solution of the continuous (equation 27) or discrete algebraic Riccati
/// equation, returned only after it has passed every a-posteriori check (residual, stability of
/// A − BK, symmetry of P).
#[derive(Clone, Debug, PartialEq)]
pub struct RiccatiSolution {
    /// The stabilizing solution P (n×n), symmetric (positive semidefinite when Q is).
    pub p: Mat<f64>,
    /// The optimal state-feedback gain K (m×n) of u = −Kx: R⁻¹BᵀP (continuous, equation 26)
    /// or (R + BᵀPB)⁻¹BᵀPA (discrete).
    pub k: Mat<f64>,
    /// The eigenvalues of the closed loop A − BK, sorted by increasing real part, then by
    /// increasing imaginary part (a conjugate pair therefore lists −im before +im).
    ///
    /// For the continuous equation solved without Newton steps, these are the stable
    /// eigenvalues of the Hamiltonian's Schur form, used once a Lyapunov certificate has
    /// proven A − BK stable; they agree with the eigenvalues of A − BK to backward-error
    /// accuracy. Otherwise they are computed from A − BK itself.
    pub closed_loop_eigenvalues: Vec<Complex64>,
    /// The scale-free relative residual of P: the residual matrix relative to the terms of the
    /// equation, ‖AᵀP + PA + Q − PGP‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖Q‖_F + ‖PGP‖_F) for the
    /// continuous equation, see [`crate::care_residual`] and [`crate::dare_residual`]; computed
    /// on the caller's data (not the internally scaled copy).
    pub residual: f64,
    /// How close the spectrum of the Hamiltonian came to the imaginary axis,
    /// min |Re λ(H)| / ‖H‖_F (continuous; H of the balanced data, whose eigenvalues are those
    /// of the original H), or of the symplectic matrix (pencil) to the unit circle,
    /// min ||λ| − 1| (discrete). Small values mean a nearly ill-posed problem; below
    /// [`crate::tolerance::boundary_tolerance`] the solver refuses.
    pub imaginary_axis_distance: f64,
    /// Reciprocal 1-norm condition number of U₁₁, the upper block of the stable invariant
    /// subspace basis; P loses about log₁₀(1 / this) digits.
    pub u11_reciprocal_condition: f64,
    /// The residual bound the answer was checked against.
    pub residual_bound: f64,
    /// Number of QR sweeps the Schur iteration took.
    pub schur_sweeps: usize,
    /// The exact power-of-two scaling β applied to the off-diagonal blocks of the 2n×2n
    /// matrix before the Schur decomposition (balancing the weights of Q and BR⁻¹Bᵀ), so that
    /// P = β·U₂₁U₁₁⁻¹ in the balanced state coordinates. It combines the scaling of (Q, R) by
    /// a power of four σ (the solver works with σQ, σR, whose solution is σP) and the balance
    /// β′ of the blocks of the σ-scaled matrix: β = β′/σ.
    pub scaling: f64,
    /// Newton refinement steps applied after the Schur method (0 when its residual was
    /// already at the backward-stable level).
    pub newton_steps: usize,
}

impl RiccatiSolution {
    /// An empty solution (0×0 matrices, no eigenvalues), storage for a workspace to fill.
    pub(crate) fn empty() -> Self {
        Self {
            p: Mat::new(),
            k: Mat::new(),
            closed_loop_eigenvalues: Vec::new(),
            residual: 0.0,
            imaginary_axis_distance: 0.0,
            u11_reciprocal_condition: 0.0,
            residual_bound: 0.0,
            schur_sweeps: 0,
            scaling: 0.0,
            newton_steps: 0,
        }
    }
}

/// Overwrites `out` with `d`, reallocating only when the shape changes.
pub(crate) fn copy_to_faer(d: &Dense, out: &mut Mat<f64>) {
    if (out.nrows(), out.ncols()) != (d.rows(), d.cols()) {
        *out = Mat::zeros(d.rows(), d.cols());
    }
    for j in 0..d.cols() {
        out.col_as_slice_mut(j).copy_from_slice(d.col(j));
    }
}

/// `numerator / denominator`, with 0/0 = 0: a residual that is exactly zero because every term
/// of the equation is zero (P = 0 for Q = 0 and a stable A) is a perfect answer, not a NaN.
fn scale_free(numerator: f64, denominator: f64) -> f64 {
    if numerator == 0.0 {
        0.0
    } else {
        numerator / denominator
    }
}

/// The residual matrix AᵀP + PA + Q − PGP of the continuous equation and its scale-free
/// relative size ‖AᵀP + PA + Q − PGP‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖Q‖_F + ‖PGP‖_F), G = BR⁻¹Bᵀ:
/// the residual relative to the terms of the equation (see [`crate::care_residual`]).
pub(crate) fn care_residual_matrix(a: &Dense, g: &Dense, q: &Dense, p: &Dense) -> (Dense, f64) {
    let mut scratch = CareResidualScratch::new();
    let relative = care_residual_with(a, g, q, p, &mut scratch);
    (scratch.res, relative)
}

/// Storage for [`care_residual_with`]: AᵀP, PA, GP, PGP and the residual matrix.
#[derive(Debug)]
pub(crate) struct CareResidualScratch {
    ap: Dense,
    pa: Dense,
    gp: Dense,
    pgp: Dense,
    pub(crate) res: Dense,
}

impl CareResidualScratch {
    pub(crate) fn new() -> Self {
        Self {
            ap: Dense::zeros(0, 0),
            pa: Dense::zeros(0, 0),
            gp: Dense::zeros(0, 0),
            pgp: Dense::zeros(0, 0),
            res: Dense::zeros(0, 0),
        }
    }
}

/// [`care_residual_matrix`] with the caller's storage: returns the relative residual and
/// leaves the residual matrix in `scratch.res` (the same operations, in the same order).
pub(crate) fn care_residual_with(
    a: &Dense,
    g: &Dense,
    q: &Dense,
    p: &Dense,
    scratch: &mut CareResidualScratch,
) -> f64 {
    let CareResidualScratch {
        ap,
        pa,
        gp,
        pgp,
        res,
    } = scratch;
    a.tr_mul_into(p, ap);
    p.mul_into(a, pa);
    g.mul_into(p, gp);
    p.mul_into(gp, pgp);
    // One pass for the residual matrix and the sums of squares behind the five norms, in
    // storage order as `Dense::norm_fro` sums them. ((AᵀP + PA) + Q) − PGP is what adding
    // 1·PA, 1·Q and −1·PGP in turn computes: multiplying by ±1 is exact.
    res.reshape_for_overwrite(ap.rows(), ap.cols());
    let mut squares = [0.0_f64; 5];
    let terms = ap
        .data()
        .iter()
        .zip(pa.data())
        .zip(q.data())
        .zip(pgp.data());
    for (r, (((&x, &y), &z), &w)) in res.data_mut().iter_mut().zip(terms) {
        let value = x + y + z - w;
        *r = value;
        for (sum, v) in squares.iter_mut().zip([x, y, z, w, value]) {
            *sum += v * v;
        }
    }
    let [s_ap, s_pa, s_q, s_pgp, s_res] = squares;
    let denom = ap.norm_fro_from_squares(s_ap)
        + pa.norm_fro_from_squares(s_pa)
        + q.norm_fro_from_squares(s_q)
        + pgp.norm_fro_from_squares(s_pgp);
    scale_free(res.norm_fro_from_squares(s_res), denom)
}

/// How much rounding P to working precision alone raises the relative residual of the
/// continuous equation, in units of ε: ‖|A_cl|ᵀ|P| + |P||A_cl|‖_F divided by the same terms as
/// the residual, A_cl = A − GP. A perturbation |δP| ≤ ε|P| (entrywise, as storing P in
/// floating point makes) changes the residual matrix by A_clᵀδP + δPA_cl to first order, which
/// is bounded entrywise by ε(|A_cl|ᵀ|P| + |P||A_cl|). It is of order one for well-conditioned
/// problems and large when P has a large component that the terms do not see (a nearly
/// unstabilizable mode), where no P in floating point reaches a residual of a few ε.
pub(crate) fn care_rounding_amplification(a: &Dense, g: &Dense, q: &Dense, p: &Dense) -> f64 {
    let acl = a.add_scaled(-1.0, &g.mul(p)).abs();
    let pa = p.abs();
    let floor = acl.tr_mul(&pa).add_scaled(1.0, &pa.mul(&acl));
    let denom =
        a.tr_mul(p).norm_fro() + p.mul(a).norm_fro() + q.norm_fro() + p.mul(&g.mul(p)).norm_fro();
    scale_free(floor.norm_fro(), denom)
}

/// The discrete counterpart of [`care_rounding_amplification`]: ‖|A_cl|ᵀ|P||A_cl| + |P|‖_F
/// over the terms of the discrete residual, A_cl = A − BK. None when R + BᵀPB is singular.
pub(crate) fn dare_rounding_amplification(
    a: &Dense,
    b: &Dense,
    q: &Dense,
    r: &Dense,
    p: &Dense,
) -> Option<f64> {
    let (res, _, k) = dare_residual_matrix(a, b, q, r, p)?;
    let _ = res;
    let acl = a.add_scaled(-1.0, &b.mul(&k)).abs();
    let pa = p.abs();
    let floor = acl.tr_mul(&pa.mul(&acl)).add_scaled(1.0, &pa);
    let atpa = a.tr_mul(&p.mul(a));
    let bt_pa = b.tr_mul(&p.mul(a));
    let f = bt_pa.tr_mul(&k);
    let denom = atpa.norm_fro() + p.norm_fro() + f.norm_fro() + q.norm_fro();
    Some(scale_free(floor.norm_fro(), denom))
}

/// The relative residual of the continuous equation, see [`care_residual_matrix`].
pub(crate) fn care_residual_dense(a: &Dense, g: &Dense, q: &Dense, p: &Dense) -> f64 {
    care_residual_matrix(a, g, q, p).1
}

/// The residual matrix AᵀPA − P − F + Q of the discrete equation, F = AᵀPB(R + BᵀPB)⁻¹BᵀPA,
/// its scale-free relative size ‖·‖_F / (‖AᵀPA‖_F + ‖P‖_F + ‖F‖_F + ‖Q‖_F), and the gain
/// K = (R + BᵀPB)⁻¹BᵀPA. None when R + BᵀPB is singular.
pub(crate) fn dare_residual_matrix(
    a: &Dense,
    b: &Dense,
    q: &Dense,
    r: &Dense,
    p: &Dense,
) -> Option<(Dense, f64, Dense)> {
    let pa = p.mul(a);
    let atpa = a.tr_mul(&pa);
    let bt_pa = b.tr_mul(&pa); // BᵀPA, m×n
    let pb = p.mul(b);
    let mut s = r.add_scaled(1.0, &b.tr_mul(&pb));
    s.symmetrize();
    let mut k = bt_pa.clone();
    if !solve_symmetric_in_place(&s, &mut k) {
        return None;
    } // (R + BᵀPB)⁻¹BᵀPA
    let f = bt_pa.tr_mul(&k); // AᵀPB (R + BᵀPB)⁻¹ BᵀPA
    let res = atpa
        .add_scaled(-1.0, p)
        .add_scaled(-1.0, &f)
        .add_scaled(1.0, q);
    let denom = atpa.norm_fro() + p.norm_fro() + f.norm_fro() + q.norm_fro();
    let relative = scale_free(res.norm_fro(), denom);
    Some((res, relative, k))
}

/// Solves S·X = B in place for a symmetric nonsingular S: by Cholesky when S is positive
/// definite (R + BᵀPB always is when Q ⪰ 0 and R ≻ 0), else by LU with partial pivoting (an
/// indefinite Q or R can make R + BᵀPB indefinite yet nonsingular). False when S is singular
/// or the solution is not finite.
pub(crate) fn solve_symmetric_in_place(s: &Dense, b: &mut Dense) -> bool {
    if let Some(chol) = Cholesky::new(s, 0.0) {
        chol.solve_in_place(b);
        return true;
    }
    let Some(lu) = Lu::new(s) else {
        return false;
    };
    lu.solve_in_place(b);
    b.data().iter().all(|x| x.is_finite())
}

/// The relative residual of the discrete equation, see [`dare_residual_matrix`].
pub(crate) fn dare_residual_dense(
    a: &Dense,
    b: &Dense,
    q: &Dense,
    r: &Dense,
    p: &Dense,
) -> Option<f64> {
    dare_residual_matrix(a, b, q, r, p).map(|x| x.1)
}

/// The relative residual of a candidate solution `p` of the continuous algebraic Riccati
/// equation AᵀP + PA + Q − PBR⁻¹BᵀP = 0 (equation 27): the residual relative to the terms of
/// the equation (the normalization of the SLICOT / Benner–Byers literature),
///
/// ‖AᵀP + PA + Q − PGP‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖Q‖_F + ‖PGP‖_F),  G = BR⁻¹Bᵀ,
///
/// taken as 0 when the residual matrix is exactly zero. It is scale-free: scaling Q and R by
/// α (so that P scales by α) or changing state coordinates leaves it at the same size, so a
/// value near ε means P is as good as the data allow whatever the units; there is no absolute
/// floor (no max(1, …)), and a tiny P is judged against its own terms. The Frobenius norms are
/// computed overflow-safely (entries of size 10^±180 are fine). Values of a few n·ε are what a
/// backward-stable computation reaches; the solvers accept up to
/// [`crate::tolerance::residual_bound`].
///
/// # Errors
/// The validation errors of [`crate::solve_care`] (shapes, non-finite entries, Q, R), and a
/// [`crate::LqrError::ShapeMismatch`] for `p`.
pub fn care_residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    p: MatRef<'_, f64>,
) -> Result<f64, crate::LqrError> {
    let v = crate::validate::validate(a, b, q, r)?;
    let n = v.a.rows();
    crate::validate::check_shape(p, "p", n, n)?;
    crate::validate::check_finite(p, "p")?;
    let g = crate::control_weight::gain_matrix(&v);
    Ok(care_residual_dense(&v.a, &g, &v.q, &Dense::from_faer(p)))
}

/// The relative residual of a candidate solution `p` of the discrete algebraic Riccati
/// equation AᵀPA − P − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q = 0, relative to the terms of the equation:
///
/// ‖AᵀPA − P − F + Q‖_F / (‖AᵀPA‖_F + ‖P‖_F + ‖F‖_F + ‖Q‖_F),  F = AᵀPB(R + BᵀPB)⁻¹BᵀPA,
///
/// 0 when the residual matrix is exactly zero; scale-free and overflow-safe like
/// [`crate::care_residual`].
///
/// # Errors
/// The validation errors of [`crate::solve_dare`], a shape error for `p`, and
/// [`crate::LqrError::IllConditioned`] when R + BᵀPB is singular.
pub fn dare_residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    p: MatRef<'_, f64>,
) -> Result<f64, crate::LqrError> {
    let mut v = crate::validate::Validated::empty();
    crate::validate::validate_data_into(&mut v, a, b, q, r)?;
    let n = v.a.rows();
    crate::validate::check_shape(p, "p", n, n)?;
    crate::validate::check_finite(p, "p")?;
    dare_residual_dense(&v.a, &v.b, &v.q, &v.r, &Dense::from_faer(p)).ok_or(
        crate::LqrError::IllConditioned {
            matrix: "r + bᵀpb",
            reciprocal_condition: 0.0,
            tolerance: 0.0,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The one-pass residual is the former sequence of whole-matrix steps (copy AᵀP, add 1·PA,
    /// 1·Q and −1·PGP, then five separate norms) bit for bit, on random data of every size
    /// from 1 to 6 and magnitudes from 10⁻¹⁶⁰ to 10¹⁶⁰ (both branches of the norms).
    #[test]
    fn one_pass_residual_equals_the_stepwise_one_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(27);
        let mut scratch = CareResidualScratch::new();
        for case in 0..600 {
            let n = 1 + case % 6;
            let scale = 10f64.powi(rng.random_range(-160..160));
            let mut draw = |s: f64| {
                Dense::from_faer(
                    Mat::<f64>::from_fn(n, n, |_, _| s * rng.random_range(-1.0..1.0)).as_ref(),
                )
            };
            let (a, g, q, p) = (draw(1.0), draw(1.0 / scale), draw(scale), draw(scale));
            let relative = care_residual_with(&a, &g, &q, &p, &mut scratch);

            let (ap, pa, pgp) = (a.tr_mul(&p), p.mul(&a), p.mul(&g.mul(&p)));
            let mut res = ap.clone();
            res.add_scaled_in_place(1.0, &pa);
            res.add_scaled_in_place(1.0, &q);
            res.add_scaled_in_place(-1.0, &pgp);
            let denom = ap.norm_fro() + pa.norm_fro() + q.norm_fro() + pgp.norm_fro();
            let expected = scale_free(res.norm_fro(), denom);
            assert_eq!(relative.to_bits(), expected.to_bits(), "case {case}");
            assert_eq!(scratch.res, res, "case {case}");
        }
    }
}
