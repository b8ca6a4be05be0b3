#!/usr/bin/env bash
# Builds the page's two WebAssembly modules into hosts/web (run from anywhere):
#   rollchain.wasm         the C interface (hosts/ffi) for wasm32-unknown-unknown, no imports
#   rollchain_digest.wasm  the fixed scenes (host-tests/wasm-digest), for the self-test
# Then serve the directory with any static file server, e.g.
#   python3 -m http.server --bind 127.0.0.1 8000 --directory hosts/web
# and open http://127.0.0.1:8000/ (or http://127.0.0.1:8000/?selftest).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
cargo build --release --manifest-path hosts/ffi/Cargo.toml --target wasm32-unknown-unknown
cargo build --release -p rollchain-digest --target wasm32-unknown-unknown
cp hosts/ffi/target/wasm32-unknown-unknown/release/rollchain_ffi.wasm hosts/web/rollchain.wasm
cp target/wasm32-unknown-unknown/release/rollchain_digest.wasm hosts/web/rollchain_digest.wasm
ls -l hosts/web/*.wasm
