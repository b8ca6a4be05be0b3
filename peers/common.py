"""The loop every Python peer shares: read the cases, step each engine, sample omega', write
the results.

Units are the paper's reduced units, which are the engines' own units here: the cylinder's
mass m = 1, its radius R = 1, gravity g = 1 and the plane's speed v_p = 1, so forces are in
m g, time t' = t g / v_p, angular velocity omega' = omega R / v_p, and the moment of inertia
of a solid cylinder is I = m R^2 / 2 = 0.5. The frame is right-handed: x along the chain
(cylinder 1 at the left wall), y up, the plane moving towards +x; omega' is the
anticlockwise angular velocity, so a cylinder rolling on the plane without slip has
omega' = +1, as in the paper.

A peer module defines `SETTINGS` (name -> description) and `Chain(case, setting, dt)` with
`step()`, `omega()` (list of L floats), `walls()` (the normal forces N_0, N_L on the walls,
m g, of the last step) and `contact_forces()`: the last step's force (m g, world frame,
(F_x, F_y)) on each cylinder at its left contact, its right contact and its plane contact,
three lists of L pairs, each contact's impulse over dt as the engine reports it.
`velocities()` gives each cylinder's translational velocity (v'_x, v'_y), whose change over
the sampled step is reported beside the forces (the check that they are read back right in
the engine's own equations of motion). `paper_forces` maps them to the paper's N_k, T_k (k = 0..L), R_i, S_i (i = 1..L) by where
each contact sits on the cylinder, and nothing else (the checks of Eqs. (8)-(10) are in
`rollchain peers report`, host-tests/src/studies/peers/balance.rs). `main(peer, version, loop, SETTINGS, Chain)` runs the cases of
`cases.json` and writes `<out>.json`:

    {"peer", "version", "loop", "settings": {name: description},
     "runs": [{"case", "setting", "dt", "steps", "status", "omega": [[...] per sample],
               "n0", "nl", "seconds_per_step",
               "forces": [{"normal", "tangential", "reaction", "plane", "accel"} per sample
                          after the first: the step that ends there, with "translation":
                          [[dv'_x/dt', dv'_y/dt'] per cylinder]]}],
     "speed": [{"cylinders", "setting", "dt", "steps", "seconds_per_step", "status"}]}
"""

import json
import os
import sys
import time


def sample_stride(every, dt):
    """Steps between samples: `every / dt`, which the cases make a whole number."""
    n = round(every / dt)
    if n < 1 or abs(n * dt - every) > 1e-9 * every:
        raise ValueError(f"sample interval {every} is not a multiple of dt = {dt}")
    return n


def paper_forces(left, right, plane, before, after, dt, compression):
    """The paper's forces (host-tests/src/studies/peers/balance.rs) from the world-frame
    forces (F_x, F_y) on each cylinder at its left, right and plane contact: N_{i-1} = F_x and
    T_{i-1} = -F_y at the left contact (the neighbour on the left pushes along +x; T is the
    upward force on the cylinder to the left of the contact), N_i = -F_x and T_i = F_y at the
    right one, R_i = F_y and S_i = F_x at the plane; with d omega' / d t' as the step's
    (omega'(t + dt) - omega'(t)) / dt and C (m g) the case's compression. Contact k between cylinders k and k + 1 is read from
    cylinder k's side."""
    l = len(plane)
    return {"compression": compression,
            "normal": [left[0][0]] + [-right[i][0] for i in range(l)],
            "tangential": [-left[0][1]] + [right[i][1] for i in range(l)],
            "reaction": [p[1] for p in plane],
            "plane": [p[0] for p in plane],
            "accel": [(a - b) / dt for a, b in zip(after, before)]}


