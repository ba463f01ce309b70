//! Symplectic balancing of the Riccati data: a diagonal change of state coordinates
//! x = E·x_b, E = diag(e) with powers of two (exact in binary floating point), chosen so that
//! the Hamiltonian `[[A, −G], [−Q, −Aᵀ]]` of the scaled data has rows and columns of comparable
//! size. This is the structure-preserving balancing of Benner (1997), as used by scipy's
//! `solve_continuous_are(balanced=True)`: balance H by D = diag(d) (Parlett–Reinsch), then
//! impose the symplectic form D = diag(E, E⁻¹) with e_i = 2^round((log₂d_i − log₂d_{n+i})/2).
//!
//! In the scaled coordinates A_b = E⁻¹AE, B_b = E⁻¹B, Q_b = EQE, G_b = E⁻¹GE⁻¹, and the
//! solutions are related by P = E⁻¹P_bE⁻¹ (the same for the discrete equation).

use crate::dense::{Dense, with_size};
use crate::validate::Validated;

/// Most balancing sweeps; Parlett–Reinsch converges in a handful.
const MAX_SWEEPS: usize = 100;

/// Largest |t_i| of a balancing factor e_i = 2^{t_i}: 2^510 ≈ 3·10¹⁵³ undoes state scalings of
/// 10^±150 (and a little more), while e_i² stays inside the floating-point range.
const MAX_EXPONENT: i32 = 510;

/// Largest |k| of the weight scaling σ = 4^k: σ up to 2^500 ≈ 10¹⁵⁰ brings Q = 10⁻³⁰⁰·I and
/// R = I to the same size.
const MAX_WEIGHT_EXPONENT: i32 = 250;

/// Storage reused by [`Scaled::fill`].
#[derive(Debug)]
pub(crate) struct BalanceScratch {
    m: Dense,
    log_d: Vec<i32>,
    e: Vec<f64>,
}

impl BalanceScratch {
    pub(crate) fn new() -> Self {
        Self {
            m: Dense::zeros(0, 0),
            log_d: Vec::new(),
            e: Vec::new(),
        }
    }
}

/// Parlett–Reinsch balancing of the nonnegative column-major `size`×`size` matrix `m` (zero
/// diagonal) by powers of two, in place, adding the exponents to `log_d`.
///
/// The row and column sums include the diagonal entry: it is +0 (never set, and 0/f = 0·f = 0),
/// and adding +0 to a sum of nonnegative terms changes no bit, so the sums are those that skip
/// it. Row i is divided by f and column i multiplied by f in two passes rather than entry by
/// entry: they share only the diagonal entry, which stays +0 either way.
#[inline(always)]
pub(crate) fn balance_sweeps(size: usize, m: &mut [f64], log_d: &mut [i32]) {
    let (m, log_d) = (&mut m[..size * size], &mut log_d[..size]);
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for i in 0..size {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..size {
                c += m[j + i * size];
                r += m[i + j * size];
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let (mut f, mut t) = (1.0_f64, 0i32);
            let (mut c2, mut r2) = (c, r);
            while c2 < r2 / 2.0 && t < 2 * MAX_EXPONENT {
                f *= 2.0;
                t += 1;
                c2 *= 2.0;
                r2 /= 2.0;
            }
            while c2 / 2.0 >= r2 && t > -2 * MAX_EXPONENT {
                f /= 2.0;
                t -= 1;
                c2 /= 2.0;
                r2 *= 2.0;
            }
            if c2 + r2 >= 0.95 * s {
                continue;
            }
            changed = true;
            log_d[i] += t;
            // D⁻¹MD: row i divided by f, column i multiplied by f.
            for j in 0..size {
                m[i + j * size] /= f;
            }
            for j in 0..size {
                m[j + i * size] *= f;
            }
        }
        if !changed {
            break;
        }
    }
}

/// The exponents t_i of the symplectic balancing factors e_i = 2^{t_i}, into `t`.
fn symplectic_balance_into(
    a: &Dense,
    g: &Dense,
    q: &Dense,
    scratch: &mut BalanceScratch,
    t: &mut Vec<i32>,
) {
    let n = a.rows();
    t.clear();
    if n == 0 {
        return;
    }
    let size = 2 * n;
    // |H| without its diagonal (the diagonal does not change under diagonal similarity).
    let m = &mut scratch.m;
    m.reshape_for_overwrite(size, size);
    with_size!(n, |n| {
        let (left, right) = m.data_mut()[..size * size].split_at_mut(n * size);
        let a_data = &a.data()[..n * n];
        // Columns j < n: |A| without its diagonal over |Q|.
        for (j, column) in left.chunks_exact_mut(size).enumerate() {
            let (top, bottom) = column.split_at_mut(n);
            for (i, (o, x)) in top.iter_mut().zip(a.col(j)).enumerate() {
                *o = if i == j { 0.0 } else { x.abs() };
            }
            for (o, x) in bottom.iter_mut().zip(q.col(j)) {
                *o = x.abs();
            }
        }
        // Columns n + j: |G| over |Aᵀ| without its diagonal (row j of A).
        for (j, column) in right.chunks_exact_mut(size).enumerate() {
            let (top, bottom) = column.split_at_mut(n);
            for (o, x) in top.iter_mut().zip(g.col(j)) {
                *o = x.abs();
            }
            for (i, o) in bottom.iter_mut().enumerate() {
                *o = if i == j { 0.0 } else { a_data[j + i * n].abs() };
            }
        }
    });
    let log_d = &mut scratch.log_d;
    log_d.clear();
    log_d.resize(size, 0);
    // At n = 4 the sweeps run on the 8×8 matrix with its size a constant.
    with_size!(n, |n| balance_sweeps(2 * n, m.data_mut(), log_d));
    t.clear();
    t.extend((0..n).map(|i| {
        let half = f64::from(log_d[i] - log_d[n + i]) / 2.0;
        half.round()
            .clamp(f64::from(-MAX_EXPONENT), f64::from(MAX_EXPONENT)) as i32
    }));
}

