"""The package's speed, measured in one Python process and printed as ratios:

- `mecanum.lqr` against python-control's `lqr(..., method='scipy')` on an n = 4, m = 4
  problem of the paper's size (target: at least 30 times faster);
- one lap of the paper's circle (15,708 RK4 steps, full log) returned to Python as arrays by
  `mecanum.simulate` (target: at most 10 ms).

The two LQR solvers are timed in interleaved rounds, so that both see the same machine; each
round's figure is the median of single calls, and the ratio is the median over rounds. The
lap's figure is the fastest of its repetitions (the cost of the work itself; a loaded machine
only adds to it). Exits with status 1 when a target is missed (with `--report-only`: 0).

Usage: python bench.py [--rounds N]
"""

import argparse
import os
import pathlib
import statistics
import sys
import time

# One BLAS thread for scipy (set before numpy loads it): on a small problem its threads only
# contend, and on a loaded machine they slow it by orders of magnitude; mecanum's solver is
# single-threaded.
for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(variable, "1")

import control  # noqa: E402
import numpy as np  # noqa: E402

import mecanum  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[3]
PAPER_CIRCLE = REPO / "fixtures" / "scenarios" / "paper-circle.toml"

LQR_TARGET = 30.0
LAP_TARGET_S = 10e-3


def single_calls(f, count):
    """Durations (s) of `count` single calls of f."""
    out = []
    for _ in range(count):
        start = time.perf_counter()
        f()
        out.append(time.perf_counter() - start)
    return out


def paper_sized_problem():
    """A stable-and-unstable n = 4, m = 4 problem with the paper's weights (equations 35–36)."""
    rng = np.random.default_rng(2024)
    a = rng.normal(size=(4, 4))
    b = rng.normal(size=(4, 4))
    q = np.diag([12.59, 27.35, 18.22, 14.87])
    r = np.diag([4.36, 5.88, 7.21, 7.28])
    return a, b, q, r


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument(
        "--report-only",
        action="store_true",
        help="print the ratios and missed targets but exit 0 (timings on a shared CI machine "
        "vary with its load; the correctness checks still fail the run)",
    )
    args = parser.parse_args()

    a, b, q, r = paper_sized_problem()
    ours_k = mecanum.lqr(a, b, q, r)[0]
    theirs_k = control.lqr(a, b, q, r, method="scipy")[0]
    assert np.linalg.norm(ours_k - theirs_k) <= 1e-8 * np.linalg.norm(theirs_k)

    ratios, ours_med, theirs_med = [], [], []
    for _ in range(args.rounds):
        ours = statistics.median(single_calls(lambda: mecanum.lqr(a, b, q, r), 2000))
        theirs = statistics.median(
            single_calls(lambda: control.lqr(a, b, q, r, method="scipy"), 300)
        )
        ours_med.append(ours)
        theirs_med.append(theirs)
        ratios.append(theirs / ours)
    ratio = statistics.median(ratios)
    print(
        f"lqr n=4 m=4: mecanum {statistics.median(ours_med) * 1e6:.2f} us, python-control "
        f"(scipy) {statistics.median(theirs_med) * 1e6:.1f} us per call; ratio "
        f"{ratio:.1f}x (rounds: {', '.join(f'{x:.1f}' for x in ratios)}; target >= "
        f"{LQR_TARGET:.0f}x)"
    )

    mecanum.simulate(PAPER_CIRCLE)  # warm the caches and the imports
    laps = single_calls(lambda: mecanum.simulate(PAPER_CIRCLE), 30)
    lap = min(laps)
    print(
        f"paper circle lap (15,708 RK4 steps, every log column returned as an array): fastest "
        f"{lap * 1e3:.2f} ms, median {statistics.median(laps) * 1e3:.2f} ms; "
        f"{LAP_TARGET_S / lap:.1f}x inside the {LAP_TARGET_S * 1e3:.0f} ms target"
    )

    missed = []
    if ratio < LQR_TARGET:
        missed.append(f"lqr ratio {ratio:.1f}x < {LQR_TARGET:.0f}x")
    if lap > LAP_TARGET_S:
        missed.append(f"lap {lap * 1e3:.2f} ms > {LAP_TARGET_S * 1e3:.0f} ms")
    if missed:
        print("missed: " + "; ".join(missed))
        return 0 if args.report_only else 1
    print("both targets met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
