#!/usr/bin/env bash
# mecanum-ffi's CI: builds the crate (static library), regenerates the C header with cbindgen
# and diffs it against the checked-in include/mecanum.h, compiles the C test with `cc` and runs
# it on the fixture written by the Rust step. Run from anywhere; .ci/run calls it.
set -euo pipefail
crate="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$crate/../.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"

echo "== mecanum-ffi: cargo build (staticlib, cdylib)"
cargo build -p mecanum-ffi

echo "== mecanum-ffi: the generated header is the checked-in one"
generated="$(mktemp)"
trap 'rm -f "$generated" "$target/mecanum-ffi-replay"' EXIT
cargo run -q -p mecanum-ffi --example header > "$generated"
diff -u "$crate/include/mecanum.h" "$generated"

echo "== mecanum-ffi: the C test (cc), replaying the Rust step's fixture"
cc -std=c11 -Wall -Wextra -Werror -D_DEFAULT_SOURCE -I "$crate/include" "$crate/tests/c/replay.c" \
    "$target/debug/libmecanum_ffi.a" -lm -lpthread -ldl -o "$target/mecanum-ffi-replay"
"$target/mecanum-ffi-replay" "$crate/tests/fixtures"
