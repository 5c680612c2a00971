"""Free-free modal analysis of the chassis (thesis 5.1.2, Table 5.2)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from ...fe.mesh import MeshOptions
from ...fe.model import FEModel
from ...fe.solvers import solve_modes
from ...model.frame import Frame
from ...model.vehicle import Vehicle
from ...assembly.chassis import ChassisModel, build_chassis
from ...fe.classify import FREE_FREE_KINDS, classify, first_of_each, mode_shares
from .classified import ClassifiedModes


@dataclass
class ModalStudy(ClassifiedModes):
    """Free-free modes of a chassis with their names (``kind``) and the first of each kind."""

    chassis: ChassisModel
    timings: dict[str, float] = field(default_factory=dict)

    def fe_model(self) -> FEModel:
        return self.chassis.model


def run_free_free(source: Vehicle | Frame, n_modes: int = 20,
                  mesh: MeshOptions = MeshOptions(), name: str | None = None,
                  chassis: ChassisModel | None = None) -> ModalStudy:
    """First ``n_modes`` elastic free-free modes, rigid-body modes kept apart, classified;
    ``chassis``: the source's chassis already built with ``mesh`` (``build_chassis``; not
    changed), reused instead of built again."""
    t0 = time.perf_counter()
    chassis = chassis if chassis is not None else build_chassis(source, mesh)
    model = chassis.model
    K, M = model.stiffness(), model.mass()
    t1 = time.perf_counter()
    modes = solve_modes(K, M, n_modes, model.reduction(),
                        model.rigid_body_fields(about=model.centre_of_mass()),
                        labels=lambda i: model.labels[i])
    t2 = time.perf_counter()
    u = modes.shapes.reshape(model.n_nodes, 6, -1)[chassis.chassis_nodes, :3]
    shares = mode_shares(model.xyz[chassis.chassis_nodes], u)
    kinds = classify(shares, FREE_FREE_KINDS)
    first = first_of_each(kinds, modes.frequencies_hz, FREE_FREE_KINDS)
    variant = source.variant if isinstance(source, Vehicle) else "base"
    label = name or (source.name if isinstance(source, Vehicle) else "frame")
    return ModalStudy(label, variant, model.structural_mass(), modes, kinds, shares, first,
                      chassis, {"assemble_s": t1 - t0, "solve_s": t2 - t1,
                                "total_s": time.perf_counter() - t0})
