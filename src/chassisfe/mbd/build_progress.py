"""What the multibody build tells a progress display (:func:`mbd.vehicle.build_vehicle_mbd`'s
``progress(stage, done, total)``): its stages in order with their expected times, and the
bookkeeping of the stages run, skipped or replaced by a cache hit."""

from __future__ import annotations

from .cache import CACHED_STAGE


BUILD_STAGES = {"FE vehicle assembly": 0.35, "occupants": 0.04, "condensation": 0.04,
                "mode basis": 1.15, "exudyn assembly": 0.50}
"""The stages of :func:`build_vehicle_mbd` in order, each with its wall time (s) measured on
the example (default mesh, an empty reduction cache, 2.1 s in all; exudyn's import is part of
the first): the shares a progress display's first estimate of the remaining time starts
from. The FE assembly is the vehicle's FE model and the suspension's bodies; the occupants
their checks on the chassis; the condensation and the mode basis the chassis reduction
(``mbd/reduction.py``), which a cache hit replaces by :data:`CACHED_STAGE` (0.01 s); the
exudyn assembly the chassis body, the bodies, occupants, ground nodes and connectors and
``mbs.Assemble``. A rigid chassis has no mode basis."""
CACHED_STAGE_S = 0.02
BUILT = "built"                          #: the last progress call: done == total


class BuildProgress:
    """The build's ``progress(stage, done, total)`` calls: ``stage`` the one starting,
    ``done`` and ``total`` in expected seconds (:data:`BUILD_STAGES`; a stage not run is
    dropped from the total, an unplanned one added), and ``(BUILT, total, total)`` at the
    end."""

    def __init__(self, progress=None):
        self.progress = progress
        self.todo = dict(BUILD_STAGES)
        self.done, self.current = 0.0, 0.0

    def __call__(self, stage: str) -> None:
        order = list(BUILD_STAGES)
        if stage in order:                   # the stages before it not run: skipped
            for earlier in order[:order.index(stage)]:
                self.todo.pop(earlier, None)
        if stage == CACHED_STAGE:
            for replaced in ("condensation", "mode basis"):
                self.todo.pop(replaced, None)
        self.done += self.current
        self.current = self.todo.pop(stage, BUILD_STAGES.get(stage, CACHED_STAGE_S))
        if self.progress is not None:
            self.progress(stage, self.done, self.done + self.current + sum(self.todo.values()))

    def finish(self) -> None:
        self.done += self.current
        self.current = 0.0
        self.todo.clear()
        if self.progress is not None:
            self.progress(BUILT, self.done, self.done)
