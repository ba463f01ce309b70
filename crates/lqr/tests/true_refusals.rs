//! What the solvers solve and what they refuse, at the edges where a check that is not
//! scale-aware would refuse a solvable problem or state a false reason. Each test is
//! named after the contract it pins.

mod common;

use common::{care, dare};
use faer::{Mat, mat};
use mecanum_lqr::LqrError;

fn relative_error(x: f64, exact: f64) -> f64 {
    ((x - exact) / exact).abs()
}

/// ẍ = βu with Q = I, R = 1 is controllable for every β ≠ 0, and P is known in closed form:
/// p₁₂ = 1/β, p₂₂ = √(1 + 2/β)/β, p₁₁ = √(1 + 2/β) (so P ≈ [[1, 10⁻¹⁰⁰], [10⁻¹⁰⁰, 10⁻¹⁰⁰]]
/// for β = 10¹⁰⁰). A huge or tiny B is a choice of input units, not a degenerate system: it is
/// never called "not stabilizable". For tiny β it is solved. For huge β the closed loop has
/// the eigenvalues −1 and about −β, and so has the Hamiltonian (with their mirror images):
/// −1 is then at relative distance below 1/β from the imaginary axis, too close for a
/// backward-stable eigenvalue computation to tell its side (A − BK's own eigenvalue −1 is lost
/// beside −β in double precision, as in scipy's answer for β = 10²⁰). Such a refusal must say
/// so, with that true distance.
#[test]
fn a_huge_or_tiny_input_matrix_is_not_taken_for_an_uncontrollable_one() {
    for beta in [1e-100, 1e-20, 1e-5, 1e5, 1e20, 1e100] {
        let a = mat![[0.0, 1.0], [0.0, 0.0]];
        let b = mat![[0.0], [beta]];
        let (q, r) = (Mat::<f64>::identity(2, 2), mat![[1.0]]);
        let sol = match care(&a, &b, &q, &r) {
            Ok(sol) => sol,
            Err(LqrError::EigenvaluesNearImaginaryAxis {
                distance,
                tolerance,
            }) if beta > 1e10 => {
                assert!(
                    distance <= 1.0 / beta && distance < tolerance,
                    "{distance:e}"
                );
                continue;
            }
            Err(e) => panic!("β = {beta:e}: {e}"),
        };
        let root = (1.0 + 2.0 / beta).sqrt();
        for (got, exact) in [
            (sol.p[(0, 0)], root),
            (sol.p[(0, 1)], 1.0 / beta),
            (sol.p[(1, 1)], root / beta),
        ] {
            assert!(
                relative_error(got, exact) < 1e-10,
                "β = {beta:e}: {got:e} vs {exact:e}"
            );
        }
    }
}

/// R = diag(1, 10¹⁶) is positive definite: weights of sixteen decades are units, not a
/// singular R. Both equations are solved, with the closed forms of decoupled channels:
/// continuous A = 0, B = I, Q = I gives P = diag(√r_i); discrete A = I/2, B = Q = I gives
/// p_i² + (¾r_i − 1)p_i − r_i = 0, p_i = 2r_i / ((¾r_i − 1) + √((¾r_i − 1)² + 4r_i)).
#[test]
fn an_input_weight_spanning_sixteen_decades_is_positive_definite() {
    let r = mat![[1.0, 0.0], [0.0, 1e16]];
    let (i2, z2) = (Mat::<f64>::identity(2, 2), Mat::<f64>::zeros(2, 2));
    let sol = care(&z2, &i2, &i2, &r).unwrap_or_else(|e| panic!("care: {e}"));
    assert!(relative_error(sol.p[(0, 0)], 1.0) < 1e-12);
    assert!(relative_error(sol.p[(1, 1)], 1e8) < 1e-12);
    let half = Mat::from_fn(2, 2, |i, j| if i == j { 0.5 } else { 0.0 });
    let sol = dare(&half, &i2, &i2, &r).unwrap_or_else(|e| panic!("dare: {e}"));
    for (i, ri) in [(0, 1.0_f64), (1, 1e16)] {
        let c = 0.75 * ri - 1.0;
        let exact = 2.0 * ri / (c + (c * c + 4.0 * ri).sqrt());
        assert!(
            relative_error(sol.p[(i, i)], exact) < 1e-12,
            "{i}: {:e} vs {exact:e}",
            sol.p[(i, i)]
        );
    }
}

