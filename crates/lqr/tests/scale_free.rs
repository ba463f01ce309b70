//! Scale-free accuracy: tiny and huge weights, badly scaled state coordinates, and agreement
//! with reference solutions computed offline by scipy with extended-precision Newton
//! refinement (`fixtures/generate_reference.py`).

mod common;

use common::{care, dare};
use faer::{Mat, mat};
use mecanum_lqr::{LqrError, care_residual};
use proptest::prelude::*;

fn rel_err(x: &Mat<f64>, y: &Mat<f64>) -> f64 {
    (x - y).norm_l2() / y.norm_l2()
}

fn scaled(m: &Mat<f64>, s: f64) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * s)
}

/// ẋ = −x + u, r = 1: P² + 2P − q = 0, P = q/(1 + √(1 + q)) (the cancellation-free form).
#[test]
fn scalar_tiny_q_matches_the_closed_form() {
    for q in [1e-40, 1e-31, 1e-20, 1e-300] {
        let sol = care(&mat![[-1.0]], &mat![[1.0]], &mat![[q]], &mat![[1.0]]).expect("solvable");
        let exact = q / (1.0 + (1.0 + q).sqrt());
        let rel = (sol.p[(0, 0)] - exact).abs() / exact;
        assert!(
            rel < 1e-14,
            "q = {q:e}: P = {:e}, exact {exact:e}",
            sol.p[(0, 0)]
        );
        assert!(sol.residual < 1e-15, "residual {}", sol.residual);
    }
}

/// The old check divided by max(1, …), so P = 0 passed for q = 1e-40; the scale-free residual
/// of P = 0 is 1.
#[test]
fn the_residual_of_a_zero_answer_is_one() {
    let r = care_residual(
        mat![[-1.0]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[1e-40]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[0.0]].as_ref(),
    )
    .expect("valid");
    assert_eq!(r, 1.0);
}

/// Two decoupled copies of ẋ = −x + u with Q = 1e-300·I: P = diag(q/(1 + √(1 + q))).
#[test]
fn tiny_identity_weight_gives_a_nonzero_accurate_p() {
    let q = 1e-300;
    let sol = care(
        &mat![[-1.0, 0.0], [0.0, -1.0]],
        &mat![[1.0, 0.0], [0.0, 1.0]],
        &scaled(&Mat::identity(2, 2), q),
        &Mat::identity(2, 2),
    )
    .expect("solvable");
    let exact = q / (1.0 + (1.0 + q).sqrt());
    for i in 0..2 {
        assert!(
            (sol.p[(i, i)] - exact).abs() <= 1e-14 * exact,
            "{:?}",
            sol.p
        );
    }
    assert!(sol.p[(0, 1)].abs() <= 1e-14 * exact);
}

/// A 4×4 stable system with a coupled Q: scaling Q by 1e-20 must keep P's relative accuracy.
/// The reference is the Lyapunov solution plus its first correction: for Q = s·Q₀,
/// P = s·X₁ − s²·X₂ + O(s³) with AᵀX₁ + X₁A + Q₀ = 0 and AᵀX₂ + X₂A = −X₁GX₁; at s = 1e-20
/// the s² term is 20 orders below, so P/s must equal X₁, computed here by solving the
/// well-scaled (s = 1) Lyapunov equation through the solver itself with B tiny is not clean;
/// instead X₁ comes from the solver on Q₀ with R scaled by 1e40 (G ≈ 0, same equation).
#[test]
fn q_scaled_by_1e_minus_20_keeps_relative_accuracy() {
    let a = mat![
        [-1.0, 0.5, 0.0, 0.2],
        [0.0, -2.0, 1.0, 0.0],
        [0.3, 0.0, -0.5, 0.4],
        [0.0, 0.1, 0.0, -1.5]
    ];
    let b = mat![[1.0, 0.0], [0.0, 0.0], [0.5, 1.0], [0.0, 2.0]];
    let q0 = mat![
        [2.0, 0.5, 0.0, 0.1],
        [0.5, 1.0, 0.2, 0.0],
        [0.0, 0.2, 3.0, 0.4],
        [0.1, 0.0, 0.4, 1.0]
    ];
    let r = Mat::<f64>::identity(2, 2);
    let s = 1e-20;
    let sol = care(&a, &b, &scaled(&q0, s), &r).expect("solvable");
    // Scaling (Q, R) together by 1/s gives the same equation up to the s² term: P/s = X₁.
    let x1 = care(&a, &b, &q0, &scaled(&r, 1e40)).expect("solvable").p;
    let rel = rel_err(&scaled(&sol.p, 1.0 / s), &x1);
    assert!(rel < 1e-12, "relative error {rel:e}");
    assert!(sol.residual < 1e-14, "residual {}", sol.residual);
}

