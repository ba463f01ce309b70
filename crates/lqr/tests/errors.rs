//! Every refusal of the solvers, each provoked by the smallest input that shows it.

use faer::{Mat, mat};
use mecanum_lqr::{
    LqrError, discretize_zoh, solve_care, solve_dare, steady_state_gain, steady_state_gain_discrete,
};

fn care(a: Mat<f64>, b: Mat<f64>, q: Mat<f64>, r: Mat<f64>) -> Result<(), LqrError> {
    solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()).map(|_| ())
}

fn dare(a: Mat<f64>, b: Mat<f64>, q: Mat<f64>, r: Mat<f64>) -> Result<(), LqrError> {
    solve_dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()).map(|_| ())
}

fn double_integrator() -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    (
        mat![[0.0, 1.0], [0.0, 0.0]],
        mat![[0.0], [1.0]],
        mat![[1.0, 0.0], [0.0, 1.0]],
        mat![[1.0]],
    )
}

#[test]
fn shapes_are_checked_for_every_matrix() {
    let (a, b, q, r) = double_integrator();
    let e = care(
        mat![[0.0, 1.0, 2.0], [0.0, 0.0, 1.0]],
        b.clone(),
        q.clone(),
        r.clone(),
    );
    assert_eq!(
        e,
        Err(LqrError::ShapeMismatch {
            matrix: "a",
            expected: (2, 2),
            found: (2, 3)
        })
    );
    let e = care(a.clone(), mat![[0.0], [1.0], [2.0]], q.clone(), r.clone());
    assert!(
        matches!(e, Err(LqrError::ShapeMismatch { matrix: "b", .. })),
        "{e:?}"
    );
    let e = care(a.clone(), b.clone(), Mat::identity(3, 3), r.clone());
    assert!(
        matches!(e, Err(LqrError::ShapeMismatch { matrix: "q", .. })),
        "{e:?}"
    );
    let e = care(a.clone(), b.clone(), q.clone(), Mat::identity(2, 2));
    assert_eq!(
        e,
        Err(LqrError::ShapeMismatch {
            matrix: "r",
            expected: (1, 1),
            found: (2, 2)
        })
    );
    let e = care(
        Mat::zeros(0, 0),
        Mat::zeros(0, 1),
        Mat::zeros(0, 0),
        r.clone(),
    );
    assert!(
        matches!(e, Err(LqrError::Empty { matrix: "a", .. })),
        "{e:?}"
    );
    let e = care(a.clone(), Mat::zeros(2, 0), q.clone(), Mat::zeros(0, 0));
    assert!(
        matches!(e, Err(LqrError::Empty { matrix: "b", .. })),
        "{e:?}"
    );
    let e = dare(a, b, q, Mat::identity(3, 3));
    assert!(
        matches!(e, Err(LqrError::ShapeMismatch { matrix: "r", .. })),
        "{e:?}"
    );
}

#[test]
fn non_finite_entries_are_named() {
    let (a, b, q, r) = double_integrator();
    let mut bad = a.clone();
    bad[(1, 0)] = f64::NAN;
    let e = care(bad, b.clone(), q.clone(), r.clone());
    assert!(
        matches!(
            e,
            Err(LqrError::NonFinite {
                matrix: "a",
                row: 1,
                col: 0,
                ..
            })
        ),
        "{e:?}"
    );
    let mut bad = q.clone();
    bad[(0, 0)] = f64::INFINITY;
    let e = care(a.clone(), b.clone(), bad, r.clone());
    assert!(
        matches!(
            e,
            Err(LqrError::NonFinite {
                matrix: "q",
                row: 0,
                col: 0,
                ..
            })
        ),
        "{e:?}"
    );
    let e = dare(a, b, q, mat![[f64::NEG_INFINITY]]);
    assert!(
        matches!(e, Err(LqrError::NonFinite { matrix: "r", .. })),
        "{e:?}"
    );
}

#[test]
fn symmetry_tolerance_is_relative() {
    let (a, b, _, r) = double_integrator();
    // Large weights with an asymmetry of a few ulps of their size: accepted.
    let big = 1e8;
    let q = mat![
        [big, 1e-8 * big],
        [1e-8 * big * (1.0 + 4.0 * f64::EPSILON), big]
    ];
    assert!(care(a.clone(), b.clone(), q, r.clone()).is_ok());
    // Small weights with an asymmetry far below any absolute tolerance, but 1e-6 relative.
    let q = mat![[1e-12, 1e-13], [1.000001e-13, 1e-12]];
    let e = care(a.clone(), b.clone(), q, r.clone());
    assert!(
        matches!(
            e,
            Err(LqrError::NotSymmetric {
                matrix: "q",
                row: 0,
                col: 1,
                ..
            })
        ),
        "{e:?}"
    );
    let e = care(
        mat![[0.0, 1.0], [0.0, 0.0]],
        mat![[0.0, 1.0], [1.0, 0.0]],
        Mat::identity(2, 2),
        mat![[1.0, 0.5], [0.4, 1.0]],
    );
    assert!(
        matches!(e, Err(LqrError::NotSymmetric { matrix: "r", .. })),
        "{e:?}"
    );
}

