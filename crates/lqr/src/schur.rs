//! Real Schur decomposition of a small dense matrix: UᵀAU = T with U orthogonal and T upper
//! quasi-triangular (1×1 blocks for real eigenvalues, standardized 2×2 blocks for complex
//! pairs).
//!
//! faer 0.24 keeps its Schur code private, so this is our own: a Householder reduction to
//! Hessenberg form followed by the Francis double-shift QR iteration, following LAPACK's
//! `dgehd2` and `dlahqr` (Anderson et al., LAPACK Users' Guide, 3rd ed.), with the same
//! deflation criterion (Ahues & Tisseur) and exceptional shifts. Written for matrices of a few
//! tens of rows, where the unblocked algorithm is the fastest one.

use crate::square::Square;

/// Unit roundoff used by the deflation tests (LAPACK's `dlamch('P')`).
const ULP: f64 = f64::EPSILON;
/// Smallest positive normal number (LAPACK's `dlamch('S')`).
const SAFE_MIN: f64 = f64::MIN_POSITIVE;

/// Why the Schur iteration stopped without converging.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NoConvergence {
    /// Number of QR sweeps spent.
    pub(crate) iterations: usize,
}

/// Reduces `a` (n×n) to upper Hessenberg form in place by Householder reflections, and
/// post-multiplies `u` by the accumulated orthogonal factor (so that, starting from the
/// identity, `uᵀ·a_in·u = a_out`).
pub(crate) fn hessenberg<M: Square>(a: &mut M, u: Option<&mut M>, v: &mut Vec<f64>) {
    let n = a.rows();
    let mut u = u;
    if n < 3 {
        return;
    }
    v.clear();
    v.resize(2 * n, 0.0);
    let (v, w) = v.split_at_mut(n);
    for k in 0..n - 2 {
        // Householder vector for a[k+1.., k].
        let col = a.col(k);
        let alpha = col[k + 1];
        let xnorm2: f64 = col[k + 2..].iter().map(|x| x * x).sum();
        if xnorm2 == 0.0 {
            continue;
        }
        let beta = -sign(norm2(alpha, xnorm2), alpha);
        let tau = (beta - alpha) / beta;
        let inv = 1.0 / (alpha - beta);
        v[k + 1] = 1.0;
        for i in k + 2..n {
            v[i] = col[i] * inv;
        }
        // Column k becomes (…, beta, 0, …, 0).
        let col = a.col_mut(k);
        col[k + 1] = beta;
        col[k + 2..].iter_mut().for_each(|x| *x = 0.0);
        let vk = &v[k + 1..n];
        // Left: a[k+1.., j] -= tau (vᵀ a[k+1.., j]) v, for j > k.
        for j in k + 1..n {
            let c = &mut a.col_mut(j)[k + 1..n];
            let s: f64 = c.iter().zip(vk).map(|(x, y)| x * y).sum::<f64>() * tau;
            c.iter_mut().zip(vk).for_each(|(x, y)| *x -= s * y);
        }
        // Right: m[.., k+1..] -= tau (m v) vᵀ for m = a and u.
        let mut apply_right = |m: &mut M| {
            let rows = m.rows();
            let w = &mut w[..rows];
            w.iter_mut().for_each(|x| *x = 0.0);
            for j in k + 1..n {
                let vj = v[j];
                w.iter_mut().zip(m.col(j)).for_each(|(x, y)| *x += y * vj);
            }
            for j in k + 1..n {
                let f = tau * v[j];
                m.col_mut(j)
                    .iter_mut()
                    .zip(w.iter())
                    .for_each(|(x, y)| *x -= f * y);
            }
        };
        apply_right(a);
        if let Some(u) = u.as_deref_mut() {
            apply_right(u);
        }
    }
}

/// Result of the standardization of a 2×2 block (LAPACK `dlanv2`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Standardized {
    /// The standardized block `[[a, b], [c, d]]`: either upper triangular (c = 0, two real
    /// eigenvalues a and d) or a = d with b·c < 0 (complex pair a ± i√(−bc)).
    pub(crate) a: f64,
    /// Entry (0, 1).
    pub(crate) b: f64,
    /// Entry (1, 0).
    pub(crate) c: f64,
    /// Entry (1, 1).
    pub(crate) d: f64,
    /// Rotation cosine: the block equals `[[cs, −sn], [sn, cs]]`ᵀ · original · `[[cs, −sn], [sn, cs]]`.
    pub(crate) cs: f64,
    /// Rotation sine.
    pub(crate) sn: f64,
}

