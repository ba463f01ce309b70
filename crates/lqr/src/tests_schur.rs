//! Tests of the Schur decomposition and the reordering on their own.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::dense::Dense;
use crate::reorder::reorder_schur;
use crate::schur::{real_schur, schur_eigenvalues};
use crate::square::Fixed;

fn random(n: usize, rng: &mut ChaCha8Rng) -> Dense {
    let mut m = Dense::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            m.set(i, j, rng.random_range(-1.0..1.0));
        }
    }
    m
}

/// Max |UᵀAU − T|, max |UᵀU − I|, and whether T is standardized quasi-triangular.
fn check(a: &Dense, t: &Dense, u: &Dense) -> (f64, f64, bool) {
    let n = a.rows();
    let r = u.tr_mul(&a.mul(u)).add_scaled(-1.0, t).norm_max();
    let o = u.tr_mul(u).add_scaled(-1.0, &Dense::identity(n)).norm_max();
    let mut ok = true;
    for j in 0..n {
        for i in j + 2..n {
            ok &= t.get(i, j) == 0.0;
        }
    }
    let mut k = 0;
    while k + 1 < n {
        if t.get(k + 1, k) != 0.0 {
            // Standardized complex block: equal diagonal, off-diagonal of opposite signs,
            // and no overlapping 2×2 blocks.
            ok &= t.get(k, k) == t.get(k + 1, k + 1);
            ok &= t.get(k, k + 1) * t.get(k + 1, k) < 0.0;
            ok &= k + 2 >= n || t.get(k + 2, k + 1) == 0.0;
            k += 2;
        } else {
            k += 1;
        }
    }
    (r, o, ok)
}

fn sorted(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    v
}

#[test]
fn schur_form_of_random_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for n in 1..=20 {
        for _ in 0..20 {
            let a = random(n, &mut rng);
            let mut t = a.clone();
            let mut u = Dense::identity(n);
            real_schur(&mut t, Some(&mut u), &mut Vec::new()).expect("converges");
            let (r, o, ok) = check(&a, &t, &u);
            // Backward stability: errors of a few n·ε·‖A‖ (entries of A are below 1).
            let tol = 50.0 * n as f64 * f64::EPSILON * a.norm_fro().max(1.0);
            assert!(r < tol, "n = {n}: reconstruction {r:e}");
            assert!(
                o < 50.0 * n as f64 * f64::EPSILON,
                "n = {n}: orthogonality {o:e}"
            );
            assert!(ok, "n = {n}: not standardized quasi-triangular");
        }
    }
}

#[test]
fn schur_of_matrices_with_known_eigenvalues() {
    // A companion-like rotation-plus-shift matrix: eigenvalues ±i and 2 exactly.
    let mut a = Dense::zeros(3, 3);
    a.set(0, 1, -1.0);
    a.set(1, 0, 1.0);
    a.set(2, 2, 2.0);
    a.set(0, 2, 0.5);
    let mut t = a.clone();
    let mut u = Dense::identity(3);
    real_schur(&mut t, Some(&mut u), &mut Vec::new()).expect("converges");
    let mut ev = Vec::new();
    schur_eigenvalues(&t, &mut ev);
    let ev = sorted(ev);
    let expected = [(0.0, -1.0), (0.0, 1.0), (2.0, 0.0)];
    for (x, y) in ev.iter().zip(expected) {
        assert!(
            (x.0 - y.0).abs() < 1e-14 && (x.1 - y.1).abs() < 1e-14,
            "{ev:?}"
        );
    }
}

