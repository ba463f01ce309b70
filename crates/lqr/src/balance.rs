//! Symplectic balancing of the Riccati data: a diagonal change of state coordinates
//! x = E·x_b, E = diag(e) with powers of two (exact in binary floating point), chosen so that
//! the Hamiltonian `[[A, −G], [−Q, −Aᵀ]]` of the scaled data has rows and columns of comparable
//! size. This is the structure-preserving balancing of Benner (1997), as used by scipy's
//! `solve_continuous_are(balanced=True)`: balance H by D = diag(d) (Parlett–Reinsch), then
//! impose the symplectic form D = diag(E, E⁻¹) with e_i = 2^round((log₂d_i − log₂d_{n+i})/2).
//!
//! In the scaled coordinates A_b = E⁻¹AE, B_b = E⁻¹B, Q_b = EQE, G_b = E⁻¹GE⁻¹, and the
//! solutions are related by P = E⁻¹P_bE⁻¹ (the same for the discrete equation).

use crate::dense::Dense;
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

/// The exponents t_i of the symplectic balancing factors e_i = 2^{t_i}, into `t`.
fn symplectic_balance_into(
    a: &Dense,
    g: &Dense,
    q: &Dense,
    scratch: &mut BalanceScratch,
    t: &mut Vec<i32>,
) {
    let n = a.rows();
    let size = 2 * n;
    // |H| without its diagonal (the diagonal does not change under diagonal similarity).
    let m = &mut scratch.m;
    m.reset_zeros(size, size);
    for j in 0..n {
        for i in 0..n {
            if i != j {
                m.set(i, j, a.get(i, j).abs());
                m.set(n + i, n + j, a.get(j, i).abs());
            }
            m.set(i, n + j, g.get(i, j).abs());
            m.set(n + i, j, q.get(i, j).abs());
        }
    }
    let log_d = &mut scratch.log_d;
    log_d.clear();
    log_d.resize(size, 0);
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for i in 0..size {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..size {
                if j != i {
                    c += m.get(j, i);
                    r += m.get(i, j);
                }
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
                *m.at(i, j) /= f;
                *m.at(j, i) *= f;
            }
        }
        if !changed {
            break;
        }
    }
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
    e.clear();
    e.extend(t.iter().map(|&k| 2.0_f64.powi(k)));
    ab.copy_from(a);
    qb.copy_from(q);
    gb.copy_from(g);
    for j in 0..n {
        for i in 0..n {
            ab.set(i, j, a.get(i, j) / e[i] * e[j]);
            qb.set(i, j, q.get(i, j) * e[i] * e[j]);
            gb.set(i, j, g.get(i, j) / e[i] / e[j]);
        }
    }
    bb.copy_from(b);
    for j in 0..b.cols() {
        for i in 0..n {
            bb.set(i, j, b.get(i, j) / e[i]);
        }
    }
}

/// p_ij·2^{e_ij}, in two exact halves so that 2^{e} itself need not be representable.
fn times_power_of_two(x: f64, e: i32) -> f64 {
    let h = e / 2;
    x * 2.0_f64.powi(h) * 2.0_f64.powi(e - h)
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
        let sigma = 2.0_f64.powi(2 * k);
        qb.scale(sigma);
        gb.scale(1.0 / sigma);
        r.copy_from(&v.r);
        r.scale(sigma);
        r_chol.set_scaled(&v.r_chol, 2.0_f64.powi(k));
        self.sigma_exponent = 2 * k;
    }

    /// σ.
    pub(crate) fn sigma(&self) -> f64 {
        2.0_f64.powi(self.sigma_exponent)
    }

    /// The gain in balanced coordinates, K_b = K·E (K is invariant under σ): A_b − B_bK_b is
    /// E⁻¹(A − BK)E, with the same eigenvalues, and balanced.
    pub(crate) fn balanced_gain(&self, k: &Dense) -> Dense {
        let mut kb = Dense::zeros(0, 0);
        self.balanced_gain_into(k, &mut kb);
        kb
    }

    /// [`balanced_gain`](Self::balanced_gain) into `kb`.
    pub(crate) fn balanced_gain_into(&self, k: &Dense, kb: &mut Dense) {
        kb.copy_from(k);
        for j in 0..k.cols() {
            for i in 0..k.rows() {
                kb.set(i, j, times_power_of_two(k.get(i, j), self.t[j]));
            }
        }
    }

    /// P = E⁻¹·P_s·E⁻¹/σ in place (exact, barring underflow of the result).
    pub(crate) fn unscale_solution(&self, p: &mut Dense) {
        let n = p.rows();
        for j in 0..n {
            for i in 0..n {
                let e = -self.t[i] - self.t[j] - self.sigma_exponent;
                let x = p.get(i, j);
                p.set(i, j, times_power_of_two(x, e));
            }
        }
    }
}
