//! The control weight G = BR⁻¹Bᵀ of the Riccati equations, formed from validated data; shared
//! by the continuous and the discrete solver and by the public residuals.

use crate::dense::Dense;
use crate::validate::Validated;

/// G = BR⁻¹Bᵀ = WᵀW with W = L⁻¹Bᵀ, R = LLᵀ: symmetric positive semidefinite by construction.
pub(crate) fn gain_matrix(v: &Validated) -> Dense {
    let (mut w, mut g) = (Dense::zeros(0, 0), Dense::zeros(0, 0));
    gain_matrix_into(v, &mut w, &mut g);
    g
}

/// [`gain_matrix`] into `g`, with `w` as storage for W.
pub(crate) fn gain_matrix_into(v: &Validated, w: &mut Dense, g: &mut Dense) {
    v.b.transpose_into(w);
    v.r_chol.solve_lower_in_place(w);
    w.tr_mul_into(w, g);
    g.symmetrize();
}
