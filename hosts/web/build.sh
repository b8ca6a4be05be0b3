#!/usr/bin/env bash
# Builds the page's two WebAssembly modules into hosts/web (run from anywhere):
#   rollchain.wasm         the C interface (hosts/ffi) for wasm32-unknown-unknown, no imports
#   rollchain_golden.wasm  the golden cases (rollchain-golden), for the self-test
# Then serve the directory with any static file server, e.g.
#   python3 -m http.server --bind 127.0.0.1 8000 --directory hosts/web
# and open http://127.0.0.1:8000/ (or http://127.0.0.1:8000/?selftest).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
cargo build --release --manifest-path hosts/ffi/Cargo.toml --target wasm32-unknown-unknown
cargo build --release -p rollchain-golden --target wasm32-unknown-unknown
cp hosts/ffi/target/wasm32-unknown-unknown/release/rollchain_ffi.wasm hosts/web/rollchain.wasm
cp target/wasm32-unknown-unknown/release/rollchain_golden.wasm hosts/web/rollchain_golden.wasm
ls -l hosts/web/*.wasm
