"""What the recorded loads leave of the chassis's Newton's law, shared by the manoeuvre tests."""

from __future__ import annotations

import numpy as np


def force_imbalance(ds, vm) -> np.ndarray:
    """(time, 3) pickups + occupants + drive + gravity - m a on the chassis (N, global): zero
    when every load on the chassis is recorded with its right sign."""
    m = vm.chassis_mass
    total = (ds["pickup_force"].values.sum(1) + ds["occupant_load"].values[:, :, :3].sum(1)
             + m * np.asarray(vm.options.gravity) - m * ds["chassis_a"].values)
    total[:, 0] += ds["drive_force"].values
    return total
