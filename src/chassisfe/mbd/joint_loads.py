"""exudyn's joint reactions as the loads they put on their two markers: the one place that
knows the sign and frame conventions of the outputs the recorder reads (``manoeuvres/history.py``).

Measured on standalone models with a known answer (a body on one joint under gravity,
tests/test_joint_loads.py) and read from the constraint equations of exudyn 1.13.6's
``ObjectJointGeneric``: a joint's generalized reaction on the bodies is ``s C_q^T lambda``
with ``s = +1`` after ``SolveStatic`` and ``s = -1`` after ``SolveDynamic`` (the dynamic
solver's multipliers carry the opposite sign), for forces and torques alike.

- **Force.** ``ObjectJointSpherical`` Force and ``ObjectJointGeneric`` ForceLocal are the
  translational multipliers (global for the spherical joint; marker 0's joint axes J0 for the
  generic one): ``s`` times them is the force on marker 1, minus that on marker 0.
- **Torque.** ``ObjectJointGeneric`` TorqueLocal is *not* a torque vector: it is the raw
  multipliers (lambda_3, lambda_4, lambda_5) of its rotation constraints, each a product of
  two joint axes, C_k = t_a0 . t_b1 (axis a of J0, axis b of marker 1's joint axes J1):

  ============================  =================================================
  constrained rotations         C_3, C_4, C_5 (a free axis's multiplier is zero)
  ============================  =================================================
  three (TRANSLATOR, BEAM,      t_z0 . t_y1,  t_z0 . t_x1,  t_x0 . t_y1
  the driver's coupling)
  two, free axis f (REVOLUTE,   t_f0 . t_l1 for each locked axis l
  CYLINDRICAL: f = x)
  one, locked axis l (UJOINT:   t_f1_0 . t_f2_1, f1 < f2 the free axes
  l = y)
  ============================  =================================================

  The variation of C_k under a rotation d theta_1 of marker 1 is d theta_1 . (t_b1 x t_a0),
  so the torque on marker 1 is ``s sum_k lambda_k (t_b1 x t_a0)`` and minus it on marker 0
  (both markers sit at one point). For three locked rotations that is J0 (l3, -l4, -l5)
  to first order, for a revolute about x J1 (0, l5, -l4): reading TorqueLocal as a vector
  in J0 swaps and flips components, and misses the joint's own rotation.
- ``ObjectConnectorRigidBodySpringDamper`` ForceLocal and TorqueLocal are the load on
  marker 0 in J0 axes, the same in both solvers; ``ObjectConnectorSpringDamper`` Force is
  tension times the unit vector from marker 0 to marker 1 (the force on marker 0).
"""

from __future__ import annotations

import numpy as np

#: ``s`` of the module docstring for what the recorder samples: the dynamic solve.
DYNAMIC_JOINT_SIGN = -1.0
#: The drive (``ObjectConnectorCoordinate``, ground coordinate to the chassis frame's x)
#: reports a force whose negative acts on the chassis (dynamic solve; measured by the x
#: balance of the chassis during the speed ramp, tests/test_distill.py).
DRIVE_SIGN = -1.0


def rotation_constraints(mask) -> list[tuple[int, int, int]]:
    """(k, a, b) per rotation constraint of an ``ObjectJointGeneric`` with
    ``constrainedAxes`` ``mask``: multiplier lambda_{3+k} of C = t_a0 . t_b1 (module
    docstring)."""
    rot = [int(m) for m in list(mask)[3:6]]
    n = sum(rot)
    if n == 3:
        return [(0, 2, 1), (1, 2, 0), (2, 0, 1)]
    if n == 2:
        free = rot.index(0)
        return [(k, free, k) for k in range(3) if k != free]
    if n == 1:
        locked = rot.index(1)
        f1, f2 = [k for k in range(3) if k != locked]
        return [(locked, f1, f2)]
    return []


def torque_on_marker1(multipliers, mask, J0, J1, sign: float = DYNAMIC_JOINT_SIGN
                      ) -> np.ndarray:
    """Torque (N m, global axes) an ``ObjectJointGeneric`` puts on its marker 1: ``s sum_k
    lambda_k (t_b1 x t_a0)`` (module docstring). ``multipliers`` (n, 3) its TorqueLocal,
    ``J0``, ``J1`` (n, 3, 3) the markers' rotation matrices (their joint axes as columns,
    global), ``sign`` the solver's ``s``."""
    lam = np.asarray(multipliers, dtype=float).reshape(-1, 3)
    J0 = np.asarray(J0, dtype=float).reshape(-1, 3, 3)
    J1 = np.asarray(J1, dtype=float).reshape(-1, 3, 3)
    out = np.zeros((len(lam), 3))
    for k, a, b in rotation_constraints(mask):
        out += lam[:, k, None] * np.cross(J1[:, :, b], J0[:, :, a])
    return sign * out
