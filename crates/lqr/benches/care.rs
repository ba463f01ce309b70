//! Criterion benchmarks of the Riccati solvers at the paper's size (n = 4, m = 4) and at
//! n = 8, m = 4, the continuous one also in a reused `CareWorkspace`. Run with
//! `cargo bench -p mecanum-lqr --bench care`.

use criterion::{Criterion, criterion_main};
use faer::Mat;
use mecanum_lqr::{CareWorkspace, discretize_zoh, solve_care, solve_care_in, solve_dare};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// A paper-like system: the four wheel-speed states of the robot, lightly damped
/// (A = −0.1·I), with B the inverse of a symmetric positive definite inertia-like matrix, and
/// the weights of equations 35–36.
fn paper_like() -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let a = Mat::from_fn(4, 4, |i, j| if i == j { -0.1 } else { 0.0 });
    // M = 2I + 0.5·11ᵀ is SPD; B = M⁻¹ = 0.5·(I − 11ᵀ/(2/0.5 + 4)) by Sherman–Morrison.
    let b = Mat::from_fn(4, 4, |i, j| {
        0.5 * (if i == j { 1.0 } else { 0.0 } - 1.0 / 8.0)
    });
    let q_diag = [12.59, 27.35, 18.22, 14.87];
    let r_diag = [4.36, 5.88, 7.21, 7.28];
    let q = Mat::from_fn(4, 4, |i, j| if i == j { q_diag[i] } else { 0.0 });
    let r = Mat::from_fn(4, 4, |i, j| if i == j { r_diag[i] } else { 0.0 });
    (a, b, q, r)
}

/// A random stabilizable (almost surely controllable) system with Q, R positive definite.
fn random_system(n: usize, m: usize, seed: u64) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draw = |r: usize, c: usize| Mat::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0));
    let a = draw(n, n);
    let b = draw(n, m);
    let mq = draw(n, n);
    let mr = draw(m, m);
    let sym =
        |x: Mat<f64>| Mat::from_fn(x.nrows(), x.ncols(), |i, j| 0.5 * (x[(i, j)] + x[(j, i)]));
    let q = sym(mq.transpose() * &mq + Mat::<f64>::identity(n, n));
    let r = sym(mr.transpose() * &mr + Mat::<f64>::identity(m, m));
    (a, b, q, r)
}

fn bench(c: &mut Criterion) {
    let (a, b, q, r) = paper_like();
    c.bench_function("care n=4 m=4 (paper-like)", |bench| {
        bench.iter(|| solve_care(black_box(a.as_ref()), b.as_ref(), q.as_ref(), r.as_ref()))
    });
    // The same solve in a reused workspace: no allocation after the first solve.
    let mut workspace = CareWorkspace::new(4, 4);
    c.bench_function("care n=4 m=4 (paper-like, workspace)", |bench| {
        bench.iter(|| {
            solve_care_in(
                &mut workspace,
                black_box(a.as_ref()),
                b.as_ref(),
                q.as_ref(),
                r.as_ref(),
            )
            .map(|s| s.k[(0, 0)])
        })
    });
    let (a8, b8, q8, r8) = random_system(8, 4, 7);
    c.bench_function("care n=8 m=4 (random)", |bench| {
        bench.iter(|| {
            solve_care(
                black_box(a8.as_ref()),
                b8.as_ref(),
                q8.as_ref(),
                r8.as_ref(),
            )
        })
    });
    let (ad, bd) = discretize_zoh(a.as_ref(), b.as_ref(), 0.01).expect("valid");
    c.bench_function("dare n=4 m=4 (paper-like, ZOH 10 ms)", |bench| {
        bench.iter(|| solve_dare(black_box(ad.as_ref()), bd.as_ref(), q.as_ref(), r.as_ref()))
    });
    let (ad8, bd8) = discretize_zoh(a8.as_ref(), b8.as_ref(), 0.05).expect("valid");
    c.bench_function("dare n=8 m=4 (random, ZOH 50 ms)", |bench| {
        bench.iter(|| {
            solve_dare(
                black_box(ad8.as_ref()),
                bd8.as_ref(),
                q8.as_ref(),
                r8.as_ref(),
            )
        })
    });
    c.bench_function("discretize_zoh n=4 m=4", |bench| {
        bench.iter(|| discretize_zoh(black_box(a.as_ref()), b.as_ref(), 0.01))
    });
}

// The macro generates an undocumented public function.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench);
}
use group::benches;
criterion_main!(benches);
