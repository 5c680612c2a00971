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
    "load_vehicle": ("io.vehicle_folder", "load_vehicle"),
    "MeshOptions": ("fe.mesh", "MeshOptions"),
    # the chassis studies
    "twist": ("analyses.statics.twist", "run"),
    "modal": ("analyses.modal.free_free", "run_free_free"),
    "suspension_modal": ("analyses.modal.on_suspension", "run"),
    # the manoeuvres: a spec each (SI, checked), run by ``simulate(vehicle, spec)``; by name in
    # MANOEUVRES (the registry ``chassisfe loads --manoeuvres`` reads)
    "simulate": ("manoeuvres.simulate", "simulate"),
    "MANOEUVRES": ("manoeuvres.registry", "MANOEUVRES"),
    "BumpOptions": ("manoeuvres.bump", "BumpOptions"),
    "TurnOptions": ("manoeuvres.turn", "TurnOptions"),
    "BrakingOptions": ("manoeuvres.braking", "BrakingOptions"),
    "LaunchOptions": ("manoeuvres.launch", "LaunchOptions"),
    "SkidpadOptions": ("manoeuvres.skidpad", "SkidpadOptions"),
    "BrakingInTurnOptions": ("manoeuvres.skidpad", "BrakingInTurnOptions"),
    # the slip tyre's laws: the contract, the registry a tyres.yaml's ``model:`` picks from
    "TyreLaw": ("model.tyre_law", "TyreLaw"),
    "TYRE_LAWS": ("model.tyre_law", "TYRE_LAWS"),
    "MagicFormulaTyre": ("model.tyre", "MagicFormulaTyre"),
    "bump": ("manoeuvres.bump", "run"),
    "turn": ("manoeuvres.turn", "run"),
    # the design chain: load cases, strength, optimisation
    "loads": ("analyses.loads.study", "run"),
    "load_loadcases": ("io.loadcases_file", "load_loadcases"),
    "strength": ("analyses.strength.study", "run"),
    "load_design": ("io.design_file", "load_design"),
    "OptimiseOptions": ("analyses.design.optimise", "OptimiseOptions"),
    "optimise": ("analyses.design.optimise", "run"),
}

__all__ = ["__version__", *_API]


__getattr__, __dir__ = lazy_names(globals(), _API)
