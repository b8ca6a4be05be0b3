"""rollchain from Python: a chain of rigid cylinders on a moving plane with Coulomb friction.

Reduced units throughout (forces in m g, time in v_p / g, angular velocity in v_p / R).
"""

from ._rollchain import Chain, StepError

__all__ = ["Chain", "StepError"]
