"""The chain in Siconos (INRIA's nonsmooth-dynamics platform, Debian's python3-siconos):
Moreau-Jean time stepping with a frictional-contact problem solved at every step.

The model (reduced units m = R = g = v_p = 1, I = 0.5; frame and signs: peers/common.py):
* cylinder i: a LagrangianLinearTIDS with q = (x, y, theta), M = diag(1, 1, 0.5), weight
  fExt = (0, -1, 0), at x = (2 i - 1) R, y = R;
* the moving plane: a one-dof body (its position along x) whose velocity is held at v_p = 1
  by a BoundaryCondition (the stock DiskPlanR is a fixed line);
* a wall pushed by a force: a one-dof body with fExt = C (a piston). Left control (N_0 = C):
  the piston is the left wall at x = s, the right wall fixed at X = 2 L R. Total control
  (N_0 + N_L = C): one body s carries both walls, the left at x = s and the right at
  x = X - s, a lever, so that its equation of motion reads m_w s'' = C - N_0 - N_L;
* every contact a LagrangianLinearTIR y = H q + b (normal gap, then tangential velocity)
  with NewtonImpactFrictionNSL(e = 0, e_t = 0, mu): the stock DiskDiskR and DiskPlanR
  relations are these same gaps, but between bodies whose state is (x, y, theta) alone, so
  a moving plane or a pushed wall is written out as the linear relation it is.

Settings:
* default: Siconos' defaults: FrictionContact(2) with NSGS at tolerance 1e-4 and 1000
  iterations, dense storage, contact activation threshold 0, MoreauJeanOSI(theta = 0.5);
* accurate: NSGS at tolerance 1e-12 and 1e5 iterations, sparse-block storage, activation
  threshold 1e-10 (at 0 a contact whose gap rounds positive drops out for a step).
"""

import numpy as np
import siconos.kernel as sk
import siconos.numerics as sn
import common

R = 1.0
WALL_MASS = 1.0  # the pushed wall's mass (m): immaterial while the chain stays closed

SETTINGS = {
    "default": "FrictionContact(2): NSGS, tolerance 1e-4, 1000 iterations, dense storage; "
               "activation threshold 0; MoreauJeanOSI(0.5)",
    "accurate": "NSGS, tolerance 1e-12, 1e5 iterations, sparse-block storage; "
                "activation threshold 1e-10; MoreauJeanOSI(0.5)",
}


def contact(H, b, mu):
    """A frictional contact y = H q + b: normal gap, then tangential velocity; the
    interaction and its H (the generalized impulse on the bodies is H^T lambda)."""
    H = np.array(H, dtype=float)
    rel = sk.LagrangianLinearTIR(H, np.array(b, dtype=float))
    return sk.Interaction(sk.NewtonImpactFrictionNSL(0.0, 0.0, mu, 2), rel), H


