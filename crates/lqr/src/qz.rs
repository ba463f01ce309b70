//! The ordered generalized Schur form of a real pencil M − λN: unitary Q, Z with QᴴMZ = S and
//! QᴴNZ = T upper triangular (complex), the eigenvalues λ_i = s_ii / t_ii with a chosen set of
//! them first, so that the first k columns of Z span the corresponding right deflating
//! subspace.
//!
//! The QZ iteration is faer's (`faer::linalg::gevd`: Hessenberg–triangular reduction and the
//! complex single-shift QZ iteration, after a QR factorization that makes N triangular). faer
//! has no reordering, so it is written here: adjacent diagonal entries are exchanged by one
//! pair of unitary rotations (the 1×1 case of Kågström's direct swapping method), each swap
//! accepted only when the entries it zeroes are at round-off level. In complex arithmetic
//! every block is 1×1, so no generalized Sylvester equation has to be solved; the price is
//! complex arithmetic, which only the discrete solver's extended-pencil route pays.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::evd::ComputeEigenvectors;
use faer::linalg::gevd::GeneralizedSchurParams;
use faer::linalg::gevd::gen_hessenberg::{
    GeneralizedHessenbergParams, generalized_hessenberg, generalized_hessenberg_scratch,
};
use faer::linalg::gevd::qz_cplx::{hessenberg_to_qz, hessenberg_to_qz_scratch};
use faer::{Auto, Mat, Par};
use num_complex::Complex64;

use crate::LqrError;
use crate::dense::Dense;

/// Multiple of ε·‖(S, T)‖_F below which a rotated-away entry counts as zero: the swap then
/// perturbs the pencil by no more than round-off (a rejected swap means two eigenvalues too
/// close to be exchanged).
const SWAP_FACTOR: f64 = 100.0;

/// The generalized Schur form of M − λN with the selected eigenvalues first.
pub(crate) struct OrderedSchur {
    /// Right Schur vectors Z (unitary): its first `selected` columns span the deflating
    /// subspace of the selected eigenvalues.
    pub(crate) z: Mat<Complex64>,
    /// (s_ii, t_ii) in the final order: λ_i = s_ii / t_ii (t_ii = 0 is an infinite eigenvalue).
    pub(crate) eigenvalues: Vec<(Complex64, Complex64)>,
    /// How many eigenvalues were selected (they come first).
    pub(crate) selected: usize,
}

fn complex(d: &Dense) -> Mat<Complex64> {
    Mat::from_fn(d.rows(), d.cols(), |i, j| Complex64::new(d.get(i, j), 0.0))
}

fn fro(m: &Mat<Complex64>) -> f64 {
    let mut s = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s = s.hypot(m[(i, j)].norm());
        }
    }
    s
}

