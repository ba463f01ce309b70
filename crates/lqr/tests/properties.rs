//! Property tests on random stabilizable systems (n ≤ 10, m ≤ 4).

use faer::linalg::solvers::DenseSolveCore;
use faer::prelude::*;
use faer::{Mat, Side};
use mecanum_lqr::{RiccatiSolution, solve_care, solve_dare};
use proptest::prelude::*;

/// A random system: A with entries in [−s, s], B n×m, Q = MᵀM + δI (positive definite, so
/// (Q, A) is observable), R = NᵀN + I. Random B is controllable with probability one.
fn system() -> impl Strategy<Value = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>)> {
    (1usize..=10, 1usize..=4, 0.1f64..3.0).prop_flat_map(|(n, m, s)| {
        (
            proptest::collection::vec(-s..s, n * n),
            proptest::collection::vec(-1.0f64..1.0, n * m),
            proptest::collection::vec(-1.0f64..1.0, n * n),
            proptest::collection::vec(-1.0f64..1.0, m * m),
            0.01f64..1.0,
        )
            .prop_map(move |(a, b, mq, mr, delta)| {
                let a = Mat::from_fn(n, n, |i, j| a[i + j * n]);
                let b = Mat::from_fn(n, m, |i, j| b[i + j * n]);
                let mq = Mat::from_fn(n, n, |i, j| mq[i + j * n]);
                let mr = Mat::from_fn(m, m, |i, j| mr[i + j * m]);
                let q = symmetric(&(mq.transpose() * &mq + Mat::<f64>::identity(n, n) * delta));
                let r = symmetric(&(mr.transpose() * &mr + Mat::<f64>::identity(m, m)));
                (a, b, q, r)
            })
    })
}

