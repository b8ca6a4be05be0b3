#!/usr/bin/env bash
# Instructions per cylinder and step of the `steps` example, counted by callgrind:
# (run of N steps - run of 0 steps) / (N L). The figures of README's Speed section.
#
#   cargo build --release --example steps
#   bash benches/callgrind/instructions.sh L [f32 | implicit | ensemble8]
#
# STEPS (default 5000) and BIN (default target/release/examples/steps, e.g. a build with
# RUSTFLAGS="-C target-cpu=x86-64-v3" and another CARGO_TARGET_DIR) from the environment.
# `ensemble8` counts per cylinder-lane (eight lanes).
set -euo pipefail
l=$1
shift
# an absolute path: the stack's alignment, which moves with the length of argv and the
# environment, moves the count by up to 0.15 per cylinder (the work arrays' memset)
bin=$(realpath "${BIN:-target/release/examples/steps}")
steps=${STEPS:-5000}
count() {
  local n=$1
  shift
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$l" "$n" "$@" 2>&1 |
    awk '/Collected/ { print $4 }'
}
run=$(count "$steps" "$@")
empty=$(count 0 "$@")
lanes=1
if [ "${1:-}" = ensemble8 ]; then lanes=8; fi
python3 -c "print(f'L = $l ${*:-f64}: {($run - $empty) / ($steps * $l * $lanes):.1f} instructions per cylinder and step')"