def run_case(Chain, case, setting, dt):
    """One run: omega' at every sample time of the case, the forces of the step that ends
    there, the wall forces at the end, and the wall-clock time per step of the stepping loop
    (sampling included: a copy of L floats before and after the sampled step, and the
    forces)."""
    stride = sample_stride(case["sample_every"], dt)
    n_samples = len(case["samples"])
    steps = stride * (n_samples - 1)
    run = {"case": case["name"], "setting": setting, "dt": dt, "steps": steps,
           "status": "ok", "omega": [], "n0": None, "nl": None, "seconds_per_step": None,
           "forces": []}
    try:
        chain = Chain(case, setting, dt)
        omega = [chain.omega()]
        forces = []
        start = time.perf_counter()
        for n in range(1, steps + 1):
            if n % stride == 0:
                before, v_before = chain.omega(), chain.velocities()
            chain.step()
            if n % stride == 0:
                omega.append(chain.omega())
                f = paper_forces(*chain.contact_forces(), before, omega[-1], dt,
                                 case["compression"])
                f["translation"] = [[(b[0] - a[0]) / dt, (b[1] - a[1]) / dt]
                                    for a, b in zip(v_before, chain.velocities())]
                forces.append(f)
        elapsed = time.perf_counter() - start
        n0, nl = chain.walls()
    except Exception as e:  # an engine's failure is a result, recorded
        run["status"] = f"error: {type(e).__name__}: {e}"
        return run
    if any(x != x for w in omega for x in w):
        run["status"] = "diverged: NaN"
    run.update(omega=omega, n0=n0, nl=nl, seconds_per_step=elapsed / max(steps, 1),
               forces=forces)
    return run


def run_speed(Chain, speed, setting):
    """Time per step of the speed scene at each length: `steps` steps from rest after
    `warmup` steps, timed as a whole; and, where the engine has its own loop of steps
    (`Chain.native_steps(n)`), the same steps in it, or else the cost of the Python loop alone
    (`Chain.loop_only(n)`: the loop with one trivial call into the engine per step)."""
    out = []
    for l, c in zip(speed["cylinders"], speed["compressions"]):
        case = dict(speed["scene"], cylinders=l, compression=c, omega0=[], name=f"speed L={l}")
        dt, steps = speed["dt"], speed["steps"]
        row = {"cylinders": l, "setting": setting, "dt": dt, "steps": steps,
               "seconds_per_step": None, "status": "ok"}
        try:
            chain = Chain(case, setting, dt)
            for _ in range(speed["warmup"]):
                chain.step()
            start = time.perf_counter()
            for _ in range(steps):
                chain.step()
            row["seconds_per_step"] = (time.perf_counter() - start) / steps
            for name in ("native_steps", "loop_only"):
                if hasattr(chain, name):
                    start = time.perf_counter()
                    getattr(chain, name)(steps)
                    row[name] = (time.perf_counter() - start) / steps
        except Exception as e:
            row["status"] = f"error: {type(e).__name__}: {e}"
        out.append(row)
    return out


def write_atomic(path, obj):
    """Writes `obj` as JSON to `path` through a temporary file, so that an interrupted run
    leaves no partial file."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(obj, f)
    os.replace(tmp, path)


def main(peer, version, loop, settings, Chain, supports=lambda case: True):
    """`python3 chain.py CASES.json OUT.json`: every case the engine can express (`supports`),
    in every setting and at every time step of the case; then the speed scene."""
    if len(sys.argv) != 3:
        sys.exit(f"usage: {sys.argv[0]} CASES.json OUT.json")
    with open(sys.argv[1]) as f:
        cases = json.load(f)
    result = {"peer": peer, "version": version, "loop": loop, "settings": settings,
              "runs": [], "speed": [], "unsupported": []}
    for case in cases["cases"]:
        if not supports(case):
            result["unsupported"].append(case["name"])
            continue
        for setting in settings:
            for dt in case["time_steps"]:
                run = run_case(Chain, case, setting, dt)
                print(f"{peer} {case['name']} {setting} dt {dt}: {run['status']}, "
                      f"{run['seconds_per_step']} s/step", file=sys.stderr, flush=True)
                result["runs"].append(run)
    for setting in settings:
        result["speed"] += run_speed(Chain, cases["speed"], setting)
    write_atomic(sys.argv[2], result)
