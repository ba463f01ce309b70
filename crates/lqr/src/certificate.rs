//! A proof that the continuous closed loop A − BK is stable that costs a few small products
//! and two Cholesky factorizations instead of an eigenvalue computation: a Lyapunov
//! certificate.
//!
//! For any symmetric P ≻ 0, let S = (A − BK)ᵀP + P(A − BK). If −S ≻ 0 too, every eigenvalue
//! λ of A − BK has Re λ < 0: for an eigenvector x, 2·Re λ·x*Px = x*Sx < 0 with x*Px > 0
//! (Lyapunov's theorem). The Riccati solution is such a P whenever it is positive definite
//! and Q + KᵀRK is: then −S = Q + KᵀRK less the equation's residual. When either matrix is
//! only semidefinite (Q singular with unobservable modes, say), the test cannot decide and the
//! caller computes the eigenvalues of A − BK instead; the certificate never accepts what the
//! eigenvalue test would refuse, it only makes the common case cheap.
//!
//! Round-off. Both definiteness tests are Cholesky factorizations of the matrix less a
//! multiple c of the identity: a floating-point Cholesky factorization of fl(W − cI) that
//! runs to completion proves W positive definite when c ≥ γ_{n+1}/(1 − γ_{n+1})·tr W
//! (γ_k = kε/(1 − kε)) plus an underflow term (Rump, "Verification of positive definiteness",
//! BIT 46, 2006). For −S, c also covers the error of forming S in floating point: each entry
//! is a sum of n products plus one addition, so ‖fl(S) − S‖₂ ≤ ‖fl(S) − S‖_F ≤
//! 2γ_{n+1}‖P‖_F‖A − BK‖_F. The margins below are twice these bounds. What is proven stable is
//! the closed loop formed in floating point, fl(A − BK), which differs from the one whose
//! eigenvalues the other test computes by a few ε‖B‖‖K‖ of round-off.

use crate::dense::Dense;
use crate::square::{Fixed, Square};

/// Storage for [`certifies_stability`] above order 4 (up to 4 it works on the stack).
#[derive(Debug)]
pub(crate) struct CertificateScratch {
    closed_loop: Dense,
    p: Dense,
    w: Dense,
}

impl CertificateScratch {
    pub(crate) fn new() -> Self {
        Self {
            closed_loop: Dense::zeros(0, 0),
            p: Dense::zeros(0, 0),
            w: Dense::zeros(0, 0),
        }
    }
}

/// γ_k = kε/(1 − kε), the bound of the relative error of a k-term floating-point sum.
fn gamma(k: usize) -> f64 {
    let ke = k as f64 * f64::EPSILON;
    ke / (1.0 - ke)
}

/// Whether the Lyapunov certificate proves the floating-point closed loop fl(A − BK) stable
/// (all Re λ < 0), with P (its lower triangle, mirrored) as the Lyapunov matrix. False means
/// "not proven", not "unstable".
pub(crate) fn certifies_stability(
    a: &Dense,
    b: &Dense,
    k: &Dense,
    p: &Dense,
    scratch: &mut CertificateScratch,
) -> bool {
    let data = (a, b, k, p);
    match a.rows() {
        1 => certify(data, &mut [Fixed::<1>::identity(); 3]),
        2 => certify(data, &mut [Fixed::<2>::identity(); 3]),
        3 => certify(data, &mut [Fixed::<3>::identity(); 3]),
        4 => certify(data, &mut [Fixed::<4>::identity(); 3]),
        n => {
            let CertificateScratch { closed_loop, p, w } = scratch;
            for m in [&mut *closed_loop, &mut *p, &mut *w] {
                m.reset_zeros(n, n);
            }
            let [c, q, x] = [closed_loop, p, w];
            certify_in(data, c, q, x)
        }
    }
}

/// [`certifies_stability`] in three stack matrices of order N.
fn certify<const N: usize>(data: (&Dense, &Dense, &Dense, &Dense), m: &mut [Fixed<N>; 3]) -> bool {
    let [c, q, x] = m;
    certify_in(data, c, q, x)
}

