//! Column-scaled least squares on the regressor (faer's thin SVD), with the fixed parameters
//! as constraints, the weak-data refusal and the covariance of the estimate from block sums of
//! the scores (batch means: a heteroskedasticity- and autocorrelation-consistent estimate).
//!
//! **Why not the textbook covariance.** σ² (XᵀX)⁻¹ assumes independent residuals of equal
//! variance; here they are coloured by the smoother (neighbouring rows share most of their
//! window) and largest where the wheels reverse, and the textbook intervals are not
//! calibrated (in the round-trip test they come out two to four times wider than the
//! batch-means ones, which cover the truth at the stated rate). The batch-means estimate sums the scores xᵢ eᵢ over blocks much longer than the smoother's
//! window, so each block sum carries its own correlations, and uses
//! Ω = B/(B − 1) Σ_b S_b S_bᵀ in the sandwich (XᵀX)⁻¹ Ω (XᵀX)⁻¹; intervals take Student's t
//! with B − 1 degrees of freedom (the few blocks make Ω itself uncertain).
//!
//! **Weak data.** Each column of the regressor is scaled to unit norm first (so that
//! kilograms and kilogram-metres compare), and the fit is refused when a column is zero or
//! the scaled condition number exceeds [`CONDITION_BOUND`]: then some combination of the
//! parameters is not determined by the data, and the message names the parameters of the
//! weakest direction with the motion that would separate them.

use faer::Mat;
use nalgebra::DMatrix;

use super::error::IdentifyError;
use super::fix::Fixes;
use super::parameters::Known;
use super::regressor::{BASE_COUNT, BASE_DESCRIPTIONS, BASE_EXCITATION};

/// The largest accepted condition number of the column-scaled regressor. Good excitation
/// (`mecanum excite`) gives 3–30; a condition number of 1e3 means that a relative error of
/// 1e-3 in the torques can move the weakest combination of parameters by 100 %.
pub const CONDITION_BOUND: f64 = 1e3;

/// A parameter counts as part of the weakest direction when its share is at least this
/// fraction of the largest.
const WEAK_SHARE: f64 = 0.3;

/// The regression rows of all logs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rows {
    /// Regressor rows.
    pub x: Vec<[f64; BASE_COUNT]>,
    /// Left-hand sides.
    pub y: Vec<f64>,
    /// The block of each row (blocks never span two logs).
    pub block: Vec<usize>,
}

/// The result of one fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// β.
    pub beta: [f64; BASE_COUNT],
    /// Its covariance (batch means).
    pub covariance: [[f64; BASE_COUNT]; BASE_COUNT],
    /// The textbook covariance σ² (XᵀX)⁻¹, for comparison.
    pub ols_covariance: [[f64; BASE_COUNT]; BASE_COUNT],
    /// Condition number of the scaled regressor (of the free directions).
    pub condition_number: f64,
    /// Rows used.
    pub rows: usize,
    /// Blocks of the covariance estimate.
    pub blocks: usize,
    /// RMS of the residuals, in the rows' unit (N).
    pub rms_residual: f64,
    /// 1 − SSR / SST.
    pub r_squared: f64,
}

struct Affine {
    offset: [f64; BASE_COUNT],
    basis: Vec<[f64; BASE_COUNT]>,
}

/// The affine set c · β = d of the constraints: β = offset + Σ z_j basis_j.
fn affine(constraints: &[([f64; BASE_COUNT], f64)]) -> Result<Affine, IdentifyError> {
    if constraints.is_empty() {
        let basis = (0..BASE_COUNT)
            .map(|j| std::array::from_fn(|i| f64::from(u8::from(i == j))))
            .collect();
        return Ok(Affine {
            offset: [0.0; BASE_COUNT],
            basis,
        });
    }
    let k = constraints.len();
    let c = DMatrix::from_fn(BASE_COUNT, BASE_COUNT, |i, j| {
        if i < k { constraints[i].0[j] } else { 0.0 }
    });
    let d = nalgebra::DVector::from_fn(
        BASE_COUNT,
        |i, _| if i < k { constraints[i].1 } else { 0.0 },
    );
    let svd = c.clone().svd(true, true);
    let (Some(_), Some(v_t)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        return Err(IdentifyError::Numerical(
            "SVD of the constraints".to_owned(),
        ));
    };
    let largest = svd.singular_values.max();
    let offset = svd
        .solve(&d, 1e-12 * largest)
        .map_err(|e| IdentifyError::Numerical(e.to_owned()))?;
    let basis = (0..BASE_COUNT)
        .filter(|&i| svd.singular_values[i] <= 1e-12 * largest)
        .map(|i| std::array::from_fn(|j| v_t[(i, j)]))
        .collect();
    Ok(Affine {
        offset: std::array::from_fn(|i| offset[i]),
        basis,
    })
}

