"""Pure-data model of a vehicle: frozen dataclasses, no numerics beyond section properties.

The names below are resolved on first use (PEP 562), so that importing one module of the
package (``model.layup`` for the command line's option defaults) does not import the others
and numpy (tests/test_startup.py).
"""

from .._lazy import lazy_names

_NAMES = {"Frame": "frame", "Member": "frame", "PointMass": "frame", "MATERIALS": "materials",
          "IsotropicMaterial": "materials", "OrthotropicMaterial": "materials",
          "material": "materials", "BeamSection": "sections", "decode_tube_key": "sections"}

__all__ = ["Frame", "Member", "PointMass", "MATERIALS", "IsotropicMaterial",
           "OrthotropicMaterial", "material", "BeamSection", "decode_tube_key"]


__getattr__, __dir__ = lazy_names(globals(), {name: (module, name)
                                                for name, module in _NAMES.items()})