fn symmetric(m: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

fn fro(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

/// Checks shared by both equations: P symmetric PSD, the eigenvalues of A − BK (recomputed by
/// faer, independently of the solver's own Schur code) stable.
fn common_checks(sol: &RiccatiSolution, a: &Mat<f64>, b: &Mat<f64>, discrete: bool) {
    let n = a.nrows();
    let p = &sol.p;
    for i in 0..n {
        for j in 0..n {
            assert_eq!(p[(i, j)], p[(j, i)], "P not exactly symmetric");
        }
    }
    let eig = p
        .self_adjoint_eigenvalues(Side::Lower)
        .expect("eigenvalues");
    // PSD to round-off: a few n·ε·‖P‖ (the Schur method is backward stable).
    assert!(
        eig[0] >= -100.0 * n as f64 * f64::EPSILON * fro(p),
        "P eigenvalues {eig:?}"
    );
    let acl = a - b * &sol.k;
    let ev = acl.eigenvalues().expect("eigenvalues");
    for l in &ev {
        if discrete {
            assert!(l.norm() < 1.0, "unstable closed loop {ev:?}");
        } else {
            assert!(l.re < 0.0, "unstable closed loop {ev:?}");
        }
    }
    assert_eq!(sol.closed_loop_eigenvalues.len(), n);
    // The reported eigenvalues (for the CARE, the Hamiltonian's stable eigenvalues when a
    // Lyapunov certificate proves A − BK stable) are those of A − BK: each lies near one of
    // faer's, within what backward-stable eigenvalue computations of a matrix of this size
    // can promise (a few ε·‖A − BK‖ amplified by the eigenvalues' condition numbers, which
    // random draws keep below about 10⁵).
    let scale = 1.0 + fro(&acl);
    for l in &sol.closed_loop_eigenvalues {
        let nearest = ev
            .iter()
            .map(|e| (e - l).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1e-8 * scale,
            "reported {l} is {nearest:e} from faer's {ev:?}"
        );
    }
}

/// The residual a backward-stable solver with Newton refinement reaches: 1000·n·ε times the
/// rounding amplification γ ≥ 1 that the solver measured (the factor by which storing even the
/// exact P in double raises the scale-free residual; see
/// `mecanum_lqr::tolerance::residual_bound_measured`). The solver's own bound is 100 times
/// this, `residual_bound = 10⁵·n·ε·γ`, so the test asks for the refined level, not mere
/// acceptance. (With the old normalization, max(1, ‖Q‖ + 2‖A‖‖P‖ + ‖G‖‖P‖²), the bound was a
/// plain 1000·n·ε; the scale-free residual is larger on nearly unstabilizable draws.)
fn floor_bound(sol: &RiccatiSolution, n: usize) -> f64 {
    let plain = mecanum_lqr::tolerance::residual_bound(n);
    1e3 * n as f64 * f64::EPSILON * (sol.residual_bound / plain)
}

/// 500 cases from a fixed seed keep the test deterministic; `PROPTEST_CASES` and
/// `PROPTEST_RNG_SEED` override them for a longer local search.
fn config() -> ProptestConfig {
    let defaults = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            defaults.cases
        } else {
            500
        },
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            defaults.rng_seed
        } else {
            proptest::test_runner::RngSeed::Fixed(20_261_213)
        },
        ..defaults
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn care_solutions_are_checked_solutions((a, b, q, r) in system()) {
        let n = a.nrows();
        let sol = solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref());
        let sol = match sol {
            Ok(s) => s,
            // A random system can be nearly uncontrollable (one input for ten states); a
            // refusal is allowed only for the conditioning reasons (an ill-conditioned basis,
            // or a residual that refinement cannot bring down), never for valid-input or
            // stabilizability reasons. proptest fails the test if too many cases are set
            // aside, so the property cannot pass vacuously.
            Err(
                e @ (mecanum_lqr::LqrError::IllConditioned { .. }
                | mecanum_lqr::LqrError::ResidualTooLarge { .. }),
            ) => {
                prop_assume!(false, "refused: {}", e);
                unreachable!()
            }
            Err(e) => panic!("refused a stabilizable system: {e}\n{a:?}\n{b:?}\n{q:?}\n{r:?}"),
        };
        // The residual relative to ‖data‖ (interfaces.md) is a small multiple of n·ε for a
        // backward-stable method on these well-scaled systems: 1000·n·ε leaves a wide margin
        // below the solver's own acceptance bound.
        // A random draw can be nearly unstabilizable (‖P‖ of 10⁶ and more); the n·ε bound is
        // a property of well-conditioned problems, so those draws are set aside.
        prop_assume!(sol.u11_reciprocal_condition > 1e-6);
        prop_assert!(sol.residual < floor_bound(&sol, n), "residual {}", sol.residual);
        common_checks(&sol, &a, &b, false);
        // K = R⁻¹BᵀP recomputed with faer.
        let k = r.partial_piv_lu().solve(&(b.transpose() * &sol.p));
        prop_assert!(fro(&(&k - &sol.k)) <= 1e-10 * fro(&k).max(1.0));
    }

    #[test]
    fn dare_solutions_are_checked_solutions((a, b, q, r) in system()) {
        let n = a.nrows();
        // The symplectic route needs A⁻¹: a nearly singular random A is refused as
        // ill-conditioned, which is allowed here.
        let sol = solve_dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref());
        let sol = match sol {
            Ok(s) => s,
            Err(
                e @ (mecanum_lqr::LqrError::IllConditioned { .. }
                | mecanum_lqr::LqrError::ResidualTooLarge { .. }),
            ) => {
                prop_assume!(false, "refused: {}", e);
                unreachable!()
            }
            Err(e) => panic!("refused a stabilizable system: {e}\n{a:?}\n{b:?}\n{q:?}\n{r:?}"),
        };
        prop_assume!(sol.u11_reciprocal_condition > 1e-6);
        // The symplectic route works with A⁻¹ and loses accuracy with κ(A); the Newton
        // refinement brings the residual back to the same level as the continuous solver.
        prop_assert!(
            sol.residual < floor_bound(&sol, n),
            "residual {}, newton steps {}, rcond(U11) {:e}, κ(A) {:e}, ‖P‖ {:e}", sol.residual, sol.newton_steps,
            sol.u11_reciprocal_condition, fro(&a) * fro(&a.partial_piv_lu().inverse()), fro(&sol.p)
        );
        common_checks(&sol, &a, &b, true);
    }

    #[test]
    fn dare_with_singular_a_uses_the_pencil((a, b, q, r) in system()) {
        // Zeroing a column makes A singular: the symplectic matrix needs A⁻¹, so this
        // exercises the Cayley-transformed pencil.
        let n = a.nrows();
        let a = Mat::from_fn(n, n, |i, j| if j == 0 { 0.0 } else { a[(i, j)] });
        let sol = match solve_dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()) {
            Ok(s) => s,
            Err(
                e @ (mecanum_lqr::LqrError::IllConditioned { .. }
                | mecanum_lqr::LqrError::ResidualTooLarge { .. }),
            ) => {
                prop_assume!(false, "refused: {}", e);
                unreachable!()
            }
            Err(e) => panic!("refused a stabilizable system: {e}"),
        };
        prop_assume!(sol.u11_reciprocal_condition > 1e-6);
        prop_assert!(sol.residual < floor_bound(&sol, n), "residual {}", sol.residual);
        common_checks(&sol, &a, &b, true);
    }
}
