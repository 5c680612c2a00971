"""Names of a package resolved on first use (PEP 562): importing the package imports none of
the modules that hold them (tests/test_startup.py)."""

from __future__ import annotations

import importlib


def lazy_names(package: dict, names: dict[str, tuple[str, str]]):
    """The ``__getattr__`` and ``__dir__`` of the package whose globals are ``package``:
    ``names`` maps a public name to (module relative to the package, attribute); a name is
    imported when first asked for and then kept in the package's globals."""
    def __getattr__(name: str):
        if name not in names:
            raise AttributeError(f"module {package['__name__']!r} has no attribute {name!r}")
        module, attribute = names[name]
        value = getattr(importlib.import_module(f".{module}", package["__name__"]), attribute)
        package[name] = value
        return value

    def __dir__():
        return sorted(list(package) + list(names))

    return __getattr__, __dir__