#[test]
fn r_must_be_positive_definite() {
    let (a, _, q, _) = double_integrator();
    let b = mat![[1.0, 0.0], [0.0, 1.0]];
    for (r, min) in [
        (mat![[1.0, 0.0], [0.0, -1.0]], -1.0),
        (mat![[1.0, 1.0], [1.0, 1.0]], 0.0),
        (mat![[0.0, 0.0], [0.0, 0.0]], 0.0),
    ] {
        let e = care(a.clone(), b.clone(), q.clone(), r);
        match e {
            Err(LqrError::NotPositiveDefinite {
                matrix: "r",
                min_eigenvalue,
                ..
            }) => {
                assert!((min_eigenvalue - min).abs() < 1e-12, "{min_eigenvalue}");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn eigenvalues_on_the_imaginary_axis_are_refused() {
    // Undamped oscillator, Q = 0: the oscillation is unobservable in the cost, so ±i stay
    // eigenvalues of H and no stabilizing solution exists (the system is stabilizable).
    let e = care(
        mat![[0.0, 1.0], [-1.0, 0.0]],
        mat![[0.0], [1.0]],
        Mat::zeros(2, 2),
        mat![[1.0]],
    );
    assert!(
        matches!(e, Err(LqrError::EigenvaluesNearImaginaryAxis { .. })),
        "{e:?}"
    );
    // The discrete analogue: a rotation with Q = 0 has eigenvalues on the unit circle.
    let (c, s) = (0.6, 0.8);
    let e = dare(
        mat![[c, -s], [s, c]],
        mat![[0.0], [1.0]],
        Mat::zeros(2, 2),
        mat![[1.0]],
    );
    assert!(
        matches!(e, Err(LqrError::EigenvaluesNearUnitCircle { .. })),
        "{e:?}"
    );
}

#[test]
fn unstabilizable_systems_are_refused() {
    // The unstable mode x₁ (λ = 1) is not reachable from the input.
    let e = care(
        mat![[1.0, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        Mat::identity(2, 2),
        mat![[1.0]],
    );
    assert!(matches!(e, Err(LqrError::NotStabilizable { .. })), "{e:?}");
    // Same with an uncontrollable mode on the axis (λ = 0) and Q = I.
    let e = care(
        mat![[0.0, 0.0], [0.0, -1.0]],
        mat![[0.0], [1.0]],
        Mat::identity(2, 2),
        mat![[1.0]],
    );
    assert!(matches!(e, Err(LqrError::NotStabilizable { .. })), "{e:?}");
    let e = dare(
        mat![[2.0, 0.0], [0.0, 0.5]],
        mat![[0.0], [1.0]],
        Mat::identity(2, 2),
        mat![[1.0]],
    );
    assert!(matches!(e, Err(LqrError::NotStabilizable { .. })), "{e:?}");
    // A stable uncontrollable mode is fine (stabilizable, not controllable).
    assert!(
        care(
            mat![[-1.0, 0.0], [0.0, 1.0]],
            mat![[0.0], [1.0]],
            Mat::identity(2, 2),
            mat![[1.0]],
        )
        .is_ok()
    );
}

#[test]
fn ill_conditioned_u11_is_refused() {
    // Two unstable modes (A = I), one of them barely reachable: B = V·diag(1, 1e-9) with V a
    // 45° rotation, so that no diagonal change of coordinates (balancing) can undo it.
    // P = V·diag(1 + √2, ≈2·10¹⁸)·Vᵀ, and the basis of the stable subspace is numerically rank
    // deficient. (A, B) is still stabilizable, so the refusal is about conditioning.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let e = care(
        mat![[1.0, 0.0], [0.0, 1.0]],
        mat![[h, -h * 1e-9], [h, h * 1e-9]],
        Mat::identity(2, 2),
        Mat::identity(2, 2),
    );
    assert!(
        matches!(e, Err(LqrError::IllConditioned { matrix: "u11", .. })),
        "{e:?}"
    );
    // The same problem in diagonal form is solved: balancing rescales the weak direction.
    assert!(
        care(
            mat![[1.0, 0.0], [0.0, 1.0]],
            mat![[1.0, 0.0], [0.0, 1e-9]],
            Mat::identity(2, 2),
            Mat::identity(2, 2),
        )
        .is_ok()
    );
}

#[test]
fn dare_with_singular_a_and_unit_eigenvalue_is_refused() {
    // A = diag(0, 1): singular (Cayley route), and the mode λ = 1 is unobservable in Q, so
    // λ = 1 stays an eigenvalue of the symplectic pencil.
    let e = dare(
        mat![[0.0, 0.0], [0.0, 1.0]],
        mat![[0.0], [1.0]],
        mat![[1.0, 0.0], [0.0, 0.0]],
        mat![[1.0]],
    );
    assert!(
        matches!(e, Err(LqrError::EigenvaluesNearUnitCircle { .. })),
        "{e:?}"
    );
    // Singular A with an uncontrollable unstable mode.
    let e = dare(
        mat![[0.0, 0.0], [0.0, 2.0]],
        mat![[1.0], [0.0]],
        Mat::identity(2, 2),
        mat![[1.0]],
    );
    assert!(matches!(e, Err(LqrError::NotStabilizable { .. })), "{e:?}");
}

#[test]
fn steady_state_gain_errors() {
    let (a, b, _, _) = double_integrator();
    let k = mat![[1.0, 3.0_f64.sqrt()]];
    // Two outputs for one input: V would not be square.
    let e = steady_state_gain(
        a.as_ref(),
        b.as_ref(),
        Mat::identity(2, 2).as_ref(),
        k.as_ref(),
    );
    assert!(
        matches!(e, Err(LqrError::ShapeMismatch { matrix: "c", .. })),
        "{e:?}"
    );
    // Velocity output: its steady-state value is zero whatever the reference, V does not exist.
    let e = steady_state_gain(
        a.as_ref(),
        b.as_ref(),
        mat![[0.0, 1.0]].as_ref(),
        k.as_ref(),
    );
    assert!(
        matches!(
            e,
            Err(LqrError::IllConditioned {
                matrix: "c(a - bk)⁻¹b",
                ..
            })
        ),
        "{e:?}"
    );
    // K = 0 leaves A − BK = A singular.
    let e = steady_state_gain(
        a.as_ref(),
        b.as_ref(),
        mat![[1.0, 0.0]].as_ref(),
        mat![[0.0, 0.0]].as_ref(),
    );
    assert!(
        matches!(
            e,
            Err(LqrError::IllConditioned {
                matrix: "a - bk",
                ..
            })
        ),
        "{e:?}"
    );
    let e = steady_state_gain_discrete(
        Mat::identity(2, 2).as_ref(),
        b.as_ref(),
        mat![[1.0, 0.0]].as_ref(),
        mat![[0.0, 0.0]].as_ref(),
    );
    assert!(
        matches!(
            e,
            Err(LqrError::IllConditioned {
                matrix: "i - a + bk",
                ..
            })
        ),
        "{e:?}"
    );
}

#[test]
fn zoh_rejects_bad_input() {
    let (a, b, _, _) = double_integrator();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = discretize_zoh(a.as_ref(), b.as_ref(), dt);
        assert!(
            matches!(e, Err(LqrError::InvalidSamplePeriod { .. })),
            "{e:?}"
        );
    }
    let e = discretize_zoh(a.as_ref(), mat![[1.0]].as_ref(), 0.1);
    assert!(
        matches!(e, Err(LqrError::ShapeMismatch { matrix: "b", .. })),
        "{e:?}"
    );
}

#[test]
fn messages_name_the_matrix() {
    let (a, b, q, _) = double_integrator();
    let e = care(a, b, q, mat![[0.0]]).expect_err("singular r");
    let message = e.to_string();
    assert!(
        message.contains("`r`") && message.contains("not positive definite"),
        "{message}"
    );
}

#[test]
fn extreme_magnitudes_never_panic_or_return_unchecked_answers() {
    // Overflowing intermediate results must end in a refusal or a checked answer.
    for scale in [1e-300, 1e-150, 1e150, 1e300] {
        for discrete in [false, true] {
            let a = mat![[scale, 1.0], [0.0, -scale]];
            let b = mat![[0.0], [scale]];
            let q = mat![[scale, 0.0], [0.0, 1.0]];
            let r = mat![[1.0 / scale]];
            let result = if discrete {
                solve_dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
            } else {
                solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
            };
            if let Ok(sol) = result {
                assert!(
                    sol.residual <= sol.residual_bound,
                    "{scale}: {}",
                    sol.residual
                );
                assert!(sol.p.norm_max().is_finite() && sol.k.norm_max().is_finite());
            }
        }
    }
}