/// A refused R states the smallest eigenvalue of R scaled to a unit diagonal, which does not
/// depend on R's units, and that value is true: exactly 0 for a rank-one R = s·[[1, 1], [1, 1]]
/// (scaled: [[1, 1], [1, 1]], eigenvalues 0 and 2) and −1 for R = diag(s, −10⁻²⁰·s)
/// (scaled: diag(1, −1)), whatever s; within a few ε, and never above the stated tolerance.
#[test]
fn a_refused_input_weight_states_its_true_smallest_eigenvalue() {
    let (a, b, q) = (
        Mat::<f64>::zeros(2, 2),
        Mat::<f64>::identity(2, 2),
        Mat::<f64>::identity(2, 2),
    );
    for s in [1e-100, 1.0, 1e100] {
        for (r, exact) in [
            (mat![[s, s], [s, s]], 0.0),
            (mat![[s, 0.0], [0.0, -1e-20 * s]], -1.0),
        ] {
            match care(&a, &b, &q, &r) {
                Err(LqrError::NotPositiveDefinite {
                    matrix: "r",
                    min_eigenvalue,
                    tolerance,
                }) => {
                    assert!(
                        (min_eigenvalue - exact).abs() < 1e-14,
                        "{s:e}: {min_eigenvalue:e}"
                    );
                    assert!(min_eigenvalue <= tolerance + 1e-14);
                }
                other => panic!("{s:e}: {other:?}"),
            }
        }
    }
}

/// An indefinite Q is accepted when a stabilizing solution exists, as MATLAB's `icare` and
/// `idare` do. Scalar closed forms: continuous a = b = r = 1, q = −½: 2p − p² − ½ = 0, whose
/// stabilizing root (a − p < 0) is p = 1 + 1/√2; discrete a = 2, b = r = 1, q = −½:
/// p = 4p − 4p²/(1 + p) − ½, i.e. p² − (5/2)p + ½ = 0, stabilizing (|a r/(r + p)| < 1)
/// p = (5 + √17)/4.
#[test]
fn an_indefinite_state_weight_is_accepted_when_a_stabilizing_solution_exists() {
    let (one, q) = (mat![[1.0]], mat![[-0.5]]);
    let exact = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
    let sol = care(&one, &one, &q, &one).unwrap_or_else(|e| panic!("care: {e}"));
    assert!(relative_error(sol.p[(0, 0)], exact) < 1e-14, "{:?}", sol.p);
    assert!(sol.closed_loop_eigenvalues[0].re < 0.0);
    let sol = dare(&mat![[2.0]], &one, &q, &one).unwrap_or_else(|e| panic!("dare: {e}"));
    let exact = (5.0 + 17.0_f64.sqrt()) / 4.0;
    assert!(relative_error(sol.p[(0, 0)], exact) < 1e-14, "{:?}", sol.p);
    assert!(sol.closed_loop_eigenvalues[0].norm() < 1.0);
    // The double integrator with Q = [[1, 2], [2, 1]]: P = [[√3 − 2, 1], [1, √3]], indefinite.
    let s3 = 3.0_f64.sqrt();
    let sol = care(
        &mat![[0.0, 1.0], [0.0, 0.0]],
        &mat![[0.0], [1.0]],
        &mat![[1.0, 2.0], [2.0, 1.0]],
        &one,
    )
    .unwrap_or_else(|e| panic!("double integrator: {e}"));
    for (i, j, exact) in [(0, 0, s3 - 2.0), (0, 1, 1.0), (1, 1, s3)] {
        assert!((sol.p[(i, j)] - exact).abs() < 1e-13, "{:?}", sol.p);
    }
    // Without a stabilizing solution an indefinite Q is still refused: q = −2 in the
    // continuous scalar case gives 2p − p² − 2 = 0, which has no real root (λ(H) = ±i).
    assert!(care(&one, &one, &mat![[-2.0]], &one).is_err());
}

/// A discrete problem with a singular R is solved through the extended pencil when
/// R + BᵀPB is nonsingular: x_{k+1} = a x_k + u_k with R = 0 and Q = q gives P = q
/// (u = −a x cancels the state at once: P = q + a²P − a²P²/P).
#[test]
fn a_singular_input_weight_is_accepted_when_r_plus_btpb_is_nonsingular() {
    let sol = dare(&mat![[3.0]], &mat![[1.0]], &mat![[2.0]], &mat![[0.0]])
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(relative_error(sol.p[(0, 0)], 2.0) < 1e-14, "{:?}", sol.p);
    assert!(relative_error(sol.k[(0, 0)], 3.0) < 1e-14, "{:?}", sol.k);
    // The continuous equation needs R⁻¹: a singular R is refused there.
    assert!(matches!(
        care(&mat![[3.0]], &mat![[1.0]], &mat![[2.0]], &mat![[0.0]]),
        Err(LqrError::NotPositiveDefinite { .. })
    ));
}

/// The distance from the unit circle stated by a refusal is that of the pencil's eigenvalue:
/// a rotation with Q = 0 keeps its eigenvalues e^{±iθ} exactly on the circle (the true
/// distance is 0); a refusal must state a distance below its tolerance, and within a few ε
/// of 0. The same for λ = 1 unobservable in Q with A singular.
#[test]
fn the_stated_distance_from_the_unit_circle_is_that_of_an_eigenvalue() {
    let (c, s) = (0.6, 0.8);
    for (a, b, q) in [
        (
            mat![[c, -s], [s, c]],
            mat![[0.0], [1.0]],
            Mat::<f64>::zeros(2, 2),
        ),
        (
            mat![[0.0, 0.0], [0.0, 1.0]],
            mat![[0.0], [1.0]],
            mat![[1.0, 0.0], [0.0, 0.0]],
        ),
    ] {
        match dare(&a, &b, &q, &mat![[1.0]]) {
            Err(LqrError::EigenvaluesNearUnitCircle {
                distance,
                tolerance,
            }) => {
                assert!(distance < 1e-13 && distance < tolerance, "{distance:e}");
            }
            other => panic!("{other:?}"),
        }
    }
}