/// The fit of `rows` with the parameters of `fixes` held.
///
/// # Errors
/// [`IdentifyError::WeakData`] when the data do not determine the free parameters;
/// [`IdentifyError::Numerical`] when the SVD fails or the numbers are not finite.
pub fn fit(rows: &Rows, fixes: &Fixes, known: &Known) -> Result<Fit, IdentifyError> {
    let mut at = fixes.starting_point(known);
    let iterations = if fixes.is_nonlinear() { 30 } else { 1 };
    let mut result = None;
    for _ in 0..iterations {
        let set = affine(&fixes.constraints(known, &at))?;
        let fit = solve(rows, &set)?;
        let change = fit
            .beta
            .iter()
            .zip(at)
            .map(|(b, a)| (b - a).abs() / b.abs().max(1e-9))
            .fold(0.0, f64::max);
        at = fit.beta;
        result = Some(fit);
        if change < 1e-12 {
            break;
        }
    }
    result.ok_or_else(|| IdentifyError::Numerical("no iteration".to_owned()))
}

fn weak(rows: &Rows, direction: &[f64; BASE_COUNT], reason: String) -> IdentifyError {
    let norms = column_norms(rows);
    let share: Vec<f64> = direction
        .iter()
        .zip(norms)
        .map(|(d, n)| (d * n).abs())
        .collect();
    let largest = share.iter().copied().fold(0.0, f64::max);
    let named: Vec<usize> = (0..BASE_COUNT)
        .filter(|&j| largest == 0.0 || share[j] >= WEAK_SHARE * largest)
        .collect();
    let parameters = named
        .iter()
        .map(|&j| BASE_DESCRIPTIONS[j])
        .collect::<Vec<_>>()
        .join(", ");
    let mut advice: Vec<&str> = Vec::new();
    for &j in &named {
        if !advice.contains(&BASE_EXCITATION[j]) {
            advice.push(BASE_EXCITATION[j]);
        }
    }
    IdentifyError::WeakData {
        parameters,
        reason,
        advice: format!(
            "To separate them: {} (`mecanum excite` plans such a run), or hold a known value \
             with --fix",
            advice.join("; ")
        ),
    }
}

fn column_norms(rows: &Rows) -> [f64; BASE_COUNT] {
    let mut norms = [0.0; BASE_COUNT];
    for x in &rows.x {
        for j in 0..BASE_COUNT {
            norms[j] += x[j] * x[j];
        }
    }
    norms.map(f64::sqrt)
}

