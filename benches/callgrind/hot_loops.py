#!/usr/bin/env python3
"""Where the `steps` example's instructions go, by loop and by kind of instruction: callgrind's
per-instruction counts (`--dump-instr=yes`) joined with `objdump -d`. The breakdown of README's
Speed section.

    cargo build --release --example steps
    python3 benches/callgrind/hot_loops.py L [f32 | implicit | ensemble8]

Runs `steps L 2000 ...` under callgrind. A loop is a run of consecutive instructions of one
function each executed at least once per 8 cylinders and step; each is printed with its
instructions per cylinder and step, then the kinds of instruction over all loops
(register copies `movapd`/`movaps` apart), and each function's own instructions (libc's
`memset` and `memcpy` included). STEPS and BIN as for `instructions.sh`.
"""
import collections
import os
import re
import subprocess
import sys
import tempfile


def counts(cg_out):
    """Self cost of every instruction address (callgrind's compressed positions), and of every
    function (libc's included)."""
    cost, by_fn, addr, call = collections.Counter(), collections.Counter(), 0, False
    names, fn = {}, None
    for line in open(cg_out):
        m = re.match(r"^(c?)fn=\((\d+)\)(?: (.*))?$", line.rstrip("\n"))
        if m:
            if m.group(3):
                names[m.group(2)] = m.group(3)  # a name is defined at its first use
            if not m.group(1):
                fn = names[m.group(2)]
            continue
        if line.startswith("calls="):
            call = True  # the next line is the callee's inclusive cost
            continue
        m = re.match(r"^(0x[0-9a-f]+|\+\d+|-\d+|\*)\s+\S+\s+(\d+)$", line.rstrip("\n"))
        if not m:
            continue
        a = m.group(1)
        if a.startswith("0x"):
            addr = int(a, 16)
        elif a[0] == "+":
            addr += int(a[1:])
        elif a[0] == "-":
            addr -= int(a[1:])
        if call:
            call = False
            continue
        cost[addr] += int(m.group(2))
        by_fn[fn] += int(m.group(2))
    return cost, by_fn


def disassembly(binary):
    """(function, address, mnemonic) of every instruction, in address order."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", binary],
                         capture_output=True, text=True, check=True).stdout
    fn = None
    for line in out.splitlines():
        m = re.match(r"^([0-9a-f]+) <(.*)>:", line)
        if m:
            fn = m.group(2)
            continue
        m = re.match(r"^\s+([0-9a-f]+):\s+(\S+)", line)
        if m:
            yield fn, int(m.group(1), 16), m.group(2)


def main():
    l = int(sys.argv[1])
    extra = sys.argv[2:]
    steps = int(os.environ.get("STEPS", "2000"))
    binary = os.path.realpath(os.environ.get("BIN", "target/release/examples/steps"))
    lanes = 8 if extra[:1] == ["ensemble8"] else 1
    with tempfile.NamedTemporaryFile(suffix=".callgrind") as f:
        subprocess.run(["valgrind", "--tool=callgrind", "--dump-instr=yes",
                        f"--callgrind-out-file={f.name}", binary, str(l), str(steps), *extra],
                       capture_output=True, check=True)
        cost, by_fn = counts(f.name)
    per = steps * l * lanes  # cylinder-steps
    floor = per / 8
    loops, kinds, prev = [], collections.Counter(), None
    for fn, addr, op in disassembly(binary):
        c = cost.get(addr, 0)
        if c < floor:
            prev = None
            continue
        if prev != fn:
            loops.append([fn, addr, 0])
        loops[-1][2] += c
        prev = fn
        kinds["register copy" if op in ("movapd", "movaps") else op] += c
    total = sum(n for *_, n in loops)
    print(f"L = {l} {' '.join(extra) or 'f64'}: hot loops {total / per:.1f} instructions per cylinder and step")
    for fn, addr, n in loops:
        print(f"  {n / per:6.1f}  {addr:#x}  {fn[:90]}")
    print("by function (all of its instructions, the set-up's included):")
    for fn, n in by_fn.most_common():
        if n / per >= 0.25:
            print(f"  {n / per:6.1f}  {fn[:90]}")
    print("hot loops by kind:")
    for op, n in kinds.most_common():
        if n / per >= 0.25:
            print(f"  {n / per:6.2f}  {op}")


main()