/// The scaled data (A_b, B_b, Q_b, G_b) for exponents `t` (e_i = 2^{t_i}), into
/// `(ab, bb, qb, gb)`.
#[allow(clippy::too_many_arguments)]
fn scale_data_into(
    t: &[i32],
    (a, b, q, g): (&Dense, &Dense, &Dense, &Dense),
    e: &mut Vec<f64>,
    (ab, bb, qb, gb): (&mut Dense, &mut Dense, &mut Dense, &mut Dense),
) {
    let n = a.rows();
    if t.iter().all(|&k| k == 0) {
        // Every e_i is 1, and dividing or multiplying by 1 is exact: the scaled data are copies.
        ab.copy_from(a);
        qb.copy_from(q);
        gb.copy_from(g);
        bb.copy_from(b);
        return;
    }
    e.clear();
    e.extend(t.iter().map(|&k| power_of_two(k)));
    let e = &e[..];
    ab.reshape_for_overwrite(n, n);
    qb.reshape_for_overwrite(n, n);
    gb.reshape_for_overwrite(n, n);
    with_size!(n, |n| {
        let columns = ab
            .columns_mut(0..n)
            .zip(qb.columns_mut(0..n))
            .zip(gb.columns_mut(0..n));
        for (j, ((ab, qb), gb)) in columns.enumerate() {
            let (x, y, z) = (a.col(j), q.col(j), g.col(j));
            for i in 0..n {
                ab[i] = x[i] / e[i] * e[j];
                qb[i] = y[i] * e[i] * e[j];
                gb[i] = z[i] / e[i] / e[j];
            }
        }
    });
    bb.reshape_for_overwrite(n, b.cols());
    for (j, out) in bb.columns_mut(0..b.cols()).enumerate() {
        for (o, (x, e)) in out.iter_mut().zip(b.col(j).iter().zip(e)) {
            *o = x / e;
        }
    }
}

/// 2^k, bit for bit what `2.0_f64.powi(k)` returns (its repeated squaring is exact in the
/// normal range), but built directly: for k in [−1022, 1023] the power of two is its biased
/// exponent k + 1023 in the exponent field; outside that range `powi` itself. (Written with
/// `u64::try_from`: the compiler folds the equivalent `if` on k's range back into a call of
/// `powi`, measured with callgrind.)
pub(crate) fn power_of_two(k: i32) -> f64 {
    match u64::try_from(k + 1023) {
        Ok(biased) if (1..=2046).contains(&biased) => f64::from_bits(biased << 52),
        _ => 2.0_f64.powi(k),
    }
}

/// p_ij·2^{e_ij}, in two exact halves so that 2^{e} itself need not be representable.
/// For e = 0 that is x·1·1 = x exactly, so the multiplications are skipped.
pub(crate) fn times_power_of_two(x: f64, e: i32) -> f64 {
    if e == 0 {
        return x;
    }
    let h = e / 2;
    x * power_of_two(h) * power_of_two(e - h)
}

/// The data of a Riccati equation as the solver works on them: in balanced state coordinates
/// (A_b = E⁻¹AE, B_b = E⁻¹B, Q_b = EQE, see the module doc) and with the weights scaled by a
/// power of four σ, (Q, R) → (σQ_b, σR), chosen so that ‖σQ_b‖_F ≈ ‖G_b‖_F/σ
/// (G = BR⁻¹Bᵀ → G/σ). Both scalings are exact in binary floating point, and the solution of
/// the scaled equation is σ·P_b, so nothing is lost in scaling back; what they buy is that
/// weights of any size (10⁻³⁰⁰ or 10¹⁸⁰) meet the Schur method, the refinement and the
/// intermediate products at size one, neither underflowing nor overflowing. The gain K is
/// invariant under σ: K = K_s·E⁻¹.
#[derive(Debug)]
pub(crate) struct Scaled {
    /// The scaled data (A_b, B_b, σQ_b, σR and its Cholesky factor).
    pub(crate) v: Validated,
    /// G of the scaled data, G_b/σ.
    pub(crate) g: Dense,
    /// Exponents of the state scaling e_i = 2^{t_i}.
    t: Vec<i32>,
    /// σ = 2^{sigma_exponent} (even).
    sigma_exponent: i32,
}

