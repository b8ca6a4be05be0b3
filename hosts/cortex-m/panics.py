#!/usr/bin/env python3
"""Panic paths left in a linked firmware image, attributed to the kernel's source lines.

Finds every call or branch to a panicking function of `core` (bounds checks, unwrap/expect,
overflow, slice index, RefCell borrow, formatted panic) in the disassembly of IMAGE, resolves
each call site's inlining chain with binutils' `addr2line -i` (the image carries debug line
tables), and prints one line per source line of the kernel (`src/` of the repository) with
the number of call sites and the panic kind; call sites outside the kernel are summed under
their own file. Exits 1 if any call site is in kernel code. Usage: `python3 panics.py IMAGE [IMAGE ...]` (after `cargo build --release`).
"""
import collections
import os
import re
import subprocess
import sys

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
KERNEL = os.path.join(ROOT, "src") + os.sep
SYSROOT = subprocess.run(["rustc", "--print", "sysroot"], capture_output=True, text=True,
                         check=True).stdout.strip()
HOST = re.search(r"host: (\S+)", subprocess.run(["rustc", "-vV"], capture_output=True,
                                                text=True, check=True).stdout).group(1)
OBJDUMP = os.path.join(SYSROOT, "lib", "rustlib", HOST, "bin", "llvm-objdump")
PANICKY = re.compile(r"panic|unwrap_failed|expect_failed|_fail\b|slice_index|overflow")
FUNC = re.compile(r"^[0-9a-f]+ <(.+)>:$")
CALL = re.compile(r"^\s*([0-9a-f]+):\s+(bl|b\.w|b|blx)\s+0x[0-9a-f]+ <([^>+]+)>")


def call_sites(image):
    """(address, callee) of every branch into a panicking function from a non-panicking one."""
    out = subprocess.run([OBJDUMP, "-d", "--no-show-raw-insn", "-C", image],
                         capture_output=True, text=True, check=True).stdout
    sites, current = [], ""
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            current = m.group(1)
            continue
        m = CALL.match(line)
        if m and PANICKY.search(m.group(3)) and not PANICKY.search(current) \
                and not current.startswith("core::"):
            sites.append((int(m.group(1), 16), m.group(3)))
    return sites


def frames(image, addresses):
    """The inlining chain (innermost first) of each address, as (function, file, line)."""
    if not addresses:
        return []
    args = ["addr2line", "-e", image, "-i", "-f", "-C"] + ["0x%x" % a for a in addresses]
    # one address per call: addr2line prints a variable number of lines per address with -i
    chains = []
    for a in addresses:
        text = subprocess.run(args[:6] + ["0x%x" % a], capture_output=True, text=True,
                              check=True).stdout.splitlines()
        chain = []
        for fn, loc in zip(text[0::2], text[1::2]):
            path, _, line = loc.partition(":")
            chain.append((fn, path, line.split(" ")[0]))
        chains.append(chain)
    return chains


def report(image):
    sites = call_sites(image)
    chains = frames(image, [a for a, _ in sites])
    kernel = collections.Counter()
    other = collections.Counter()
    for (_, callee), chain in zip(sites, chains):
        kind = callee.split("::")[-1]
        inside = [(fn, p, ln) for fn, p, ln in chain if os.path.realpath(p).startswith(KERNEL)]
        # a line 0 ("?") is code the compiler merged; the next kernel frame names the source
        inside = [f for f in inside if f[2] not in ("?", "0")] + inside
        if inside:
            fn, p, ln = inside[0]
            kernel[(os.path.relpath(os.path.realpath(p), ROOT) + ":" + ln, kind)] += 1
        else:
            outer = [p for _, p, _ in chain if p.startswith(ROOT)] or [chain[-1][1] if chain else "?"]
            other[(os.path.relpath(outer[0], ROOT) if outer[0].startswith(ROOT) else outer[0], kind)] += 1
    print("## %s: %d panic call sites, %d in kernel code" %
          (os.path.basename(image), len(sites), sum(kernel.values())))
    for (loc, kind), n in sorted(kernel.items()):
        print("kernel %s %s x%d" % (loc, kind, n))
    for (loc, kind), n in sorted(other.items()):
        print("outside %s %s x%d" % (loc, kind, n))
    return sum(kernel.values())


if __name__ == "__main__":
    total = 0
    for img in sys.argv[1:]:
        if img.endswith(".d"):  # cargo's dependency files beside the images
            continue
        total += report(img)
    # the kernel's own code must have none (README: panic paths)
    sys.exit(1 if total else 0)
