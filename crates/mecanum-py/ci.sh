#!/usr/bin/env bash
# The Python package's CI: a virtual environment of its own (target/py-venv), with maturin,
# pytest, numpy, python-control and scipy from pip; the extension built in release mode and
# installed into it (one cargo build, in target/py); the `mecanum` binary the tests compare
# with (same target directory, so the shared dependencies are built once); then the pytest
# suite and the benchmark. Needs only Rust, Python >= 3.11 with venv and pip. Exits non-zero
# on any failure.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
python="${PYTHON:-python3}"
venv="$repo/target/py-venv"
export CARGO_TARGET_DIR="$repo/target/py"

echo "== python: virtual environment $venv"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "maturin>=1.9,<2" pytest numpy control scipy

echo "== python: cargo fmt --check (crates/mecanum-py, outside the workspace)"
cargo fmt --manifest-path "$here/Cargo.toml" -- --check

echo "== python: build and install the extension (maturin develop --release)"
(cd "$here" && VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" \
    maturin develop --release --locked --quiet)

echo "== python: the mecanum binary the tests compare with"
cargo build --release --locked --manifest-path "$repo/Cargo.toml" --bin mecanum
export MECANUM_BIN="$CARGO_TARGET_DIR/release/mecanum"

echo "== python: pytest"
(cd "$here" && "$venv/bin/python" -m pytest -q tests)

echo "== python: benchmark (reported: CI machines are shared, so timings are not gated here)"
"$venv/bin/python" "$here/benchmarks/bench.py" --report-only
