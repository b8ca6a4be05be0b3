"""`python3 peers/check.py CASES.json ENGINE.json...`: fails (exit 1) when an engine did not
run a case it can express, in every setting and at every time step of the case, or when a
run broke (status "error: ..."): the model could not be built or the engine raised; or when
a run that went through reports its forces for other than every sample after the first, or
of another shape than the chain's (L + 1 contacts, L cylinders). An inexact or diverging run
("diverged: NaN") is a result and passes."""

import json
import sys


def forces_problems(peer, case, run):
    """What is wrong with the forces of a run that went through."""
    l, where = case["cylinders"], f"{peer}: {case['name']} {run['setting']} dt {run['dt']}"
    forces = run.get("forces", [])
    if len(forces) != len(case["samples"]) - 1:
        return [f"{where}: forces at {len(forces)} samples of {len(case['samples']) - 1}"]
    shape = {"normal": l + 1, "tangential": l + 1, "reaction": l, "plane": l, "accel": l,
             "translation": l}
    for f in forces:
        bad = [k for k, n in shape.items() if len(f.get(k, [])) != n]
        if bad:
            return [f"{where}: forces of the wrong length: {', '.join(bad)} (L = {l})"]
    return []


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: check.py CASES.json ENGINE.json...")
    with open(sys.argv[1]) as f:
        cases = json.load(f)["cases"]
    problems = []
    for path in sys.argv[2:]:
        with open(path) as f:
            eng = json.load(f)
        runs = {(r["case"], r["setting"], r["dt"]): r for r in eng["runs"]}
        for c in cases:
            if c["name"] in eng.get("unsupported", []):
                continue
            for s in eng["settings"]:
                for dt in c["time_steps"]:
                    r = runs.get((c["name"], s, dt))
                    if r is None:
                        problems.append(f"{eng['peer']}: no run of {c['name']} {s} dt {dt}")
                    elif r["status"].startswith("error"):
                        problems.append(f"{eng['peer']}: {c['name']} {s} dt {dt}: {r['status']}")
                    elif r["status"] == "ok" and len(r["omega"]) != len(c["samples"]):
                        problems.append(f"{eng['peer']}: {c['name']} {s} dt {dt}: "
                                        f"{len(r['omega'])} samples of {len(c['samples'])}")
                    elif r["status"] == "ok":
                        problems += forces_problems(eng["peer"], c, r)
        for row in eng["speed"]:
            if row["status"].startswith("error"):
                problems.append(f"{eng['peer']}: speed L = {row['cylinders']}: {row['status']}")
        print(f"{eng['peer']} {eng['version']}: {len(eng['runs'])} runs, "
              f"{len(eng.get('unsupported', []))} cases it cannot express")
    for p in problems:
        print(p, file=sys.stderr)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
