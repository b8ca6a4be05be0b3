#!/usr/bin/env python3
"""The module graph of a crate, from its `use` declarations and `crate::`/`super::` paths: who
uses whom, its layers (a module uses only modules of lower layers), and every cycle.

    python3 scripts/module_cycles.py src                 # the kernel: exits 1 on a cycle
    python3 scripts/module_cycles.py host-tests/src --layers

A node is a file's module (`src/implicit/sweep.rs` is `implicit::sweep`). An edge `a -> b`
says that `a` names an item of `b`: a child naming its parent's items counts (a parent and a
child that use each other are a cycle), declaring a child (`mod b;`) does not. Names the crate
root re-exports (`crate::Chain`) resolve to the module they come from. A glob import of a
module of the crate (`use super::*`) hides what a module depends on, and is refused too.
"""
import os
import re
import sys


def module_of(root, path):
    rel = os.path.relpath(path, root)[: -len(".rs")].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return "::".join(rel) if rel else "crate"


def strip(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r'b?"(?:\\.|[^"\\])*"', '""', text)
    text = re.sub(r"'(?:\\.|[^'\\])'", "' '", text)
    return drop_tests(text)


def drop_tests(text):
    """Without its inline `#[cfg(test)] mod ... { ... }` blocks (a unit test's `use super::*`
    is the test's, not the module's)."""
    while True:
        m = re.search(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text)
        if not m:
            return text
        depth, i = 1, m.end()
        while depth and i < len(text):
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        text = text[: m.start()] + text[i:]


def expand(tree):
    """`a::{b, c::{d, e}}` -> ["a::b", "a::c::d", "a::c::e"]."""
    tree = re.sub(r"\s+", "", tree)
    depth, start, parts = 0, 0, []
    for i, ch in enumerate(tree):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(tree[start:i])
            start = i + 1
    parts.append(tree[start:])
    out = []
    for part in filter(None, parts):
        m = re.match(r"^(.*?)::\{(.*)\}$", part)
        if m and "{" not in m.group(1):
            out += [m.group(1) + "::" + p for p in expand(m.group(2))]
        elif part.startswith("{") and part.endswith("}"):
            out += expand(part[1:-1])
        else:
            out.append(re.sub(r"as\w+$", "", part) if "::" in part else part)
    return out


def resolve(path, here, modules, children, reexports):
    segs = [s for s in path.split("::") if s]
    if not segs:
        return None
    head, rest = segs[0], segs[1:]
    if head == "crate":
        base = []
    elif head == "super":
        base = here.split("::")[:-1] if here != "crate" else []
        while rest and rest[0] == "super":
            base, rest = base[:-1], rest[1:]
    elif head == "self":
        base = [] if here == "crate" else here.split("::")
    elif head in children.get(here, ()):
        base = ([] if here == "crate" else here.split("::")) + [head]
    else:
        return None  # another crate (core, libm, serde, ...)
    mod = base
    for s in rest:
        if "::".join(mod + [s]) in modules:
            mod = mod + [s]
        else:
            if not mod and s in reexports:
                return reexports[s]
            break
    return "::".join(mod) if mod else "crate"


def graph(root):
    files = []
    for d, _, names in os.walk(root):
        files += [os.path.join(d, n) for n in names if n.endswith(".rs")]
    modules, texts, children = {}, {}, {}
    for f in files:
        m = module_of(root, f)
        if os.path.basename(f) == "main.rs" and m == "crate" and os.path.dirname(f) != root:
            continue
        if os.path.relpath(f, root).startswith("bin" + os.sep):
            continue  # binaries are crates of their own
        modules[m] = f
        texts[m] = strip(open(f).read())
    for m, t in texts.items():
        children[m] = set(re.findall(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;", t, re.M))
    reexports = {}
    for tree in re.findall(r"\bpub\s+use\s+([^;]+);", texts.get("crate", "")):
        for p in expand(tree):
            segs = p.split("::")
            if segs[0] in children.get("crate", ()):
                reexports[segs[-1]] = segs[0]
    edges, globs = {m: set() for m in modules}, []
    for m, t in texts.items():
        paths = []
        for tree in re.findall(r"\buse\s+([^;]+);", t):
            paths += expand(tree)
        paths += re.findall(r"(?<![\w:])((?:crate|super)(?:::\w+)+)", t)
        for p in paths:
            target = resolve(p, m, modules, children, reexports)
            if target is None:
                continue
            if p.endswith("::*") and target in modules:
                globs.append((m, p))
            if target != m and m != "crate":
                edges[m].add(target)
    return edges, globs


def cycles(edges):
    """Strongly connected components of more than one node (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def layers(edges):
    level = {}

    def depth(v, seen=()):
        if v in level:
            return level[v]
        if v in seen:
            return 0
        level[v] = 1 + max((depth(w, seen + (v,)) for w in edges.get(v, ()) if w in edges), default=-1)
        return level[v]

    for v in edges:
        depth(v)
    return level


def main():
    root = sys.argv[1]
    edges, globs = graph(root)
    comps = cycles(edges)
    if "--layers" in sys.argv:
        level = layers(edges)
        for lv in range(max(level.values(), default=0) + 1):
            row = sorted(m for m in edges if level[m] == lv and m != "crate")
            if row:
                print(f"layer {lv}: " + ", ".join(row))
    if "--edges" in sys.argv:
        for m in sorted(edges):
            print(f"{m} -> {', '.join(sorted(edges[m])) or '-'}")
    for m, p in globs:
        print(f"glob import: {m} uses {p}")
    for c in comps:
        print("cycle: " + " <-> ".join(c))
    if comps or globs:
        sys.exit(1)
    print(f"{root}: {len(edges)} modules, no cycle, no glob import of the crate's modules")


if __name__ == "__main__":
    main()
