"""The events that say a manoeuvre on the slip tyre ran another manoeuvre than the one asked
for (manoeuvres/straight_line.py, ``TARGET_SHARE``), on made-up histories: no run needed."""

from types import SimpleNamespace

import numpy as np
import xarray as xr

from chassisfe.manoeuvres.braking import BrakingOptions


def test_an_approach_short_of_its_speed_is_an_event():
    """``speed_not_reached`` (manoeuvres/straight_line.py) on a history whose chassis ends the
    hold at 7 m/s of the 10 asked (the rear wheels spinning at slip ratio 0.9), and none at
    9.6 m/s (inside the 95 %)."""
    spec = BrakingOptions(speed=10.0)
    t = np.linspace(0.0, spec.hold_end + 0.5, 400)

    def record(v_end):
        v = np.zeros((len(t), 3))
        v[:, 0] = np.interp(t, [spec.ramp_start, spec.ramp_start + spec.ramp_time], [0.0, v_end])
        slip = np.full((len(t), 4), 0.9)
        ds = xr.Dataset({"chassis_v": (("time", "xyz"), v),
                         "slip_ratio": (("time", "corner"), slip)},
                        coords={"time": t, "corner": ["LF", "RF", "LR", "RR"]})
        return SimpleNamespace(dataset=ds, extra={"axles": {"corners": {"rear": ("LR", "RR")}}})

    (event,) = spec.approach_events(record(7.0))
    assert event.kind == "speed_not_reached" and event.time == spec.hold_end
    assert "7.00 m/s" in event.detail and "30% short" in event.detail and "0.90" in event.detail
    assert spec.approach_events(record(9.6)) == []
