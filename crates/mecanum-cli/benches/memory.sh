#!/usr/bin/env bash
# Peak memory of the two commands whose work grows with their input, by /usr/bin/time -v:
# - `mecanum simulate` at the 5e6-step limit (its log is streamed to the file: the peak should
#   not grow with the run; target <= 100 MB without --plot);
# - `mecanum robustness` at 1,000 / 10,000 / 20,000 runs per configuration of the default
#   study (8 configurations): the slope between them, bytes per simulated run (target <= 100).
# Usage: crates/mecanum-cli/benches/memory.sh [path/to/mecanum]   (default: target/release/mecanum,
# built first with `cargo build --release -p mecanum-cli`).
set -euo pipefail
repo="$(cd "$(dirname "$0")/../../.." && pwd)"
bin="${1:-$repo/target/release/mecanum}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

peak_kb() { /usr/bin/time -v "$@" 2>&1 >/dev/null | awk '/Maximum resident/ {print $6}'; }

cat > "$work/long.toml" <<'TOML'
name = "long"
[robot]
preset = "paper"
[trajectory]
kind = "circle"
[controller]
feedforward = true
[simulation]
duration = 5000.0
step = 0.001
settling_time = 10.0
TOML
echo "simulate, 5e6 steps, --log-every 1000: $(peak_kb "$bin" simulate "$work/long.toml" --out "$work/long" --log-every 1000) kB peak"

cat > "$work/short.toml" <<'TOML'
name = "short"
[robot]
preset = "paper"
[trajectory]
kind = "circle"
[simulation]
duration = 0.2
step = 0.001
settling_time = 0.1
TOML
declare -A peak
for runs in 1000 10000 20000; do
    peak[$runs]=$(peak_kb "$bin" robustness "$work/short.toml" --runs "$runs" --out "$work/r$runs")
    echo "robustness, $runs runs x 8 configurations: ${peak[$runs]} kB peak"
done
awk -v a="${peak[1000]}" -v b="${peak[10000]}" -v c="${peak[20000]}" 'BEGIN {
    printf "robustness slope: %.1f bytes per run (1,000 -> 10,000), %.1f (10,000 -> 20,000)\n",
        (b - a) * 1024 / (9000 * 8), (c - b) * 1024 / (10000 * 8) }'
