"""The chain in MuJoCo (DeepMind's engine, `mujoco` from PyPI): soft contacts solved as a
convex optimisation at every step (Newton by default), elliptic or pyramidal friction cones.

The model (reduced units m = R = g = v_p = 1; frame and signs: peers/common.py). MuJoCo's
world is three-dimensional with gravity along -z, so the chain lies in its x-z plane: x along
the chain, z up, each cylinder's axis along y.
* cylinder i: a body with slide joints along x and z and a hinge about -y (so that its
  velocity is omega' anticlockwise as seen with x to the right and z up), inertia
  I_yy = 0.5 (a solid cylinder; the other two diagonal entries only need to be positive, as
  the joints allow no other rotation), and a sphere of radius R as its collision geometry:
  in the x-z plane the sphere's profile is the cylinder's, and sphere-sphere, sphere-box
  contacts are single points computed in closed form;
* the moving plane: a long thin box on a body with a slide joint along x, of mass 1e6, its
  velocity set to v_p = 1 before every step (within a step the contact impulses change it by
  some 1e-8; a mass of 1e12, which would make that 1e-14, ruins the solver's conditioning:
  the chain flies apart);
* the walls: boxes; a pushed wall is a body on a slide joint along x with a force C on it.
  Left control: the left wall is pushed, the right one fixed. Total control: both walls on
  slide joints, the right one's coordinate tied to minus the left one's by a joint equality
  (a lever), the force C on the left one, so that C = N_0 + N_L at rest;
* each contact an explicit pair with its own coefficient (condim 3), default geometry
  collisions off.

Settings:
* default: MuJoCo's defaults: Newton solver, tolerance 1e-8, 100 iterations, pyramidal
  cones, soft contacts (solref 0.02 1, solimp 0.9 0.95 0.001), impratio 1, Euler integrator;
* accurate: elliptic cones, impratio 100 (friction 100 times stiffer than the normal
  direction), stiff contacts (solref timeconst 2 dt, the stiffest MuJoCo accepts, and solimp
  0.99 0.999), tolerance 1e-17 and 1000 iterations: the best of a scan on Figs. 5 and 7 at
  dt = 0.01 (pyramidal or elliptic cones, impratio 1 to 1000, noslip_iterations 0 or 100,
  solref 2 dt or direct stiffness 1e6; noslip made the locks worse, direct stiffness
  diverged). The tolerance is MuJoCo's relative one, scaled by the mean of the mass
  matrix's diagonal, which the plane's mass makes 1e5: at 1e-12 Newton stopped after a few
  iterations with its own momentum balance, M qacc = qfrc_smooth + qfrc_constraint, off by
  up to 0.8 m g on the cylinders (the forces read back disagreed with the motion); at 1e-17
  it holds to 1e-10 in as many iterations and the same time (omega' barely changes: the
  errors are the contact model's). None comes near the exact motion where a plane contact slides: MuJoCo's convex
  contact model lets a sliding contact push its bodies apart (a normal velocity that grows
  with the slip), so a cylinder whose plane contact slides hops, and the chain's contacts
  open and close.
"""

import mujoco
import numpy as np
import common

R = 1.0
BELT_MASS = 1e6
# contacts act below this distance (MuJoCo leaves a contact at distance exactly 0 out)
MARGIN = 'margin="1e-6"'

SETTINGS = {
    "default": "Newton, tolerance 1e-8, 100 iterations, pyramidal cones, solref 0.02 1, "
               "solimp 0.9 0.95 0.001, impratio 1, Euler",
    "accurate": "Newton, tolerance 1e-17, 1000 iterations, elliptic cones, impratio 100, "
                "solref 2 dt 1, solimp 0.99 0.999 0.001, Euler",
}


