#!/usr/bin/env python3
"""ns per step of the `steps` example's modes, for two builds side by side (before and after a
change): the median of REPEATS runs of each, the runs of the two builds alternated so that
both see the same machine. Prints a markdown table.

    cargo build --release --example steps
    python3 benches/steps_time.py OLD_BIN NEW_BIN [REPEATS]

The steps example runs the bench scene (`mu = 0.05`, `mu' = 0.02`, total `0.02 L + 0.5`,
`dt' = 0.01`) from rest; each run is timed whole and the run of 0 steps subtracted.
"""
import statistics
import subprocess
import sys
import time

MODES = ["f64", "implicit", "sign256", "implicit256", "random", "implicit-random"]
LENGTHS = [4, 16, 64, 256]


def run(binary, l, steps, mode):
    t = time.perf_counter()
    subprocess.run([binary, str(l), str(steps), mode], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


def main():
    old, new = sys.argv[1], sys.argv[2]
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    print("| L | mode | before (ns/step) | after (ns/step) | after / before |")
    print("|---:|---|---:|---:|---:|")
    for l in LENGTHS:
        for mode in MODES:
            # about 0.3 s of the slowest build's steps
            steps = max(2000, int(3e8 / (l * 700)))
            times = {old: [], new: []}
            for _ in range(repeats):
                for b in (old, new):
                    times[b].append((run(b, l, steps, mode) - run(b, l, 0, mode)) / steps * 1e9)
            before, after = (statistics.median(times[b]) for b in (old, new))
            print(f"| {l} | {mode} | {before:.1f} | {after:.1f} | {after / before:.2f} |")


if __name__ == "__main__":
    main()
