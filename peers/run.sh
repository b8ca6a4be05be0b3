#!/usr/bin/env bash
# The peers side by side: `bash peers/run.sh [--quick] --out DIR`.
#
# Installs what is missing (Debian's python3-siconos; MuJoCo from PyPI in the virtual
# environment peers/.venv, made with the system's Python so that Siconos is visible in it;
# rapier2d-f64 from crates.io, built in its own workspace peers/rapier), writes the cases
# (`rollchain peers cases`), runs every engine on them back to back on this machine, then
# rollchain's steppers and the report (`rollchain peers report`): DIR/peers.md, DIR/peers.csv,
# DIR/peers.svg (and DIR/peers.png where rsvg-convert is installed), with each engine's raw
# results DIR/<engine>.json. No partial file is left: each is written whole or not at all.
set -euo pipefail
cd "$(dirname "$0")/.."

quick=""
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick="--quick"; shift ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --out=*) out="${1#--out=}"; shift ;;
    *) echo "usage: bash peers/run.sh [--quick] --out DIR (unknown argument: $1)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "usage: bash peers/run.sh [--quick] --out DIR (--out is required)" >&2; exit 2; }
mkdir -p "$out"

# every engine on one thread, as rollchain: BLAS threads on a busy machine made Siconos 20
# to 40 times slower
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

echo "== peers: install"
MUJOCO_VERSION=4.2.0
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
if ! /usr/bin/python3 -c "import siconos.kernel, ensurepip" 2> /dev/null; then
  timeout 600 $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive timeout 1200 $sudo apt-get install -y python3-siconos python3-venv
fi
venv=peers/.venv
if ! "$venv/bin/python" -c "import mujoco, siconos.kernel" 2> /dev/null; then
  rm -rf "$venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  timeout 900 "$venv/bin/pip" install --quiet "mujoco==$MUJOCO_VERSION"
fi
timeout 1800 cargo build --release --quiet --manifest-path peers/rapier/Cargo.toml
rapier=peers/rapier/target/release/rapier-chain
rollchain=${ROLLCHAIN:-target/release/rollchain}
if [ -z "${ROLLCHAIN:-}" ]; then
  timeout 1800 cargo build --release --quiet -p rollchain-host --bin rollchain
fi

echo "== peers: cases"
"$rollchain" peers cases $quick --out "$out/cases.json"

echo "== peers: engines (one after another, on this machine)"
py="$venv/bin/python"
PYTHONPATH=peers timeout 7200 "$py" peers/siconos/chain.py "$out/cases.json" "$out/siconos.json"
timeout 3600 "$rapier" "$out/cases.json" "$out/rapier.json"
PYTHONPATH=peers timeout 3600 "$py" peers/mujoco/chain.py "$out/cases.json" "$out/mujoco.json"

echo "== peers: every engine ran every case it can express"
python3 peers/check.py "$out/cases.json" "$out/siconos.json" "$out/rapier.json" "$out/mujoco.json"

echo "== peers: rollchain's steppers and the report"
"$rollchain" peers report --cases "$out/cases.json" \
  --results "$out/siconos.json" "$out/rapier.json" "$out/mujoco.json" --out "$out" > "$out/stdout.md"
if command -v rsvg-convert > /dev/null; then
  rsvg-convert "$out/peers.svg" -o "$out/peers.png.tmp" && mv "$out/peers.png.tmp" "$out/peers.png"
fi
echo "wrote $out/peers.md, $out/peers.csv, $out/peers.svg"
