#!/usr/bin/env python3
"""Checks the hand-written include/rollchain.h against the code: every #define against the
constants of api/src/codes.rs and api/src/lib.rs, every prototype against the `extern "C"` function of
api/src/lib.rs (name, return type, parameter types and names). Exits 1 on any difference."""
import re
import sys
from pathlib import Path

here = Path(__file__).resolve().parent
header = (here / "include/rollchain.h").read_text()
codes = (here / "api/src/codes.rs").read_text()
lib = (here / "api/src/lib.rs").read_text()

RUST_TO_C = {
    "*mut RollchainChain": "rollchain_chain *",
    "*const RollchainChain": "const rollchain_chain *",
    "u32": "uint32_t",
    "u64": "uint64_t",
    "i32": "int",
    "f64": "double",
    "usize": "size_t",
    "*mut f64": "double *",
    "*mut u32": "uint32_t *",
    "*const core::ffi::c_char": "const char *",
}


def norm(t):
    t = re.sub(r"\s+", " ", t.strip())
    return re.sub(r"\s*\*\s*", " *", t).strip()


errors = []
# constants
rust_consts = dict(re.findall(r"pub const (ROLLCHAIN_\w+): i32 = (-?\d+);", codes))
rust_consts["ROLLCHAIN_CAPACITY"] = re.search(r"pub const CAPACITY: usize = (\d+);", lib).group(1)
c_consts = {k: v.strip("()") for k, v in re.findall(r"#define (ROLLCHAIN_\w+) \(?(-?\d+)\)?", header)}
for k in sorted(set(rust_consts) | set(c_consts)):
    if rust_consts.get(k) != c_consts.get(k):
        errors.append(f"{k}: code {rust_consts.get(k)}, header {c_consts.get(k)}")

# functions
rust_fns = {}
for name, params, ret in re.findall(
    r'pub (?:unsafe )?extern "C" fn (rollchain_\w+)\(([^)]*)\)(?:\s*->\s*([^{]+?))?\s*\{', lib
):
    ps = [p.strip() for p in params.split(",") if p.strip()]
    sig = [(p.split(":")[0].strip(), RUST_TO_C.get(norm(p.split(":", 1)[1]), "?" + p)) for p in ps]
    rust_fns[name] = (RUST_TO_C.get(norm(ret), "?" + ret) if ret else "void", sig)
c_fns = {}
body = re.sub(r"/\*.*?\*/", "", header, flags=re.S)
for ret, name, params in re.findall(r"([A-Za-z_][\w \*]*?)\s*\b(rollchain_\w+)\(([^)]*)\);", body):
    sig = []
    for p in [p.strip() for p in params.split(",") if p.strip() and p.strip() != "void"]:
        m = re.match(r"(.*?)(\w+)$", p)
        sig.append((m.group(2), norm(m.group(1))))
    c_fns[name] = (norm(ret), sig)
for name in sorted(set(rust_fns) | set(c_fns)):
    if rust_fns.get(name) != c_fns.get(name):
        errors.append(f"{name}: code {rust_fns.get(name)}, header {c_fns.get(name)}")

for e in errors:
    print("header mismatch:", e)
print(f"rollchain.h: {len(c_consts)} constants, {len(c_fns)} functions checked")
sys.exit(1 if errors else 0)
