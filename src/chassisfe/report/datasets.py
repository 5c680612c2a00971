"""Results as xarray Datasets, saved as NetCDF (netCDF4 engine)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..fe.classify import CATEGORIES


def modal_dataset(study) -> xr.Dataset:
    m = study.chassis.model
    nodes = study.chassis.chassis_nodes
    shapes = study.modes.shapes.reshape(m.n_nodes, 6, -1)[nodes]
    n = len(study.frequencies_hz)
    ds = xr.Dataset(
        {
            "frequency_hz": ("mode", study.frequencies_hz),
            "kind": ("mode", np.array(study.kinds, dtype=object)),
            "generalized_mass": ("mode", study.modes.generalized_mass),
            "effective_mass": (("mode", "direction"), study.modes.effective_mass),
            "share": (("mode", "category"), study.shares),
            "shape": (("node", "dof", "mode"), shapes),
            "node_xyz": (("node", "axis"), m.xyz[nodes]),
            "node_label": ("node", np.array([m.labels[i] for i in nodes], dtype=object)),
            "rigid_frequency_hz": ("rigid_mode", study.modes.rigid_frequencies_hz),
        },
        coords={"mode": np.arange(1, n + 1), "dof": ["ux", "uy", "uz", "rx", "ry", "rz"],
                "direction": ["x", "y", "z", "rx", "ry", "rz"], "axis": ["x", "y", "z"],
                "category": list(CATEGORIES)},
        attrs={"vehicle": study.name, "variant": study.variant, "mass_kg": study.mass_kg,
               "units": "SI (m, kg, s); shapes normalised to a largest translation of 1",
               # the shares' rule (fe/classify.name_mode): on the suspension or free-free
               "on_suspension": int(hasattr(study, "closed_form_hz")),
               "axes": "SAE J670: x forward, y right, z down"},
    )
    return ds


def twist_dataset(result) -> xr.Dataset:
    return xr.Dataset(
        {
            "angle_deg": (("station", "load"), result.angle_deg),
            "exact_angle_deg": (("station", "load"), result.exact_angle_deg),
            "station_x_m": ("station", result.station_x),
            "front_angle_deg": ("load", result.front_angle_deg),
            "torque_nm": ("load", result.torque_nm),
            "bay_stiffness_nm_per_deg": ("bay", result.bay_stiffness_nm_per_deg),
            "linearity_r2": ("station", result.linearity_r2),
        },
        coords={"station": result.stations, "load": result.loads_n,
                "bay": [f"{a}-{b}" for a, b in zip(result.stations[:-1], result.stations[1:])]},
        attrs={"vehicle": result.name, "variant": result.variant,
               "suspension": result.suspension, "mass_kg": result.mass_kg,
               "stiffness_nm_per_deg": result.stiffness_nm_per_deg,
               "wheel_stiffness_nm_per_deg": result.wheel_stiffness_nm_per_deg,
               "angle": "Eq. 4.1, positive with the left (loaded +Fz) side down"},
    )


def save(ds: xr.Dataset, path: Path) -> None:
    ds.to_netcdf(path, engine="netcdf4")
