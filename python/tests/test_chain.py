"""The Python binding against the command-line program: the same scene, the same bits."""

import json
import os
import subprocess
import threading

import numpy as np
import pytest

import rollchain

ROLLCHAIN = os.environ.get("ROLLCHAIN", "target/release/rollchain")


def cli(*args):
    """The CLI's --json, or its one-line error (exit 1: a failed step)."""
    out = subprocess.run([ROLLCHAIN, "simulate", *args, "--json"], capture_output=True, text=True)
    if out.returncode == 1:
        return out.stderr.strip().removeprefix("error: ")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.parametrize("stepper", ["implicit", "sign"])
@pytest.mark.parametrize("control", ["total", "left"])
def test_run_equals_the_cli_bit_for_bit(stepper, control):
    """Fig. 7's chain (L = 4, mu = 0.4, mu' = 0.3, C = 1.4, dt' = 0.01), 600 steps: the last
    sample's omega', theta' and t' are the CLI's --json, exactly (float round trip); where the
    CLI's step fails, the binding raises StepError with the CLI's message."""
    chain = rollchain.Chain(4, 0.4, 0.3, control=control, compression=1.4, dt=0.01, stepper=stepper)
    ref = cli("--cylinders", "4", "--mu", "0.4", "--mu-plane", "0.3", f"--{control}", "1.4",
              "--dt", "0.01", "--steps", "600", "--stepper", stepper)
    if isinstance(ref, str):
        with pytest.raises(rollchain.StepError) as e:
            chain.run(600, every=100)
        assert str(e.value) == ref
        return
    r = chain.run(600, every=100)
    assert r["omega"].shape == (7, 4) and r["theta"].shape == (7, 4)
    assert list(r["omega"][-1]) == ref["omega"]
    assert list(r["theta"][-1]) == ref["theta"]
    assert r["t"][-1] == ref["t_end"]
    assert list(chain.omega) == ref["omega"] and chain.time == ref["t_end"]


def test_bad_parameters_are_value_errors_naming_them():
    with pytest.raises(ValueError, match="control"):
        rollchain.Chain(4, 0.4, 0.3, control="middle")
    with pytest.raises(ValueError, match="dt"):
        rollchain.Chain(4, 0.4, 0.3, dt=-1.0)


def test_threads_run_chains_side_by_side_with_the_same_bits():
    """Two threads, each its own chain (the GIL released while stepping): the same result as
    one chain run alone."""
    alone = rollchain.Chain(8, 0.4, 0.3, control="left", compression=0.5).run(20000, every=20000)["omega"][-1]
    out = [None, None]

    def work(k):
        out[k] = rollchain.Chain(8, 0.4, 0.3, control="left", compression=0.5).run(20000, every=20000)["omega"][-1]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for o in out:
        assert np.array_equal(o, alone)
