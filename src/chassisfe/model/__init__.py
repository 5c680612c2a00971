"""Pure-data model of a vehicle: frozen dataclasses, no numerics beyond section properties.

The names below are resolved on first use (PEP 562), so that importing one module of the
package (``model.layup`` for the command line's option defaults) does not import the others
and numpy (tests/test_startup.py).
"""

_NAMES = {"Frame": "frame", "Member": "frame", "PointMass": "frame", "MATERIALS": "materials",
          "IsotropicMaterial": "materials", "OrthotropicMaterial": "materials",
          "material": "materials", "BeamSection": "sections", "decode_tube_key": "sections"}

__all__ = ["Frame", "Member", "PointMass", "MATERIALS", "IsotropicMaterial",
           "OrthotropicMaterial", "material", "BeamSection", "decode_tube_key"]


def __getattr__(name: str):
    if name not in _NAMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".{_NAMES[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals()) + list(_NAMES))
