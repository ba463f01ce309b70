#!/usr/bin/env bash
# mecanum-ffi's CI (.ci/run calls it after the workspace's tests): the static library built as
# a user builds it (`-p mecanum-ffi`: mecanum-sim without its `design` feature, so no faer);
# the checked-in header is the one cbindgen generates today and the fixture the one the Rust
# step writes (their tests); the C test compiled by `cc` against include/mecanum.h and the
# static library, run on the fixture; the header compiled and called from C++. Same target directory as the rest of .ci/run: the
# caller's CARGO_TARGET_DIR, else the workspace's `target`. Run from anywhere.
set -euo pipefail
crate="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$crate/../.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
# A relative CARGO_TARGET_DIR is relative to the workspace root, where cargo runs here.
case "$target" in /*) ;; *) target="$root/$target" ;; esac

echo "== mecanum-ffi: the header and the fixture are current (cargo test --workspace --test header --test fixture)"
cargo test --workspace --test header --test fixture

echo "== mecanum-ffi: the static library (cargo build -p mecanum-ffi --lib)"
cargo build -p mecanum-ffi --lib

echo "== mecanum-ffi: the C test (cc), replaying the Rust step's fixture"
program="$target/mecanum-ffi-c-test"
# The link line of docs/embedding.md: rustc's native-static-libs for this target.
cc -std=c11 -Wall -Wextra -Wpedantic -Werror -D_DEFAULT_SOURCE -I "$crate/include" \
    "$crate/tests/c/replay.c" "$target/debug/libmecanum_ffi.a" \
    -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc -o "$program"
"$program" "$crate/tests/fixtures"

echo "== mecanum-ffi: the header from C++ (c++ -std=c++17)"
c++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -I "$crate/include" "$crate/tests/c/header.cpp" \
    "$target/debug/libmecanum_ffi.a" -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc -o "$program-cpp"
"$program-cpp"