/// √(x² + y2) without the cost of `hypot` (which dominates a Francis sweep on small matrices);
/// falls back to `hypot` when the plain formula overflows or underflows.
#[inline(always)]
pub(crate) fn norm2(x: f64, y2: f64) -> f64 {
    let r = (x * x + y2).sqrt();
    if r.is_finite() && r > 1e-150 {
        r
    } else {
        x.hypot(y2.sqrt())
    }
}

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

/// Schur factorization of a real 2×2 nonsymmetric matrix in standardized form (`dlanv2`).
pub(crate) fn standardize_2x2(a: f64, b: f64, c: f64, d: f64) -> Standardized {
    const MULTPL: f64 = 4.0;
    let (mut a, mut b, mut c, mut d) = (a, b, c, d);
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        // Swap rows and columns.
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.signum() != c.signum() {
        cs = 1.0;
        sn = 0.0;
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * sign(1.0, b) * sign(1.0, c);
        let scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= MULTPL * ULP {
            // Real eigenvalues: compute a and d.
            z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            let tau = norm2(c, z * z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or nearly equal real eigenvalues: make the diagonal entries equal.
            let sigma = b + c;
            let tau = norm2(sigma, temp * temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            // [aa bb; cc dd] = [a b; c d] [cs −sn; sn cs]
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            // [a b; c d] = [cs sn; −sn cs] [aa bb; cc dd]
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            let temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // Real eigenvalues: reduce to upper triangular form.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = sign(sab * sac, c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    Standardized { a, b, c, d, cs, sn }
}

/// Applies the plane rotation `[[cs, sn], [−sn, cs]]` to rows r1, r2 of `t` over columns `cols`.
#[inline]
pub(crate) fn rotate_rows<M: Square>(
    t: &mut M,
    r1: usize,
    r2: usize,
    cols: std::ops::Range<usize>,
    cs: f64,
    sn: f64,
) {
    for j in cols {
        let x = t.get(r1, j);
        let y = t.get(r2, j);
        t.set(r1, j, cs * x + sn * y);
        t.set(r2, j, cs * y - sn * x);
    }
}

/// Applies the plane rotation to columns c1, c2 of `t` over rows `rows` (right-multiplication
/// by `[[cs, −sn], [sn, cs]]`).
#[inline]
pub(crate) fn rotate_cols<M: Square>(
    t: &mut M,
    c1: usize,
    c2: usize,
    rows: std::ops::Range<usize>,
    cs: f64,
    sn: f64,
) {
    for i in rows {
        let x = t.get(i, c1);
        let y = t.get(i, c2);
        t.set(i, c1, cs * x + sn * y);
        t.set(i, c2, cs * y - sn * x);
    }
}

/// Standardizes the 2×2 diagonal block of `t` at (k, k), applying the rotation to the rest of
/// `t` and to the columns of `u`. Returns true when the block stays a complex pair.
pub(crate) fn standardize_block<M: Square>(t: &mut M, u: Option<&mut M>, k: usize) -> bool {
    let n = t.rows();
    let s = standardize_2x2(
        t.get(k, k),
        t.get(k, k + 1),
        t.get(k + 1, k),
        t.get(k + 1, k + 1),
    );
    t.set(k, k, s.a);
    t.set(k, k + 1, s.b);
    t.set(k + 1, k, s.c);
    t.set(k + 1, k + 1, s.d);
    if k + 2 < n {
        rotate_rows(t, k, k + 1, k + 2..n, s.cs, s.sn);
    }
    rotate_cols(t, k, k + 1, 0..k, s.cs, s.sn);
    if let Some(u) = u {
        let rows = u.rows();
        rotate_cols(u, k, k + 1, 0..rows, s.cs, s.sn);
    }
    s.c != 0.0
}

/// Applies the reflector I − t·`[1, v2, v3]``[1, v2, v3]`ᵀ from the right to three columns, over
/// their first `rows` entries.
#[inline(always)]
fn reflect3(
    (x, y, z): (&mut [f64], &mut [f64], &mut [f64]),
    rows: usize,
    v2: f64,
    v3: f64,
    t1: f64,
    t2: f64,
    t3: f64,
) {
    let (x, y, z) = (&mut x[..rows], &mut y[..rows], &mut z[..rows]);
    for ((a, b), c) in x.iter_mut().zip(y.iter_mut()).zip(z.iter_mut()) {
        let sum = *a + v2 * *b + v3 * *c;
        *a -= sum * t1;
        *b -= sum * t2;
        *c -= sum * t3;
    }
}

/// Two-column version of [`reflect3`].
#[inline(always)]
fn reflect2((x, y): (&mut [f64], &mut [f64]), rows: usize, v2: f64, t1: f64, t2: f64) {
    let (x, y) = (&mut x[..rows], &mut y[..rows]);
    for (a, b) in x.iter_mut().zip(y.iter_mut()) {
        let sum = *a + v2 * *b;
        *a -= sum * t1;
        *b -= sum * t2;
    }
}

/// Francis double-shift QR iteration on an upper Hessenberg matrix `h` (in place), to real
/// Schur form with standardized 2×2 blocks; `u` is post-multiplied by the transformations.
///
/// The sweep count is capped at 30·max(10, n) as in LAPACK; exceeding it is an error, never
/// a hang.
pub(crate) fn hessenberg_to_schur<M: Square>(
    h: &mut M,
    mut u: Option<&mut M>,
) -> Result<usize, NoConvergence> {
    let n = h.rows();
    if n == 0 {
        return Ok(0);
    }
    // Clear below the first subdiagonal.
    for j in 0..n.saturating_sub(2) {
        for i in j + 2..n {
            h.set(i, j, 0.0);
        }
    }
    if n == 1 {
        return Ok(0);
    }
    const DAT1: f64 = 0.75;
    const DAT2: f64 = -0.4375;
    const KEXSH: usize = 10;
    let itmax = 30 * n.max(10);
    let smlnum = SAFE_MIN * (n as f64 / ULP);
    let mut kdefl = 0usize;
    let mut total_sweeps = 0usize;
    let mut i = n - 1;
    // `i` is the last row of the active block; loop until every block has been deflated.
    loop {
        let mut l = 0usize;
        let mut converged = false;
        for _its in 0..=itmax {
            // Look for a single small subdiagonal element.
            let mut k = i;
            while k > l {
                let hkk1 = h.get(k, k - 1).abs();
                if hkk1 <= smlnum {
                    break;
                }
                let mut tst = h.get(k - 1, k - 1).abs() + h.get(k, k).abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += h.get(k - 1, k - 2).abs();
                    }
                    if k + 1 < n {
                        tst += h.get(k + 1, k).abs();
                    }
                }
                if hkk1 <= ULP * tst {
                    // Ahues & Tisseur conservative deflation criterion.
                    let ab = hkk1.max(h.get(k - 1, k).abs());
                    let ba = hkk1.min(h.get(k - 1, k).abs());
                    let diff = (h.get(k - 1, k - 1) - h.get(k, k)).abs();
                    let aa = h.get(k, k).abs().max(diff);
                    let bb = h.get(k, k).abs().min(diff);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ULP * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h.set(l, l - 1, 0.0);
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            kdefl += 1;
            total_sweeps += 1;

            // Shifts.
            let (h11, h12, h21, h22);
            if kdefl.is_multiple_of(2 * KEXSH) {
                let s = h.get(i, i - 1).abs() + h.get(i - 1, i - 2).abs();
                h11 = DAT1 * s + h.get(i, i);
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl.is_multiple_of(KEXSH) {
                let s = h.get(l + 1, l).abs() + h.get(l + 2, l + 1).abs();
                h11 = DAT1 * s + h.get(l, l);
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h.get(i - 1, i - 1);
                h21 = h.get(i, i - 1);
                h12 = h.get(i - 1, i);
                h22 = h.get(i, i);
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                rt1r = 0.0;
                rt1i = 0.0;
                rt2r = 0.0;
                rt2i = 0.0;
            } else {
                let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
                let tr = (h11 + h22) / 2.0;
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    // Real shifts: use the one closer to h22 twice.
                    let r1 = tr + rtdisc;
                    let r2 = tr - rtdisc;
                    let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
                        r1 * s
                    } else {
                        r2 * s
                    };
                    rt1r = r;
                    rt2r = r;
                    rt1i = 0.0;
                    rt2i = 0.0;
                }
            }

            // Look for two consecutive small subdiagonal elements.
            let mut v = [0.0_f64; 3];
            let mut m = i - 2;
            loop {
                let h21s = h.get(m + 1, m);
                let s = (h.get(m, m) - rt2r).abs() + rt2i.abs() + h21s.abs();
                let h21s = h21s / s;
                v[0] = h21s * h.get(m, m + 1) + (h.get(m, m) - rt1r) * ((h.get(m, m) - rt2r) / s)
                    - rt1i * (rt2i / s);
                v[1] = h21s * (h.get(m, m) + h.get(m + 1, m + 1) - rt1r - rt2r);
                v[2] = h21s * h.get(m + 2, m + 1);
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                v[0] /= s;
                v[1] /= s;
                v[2] /= s;
                if m == l {
                    break;
                }
                let h00 = h.get(m, m - 1).abs() * (v[1].abs() + v[2].abs());
                let h01 = v[0].abs()
                    * (h.get(m - 1, m - 1).abs() + h.get(m, m).abs() + h.get(m + 1, m + 1).abs());
                if h00 <= ULP * h01 {
                    break;
                }
                m -= 1;
            }

            // Double-shift QR step.
            for k in m..i {
                let nr = 3.min(i - k + 1);
                if k > m {
                    for (r, vr) in v.iter_mut().enumerate().take(nr) {
                        *vr = h.get(k + r, k - 1);
                    }
                }
                // Householder reflector (dlarfg) mapping v to beta·e1.
                let alpha = v[0];
                let xnorm2 = if nr == 3 {
                    v[1] * v[1] + v[2] * v[2]
                } else {
                    v[1] * v[1]
                };
                let t1;
                if xnorm2 == 0.0 {
                    t1 = 0.0;
                } else {
                    let beta = -sign(norm2(alpha, xnorm2), alpha);
                    t1 = (beta - alpha) / beta;
                    let inv = 1.0 / (alpha - beta);
                    v[1] *= inv;
                    if nr == 3 {
                        v[2] *= inv;
                    }
                    v[0] = beta;
                }
                if k > m {
                    h.set(k, k - 1, v[0]);
                    h.set(k + 1, k - 1, 0.0);
                    if k + 2 <= i {
                        h.set(k + 2, k - 1, 0.0);
                    }
                } else if m > l {
                    // dlahqr: use this instead of H(k,k−1) = −H(k,k−1) to avoid a bug when
                    // v(2) and v(3) underflow.
                    let x = h.get(k, k - 1) * (1.0 - t1);
                    h.set(k, k - 1, x);
                }
                let v2 = v[1];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = v[2];
                    let t3 = t1 * v3;
                    for column in h.columns_mut(k..n) {
                        if let [c0, c1, c2] = &mut column[k..k + 3] {
                            let sum = *c0 + v2 * *c1 + v3 * *c2;
                            *c0 -= sum * t1;
                            *c1 -= sum * t2;
                            *c2 -= sum * t3;
                        }
                    }
                    let rows = (k + 3).min(i) + 1;
                    reflect3(h.cols3_mut(k), rows, v2, v3, t1, t2, t3);
                    if let Some(u) = u.as_deref_mut() {
                        let rows = u.rows();
                        reflect3(u.cols3_mut(k), rows, v2, v3, t1, t2, t3);
                    }
                } else {
                    for column in h.columns_mut(k..n) {
                        if let [c0, c1] = &mut column[k..k + 2] {
                            let sum = *c0 + v2 * *c1;
                            *c0 -= sum * t1;
                            *c1 -= sum * t2;
                        }
                    }
                    reflect2(h.cols2_mut(k), i + 1, v2, t1, t2);
                    if let Some(u) = u.as_deref_mut() {
                        let rows = u.rows();
                        reflect2(u.cols2_mut(k), rows, v2, t1, t2);
                    }
                }
            }
        }
        if !converged {
            return Err(NoConvergence {
                iterations: total_sweeps,
            });
        }
        if l + 1 == i {
            // A 2×2 block: standardize it (real pair → triangular, complex → a = d).
            standardize_block(h, u.as_deref_mut(), i - 1);
        }
        kdefl = 0;
        if l < 2 {
            break;
        }
        i = l - 1;
    }
    Ok(total_sweeps)
}

/// Full real Schur decomposition: on return `a` holds T and `u` holds U with
/// U_inᵀ-free convention U·T·Uᵀ = A (u starts as whatever orthogonal matrix the caller wants to
/// accumulate into, normally the identity).
pub(crate) fn real_schur<M: Square>(
    a: &mut M,
    u: Option<&mut M>,
    scratch: &mut Vec<f64>,
) -> Result<usize, NoConvergence> {
    let mut u = u;
    hessenberg(a, u.as_deref_mut(), scratch);
    hessenberg_to_schur(a, u)
}

/// Eigenvalues (re, im) of a matrix in real Schur form, in diagonal order.
pub(crate) fn schur_eigenvalues<M: Square>(t: &M, out: &mut Vec<(f64, f64)>) {
    out.clear();
    let n = t.rows();
    let mut k = 0;
    while k < n {
        if k + 1 < n && t.get(k + 1, k) != 0.0 {
            let a = t.get(k, k);
            let im = (t.get(k, k + 1).abs().sqrt()) * (t.get(k + 1, k).abs().sqrt());
            out.push((a, im));
            out.push((t.get(k + 1, k + 1), -im));
            k += 2;
        } else {
            out.push((t.get(k, k), 0.0));
            k += 1;
        }
    }
}
