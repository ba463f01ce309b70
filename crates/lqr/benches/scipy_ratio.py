#!/usr/bin/env python3
"""The speed-up of the workspace CARE solve over scipy, measured interleaved: each round runs
the criterion benchmark `care n=4 m=4 (paper-like, workspace)` for a few seconds and then
times scipy.linalg.solve_continuous_are on the same problem, so that both see the same state
of the machine and a slow spell does not fall on one side only.

Usage: python3 crates/lqr/benches/scipy_ratio.py [--rounds N] [--runs M]
(needs cargo, numpy and scipy; run it on a quiet machine)

Prints each round's two medians and their ratio, then the smallest, median and largest ratio.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scipy_care import scipy_samples  # noqa: E402 (the path is set just above)

BENCH = "care n=4 m=4 (paper-like, workspace)"


def target_directory():
    """Cargo's target directory for this workspace (where criterion writes its estimates)."""
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(meta.stdout)["target_directory"]


def criterion_median_us(seconds):
    """Runs the workspace benchmark for `seconds` of measurement; its median in us."""
    # The filter is a regular expression: the parentheses of the name are escaped.
    pattern = BENCH.replace("(", r"\(").replace(")", r"\)")
    subprocess.run(
        ["cargo", "bench", "-q", "-p", "mecanum-lqr", "--bench", "care", "--", pattern,
         "--warm-up-time", "1", "--measurement-time", str(seconds)],
        check=True,
        capture_output=True,
    )
    path = os.path.join(target_directory(), "criterion", BENCH, "new", "estimates.json")
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"] / 1000.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    parser.add_argument("--runs", type=int, default=2000, help="scipy solves per round")
    args = parser.parse_args()
    if args.rounds < 1 or args.runs < 10:
        print("--rounds must be at least 1 and --runs at least 10", file=sys.stderr)
        return 2
    ratios = []
    for k in range(1, args.rounds + 1):
        rust = criterion_median_us(4)
        scipy = statistics.median(scipy_samples(args.runs))
        ratios.append(scipy / rust)
        print(f"round {k}: solve_care_in {rust:.3f} us, scipy {scipy:.1f} us: {scipy / rust:.1f}x")
    print(
        f"scipy / solve_care_in over {args.rounds} rounds: smallest {min(ratios):.1f}x, "
        f"median {statistics.median(ratios):.1f}x, largest {max(ratios):.1f}x"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