/// An unstabilizable system names its uncontrollable mode, with a true PBH distance: for
/// A = diag(2, ½), B = (0, 10¹⁰⁰)ᵀ the mode λ = 2 is exactly uncontrollable (σ = 0),
/// whatever the size of B.
#[test]
fn an_unstabilizable_refusal_names_a_truly_uncontrollable_mode() {
    for beta in [1e-100, 1.0, 1e100] {
        let e = dare(
            &mat![[2.0, 0.0], [0.0, 0.5]],
            &mat![[0.0], [beta]],
            &Mat::identity(2, 2),
            &mat![[1.0]],
        );
        match e {
            Err(LqrError::NotStabilizable {
                re,
                im,
                sigma,
                tolerance,
            }) => {
                assert!((re - 2.0).abs() < 1e-14 && im == 0.0, "{re} {im}");
                assert!(sigma < 1e-15 && sigma <= tolerance, "{sigma:e}");
            }
            other => panic!("β = {beta:e}: {other:?}"),
        }
    }
}

/// The residual reported with an ill-conditioned R is that of the caller's equation, not of
/// the G = BR⁻¹Bᵀ the solver formed: it is checked here against the residual of the returned
/// P computed in faer's double-double arithmetic from the exact data. R = V·diag(1, 10⁻¹²)·Vᵀ
/// (V a rotation by 0.3, rounded to double) has cond(R) ≈ 10¹², so G carries errors up to
/// about 10⁻⁴ relative; a residual measured with it would claim ε.
#[test]
fn the_reported_residual_does_not_understate_with_an_ill_conditioned_r() {
    use faer::fx128;
    let (c, s) = (0.3_f64.cos(), 0.3_f64.sin());
    let v = mat![[c, -s], [s, c]];
    let d = mat![[1.0, 0.0], [0.0, 1e-12]];
    let r = &v * &d * v.transpose();
    let r = Mat::from_fn(2, 2, |i, j| 0.5 * (r[(i, j)] + r[(j, i)]));
    let a = mat![[0.0, 1.0], [-2.0, -0.5]];
    let b = mat![[1.0, 0.2], [0.3, 1.0]];
    let q = Mat::<f64>::identity(2, 2);
    let sol = match care(&a, &b, &q, &r) {
        Ok(sol) => sol,
        // A refusal is allowed; an understated acceptance is not.
        Err(e) => return println!("refused: {e}"),
    };
    // The residual of the returned P in double-double (qd's `Quad`, faer's `fx128`), written
    // out for this 2×2 case: R⁻¹ by Cramer's rule, every product and sum in that precision.
    let x = |m: &Mat<f64>, i: usize, j: usize| fx128::from(m[(i, j)]);
    let p = &sol.p;
    let zero = fx128::from(0.0);
    let det = x(&r, 0, 0) * x(&r, 1, 1) - x(&r, 0, 1) * x(&r, 1, 0);
    let r_inv = [
        [x(&r, 1, 1) / det, -x(&r, 0, 1) / det],
        [-x(&r, 1, 0) / det, x(&r, 0, 0) / det],
    ];
    let mut y = [[zero; 2]; 2]; // BᵀP
    for i in 0..2 {
        for j in 0..2 {
            for k in 0..2 {
                y[i][j] += x(&b, k, i) * x(p, k, j);
            }
        }
    }
    let (mut atp, mut pa, mut quadratic, mut res) = (
        [[zero; 2]; 2],
        [[zero; 2]; 2],
        [[zero; 2]; 2],
        [[zero; 2]; 2],
    );
    for i in 0..2 {
        for j in 0..2 {
            for k in 0..2 {
                atp[i][j] += x(&a, k, i) * x(p, k, j);
                pa[i][j] += x(p, i, k) * x(&a, k, j);
                for l in 0..2 {
                    quadratic[i][j] += y[k][i] * r_inv[k][l] * y[l][j];
                }
            }
            res[i][j] = atp[i][j] + pa[i][j] + x(&q, i, j) - quadratic[i][j];
        }
    }
    let norm = |m: &[[fx128; 2]; 2]| m.iter().flatten().fold(0.0_f64, |t, v| t.hypot(v.0 + v.1));
    let q_norm = 2.0_f64.sqrt();
    let exact = norm(&res) / (norm(&atp) + norm(&pa) + q_norm + norm(&quadratic));
    assert!(
        sol.residual >= 0.5 * exact && sol.residual <= 2.0 * exact.max(1e-300),
        "reported {:e}, exact {exact:e}",
        sol.residual
    );
    assert!(exact <= sol.residual_bound, "{exact:e}");
}
