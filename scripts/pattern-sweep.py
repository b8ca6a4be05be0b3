#!/usr/bin/env python3
"""Steady pattern from rest: simulation against the oracle's prediction over random scenes.

Reproduces the figures in docs/errata.md (E1):
    cargo build --release -p rollchain-host && python3 scripts/pattern-sweep.py
Counts: ok (prediction equals the simulated pattern), bad (differs), none (the oracle abstains),
simfail (the sign-ansatz step reported an inadmissible state), unsteady (a '?' in the pattern).
"""
import collections
import json
import random
import subprocess
import sys

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/rollchain"
random.seed(7)
counts = collections.Counter()
for _ in range(300):
    l = random.randint(2, 10)
    mu = random.uniform(0.1, 0.5)
    mp = random.uniform(0.1, 0.4)
    excess = random.uniform(0.05, 1.0)
    args = [BIN, "simulate", "--cylinders", str(l), "--mu", f"{mu:.4f}", "--mu-plane", f"{mp:.4f}",
            "--total", f"{l * mp + excess:.4f}", "--dt", "0.005", "--steps", "400000", "--json"]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        counts["simfail"] += 1
        continue
    d = json.loads(r.stdout)
    if "?" in d["pattern"]:
        counts["unsteady"] += 1
        continue
    predicted = d["oracle"].get("steady_pattern")
    counts["none" if predicted is None else ("ok" if predicted == d["pattern"] else "bad")] += 1
print(dict(counts))