/// The certificate with `closed_loop`, `lyapunov` and `w` (n×n) as storage.
fn certify_in<M: Square>(
    (a, b, k, p): (&Dense, &Dense, &Dense, &Dense),
    closed_loop: &mut M,
    lyapunov: &mut M,
    w: &mut M,
) -> bool {
    let n = a.rows();
    let inputs = b.cols();
    let (mut closed_norm2, mut p_norm2) = (0.0, 0.0);
    for j in 0..n {
        for i in 0..n {
            let mut x = a.get(i, j);
            for l in 0..inputs {
                x -= b.get(i, l) * k.get(l, j);
            }
            closed_loop.set(i, j, x);
            closed_norm2 += x * x;
            // The Lyapunov matrix must be exactly symmetric: the lower triangle, mirrored.
            let y = p.get(i.max(j), i.min(j));
            lyapunov.set(i, j, y);
            p_norm2 += y * y;
        }
    }
    // −S = −(M + Mᵀ) with M = P(A − BK), exactly symmetric as formed (lower triangle).
    for j in 0..n {
        for i in j..n {
            let (mut mij, mut mji) = (0.0, 0.0);
            for l in 0..n {
                mij += lyapunov.get(i, l) * closed_loop.get(l, j);
                mji += lyapunov.get(j, l) * closed_loop.get(l, i);
            }
            w.set(i, j, -(mij + mji));
        }
    }
    // Finite sums of squares far inside the range: otherwise the test does not decide.
    let range = 1e-280..1e280;
    if !(range.contains(&closed_norm2) && range.contains(&p_norm2)) {
        return false;
    }
    let forming = 4.0 * gamma(n + 1) * (p_norm2 * closed_norm2).sqrt();
    positive_definite(lyapunov, 0.0) && positive_definite(w, forming)
}

