"""The steering force along the rack in the steady skidpad (multibody car, Magic Formula slip
tyres) against the quasi-static state at the same accelerations (docs/loadcases.md), with the
tyres' aligning moment as modelled and switched off: is the missing aligning moment of the
quasi-static tyres why the two differ? Coarse test mesh as tests/test_critical.py.

    python benchmarks/rack_steering_force.py            # both, each in its own process
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def child(aligning_moment: bool) -> None:
    from chassisfe.analyses import critical, quasi_static
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd import tyre_force
    from chassisfe.model.loadcases import AccelerationState

    if not aligning_moment:
        formula = tyre_force.magic_formula

        def without_mz(*args, **kwargs):
            f = formula(*args, **kwargs)
            return dataclasses.replace(f, mz=np.zeros_like(np.asarray(f.mz)))
        tyre_force.magic_formula = without_mz
    coarse = dict(n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2))
    vehicle = load_vehicle(EXAMPLE)
    ds = critical.run(vehicle, critical.SkidpadOptions(**coarse)).dataset
    t = ds["time"].values
    w = t > t[-1] - 0.5                                  # the steady last 0.5 s
    state = AccelerationState("skidpad", ax=float(ds["accel_long"].values[w].mean()),
                              ay=float(ds["accel_lat"].values[w].mean()))
    qs = quasi_static.run(vehicle, (state,), coarse["mesh"]).cases[0]
    R = ds["chassis_rot"].values[w].reshape(-1, 3, 3)
    f = np.einsum("nji,npj->npi", R, ds["pickup_force"].values[w]).mean(axis=0)
    pick = [str(p) for p in ds["pickup"].values]
    rack = [pick.index(p) for p in ("RACK1", "RACK2")]
    f_qs = sum(np.asarray(qs.load_case.loads[p][:3]) for p in ("RACK1", "RACK2"))
    print(f"aligning moment {'on ' if aligning_moment else 'off'}: a_y {state.ay:.2f} m/s^2, "
          f"force along the rack (chassis y) on the chassis: multibody {f[rack].sum(0)[1]:.1f} N, "
          f"quasi-static {f_qs[1]:.1f} N")


def main() -> None:
    for on in (True, False):
        out = subprocess.run([sys.executable, __file__, "--child", "on" if on else "off"],
                             capture_output=True, text=True)
        if out.returncode:
            raise RuntimeError(out.stderr[-2000:])
        print(out.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    if "--child" in sys.argv:
        child(sys.argv[sys.argv.index("--child") + 1] == "on")
    else:
        main()