class Chain:
    """The chain of `case` (peers/common.py) under `setting` at time step `dt`."""

    def __init__(self, case, setting, dt):
        l, mu, mup, muw = case["cylinders"], case["mu"], case["mu_plane"], case["mu_wall"]
        c = case["compression"]
        omega0 = case["omega0"] or [0.0] * l
        x_right = 2.0 * l * R
        self.dt = dt
        self.nsds = nsds = sk.NonSmoothDynamicalSystem(0.0, 1e9)
        self.disks = []
        for i in range(l):
            d = sk.LagrangianLinearTIDS([(2 * i + 1) * R, R, 0.0], [0.0, 0.0, omega0[i]],
                                        np.diag([1.0, 1.0, 0.5 * R * R]))
            d.setFExtPtr(np.array([0.0, -1.0, 0.0]))
            nsds.insertDynamicalSystem(d)
            self.disks.append(d)
        belt = sk.LagrangianLinearTIDS([0.0], [1.0], np.eye(1))
        belt.setBoundaryConditions(sk.BoundaryCondition([0], [1.0]))
        nsds.insertDynamicalSystem(belt)
        wall = sk.LagrangianLinearTIDS([0.0], [0.0], WALL_MASS * np.eye(1))
        wall.setFExtPtr(np.array([c]))
        nsds.insertDynamicalSystem(wall)
        # every contact with where its force is read: (interaction, H, [(list, cylinder,
        # first column of that cylinder in H)]), the lists those of contact_forces()
        self.links = []

        def link(inter_h, reads, *bodies):
            nsds.link(inter_h[0], *bodies)
            self.links.append((*inter_h, reads))
            return inter_h[0]

        for i, d in enumerate(self.disks):
            link(contact([[0, 1, 0, 0], [1, 0, R, -1]], [-R, 0], mup), [("plane", i, 0)],
                 d, belt)
        for i, (a, b) in enumerate(zip(self.disks, self.disks[1:])):
            link(contact([[-1, 0, 0, 1, 0, 0], [0, -1, -R, 0, 1, -R]], [-2 * R, 0], mu),
                 [("right", i, 0), ("left", i + 1, 3)], a, b)
        first, last = self.disks[0], self.disks[-1]
        self.left = link(contact([[1, 0, 0, -1], [0, 1, -R, 0]], [-R, 0], muw),
                         [("left", 0, 0)], first, wall)
        if case["control"] == "total":
            self.right = link(contact([[-1, 0, 0, -1], [0, 1, R, 0]], [x_right - R, 0], muw),
                              [("right", l - 1, 0)], last, wall)
        else:
            self.right = link(contact([[-1, 0, 0], [0, 1, R]], [x_right - R, 0], muw),
                              [("right", l - 1, 0)], last)
        self.sim = self.simulation(setting)
        self.pending = False

    def simulation(self, setting):
        td = sk.TimeDiscretisation(0.0, self.dt)
        osi = sk.MoreauJeanOSI(0.5)
        fc = sk.FrictionContact(2, sn.SICONOS_FRICTION_2D_NSGS)
        if setting == "accurate":
            osi.setConstraintActivationThreshold(1e-10)
            fc.numericsSolverOptions().dparam[sn.SICONOS_DPARAM_TOL] = 1e-12
            fc.numericsSolverOptions().iparam[sn.SICONOS_IPARAM_MAX_ITER] = 100000
            fc.setMStorageType(sn.NM_SPARSE_BLOCK)
        sim = sk.TimeStepping(self.nsds, td, osi, fc)
        return sim

    def step(self):
        """One step: the previous step's `nextStep` (which advances the time and updates the
        contacts' index sets, resetting the impulses of contacts that leave them) and this
        one's `computeOneStep`, so that the impulses read back are those of the step just
        taken."""
        if self.pending:
            self.sim.nextStep()
        self.sim.computeOneStep()
        self.pending = True

    def loop_only(self, n):
        """The Python loop of `n` steps with one trivial call into Siconos each (the time the
        simulation would reach next), for the speed table: the loop's own cost."""
        for _ in range(n):
            self.sim.nextTime()

    def omega(self):
        return [float(d.velocity()[2]) for d in self.disks]

    def velocities(self):
        return [(float(d.velocity()[0]), float(d.velocity()[1])) for d in self.disks]

    def contact_forces(self):
        """The last step's force (F_x, F_y) on each cylinder at its left, right and plane
        contact (peers/common.py): the x and y rows of H^T lambda over dt for that cylinder's
        columns of the contact's H."""
        out = {k: [None] * len(self.disks) for k in ("left", "right", "plane")}
        for inter, H, reads in self.links:
            lam = np.asarray(inter.lambda_(1), dtype=float) / self.dt
            for which, i, col in reads:
                f = H[:, col:col + 2].T @ lam
                out[which][i] = (float(f[0]), float(f[1]))
        return out["left"], out["right"], out["plane"]

    def walls(self):
        """N_0 and N_L (m g): the normal impulses of the last step over dt."""
        return (float(self.left.lambda_(1)[0]) / self.dt, float(self.right.lambda_(1)[0]) / self.dt)


if __name__ == "__main__":
    import siconos
    version = "4.4.0"
    try:
        from importlib.metadata import version as v
        version = v("siconos")
    except Exception:
        pass
    common.main("siconos", version, "Python loop over TimeStepping.computeOneStep (C++)",
                SETTINGS, Chain)
