"""The thesis's straight-line speed step alone (6.1.2, Table 6.2): after the gravity settle the
chassis is driven forward, its speed rising linearly to ``speed`` over ``ramp_time`` and held for
``hold_time``; ground nodes free in U1, U2 (they slide with the car), pinned in U3, UR3.

The smallest manoeuvre of the contract (``manoeuvres/runner.py``): its phases and its summary.
The drive acts on the chassis frame at its centre of mass, so it pitches nothing: the check
of the thesis's Fig. 6.6 ("no apparent change" in pitch while accelerating).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..mbd.vehicle import TABLE_6_2, VehicleMBD
from .runner import Phase, RunRecord, SolverSettings, chassis_x0, speed_ramp
from .simulate import ManoeuvreOptions


@dataclass(frozen=True)
class SpeedStep(ManoeuvreOptions):
    """SI: ``step`` the fixed time step (5 per period of the 10 Hz body modes, as the bump)."""

    speed: float = 11.176
    ramp_time: float = 5.0
    hold_time: float = 1.0
    step: float = 0.02
    gravity_time: float = 1.0
    load_steps: int = 2
    solver: SolverSettings = SolverSettings()
    name: ClassVar[str] = "speed step"

    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        pass

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        vm.user["drive"] = speed_ramp(self.gravity_time, chassis_x0(vm), self.speed,
                                      self.ramp_time)
        vm.set_drive(True)
        t1 = self.gravity_time + self.ramp_time
        return [Phase("ramp", self.gravity_time, t1, self.step, TABLE_6_2),
                Phase("hold", t1, t1 + self.hold_time, self.step, TABLE_6_2)]

    def variables(self, vm, record) -> dict:
        return {}

    def events(self, vm, record) -> list:
        return []

    def attributes(self, record: RunRecord) -> dict:
        return {"speed_m_per_s": self.speed, "ramp_end_s": self.gravity_time + self.ramp_time}

    def summary(self, record: RunRecord) -> dict:
        """Speed reached, and pitch and spring travel at the end against the settled car."""
        ds = record.dataset
        v = np.linalg.norm(ds["chassis_v"].values[-1, :2]) if ds.sizes["time"] else np.nan
        change = (lambda x: float(x[-1] - x[0])) if ds.sizes["time"] else (lambda x: np.nan)
        return {"speed_m_per_s": self.speed, "final_speed_m_per_s": float(v),
                "pitch_change_deg": change(np.degrees(ds["pitch"].values)),
                "spring_dl_change_mm": {str(c): change(ds["spring_dl"].sel(corner=c).values)
                                        * 1e3 for c in ds["corner"].values}}
