#!/usr/bin/env python3
"""`rollchain bench --json` run RUNS times: the median of each figure over the runs, with its
range, as a markdown table (the figures README's Speed section quotes). Each run is itself the
median of its batches; the runs' spread shows how quiet the machine was.

    python3 benches/bench_medians.py target/release/rollchain [RUNS]
"""
import json
import statistics
import subprocess
import sys

KEYS = [
    "sign_ns",
    "implicit_ns",
    "floor_critical_ns",
    "implicit_over_sign",
    "sign_runtime256_ns",
    "sign_runtime256_over_fixed",
    "implicit_runtime256_ns",
    "implicit_runtime256_over_fixed",
    "sign_random_ns",
    "implicit_random_ns",
    "implicit_over_sign_random",
    "implicit_reused",
    "implicit_random_reused",
]


def main():
    binary = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    reports = []
    for _ in range(runs):
        out = subprocess.run([binary, "bench", "--json"], check=True, capture_output=True)
        reports.append(json.loads(out.stdout))
    lengths = sorted(reports[0]["sign_ns"].keys(), key=int)
    print(f"medians of {runs} runs of `rollchain bench --json` (range over the runs)\n")
    print("| figure | " + " | ".join(f"L = {l}" for l in lengths) + " |")
    print("|---|" + "---:|" * len(lengths))
    for key in KEYS:
        if key not in reports[0]:
            continue  # a report of an earlier version
        cells = []
        for l in lengths:
            v = [r[key][l] for r in reports]
            med = statistics.median(v)
            digits = 3 if "reused" in key else (2 if "over" in key else 1)
            cells.append(f"{med:.{digits}f} ({min(v):.{digits}f}-{max(v):.{digits}f})")
        print(f"| {key} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
