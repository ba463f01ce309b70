//! # mecanum-lqr
//!
//! Algebraic Riccati equations for the LQR design of the paper (equations 20–28): the
//! continuous-time equation AᵀP + PA + Q − PBR⁻¹BᵀP = 0 (equation 27), its gain K = R⁻¹BᵀP
//! (equation 26) and the steady-state gain V = −(C(A − BK)⁻¹B)⁻¹ (equation 28); the
//! discrete-time equation for sampled-data controllers; and the exact zero-order-hold
//! discretization that feeds it.
//!
//! Both equations are solved by the Schur method (Laub 1979) with our own real Schur
//! decomposition (Householder Hessenberg reduction and Francis double-shift QR) and
//! eigenvalue reordering (Bai–Demmel block swaps), written for the small dense systems of
//! robot control, where they take microseconds. faer 0.24 provides the matrix types and,
//! in error paths only, symmetric eigenvalues and singular values.
//!
//! Nothing is returned unchecked: input is validated (shapes, finiteness, symmetry with a
//! relative tolerance, definiteness of Q and R), and every answer passes a residual bound,
//! a symmetry test and a stability test of A − BK (a Lyapunov certificate, or its
//! eigenvalues). Failures are [`LqrError`] values naming the matrix and the quantity at
//! fault; the tolerances are in [`tolerance`].
//!
//! # Example
//! ```
//! use faer::mat;
//! use mecanum_lqr::{solve_care, steady_state_gain};
//!
//! // Double integrator ẍ = u, Q = I, R = 1: P = `[[√3, 1], [1, √3]]`, K = `[1, √3]`.
//! let a = mat![[0.0, 1.0], [0.0, 0.0]];
//! let b = mat![[0.0], [1.0]];
//! let q = mat![[1.0, 0.0], [0.0, 1.0]];
//! let r = mat![[1.0]];
//! let sol = solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())?;
//! assert!((sol.p[(0, 0)] - 3.0_f64.sqrt()).abs() < 1e-13);
//! assert!(sol.residual < 1e-15);
//!
//! // Position output y = x₁: V = −(C(A − BK)⁻¹B)⁻¹ = K₁ = 1.
//! let c = mat![[1.0, 0.0]];
//! let v = steady_state_gain(a.as_ref(), b.as_ref(), c.as_ref(), sol.k.as_ref())?;
//! assert!((v[(0, 0)] - 1.0).abs() < 1e-13);
//! # Ok::<(), mecanum_lqr::LqrError>(())
//! ```

// Acceptance tests are written `if !(x <= bound)` on purpose: a NaN must fail them, which the
// "simplified" `x > bound` would not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod accept;
mod accurate_residual;
mod balance;
mod care;
mod certificate;
mod control_weight;
mod dare;
mod dense;
mod eigenvalues;
mod error;
mod extended_pencil;
mod gain;
mod qz;
mod refine;
mod reorder;
mod schur;
mod solution;
mod square;
mod stabilizable;
mod subspace;
pub mod tolerance;
mod validate;
mod zoh;

pub use care::{CareWorkspace, solve_care, solve_care_in};
pub use dare::solve_dare;
pub use error::LqrError;
pub use gain::{steady_state_gain, steady_state_gain_discrete};
pub use solution::{RiccatiSolution, care_residual, dare_residual};
pub use zoh::discretize_zoh;

#[cfg(test)]
mod tests_schur;
