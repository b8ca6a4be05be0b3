#!/usr/bin/env bash
# Flash and static RAM of each footprint image (one stepper, one float type, one L; nothing
# else linked) and of the full firmware image, from `llvm-size` (rustup component llvm-tools),
# as a Markdown table; each footprint image is also run under QEMU and must exit 0, and no
# image may link an allocator.
# Run after `cargo build --release` here: `bash footprint.sh`.
set -euo pipefail
cd "$(dirname "$0")"
size="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin/llvm-size"
dir=target/thumbv7em-none-eabihf/release
echo "| image | flash (B) | static RAM (B) | runs |"
echo "|---|---:|---:|---|"
for img in "$dir"/fp_* "$dir/c_interface" "$dir/rollchain-firmware"; do
  [ -x "$img" ] || continue
  read -r flash ram < <("$size" -A "$img" | awk '
    $1 == ".vector_table" || $1 == ".text" || $1 == ".rodata" || $1 == ".data" { f += $2 }
    $1 == ".data" || $1 == ".bss" || $1 == ".uninit" { r += $2 }
    END { print f, r }')
  # no allocator is linked: the kernel needs no heap
  if "$(dirname "$size")/llvm-nm" "$img" | grep -qE '__rust_alloc|__rg_alloc|__rdl_alloc'; then
    echo "$img links an allocator" >&2
    exit 1
  fi
  runs="-"
  if [ "$(basename "$img")" != rollchain-firmware ]; then
    timeout 120 qemu-system-arm -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
      -kernel "$img" > /dev/null
    runs=yes
  fi
  echo "| $(basename "$img") | $flash | $ram | $runs |"
done
