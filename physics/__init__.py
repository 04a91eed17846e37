"""geodetics.physics: an incompressible test body (and a gyroscope) moving on a sphere.

Implements Kovalchuk, Golubowska & Rozko, "Mechanics of incompressible test bodies moving
in Riemannian spaces" (eqNN below are the paper's equation labels).

Conventions (the single place where they are written down; README repeats them):

- Units: any consistent set; the paper's section 6 uses m = R = I = 1. Times in the
  model's unit, angles in radians (degrees only in printed tables and the viewer).
- Sphere: X = R (sin u cos v, sin u sin v, cos u) (eq05). u in [0, pi] is measured from
  the north pole (+z, u = 0); v is the longitude from +x towards +y. The paper's
  x = -cos u runs from -1 (north pole) to +1 (south pole).
- Internal configuration: phi = L(alpha) D(lam) R(beta)^-1 with L, D, R of eq24 (det 1).
  The body's frame is e_A = E_B phi^B_A with E_1 = E_u = (1/R) d/du (eq09) and
  E_2 = -E_v = -(1/(R sin u)) d/dv: the paper's drift eq22 (on which eq36 and eq55 rest)
  holds for this orientation (with +E_v of eq10, eq20 gives the opposite sign). So alpha
  and beta turn clockwise seen from outside the sphere, and alpha' - cos u v' (eq49) is
  the rotation rate relative to parallel transport. See :mod:`physics.frames`.
- Momenta are canonical (eq43-eq46): p_v = m C2, p_alpha = I C3, p_beta = I C4.
- Models: "incompressible" is eq55-eq58 (q = u, v, alpha, beta, lam; lam > 0);
  "gyroscope" is the purely gyroscopic body eq74-eq76 (q = u, v, alpha; lam = beta = 0).
- Angles are returned continuous in time; v jumps by +/- pi where the body passes
  through a pole (the chart must), while the position on the sphere stays smooth.
"""

from .batch import BatchTrajectory, simulate_batch
from .constants import Constants, constants
from .errors import SingularMotion
from .frames import body_frame, frame, position
from .hamiltonian import hamiltonian, internal_energy, translational_energy
from .initial import Feasibility, initial_state, internal_feasibility, translational_feasibility
from .params import MODELS, Params, State
from .simulate import simulate
from .trajectory import Trajectory

__all__ = [
    "MODELS",
    "BatchTrajectory",
    "Constants",
    "Feasibility",
    "Params",
    "SingularMotion",
    "State",
    "Trajectory",
    "body_frame",
    "constants",
    "frame",
    "hamiltonian",
    "initial_state",
    "internal_energy",
    "internal_feasibility",
    "position",
    "simulate",
    "simulate_batch",
    "translational_energy",
    "translational_feasibility",
]
