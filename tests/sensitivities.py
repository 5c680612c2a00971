"""Central differences of a sizing model's responses, for the sensitivity tests."""

from __future__ import annotations

RESPONSES = ("mass", "twist", "frequency", "ks")      # the scalar responses


def central_differences(model, x, j: int, h: float) -> dict:
    """Response name -> (r(x + h e_j) - r(x - h e_j)) / 2h of ``model.evaluate`` (no
    sensitivities asked for), for each of ``RESPONSES`` and the panel bays' array."""
    up, down = x.copy(), x.copy()
    up[j] += h
    down[j] -= h
    e1, e2 = model.evaluate(up, False), model.evaluate(down, False)
    return {name: (getattr(e1, name) - getattr(e2, name)) / (2 * h)
            for name in RESPONSES + ("bays",)}