#[test]
fn reordering_moves_selected_cluster_first_and_preserves_eigenvalues() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for n in 2..=16 {
        for trial in 0..20 {
            let a = random(n, &mut rng);
            let mut t = a.clone();
            let mut u = Dense::identity(n);
            real_schur(&mut t, Some(&mut u), &mut Vec::new()).expect("converges");
            let mut before = Vec::new();
            schur_eigenvalues(&t, &mut before);
            // Alternate the selection between left half-plane and unit disc.
            let select = |re: f64, im: f64| {
                if trial % 2 == 0 {
                    re < 0.0
                } else {
                    re.hypot(im) < 0.5
                }
            };
            let expected = before.iter().filter(|&&(re, im)| select(re, im)).count();
            let count = reorder_schur(&mut t, &mut u, select).expect("swaps accepted");
            assert_eq!(count, expected);
            let mut after = Vec::new();
            schur_eigenvalues(&t, &mut after);
            for (k, &(re, im)) in after.iter().enumerate() {
                assert_eq!(
                    select(re, im),
                    k < count,
                    "n = {n}: cluster not first: {after:?}"
                );
            }
            let (b, a_) = (sorted(before), sorted(after.clone()));
            for (x, y) in b.iter().zip(&a_) {
                let scale = 1.0 + x.0.hypot(x.1);
                // Eigenvalues of a random matrix are well conditioned with high probability;
                // the swaps are backward stable, so they move by a few hundred ε.
                assert!(
                    (x.0 - y.0).abs() + (x.1 - y.1).abs() < 1e-10 * scale,
                    "{b:?} vs {a_:?}"
                );
            }
            let (r, o, ok) = check(&a, &t, &u);
            let tol = 200.0 * n as f64 * f64::EPSILON * a.norm_fro().max(1.0);
            assert!(r < tol, "n = {n}: reconstruction after reordering {r:e}");
            assert!(o < 200.0 * n as f64 * f64::EPSILON, "orthogonality {o:e}");
            assert!(ok, "not standardized after reordering");
        }
    }
}

/// The bits of every entry, column by column.
fn bits(m: &Dense) -> Vec<u64> {
    (0..m.cols())
        .flat_map(|j| m.col(j).iter().map(|x| x.to_bits()).collect::<Vec<_>>())
        .collect()
}

/// Schur form, Schur vectors and reordering on a [`Fixed`] of order N: the bits of the same
/// steps on a [`Dense`], for random matrices (real and complex eigenvalues, both selections).
fn fixed_equals_dense<const N: usize>(rng: &mut ChaCha8Rng) {
    for trial in 0..40 {
        let a = random(N, rng);
        let select = |re: f64, im: f64| {
            if trial % 2 == 0 {
                re < 0.0
            } else {
                re.hypot(im) < 0.5
            }
        };
        let (mut t, mut u) = (a.clone(), Dense::identity(N));
        let dense_sweeps = real_schur(&mut t, Some(&mut u), &mut Vec::new()).expect("converges");
        let dense_count = reorder_schur(&mut t, &mut u, select).expect("swaps accepted");
        let (mut tf, mut uf) = (Fixed::<N>::from_dense(&a), Fixed::<N>::identity());
        let fixed_sweeps = real_schur(&mut tf, Some(&mut uf), &mut Vec::new()).expect("converges");
        let fixed_count = reorder_schur(&mut tf, &mut uf, select).expect("swaps accepted");
        let (mut t_back, mut u_back) = (Dense::zeros(0, 0), Dense::zeros(0, 0));
        tf.copy_into(&mut t_back);
        uf.copy_into(&mut u_back);
        assert_eq!((dense_sweeps, dense_count), (fixed_sweeps, fixed_count));
        assert_eq!(bits(&t), bits(&t_back), "N = {N}, trial {trial}: T");
        assert_eq!(bits(&u), bits(&u_back), "N = {N}, trial {trial}: U");
    }
}

#[test]
fn fixed_storage_gives_the_bits_of_dense_storage() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    fixed_equals_dense::<1>(&mut rng);
    fixed_equals_dense::<2>(&mut rng);
    fixed_equals_dense::<3>(&mut rng);
    fixed_equals_dense::<4>(&mut rng);
    fixed_equals_dense::<6>(&mut rng);
    fixed_equals_dense::<8>(&mut rng);
}
