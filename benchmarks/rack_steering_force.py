"""The steering force along the rack in the steady skidpad (multibody car, Magic Formula slip
tyres) against the quasi-static state at the same accelerations (docs/loadcases.md), with the
tyres' aligning moment as modelled and switched off in both (the quasi-static state with the
steering held, the tyres at their real contact points: analyses/loads/quasi_static.py). A study,
not a speed measurement.

At ``chassisfe skidpad``'s defaults (3-node beams x 4 per member, 20 fixed-interface modes;
the quasi-static state on the same mesh); ``--coarse`` gives the coarse test mesh of
tests/test_critical.py (2-node x 2 per member, 10 modes), the setting of the figures in
docs/loadcases.md (before issue 28).

    python benchmarks/rack_steering_force.py    # R = 9.125, 15, 20 m, each in its own process
    python benchmarks/rack_steering_force.py --coarse --json OUT
                                # default: benchmarks/results/rack_steering_force[_coarse].json

The gap between the two is the steer angle's (the multibody wheels are steered by L / R plus
their slip angles, the quasi-static ones straight ahead): it falls in proportion to 1 / R.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from conditions import Run, json_path, parser

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def child(aligning_moment: bool, radius: float | None = None, coarse: bool = False) -> None:
    from chassisfe.manoeuvres.simulate import simulate
    from chassisfe.manoeuvres.skidpad import SkidpadOptions
    from chassisfe.analyses.loads import quasi_static
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.manoeuvres.tyres import force as tyre_force
    from chassisfe.model.loadcases import AccelerationState

    if not aligning_moment:
        formula = tyre_force.magic_formula

        def without_mz(*args, **kwargs):
            f = formula(*args, **kwargs)
            return dataclasses.replace(f, mz=np.zeros_like(np.asarray(f.mz)))
        tyre_force.magic_formula = without_mz
    model = (dict(n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2)) if coarse
             else dict(n_modes=20, mesh=MeshOptions(order=2, elements_per_member=4)))   # CLI
    vehicle = load_vehicle(EXAMPLE)
    options = SkidpadOptions(**model, **({} if radius is None else {"radius": radius}))
    ds = simulate(vehicle, options).dataset
    t = ds["time"].values
    w = t > t[-1] - 0.5                                  # the steady last 0.5 s
    state = AccelerationState("skidpad", ax=float(ds["accel_long"].values[w].mean()),
                              ay=float(ds["accel_lat"].values[w].mean()))
    vm = quasi_static.state_model(vehicle, model["mesh"], "held")
    qs = quasi_static.solve_state(vm, state, aligning=aligning_moment)
    R = ds["chassis_rot"].values[w].reshape(-1, 3, 3)
    f = np.einsum("nji,npj->npi", R, ds["pickup_force"].values[w]).mean(axis=0)
    pick = [str(p) for p in ds["pickup"].values]
    rack = [pick.index(p) for p in ("RACK1", "RACK2")]
    f_qs = sum(np.asarray(qs.load_case.loads[p][:3]) for p in ("RACK1", "RACK2"))
    wheel = {str(c): float(ds["tyre_fz"].sel(corner=c).values[w].mean())
             for c in ds["corner"].values}
    print(json.dumps({"radius": options.radius, "aligning": aligning_moment, "ay": state.ay,
                      "rack_mbd": float(f[rack].sum(0)[1]), "rack_qs": float(f_qs[1]),
                      "wheel_mbd": wheel, "wheel_qs": qs.wheel_load}))


def main(argv: list[str] | None = None, radii=(9.125, 15.0, 20.0)) -> None:
    ap = parser(__doc__, "rack_steering_force")
    ap.add_argument("--child", nargs=2, metavar=("ON", "R"), help=argparse.SUPPRESS)
    ap.add_argument("--coarse", action="store_true",
                    help="the coarse test mesh (2-node x 2, 10 modes) of docs/loadcases.md")
    args = ap.parse_args(argv)
    if args.child is not None:                   # one case in this process
        child(args.child[0] == "on", float(args.child[1]), args.coarse)
        return
    path = json_path(args, "rack_steering_force", "coarse" if args.coarse else "")
    run = Run("rack_steering_force")
    rows = []
    for radius, on in [(r, True) for r in radii] + [(radii[0], False)]:
        out = subprocess.run([sys.executable, __file__, "--child", "on" if on else "off",
                              str(radius)] + (["--coarse"] if args.coarse else []),
                             capture_output=True, text=True)
        if out.returncode:
            raise RuntimeError(out.stderr[-2000:])
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
    print("R m   M_z  a_y m/s^2  rack MBD N  rack QS N  gap N  wheel loads MBD / QS N")
    for r in rows:
        loads = ", ".join(f"{c} {r['wheel_mbd'][c]:.0f}/{r['wheel_qs'][c]:.0f}"
                          for c in r["wheel_mbd"])
        print(f"{r['radius']:6.3f} {'on ' if r['aligning'] else 'off'} {r['ay']:9.2f} "
              f"{r['rack_mbd']:11.1f} {r['rack_qs']:10.1f} {r['rack_mbd'] - r['rack_qs']:6.1f}"
              f"  {loads}")
    on = [r for r in rows if r["aligning"]]
    slope, gap0 = np.polyfit([1 / r["radius"] for r in on],
                             [r["rack_mbd"] - r["rack_qs"] for r in on], 1)
    print(f"gap = {gap0:.1f} N + {slope:.0f} N m / R: straight ahead (R -> inf) {gap0:.1f} N")
    run.write(path, {"coarse": args.coarse, "rows": rows, "gap_slope_n_m": float(slope),
                     "gap_straight_n": float(gap0)})


if __name__ == "__main__":
    main()
