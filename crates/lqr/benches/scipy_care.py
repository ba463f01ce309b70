#!/usr/bin/env python3
"""Times scipy.linalg.solve_continuous_are on the paper-like n = 4, m = 4 problem of
crates/lqr/benches/care.rs (the same A, B, Q, R), so that the README can quote the speed-up of
`solve_care` over scipy measured in one session on one machine.

Usage: python3 crates/lqr/benches/scipy_care.py [--runs N]   (needs numpy and scipy from pip)

Prints the median, the 10th and the 90th percentile of single solves in microseconds. Each
solve is timed on its own (time.perf_counter_ns around one call) after a warm-up, so that the
median is comparable with criterion's per-iteration median; the answer is checked (relative
residual of the Riccati equation) so that a broken install cannot report a fast wrong solve.
"""

import argparse
import os
import statistics
import sys
import time

# One BLAS thread, like the Rust solve: a threaded BLAS on 4x4 matrices only adds
# synchronization, and on a loaded machine its spinning threads make the timing meaningless.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402 (after the thread settings, which numpy reads on import)
from scipy.linalg import solve_continuous_are  # noqa: E402


def paper_like():
    """The system of `paper_like()` in care.rs: A = -0.1 I, B = M^-1 with M = 2I + 0.5*11^T
    (by Sherman-Morrison B = 0.5*(I - 11^T/8)), and the diagonal weights of equations 35-36."""
    a = -0.1 * np.eye(4)
    b = 0.5 * (np.eye(4) - np.full((4, 4), 1.0 / 8.0))
    q = np.diag([12.59, 27.35, 18.22, 14.87])
    r = np.diag([4.36, 5.88, 7.21, 7.28])
    return a, b, q, r


def relative_residual(a, b, q, r, p):
    """The scale-free residual the Rust solver reports (crate docs of care_residual)."""
    g = b @ np.linalg.solve(r, b.T)
    terms = [a.T @ p, p @ a, q, -(p @ g @ p)]
    residual = sum(terms)
    return np.linalg.norm(residual) / sum(np.linalg.norm(t) for t in terms)


def scipy_samples(runs):
    """The times (us) of `runs` single scipy solves of the paper-like problem, after a
    warm-up of 200."""
    a, b, q, r = paper_like()
    for _ in range(200):
        solve_continuous_are(a, b, q, r)
    samples = []
    for _ in range(runs):
        start = time.perf_counter_ns()
        solve_continuous_are(a, b, q, r)
        samples.append((time.perf_counter_ns() - start) / 1000.0)
    return samples


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5000, help="timed solves (default 5000)")
    args = parser.parse_args()
    if args.runs < 10:
        print(f"--runs must be at least 10, got {args.runs}", file=sys.stderr)
        return 2
    a, b, q, r = paper_like()
    p = solve_continuous_are(a, b, q, r)
    res = relative_residual(a, b, q, r, p)
    # The Rust solver accepts at most 1e5 * n * eps; a correct scipy answer is far below it.
    if not res < 1e5 * 4 * np.finfo(float).eps:
        print(f"scipy's answer has relative residual {res:e}: not timing it", file=sys.stderr)
        return 1
    samples = scipy_samples(args.runs)
    deciles = statistics.quantiles(samples, n=10)
    print(
        f"scipy {__import__('scipy').__version__} solve_continuous_are n=4 m=4 (paper-like): "
        f"median {statistics.median(samples):.1f} us, p10 {deciles[0]:.1f} us, "
        f"p90 {deciles[-1]:.1f} us over {args.runs} runs; K[0,0] = "
        f"{(np.linalg.solve(r, b.T) @ p)[0, 0]:.12f}, residual {res:.1e}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
