#!/usr/bin/env bash
# Every command's output in one directory, for `diff -r` against another binary's: a change
# that should not change behaviour shows no difference (precision's run-time columns and
# rollchain bench excepted, which measure this machine).
#
#   bash scripts/outputs.sh BIN OUT    e.g. bash scripts/outputs.sh target/release/rollchain /tmp/after
set -euo pipefail
bin=$(realpath "$1")
out=$2
rm -rf "$out"
mkdir -p "$out"
cd "$out"

"$bin" scene all --out scene > scene.txt
"$bin" precision --quick --out precision > precision.txt
# the run-time columns measure the machine: dropped (the repeats of the CSV, the table's
# and the figure's times)
for f in precision/precision.csv; do
  python3 - "$f" <<'EOF'
import csv, sys
p = sys.argv[1]
rows = list(csv.reader(open(p)))
keep = [i for i, h in enumerate(rows[0]) if h not in ("repeats",) and "time" not in h and "ns" not in h]
with open(p, "w", newline="") as f:
    csv.writer(f).writerows([[r[i] for i in keep] for r in rows])
EOF
done
rm -f precision/precision.md precision/precision.svg precision.txt

for e in fig2 fig12 fig16; do
  "$bin" experiment "$e" --out "exp_$e" > "exp_$e.md"
done

"$bin" sweep --cylinders 8 --mu 0.05:0.6:12 --mu-plane 0.2 --total 1:5:12 --t-end 300 \
  --out sweep > /dev/null 2>&1
"$bin" sweep --cylinders 5 --mu 0.3 --mu-plane 0.25 --total 1.5:3:6 --noise 0.05 \
  --correlation-time 50 --realisations 2 --t-end 200 --out sweep_noise > /dev/null 2>&1

"$bin" oracle --mu 0.4 --mu-plane 0.3 --total 1.6 --cylinders 4 > oracle.txt
"$bin" oracle --mu 0.4 --mu-plane 0.3 --total 1.6 --cylinders 4 --json > oracle.json 2>&1 || true

# one chain of every stepper under every drive, with forces, as JSON and CSV
i=0
for stepper in sign implicit regularized regularized-implicit; do
  for drive in "--total 1.58" "--total 1.58 --amplitude 0.2 --angular-frequency 0.02" \
    "--left 0.9 --noise 0.05 --correlation-time 20 --seed 3"; do
    for l in 1 4 17; do
      i=$((i + 1))
      # shellcheck disable=SC2086
      "$bin" simulate --cylinders "$l" --mu 0.4 --mu-plane 0.3 --mu-wall 0.1 $drive \
        --dt 0.01 --steps 3000 --stepper "$stepper" --forces --every 100 \
        --csv "sim_$i.csv" --json > "sim_$i.json" 2>&1 || echo "exit $?" >> "sim_$i.json"
    done
  done
done
"$bin" simulate --cylinders 256 --mu 0.4 --mu-plane 0.3 --total 100 --dt 0.01 --steps 2000 \
  --stepper implicit --json > sim_256.json
"$bin" analyze exp_fig12/angles.csv --time-unit s --angle-unit deg --omega-p 0.34377 --json \
  > analyze.json
