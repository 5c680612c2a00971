"""The "add a manoeuvre" recipe of docs/architecture.md, followed in a test: a lane change (one
sine of front steer on the slip tyre) written here as one spec, registered by name, run
through the loads pipeline (``run_task``: the run and its distilled load cases) like every
manoeuvre of the registry, and checked against the kinematic bicycle model.

A steer delta(t) = delta0 sin(2 pi t / T) at speed v gives, at small lateral acceleration, a
yaw rate r = v delta / L (L the wheelbase), a heading psi = v delta0 T / (2 pi L)
(1 - cos(2 pi t / T)) that is back to zero after one period, and a lateral offset
y = v^2 delta0 T^2 / (2 pi L). At ~0.12 g the car's understeer (less yaw) and the lag of its
yaw response (a heading still growing at the end of the steer) move the offset by less than
20 % of the kinematic one (measured on the example: 1.02 of it, the peak heading 0.96, the
heading after the steer 8 % of its peak). Driven harder (1 g of ramp on the rear tyres, then
0.03 rad of steer at 5 m/s) the rear tyres lose their side force and the car spins: not a
lane change, and the run diverges with the springs on their stops.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

from chassisfe.analyses.loads import study as loads
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.kinematics.steering import rack_range, rack_travel_for_steer
from chassisfe.manoeuvres import registry
from chassisfe.manoeuvres.connector_turn import turn_variables
from chassisfe.manoeuvres.on_wheels import (ROLLING, acceleration_variables, contact_variables,
                                            prepare_wheels, straight_phases)
from chassisfe.manoeuvres.runner import Phase, SolverSettings
from chassisfe.manoeuvres.straight_line import StraightLine
from chassisfe.manoeuvres.wheel_turn import TURN_NEWTON

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"


# --- the recipe's one file: the spec ----------------------------------------------------------

@dataclass(frozen=True)
class LaneChange(StraightLine):
    """One sine of mean front steer, amplitude ``steer`` (rad, + right first) over ``period``
    (s) after the approach, then ``settle`` s straight; steps of ``step`` (s). Resolved on the
    vehicle: the tyre set and ``rack``, the rack travel of that steer (the calibration)."""

    steer: float = 0.02
    period: float = 1.5
    settle: float = 0.2
    step: float = 0.01
    newton: SolverSettings = TURN_NEWTON
    rack: float = 0.0
    name: ClassVar[str] = "lane change"

    def resolve(self, vehicle):
        s = vehicle.require_suspension()
        left = next(c for c in s.corners if c.steered and c.side < 0)
        right = next(c for c in s.corners if c.steered and c.side > 0)
        lo, hi = rack_range(left, right, s.rack.travel)
        rack = rack_travel_for_steer(left, right, self.steer, 0.99 * min(-lo, hi))
        return replace(super().resolve(vehicle), rack=rack)

    @property
    def steer_start(self) -> float:
        return self.hold_end

    def rack_at(self, t: float) -> float:
        s = (t - self.steer_start) / self.period
        return self.rack * math.sin(2 * math.pi * s) if 0.0 < s < 1.0 else 0.0

    def prepare(self, vm, record) -> None:
        prepare_wheels(vm, record, self.tyre)

    def phases(self, vm, record) -> list[Phase]:
        end = self.steer_start + self.period + self.settle
        return [*straight_phases(self, vm, record, self.rack_at),
                Phase("lane change", self.steer_start, end, self.step, ROLLING)]

    def variables(self, vm, record) -> dict:
        out = turn_variables(vm, record, self.rack_at)
        out.update(contact_variables(vm, record, self.tyre, self.ramp_start))
        out.update(acceleration_variables(record))
        return out

    def events(self, vm, record) -> list:
        return []

    def attributes(self, record) -> dict:
        return {"steer_rad": self.steer, "period_s": self.period, "rack_m": self.rack}

    def summary(self, record) -> dict:
        """The lateral offset and the heading after the steer, and the peak heading."""
        ds = record.dataset
        t = ds["time"].values
        x, v = ds["chassis_x"].values, ds["chassis_v"].values
        i0 = int(np.searchsorted(t, self.steer_start))
        i1 = int(np.searchsorted(t, self.steer_start + self.period))
        heading = np.arctan2(v[:, 1], v[:, 0])
        return {"speed_m_per_s": float(np.hypot(*v[i0, :2])),
                "lateral_offset_m": float(x[i1, 1] - x[i0, 1]),
                "heading_end_rad": float(heading[i1] - heading[i0]),
                "heading_peak_rad": float(np.max(np.abs(heading[i0:i1] - heading[i0])))}


# --- the test ---------------------------------------------------------------------------------

@pytest.mark.slow
def test_a_lane_change_added_by_the_recipe_runs_through_loads(monkeypatch):
    pytest.importorskip("exudyn")
    # the recipe's second file: one line in the registry (here for the test only)
    monkeypatch.setitem(registry.MANOEUVRES, "lane-change", registry.ManoeuvreSpec(
        "lane-change", LaneChange, steady=lambda m: (m.steer_start + 0.25 * m.period,)))
    vehicle = load_vehicle(EXAMPLE)
    tasks = loads.make_tasks(["lane-change"], None, {
        "speed": 10.0, "ramp_time": 2.0, "hold_time": 0.1, "n_modes": 10,
        "mesh": MeshOptions(order=1, elements_per_member=2)})
    loads.check_tasks(vehicle, tasks)                  # resolved on the car before the run
    done = loads.run_task(vehicle, tasks[0])
    assert not done.error, done.traceback
    cases = done.distilled.cases
    assert cases and all(c.case.name.startswith("lane-change") for c in cases)

    summary = done.distilled.summary                   # the run's summary.json part
    assert summary["completed"] and summary["manoeuvre"] == "lane change"
    m = LaneChange(speed=10.0).resolve(vehicle)
    wheelbase = vehicle.require_suspension().wheelbase()
    v = summary["speed_m_per_s"]
    kinematic = v ** 2 * m.steer * m.period ** 2 / (2 * math.pi * wheelbase)
    ratio = summary["lateral_offset_m"] / kinematic
    assert 0.8 < ratio < 1.2, (summary, kinematic)
    # the heading comes back: a lane change, not a turn
    assert abs(summary["heading_end_rad"]) < 0.2 * summary["heading_peak_rad"], summary
