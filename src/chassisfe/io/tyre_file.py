"""``tyres:`` of vehicle.yaml: the slip tyre's law (``model/tyre_law.py``), by default a Magic
Formula coefficient set (Pacejka MF 6.1 names, as in a .tir file; docs/tyres-and-masses.md)
read into a :class:`~chassisfe.model.tyre.MagicFormulaTyre`.

The file (YAML, SI: N, m)::

    model: magic-formula      # a name of model/tyre_law.TYRE_LAWS (optional, the default)
    name: 205/60R15 91V at an FSAE corner load
    source: H. B. Pacejka, Tire and Vehicle Dynamics, Table A3.1
    FNOMIN: 4000              # nominal load F_z0 (N)
    UNLOADED_RADIUS: 0.254    # r0 (m)
    symmetric: true           # zero the conicity and ply-steer terms (optional, default false)
    scaling: {LFZO: 0.15}     # L* factors, absent ones are 1
    coefficients: {PCX1: 1.685, ...}   # absent ones are 0 (PKY4: 2)

Another ``model:`` hands the file's other keys to that law's ``from_mapping``. Every error is
one line naming the file, the line and the field.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..model.tyre import COEFFICIENTS, SCALING, MagicFormulaTyre
from ..model.tyre_law import DEFAULT_LAW, TYRE_LAWS, TyreLaw
from .yaml_doc import YamlDoc, number, read_input

KEYS = ("model", "name", "source", "FNOMIN", "UNLOADED_RADIUS", "symmetric", "scaling",
        "coefficients")


def _number(doc: YamlDoc, value, path: tuple) -> float:
    return number(doc, value, path, None)


def _table(doc: YamlDoc, value, path: tuple, known) -> dict[str, float]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise doc.error(path, "must be a mapping of names to numbers")
    out = {}
    for key, v in value.items():
        if key not in known:
            raise doc.error(path + (key,), f"unknown Magic Formula name {key!r}")
        out[key] = _number(doc, v, path + (key,))
    return out


def parse_tyre(text: str, file: str = "tyres.yaml") -> TyreLaw:
    doc = YamlDoc(text, file)
    data = doc.data
    if not isinstance(data, dict):
        raise doc.error((), "expected a mapping at the top level", line=1)
    model = data.get("model", DEFAULT_LAW)
    if model not in TYRE_LAWS:
        raise doc.error(("model",), f"unknown tyre model {model!r} (known: "
                                    f"{', '.join(TYRE_LAWS)})")
    if model != DEFAULT_LAW:
        return _other_law(doc, TYRE_LAWS[model], data)
    for key in data:
        if key not in KEYS:
            raise doc.error((key,), f"unknown key (known: {', '.join(KEYS)})")
    for key in ("FNOMIN", "UNLOADED_RADIUS", "coefficients"):
        if key not in data:
            raise doc.error((), f"missing field {key}", line=1)
    values = {k: _number(doc, data[k], (k,)) for k in ("FNOMIN", "UNLOADED_RADIUS")}
    for k, v in values.items():
        if not v > 0:
            raise doc.error((k,), f"must be positive, got {v:g}")
    symmetric = data.get("symmetric", False)
    if not isinstance(symmetric, bool):
        raise doc.error(("symmetric",), f"must be true or false, got {symmetric!r}")
    coefficients = _table(doc, data["coefficients"], ("coefficients",), COEFFICIENTS)
    scaling = _table(doc, data.get("scaling"), ("scaling",), SCALING)
    try:
        tyre = MagicFormulaTyre(str(data.get("name", Path(file).stem)), values["FNOMIN"],
                                values["UNLOADED_RADIUS"], coefficients, scaling,
                                str(data.get("source", file)))
    except InputError as e:       # a scaling factor out of range
        raise doc.error(("scaling", e.field), e.detail) from None
    return tyre.symmetric() if symmetric else tyre


def _other_law(doc: YamlDoc, law: type[TyreLaw], data: dict) -> TyreLaw:
    """A registered law from the file's keys but ``model``, ``name`` and ``source``; its
    one-line error placed on the file's line of the field it names."""
    rest = {k: v for k, v in data.items() if k not in ("model", "name", "source")}
    try:
        return law.from_mapping(rest, str(data.get("name", Path(doc.file).stem)),
                                str(data.get("source", doc.file)))
    except InputError as e:
        raise doc.error(doc.path_of(e.field), e.detail) from None


def load_tyre(path: str | Path) -> TyreLaw:
    path = Path(path)
    return parse_tyre(read_input(path, "tyre file"), str(path))