fn solve(rows: &Rows, set: &Affine) -> Result<Fit, IdentifyError> {
    let n = rows.x.len();
    let q = set.basis.len();
    let reduced = |i: usize, j: usize| -> f64 {
        rows.x[i]
            .iter()
            .zip(&set.basis[j])
            .map(|(x, b)| x * b)
            .sum()
    };
    let mut a = Mat::<f64>::from_fn(n, q, reduced);
    let b: Vec<f64> = (0..n)
        .map(|i| {
            rows.y[i]
                - rows.x[i]
                    .iter()
                    .zip(&set.offset)
                    .map(|(x, o)| x * o)
                    .sum::<f64>()
        })
        .collect();
    if !b.iter().all(|v| v.is_finite()) {
        return Err(IdentifyError::Numerical(
            "non-finite torques in the rows".to_owned(),
        ));
    }
    let in_beta = |z: &[f64]| -> [f64; BASE_COUNT] {
        let mut beta = [0.0; BASE_COUNT];
        for (zj, basis) in z.iter().zip(&set.basis) {
            for i in 0..BASE_COUNT {
                beta[i] += zj * basis[i];
            }
        }
        beta
    };
    // Column scaling.
    let mut scale = vec![0.0; q];
    for j in 0..q {
        scale[j] = a.col(j).norm_l2();
    }
    let largest = scale.iter().copied().fold(0.0, f64::max);
    if !largest.is_finite() {
        return Err(IdentifyError::Numerical("non-finite regressor".to_owned()));
    }
    if let Some(j) = (0..q).find(|&j| scale[j] <= 1e-12 * largest.max(f64::MIN_POSITIVE)) {
        let mut direction = vec![0.0; q];
        direction[j] = 1.0;
        return Err(weak(
            rows,
            &in_beta(&direction),
            "the regressor's column for them is zero (nothing in the log excites them; a robot \
             at rest excites nothing)"
                .to_owned(),
        ));
    }
    for j in 0..q {
        let s = scale[j];
        a.col_mut(j).iter_mut().for_each(|v| *v /= s);
    }
    let svd = a
        .thin_svd()
        .map_err(|e| IdentifyError::Numerical(format!("SVD: {e:?}")))?;
    let (u, s, v) = (svd.U(), svd.S().column_vector(), svd.V());
    let s_max = (0..q).map(|i| s[i]).fold(0.0, f64::max);
    let s_min = (0..q).map(|i| s[i]).fold(f64::INFINITY, f64::min);
    let condition = s_max / s_min;
    if condition.is_nan() || condition > CONDITION_BOUND {
        let weakest = (0..q).min_by(|&i, &j| s[i].total_cmp(&s[j])).unwrap_or(0);
        let direction: Vec<f64> = (0..q).map(|j| v[(j, weakest)] / scale[j]).collect();
        return Err(weak(
            rows,
            &in_beta(&direction),
            format!(
                "the scaled regressor's condition number is {condition:.3e}, above the bound \
                 {CONDITION_BOUND:e}"
            ),
        ));
    }
    // z_scaled = V S⁻¹ Uᵀ b.
    let mut utb = vec![0.0; q];
    for k in 0..q {
        utb[k] = (0..n).map(|i| u[(i, k)] * b[i]).sum::<f64>() / s[k];
    }
    let z_scaled: Vec<f64> = (0..q)
        .map(|j| (0..q).map(|k| v[(j, k)] * utb[k]).sum())
        .collect();
    let z: Vec<f64> = (0..q).map(|j| z_scaled[j] / scale[j]).collect();
    let mut beta = in_beta(&z);
    for i in 0..BASE_COUNT {
        beta[i] += set.offset[i];
    }
    // Residuals, and the scores summed per block.
    let blocks = rows.block.iter().copied().max().map_or(0, |m| m + 1);
    let mut scores = vec![vec![0.0; q]; blocks];
    let mut ssr = 0.0;
    let (mut sum_y, mut sum_y2) = (0.0, 0.0);
    for i in 0..n {
        let fitted: f64 = (0..q).map(|j| a[(i, j)] * z_scaled[j]).sum();
        let e = b[i] - fitted;
        ssr += e * e;
        sum_y += rows.y[i];
        sum_y2 += rows.y[i] * rows.y[i];
        let block = &mut scores[rows.block[i]];
        for j in 0..q {
            block[j] += a[(i, j)] * e;
        }
    }
    let used_blocks = scores
        .iter()
        .filter(|s| s.iter().any(|v| *v != 0.0))
        .count();
    let correction = used_blocks as f64 / (used_blocks.max(2) - 1) as f64;
    let mut omega = vec![vec![0.0; q]; q];
    for block in &scores {
        for i in 0..q {
            for j in 0..q {
                omega[i][j] += correction * block[i] * block[j];
            }
        }
    }
    // P = (AᵀA)⁻¹ = V S⁻² Vᵀ (scaled coordinates).
    let p: Vec<Vec<f64>> = (0..q)
        .map(|i| {
            (0..q)
                .map(|j| (0..q).map(|k| v[(i, k)] * v[(j, k)] / (s[k] * s[k])).sum())
                .collect()
        })
        .collect();
    let sandwich = |middle: &dyn Fn(usize, usize) -> f64| -> [[f64; BASE_COUNT]; BASE_COUNT] {
        let mut z_cov = vec![vec![0.0; q]; q];
        for i in 0..q {
            for j in 0..q {
                let mut acc = 0.0;
                for k in 0..q {
                    for l in 0..q {
                        acc += p[i][k] * middle(k, l) * p[l][j];
                    }
                }
                z_cov[i][j] = acc / (scale[i] * scale[j]);
            }
        }
        let mut out = [[0.0; BASE_COUNT]; BASE_COUNT];
        for a_i in 0..BASE_COUNT {
            for b_i in 0..BASE_COUNT {
                let mut acc = 0.0;
                for i in 0..q {
                    for j in 0..q {
                        acc += set.basis[i][a_i] * z_cov[i][j] * set.basis[j][b_i];
                    }
                }
                out[a_i][b_i] = acc;
            }
        }
        out
    };
    let covariance = sandwich(&|k, l| omega[k][l]);
    let sigma2 = ssr / (n.saturating_sub(q).max(1)) as f64;
    // σ² (AᵀA)⁻¹ = P (σ² AᵀA) P.
    let ata: Vec<Vec<f64>> = (0..q)
        .map(|i| {
            (0..q)
                .map(|j| (0..q).map(|k| v[(i, k)] * v[(j, k)] * s[k] * s[k]).sum())
                .collect()
        })
        .collect();
    let ols_covariance = sandwich(&|k, l| sigma2 * ata[k][l]);
    let mean_y = sum_y / n as f64;
    let sst = sum_y2 - n as f64 * mean_y * mean_y;
    if !beta.iter().all(|b| b.is_finite()) {
        return Err(IdentifyError::Numerical("non-finite estimate".to_owned()));
    }
    Ok(Fit {
        beta,
        covariance,
        ols_covariance,
        condition_number: condition,
        rows: n,
        blocks: used_blocks,
        rms_residual: (ssr / n as f64).sqrt(),
        r_squared: 1.0 - ssr / sst,
    })
}
