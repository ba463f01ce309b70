//! The random campaign of `fixtures/random_campaign.py` against its checked-in scipy answers
//! (`fixtures/campaign.json`), without Python: 320 CARE and DARE problems, n ≤ 30, diagonal
//! weights over sixteen decades.
//!
//! The contract, over the problems scipy solves with a scale-free residual ≤ 10⁻¹⁰ and
//! cond(P) ≤ 10¹²: at most 1 % are refused; no answer (of any problem) has a scale-free
//! residual worse than max(1000 × scipy's, 10⁻¹⁴), both measured by this crate's
//! `care_residual` / `dare_residual`; and every refusal's stated reason is true where it can be
//! checked against the reference: no "not stabilizable" for a problem with a stabilizing
//! solution, no wrong count of stable eigenvalues, and a distance from the unit circle that is
//! the pencil's.

// The checks are written `!(x <= bound)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use faer::Mat;
use mecanum_lqr::{LqrError, care_residual, dare_residual, solve_care, solve_dare};
use serde_json::Value;

/// One SplitMix64 step, as in the generator: (new state, output).
fn splitmix64(state: u64) -> (u64, u64) {
    let state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (state, z ^ (z >> 31))
}

/// A (n×n) and B (n×m), column-major, as `uniform_matrices` of the generator: bit for bit.
fn uniform_matrices(seed: u64, n: usize, m: usize) -> (Mat<f64>, Mat<f64>) {
    let mut state = seed;
    let mut values = Vec::with_capacity(n * n + n * m);
    for _ in 0..n * n + n * m {
        let (next, z) = splitmix64(state);
        state = next;
        values.push(((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64 * 2.0 - 1.0);
    }
    let a = Mat::from_fn(n, n, |i, j| values[i + j * n]);
    let b = Mat::from_fn(n, m, |i, j| values[n * n + i + j * n]);
    (a, b)
}

fn diagonal(v: &Value) -> Mat<f64> {
    let d: Vec<f64> = v
        .as_array()
        .expect("diagonal")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    Mat::from_fn(d.len(), d.len(), |i, j| if i == j { d[i] } else { 0.0 })
}

fn matrix(v: &Value) -> Mat<f64> {
    let rows = v.as_array().expect("rows");
    let row = |i: usize| rows[i].as_array().expect("row");
    Mat::from_fn(rows.len(), row(0).len(), |i, j| {
        row(i)[j].as_f64().expect("number")
    })
}

#[derive(Default, Debug)]
struct Tally {
    problems: usize,
    eligible: usize,
    false_refusals: Vec<String>,
    worse: Vec<String>,
    false_reasons: Vec<String>,
    worst_ratio: f64,
}

#[test]
fn the_campaign_over_sixteen_decades_meets_its_contract() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/campaign.json"
    ))
    .expect("fixture");
    let root: Value = serde_json::from_str(&text).expect("json");
    let mut tally = Tally::default();
    for problem in root["problems"].as_array().expect("problems") {
        tally.problems += 1;
        let name = problem["name"].as_str().expect("name");
        let discrete = problem["discrete"].as_bool().expect("discrete");
        let n = problem["n"].as_u64().expect("n") as usize;
        let m = problem["m"].as_u64().expect("m") as usize;
        let (mut a, b) = uniform_matrices(problem["seed"].as_u64().expect("seed"), n, m);
        let factor = problem["a_factor"].as_f64().expect("factor");
        if discrete {
            a = Mat::from_fn(n, n, |i, j| a[(i, j)] * factor);
        }
        let (q, r) = (diagonal(&problem["q"]), diagonal(&problem["r"]));
        let reference = &problem["scipy"];
        let solved_by_scipy = reference["solved"].as_bool().expect("solved");
        let residual_of = |p: &Mat<f64>| {
            let f = if discrete {
                dare_residual
            } else {
                care_residual
            };
            f(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref(), p.as_ref()).unwrap_or(f64::INFINITY)
        };
        let scipy_residual = solved_by_scipy.then(|| residual_of(&matrix(&reference["p"])));
        let eligible = solved_by_scipy
            && reference["residual"].as_f64().expect("residual") <= 1e-10
            && reference["cond_p"].as_f64().expect("cond") <= 1e12;
        tally.eligible += usize::from(eligible);
        let result = if discrete {
            solve_dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
        } else {
            solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
        };
        match result {
            Ok(sol) => {
                let ours = residual_of(&sol.p);
                if let Some(theirs) = scipy_residual {
                    let allowed = (1e3 * theirs).max(1e-14);
                    tally.worst_ratio = tally.worst_ratio.max(ours / allowed);
                    if !(ours <= allowed) {
                        tally
                            .worse
                            .push(format!("{name}: {ours:e} vs scipy {theirs:e}"));
                    }
                }
            }
            Err(e) => {
                if eligible {
                    tally.false_refusals.push(format!("{name} (n = {n}): {e}"));
                }
                if let Some(why) = false_reason(&e, problem, eligible) {
                    tally.false_reasons.push(format!("{name}: {e}: {why}"));
                }
            }
        }
    }
    println!(
        "{} problems, {} eligible, {} false refusals ({:.2} %), {} worse answers, worst residual \
         ratio to max(1000 × scipy's, 1e-14) {:.3e}, {} false reasons",
        tally.problems,
        tally.eligible,
        tally.false_refusals.len(),
        100.0 * tally.false_refusals.len() as f64 / tally.eligible as f64,
        tally.worse.len(),
        tally.worst_ratio,
        tally.false_reasons.len()
    );
    assert_eq!(tally.problems, 320);
    assert!(tally.eligible > 150, "{}", tally.eligible);
    assert!(
        100 * tally.false_refusals.len() <= tally.eligible,
        "false refusals:\n{}",
        tally.false_refusals.join("\n")
    );
    assert!(
        tally.worse.is_empty(),
        "worse answers:\n{}",
        tally.worse.join("\n")
    );
    assert!(
        tally.false_reasons.is_empty(),
        "false reasons:\n{}",
        tally.false_reasons.join("\n")
    );
}

/// Why the stated reason of `error` is false, if the reference shows it.
fn false_reason(error: &LqrError, problem: &Value, eligible: bool) -> Option<String> {
    let reference = &problem["scipy"];
    match *error {
        // A well-conditioned stabilizing solution exists: the pair is stabilizable, and the
        // spectrum splits into n and n.
        LqrError::NotStabilizable { .. } | LqrError::WrongStableCount { .. } if eligible => {
            Some("scipy found a well-conditioned stabilizing solution".to_owned())
        }
        LqrError::EigenvaluesNearUnitCircle {
            distance,
            tolerance,
        } => {
            let exact = reference["pencil_distance"].as_f64()?;
            // Both are computed eigenvalues of the same pencil (ours after exact power-of-two
            // balancing): they agree to the eigenvalues' sensitivity, far below the
            // tolerance for a refusal to be about the spectrum rather than round-off.
            (!(exact <= tolerance.max(distance) * 10.0 + 1e-10))
                .then(|| format!("the pencil's eigenvalues are at distance {exact:e}"))
        }
        _ => None,
    }
}
