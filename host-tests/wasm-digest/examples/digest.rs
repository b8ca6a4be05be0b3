//! Prints the native digests, one per line: `cargo run --release -p rollchain-digest --example digest`.
fn main() {
    for case in 0..rollchain_digest::CASES {
        println!("{}", rollchain_digest::digest(case));
    }
}