/// The generalized Schur form of the real pencil `m` − λ`n` (both square, same order), then
/// reordered so that the eigenvalues (s, t) for which `select(s, t)` holds come first.
///
/// # Errors
/// [`LqrError::GeneralizedSchurInaccurate`] when the QZ iteration left a nonzero subdiagonal
/// or the form does not reproduce the pencil to round-off (faer reports no convergence flag,
/// so the result is checked), [`LqrError::ReorderingFailed`] when a swap would perturb the pencil by
/// more than round-off.
pub(crate) fn ordered_schur(
    m: &Dense,
    n: &Dense,
    select: impl Fn(Complex64, Complex64) -> bool,
) -> Result<OrderedSchur, LqrError> {
    let size = m.rows();
    let (m0, n0) = (complex(m), complex(n));
    // N = Q₀R: the QZ iteration starts from a triangular N.
    let qr = n0.qr();
    let q0 = qr.compute_Q();
    let mut s = q0.adjoint() * &m0;
    let mut t = Mat::<Complex64>::zeros(size, size);
    let r = qr.R();
    for j in 0..size {
        for i in 0..=j.min(r.nrows().saturating_sub(1)) {
            t[(i, j)] = r[(i, j)];
        }
    }
    // Q of the Hessenberg and QZ steps, applied after Q₀: Q₀·Q is the left Schur basis.
    let mut q = Mat::<Complex64>::identity(size, size);
    let mut z = Mat::<Complex64>::identity(size, size);
    let hessenberg_params = <GeneralizedHessenbergParams as Auto<Complex64>>::auto();
    let schur_params = <GeneralizedSchurParams as Auto<Complex64>>::auto();
    let par = Par::Seq;
    let mut buffer = MemBuffer::new(StackReq::any_of(&[
        generalized_hessenberg_scratch::<Complex64>(size, hessenberg_params),
        hessenberg_to_qz_scratch::<Complex64>(size, par, schur_params),
    ]));
    let stack = MemStack::new(&mut buffer);
    generalized_hessenberg(
        s.as_mut(),
        t.as_mut(),
        Some(q.as_mut()),
        Some(z.as_mut()),
        par,
        stack,
        hessenberg_params,
    );
    let mut alpha = Mat::<Complex64>::zeros(size, 1);
    let mut beta = Mat::<Complex64>::zeros(size, 1);
    hessenberg_to_qz(
        s.as_mut(),
        t.as_mut(),
        Some(q.as_mut()),
        Some(z.as_mut()),
        alpha.col_mut(0),
        beta.col_mut(0),
        ComputeEigenvectors::Yes,
        par,
        schur_params,
        stack,
    );
    let q = &q0 * &q;
    check_form(&m0, &n0, &q, &z, &mut s, &mut t)?;

    let scale = fro(&s).hypot(fro(&t));
    let tolerance = SWAP_FACTOR * size as f64 * f64::EPSILON * scale;
    let mut selected = 0;
    for j in 0..size {
        if select(s[(j, j)], t[(j, j)]) {
            for k in (selected..j).rev() {
                swap(&mut s, &mut t, &mut z, k, tolerance)?;
            }
            selected += 1;
        }
    }
    let eigenvalues = (0..size).map(|i| (s[(i, i)], t[(i, i)])).collect();
    Ok(OrderedSchur {
        z,
        eigenvalues,
        selected,
    })
}

/// Checks that S, T are upper triangular to round-off (and zeroes what is below) and that
/// QᴴMZ = S, QᴴNZ = T to round-off.
fn check_form(
    m: &Mat<Complex64>,
    n: &Mat<Complex64>,
    q: &Mat<Complex64>,
    z: &Mat<Complex64>,
    s: &mut Mat<Complex64>,
    t: &mut Mat<Complex64>,
) -> Result<(), LqrError> {
    let size = m.nrows();
    let tolerance = 1e3 * size.max(1) as f64 * f64::EPSILON;
    let (m_norm, n_norm) = (fro(m), fro(n));
    let mut worst = 0.0_f64;
    for (x, norm) in [(&mut *s, m_norm), (&mut *t, n_norm)] {
        for j in 0..size {
            for i in j + 1..size {
                worst = worst.max(x[(i, j)].norm() / norm);
                x[(i, j)] = Complex64::new(0.0, 0.0);
            }
        }
    }
    let back_m = q * &*s * z.adjoint() - m;
    let back_n = q * &*t * z.adjoint() - n;
    worst = worst.max(fro(&back_m) / m_norm).max(fro(&back_n) / n_norm);
    if !(worst <= tolerance) {
        return Err(LqrError::GeneralizedSchurInaccurate {
            backward_error: worst,
            tolerance,
        });
    }
    Ok(())
}

/// The unitary 2×2 rotation whose first column is x/‖x‖ (x ≠ 0).
fn rotation(x: [Complex64; 2]) -> [[Complex64; 2]; 2] {
    let norm = x[0].norm().hypot(x[1].norm());
    let (a, b) = (x[0] / norm, x[1] / norm);
    [[a, -b.conj()], [b, a.conj()]]
}

