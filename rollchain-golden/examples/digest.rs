//! Prints the native digest of every golden case, one line each,
//! `case INDEX NAME C DIGEST` (`C`: `c` when the C interface expresses the case, else `-`):
//! `cargo run --release -p rollchain-golden --example digest`. `.ci/run` checks every host's
//! digests against these lines (`check_hosts.py`).
use rollchain_golden::{digest, Case};

fn main() {
    for case in Case::ALL {
        let c = if Case::C_INTERFACE.contains(&case) {
            "c"
        } else {
            "-"
        };
        println!("case {} {} {c} {}", case.index(), case.name(), digest(case));
    }
}