/// Whether the symmetric matrix whose lower triangle `m` holds is proven positive definite,
/// after `extra` (≥ 0) is taken off its diagonal on top of the Cholesky margin of the module
/// documentation. `m`'s lower triangle is overwritten by the factorization.
fn positive_definite<M: Square>(m: &mut M, extra: f64) -> bool {
    let n = m.rows();
    let (trace, max_diagonal) = (0..n).fold((0.0, 0.0_f64), |(t, d), i| {
        (t + m.get(i, i), d.max(m.get(i, i)))
    });
    if !(trace > 0.0 && trace.is_finite()) {
        return false;
    }
    // Rump's underflow term, 4n(2(n + 1) + max m_ii)·η with η the smallest subnormal.
    let underflow = 4.0 * n as f64 * (2.0 * (n + 1) as f64 + max_diagonal) * f64::from_bits(1);
    let g = gamma(n + 1);
    let shift = 2.0 * g / (1.0 - g) * trace + extra + underflow;
    // Cholesky factorization of m − shift·I in place (lower triangle), to completion or to
    // the first pivot that is not positive.
    for j in 0..n {
        let mut d = m.get(j, j) - shift;
        for l in 0..j {
            d -= m.get(j, l) * m.get(j, l);
        }
        if !(d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        m.set(j, j, d);
        for i in j + 1..n {
            let mut x = m.get(i, j);
            for l in 0..j {
                x -= m.get(i, l) * m.get(j, l);
            }
            m.set(i, j, x / d);
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn from_rows(rows: &[&[f64]]) -> Dense {
        let mut m = Dense::zeros(rows.len(), rows[0].len());
        for (i, row) in rows.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                m.set(i, j, x);
            }
        }
        m
    }

    /// The double integrator with its LQR gain (Q = I, R = 1: K = [1, √3], P = [[√3, 1],
    /// [1, √3]]) is certified; the same loop with the gain's sign flipped is not (it is
    /// unstable), nor is the stable loop with an indefinite or a singular P (no proof).
    #[test]
    fn certifies_the_double_integrator_and_nothing_unproven() {
        let s3 = 3.0_f64.sqrt();
        let a = from_rows(&[&[0.0, 1.0], &[0.0, 0.0]]);
        let b = from_rows(&[&[0.0], &[1.0]]);
        let k = from_rows(&[&[1.0, s3]]);
        let p = from_rows(&[&[s3, 1.0], &[1.0, s3]]);
        let mut scratch = CertificateScratch::new();
        assert!(certifies_stability(&a, &b, &k, &p, &mut scratch));
        let unstable = from_rows(&[&[-1.0, -s3]]);
        assert!(!certifies_stability(&a, &b, &unstable, &p, &mut scratch));
        let indefinite = from_rows(&[&[1.0, 2.0], &[2.0, 1.0]]);
        assert!(!certifies_stability(&a, &b, &k, &indefinite, &mut scratch));
        let singular = from_rows(&[&[1.0, 1.0], &[1.0, 1.0]]);
        assert!(!certifies_stability(&a, &b, &k, &singular, &mut scratch));
    }

    /// Soundness on random loops: whatever P is tried (the exact Lyapunov solution of a stable
    /// loop, or a random positive definite matrix), a certified loop has all eigenvalues in
    /// the open left half-plane by an independent eigenvalue computation (faer), and the
    /// exact Lyapunov solutions of stable loops are certified (completeness where it is owed).
    #[test]
    fn certified_loops_are_stable_and_stable_loops_with_their_lyapunov_matrix_are_certified() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut scratch = CertificateScratch::new();
        let (mut certified, mut refused_unstable) = (0, 0);
        for case in 0..400 {
            let n = 1 + case % 5;
            let mut draw =
                |r: usize, c: usize| faer::Mat::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0));
            let a = draw(n, n);
            let b = draw(n, n);
            let k = draw(n, n);
            let closed = &a - &b * &k;
            let eig = closed.eigenvalues().expect("eigenvalues");
            let stable = eig.iter().all(|l| l.re < 0.0);
            // P from the Lyapunov equation AcᵀP + PAc = −I when the loop is stable (by the
            // Kronecker form), else a random positive definite matrix.
            let p = if stable {
                let kron = faer::Mat::from_fn(n * n, n * n, |r, c| {
                    let (i, j) = (r % n, r / n);
                    let (k2, l) = (c % n, c / n);
                    let mut v = 0.0;
                    if j == l {
                        v += closed[(k2, i)];
                    }
                    if i == k2 {
                        v += closed[(l, j)];
                    }
                    v
                });
                let rhs =
                    faer::Mat::from_fn(n * n, 1, |r, _| if r % n == r / n { -1.0 } else { 0.0 });
                let x = kron.partial_piv_lu().solve(&rhs);
                faer::Mat::from_fn(n, n, |i, j| 0.5 * (x[(i + j * n, 0)] + x[(j + i * n, 0)]))
            } else {
                let m = draw(n, n);
                m.transpose() * &m + faer::Mat::<f64>::identity(n, n)
            };
            let proven = certifies_stability(
                &Dense::from_faer(a.as_ref()),
                &Dense::from_faer(b.as_ref()),
                &Dense::from_faer(k.as_ref()),
                &Dense::from_faer(p.as_ref()),
                &mut scratch,
            );
            if proven {
                assert!(stable, "case {case}: certified an unstable loop: {eig:?}");
                certified += 1;
            } else if !stable {
                refused_unstable += 1;
            }
            // A well-conditioned stable loop with its own Lyapunov matrix must be certified:
            // −S = I up to round-off, far above the margins.
            let margin = eig.iter().map(|l| -l.re).fold(f64::INFINITY, f64::min);
            if stable && margin > 1e-3 {
                assert!(proven, "case {case}: stable loop not certified: {eig:?}");
            }
        }
        assert!(
            certified > 50 && refused_unstable > 50,
            "{certified} {refused_unstable}"
        );
    }

    /// A stable mode that Q does not see makes P singular: the certificate cannot decide,
    /// and the solver computes the closed loop's eigenvalues instead (A = diag(−1, 0),
    /// B = e₂, Q = diag(0, 1), R = 1: P = diag(0, 1), K = [0, 1], eigenvalues −1 and −1).
    #[test]
    fn a_singular_solution_falls_back_to_the_closed_loop_eigenvalues() {
        let a = faer::mat![[-1.0, 0.0], [0.0, 0.0]];
        let b = faer::mat![[0.0], [1.0]];
        let q = faer::mat![[0.0, 0.0], [0.0, 1.0]];
        let r = faer::mat![[1.0]];
        let sol = crate::solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
            .expect("stabilizable and detectable");
        assert!(!certifies_stability(
            &Dense::from_faer(a.as_ref()),
            &Dense::from_faer(b.as_ref()),
            &Dense::from_faer(sol.k.as_ref()),
            &Dense::from_faer(sol.p.as_ref()),
            &mut CertificateScratch::new(),
        ));
        for l in &sol.closed_loop_eigenvalues {
            assert!(
                (l.re + 1.0).abs() < 1e-12 && l.im == 0.0,
                "{:?}",
                sol.closed_loop_eigenvalues
            );
        }
    }
}
