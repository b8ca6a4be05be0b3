#!/usr/bin/env python3
"""The footprint images, from one list: one image per float type, stepper and length, each a
file `src/bin/fp_<float>_<stepper>_<L>.rs` that calls `rollchain_firmware::footprint!` (see
`src/lib.rs`). `footprint.sh` measures their flash and static RAM.

    python3 images.py --write   # writes the files of the list, removes fp_* files off it
    python3 images.py --check   # exits 1 unless src/bin holds exactly the list's files
"""
import itertools
import pathlib
import sys

FLOATS = ["f32", "f64"]
STEPPERS = ["sign", "implicit", "regularized", "regularized_implicit"]
LENGTHS = [4, 16, 64]
BIN = pathlib.Path(__file__).parent / "src" / "bin"


def image(f, stepper, l):
    return (
        f"//! Footprint image: {stepper} stepper, {f}, L = {l} (written by `images.py`; see\n"
        f"//! `rollchain_firmware::footprint`).\n"
        "#![no_std]\n#![no_main]\n\n"
        f"rollchain_firmware::footprint!({f}, {l}, {stepper});\n"
    )


def wanted():
    return {
        BIN / f"fp_{f}_{s}_{l}.rs": image(f, s, l)
        for f, s, l in itertools.product(FLOATS, STEPPERS, LENGTHS)
    }


def main():
    want = wanted()
    have = set(BIN.glob("fp_*.rs"))
    if "--write" in sys.argv:
        for p in have - set(want):
            p.unlink()
        for p, text in want.items():
            p.write_text(text)
        return
    bad = [f"missing or stale: {p.name}" for p, t in want.items() if not p.exists() or p.read_text() != t]
    bad += [f"not in the list: {p.name}" for p in sorted(have - set(want))]
    for b in bad:
        print(b)
    if bad:
        sys.exit(1)
    print(f"{len(want)} footprint images: {len(FLOATS)} float types x {len(STEPPERS)} steppers x {len(LENGTHS)} lengths")


if __name__ == "__main__":
    main()
