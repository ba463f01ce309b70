//! The Popov–Belevitch–Hautus test, used to explain a failed solve: (A, B) is stabilizable iff
//! rank `[A − λI, B]` = n for every eigenvalue λ of A outside the stable region.

use faer::Mat;

use crate::dense::Dense;
use crate::schur::{real_schur, schur_eigenvalues};
use crate::subspace::Stability;
use crate::tolerance::STABILIZABILITY;

/// An uncontrollable mode found by [`uncontrollable_mode`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct UncontrollableMode {
    re: f64,
    im: f64,
    sigma: f64,
}

/// The first mode λ of A outside the stable region (or within 10⁻⁸ of its boundary) with
/// σ_min(`[A − λI, B̂]`) ≤ [`STABILIZABILITY`]·‖`[A, B̂]`‖_F, where B̂ is B with its columns
/// scaled to unit norm (zero columns dropped: they cannot move anything); `Ok(None)` when
/// every such mode is controllable, `Err(())` when it could not be decided (the eigenvalue or
/// singular value computation failed). Scaling the columns of B is a change of input units,
/// which changes neither stabilizability nor the answer, so a B of 10¹⁰⁰ or 10⁻¹⁰⁰ is judged
/// as one of size one.
pub(crate) fn uncontrollable_mode(
    a: &Dense,
    b: &Dense,
    stability: Stability,
) -> Result<Option<UncontrollableMode>, ()> {
    let n = a.rows();
    let columns: Vec<Vec<f64>> = (0..b.cols())
        .filter_map(|j| {
            let column = b.col(j);
            let norm = column.iter().fold(0.0_f64, |s, x| s.hypot(*x));
            (norm > 0.0).then(|| column.iter().map(|x| x / norm).collect())
        })
        .collect();
    let m = columns.len();
    let mut t = a.clone();
    let mut scratch = Vec::new();
    real_schur(&mut t, None, &mut scratch).map_err(|_| ())?;
    let mut eigenvalues = Vec::new();
    schur_eigenvalues(&t, &mut eigenvalues);
    let scale = (a.norm_fro().powi(2) + m as f64)
        .sqrt()
        .max(f64::MIN_POSITIVE);
    // A mode this close to the boundary counts as not stable, so that modes on the boundary are
    // tested too.
    let margin = 1e-8 * scale.max(1.0);
    for &(re, im) in &eigenvalues {
        let outside = match stability {
            Stability::LeftHalfPlane => re >= -margin,
            Stability::UnitDisc | Stability::CayleyOfUnitDisc => re.hypot(im) >= 1.0 - 1e-8,
        };
        if !outside {
            continue;
        }
        let pbh = Mat::<faer::c64>::from_fn(n, n + m, |i, j| {
            if j < n {
                let diag = if i == j {
                    faer::c64::new(re, im)
                } else {
                    faer::c64::new(0.0, 0.0)
                };
                faer::c64::new(a.get(i, j), 0.0) - diag
            } else {
                faer::c64::new(columns[j - n][i], 0.0)
            }
        });
        let singular_values = pbh.singular_values().map_err(|_| ())?;
        let smallest = singular_values.last().copied().unwrap_or(0.0);
        if smallest <= STABILIZABILITY * scale {
            return Ok(Some(UncontrollableMode {
                re,
                im,
                sigma: smallest / scale,
            }));
        }
    }
    Ok(None)
}

/// Replaces a failure of the solver by [`LqrError::NotStabilizable`] when that is its cause:
/// when the PBH test finds an uncontrollable mode both in the caller's coordinates and in the
/// balanced ones the solver worked in (the numerical rank of `[A − λI, B]` depends on the
/// state coordinates; a mode is called uncontrollable only when neither choice can see it
/// move). The σ reported is the larger of the two.
pub(crate) fn explain(
    (caller, balanced): (&crate::validate::Validated, &crate::validate::Validated),
    stability: Stability,
    error: crate::LqrError,
) -> crate::LqrError {
    use crate::LqrError;
    match error {
        LqrError::EigenvaluesNearImaginaryAxis { .. }
        | LqrError::EigenvaluesNearUnitCircle { .. }
        | LqrError::WrongStableCount { .. }
        | LqrError::IllConditioned { .. }
        | LqrError::ReorderingFailed { .. }
        | LqrError::ClosedLoopUnstable { .. } => {
            let found = |v: &crate::validate::Validated| {
                uncontrollable_mode(&v.a, &v.b, stability).ok().flatten()
            };
            match (found(balanced), found(caller)) {
                (Some(mode), Some(other)) => LqrError::NotStabilizable {
                    re: mode.re,
                    im: mode.im,
                    sigma: mode.sigma.max(other.sigma),
                    tolerance: STABILIZABILITY,
                },
                _ => error,
            }
        }
        other => other,
    }
}
