"""Constants in one place (issue 26 item 4): g is chassisfe.units.STANDARD_GRAVITY; no other
module of the package spells its value (the thesis's own 9.81 only as its data's
THESIS_GRAVITY in report/thesis.py)."""

import ast
from pathlib import Path

import chassisfe
from chassisfe.model.loadcases import GRAVITY_SAE, G
from chassisfe.units import STANDARD_GRAVITY

SRC = Path(chassisfe.__file__).parent
ALLOWED = {("units.py", 9.80665), ("report/thesis.py", 9.81)}


def test_one_value_of_g():
    assert STANDARD_GRAVITY == 9.80665 and G == STANDARD_GRAVITY
    assert GRAVITY_SAE == (0.0, 0.0, STANDARD_GRAVITY)
    found = []
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC).as_posix()
        for node in ast.walk(ast.parse(path.read_text("utf-8"))):
            if isinstance(node, ast.Constant) and isinstance(node.value, float) \
                    and any(abs(node.value - g) < 1e-9 for g in (9.80665, 9.81, 9810.0)) \
                    and (rel, node.value) not in ALLOWED:
                found.append(f"{rel}:{node.lineno}: {node.value}")
    assert not found, found
