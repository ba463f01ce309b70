#!/usr/bin/env bash
# Peak memory of the `mecanum` binary, measured with /usr/bin/time -v (maximum resident set
# size), for the two bounds of docs/interfaces.md:
#   - `simulate` at its 5·10⁶-step limit (5000 s at 1 ms), without --plot: ≤ 100 MB;
#   - `robustness`: the growth per run, the slope of the peak between 1,000 and 10,000 runs of
#     a one-configuration study: ≤ 100 bytes per run.
# Usage: crates/mecanum-cli/benches/memory.sh [path/to/mecanum]   (default: a release build)
# It takes minutes (the simulate run writes a 2 GB log.csv into a temporary directory).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
bin=${1:-}
if [[ -z $bin ]]; then
    cargo build --release -p mecanum-cli --manifest-path "$root/Cargo.toml" >&2
    bin=${CARGO_TARGET_DIR:-$root/target}/release/mecanum
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Maximum resident set size of a command, in kB.
peak_kb() {
    /usr/bin/time -v "$@" >/dev/null 2>"$work/time" || { cat "$work/time" >&2; exit 1; }
    awk -F': ' '/Maximum resident set size/ { print $2 }' "$work/time"
}

cat >"$work/limit.toml" <<'TOML'
name = "limit"
[robot]
preset = "paper"
[trajectory]
[simulation]
duration = 5000.0
step = 0.001
settling_time = 10.0
TOML
simulate_kb=$(peak_kb "$bin" simulate "$work/limit.toml" --out "$work/simulate")
echo "simulate, 5e6 steps, no --plot: peak RSS $((simulate_kb / 1024)) MiB ($simulate_kb kB; bound 100 MB)"
rm -rf "$work/simulate"

cat >"$work/short.toml" <<'TOML'
name = "short"
[robot]
preset = "paper"
[trajectory]
[simulation]
duration = 2.0
settling_time = 1.0
TOML
cat >"$work/study.toml" <<'TOML'
seed = 1
runs = 1
envelope_interval = 0.01
[simulation]
control_period = 0.01
[[configuration]]
name = "parameters"
parameters = 0.1
TOML
declare -A kb
for runs in 1000 10000; do
    kb[$runs]=$(RAYON_NUM_THREADS=1 peak_kb "$bin" robustness "$work/short.toml" \
        --study "$work/study.toml" --runs "$runs" --out "$work/robustness-$runs")
    echo "robustness, $runs runs: peak RSS ${kb[$runs]} kB"
done
slope=$(( (kb[10000] - kb[1000]) * 1024 / 9000 ))
echo "robustness: $slope bytes per run between 1,000 and 10,000 runs (bound 100)"