/// The 3×3 discrete problem that a fixed asymmetry bound of 1e-4 refused (asymmetry
/// 1.01e-4, cond(P) = 79; scipy's residual 1e-12).
#[test]
fn discrete_case_refused_for_asymmetry_is_solved() {
    let a = mat![
        [0.0, 0.524, -2.445],
        [0.0, 1.048, 0.0],
        [0.524, -1.397, -0.175]
    ];
    let b = mat![[-2.443], [-1.275], [0.549]];
    let q = mat![
        [139.75, 0.0, 0.0],
        [0.0, 793_343.799, 0.0],
        [0.0, 0.0, 113.503]
    ];
    let r = mat![[0.009]];
    let sol = dare(&a, &b, &q, &r).expect("solvable");
    assert!(sol.residual < 1e-13, "residual {}", sol.residual);
    // Check against a long Riccati iteration P ← AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q, which
    // converges from P = Q for this stabilizable, observable problem.
    let mut p = q.clone();
    for _ in 0..5000 {
        let s = &r + b.transpose() * &p * &b;
        let k = (b.transpose() * &p * &a) * (1.0 / s[(0, 0)]);
        p = a.transpose() * &p * &a - (a.transpose() * &p * &b) * &k + &q;
        p = Mat::from_fn(3, 3, |i, j| 0.5 * (p[(i, j)] + p[(j, i)]));
    }
    let rel = rel_err(&sol.p, &p);
    assert!(rel < 1e-10, "relative error {rel:e}");
}

/// A controllable 4×4 in coordinates x = T·x', T = diag(10^150, 10^-150, 10^75, 10^-75):
/// A' = T⁻¹AT, B' = T⁻¹B, Q' = TQT, and the solution transforms as P' = TPT.
#[test]
fn state_scaled_by_ten_to_the_150_is_solved() {
    let a = mat![
        [0.0, 1.0, 0.0, 0.0],
        [-1.0, -0.2, 0.5, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.3, 0.0, -2.0, -0.1]
    ];
    let b = mat![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.2, 1.0]];
    let q = mat![
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 2.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.5]
    ];
    let r = Mat::<f64>::identity(2, 2);
    let t = [1e150, 1e-150, 1e75, 1e-75];
    let at = Mat::from_fn(4, 4, |i, j| a[(i, j)] * t[j] / t[i]);
    let bt = Mat::from_fn(4, 2, |i, j| b[(i, j)] / t[i]);
    let qt = Mat::from_fn(4, 4, |i, j| q[(i, j)] * t[i] * t[j]);
    for discrete in [false, true] {
        let (p, pt) = if discrete {
            // A sampled version (x⁺ = (I + 0.1A)x + 0.1Bu), same similarity.
            let ad = Mat::from_fn(4, 4, |i, j| f64::from(u8::from(i == j)) + 0.1 * a[(i, j)]);
            let bd = scaled(&b, 0.1);
            let adt = Mat::from_fn(4, 4, |i, j| ad[(i, j)] * t[j] / t[i]);
            let bdt = scaled(&bt, 0.1);
            let p = dare(&ad, &bd, &q, &r).expect("solvable").p;
            let pt = dare(&adt, &bdt, &qt, &r).expect("solvable in scaled coordinates");
            (p, pt)
        } else {
            let p = care(&a, &b, &q, &r).expect("solvable").p;
            (
                p,
                care(&at, &bt, &qt, &r).expect("solvable in scaled coordinates"),
            )
        };
        for i in 0..4 {
            for j in 0..4 {
                let expected = p[(i, j)] * t[i] * t[j];
                let got = pt.p[(i, j)];
                let tol = 1e-10 * (p[(i, i)] * p[(j, j)]).sqrt() * t[i] * t[j];
                assert!(
                    (got - expected).abs() <= tol,
                    "discrete {discrete}: P'[{i}][{j}] = {got:e}, expected {expected:e}"
                );
            }
        }
    }
}