def model_xml(case, setting, dt):
    """The MJCF of `case` (module docs)."""
    l, mu, mup, muw = case["cylinders"], case["mu"], case["mu_plane"], case["mu_wall"]
    x_right = 2.0 * l * R
    total = case["control"] == "total"
    if setting == "accurate":
        opt = (f'<option timestep="{dt}" gravity="0 0 -1" cone="elliptic" impratio="100" '
               f'tolerance="1e-17" iterations="1000"/>')
        sol = f'solref="{2 * dt} 1" solimp="0.99 0.999 0.001"'
    else:
        opt = f'<option timestep="{dt}" gravity="0 0 -1"/>'
        sol = ""
    bodies = []
    for i in range(l):
        bodies.append(f'''
    <body name="c{i}" pos="{(2 * i + 1) * R} 0 {R}">
      <joint name="x{i}" type="slide" axis="1 0 0"/>
      <joint name="z{i}" type="slide" axis="0 0 1"/>
      <joint name="w{i}" type="hinge" axis="0 -1 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.5 0.5 0.5"/>
      <geom name="g{i}" type="sphere" size="{R}" contype="0" conaffinity="0"/>
    </body>''')
    left = f'''
    <body name="left" pos="{-0.5 * R} 0 {R}">
      <joint name="sl" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wl" type="box" size="{0.5 * R} {2 * R} {2 * R}" contype="0" conaffinity="0"/>
    </body>'''
    if total:
        right = f'''
    <body name="right" pos="{x_right + 0.5 * R} 0 {R}">
      <joint name="sr" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wr" type="box" size="{0.5 * R} {2 * R} {2 * R}" contype="0" conaffinity="0"/>
    </body>'''
        equality = f'<equality><joint joint1="sr" joint2="sl" polycoef="0 -1 0 0 0" {sol}/></equality>'
    else:
        right = (f'<geom name="wr" type="box" pos="{x_right + 0.5 * R} 0 {R}" '
                 f'size="{0.5 * R} {2 * R} {2 * R}" contype="0" conaffinity="0"/>')
        equality = ""
    belt = f'''
    <body name="belt" pos="0 0 {-0.5 * R}">
      <joint name="sb" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="{BELT_MASS}" diaginertia="1 1 1"/>
      <geom name="plane" type="box" size="1e4 {2 * R} {0.5 * R}" contype="0" conaffinity="0"/>
    </body>'''
    pairs = []
    for i in range(l):
        pairs.append(f'<pair geom1="g{i}" geom2="plane" condim="3" friction="{mup} {mup}" {MARGIN} {sol}/>')
    for i in range(l - 1):
        pairs.append(f'<pair geom1="g{i}" geom2="g{i + 1}" condim="3" friction="{mu} {mu}" {MARGIN} {sol}/>')
    wall = f'condim="3" friction="{muw} {muw}"' if muw > 0 else 'condim="1"'
    pairs.append(f'<pair geom1="g0" geom2="wl" {wall} {MARGIN} {sol}/>')
    pairs.append(f'<pair geom1="g{l - 1}" geom2="wr" {wall} {MARGIN} {sol}/>')
    return f'''<mujoco>
  {opt}
  <worldbody>{"".join(bodies)}{left}{right}{belt}
  </worldbody>
  <contact>{"".join(pairs)}</contact>
  {equality}
</mujoco>'''


class Chain:
    """The chain of `case` (peers/common.py) under `setting` at time step `dt`."""

    def __init__(self, case, setting, dt):
        self.l = l = case["cylinders"]
        self.model = mujoco.MjModel.from_xml_string(model_xml(case, setting, dt))
        self.data = mujoco.MjData(self.model)
        m, d = self.model, self.data
        dof = lambda name: m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)]
        self.w = [dof(f"w{i}") for i in range(l)]
        self.xz = [(dof(f"x{i}"), dof(f"z{i}")) for i in range(l)]
        omega0 = case["omega0"] or [0.0] * l
        for i in range(l):
            d.qvel[self.w[i]] = omega0[i]
        self.belt = m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "sb")]
        d.qfrc_applied[m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "sl")]] = \
            case["compression"]
        self.geom_left = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "wl")
        self.geom_right = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "wr")
        self.geom_plane = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "plane")
        self.geom_ball = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"g{i}"): i
                          for i in range(l)}

    def step(self):
        self.data.qvel[self.belt] = 1.0
        mujoco.mj_step(self.model, self.data)

    def native_steps(self, n):
        """`n` steps in MuJoCo's own loop (`mj_step` with `nstep`), for the speed table (the
        plane's velocity is not reset in between: its change over n steps is some n 1e-8)."""
        self.data.qvel[self.belt] = 1.0
        mujoco.mj_step(self.model, self.data, nstep=n)

    def omega(self):
        return [float(self.data.qvel[k]) for k in self.w]

    def velocities(self):
        return [(float(self.data.qvel[x]), float(self.data.qvel[z])) for x, z in self.xz]

    def contact_forces(self):
        """The last step's force (F_x, F_y) on each cylinder at its left, right and plane
        contact (peers/common.py): `mj_contactForce` gives the force of a contact in its frame
        (normal from geom1 to geom2, then the two tangents), the force that geom1 exerts on
        geom2 (MuJoCo adds it to geom2's body and subtracts it from geom1's); the world's x
        and z are the paper's x and y."""
        zero = (0.0, 0.0)
        out = {k: [zero] * self.l for k in ("left", "right", "plane")}
        f = np.zeros(6)
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            mujoco.mj_contactForce(self.model, self.data, k, f)
            world = np.asarray(c.frame).reshape(3, 3).T @ f[:3]
            for geom, other, sign in ((c.geom1, c.geom2, -1.0), (c.geom2, c.geom1, 1.0)):
                i = self.geom_ball.get(geom)
                if i is None:
                    continue
                j = self.geom_ball.get(other)
                which = ("plane" if other == self.geom_plane
                         else "left" if other == self.geom_left or (j is not None and j < i)
                         else "right")
                fx, fy = out[which][i]
                out[which][i] = (fx + sign * world[0], fy + sign * world[2])
        return out["left"], out["right"], out["plane"]

    def walls(self):
        """N_0 and N_L (m g): the normal force of the last step's wall contacts."""
        n0 = nl = 0.0
        f = np.zeros(6)
        for k in range(self.data.ncon):
            c = self.data.contact[k]
            if self.geom_left in (c.geom1, c.geom2) or self.geom_right in (c.geom1, c.geom2):
                mujoco.mj_contactForce(self.model, self.data, k, f)
                if self.geom_left in (c.geom1, c.geom2):
                    n0 += f[0]
                else:
                    nl += f[0]
        return n0, nl


if __name__ == "__main__":
    common.main("mujoco", mujoco.__version__, "Python loop over mj_step (C)", SETTINGS, Chain)
