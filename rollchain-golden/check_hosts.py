#!/usr/bin/env python3
"""Checks that every host ran exactly the golden cases and got the native bits.

    python3 rollchain-golden/check_hosts.py NATIVE [--node F] [--browser F] [--firmware F]
        [--c F] [--c-firmware F]

NATIVE: the lines `case INDEX NAME C DIGEST` of `cargo run -p rollchain-golden --example
digest` (`Case::ALL`, `C` = `c` for the cases of `Case::C_INTERFACE`). Each host's output is
read for its own lines; a host must report every case of its list (all of them, or the C
interface's for `--c`, `--c-firmware` and the browser's `digest` lines) once, no other case,
each with the native digest (and, for the firmware, the native name). Exit status 1 otherwise.
"""
import argparse
import re
import sys

# host: (its lines, whether it runs the C interface's cases only)
HOSTS = {
    "node": (r"^case (\d+) (\d+)$", False),
    "firmware": (r"^digest (\d+) (\S+) (\d+|failed)\b", False),
    "browser": (r"^fixed (\d+) (\d+)$", False),
    "browser-c": (r"^digest (\d+) (\d+)$", True),
    "c": (r"^digest (\d+) (\d+)$", True),
    "c-firmware": (r"^ffi digest (\d+) (\d+)$", True),
}


def native(path):
    cases = {}
    for line in open(path):
        m = re.match(r"^case (\d+) (\S+) ([c-]) (\d+)$", line.strip())
        if m:
            cases[int(m.group(1))] = (m.group(2), m.group(3) == "c", m.group(4))
    return cases


def reported(host, path):
    pattern, _ = HOSTS[host]
    out = {}
    for line in open(path):
        m = re.match(pattern, line.strip())
        if not m:
            continue
        g = m.groups()
        index, value = int(g[0]), g[-1]
        name = g[1] if len(g) == 3 else None
        if index in out:
            out[index] = (name, "twice")
        else:
            out[index] = (name, value)
    return out


def check(host, path, cases):
    c_only = HOSTS[host][1]
    want = {i: v for i, v in cases.items() if v[1] or not c_only}
    got = reported(host, path)
    bad = [f"{host}: case {i} ({want[i][0]}) missing" for i in sorted(set(want) - set(got))]
    bad += [f"{host}: case {i} is not one of its cases" for i in sorted(set(got) - set(want))]
    for i in sorted(set(want) & set(got)):
        name, value = got[i]
        if value != want[i][2]:
            bad.append(f"{host}: case {i} ({want[i][0]}) gave {value}, natively {want[i][2]}")
        if name is not None and name != want[i][0]:
            bad.append(f"{host}: case {i} is named {name}, natively {want[i][0]}")
    print(f"{host}: {len(got)} cases, {'ok' if not bad else 'FAILED'}")
    return bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("native")
    for h in HOSTS:
        ap.add_argument("--" + h)
    a = ap.parse_args()
    cases = native(a.native)
    bad = [] if cases else ["native: no case lines"]
    bad += [f"native: case {i} ({v[0]}) failed" for i, v in cases.items() if v[2] == "0"]
    if sorted(cases) != list(range(len(cases))):
        bad.append("native: the cases are not 0..N-1 in order")
    for h in HOSTS:
        path = getattr(a, h.replace("-", "_"))
        if path:
            bad += check(h, path, cases)
    for b in bad:
        print(b)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
