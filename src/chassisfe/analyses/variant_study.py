"""One chassis variant's share of ``chassisfe study``: its chassis built once, then the static
twist (Table 4.1, on the suspension's connectors or the rigid spider, and on the spider too
for the thesis's comparison), the free-free modes and, with a suspension, the modes on it
(Table 5.7: no driver, no engine, 6.1), each timed (wall and CPU of this process).

The variants are independent, so the study runs them side by side on Dask
(:func:`study_variants` on ``analyses/cluster.forked_map``), each in a worker that returns
its results whole.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import partial

from ..assembly.chassis import build_chassis
from ..fe.mesh import MeshOptions
from ..model.vehicle import Vehicle
from .cluster import forked_map
from .modal import on_suspension as suspension_modal
from .modal.free_free import ModalStudy, run_free_free
from .statics import twist as twist_analysis

PHASES = ("chassis", "twist", "free_free_modes", "suspension_modes")


@contextmanager
def timed(wall: dict, phase: str, cpu: dict | None = None):
    """Add the wall time of the block to ``wall[phase]`` (s), and its CPU time (this process,
    all threads) to ``cpu[phase]``: on a shared machine the wall time includes the waits."""
    t, c = time.perf_counter(), time.process_time()
    try:
        yield
    finally:
        wall[phase] = wall.get(phase, 0.0) + time.perf_counter() - t
        if cpu is not None:
            cpu[phase] = cpu.get(phase, 0.0) + time.process_time() - c


@dataclass
class VariantStudy:
    """One variant's results: the twist on ``corner_model``, on the spider (None when that is
    the spider already), the free-free modes, the modes on the suspension (None without
    one), and the phases' wall and CPU times (s)."""

    variant: str
    twist: twist_analysis.TwistResult
    spider: twist_analysis.TwistResult | None
    free_free: ModalStudy
    on_suspension: object | None
    wall_s: dict[str, float] = field(default_factory=dict)
    cpu_s: dict[str, float] = field(default_factory=dict)


def expected_cost(vehicle: Vehicle) -> tuple[int, int]:
    """What orders the variants, largest first (the last to finish is then a small one): the
    shell panels (their shells are most of a panelled chassis's DOFs; the example's
    Semi-monocoque, 23 panels, takes 40 % of the study), then the frame's members."""
    return (len(vehicle.panels), len(vehicle.frame.members))


def study_variant(vehicle: Vehicle, n_modes: int, mesh: MeshOptions = MeshOptions()
                  ) -> VariantStudy:
    """The variant ``vehicle`` (``with_variant`` applied) through the module docstring's
    analyses; the chassis is built once and copied by each."""
    wall: dict[str, float] = {}
    cpu: dict[str, float] = {}
    corner_model: twist_analysis.TwistSupport = ("connectors" if vehicle.suspension is not None
                                                 else "spider")
    with timed(wall, "chassis", cpu):
        chassis = build_chassis(vehicle, mesh)
    with timed(wall, "twist", cpu):
        twist = twist_analysis.run(vehicle, twist_analysis.DEFAULT_LOADS, corner_model, mesh,
                                   chassis)
        spider = (twist_analysis.run(vehicle, twist_analysis.DEFAULT_LOADS, "spider", mesh,
                                     chassis) if corner_model != "spider" else None)
    with timed(wall, "free_free_modes", cpu):
        free = run_free_free(vehicle, n_modes, mesh, chassis=chassis)
    on_suspension = None
    if vehicle.suspension is not None:
        with timed(wall, "suspension_modes", cpu):
            on_suspension = suspension_modal.run(vehicle, n_modes, mesh, occupants=False,
                                                 chassis=chassis)
    return VariantStudy(vehicle.variant, twist, spider, free, on_suspension, wall, cpu)


def study_variants(variants: list[Vehicle], n_modes: int, workers: int = 2,
                   mesh: MeshOptions = MeshOptions()) -> list[VariantStudy]:
    """:func:`study_variant` of each (in the order given), side by side on ``workers``
    forked Dask workers (``cluster.forked_map``; 1: in this process), the largest by
    :func:`expected_cost` first."""
    order = sorted(range(len(variants)), key=lambda i: expected_cost(variants[i]),
                   reverse=True)
    done = forked_map(partial(study_variant, n_modes=n_modes, mesh=mesh),
                      [variants[i] for i in order], workers)
    return [done[order.index(i)] for i in range(len(variants))]
