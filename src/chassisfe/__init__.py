"""chassisfe: the elastic chassis of a race car on its suspension.

Units inside are SI (m, kg, s, N, Pa, rad); axes are SAE J670 as in the thesis
(x forward, y to the driver's right, z down).
"""

__version__ = "0.1.0"

from ._lazy import lazy_names  # noqa: E402

# The public API (README, "From Python"): read a vehicle folder, then run a study on it.
# Resolved on first use (PEP 562), so that ``import chassisfe`` (and the CLI, which needs only
# the command it runs) does not import the multibody engine, xarray and matplotlib.
_API = {
    "BumpOptions": ("manoeuvres.bump", "BumpOptions"),
    "bump": ("manoeuvres.bump", "run"),
    "modal": ("analyses.modal.free_free", "run_free_free"),
    "TurnOptions": ("manoeuvres.turn", "TurnOptions"),
    "turn": ("manoeuvres.turn", "run"),
    "twist": ("analyses.statics.twist", "run"),
    "MeshOptions": ("fe.mesh", "MeshOptions"),
    "load_vehicle": ("io.vehicle_folder", "load_vehicle"),
}

__all__ = ["__version__", "load_vehicle", "modal", "twist", "bump", "turn", "BumpOptions",
           "TurnOptions", "MeshOptions"]


__getattr__, __dir__ = lazy_names(globals(), _API)
