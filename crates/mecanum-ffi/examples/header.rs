//! Prints the C header that cbindgen generated at build time (`ci.sh` diffs it against the
//! checked-in `include/mecanum.h`).

fn main() {
    print!("{}", include_str!(concat!(env!("OUT_DIR"), "/mecanum.h")));
}