/// Exchanges the diagonal entries k and k + 1 of the triangular pair (S, T), updating Z.
///
/// With the 2×2 blocks S₂ = `[[a, b], [0, c]]`, T₂ = `[[d, e], [0, f]]`, the vector
/// x = (fb − ce, cd − fa) satisfies (fS₂ − cT₂)x = 0: it is the right eigenvector of the
/// second eigenvalue c/f. A rotation Z₂ with first column x/‖x‖ makes the first columns of
/// S₂Z₂ and T₂Z₂ parallel; a rotation Q₂ from the left, built from the larger of the two
/// (for accuracy), zeroes both. The zeroed entries must be at round-off level.
fn swap(
    s: &mut Mat<Complex64>,
    t: &mut Mat<Complex64>,
    z: &mut Mat<Complex64>,
    k: usize,
    tolerance: f64,
) -> Result<(), LqrError> {
    let size = s.nrows();
    let (a, b, c) = (s[(k, k)], s[(k, k + 1)], s[(k + 1, k + 1)]);
    let (d, e, f) = (t[(k, k)], t[(k, k + 1)], t[(k + 1, k + 1)]);
    let x = [f * b - c * e, c * d - f * a];
    if !(x[0].norm().hypot(x[1].norm()) > 0.0) {
        return Err(LqrError::ReorderingFailed { position: k });
    }
    let zr = rotation(x);
    let right = |m: &mut Mat<Complex64>, rows: usize| {
        for i in 0..rows {
            let (u, v) = (m[(i, k)], m[(i, k + 1)]);
            m[(i, k)] = u * zr[0][0] + v * zr[1][0];
            m[(i, k + 1)] = u * zr[0][1] + v * zr[1][1];
        }
    };
    right(s, k + 2);
    right(t, k + 2);
    right(z, size);
    let (sc, tc) = ([s[(k, k)], s[(k + 1, k)]], [t[(k, k)], t[(k + 1, k)]]);
    let norm = |w: [Complex64; 2]| w[0].norm().hypot(w[1].norm());
    let w = if norm(sc) >= norm(tc) { sc } else { tc };
    if !(norm(w) > 0.0) {
        return Err(LqrError::ReorderingFailed { position: k });
    }
    let qr = rotation(w);
    let left = |m: &mut Mat<Complex64>| {
        for j in k..size {
            let (u, v) = (m[(k, j)], m[(k + 1, j)]);
            m[(k, j)] = qr[0][0].conj() * u + qr[1][0].conj() * v;
            m[(k + 1, j)] = qr[0][1].conj() * u + qr[1][1].conj() * v;
        }
    };
    left(s);
    left(t);
    if !(s[(k + 1, k)].norm() <= tolerance && t[(k + 1, k)].norm() <= tolerance) {
        return Err(LqrError::ReorderingFailed { position: k });
    }
    s[(k + 1, k)] = Complex64::new(0.0, 0.0);
    t[(k + 1, k)] = Complex64::new(0.0, 0.0);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(n: usize, rng: &mut ChaCha8Rng) -> Dense {
        let mut d = Dense::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                d.set(i, j, rng.random_range(-1.0..1.0));
            }
        }
        d
    }

    /// For random pencils, the selected eigenvalues (|λ| < 1) come first, and the first
    /// columns of Z span a right deflating subspace: M·Z₁ = N·Z₁·Λ for some Λ, checked as
    /// M·Z₁ lying in the span of N·Z₁ through the residual of the least-squares fit
    /// (equivalently, the (2, 1) block of QᴴMZ vanishes, which the swaps keep at round-off).
    #[test]
    fn selected_eigenvalues_come_first_and_span_a_deflating_subspace() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for size in [1, 2, 3, 5, 8, 13] {
            for _ in 0..10 {
                let (m, n) = (random(size, &mut rng), random(size, &mut rng));
                let inside = |s: Complex64, t: Complex64| s.norm() < t.norm();
                let o = ordered_schur(&m, &n, inside).expect("ordered");
                let k = o.selected;
                let count = o.eigenvalues.iter().filter(|&&(s, t)| inside(s, t)).count();
                assert_eq!(count, k);
                assert!(o.eigenvalues[..k].iter().all(|&(s, t)| inside(s, t)));
                // Z unitary.
                let zz = o.z.adjoint() * &o.z - Mat::<Complex64>::identity(size, size);
                assert!(fro(&zz) < 1e-13, "{}", fro(&zz));
                if k == 0 || k == size {
                    continue;
                }
                // The subspace test: with Z₁ = first k columns, [M Z₁, N Z₁] has rank k.
                let z1 = o.z.subcols(0, k).to_owned();
                let mz = complex(&m) * &z1;
                let nz = complex(&n) * &z1;
                let mut both = Mat::<Complex64>::zeros(size, 2 * k);
                for j in 0..k {
                    for i in 0..size {
                        both[(i, j)] = mz[(i, j)];
                        both[(i, k + j)] = nz[(i, j)];
                    }
                }
                let sv = both.singular_values().expect("svd");
                assert!(sv[k] < 1e-12 * sv[0], "size {size}, k {k}: {sv:?}");
            }
        }
    }
}
