#!/usr/bin/env python3
"""Files over FILE_MAX lines and functions over FN_MAX lines (signature to closing brace) in the
given folders: the layout's limits (docs/architecture.md).

    python3 scripts/long_items.py src host-tests/src benches hosts   # exits 1 if any
"""
import os
import re
import sys

FILE_MAX, FN_MAX = 500, 120


def functions(lines):
    """(name, first line, length) of every `fn` whose body opens on its signature's last line."""
    out = []
    for i, line in enumerate(lines):
        m = re.match(r"^(\s*)(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?(?:unsafe\s+)?(?:extern\s+\"C\"\s+)?fn\s+(\w+)", line)
        if not m:
            continue
        indent = m.group(1)
        j = i
        while j < len(lines) and not lines[j].rstrip().endswith("{") and not lines[j].rstrip().endswith(";"):
            j += 1
        if j >= len(lines) or lines[j].rstrip().endswith(";"):
            continue
        k = j + 1
        while k < len(lines) and not re.match("^" + indent + r"\}", lines[k]):
            k += 1
        out.append((m.group(2), i + 1, k - i + 1))
    return out


def main():
    bad = 0
    for root in sys.argv[1:]:
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if x not in ("target", "node_modules")]
            for n in sorted(names):
                if not n.endswith(".rs"):
                    continue
                p = os.path.join(d, n)
                lines = open(p).read().split("\n")
                if len(lines) > FILE_MAX:
                    print(f"{p}: {len(lines)} lines (> {FILE_MAX})")
                    bad += 1
                for name, line, length in functions(lines):
                    if length > FN_MAX:
                        print(f"{p}:{line}: fn {name} is {length} lines (> {FN_MAX})")
                        bad += 1
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