/// Scaling the whole problem's weights by 1e180 (and 1e-180): P scales by the same factor.
#[test]
fn weights_of_size_1e180_are_solved() {
    let a = mat![[0.0, 1.0], [0.0, 0.0]];
    let b = mat![[0.0], [1.0]];
    let q = Mat::<f64>::identity(2, 2);
    let r = mat![[1.0]];
    for discrete in [false, true] {
        let p0 = if discrete {
            dare(&a, &b, &q, &r)
        } else {
            care(&a, &b, &q, &r)
        };
        let p0 = p0.expect("solvable").p;
        for s in [1e180, 1e-180] {
            let (qs, rs) = (scaled(&q, s), scaled(&r, s));
            let sol = if discrete {
                dare(&a, &b, &qs, &rs)
            } else {
                care(&a, &b, &qs, &rs)
            };
            let sol = sol.unwrap_or_else(|e| panic!("scale {s:e}, discrete {discrete}: {e}"));
            assert!(
                sol.residual.is_finite() && sol.residual < 1e-14,
                "{}",
                sol.residual
            );
            let rel = rel_err(&scaled(&sol.p, 1.0 / s), &p0);
            assert!(rel < 1e-13, "scale {s:e}: relative error {rel:e}");
        }
    }
}

/// A random well-conditioned system for the scaling property (Q, R positive definite).
fn system() -> impl Strategy<Value = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>, f64, bool)> {
    (1usize..=6, 1usize..=3, -40.0f64..40.0, any::<bool>()).prop_flat_map(|(n, m, e, discrete)| {
        (
            proptest::collection::vec(-1.0f64..1.0, n * n),
            proptest::collection::vec(-1.0f64..1.0, n * m),
            proptest::collection::vec(-1.0f64..1.0, n * n),
            proptest::collection::vec(-1.0f64..1.0, m * m),
        )
            .prop_map(move |(a, b, mq, mr)| {
                let a = Mat::from_fn(n, n, |i, j| a[i + j * n]);
                let b = Mat::from_fn(n, m, |i, j| b[i + j * n]);
                let mq = Mat::from_fn(n, n, |i, j| mq[i + j * n]);
                let mr = Mat::from_fn(m, m, |i, j| mr[i + j * m]);
                let sym = |x: Mat<f64>| {
                    Mat::from_fn(x.nrows(), x.ncols(), |i, j| 0.5 * (x[(i, j)] + x[(j, i)]))
                };
                let q = sym(mq.transpose() * &mq + Mat::<f64>::identity(n, n) * 0.1);
                let r = sym(mr.transpose() * &mr + Mat::<f64>::identity(m, m));
                (a, b, q, r, 10f64.powf(e), discrete)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: proptest::test_runner::RngSeed::Fixed(13_0102),
        ..ProptestConfig::default()
    })]

    /// Scaling (Q, R) by α ∈ [1e-40, 1e40] scales P by α. α is not a power of two, so αQ and
    /// αR carry a relative rounding error of ε: P/α differs from P by about κ·ε, and for
    /// draws with rcond(U₁₁) > 1e-4 (κ well below 10⁴) 1e-10 is a wide margin.
    #[test]
    fn scaling_the_weights_scales_p((a, b, q, r, alpha, discrete) in system()) {
        let solve = |q: &Mat<f64>, r: &Mat<f64>| if discrete { dare(&a, &b, q, r) } else { care(&a, &b, q, r) };
        let base = match solve(&q, &r) {
            Ok(s) => s,
            Err(LqrError::IllConditioned { .. }) => { prop_assume!(false); unreachable!() }
            Err(e) => panic!("refused: {e}"),
        };
        prop_assume!(base.u11_reciprocal_condition > 1e-4);
        let sol = solve(&scaled(&q, alpha), &scaled(&r, alpha))
            .unwrap_or_else(|e| panic!("α = {alpha:e}: {e}"));
        let rel = rel_err(&scaled(&sol.p, 1.0 / alpha), &base.p);
        prop_assert!(rel < 1e-10, "α = {alpha:e}: relative error {rel:e}");
        prop_assert!(sol.residual <= sol.residual_bound);
        // K is invariant.
        prop_assert!(rel_err(&sol.k, &base.k) < 1e-10);
    }
}

// ---- The scipy reference fixture -------------------------------------------------------

/// A minimal JSON reader for the fixture (objects, arrays, numbers, strings; no escapes
/// beyond what Python's `json.dump` writes for ASCII names), so that the tests need no JSON
/// dependency.
#[derive(Debug)]
enum Json {
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn value(&mut self) -> Json {
        self.ws();
        match self.s[self.i] {
            b'{' => {
                self.i += 1;
                let mut out = Vec::new();
                loop {
                    self.ws();
                    if self.s[self.i] == b'}' {
                        self.i += 1;
                        return Json::Obj(out);
                    }
                    let Json::Str(k) = self.value() else {
                        panic!("key")
                    };
                    self.ws();
                    assert_eq!(self.s[self.i], b':');
                    self.i += 1;
                    let v = self.value();
                    out.push((k, v));
                    self.ws();
                    if self.s[self.i] == b',' {
                        self.i += 1;
                    }
                }
            }
            b'[' => {
                self.i += 1;
                let mut out = Vec::new();
                loop {
                    self.ws();
                    if self.s[self.i] == b']' {
                        self.i += 1;
                        return Json::Arr(out);
                    }
                    out.push(self.value());
                    self.ws();
                    if self.s[self.i] == b',' {
                        self.i += 1;
                    }
                }
            }
            b'"' => {
                self.i += 1;
                let start = self.i;
                while self.s[self.i] != b'"' {
                    self.i += 1;
                }
                let text = std::str::from_utf8(&self.s[start..self.i]).expect("utf-8");
                self.i += 1;
                Json::Str(text.to_owned())
            }
            _ => {
                let start = self.i;
                while self.i < self.s.len() && !b",]} \n".contains(&self.s[self.i]) {
                    self.i += 1;
                }
                let text = std::str::from_utf8(&self.s[start..self.i]).expect("utf-8");
                Json::Num(text.parse().unwrap_or_else(|_| panic!("number {text}")))
            }
        }
    }
}

impl Json {
    fn get(&self, key: &str) -> &Json {
        let Json::Obj(fields) = self else {
            panic!("not an object")
        };
        &fields
            .iter()
            .find(|(k, _)| k == key)
            .unwrap_or_else(|| panic!("{key}"))
            .1
    }
    fn num(&self) -> f64 {
        let Json::Num(x) = self else {
            panic!("not a number")
        };
        *x
    }
    fn str(&self) -> &str {
        let Json::Str(x) = self else {
            panic!("not a string")
        };
        x
    }
    fn mat(&self) -> Mat<f64> {
        let Json::Arr(rows) = self else {
            panic!("not a matrix")
        };
        let rows: Vec<&Vec<Json>> = rows
            .iter()
            .map(|r| match r {
                Json::Arr(x) => x,
                _ => panic!("row"),
            })
            .collect();
        Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j].num())
    }
}