impl Scaled {
    /// Balances the state of `v` (whose G = BR⁻¹Bᵀ is `g`), then scales the weights.
    pub(crate) fn new(v: &Validated, g: &Dense) -> Self {
        let mut s = Self::empty();
        s.fill(v, g, &mut BalanceScratch::new());
        s
    }

    /// The data as they are (no state balancing, σ = 1), for a route that does its own
    /// scaling: only A and B are kept (the closed loop and the stabilizability test read them).
    pub(crate) fn identity(v: &Validated) -> Self {
        let mut s = Self::empty();
        s.v.a.copy_from(&v.a);
        s.v.b.copy_from(&v.b);
        s.t = vec![0; v.a.rows()];
        s
    }

    /// Empty storage for [`fill`](Self::fill).
    pub(crate) fn empty() -> Self {
        Self {
            v: Validated::empty(),
            g: Dense::zeros(0, 0),
            t: Vec::new(),
            sigma_exponent: 0,
        }
    }

    /// [`new`](Self::new) into `self`, reusing its storage and `scratch`.
    pub(crate) fn fill(&mut self, v: &Validated, g: &Dense, scratch: &mut BalanceScratch) {
        symplectic_balance_into(&v.a, g, &v.q, scratch, &mut self.t);
        let Validated {
            a: ab,
            b: bb,
            q: qb,
            r,
            r_chol,
        } = &mut self.v;
        let gb = &mut self.g;
        scale_data_into(
            &self.t,
            (&v.a, &v.b, &v.q, g),
            &mut scratch.e,
            (ab, bb, qb, gb),
        );
        let (q_norm, g_norm) = (qb.norm_fro(), gb.norm_fro());
        // σ² ≈ ‖G_b‖/‖Q_b‖, σ = 4^k: k = round(log₂(‖G_b‖/‖Q_b‖)/4).
        let k = if q_norm > 0.0 && g_norm > 0.0 && q_norm.is_finite() && g_norm.is_finite() {
            let ratio = g_norm.log2() - q_norm.log2();
            (ratio / 4.0).round().clamp(
                f64::from(-MAX_WEIGHT_EXPONENT),
                f64::from(MAX_WEIGHT_EXPONENT),
            ) as i32
        } else {
            0
        };
        r.copy_from(&v.r);
        r_chol.set_scaled(&v.r_chol, power_of_two(k));
        // σ = 1 (k = 0) leaves the data as they are: scaling by 1 is exact.
        if k != 0 {
            let sigma = power_of_two(2 * k);
            qb.scale(sigma);
            gb.scale(1.0 / sigma);
            r.scale(sigma);
        }
        self.sigma_exponent = 2 * k;
    }

    /// σ.
    pub(crate) fn sigma(&self) -> f64 {
        power_of_two(self.sigma_exponent)
    }

    /// The gain in balanced coordinates, K_b = K·E (K is invariant under σ), into `kb`:
    /// A_b − B_bK_b is E⁻¹(A − BK)E, with the same eigenvalues, and balanced.
    pub(crate) fn balanced_gain_into(&self, k: &Dense, kb: &mut Dense) {
        kb.copy_from(k);
        for (column, &t) in kb.columns_mut(0..k.cols()).zip(&self.t) {
            if t != 0 {
                for x in column {
                    *x = times_power_of_two(*x, t);
                }
            }
        }
    }

    /// P = E⁻¹·P_s·E⁻¹/σ in place (exact, barring underflow of the result).
    pub(crate) fn unscale_solution(&self, p: &mut Dense) {
        let n = p.rows();
        with_size!(n, |n| {
            let t = &self.t[..n];
            for (column, &t_j) in p.columns_mut(0..n).zip(t) {
                for (x, &t_i) in column.iter_mut().zip(t) {
                    *x = times_power_of_two(*x, -t_i - t_j - self.sigma_exponent);
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exponent-field construction is `powi` bit for bit over the whole range it is used
    /// in (|k| ≤ 760 for the two halves of `times_power_of_two`) and beyond, including the
    /// ends where `powi` underflows to a subnormal or zero or overflows to infinity.
    #[test]
    fn power_of_two_is_powi_bit_for_bit() {
        for k in -1200..=1200 {
            assert_eq!(
                power_of_two(k).to_bits(),
                2.0_f64.powi(k).to_bits(),
                "2^{k}"
            );
        }
    }

    /// Skipping the multiplications for e = 0 returns what they return: x·1·1 = x, signed
    /// zeros included.
    #[test]
    fn times_power_of_two_by_zero_exponent_is_the_identity() {
        for x in [0.0, -0.0, 1.5, -3.0e-300, 7.0e300, f64::MIN_POSITIVE / 8.0] {
            assert_eq!(
                times_power_of_two(x, 0).to_bits(),
                (x * 2.0_f64.powi(0) * 2.0_f64.powi(0)).to_bits()
            );
        }
    }
}
