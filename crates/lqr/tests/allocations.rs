//! The reusable workspace's promise, checked with a counting allocator: once a
//! `CareWorkspace` has solved a problem of a given size, further solves of that size (with
//! other weights, as a tuning loop makes them) allocate nothing. Only built with the
//! `count-allocations` feature, which replaces the global allocator:
//! `cargo test -p mecanum-lqr --features count-allocations --test allocations`.
#![cfg(feature = "count-allocations")]

use faer::Mat;
use mecanum_lqr::{CareWorkspace, solve_care, solve_care_in};

/// The benchmark's paper-like system (four wheel-speed states, A = −0.1·I, B an inverse
/// inertia) with diagonal weights scaled by `w`.
fn problem(w: f64) -> [Mat<f64>; 4] {
    let a = Mat::from_fn(4, 4, |i, j| if i == j { -0.1 } else { 0.0 });
    let b = Mat::from_fn(4, 4, |i, j| {
        0.5 * (if i == j { 1.0 } else { 0.0 } - 1.0 / 8.0)
    });
    let q = Mat::from_fn(
        4,
        4,
        |i, j| if i == j { w * (10.0 + i as f64) } else { 0.0 },
    );
    let r = Mat::from_fn(4, 4, |i, j| if i == j { 4.0 + i as f64 / w } else { 0.0 });
    [a, b, q, r]
}

#[test]
fn a_warm_workspace_solves_without_allocating() {
    let mut workspace = CareWorkspace::new(4, 4);
    let solve_in = |workspace: &mut CareWorkspace, [a, b, q, r]: &[Mat<f64>; 4]| {
        let sol = solve_care_in(workspace, a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref());
        sol.expect("solves").k[(0, 0)].to_bits()
    };
    solve_in(&mut workspace, &problem(1.0));
    // Other weights (a tuning loop's), and their answers from the fresh wrapper, prepared
    // before counting.
    let problems: Vec<[Mat<f64>; 4]> = [0.5, 2.0, 10.0, 0.1].map(problem).into();
    let expected: Vec<u64> = problems
        .iter()
        .map(|[a, b, q, r]| solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()))
        .map(|sol| sol.expect("solves").k[(0, 0)].to_bits())
        .collect();
    let mut k00 = Vec::with_capacity(problems.len());
    let info = allocation_counter::measure(|| {
        for p in &problems {
            k00.push(solve_in(&mut workspace, p));
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    // The solves were real: each gain is the fresh wrapper's, and the weights changed it.
    assert_eq!(k00, expected);
    assert!(k00.windows(2).all(|w| w[0] != w[1]), "{k00:?}");
    // The counter itself counts: the wrapper allocates its workspace and its answer.
    let [a, b, q, r] = &problems[0];
    let wrapper = allocation_counter::measure(|| {
        solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()).expect("solves");
    });
    assert!(wrapper.count_total > 0, "{wrapper:?}");
}