/// Every fixture problem is solved, and P agrees with the reference to a relative 1e-10 in
/// the Frobenius norm. The references are accurate to about 1e-16 (extended-precision
/// residual below 1e-17, κ below 40 for entrywise relative perturbations of the data); the
/// solver's error is dominated by κ times its backward error of a few n·ε in the balanced,
/// scaled coordinates, which for n ≤ 30 stays well below 1e-10 (the largest observed is
/// printed on failure). Before scale-free acceptance and refinement these problems got
/// residuals 10⁵ times scipy's.
#[test]
fn agrees_with_scipy_references() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/reference.json"
    ))
    .expect("fixture");
    let root = Parser {
        s: text.as_bytes(),
        i: 0,
    }
    .value();
    let Json::Arr(problems) = root.get("problems") else {
        panic!("problems")
    };
    assert!(problems.len() >= 20, "{} problems", problems.len());
    let mut worst = (0.0_f64, String::new());
    let mut largest_n = 0;
    let mut refused = Vec::new();
    for problem in problems {
        let name = problem.get("name").str().to_owned();
        let (a, b, q, r) = (
            problem.get("a").mat(),
            problem.get("b").mat(),
            problem.get("q").mat(),
            problem.get("r").mat(),
        );
        let expected = problem.get("p").mat();
        largest_n = largest_n.max(a.nrows());
        let sol = match problem.get("kind").str() {
            "care" => care(&a, &b, &q, &r),
            _ => dare(&a, &b, &q, &r),
        };
        let sol = match sol {
            Ok(s) => s,
            Err(e) => {
                refused.push(format!("{name}: {e}"));
                continue;
            }
        };
        let rel = rel_err(&sol.p, &expected);
        assert!(sol.residual <= sol.residual_bound);
        if rel > worst.0 {
            worst = (rel, name.clone());
        }
        assert!(
            rel < 1e-10,
            "{name}: relative error {rel:e}, residual {:e}, κ {:e}",
            sol.residual,
            problem.get("kappa").num()
        );
    }
    assert_eq!(largest_n, 30);
    eprintln!("worst relative error {:e} ({})", worst.0, worst.1);
    // Every problem is solved: the one discrete problem with badly scaled weights and a nearly
    // singular A that both symplectic-matrix routes fail (it was refused as having λ = 1 in the
    // pencil's spectrum, a false reason) is solved through the extended pencil.
    assert!(refused.is_empty(), "refused: {refused:#?}");
    assert!(problems.len() - refused.len() >= 29);
}
