#!/usr/bin/env python3
"""Make the SYNTHETIC twist-rig log of the fsae2012 example (no real car was measured).

The example car with the tubes of line group FRONT_FLOOR at E x 0.92 (an 8 % softer floor:
the known change) is twisted on the Table 4.1 rig (``analyses/statics/twist.py``, rigid spider) by a
smooth +-600 N load cycle over 8 s. Its four strain gauges (the channel map beside this
script) and the load cell are sampled at 50 Hz with Gaussian noise (2 microstrain on each gauge,
2 N on the load cell) and written as a MoTeC i2 CSV export whose clock starts at 3.2173 s,
with four channels the map does not name (a rig temperature in C, the bridge excitation in V,
the actuator position in mm, a sample count in #), as a rig logger writes them.

    python examples/fsae2012/logs/make_twist_log.py          # rewrites twist_rig_synthetic.csv

The output depends only on the constants below (seeded noise, fixed number formats), so the
committed file can be compared with a fresh run (tests/test_bundled_log.py). Then:

    chassisfe correlate examples/fsae2012 --log examples/fsae2012/logs/twist_rig_synthetic.csv \\
        --map examples/fsae2012/logs/twist_rig_channels.yaml --fit tube_stiffness:FRONT_FLOOR \\
        --out out/correlate-twist

fits FRONT_FLOOR's modulus back from the nominal car: its 95 % interval should hold the truth,
0.92 x the nominal 204.77 GPa (the example's 4130) = 188.39 GPa.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
EXAMPLE = HERE.parent
GROUP = "tube_stiffness:FRONT_FLOOR"
TRUTH = 0.92                     # the known change: FRONT_FLOOR's E x 0.92
START, RATE, DURATION = 3.2173, 50.0, 8.0
NOISE_UE, NOISE_N, SEED = 2.0, 2.0, 29
LOG = HERE / "twist_rig_synthetic.csv"
MAP = HERE / "twist_rig_channels.yaml"


def load_cycle(t):
    """0 -> 600 N -> -600 N -> 0 over 8 s, smoothly (the rig's load cell, N)."""
    return 600.0 * np.sin(2 * np.pi * t / 8.0) * np.sin(np.pi * t / 8.0) ** 2


def make(path: Path = LOG) -> Path:
    from chassisfe.analyses.testdata.calibration import parameter_value, with_parameters
    from chassisfe.analyses.testdata.correlation import synthetic_log
    from chassisfe.analyses.testdata.recreations import CorrelateOptions, run_test
    from chassisfe.analyses.testdata.signals import Series
    from chassisfe.io.channel_map import load_channel_map
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.report.correlation import write_motec_csv

    vehicle = load_vehicle(EXAMPLE)
    cmap = load_channel_map(MAP)
    truth = with_parameters(vehicle, {GROUP: TRUTH * parameter_value(vehicle, GROUP)})
    t = np.arange(0.0, DURATION + 0.5 / RATE, 1.0 / RATE)
    ds = run_test(truth, {"Load Cell": Series("Load Cell", "", "N", t, load_cycle(t))}, cmap,
                  CorrelateOptions())
    noise = {c.channel: (NOISE_N if c.quantity == "twist_load" else NOISE_UE * 1e-6)
             for c in cmap.channels}
    tl, values = synthetic_log(ds, cmap, START, RATE, noise, seed=SEED, t0=0.0)
    channels = {n: ("kN" if n == "Load Cell" else "ue", v) for n, v in values.items()}
    rng = np.random.default_rng(SEED + 1)
    k = np.arange(len(tl))
    unmapped = {"Rig Temp": ("C", np.round(21.4 + 0.01 * k / len(k), 2)),
                "Bridge Excitation": ("V", np.round(5.0 + rng.normal(0, 1e-3, len(k)), 4)),
                "Actuator Pos": ("mm", np.round(values["Load Cell"] / 600.0 * 4.2, 3)),
                "Sample Count": ("#", k)}
    return write_motec_csv(path, tl, channels, {
        "Venue": "SYNTHETIC twist rig (made by make_twist_log.py, not measured)",
        "Vehicle": "fsae2012", "Device": "synthetic", "Comment":
        f"known change: FRONT_FLOOR E x {TRUTH}; noise {NOISE_UE} ue, {NOISE_N} N; seed {SEED}"},
        precision=5, written=unmapped)


if __name__ == "__main__":
    out = make(Path(sys.argv[1]) if len(sys.argv) > 1 else LOG)
    print(f"wrote {out} ({out.stat().st_size / 1e3:.0f} kB)")
