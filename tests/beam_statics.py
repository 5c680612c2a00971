"""A frame's static solve with its beam section forces, shared by the strength tests."""

from __future__ import annotations

import numpy as np

from chassisfe.fe.beam import BeamBlock
from chassisfe.fe.beam_forces import section_forces
from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.fe.solvers import solve_static
from chassisfe.model.frame import Frame


def clamped_section_forces(frame: Frame, loads: dict, clamped, n: int):
    """The frame on 2-node beams x ``n`` per member, the ``clamped`` nodes fixed in all six
    DOFs, nodal ``loads`` (name -> 6 components): (model, beam block, section forces)."""
    model = frame_model(frame, MeshOptions(order=1, elements_per_member=n))
    for name in clamped:
        model.constraints.fix(model.node(name))
    F = np.zeros(model.n_dof)
    for name, f in loads.items():
        F[6 * model.node(name):6 * model.node(name) + 6] = f
    u = solve_static(model.stiffness(), F, model.reduction())
    block = next(b for b in model.blocks if isinstance(b, BeamBlock))
    return model, block, section_forces(block, u)
